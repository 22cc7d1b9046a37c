//! The controller's internal model: its state, `ŷ_model(k)`, and the free response
//! with every future input held at `u(k−1)` (SPEC §3).

use plant::{DiscreteChannel, DiscreteModel};

/// The longest delay `d` (samples) of any channel of `model`, absent ones included
/// (their delay is 0).
pub(crate) fn longest_delay(model: &DiscreteModel) -> usize {
    (0..model.outputs())
        .flat_map(|i| (0..model.inputs()).map(move |j| (i, j)))
        .map(|(i, j)| model.channel(i, j).delay)
        .max()
        .unwrap_or(0)
}

/// Past inputs the [`Predictor`] keeps per input: the longest delay + 2.
pub(crate) fn history_depth(model: &DiscreteModel) -> usize {
    longest_delay(model).saturating_add(2)
}

/// [`Predictor::state_len`] of a predictor of `model`, without building one:
/// `n_y n_u + n_u (d_max + 2)` (saturating, for validation of absurd models).
pub(crate) fn state_len(model: &DiscreteModel) -> usize {
    let (outputs, inputs) = (model.outputs(), model.inputs());
    outputs
        .saturating_mul(inputs)
        .saturating_add(inputs.saturating_mul(history_depth(model)))
}

/// The nominal model as the controller runs it.
///
/// It advances exactly as [`plant::DiscretePlant`] does (same recurrence, same
/// floating-point operations, so `d̂` equals the `ds` of SPEC §2.6 bit for bit), but
/// keeps its state readable: the channel states `x_ij(k)` and the input history. The
/// free response with the input held at `u(k−1)` is linear in that state, so the
/// controller precomputes its effect on `g` and on the unconstrained optimum once
/// ([`Predictor::free_response_basis`]) instead of simulating `P` samples per step.
#[derive(Debug, Clone)]
pub(crate) struct Predictor {
    outputs: usize,
    inputs: usize,
    /// Row-major like the model: channel (i, j) at `i n_u + j`.
    channels: Vec<DiscreteChannel>,
    /// `x_ij(k)`, row-major.
    states: Vec<f64>,
    /// Past inputs, newest first: `past[j depth + s] = u_j(k − 1 − s)`.
    past: Vec<f64>,
    /// Entries kept per input: the longest delay + 2 (`u(k−d−1)` is still needed after
    /// `u(k)` is pushed).
    depth: usize,
}

impl Predictor {
    /// A model at rest (`x = 0`, `u(k < 0) = 0`). Allocates its state here, once.
    pub(crate) fn new(model: &DiscreteModel) -> Self {
        let (outputs, inputs) = (model.outputs(), model.inputs());
        let channels: Vec<DiscreteChannel> = (0..outputs)
            .flat_map(|i| (0..inputs).map(move |j| (i, j)))
            .map(|(i, j)| *model.channel(i, j))
            .collect();
        let depth = history_depth(model);
        Self {
            outputs,
            inputs,
            states: vec![0.0; channels.len()],
            past: vec![0.0; inputs * depth],
            depth,
            channels,
        }
    }

    /// Writes `ŷ_model(k) = Σ_j x_ij(k)`.
    pub(crate) fn output(&self, y: &mut [f64]) {
        for (i, yi) in y.iter_mut().enumerate() {
            *yi = self.states[i * self.inputs..(i + 1) * self.inputs]
                .iter()
                .sum();
        }
    }

