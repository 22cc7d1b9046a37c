//! Discretized channels, step responses and the simulation state of a plant.

use crate::error::PlantError;
use signal::{Channel, LagMatrix};

/// One first-order section: `x(k+1) = a x(k) + b1 u(k−d) + b2 u(k−d−1)`, the
/// channel's output is `x` (SPEC §2.2; `a = 1` is an integrator).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstOrder {
    /// Pole `a = e^{−Ts/τ}` (1 for an integrator).
    pub a: f64,
    /// Weight of `u(k−d)`.
    pub b1: f64,
    /// Weight of `u(k−d−1)`; zero unless the dead time has a fractional part.
    pub b2: f64,
}

/// A second-order section: `x(k+1) = Φ x(k) + Γ_new u(k−d) + Γ_old u(k−d−1)`, the
/// channel's output is `C x`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SecondOrder {
    /// `Φ = e^{A Ts}`.
    pub transition: [[f64; 2]; 2],
    /// `Γ_new`, the weight of `u(k−d)`.
    pub input_new: [f64; 2],
    /// `Γ_old`, the weight of `u(k−d−1)` (zero without a fractional dead time).
    pub input_old: [f64; 2],
    /// `C`.
    pub output: [f64; 2],
    /// Whether the section integrates (an integrator behind a lag: state 0 the
    /// lag's output, state 1 its integral; `Φ` has the eigenvalue 1).
    pub integrating: bool,
}

impl SecondOrder {
    fn integrates(&self) -> bool {
        self.integrating
    }
}

/// A step-response curve as a channel: the FIR of its impulse response
/// `h_l = s_l − s_{l−1}` (`s_0 = 0`) over `u(k−1) … u(k−N)`, plus the ramp
/// `ρ Σ_{l > N} u(k−l)` of an integrating curve (`ρ = s_N − s_{N−1}`).
#[derive(Debug, Clone, PartialEq)]
pub struct StepCurve {
    coefficients: Vec<f64>,
    impulse: Vec<f64>,
    ramp: f64,
}

impl StepCurve {
    pub(crate) fn new(coefficients: &[f64], ramps: bool) -> Self {
        let n = coefficients.len();
        let impulse = (0..n)
            .map(|l| coefficients[l] - if l == 0 { 0.0 } else { coefficients[l - 1] })
            .collect();
        let ramp = if ramps && n >= 2 {
            coefficients[n - 1] - coefficients[n - 2]
        } else {
            0.0
        };
        Self {
            coefficients: coefficients.to_vec(),
            impulse,
            ramp,
        }
    }

    /// `s_1 … s_N` as given.
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// The slope per sample after the curve ends (0 when it settles).
    pub fn ramp(&self) -> f64 {
        self.ramp
    }

    /// `s_l` for any `l ≥ 0`: 0 at `l = 0`, the curve, then held or ramped.
    pub fn at(&self, l: usize) -> f64 {
        let n = self.coefficients.len();
        if l == 0 {
            0.0
        } else if l <= n {
            self.coefficients[l - 1]
        } else if self.ramp == 0.0 {
            self.coefficients[n - 1]
        } else {
            self.coefficients[n - 1] + (l - n) as f64 * self.ramp
        }
    }
}

/// What a discretized channel computes.
#[derive(Debug, Clone, PartialEq)]
pub enum Dynamics {
    /// Exactly zero.
    Absent,
    /// FOPDT and the pure integrator.
    FirstOrder(FirstOrder),
    /// SOPDT and the integrator with a lag.
    SecondOrder(SecondOrder),
    /// A step-response curve.
    StepResponse(StepCurve),
}

/// One discretized channel: its whole-sample delay and its dynamics.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteChannel {
    /// Whole-sample delay `d` (a curve's leading zeros).
    pub delay: usize,
    /// Whether the dead time has a fractional part `f > 0`.
    pub fractional: bool,
    /// The recurrence.
    pub dynamics: Dynamics,
}

