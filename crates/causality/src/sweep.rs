//! The order sweep of one (output, input) pair: AR(n) and ARX(n) for `n = 1 … max_order`
//! in the three lag windows, each model family from one factorization.
//!
//! Column orders that make every order a prefix (SPEC §4, "nested models share
//! columns"):
//! - AR: `x(t−1), x(t−2), …, x(t−P)`; AR(n) is the first `n` columns;
//! - ARX `full`: `x(t−1), z(t−1), x(t−2), z(t−2), …`; ARX(n) is the first `2n`;
//! - ARX `paper-1`: `z(t−s), x(t−1), …, x(t−P)`; ARX(n) is the first `n + 1`;
//! - ARX `paper-2`: `z(t−s), z(t−s−1), x(t−1), …`; ARX(n) is the first `n + 2`.
//!
//! Files, arrows one way: this file (the families and [`order_sweep`]) →
//! `results.rs` (windows and curves), `f_test.rs` (the test of one order).

mod f_test;
mod results;

pub(crate) use f_test::f_test;
pub use results::{LagWindow, NominalLag, OrderSweep, WindowSweep};

use crate::error::CausalityError;
use crate::gram::{LaggedSums, all_lags};
use crate::least_squares::{
    NestedFactor, check_samples, check_start, column_label, nested_factor, prepared,
};
use crate::sample::{Column, Design, MeanHandling, Segments, intercept_label};
use crate::settings::Solver;

/// The AR family of one output: shared by all its pairs.
pub(crate) struct ArFamily {
    pub(crate) factor: NestedFactor,
    pub(crate) max_order: usize,
}

impl ArFamily {
    /// One factor of `[1_1 … 1_c | x(t−1) … x(t−P) | x(t)]` over the rows of
    /// `design` (`c` intercepts first) by `solver`; `x` already checked and
    /// demeaned.
    pub(crate) fn new(
        x: &[f64],
        x_name: &str,
        max_order: usize,
        design: &Design,
        solver: Solver,
    ) -> Result<Self, CausalityError> {
        let c = design.intercepts;
        let mut columns: Vec<Column<'_>> = (0..c).map(Column::Intercept).collect();
        columns.extend((1..=max_order).map(|lag| Column::Lag { series: x, lag }));
        let sums = (solver == Solver::Gram)
            .then(|| LaggedSums::new(vec![(x, all_lags(max_order))], design))
            .flatten();
        let factor = nested_factor(
            solver,
            sums.as_ref(),
            &columns,
            Column::Lag { series: x, lag: 0 },
            design,
            &format!("AR({max_order}) of {x_name}"),
            &|k| column_label(k, c, &|lag| format!("{x_name}(t−{lag})")),
        )?;
        Ok(Self { factor, max_order })
    }
}

/// Names used in error messages.
pub(crate) struct PairNames<'a> {
    pub(crate) target: &'a str,
    pub(crate) input: &'a str,
}

