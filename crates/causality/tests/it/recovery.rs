//! A known ARX system is recovered within its standard errors, and the standard
//! errors are the spread of the estimates over seeds.

use causality::{ArSpec, ArxSpec, CovarianceEntry, InputLags, fit_ar, fit_arx};
use proptest::prelude::*;

use crate::common::simulate_arx;

#[test]
fn arx_coefficients_within_four_standard_errors() {
    let a = [0.5, -0.3];
    let b = [1.2, -0.6];
    let (x, z) = simulate_arx(42, 20_000, &a, &b, 3, 0.7);
    let fit = fit_arx(
        &x,
        &z,
        &ArxSpec {
            order: 2,
            input_lags: InputLags { first: 3, count: 2 },
            largest_lag: 4,
        },
    )
    .unwrap();
    let se = fit.standard_errors();
    let truth = a.iter().chain(&b);
    let estimates = fit.ar_coefficients.iter().chain(&fit.input_coefficients);
    for ((estimate, truth), se) in estimates.zip(truth).zip(&se) {
        assert!(
            (estimate - truth).abs() < 4.0 * se,
            "{estimate} vs {truth}, se {se}"
        );
        // 1/√N scale: standard errors of a well-identified fit at N = 20 000.
        assert!(*se < 0.02);
    }
    approx::assert_relative_eq!(fit.residual_variance, 1.0, max_relative = 0.05);
    // The accessor reads the row-major matrix: symmetric, its diagonal the squared
    // standard errors, nothing outside 4 × 4.
    for (k, se_k) in se.iter().enumerate() {
        let variance = fit.covariance_at(CovarianceEntry::variance(k)).unwrap();
        approx::assert_relative_eq!(variance, se_k * se_k, max_relative = 1e-14);
        for l in 0..4 {
            let entry = |row, column| CovarianceEntry { row, column };
            assert_eq!(
                fit.covariance_at(entry(k, l)),
                fit.covariance_at(entry(l, k))
            );
        }
    }
    assert_eq!(
        fit.covariance_at(CovarianceEntry { row: 4, column: 0 }),
        None
    );
    let ar = fit_ar(
        &x,
        &ArSpec {
            order: 2,
            largest_lag: 4,
        },
    )
    .unwrap();
    assert_eq!(
        ar.covariance_at(CovarianceEntry { row: 0, column: 1 }),
        Some(ar.covariance[1])
    );
    assert_eq!(ar.covariance_at(CovarianceEntry::variance(2)), None);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Any stable AR(1) target with any input gain is recovered at N = 20 000.
    #[test]
    fn recovery_over_random_systems(seed in 0u64..1_000_000, a in -0.9f64..0.9, b in -3.0f64..3.0) {
        let (x, z) = simulate_arx(seed, 20_000, &[a], &[b], 1, 0.5);
        let fit = fit_arx(&x, &z, &ArxSpec { order: 1, input_lags: InputLags { first: 1, count: 1 }, largest_lag: 1 }).unwrap();
        let se = fit.standard_errors();
        prop_assert!((fit.ar_coefficients[0] - a).abs() < 4.0 * se[0]);
        prop_assert!((fit.input_coefficients[0] - b).abs() < 4.0 * se[1]);
    }
}

fn mean_and_sd(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

#[test]
fn standard_errors_match_the_spread_over_seeds() {
    let seeds = 300;
    let mut estimates = vec![Vec::new(); 3];
    let mut reported = vec![Vec::new(); 3];
    let mut ar_estimates = Vec::new();
    let mut ar_reported = Vec::new();
    for seed in 0..seeds {
        let (x, z) = simulate_arx(1000 + seed, 600, &[0.6], &[0.8, 0.3], 2, 0.5);
        let fit = fit_arx(
            &x,
            &z,
            &ArxSpec {
                order: 1,
                input_lags: InputLags { first: 2, count: 2 },
                largest_lag: 3,
            },
        )
        .unwrap();
        let se = fit.standard_errors();
        let values = fit.ar_coefficients.iter().chain(&fit.input_coefficients);
        for (k, v) in values.enumerate() {
            estimates[k].push(*v);
            reported[k].push(se[k]);
        }
        let (pure, _) = simulate_arx(5000 + seed, 600, &[0.6], &[], 1, 0.0);
        let ar = fit_ar(
            &pure,
            &ArSpec {
                order: 1,
                largest_lag: 1,
            },
        )
        .unwrap();
        ar_estimates.push(ar.coefficients[0]);
        ar_reported.push(ar.standard_errors()[0]);
    }
    estimates.push(ar_estimates);
    reported.push(ar_reported);
    for (values, ses) in estimates.iter().zip(&reported) {
        let (_, spread) = mean_and_sd(values);
        let (typical, _) = mean_and_sd(ses);
        // The sample sd of 300 estimates is within ±12 % of the truth at ~3 sigma.
        assert!(
            (typical / spread - 1.0).abs() < 0.15,
            "reported {typical}, spread {spread}"
        );
    }
}
