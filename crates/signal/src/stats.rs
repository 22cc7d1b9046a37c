//! Sample statistics. Variances and covariances divide by the number of samples.

use crate::error::SignalError;
use crate::segments::Segments;

/// `Ok` when every value is finite; otherwise the error names `what` and the index.
pub fn check_finite(values: &[f64], what: &str) -> Result<(), SignalError> {
    match values.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(index) => Err(SignalError::NonFinite {
            what: what.to_owned(),
            index,
            value: values[index],
        }),
    }
}

/// `Ok` when the two series have the same length.
pub fn check_same_length(
    left: &[f64],
    left_name: &str,
    right: &[f64],
    right_name: &str,
) -> Result<(), SignalError> {
    if left.len() == right.len() {
        Ok(())
    } else {
        Err(SignalError::LengthMismatch {
            left: left_name.to_owned(),
            left_len: left.len(),
            right: right_name.to_owned(),
            right_len: right.len(),
        })
    }
}

fn non_empty(values: &[f64]) -> Result<(), SignalError> {
    if values.is_empty() {
        Err(SignalError::Empty {
            what: "series".to_owned(),
        })
    } else {
        Ok(())
    }
}

/// Arithmetic mean. Fails on an empty series.
pub fn mean(values: &[f64]) -> Result<f64, SignalError> {
    non_empty(values)?;
    Ok(values.iter().sum::<f64>() / values.len() as f64)
}

/// `Σ (x − x̄)² / N`. Fails on an empty series.
pub fn variance(values: &[f64]) -> Result<f64, SignalError> {
    let m = mean(values)?;
    Ok(values.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / values.len() as f64)
}

/// `Σ (x − x̄)(y − ȳ) / N`. Fails on empty or unequal-length series.
pub fn covariance(x: &[f64], y: &[f64]) -> Result<f64, SignalError> {
    check_same_length(x, "x", y, "y")?;
    let mx = mean(x)?;
    let my = mean(y)?;
    Ok(x.iter()
        .zip(y)
        .map(|(a, b)| (a - mx) * (b - my))
        .sum::<f64>()
        / x.len() as f64)
}

/// A series counts as constant when its range `max − min` is at most this fraction
/// of its largest magnitude `max |x|`. Relative, so the rule does not depend on the
/// series' units; `1e-12` is far above rounding (`≈ 1e-16`) and far below any
/// real variation.
pub const CONSTANT_RELATIVE_RANGE: f64 = 1e-12;

/// `Ok` when `values` varies enough to enter a correlation or a regression; the one
/// definition of a constant series used by every crate of mpm (on data in
/// segments, [`check_varying_in`]).
///
/// Refused, as [`SignalError::Constant`] naming `what`:
/// - an empty series;
/// - a range `max − min ≤` [`CONSTANT_RELATIVE_RANGE`] `· max |x|`;
/// - a range whose square is not a normal `f64` (below about `1.5e-154`): the
///   second moments of such a series underflow, so its variance, correlations and
///   least-squares fits are meaningless whatever the relative spread.
///
/// A non-finite value is refused first, as [`SignalError::NonFinite`].
///
/// ```
/// use signal::{SignalError, check_varying};
/// assert!(check_varying(&[1.0, 2.0, 1.5], "u_1").is_ok());
/// assert!(matches!(
///     check_varying(&[3.0, 3.0 + 1e-13], "u_1"),
///     Err(SignalError::Constant { what }) if what == "u_1"
/// ));
/// ```
pub fn check_varying(values: &[f64], what: &str) -> Result<(), SignalError> {
    check_varying_in(values, &Segments::whole(values.len()), what)
}

/// [`check_varying`] on the samples inside `segments` (indices into `values`):
/// a non-finite sample inside a segment is refused first, then a series
/// [`is_constant`] over the segments.
pub fn check_varying_in(
    values: &[f64],
    segments: &Segments,
    what: &str,
) -> Result<(), SignalError> {
    for range in segments.ranges() {
        let part = values.get(range.clone()).unwrap_or(&[]);
        if let Some(k) = part.iter().position(|x| !x.is_finite()) {
            return Err(SignalError::NonFinite {
                what: what.to_owned(),
                index: range.start + k,
                value: part[k],
            });
        }
    }
    if is_constant(values, segments) {
        Err(SignalError::Constant {
            what: what.to_owned(),
        })
    } else {
        Ok(())
    }
}

/// Whether `values` is constant over `segments`, the rule of [`check_varying`]
/// segment by segment: the widest range `max − min` within one segment is at most
/// [`CONSTANT_RELATIVE_RANGE`] of the largest `|x|` inside any segment, or its
/// square is not a normal `f64`. A series that only steps between segments is
/// constant: demeaned per segment, it is zero. No segment (or no sample) is
/// constant. Values outside the segments are not read; a non-finite value inside
/// one makes the answer meaningless, so check finiteness first.
///
/// ```
/// use signal::{Segments, is_constant};
/// let steps = [1.0, 1.0, 5.0, 5.0];
/// let two = Segments::new(vec![0..2, 2..4], 4)?;
/// assert!(is_constant(&steps, &two));
/// assert!(!is_constant(&steps, &Segments::whole(4)));
/// # Ok::<(), signal::SignalError>(())
/// ```
pub fn is_constant(values: &[f64], segments: &Segments) -> bool {
    let parts = || {
        segments
            .ranges()
            .iter()
            .map(|r| values.get(r.clone()).unwrap_or(&[]))
    };
    let largest = parts().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
    let widest = parts()
        .map(|part| {
            let (low, high) = part
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                    (lo.min(v), hi.max(v))
                });
            if part.is_empty() { 0.0 } else { high - low }
        })
        .fold(0.0_f64, f64::max);
    widest <= CONSTANT_RELATIVE_RANGE * largest || widest * widest < f64::MIN_POSITIVE
}

/// Pearson correlation at lag 0. Fails on empty or unequal-length series, and on a
/// constant series (see [`check_varying`]), where the correlation is undefined.
/// Errors call the series `x` and `y`; [`correlation_named`] names them.
pub fn correlation(x: &[f64], y: &[f64]) -> Result<f64, SignalError> {
    correlation_named(x, "x", y, "y")
}

/// [`correlation`] with the series' names in every error (length mismatch,
/// non-finite value, constant series).
pub fn correlation_named(
    x: &[f64],
    x_name: &str,
    y: &[f64],
    y_name: &str,
) -> Result<f64, SignalError> {
    check_same_length(x, x_name, y, y_name)?;
    check_varying(x, x_name)?;
    check_varying(y, y_name)?;
    let cxy = covariance(x, y)?;
    let vx = variance(x)?;
    let vy = variance(y)?;
    // check_varying makes both variances positive; kept so that no rounding
    // path divides by zero.
    for (v, name) in [(vx, x_name), (vy, y_name)] {
        if v.is_nan() || v <= 0.0 {
            return Err(SignalError::Constant {
                what: name.to_owned(),
            });
        }
    }
    Ok(cxy / (vx * vy).sqrt())
}

/// The series minus its mean. Fails on an empty series.
pub fn demeaned(values: &[f64]) -> Result<Vec<f64>, SignalError> {
    let m = mean(values)?;
    Ok(values.iter().map(|x| x - m).collect())
}
