//! Closed loop: Wood-Berry under MPC, the mismatched channel estimated from the
//! same data the diagnosis reads, the noise model the configured one.

use estimate::{ChannelEstimate, EstimateSettings, Outcome, estimate};
use plant::{Channel, Mismatch, TransferMatrix};
use signal::{Data, Problem};

use crate::support::{Record, wood_berry, wood_berry_noise};

const G21: Channel = Channel {
    output: 1,
    input: 0,
};
const G12: Channel = Channel {
    output: 0,
    input: 1,
};

fn fit(record: &Record, channel: Channel, noise: &[f64]) -> Outcome {
    let model = TransferMatrix::wood_berry();
    let problem = Problem::new(
        Data::new(&record.ds, &record.u),
        model.discretize().nominal_lags(),
    )
    .unwrap();
    estimate(
        &problem,
        &model,
        channel,
        noise,
        &EstimateSettings::default(),
    )
    .unwrap()
}

fn estimated(outcome: Outcome) -> ChannelEstimate {
    match outcome {
        Outcome::Estimated(e) => e,
        Outcome::IllPosed(reason) => panic!("ill-posed: {reason:?}"),
    }
}

fn g21_gain() -> Vec<Mismatch> {
    vec![Mismatch {
        gain: 1.5,
        ..Mismatch::none(G21)
    }]
}

#[test]
fn the_g21_gain_is_recovered_from_closed_loop_data() {
    let record = wood_berry(&g21_gain(), 5000, 3);
    let e = estimated(fit(&record, G21, &wood_berry_noise(1)));
    let truth = 6.6 * 1.5;
    assert!(e.gain.contains(truth), "{:?}", e.gain);
    assert!((e.gain.value / truth - 1.0).abs() < 0.03, "{:?}", e.gain);
    assert!(e.time_constant.contains(10.9), "{:?}", e.time_constant);
    approx::assert_abs_diff_eq!(e.dead_time, 7.0, epsilon = 1e-12);
}

#[test]
fn both_channels_of_the_two_mismatch_case_are_recovered() {
    let mismatch = vec![
        Mismatch {
            gain: 1.5,
            ..Mismatch::none(G12)
        },
        Mismatch {
            time_constant: 2.0,
            ..Mismatch::none(G21)
        },
    ];
    let record = wood_berry(&mismatch, 5000, 4);
    let g12 = estimated(fit(&record, G12, &wood_berry_noise(0)));
    assert!(g12.gain.contains(-18.9 * 1.5), "{:?}", g12.gain);
    assert!(
        (g12.time_constant.value / 21.0 - 1.0).abs() < 0.15,
        "{:?}",
        g12.time_constant
    );
    approx::assert_abs_diff_eq!(g12.dead_time, 3.0, epsilon = 1e-12);
    let g21 = estimated(fit(&record, G21, &wood_berry_noise(1)));
    // τ is the loosely determined parameter in closed loop (the interval is about
    // ±14 % here): one seed is checked to 15 %, the median over seeds is the
    // accuracy test.
    assert!(
        (g21.time_constant.value / 21.8 - 1.0).abs() < 0.15,
        "{:?}",
        g21.time_constant
    );
    assert!(g21.gain.contains(6.6), "{:?}", g21.gain);
    approx::assert_abs_diff_eq!(g21.dead_time, 7.0, epsilon = 1e-12);
}

/// Coverage of the 95 % gain interval over 20 seeds at N = 5000: at least 16
/// (P(≤ 15 | p = 0.95) ≈ 3e-4). With the noise filter left out (white residuals
/// assumed, `noise = []`) the fit is the output-error method, biased under
/// feedback with coloured noise, and its intervals are too narrow: this test goes
/// red (mutation tried; see the report of issue 24).
#[test]
fn the_gain_interval_covers_the_truth_over_seeds() {
    let truth = 6.6 * 1.5;
    let mut covered = 0;
    let mut ratios = Vec::new();
    for seed in 0..20 {
        let record = wood_berry(&g21_gain(), 5000, 100 + seed);
        let e = estimated(fit(&record, G21, &wood_berry_noise(1)));
        covered += usize::from(e.gain.contains(truth));
        ratios.push(e.gain.value / 6.6);
    }
    ratios.sort_by(f64::total_cmp);
    let median = (ratios[9] + ratios[10]) / 2.0;
    eprintln!("covered {covered} of 20, median {median}, ratios {ratios:?}");
    assert!(covered >= 16, "covered {covered} of 20, ratios {ratios:?}");
    assert!((median / 1.5 - 1.0).abs() < 0.02, "median ratio {median}");
}
