//! Channel kinds in model files and runs (issue 26): per-channel tables, curves from
//! a CSV, the two built-ins, and the model used exactly as the controller holds it.

use plant::{Channel, ChannelModel, Fopdt, Integrating, Sopdt, StepResponse, TransferMatrix};
use scenarios::{ModelSpec, Scenario, builtin};

fn g(output: usize, input: usize) -> Channel {
    Channel::new(output - 1, input - 1)
}

const MOSTLY_FOPDT: &str = r#"
sample_time = 1.0
[model]
inputs = ["u1", "u2"]
outputs = ["y1", "y2"]
gain  = [[12.8, -18.9], [6.6, 0.0]]
tau   = [[16.7, 21.0], [10.9, 1.0]]
delay = [[1.0, 3.0], [7.0, 0.0]]

[[model.channel]]
output = 2
input = 2
kind = "sopdt"
gain = -19.4
tau = 14.4
tau2 = 3.0
lead = 1.0
delay = 3.5
"#;

#[test]
fn a_mostly_fopdt_matrix_names_only_its_special_channels() {
    let model = ModelSpec::from_toml(MOSTLY_FOPDT, "m.toml").unwrap();
    let m = &model.matrix;
    assert_eq!(
        m.channel(g(1, 1)),
        &ChannelModel::from(Fopdt {
            gain: 12.8,
            time_constant: 16.7,
            dead_time: 1.0
        })
    );
    assert_eq!(
        m.channel(g(2, 2)),
        &ChannelModel::from(Sopdt::from_lags(-19.4, [14.4, 3.0], 1.0, 3.5))
    );
    // Without the override the matrices read exactly as before.
    let plain = MOSTLY_FOPDT.split("[[model.channel]]").next().unwrap();
    let fopdt = ModelSpec::from_toml(plain, "plain.toml").unwrap();
    assert_eq!(
        fopdt.matrix,
        TransferMatrix::from_parameters(
            &[vec![12.8, -18.9], vec![6.6, 0.0]],
            &[vec![16.7, 21.0], vec![10.9, 1.0]],
            &[vec![1.0, 3.0], vec![7.0, 0.0]],
            1.0
        )
        .unwrap()
    );
}

