use scenarios::{BUILTINS, ModelSpec, Scenario, ScenarioError};

const G21: &str = include_str!("../../scenarios/wood-berry-g21-gain.toml");

fn error_of(text: &str) -> String {
    Scenario::from_toml(text, "case.toml")
        .unwrap_err()
        .to_string()
}

#[test]
fn every_builtin_parses_and_names_itself() {
    for builtin in BUILTINS {
        let scenario = Scenario::from_toml(builtin.text, builtin.name).unwrap();
        assert_eq!(scenario.name, builtin.name);
        assert!(!scenario.description.is_empty());
    }
}

#[test]
fn the_g21_file_means_what_it_says() {
    let s = Scenario::from_toml(G21, "g21").unwrap();
    assert_eq!(s.model.input_names, ["u1", "u2"]);
    assert_eq!(s.truth(), vec![plant::Channel::new(1, 0)]);
    let plant = s.plant().unwrap();
    let g21 = plant.channel(plant::Channel::new(1, 0));
    assert!((g21.steady_state_gain().unwrap() - 9.9).abs() < 1e-12);
    assert_eq!(s.mpc.control_horizon, 10);
    assert_eq!(
        (
            s.simulation.samples,
            s.simulation.burn_in,
            s.simulation.seed
        ),
        (5000, 500, 1)
    );
    assert_eq!(s.noise.filters()[1].ar(), &[0.9]);
}

#[test]
fn syntax_errors_give_line_and_column() {
    let text = G21.replace("burn_in = 500", "burn_in = = 500");
    let line = text.lines().position(|l| l.contains("burn_in")).unwrap() + 1;
    let msg = error_of(&text);
    assert!(msg.starts_with("case.toml: line "), "{msg}");
    assert!(msg.contains(&format!("line {line},")), "{msg}");
}

#[test]
fn unknown_keys_are_rejected_by_name() {
    let msg = error_of(&G21.replace("seed = 1", "seed = 1\nseeds = 2"));
    assert!(msg.contains("seeds"), "{msg}");
    assert!(msg.contains("line "), "{msg}");
    let msg = error_of(&G21.replace("[noise]", "[noise]\ncolour = \"pink\""));
    assert!(msg.contains("colour"), "{msg}");
}

#[test]
fn ragged_and_misshapen_matrices_name_the_key() {
    let msg = error_of(&G21.replace("[[12.8, -18.9], [6.6, -19.4]]", "[[12.8, -18.9], [6.6]]"));
    assert!(msg.contains("model.gain") && msg.contains("row 2"), "{msg}");
    let msg = error_of(&G21.replace("[[16.7, 21.0], [10.9, 14.4]]", "[[16.7, 21.0]]"));
    assert!(msg.contains("model.tau"), "{msg}");
    let msg = error_of(&G21.replace("inputs  = [\"u1\", \"u2\"]", "inputs = [\"u1\"]"));
    assert!(msg.contains("model.inputs"), "{msg}");
    let msg = error_of(&G21.replace("variance = [1.0, 1.0]", "variance = [1.0]"));
    assert!(msg.contains("noise.variance"), "{msg}");
    let msg = error_of(&G21.replace(
        "[[16.7, 21.0], [10.9, 14.4]]",
        "[[16.7, 21.0], [-10.9, 14.4]]",
    ));
    assert!(msg.contains("model.tau") && msg.contains("G21"), "{msg}");
}

#[test]
fn bad_mismatch_and_controller_entries_name_the_key() {
    let msg = error_of(&G21.replace("output = 2", "output = 3"));
    assert!(msg.contains("mismatch[1].output"), "{msg}");
    let msg = error_of(&G21.replace("gain = 1.5", "tau = -1.0"));
    assert!(msg.contains("mismatch[1].tau"), "{msg}");
    let msg = error_of(&G21.replace("control_horizon = 10", "control_horizon = 200"));
    assert!(msg.contains("control_horizon"), "{msg}");
    let msg = error_of(&G21.replace("move_weight = [1.0, 1.0]", "move_weight = [1.0]"));
    assert!(msg.contains("mpc.move_weight"), "{msg}");
    let msg = error_of(&G21.replace("samples = 5000", "samples = -5"));
    assert!(msg.contains("simulation.samples"), "{msg}");
    let msg = error_of(&G21.replace("ar = [[0.8], [0.9]]", "ar = [[0.8], [1.2]]"));
    assert!(msg.contains("noise") && msg.contains("output 2"), "{msg}");
}

