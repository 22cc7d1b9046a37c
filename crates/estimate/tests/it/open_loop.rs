//! Open loop: a known channel from a random binary input with AR(1) noise.

use estimate::{EstimateSettings, Outcome, estimate};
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
