//! The counting, Wilson's interval, magnitudes and the prefix runs of a sweep.

use std::sync::atomic::AtomicBool;

use approx::assert_abs_diff_eq;
use causality::{OutputVerdict, Verdict};
use plant::Channel;

use super::run::prefix_window;
use super::*;
use crate::report::{Report, diagnose};

fn g(output: usize, input: usize) -> Channel {
    Channel::new(output - 1, input - 1)
}

#[test]
fn wilson_matches_newcombes_published_intervals() {
    // Newcombe (1998), Statistics in Medicine 17:857, Table II, method 3 (score
    // interval without continuity correction), to 4 decimals.
    for (k, n, lo, hi) in [
        (81, 263, 0.2553, 0.3662),
        (15, 148, 0.0624, 0.1605),
        (0, 20, 0.0, 0.1611),
        (1, 29, 0.0061, 0.1718),
    ] {
        let (l, h) = wilson(k, n, Z_95).expect("trials");
        assert_abs_diff_eq!(l, lo, epsilon = 5e-5);
        assert_abs_diff_eq!(h, hi, epsilon = 5e-5);
    }
}

#[test]
fn wilson_is_symmetric_bounded_and_undefined_without_trials() {
    assert_eq!(wilson(0, 0, Z_95), None);
    let (lo, hi) = wilson(100, 100, Z_95).expect("trials");
    assert_abs_diff_eq!(hi, 1.0, epsilon = 1e-15);
    // 1 − upper bound of 0/100: n/(n + z²).
    assert_abs_diff_eq!(lo, 100.0 / (100.0 + Z_95 * Z_95), epsilon = 1e-12);
    let (l3, h3) = wilson(3, 10, Z_95).expect("trials");
    let (l7, h7) = wilson(7, 10, Z_95).expect("trials");
    assert_abs_diff_eq!(l3, 1.0 - h7, epsilon = 1e-12);
    assert_abs_diff_eq!(h3, 1.0 - l7, epsilon = 1e-12);
    // z = 0 gives the point estimate.
    let (l, h) = wilson(3, 10, 0.0).expect("trials");
    assert_abs_diff_eq!(l, 0.3, epsilon = 1e-15);
    assert_abs_diff_eq!(h, 0.3, epsilon = 1e-15);
}

/// `compare` of `located` with a verdict per located output: `ambiguous` makes
/// every one of them ambiguous, else located.
fn compare_verdicts(
    located: &[Channel],
    flagged: &[usize],
    ambiguous: bool,
    truth: &[Channel],
) -> Outcome {
    let mut outputs: Vec<usize> = located.iter().map(|c| c.output).collect();
    outputs.dedup();
    let kind = if ambiguous {
        Verdict::Ambiguous
    } else {
        Verdict::Located
    };
    let verdicts: Vec<OutputVerdict> = outputs
        .iter()
        .map(|&o| {
            let inputs: Vec<usize> = located
                .iter()
                .filter(|c| c.output == o)
                .map(|c| c.input)
                .collect();
            verdict(o, kind, &inputs)
        })
        .collect();
    let answer = Answer {
        located,
        flagged,
        verdicts: Some(&verdicts),
    };
    compare(answer, truth)
}

