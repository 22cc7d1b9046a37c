//! The Granger diagnosis by the `gram` solver (the default) against the `qr`
//! reference on every built-in scenario: p-values of every pair, window and order
//! equal to 1e-8 relative, the same decisions and the same located sets of every
//! method.

use scenarios::{BUILTINS, GrangerPair, Report, Scenario, Solver, builtin};
use test_support::relative;

fn worst_p(gram: &GrangerPair, qr: &GrangerPair) -> f64 {
    let (g, q) = (&gram.sweep, &qr.sweep);
    [
        (&g.full.p_value, &q.full.p_value),
        (&g.paper1.p_value, &q.paper1.p_value),
        (&g.paper2.p_value, &q.paper2.p_value),
    ]
    .iter()
    .flat_map(|(a, b)| a.iter().zip(b.iter()).map(|(x, y)| relative(*x, *y)))
    .fold(0.0, f64::max)
}

fn assert_same_decisions(gram: &Report, qr: &Report, name: &str) {
    assert_eq!(gram.granger.len(), qr.granger.len(), "{name}");
    for (g, q) in gram.granger.iter().zip(&qr.granger) {
        let d = worst_p(g, q);
        assert!(
            d < 1e-8,
            "{name}: pair ({}, {}) p-values differ by {d:e}",
            g.output + 1,
            g.input + 1
        );
        assert_eq!(
            (g.causal, g.band_causal),
            (q.causal, q.band_causal),
            "{name}"
        );
        assert_eq!(q.sweep.solver, Solver::Qr, "{name}");
    }
    assert_eq!(gram.mismatched_outputs, qr.mismatched_outputs, "{name}");
    assert_eq!(gram.located, qr.located, "{name}");
    assert_eq!(gram.not_located, qr.not_located, "{name}");
    let verdicts = |r: &Report| {
        [
            &r.verdicts.granger,
            &r.verdicts.granger_wald,
            &r.verdicts.granger_joint,
        ]
        .map(|v| {
            v.as_ref().map(|list| {
                list.iter()
                    .map(|o| (o.output, o.verdict, o.inputs.clone()))
                    .collect::<Vec<_>>()
            })
        })
    };
    assert_eq!(verdicts(gram), verdicts(qr), "{name}");
    for (g, q) in gram.assistant.iter().zip(&qr.assistant) {
        let d = relative(g.wald_p, q.wald_p);
        assert!(d < 1e-8, "{name}: Wald p differs by {d:e}");
    }
}

#[test]
fn every_builtin_gives_the_same_diagnosis_with_both_solvers() {
    for found in BUILTINS {
        let mut scenario = builtin(found.name).unwrap();
        assert_eq!(scenario.model.analysis.granger.solver, Solver::Gram);
        let data = scenario.simulate_data().unwrap();
        let baseline = scenario.simulate_baseline().unwrap();
        let gram = scenario.diagnose_runs(&data, &baseline).unwrap();
        scenario.model.analysis.granger.solver = Solver::Qr;
        let qr = scenario.diagnose_runs(&data, &baseline).unwrap();
        assert_same_decisions(&gram, &qr, found.name);
    }
}

#[test]
fn the_solver_is_an_analysis_key() {
    let text = scenarios::find_builtin("wood-berry-g21-gain").unwrap().text;
    assert!(!text.contains("[analysis]"));
    let with = |value: &str| format!("{text}\n[analysis]\nsolver = \"{value}\"\n");
    let qr = Scenario::from_toml(&with("qr"), "x").unwrap();
    assert_eq!(qr.model.analysis.granger.solver, Solver::Qr);
    let gram = Scenario::from_toml(&with("gram"), "x").unwrap();
    assert_eq!(gram.model.analysis.granger.solver, Solver::Gram);
    let message = Scenario::from_toml(&with("lu"), "x")
        .unwrap_err()
        .to_string();
    assert!(
        message.contains("analysis.solver") && message.contains("\"gram\" or \"qr\""),
        "{message}"
    );
}
