//! Closed-loop simulation: plant + noise + MPC on the nominal model (SPEC §2.4, §3).

use mpc::Mpc;
use plant::{DiscreteModel, DiscretePlant, Mismatch, NoiseGenerator, NoiseModel, TransferMatrix};
use serde::Serialize;

use super::series::{self, Series};
use crate::error::ScenarioError;
use crate::format::Scenario;
use crate::format::{DitherSignal, sample_at};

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

/// A signal diverged when its magnitude passes this many times its scale (SPEC §3,
/// issue 9): growth by six orders of magnitude beyond everything the scenario's own
/// signals explain.
const DIVERGENCE_FACTOR: f64 = 1e6;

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
pub fn simulate(
    scenario: &Scenario,
    plant: &TransferMatrix,
    seed: u64,
) -> Result<ClosedLoopData, ScenarioError> {
    let process = Process::Fixed(DiscretePlant::new(plant.discretize()));
    let noise = scenario.plant_noise.as_ref().unwrap_or(&scenario.noise);
    closed_loop(
        scenario,
        process,
        noise,
        seed,
        plant != &scenario.model.matrix,
    )
}

/// The data run of a scenario: its plant (each mismatch from its onset `at`, the
/// model before it), its plant noise, seed `seed`.
pub(crate) fn simulate_scenario_plant(
    scenario: &Scenario,
    seed: u64,
) -> Result<ClosedLoopData, ScenarioError> {
    if scenario.mismatch_onsets.iter().all(Option::is_none) {
        return simulate(scenario, &scenario.plant()?, seed);
    }
    let process = Process::Switching(SwitchingPlant::new(scenario)?);
    let noise = scenario.plant_noise.as_ref().unwrap_or(&scenario.noise);
    closed_loop(
        scenario,
        process,
        noise,
        seed,
        !scenario.mismatches.is_empty() || !scenario.plant_channels.is_empty(),
    )
}

/// The baseline run: the model as plant, the model's `[noise]`, the same known
/// signals (set-points, dither and loads) drawn with the baseline's seed.
pub(crate) fn simulate_healthy(
    scenario: &Scenario,
    seed: u64,
) -> Result<ClosedLoopData, ScenarioError> {
    let process = Process::Fixed(DiscretePlant::new(scenario.model.matrix.discretize()));
    closed_loop(scenario, process, &scenario.noise, seed, false)
}

fn closed_loop(
    scenario: &Scenario,
    mut process: Process,
    noise_model: &NoiseModel,
    seed: u64,
    mismatched: bool,
) -> Result<ClosedLoopData, ScenarioError> {
    let total = scenario.total_samples();
    let (ny, nu) = (
        scenario.model.matrix.outputs(),
        scenario.model.matrix.inputs(),
    );
    let series = series::series(
        &scenario.excitation,
        &scenario.mpc.setpoint,
        nu,
        scenario.model.matrix.sample_time(),
        seed,
        total,
    )?;
    let limits = divergence_limits(scenario, noise_model, &series);
    let mut noise = NoiseGenerator::new(noise_model, seed);
    let mut controller = Mpc::new(&scenario.model.matrix.discretize(), scenario.mpc.clone())?;
    let has_load = !scenario.excitation.loads.is_empty();
    let has_dither = !scenario.excitation.dither.is_empty();

    let mut data = ClosedLoopData {
        sample_time: scenario.model.matrix.sample_time(),
        setpoints: series.setpoints,
        inputs: vec![Vec::with_capacity(total); nu],
        outputs: vec![Vec::with_capacity(total); ny],
        noise: vec![Vec::with_capacity(total); ny],
        disturbance: Vec::new(),
        dither: series.dither,
        load: series.load,
        controller: ControllerReport::default(),
    };
    let mut y = vec![0.0; ny];
    let mut v = vec![0.0; ny];
    let mut u = vec![0.0; nu];
    let mut setpoint = scenario.mpc.setpoint.clone();
    for k in 0..total {
        process.output(&mut y)?;
        noise.next_sample(&mut v);
        for (yi, vi) in y.iter_mut().zip(&v) {
            *yi += vi;
        }
        // Added only when present, so a scenario without loads keeps its bits.
        if has_load {
            for (yi, load) in y.iter_mut().zip(&data.load) {
                *yi += load[k];
            }
        }
        check_bounded(
            &y,
            &scenario.model.output_names,
            k,
            limits.output,
            mismatched,
        )?;
        let changed = data
            .setpoints
            .iter()
            .zip(&setpoint)
            .any(|(r, current)| r[k].to_bits() != current.to_bits());
        if changed {
            for (current, r) in setpoint.iter_mut().zip(&data.setpoints) {
                *current = r[k];
            }
            controller.set_setpoint(&setpoint)?;
        }
        u.copy_from_slice(controller.step(&y)?.input);
        if has_dither {
            for (uj, dither) in u.iter_mut().zip(&data.dither) {
                *uj += dither[k];
            }
        }
        check_bounded(&u, &scenario.model.input_names, k, limits.input, mismatched)?;
        for (series, &value) in data.inputs.iter_mut().zip(&u) {
            series.push(value);
        }
        process.advance(k, &u, &data.inputs);
        for i in 0..ny {
            data.outputs[i].push(y[i]);
            data.noise[i].push(v[i]);
        }
    }
    // ds from the recorded u and y, exactly as `mpm diagnose` recomputes it from a
    // CSV; it equals the controller's own estimate d̂ (same model, inputs, start).
    data.disturbance = plant::estimated_disturbance(
        &scenario.model.matrix.discretize(),
        &data.inputs,
        &data.outputs,
    )?;
    let counters = controller.counters();
    data.controller = ControllerReport {
        fast_path: counters.fast_path,
        qp_solves: counters.qp_solves,
        warm_starts: counters.warm_starts,
        polish_fallbacks: counters.polish_fallbacks,
        failed_steps: counters.failed_steps,
    };
    Ok(data)
}

