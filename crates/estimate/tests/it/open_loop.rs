//! Open loop: a known channel from a random binary input with AR(1) noise.

use estimate::{BiasCorrection, EstimateSettings, Outcome, estimate};
use plant::{Arma, Channel, Fopdt, TransferMatrix};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use signal::{Data, Problem, Segments};

/// `ds = (G − Ĝ) u + H e` for a 1 × 1 model `Ĝ = model`, plant `real`, noise
/// `v(t) = 0.9 v(t−1) + e(t)`, σ = 0.5, input ±1 switching with probability 0.03 (a slow
/// input: the whitening by `1 − 0.9 q⁻¹` leaves the gain little to read from a fast one).
fn open_loop(
    model: Fopdt,
    real: Fopdt,
    samples: usize,
    seed: u64,
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut level = 1.0;
    let u: Vec<f64> = (0..samples)
        .map(|_| {
            if rng.random::<f64>() < 0.03 {
                level = -level;
            }
            level
        })
        .collect();
    let u = vec![u];
    let e: Vec<f64> = (0..samples)
        .map(|_| 0.5 * <StandardNormal as Distribution<f64>>::sample(&StandardNormal, &mut rng))
        .collect();
    let v = Arma::autoregressive(vec![0.9]).unwrap().filter(&e);
    let plant = TransferMatrix::new(vec![vec![real]], 1.0).unwrap();
    let mut y = plant::simulate(&plant.discretize(), &u).unwrap();
    y[0].iter_mut().zip(&v).for_each(|(y, v)| *y += v);
    let nominal = TransferMatrix::new(vec![vec![model]], 1.0).unwrap();
    let ds = plant::estimated_disturbance(&nominal.discretize(), &u, &y).unwrap();
    (ds, u)
}

fn fit(model: Fopdt, ds: &[Vec<f64>], u: &[Vec<f64>], noise: &[f64]) -> Outcome {
    let matrix = TransferMatrix::new(vec![vec![model]], 1.0).unwrap();
    let problem = Problem::new(Data::new(ds, u), matrix.discretize().nominal_lags()).unwrap();
    estimate(
        &problem,
        &matrix,
        Channel::new(0, 0),
        noise,
        &EstimateSettings::default(),
    )
    .unwrap()
}

const MODEL: Fopdt = Fopdt {
    gain: 2.0,
    time_constant: 8.0,
    dead_time: 4.0,
};

#[test]
fn gain_time_constant_and_dead_time_are_recovered_in_open_loop() {
    let real = Fopdt {
        gain: 3.0,
        time_constant: 14.0,
        dead_time: 6.0,
    };
    let (ds, u) = open_loop(MODEL, real, 4000, 11);
    let outcome = fit(MODEL, &ds, &u, &[0.9]);
    let Outcome::Estimated(e) = outcome else {
        panic!("ill-posed: {outcome:?}")
    };
    assert!(e.gain.contains(3.0), "{:?}", e.gain);
    assert!(e.time_constant.contains(14.0), "{:?}", e.time_constant);
    approx::assert_abs_diff_eq!(e.dead_time, 6.0, epsilon = 1e-12);
    assert!((e.gain.value - 3.0).abs() < 0.1 * 3.0, "{:?}", e.gain);
    assert!((e.time_constant.value - 14.0).abs() < 0.1 * 14.0);
    // The profile: one sample either side is worse than the optimum.
    assert!(e.dead_time_profile.below.unwrap() > e.dead_time_profile.at);
    assert!(e.dead_time_profile.above.unwrap() > e.dead_time_profile.at);
    // σ̂² is the innovation variance 0.25.
    approx::assert_relative_eq!(e.residual_variance, 0.25, max_relative = 0.1);
}

#[test]
fn a_fractional_model_dead_time_keeps_its_fraction_on_the_grid() {
    let model = Fopdt {
        dead_time: 2.5,
        ..MODEL
    };
    let real = Fopdt {
        gain: 2.6,
        dead_time: 4.5,
        ..MODEL
    };
    let (ds, u) = open_loop(model, real, 4000, 12);
    let Outcome::Estimated(e) = fit(model, &ds, &u, &[0.9]) else {
        panic!("ill-posed")
    };
    approx::assert_abs_diff_eq!(e.dead_time, 4.5, epsilon = 1e-12);
    assert!(e.gain.contains(2.6), "{:?}", e.gain);
}

#[test]
fn a_right_channel_is_estimated_at_the_model() {
    let (ds, u) = open_loop(MODEL, MODEL, 4000, 13);
    let Outcome::Estimated(e) = fit(MODEL, &ds, &u, &[0.9]) else {
        panic!("ill-posed")
    };
    assert!(e.gain.contains(MODEL.gain), "{:?}", e.gain);
    assert!(e.time_constant.contains(MODEL.time_constant));
    approx::assert_abs_diff_eq!(e.dead_time, MODEL.dead_time, epsilon = 1e-12);
}

