//! Errors of the `plant` crate.

use crate::Channel;
use signal::SignalError;
use thiserror::Error;

/// What can go wrong building or running a plant.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum PlantError {
    /// A channel parameter is out of its domain.
    #[error("{channel} {field} = {value}: expected {expected}")]
    InvalidChannel {
        /// The channel, e.g. `G21`.
        channel: Channel,
        /// `gain`, `time_constant` or `dead_time`.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// What the value must be.
        expected: &'static str,
    },
    /// The sample time is not a positive finite number.
    #[error("sample_time = {value}: expected a positive finite number")]
    InvalidSampleTime {
        /// The offending value.
        value: f64,
    },
    /// A matrix has no rows or no columns.
    #[error("{field}: matrix is empty")]
    EmptyMatrix {
        /// Which matrix (`gain`, `time_constant`, `dead_time`, `channels`).
        field: &'static str,
    },
    /// A matrix row has a different length from the first row.
    #[error("{field}: row {row} has {found} entries, expected {expected} like row 1")]
    RaggedMatrix {
        /// Which matrix.
        field: &'static str,
        /// 1-based row number.
        row: usize,
        /// Length of row 1.
        expected: usize,
        /// Length of this row.
        found: usize,
    },
    /// A parameter matrix has a different shape from the gain matrix.
    #[error("{field}: shape {rows}×{cols} differs from gain's {expected_rows}×{expected_cols}")]
    ShapeMismatch {
        /// Which matrix.
        field: &'static str,
        /// Rows of the gain matrix.
        expected_rows: usize,
        /// Columns of the gain matrix.
        expected_cols: usize,
        /// Rows found.
        rows: usize,
        /// Columns found.
        cols: usize,
    },
    /// A mismatch names a channel the model does not have.
    #[error("mismatch on {channel}: the model has {outputs} outputs and {inputs} inputs")]
    MismatchOutOfRange {
        /// The requested channel.
        channel: Channel,
        /// Outputs of the model.
        outputs: usize,
        /// Inputs of the model.
        inputs: usize,
    },
    /// A mismatch factor is out of its domain, or acts on an absent channel.
    #[error("mismatch on {channel}: {field} = {value}: expected {expected}")]
    InvalidMismatch {
        /// The channel.
        channel: Channel,
        /// `gain`, `time_constant` or `dead_time`.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// What the value must be.
        expected: &'static str,
    },
    /// A signal vector has the wrong number of entries.
    #[error("{what}: expected {expected} entries, found {found}")]
    Length {
        /// Which vector (e.g. `u`, `y`, `noise variance`).
        what: String,
        /// Expected count.
        expected: usize,
        /// Count found.
        found: usize,
    },
    /// A recorded series holds NaN or infinity.
    #[error("{what}: sample {index} is not finite ({value})")]
    NonFinite {
        /// Which series.
        what: String,
        /// 0-based sample index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A noise variance is negative or not finite.
    #[error("noise variance of output {output} = {value}: expected a finite number ≥ 0")]
    InvalidVariance {
        /// 1-based output number.
        output: usize,
        /// The value.
        value: f64,
    },
    /// A noise filter is not usable (non-finite or unstable).
    #[error("noise filter of output {output}: {source}")]
    Noise {
        /// 1-based output number.
        output: usize,
        /// What the filter check said.
        source: SignalError,
    },
}