    /// Adds the free response of the model to `response` (length `n_y P`, sample-major:
    /// entry `(l − 1) n_y + i` is output i at `k + l`): every future input held at
    /// `u(k − 1)`, from the current state.
    pub(crate) fn add_free_response(&self, response: &mut [f64]) {
        let horizon = response.len() / self.outputs;
        for (index, channel) in self.channels.iter().enumerate() {
            let (i, j) = (index / self.inputs, index % self.inputs);
            let past = &self.past[j * self.depth..(j + 1) * self.depth];
            let held = past[0];
            let mut x = self.states[index];
            // While l ≤ d the delayed inputs are already in the history:
            // u(k + l − 1 − d) = past[d − l], u(k + l − 2 − d) = past[d + 1 − l].
            let recorded = channel.delay.min(horizon);
            for l in 1..=recorded {
                let delayed = past[channel.delay - l];
                let older = past[channel.delay + 1 - l];
                x = channel.a * x + channel.b1 * delayed + channel.b2 * older;
                response[(l - 1) * self.outputs + i] += x;
            }
            for l in recorded + 1..=horizon {
                x = channel.a * x + channel.b1 * held + channel.b2 * held;
                response[(l - 1) * self.outputs + i] += x;
            }
        }
    }

    /// Length of the state vector: `n_y n_u` channel states, then `depth` past inputs
    /// per input.
    pub(crate) fn state_len(&self) -> usize {
        self.states.len() + self.past.len()
    }

    /// Writes the state vector (channel states, then the input history).
    pub(crate) fn write_state(&self, state: &mut [f64]) {
        let (channels, past) = state.split_at_mut(self.states.len());
        channels.copy_from_slice(&self.states);
        past.copy_from_slice(&self.past);
    }

    /// The free response over `horizon` samples as a linear map of the state vector:
    /// column c is the response ([`Predictor::add_free_response`] layout) of a model
    /// whose state is the c-th unit vector. Allocates the result.
    pub(crate) fn free_response_basis(&self, horizon: usize) -> Vec<Vec<f64>> {
        let mut unit = self.clone();
        let channels = self.states.len();
        (0..self.state_len())
            .map(|c| {
                unit.states.fill(0.0);
                unit.past.fill(0.0);
                if c < channels {
                    unit.states[c] = 1.0;
                } else {
                    unit.past[c - channels] = 1.0;
                }
                let mut column = vec![0.0; self.outputs * horizon];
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
        for (j, &value) in u.iter().enumerate() {
            let line = &mut self.past[j * self.depth..(j + 1) * self.depth];
            line.copy_within(0..self.depth - 1, 1);
            line[0] = value;
        }
        for (index, channel) in self.channels.iter().enumerate() {
            let j = index % self.inputs;
            let line = &self.past[j * self.depth..(j + 1) * self.depth];
            let delayed = line[channel.delay];
            let older = line[channel.delay + 1];
            self.states[index] =
                channel.a * self.states[index] + channel.b1 * delayed + channel.b2 * older;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plant::{DiscretePlant, Fopdt, TransferMatrix};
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

    #[test]
    fn state_length_without_a_predictor_matches_the_predictor() {
        for model in [
            TransferMatrix::wood_berry().discretize(),
            fractional_model(),
        ] {
            let predictor = Predictor::new(&model);
            assert_eq!(state_len(&model), predictor.state_len());
            let basis = predictor.free_response_basis(12);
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
            let mut predictor = Predictor::new(&model);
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
    fn free_response_equals_simulating_a_copy_with_the_input_held() {
        for model in [
            TransferMatrix::wood_berry().discretize(),
            fractional_model(),
        ] {
            let (outputs, inputs) = (model.outputs(), model.inputs());
            let horizon = 30;
            let mut predictor = Predictor::new(&model);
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
                            epsilon = 1e-12
                        );
                    }
                }
                for (j, &uj) in u.iter().enumerate() {
                    approx::assert_abs_diff_eq!(predictor.last_input(j), uj);
                }
                // The same response from the linear map of the state.
                let basis = predictor.free_response_basis(horizon);
                let mut state = vec![0.0; predictor.state_len()];
                predictor.write_state(&mut state);
                for (row, value) in response.iter().enumerate() {
                    let mapped: f64 = basis.iter().zip(&state).map(|(col, z)| col[row] * z).sum();
                    approx::assert_abs_diff_eq!(mapped, value, epsilon = 1e-12);
                }
            }
        }
    }
}