#[test]
fn compare_counts_each_rate_on_hand_made_answers() {
    let truth = [g(2, 1)];
    let o = compare_verdicts(&[g(2, 1)], &[1], false, &truth);
    assert_eq!(
        o,
        Outcome {
            detected: true,
            exact: true,
            false_channel: false,
            ambiguous: false,
            confident_false: false,
        }
    );
    // One right and one wrong channel: detected, not exact, a false channel.
    let o = compare_verdicts(&[g(2, 1), g(2, 2)], &[1], true, &truth);
    assert!(o.detected && !o.exact && o.false_channel && o.ambiguous);
    // Output flagged, input not located: detected only.
    let o = compare_verdicts(&[], &[1], false, &truth);
    assert!(o.detected && !o.exact && !o.false_channel);
    // The wrong output's channel: not detected, false channel.
    let o = compare_verdicts(&[g(1, 2)], &[0], false, &truth);
    assert!(!o.detected && !o.exact && o.false_channel);
    // A located channel's output counts as flagged even when not listed.
    assert!(compare_verdicts(&[g(2, 1)], &[], false, &truth).detected);
    // Two mismatches, one found: detected, not exact, nothing false.
    let two = [g(1, 2), g(2, 1)];
    let o = compare_verdicts(&[g(2, 1)], &[1], false, &two);
    assert!(o.detected && !o.exact && !o.false_channel);
    assert!(compare_verdicts(&[g(1, 2), g(2, 1)], &[0, 1], false, &two).exact);
    // Healthy plant: silence is exact; any channel is a false alarm; never detected.
    let o = compare_verdicts(&[], &[], false, &[]);
    assert!(o.exact && !o.detected && !o.false_channel);
    let o = compare_verdicts(&[g(1, 1)], &[0], false, &[]);
    assert!(!o.exact && !o.detected && o.false_channel);
}

#[test]
fn a_false_channel_is_confident_only_where_its_outputs_verdict_is_located() {
    let truth = [g(2, 1)];
    // A wrong channel named with a `located` verdict: confidently false.
    let o = compare_verdicts(&[g(2, 2)], &[1], false, &truth);
    assert!(o.false_channel && o.confident_false);
    // The same channel as an ambiguous candidate: false, not confident.
    let o = compare_verdicts(&[g(2, 1), g(2, 2)], &[1], true, &truth);
    assert!(o.false_channel && !o.confident_false && o.ambiguous);
    // Two outputs: the right one ambiguous, the wrong one located.
    let verdicts = [
        verdict(1, Verdict::Ambiguous, &[0, 1]),
        verdict(0, Verdict::Located, &[1]),
    ];
    let located = [g(2, 1), g(2, 2), g(1, 2)];
    let answer = Answer {
        located: &located,
        flagged: &[0, 1],
        verdicts: Some(&verdicts),
    };
    let o = compare(answer, &truth);
    assert!(o.ambiguous && o.confident_false);
    // Only the ambiguous output wrong: not confident.
    let answer = Answer {
        located: &located[..2],
        flagged: &[1],
        verdicts: Some(&verdicts[..1]),
    };
    assert!(!compare(answer, &truth).confident_false);
    // A method without verdicts (the band rule): every location is confident.
    let band = Answer {
        located: &[g(1, 1)],
        flagged: &[],
        verdicts: None,
    };
    let o = compare(band, &truth);
    assert!(o.confident_false && !o.ambiguous);
    // Right channels are never confidently false.
    assert!(!compare_verdicts(&[g(2, 1)], &[1], false, &truth).confident_false);
}

fn verdict(output: usize, verdict: Verdict, inputs: &[usize]) -> OutputVerdict {
    OutputVerdict {
        output,
        verdict,
        inputs: inputs.to_vec(),
        margin: None,
    }
}

/// A real report of a short run, to overwrite by hand.
fn short_report() -> Report {
    let mut scenario = crate::builtin("wood-berry-g21-gain").expect("built-in");
    scenario.simulation.samples = 1000;
    scenario.run().expect("runs").report
}

