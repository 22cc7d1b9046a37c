//! Under the null (z independent of x) the F-test rejects at its nominal rate.

use causality::{SweepSpec, order_sweep};

use crate::common::simulate_arx;

#[test]
fn rejection_rate_under_the_null_is_nominal() {
    let seeds = 400;
    let order = 2;
    let rejections = (0..seeds)
        .filter(|&seed| {
            // x AR(1), z an independent AR(1): no input term.
            let (x, z) = simulate_arx(seed, 200, &[0.7], &[], 1, 0.5);
            let sweep = order_sweep(
                &x,
                &z,
                &SweepSpec {
                    max_order: order,
                    nominal_lag: 1,
                    largest_lag: order,
                },
            )
            .unwrap();
            sweep.full.p_value[order - 1] < 0.05
        })
        .count();
    let rate = rejections as f64 / seeds as f64;
    assert!((0.025..=0.08).contains(&rate), "rejection rate {rate}");
}

#[test]
fn rejection_rate_under_the_null_is_nominal_at_the_decision_order() {
    // The decision configuration: order 20 with the full window, on a strongly
    // autocorrelated x (AR(1), φ = 0.9) and an independent AR(1) z.
    let seeds = 400;
    let order = 20;
    let rejections = (0..seeds)
        .filter(|&seed| {
            let (x, z) = simulate_arx(1_000 + seed, 1000, &[0.9], &[], 1, 0.5);
            let sweep = order_sweep(
                &x,
                &z,
                &SweepSpec {
                    max_order: order,
                    nominal_lag: 1,
                    largest_lag: order,
                },
            )
            .unwrap();
            sweep.full.p_value[order - 1] < 0.05
        })
        .count();
    let rate = rejections as f64 / seeds as f64;
    assert!((0.025..=0.08).contains(&rate), "rejection rate {rate}");
}
