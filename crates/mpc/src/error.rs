//! Errors of the `mpc` crate.

use plant::PlantError;
use thiserror::Error;

/// What can go wrong building or driving the controller.
///
/// A QP that does not solve is not an error: it is a [`crate::QpStatus`] in the step's
/// outcome. `Err` is for settings the model cannot take and for bad measurements.
/// Every variant names the setting or signal at fault (the TOML names of SPEC §6,
/// inputs and outputs 1-based).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum MpcError {
    /// A horizon is out of range.
    #[error("{field} = {value}: expected {expected}")]
    InvalidHorizon {
        /// `prediction_horizon` or `control_horizon`.
        field: &'static str,
        /// The offending value.
        value: usize,
        /// What the value must be.
        expected: String,
    },
    /// A per-output or per-input setting has the wrong number of entries.
    #[error("{field}: expected {expected} entries (one per {per}), found {found}")]
    Dimension {
        /// The setting, e.g. `output_weight`.
        field: &'static str,
        /// `output` or `input`.
        per: &'static str,
        /// Entries the model asks for.
        expected: usize,
        /// Entries found.
        found: usize,
    },
    /// One entry of a per-output or per-input setting is out of its domain.
    #[error("{field} of {per} {index} = {value}: expected {expected}")]
    InvalidValue {
        /// The setting, e.g. `move_weight`, `u_min`, `du_max`.
        field: &'static str,
        /// `output` or `input`.
        per: &'static str,
        /// 1-based output or input number.
        index: usize,
        /// The offending value.
        value: f64,
        /// What the value must be.
        expected: String,
    },
    /// Every output weight is zero: the controller would not care about any output.
    #[error("output_weight: every entry is 0, expected at least one q_i > 0")]
    NoOutputWeighted {
        /// Always `output_weight`.
        field: &'static str,
    },
    /// The QP Hessian `H` is not positive definite: an input has no effect on any
    /// weighted output within the horizon and a zero move weight.
    #[error(
        "move_weight: H = 2(ΘᵀQ̄Θ + Λ̄) is not positive definite (pivot {pivot} of {size}); \
         an input without effect on a weighted output within prediction_horizon needs a \
         move_weight > 0"
    )]
    SingularHessian {
        /// Always `move_weight`.
        field: &'static str,
        /// 1-based index of the failing pivot in `ΔU`.
        pivot: usize,
        /// Dimension of `ΔU` (`n_u M`).
        size: usize,
    },
    /// A setting that fixes the size of the QP was changed after construction.
    #[error(
        "{field} is fixed at construction ({current}); build a new controller to use {requested}"
    )]
    InitOnly {
        /// `prediction_horizon` or `control_horizon`.
        field: &'static str,
        /// The value the controller was built with.
        current: usize,
        /// The value asked for.
        requested: usize,
    },
    /// A measurement or set-point vector has the wrong number of entries.
    #[error("{what}: expected {expected} entries, found {found}")]
    Length {
        /// Which vector (`y`, `setpoint`).
        what: &'static str,
        /// Expected count.
        expected: usize,
        /// Count found.
        found: usize,
    },
    /// A measurement holds NaN or infinity.
    #[error("{what} of output {index} is not finite ({value})")]
    NonFinite {
        /// Which vector (`y`, `setpoint`).
        what: &'static str,
        /// 1-based output number.
        index: usize,
        /// The value.
        value: f64,
    },
    /// Clarabel refused the problem data at construction (a bug: the data are built
    /// here, not by the user).
    #[error("Clarabel setup failed: {0}")]
    Solver(String),
    /// The plant layer refused something.
    #[error(transparent)]
    Plant(#[from] PlantError),
}

impl MpcError {
    /// The setting or signal the error is about (`prediction_horizon`, `u_min`, `y`, …),
    /// when there is one.
    pub fn field(&self) -> Option<&'static str> {
        match self {
            MpcError::InvalidHorizon { field, .. }
            | MpcError::Dimension { field, .. }
            | MpcError::InvalidValue { field, .. }
            | MpcError::NoOutputWeighted { field }
            | MpcError::SingularHessian { field, .. }
            | MpcError::InitOnly { field, .. } => Some(field),
            MpcError::Length { what, .. } | MpcError::NonFinite { what, .. } => Some(what),
            MpcError::Solver(_) | MpcError::Plant(_) => None,
        }
    }
}
