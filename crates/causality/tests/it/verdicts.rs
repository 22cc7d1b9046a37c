//! Verdicts and margins of the Granger rules.

use crate::common::diagnose_lags;
use causality::{
    AssistantPair, GrangerSettings, NoiseReference, Verdict, VerdictSettings, granger_verdicts,
    wald_verdict,
};

use crate::common::simulate_arx;

fn candidate(input: usize, wald: f64, wald_p: f64) -> AssistantPair {
    AssistantPair {
        output: 0,
        input,
        ar_coefficients: vec![],
        standard_errors: vec![],
        reference: vec![],
        over_limit: 0,
        wald,
        wald_p,
        located_paper: true,
        located_wald: false,
    }
}

#[test]
fn a_near_tie_of_wald_statistics_is_ambiguous_not_a_pick() {
    // A 3 × 2 plant seen in a sweep: W = 35.38 for G11 and 35.60 for G12, n_t = 20
    // (p = P(χ²_20 > W) ≈ 0.018, 0.017: neither rejects at 0.01).
    let g11 = candidate(0, 35.38, causality::chi_square_survival(35.38, 20.0));
    let g12 = candidate(1, 35.60, causality::chi_square_survival(35.60, 20.0));
    let v = wald_verdict(0, &[&g12, &g11], &VerdictSettings::default());
    assert_eq!(v.verdict, Verdict::Ambiguous);
    assert_eq!(v.inputs, vec![0, 1]);
    approx::assert_relative_eq!(v.margin.unwrap(), 35.60 / 35.38, max_relative = 1e-12);
}

#[test]
fn a_clear_wald_pick_is_located() {
    // Wood-Berry G21 × 1.5 (docs/reproduction.md): W = 15.43 (p 0.75) against 201.22.
    let g21 = candidate(0, 15.43, 0.7513);
    let g22 = candidate(1, 201.22, 6.5e-32);
    let v = wald_verdict(1, &[&g21, &g22], &VerdictSettings::default());
    assert_eq!(v.verdict, Verdict::Located);
    assert_eq!(v.inputs, vec![0]);
    approx::assert_relative_eq!(v.margin.unwrap(), 201.22 / 15.43, max_relative = 1e-12);
}

#[test]
fn every_decision_path_of_the_wald_verdict() {
    let settings = VerdictSettings::default();
    // Far apart in W but both accept the noise model: not separated at α.
    let a = candidate(0, 10.0, 0.96);
    let b = candidate(1, 30.0, 0.07);
    let v = wald_verdict(0, &[&a, &b], &settings);
    assert_eq!((v.verdict, v.inputs), (Verdict::Ambiguous, vec![0, 1]));
    // Even the smallest W rejects: every candidate is listed, ambiguous.
    let a = candidate(0, 80.0, 1e-9);
    let b = candidate(1, 400.0, 1e-70);
    let v = wald_verdict(0, &[&a, &b], &settings);
    assert_eq!((v.verdict, v.inputs), (Verdict::Ambiguous, vec![0, 1]));
    // A single candidate that rejects is ambiguous too; one that accepts is located.
    let v = wald_verdict(0, &[&a], &settings);
    assert_eq!((v.verdict, v.margin), (Verdict::Ambiguous, None));
    let ok = candidate(1, 12.0, 0.9);
    let v = wald_verdict(0, &[&ok], &settings);
    assert_eq!((v.verdict, v.inputs), (Verdict::Located, vec![1]));
    // Just outside the factor: located; just inside: ambiguous.
    let best = candidate(0, 10.0, 0.96);
    let outside = candidate(1, 20.5, 0.005);
    let inside = candidate(1, 19.5, 0.005);
    assert_eq!(
        wald_verdict(0, &[&best, &outside], &settings).verdict,
        Verdict::Located
    );
    assert_eq!(
        wald_verdict(0, &[&best, &inside], &settings).verdict,
        Verdict::Ambiguous
    );
    // No candidate: none.
    assert_eq!(wald_verdict(0, &[], &settings).verdict, Verdict::None);
}

