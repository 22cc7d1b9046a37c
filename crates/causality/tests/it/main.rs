//! Integration tests of the `causality` crate.

mod common;
mod reference;
