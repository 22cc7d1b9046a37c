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

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::qr::no_pivoting::factor::{
    qr_in_place, qr_in_place_scratch, recommended_block_size,
};
use faer::{Mat, Par};
use std::ops::Range;

use crate::error::CausalityError;
use crate::gram::{LaggedSums, cholesky_factor};
use crate::sample::{Column, Design, MeanHandling, Segments, demeaned_by_segment, intercept_label};
use crate::settings::Solver;

/// A regressor whose residual norm after projecting out the earlier columns is below
/// this fraction of its own norm makes the design rank-deficient. (Closed-loop
/// designs are ill-conditioned but far from this; `numpy.linalg.lstsq` cuts off at
/// about `N · ε ≈ 1e-12` of the largest singular value.)
pub const RANK_TOLERANCE: f64 = 1e-10;

/// Rows per block of the blocked (TSQR) factorization in [`NestedFactor::new`].
const QR_BLOCK_ROWS: usize = 4096;

/// Splits `(segment, rows)` ranges into blocks of at most `size` rows, keeping each
/// piece's segment number.
fn split_rows(rows: &[(usize, Range<usize>)], size: usize) -> Vec<Vec<(usize, Range<usize>)>> {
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

/// The SPEC §4 rule for a long enough window: `N_eff ≥ 10 ×` regressors.
pub const SAMPLES_PER_REGRESSOR: usize = 10;

/// The `R` factor of `[X | x]`, from which every prefix model follows: of a
/// Householder QR ([`NestedFactor::new`]) or the Cholesky factor of the Gram matrix
/// ([`NestedFactor::from_lagged_sums`]), which is the same `R` up to the signs of its
/// rows (every use below is invariant to those signs).
#[derive(Clone, Debug)]
pub(crate) struct NestedFactor {
    /// `(p+1) × (p+1)` upper triangular.
    r: Mat<f64>,
    regressors: usize,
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
    /// column or a pivot ratio is below [`crate::GRAM_PIVOT_TOLERANCE`].
    pub(crate) fn from_lagged_sums(
        sums: &LaggedSums<'_>,
        columns: &[Column<'_>],
        target: Column<'_>,
        design: &Design,
    ) -> Option<Self> {
        let width = columns.len() + 1;
        let gram = sums.gram(columns, target)?;
        let r = cholesky_factor(&gram, width)?;
        Some(Self {
            r,
            regressors: columns.len(),
            effective_samples: design.effective_samples,
            solver: Solver::Gram,
        })
    }

    /// Which factorization produced this factor.
    pub(crate) fn solver(&self) -> Solver {
        self.solver
    }

    /// Factorizes `[columns | target]` over the estimation rows of `design`
    /// (stacked), with `N_eff > columns.len()` (callers check the sample count first).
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
            effective_samples,
            solver: Solver::Qr,
        })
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

/// What [`fit_ar`] fits: AR(`order`) on the estimation sample `t = L … N−1`,
/// `L = largest_lag` (the largest lag of every model compared with this one, so
/// that all are fitted on the same samples; `L = order` uses every sample it can).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ArSpec {
    /// The order `n`, at least 1.
    pub order: usize,
    /// `L ≥ n`: the estimation sample starts at `t = L`.
    pub largest_lag: usize,
}

/// The input lags `z(t−first) … z(t−first−count+1)` of an ARX model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct InputLags {
    /// The first (smallest) lag, e.g. `s = d + 1`, or 1.
    pub first: usize,
    /// How many consecutive lags, at least 1.
    pub count: usize,
}

impl InputLags {
    /// The largest lag, `first + count − 1`.
    pub fn last(&self) -> usize {
        self.first.saturating_add(self.count).saturating_sub(1)
    }
}

/// What [`fit_arx`] fits: ARX(`order`) with `input_lags` on `t = L … N−1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ArxSpec {
    /// The AR order `n`: the target's own lags `1 … n`.
    pub order: usize,
    /// The input's lags.
    pub input_lags: InputLags,
    /// `L ≥ max(n, last input lag)`: the estimation sample starts at `t = L`.
    pub largest_lag: usize,
}