impl DiscreteChannel {
    /// The discretization of an absent channel: contributes nothing.
    pub const ABSENT: DiscreteChannel = DiscreteChannel {
        delay: 0,
        fractional: false,
        dynamics: Dynamics::Absent,
    };

    /// The first-order section, when the channel is one (FOPDT, pure integrator).
    pub fn first_order(&self) -> Option<&FirstOrder> {
        match &self.dynamics {
            Dynamics::FirstOrder(f) => Some(f),
            _ => None,
        }
    }

    /// Whether the channel contributes nothing.
    pub fn is_absent(&self) -> bool {
        match &self.dynamics {
            Dynamics::Absent => true,
            Dynamics::FirstOrder(f) => f.b1 == 0.0 && f.b2 == 0.0,
            Dynamics::SecondOrder(s) => s.output == [0.0, 0.0],
            Dynamics::StepResponse(c) => c.coefficients.iter().all(|&s| s == 0.0),
        }
    }

    /// Whether the channel integrates (no steady state under a constant input).
    pub fn is_integrating(&self) -> bool {
        !self.is_absent()
            && match &self.dynamics {
                Dynamics::Absent => false,
                #[allow(clippy::float_cmp)]
                Dynamics::FirstOrder(f) => f.a == 1.0,
                Dynamics::SecondOrder(s) => s.integrates(),
                Dynamics::StepResponse(c) => c.ramp != 0.0,
            }
    }

    /// The longest lag through which `u` reaches `y` at the start of the response:
    /// `d + 1`, `+1` with a fractional dead time (the `b2 u(k−d−1)` term). Zero for
    /// an absent channel.
    pub fn total_lag(&self) -> usize {
        if self.is_absent() {
            0
        } else {
            self.delay + 1 + usize::from(self.fractional)
        }
    }

    /// The oldest input the recurrence reads after `u(k)` is pushed: `u(k − lag)`
    /// with this lag (`d + 1`; `N` for a curve of `N` samples).
    pub fn deepest_lag(&self) -> usize {
        match &self.dynamics {
            Dynamics::Absent => 0,
            Dynamics::FirstOrder(_) | Dynamics::SecondOrder(_) => self.delay + 1,
            Dynamics::StepResponse(c) => c.coefficients.len(),
        }
    }

    /// States the channel keeps besides its output (2 for a second-order section,
    /// 1 for a curve's ramp sum).
    pub fn internal_len(&self) -> usize {
        match &self.dynamics {
            Dynamics::Absent | Dynamics::FirstOrder(_) => 0,
            Dynamics::SecondOrder(_) => 2,
            Dynamics::StepResponse(_) => 1,
        }
    }

    /// Advances the channel from `k` to `k + 1`: `output` is its contribution
    /// `x(k)` to the output on entry and `x(k+1)` on return, `internal` its other
    /// states ([`DiscreteChannel::internal_len`]), `past(lag)` is `u(k − lag)` with
    /// `u(k)` the input just applied (lags up to [`DiscreteChannel::deepest_lag`]).
    #[inline]
    pub fn advance(&self, output: &mut f64, internal: &mut [f64], past: impl Fn(usize) -> f64) {
        match &self.dynamics {
            Dynamics::Absent => {}
            Dynamics::FirstOrder(f) => {
                let delayed = past(self.delay);
                let older = past(self.delay + 1);
                *output = f.a * *output + f.b1 * delayed + f.b2 * older;
            }
            Dynamics::SecondOrder(s) => {
                let delayed = past(self.delay);
                let older = past(self.delay + 1);
                let (x0, x1) = (internal[0], internal[1]);
                let phi = &s.transition;
                internal[0] = phi[0][0] * x0
                    + phi[0][1] * x1
                    + s.input_new[0] * delayed
                    + s.input_old[0] * older;
                internal[1] = phi[1][0] * x0
                    + phi[1][1] * x1
                    + s.input_new[1] * delayed
                    + s.input_old[1] * older;
                *output = s.output[0] * internal[0] + s.output[1] * internal[1];
            }
            Dynamics::StepResponse(c) => {
                let n = c.coefficients.len();
                internal[0] += past(n);
                let mut sum = c.ramp * internal[0];
                for lag in self.delay..n {
                    sum += c.impulse[lag] * past(lag);
                }
                *output = sum;
            }
        }
    }

