//! The controller's internal model: its state, `ŷ_model(k)`, and the free response
//! with every future input held at `u(k−1)` (SPEC §3).
//!
//! Parametric channels (FOPDT, SOPDT, integrating) keep their ZOH states and the
//! input history they read. Step-response channels are predicted the DMC way: per
//! output, the vector `W_i(l)`, `l = 0 … L`, of the curves' part of `ŷ_i(k + l)` with
//! the inputs held from `k` on (`L = max(P, N)`, `N` the longest curve). Applying
//! `u(k)` adds `Σ_j s_ij(l) Δu_j(k)` to every entry and shifts the vector by one
//! sample; the entry that comes in at `L` is `W_i(L) + Σ_j ρ_ij u_j(k)` (exact once
//! `L ≥ N`: every curve is then held, `ρ = 0`, or ramps by `ρ` per sample). A step
//! costs `O(L n_y n_u)`; the free response over `P` is `W_i(1 … P)` itself.
//!
//! Its part of the gradient, `2 ΘᵀQ̄ W`, is not a product per step: with
//! `c_imj = Σ_{l=m+1}^{P} s_ij(l − m) W_i(l)` (so `g_mj = 2 Σ_i q_i c_imj`), the
//! shift gives `c_imj(k+1) = c_i(m+1)j(k) + s_ij(P − m) W_i(k, P+1) +
//! Σ_j' T_imjj' Δu_j'(k)`, `T_imjj' = Σ_{l=m+1}^{P} s_ij(l − m) s_ij'(l + 1)`
//! precomputed: `O(P n_y n_u²)` per step, whatever the curves' length beyond `P`.

use plant::{Channel, DiscreteChannel, DiscreteModel, Dynamics};

fn is_curve(channel: &DiscreteChannel) -> bool {
    matches!(channel.dynamics, Dynamics::StepResponse(_)) && !channel.is_absent()
}

fn channels(model: &DiscreteModel) -> impl Iterator<Item = &DiscreteChannel> {
    (0..model.outputs())
        .flat_map(|i| (0..model.inputs()).map(move |j| (i, j)))
        .map(|(i, j)| model.channel(Channel::new(i, j)))
}

/// The longest delay `d` (samples) of any parametric channel of `model`, absent ones
/// included (their delay is 0); step-response curves keep no input history here.
pub(crate) fn longest_delay(model: &DiscreteModel) -> usize {
    channels(model)
        .filter(|c| !is_curve(c))
        .map(|c| c.delay)
        .max()
        .unwrap_or(0)
}

/// Past inputs the [`Predictor`] keeps per input: the longest delay + 2.
pub(crate) fn history_depth(model: &DiscreteModel) -> usize {
    longest_delay(model).saturating_add(2)
}

/// Whether `model` has a step-response channel (so the state holds `W_i(1 … P)`).
fn has_curves(model: &DiscreteModel) -> bool {
    channels(model).any(is_curve)
}

/// [`Predictor::state_len`] of a predictor of `model`, without building one:
/// `n_y n_u + (second-order states) + n_u (d_max + 2)` (saturating, for validation
/// of absurd models). Step-response curves are not in it: their part of the
/// gradient is kept by the predictor ([`Predictor::add_curve_gradient`]).
pub(crate) fn state_len(model: &DiscreteModel) -> usize {
    let (outputs, inputs) = (model.outputs(), model.inputs());
    let internal: usize = channels(model)
        .filter(|c| !is_curve(c))
        .map(DiscreteChannel::internal_len)
        .sum();
    outputs
        .saturating_mul(inputs)
        .saturating_add(internal)
        .saturating_add(inputs.saturating_mul(history_depth(model)))
}

/// The step-response part of the model as a DMC prediction vector.
#[derive(Debug, Clone)]
struct CurvePrediction {
    /// `L`: the vector holds `W_i(0 … L)`.
    length: usize,
    /// `W`, `L + 1` entries per output.
    vector: Vec<f64>,
    /// `s_ij(l)` at `(i n_u + j) L + l − 1` for `l = 1 … L` (0 for other channels).
    steps: Vec<f64>,
    /// `ρ_ij` at `i n_u + j`.
    ramps: Vec<f64>,
    /// `Δu_j(k)`, scratch.
    moves: Vec<f64>,
    /// `C_mj = Σ_i q_i c_imj` at `m n_u + j`, `m = 0 … P−1`.
    sums: Vec<f64>,
    /// `q_i s_ij(P − m)` at `i P n_u + m n_u + j`.
    tail: Vec<f64>,
    /// `Σ_i q_i T_imjj'` at `j' P n_u + m n_u + j`.
    cross: Vec<f64>,
    /// `W_i(k, P + 1)`, scratch.
    incoming: Vec<f64>,
}

