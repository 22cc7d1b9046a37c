//! Known answers: a dead time of 8 samples is seen by the `full` window at order 20
//! and by `paper-1` only when it starts at the right lag.

use crate::common::diagnose_lags;
use causality::{GrangerSettings, NoiseReference};

use crate::common::simulate_arx;

#[test]
fn dead_time_eight_is_found_by_full_window_but_not_by_paper1_at_lag_one() {
    // White z (no autocorrelation), so z(t−1) says nothing about z(t−8).
    let (x, z) = simulate_arx(3, 3000, &[0.7], &[0.5], 8, 0.0);
    let settings = GrangerSettings::default();
    let diagnosis = diagnose_lags(
        &causality::Data::new(std::slice::from_ref(&x), std::slice::from_ref(&z)),
        &[vec![1]],
        &NoiseReference::None,
        &settings,
    )
    .unwrap();
    let pair = &diagnosis.granger[0];
    let alpha = diagnosis.pair_alpha;
    assert!(pair.causal);
    assert!(pair.sweep.full.p_value[19] < alpha);
    assert!(pair.sweep.paper1.p_value[19] > alpha);
    assert!(pair.sweep.paper2.p_value[19] > alpha);
    // Below order 8 the full window does not reach the dead time either.
    assert!(pair.sweep.full.p_value[6] > alpha);
    assert!(pair.sweep.full.p_value[7] < alpha);

    // Started at the nominal lag s = d + 1 = 8, paper-1 sees it.
    let at_eight = diagnose_lags(
        &causality::Data::new(&[x], &[z]),
        &[vec![8]],
        &NoiseReference::None,
        &settings,
    )
    .unwrap();
    assert!(at_eight.granger[0].sweep.paper1.p_value[19] < alpha);
    assert!(at_eight.assistant.is_empty());
    assert!(at_eight.located.granger.is_empty() && at_eight.located.granger_wald.is_empty());
    assert_eq!(at_eight.mismatched_outputs, vec![0]);
}
