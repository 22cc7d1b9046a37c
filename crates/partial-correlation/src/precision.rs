//! Partial correlations of one target with every regressor given the others, from
//! one Householder QR.
//!
//! With the centred columns `[U | x] = Q R` (`U` the `k` regressors, `x` the target
//! last, `R` upper triangular `(k+1) × (k+1)`), the precision matrix of the set is
//! `P = (RᵀR)⁻¹ = R⁻¹ R⁻ᵀ`, and the partial correlation of `x` and `u_j` given every
//! other column is `−P_xj / √(P_xx P_jj)`. Row `x` of the triangular `R⁻¹` holds
//! only `1/R_xx`, so `P_xj = R⁻¹_jx / R_xx`, `P_xx = 1/R_xx²` and
//! `r_j = −sign(R_xx) · R⁻¹_jx / ‖R⁻¹_{j, j…k}‖`:
//! every `j` from one `O(N k²)` factorization and one `O(k³)` triangular inverse,
//! where a residual basis of the other `k − 1` regressors per `j` costs `O(N k³)`.
//! Centring the columns is the constant among the controls.
//!
//! The rank test is the one of `causality`'s nested QR: `|R_ll| / ‖u_l‖`, the part
//! of column `l` not explained by the columns before it, at or below
//! [`RANK_TOLERANCE`] makes the set degenerate, named by that column (the first
//! that is, numerically, a combination of the earlier ones). The target gets the
//! same test: when the regressors together explain it exactly (data without
//! noise), `R⁻¹` does not exist and the set is refused naming the target, where
//! a basis of the others per `j` would have given `±1` for some `j`.

use causality::RANK_TOLERANCE;
use faer::Mat;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::qr::no_pivoting::factor::{
    qr_in_place, qr_in_place_scratch, recommended_block_size,
};

use crate::error::PartialCorrelationError;

/// Mean-centred copy.
pub(crate) fn centred(x: &[f64]) -> Vec<f64> {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    x.iter().map(|v| v - mean).collect()
}

/// The `R` factor of the centred `columns` (every slice one length `n ≥` the
/// column count), after the rank test of the module documentation on the first
/// `tested` columns; `names[c]` names column `c` in the error. Also returns the
/// columns' centred norms.
fn centred_factor(
    columns: &[&[f64]],
    names: &[&str],
    tested: usize,
) -> Result<(Mat<f64>, Vec<f64>), PartialCorrelationError> {
    let rows = columns.first().map_or(0, |c| c.len());
    let width = columns.len();
    let mut stacked = Mat::<f64>::zeros(rows, width);
    let mut norms = Vec::with_capacity(width);
    for (c, column) in columns.iter().enumerate() {
        let dest = stacked
            .col_mut(c)
            .try_as_col_major_mut()
            .expect("a faer column is contiguous")
            .as_slice_mut();
        dest.copy_from_slice(&centred(column));
        norms.push(dest.iter().map(|v| v * v).sum::<f64>().sqrt());
    }
    let block_size = recommended_block_size::<f64>(rows, width);
    let mut householder = Mat::<f64>::zeros(block_size, width);
    let mut scratch = MemBuffer::new(qr_in_place_scratch::<f64>(
        rows,
        width,
        block_size,
        faer::Par::Seq,
        Default::default(),
    ));
    qr_in_place(
        stacked.as_mut(),
        householder.as_mut(),
        faer::Par::Seq,
        MemStack::new(&mut scratch),
        Default::default(),
    );
    let r = Mat::from_fn(
        width,
        width,
        |i, j| if i <= j { stacked[(i, j)] } else { 0.0 },
    );
    for (c, norm) in norms.iter().enumerate().take(tested) {
        check_rest(r[(c, c)].abs(), *norm, names[c])?;
    }
    Ok((r, norms))
}

/// `Err` naming the column when its `rest`, the norm of its part not explained
/// by the columns before it, is at or below [`RANK_TOLERANCE`] of its `norm`.
fn check_rest(rest: f64, norm: f64, name: &str) -> Result<(), PartialCorrelationError> {
    let ratio = rest / norm;
    // A zero column gives 0/0 = NaN, which must fail too.
    if ratio.is_nan() || ratio <= RANK_TOLERANCE {
        Err(PartialCorrelationError::Degenerate {
            what: name.to_owned(),
        })
    } else {
        Ok(())
    }
}

/// `R⁻¹` of an upper-triangular `R` with a non-zero diagonal, by back substitution
/// one column at a time.
fn upper_inverse(r: &Mat<f64>) -> Mat<f64> {
    let m = r.nrows();
    let mut inverse = Mat::<f64>::zeros(m, m);
    for col in 0..m {
        inverse[(col, col)] = 1.0 / r[(col, col)];
        for row in (0..col).rev() {
            let sum: f64 = (row + 1..=col)
                .map(|k| r[(row, k)] * inverse[(k, col)])
                .sum();
            inverse[(row, col)] = -sum / r[(row, row)];
        }
    }
    inverse
}

/// The partial correlation of `target` with each of `regressors` given all the
/// other regressors and a constant (the module documentation's formula), in the
/// regressors' order. Every slice has one length, above `regressors.len() + 1`;
/// `names` names the regressors and then the target in errors.
pub(crate) fn each_given_the_others(
    target: &[f64],
    regressors: &[&[f64]],
    names: &[&str],
) -> Result<Vec<f64>, PartialCorrelationError> {
    let k = regressors.len();
    let mut columns: Vec<&[f64]> = regressors.to_vec();
    columns.push(target);
    let (r, _) = centred_factor(&columns, names, k + 1)?;
    let inverse = upper_inverse(&r);
    let sign = inverse[(k, k)].signum();
    Ok((0..k)
        .map(|j| {
            let row_norm = (j..=k)
                .map(|c| inverse[(j, c)] * inverse[(j, c)])
                .sum::<f64>()
                .sqrt();
            (-sign * inverse[(j, k)] / row_norm).clamp(-1.0, 1.0)
        })
        .collect())
}

/// The partial correlation of `x` and `y` given `controls` and a constant: from
/// the `R` of the centred `[controls | y | x]`, the residuals of `y` and `x` on the
/// controls are `R_yy q_y` and `R_yx q_y + R_xx q_x`, so
/// `r = sign(R_yy) R_yx / √(R_yx² + R_xx²)`. `names` names the controls, `y`, `x`.
pub(crate) fn given(
    x: &[f64],
    y: &[f64],
    controls: &[&[f64]],
    names: &[&str],
) -> Result<f64, PartialCorrelationError> {
    let k = controls.len();
    let mut columns: Vec<&[f64]> = controls.to_vec();
    columns.push(y);
    columns.push(x);
    let (r, norms) = centred_factor(&columns, names, k + 1)?;
    let (ryy, ryx, rxx) = (r[(k, k)], r[(k, k + 1)], r[(k + 1, k + 1)]);
    // x's part not explained by the controls (y may explain the rest: r = ±1).
    check_rest(ryx.hypot(rxx), norms[k + 1], names[k + 1])?;
    Ok((ryy.signum() * ryx / ryx.hypot(rxx)).clamp(-1.0, 1.0))
}

#[cfg(test)]
mod tests;