#[test]
fn segments_are_fitted_apart_and_the_gap_is_never_read() {
    let real = Fopdt { gain: 3.0, ..MODEL };
    let (mut ds, u) = open_loop(MODEL, real, 4000, 14);
    // Poison the gap: a sample outside the segments must not change anything.
    let segments = Segments::new(vec![0..1800, 2200..4000], 4000).unwrap();
    ds[0][2000] = 1e9;
    let matrix = TransferMatrix::new(vec![vec![MODEL]], 1.0).unwrap();
    let problem = Problem::builder(Data::new(&ds, &u), matrix.discretize().nominal_lags())
        .segments(segments)
        .build()
        .unwrap();
    let outcome = estimate(
        &problem,
        &matrix,
        Channel::new(0, 0),
        &[0.9],
        &EstimateSettings::default(),
    )
    .unwrap();
    let Outcome::Estimated(e) = outcome else {
        panic!("ill-posed: {outcome:?}")
    };
    assert!(e.gain.contains(3.0), "{:?}", e.gain);
}

/// The split-half correction (`docs/method.md`): the reported `K` and `τ` are
/// `2 x̂ − (x̂₁ + x̂₂)/2` of the record it carries, the interval the whole fit's
/// moved with them; with the correction off the values are the record's
/// `whole` and everything else is the same fit.
#[test]
fn the_split_half_estimate_is_twice_the_whole_less_the_halves_mean() {
    let real = Fopdt {
        gain: 3.0,
        time_constant: 12.0,
        ..MODEL
    };
    let (ds, u) = open_loop(MODEL, real, 3000, 8);
    let matrix = TransferMatrix::new(vec![vec![MODEL]], 1.0).unwrap();
    let problem = Problem::new(Data::new(&ds, &u), matrix.discretize().nominal_lags()).unwrap();
    let run = |bias_correction| {
        let settings = EstimateSettings {
            bias_correction,
            ..EstimateSettings::default()
        };
        match estimate(&problem, &matrix, Channel::new(0, 0), &[0.9], &settings).unwrap() {
            Outcome::Estimated(e) => e,
            other => panic!("{other:?}"),
        }
    };
    let (on, off) = (run(true), run(false));
    let BiasCorrection::SplitHalf {
        whole,
        first_half,
        second_half,
    } = on.bias_correction
    else {
        panic!("{:?}", on.bias_correction)
    };
    assert_eq!(off.bias_correction, BiasCorrection::Off);
    let corrected = |w: f64, a: f64, b: f64| 2.0 * w - (a + b) / 2.0;
    for (value, w, a, b, uncorrected) in [
        (
            on.gain,
            whole.gain,
            first_half.gain,
            second_half.gain,
            off.gain,
        ),
        (
            on.time_constant,
            whole.time_constant,
            first_half.time_constant,
            second_half.time_constant,
            off.time_constant,
        ),
    ] {
        approx::assert_relative_eq!(value.value, corrected(w, a, b), max_relative = 1e-12);
        approx::assert_relative_eq!(w, uncorrected.value, max_relative = 1e-12);
        approx::assert_relative_eq!(
            value.high - value.low,
            uncorrected.high - uncorrected.low,
            max_relative = 1e-9
        );
        approx::assert_relative_eq!(
            (value.high + value.low) / 2.0,
            value.value,
            max_relative = 1e-12
        );
        // Two different halves of the data, each near the plant.
        assert!((a - b).abs() > 1e-9 * a.abs(), "{a} {b}");
    }
    for half in [first_half, second_half] {
        assert!((half.gain / 3.0 - 1.0).abs() < 0.2, "{half:?}");
        assert!((half.time_constant / 12.0 - 1.0).abs() < 0.3, "{half:?}");
    }
    approx::assert_abs_diff_eq!(on.dead_time, off.dead_time);
    assert_eq!(on.dead_time_profile, off.dead_time_profile);
}

/// Halves too short for a fit (fewer than 10 rows per parameter) leave the
/// whole fit's values, with the reason.
#[test]
fn halves_too_short_leave_the_whole_fit_with_the_reason() {
    let real = Fopdt { gain: 3.0, ..MODEL };
    let (_, u) = open_loop(MODEL, real, 2000, 3);
    // Noise-free: ds = (G − Ĝ) u, so 50 rows determine the fit.
    let matrix = TransferMatrix::new(vec![vec![MODEL]], 1.0).unwrap();
    let plant = TransferMatrix::new(vec![vec![real]], 1.0).unwrap();
    let y = plant::simulate(&plant.discretize(), &u).unwrap();
    let ds = plant::estimated_disturbance(&matrix.discretize(), &u, &y).unwrap();
    let problem = Problem::new(Data::new(&ds, &u), matrix.discretize().nominal_lags()).unwrap();
    // 50 residual rows: the whole fit has its 30, each half only 25.
    let settings = EstimateSettings {
        warm_up: Some(2000 - 50),
        ..EstimateSettings::default()
    };
    let outcome = estimate(&problem, &matrix, Channel::new(0, 0), &[], &settings).unwrap();
    let Outcome::Estimated(e) = outcome else {
        panic!("{outcome:?}")
    };
    assert_eq!(e.residual_rows, 50);
    approx::assert_relative_eq!(e.gain.value, 3.0, max_relative = 0.01);
    let BiasCorrection::NotApplied { reason } = &e.bias_correction else {
        panic!("{:?}", e.bias_correction)
    };
    assert_eq!(
        reason,
        "first half: only 25 residual rows after the warm-up"
    );
}
