//! Whole runs: simulate under MPC, diagnose by every method.

use causality::Verdict;
use plant::Channel;
use scenarios::{Scenario, builtin};

fn g(output: usize, input: usize) -> Channel {
    Channel::new(output - 1, input - 1)
}

#[test]
fn healthy_plant_locates_nothing_by_granger() {
    let report = builtin("wood-berry-healthy").unwrap().run().unwrap().report;
    assert_eq!(report.located.granger, Some(vec![]), "{:?}", report.located);
    assert_eq!(
        report.located.granger_wald,
        Some(vec![]),
        "{:?}",
        report.located
    );
    assert!(report.mismatched_outputs.is_empty());
    assert_eq!(report.truth, Some(vec![]));
    assert_eq!(report.effective_samples, 4980);
}

#[test]
fn g21_gain_mismatch_is_located_exactly_by_both_granger_rules() {
    let outcome = builtin("wood-berry-g21-gain").unwrap().run().unwrap();
    let report = outcome.report;
    assert_eq!(report.located.granger, Some(vec![g(2, 1)]));
    assert_eq!(report.located.granger_wald, Some(vec![g(2, 1)]));
    assert_eq!(report.mismatched_outputs, vec![1]);
    // The controller ran the unconstrained loop on the fast path throughout.
    let c = report.controller.unwrap();
    assert_eq!((c.fast_path, c.qp_solves, c.failed_steps), (5500, 0, 0));
    // Decussation is computed and reported, whatever it finds.
    let json = serde_json::to_value(&report).unwrap();
    let d = report.decussation.unwrap();
    assert_eq!(d.mqi.len(), 2);
    assert!(d.mqi.iter().all(|m| m.is_finite() && *m > 0.0));

    // A clear case stays located: W(G21) far below W(G22), and G21 accepts.
    let wald = report.verdicts.granger_wald.as_ref().unwrap();
    assert_eq!(wald.len(), 1);
    assert_eq!(wald[0].verdict, Verdict::Located);
    assert_eq!(wald[0].inputs, vec![0]);
    assert!(wald[0].margin.unwrap() > 2.0);
    // Partial correlation locates G21 too.
    assert_eq!(report.located.partial_correlation, Some(vec![g(2, 1)]));
    // The joint design is rank deficient in this closed loop: null with a note.
    assert!(report.joint.is_none() && report.located.granger_joint.is_none());
    assert!(report.notes.iter().any(|n| n.contains("rank deficient")));
    // Leave-one-out MQI: removing G21 does NOT recover MQI(2) the most — removing
    // a gain-mismatched channel adds the whole true channel 1.5 ĝ21 u1 to ds_2,
    // removing G22 adds ĝ22 u2 and keeps only the error 0.5 ĝ21 u1 (docs/reproduction.md).
    let loo = report.leave_one_out.as_ref().unwrap();
    assert!(loo.mqi[1][0] < loo.mqi[1][1], "{:?}", loo.mqi);
    assert!(loo.mqi[1].iter().all(|m| *m < loo.mqi_refit[1]));
    // MQI(2) = 0.952 is within 0.01 of the threshold: both MQI rules say ambiguous.
    let decussation_verdicts = report.verdicts.decussation.as_ref().unwrap();
    assert_eq!(decussation_verdicts[1].verdict, Verdict::Ambiguous);
    // Stable JSON keys, null where a method did not run.
    for key in [
        "granger",
        "granger_wald",
        "granger_joint",
        "partial_correlation",
        "decussation",
        "decussation_loo",
    ] {
        assert!(json["located"].get(key).is_some(), "located.{key}");
        assert!(json["verdicts"].get(key).is_some(), "verdicts.{key}");
    }
    assert!(json["joint"].is_null() && json["verdicts"]["granger_joint"].is_null());
    assert_eq!(json["verdicts"]["granger_wald"][0]["verdict"], "located");
    assert_eq!(
        json["located"]["partial_correlation"],
        serde_json::json!([[2, 1]])
    );
}

#[test]
fn two_mismatches_are_both_located_by_both_granger_rules() {
    let report = builtin("wood-berry-g12-gain-g21-tau")
        .unwrap()
        .run()
        .unwrap()
        .report;
    assert_eq!(report.located.granger, Some(vec![g(1, 2), g(2, 1)]));
    assert_eq!(report.located.granger_wald, Some(vec![g(1, 2), g(2, 1)]));
    assert_eq!(report.truth, Some(vec![g(1, 2), g(2, 1)]));
}