fn error(text: &str) -> String {
    ModelSpec::from_toml(text, "m.toml")
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_channel_tables_name_the_table_and_the_key() {
    let base = MOSTLY_FOPDT.split("[[model.channel]]").next().unwrap();
    let with = |table: &str| format!("{base}\n[[model.channel]]\n{table}");
    for (table, expected) in [
        (
            "output = 2\ninput = 2\nkind = \"sopdt\"\ngain = 1.0\ntau = 2.0\ndamping = 0.0",
            "model.channel[1].damping",
        ),
        (
            "output = 2\ninput = 2\nkind = \"sopdt\"\ngain = 1.0\ntau = 2.0",
            "model.channel[1].damping",
        ),
        (
            "output = 2\ninput = 2\nkind = \"integrating\"\nslope = 1.0\ndamping = 0.5",
            "model.channel[1].damping",
        ),
        (
            "output = 2\ninput = 2\nkind = \"integrating\"",
            "model.channel[1].slope",
        ),
        (
            "output = 2\ninput = 2\nkind = \"secondorder\"",
            "model.channel[1].kind",
        ),
        (
            "output = 3\ninput = 2\nkind = \"none\"",
            "model.channel[1].output",
        ),
        (
            "output = 2\ninput = 2\nkind = \"step_response\"\ncoefficients = []",
            "model.channel[1].coefficients",
        ),
        (
            "output = 2\ninput = 2\nkind = \"step_response\"",
            "model.channel[1].coefficients",
        ),
        (
            "output = 2\ninput = 1\nkind = \"fopdt\"\ngain = 1.0\ntau = -1.0",
            "model.channel[1].tau",
        ),
    ] {
        let message = error(&with(table));
        assert!(message.contains(expected), "{expected}: {message}");
        assert!(message.contains("m.toml"), "{message}");
    }
    // All three matrices or none; without them every channel needs a table.
    let no_tau = base.replace("tau   = [[16.7, 21.0], [10.9, 1.0]]\n", "");
    assert!(error(&no_tau).contains("model.tau"), "{}", error(&no_tau));
    let bare = "sample_time = 1.0\n[model]\ninputs = [\"u1\"]\noutputs = [\"y1\", \"y2\"]\n\
                [[model.channel]]\noutput = 1\ninput = 1\nkind = \"none\"\n";
    let message = error(bare);
    assert!(message.contains("G21 has no entry"), "{message}");
}

#[test]
fn curves_come_inline_or_from_a_csv_the_caller_reads() {
    let text = "sample_time = 1.0\n[model]\ninputs = [\"u1\", \"u2\"]\n\
                outputs = [\"level\"]\nstep_response_file = \"curves.csv\"\n\
                [[model.channel]]\noutput = 1\ninput = 2\nkind = \"step_response\"\n\
                column = \"level/u2\"\nramps = true\n";
    let csv = "G11,level/u2\n0,0\n0.5,0.1\n0.8,0.3\n0.9,\n";
    let read = |name: &str| {
        if name == "curves.csv" {
            Ok(csv.to_owned())
        } else {
            Err(format!("{name}: no such file"))
        }
    };
    let model = ModelSpec::from_toml_with_files(text, "m.toml", &read).unwrap();
    assert_eq!(
        model.matrix.channel(g(1, 1)),
        &ChannelModel::from(StepResponse {
            coefficients: vec![0.0, 0.5, 0.8, 0.9],
            ramps: false
        })
    );
    assert_eq!(
        model.matrix.channel(g(1, 2)),
        &ChannelModel::from(StepResponse {
            coefficients: vec![0.0, 0.1, 0.3],
            ramps: true
        })
    );
    assert!(model.matrix.output_integrates(0));
    // The library reads no file itself.
    let message = ModelSpec::from_toml(text, "m.toml")
        .unwrap_err()
        .to_string();
    assert!(message.contains("model.step_response_file"), "{message}");
    for (bad, expected) in [
        (
            "G11,level/u2\n0,0\nx,1\n",
            "line 3, column G11: `x` is not a number",
        ),
        (
            "G11,level/u2\n0,\n1,1\n",
            "line 3, column level/u2: a value after an empty cell",
        ),
    ] {
        let read = |_: &str| Ok(bad.to_owned());
        let message = ModelSpec::from_toml_with_files(text, "m.toml", &read)
            .unwrap_err()
            .to_string();
        assert!(message.contains(expected), "{message}");
    }
}

/// `scenario` with every channel replaced by its first `n` step-response
/// coefficients (its mismatches then act on the curves).
fn as_curves(mut scenario: Scenario, n: usize) -> Scenario {
    let matrix = &scenario.model.matrix;
    let response = matrix.discretize().step_response(n);
    let (ny, nu) = (matrix.outputs(), matrix.inputs());
    let rows = (0..ny)
        .map(|i| {
            (0..nu)
                .map(|j| {
                    ChannelModel::from(StepResponse {
                        coefficients: (0..n).map(|l| response[l * ny * nu + i * nu + j]).collect(),
                        ramps: matrix.channel(Channel::new(i, j)).is_integrating(),
                    })
                })
                .collect()
        })
        .collect();
    scenario.model.matrix = TransferMatrix::new(rows, matrix.sample_time()).unwrap();
    scenario
}

#[test]
fn a_curve_model_of_a_fopdt_models_own_step_response_gives_the_same_run_and_report() {
    // 800 samples: the slowest channel (τ = 21) has settled to e^{−38} of its gain.
    let fopdt = builtin("wood-berry-g21-gain").unwrap();
    let curves = as_curves(fopdt.clone(), 800);
    let (a, b) = (fopdt.run().unwrap(), curves.run().unwrap());
    for (x, y) in a.data.outputs.iter().zip(&b.data.outputs) {
        for (p, q) in x.iter().zip(y) {
            assert!((p - q).abs() < 1e-9 * (1.0 + p.abs()), "{p} vs {q}");
        }
    }
    assert_eq!(a.report.located, b.report.located);
    assert_eq!(a.report.located.granger, Some(vec![g(2, 1)]));
    // Verdicts equal, margins (statistics) to round-off.
    let (x, y) = (
        serde_json::to_value(&a.report.verdicts).unwrap(),
        serde_json::to_value(&b.report.verdicts).unwrap(),
    );
    assert_json_close(&x, &y);
    let (p, q) = (a.report.decussation.unwrap(), b.report.decussation.unwrap());
    for (x, y) in p.mqi.iter().zip(&q.mqi) {
        assert!((x - y).abs() < 1e-9, "MQI {x} vs {y}");
    }
}

/// Equal JSON, numbers within 1e-8 relative.
fn assert_json_close(a: &serde_json::Value, b: &serde_json::Value) {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!((x - y).abs() <= 1e-8 * x.abs().max(1.0), "{x} vs {y}");
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len());
            x.iter().zip(y).for_each(|(x, y)| assert_json_close(x, y));
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(x.keys().collect::<Vec<_>>(), y.keys().collect::<Vec<_>>());
            x.values()
                .zip(y.values())
                .for_each(|(x, y)| assert_json_close(x, y));
        }
        _ => assert_eq!(a, b),
    }
}

