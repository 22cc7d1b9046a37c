//! The closed loop streamed sample by sample (`simulate_each`) and kept in memory
//! (`simulate`): one loop, the same bits; the known signals drawn table after
//! table from their streams exactly as a batch generation over the whole run
//! draws them; the switching plant's input history against the fixed plant.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use scenarios::{ClosedLoopData, DitherSignal, Scenario, ScenarioError};

const ONSET: &str = include_str!("../../scenarios/wood-berry-g21-onset.toml");

/// Wood-Berry with a fractional dead time, a second mismatch, a set-point PRBS
/// on each output (one stream), a Gaussian then a PRBS dither (one stream), set-point
/// steps, three loads (two through their own channel) and a plant noise.
fn every_table(at: Option<&str>) -> Scenario {
    let mut text = ONSET
        .replace(
            "delay = [[1.0, 3.0], [7.0, 3.0]]",
            "delay = [[1.5, 3.0], [7.25, 3.0]]",
        )
        .replace("at = 3000.0", at.unwrap_or(""))
        .replace("samples = 7500", "samples = 900")
        .replace("burn_in = 500", "burn_in = 100");
    let tables = r#"
[[mismatch]]
output = 1
input = 2
tau = 1.3
delay = 1.4

[[setpoint]]
output = 2
at = 300.0
value = 0.5

[[setpoint]]
output = 2
at = 600.0
value = -0.25

[[setpoint_prbs]]
output = 1
amplitude = 0.3
hold = 7

[[setpoint_prbs]]
output = 2
amplitude = 0.2

[[dither]]
input = 1
signal = "gaussian"
amplitude = 0.2
at = 100.0
until = 700.0

[[dither]]
input = 2
signal = "prbs"
amplitude = 0.5
hold = 4
at = 500.0

[[load]]
output = 1
at = 200.0
size = 0.01
shape = "ramp"
tau = 3.0
delay = 2.5

[[load]]
output = 1
at = 400.0
size = 0.5

[[load]]
output = 2
at = 50.0
size = -0.3
tau = 5.0
gain = 2.0

[plant_noise]
ar = [[0.5], [0.7]]
ma = [[0.2], []]
variance = [1.5, 0.8]
"#;
    text = text.replace("[simulation]", &format!("{tables}\n[simulation]"));
    Scenario::from_toml(&text, "every-table.toml").unwrap()
}

fn same_bits(a: &[Vec<f64>], b: &[Vec<f64>]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits())
        })
}

/// Every series of two runs, bit for bit, with the name of the first that differs.
fn assert_same_run(a: &ClosedLoopData, b: &ClosedLoopData) {
    for (name, x, y) in [
        ("setpoints", &a.setpoints, &b.setpoints),
        ("inputs", &a.inputs, &b.inputs),
        ("outputs", &a.outputs, &b.outputs),
        ("noise", &a.noise, &b.noise),
        ("disturbance", &a.disturbance, &b.disturbance),
        ("dither", &a.dither, &b.dither),
        ("load", &a.load, &b.load),
    ] {
        assert!(same_bits(x, y), "{name} differ");
    }
    assert_eq!(a.controller, b.controller);
}

/// The samples of a streamed run collected by hand, `[signal][k]`.
fn collect_streamed(scenario: &Scenario) -> ClosedLoopData {
    let (ny, nu) = (
        scenario.model.output_names.len(),
        scenario.model.input_names.len(),
    );
    let mut run = ClosedLoopData {
        sample_time: scenario.model.matrix.sample_time(),
        setpoints: vec![Vec::new(); ny],
        inputs: vec![Vec::new(); nu],
        outputs: vec![Vec::new(); ny],
        noise: vec![Vec::new(); ny],
        disturbance: vec![Vec::new(); ny],
        dither: vec![Vec::new(); nu],
        load: vec![Vec::new(); ny],
        controller: Default::default(),
    };
    let mut next = 0;
    run.controller = scenario
        .simulate_data_each(|sample| -> Result<(), ScenarioError> {
            assert_eq!(sample.k, next, "samples in order");
            next += 1;
            for (all, values) in [
                (&mut run.setpoints, sample.setpoints),
                (&mut run.inputs, sample.inputs),
                (&mut run.outputs, sample.outputs),
                (&mut run.noise, sample.noise),
                (&mut run.disturbance, sample.disturbance),
                (&mut run.dither, sample.dither),
                (&mut run.load, sample.load),
            ] {
                for (series, &v) in all.iter_mut().zip(values) {
                    series.push(v);
                }
            }
            Ok(())
        })
        .unwrap();
    assert_eq!(next, scenario.total_samples());
    run
}

#[test]
fn the_streamed_samples_are_the_kept_ones() {
    let scenario = every_table(Some("at = 300.0"));
    assert_same_run(
        &collect_streamed(&scenario),
        &scenario.simulate_data().unwrap(),
    );
}

/// A sink's own error beside the simulation's.
#[derive(Debug)]
enum Stop {
    At(usize),
    Scenario(ScenarioError),
}