#[test]
fn f_test_verdict_is_ambiguous_near_the_corrected_alpha() {
    let settings = GrangerSettings {
        max_order: 4,
        test_order: 4,
        ..GrangerSettings::default()
    };
    let verdicts = VerdictSettings::default();
    // A strong effect: located far from the threshold.
    let (x, z) = simulate_arx(3, 2000, &[0.5], &[0.6], 1, 0.0);
    let d = diagnose_lags(
        &causality::Data::new(&[x], &[z]),
        &[vec![1]],
        &NoiseReference::Configured(vec![vec![0.5]]),
        &settings,
    )
    .unwrap();
    let v = granger_verdicts(&d, &settings, &verdicts);
    assert_eq!(v.f_test[0].verdict, Verdict::Located);
    assert!(v.f_test[0].margin.unwrap() > 1.0);
    assert_eq!(v.wald[0].verdict, Verdict::Located);
    assert_eq!(v.paper[0].verdict, Verdict::Located);
    // No effect: none, and no assistant verdicts (no mismatched output).
    let (x, z) = simulate_arx(4, 2000, &[0.5], &[], 1, 0.0);
    let d = diagnose_lags(
        &causality::Data::new(&[x], &[z]),
        &[vec![1]],
        &NoiseReference::Configured(vec![vec![0.5]]),
        &settings,
    )
    .unwrap();
    let v = granger_verdicts(&d, &settings, &verdicts);
    let p = d.granger[0].sweep.full.p_value[3];
    let expected = if causality::near_threshold(p, d.pair_alpha, 10.0) {
        Verdict::Ambiguous
    } else {
        Verdict::None
    };
    assert_eq!(v.f_test[0].verdict, expected, "p = {p}");
    assert!(v.wald.is_empty() && v.paper.is_empty());
    // Search a weak effect whose p lands in the band [α/10, 10 α]: ambiguous.
    let found = (0..200u64).find_map(|seed| {
        let (x, z) = simulate_arx(seed, 600, &[0.5], &[0.12], 1, 0.0);
        let d = diagnose_lags(
            &causality::Data::new(&[x], &[z]),
            &[vec![1]],
            &NoiseReference::None,
            &settings,
        )
        .unwrap();
        let p = d.granger[0].sweep.full.p_value[3];
        causality::near_threshold(p, d.pair_alpha, 10.0).then_some(d)
    });
    let d = found.expect("a seed with p in the band");
    let v = granger_verdicts(&d, &settings, &verdicts);
    assert_eq!(v.f_test[0].verdict, Verdict::Ambiguous);
    assert!(v.f_test[0].margin.unwrap() <= 1.0);
}

#[test]
fn verdicts_serialize_one_based_with_lowercase_names() {
    let a = candidate(1, 12.0, 0.9);
    let v = wald_verdict(2, &[&a], &VerdictSettings::default());
    let json = serde_json::to_value(&v).unwrap();
    assert_eq!(
        json,
        serde_json::json!({"output": 3, "verdict": "located", "inputs": [2], "margin": null})
    );
}

#[test]
fn p_value_verdict_of_hand_made_tests() {
    use causality::{Verdict, p_value_verdict};
    let alpha = 0.0025;
    // p = 1e-8 (5.4 decades below α) and p = 0.5 (2.3 decades above): located.
    let v = p_value_verdict(1, [(0, 1e-8, true), (1, 0.5, false)], alpha, 10.0);
    assert_eq!(
        (v.output, v.verdict, v.inputs.clone()),
        (1, Verdict::Located, vec![0])
    );
    let expected = (0.5_f64 / alpha).log10();
    assert!((v.margin.unwrap() - expected).abs() < 1e-12);
    // p within a factor 10 of α: ambiguous, whatever is significant.
    let v = p_value_verdict(0, [(0, 1e-8, true), (1, 0.01, false)], alpha, 10.0);
    assert_eq!(v.verdict, Verdict::Ambiguous);
    let v = p_value_verdict(0, [(0, 0.9, false)], alpha, 10.0);
    assert_eq!((v.verdict, v.inputs.len()), (Verdict::None, 0));
    let v = p_value_verdict(0, std::iter::empty(), alpha, 10.0);
    assert_eq!((v.verdict, v.margin), (Verdict::None, None));
}

/// The Wald rule's candidates are the causal inputs. When another input of the
/// output has its p-value in the F-test's band (not causal, but not clearly
/// not), the candidate set is undecided: the verdict is `ambiguous` and lists
/// that input too, however clear the Wald pick among the candidates.
#[test]
fn an_input_at_the_threshold_makes_the_wald_pick_ambiguous() {
    let settings = GrangerSettings {
        max_order: 4,
        test_order: 4,
        ..GrangerSettings::default()
    };
    let verdicts = VerdictSettings::default();
    let found = (0..400u64).find_map(|seed| {
        let (x1, z1) = simulate_arx(seed, 1500, &[0.5], &[0.6], 1, 0.0);
        let (_, z2) = simulate_arx(seed + 10_000, 1500, &[0.5], &[], 1, 0.0);
        // y = the z1 channel + a weak z2 channel: z2 is the input at the edge.
        let x: Vec<f64> = (0..x1.len())
            .map(|t| x1[t] + if t > 0 { 0.1 * z2[t - 1] } else { 0.0 })
            .collect();
        let d = diagnose_lags(
            &causality::Data::new(&[x], &[z1, z2]),
            &[vec![1, 1]],
            &NoiseReference::Configured(vec![vec![0.5]]),
            &settings,
        )
        .unwrap();
        let p2 = d.granger[1].sweep.full.p_value[3];
        let alone = wald_verdict(0, &d.assistant.iter().collect::<Vec<_>>(), &verdicts);
        (d.granger[0].causal
            && !d.granger[1].causal
            && causality::near_threshold(p2, d.pair_alpha, 10.0)
            && alone.verdict == Verdict::Located)
            .then_some((d, alone))
    });
    let (d, alone) = found.expect("a seed with z2's p-value in the band");
    assert_eq!(alone.inputs, [0]);
    let v = granger_verdicts(&d, &settings, &verdicts);
    assert_eq!(v.f_test[0].verdict, Verdict::Ambiguous);
    assert_eq!(v.wald[0].verdict, Verdict::Ambiguous);
    assert_eq!(v.wald[0].inputs, [0, 1]);
    assert_eq!(v.paper[0].verdict, Verdict::Ambiguous);
}
