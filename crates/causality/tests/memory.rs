//! The memory of one pair whose input's dead time is thousands of samples: the
//! `gram` solver holds the lagged sums at the lags its designs use (the output at
//! `0 … P`, the input at `1 … P` and `s, s + 1`), not a dense table of every lag up
//! to the dead time (three tables of `(s + 2)²` sums: 384 MB at `s = 4 000`).
//! `allocation_counter` replaces the global allocator of this test binary.

use allocation_counter::measure;
use causality::{Data, GrangerSettings, LagMatrix, NoiseReference, Problem, Solver, diagnose};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// `x(t) = 0.7 x(t−1) + 0.4 z(t−lag) + e(t)`, white `z` and `e`.
fn delayed_pair(n: usize, lag: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut draw = || -> f64 { StandardNormal.sample(&mut rng) };
    let z: Vec<f64> = (0..n).map(|_| draw()).collect();
    let mut x = vec![0.0; n];
    for t in 1..n {
        let input = if t >= lag { 0.4 * z[t - lag] } else { 0.0 };
        x[t] = 0.7 * x[t - 1] + input + draw();
    }
    (x, z)
}

#[test]
fn one_pair_with_a_nominal_lag_of_4000_holds_under_20_mb() {
    let (x, z) = delayed_pair(12_000, 4_000, 7);
    let lags = LagMatrix::new(vec![vec![4_000]]).unwrap();
    let problem = Problem::new(
        Data::new(std::slice::from_ref(&x), std::slice::from_ref(&z)),
        lags,
    )
    .unwrap();
    let settings = GrangerSettings::default();
    assert_eq!(settings.solver, Solver::Gram);
    // Once first: one-time initialisations are not the diagnosis's.
    diagnose(&problem, &NoiseReference::None, &settings).unwrap();
    let mut diagnosis = None;
    let info = measure(|| {
        diagnosis = Some(diagnose(&problem, &NoiseReference::None, &settings).unwrap());
    });
    let diagnosis = diagnosis.unwrap();
    assert_eq!(
        diagnosis.granger[0].sweep.solver,
        Solver::Gram,
        "no fallback"
    );
    assert_eq!(diagnosis.granger[0].sweep.nominal_lag, 4_000);
    assert!(
        info.bytes_max < 20_000_000,
        "peak {} bytes for one pair at a nominal lag of 4 000",
        info.bytes_max
    );
    // The counter sees the diagnosis: its copies of the two series alone.
    assert!(info.bytes_max > 2 * 8 * 12_000, "{} bytes", info.bytes_max);
}