/// The Granger rules' located sets of a run.
fn granger_located(scenario: &Scenario) -> (Vec<Channel>, Vec<Channel>) {
    let report = scenario.run().unwrap().report;
    (
        report.located.granger.unwrap_or_default(),
        report.located.granger_wald.unwrap_or_default(),
    )
}

#[test]
fn the_integrating_level_loop_healthy_locates_nothing_over_100_seeds() {
    let mut healthy = builtin("column-level-g22-slope").unwrap();
    healthy.mismatches.clear();
    healthy.mismatch_onsets.clear();
    let mut false_alarms = (0, 0);
    for seed in 1..=100 {
        healthy.simulation.seed = seed;
        let (f_test, wald) = granger_located(&healthy);
        false_alarms.0 += usize::from(!f_test.is_empty());
        false_alarms.1 += usize::from(!wald.is_empty());
    }
    assert!(
        false_alarms.0 <= 1 && false_alarms.1 <= 1,
        "false alarms of 100: F-test {}, Wald {}",
        false_alarms.0,
        false_alarms.1
    );
}

#[test]
fn a_slope_error_on_the_integrating_channel_is_located_exactly_by_the_wald_rule() {
    // N = 5000 analysed samples. The paper's over-limit rule is mostly ambiguous on
    // y2 in this loop (counts printed; see the report of issue 26), so only the Wald
    // rule is held to 95 %.
    let mut scenario = builtin("column-level-g22-slope").unwrap();
    let mut exact = 0;
    let (mut paper_exact, mut paper_ambiguous) = (0, 0);
    for seed in 1..=100 {
        scenario.simulation.seed = seed;
        let report = scenario.run().unwrap().report;
        exact += usize::from(report.located.granger_wald == Some(vec![g(2, 2)]));
        paper_exact += usize::from(report.located.granger == Some(vec![g(2, 2)]));
        let paper = report.verdicts.granger.unwrap();
        paper_ambiguous += usize::from(
            paper
                .iter()
                .any(|v| v.verdict == causality::Verdict::Ambiguous),
        );
    }
    eprintln!(
        "of 100: Wald exact {exact}; paper rule exact {paper_exact}, ambiguous {paper_ambiguous}"
    );
    assert!(exact >= 95, "Wald rule exact in {exact} of 100 at N = 5000");
}

#[test]
fn the_sopdt_3x3_locates_a_lag_error_and_a_missing_channel() {
    let both = builtin("sopdt-3x3-g22-tau-g31-missing").unwrap();
    assert_eq!(both.truth(), vec![g(2, 2), g(3, 1)]);
    assert!(both.model.matrix.channel(g(3, 1)).is_absent());
    let mut tau_only = both.clone();
    tau_only.plant_channels.clear();
    let mut missing_only = both.clone();
    missing_only.mismatches.clear();
    missing_only.mismatch_onsets.clear();
    // The Wald rule locates exactly; the paper's over-limit rule is ambiguous on the
    // affected outputs and lists the truth among its candidates.
    for (scenario, truth) in [
        (&tau_only, vec![g(2, 2)]),
        (&missing_only, vec![g(3, 1)]),
        (&both, vec![g(2, 2), g(3, 1)]),
    ] {
        for seed in 1..=3 {
            let mut scenario = scenario.clone();
            scenario.simulation.seed = seed;
            let (paper, wald) = granger_located(&scenario);
            assert_eq!(wald, truth, "Wald, seed {seed}");
            assert!(
                truth.iter().all(|c| paper.contains(c)),
                "paper rule {paper:?}"
            );
        }
    }
}

#[test]
fn an_fopdt_approximation_of_the_controllers_curves_makes_false_locations() {
    // The controller holds G22 of the level loop's composition row as a curve
    // with an inverse response (an SOPDT with a negative lead, sampled); the plant is
    // exactly that curve. A user who fits an FOPDT to it (same gain, the 63 % time,
    // the dead time) diagnoses the same data against a model the controller never
    // used, and locates the approximation error as mismatch.
    let mut scenario = builtin("column-level-g22-slope").unwrap();
    scenario.mismatches.clear();
    scenario.mismatch_onsets.clear();
    let controller = Sopdt::from_lags(-0.5, [12.0, 4.0], -6.0, 3.0);
    let curve = ChannelModel::from(StepResponse {
        coefficients: TransferMatrix::new(vec![vec![controller]], 1.0)
            .unwrap()
            .discretize()
            .step_response(150),
        ramps: false,
    });
    scenario.model.matrix = scenario.model.matrix.with_channel(g(1, 2), curve).unwrap();
    let approximation = ChannelModel::from(Fopdt {
        gain: -0.5,
        time_constant: 16.0,
        dead_time: 6.0,
    });
    let mut exact_hits = 0;
    let mut false_hits = 0;
    for seed in 1..=20 {
        scenario.simulation.seed = seed;
        let outcome = scenario.run().unwrap();
        // Exact model: healthy.
        exact_hits += usize::from(!outcome.report.located.granger.clone().unwrap().is_empty());
        // The same data against the approximation.
        let mut approximated = scenario.model.clone();
        approximated.matrix = approximated
            .matrix
            .with_channel(g(1, 2), approximation.clone())
            .unwrap();
        let against = |run: &scenarios::ClosedLoopData| {
            let ds = plant::estimated_disturbance(
                &approximated.matrix.discretize(),
                &run.inputs,
                &run.outputs,
            )
            .unwrap();
            scenarios::Window::from_record(&run.inputs, &ds, scenario.window_start())
        };
        let report = scenarios::diagnose(
            &approximated,
            &against(&outcome.data),
            Some(&against(&outcome.baseline)),
        )
        .unwrap();
        false_hits += usize::from(report.located.granger.unwrap().contains(&g(1, 2)));
    }
    assert!(
        exact_hits <= 1,
        "exact model: {exact_hits} of 20 locate something"
    );
    assert!(
        false_hits >= 18,
        "approximation: G12 located in only {false_hits} of 20"
    );
}