/// A least-squares AR fit `x(t) = Σ_{k=1}^{n} α_k x(t−k) + ε(t)` of a series
/// demeaned over its estimation sample (no intercept column; the baseline fits of
/// the diagnosis also carry one intercept `c` per segment under
/// [`MeanHandling::Intercept`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ArFit {
    /// `α_1 … α_n`.
    pub coefficients: Vec<f64>,
    /// The AR block of `σ̂² (XᵀX)⁻¹`, `n × n` row-major, with
    /// `σ̂² = RSS/(N_eff − c − n)`, `c` the intercepts of the design (0 for
    /// [`fit_ar`]).
    pub covariance: Vec<f64>,
    /// `σ² = RSS/N_eff`.
    pub residual_variance: f64,
    /// `N_eff = N − L`.
    pub effective_samples: usize,
}

impl ArFit {
    /// Standard errors `√C_kk` of the coefficients.
    pub fn standard_errors(&self) -> Vec<f64> {
        diagonal_sqrt(&self.covariance, self.coefficients.len())
    }

    /// `C_kl`, the covariance of `α̂_{k+1}` and `α̂_{l+1}` (0-based `k`, `l`);
    /// `None` outside the `n × n` matrix.
    pub fn covariance_at(&self, k: usize, l: usize) -> Option<f64> {
        entry(&self.covariance, self.coefficients.len(), k, l)
    }
}

/// A least-squares ARX fit
/// `x(t) = Σ_{k=1}^{n} α_k x(t−k) + Σ_{l=0}^{m−1} β_l z(t−s−l) + ε(t)` (no intercept).
#[derive(Clone, Debug, PartialEq)]
pub struct ArxFit {
    /// `α_1 … α_n`.
    pub ar_coefficients: Vec<f64>,
    /// `β_0 … β_{m−1}`, the coefficients of `z(t−s) … z(t−s−m+1)`.
    pub input_coefficients: Vec<f64>,
    /// `σ̂² (XᵀX)⁻¹`, `(n+m) × (n+m)` row-major, AR coefficients first, with
    /// `σ̂² = RSS/(N_eff − n − m)`.
    pub covariance: Vec<f64>,
    /// `σ² = RSS/N_eff`.
    pub residual_variance: f64,
    /// `N_eff = N − L`.
    pub effective_samples: usize,
}

impl ArxFit {
    /// Standard errors `√C_kk`, AR coefficients first.
    pub fn standard_errors(&self) -> Vec<f64> {
        diagonal_sqrt(
            &self.covariance,
            self.ar_coefficients.len() + self.input_coefficients.len(),
        )
    }

    /// `C_kl` of the stacked coefficients (AR first, then input; 0-based); `None`
    /// outside the `(n+m) × (n+m)` matrix.
    pub fn covariance_at(&self, k: usize, l: usize) -> Option<f64> {
        let size = self.ar_coefficients.len() + self.input_coefficients.len();
        entry(&self.covariance, size, k, l)
    }
}

fn entry(matrix: &[f64], size: usize, k: usize, l: usize) -> Option<f64> {
    (k < size && l < size).then(|| matrix[k * size + l])
}

fn diagonal_sqrt(matrix: &[f64], size: usize) -> Vec<f64> {
    (0..size).map(|k| matrix[k * size + k].sqrt()).collect()
}

/// AR least-squares fit of `series` (demeaned inside, no intercept) as `spec`
/// says; requires `L ≥ n` and `N − L ≥ 10 n`. Errors call the series `series`.
///
/// ```
/// use causality::{ArSpec, fit_ar};
/// // x(t) = 0.5 x(t−1) + e(t), e from a linear congruential generator.
/// let mut state = 1_u64;
/// let mut draw = move || {
///     state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
///     (state >> 11) as f64 / (1_u64 << 53) as f64 - 0.5
/// };
/// let mut x = vec![0.0; 2000];
/// for t in 1..2000 {
///     x[t] = 0.5 * x[t - 1] + draw();
/// }
/// let fit = fit_ar(&x, &ArSpec { order: 1, largest_lag: 1 })?;
/// assert_eq!(fit.effective_samples, 1999);
/// // The standard error is √((1 − 0.25)/1999) ≈ 0.019.
/// assert!((fit.coefficients[0] - 0.5).abs() < 0.08);
/// assert!((fit.standard_errors()[0] - 0.019).abs() < 0.002);
/// # Ok::<(), causality::CausalityError>(())
/// ```
pub fn fit_ar(series: &[f64], spec: &ArSpec) -> Result<ArFit, CausalityError> {
    fit_ar_segments(
        series,
        "series",
        spec,
        &Segments::whole(series.len()),
        MeanHandling::Demean,
    )
}

