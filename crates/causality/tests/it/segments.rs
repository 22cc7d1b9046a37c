//! Data in segments and the mean handling.

use crate::common::{diagnose_in, diagnose_lags};
use causality::{GrangerSettings, MeanHandling, NoiseReference, Segments, SeriesNames};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::common::white;

fn settings(mean: MeanHandling) -> GrangerSettings {
    GrangerSettings {
        max_order: 5,
        test_order: 5,
        mean,
        ..GrangerSettings::default()
    }
}

/// `x = AR(1) noise`, plus `step` from sample `at` on; `z` white noise plus `step`
/// from `at + 1` on (a load step in `ds` and the controller's answer on the input).
/// `z` does not cause `x`.
fn stepped(seed: u64, n: usize, at: usize, step: f64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let e = white(&mut rng, n, 1.0);
    let w = white(&mut rng, n, 1.0);
    let mut x = vec![0.0; n];
    for t in 1..n {
        x[t] = 0.8 * x[t - 1] + e[t];
    }
    for value in &mut x[at..] {
        *value += step;
    }
    let z: Vec<f64> = (0..n)
        .map(|t| w[t] + if t > at { step } else { 0.0 })
        .collect();
    (x, z)
}

fn p_value(x: Vec<f64>, z: Vec<f64>, segments: &Segments, mean: MeanHandling) -> f64 {
    let d = diagnose_in(
        &causality::Data::new(&[x], &[z]),
        segments,
        &SeriesNames::numbered(&causality::Data::new(&[[0.0]], &[[0.0]])),
        &[vec![1]],
        &NoiseReference::None,
        &settings(mean),
    )
    .unwrap();
    d.granger[0].sweep.full.p_value[4]
}

/// The test that chose the default. A `ds` step of 300 σ just before the
/// estimation rows (inside the first `L` samples, as when a load change happens
/// during the settling time): demeaning over the window leaves each lagged column
/// a different constant, which the input's own step then "explains" — a false
/// causality with p < 0.005 for every seed. One intercept per segment fits the
/// constant on exactly the estimation rows, and no seed rejects at 1 %.
#[test]
fn an_intercept_keeps_a_step_in_ds_from_looking_causal() {
    assert_eq!(GrangerSettings::default().mean, MeanHandling::Intercept);
    let whole = Segments::whole(400);
    for seed in 0..10 {
        let (x, z) = stepped(seed, 400, 3, 300.0);
        let demeaned = p_value(x.clone(), z.clone(), &whole, MeanHandling::Demean);
        let intercept = p_value(x, z, &whole, MeanHandling::Intercept);
        assert!(demeaned < 0.005, "seed {seed}: demean p = {demeaned}");
        assert!(intercept > 0.01, "seed {seed}: intercept p = {intercept}");
    }
}

/// Two segments at different operating points (the offset of `ds` and of the input
/// both change across a gap): analysed as segments, each with its own mean, the
/// offsets do not look causal.
#[test]
fn each_segment_has_its_own_offsets() {
    let n = 600;
    for seed in 0..5 {
        let (mut x, mut z) = stepped(seed, n, 0, 0.0);
        for t in n / 2..n {
            x[t] += 300.0;
            z[t] += 300.0;
        }
        let split = Segments::new(vec![0..n / 2, n / 2..n], n).unwrap();
        for mean in [MeanHandling::Demean, MeanHandling::Intercept] {
            let p = p_value(x.clone(), z.clone(), &split, mean);
            assert!(p > 0.001, "seed {seed} {mean:?}: p = {p}");
        }
    }
}

/// Samples outside the segments are never read, and a segment's estimation rows
/// start `L` samples after its first: the result equals a diagnosis of the segments
/// laid end to end with `L` samples of each used only as lags.
#[test]
fn samples_between_segments_are_never_read() {
    let n = 700;
    let (x, z) = stepped(3, n, 0, 0.0);
    let segments = Segments::new(vec![0..300, 340..700], n).unwrap();
    let with = |fill: f64| {
        let mut x = x.clone();
        let mut z = z.clone();
        for t in 300..340 {
            x[t] = fill;
            z[t] = fill;
        }
        diagnose_in(
            &causality::Data::new(&[x], &[z]),
            &segments,
            &SeriesNames::numbered(&causality::Data::new(&[[0.0]], &[[0.0]])),
            &[vec![2]],
            &NoiseReference::None,
            &settings(MeanHandling::Intercept),
        )
        .unwrap()
    };
    let a = with(f64::NAN);
    let b = with(1e9);
    assert_eq!(a, b);
    // L = max(5, 2 + 1) = 5: rows 5..300 and 345..700.
    assert_eq!(a.effective_samples, 295 + 355);
    assert_eq!(a.samples, 660);
    // A single segment equals the plain diagnosis.
    let whole = diagnose_in(
        &causality::Data::new(std::slice::from_ref(&x), std::slice::from_ref(&z)),
        &Segments::whole(n),
        &SeriesNames::numbered(&causality::Data::new(&[[0.0]], &[[0.0]])),
        &[vec![2]],
        &NoiseReference::None,
        &settings(MeanHandling::Intercept),
    )
    .unwrap();
    let plain = diagnose_lags(
        &causality::Data::new(&[x], &[z]),
        &[vec![2]],
        &NoiseReference::None,
        &settings(MeanHandling::Intercept),
    )
    .unwrap();
    assert_eq!(whole, plain);
}

/// Errors name the series by the names given (tags in `mpm`).
#[test]
fn errors_use_the_given_names() {
    let n = 300;
    let (x, _) = stepped(1, n, 0, 0.0);
    let names = SeriesNames {
        ds: vec!["ds_TI-101".to_owned()],
        inputs: vec!["FIC-7".to_owned()],
    };
    let err = diagnose_in(
        &causality::Data::new(&[x], &[vec![4.0; n]]),
        &Segments::whole(n),
        &names,
        &[vec![1]],
        &NoiseReference::None,
        &settings(MeanHandling::Intercept),
    )
    .unwrap_err();
    assert!(err.to_string().contains("FIC-7"), "{err}");
}