impl CurvePrediction {
    /// `s_ij(l)`, `l = 1 … L`.
    fn step(&self, i: usize, j: usize, l: usize, inputs: usize) -> f64 {
        self.steps[(i * inputs + j) * self.length + l - 1]
    }

    /// The weighted tables for output weights `weights`, and `C` from the current
    /// prediction vector (allocates).
    fn set_weights(&mut self, weights: &[f64], horizon: usize, outputs: usize, inputs: usize) {
        let mut tail = vec![0.0; horizon * inputs * outputs];
        let mut cross = vec![0.0; horizon * inputs * inputs];
        for m in 0..horizon {
            for j in 0..inputs {
                let at = m * inputs + j;
                let block = horizon * inputs;
                for (i, &q) in weights.iter().enumerate() {
                    tail[i * block + at] = q * self.step(i, j, horizon - m, inputs);
                    for other in 0..inputs {
                        cross[other * block + at] += q
                            * (m + 1..=horizon)
                                .map(|l| {
                                    self.step(i, j, l - m, inputs)
                                        * self.step(i, other, l + 1, inputs)
                                })
                                .sum::<f64>();
                    }
                }
                self.sums[at] = weights
                    .iter()
                    .enumerate()
                    .map(|(i, &q)| {
                        let w = &self.vector[i * (self.length + 1)..];
                        q * (m + 1..=horizon)
                            .map(|l| self.step(i, j, l - m, inputs) * w[l])
                            .sum::<f64>()
                    })
                    .sum();
            }
        }
        self.tail = tail;
        self.cross = cross;
    }
}

/// The nominal model as the controller runs it.
///
/// Its parametric channels advance exactly as [`plant::DiscretePlant`] does (same
/// recurrence, same floating-point operations, so for a model without curves `d̂`
/// equals the `ds` of SPEC §2.6 bit for bit), and its state stays readable: the
/// channel states, the input history and the curves' prediction vector. The free
/// response with the input held at `u(k−1)` is linear in that state, so the
/// controller precomputes its effect on `g` and on the unconstrained optimum once
/// ([`Predictor::free_response_basis`]) instead of simulating `P` samples per step.
#[derive(Debug, Clone)]
pub(crate) struct Predictor {
    outputs: usize,
    inputs: usize,
    horizon: usize,
    /// Row-major like the model: channel (i, j) at `i n_u + j`; curves are absent
    /// here (they live in `curves`).
    channels: Vec<DiscreteChannel>,
    /// `x_ij(k)`, each parametric channel's contribution to `ŷ_i(k)`, row-major.
    states: Vec<f64>,
    /// The second-order sections' internal states, channel after channel.
    internal: Vec<f64>,
    internal_start: Vec<usize>,
    /// Past inputs, newest first: `past[j depth + s] = u_j(k − 1 − s)`.
    past: Vec<f64>,
    /// Entries kept per input: the longest delay + 2 (`u(k−d−1)` is still needed after
    /// `u(k)` is pushed).
    depth: usize,
    curves: Option<CurvePrediction>,
}

impl Predictor {
    /// A model at rest (`x = 0`, `u(k < 0) = 0`) predicting over `horizon` samples.
    /// Allocates its state here, once.
    pub(crate) fn new(model: &DiscreteModel, horizon: usize) -> Self {
        debug_assert!(horizon >= 1);
        let (outputs, inputs) = (model.outputs(), model.inputs());
        let all: Vec<DiscreteChannel> = channels(model).cloned().collect();
        let depth = history_depth(model);
        let curves = has_curves(model).then(|| {
            let longest = all
                .iter()
                .filter(|c| is_curve(c))
                .map(|c| c.deepest_lag())
                .max()
                .unwrap_or(0);
            // W(P + 1) feeds the gradient sums: L ≥ P + 1.
            let length = (horizon + 1).max(longest);
            let mut steps = vec![0.0; outputs * length * inputs];
            let mut ramps = vec![0.0; outputs * inputs];
            for (index, channel) in all.iter().enumerate() {
                if let Dynamics::StepResponse(curve) = &channel.dynamics {
                    let (i, j) = (index / inputs, index % inputs);
                    for l in 1..=length {
                        steps[(i * inputs + j) * length + l - 1] = curve.at(l);
                    }
                    ramps[index] = curve.ramp();
                }
            }
            let mut curves = CurvePrediction {
                length,
                vector: vec![0.0; outputs * (length + 1)],
                moves: vec![0.0; inputs],
                sums: vec![0.0; horizon * inputs],
                tail: Vec::new(),
                cross: Vec::new(),
                incoming: vec![0.0; outputs],
                steps,
                ramps,
            };
            curves.set_weights(&vec![1.0; outputs], horizon, outputs, inputs);
            curves
        });
        let channels: Vec<DiscreteChannel> = all
            .into_iter()
            .map(|c| {
                if is_curve(&c) {
                    DiscreteChannel::ABSENT
                } else {
                    c
                }
            })
            .collect();
        let mut internal_start = Vec::with_capacity(channels.len() + 1);
        let mut total = 0;
        for channel in &channels {
            internal_start.push(total);
            total += channel.internal_len();
        }
        internal_start.push(total);
        Self {
            outputs,
            inputs,
            horizon,
            states: vec![0.0; channels.len()],
            internal: vec![0.0; total],
            internal_start,
            past: vec![0.0; inputs * depth],
            depth,
            channels,
            curves,
        }
    }

