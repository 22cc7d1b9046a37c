//! The discretized `n_y × n_u` model: channels in row-major order, its sizes,
//! nominal lags and step responses.

use super::channel::DiscreteChannel;
use signal::{Channel, LagMatrix};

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

    /// The channels, row-major: channel `(i, j)` at `i n_u + j`.
    pub(crate) fn channels(&self) -> &[DiscreteChannel] {
        &self.channels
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
