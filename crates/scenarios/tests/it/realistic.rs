//! Set-point steps and PRBS, dither, loads, a changed plant noise and a
//! mismatch that starts mid-run; the divergence rule.

use mpc::Mpc;
use plant::{Channel, DiscretePlant, NoiseGenerator};
use scenarios::{ClosedLoopData, Scenario, ScenarioError, builtin};

const HEALTHY: &str = include_str!("../../scenarios/wood-berry-healthy.toml");
const G21: &str = include_str!("../../scenarios/wood-berry-g21-gain.toml");

fn g(output: usize, input: usize) -> Channel {
    Channel::new(output - 1, input - 1)
}

fn scenario(text: &str) -> Scenario {
    Scenario::from_toml(text, "case.toml").unwrap()
}

/// `text` with `extra` tables inserted before `[simulation]`.
fn with_tables(text: &str, extra: &str) -> String {
    text.replace("[simulation]", &format!("{extra}\n[simulation]"))
}

fn shortened(mut s: Scenario, burn_in: usize, samples: usize) -> Scenario {
    s.simulation.burn_in = burn_in;
    s.simulation.samples = samples;
    s
}

fn same_bits(a: &[Vec<f64>], b: &[Vec<f64>]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits())
        })
}

fn mean_square(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64
}

fn variance(x: &[f64]) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / x.len() as f64
}

// --- no new table: today's bits --------------------------------------------

/// The closed loop of SPEC §2.4 and §3 written out with the plant, noise and mpc
/// crates alone, as `simulate` did before it computed the known signals.
type Record = Vec<Vec<f64>>;

fn todays_loop(s: &Scenario, seed: u64) -> (Record, Record, Record) {
    let mut process = DiscretePlant::new(s.plant().unwrap().discretize());
    let mut noise = NoiseGenerator::new(&s.noise, seed);
    let mut mpc = Mpc::new(&s.model.matrix.discretize(), s.mpc.clone()).unwrap();
    let (mut u_rec, mut y_rec, mut v_rec) = (vec![vec![]; 2], vec![vec![]; 2], vec![vec![]; 2]);
    let (mut y, mut v) = ([0.0; 2], [0.0; 2]);
    for _ in 0..s.total_samples() {
        process.output(&mut y).unwrap();
        noise.next_sample(&mut v);
        for i in 0..2 {
            y[i] += v[i];
        }
        let u = mpc.step(&y).unwrap().input.to_vec();
        process.advance(&u);
        for i in 0..2 {
            u_rec[i].push(u[i]);
            y_rec[i].push(y[i]);
            v_rec[i].push(v[i]);
        }
    }
    (u_rec, y_rec, v_rec)
}

#[test]
fn without_new_tables_the_simulated_bits_are_todays() {
    let s = shortened(scenario(G21), 100, 1000);
    let data = s.simulate_data().unwrap();
    let (u, y, v) = todays_loop(&s, 1);
    assert!(same_bits(&data.inputs, &u), "inputs changed");
    assert!(same_bits(&data.outputs, &y), "outputs changed");
    assert!(same_bits(&data.noise, &v), "noise changed");
    assert!(data.dither.iter().flatten().all(|&d| d == 0.0));
    assert!(data.load.iter().flatten().all(|&l| l == 0.0));
    assert!(data.setpoints.iter().flatten().all(|&r| r == 0.0));
}

#[test]
fn an_onset_at_zero_is_the_fixed_plant_and_an_onset_after_the_end_is_the_model() {
    let at_zero = shortened(
        scenario(&G21.replace("gain = 1.5\n", "gain = 1.5\nat = 0.0\n")),
        100,
        1000,
    );
    let fixed = shortened(scenario(G21), 100, 1000);
    assert!(same_bits(
        &at_zero.simulate_data().unwrap().outputs,
        &fixed.simulate_data().unwrap().outputs
    ));
    // An onset past the last sample: the switching plant runs the model throughout,
    // bit for bit what the fixed model plant gives.
    let mut late = shortened(scenario(G21), 100, 1000);
    late.mismatch_onsets = vec![Some(9000.0)];
    let healthy = scenarios::simulate(&late, &late.model.matrix, 1).unwrap();
    assert!(same_bits(
        &late.simulate_data().unwrap().outputs,
        &healthy.outputs
    ));
}

// --- the divergence rule ------------------------------------------------------