    /// Writes `ŷ_model(k) = Σ_j x_ij(k)` (+ `W_i(0)` with curves).
    pub(crate) fn output(&self, y: &mut [f64]) {
        for (i, yi) in y.iter_mut().enumerate() {
            *yi = self.states[i * self.inputs..(i + 1) * self.inputs]
                .iter()
                .sum();
        }
        if let Some(curves) = &self.curves {
            for (i, yi) in y.iter_mut().enumerate() {
                *yi += curves.vector[i * (curves.length + 1)];
            }
        }
    }

    /// Adds the free response of the model to `response` (length `n_y P'`, `P' ≤ P`,
    /// sample-major: entry `(l − 1) n_y + i` is output i at `k + l`): every future
    /// input held at `u(k − 1)`, from the current state.
    pub(crate) fn add_free_response(&self, response: &mut [f64]) {
        let horizon = response.len() / self.outputs;
        let mut internal = [0.0; 2];
        for (index, channel) in self.channels.iter().enumerate() {
            let (i, j) = (index / self.inputs, index % self.inputs);
            let past = &self.past[j * self.depth..(j + 1) * self.depth];
            let held = past[0];
            let mut x = self.states[index];
            let own = &self.internal[self.internal_start[index]..self.internal_start[index + 1]];
            internal[..own.len()].copy_from_slice(own);
            for l in 1..=horizon {
                // At step l the input just applied is u(k + l − 1): u(k + l − 1 − lag)
                // is recorded (past[lag − l]) while lag ≥ l, else held.
                channel.advance(&mut x, &mut internal[..own.len()], |lag| {
                    if lag >= l { past[lag - l] } else { held }
                });
                response[(l - 1) * self.outputs + i] += x;
            }
        }
        self.add_curve_response(response);
    }

    /// Adds the curves' part of the free response, `W_i(1 … P')`.
    pub(crate) fn add_curve_response(&self, response: &mut [f64]) {
        let horizon = response.len() / self.outputs;
        if let Some(curves) = &self.curves {
            for i in 0..self.outputs {
                let w = &curves.vector[i * (curves.length + 1)..];
                for l in 1..=horizon {
                    response[(l - 1) * self.outputs + i] += w[l];
                }
            }
        }
    }

    /// Length of the state vector: the channel states and second-order internals,
    /// then `depth` past inputs per input (curves are not in it).
    pub(crate) fn state_len(&self) -> usize {
        self.states.len() + self.internal.len() + self.past.len()
    }

    /// Writes the state vector ([`Predictor::state_len`] order).
    pub(crate) fn write_state(&self, state: &mut [f64]) {
        let (channels, rest) = state.split_at_mut(self.states.len());
        channels.copy_from_slice(&self.states);
        let (internal, rest) = rest.split_at_mut(self.internal.len());
        internal.copy_from_slice(&self.internal);
        rest.copy_from_slice(&self.past);
    }

    /// Adds the curves' part of the gradient, `2 ΘᵀQ̄ W` (move-major, `n_u M`
    /// entries: `g[m n_u + j] += 2 C_mj`), for the weights of the last
    /// [`Predictor::set_weights`].
    pub(crate) fn add_curve_gradient(&self, gradient: &mut [f64]) {
        if let Some(curves) = &self.curves {
            for (g, c) in gradient.iter_mut().zip(&curves.sums) {
                *g += 2.0 * c;
            }
        }
    }

