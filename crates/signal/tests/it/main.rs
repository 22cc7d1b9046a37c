//! Integration tests of the `signal` crate.

mod noise_statistics;
mod stats;
