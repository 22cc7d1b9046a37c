//! The nominal model's contribution of each input to each output, which the
//! leave-one-out MQI adds back to `ds`.

use crate::error::ScenarioError;

/// `contributions[i][j]` = the nominal model's contribution `ĝ_ij u_j` to output `i`
/// over the window: the model driven by input `j` alone, from rest at the window's
/// first sample (the leave-one-out MQI's `ds_i + ĝ_ij u_j`). *Choice:* starting at
/// rest leaves a transient of the channel's state at the window start, decaying
/// with its time constant; the whitening skips its first samples.
pub(crate) fn channel_contributions(
    model: &plant::DiscreteModel,
    inputs: &[Vec<f64>],
) -> Result<Vec<Vec<Vec<f64>>>, ScenarioError> {
    let samples = inputs.first().map_or(0, Vec::len);
    let mut contributions = vec![Vec::with_capacity(inputs.len()); model.outputs()];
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
            .zip(plant::simulate(model, &alone)?)
        {
            row.push(output);
        }
    }
    Ok(contributions)
}