#[test]
fn outcomes_read_every_method_from_its_own_report_keys() {
    let mut report = short_report();
    let truth = [g(2, 1)];
    // F-test: its verdicts' inputs, flagged = mismatched outputs.
    report.verdicts.f_test = vec![
        verdict(0, Verdict::None, &[]),
        verdict(1, Verdict::Ambiguous, &[0, 1]),
    ];
    report.mismatched_outputs = vec![1];
    // Band rule: pairs with band_causal.
    for pair in &mut report.granger {
        pair.band_causal = pair.output == 0 && pair.input == 0;
    }
    report.located.granger = Some(vec![]);
    report.verdicts.granger = Some(vec![verdict(1, Verdict::None, &[])]);
    report.located.granger_wald = Some(vec![g(2, 1)]);
    report.verdicts.granger_wald = Some(vec![verdict(1, Verdict::Located, &[0])]);
    report.located.granger_joint = None;
    report.verdicts.granger_joint = None;
    report.located.partial_correlation = Some(vec![g(2, 1)]);
    report.verdicts.partial_correlation = Some(vec![verdict(1, Verdict::Ambiguous, &[0])]);
    report.located.decussation = Some(vec![]);
    report.verdicts.decussation = Some(vec![verdict(1, Verdict::None, &[])]);
    if let Some(d) = &mut report.decussation {
        d.abnormal_rows = vec![1];
    }
    report.located.decussation_loo = Some(vec![g(1, 1)]);
    report.verdicts.decussation_loo = Some(vec![verdict(0, Verdict::Located, &[0])]);

    let got = outcomes(&report, &truth);
    let at = |m: Method| got[m.index()];
    let f = at(Method::FTest).expect("always runs");
    assert!(f.detected && !f.exact && f.false_channel && f.ambiguous);
    let band = at(Method::Band).expect("always runs");
    assert!(!band.detected && band.false_channel && !band.ambiguous && band.confident_false);
    // Paper rule: mismatched output, input not located.
    let paper = at(Method::Granger).expect("ran");
    assert!(paper.detected && !paper.exact && !paper.false_channel);
    let wald = at(Method::GrangerWald).expect("ran");
    assert!(wald.exact && !wald.ambiguous);
    assert_eq!(at(Method::GrangerJoint), None);
    let partial = at(Method::PartialCorrelation).expect("ran");
    assert!(partial.exact && partial.ambiguous);
    // Decussation: an abnormal row with no abnormal column is a detection.
    let cross = at(Method::Decussation).expect("ran");
    assert!(cross.detected && !cross.exact && !cross.false_channel);
    let loo = at(Method::DecussationLoo).expect("ran");
    assert!(!loo.detected && loo.false_channel && loo.confident_false);
}

#[test]
fn counts_and_rows_turn_outcomes_into_rates_with_intervals() {
    let plan_cell = CellCounts {
        scenario: "s".to_owned(),
        magnitude: 1.5,
        samples: 1000,
        finished: 0,
        diverged: 0,
        methods: vec![Counts::default(); METHODS.len()],
    };
    let mut cell = plan_cell.clone();
    let truth = [g(2, 1)];
    let answers: [&[Channel]; 4] = [&[g(2, 1)], &[g(2, 1)], &[g(2, 2)], &[]];
    for located in answers {
        let mut methods = [None; METHODS.len()];
        methods[Method::GrangerWald.index()] = Some(compare_verdicts(located, &[1], false, &truth));
        cell.add(&RunResult::Diagnosed(methods));
    }
    cell.add(&RunResult::Diverged);
    assert_eq!((cell.finished, cell.diverged), (5, 1));
    let wald = cell.method(Method::GrangerWald);
    assert_eq!(
        wald,
        Counts {
            runs: 4,
            detected: 4,
            exact: 2,
            false_channel: 1,
            ambiguous: 0,
            confident_false: 1,
        }
    );
    let rows = rows(std::slice::from_ref(&cell));
    assert_eq!(rows.len(), METHODS.len());
    let row = rows
        .iter()
        .find(|r| r.method == "granger_wald")
        .expect("row");
    assert_eq!(row.runs, 4);
    assert_eq!(row.exact, Some(0.5));
    let (lo, hi) = wilson(2, 4, Z_95).expect("trials");
    assert_eq!((row.exact_lo, row.exact_hi), (Some(lo), Some(hi)));
    assert_eq!(row.false_channel, Some(0.25));
    assert_eq!(row.confident_false, Some(0.25));
    let (lo, hi) = wilson(1, 4, Z_95).expect("trials");
    assert_eq!(
        Rate::ConfidentFalse.of(row),
        [Some(0.25), Some(lo), Some(hi)]
    );
    // A method that never ran: no rate.
    let joint = rows
        .iter()
        .find(|r| r.method == "granger_joint")
        .expect("row");
    assert_eq!((joint.runs, joint.exact, joint.exact_lo), (0, None, None));
    // Merging is adding.
    let mut twice = cell.clone();
    twice.merge(&cell);
    assert_eq!(twice.method(Method::GrangerWald).exact, 4);
    assert_eq!(twice.finished, 10);
}

