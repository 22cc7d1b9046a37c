//! Closed-loop simulation: plant + noise + MPC on the nominal model (SPEC §2.4, §3).

use mpc::Mpc;
use plant::{DiscretePlant, NoiseGenerator, NoiseModel, TransferMatrix};
use serde::Serialize;

use super::divergence::{check_bounded, divergence_limits};
use super::process::{Process, SwitchingPlant};
use super::series::KnownSignals;
use crate::error::ScenarioError;
use crate::format::Scenario;

/// Controller counters of one simulated run (report key `controller`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct ControllerReport {
    /// Steps whose unconstrained optimum was feasible (no QP solved).
    pub fast_path: u64,
    /// Steps whose unconstrained optimum broke a bound, so the constrained QP was
    /// solved (warm start or Clarabel).
    pub qp_solves: u64,
    /// Of `qp_solves`: answered by the active-set warm start, without Clarabel.
    pub warm_starts: u64,
    /// Of the Clarabel steps: the polish to the exact optimum gave up and Clarabel's
    /// own answer (accurate to its tolerances only) was applied.
    pub polish_fallbacks: u64,
    /// Steps whose QP did not solve; the previous input was held.
    pub failed_steps: u64,
}

/// A recorded closed-loop run, burn-in included, one entry per sample `k = 0 … N−1`.
/// Series are indexed `[signal][k]`.
#[derive(Debug, Clone)]
pub struct ClosedLoopData {
    /// Sample time of the model (the `t` column is `k · Ts`).
    pub sample_time: f64,
    /// Set-points `r_i(k)` (steps and PRBS included).
    pub setpoints: Vec<Vec<f64>>,
    /// Applied inputs `u_j(k) = u_mpc,j(k) + dither_j(k)`.
    pub inputs: Vec<Vec<f64>>,
    /// Measured outputs `y_i(k)` (noise included).
    pub outputs: Vec<Vec<f64>>,
    /// The true additive output noise `v_i(k)`.
    pub noise: Vec<Vec<f64>>,
    /// The controller's disturbance estimate `ds_i(k) = y_i(k) − ŷ_i(k)` (SPEC §2.6).
    pub disturbance: Vec<Vec<f64>>,
    /// The dither `dither_j(k)` added to each input (zero without `[[dither]]`).
    pub dither: Vec<Vec<f64>>,
    /// What the loads add to each output, `load_i(k)` (zero without `[[load]]`).
    pub load: Vec<Vec<f64>>,
    /// Controller counters over the whole run.
    pub controller: ControllerReport,
}

impl ClosedLoopData {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.inputs.first().map_or(0, Vec::len)
    }

    /// Whether no sample was recorded.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Simulates `scenario`'s controller on `plant` (fixed from sample 0) for
/// `burn_in + samples` samples with the noise stream `seed` and the scenario's
/// plant noise (`[plant_noise]`, else `[noise]`), set-points, dither and loads. At
/// sample k: `y(k)` = plant output + `v(k)` + load, the MPC computes `u_mpc(k)`
/// for the set-point `r(k)`, the plant advances with `u(k) = u_mpc(k) + dither(k)`.
/// Stops with [`ScenarioError::Diverged`] as soon as a signal is non-finite or
/// passes `1e6 ×` its scale: the output scale is the largest of the noise's
/// standard deviation, the set-points, the loads and the dither's effect; the
/// input scale the input that holds that output size through the smallest
/// singular value of the gains, the bounds and the dither (docs/method.md).
/// Every sample is kept; [`simulate_each`] is the same run streamed.
pub fn simulate(
    scenario: &Scenario,
    plant: &TransferMatrix,
    seed: u64,
) -> Result<ClosedLoopData, ScenarioError> {
    fixed(scenario, plant).in_memory(scenario, seed)
}

