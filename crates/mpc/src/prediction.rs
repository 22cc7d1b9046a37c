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
mod tests {
    use super::*;
    use plant::{
        ChannelModel, DiscretePlant, Fopdt, Integrating, Sopdt, StepResponse, TransferMatrix,
    };
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn fractional_model() -> DiscreteModel {
        let channel = |gain, time_constant, dead_time| Fopdt {
            gain,
            time_constant,
            dead_time,
        };
        TransferMatrix::new(
            vec![
                vec![channel(2.0, 5.0, 1.5), channel(-1.0, 3.0, 0.0)],
                vec![Fopdt::ABSENT, channel(0.5, 8.0, 4.25)],
                vec![channel(1.5, 2.0, 2.0), channel(0.7, 1.0, 0.3)],
            ],
            1.0,
        )
        .expect("valid model")
        .discretize()
    }

    /// Every kind in one 3 × 3: SOPDT (underdamped, with a lead, fractional dead
    /// time), integrating with and without a lag, curves that settle and ramp (one
    /// longer than the horizon), blank channels.
    fn mixed_model() -> DiscreteModel {
        let curve = |coefficients: Vec<f64>, ramps| {
            ChannelModel::from(StepResponse {
                coefficients,
                ramps,
            })
        };
        let long: Vec<f64> = (1..=45)
            .map(|l| {
                if l < 3 {
                    0.0
                } else {
                    1.0 - (-(l as f64 - 2.0) / 9.0).exp()
                }
            })
            .collect();
        TransferMatrix::new(
            vec![
                vec![
                    ChannelModel::from(Sopdt {
                        gain: 1.5,
                        time_constant: 3.0,
                        damping: 0.5,
                        lead: 1.0,
                        dead_time: 1.4,
                    }),
                    curve(long, false),
                    ChannelModel::None,
                ],
                vec![
                    ChannelModel::from(Integrating {
                        slope: 0.1,
                        time_constant: 0.0,
                        dead_time: 2.5,
                    }),
                    curve(vec![0.0, 0.2, 0.5, 0.9, 1.4], true),
                    ChannelModel::from(Sopdt::from_lags(-0.8, [4.0, 2.0], 0.0, 3.0)),
                ],
                vec![
                    ChannelModel::None,
                    ChannelModel::from(Integrating {
                        slope: -0.05,
                        time_constant: 2.0,
                        dead_time: 0.7,
                    }),
                    ChannelModel::from(Fopdt {
                        gain: 0.7,
                        time_constant: 1.0,
                        dead_time: 0.3,
                    }),
                ],
            ],
            1.0,
        )
        .expect("valid model")
        .discretize()
    }

    #[test]
    fn state_length_without_a_predictor_matches_the_predictor() {
        for model in [
            TransferMatrix::wood_berry().discretize(),
            fractional_model(),
            mixed_model(),
        ] {
            let predictor = Predictor::new(&model, 12);
            assert_eq!(state_len(&model), predictor.state_len());
            let basis = predictor.free_response_basis();
            assert_eq!(basis.len(), state_len(&model));
            assert!(
                basis
                    .iter()
                    .all(|column| column.len() == 12 * model.outputs())
            );
        }
        // Wood-Berry: 2 · 2 channel states + 2 inputs · (longest delay 7 + 2).
        let wood_berry = TransferMatrix::wood_berry().discretize();
        assert_eq!(longest_delay(&wood_berry), 7);
        assert_eq!(state_len(&wood_berry), 4 + 2 * 9);
    }

    #[test]
    fn model_output_is_bit_identical_to_discrete_plant() {
        for model in [
            TransferMatrix::wood_berry().discretize(),
            fractional_model(),
        ] {
            let mut predictor = Predictor::new(&model, 30);
            let mut plant = DiscretePlant::new(model.clone());
            let mut rng = ChaCha8Rng::seed_from_u64(11);
            let mut ours = vec![0.0; model.outputs()];
            let mut theirs = vec![0.0; model.outputs()];
            let mut u = vec![0.0; model.inputs()];
            for _ in 0..200 {
                predictor.output(&mut ours);
                plant.output(&mut theirs).expect("lengths match");
                for (a, b) in ours.iter().zip(&theirs) {
                    assert_eq!(a.to_bits(), b.to_bits());
                }
                for uj in &mut u {
                    *uj = rng.random_range(-3.0..3.0);
                }
                predictor.advance(&u);
                plant.advance(&u);
            }
        }
    }

    #[test]
    fn with_curves_the_model_output_is_the_plants_to_round_off() {
        // The plant runs a curve as an FIR on the input history, the predictor as a
        // DMC prediction vector: the same numbers by different sums.
        let model = mixed_model();
        let mut predictor = Predictor::new(&model, 30);
        let mut plant = DiscretePlant::new(model.clone());
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        let (mut ours, mut theirs) = (vec![0.0; 3], vec![0.0; 3]);
        let mut u = vec![0.0; 3];
        for _ in 0..400 {
            predictor.output(&mut ours);
            plant.output(&mut theirs).expect("lengths match");
            for (a, b) in ours.iter().zip(&theirs) {
                approx::assert_abs_diff_eq!(a, b, epsilon = 1e-11 * (1.0 + b.abs()));
            }
            for uj in &mut u {
                *uj = rng.random_range(-3.0..3.0);
            }
            predictor.advance(&u);
            plant.advance(&u);
        }
    }