#[test]
fn a_magnitude_replaces_every_changed_factor() {
    let two = crate::builtin("wood-berry-g12-gain-g21-tau").expect("built-in");
    let scaled = at_magnitude(&two, 1.3).expect("valid");
    assert_abs_diff_eq!(scaled.mismatches[0].gain, 1.3);
    assert_abs_diff_eq!(scaled.mismatches[0].time_constant, 1.0);
    assert_abs_diff_eq!(scaled.mismatches[1].time_constant, 1.3);
    assert_abs_diff_eq!(scaled.mismatches[1].gain, 1.0);
    assert_eq!(effective_truth(&scaled), vec![g(1, 2), g(2, 1)]);
    let healthy = at_magnitude(&two, 1.0).expect("valid");
    assert!(effective_truth(&healthy).is_empty());
    assert!(healthy.plant().expect("plant") == healthy.model.matrix);

    // Dead time: plant θ = magnitude × model θ (G21's is 7).
    let mut delayed = two.clone();
    delayed.mismatches[1].time_constant = 1.0;
    delayed.mismatches[1].dead_time = 3.0;
    let scaled = at_magnitude(&delayed, 1.5).expect("valid");
    assert_abs_diff_eq!(scaled.mismatches[1].dead_time, 3.5);
    // Not on a channel without dead time.
    let mut zero = delayed.clone();
    zero.model.matrix = plant::TransferMatrix::from_parameters(
        &[vec![12.8, -18.9], vec![6.6, -19.4]],
        &[vec![16.7, 21.0], vec![10.9, 14.4]],
        &[vec![1.0, 3.0], vec![0.0, 3.0]],
        1.0,
    )
    .expect("valid model");
    let err = at_magnitude(&zero, 1.5).expect_err("nothing to scale");
    assert!(err.to_string().contains("G21"), "{err}");
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err = at_magnitude(&two, bad).expect_err("not a multiplier");
        assert!(err.to_string().starts_with("--magnitudes"), "{err}");
    }
}

#[test]
fn a_plan_checks_its_settings_and_sorts_them() {
    let g21 = || vec![crate::builtin("wood-berry-g21-gain").expect("built-in")];
    let plan = Plan::new(g21(), &[1.5, 1.0, 1.5], &[2000, 1000], 3, 7).expect("valid");
    assert_eq!(plan.magnitudes, vec![1.0, 1.5]);
    assert_eq!(plan.samples, vec![1000, 2000]);
    assert_eq!(plan.scenarios[0].simulation.samples, 2000);
    assert_eq!(plan.cells().len(), 4);
    let noise = vec![crate::builtin("wood-berry-noise-change").expect("built-in")];
    let plan = Plan::new(noise, &[1.0, 1.5, 2.0], &[1000], 1, 1).expect("valid");
    assert_eq!(plan.magnitudes_of(0), &[1.0]);
    assert_eq!(plan.cells().len(), 1);
    for (magnitudes, samples, runs, key) in [
        (&[0.0][..], &[1000][..], 1, "--magnitudes"),
        (&[][..], &[1000][..], 1, "--magnitudes"),
        (&[1.5][..], &[100][..], 1, "--samples"),
        (&[1.5][..], &[][..], 1, "--samples"),
        (&[1.5][..], &[1000][..], 0, "--runs"),
    ] {
        let err = Plan::new(g21(), magnitudes, samples, runs, 1).expect_err("invalid");
        assert!(err.to_string().starts_with(key), "{err}");
    }
}

