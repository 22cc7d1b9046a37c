//! Closing the loop (issue 24): estimate the located channels, write the
//! corrected model, diagnose the same data against it — nothing is located.

use scenarios::{
    Channel, EstimateOptions, EstimateRule, ModelSpec, Window, corrected_model, diagnose,
    estimate_located, find_builtin,
};

/// Runs `name` at `seed`: simulate, diagnose (configured noise model, no
/// baseline), estimate, correct the model file, recompute `ds` with the
/// corrected model from the same `u`, `y`, diagnose again. Every estimated
/// channel's output is no longer mismatched (no causal pair) and nothing
/// estimated is located again; when the first diagnosis located every true
/// channel, the second locates nothing at all. A channel the first diagnosis
/// calls `ambiguous` has no estimate, so its output cannot be corrected.
/// Returns whether every true channel was estimated (and so the loop closed).
fn close_at(name: &str, seed: u64) -> bool {
    let builtin = find_builtin(name).unwrap();
    let mut scenario = scenarios::builtin(name).unwrap();
    scenario.simulation.seed = seed;
    let truth = scenario.truth();
    let data = scenario.simulate_data().unwrap();
    let window = scenario.window(&data);
    let report = diagnose(&scenario.model, &window, None).unwrap();
    let estimates = estimate_located(
        &scenario.model,
        &window,
        &report,
        &EstimateOptions::default(),
    )
    .unwrap();
    let estimated: Vec<Channel> = estimates.rows.iter().map(|r| r.estimate.channel).collect();
    assert!(
        estimated.iter().all(|c| truth.contains(c))
            && estimates
                .not_estimated
                .iter()
                .all(|n| n.kind == "ambiguous"),
        "{name} seed {seed}: {estimates:?}"
    );

    let text = corrected_model(builtin.text, &estimates, name).unwrap();
    let corrected = ModelSpec::from_toml(&text, "model-corrected.toml").unwrap();
    let ds =
        plant::estimated_disturbance(&corrected.matrix.discretize(), &data.inputs, &data.outputs)
            .unwrap();
    let again = Window::from_record(&data.inputs, &ds, scenario.window_start());
    let second = diagnose(&corrected, &again, None).unwrap();
    let located = second.located.granger_wald.clone().unwrap();
    for c in &estimated {
        assert!(
            !located.contains(c) && !second.mismatched_outputs.contains(&c.output),
            "{name} seed {seed}: {c} still mismatched after the correction {:?}",
            estimates.rows
        );
    }
    let complete = estimated == truth;
    if complete {
        assert_eq!(located, vec![], "{name} seed {seed}: {:?}", estimates.rows);
    }
    complete
}

/// [`close_at`] at seeds `0..10`; returns the seeds that closed completely.
fn close_the_loop(name: &str) -> usize {
    let closed = (0..10).filter(|&seed| close_at(name, seed)).count();
    eprintln!("{name}: {closed} of 10 seeds closed completely");
    closed
}

#[test]
fn the_corrected_g21_gain_model_locates_nothing_on_the_same_data() {
    assert_eq!(close_the_loop("wood-berry-g21-gain"), 10);
}

/// G21 (τ × 2) is located and corrected on every seed; G12 (gain × 1.5) only
/// where the Wald rule is not ambiguous on y1 (2 of these 10 seeds without a
/// baseline), and there the corrected model locates nothing.
#[test]
fn the_corrected_two_mismatch_model_locates_nothing_on_the_same_data() {
    assert!(close_the_loop("wood-berry-g12-gain-g21-tau") >= 2);
}

/// The issue's ≥ 10 seeds of the two-mismatch case: the first ten seeds whose
/// first diagnosis locates (and so estimates) both channels — chosen by that
/// diagnosis, before any correction — each closes completely: the corrected
/// model locates nothing on the same data. The seeds passed over on the way
/// still hold every other assertion of [`close_at`] (what is estimated is
/// right, and no longer mismatched once corrected). G12 is `ambiguous` on
/// about nine runs in ten (docs/evaluation.md), so the search is bounded.
#[test]
fn the_corrected_two_mismatch_model_closes_on_ten_seeds_that_locate_both() {
    let name = "wood-berry-g12-gain-g21-tau";
    let mut complete = Vec::new();
    for seed in 0..400 {
        if close_at(name, seed) {
            complete.push(seed);
            if complete.len() == 10 {
                break;
            }
        }
    }
    eprintln!("{name}: closed completely at seeds {complete:?}");
    assert_eq!(complete.len(), 10, "only {complete:?} of seeds 0..400");
}

