//! Discretized channels, step responses and the simulation state of a plant.

use crate::error::PlantError;
use signal::LagMatrix;

/// One ZOH-discretized FOPDT channel:
/// `x(k+1) = a x(k) + b1 u(k−d) + b2 u(k−d−1)` (SPEC §2.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteChannel {
    /// Pole `a = e^{−Ts/τ}`.
    pub a: f64,
    /// Weight of `u(k−d)`.
    pub b1: f64,
    /// Weight of `u(k−d−1)`; zero unless the dead time has a fractional part.
    pub b2: f64,
    /// Whole-sample delay `d`.
    pub delay: usize,
    /// Whether the dead time has a fractional part `f > 0`.
    pub fractional: bool,
}

impl DiscreteChannel {
    /// The discretization of an absent channel (zero gain): contributes nothing.
    pub const ABSENT: DiscreteChannel = DiscreteChannel {
        a: 0.0,
        b1: 0.0,
        b2: 0.0,
        delay: 0,
        fractional: false,
    };

    /// Whether the channel contributes nothing.
    pub fn is_absent(&self) -> bool {
        self.b1 == 0.0 && self.b2 == 0.0
    }

    /// The longest lag through which `u` reaches `y`: `d + 1`, `+1` with a fractional
    /// dead time (the `b2 u(k−d−1)` term). Zero for an absent channel.
    pub fn total_lag(&self) -> usize {
        if self.is_absent() {
            0
        } else {
            self.delay + 1 + usize::from(self.fractional)
        }
    }
}

/// A discretized `n_y × n_u` model: the structure the plant simulation and the
/// controller share.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteModel {
    outputs: usize,
    inputs: usize,
    channels: Vec<DiscreteChannel>,
    sample_time: f64,
}

impl DiscreteModel {
    /// A model from row-major channels; used by [`crate::TransferMatrix::discretize`].
    pub(crate) fn from_channels(
        outputs: usize,
        inputs: usize,
        channels: Vec<DiscreteChannel>,
        sample_time: f64,
    ) -> Self {
        debug_assert_eq!(channels.len(), outputs * inputs);
        Self {
            outputs,
            inputs,
            channels,
            sample_time,
        }
    }

    /// Number of outputs `n_y`.
    pub fn outputs(&self) -> usize {
        self.outputs
    }

    /// Number of inputs `n_u`.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// Sample time `Ts`.
    pub fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// Channel input `input` → output `output` (0-based). Panics when out of range.
    pub fn channel(&self, output: usize, input: usize) -> &DiscreteChannel {
        assert!(output < self.outputs && input < self.inputs);
        &self.channels[output * self.inputs + input]
    }

    /// The nominal lags `s_ij = d_ij + 1` (SPEC §4), `[output][input]`: the first
    /// sample at which input `j` can reach output `i`, where the `paper-1` and
    /// `paper-2` lag windows of the Granger sweep start. An absent channel gets
    /// `d + 1 = 1` as well (its delay is 0).
    pub fn nominal_lags(&self) -> LagMatrix {
        let rows = (0..self.outputs)
            .map(|i| {
                (0..self.inputs)
                    .map(|j| self.channel(i, j).delay + 1)
                    .collect()
            })
            .collect();
        // A model has at least one channel, one per (output, input), and d + 1 ≥ 1.
        LagMatrix::new(rows).expect("a discretized model's lags form a valid LagMatrix")
    }

    /// The longest total lag of any channel (SPEC §3 validation: `P` must exceed it).
    pub fn max_total_lag(&self) -> usize {
        self.channels
            .iter()
            .map(DiscreteChannel::total_lag)
            .max()
            .unwrap_or(0)
    }

    /// Step-response coefficients `S_1 … S_horizon` (SPEC §3): the response at sample
    /// `l` to a unit step in input `j` applied from sample 0, zero state. The result
    /// is row-major per sample: `S_l[i][j]` at `(l − 1) n_y n_u + i n_u + j`.
    pub fn step_response(&self, horizon: usize) -> Vec<f64> {
        let block = self.outputs * self.inputs;
        let mut response = vec![0.0; horizon * block];
        for (index, channel) in self.channels.iter().enumerate() {
            // With u(k) = 1 for k ≥ 0: x(l) = a x(l−1) + b1 [l−1 ≥ d] + b2 [l−1 ≥ d+1].
            let mut x = 0.0;
            for l in 1..=horizon {
                let k = l - 1;
                x = channel.a * x
                    + if k >= channel.delay { channel.b1 } else { 0.0 }
                    + if k > channel.delay { channel.b2 } else { 0.0 };
                response[(l - 1) * block + index] = x;
            }
        }
        response
    }
}

/// The simulation state of a discretized plant: one first-order state per channel
/// and one delay line (ring buffer) per input, sized by that input's longest delay.
///
/// Timing (SPEC §2.4): [`DiscretePlant::output`] is `y(k)` (noise-free);
/// [`DiscretePlant::step`] takes `u(k)`, advances every state to `k + 1` and writes
/// `y(k+1)`. Initial state zero and `u(k < 0) = 0`.
#[derive(Debug, Clone)]
pub struct DiscretePlant {
    model: DiscreteModel,
    /// `x_ij(k)`, row-major like the channels.
    states: Vec<f64>,
    /// Delay lines, `ring_len` slots per input; slot `head` holds the latest `u_j`.
    history: Vec<f64>,
    ring_len: usize,
    head: usize,
}

