//! Integration tests of the `causality` crate.

mod assistant;
mod common;
mod errors;
mod granger_test;
mod joint;
mod known_answer;
mod null_rate;
mod recovery;
mod reference;
mod report;
mod segments;
mod solvers;
mod sweep;
mod verdicts;
