//! The joint Granger rule.

use crate::common::{diagnose_lags, joint_lags};
use causality::{GrangerSettings, NoiseReference, Verdict, VerdictSettings};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::common::{simulate_arx, white};

fn settings(order: usize) -> GrangerSettings {
    GrangerSettings {
        max_order: order,
        test_order: order,
        ..GrangerSettings::default()
    }
}

#[test]
fn with_one_input_the_joint_test_is_the_pairwise_full_f_test() {
    let (x, z) = simulate_arx(11, 1500, &[0.6], &[0.3], 2, 0.5);
    let s = settings(5);
    let reference = NoiseReference::Configured(vec![vec![0.6]]);
    let pairwise = diagnose_lags(
        &causality::Data::new(std::slice::from_ref(&x), std::slice::from_ref(&z)),
        &[vec![2]],
        &reference,
        &s,
    )
    .unwrap();
    let joint = joint_lags(
        &causality::Data::new(&[x], &[z]),
        &[vec![2]],
        &reference,
        &s,
        &VerdictSettings::default(),
    )
    .unwrap();
    let block = &joint.outputs[0].blocks[0];
    approx::assert_relative_eq!(
        block.f_stat,
        pairwise.granger[0].sweep.full.f_stat[4],
        max_relative = 1e-9
    );
    approx::assert_relative_eq!(
        block.p_value,
        pairwise.granger[0].sweep.full.p_value[4],
        max_relative = 1e-6
    );
    approx::assert_relative_eq!(
        joint.outputs[0].wald.unwrap(),
        pairwise.assistant[0].wald,
        max_relative = 1e-9
    );
    assert_eq!(joint.located, vec![causality::Channel::new(0, 0)]);
    assert_eq!(joint.verdicts[0].verdict, Verdict::Located);
}

/// `x` driven by `z1` only; `z2 = 0.8 z1 + w` is correlated with `z1`.
fn confounded(seed: u64, n: usize, b2: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let z1 = white(&mut rng, n, 1.0);
    let w = white(&mut rng, n, 1.0);
    let e = white(&mut rng, n, 1.0);
    let z2: Vec<f64> = z1.iter().zip(&w).map(|(a, b)| 0.8 * a + b).collect();
    let mut x = vec![0.0; n];
    for t in 1..n {
        x[t] = 0.5 * x[t - 1] + 0.5 * z1[t - 1] + b2 * z2[t - 1] + e[t];
    }
    (x, z1, z2)
}

#[test]
fn the_joint_rule_separates_what_pairwise_tests_confound() {
    let s = settings(3);
    let reference = NoiseReference::Configured(vec![vec![0.5]]);
    let lags = [vec![1, 1]];
    let (x, z1, z2) = confounded(21, 3000, 0.0);
    let pairwise = diagnose_lags(
        &causality::Data::new(std::slice::from_ref(&x), &[z1.clone(), z2.clone()]),
        &lags,
        &reference,
        &s,
    )
    .unwrap();
    assert!(
        pairwise.granger[0].causal && pairwise.granger[1].causal,
        "both pairs test causal"
    );
    let joint = joint_lags(
        &causality::Data::new(&[x], &[z1, z2]),
        &lags,
        &reference,
        &s,
        &VerdictSettings::default(),
    )
    .unwrap();
    assert_eq!(
        joint.located,
        vec![causality::Channel::new(0, 0)],
        "{:#?}",
        joint.outputs
    );
    assert_eq!(joint.verdicts[0].verdict, Verdict::Located);
    assert!(joint.outputs[0].wald_p.unwrap() > 0.01);

    // Both inputs drive x: both blocks located.
    let (x, z1, z2) = confounded(22, 3000, -0.4);
    let joint = joint_lags(
        &causality::Data::new(&[x], &[z1, z2]),
        &lags,
        &reference,
        &s,
        &VerdictSettings::default(),
    )
    .unwrap();
    assert_eq!(
        joint.located,
        vec![causality::Channel::new(0, 0), causality::Channel::new(0, 1)]
    );
}

#[test]
fn located_blocks_with_a_rejected_noise_model_are_ambiguous() {
    // The reference is wrong (0.0 instead of 0.5): the joint AR part rejects it.
    let s = settings(3);
    let (x, z1, z2) = confounded(23, 3000, 0.0);
    let joint = joint_lags(
        &causality::Data::new(&[x], &[z1, z2]),
        &[vec![1, 1]],
        &NoiseReference::Configured(vec![vec![0.0]]),
        &s,
        &VerdictSettings::default(),
    )
    .unwrap();
    assert!(joint.outputs[0].wald_p.unwrap() < 1e-6);
    assert_eq!(joint.verdicts[0].verdict, Verdict::Ambiguous);
    // Without a reference there is no Wald check: located, keys null.
    let (x, z1, z2) = confounded(23, 3000, 0.0);
    let joint = joint_lags(
        &causality::Data::new(&[x], &[z1, z2]),
        &[vec![1, 1]],
        &NoiseReference::None,
        &s,
        &VerdictSettings::default(),
    )
    .unwrap();
    assert_eq!(joint.verdicts[0].verdict, Verdict::Located);
    let json = serde_json::to_value(&joint).unwrap();
    assert!(json["outputs"][0]["wald"].is_null());
    assert_eq!(json["located"], serde_json::json!([[1, 1]]));
}

#[test]
fn too_short_for_the_joint_model_is_refused_with_the_count() {
    let (x, z1, z2) = confounded(24, 80, 0.0);
    let err = joint_lags(
        &causality::Data::new(&[x], &[z1, z2]),
        &[vec![1, 1]],
        &NoiseReference::None,
        &settings(3),
        &VerdictSettings::default(),
    )
    .unwrap_err();
    assert!(err.to_string().contains("joint ARX(3)"), "{err}");
}

/// A joint model too wide for memory (100 inputs at order 100: 10 100 columns,
/// a 1.2 GB block of its QR) is refused by name before any lagged sum is formed.
#[test]
fn a_joint_model_over_the_memory_limit_is_refused_by_name() {
    let inputs = 100;
    let n = 10 * 100 * (1 + inputs) + 200;
    let mut rng = ChaCha8Rng::seed_from_u64(25);
    let x = white(&mut rng, n, 1.0);
    let z: Vec<Vec<f64>> = (0..inputs).map(|_| white(&mut rng, n, 1.0)).collect();
    let err = joint_lags(
        &causality::Data::new(std::slice::from_ref(&x), &z),
        &[vec![1; inputs]],
        &NoiseReference::None,
        &settings(100),
        &VerdictSettings::default(),
    )
    .unwrap_err();
    assert!(
        matches!(err, causality::CausalityError::MemoryLimit { .. }),
        "{err}"
    );
    let text = err.to_string();
    assert!(text.contains("joint ARX(100) on 100 inputs"), "{text}");
    assert!(text.contains("10102 columns"), "{text}");
}