#[test]
fn constrained_scenario_makes_clarabel_work_and_still_locates_g21() {
    let report = builtin("wood-berry-constrained")
        .unwrap()
        .run()
        .unwrap()
        .report;
    let c = report.controller.unwrap();
    let share = c.qp_solves as f64 / (c.qp_solves + c.fast_path) as f64;
    assert!(
        share > 0.1,
        "constraints active in only {:.1} % of samples",
        100.0 * share
    );
    assert_eq!((c.failed_steps, c.polish_fallbacks), (0, 0));
    assert!(c.warm_starts * 2 > c.qp_solves, "{c:?}");
    assert_eq!(report.located.granger_wald, Some(vec![g(2, 1)]));
    assert_eq!(report.located.granger, Some(vec![g(2, 1)]));
}

#[test]
fn a_three_by_three_process_with_fractional_dead_times_locates_its_mismatch() {
    let text = include_str!("../../test_data/three-by-three.toml");
    let scenario = Scenario::from_toml(text, "three-by-three.toml").unwrap();
    let discrete = scenario.model.matrix.discretize();
    assert!(
        discrete.channel(Channel::new(0, 1)).fractional,
        "1.3 min at Ts = 0.5 is 2.6 samples"
    );
    let report = scenario.run().unwrap().report;
    assert_eq!(report.truth, Some(vec![g(3, 2)]));
    assert_eq!(report.located.granger_wald, Some(vec![g(3, 2)]));
    assert_eq!(report.located.granger, Some(vec![g(3, 2)]));
}

#[test]
fn same_seed_same_report_other_seed_other_numbers() {
    let mut scenario = builtin("wood-berry-g21-gain").unwrap();
    scenario.simulation.samples = 1500;
    scenario.simulation.burn_in = 100;
    let a = serde_json::to_string(&scenario.run().unwrap().report).unwrap();
    let b = serde_json::to_string(&scenario.run().unwrap().report).unwrap();
    assert_eq!(a, b);
    scenario.simulation.seed = 2;
    let c = serde_json::to_string(&scenario.run().unwrap().report).unwrap();
    assert_ne!(a, c);
}

#[test]
fn an_unstable_loop_is_reported_as_diverged_not_diagnosed() {
    let text = include_str!("../../scenarios/wood-berry-g21-gain.toml")
        .replace("gain = 1.5", "gain = -3.0");
    let scenario = Scenario::from_toml(&text, "unstable").unwrap();
    let err = scenario.run().unwrap_err();
    assert!(
        matches!(err, scenarios::ScenarioError::Diverged { .. }),
        "expected divergence, got {err}"
    );
    assert!(err.to_string().contains("diverged at sample"), "{err}");
}

#[test]
fn paper_cases_are_located_exactly_over_ten_seeds() {
    for name in [
        "wood-berry-healthy",
        "wood-berry-g21-gain",
        "wood-berry-g12-gain-g21-tau",
    ] {
        let mut scenario = builtin(name).unwrap();
        for seed in 2..=11 {
            scenario.simulation.seed = seed;
            let report = scenario.run().unwrap().report;
            let truth = report.truth.clone();
            assert_eq!(
                report.located.granger_wald, truth,
                "{name}, seed {seed}: Wald"
            );
            assert_eq!(
                report.located.granger, truth,
                "{name}, seed {seed}: paper rule"
            );
        }
    }
}

#[test]
fn two_mismatches_in_one_output_flag_that_output_and_blame_no_other_channel() {
    let text = include_str!("../../scenarios/wood-berry-g21-gain.toml").replace(
        "[[mismatch]]                  # plant = model with these changes\n\
         output = 2\ninput = 1\ngain = 1.5",
        "[[mismatch]]\noutput = 1\ninput = 1\ngain = 1.5\n\n\
         [[mismatch]]\noutput = 1\ninput = 2\ngain = 0.6",
    );
    let mut scenario = Scenario::from_toml(&text, "two-in-y1").unwrap();
    assert_eq!(scenario.truth(), vec![g(1, 1), g(1, 2)]);
    for seed in 1..=3 {
        scenario.simulation.seed = seed;
        let report = scenario.run().unwrap().report;
        assert_eq!(report.mismatched_outputs, vec![0], "seed {seed}");
        let truth = scenario.truth();
        for located in [&report.located.granger, &report.located.granger_wald] {
            let located = located.as_ref().unwrap();
            assert!(
                located.iter().all(|c| truth.contains(c)),
                "seed {seed}: {located:?} blames a healthy channel"
            );
        }
        // The Wald rule names one input of y1 (the smallest W); which one is the
        // subject of the joint rule, not of this test.
        assert_eq!(report.located.granger_wald.as_ref().unwrap().len(), 1);
        // Even the smallest W rejects the noise model: ambiguous, both listed.
        let wald = &report.verdicts.granger_wald.as_ref().unwrap()[0];
        assert_eq!(wald.verdict, Verdict::Ambiguous, "seed {seed}");
        assert_eq!(wald.inputs, vec![0, 1], "seed {seed}");
    }
}