/// [`fit_ar`] of the series `name` on the estimation rows of `segments` with the
/// given mean handling.
pub(crate) fn fit_ar_segments(
    series: &[f64],
    name: &str,
    spec: &ArSpec,
    segments: &Segments,
    mean: MeanHandling,
) -> Result<ArFit, CausalityError> {
    let ArSpec {
        order,
        largest_lag: start,
    } = *spec;
    if order == 0 {
        return Err(CausalityError::InvalidSetting {
            field: "order",
            value: "0".to_owned(),
            expected: "at least 1",
        });
    }
    check_start(start, order)?;
    if series.len() != segments.series_len() {
        return Err(CausalityError::Dimension {
            what: format!("{name} (samples, against the segments' series)"),
            got: series.len(),
            expected: segments.series_len(),
        });
    }
    let model = format!("AR({order}) of {name}");
    let design = Design::new(segments, start, mean);
    check_design(&model, order, segments, start, &design)?;
    let x = demeaned_by_segment(series, segments, name)?;
    let c = design.intercepts;
    let mut columns: Vec<Column<'_>> = (0..c).map(Column::Intercept).collect();
    columns.extend((1..=order).map(|lag| Column::Lag { series: &x, lag }));
    let qr = NestedFactor::new(
        &columns,
        Column::Lag { series: &x, lag: 0 },
        &design,
        &model,
        &|k| column_label(k, c, &|lag| format!("{name}(t−{lag})")),
    )?;
    let k = c + order;
    let n_eff = qr.effective_samples();
    let rss = qr.rss(k);
    let scale = rss / (n_eff - k) as f64;
    let positions: Vec<usize> = (c..k).collect();
    Ok(ArFit {
        coefficients: qr.coefficients(k)[c..].to_vec(),
        covariance: scaled(sub_block(&qr.unscaled_covariance(k), k, &positions), scale),
        residual_variance: rss / n_eff as f64,
        effective_samples: n_eff,
    })
}

/// The name of design column `k` when `intercepts` indicator columns come first and
/// the rest are lags `1, 2, …` named by `lag_name`.
pub(crate) fn column_label(
    k: usize,
    intercepts: usize,
    lag_name: &dyn Fn(usize) -> String,
) -> String {
    if k < intercepts {
        intercept_label(k)
    } else {
        lag_name(k - intercepts + 1)
    }
}

/// The rows and columns `positions` of a `k × k` row-major matrix.
pub(crate) fn sub_block(matrix: &[f64], k: usize, positions: &[usize]) -> Vec<f64> {
    let n = positions.len();
    (0..n * n)
        .map(|e| matrix[positions[e / n] * k + positions[e % n]])
        .collect()
}

/// ARX least-squares fit of `target` on its own lags `1 … n` and the input's
/// `spec.input_lags`, both series demeaned inside, on `t = L … N−1`. A separate
/// fit of one model; [`crate::order_sweep`] gives every order from one
/// factorization.
pub fn fit_arx(target: &[f64], input: &[f64], spec: &ArxSpec) -> Result<ArxFit, CausalityError> {
    let ArxSpec {
        order,
        input_lags:
            InputLags {
                first: first_input_lag,
                count: input_lags,
            },
        largest_lag: start,
    } = *spec;
    if input_lags == 0 {
        return Err(CausalityError::InvalidSetting {
            field: "input_lags.count",
            value: "0".to_owned(),
            expected: "at least 1",
        });
    }
    signal::check_same_length(target, "target", input, "input")?;
    check_start(start, order.max(spec.input_lags.last()))?;
    let regressors = order.saturating_add(input_lags);
    check_samples("the ARX model", regressors, target.len(), start)?;
    let x = prepared(target, "target")?;
    let z = prepared(input, "input")?;
    let mut columns: Vec<Column<'_>> = (1..=order)
        .map(|lag| Column::Lag { series: &x, lag })
        .collect();
    columns.extend(
        (first_input_lag..first_input_lag + input_lags).map(|lag| Column::Lag { series: &z, lag }),
    );
    let design = Design::new(&Segments::whole(target.len()), start, MeanHandling::Demean);
    let qr = NestedFactor::new(
        &columns,
        Column::Lag { series: &x, lag: 0 },
        &design,
        "the ARX model",
        &|k| {
            if k < order {
                format!("x(t−{})", k + 1)
            } else {
                format!("z(t−{})", first_input_lag + k - order)
            }
        },
    )?;
    let n_eff = qr.effective_samples();
    let rss = qr.rss(regressors);
    let scale = rss / (n_eff - regressors) as f64;
    let mut coefficients = qr.coefficients(regressors);
    let input_coefficients = coefficients.split_off(order);
    Ok(ArxFit {
        ar_coefficients: coefficients,
        input_coefficients,
        covariance: scaled(qr.unscaled_covariance(regressors), scale),
        residual_variance: rss / n_eff as f64,
        effective_samples: n_eff,
    })
}

