//! Errors of the `signal` crate.

use thiserror::Error;

use crate::channel::Channel;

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
    /// A group of series (or of lags) has no member.
    #[error("{what}: none given")]
    NoSeries {
        /// Which group, e.g. `inputs (at least one)`.
        what: &'static str,
    },
    /// A part of a problem does not have the size of the data (names, lags,
    /// segments).
    #[error("{what} has {got} entries, expected {expected}")]
    Dimension {
        /// Which part.
        what: String,
        /// How many entries it has.
        got: usize,
        /// How many it must have.
        expected: usize,
    },
    /// A nominal lag `s_ij = d_ij + 1` is zero.
    #[error("nominal lag of {channel} is 0: expected s = d + 1 ≥ 1")]
    ZeroLag {
        /// The channel, 0-based (displayed `G21`).
        channel: Channel,
    },
    /// A segment range is empty, overlaps the previous one or leaves the series.
    #[error(
        "segment {index} is {start}..{end}: segments must be non-empty, sorted, disjoint and inside 0..{len}"
    )]
    InvalidSegment {
        /// 1-based segment number.
        index: usize,
        /// First sample.
        start: usize,
        /// One past the last sample.
        end: usize,
        /// Series length.
        len: usize,
    },
}