#[test]
fn a_model_file_needs_no_noise_and_a_scenario_file_serves_as_one() {
    let model_only = "sample_time = 1.0\n[model]\ninputs = [\"a\"]\noutputs = [\"b\"]\n\
                      gain = [[1.0]]\ntau = [[2.0]]\ndelay = [[0.0]]\n";
    let spec = ModelSpec::from_toml(model_only, "plant/model.toml").unwrap();
    assert_eq!(spec.name, "model");
    assert!(spec.noise.is_none());
    assert!(matches!(
        Scenario::from_toml(model_only, "x"),
        Err(ScenarioError::Invalid { ref key, .. }) if key == "noise"
    ));
    let spec = ModelSpec::from_toml(G21, "g21.toml").unwrap();
    assert_eq!(spec.name, "wood-berry-g21-gain");
    assert!(spec.noise.is_some());
}

#[test]
fn unknown_builtin_lists_the_known_ones() {
    let msg = scenarios::builtin("wood-berry").unwrap_err().to_string();
    assert!(
        msg.contains("wood-berry-healthy") && msg.contains("wood-berry-constrained"),
        "{msg}"
    );
}

#[test]
fn simulations_too_long_for_memory_are_refused() {
    let msg = error_of(&G21.replace("samples = 5000", "samples = 20000000"));
    assert!(
        msg.contains("simulation.samples") && msg.contains("at most"),
        "{msg}"
    );
}