#[test]
fn integrating_channels_read_from_a_file_simulate_and_mismatch() {
    let scenario = builtin("column-level-g22-slope").unwrap();
    assert!(scenario.model.matrix.output_integrates(1));
    assert!(!scenario.model.matrix.output_integrates(0));
    let plant = scenario.plant().unwrap();
    assert_eq!(
        plant.channel(g(2, 2)),
        &ChannelModel::from(Integrating {
            slope: -0.08 * 1.5,
            time_constant: 0.0,
            dead_time: 1.0
        })
    );
}

/// The healthy level loop's run as a historian would record it: inputs and outputs
/// at an operating point, the inputs' off the level's balance (the model's
/// integrator, started from the first input, then ramps).
fn recorded_at_operating_point(
    scenario: &Scenario,
    run: &scenarios::ClosedLoopData,
) -> scenarios::RecordedData {
    let from = scenario.simulation.burn_in;
    let shift = |series: &[Vec<f64>], offsets: &[f64]| -> Vec<Vec<f64>> {
        series
            .iter()
            .zip(offsets)
            .map(|(s, o)| s[from..].iter().map(|x| x + o).collect())
            .collect()
    };
    let rows = run.len() - from;
    scenarios::RecordedData {
        time: None,
        time_text: None,
        inputs: shift(&run.inputs, &[2.0, -1.5]),
        outputs: shift(&run.outputs, &[40.0, 55.0]),
        lines: (2..rows + 2).collect(),
    }
}

#[test]
fn recorded_data_of_an_integrating_output_are_detrended_and_hold_the_false_alarm_rate() {
    let mut healthy = builtin("column-level-g22-slope").unwrap();
    healthy.mismatches.clear();
    healthy.mismatch_onsets.clear();
    let mut false_alarms = (0, 0);
    let mut undetrended_ramp = 0.0_f64;
    let seeds = 40;
    for seed in 1..=seeds {
        healthy.simulation.seed = seed;
        let data = healthy.simulate_data().unwrap();
        let baseline = healthy.simulate_baseline().unwrap();
        let options = scenarios::RecordOptions::default();
        let (window, segments) = scenarios::segment_record(
            &healthy.model,
            &recorded_at_operating_point(&healthy, &data),
            &options,
        )
        .unwrap();
        assert_eq!(segments.detrended_outputs, vec![2]);
        let (base, _) = scenarios::segment_record(
            &healthy.model,
            &recorded_at_operating_point(&healthy, &baseline),
            &options,
        )
        .unwrap();
        let report = scenarios::diagnose(&healthy.model, &window, Some(&base)).unwrap();
        false_alarms.0 += usize::from(!report.located.granger.unwrap().is_empty());
        false_alarms.1 += usize::from(!report.located.granger_wald.unwrap().is_empty());
        // Without the detrending ds_2 would ramp by slope × (u(0) − balance) per
        // time unit: check that the detrended series has no such line left.
        let ds = &window.disturbance[1];
        let n = ds.iter().filter(|x| x.is_finite()).count() as f64;
        undetrended_ramp = undetrended_ramp.max((ds[ds.len() - 1] - ds[ds.len() / 2]).abs() / n);
    }
    assert!(
        undetrended_ramp < 1e-3,
        "a line is left in ds_2: {undetrended_ramp}"
    );
    assert!(
        false_alarms.0 <= 2 && false_alarms.1 <= 2,
        "false alarms of {seeds}: paper rule {}, Wald {}",
        false_alarms.0,
        false_alarms.1
    );
}
