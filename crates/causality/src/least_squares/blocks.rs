//! Every block of a design's columns tested given all the other columns, from one
//! factor: the joint Granger rule's `RSS_{−j} − RSS` for every input `j`.
//!
//! With `[X | x] = Q R` (`p` regressors) and `c = R_{0..p, p}`, the model without
//! the columns `J` leaves `RSS + min_β ‖c − R_{0..p, −J} β‖²` (as in
//! [`NestedFactor::explained_beyond`]). The columns `J` of `R⁻ᵀ` are orthogonal to
//! every other column of `R` (`R⁻¹ R = I`), so they span the complement of those
//! columns, and the minimum is `‖Q_Jᵀ c‖²` with `Q_J` an orthonormal basis of
//! `(R⁻ᵀ)_{·,J}`: a sum of squares, the number the factor with block `J` last gives
//! as the squares of its last entries of `c`, without factoring that design.
//!
//! The same thin Householder QR `(R⁻ᵀ)_{·,J} P = Q_J U` (`P` reverses the block's
//! columns) gives that factor's pivots on the block: `(XᵀX)⁻¹_{JJ} = P UᵀU P`, its
//! inverse is the Schur complement `R'ᵀ_J R'_J` of the other columns, so
//! `R'_J = P U⁻ᵀ P` and `R'_kk = 1/|U_{n−1−k, n−1−k}|`, the distance of the block's
//! column `k` from every other column and the block's columns before it. Each block
//! therefore passes the same rank ([`RANK_TOLERANCE`]) and Gram pivot
//! ([`GRAM_PIVOT_TOLERANCE`]) tests as its own factor would: the columns of the
//! other blocks have at least the pivots they have in the one factor.
//!
//! Cost: one factor, one triangular inverse (`p³/3` flops) and per block a QR of
//! `(p − J₀) × (n + 1)` (`≈ n p²` for all blocks), where a factor per block costs
//! `n_u` factors (`n_u p³/3` and `n_u` Gram matrices of `p²` entries).

use faer::linalg::triangular_inverse::invert_upper_triangular;
use faer::{Mat, Par};
use std::ops::Range;

use super::factor::{NestedFactor, RANK_TOLERANCE};
use crate::error::CausalityError;
use crate::gram::{GRAM_PIVOT_TOLERANCE, LaggedSums};
use crate::sample::{Column, Design};
use crate::settings::Solver;

/// One factor of `[X | x]` and what each block of columns explains given all the
/// other columns (see the module documentation).
pub(crate) struct BlocksLeftOut {
    factor: NestedFactor,
    /// `R⁻¹` of the regressors, `p × p` upper triangular.
    inverse: Mat<f64>,
    /// `RSS_{−J} − RSS` of each block.
    explained: Vec<f64>,
    /// `(column, R'_kk/‖X_k‖)` of every block's columns with the block last, in
    /// block order, each block's columns in order.
    pivot_ratios: Vec<(usize, f64)>,
}