#[test]
fn a_stable_loop_with_large_setpoints_and_tiny_noise_runs_and_tracks() {
    // An earlier rule stopped this at sample 0: "u1 = 2.68 (limit 2.29); the
    // mismatch makes this MPC loop unstable" — with no mismatch at all.
    let text = HEALTHY
        .replace("variance = [1.0, 1.0]", "variance = [1e-12, 1e-12]")
        .replace("setpoint = [0.0, 0.0]", "setpoint = [5.0, 0.0]");
    let s = scenario(&text);
    let outcome = s.run().unwrap();
    // The joint model fails on this nearly noise-free loop: a note, not an error.
    assert!(outcome.report.joint.is_none());
    assert!(
        outcome
            .report
            .notes
            .iter()
            .any(|n| n.contains("joint Granger rule")),
        "{:?}",
        outcome.report.notes
    );
    let y1 = &outcome.data.outputs[0];
    let y2 = &outcome.data.outputs[1];
    let last = y1.len() - 1;
    assert!((y1[last] - 5.0).abs() < 1e-4, "y1 ends at {}", y1[last]);
    assert!(y2[last].abs() < 1e-4, "y2 ends at {}", y2[last]);
    assert_eq!(outcome.report.truth, Some(vec![]));

    // Larger still: set-points of 1000 and −500 with noise variance 1e-20.
    let text = HEALTHY
        .replace("variance = [1.0, 1.0]", "variance = [1e-20, 1e-20]")
        .replace("setpoint = [0.0, 0.0]", "setpoint = [1000.0, -500.0]");
    let data = shortened(scenario(&text), 0, 1000).simulate_data().unwrap();
    assert!((data.outputs[0][999] - 1000.0).abs() < 1e-6);
    assert!((data.outputs[1][999] + 500.0).abs() < 1e-6);
}

#[test]
fn a_truly_unstable_mismatch_still_stops_naming_the_sample_and_the_mismatch() {
    let s = scenario(&G21.replace("gain = 1.5", "gain = -3.0"));
    let err = s.simulate_data().unwrap_err();
    let ScenarioError::Diverged {
        sample,
        ref signal,
        mismatched,
        limit,
        ..
    } = err
    else {
        panic!("expected divergence, got {err}");
    };
    assert!(mismatched);
    assert!(sample > 0 && sample < s.total_samples(), "sample {sample}");
    assert!(signal.starts_with('u') || signal.starts_with('y'));
    assert!(limit.is_finite() && limit > 1e6);
    let text = err.to_string();
    assert!(
        text.contains(&format!("diverged at sample {sample}")),
        "{text}"
    );
    assert!(
        text.contains("the mismatch makes this MPC loop unstable"),
        "{text}"
    );
    // The same unstable loop with huge set-points still diverges: the scale grows
    // with the set-points, not without bound.
    let s = scenario(
        &G21.replace("gain = 1.5", "gain = -3.0")
            .replace("setpoint = [0.0, 0.0]", "setpoint = [100.0, 100.0]"),
    );
    assert!(matches!(
        s.simulate_data(),
        Err(ScenarioError::Diverged { .. })
    ));
}

#[test]
fn a_divergence_without_mismatch_does_not_blame_one() {
    let err = ScenarioError::Diverged {
        sample: 7,
        signal: "u1".to_owned(),
        value: 1e9,
        limit: 1e6,
        mismatched: false,
    };
    let text = err.to_string();
    assert!(text.contains("diverged at sample 7"), "{text}");
    assert!(!text.contains("the mismatch makes"), "{text}");
    assert!(text.contains("no mismatch is to blame"), "{text}");
}

// --- set-points ---------------------------------------------------------------

const STEPS: &str = "
[[setpoint]]
output = 1
at = 100.0
value = 1.0

[[setpoint]]
output = 2
at = 600.0
value = -1.0
";

#[test]
fn a_noise_free_loop_tracks_each_setpoint_step_within_1e_6() {
    let text = with_tables(
        &HEALTHY.replace("variance = [1.0, 1.0]", "variance = [0.0, 0.0]"),
        STEPS,
    );
    let data = shortened(scenario(&text), 0, 1100).simulate_data().unwrap();
    let r = &data.setpoints;
    assert_eq!(
        (r[0][99], r[0][100], r[1][599], r[1][600]),
        (0.0, 1.0, 0.0, -1.0)
    );
    // Settled before the next step, and at the end.
    for (k, expected) in [(550, [1.0, 0.0]), (1099, [1.0, -1.0])] {
        for (i, (output, r)) in data.outputs.iter().zip(expected).enumerate() {
            let y = output[k];
            assert!(
                (y - r).abs() < 1e-6,
                "y{} = {y} at k = {k}, set-point {r}",
                i + 1
            );
        }
    }
    // The step is felt: y1 moves away from 0 after k = 100 + its dead time.
    assert!(data.outputs[0][150] > 0.1);
}

