//! The leave-one-out MQI rule and the verdicts of both decussation rules.

use crate::support::diagnose_data;
use causality::Verdict;
use decussation::{
    DecussationResult, DecussationSettings, Whitening, crossing_verdicts, leave_one_out,
};
use signal::Arma;

use crate::support::white;

/// One output, two white unit-variance inputs, white unit-variance noise; the
/// model's contributions are `1 · u1` and `3 · u2`, the plant's G11 is 1.5.
#[test]
fn removal_of_the_wrong_channel_gives_the_largest_mqi() {
    let n = 20_000;
    let u1 = white(1, n);
    let u2 = white(2, n);
    let v = white(3, n);
    let ds: Vec<f64> = v.iter().zip(&u1).map(|(v, u)| v + 0.5 * u).collect();
    let contributions = vec![vec![u1.clone(), u2.iter().map(|u| 3.0 * u).collect()]];
    let filters = [Arma::white()];
    let settings = DecussationSettings::default();
    let result = diagnose_data(
        &decussation::Data::new(std::slice::from_ref(&ds), &[u1.clone(), u2.clone()]),
        &decussation::Data::new(&[white(4, n)], &[white(5, n), white(6, n)]),
        &Whitening::Configured {
            filters: &filters,
            variances: &[1.0],
        },
        &settings,
    )
    .unwrap();
    // MQI = 1 / (1 + 0.25) = 0.8: abnormal.
    assert!((result.mqi[0] - 0.8).abs() < 0.03, "{}", result.mqi[0]);
    let loo = leave_one_out(
        &decussation::Panel::new(&[ds]),
        &contributions,
        &result,
        &settings,
    )
    .unwrap();
    // Without G11: v + 1.5 u1, variance 3.25; without G12: v + 0.5 u1 + 3 u2, 10.25.
    assert!((loo.mqi[0][0] - 1.0 / 3.25).abs() < 0.02, "{:?}", loo.mqi);
    assert!((loo.mqi[0][1] - 1.0 / 10.25).abs() < 0.01, "{:?}", loo.mqi);
    // The refit of white ds changes nothing: 0.8 again.
    assert!((loo.mqi_refit[0] - 0.8).abs() < 0.03);
    assert_eq!(loo.located, vec![decussation::Channel::new(0, 0)]);
    assert_eq!(loo.verdicts[0].verdict, Verdict::Located);
    let gap = loo.verdicts[0].margin.unwrap();
    assert!((gap - (1.0 / 3.25 - 1.0 / 10.25)).abs() < 0.03, "{gap}");
    let json = serde_json::to_value(&loo).unwrap();
    assert_eq!(json["located"], serde_json::json!([[1, 1]]));

    // The two removals within loo_band: ambiguous, both listed.
    let wide = DecussationSettings {
        loo_band: 0.5,
        ..DecussationSettings::default()
    };
    let ds: Vec<f64> = v.iter().zip(&u1).map(|(v, u)| v + 0.5 * u).collect();
    let loo = leave_one_out(
        &decussation::Panel::new(&[ds]),
        &contributions,
        &result,
        &wide,
    )
    .unwrap();
    assert_eq!(loo.verdicts[0].verdict, Verdict::Ambiguous);
    assert_eq!(loo.verdicts[0].inputs, vec![0, 1]);
}

fn result(mqi: Vec<f64>, column_shift: Vec<f64>) -> DecussationResult {
    let settings = DecussationSettings::default();
    let rows: Vec<usize> = (0..mqi.len())
        .filter(|&i| mqi[i] < settings.mqi_threshold)
        .collect();
    let columns: Vec<usize> = (0..column_shift.len())
        .filter(|&j| column_shift[j] > settings.caid_threshold)
        .collect();
    DecussationResult {
        located: decussation::cross(&decussation::Abnormal {
            rows: &rows,
            columns: &columns,
        }),
        abnormal_rows: rows,
        abnormal_columns: columns,
        caid: vec![],
        caid_baseline: vec![],
        reference_variance: vec![1.0; mqi.len()],
        residual_variance: vec![1.0; mqi.len()],
        mqi,
        column_shift,
    }
}

#[test]
fn crossing_verdicts_on_every_path() {
    let settings = DecussationSettings::default();
    // Row 1 clearly abnormal and column 1 clearly moved; row 2 clearly normal.
    let v = crossing_verdicts(&result(vec![0.80, 1.02], vec![0.30, 0.01]), &settings);
    assert_eq!(
        (v[0].verdict, v[0].inputs.clone()),
        (Verdict::Located, vec![0])
    );
    approx::assert_abs_diff_eq!(v[0].margin.unwrap(), 0.09, epsilon = 1e-12);
    assert_eq!(v[1].verdict, Verdict::None);
    approx::assert_abs_diff_eq!(v[1].margin.unwrap(), 0.07, epsilon = 1e-12);
    // MQI 0.952: within 0.01 of 0.95, ambiguous though not abnormal (docs: G21 case).
    let v = crossing_verdicts(&result(vec![1.0, 0.952], vec![0.05, 0.02]), &settings);
    assert_eq!(v[1].verdict, Verdict::Ambiguous);
    // An abnormal row whose column shift is 0.11, within 0.02 of 0.1: ambiguous.
    let v = crossing_verdicts(&result(vec![0.80, 1.0], vec![0.11, 0.0]), &settings);
    assert_eq!(v[0].verdict, Verdict::Ambiguous);
    assert_eq!(v[0].inputs, vec![0]);
}