    #[test]
    fn the_curves_gradient_sums_equal_the_product_with_the_dynamic_matrix() {
        // g_mj = 2 Σ_i q_i Σ_{l=m+1}^{P} s_ij(l − m) W_i(l), computed directly from the
        // prediction vector, against the recursion kept by `advance`.
        let model = mixed_model();
        let (outputs, inputs, horizon) = (3, 3, 30);
        let weights = [1.0, 0.5, 2.0];
        let steps = model.step_response(horizon);
        let mut predictor = Predictor::new(&model, horizon);
        assert!(predictor.has_curves());
        // Weights changed after a few steps: the sums are rebuilt from W.
        let mut rng = ChaCha8Rng::seed_from_u64(22);
        for _ in 0..7 {
            let u: Vec<f64> = (0..inputs).map(|_| rng.random_range(-3.0..3.0)).collect();
            predictor.advance(&u);
        }
        predictor.set_weights(&weights);
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        let mut u = vec![0.0; inputs];
        for _ in 0..200 {
            for uj in &mut u {
                *uj = rng.random_range(-3.0..3.0);
            }
            predictor.advance(&u);
            let mut w = vec![0.0; outputs * horizon];
            predictor.add_curve_response(&mut w);
            let mut ours = vec![0.0; inputs * horizon];
            predictor.add_curve_gradient(&mut ours);
            for m in 0..horizon {
                for j in 0..inputs {
                    let direct: f64 = (0..outputs)
                        .map(|i| {
                            // Only the curve channels: G12 and G22 of the mixed model.
                            let curve = matches!(
                                model.channel(Channel::new(i, j)).dynamics,
                                plant::Dynamics::StepResponse(_)
                            );
                            let s = |l: usize| {
                                if curve {
                                    steps[(l - 1) * outputs * inputs + i * inputs + j]
                                } else {
                                    0.0
                                }
                            };
                            2.0 * weights[i]
                                * (m + 1..=horizon)
                                    .map(|l| s(l - m) * w[(l - 1) * outputs + i])
                                    .sum::<f64>()
                        })
                        .sum();
                    approx::assert_abs_diff_eq!(
                        ours[m * inputs + j],
                        direct,
                        epsilon = 1e-10 * (1.0 + direct.abs())
                    );
                }
            }
        }
    }

    #[test]
    fn free_response_equals_simulating_a_copy_with_the_input_held() {
        for model in [
            TransferMatrix::wood_berry().discretize(),
            fractional_model(),
            mixed_model(),
        ] {
            let (outputs, inputs) = (model.outputs(), model.inputs());
            let horizon = 30;
            let mut predictor = Predictor::new(&model, 30);
            let mut plant = DiscretePlant::new(model.clone());
            let mut scratch = DiscretePlant::new(model.clone());
            let mut rng = ChaCha8Rng::seed_from_u64(5);
            let mut u = vec![0.0; inputs];
            let mut y = vec![0.0; outputs];
            for _ in 0..40 {
                for uj in &mut u {
                    *uj = rng.random_range(-3.0..3.0);
                }
                predictor.advance(&u);
                plant.advance(&u);

                let mut response = vec![0.0; outputs * horizon];
                predictor.add_free_response(&mut response);
                scratch.copy_state_from(&plant);
                for l in 1..=horizon {
                    scratch.step(&u, &mut y).expect("lengths match");
                    for i in 0..outputs {
                        approx::assert_abs_diff_eq!(
                            response[(l - 1) * outputs + i],
                            y[i],
                            epsilon = 1e-11 * (1.0 + y[i].abs())
                        );
                    }
                }
                for (j, &uj) in u.iter().enumerate() {
                    approx::assert_abs_diff_eq!(predictor.last_input(j), uj);
                }
                // The same response from the linear map of the state.
                // The same response from the linear map of the state (plus the
                // curves' prediction vector, which is not in the state).
                let basis = predictor.free_response_basis();
                let mut state = vec![0.0; predictor.state_len()];
                predictor.write_state(&mut state);
                let mut curves = vec![0.0; outputs * horizon];
                predictor.add_curve_response(&mut curves);
                for (row, value) in response.iter().enumerate() {
                    let mapped: f64 = curves[row]
                        + basis
                            .iter()
                            .zip(&state)
                            .map(|(col, z)| col[row] * z)
                            .sum::<f64>();
                    approx::assert_abs_diff_eq!(
                        mapped,
                        value,
                        epsilon = 1e-11 * (1.0 + value.abs())
                    );
                }
            }
        }
    }
}