impl From<ScenarioError> for Stop {
    fn from(err: ScenarioError) -> Self {
        Stop::Scenario(err)
    }
}

#[test]
fn an_error_of_the_sink_stops_the_run_and_is_returned() {
    let scenario = every_table(None);
    let mut seen = 0;
    let result = scenario.simulate_baseline_each(|sample| {
        seen += 1;
        if sample.k == 41 {
            Err(Stop::At(sample.k))
        } else {
            Ok(())
        }
    });
    match result {
        Err(Stop::At(41)) => {}
        Err(Stop::Scenario(err)) => panic!("the run failed: {err}"),
        other => panic!("expected the sink's stop at 41: {other:?}"),
    }
    assert_eq!(seen, 42);
}

#[test]
fn ds_is_the_recorded_output_minus_the_model_on_the_recorded_inputs() {
    // The streamed ds against plant::estimated_disturbance on the whole record,
    // as `mpm diagnose` computes it from a CSV.
    let scenario = every_table(Some("at = 300.0"));
    let run = scenario.simulate_data().unwrap();
    let recomputed = plant::estimated_disturbance(
        &scenario.model.matrix.discretize(),
        &run.inputs,
        &run.outputs,
    )
    .unwrap();
    assert!(same_bits(&run.disturbance, &recomputed));
}

#[test]
fn a_mismatch_from_sample_zero_gives_the_bits_of_the_fixed_plant() {
    // `at = 0` runs the switching plant (its own input history) with one phase,
    // the mismatched plant; without `at` the fixed plant::DiscretePlant runs.
    // Fractional dead times make both input lags u(k−d) and u(k−d−1) count.
    let switching = every_table(Some("at = 0.0"));
    let fixed = every_table(None);
    assert_eq!(switching.mismatch_onsets[0], Some(0.0));
    assert_same_run(
        &switching.simulate_data().unwrap(),
        &fixed.simulate_data().unwrap(),
    );
}

/// `total` samples of a PRBS from `rng`, the sign drawn per block (the batch
/// rule: a whole table's draws before the next table's).
fn prbs_batch(amplitude: f64, hold: usize, total: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let mut out = Vec::new();
    while out.len() < total {
        let level = if rng.random_bool(0.5) {
            amplitude
        } else {
            -amplitude
        };
        out.extend(std::iter::repeat_n(level, hold.min(total - out.len())));
    }
    out
}

#[test]
fn the_known_signals_are_drawn_table_after_table_from_their_streams() {
    let scenario = every_table(None);
    let run = scenario.simulate_data().unwrap();
    let total = scenario.total_samples();
    let seed = scenario.simulation.seed;

    // Set-points: stream 1, the PRBS of output 1 then of output 2, on the steps.
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(1);
    let prbs: Vec<Vec<f64>> = scenario
        .excitation
        .setpoint_prbs
        .iter()
        .map(|p| prbs_batch(p.prbs.amplitude, p.prbs.hold, total, &mut rng))
        .collect();
    #[allow(clippy::needless_range_loop)] // k is the sample time of four series and the step
    for k in 0..total {
        let step = if k >= 600 {
            -0.25
        } else if k >= 300 {
            0.5
        } else {
            0.0
        };
        assert_eq!(
            run.setpoints[0][k].to_bits(),
            (0.0 + prbs[0][k]).to_bits(),
            "r1({k})"
        );
        assert_eq!(
            run.setpoints[1][k].to_bits(),
            (step + prbs[1][k]).to_bits(),
            "r2({k})"
        );
    }

    // Dither: stream 2, the Gaussian table's draws over the whole run, then the PRBS.
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(2);
    let DitherSignal::Gaussian { std_dev } = scenario.excitation.dither[0].signal else {
        panic!("the first dither is Gaussian")
    };
    let gaussian: Vec<f64> = (0..total)
        .map(|_| {
            let draw: f64 = StandardNormal.sample(&mut rng);
            std_dev * draw
        })
        .collect();
    let second = prbs_batch(0.5, 4, total, &mut rng);
    for k in 0..total {
        let first = if (100..700).contains(&k) {
            gaussian[k]
        } else {
            0.0
        };
        let second = if k >= 500 { second[k] } else { 0.0 };
        assert_eq!(
            run.dither[0][k].to_bits(),
            first.to_bits(),
            "dither_u1({k})"
        );
        assert_eq!(
            run.dither[1][k].to_bits(),
            second.to_bits(),
            "dither_u2({k})"
        );
    }

    // Loads: the step on y1 from 400 beside the ramp through its channel, which
    // starts moving after its dead time; y2's load through gain 2 tends to −0.6.
    assert!(
        run.load[0][..203].iter().all(|&l| l == 0.0),
        "ramp from 200, 2.5 dead time"
    );
    assert!(run.load[0][206] > 0.0);
    let jump = run.load[0][400] - run.load[0][399];
    assert!((jump - 0.5).abs() < 0.02, "step of 0.5 at 400: {jump}");
    assert!((run.load[1][total - 1] + 0.6).abs() < 1e-6);
}
