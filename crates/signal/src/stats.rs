//! Sample statistics. Variances and covariances divide by the number of samples.

use crate::error::SignalError;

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

/// Pearson correlation at lag 0. Fails on empty or unequal-length series, and on a
/// constant series (zero variance), where the correlation is undefined.
pub fn correlation(x: &[f64], y: &[f64]) -> Result<f64, SignalError> {
    let cxy = covariance(x, y)?;
    let vx = variance(x)?;
    let vy = variance(y)?;
    if vx <= 0.0 {
        return Err(SignalError::Constant {
            what: "x".to_owned(),
        });
    }
    if vy <= 0.0 {
        return Err(SignalError::Constant {
            what: "y".to_owned(),
        });
    }
    Ok(cxy / (vx * vy).sqrt())
}

/// The series minus its mean. Fails on an empty series.
pub fn demeaned(values: &[f64]) -> Result<Vec<f64>, SignalError> {
    let m = mean(values)?;
    Ok(values.iter().map(|x| x - m).collect())
}
