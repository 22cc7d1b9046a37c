//! The one-factorization sweep equals separate fits and an independent
//! normal-equations computation, order by order; monotonicity.

use approx::assert_relative_eq;
use causality::{
    ArSpec, ArxSpec, InputLags, LagWindow, NominalLag, SweepSpec, f_survival, fit_ar, fit_arx,
    order_sweep,
};
use proptest::prelude::*;

use crate::common::simulate_arx;
use test_support::normal_equations;

/// Residual sum of squares of `target` on `columns` by the normal equations.
fn normal_equations_rss(columns: &[Vec<f64>], target: &[f64]) -> f64 {
    let columns: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
    normal_equations(&columns, target).1
}

fn demeaned(x: &[f64]) -> Vec<f64> {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    x.iter().map(|v| v - m).collect()
}

/// `x(t − lag)` for `t = start … N−1`.
fn lag(x: &[f64], lag: usize, start: usize) -> Vec<f64> {
    x[start - lag..x.len() - lag].to_vec()
}

const MAX_ORDER: usize = 6;
const NOMINAL_LAG: usize = 3;
const START: usize = 8;

fn data() -> (Vec<f64>, Vec<f64>) {
    // Offsets so that demeaning matters.
    let (x, z) = simulate_arx(11, 1200, &[0.6, -0.2], &[0.7, 0.4], 3, 0.5);
    (
        x.iter().map(|v| v + 3.0).collect(),
        z.iter().map(|v| v - 1.5).collect(),
    )
}

#[test]
fn sweep_equals_normal_equations_on_every_order_and_window() {
    let (x_raw, z_raw) = data();
    let sweep = order_sweep(
        &x_raw,
        &z_raw,
        &SweepSpec {
            max_order: MAX_ORDER,
            nominal_lag: NOMINAL_LAG,
            largest_lag: START,
        },
    )
    .unwrap();
    let x = demeaned(&x_raw);
    let z = demeaned(&z_raw);
    let target = &x[START..];
    let n_eff = (x.len() - START) as f64;
    assert_eq!(sweep.effective_samples, x.len() - START);
    for n in 1..=MAX_ORDER {
        let ar_columns: Vec<Vec<f64>> = (1..=n).map(|k| lag(&x, k, START)).collect();
        let rss_r = normal_equations_rss(&ar_columns, target);
        assert_relative_eq!(sweep.ar_variance[n - 1], rss_r / n_eff, max_relative = 1e-9);
        for window in [LagWindow::Full, LagWindow::Paper1, LagWindow::Paper2] {
            let InputLags { first, count: m } = window.input_lags(n, NominalLag(NOMINAL_LAG));
            let mut columns = ar_columns.clone();
            columns.extend((first..first + m).map(|k| lag(&z, k, START)));
            let rss_f = normal_equations_rss(&columns, target);
            let curves = sweep.window(window);
            assert_relative_eq!(
                curves.residual_variance[n - 1],
                rss_f / n_eff,
                max_relative = 1e-9
            );
            let f = ((rss_r - rss_f) / m as f64) / (rss_f / (n_eff - (n + m) as f64));
            assert_relative_eq!(curves.f_stat[n - 1], f, max_relative = 1e-9);
            assert_relative_eq!(
                curves.index[n - 1],
                (rss_r / rss_f).ln(),
                max_relative = 1e-9
            );
        }
    }
}

#[test]
fn sweep_equals_separate_fits_for_every_order() {
    let (x, z) = data();
    let sweep = order_sweep(
        &x,
        &z,
        &SweepSpec {
            max_order: MAX_ORDER,
            nominal_lag: NOMINAL_LAG,
            largest_lag: START,
        },
    )
    .unwrap();
    for n in 1..=MAX_ORDER {
        let ar = fit_ar(
            &x,
            &ArSpec {
                order: n,
                largest_lag: START,
            },
        )
        .unwrap();
        assert_relative_eq!(
            ar.residual_variance,
            sweep.ar_variance[n - 1],
            max_relative = 1e-10
        );
        for (a, b) in ar.coefficients.iter().zip(&sweep.ar_coefficients[n - 1]) {
            assert_relative_eq!(a, b, max_relative = 1e-9, epsilon = 1e-12);
        }
        for window in [LagWindow::Full, LagWindow::Paper1, LagWindow::Paper2] {
            let input_lags = window.input_lags(n, NominalLag(NOMINAL_LAG));
            let m = input_lags.count;
            let spec = ArxSpec {
                order: n,
                input_lags,
                largest_lag: START,
            };
            let fit = fit_arx(&x, &z, &spec).unwrap();
            let curves = sweep.window(window);
            assert_relative_eq!(
                fit.residual_variance,
                curves.residual_variance[n - 1],
                max_relative = 1e-10
            );
            assert_eq!(curves.ar_coefficients[n - 1].len(), n);
            assert_eq!(curves.input_coefficients[n - 1].len(), m);
            let pairs = fit
                .ar_coefficients
                .iter()
                .zip(&curves.ar_coefficients[n - 1])
                .chain(
                    fit.input_coefficients
                        .iter()
                        .zip(&curves.input_coefficients[n - 1]),
                );
            for (a, b) in pairs {
                assert_relative_eq!(a, b, max_relative = 1e-9, epsilon = 1e-12);
            }
        }
    }
}

