//! Errors of the `decussation` crate.

use causality::CausalityError;
use signal::SignalError;
use thiserror::Error;

/// What can go wrong computing the decussation indices. Series are named as a
/// user reads them: the analysis window's by the problem's names (`ds_2`, or a
/// tag), the healthy baseline's with `baseline` before them (`baseline u_1`).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum DecussationError {
    /// A filter, statistic or check of the `signal` crate failed.
    #[error(transparent)]
    Signal(#[from] SignalError),
    /// A regression of the `causality` crate failed.
    #[error(transparent)]
    Causality(#[from] CausalityError),
    /// The AR fit of a baseline disturbance (for [`crate::Whitening::Baseline`])
    /// failed: too short a window, a rank-deficient design, ….
    #[error("AR fit of {series} for the baseline whitening: {source}")]
    BaselineFit {
        /// Which series was fitted.
        series: String,
        /// What the regression found.
        source: CausalityError,
    },
    /// The leave-one-out rule's refit of a disturbance model failed.
    #[error("AR refit of {series} for the leave-one-out MQI: {source}")]
    RefitFailed {
        /// Which series was fitted, e.g. `ds_2 without G21`.
        series: String,
        /// What the regression found.
        source: CausalityError,
    },
    /// A setting is out of its domain.
    #[error("setting `{field}` = {value}: expected {expected}")]
    InvalidSetting {
        /// The field of [`crate::DecussationSettings`].
        field: &'static str,
        /// The offending value, as written.
        value: String,
        /// What the value must be.
        expected: &'static str,
    },
    /// A group of series does not have the expected number of members.
    #[error("{what}: expected {expected} series, got {found}")]
    SeriesCount {
        /// Which group (`data ds`, `baseline inputs`, `noise filters`, …).
        what: &'static str,
        /// How many were expected.
        expected: usize,
        /// How many were given.
        found: usize,
    },
    /// A window has too few samples for the whitening filter's skipped start.
    #[error(
        "{series}: {samples} samples, expected at least {needed} (skip = {skip} whitened samples plus 2)"
    )]
    TooShort {
        /// Which series.
        series: String,
        /// Its length.
        samples: usize,
        /// The minimum length.
        needed: usize,
        /// The `skip` setting.
        skip: usize,
    },
    /// A series is constant, so its correlation with anything is undefined.
    #[error("{series}: series is constant, expected it to vary (its correlation is undefined)")]
    ConstantSeries {
        /// Which series.
        series: String,
    },
    /// A configured noise filter cannot whiten (its MA part is not invertible).
    #[error("noise model of output {output}: {source}")]
    NoiseModel {
        /// 1-based output.
        output: usize,
        /// What the filter check found.
        source: SignalError,
    },
    /// A configured innovation variance is not a positive finite number.
    #[error("noise variance of output {output} = {value}: expected a positive finite number")]
    InvalidNoiseVariance {
        /// 1-based output.
        output: usize,
        /// The offending value.
        value: f64,
    },
    /// A whitened residual has zero (or non-finite) variance, so its MQI is undefined.
    #[error(
        "{series}: whitened residual has variance {variance}, expected a positive finite number"
    )]
    DegenerateResidual {
        /// Which series was whitened.
        series: String,
        /// Its residual variance.
        variance: f64,
    },
    /// A correlation came out non-finite (a series of extreme magnitude).
    #[error("CAID of {output_series} with {input_series} is not finite ({value})")]
    NonFiniteCorrelation {
        /// The disturbance series.
        output_series: String,
        /// The input series.
        input_series: String,
        /// The value computed.
        value: f64,
    },
}
