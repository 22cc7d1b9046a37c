//! The model run on recorded inputs: its outputs `ŷ` and the estimated
//! disturbance `ds = y − ŷ` (SPEC §2.6), from rest or from a steady state.

use super::model::DiscreteModel;
use super::plant::{DiscretePlant, check_length};
use crate::error::PlantError;

/// Where a simulation of the model on recorded inputs starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InitialCondition {
    /// Zero state and `u(k < 0) = 0` (SPEC §2.4): right for data that started at
    /// rest, as `mpm run`'s simulations do.
    #[default]
    Rest,
    /// The steady state of the first input sample `u(0)` ([`DiscretePlant::set_steady_state`]):
    /// right for recorded data that start at an operating point, in engineering
    /// units. `ŷ(0) = Σ_j K_ij u_j(0)`.
    SteadyAtFirstInput,
}

/// Runs the model from zero state on recorded inputs: `ŷ(k)` for every k, with
/// `ŷ(0) = 0` and `ŷ(k+1)` from `u(0..=k)`. `inputs[j]` is the series of input j.
pub fn simulate(model: &DiscreteModel, inputs: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, PlantError> {
    simulate_from(model, inputs, InitialCondition::Rest)
}

/// [`simulate`] from the given initial condition.
pub fn simulate_from(
    model: &DiscreteModel,
    inputs: &[Vec<f64>],
    initial: InitialCondition,
) -> Result<Vec<Vec<f64>>, PlantError> {
    let samples = check_series(inputs, model.inputs(), "input")?;
    let mut plant = DiscretePlant::new(model.clone());
    if initial == InitialCondition::SteadyAtFirstInput && samples > 0 {
        let first: Vec<f64> = inputs.iter().map(|s| s[0]).collect();
        plant.set_steady_state(&first)?;
    }
    let mut outputs = vec![vec![0.0; samples]; model.outputs()];
    let mut u = vec![0.0; model.inputs()];
    let mut y = vec![0.0; model.outputs()];
    for k in 0..samples {
        plant.output(&mut y)?;
        for (series, value) in outputs.iter_mut().zip(&y) {
            series[k] = *value;
        }
        for (uj, series) in u.iter_mut().zip(inputs) {
            *uj = series[k];
        }
        plant.advance(&u);
    }
    Ok(outputs)
}

/// The estimated disturbance `ds_i(k) = y_i(k) − ŷ_i(k)` (SPEC §2.6), with `ŷ` the
/// nominal model driven by the recorded inputs from zero state.
pub fn estimated_disturbance(
    model: &DiscreteModel,
    inputs: &[Vec<f64>],
    outputs: &[Vec<f64>],
) -> Result<Vec<Vec<f64>>, PlantError> {
    estimated_disturbance_from(model, inputs, outputs, InitialCondition::Rest)
}

/// [`estimated_disturbance`] with `ŷ` simulated from the given initial condition.
/// From [`InitialCondition::SteadyAtFirstInput`], `ds` of a healthy plant recorded
/// at an operating point is the output's offset from `Σ_j K_ij u_j` plus noise, with
/// no start-up transient.
pub fn estimated_disturbance_from(
    model: &DiscreteModel,
    inputs: &[Vec<f64>],
    outputs: &[Vec<f64>],
    initial: InitialCondition,
) -> Result<Vec<Vec<f64>>, PlantError> {
    let samples = check_series(inputs, model.inputs(), "input")?;
    let output_samples = check_series(outputs, model.outputs(), "output")?;
    if samples != output_samples {
        return Err(PlantError::Length {
            what: "output series samples (must match the inputs)".to_owned(),
            expected: samples,
            found: output_samples,
        });
    }
    let predicted = simulate_from(model, inputs, initial)?;
    Ok(outputs
        .iter()
        .zip(&predicted)
        .map(|(y, y_hat)| y.iter().zip(y_hat).map(|(a, b)| a - b).collect())
        .collect())
}

/// Checks count, equal lengths and finiteness of recorded series; returns the length.
fn check_series(series: &[Vec<f64>], expected: usize, kind: &str) -> Result<usize, PlantError> {
    check_length(&format!("{kind} series"), expected, series.len())?;
    let samples = series.first().map_or(0, Vec::len);
    for (index, s) in series.iter().enumerate() {
        check_length(&format!("{kind} {} samples", index + 1), samples, s.len())?;
        if let Some(position) = s.iter().position(|x| !x.is_finite()) {
            return Err(PlantError::NonFinite {
                what: format!("{kind} {}", index + 1),
                index: position,
                value: s[position],
            });
        }
    }
    Ok(samples)
}