pub(crate) fn scaled(mut values: Vec<f64>, factor: f64) -> Vec<f64> {
    values.iter_mut().for_each(|v| *v *= factor);
    values
}

/// `L ≥` the longest lag of the model.
pub(crate) fn check_start(start: usize, max_lag: usize) -> Result<(), CausalityError> {
    if start < max_lag {
        Err(CausalityError::StartBeforeLag { start, max_lag })
    } else {
        Ok(())
    }
}

/// SPEC §4: `N_eff = N − L ≥ 10 × regressors` (`start` = `L`).
pub(crate) fn check_samples(
    model: &str,
    regressors: usize,
    samples: usize,
    start: usize,
) -> Result<(), CausalityError> {
    let needed_effective = SAMPLES_PER_REGRESSOR.saturating_mul(regressors);
    let needed_samples = start.saturating_add(needed_effective);
    if samples < needed_samples {
        Err(CausalityError::TooFewSamples {
            model: model.to_owned(),
            regressors,
            samples,
            start,
            needed_effective,
            needed_samples,
        })
    } else {
        Ok(())
    }
}

/// The sample-count rule on the estimation rows of `design`: `N_eff ≥ 10 ×` the
/// lag regressors (intercepts not counted), and at least one residual degree of
/// freedom beyond the regressors and intercepts. One whole segment reports
/// [`CausalityError::TooFewSamples`] (in samples), several
/// [`CausalityError::TooFewRows`] (in estimation rows).
pub(crate) fn check_design(
    model: &str,
    regressors: usize,
    segments: &Segments,
    start: usize,
    design: &Design,
) -> Result<(), CausalityError> {
    let whole = segments.ranges().len() == 1 && segments.ranges()[0] == (0..segments.series_len());
    if whole {
        check_samples(model, regressors, segments.series_len(), start)?;
    }
    let needed = SAMPLES_PER_REGRESSOR.saturating_mul(regressors).max(
        regressors
            .saturating_add(design.intercepts)
            .saturating_add(1),
    );
    if design.effective_samples < needed {
        return Err(CausalityError::TooFewRows {
            model: model.to_owned(),
            regressors,
            rows: design.effective_samples,
            needed,
            segments: design.rows.len(),
            largest_lag: start,
        });
    }
    Ok(())
}

