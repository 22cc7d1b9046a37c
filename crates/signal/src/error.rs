//! Errors of the `signal` crate.

use thiserror::Error;

/// What can go wrong in filtering and statistics.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SignalError {
    /// A coefficient or sample is NaN or infinite.
    #[error("{what}: value at index {index} is not finite ({value})")]
    NonFinite {
        /// Which sequence holds the value (e.g. "ar coefficients", "series u1").
        what: String,
        /// 0-based position of the offending value.
        index: usize,
        /// The value itself.
        value: f64,
    },
    /// The AR part has a root on or outside the unit circle: the filter would
    /// produce an exploding series.
    #[error(
        "AR polynomial {coefficients:?} is not stable (a root lies on or outside the unit circle)"
    )]
    UnstableAr {
        /// The AR coefficients in regression signs.
        coefficients: Vec<f64>,
    },
    /// The MA part has a root on or outside the unit circle: the inverse
    /// (whitening) filter would explode.
    #[error(
        "MA polynomial {coefficients:?} is not invertible (a root lies on or outside the unit circle)"
    )]
    NonInvertibleMa {
        /// The MA coefficients in regression signs.
        coefficients: Vec<f64>,
    },
    /// A window of a [`crate::Panel`] does not fit one of its series.
    #[error(
        "window {start}..{end} does not fit series {} of the panel ({len} samples)",
        series + 1
    )]
    Window {
        /// 0-based position of the series in the panel.
        series: usize,
        /// First sample of the window.
        start: usize,
        /// One past its last sample.
        end: usize,
        /// Samples of the series.
        len: usize,
    },
    /// A statistic was asked of an empty series.
    #[error("{what}: series is empty")]
    Empty {
        /// Which series.
        what: String,
    },
    /// Two series that must be aligned have different lengths.
    #[error("series lengths differ: {left} has {left_len} samples, {right} has {right_len}")]
    LengthMismatch {
        /// Name of the first series.
        left: String,
        /// Its length.
        left_len: usize,
        /// Name of the second series.
        right: String,
        /// Its length.
        right_len: usize,
    },
    /// A series does not vary (see [`crate::check_varying`]) where a correlation or
    /// regression needs it to.
    #[error(
        "{what}: series is constant (empty, range at most 1e-12 of its magnitude, or too \
         small to square), so its correlation is undefined"
    )]
    Constant {
        /// Which series.
        what: String,
    },
    /// A lag reaches before the start of the series.
    #[error(
        "lag {lag} reaches before the series start when the estimation sample starts at {start}"
    )]
    LagTooLong {
        /// Requested lag.
        lag: usize,
        /// First sample of the estimation window.
        start: usize,
    },
}
