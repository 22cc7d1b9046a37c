//! Integration tests of the `scenarios` crate.

mod end_to_end;
mod estimates;
mod files;
mod kinds;
mod realistic;
mod solvers;
mod streaming;
mod windows;
