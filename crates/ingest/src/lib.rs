//! Users' data as mpm analyses it, for every front (the `mpm` binary, the
//! Python package): a historian export's text ([`parse_recorded`], after
//! [`decode`] of the file's bytes) or a table already in memory
//! ([`read_frame`]) becomes a [`Recorded`] data set — the model's columns
//! found by tag, the time column's stamps in model time units, every cell that
//! is no value flagged; [`prepare`] screens, resamples and segments it, and
//! [`diagnose`] runs the methods on the data (and a baseline) with the notes a
//! user should read. No IO: the fronts read the files.

mod cells;
mod decode;
mod frame;
#[cfg(test)]
mod fuzz;
mod header;
mod header_rows;
mod lines;
mod prepare;
mod read;
mod rows;
mod stamps;
mod time;
mod xlsx;

pub use decode::decode;
pub use frame::{Frame, FrameColumn, read_frame};
pub use prepare::{Prepared, diagnose, prepare};
pub use read::{ReadOptions, Recorded, parse_recorded, read_recorded};
pub use time::parse_date_time;
pub use xlsx::{data_text, is_workbook, workbook_text};

/// A data set mpm cannot read, or cannot analyse: the message names the file
/// (or table), and where it applies the line, column and what was expected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct IngestError {
    message: String,
}

impl IngestError {
    /// An error with this message.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
        }
    }

    /// The message.
    pub fn message(&self) -> &str {
        &self.message
    }
}

/// The result of this crate's functions.
pub type Result<T, E = IngestError> = std::result::Result<T, E>;

#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
