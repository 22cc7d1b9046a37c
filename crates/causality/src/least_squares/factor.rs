//! Least squares for nested regressions: one Householder QR of `[X | x]` gives the
//! residual sum, the coefficients and the covariance of every column prefix of `X`.
//!
//! With `[X | x] = Q R`, `R` is `(p+1) × (p+1)` upper triangular; its last column
//! holds `c = Qᵀx` and `|R_pp|` is the residual norm of the full model. The model on
//! the first `k` columns has `RSS(k) = R_pp² + Σ_{i=k}^{p−1} c_i²` (a sum of squares,
//! so no cancellation), coefficients `R[..k, ..k]⁻¹ c[..k]` and
//! `(X_kᵀX_k)⁻¹ = R_k⁻¹ R_k⁻ᵀ`.
//!
//! The factorization is unpivoted, because pivoting would break the nesting; rank
//! is revealed column by column instead: `|R_kk|` is the distance of column `k`
//! from the span of the earlier ones, and a ratio `|R_kk| / ‖X_k‖` below
//! [`RANK_TOLERANCE`] is reported as a rank-deficient design naming that column.
//! The target gets the same test: a residual norm `|R_pp| / ‖x‖` at or below the
//! tolerance means the data are explained exactly (no noise), and every test
//! statistic would be a ratio of rounding errors, so it is refused.
//!
//! One algorithm (the blocked factorization and the prefix quantities read from
//! its `R`) that reads best whole.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::qr::no_pivoting::factor::{
    qr_in_place, qr_in_place_scratch, recommended_block_size,
};
use faer::{Mat, Par};
use std::ops::Range;

use super::{check_memory, within_memory_limit};
use crate::error::CausalityError;
use crate::gram::{LaggedSums, cholesky_factor};
use crate::sample::{Column, Design};
use crate::settings::Solver;

/// A regressor whose residual norm after projecting out the earlier columns is below
/// this fraction of its own norm makes the design rank-deficient. (Closed-loop
/// designs are ill-conditioned but far from this; `numpy.linalg.lstsq` cuts off at
/// about `N · ε ≈ 1e-12` of the largest singular value.)
pub const RANK_TOLERANCE: f64 = 1e-10;

/// Rows per block of the blocked (TSQR) factorization in [`NestedFactor::new`].
pub(super) const QR_BLOCK_ROWS: usize = 4096;

/// Splits `(segment, rows)` ranges into blocks of at most `size` rows, keeping each
/// piece's segment number.
pub(super) fn split_rows(
    rows: &[(usize, Range<usize>)],
    size: usize,
) -> Vec<Vec<(usize, Range<usize>)>> {
    let mut blocks = Vec::new();
    let mut current: Vec<(usize, Range<usize>)> = Vec::new();
    let mut filled = 0;
    for (segment, range) in rows {
        let mut start = range.start;
        while start < range.end {
            let take = (size - filled).min(range.end - start);
            current.push((*segment, start..start + take));
            filled += take;
            start += take;
            if filled == size {
                blocks.push(std::mem::take(&mut current));
                filled = 0;
            }
        }
    }
    if !current.is_empty() {
        blocks.push(current);
    }
    blocks
}

/// Refuses `model` when [`NestedFactor::new`] on `width` columns (target included)
/// and `effective_samples` rows would hold more than [`crate::MEMORY_LIMIT_BYTES`]
/// in its largest structure, the stacked block `[R; X_block]`.
pub(crate) fn check_qr_memory(
    model: &str,
    width: usize,
    effective_samples: usize,
) -> Result<(), CausalityError> {
    let block_rows = QR_BLOCK_ROWS.min(effective_samples);
    check_memory(
        model,
        &|| format!("a QR of {width} columns in blocks of {block_rows} rows"),
        width
            .checked_add(block_rows)
            .and_then(|height| height.checked_mul(width)),
    )
}

