//! Closed-loop simulation: plant + noise + MPC on the nominal model (SPEC §2.4, §3).

use mpc::Mpc;
use plant::{DiscretePlant, NoiseGenerator, TransferMatrix};
use serde::Serialize;

use crate::error::ScenarioError;
use crate::file::Scenario;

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
    /// Set-points `r_i(k)`.
    pub setpoints: Vec<Vec<f64>>,
    /// Applied inputs `u_j(k)`.
    pub inputs: Vec<Vec<f64>>,
    /// Measured outputs `y_i(k)` (noise included).
    pub outputs: Vec<Vec<f64>>,
    /// The true additive output noise `v_i(k)`.
    pub noise: Vec<Vec<f64>>,
    /// The controller's disturbance estimate `ds_i(k) = y_i(k) − ŷ_i(k)` (SPEC §2.6).
    pub disturbance: Vec<Vec<f64>>,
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

/// Signals whose magnitude passes this many times the noise scale count as
/// diverged (SPEC §3).
const DIVERGENCE_FACTOR: f64 = 1e6;

/// Simulates `scenario`'s controller on `plant` for `burn_in + samples` samples with
/// the noise stream `seed`. At sample k: `y(k)` = plant output + `v(k)`, the MPC
/// computes `u(k)`, then the plant advances. Stops with
/// [`ScenarioError::Diverged`] as soon as a signal is non-finite or passes
/// `1e6 ×` the noise scale.
pub fn simulate(
    scenario: &Scenario,
    plant: &TransferMatrix,
    seed: u64,
) -> Result<ClosedLoopData, ScenarioError> {
    let total = scenario.simulation.burn_in + scenario.simulation.samples;
    let (ny, nu) = (plant.outputs(), plant.inputs());
    let mut process = DiscretePlant::new(plant.discretize());
    let mut noise = NoiseGenerator::new(&scenario.noise, seed);
    let mut controller = Mpc::new(&scenario.model.matrix.discretize(), scenario.mpc.clone())?;
    let limit = DIVERGENCE_FACTOR * noise_scale(scenario);

    let mut data = ClosedLoopData {
        sample_time: plant.sample_time(),
        setpoints: scenario
            .mpc
            .setpoint
            .iter()
            .map(|&r| vec![r; total])
            .collect(),
        inputs: vec![Vec::with_capacity(total); nu],
        outputs: vec![Vec::with_capacity(total); ny],
        noise: vec![Vec::with_capacity(total); ny],
        disturbance: Vec::new(),
        controller: ControllerReport::default(),
    };
    let mut y = vec![0.0; ny];
    let mut v = vec![0.0; ny];
    for k in 0..total {
        process.output(&mut y)?;
        noise.next_sample(&mut v);
        for (yi, vi) in y.iter_mut().zip(&v) {
            *yi += vi;
        }
        check_bounded(&y, &scenario.model.output_names, k, limit)?;
        let outcome = controller.step(&y)?;
        let u = outcome.input;
        check_bounded(u, &scenario.model.input_names, k, limit)?;
        for (series, &value) in data.inputs.iter_mut().zip(u) {
            series.push(value);
        }
        process.advance(u);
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

/// The largest stationary standard deviation of the output noise (at least 1e-12
/// so that a noise-free run still has a finite divergence bound scale of 1).
fn noise_scale(scenario: &Scenario) -> f64 {
    let scale = scenario
        .noise
        .filters()
        .iter()
        .zip(scenario.noise.variances())
        .map(|(filter, variance)| {
            // var v = σ² Σ h_k²; 2000 terms of a stable filter are plenty for a bound.
            let energy: f64 = filter.impulse_response(2000).iter().map(|h| h * h).sum();
            (variance * energy).sqrt()
        })
        .fold(0.0, f64::max);
    if scale > 0.0 { scale } else { 1.0 }
}

fn check_bounded(
    values: &[f64],
    names: &[String],
    sample: usize,
    limit: f64,
) -> Result<(), ScenarioError> {
    for (&value, name) in values.iter().zip(names) {
        if !value.is_finite() || value.abs() > limit {
            return Err(ScenarioError::Diverged {
                sample,
                signal: name.clone(),
                value,
                limit,
            });
        }
    }
    Ok(())
}