/// The factor of `[columns | target]` and every block of `blocks` (ranges of
/// `columns`) left out: with [`Solver::Gram`] from `sums` when they cover every
/// column and every pivot ratio (the one factor's and each block's when last) is at
/// least [`GRAM_PIVOT_TOLERANCE`]; otherwise (and with [`Solver::Qr`]) from
/// [`NestedFactor::new`], which reports rank deficiency and exact fits, and a block
/// column whose ratio when last is at or below [`RANK_TOLERANCE`] is reported as
/// rank deficient too — the first in block order, as the factor with that block
/// last would.
#[allow(clippy::too_many_arguments)]
pub(crate) fn leave_each_block_out(
    solver: Solver,
    sums: Option<&LaggedSums<'_>>,
    columns: &[Column<'_>],
    target: Column<'_>,
    design: &Design,
    model: &str,
    column_name: &dyn Fn(usize) -> String,
    blocks: &[Range<usize>],
) -> Result<BlocksLeftOut, CausalityError> {
    if let (Solver::Gram, Some(sums)) = (solver, sums)
        && let Some(factor) = NestedFactor::from_lagged_sums(sums, columns, target, design)
    {
        let left_out = BlocksLeftOut::new(factor, blocks);
        if left_out
            .first_failing(|ratio| ratio >= GRAM_PIVOT_TOLERANCE)
            .is_none()
        {
            return Ok(left_out);
        }
    }
    let factor = NestedFactor::new(columns, target, design, model, column_name)?;
    let left_out = BlocksLeftOut::new(factor, blocks);
    match left_out.first_failing(|ratio| ratio > RANK_TOLERANCE) {
        Some((column, ratio)) => Err(CausalityError::RankDeficient {
            model: model.to_owned(),
            column: column_name(column),
            ratio: if ratio.is_finite() { ratio } else { 0.0 },
        }),
        None => Ok(left_out),
    }
}

impl BlocksLeftOut {
    fn new(factor: NestedFactor, blocks: &[Range<usize>]) -> Self {
        let p = factor.regressors();
        let r = factor.r();
        let mut inverse = Mat::<f64>::zeros(p, p);
        invert_upper_triangular(inverse.as_mut(), r.as_ref().submatrix(0, 0, p, p), Par::Seq);
        let mut explained = Vec::with_capacity(blocks.len());
        let mut pivot_ratios = Vec::new();
        for block in blocks {
            let (start, n) = (block.start, block.len());
            let m = p - start;
            // Column-major m × (n + 1): the block's columns of R⁻ᵀ (rows J₀ … p − 1;
            // the rows above are zero) in reverse order, then c.
            let mut work = vec![0.0; m * (n + 1)];
            for (t, column) in work.chunks_exact_mut(m).enumerate() {
                for (row, value) in column.iter_mut().enumerate() {
                    *value = if t < n {
                        inverse[(block.end - 1 - t, start + row)]
                    } else {
                        r[(start + row, p)]
                    };
                }
            }
            let diagonal = householder_in_place(&mut work, m, n);
            explained.push(work[n * m..n * m + n].iter().map(|v| v * v).sum());
            for k in 0..n {
                let pivot = 1.0 / diagonal[n - 1 - k].abs();
                pivot_ratios.push((start + k, pivot / factor.norm(start + k)));
            }
        }
        Self {
            factor,
            inverse,
            explained,
            pivot_ratios,
        }
    }

    /// The first `(column, ratio)` whose ratio is not finite or fails `passes`.
    fn first_failing(&self, passes: impl Fn(f64) -> bool) -> Option<(usize, f64)> {
        self.pivot_ratios
            .iter()
            .copied()
            .find(|&(_, ratio)| !(ratio.is_finite() && passes(ratio)))
    }

    /// The factor of the whole design.
    pub(crate) fn factor(&self) -> &NestedFactor {
        &self.factor
    }

    /// `RSS_{−J} − RSS` of block `block` (an index into the `blocks` given).
    pub(crate) fn explained(&self, block: usize) -> f64 {
        self.explained[block]
    }

    /// `(XᵀX)⁻¹` on the columns `columns` of the whole design, row-major: the rows
    /// of `R⁻¹` times their transpose.
    pub(crate) fn unscaled_covariance(&self, columns: Range<usize>) -> Vec<f64> {
        let p = self.factor.regressors();
        let rows: Vec<Vec<f64>> = columns
            .clone()
            .map(|a| (0..p).map(|l| self.inverse[(a, l)]).collect())
            .collect();
        let k = columns.len();
        let mut covariance = vec![0.0; k * k];
        for a in 0..k {
            for b in a..k {
                // Row b of R⁻¹ is zero before column start + b.
                let from = columns.start + b;
                let value: f64 = rows[a][from..]
                    .iter()
                    .zip(&rows[b][from..])
                    .map(|(x, y)| x * y)
                    .sum();
                covariance[a * k + b] = value;
                covariance[b * k + a] = value;
            }
        }
        covariance
    }
}

/// Householder QR of the first `columns` columns of the column-major `work`
/// (`rows` × `columns + 1`, `rows ≥ columns`), the reflections applied to every
/// later column; returns the diagonal of the triangular factor.
fn householder_in_place(work: &mut [f64], rows: usize, columns: usize) -> Vec<f64> {
    let mut diagonal = vec![0.0; columns];
    for t in 0..columns {
        let (done, later) = work.split_at_mut((t + 1) * rows);
        let v = &mut done[t * rows + t..(t + 1) * rows];
        let norm = v.iter().map(|e| e * e).sum::<f64>().sqrt();
        if norm == 0.0 {
            continue;
        }
        // The sign that avoids cancellation in v₀ − α.
        let alpha = if v[0] > 0.0 { -norm } else { norm };
        v[0] -= alpha;
        let scale = 2.0 / v.iter().map(|e| e * e).sum::<f64>();
        for column in later.chunks_exact_mut(rows) {
            let w = &mut column[t..];
            let d = scale * v.iter().zip(w.iter()).map(|(a, b)| a * b).sum::<f64>();
            w.iter_mut()
                .zip(v.iter())
                .for_each(|(wi, vi)| *wi -= d * vi);
        }
        diagonal[t] = alpha;
    }
    diagonal
}

#[cfg(test)]
mod tests;