/// The magnitudes past which an output or an input counts as diverged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct DivergenceLimits {
    /// Limit on every `|y_i(k)|`.
    pub(crate) output: f64,
    /// Limit on every `|u_j(k)|`.
    pub(crate) input: f64,
}

/// `1e6 ×` the scale of each kind of signal (issue 9: the old rule, `1e6 ×` the
/// noise alone, stopped healthy loops with tiny noise and large set-points).
///
/// - output scale `Y` = the largest of: the stationary standard deviation of the
///   plant noise (`σ_i √(Σ h_k²)`), `max |r_i(k)|` over the run, `max |load_i(k)|`,
///   and `Σ_j |K_ij| ·` dither peak `_j` (PRBS amplitude, 5 σ for Gaussian), with
///   `K` the model's steady-state gains; 1 when all of them are zero;
/// - input scale `U` = the largest of: `√n_y · Y / σ_min(K)` (the input that holds
///   an output offset of size `Y` at steady state, `σ_min` the smallest non-zero
///   singular value of `K`), every finite input bound `|u_min|`, `|u_max|`, and
///   the dither peaks.
pub(crate) fn divergence_limits(
    scenario: &Scenario,
    noise: &NoiseModel,
    series: &Series,
) -> DivergenceLimits {
    let matrix = &scenario.model.matrix;
    let (ny, nu) = (matrix.outputs(), matrix.inputs());
    // An integrating channel has no steady-state gain: its step response after the
    // settling time stands in for it.
    let settling = scenario.model.settling_time();
    let gains = faer::Mat::from_fn(ny, nu, |i, j| {
        matrix
            .channel(plant::Channel::new(i, j))
            .gain_over(settling, matrix.sample_time())
    });
    let peak = |s: &[Vec<f64>]| s.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()));
    let dither_peak: Vec<f64> = (0..nu)
        .map(|j| {
            scenario
                .excitation
                .dither
                .iter()
                .filter(|d| d.input == j)
                .map(|d| match d.signal {
                    DitherSignal::Prbs(p) => p.amplitude,
                    DitherSignal::Gaussian { std_dev } => 5.0 * std_dev,
                })
                .sum()
        })
        .collect();
    let dither_effect = (0..ny)
        .map(|i| {
            (0..nu)
                .map(|j| gains[(i, j)].abs() * dither_peak[j])
                .sum::<f64>()
        })
        .fold(0.0, f64::max);
    let mut output = noise_scale(noise)
        .max(peak(&series.setpoints))
        .max(peak(&series.load))
        .max(dither_effect);
    if output == 0.0 || !output.is_finite() {
        output = 1.0;
    }
    let singular = gains.singular_values().unwrap_or_default();
    let largest = singular.first().copied().unwrap_or(0.0);
    let smallest = singular
        .iter()
        .copied()
        .filter(|&s| s > 1e-12 * largest)
        .fold(f64::INFINITY, f64::min);
    let mut input = if smallest.is_finite() {
        (ny as f64).sqrt() * output / smallest
    } else {
        output
    };
    for bound in scenario
        .mpc
        .u_min
        .iter()
        .chain(&scenario.mpc.u_max)
        .flatten()
    {
        input = input.max(bound.abs());
    }
    input = dither_peak.iter().fold(input, |m, &d| m.max(d));
    DivergenceLimits {
        output: DIVERGENCE_FACTOR * output,
        input: DIVERGENCE_FACTOR * input,
    }
}

/// The largest stationary standard deviation of the output noise.
fn noise_scale(noise: &NoiseModel) -> f64 {
    noise
        .filters()
        .iter()
        .zip(noise.variances())
        .map(|(filter, variance)| {
            // var v = σ² Σ h_k²; 2000 terms of a stable filter are plenty for a bound.
            let energy: f64 = filter.impulse_response(2000).iter().map(|h| h * h).sum();
            (variance * energy).sqrt()
        })
        .fold(0.0, f64::max)
}

