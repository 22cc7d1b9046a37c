//! The nominal model's contribution of each input to each output, which the
//! leave-one-out MQI adds back to `ds`.

use crate::error::ScenarioError;
use plant::{Channel, DiscreteChannel, DiscreteModel, PlantError};

/// `contributions[i][j]` = the nominal model's contribution `ĝ_ij u_j` to output `i`
/// over the window: the model driven by input `j` alone, from rest at the window's
/// first sample (the leave-one-out MQI's `ds_i + ĝ_ij u_j`). *Choice:* starting at
/// rest leaves a transient of the channel's state at the window start, decaying
/// with its time constant; the whitening skips its first samples.
///
/// Each channel is filtered once by its own recurrence
/// ([`DiscreteChannel::advance`], the one the plant runs), `O(n_y n_u N)` in all:
/// with every other input at zero the other channels of the row stay at rest, so
/// this is the plant simulated on input `j` alone, without simulating it once per
/// input.
pub(crate) fn channel_contributions(
    model: &DiscreteModel,
    inputs: &[Vec<f64>],
) -> Result<Vec<Vec<Vec<f64>>>, ScenarioError> {
    let length = |what: String, expected: usize, found: usize| PlantError::Length {
        what,
        expected,
        found,
    };
    if inputs.len() != model.inputs() {
        return Err(length("input series".to_owned(), model.inputs(), inputs.len()).into());
    }
    let samples = inputs.first().map_or(0, Vec::len);
    for (j, series) in inputs.iter().enumerate() {
        if series.len() != samples {
            return Err(length(format!("input {} samples", j + 1), samples, series.len()).into());
        }
    }
    Ok((0..model.outputs())
        .map(|i| {
            inputs
                .iter()
                .enumerate()
                .map(|(j, u)| channel_response(model.channel(Channel::new(i, j)), u))
                .collect()
        })
        .collect())
}

/// `x(k)`, `k = 0 … N−1`, of one channel driven by `u` from rest (`x(0) = 0`,
/// `u(k < 0) = 0`): the plant's timing, `x(k+1)` from `u(k)` and older inputs.
fn channel_response(channel: &DiscreteChannel, u: &[f64]) -> Vec<f64> {
    let mut response = vec![0.0; u.len()];
    if channel.is_absent() {
        return response;
    }
    let mut internal = vec![0.0; channel.internal_len()];
    let mut state = 0.0;
    for (k, value) in response.iter_mut().enumerate() {
        *value = state;
        channel.advance(&mut state, &mut internal, |lag| {
            k.checked_sub(lag).map_or(0.0, |t| u[t])
        });
    }
    response
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The path this replaced: the whole plant simulated once per input, with
    /// every other input at zero.
    fn one_simulation_per_input(model: &DiscreteModel, inputs: &[Vec<f64>]) -> Vec<Vec<Vec<f64>>> {
        let samples = inputs[0].len();
        let mut contributions = vec![Vec::new(); model.outputs()];
        for j in 0..inputs.len() {
            let alone: Vec<Vec<f64>> = (0..inputs.len())
                .map(|l| {
                    if l == j {
                        inputs[j].clone()
                    } else {
                        vec![0.0; samples]
                    }
                })
                .collect();
            for (row, output) in contributions
                .iter_mut()
                .zip(plant::simulate(model, &alone).unwrap())
            {
                row.push(output);
            }
        }
        contributions
    }

    #[test]
    fn equal_to_one_plant_simulation_per_input_on_the_builtins() {
        for builtin in crate::BUILTINS {
            let name = builtin.name;
            let scenario = crate::builtin(name).unwrap();
            let model = scenario.model.matrix.discretize();
            let data = scenario.simulate_data().unwrap();
            let inputs = &data.inputs;
            let fast = channel_contributions(&model, inputs).unwrap();
            let reference = one_simulation_per_input(&model, inputs);
            assert_eq!(fast.len(), reference.len());
            for (row, expected_row) in fast.iter().zip(&reference) {
                assert_eq!(row.len(), expected_row.len());
                for (series, expected) in row.iter().zip(expected_row) {
                    for (a, b) in series.iter().zip(expected) {
                        assert!(
                            (a - b).abs() <= 1e-10 * (1.0 + b.abs()),
                            "{name}: {a} vs {b}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn a_wrong_input_count_is_an_error() {
        let scenario = crate::builtin("wood-berry-healthy").unwrap();
        let model = scenario.model.matrix.discretize();
        let err = channel_contributions(&model, &[vec![0.0; 10]]).unwrap_err();
        assert!(err.to_string().contains("input series"), "{err}");
    }
}