impl DiscretePlant {
    /// A plant at rest. Allocates its states and delay lines here, once; `step`
    /// does not allocate.
    pub fn new(model: DiscreteModel) -> Self {
        let longest_delay = model.channels.iter().map(|c| c.delay).max().unwrap_or(0);
        // u(k−d−1) must still be in the ring after u(k) is pushed.
        let ring_len = longest_delay + 2;
        Self {
            states: vec![0.0; model.outputs * model.inputs],
            history: vec![0.0; model.inputs * ring_len],
            ring_len,
            head: 0,
            model,
        }
    }

    /// The discretized model this plant simulates.
    pub fn model(&self) -> &DiscreteModel {
        &self.model
    }

    /// Back to rest: zero states, zero input history.
    pub fn reset(&mut self) {
        self.states.fill(0.0);
        self.history.fill(0.0);
        self.head = 0;
    }

    /// The steady state of a constant input `u`: every delay line holds `u_j`
    /// and every channel state its fixed point `x_ij = (b1 + b2) u_j / (1 − a)`
    /// (that is `K_ij u_j`), so with `u` held the output stays at `Σ_j K_ij u_j`.
    /// The initial condition of `lsim` started "from steady state".
    pub fn set_steady_state(&mut self, u: &[f64]) -> Result<(), PlantError> {
        check_length("u", self.model.inputs, u.len())?;
        let ring = self.ring_len;
        for (j, &value) in u.iter().enumerate() {
            self.history[j * ring..(j + 1) * ring].fill(value);
        }
        for (index, channel) in self.model.channels.iter().enumerate() {
            let j = index % self.model.inputs;
            self.states[index] = if channel.is_absent() {
                0.0
            } else {
                (channel.b1 + channel.b2) * u[j] / (1.0 - channel.a)
            };
        }
        Ok(())
    }

    /// Copies the state of `other` (same model shape) without allocating: used to
    /// predict ahead from the current state.
    pub fn copy_state_from(&mut self, other: &DiscretePlant) {
        self.states.copy_from_slice(&other.states);
        self.history.copy_from_slice(&other.history);
        self.head = other.head;
    }

    /// Writes the noise-free output `y(k) = Σ_j x_ij(k)`.
    pub fn output(&self, y: &mut [f64]) -> Result<(), PlantError> {
        check_length("y", self.model.outputs, y.len())?;
        for (i, yi) in y.iter_mut().enumerate() {
            *yi = self.states[i * self.model.inputs..(i + 1) * self.model.inputs]
                .iter()
                .sum();
        }
        Ok(())
    }

    /// Applies `u(k)`, advances to `k + 1`, writes `y(k+1)` (noise-free).
    pub fn step(&mut self, u: &[f64], y: &mut [f64]) -> Result<(), PlantError> {
        check_length("u", self.model.inputs, u.len())?;
        check_length("y", self.model.outputs, y.len())?;
        self.advance(u);
        self.output(y)
    }

    /// Applies `u(k)` and advances every state to `k + 1`. `u` must have `n_u`
    /// entries (checked by [`DiscretePlant::step`]; a debug assertion here).
    pub fn advance(&mut self, u: &[f64]) {
        debug_assert_eq!(u.len(), self.model.inputs);
        let ring = self.ring_len;
        self.head = (self.head + 1) % ring;
        for (j, &value) in u.iter().enumerate() {
            self.history[j * ring + self.head] = value;
        }
        for (index, channel) in self.model.channels.iter().enumerate() {
            let j = index % self.model.inputs;
            let line = &self.history[j * ring..(j + 1) * ring];
            let delayed = line[(self.head + ring - channel.delay) % ring];
            let older = line[(self.head + ring - channel.delay - 1) % ring];
            self.states[index] =
                channel.a * self.states[index] + channel.b1 * delayed + channel.b2 * older;
        }
    }
}

fn check_length(what: &str, expected: usize, found: usize) -> Result<(), PlantError> {
    if expected == found {
        Ok(())
    } else {
        Err(PlantError::Length {
            what: what.to_owned(),
            expected,
            found,
        })
    }
}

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
    let samples = check_series(inputs, model.inputs, "input")?;
    let mut plant = DiscretePlant::new(model.clone());
    if initial == InitialCondition::SteadyAtFirstInput && samples > 0 {
        let first: Vec<f64> = inputs.iter().map(|s| s[0]).collect();
        plant.set_steady_state(&first)?;
    }
    let mut outputs = vec![vec![0.0; samples]; model.outputs];
    let mut u = vec![0.0; model.inputs];
    let mut y = vec![0.0; model.outputs];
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
    let samples = check_series(inputs, model.inputs, "input")?;
    let output_samples = check_series(outputs, model.outputs, "output")?;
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