/// Checks that `series` is finite and not constant ([`signal::check_varying`], the
/// rule every crate shares), and demeans it.
pub(crate) fn prepared(series: &[f64], name: &str) -> Result<Vec<f64>, CausalityError> {
    signal::check_varying(series, name).map_err(|error| match error {
        signal::SignalError::Constant { what } => CausalityError::ConstantSeries { series: what },
        other => CausalityError::Signal(other),
    })?;
    let x = signal::demeaned(series)?;
    // Regressions square the data; an overflow there would surface as a misleading
    // rank deficiency or a NaN statistic, so refuse it by name here.
    if !x.iter().map(|v| v * v).sum::<f64>().is_finite() {
        return Err(CausalityError::Overflow {
            series: name.to_owned(),
            largest: series.iter().fold(0.0, |m: f64, v| m.max(v.abs())),
        });
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use test_support::normal_equations;

    /// The QR of plain columns over all their rows.
    fn whole_factor(
        columns: &[&[f64]],
        target: &[f64],
        name: &dyn Fn(usize) -> String,
    ) -> Result<NestedFactor, CausalityError> {
        let design = Design::new(&Segments::whole(target.len()), 0, MeanHandling::Demean);
        let columns: Vec<Column<'_>> = columns
            .iter()
            .map(|c| Column::Lag { series: c, lag: 0 })
            .collect();
        NestedFactor::new(
            &columns,
            Column::Lag {
                series: target,
                lag: 0,
            },
            &design,
            "test",
            name,
        )
    }

    #[test]
    fn prefixes_match_normal_equations() {
        let n = 200;
        let columns_owned: Vec<Vec<f64>> = (0..4)
            .map(|c| {
                (0..n)
                    .map(|t| ((t * (c + 3)) as f64 * 0.37).sin() + 0.1 * c as f64)
                    .collect()
            })
            .collect();
        let target: Vec<f64> = (0..n).map(|t| (t as f64 * 0.11).cos()).collect();
        let columns: Vec<&[f64]> = columns_owned.iter().map(Vec::as_slice).collect();
        let qr = whole_factor(&columns, &target, &|k| k.to_string()).unwrap();
        for k in 1..=4 {
            let (beta, rss) = normal_equations(&columns[..k], &target);
            assert_relative_eq!(qr.rss(k), rss, max_relative = 1e-10);
            for (a, b) in qr.coefficients(k).iter().zip(&beta) {
                assert_relative_eq!(a, b, max_relative = 1e-9);
            }
        }
        let total: f64 = target.iter().map(|v| v * v).sum();
        assert_relative_eq!(qr.rss(0), total, max_relative = 1e-12);
    }

    /// Several row blocks (the TSQR path), pieces of two segments in one block.
    #[test]
    fn blocked_factorization_matches_normal_equations() {
        let n = 3 * QR_BLOCK_ROWS + 123;
        let columns_owned: Vec<Vec<f64>> = (0..3)
            .map(|c| {
                (0..n)
                    .map(|t| ((t * (c + 2)) as f64 * 0.013).sin() + 0.05 * c as f64)
                    .collect()
            })
            .collect();
        let target: Vec<f64> = (0..n).map(|t| (t as f64 * 0.007).cos()).collect();
        let columns: Vec<&[f64]> = columns_owned.iter().map(Vec::as_slice).collect();
        let qr = whole_factor(&columns, &target, &|k| k.to_string()).unwrap();
        assert!(split_rows(&[(0, 0..n)], QR_BLOCK_ROWS).len() == 4);
        for k in 1..=3 {
            let (beta, rss) = normal_equations(&columns[..k], &target);
            assert_relative_eq!(qr.rss(k), rss, max_relative = 1e-8);
            for (a, b) in qr.coefficients(k).iter().zip(&beta) {
                assert_relative_eq!(a, b, max_relative = 1e-7);
            }
        }
        let split = split_rows(&[(0, 0..4000), (1, 5000..5200)], QR_BLOCK_ROWS);
        assert_eq!(
            split,
            vec![vec![(0, 0..4000), (1, 5000..5096)], vec![(1, 5096..5200)]]
        );
    }

    #[test]
    fn covariance_is_inverse_gram() {
        let n = 50;
        let c0: Vec<f64> = (0..n).map(|t| (t as f64 * 0.3).sin()).collect();
        let c1: Vec<f64> = (0..n).map(|t| (t as f64 * 0.7).cos() + 0.2).collect();
        let y: Vec<f64> = (0..n).map(|t| t as f64 * 0.01).collect();
        let qr = whole_factor(&[&c0, &c1], &y, &|k| k.to_string()).unwrap();
        let inv = qr.unscaled_covariance(2);
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let gram = [dot(&c0, &c0), dot(&c0, &c1), dot(&c1, &c0), dot(&c1, &c1)];
        // gram · inv = I
        for i in 0..2 {
            for j in 0..2 {
                let v: f64 = (0..2).map(|k| gram[i * 2 + k] * inv[k * 2 + j]).sum();
                let expected = if i == j { 1.0 } else { 0.0 };
                approx::assert_abs_diff_eq!(v, expected, epsilon = 1e-10);
            }
        }
    }

    #[test]
    fn dependent_column_is_named() {
        let c0: Vec<f64> = (0..30).map(|t| (t as f64).sin()).collect();
        let c1: Vec<f64> = c0.iter().map(|v| 2.0 * v).collect();
        let y: Vec<f64> = (0..30).map(|t| (t as f64).cos()).collect();
        let err = whole_factor(&[&c0, &c1], &y, &|k| format!("col{k}")).unwrap_err();
        match err {
            CausalityError::RankDeficient { column, .. } => assert_eq!(column, "col1"),
            other => panic!("unexpected {other:?}"),
        }
    }
}
