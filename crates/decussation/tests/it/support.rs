//! Seeded signals shared by the tests.

use decussation::{Data, DecussationError, DecussationResult, DecussationSettings, Whitening};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use signal::{Arma, LagMatrix, Problem};

/// [`decussation::diagnose`] on `data` as a [`Problem`] (its lags are not read:
/// one per channel) against `baseline`.
pub fn diagnose_data(
    data: &Data<'_>,
    baseline: &Data<'_>,
    whitening: &Whitening<'_>,
    settings: &DecussationSettings,
) -> Result<DecussationResult, DecussationError> {
    let lags = LagMatrix::new(vec![vec![1; data.inputs().max(1)]; data.outputs().max(1)])?;
    let problem = Problem::new(data.clone(), lags)?;
    decussation::diagnose(&problem, baseline, whitening, settings)
}

/// `n` independent standard normal samples from `seed`.
pub fn white(seed: u64, n: usize) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| rng.sample::<f64, _>(StandardNormal))
        .collect()
}

/// `ds = H e` with `e` white of variance `variance`: exactly the noise model.
pub fn noise(model: &Arma, variance: f64, seed: u64, n: usize) -> Vec<f64> {
    let e: Vec<f64> = white(seed, n).iter().map(|x| x * variance.sqrt()).collect();
    model.filter(&e)
}

/// Wood-Berry's noise models (SPEC §2.3): AR [0.8] for y1, AR [0.9] for y2.
pub fn wood_berry_noise() -> Vec<Arma> {
    vec![
        Arma::autoregressive(vec![0.8]).unwrap(),
        Arma::autoregressive(vec![0.9]).unwrap(),
    ]
}

/// `diagnose_data` with Wood-Berry's configured noise (unit innovation variances) and the
/// default settings, the set-up most tests share.
pub fn analyse_wood_berry(
    ds: &[Vec<f64>],
    inputs: &[Vec<f64>],
    baseline_ds: &[Vec<f64>],
    baseline_inputs: &[Vec<f64>],
) -> decussation::DecussationResult {
    let filters = wood_berry_noise();
    diagnose_data(
        &decussation::Data::new(ds, inputs),
        &decussation::Data::new(baseline_ds, baseline_inputs),
        &decussation::Whitening::Configured {
            filters: &filters,
            variances: &[1.0, 1.0],
        },
        &decussation::DecussationSettings::default(),
    )
    .unwrap()
}
