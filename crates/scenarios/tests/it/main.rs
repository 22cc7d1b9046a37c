//! Integration tests of the `scenarios` crate.

mod end_to_end;
mod files;
mod realistic;
mod solvers;
mod streaming;
mod windows;