#[test]
fn on_a_healthy_plant_setpoint_steps_leave_ds_equal_to_the_noise() {
    // ds = y − Ĝu holds the set-point only through (G − Ĝ)u: with G = Ĝ it is the
    // noise whatever r does (the reason no extra regressor is needed, method.md).
    let text = with_tables(HEALTHY, STEPS);
    let data = shortened(scenario(&text), 0, 1100).simulate_data().unwrap();
    for i in 0..2 {
        for (ds, v) in data.disturbance[i].iter().zip(&data.noise[i]) {
            assert!((ds - v).abs() < 1e-9 * v.abs().max(1.0));
        }
    }
}

#[test]
fn a_setpoint_prbs_holds_its_levels_and_leaves_the_noise_bits_alone() {
    let prbs = "
[[setpoint_prbs]]
output = 2
amplitude = 0.5
hold = 15
";
    let plain = shortened(scenario(HEALTHY), 0, 1000);
    let excited = shortened(scenario(&with_tables(HEALTHY, prbs)), 0, 1000);
    let a = plain.simulate_data().unwrap();
    let b = excited.simulate_data().unwrap();
    assert!(
        same_bits(&a.noise, &b.noise),
        "the PRBS changed the noise draws"
    );
    let r = &b.setpoints[1];
    let bits = |x: f64| x.to_bits();
    assert!(r.iter().all(|&x| bits(x.abs()) == bits(0.5)));
    for block in r.chunks(15) {
        assert!(
            block.iter().all(|&x| bits(x) == bits(block[0])),
            "a level changed inside a hold block"
        );
    }
    let highs = r.iter().filter(|&&x| x > 0.0).count();
    assert!((300..700).contains(&highs), "{highs} of 1000 samples high");
    assert!(b.setpoints[0].iter().all(|&x| x == 0.0));
    // Its own stream: the seed changes it, and it is not the noise stream.
    let mut other = excited.clone();
    other.simulation.seed = 2;
    assert_ne!(other.simulate_data().unwrap().setpoints[1], *r);
}

// --- dither -------------------------------------------------------------------

#[test]
fn dither_gives_the_input_the_variance_it_should() {
    // Active on 2500 of 5000 samples: fraction 1/2.
    let (amplitude, fraction) = (0.3_f64, 0.5);
    for signal in ["prbs", "gaussian"] {
        let hold = if signal == "prbs" { "hold = 3\n" } else { "" };
        let table = format!(
            "[[dither]]\ninput = 1\nsignal = \"{signal}\"\namplitude = {amplitude}\n{hold}at = 1000.0\nuntil = 3500.0\n"
        );
        let s = shortened(scenario(&with_tables(HEALTHY, &table)), 0, 5000);
        let data = s.simulate_data().unwrap();
        let d = &data.dither[0];
        assert!(d[..1000].iter().chain(&d[3500..]).all(|&x| x == 0.0));
        assert!(data.dither[1].iter().all(|&x| x == 0.0));
        let expected = amplitude * amplitude * fraction;
        let power = mean_square(d);
        if signal == "prbs" {
            approx::assert_relative_eq!(power, expected, max_relative = 1e-12);
        } else {
            // 2500 draws: the mean square has a relative standard deviation of 2.8 %.
            approx::assert_relative_eq!(power, expected, max_relative = 0.12);
        }
        // u = u_mpc + dither; u_mpc(k) cannot react to dither(k) yet.
        let var_u = variance(&data.inputs[0]);
        assert!(
            var_u >= 0.9 * expected,
            "{signal}: var u1 = {var_u}, dither alone {expected}"
        );
        // ds is computed from the applied input: on the healthy plant it is the noise.
        for (ds, v) in data.disturbance[0].iter().zip(&data.noise[0]) {
            assert!((ds - v).abs() < 1e-9 * v.abs().max(1.0));
        }
    }
}