/// The `R` factor of `[X | x]`, from which every prefix model follows: of a
/// Householder QR ([`NestedFactor::new`]) or the Cholesky factor of the Gram matrix
/// ([`NestedFactor::from_lagged_sums`]), which is the same `R` up to the signs of its
/// rows (every use below is invariant to those signs).
#[derive(Clone, Debug)]
pub(crate) struct NestedFactor {
    /// `(p+1) × (p+1)` upper triangular.
    r: Mat<f64>,
    regressors: usize,
    /// `‖X_k‖` of every regressor: the pivot ratios' denominators.
    norms: Vec<f64>,
    effective_samples: usize,
    /// Which factorization produced `r`.
    solver: Solver,
}

/// The factor of `[columns | target]` by `solver`: with [`Solver::Gram`] from
/// `sums` when they cover every column and the pivots pass
/// [`crate::GRAM_PIVOT_TOLERANCE`], otherwise (and with [`Solver::Qr`]) by
/// [`NestedFactor::new`], which also reports rank deficiency and exact fits.
pub(crate) fn nested_factor(
    solver: Solver,
    sums: Option<&LaggedSums<'_>>,
    columns: &[Column<'_>],
    target: Column<'_>,
    design: &Design,
    model: &str,
    column_name: &dyn Fn(usize) -> String,
) -> Result<NestedFactor, CausalityError> {
    if let (Solver::Gram, Some(sums)) = (solver, sums)
        && let Some(factor) = NestedFactor::from_lagged_sums(sums, columns, target, design)
    {
        return Ok(factor);
    }
    NestedFactor::new(columns, target, design, model, column_name)
}

impl NestedFactor {
    /// The Cholesky factor of the Gram matrix of `[columns | target]` assembled
    /// from `sums` (see [`crate::gram`]); `None` when the sums do not cover a
    /// column, a pivot ratio is below [`crate::GRAM_PIVOT_TOLERANCE`], or the Gram
    /// matrix would be over [`crate::MEMORY_LIMIT_BYTES`] (then [`NestedFactor::new`]
    /// refuses the model by name).
    pub(crate) fn from_lagged_sums(
        sums: &LaggedSums<'_>,
        columns: &[Column<'_>],
        target: Column<'_>,
        design: &Design,
    ) -> Option<Self> {
        let width = columns.len() + 1;
        if !within_memory_limit(width.checked_mul(width)) {
            return None;
        }
        let gram = sums.gram(columns, target)?;
        let r = cholesky_factor(&gram, width)?;
        let norms = (0..columns.len())
            .map(|k| gram[k * width + k].sqrt())
            .collect();
        Some(Self {
            r,
            regressors: columns.len(),
            norms,
            effective_samples: design.effective_samples,
            solver: Solver::Gram,
        })
    }

    /// Which factorization produced this factor.
    pub(crate) fn solver(&self) -> Solver {
        self.solver
    }

    /// Factorizes `[columns | target]` over the estimation rows of `design`
    /// (stacked), with `N_eff > columns.len()` (callers check the sample count
    /// first); a factor or a block of rows over [`crate::MEMORY_LIMIT_BYTES`] is
    /// refused, naming `model`.
    pub(crate) fn new(
        columns: &[Column<'_>],
        target: Column<'_>,
        design: &Design,
        model: &str,
        column_name: &dyn Fn(usize) -> String,
    ) -> Result<Self, CausalityError> {
        let effective_samples = design.effective_samples;
        let regressors = columns.len();
        let width = regressors + 1;
        debug_assert!(effective_samples > regressors);
        check_qr_memory(model, width, effective_samples)?;
        // Row blocks of at most `QR_BLOCK_ROWS`: each block is stacked under the R of
        // the blocks before it and factorized again (a sequential TSQR). Householder
        // on `[R; X_block]` is as stable as on the whole design, keeps each step in
        // cache and never holds the whole N × p design in memory.
        let all: Vec<(usize, Range<usize>)> = design.rows.iter().cloned().enumerate().collect();
        let blocks = split_rows(&all, QR_BLOCK_ROWS);
        let mut squares = vec![0.0; width];
        let mut r = Mat::<f64>::zeros(width, width);
        let mut have_r = 0;
        let mut stacked = Mat::<f64>::zeros(0, 0);
        let mut householder = Mat::<f64>::zeros(0, 0);
        for block in &blocks {
            let rows: usize = block.iter().map(|(_, r)| r.len()).sum();
            let height = have_r + rows;
            if stacked.nrows() != height {
                stacked = Mat::<f64>::zeros(height, width);
            }
            for (c, column) in columns.iter().chain(std::iter::once(&target)).enumerate() {
                let dest = stacked
                    .col_mut(c)
                    .try_as_col_major_mut()
                    .expect("a faer column is contiguous")
                    .as_slice_mut();
                for (row, value) in dest[..have_r].iter_mut().enumerate() {
                    *value = if row <= c { r[(row, c)] } else { 0.0 };
                }
                column.fill_parts(block, &mut dest[have_r..]);
                squares[c] += dest[have_r..].iter().map(|v| v * v).sum::<f64>();
            }
            let block_size = recommended_block_size::<f64>(height, width);
            if householder.nrows() != block_size || householder.ncols() != width {
                householder = Mat::<f64>::zeros(block_size, width);
            }
            let mut scratch = MemBuffer::new(qr_in_place_scratch::<f64>(
                height,
                width,
                block_size,
                Par::Seq,
                Default::default(),
            ));
            qr_in_place(
                stacked.as_mut(),
                householder.as_mut(),
                Par::Seq,
                MemStack::new(&mut scratch),
                Default::default(),
            );
            have_r = width.min(height);
            for i in 0..width {
                for j in 0..width {
                    r[(i, j)] = if i <= j && i < height {
                        stacked[(i, j)]
                    } else {
                        0.0
                    };
                }
            }
        }
        let mut norms: Vec<f64> = squares.iter().map(|s| s.sqrt()).collect();
        let target_norm = norms.pop().unwrap_or(0.0);

        for (k, norm) in norms.iter().enumerate() {
            let ratio = r[(k, k)].abs() / norm;
            // A zero column gives 0/0 = NaN, which must fail too.
            if ratio.is_nan() || ratio <= RANK_TOLERANCE {
                return Err(CausalityError::RankDeficient {
                    model: model.to_owned(),
                    column: column_name(k),
                    ratio: if ratio.is_nan() { 0.0 } else { ratio },
                });
            }
        }
        let target_ratio = r[(regressors, regressors)].abs() / target_norm;
        if target_ratio.is_nan() || target_ratio <= RANK_TOLERANCE {
            return Err(CausalityError::ExactFit {
                model: model.to_owned(),
                ratio: if target_ratio.is_nan() {
                    0.0
                } else {
                    target_ratio
                },
            });
        }
        Ok(Self {
            r,
            regressors,
            norms,
            effective_samples,
            solver: Solver::Qr,
        })
    }

    /// `(p+1) × (p+1)` upper triangular `R` of `[X | x]`.
    pub(super) fn r(&self) -> &Mat<f64> {
        &self.r
    }

    /// `‖X_k‖`, the norm of regressor `k`.
    pub(super) fn norm(&self, k: usize) -> f64 {
        self.norms[k]
    }

    /// The number of regressors `p`.
    pub(super) fn regressors(&self) -> usize {
        self.regressors
    }

    /// `N_eff`, the number of estimation samples.
    pub(crate) fn effective_samples(&self) -> usize {
        self.effective_samples
    }

    /// Residual sum of squares of the model on the first `k` columns.
    pub(crate) fn rss(&self, k: usize) -> f64 {
        let p = self.regressors;
        let tail = self.r[(p, p)] * self.r[(p, p)];
        tail + (k..p).map(|i| self.r[(i, p)] * self.r[(i, p)]).sum::<f64>()
    }

    /// `RSS(from) − RSS(to)` for `from ≤ to`, what columns `from … to − 1` explain,
    /// as the sum of squares `Σ_{i=from}^{to−1} r_i²` of the factor's last column:
    /// no difference of two large residual sums.
    pub(crate) fn explained(&self, from: usize, to: usize) -> f64 {
        let p = self.regressors;
        (from..to).map(|i| self.r[(i, p)] * self.r[(i, p)]).sum()
    }

    /// `RSS(keep) − RSS(k)`: what the first `k` columns explain beyond the columns
    /// `keep` (ascending, a subset of `0 … k − 1`), from this factor alone. With
    /// `[X | x] = Q R` and `c` the last column of `R`, the model on `keep` leaves
    /// `RSS(k) + min_β ‖c_{0..k} − R_{0..k, keep} β‖²` (column `j` of `R` is zero
    /// below row `j`), and that minimum is the sum of squares of the residual of a
    /// small Householder QR of `[R_{0..k, keep} | c_{0..k}]`: the F numerator of a
    /// restricted model that is not a prefix, without subtracting two residual
    /// sums (which cancels: each sum's ~1e-12 error grows by `N_eff/m`).
    pub(crate) fn explained_beyond(&self, k: usize, keep: &[usize]) -> f64 {
        let p = self.regressors;
        let mut columns: Vec<Vec<f64>> = keep
            .iter()
            .map(|&j| {
                (0..k)
                    .map(|i| if i <= j { self.r[(i, j)] } else { 0.0 })
                    .collect()
            })
            .collect();
        let mut target: Vec<f64> = (0..k).map(|i| self.r[(i, p)]).collect();
        for col in 0..keep.len() {
            let mut v: Vec<f64> = columns[col][col..].to_vec();
            let norm = v.iter().map(|e| e * e).sum::<f64>().sqrt();
            if norm == 0.0 {
                continue;
            }
            v[0] += if v[0] > 0.0 { norm } else { -norm };
            let scale = 2.0 / v.iter().map(|e| e * e).sum::<f64>();
            let reflect = |w: &mut [f64]| {
                let d = scale * v.iter().zip(w.iter()).map(|(a, b)| a * b).sum::<f64>();
                w.iter_mut().zip(&v).for_each(|(wi, vi)| *wi -= d * vi);
            };
            for later in &mut columns[col..] {
                reflect(&mut later[col..]);
            }
            reflect(&mut target[col..]);
        }
        target[keep.len()..].iter().map(|e| e * e).sum()
    }

    /// Least-squares coefficients of the model on the first `k` columns.
    pub(crate) fn coefficients(&self, k: usize) -> Vec<f64> {
        let p = self.regressors;
        let mut beta = vec![0.0; k];
        for i in (0..k).rev() {
            let known: f64 = (i + 1..k).map(|j| self.r[(i, j)] * beta[j]).sum();
            beta[i] = (self.r[(i, p)] - known) / self.r[(i, i)];
        }
        beta
    }

    /// `(X_kᵀ X_k)⁻¹` of the first `k` columns, `k × k` row-major.
    pub(crate) fn unscaled_covariance(&self, k: usize) -> Vec<f64> {
        // R_k⁻¹ column by column (upper triangular), then R_k⁻¹ R_k⁻ᵀ.
        let mut inverse = vec![0.0; k * k];
        for col in 0..k {
            inverse[col * k + col] = 1.0 / self.r[(col, col)];
            for i in (0..col).rev() {
                let sum: f64 = (i + 1..=col)
                    .map(|j| self.r[(i, j)] * inverse[j * k + col])
                    .sum();
                inverse[i * k + col] = -sum / self.r[(i, i)];
            }
        }
        let mut covariance = vec![0.0; k * k];
        for a in 0..k {
            for b in a..k {
                let value: f64 = (b..k)
                    .map(|j| inverse[a * k + j] * inverse[b * k + j])
                    .sum();
                covariance[a * k + b] = value;
                covariance[b * k + a] = value;
            }
        }
        covariance
    }
}