/// [`simulate`] sample by sample: each [`Sample`] goes to `sink` as soon as it is
/// computed and nothing per sample is kept, so the memory does not grow with the
/// run's length. The samples, bit for bit, are those of [`simulate`]; an error of
/// `sink` stops the run and is returned. Returns the controller counters.
///
/// ```
/// let scenario = scenarios::builtin("wood-berry-g21-gain")?;
/// let plant = scenario.plant()?;
/// let mut largest = 0.0_f64;
/// scenarios::simulate_each(&scenario, &plant, 7, |sample| {
///     largest = largest.max(sample.disturbance[1].abs());
///     Ok::<(), scenarios::ScenarioError>(())
/// })?;
/// let kept = scenarios::simulate(&scenario, &plant, 7)?;
/// let peak = kept.disturbance[1].iter().fold(0.0_f64, |m, d| m.max(d.abs()));
/// assert_eq!(largest.to_bits(), peak.to_bits());
/// # Ok::<(), scenarios::ScenarioError>(())
/// ```
pub fn simulate_each<E: From<ScenarioError>>(
    scenario: &Scenario,
    plant: &TransferMatrix,
    seed: u64,
    sink: impl FnMut(&Sample<'_>) -> Result<(), E>,
) -> Result<ControllerReport, E> {
    fixed(scenario, plant).stream(scenario, seed, sink)
}

/// The data run of a scenario: its plant (each mismatch from its onset `at`, the
/// model before it), its plant noise, seed `seed`.
pub(crate) fn scenario_plant(scenario: &Scenario) -> Result<Run<'_>, ScenarioError> {
    if scenario.mismatch_onsets.iter().all(Option::is_none) {
        return Ok(fixed(scenario, &scenario.plant()?));
    }
    Ok(Run {
        process: Process::Switching(SwitchingPlant::new(scenario)?),
        noise: scenario.plant_noise.as_ref().unwrap_or(&scenario.noise),
        mismatched: !scenario.mismatches.is_empty(),
    })
}

/// The baseline run: the model as plant, the model's `[noise]`, the same known
/// signals (set-points, dither and loads) drawn with the baseline's seed.
pub(crate) fn healthy(scenario: &Scenario) -> Run<'_> {
    Run {
        process: Process::Fixed(DiscretePlant::new(scenario.model.matrix.discretize())),
        noise: &scenario.noise,
        mismatched: false,
    }
}

/// `plant` fixed from sample 0 with the scenario's plant noise.
fn fixed<'a>(scenario: &'a Scenario, plant: &TransferMatrix) -> Run<'a> {
    Run {
        process: Process::Fixed(DiscretePlant::new(plant.discretize())),
        noise: scenario.plant_noise.as_ref().unwrap_or(&scenario.noise),
        mismatched: plant != &scenario.model.matrix,
    }
}

/// What a closed-loop run simulates: the plant, its noise, and whether it
/// differs from the model (said when the loop diverges).
pub(crate) struct Run<'a> {
    process: Process,
    noise: &'a NoiseModel,
    mismatched: bool,
}

impl Run<'_> {
    /// The run with every sample kept.
    pub(crate) fn in_memory(
        self,
        scenario: &Scenario,
        seed: u64,
    ) -> Result<ClosedLoopData, ScenarioError> {
        closed_loop(scenario, self.process, self.noise, seed, self.mismatched)
    }

    /// The run streamed into `sink`.
    pub(crate) fn stream<E: From<ScenarioError>>(
        self,
        scenario: &Scenario,
        seed: u64,
        sink: impl FnMut(&Sample<'_>) -> Result<(), E>,
    ) -> Result<ControllerReport, E> {
        closed_loop_each(
            scenario,
            self.process,
            self.noise,
            seed,
            self.mismatched,
            sink,
        )
    }
}

/// One sample of a closed-loop run, handed to the sink of the streaming
/// simulations as soon as it is computed: every signal at sample `k`, indexed by
/// output (`setpoints`, `outputs`, `noise`, `disturbance`, `load`) or input
/// (`inputs`, `dither`). The slices are the simulation's own buffers, reused from
/// one sample to the next.
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a> {
    /// The sample number, from 0 (burn-in included); its time is `k · Ts`.
    pub k: usize,
    /// `r_i(k)`.
    pub setpoints: &'a [f64],
    /// `u_j(k) = u_mpc,j(k) + dither_j(k)`.
    pub inputs: &'a [f64],
    /// `y_i(k)`, noise and loads included.
    pub outputs: &'a [f64],
    /// `v_i(k)`.
    pub noise: &'a [f64],
    /// `ds_i(k) = y_i(k) − ŷ_i(k)`, `ŷ` the model driven by the applied inputs.
    pub disturbance: &'a [f64],
    /// `dither_j(k)`.
    pub dither: &'a [f64],
    /// `load_i(k)`.
    pub load: &'a [f64],
}

