//! MQI: 1 on exact noise, below the threshold with an extra term.

use crate::support::diagnose_data;
use crate::support::{noise, white};
use decussation::{DecussationSettings, Whitening};
use signal::Arma;

const N: usize = 5000;

/// Three standard deviations of a sample variance ratio over `n` Gaussian samples.
fn three_sigma(n: usize) -> f64 {
    3.0 * (2.0 / n as f64).sqrt()
}

#[test]
fn mqi_is_one_within_sampling_error_when_ds_is_the_configured_noise() {
    let filters = [
        Arma::autoregressive(vec![0.8]).unwrap(),
        Arma::new(vec![1.2, -0.5], vec![0.4]).unwrap(),
    ];
    let variances = [1.0, 0.3];
    let ds: Vec<Vec<f64>> = (0..2)
        .map(|i| noise(&filters[i], variances[i], 10 + i as u64, N))
        .collect();
    let inputs = vec![white(20, N)];
    let baseline_ds: Vec<Vec<f64>> = (0..2)
        .map(|i| noise(&filters[i], variances[i], 30 + i as u64, N))
        .collect();
    let baseline_inputs = vec![white(40, N)];
    let settings = DecussationSettings::default();
    let result = diagnose_data(
        &decussation::Data::new(&ds, &inputs),
        &decussation::Data::new(&baseline_ds, &baseline_inputs),
        &Whitening::Configured {
            filters: &filters,
            variances: &variances,
        },
        &settings,
    )
    .unwrap();
    let tolerance = three_sigma(N - settings.skip);
    for (i, mqi) in result.mqi.iter().enumerate() {
        assert!(
            (mqi - 1.0).abs() < tolerance,
            "output {}: MQI {mqi} not within {tolerance} of 1",
            i + 1
        );
    }
    assert!(result.abnormal_rows.is_empty());
}

#[test]
fn an_extra_term_in_ds_pulls_mqi_below_the_threshold() {
    let filter = Arma::autoregressive(vec![0.8]).unwrap();
    let input = white(50, N);
    // ds = v + 0.5 u(t−1): whitening leaves e + 0.5 (u(t−1) − 0.8 u(t−2)), whose
    // variance is 1 + 0.25 · 1.64 = 1.41, so MQI ≈ 0.71.
    let v = noise(&filter, 1.0, 51, N);
    let ds: Vec<f64> = (0..N)
        .map(|t| v[t] + if t >= 1 { 0.5 * input[t - 1] } else { 0.0 })
        .collect();
    let result = diagnose_data(
        &decussation::Data::new(&[ds], &[input]),
        &decussation::Data::new(&[noise(&filter, 1.0, 52, N)], &[white(53, N)]),
        &Whitening::Configured {
            filters: &[filter],
            variances: &[1.0],
        },
        &DecussationSettings::default(),
    )
    .unwrap();
    assert!(result.mqi[0] < 0.95, "MQI {}", result.mqi[0]);
    approx::assert_abs_diff_eq!(result.mqi[0], 1.0 / 1.41, epsilon = 3.0 * three_sigma(N));
    assert_eq!(result.abnormal_rows, vec![0]);
    // The term is at lag 1 and u is white: CAID at lag 0 does not see it.
    assert!(result.abnormal_columns.is_empty());
}