#[test]
fn the_corrected_file_keeps_comments_and_other_keys() {
    let name = "wood-berry-g21-gain";
    let builtin = find_builtin(name).unwrap();
    let scenario = scenarios::builtin(name).unwrap();
    let data = scenario.simulate_data().unwrap();
    let window = scenario.window(&data);
    let report = diagnose(&scenario.model, &window, None).unwrap();
    let estimates = estimate_located(
        &scenario.model,
        &window,
        &report,
        &EstimateOptions::default(),
    )
    .unwrap();
    let text = corrected_model(builtin.text, &estimates, name).unwrap();
    // Every comment line of the built-in is still there, and the [[mismatch]].
    for line in builtin
        .text
        .lines()
        .filter(|l| l.trim_start().starts_with('#'))
    {
        assert!(text.contains(line), "lost comment {line:?}");
    }
    assert!(text.contains("[[mismatch]]"));
    assert!(text.contains("# G21: gain 6.6 → "), "{text}");
    let corrected = ModelSpec::from_toml(&text, "corrected").unwrap();
    let g21 = corrected
        .matrix
        .channel(Channel::new(1, 0))
        .as_fopdt()
        .unwrap();
    let row = &estimates.rows[0].estimate;
    approx::assert_relative_eq!(g21.gain, row.gain.value, max_relative = 1e-3);
    approx::assert_relative_eq!(
        g21.time_constant,
        row.time_constant.value,
        max_relative = 1e-3
    );
    // The other channels are untouched.
    let g11 = corrected
        .matrix
        .channel(Channel::new(0, 0))
        .as_fopdt()
        .unwrap();
    approx::assert_abs_diff_eq!(g11.gain, 12.8, epsilon = 0.0);
}

/// An ambiguous verdict gives a reason, not numbers: the two-mismatch case at
/// seed 0, where the Wald rule cannot pick between G11 and G12 on y1.
#[test]
fn an_ambiguous_channel_is_listed_with_its_reason_not_estimated() {
    let mut scenario = scenarios::builtin("wood-berry-g12-gain-g21-tau").unwrap();
    scenario.simulation.seed = 0;
    let window = scenario.window(&scenario.simulate_data().unwrap());
    let report = diagnose(&scenario.model, &window, None).unwrap();
    let estimates = estimate_located(
        &scenario.model,
        &window,
        &report,
        &EstimateOptions::default(),
    )
    .unwrap();
    let g12 = Channel::new(0, 1);
    assert!(estimates.rows.iter().all(|r| r.estimate.channel != g12));
    let listed = estimates
        .not_estimated
        .iter()
        .find(|n| n.channel == g12)
        .expect("G12 listed");
    assert_eq!(listed.kind, "ambiguous");
    assert!(listed.reason.contains("ambiguous"), "{}", listed.reason);
}

/// One output, two inputs, both channels wrong (G11 gain × 1.5, G12 τ × 2),
/// both inputs dithered: the MPC's moves correlate the inputs.
const TWO_ON_ONE_OUTPUT: &str = include_str!("../../test_data/two-on-one-output.toml");

/// The Wald rule calls y1 `ambiguous` (no single pairwise model is complete
/// with two wrong channels), so by default nothing is estimated; the joint
/// Granger rule locates both, they are fitted together, each row names the
/// other, and the corrected model locates nothing on the same data.
#[test]
fn two_located_channels_of_one_output_are_fitted_jointly_and_corrected() {
    let scenario = scenarios::Scenario::from_toml(TWO_ON_ONE_OUTPUT, "two-on-one-output").unwrap();
    let data = scenario.simulate_data().unwrap();
    let window = scenario.window(&data);
    let report = diagnose(&scenario.model, &window, None).unwrap();
    let by_wald = estimate_located(
        &scenario.model,
        &window,
        &report,
        &EstimateOptions::default(),
    )
    .unwrap();
    assert!(by_wald.rows.is_empty(), "{by_wald:?}");
    assert!(by_wald.not_estimated.iter().all(|n| n.kind == "ambiguous"));
    let joint_rule = EstimateOptions {
        rule: EstimateRule::Joint,
        ..EstimateOptions::default()
    };
    let estimates = estimate_located(&scenario.model, &window, &report, &joint_rule).unwrap();
    let names: Vec<&str> = estimates.rows.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(names, ["G11", "G12"], "{estimates:?}");
    assert_eq!(estimates.rows[0].jointly_with, ["G12"]);
    assert_eq!(estimates.rows[1].jointly_with, ["G11"]);
    let g11 = &estimates.rows[0].estimate;
    let g12 = &estimates.rows[1].estimate;
    assert!(g11.gain.contains(3.0), "{:?}", g11.gain);
    assert!(g12.time_constant.contains(10.0), "{:?}", g12.time_constant);

    let text = corrected_model(TWO_ON_ONE_OUTPUT, &estimates, "two-on-one-output").unwrap();
    let corrected = ModelSpec::from_toml(&text, "model-corrected.toml").unwrap();
    let ds =
        plant::estimated_disturbance(&corrected.matrix.discretize(), &data.inputs, &data.outputs)
            .unwrap();
    let again = Window::from_record(&data.inputs, &ds, scenario.window_start());
    let second = diagnose(&corrected, &again, None).unwrap();
    assert_eq!(second.located.granger_wald.clone().unwrap(), vec![]);
    assert_eq!(second.located.granger_joint.clone().unwrap(), vec![]);
}