#[test]
fn siso_dither_locates_its_gain_error_and_without_dither_the_loop_is_not_identifiable() {
    let s = builtin("siso-dither").unwrap();
    let report = s.run().unwrap().report;
    assert_eq!(report.truth, Some(vec![g(1, 1)]));
    assert_eq!(report.located.granger_wald, Some(vec![g(1, 1)]));
    assert_eq!(report.located.granger, Some(vec![g(1, 1)]));

    let text = scenarios::find_builtin("siso-dither").unwrap().text;
    let start = text.find("[[dither]]").unwrap();
    let end = text.find("[simulation]").unwrap();
    let without = format!("{}{}", &text[..start], &text[end..]);
    let err = scenario(&without).run().unwrap_err();
    let message = err.to_string();
    assert!(
        matches!(
            err,
            ScenarioError::Causality(causality::CausalityError::RankDeficient { ref column, .. })
                if column.starts_with("u1(t−")
        ),
        "{message}"
    );
    assert!(message.contains("rank-deficient"), "{message}");
}

// --- loads --------------------------------------------------------------------

#[test]
fn loads_add_their_step_ramp_or_filtered_course_to_ds() {
    let loads = "
[[load]]
output = 2
at = 200.0
size = 2.0

[[load]]
output = 1
at = 300.0
shape = \"ramp\"
size = 0.001

[[load]]
output = 1
at = 100.0
size = 1.5
gain = 2.0
tau = 5.0
delay = 3.0
";
    let data = shortened(scenario(&with_tables(HEALTHY, loads)), 0, 800)
        .simulate_data()
        .unwrap();
    let a = (-1.0_f64 / 5.0).exp();
    for k in 0..800 {
        let step = if k >= 200 { 2.0 } else { 0.0 };
        assert_eq!(
            data.load[1][k].to_bits(),
            f64::to_bits(step),
            "step load at k = {k}"
        );
        let ramp = if k >= 300 {
            0.001 * (k - 300) as f64
        } else {
            0.0
        };
        // ZOH of K e^{-3s}/(5s + 1) on a step of 1.5 from k = 100: the output
        // reacts from k = 100 + 3 + 1 on, 1.5 K (1 − a^{k − 103}).
        let filtered = if k > 103 {
            1.5 * 2.0 * (1.0 - a.powi((k - 103) as i32))
        } else {
            0.0
        };
        approx::assert_abs_diff_eq!(data.load[0][k], ramp + filtered, epsilon = 1e-12);
    }
    // On the healthy plant ds is the noise plus the load: a deterministic part.
    for i in 0..2 {
        for k in 0..800 {
            let expected = data.noise[i][k] + data.load[i][k];
            assert!((data.disturbance[i][k] - expected).abs() < 1e-9);
        }
    }
}

// --- a changed disturbance, not a wrong model ---------------------------------

fn located(data: &Option<Vec<Channel>>) -> &[Channel] {
    data.as_deref().unwrap_or(&[])
}

/// `G21, G12` (1-based, as reports print them), or `none`.
fn names(channels: &[Channel]) -> String {
    if channels.is_empty() {
        return "none".to_owned();
    }
    channels
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(", ")
}

#[test]
fn noise_change_twenty_seeds_granger_rules_raise_no_false_location() {
    let mut s = builtin("wood-berry-noise-change").unwrap();
    assert!(s.mismatches.is_empty());
    assert_eq!(s.plant_noise.as_ref().unwrap().filters()[1].ar(), &[0.6]);
    let (mut clean_paper, mut clean_wald) = (0, 0);
    for seed in 1..=20 {
        s.simulation.seed = seed;
        let report = s.run().unwrap().report;
        let d = report.decussation.as_ref().unwrap();
        println!(
            "seed {seed:2}: granger {}, granger_wald {}, decussation {}, MQI {:.3?}",
            names(located(&report.located.granger)),
            names(located(&report.located.granger_wald)),
            names(located(&report.located.decussation)),
            d.mqi
        );
        clean_paper += usize::from(located(&report.located.granger).is_empty());
        clean_wald += usize::from(located(&report.located.granger_wald).is_empty());
    }
    assert!(clean_paper >= 19, "paper rule: {clean_paper} of 20 clean");
    assert!(clean_wald >= 19, "Wald rule: {clean_wald} of 20 clean");
}

