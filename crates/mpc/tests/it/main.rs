//! Integration tests of the `mpc` crate.

mod allocations;
mod closed_loop;
mod constraints;
mod reference;
mod validation;
mod warm_start;