/// The one closed loop behind every simulation: hands each sample to `sink` as it
/// is computed, keeps nothing per sample, and returns the controller counters.
/// An error of `sink` stops the run and is returned.
fn closed_loop_each<E: From<ScenarioError>>(
    scenario: &Scenario,
    mut process: Process,
    noise_model: &NoiseModel,
    seed: u64,
    mismatched: bool,
    mut sink: impl FnMut(&Sample<'_>) -> Result<(), E>,
) -> Result<ControllerReport, E> {
    let total = scenario.total_samples();
    let (ny, nu) = (
        scenario.model.matrix.outputs(),
        scenario.model.matrix.inputs(),
    );
    let model = scenario.model.matrix.discretize();
    let mut signals = KnownSignals::new(
        &scenario.excitation,
        &scenario.mpc.setpoint,
        nu,
        model.sample_time(),
        seed,
        total,
    )
    .map_err(ScenarioError::from)?;
    let limits = divergence_limits(
        scenario,
        noise_model,
        signals.peaks().map_err(ScenarioError::from)?,
    );
    let mut noise = NoiseGenerator::new(noise_model, seed);
    let mut controller = Mpc::new(&model, scenario.mpc.clone()).map_err(ScenarioError::from)?;
    // ŷ for ds, exactly as `mpm diagnose` recomputes it from a CSV (the model at
    // rest from sample 0, driven by the applied inputs): it equals the
    // controller's own estimate d̂ (same model, inputs, start).
    let mut predictor = DiscretePlant::new(model);
    let has_load = !scenario.excitation.loads.is_empty();
    let has_dither = !scenario.excitation.dither.is_empty();

    let mut r = vec![0.0; ny];
    let mut dither = vec![0.0; nu];
    let mut load = vec![0.0; ny];
    let mut y = vec![0.0; ny];
    let mut y_hat = vec![0.0; ny];
    let mut ds = vec![0.0; ny];
    let mut v = vec![0.0; ny];
    let mut u = vec![0.0; nu];
    let mut setpoint = scenario.mpc.setpoint.clone();
    for k in 0..total {
        signals
            .next(&mut r, &mut dither, &mut load)
            .map_err(ScenarioError::from)?;
        process.output(&mut y)?;
        noise.next_sample(&mut v);
        for (yi, vi) in y.iter_mut().zip(&v) {
            *yi += vi;
        }
        // Added only when present, so a scenario without loads keeps its bits.
        if has_load {
            for (yi, load) in y.iter_mut().zip(&load) {
                *yi += load;
            }
        }
        check_bounded(
            &y,
            &scenario.model.output_names,
            k,
            limits.output,
            mismatched,
        )?;
        let changed = r
            .iter()
            .zip(&setpoint)
            .any(|(r, current)| r.to_bits() != current.to_bits());
        if changed {
            setpoint.copy_from_slice(&r);
            controller
                .set_setpoint(&setpoint)
                .map_err(ScenarioError::from)?;
        }
        u.copy_from_slice(controller.step(&y).map_err(ScenarioError::from)?.input);
        if has_dither {
            for (uj, dither) in u.iter_mut().zip(&dither) {
                *uj += dither;
            }
        }
        check_bounded(&u, &scenario.model.input_names, k, limits.input, mismatched)?;
        process.advance(k, &u);
        predictor.output(&mut y_hat).map_err(ScenarioError::from)?;
        predictor.advance(&u);
        for ((d, yi), yh) in ds.iter_mut().zip(&y).zip(&y_hat) {
            *d = yi - yh;
        }
        sink(&Sample {
            k,
            setpoints: &r,
            inputs: &u,
            outputs: &y,
            noise: &v,
            disturbance: &ds,
            dither: &dither,
            load: &load,
        })?;
    }
    let counters = controller.counters();
    Ok(ControllerReport {
        fast_path: counters.fast_path,
        qp_solves: counters.qp_solves,
        warm_starts: counters.warm_starts,
        polish_fallbacks: counters.polish_fallbacks,
        failed_steps: counters.failed_steps,
    })
}

/// [`closed_loop_each`] kept in memory: every sample of every signal.
fn closed_loop(
    scenario: &Scenario,
    process: Process,
    noise_model: &NoiseModel,
    seed: u64,
    mismatched: bool,
) -> Result<ClosedLoopData, ScenarioError> {
    let total = scenario.total_samples();
    let (ny, nu) = (
        scenario.model.matrix.outputs(),
        scenario.model.matrix.inputs(),
    );
    let series = |n: usize| vec![Vec::with_capacity(total); n];
    let mut data = ClosedLoopData {
        sample_time: scenario.model.matrix.sample_time(),
        setpoints: series(ny),
        inputs: series(nu),
        outputs: series(ny),
        noise: series(ny),
        disturbance: series(ny),
        dither: series(nu),
        load: series(ny),
        controller: ControllerReport::default(),
    };
    let push = |all: &mut [Vec<f64>], values: &[f64]| {
        for (series, &value) in all.iter_mut().zip(values) {
            series.push(value);
        }
    };
    data.controller = closed_loop_each(
        scenario,
        process,
        noise_model,
        seed,
        mismatched,
        |sample| -> Result<(), ScenarioError> {
            push(&mut data.setpoints, sample.setpoints);
            push(&mut data.inputs, sample.inputs);
            push(&mut data.outputs, sample.outputs);
            push(&mut data.noise, sample.noise);
            push(&mut data.disturbance, sample.disturbance);
            push(&mut data.dither, sample.dither);
            push(&mut data.load, sample.load);
            Ok(())
        },
    )?;
    Ok(data)
}