#[test]
fn the_data_run_uses_plant_noise_and_the_baseline_the_model_noise() {
    let s = shortened(builtin("wood-berry-noise-change").unwrap(), 0, 1000);
    let data = s.simulate_data().unwrap();
    let baseline = s.simulate_baseline().unwrap();
    // Same innovations (stream 0 of the seed), other filter and variance on y2.
    let mut plain = s.clone();
    plain.plant_noise = None;
    let same_seed = plain.simulate_data().unwrap();
    assert!(same_bits(&data.noise[..1], &same_seed.noise[..1]));
    assert!(!same_bits(&data.noise[1..], &same_seed.noise[1..]));
    // y2's noise: e·√2 through 1/(1 − 0.6 q⁻¹), from the same e as 1/(1 − 0.9 q⁻¹).
    let v9 = &same_seed.noise[1];
    let v6 = &data.noise[1];
    for k in 1..1000 {
        let e = v9[k] - 0.9 * v9[k - 1];
        assert!((v6[k] - 0.6 * v6[k - 1] - 2f64.sqrt() * e).abs() < 1e-9);
    }
    // The baseline (seed + 1) uses the model's noise.
    let model_noise = scenarios::simulate(&plain, &plain.model.matrix, 2).unwrap();
    assert!(same_bits(&baseline.noise, &model_noise.noise));
}

// --- a mismatch that starts mid-run -------------------------------------------

#[test]
fn g21_onset_is_located_in_the_window_after_at() {
    let s = builtin("wood-berry-g21-onset").unwrap();
    assert_eq!(s.window_start(), 3000);
    let outcome = s.run().unwrap();
    let report = &outcome.report;
    assert_eq!(report.samples, 5000);
    assert_eq!(report.located.granger_wald, Some(vec![g(2, 1)]));
    assert_eq!(report.located.granger, Some(vec![g(2, 1)]));
    assert!(
        report
            .notes
            .iter()
            .any(|n| n.contains("sample 3000") && n.contains("--skip")),
        "{:?}",
        report.notes
    );
    // Before the onset the plant is the model: same bits as the healthy plant
    // with the same noise, up to y(3000); G21's dead time of 7 then shows it.
    let data: &ClosedLoopData = &outcome.data;
    let healthy = scenarios::simulate(&s, &s.model.matrix, s.simulation.seed).unwrap();
    assert!(same_bits(
        &[data.outputs[1][..=3000].to_vec()],
        &[healthy.outputs[1][..=3000].to_vec()]
    ));
    assert_ne!(
        data.outputs[1][3020].to_bits(),
        healthy.outputs[1][3020].to_bits()
    );
}

#[test]
fn skip_overrides_the_onset_window_and_the_report_says_so() {
    let mut s = builtin("wood-berry-g21-onset").unwrap();
    s.simulation.skip = Some(500);
    assert_eq!(s.window_start(), 500);
    let notes = s.window_notes();
    assert!(notes[0].contains("--skip 500"), "{notes:?}");
    s.simulation.skip = Some(7900);
    assert!(s.check_length().is_err());
}

#[test]
fn setpoint_steps_builtin_locates_g21_with_the_whole_window() {
    let s = builtin("wood-berry-setpoint-steps").unwrap();
    assert_eq!(s.excitation.setpoint_steps.len(), 3);
    let report = s.run().unwrap().report;
    assert_eq!(report.located.granger_wald, Some(vec![g(2, 1)]));
    assert_eq!(report.located.granger, Some(vec![g(2, 1)]));
}

#[test]
fn setpoint_steps_on_a_healthy_plant_raise_no_granger_location() {
    // The window choice of docs/method.md: whole window, no set-point regressor.
    // Steps move u, but ds = v carries none of them, so no pair turns causal.
    let text = include_str!("../../scenarios/wood-berry-setpoint-steps.toml");
    let start = text.find("[[mismatch]]").unwrap();
    let end = text.find("[noise]").unwrap();
    let mut s = scenario(&format!("{}{}", &text[..start], &text[end..]));
    assert!(s.mismatches.is_empty());
    for seed in 1..=3 {
        s.simulation.seed = seed;
        let report = s.run().unwrap().report;
        assert_eq!(
            report.mismatched_outputs,
            Vec::<usize>::new(),
            "seed {seed}"
        );
        assert_eq!(report.located.granger, Some(vec![]), "seed {seed}");
        assert_eq!(report.located.granger_wald, Some(vec![]), "seed {seed}");
    }
}

#[test]
fn a_load_step_on_a_healthy_plant_raises_no_granger_location() {
    // A deterministic part in ds (a step of about two noise standard deviations on
    // y2) is a disturbance, not a model error. Holds with the window demeaned or
    // with an intercept: p-values here are 0.17 to 0.43.
    let text = with_tables(HEALTHY, "[[load]]\noutput = 2\nat = 3000.0\nsize = 5.0\n");
    let report = scenario(&text).run().unwrap().report;
    assert_eq!(report.located.granger, Some(vec![]));
    assert_eq!(report.located.granger_wald, Some(vec![]));
    assert!(report.mismatched_outputs.is_empty());
}
