//! Whitening by the AR(20) fit of the baseline when no noise model is configured.

use crate::support::diagnose_data;
use crate::support::{noise, white};
use approx::assert_abs_diff_eq;
use decussation::{DecussationError, DecussationSettings, Whitening};
use signal::Arma;

const N: usize = 3000;

/// An ARMA disturbance, so the AR(20) fit only approximates the true `H⁻¹`.
fn disturbance(seed: u64) -> Vec<f64> {
    let model = Arma::new(vec![0.9], vec![0.4]).unwrap();
    noise(&model, 1.0, seed, N)
}

#[test]
fn the_baseline_analysed_against_itself_has_mqi_one_and_no_location() {
    let ds = vec![disturbance(1), disturbance(2)];
    let inputs = vec![white(3, N)];
    let result = diagnose_data(
        &decussation::Data::new(&ds, &inputs),
        &decussation::Data::new(&ds, &inputs),
        &Whitening::Baseline,
        &DecussationSettings::default(),
    )
    .unwrap();
    for mqi in &result.mqi {
        assert_abs_diff_eq!(*mqi, 1.0, epsilon = 1e-12);
    }
    assert!(result.abnormal_rows.is_empty());
    assert!(result.abnormal_columns.is_empty());
    assert!(result.located.is_empty());
}

#[test]
fn baseline_whitening_finds_one_on_new_noise_and_flags_an_extra_term() {
    let baseline_ds = vec![disturbance(10)];
    let baseline_inputs = vec![white(11, N)];
    let input = white(12, N);
    let healthy = vec![disturbance(13)];
    let settings = DecussationSettings::default();
    let result = diagnose_data(
        &decussation::Data::new(&healthy, std::slice::from_ref(&input)),
        &decussation::Data::new(&baseline_ds, &baseline_inputs),
        &Whitening::Baseline,
        &settings,
    )
    .unwrap();
    // Two independent variance estimates: the ratio's spread is √2 that of one.
    let tolerance = 3.0 * (4.0 / (N - settings.skip) as f64).sqrt();
    assert!(
        (result.mqi[0] - 1.0).abs() < tolerance,
        "MQI {}",
        result.mqi[0]
    );
    // The reference variance is the fit's own residual variance on t ≥ 20.
    assert_abs_diff_eq!(result.reference_variance[0], 1.0, epsilon = tolerance);

    let mismatched: Vec<f64> = healthy[0]
        .iter()
        .zip(&input)
        .map(|(v, u)| v + 0.7 * u)
        .collect();
    let result = diagnose_data(
        &decussation::Data::new(&[mismatched], &[input]),
        &decussation::Data::new(&baseline_ds, &baseline_inputs),
        &Whitening::Baseline,
        &settings,
    )
    .unwrap();
    assert!(result.mqi[0] < 0.95, "MQI {}", result.mqi[0]);
    assert_eq!(result.located, vec![decussation::Channel::new(0, 0)]);
}

#[test]
fn too_short_a_baseline_for_the_ar_fit_names_the_series() {
    let short = 100;
    let baseline_ds = vec![disturbance(20)[..short].to_vec()];
    let baseline_inputs = vec![white(21, short)];
    let err = diagnose_data(
        &decussation::Data::new(&[disturbance(22)], &[white(23, N)]),
        &decussation::Data::new(&baseline_ds, &baseline_inputs),
        &Whitening::Baseline,
        &DecussationSettings::default(),
    )
    .unwrap_err();
    assert!(
        matches!(&err, DecussationError::BaselineFit { series, .. } if series == "baseline ds_1"),
        "{err:?}"
    );
}
