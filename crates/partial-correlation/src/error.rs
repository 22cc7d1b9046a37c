//! The one error type of the crate.

use causality::CausalityError;
use signal::SignalError;
use thiserror::Error;

/// Why the partial-correlation method could not run on the data.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PartialCorrelationError {
    /// A series is non-finite, constant or of the wrong length.
    #[error(transparent)]
    Signal(#[from] SignalError),
    /// The AR pre-whitening fit failed (too few samples, rank, constant series).
    #[error("pre-whitening filter of {series}: {source}")]
    Whitening {
        /// The series whose AR fit failed, e.g. `ds_2`.
        series: String,
        /// The fit's error.
        source: CausalityError,
    },
    /// A setting out of its domain.
    #[error("setting `{field}` is {value}: expected {expected}")]
    InvalidSetting {
        /// Field name.
        field: &'static str,
        /// The value given.
        value: String,
        /// The domain.
        expected: &'static str,
    },
    /// Wrong number of series or lags.
    #[error("{what} has {got} entries, expected {expected}")]
    Dimension {
        /// What was counted.
        what: String,
        /// Entries found.
        got: usize,
        /// Entries expected.
        expected: usize,
    },
    /// A lag of 0: the regressor would be simultaneous with the residual.
    #[error("lag of output {output}, input {input} is 0: expected s = d + 1 ≥ 1")]
    InvalidLag {
        /// Output, 1-based.
        output: usize,
        /// Input, 1-based.
        input: usize,
    },
    /// Too few samples for the whitening and the regression on the controls.
    #[error(
        "{what}: {samples} samples leave {usable} after the whitening order and the lags, \
         {needed} are needed"
    )]
    TooFewSamples {
        /// The output's test.
        what: String,
        /// Samples in the window.
        samples: usize,
        /// Samples left for the regression.
        usable: usize,
        /// Samples needed.
        needed: usize,
    },
    /// A control regressor is (numerically) a combination of the others, or a
    /// residual is zero: the partial correlation is undefined.
    #[error(
        "{what} is (numerically) explained by the controls: the partial correlation is undefined"
    )]
    Degenerate {
        /// The series, e.g. `whitened u_2(t−4)`.
        what: String,
    },
}
