//! CAID equals a direct Pearson computation; identical windows move no column.

use crate::support::diagnose_data;
use crate::support::{analyse_wood_berry, noise, white, wood_berry_noise};
use approx::assert_relative_eq;
use decussation::{DecussationSettings, Whitening};

const N: usize = 3000;

/// Pearson correlation written out from its definition.
fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let syy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    sxy / (sxx * syy).sqrt()
}

/// Two inputs correlated with both disturbances, like a closed loop.
fn window(seed: u64) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let filters = wood_berry_noise();
    let v1 = noise(&filters[0], 1.0, seed, N);
    let v2 = noise(&filters[1], 1.0, seed + 1, N);
    let w1 = white(seed + 2, N);
    let w2 = white(seed + 3, N);
    let u1: Vec<f64> = (0..N).map(|t| w1[t] - 0.3 * v1[t] + 3.0).collect();
    let u2: Vec<f64> = (0..N).map(|t| w2[t] + 0.2 * v1[t] - 0.1 * v2[t]).collect();
    (vec![v1, v2], vec![u1, u2])
}

#[test]
fn caid_equals_a_direct_pearson_computation() {
    let (ds, inputs) = window(100);
    let (baseline_ds, baseline_inputs) = window(200);
    let result = analyse_wood_berry(&ds, &inputs, &baseline_ds, &baseline_inputs);
    for i in 0..2 {
        for j in 0..2 {
            assert_relative_eq!(
                result.caid[i][j],
                pearson(&inputs[j], &ds[i]),
                max_relative = 1e-12
            );
            assert_relative_eq!(
                result.caid_baseline[i][j],
                pearson(&baseline_inputs[j], &baseline_ds[i]),
                max_relative = 1e-12
            );
        }
    }
    // The loop-like coupling is there to be measured.
    assert!(result.caid[0][0] < -0.3);
}

#[test]
fn identical_data_and_baseline_give_no_abnormal_column() {
    let (ds, inputs) = window(300);
    let filters = wood_berry_noise();
    let settings = DecussationSettings {
        caid_threshold: 0.0,
        ..Default::default()
    };
    let result = diagnose_data(
        &decussation::Data::new(&ds, &inputs),
        &decussation::Data::new(&ds, &inputs),
        &Whitening::Configured {
            filters: &filters,
            variances: &[1.0, 1.0],
        },
        &settings,
    )
    .unwrap();
    assert_eq!(result.caid, result.caid_baseline);
    assert!(result.abnormal_columns.is_empty(), "even at threshold 0");
    assert!(result.located.is_empty());
}