/// `P(F(2, d) > f) = (1 + 2f/d)^(−d/2)`: the F tail with two numerator degrees of
/// freedom in closed form, independent of the incomplete beta function the code
/// evaluates.
fn f_tail_two(f: f64, d: f64) -> f64 {
    (1.0 + 2.0 * f / d).powf(-d / 2.0)
}

#[test]
fn the_closed_form_tail_is_the_f_distribution() {
    // F(2, 10) at 4.1028 is the 5 % point of the tables.
    assert_relative_eq!(f_tail_two(4.1028, 10.0), 0.05, max_relative = 1e-4);
    assert_relative_eq!(
        f_tail_two(3.0, 40.0),
        f_survival(3.0, 2.0, 40.0),
        max_relative = 1e-10
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// On random ARX data: every order's index, F and p-value of every window are
    /// the values computed from residual sums of the normal equations (the index
    /// `ln(RSS_R/RSS_F)` and `F` at 0 when the input adds nothing to rounding);
    /// the `paper-2` window (m = 2) has the closed-form tail with
    /// `N_eff − n − 2` degrees of freedom; adding regressors never raises the
    /// residual variance and `σ²_R` does not grow with the order.
    #[test]
    fn statistics_are_the_independent_values(
        seed in 0u64..10_000,
        b in -1.0f64..1.0,
        a in -0.9f64..0.9,
    ) {
        let (x_raw, z_raw) = simulate_arx(seed, 400, &[a], &[b], 2, 0.3);
        let start = 6;
        let spec = SweepSpec { max_order: 5, nominal_lag: 2, largest_lag: start };
        let sweep = order_sweep(&x_raw, &z_raw, &spec).unwrap();
        let (x, z) = (demeaned(&x_raw), demeaned(&z_raw));
        let target = &x[start..];
        let n_eff = (x.len() - start) as f64;
        for n in 1..=5 {
            let ar_columns: Vec<Vec<f64>> = (1..=n).map(|k| lag(&x, k, start)).collect();
            let rss_r = normal_equations_rss(&ar_columns, target);
            for window in [LagWindow::Full, LagWindow::Paper1, LagWindow::Paper2] {
                let InputLags { first, count: m } = window.input_lags(n, NominalLag(2));
                let mut columns = ar_columns.clone();
                columns.extend((first..first + m).map(|k| lag(&z, k, start)));
                let rss_f = normal_equations_rss(&columns, target);
                let dof = n_eff - (n + m) as f64;
                let f = (((rss_r - rss_f) / m as f64) / (rss_f / dof)).max(0.0);
                let curves = sweep.window(window);
                let scale = f.max(1.0);
                prop_assert!((curves.f_stat[n - 1] - f).abs() <= 1e-7 * scale,
                    "{window:?} n = {n}: F = {} against {f}", curves.f_stat[n - 1]);
                let index = (rss_r / rss_f).ln().max(0.0);
                prop_assert!((curves.index[n - 1] - index).abs() <= 1e-8 * index + 1e-10,
                    "{window:?} n = {n}: g = {} against {index}", curves.index[n - 1]);
                if window == LagWindow::Paper2 {
                    let p = f_tail_two(curves.f_stat[n - 1], dof);
                    prop_assert!((curves.p_value[n - 1] - p).abs() <= 1e-8 * p,
                        "n = {n}: p = {} against {p}", curves.p_value[n - 1]);
                }
                prop_assert!(curves.residual_variance[n - 1] <= sweep.ar_variance[n - 1] * (1.0 + 1e-12));
            }
            if n > 1 {
                prop_assert!(sweep.ar_variance[n - 1] <= sweep.ar_variance[n - 2] * (1.0 + 1e-12));
            }
        }
    }
}