#[test]
fn a_model_file_with_long_dead_times_needs_no_controller() {
    // 300 samples of dead time: longer than the default horizon of 100, which
    // matters for a simulation but not for diagnosing recorded data.
    let model = "sample_time = 0.1\n[model]\ninputs = [\"a\"]\noutputs = [\"b\"]\n\
                 gain = [[1.0]]\ntau = [[20.0]]\ndelay = [[30.0]]\n";
    assert!(ModelSpec::from_toml(model, "slow.toml").is_ok());
    let with_mpc = format!("{model}[mpc]\nprediction_horizon = 100\n");
    let err = ModelSpec::from_toml(&with_mpc, "slow.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("mpc.prediction_horizon"), "{err}");
}

#[test]
fn names_that_would_escape_or_clash_are_refused() {
    for bad in ["../../escaped", "", ".hidden", "a/b", "with space"] {
        let msg = error_of(&G21.replace(
            "name = \"wood-berry-g21-gain\"",
            &format!("name = \"{bad}\""),
        ));
        assert!(msg.contains("case.toml: name:"), "{bad}: {msg}");
    }
    assert!(Scenario::from_toml(&G21.replace("wood-berry-g21-gain\"", "v1.2\""), "x").is_ok());
    // `t` and `ds_y1` are columns the data CSV generates.
    let msg = error_of(&G21.replace("outputs = [\"y1\", \"y2\"]", "outputs = [\"t\", \"y2\"]"));
    assert!(msg.contains("`t`") && msg.contains("rename"), "{msg}");
    let msg = error_of(&G21.replace("inputs  = [\"u1\", \"u2\"]", "inputs = [\"ds_y1\", \"u2\"]"));
    assert!(msg.contains("`ds_y1`"), "{msg}");
}

#[test]
fn bounds_are_finite_or_an_infinity_that_means_none() {
    let with = |line: &str| {
        G21.replace(
            "setpoint = [0.0, 0.0]",
            &format!("setpoint = [0.0, 0.0]\n{line}"),
        )
    };
    for bad in [
        "u_min = [nan, -1.0]",
        "u_min = [inf, -1.0]",
        "u_max = [-inf, 1.0]",
        "du_max = [nan, 1.0]",
    ] {
        let msg = error_of(&with(bad));
        let key = bad.split(' ').next().unwrap();
        assert!(
            msg.contains(&format!("mpc.{key}")) && msg.contains("entry 1"),
            "{bad}: {msg}"
        );
    }
    let s = Scenario::from_toml(&with("u_min = [-inf, -1.0]\nu_max = [inf, 2.0]"), "x").unwrap();
    assert_eq!(s.mpc.u_min, vec![None, Some(-1.0)]);
    assert_eq!(s.mpc.u_max, vec![None, Some(2.0)]);
}

#[test]
fn too_few_samples_for_the_regressions_is_a_file_error() {
    let msg = error_of(&G21.replace("samples = 5000", "samples = 100"));
    assert!(
        msg.contains("simulation.samples") && msg.contains("need at least"),
        "{msg}"
    );
    let s = Scenario::from_toml(G21, "g21").unwrap();
    // L = 20, largest model ARX(20, full) has 40 regressors: 20 + 10 · 40.
    assert_eq!(s.minimum_samples(), 420);
    let short = G21.replace("samples = 5000", "samples = 420");
    assert!(Scenario::from_toml(&short, "x").is_ok());
}

#[test]
fn a_short_sweep_shortens_the_band_benchmark() {
    let text = G21.replace(
        "seed = 1",
        "seed = 1\n\n[analysis]\nmax_order = 3\ntest_order = 3",
    );
    let s = Scenario::from_toml(&text, "x").unwrap();
    assert_eq!(s.model.analysis.granger.band_orders_used(), 3);
}

#[test]
fn the_paper_outcome_belongs_to_builtins_only() {
    assert!(
        scenarios::builtin("wood-berry-g21-gain")
            .unwrap()
            .paper
            .is_some()
    );
    assert!(Scenario::from_toml(G21, "my.toml").unwrap().paper.is_none());
}

#[test]
fn the_new_tables_name_their_key_when_wrong() {
    let with =
        |table: &str| error_of(&G21.replace("[simulation]", &format!("{table}\n[simulation]")));
    let cases = [
        (
            "[[setpoint]]\noutput = 3\nat = 1.0\nvalue = 1.0\n",
            "setpoint[1].output",
        ),
        (
            "[[setpoint]]\noutput = 1\nat = -1.0\nvalue = 1.0\n",
            "setpoint[1].at",
        ),
        (
            "[[setpoint_prbs]]\noutput = 1\namplitude = 0.0\n",
            "setpoint_prbs[1].amplitude",
        ),
        (
            "[[setpoint_prbs]]\noutput = 1\namplitude = 1.0\nhold = 0\n",
            "setpoint_prbs[1].hold",
        ),
        (
            "[[dither]]\ninput = 1\nsignal = \"pink\"\namplitude = 1.0\n",
            "dither[1].signal",
        ),
        (
            "[[dither]]\ninput = 1\nsignal = \"gaussian\"\namplitude = 1.0\nhold = 3\n",
            "dither[1].hold",
        ),
        (
            "[[dither]]\ninput = 1\nsignal = \"prbs\"\namplitude = 1.0\nat = 5.0\nuntil = 5.0\n",
            "dither[1].until",
        ),
        (
            "[[dither]]\ninput = 1\nsignal = \"prbs\"\namplitude = 1.0\n[[dither]]\ninput = 1\nsignal = \"prbs\"\namplitude = 1.0\n",
            "dither[2]",
        ),
        (
            "[[load]]\noutput = 1\nat = 0.0\nsize = 1.0\nshape = \"wave\"\n",
            "load[1].shape",
        ),
        (
            "[[load]]\noutput = 1\nat = 0.0\nsize = 1.0\ngain = 2.0\n",
            "load[1].tau",
        ),
        (
            "[[load]]\noutput = 1\nat = 0.0\nsize = 1.0\ntau = -2.0\n",
            "load[1]",
        ),
        (
            "[[load]]\noutput = 1\nat = 0.0\nsize = inf\n",
            "load[1].size",
        ),
        (
            "[plant_noise]\nar = [[0.8]]\nma = [[], []]\nvariance = [1.0, 1.0]\n",
            "plant_noise.ar",
        ),
        (
            "[plant_noise]\nar = [[1.2], [0.9]]\nvariance = [1.0, 1.0]\n",
            "plant_noise",
        ),
    ];
    for (table, key) in cases {
        let msg = with(table);
        assert!(msg.contains(key), "{key}: {msg}");
        assert!(msg.contains("line "), "no position for {key}: {msg}");
    }
    let msg = error_of(&G21.replace("gain = 1.5\n", "gain = 1.5\nat = -3.0\n"));
    assert!(msg.contains("mismatch[1].at"), "{msg}");
    // An onset that leaves too short a window after it names `at`.
    let msg = error_of(&G21.replace("gain = 1.5\n", "gain = 1.5\nat = 5300.0\n"));
    assert!(
        msg.contains("mismatch[1].at") && msg.contains("too few"),
        "{msg}"
    );
    let msg = error_of(&G21.replace(
        "[simulation]",
        "[[load]]\noutput = 1\nat = 0.0\nsize = 1.0\ncolour = 1\n[simulation]",
    ));
    assert!(msg.contains("colour"), "{msg}");
}

#[test]
fn a_scenario_with_every_table_parses_and_means_what_it_says() {
    let text = format!(
        "{}{}",
        scenarios::find_builtin("wood-berry-healthy").unwrap().text,
        scenarios::TABLES_HELP
    );
    let s = Scenario::from_toml(&text, "shown").unwrap();
    assert!(s.excitation.is_empty() && s.plant_noise.is_none());
    let text = G21
        .replace("gain = 1.5\n", "gain = 1.5\nat = 100.0\n")
        .replace(
            "[simulation]",
            "[[setpoint]]\noutput = 2\nat = 10.0\nvalue = 3.0\n\
             [[setpoint_prbs]]\noutput = 1\namplitude = 0.5\nhold = 7\n\
             [[dither]]\ninput = 2\nsignal = \"gaussian\"\namplitude = 0.2\n\
             [[load]]\noutput = 1\nat = 4.0\nsize = 1.0\nshape = \"ramp\"\ntau = 3.0\n\
             [plant_noise]\nar = [[0.5], [0.5]]\nvariance = [2.0, 2.0]\n\
             [simulation]",
        );
    let s = Scenario::from_toml(&text, "all").unwrap();
    assert_eq!(s.mismatch_onsets, vec![Some(100.0)]);
    assert_eq!(s.latest_onset(), Some((0, 100)));
    assert_eq!(s.window_start(), 500, "the burn-in is later than the onset");
    let e = &s.excitation;
    assert_eq!(e.setpoint_steps[0].output, 1);
    assert_eq!(e.setpoint_prbs[0].prbs.hold, 7);
    assert_eq!(e.dither[0].input, 1);
    assert_eq!(
        e.dither[0].signal,
        scenarios::DitherSignal::Gaussian { std_dev: 0.2 }
    );
    let load = e.loads[0];
    assert_eq!(load.shape, scenarios::LoadShape::Ramp);
    let channel = load.channel.unwrap();
    assert_eq!(
        (channel.gain, channel.time_constant, channel.dead_time),
        (1.0, 3.0, 0.0)
    );
    assert_eq!(s.plant_noise.unwrap().variances(), &[2.0, 2.0]);
    // A model file may carry them all: validated and ignored.
    ModelSpec::from_toml(&text, "all").unwrap();
}

#[test]
fn signal_names_may_not_take_the_new_generated_columns() {
    let msg = error_of(&G21.replace(
        "inputs  = [\"u1\", \"u2\"]",
        "inputs  = [\"u1\", \"load_y1\"]",
    ));
    assert!(msg.contains("load_y1"), "{msg}");
    let msg = error_of(&G21.replace(
        "outputs = [\"y1\", \"y2\"]",
        "outputs = [\"y1\", \"dither_u1\"]",
    ));
    assert!(msg.contains("dither_u1"), "{msg}");
}

#[test]
fn the_api_types_come_re_exported_from_this_crate() {
    // A user with `scenarios` alone names every type its API takes and returns.
    let scenario = scenarios::builtin("wood-berry-g21-gain").unwrap();
    let truth: Vec<scenarios::Channel> = scenario.truth();
    assert_eq!(truth, vec![scenarios::Channel::new(1, 0)]);
    let matrix: &scenarios::TransferMatrix = &scenario.model.matrix;
    assert_eq!(matrix.outputs(), 2);
    let mpc: &scenarios::MpcSettings = &scenario.mpc;
    assert_eq!(mpc.control_horizon, 10);
    let granger: &scenarios::GrangerSettings = &scenario.model.analysis.granger;
    assert_eq!(granger.test_order, 20);
}

#[test]
fn coefficients_of_every_order_are_an_analysis_key() {
    let s = Scenario::from_toml(G21, "x").unwrap();
    assert!(!s.model.analysis.granger.coefficients);
    let text = G21.replace("seed = 1", "seed = 1\n\n[analysis]\ncoefficients = true");
    let s = Scenario::from_toml(&text, "x").unwrap();
    assert!(s.model.analysis.granger.coefficients);
    let bad = G21.replace("seed = 1", "seed = 1\n\n[analysis]\ncoefficients = 1");
    let err = Scenario::from_toml(&bad, "x.toml").unwrap_err().to_string();
    assert!(
        err.starts_with("x.toml: line") && err.contains("expected a boolean"),
        "{err}"
    );
}