    /// The steady state of a constant input `u`: `(output, internal)` with which the
    /// channel stays put. An integrating channel has none: its integral starts at
    /// zero (its output 0, a ramp's sum 0), its lag at the lag's steady state.
    pub fn steady_state(&self, u: f64, internal: &mut [f64]) -> f64 {
        match &self.dynamics {
            Dynamics::Absent => 0.0,
            Dynamics::FirstOrder(f) => {
                if self.is_integrating() || self.is_absent() {
                    0.0
                } else {
                    (f.b1 + f.b2) * u / (1.0 - f.a)
                }
            }
            Dynamics::SecondOrder(s) => {
                let g = [
                    (s.input_new[0] + s.input_old[0]) * u,
                    (s.input_new[1] + s.input_old[1]) * u,
                ];
                let phi = &s.transition;
                if s.integrates() {
                    internal[0] = g[0] / (1.0 - phi[0][0]);
                    internal[1] = 0.0;
                } else {
                    // (I − Φ) x = g, by Cramer's rule.
                    let (m00, m01, m10, m11) =
                        (1.0 - phi[0][0], -phi[0][1], -phi[1][0], 1.0 - phi[1][1]);
                    let det = m00 * m11 - m01 * m10;
                    internal[0] = (g[0] * m11 - m01 * g[1]) / det;
                    internal[1] = (m00 * g[1] - m10 * g[0]) / det;
                }
                s.output[0] * internal[0] + s.output[1] * internal[1]
            }
            Dynamics::StepResponse(c) => {
                internal[0] = 0.0;
                c.impulse[self.delay..].iter().sum::<f64>() * u
            }
        }
    }

