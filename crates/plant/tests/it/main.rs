//! Integration tests of the `plant` crate.

mod discretization;
mod estimated_disturbance;
mod kinds;
mod mismatch;
mod noise;
mod validation;
