//! Errors of the `estimate` crate: bad input, never an ill-posed fit (that is an
//! [`crate::IllPosed`] outcome).

use signal::{Channel, SignalError};
use thiserror::Error;

/// What is wrong with the input of an estimate.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum EstimateError {
    /// A setting is out of range.
    #[error("estimate setting {field} = {value}: expected {expected}")]
    InvalidSetting {
        /// The field of [`crate::EstimateSettings`].
        field: &'static str,
        /// The offending value, as text.
        value: String,
        /// What the value must be.
        expected: &'static str,
    },
    /// The channel is not one of the model's (or of the data's).
    #[error("channel {channel} is not in a model of {outputs} outputs and {inputs} inputs")]
    UnknownChannel {
        /// The channel asked for.
        channel: Channel,
        /// Outputs of the model and the data.
        outputs: usize,
        /// Inputs of the model and the data.
        inputs: usize,
    },
    /// The model and the data disagree in size.
    #[error("{what}: the model has {model}, the data {data}")]
    Dimension {
        /// Outputs or inputs.
        what: &'static str,
        /// In the model.
        model: usize,
        /// In the data.
        data: usize,
    },
    /// A noise-filter coefficient is not finite.
    #[error("noise filter of output {output}: coefficient {index} is not finite")]
    NoiseFilter {
        /// 1-based output.
        output: usize,
        /// 1-based coefficient.
        index: usize,
    },
    /// The series or segments are not valid.
    #[error(transparent)]
    Signal(#[from] SignalError),
}
