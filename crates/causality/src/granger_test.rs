//! A plain Granger test of one series on another, with the per-lag sample of R's
//! `lmtest::grangertest` and statsmodels' `grangercausalitytests`.
//!
//! At order `p`, on the rows `t = p … N−1` (`N_eff = N − p`, the sample of that
//! order alone), the restricted model is `x(t) = c + Σ_{k=1}^{p} α_k x(t−k) + ε(t)`
//! and the full one adds `Σ_{k=1}^{p} β_k z(t−k)`. Both come from one
//! factorization of `[1 | x(t−1) … x(t−p) | z(t−1) … z(t−p) | x(t)]`, so the F
//! numerator `RSS_R − RSS_F = Σ_{i=p+1}^{2p} r_i²` is a sum of squares of the
//! factor's last column, not a difference of two large residual sums:
//! `F = ((RSS_R − RSS_F)/p) / (RSS_F/(N_eff − 2p − 1))` against
//! `F(p, N_eff − 2p − 1)`.

use crate::distributions::f_survival;
use crate::error::CausalityError;
use crate::least_squares::{NestedFactor, SAMPLES_PER_REGRESSOR, column_label};
use crate::sample::{Column, Design, MeanHandling, demeaned_by_segment};
use crate::settings::MAX_ORDER;
use signal::Segments;

/// Settings of [`granger_test`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GrangerTestSettings {
    /// The full model's `2p + 1` regressors need `N_eff ≥ samples_per_regressor ·
    /// (2p + 1)` rows (and always one residual degree of freedom). Default
    /// [`SAMPLES_PER_REGRESSOR`] (10, SPEC §4); R and statsmodels only need the
    /// degree of freedom, which `1` gives.
    pub samples_per_regressor: usize,
}

impl Default for GrangerTestSettings {
    fn default() -> Self {
        Self {
            samples_per_regressor: SAMPLES_PER_REGRESSOR,
        }
    }
}

/// The test of one order.
#[derive(Clone, Debug, PartialEq)]
pub struct GrangerTest {
    /// The order `p`.
    pub order: usize,
    /// `F`.
    pub f_stat: f64,
    /// `P(F(df_num, df_denom) > F)`.
    pub p_value: f64,
    /// Numerator degrees of freedom, `p`.
    pub df_num: usize,
    /// Denominator degrees of freedom, `N − p − 2p − 1`.
    pub df_denom: usize,
    /// Residual sum of the restricted model (own lags and a constant).
    pub rss_restricted: f64,
    /// Residual sum of the full model.
    pub rss_full: f64,
}

/// Does `cause` Granger-cause `target` at order `order` (see the module
/// documentation)? Series of one length, finite, not constant; errors call them
/// `target` and `cause`.
///
/// ```
/// use causality::{GrangerTestSettings, granger_test};
/// let mut state = 9_u64;
/// let mut draw = move || {
///     state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
///     (state >> 11) as f64 / (1_u64 << 53) as f64 - 0.5
/// };
/// let z: Vec<f64> = (0..400).map(|_| draw()).collect();
/// let x: Vec<f64> = (0..400).map(|t| draw() + if t > 0 { 0.8 * z[t - 1] } else { 0.0 }).collect();
/// let test = granger_test(&x, &z, 2, &GrangerTestSettings::default())?;
/// assert_eq!((test.df_num, test.df_denom), (2, 393));
/// assert!(test.p_value < 1e-20);
/// # Ok::<(), causality::CausalityError>(())
/// ```
pub fn granger_test(
    target: &[f64],
    cause: &[f64],
    order: usize,
    settings: &GrangerTestSettings,
) -> Result<GrangerTest, CausalityError> {
    if order == 0 || order > MAX_ORDER {
        return Err(CausalityError::InvalidSetting {
            field: "order",
            value: order.to_string(),
            expected: "between 1 and MAX_ORDER = 500",
        });
    }
    if settings.samples_per_regressor == 0 {
        return Err(CausalityError::InvalidSetting {
            field: "samples_per_regressor",
            value: "0".to_owned(),
            expected: "at least 1",
        });
    }
    signal::check_same_length(target, "target", cause, "cause")?;
    let samples = target.len();
    let regressors = 2 * order + 1;
    let model = format!("the order-{order} Granger test of target on cause");
    let needed = settings
        .samples_per_regressor
        .saturating_mul(regressors)
        .max(regressors + 1);
    let effective = samples.saturating_sub(order);
    if effective < needed {
        return Err(CausalityError::TooFewSamples {
            model,
            regressors,
            samples,
            start: order,
            needed_effective: needed,
            needed_samples: order + needed,
        });
    }
    let whole = Segments::whole(samples);
    let x = demeaned_by_segment(target, &whole, "target")?;
    let z = demeaned_by_segment(cause, &whole, "cause")?;
    let design = Design::new(&whole, order, MeanHandling::Intercept);
    let mut columns = vec![Column::Intercept(0)];
    columns.extend((1..=order).map(|lag| Column::Lag { series: &x, lag }));
    columns.extend((1..=order).map(|lag| Column::Lag { series: &z, lag }));
    let factor = NestedFactor::new(
        &columns,
        Column::Lag { series: &x, lag: 0 },
        &design,
        &model,
        &|k| {
            if k <= order {
                column_label(k, 1, &|lag| format!("target(t−{lag})"))
            } else {
                format!("cause(t−{})", k - order)
            }
        },
    )?;
    let rss_full = factor.rss(regressors);
    let numerator = factor.explained(1 + order, regressors);
    let df_denom = effective - regressors;
    let f_stat = (numerator / order as f64) / (rss_full / df_denom as f64);
    if !(f_stat.is_finite() && rss_full > 0.0) {
        return Err(CausalityError::DegenerateTest {
            pair: "target on cause".to_owned(),
            window: "full",
            order,
            rss_restricted: factor.rss(1 + order),
            rss_full,
        });
    }
    Ok(GrangerTest {
        order,
        f_stat,
        p_value: f_survival(f_stat, order as f64, df_denom as f64),
        df_num: order,
        df_denom,
        rss_restricted: rss_full + numerator,
        rss_full,
    })
}