fn check_bounded(
    values: &[f64],
    names: &[String],
    sample: usize,
    limit: f64,
    mismatched: bool,
) -> Result<(), ScenarioError> {
    for (&value, name) in values.iter().zip(names) {
        if !value.is_finite() || value.abs() > limit {
            return Err(ScenarioError::Diverged {
                sample,
                signal: name.clone(),
                value,
                limit,
                mismatched,
            });
        }
    }
    Ok(())
}

/// The plant of a run: fixed from sample 0, or switching channels at the
/// mismatch onsets.
enum Process {
    Fixed(DiscretePlant),
    Switching(SwitchingPlant),
}

impl Process {
    fn output(&self, y: &mut [f64]) -> Result<(), ScenarioError> {
        match self {
            Process::Fixed(plant) => plant.output(y)?,
            Process::Switching(plant) => plant.output(y),
        }
        Ok(())
    }

    /// Applies `u(k)`; `history[j][0..=k]` are the applied inputs so far.
    fn advance(&mut self, k: usize, u: &[f64], history: &[Vec<f64>]) {
        match self {
            Process::Fixed(plant) => plant.advance(u),
            Process::Switching(plant) => plant.advance(k, history),
        }
    }
}

/// A plant whose channels change at given samples: the ZOH recursion of
/// `plant::DiscretePlant` (same arithmetic, same bits), with each channel's state
/// carried over when its parameters change (a fault changes the process, not its
/// current condition). The advance from `k` to `k + 1` uses the parameters of the
/// phase that has begun by `k`, so `y(k_at)` is still the old plant's output.
struct SwitchingPlant {
    /// `(first sample, model)`, sorted; the first phase starts at 0.
    phases: Vec<(usize, DiscreteModel)>,
    phase: usize,
    states: Vec<f64>,
    /// The channels' internal states (second-order sections, a curve's ramp sum),
    /// channel after channel; a mismatch keeps each channel's kind, so the layout is
    /// the same in every phase.
    internal: Vec<f64>,
    internal_start: Vec<usize>,
    inputs: usize,
}

impl SwitchingPlant {
    fn new(scenario: &Scenario) -> Result<Self, ScenarioError> {
        let ts = scenario.model.matrix.sample_time();
        let onset = |at: &Option<f64>| at.map_or(0, |t| sample_at(t, ts));
        let mut starts: Vec<usize> = scenario.mismatch_onsets.iter().map(onset).collect();
        starts.push(0);
        let base = scenario.plant_channels_applied()?;
        starts.sort_unstable();
        starts.dedup();
        let phases = starts
            .into_iter()
            .map(|start| {
                let changes: Vec<Mismatch> = scenario
                    .mismatches
                    .iter()
                    .zip(&scenario.mismatch_onsets)
                    .filter(|(_, at)| onset(at) <= start)
                    .map(|(m, _)| *m)
                    .collect();
                Ok((start, base.with_mismatch(&changes)?.discretize()))
            })
            .collect::<Result<Vec<_>, ScenarioError>>()?;
        let (ny, nu) = (
            scenario.model.matrix.outputs(),
            scenario.model.matrix.inputs(),
        );
        let mut internal_start = vec![0];
        for index in 0..ny * nu {
            let channel = phases[0].1.channel(index / nu, index % nu);
            internal_start.push(internal_start[index] + channel.internal_len());
        }
        Ok(Self {
            phases,
            phase: 0,
            states: vec![0.0; ny * nu],
            internal: vec![0.0; internal_start[ny * nu]],
            internal_start,
            inputs: nu,
        })
    }

    fn output(&self, y: &mut [f64]) {
        for (i, yi) in y.iter_mut().enumerate() {
            *yi = self.states[i * self.inputs..(i + 1) * self.inputs]
                .iter()
                .sum();
        }
    }

    fn advance(&mut self, k: usize, history: &[Vec<f64>]) {
        while self
            .phases
            .get(self.phase + 1)
            .is_some_and(|&(start, _)| start <= k)
        {
            self.phase += 1;
        }
        let model = &self.phases[self.phase].1;
        let past = |j: usize, lag: usize| if k >= lag { history[j][k - lag] } else { 0.0 };
        for (index, state) in self.states.iter_mut().enumerate() {
            let (i, j) = (index / self.inputs, index % self.inputs);
            let channel = model.channel(i, j);
            let internal =
                &mut self.internal[self.internal_start[index]..self.internal_start[index + 1]];
            debug_assert_eq!(internal.len(), channel.internal_len());
            channel.advance(state, internal, |lag| past(j, lag));
        }
    }
}