    /// `S_1 … S_horizon` of this channel alone.
    pub fn step_response(&self, horizon: usize) -> Vec<f64> {
        match &self.dynamics {
            Dynamics::StepResponse(c) => (1..=horizon).map(|l| c.at(l)).collect(),
            Dynamics::FirstOrder(f) => {
                // With u(k) = 1 for k ≥ 0: x(l) = a x(l−1) + b1 [l−1 ≥ d] + b2 [l−1 ≥ d+1].
                let mut x = 0.0;
                (1..=horizon)
                    .map(|l| {
                        let k = l - 1;
                        x = f.a * x
                            + if k >= self.delay { f.b1 } else { 0.0 }
                            + if k > self.delay { f.b2 } else { 0.0 };
                        x
                    })
                    .collect()
            }
            _ => {
                let mut output = 0.0;
                let mut internal = [0.0; 2];
                (1..=horizon)
                    .map(|l| {
                        let k = l - 1;
                        self.advance(
                            &mut output,
                            &mut internal,
                            |lag| {
                                if lag <= k { 1.0 } else { 0.0 }
                            },
                        );
                        output
                    })
                    .collect()
            }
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

    /// The discretized `channel`. Panics when out of range.
    pub fn channel(&self, channel: Channel) -> &DiscreteChannel {
        let (output, input) = (channel.output, channel.input);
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
                    .map(|j| self.channel(Channel::new(i, j)).delay + 1)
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
            for (l, value) in channel.step_response(horizon).into_iter().enumerate() {
                response[l * block + index] = value;
            }
        }
        response
    }

    /// Whether output `output` (0-based) has an integrating channel.
    pub fn output_integrates(&self, output: usize) -> bool {
        (0..self.inputs).any(|j| self.channel(Channel::new(output, j)).is_integrating())
    }
}

/// The simulation state of a discretized plant: one output state per channel (its
/// contribution to `y`, plus the internal states of a second-order section or a
/// curve's ramp sum) and one delay line (ring buffer) per input, sized by the
/// deepest lag any channel reads (`d + 1`, or a curve's length).
///
/// Timing (SPEC §2.4): [`DiscretePlant::output`] is `y(k)` (noise-free);
/// [`DiscretePlant::step`] takes `u(k)`, advances every state to `k + 1` and writes
/// `y(k+1)`. Initial state zero and `u(k < 0) = 0`.
#[derive(Debug, Clone)]
pub struct DiscretePlant {
    model: DiscreteModel,
    /// `x_ij(k)`, each channel's contribution to `y_i(k)`, row-major like the channels.
    states: Vec<f64>,
    /// The channels' internal states, channel after channel.
    internal: Vec<f64>,
    /// Where each channel's internal states start in `internal` (one more entry at
    /// the end).
    internal_start: Vec<usize>,
    /// Delay lines, `ring_len` slots per input; slot `head` holds the latest `u_j`.
    history: Vec<f64>,
    ring_len: usize,
    head: usize,
}

impl DiscretePlant {
    /// A plant at rest. Allocates its states and delay lines here, once; `step`
    /// does not allocate.
    pub fn new(model: DiscreteModel) -> Self {
        let deepest = model
            .channels
            .iter()
            .map(DiscreteChannel::deepest_lag)
            .max()
            .unwrap_or(0);
        // u(k − deepest) must still be in the ring after u(k) is pushed (at least
        // two slots, as for an FOPDT channel without delay).
        let ring_len = deepest.max(1) + 1;
        let mut internal_start = Vec::with_capacity(model.channels.len() + 1);
        let mut total = 0;
        for channel in &model.channels {
            internal_start.push(total);
            total += channel.internal_len();
        }
        internal_start.push(total);
        Self {
            states: vec![0.0; model.outputs * model.inputs],
            internal: vec![0.0; total],
            internal_start,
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
        self.internal.fill(0.0);
        self.history.fill(0.0);
        self.head = 0;
    }

    /// The steady state of a constant input `u`: every delay line holds `u_j`
    /// and every channel state its fixed point (FOPDT: `x_ij = (b1 + b2) u_j / (1 − a)`,
    /// that is `K_ij u_j`), so with `u` held the output stays at `Σ_j K_ij u_j`.
    /// The initial condition of `lsim` started "from steady state". An integrating
    /// channel has no steady state: its integral starts at zero
    /// ([`DiscreteChannel::steady_state`]), so its output ramps by its slope × `u_j`.
    pub fn set_steady_state(&mut self, u: &[f64]) -> Result<(), PlantError> {
        check_length("u", self.model.inputs, u.len())?;
        let ring = self.ring_len;
        for (j, &value) in u.iter().enumerate() {
            self.history[j * ring..(j + 1) * ring].fill(value);
        }
        for (index, channel) in self.model.channels.iter().enumerate() {
            let j = index % self.model.inputs;
            let internal =
                &mut self.internal[self.internal_start[index]..self.internal_start[index + 1]];
            self.states[index] = if channel.is_absent() {
                0.0
            } else {
                channel.steady_state(u[j], internal)
            };
        }
        Ok(())
    }

    /// Copies the state of `other` (same model shape) without allocating: used to
    /// predict ahead from the current state.
    pub fn copy_state_from(&mut self, other: &DiscretePlant) {
        self.states.copy_from_slice(&other.states);
        self.internal.copy_from_slice(&other.internal);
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
        let head = self.head;
        for (index, channel) in self.model.channels.iter().enumerate() {
            let j = index % self.model.inputs;
            let line = &self.history[j * ring..(j + 1) * ring];
            let internal =
                &mut self.internal[self.internal_start[index]..self.internal_start[index + 1]];
            channel.advance(&mut self.states[index], internal, |lag| {
                line[(head + ring - lag) % ring]
            });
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