/// The ARX sweeps of one pair on prepared (checked, demeaned) series (each order's
/// F numerator from its window's factor alone, [`NestedFactor::explained_beyond`]), with the
/// factor of the `full` family kept for the assistant fit. Every design starts
/// with the `design.intercepts` intercept columns. With [`Solver::Gram`] the three
/// ARX families come from one set of lagged sums of `x` and `z`, and all three are
/// factorized by QR when any one of them fails the pivot test.
pub(crate) fn sweep_prepared(
    ar: &ArFamily,
    x: &[f64],
    z: &[f64],
    nominal_lag: usize,
    design: &Design,
    names: &PairNames<'_>,
    solver: Solver,
) -> Result<(OrderSweep, NestedFactor), CausalityError> {
    let max_order = ar.max_order;
    let c = design.intercepts;
    let n_eff = ar.factor.effective_samples();
    let target = Column::Lag { series: x, lag: 0 };
    let x_lag = |lag| Column::Lag { series: x, lag };
    let z_lag = |lag| Column::Lag { series: z, lag };
    let x_name = |lag: usize| format!("{}(t−{lag})", names.target);
    let z_name = |lag: usize| format!("{}(t−{lag})", names.input);
    let model = |window: &str| {
        format!(
            "ARX({max_order}, {window}) of {} on {}",
            names.target, names.input
        )
    };

    let mut full_columns: Vec<Column<'_>> = (0..c).map(Column::Intercept).collect();
    for lag in 1..=max_order {
        full_columns.push(x_lag(lag));
        full_columns.push(z_lag(lag));
    }
    let full_name = |k: usize| {
        if k < c {
            intercept_label(k)
        } else if (k - c).is_multiple_of(2) {
            x_name((k - c) / 2 + 1)
        } else {
            z_name((k - c) / 2 + 1)
        }
    };
    let paper_columns = |input_lags: usize| {
        let mut columns: Vec<Column<'_>> = (0..c).map(Column::Intercept).collect();
        for l in 0..input_lags {
            columns.push(z_lag(nominal_lag + l));
        }
        for lag in 1..=max_order {
            columns.push(x_lag(lag));
        }
        columns
    };
    let paper_name = |input_lags: usize| {
        move |k: usize| {
            if k < c {
                intercept_label(k)
            } else if k - c < input_lags {
                z_name(nominal_lag + k - c)
            } else {
                x_name(k - c - input_lags + 1)
            }
        }
    };
    let paper1_columns = paper_columns(1);
    let paper2_columns = paper_columns(2);

    let from_gram = match solver {
        Solver::Gram => {
            // Only the lags the three designs use: `x` at 0 … P, `z` at 1 … P
            // and s, s + 1, however long the dead time.
            let mut z_lags: Vec<usize> = (1..=max_order)
                .chain([nominal_lag, nominal_lag + 1])
                .collect();
            z_lags.sort_unstable();
            z_lags.dedup();
            LaggedSums::new(vec![(x, all_lags(max_order)), (z, z_lags)], design).and_then(|sums| {
                let factor = |columns: &[Column<'_>]| {
                    NestedFactor::from_lagged_sums(&sums, columns, target, design)
                };
                match (
                    factor(&full_columns),
                    factor(&paper1_columns),
                    factor(&paper2_columns),
                ) {
                    (Some(full), Some(paper1), Some(paper2)) => Some((full, paper1, paper2)),
                    _ => None,
                }
            })
        }
        Solver::Qr => None,
    };
    let (full_factor, paper1_factor, paper2_factor) = match from_gram {
        Some(factors) => factors,
        None => (
            NestedFactor::new(&full_columns, target, design, &model("full"), &full_name)?,
            NestedFactor::new(
                &paper1_columns,
                target,
                design,
                &model("paper-1"),
                &paper_name(1),
            )?,
            NestedFactor::new(
                &paper2_columns,
                target,
                design,
                &model("paper-2"),
                &paper_name(2),
            )?,
        ),
    };
    let pair_solver = if ar.factor.solver() == Solver::Gram && full_factor.solver() == Solver::Gram
    {
        Solver::Gram
    } else {
        Solver::Qr
    };

    let orders: Vec<usize> = (1..=max_order).collect();
    let ar_rss: Vec<f64> = orders.iter().map(|&n| ar.factor.rss(c + n)).collect();
    let window_sweep = |window: LagWindow, factor: &NestedFactor| {
        let mut sweep = WindowSweep {
            window,
            residual_variance: Vec::with_capacity(max_order),
            index: Vec::with_capacity(max_order),
            f_stat: Vec::with_capacity(max_order),
            p_value: Vec::with_capacity(max_order),
            df_num: Vec::with_capacity(max_order),
            df_denom: Vec::with_capacity(max_order),
            ar_coefficients: Vec::with_capacity(max_order),
            input_coefficients: Vec::with_capacity(max_order),
        };
        for &n in &orders {
            let m = window.input_lags(n, NominalLag(nominal_lag)).count;
            let k = c + n + m;
            let rss_f = factor.rss(k);
            // AR(n) inside ARX(n)'s columns: the intercepts and the own lags.
            let keep: Vec<usize> = match window {
                LagWindow::Full => (0..c).chain((0..n).map(|e| c + 2 * e)).collect(),
                LagWindow::Paper1 | LagWindow::Paper2 => (0..c).chain(c + m..k).collect(),
            };
            let explained = factor.explained_beyond(k, &keep);
            let test = f_test(explained, rss_f, n + c, m, n_eff).ok_or_else(|| {
                CausalityError::DegenerateTest {
                    pair: format!("{} on {}", names.target, names.input),
                    window: window.name(),
                    order: n,
                    rss_restricted: rss_f + explained,
                    rss_full: rss_f,
                }
            })?;
            sweep.residual_variance.push(rss_f / n_eff as f64);
            sweep.index.push(test.index);
            sweep.f_stat.push(test.f_stat);
            sweep.p_value.push(test.p_value);
            sweep.df_num.push(m);
            sweep.df_denom.push(n_eff - (n + c) - m);
            let beta = factor.coefficients(c + n + m).split_off(c);
            let (ar_part, input_part) = match window {
                LagWindow::Full => (
                    beta.iter().step_by(2).copied().collect(),
                    beta.iter().skip(1).step_by(2).copied().collect(),
                ),
                LagWindow::Paper1 | LagWindow::Paper2 => (beta[m..].to_vec(), beta[..m].to_vec()),
            };
            sweep.ar_coefficients.push(ar_part);
            sweep.input_coefficients.push(input_part);
        }
        Ok::<_, CausalityError>(sweep)
    };
    let sweep = OrderSweep {
        effective_samples: n_eff,
        nominal_lag,
        ar_variance: ar_rss.iter().map(|rss| rss / n_eff as f64).collect(),
        ar_coefficients: orders
            .iter()
            .map(|&n| ar.factor.coefficients(c + n).split_off(c))
            .collect(),
        full: window_sweep(LagWindow::Full, &full_factor)?,
        paper1: window_sweep(LagWindow::Paper1, &paper1_factor)?,
        paper2: window_sweep(LagWindow::Paper2, &paper2_factor)?,
        orders,
        solver: pair_solver,
    };
    Ok((sweep, full_factor))
}

