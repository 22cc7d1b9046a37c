//! The nominal lags `s_ij = d_ij + 1` of a multi-input multi-output plant as one
//! validated `[output][input]` matrix.

use std::ops::Index;

use crate::channel::Channel;
use crate::error::SignalError;

/// The nominal lags `s_ij = d_ij + 1`, `[output][input]`: the first sample at which
/// input `j` can reach output `i` (SPEC §4), where the `paper-1`/`paper-2` lag
/// windows of the Granger sweep and the partial correlation's input lag start.
///
/// Rectangular, at least one output and one input, every lag at least 1: checked
/// once, by [`LagMatrix::new`], so nothing that takes a `LagMatrix` checks it again.
///
/// ```
/// use signal::{Channel, LagMatrix, SignalError};
/// let lags = LagMatrix::new(vec![vec![2, 4], vec![8, 4]])?;
/// assert_eq!((lags.outputs(), lags.inputs(), lags.largest()), (2, 2, 8));
/// assert_eq!(lags[Channel::new(1, 0)], 8);
/// assert_eq!(lags.select_inputs(&[1])?.to_rows(), vec![vec![4], vec![4]]);
/// assert!(matches!(
///     LagMatrix::new(vec![vec![1, 0]]),
///     Err(SignalError::ZeroLag { channel }) if channel == Channel::new(0, 1)
/// ));
/// # Ok::<(), SignalError>(())
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LagMatrix {
    /// Row-major, `outputs × inputs`.
    lags: Vec<usize>,
    outputs: usize,
    inputs: usize,
}

impl LagMatrix {
    /// The matrix of `rows[i][j] = s_ij`. Refused when there is no output or no
    /// input ([`SignalError::NoSeries`]), when a row has another length than the
    /// first ([`SignalError::Dimension`], naming the output) and when a lag is 0
    /// ([`SignalError::ZeroLag`], naming the channel).
    pub fn new(rows: Vec<Vec<usize>>) -> Result<Self, SignalError> {
        let outputs = rows.len();
        let inputs = rows.first().map_or(0, Vec::len);
        if outputs == 0 || inputs == 0 {
            return Err(SignalError::NoSeries {
                what: "nominal lags (at least one output and one input)",
            });
        }
        let mut lags = Vec::with_capacity(outputs * inputs);
        for (output, row) in rows.iter().enumerate() {
            if row.len() != inputs {
                return Err(SignalError::Dimension {
                    what: format!("nominal lags of output {} (inputs)", output + 1),
                    got: row.len(),
                    expected: inputs,
                });
            }
            if let Some(input) = row.iter().position(|&s| s == 0) {
                return Err(SignalError::ZeroLag {
                    channel: Channel::new(output, input),
                });
            }
            lags.extend_from_slice(row);
        }
        Ok(Self {
            lags,
            outputs,
            inputs,
        })
    }

    /// Number of outputs `n_y` (rows).
    pub fn outputs(&self) -> usize {
        self.outputs
    }

    /// Number of inputs `n_u` (columns).
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// `s_ij` of `channel`; `None` outside the matrix.
    pub fn get(&self, channel: Channel) -> Option<usize> {
        (channel.output < self.outputs && channel.input < self.inputs)
            .then(|| self.lags[channel.output * self.inputs + channel.input])
    }

    /// The lags of output `output` (0-based), one per input. Panics outside the
    /// matrix, like slice indexing.
    pub fn row(&self, output: usize) -> &[usize] {
        &self.lags[output * self.inputs..(output + 1) * self.inputs]
    }

    /// The largest lag `max s_ij`.
    pub fn largest(&self) -> usize {
        self.lags.iter().copied().max().unwrap_or(1)
    }

    /// The columns `inputs` (0-based, in the order given) of every row: the lags of
    /// a problem whose inputs are a subset of the model's. Refused when an input is
    /// outside the matrix or none is given.
    pub fn select_inputs(&self, inputs: &[usize]) -> Result<LagMatrix, SignalError> {
        if let Some(&outside) = inputs.iter().find(|&&j| j >= self.inputs) {
            return Err(SignalError::Dimension {
                what: format!("nominal lags: input {} selected", outside + 1),
                got: self.inputs,
                expected: outside + 1,
            });
        }
        LagMatrix::new(
            (0..self.outputs)
                .map(|i| inputs.iter().map(|&j| self.row(i)[j]).collect())
                .collect(),
        )
    }

    /// The rows, `[output][input]`.
    pub fn to_rows(&self) -> Vec<Vec<usize>> {
        (0..self.outputs).map(|i| self.row(i).to_vec()).collect()
    }
}

impl Index<Channel> for LagMatrix {
    type Output = usize;

    /// `s_ij` of `channel`. Panics outside the matrix; [`LagMatrix::get`] does not.
    fn index(&self, channel: Channel) -> &usize {
        assert!(
            channel.output < self.outputs && channel.input < self.inputs,
            "{channel} is outside the {} × {} lag matrix",
            self.outputs,
            self.inputs
        );
        &self.lags[channel.output * self.inputs + channel.input]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ragged_or_empty_matrix_is_refused_by_name() {
        let err = LagMatrix::new(vec![vec![1, 2], vec![3]]).unwrap_err();
        assert!(err.to_string().contains("output 2"), "{err}");
        assert!(matches!(
            LagMatrix::new(vec![]),
            Err(SignalError::NoSeries { .. })
        ));
        assert!(matches!(
            LagMatrix::new(vec![vec![]]),
            Err(SignalError::NoSeries { .. })
        ));
        let zero = LagMatrix::new(vec![vec![1, 1], vec![1, 0]]).unwrap_err();
        assert!(zero.to_string().contains("G22"), "{zero}");
    }

    #[test]
    fn rows_and_selection_keep_the_channels() {
        let lags = LagMatrix::new(vec![vec![1, 2, 3], vec![4, 5, 6]]).unwrap();
        assert_eq!(lags.row(1), &[4, 5, 6]);
        assert_eq!(lags.get(Channel::new(0, 2)), Some(3));
        assert_eq!(lags.get(Channel::new(2, 0)), None);
        let picked = lags.select_inputs(&[2, 0]).unwrap();
        assert_eq!(picked.to_rows(), vec![vec![3, 1], vec![6, 4]]);
        assert!(lags.select_inputs(&[3]).is_err());
        assert!(lags.select_inputs(&[]).is_err());
        assert_eq!(lags.largest(), 6);
    }
}
