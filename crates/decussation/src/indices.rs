//! The two indices of SPEC §5 and the abnormal rows and columns they flag.

use crate::error::DecussationError;
use signal::{Arma, SignalError};

/// `ê = Ĥ⁻¹ ds`: `ds` demeaned over its window, whitened by `noise` started at
/// rest, its first `skip` outputs dropped. The caller guarantees
/// `ds.len() > skip` and finite values.
pub(crate) fn whitened_residual(
    ds: &[f64],
    noise: &Arma,
    skip: usize,
) -> Result<Vec<f64>, DecussationError> {
    let centred = signal::demeaned(ds)?;
    let mut residual = noise.inverse_filter(&centred)?;
    residual.drain(..skip.min(residual.len()));
    Ok(residual)
}

/// Variance (divided by the number of samples) of a whitened residual, refused
/// when it is not a positive finite number, since an MQI would then be 0, ∞ or NaN.
pub(crate) fn residual_variance(residual: &[f64], series: &str) -> Result<f64, DecussationError> {
    let variance = signal::variance(residual)?;
    if variance.is_finite() && variance > 0.0 {
        Ok(variance)
    } else {
        Err(DecussationError::DegenerateResidual {
            series: series.to_owned(),
            variance,
        })
    }
}

/// `CAID_ij = corr(u_j(t), ds_i(t))`, Pearson at lag 0, as `[output][input]`.
/// `names` gives the window's name (`data` or `baseline`) for errors. The caller
/// has checked lengths, finiteness and that no series is constant.
pub(crate) fn caid_matrix(
    ds: &[&[f64]],
    inputs: &[&[f64]],
    window: &str,
) -> Result<Vec<Vec<f64>>, DecussationError> {
    ds.iter()
        .enumerate()
        .map(|(i, disturbance)| {
            inputs
                .iter()
                .enumerate()
                .map(|(j, input)| {
                    let output_series = format!("{window} ds_{}", i + 1);
                    let input_series = format!("{window} u_{}", j + 1);
                    let value = signal::correlation_named(
                        input,
                        &input_series,
                        disturbance,
                        &output_series,
                    )
                    .map_err(|error| match error {
                        SignalError::Constant { what } => {
                            DecussationError::ConstantSeries { series: what }
                        }
                        other => DecussationError::Signal(other),
                    })?;
                    if value.is_finite() {
                        Ok(value)
                    } else {
                        Err(DecussationError::NonFiniteCorrelation {
                            output_series,
                            input_series,
                            value,
                        })
                    }
                })
                .collect()
        })
        .collect()
}

/// 0-based rows `i` with `MQI_i < threshold`, ascending.
pub(crate) fn abnormal_rows(mqi: &[f64], threshold: f64) -> Vec<usize> {
    mqi.iter()
        .enumerate()
        .filter(|(_, value)| **value < threshold)
        .map(|(i, _)| i)
        .collect()
}

/// Per input `j`: `max_i |CAID_ij − CAID^base_ij|`. Both matrices are
/// `[output][input]` of the same shape.
pub(crate) fn column_shifts(caid: &[Vec<f64>], caid_baseline: &[Vec<f64>]) -> Vec<f64> {
    let inputs = caid.first().map_or(0, Vec::len);
    (0..inputs)
        .map(|j| {
            caid.iter()
                .zip(caid_baseline)
                .map(|(row, base)| (row[j] - base[j]).abs())
                .fold(0.0, f64::max)
        })
        .collect()
}

/// 0-based columns whose shift exceeds `threshold`, ascending.
pub(crate) fn abnormal_columns(shifts: &[f64], threshold: f64) -> Vec<usize> {
    shifts
        .iter()
        .enumerate()
        .filter(|(_, shift)| **shift > threshold)
        .map(|(j, _)| j)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn whitening_undoes_the_noise_filter_after_demeaning() {
        let noise = Arma::new(vec![0.5], vec![0.3]).unwrap();
        let innovations: Vec<f64> = (0..50).map(|k| ((k * 7 % 11) as f64) - 5.0).collect();
        let ds = noise.filter(&innovations);
        let residual = whitened_residual(&ds, &noise, 5).unwrap();
        assert_eq!(residual.len(), 45);
        // Demeaning ds shifts the residual by a decaying transient of the mean
        // through H⁻¹; recompute it exactly on the centred series.
        let centred = signal::demeaned(&ds).unwrap();
        let expected = noise.inverse_filter(&centred).unwrap();
        for (got, want) in residual.iter().zip(&expected[5..]) {
            assert_abs_diff_eq!(*got, *want, epsilon = 1e-12);
        }
    }

    #[test]
    fn zero_residual_is_refused_not_divided() {
        let err = residual_variance(&[0.0; 10], "data ds_1").unwrap_err();
        assert!(matches!(err, DecussationError::DegenerateResidual { .. }));
        assert!(err.to_string().contains("data ds_1"));
    }

    #[test]
    fn rows_below_and_columns_above_their_thresholds() {
        assert_eq!(abnormal_rows(&[1.0, 0.94, 0.95, 0.5], 0.95), vec![1, 3]);
        let caid = vec![vec![0.5, 0.2, 0.0], vec![-0.3, 0.1, 0.4]];
        let base = vec![vec![0.45, 0.2, 0.0], vec![-0.3, -0.1, 0.2]];
        let shifts = column_shifts(&caid, &base);
        assert_abs_diff_eq!(shifts[0], 0.05, epsilon = 1e-12);
        assert_abs_diff_eq!(shifts[1], 0.2, epsilon = 1e-12);
        assert_abs_diff_eq!(shifts[2], 0.2, epsilon = 1e-12);
        assert_eq!(abnormal_columns(&shifts, 0.1), vec![1, 2]);
    }
}