/// What [`order_sweep`] fits: orders `1 … max_order` of every model family on
/// `t = L … N−1`, `L = largest_lag ≥ max(max_order, s + 1)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SweepSpec {
    /// The largest order `P`, at least 1.
    pub max_order: usize,
    /// `s = d + 1 ≥ 1`, the first input lag of the paper windows.
    pub nominal_lag: usize,
    /// `L`: the estimation sample starts at `t = L`.
    pub largest_lag: usize,
}

/// The order sweep of target `x` (an estimated disturbance) on input `z` as `spec`
/// says; both series demeaned inside, no intercept. Needs
/// `N − L ≥ 10 ×` the largest regressor count.
pub fn order_sweep(
    target: &[f64],
    input: &[f64],
    spec: &SweepSpec,
) -> Result<OrderSweep, CausalityError> {
    let SweepSpec {
        max_order,
        nominal_lag,
        largest_lag: start,
    } = *spec;
    if max_order == 0 {
        return Err(CausalityError::InvalidSetting {
            field: "max_order",
            value: "0".to_owned(),
            expected: "at least 1",
        });
    }
    if nominal_lag == 0 {
        return Err(CausalityError::InvalidSetting {
            field: "nominal_lag",
            value: "0".to_owned(),
            expected: "s = d + 1 ≥ 1",
        });
    }
    signal::check_same_length(target, "target", input, "input")?;
    check_start(start, max_order.max(nominal_lag.saturating_add(1)))?;
    check_samples(
        "the ARX sweep",
        largest_regressor_count(max_order),
        target.len(),
        start,
    )?;
    let x = prepared(target, "target")?;
    let z = prepared(input, "input")?;
    let design = Design::new(&Segments::whole(target.len()), start, MeanHandling::Demean);
    let solver = Solver::default();
    let ar = ArFamily::new(&x, "x", max_order, &design, solver)?;
    let names = PairNames {
        target: "x",
        input: "z",
    };
    Ok(sweep_prepared(&ar, &x, &z, nominal_lag, &design, &names, solver)?.0)
}

/// Regressors of the largest model in a sweep: ARX(P, full) has `2P`, ARX(P, paper-2)
/// has `P + 2`.
pub(crate) fn largest_regressor_count(max_order: usize) -> usize {
    max_order.saturating_mul(2).max(max_order.saturating_add(2))
}