#[test]
fn shards_cover_every_run_once() {
    for runs in [1, 7, 100] {
        for n in 1..=5 {
            let mut covered = Vec::new();
            for k in 1..=n {
                covered.extend(
                    Shard::new(ShardOf { index: k, count: n })
                        .expect("1 ≤ k ≤ n")
                        .runs(runs),
                );
            }
            assert_eq!(covered, (0..runs).collect::<Vec<_>>());
        }
    }
}

#[test]
fn seeds_are_the_mpm_run_seeds_of_data_and_baseline() {
    assert_eq!(run_seed(1, 0), 1);
    assert_eq!(run_seed(1, 3), 7);
    assert_eq!(run_seed(u64::MAX, 1), 1);
}

/// `simulate_run` of run 1 against `Scenario::run` at each length directly.
fn check_prefixes_against_direct_runs(name: &str, magnitude: f64, samples: &[usize]) {
    let mut scenario =
        at_magnitude(&crate::builtin(name).expect("built-in"), magnitude).expect("valid magnitude");
    let plan = Plan::new(vec![scenario.clone()], &[magnitude], samples, 2, 5).expect("valid");
    let results = simulate_run(
        &plan,
        RunOf {
            scenario: 0,
            run: 1,
        },
    )
    .expect("runs");
    assert_eq!(results.len(), samples.len());
    let mut long = at_magnitude(&plan.scenarios[0], magnitude).expect("valid");
    long.simulation.seed = run_seed(5, 1);
    let data = long.simulate_data().expect("runs");
    let base = long.simulate_baseline().expect("runs");
    for (&n, result) in plan.samples.iter().zip(&results) {
        scenario.simulation.samples = n;
        scenario.simulation.seed = run_seed(5, 1);
        let direct = scenario.run().expect("runs").report;
        assert_eq!(
            *result,
            RunResult::Diagnosed(outcomes(&direct, &effective_truth(&scenario))),
            "{name}, N = {n}"
        );
        // The whole diagnosis, not only its summary, is that of the direct run.
        let prefix = diagnose(
            &long.model,
            &prefix_window(&long, &data, n),
            Some(&prefix_window(&long, &base, n)),
        )
        .expect("diagnoses");
        assert_eq!(prefix.samples, direct.samples, "{name}, N = {n}");
        assert_eq!(prefix.located, direct.located);
        assert_eq!(prefix.verdicts, direct.verdicts);
        assert_eq!(prefix.granger.len(), direct.granger.len());
        for (a, b) in prefix.granger.iter().zip(&direct.granger) {
            assert_eq!(a.sweep.full.f_stat, b.sweep.full.f_stat);
        }
    }
}

#[test]
fn a_length_diagnoses_the_prefix_of_the_longest_run_as_mpm_run_would() {
    check_prefixes_against_direct_runs("wood-berry-g21-gain", 1.5, &[1000, 1400]);
}

#[test]
fn with_a_mismatch_onset_the_prefix_is_the_window_after_it() {
    // Onset at sample 3000, burn-in 500: N = 3600 analyses samples 3000..4100.
    check_prefixes_against_direct_runs("wood-berry-g21-onset", 1.5, &[3600, 4000]);
}

#[test]
fn a_cancelled_sweep_is_partial_and_counts_nothing_it_did_not_run() {
    let plan = Plan::new(
        vec![crate::builtin("wood-berry-g21-gain").expect("built-in")],
        &[1.0, 1.5],
        &[1000],
        4,
        1,
    )
    .expect("valid");
    let cancel = AtomicBool::new(true);
    let tally = sweep(
        &plan,
        0..4,
        &Control {
            cancel: &cancel,
            progress: &|| {},
        },
    )
    .expect("nothing fails");
    assert!(tally.partial);
    assert_eq!(tally.finished_runs, 0);
    assert_eq!(tally.cells.len(), 2);
    assert!(tally.cells.iter().all(|c| c.finished == 0));
}
