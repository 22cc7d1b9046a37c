//! Lagged regressors over a common estimation sample.
//!
//! A regression on lags of a series over the estimation sample `t = start … N−1`
//! needs, for lag `k`, the column `x(t−k)`, i.e. the contiguous slice
//! `x[start−k .. N−k]`. Every model of one run uses the same `start` (the largest
//! lag `L`), so models of different orders are fitted on the same samples.

use crate::error::SignalError;

/// The column `x(t − lag)` for `t = start … N−1`, as a slice of `series`.
/// Fails when `lag > start` (the column would reach before the first sample).
pub fn lagged(series: &[f64], lag: usize, start: usize) -> Result<&[f64], SignalError> {
    if lag > start || start > series.len() {
        return Err(SignalError::LagTooLong { lag, start });
    }
    Ok(&series[start - lag..series.len() - lag])
}

/// The columns `x(t − first), x(t − first − 1), …, x(t − first − count + 1)` for
/// `t = start … N−1`, in that order.
pub fn lag_columns(
    series: &[f64],
    first: usize,
    count: usize,
    start: usize,
) -> Result<Vec<&[f64]>, SignalError> {
    (first..first + count)
        .map(|lag| lagged(series, lag, start))
        .collect()
}
