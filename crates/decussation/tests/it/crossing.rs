//! The cross rule, and how it invents a channel from two different mismatches.

use crate::support::diagnose_data;
use crate::support::{noise, white, wood_berry_noise};
use decussation::{DecussationResult, DecussationSettings, Whitening, cross};

#[test]
fn row_one_and_columns_one_two_locate_g11_and_g12() {
    // 1-based rows {1}, columns {1, 2} are 0-based {0}, {0, 1}.
    let located = cross(&decussation::Abnormal {
        rows: &[0],
        columns: &[0, 1],
    });
    assert_eq!(
        located,
        vec![
            decussation::Channel::new(0, 0),
            decussation::Channel::new(0, 1)
        ]
    );
    let result = DecussationResult {
        mqi: vec![0.5, 1.0],
        caid: vec![vec![0.0; 2]; 2],
        caid_baseline: vec![vec![0.0; 2]; 2],
        abnormal_rows: vec![0],
        abnormal_columns: vec![0, 1],
        located,
        column_shift: vec![0.2, 0.3],
        reference_variance: vec![1.0, 1.0],
        residual_variance: vec![2.0, 1.0],
    };
    let json = serde_json::to_value(&result).unwrap();
    assert_eq!(json["located"], serde_json::json!([[1, 1], [1, 2]]));
    assert_eq!(json["abnormal_rows"], serde_json::json!([1]));
    assert_eq!(json["abnormal_columns"], serde_json::json!([1, 2]));
    assert_eq!(json["mqi"], serde_json::json!([0.5, 1.0]));
}

#[test]
fn two_different_mismatches_make_the_crossing_locate_a_healthy_channel() {
    const N: usize = 5000;
    let filters = wood_berry_noise();
    let u1 = white(1, N);
    let u2 = white(2, N);
    let v1 = noise(&filters[0], 1.0, 3, N);
    let v2 = noise(&filters[1], 1.0, 4, N);
    // Mismatch A in G11, one sample late: it inflates ds_1 (row 1) but, u being
    // white, leaves every lag-0 correlation alone.
    let ds1: Vec<f64> = (0..N)
        .map(|t| v1[t] + if t >= 1 { 0.5 * u1[t - 1] } else { 0.0 })
        .collect();
    // Mismatch B in G22 at lag 0: it inflates ds_2 (row 2) and moves CAID_22
    // (column 2).
    let ds2: Vec<f64> = (0..N).map(|t| v2[t] + 0.6 * u2[t]).collect();
    let baseline_ds = vec![noise(&filters[0], 1.0, 5, N), noise(&filters[1], 1.0, 6, N)];
    let baseline_inputs = vec![white(7, N), white(8, N)];
    let result = diagnose_data(
        &decussation::Data::new(&[ds1, ds2], &[u1, u2]),
        &decussation::Data::new(&baseline_ds, &baseline_inputs),
        &Whitening::Configured {
            filters: &filters,
            variances: &[1.0, 1.0],
        },
        &DecussationSettings::default(),
    )
    .unwrap();
    assert_eq!(result.abnormal_rows, vec![0, 1]);
    assert_eq!(result.abnormal_columns, vec![1]);
    // Truth is {G11, G22}; the crossing reports G12, which is perfectly modelled,
    // and misses G11.
    assert_eq!(
        result.located,
        vec![
            decussation::Channel::new(0, 1),
            decussation::Channel::new(1, 1)
        ]
    );
}
