//! The one-factorization sweep equals separate fits and an independent
//! normal-equations computation, order by order; monotonicity.

use approx::assert_relative_eq;
use causality::{LagWindow, fit_ar, fit_arx, order_sweep};
use proptest::prelude::*;

use crate::common::simulate_arx;

/// Residual sum of squares of `target` on `columns` by the normal equations
/// `XᵀX β = Xᵀx`, Gaussian elimination with partial pivoting.
fn normal_equations_rss(columns: &[Vec<f64>], target: &[f64]) -> f64 {
    let p = columns.len();
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let mut a: Vec<Vec<f64>> = (0..p)
        .map(|i| {
            let mut row: Vec<f64> = (0..p).map(|j| dot(&columns[i], &columns[j])).collect();
            row.push(dot(&columns[i], target));
            row
        })
        .collect();
    for c in 0..p {
        let pivot = (c..p)
            .max_by(|&r, &s| a[r][c].abs().total_cmp(&a[s][c].abs()))
            .unwrap();
        a.swap(c, pivot);
        let pivot_row = a[c].clone();
        for row in a.iter_mut().skip(c + 1) {
            let f = row[c] / pivot_row[c];
            for (v, p) in row.iter_mut().zip(&pivot_row).skip(c) {
                *v -= f * p;
            }
        }
    }
    let mut beta = vec![0.0; p];
    for i in (0..p).rev() {
        let s: f64 = (i + 1..p).map(|j| a[i][j] * beta[j]).sum();
        beta[i] = (a[i][p] - s) / a[i][i];
    }
    (0..target.len())
        .map(|t| {
            let fit: f64 = (0..p).map(|k| beta[k] * columns[k][t]).sum();
            (target[t] - fit).powi(2)
        })
        .sum()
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
    let sweep = order_sweep(&x_raw, &z_raw, MAX_ORDER, NOMINAL_LAG, START).unwrap();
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
            let (first, m) = window.input_lags(n, NOMINAL_LAG);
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
    let sweep = order_sweep(&x, &z, MAX_ORDER, NOMINAL_LAG, START).unwrap();
    for n in 1..=MAX_ORDER {
        let ar = fit_ar(&x, n, START).unwrap();
        assert_relative_eq!(
            ar.residual_variance,
            sweep.ar_variance[n - 1],
            max_relative = 1e-10
        );
        for (a, b) in ar.coefficients.iter().zip(&sweep.ar_coefficients[n - 1]) {
            assert_relative_eq!(a, b, max_relative = 1e-9, epsilon = 1e-12);
        }
        for window in [LagWindow::Full, LagWindow::Paper1, LagWindow::Paper2] {
            let (first, m) = window.input_lags(n, NOMINAL_LAG);
            let fit = fit_arx(&x, &z, n, first, m, START).unwrap();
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

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Adding regressors never raises the residual variance: `σ²_F(n) ≤ σ²_R(n)`,
    /// `g(n) ≥ 0`, `F ≥ 0`, p in [0, 1], and `σ²_R` does not grow with the order.
    #[test]
    fn full_model_never_fits_worse(seed in 0u64..10_000, b in -1.0f64..1.0, a in -0.9f64..0.9) {
        let (x, z) = simulate_arx(seed, 400, &[a], &[b], 2, 0.3);
        let sweep = order_sweep(&x, &z, 5, 2, 6).unwrap();
        for n in 0..5 {
            for window in [LagWindow::Full, LagWindow::Paper1, LagWindow::Paper2] {
                let curves = sweep.window(window);
                prop_assert!(curves.residual_variance[n] <= sweep.ar_variance[n] * (1.0 + 1e-12));
                prop_assert!(curves.index[n] >= 0.0);
                prop_assert!(curves.f_stat[n] >= 0.0);
                prop_assert!((0.0..=1.0).contains(&curves.p_value[n]));
            }
            if n > 0 {
                prop_assert!(sweep.ar_variance[n] <= sweep.ar_variance[n - 1] * (1.0 + 1e-12));
            }
        }
    }
}
