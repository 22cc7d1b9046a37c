//! What a user fits: AR and ARX models of one or two whole series
//! ([`fit_ar`], [`fit_arx`] and their specs and results), and the helpers the
//! crate's other fits share (the AR fit on segments, column labels, sub-blocks).

use super::checks::{check_design, check_samples, check_start, prepared};
use super::factor::NestedFactor;
use crate::error::CausalityError;
use crate::sample::{Column, Design, MeanHandling, Segments, demeaned_by_segment, intercept_label};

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

    /// `C_kl`, the covariance of `α̂_{k+1}` and `α̂_{l+1}` (0-based `k = at.row`,
    /// `l = at.column`); `None` outside the `n × n` matrix.
    pub fn covariance_at(&self, at: CovarianceEntry) -> Option<f64> {
        at.read(&self.covariance, self.coefficients.len())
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

    /// `C_kl` of the stacked coefficients (AR first, then input; 0-based
    /// `k = at.row`, `l = at.column`); `None` outside the `(n+m) × (n+m)` matrix.
    pub fn covariance_at(&self, at: CovarianceEntry) -> Option<f64> {
        let size = self.ar_coefficients.len() + self.input_coefficients.len();
        at.read(&self.covariance, size)
    }
}

/// Which entry `C_kl` of a fit's coefficient covariance to read: the 0-based
/// positions of the two coefficients in the fit's order (for an ARX fit the AR
/// coefficients first, then the input's).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CovarianceEntry {
    /// `k`, the first coefficient's position.
    pub row: usize,
    /// `l`, the second coefficient's position.
    pub column: usize,
}

impl CovarianceEntry {
    /// The variance entry `C_kk` of coefficient `k`.
    pub fn variance(k: usize) -> Self {
        Self { row: k, column: k }
    }

    /// The entry of a `size × size` row-major `matrix`; `None` outside it.
    fn read(self, matrix: &[f64], size: usize) -> Option<f64> {
        (self.row < size && self.column < size).then(|| matrix[self.row * size + self.column])
    }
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

fn scaled(mut values: Vec<f64>, factor: f64) -> Vec<f64> {
    values.iter_mut().for_each(|v| *v *= factor);
    values
}
