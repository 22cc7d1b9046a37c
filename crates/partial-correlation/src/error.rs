//! The one error type of the crate.

use causality::CausalityError;
use signal::SignalError;
use thiserror::Error;

/// Why the partial-correlation method could not run on the data.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PartialCorrelationError {
    /// The problem does not hold together (counts, lengths, lags, a non-finite
    /// value), or a series is constant.
    #[error(transparent)]
    Signal(#[from] SignalError),
    /// A check of `causality` failed: a setting out of its domain
    /// ([`CausalityError::InvalidSetting`], naming the field).
    #[error(transparent)]
    Causality(#[from] CausalityError),
    /// The AR pre-whitening fit failed (too few samples, rank, constant series).
    #[error("pre-whitening filter of {series}: {source}")]
    Whitening {
        /// The series whose AR fit failed, e.g. `ds_2`.
        series: String,
        /// The fit's error.
        source: CausalityError,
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