    /// The output weights `q_i` of the curves' gradient (allocates; the sums are
    /// recomputed from the prediction vector).
    pub(crate) fn set_weights(&mut self, weights: &[f64]) {
        let (horizon, outputs, inputs) = (self.horizon, self.outputs, self.inputs);
        if let Some(curves) = &mut self.curves {
            curves.set_weights(weights, horizon, outputs, inputs);
        }
    }

    /// Whether the model has step-response curves.
    pub(crate) fn has_curves(&self) -> bool {
        self.curves.is_some()
    }

    /// The free response over the predictor's horizon as a linear map of the state
    /// vector: column c is the response ([`Predictor::add_free_response`] layout) of a
    /// model whose state is the c-th unit vector. Allocates the result.
    pub(crate) fn free_response_basis(&self) -> Vec<Vec<f64>> {
        let horizon = self.horizon;
        let mut unit = self.clone();
        unit.curves = None;
        let (channels, internal) = (self.states.len(), self.internal.len());
        (0..self.state_len())
            .map(|c| {
                let mut column = vec![0.0; self.outputs * horizon];
                unit.states.fill(0.0);
                unit.internal.fill(0.0);
                unit.past.fill(0.0);
                if c < channels {
                    unit.states[c] = 1.0;
                } else if c < channels + internal {
                    unit.internal[c - channels] = 1.0;
                } else {
                    unit.past[c - channels - internal] = 1.0;
                }
                unit.add_free_response(&mut column);
                column
            })
            .collect()
    }

    /// The input applied last, `u(k − 1)` (zero before the first step).
    pub(crate) fn last_input(&self, j: usize) -> f64 {
        self.past[j * self.depth]
    }

    /// Applies `u(k)` and advances every state to `k + 1`, as
    /// [`plant::DiscretePlant::advance`] does.
    pub(crate) fn advance(&mut self, u: &[f64]) {
        debug_assert_eq!(u.len(), self.inputs);
        if let Some(curves) = &mut self.curves {
            for (j, (moved, &value)) in curves.moves.iter_mut().zip(u).enumerate() {
                *moved = value - self.past[j * self.depth];
            }
            let (length, inputs, horizon) = (curves.length, self.inputs, self.horizon);
            // The gradient sums from the vector before its update (W(k, P + 1)).
            for (i, slot) in curves.incoming.iter_mut().enumerate() {
                *slot = curves.vector[i * (length + 1) + horizon + 1];
            }
            // C(k+1)_m = C(k)_(m+1) + Σ_i q_i s_i(P − m) W_i(P+1) + Σ_j' T_j' Δu_j'.
            let block = horizon * inputs;
            curves.sums.copy_within(inputs.., 0);
            curves.sums[block - inputs..].fill(0.0);
            for (i, &incoming) in curves.incoming.iter().enumerate() {
                let tail = &curves.tail[i * block..][..block];
                for (sum, t) in curves.sums.iter_mut().zip(tail) {
                    *sum += t * incoming;
                }
            }
            for (j, &du) in curves.moves.iter().enumerate() {
                let cross = &curves.cross[j * block..][..block];
                for (sum, t) in curves.sums.iter_mut().zip(cross) {
                    *sum += t * du;
                }
            }
            for i in 0..self.outputs {
                let w = &mut curves.vector[i * (length + 1)..(i + 1) * (length + 1)];
                for (j, &du) in curves.moves.iter().enumerate() {
                    let steps = &curves.steps[(i * inputs + j) * length..][..length];
                    for (entry, step) in w[1..].iter_mut().zip(steps) {
                        *entry += step * du;
                    }
                }
                let ramp: f64 = curves.ramps[i * inputs..(i + 1) * inputs]
                    .iter()
                    .zip(u)
                    .map(|(r, uj)| r * uj)
                    .sum();
                let incoming = w[length] + ramp;
                w.copy_within(1..=length, 0);
                w[length] = incoming;
            }
        }
        for (j, &value) in u.iter().enumerate() {
            let line = &mut self.past[j * self.depth..(j + 1) * self.depth];
            line.copy_within(0..self.depth - 1, 1);
            line[0] = value;
        }
        for (index, channel) in self.channels.iter().enumerate() {
            let j = index % self.inputs;
            let line = &self.past[j * self.depth..(j + 1) * self.depth];
            let internal =
                &mut self.internal[self.internal_start[index]..self.internal_start[index + 1]];
            channel.advance(&mut self.states[index], internal, |lag| line[lag]);
        }
    }
}

#[cfg(test)]
mod tests;
