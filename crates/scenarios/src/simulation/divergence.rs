//! When a closed loop counts as diverged: `1e6 ×` the scale of each kind of
//! signal (SPEC §3, docs/method.md).

use plant::NoiseModel;

use crate::error::ScenarioError;
use crate::format::{DitherSignal, Scenario};

/// A signal diverged when its magnitude passes this many times its scale (SPEC §3):
/// growth by six orders of magnitude beyond everything the scenario's own
/// signals explain.
const DIVERGENCE_FACTOR: f64 = 1e6;

/// The magnitudes past which an output or an input counts as diverged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct DivergenceLimits {
    /// Limit on every `|y_i(k)|`.
    pub(super) output: f64,
    /// Limit on every `|u_j(k)|`.
    pub(super) input: f64,
}

/// `1e6 ×` the scale of each kind of signal (an earlier rule, `1e6 ×` the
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
///
/// `peaks` are `(max |r_i(k)|, max |load_i(k)|)` over the run.
pub(super) fn divergence_limits(
    scenario: &Scenario,
    noise: &NoiseModel,
    peaks: (f64, f64),
) -> DivergenceLimits {
    let (setpoint_peak, load_peak) = peaks;
    let matrix = &scenario.model.matrix;
    let (ny, nu) = (matrix.outputs(), matrix.inputs());
    let gains = faer::Mat::from_fn(ny, nu, |i, j| {
        matrix.channel(plant::Channel::new(i, j)).gain
    });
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
        .max(setpoint_peak)
        .max(load_peak)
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

pub(super) fn check_bounded(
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
