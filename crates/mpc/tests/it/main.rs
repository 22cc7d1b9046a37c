//! Integration tests of the `mpc` crate.

mod closed_loop;
mod constraints;
mod reference;
mod validation;
