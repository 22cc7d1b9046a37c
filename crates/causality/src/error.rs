//! Errors of the `causality` crate.

use signal::SignalError;
use thiserror::Error;

/// What can go wrong in the AR/ARX regressions and the Granger diagnosis.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CausalityError {
    /// A check of the layer below failed: a problem that does not hold together
    /// (counts, lengths, lags, segments, a non-finite value with its index), or a
    /// series check.
    #[error(transparent)]
    Signal(#[from] SignalError),
    /// A setting is outside its allowed range.
    #[error("setting `{field}` is {value}: expected {expected}")]
    InvalidSetting {
        /// Name of the field (as in [`crate::GrangerSettings`], the function's spec,
        /// or another crate's settings).
        field: &'static str,
        /// The offending value, formatted.
        value: String,
        /// What the field must satisfy.
        expected: &'static str,
    },
    /// An argument has the wrong number of entries (the noise references, a series
    /// against its segments).
    #[error("{what} has {got} entries, expected {expected}")]
    Dimension {
        /// Which argument.
        what: String,
        /// How many entries it has.
        got: usize,
        /// How many it must have.
        expected: usize,
    },
    /// The estimation sample starts before the longest lag is available.
    #[error("estimation sample starts at t = {start}, but lag {max_lag} needs t ≥ {max_lag}")]
    StartBeforeLag {
        /// First sample of the estimation window.
        start: usize,
        /// Longest lag of the model.
        max_lag: usize,
    },
    /// The window is too short for the requested model (SPEC §4: `N_eff ≥ 10 ×` regressors).
    #[error(
        "too few samples for {model}: {regressors} regressors need N_eff ≥ {needed_effective} \
         estimation samples, i.e. N ≥ {needed_samples} samples with the sample starting at \
         t = {start}; got N = {samples}"
    )]
    TooFewSamples {
        /// The model that needs the samples.
        model: String,
        /// Its number of regressors.
        regressors: usize,
        /// Samples given.
        samples: usize,
        /// First sample of the estimation window (the largest lag `L`).
        start: usize,
        /// Minimum effective samples `10 × regressors`.
        needed_effective: usize,
        /// Minimum series length `start + needed_effective`.
        needed_samples: usize,
    },
    /// Data in segments give too few estimation rows for the requested model.
    #[error(
        "too few estimation rows for {model}: {regressors} regressors need at least \
         {needed} rows, but the {segments} usable segments give {rows} (each segment \
         loses its first {largest_lag} samples to the lag window)"
    )]
    TooFewRows {
        /// The model that needs the rows.
        model: String,
        /// Its number of lag regressors.
        regressors: usize,
        /// Estimation rows available, summed over the segments.
        rows: usize,
        /// Rows needed.
        needed: usize,
        /// Segments contributing rows.
        segments: usize,
        /// The largest lag `L`.
        largest_lag: usize,
    },
    /// A series does not vary over the window, so it cannot enter a regression.
    #[error("{series} is constant over the analysis window, so it cannot be a regressor")]
    ConstantSeries {
        /// Which series.
        series: String,
    },
    /// A regressor is numerically a linear combination of the earlier ones.
    #[error(
        "rank-deficient design in {model}: regressor {column} is a linear combination of the \
         earlier ones (its residual norm is {ratio:e} of its norm)"
    )]
    RankDeficient {
        /// The model whose design is singular.
        model: String,
        /// The regressor that adds no new direction, e.g. `u_2(t−3)`.
        column: String,
        /// `|R_kk| / ‖X_k‖`, below the tolerance.
        ratio: f64,
    },
    /// The target is numerically an exact linear function of the regressors, so no
    /// residual is left to test (noise-free or duplicated data).
    #[error(
        "in {model} the target is an exact linear function of the regressors (its residual \
         norm is {ratio:e} of its norm): noise-free, duplicated or synthetic data without \
         noise cannot be tested"
    )]
    ExactFit {
        /// The model whose target is explained exactly.
        model: String,
        /// `|R_pp| / ‖x‖`, below the tolerance.
        ratio: f64,
    },
    /// A series is so large that its sum of squares overflows `f64`.
    #[error(
        "{series} is too large for the regressions (its sum of squares overflows f64, values \
         up to {largest:e}): rescale it"
    )]
    Overflow {
        /// Which series.
        series: String,
        /// Its largest absolute value.
        largest: f64,
    },
    /// A residual sum or a test statistic of a pair is not a finite number; it is
    /// refused rather than read as "not causal".
    #[error(
        "the Granger test of {pair} at order {order} ({window} window) is not a number: \
         RSS_R = {rss_restricted:e}, RSS_F = {rss_full:e}"
    )]
    DegenerateTest {
        /// The pair, e.g. `ds_2 on u_1`.
        pair: String,
        /// The lag window, e.g. `full`.
        window: &'static str,
        /// The model order `n`.
        order: usize,
        /// Residual sum of the AR model.
        rss_restricted: f64,
        /// Residual sum of the ARX model.
        rss_full: f64,
    },
    /// A regression would hold more than [`crate::MEMORY_LIMIT_BYTES`] in one
    /// structure; refused before it is allocated.
    #[error(
        "{model} needs {bytes} bytes for {structure}, over the limit of {limit} bytes for one \
         structure (causality::MEMORY_LIMIT_BYTES): lower max_order, or test fewer inputs at \
         once"
    )]
    MemoryLimit {
        /// The model, e.g. `ARX(20, full) of ds_2 on u_1`.
        model: String,
        /// What would be allocated, e.g. `its factor (41 columns)`.
        structure: String,
        /// The bytes it would need (or `more than usize::MAX`).
        bytes: String,
        /// [`crate::MEMORY_LIMIT_BYTES`].
        limit: usize,
    },
    /// The Wald covariance `C` is not positive definite (1-based indices).
    #[error(
        "Wald covariance of output {output}, input {input} is not positive definite \
         (the AR part of ARX(n_t) is not identified)"
    )]
    CovarianceNotPositiveDefinite {
        /// Output, 1-based.
        output: usize,
        /// Input, 1-based.
        input: usize,
    },
    /// The Wald covariance of the joint model's AR part is not positive definite.
    #[error(
        "Wald covariance of the joint model of output {output} is not positive definite \
         (its AR part is not identified)"
    )]
    JointCovarianceNotPositiveDefinite {
        /// Output, 1-based.
        output: usize,
    },
}
