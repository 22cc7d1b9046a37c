//! Controller settings (SPEC §3, the `[mpc]` table of SPEC §6) and their validation.

use plant::DiscreteModel;

use crate::error::MpcError;
use crate::prediction::{longest_delay, state_len};

/// Largest `P · n_y` (predicted values per step) the controller accepts; beyond it the
/// dense prediction matrices would not fit in memory comfortably.
pub const MAX_PREDICTED_VALUES: usize = 100_000;

/// Largest `M · n_u` (QP decision variables) the controller accepts: `H` is dense.
pub const MAX_DECISION_VARIABLES: usize = 2_000;

/// Largest number of entries (`f64`, so 160 MB) of the dense state maps the
/// controller builds: the free-response map `F` (`n_y P × n_z`) and its per-sample
/// images `G F`, `−H⁻¹ G F` (`n_u M × n_z`). The state length
/// `n_z = n_y n_u + n_u (d_max + 2) + n_y` grows with the model's longest delay
/// `d_max`, and `P` must exceed that delay, so a long dead time makes `F` grow as
/// its square even when `P · n_y` ≤ [`MAX_PREDICTED_VALUES`].
pub const MAX_FREE_RESPONSE_ENTRIES: usize = 20_000_000;

/// Largest `rows · n_u M` the constrained path accepts, with `rows` the number of
/// constraint rows (`M` per input for each of `u_min`, `u_max`, and `2M` for
/// `du_max`). It bounds Clarabel's constraint matrix and the coupling block of its
/// KKT factor: an input-bound row sums up to `M` moves, so the matrix holds up to
/// `rows · M` entries. The polisher needs only `4 (n_u M)²`, already bounded by
/// [`MAX_DECISION_VARIABLES`]; nothing holds `rows²`. 4·10⁶ entries are 32 MB.
pub const MAX_CONSTRAINT_ENTRIES: usize = 4_000_000;

/// Settings of the dynamic-matrix controller.
///
/// Two kinds of field:
/// - **init-only** (they fix the size of the QP): `prediction_horizon`,
///   `control_horizon`, and the model's `n_y`, `n_u`;
/// - **tunable** (changed on a running controller by [`crate::Mpc::update_settings`],
///   the set-point alone by [`crate::Mpc::set_setpoint`]): weights, set-point, bounds.
///
/// There is no `Default`: the sizes come from the plant. [`MpcSettings::paper`] is
/// the paper's controller for `n_y` outputs and `n_u` inputs, and
/// [`MpcSettings::for_model`] sizes it by a model.
#[derive(Debug, Clone, PartialEq)]
pub struct MpcSettings {
    /// Prediction horizon `P` (samples), init-only. Must be `≥ M` and longer than the
    /// model's longest total lag. Paper: 100.
    pub prediction_horizon: usize,
    /// Control horizon `M ≥ 1` (number of future moves), init-only. Paper: 10.
    pub control_horizon: usize,
    /// Output weights `q_i ≥ 0`, one per output, at least one `> 0`.
    pub output_weight: Vec<f64>,
    /// Move weights `λ_j ≥ 0`, one per input.
    pub move_weight: Vec<f64>,
    /// Set-points `r_i`, one per output, held over the horizon.
    pub setpoint: Vec<f64>,
    /// Lower input bounds, one per input (`None`: unbounded). An empty `Vec` means no
    /// lower bound on any input.
    pub u_min: Vec<Option<f64>>,
    /// Upper input bounds, one per input, like `u_min`.
    pub u_max: Vec<Option<f64>>,
    /// Move bounds `|Δu_j| ≤ du_max_j`, `du_max_j > 0`, one per input, like `u_min`.
    pub du_max: Vec<Option<f64>>,
}

/// The size of a multivariable controller: how many outputs it controls and how
/// many inputs it moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Size {
    /// Controlled outputs `n_y`.
    pub outputs: usize,
    /// Manipulated inputs `n_u`.
    pub inputs: usize,
}

impl MpcSettings {
    /// [`MpcSettings::paper`] sized by `model`: one weight and set-point per output,
    /// one move weight per input.
    pub fn for_model(model: &DiscreteModel) -> Self {
        Self::paper(crate::Size {
            outputs: model.outputs(),
            inputs: model.inputs(),
        })
    }

    /// The paper's controller: `P = 100`, `M = 10`, `q = 1`, `λ = 1`, `r = 0`, no bounds,
    /// for a plant of `size`.
    pub fn paper(size: Size) -> Self {
        let Size { outputs, inputs } = size;
        Self {
            prediction_horizon: 100,
            control_horizon: 10,
            output_weight: vec![1.0; outputs],
            move_weight: vec![1.0; inputs],
            setpoint: vec![0.0; outputs],
            u_min: Vec::new(),
            u_max: Vec::new(),
            du_max: Vec::new(),
        }
    }

    /// Checks the settings against `model` (SPEC §3): `M ≥ 1`, `P ≥ M`, `P` longer
    /// than the longest total lag, finite weights `≥ 0` with some `q_i > 0`, finite
    /// set-points and bounds, `u_min ≤ u_max`, `du_max > 0`, and one entry per output
    /// or input; and sizes that fit in memory ([`MAX_PREDICTED_VALUES`],
    /// [`MAX_DECISION_VARIABLES`], [`MAX_FREE_RESPONSE_ENTRIES`],
    /// [`MAX_CONSTRAINT_ENTRIES`]). The error names the
    /// first offending field.
    pub fn validate(&self, model: &DiscreteModel) -> Result<(), MpcError> {
        if self.control_horizon == 0 {
            return Err(MpcError::InvalidHorizon {
                field: "control_horizon",
                value: 0,
                expected: "at least 1".to_owned(),
            });
        }
        if self.prediction_horizon < self.control_horizon {
            return Err(MpcError::InvalidHorizon {
                field: "prediction_horizon",
                value: self.prediction_horizon,
                expected: format!("at least control_horizon = {}", self.control_horizon),
            });
        }
        let lag = model.max_total_lag();
        if self.prediction_horizon <= lag {
            return Err(MpcError::InvalidHorizon {
                field: "prediction_horizon",
                value: self.prediction_horizon,
                expected: format!(
                    "more than the model's longest total lag, {lag} samples (no move would \
                     show within the horizon)"
                ),
            });
        }
        if self.prediction_horizon.saturating_mul(model.outputs()) > MAX_PREDICTED_VALUES {
            return Err(MpcError::InvalidHorizon {
                field: "prediction_horizon",
                value: self.prediction_horizon,
                expected: format!(
                    "at most {} for {} outputs (P · n_y ≤ {MAX_PREDICTED_VALUES} keeps the dense \
                     prediction matrices in memory)",
                    MAX_PREDICTED_VALUES / model.outputs().max(1),
                    model.outputs()
                ),
            });
        }
        if self.control_horizon.saturating_mul(model.inputs()) > MAX_DECISION_VARIABLES {
            return Err(MpcError::InvalidHorizon {
                field: "control_horizon",
                value: self.control_horizon,
                expected: format!(
                    "at most {} for {} inputs (M · n_u ≤ {MAX_DECISION_VARIABLES} decision \
                     variables keeps the dense QP in memory)",
                    MAX_DECISION_VARIABLES / model.inputs().max(1),
                    model.inputs()
                ),
            });
        }
        // The dynamic matrix Θ is n_y·P × n_u·M and dense, like the state maps.
        let theta = (self.prediction_horizon * model.outputs())
            .saturating_mul(self.control_horizon * model.inputs());
        if theta > MAX_FREE_RESPONSE_ENTRIES {
            return Err(MpcError::InvalidHorizon {
                field: "control_horizon",
                value: self.control_horizon,
                expected: format!(
                    "at most {} with P = {} (the dynamic matrix has n_y·P × n_u·M entries; \
                     {MAX_FREE_RESPONSE_ENTRIES} keeps it in memory)",
                    MAX_FREE_RESPONSE_ENTRIES
                        / (self.prediction_horizon * model.outputs() * model.inputs()).max(1),
                    self.prediction_horizon
                ),
            });
        }
        self.check_state_maps(model)?;
        self.validate_tunable(model.outputs(), model.inputs())
    }

    /// Constraint rows `A ΔU ≤ b` the bounds make: per input, `M` for each of `u_min`
    /// and `u_max`, `2M` for `du_max`.
    pub fn constraint_rows(&self, inputs: usize) -> usize {
        let per_move: usize = (0..inputs)
            .map(|j| {
                2 * usize::from(bound(&self.du_max, j).is_some())
                    + usize::from(bound(&self.u_min, j).is_some())
                    + usize::from(bound(&self.u_max, j).is_some())
            })
            .sum();
        per_move.saturating_mul(self.control_horizon)
    }

    /// [`MAX_CONSTRAINT_ENTRIES`] on `rows · n_u M`.
    fn check_constraint_rows(&self, inputs: usize) -> Result<(), MpcError> {
        let rows = self.constraint_rows(inputs);
        let size = self.control_horizon.saturating_mul(inputs);
        let entries = rows.saturating_mul(size);
        if entries <= MAX_CONSTRAINT_ENTRIES {
            return Ok(());
        }
        // rows · n = c M² with c = rows per move × n_u.
        let per_move_squared = (rows / self.control_horizon.max(1)).saturating_mul(inputs);
        let most = ((MAX_CONSTRAINT_ENTRIES / per_move_squared.max(1)) as f64)
            .sqrt()
            .floor() as usize;
        Err(MpcError::InvalidHorizon {
            field: "control_horizon",
            value: self.control_horizon,
            expected: format!(
                "at most {most} with these bounds: u_min, u_max and du_max make {rows} \
                 constraint rows on n_u · M = {size} moves, and rows · n_u · M = {entries} \
                 must stay ≤ {MAX_CONSTRAINT_ENTRIES} to keep the constrained QP in memory \
                 (drop bounds that never bind, or shorten control_horizon)"
            ),
        })
    }

    /// [`MAX_FREE_RESPONSE_ENTRIES`] for `F` (on `P`) and for `G F` (on `M`), with
    /// `n_z` computed as [`crate::Mpc::new`] sizes it.
    fn check_state_maps(&self, model: &DiscreteModel) -> Result<(), MpcError> {
        let (outputs, inputs) = (model.outputs(), model.inputs());
        let delay = longest_delay(model);
        // The predictor's state, then one offset d̂_i − r_i per output.
        let columns = state_len(model).saturating_add(outputs);
        let state = format!(
            "n_z = n_y n_u + n_u (d_max + 2) + n_y (+ the second-order states) = {columns} with \
             the model's longest delay d_max = {delay} samples"
        );
        let per_step = outputs.saturating_mul(columns).max(1);
        let entries = self.prediction_horizon.saturating_mul(per_step);
        if entries > MAX_FREE_RESPONSE_ENTRIES {
            let most = MAX_FREE_RESPONSE_ENTRIES / per_step;
            let lag = model.max_total_lag();
            let advice = if most <= lag {
                format!(
                    "; no horizon fits, since P must also exceed the longest total lag {lag}: \
                     the dead times are too long for the sample time"
                )
            } else {
                String::new()
            };
            return Err(MpcError::InvalidHorizon {
                field: "prediction_horizon",
                value: self.prediction_horizon,
                expected: format!(
                    "at most {most} for this model: the free-response map F has P · n_y × n_z \
                     = {entries} entries, {state}, and P · n_y · n_z ≤ \
                     {MAX_FREE_RESPONSE_ENTRIES} keeps it in memory{advice}"
                ),
            });
        }
        let per_move = inputs.saturating_mul(columns).max(1);
        let entries = self.control_horizon.saturating_mul(per_move);
        if entries > MAX_FREE_RESPONSE_ENTRIES {
            let most = MAX_FREE_RESPONSE_ENTRIES / per_move;
            let advice = if most == 0 {
                "; no control horizon fits: the model has too many inputs for its dead times"
            } else {
                ""
            };
            return Err(MpcError::InvalidHorizon {
                field: "control_horizon",
                value: self.control_horizon,
                expected: format!(
                    "at most {most} for this model: the state maps G F and −H⁻¹ G F have \
                     M · n_u × n_z = {entries} entries, {state}, and M · n_u · n_z ≤ \
                     {MAX_FREE_RESPONSE_ENTRIES} keeps them in memory{advice}"
                ),
            });
        }
        Ok(())
    }

    /// The checks of the tunable fields (all but the horizons) for `outputs` outputs
    /// and `inputs` inputs.
    pub(crate) fn validate_tunable(&self, outputs: usize, inputs: usize) -> Result<(), MpcError> {
        check_len("output_weight", "output", outputs, self.output_weight.len())?;
        check_len("move_weight", "input", inputs, self.move_weight.len())?;
        check_len("setpoint", "output", outputs, self.setpoint.len())?;
        for (field, bounds) in [
            ("u_min", &self.u_min),
            ("u_max", &self.u_max),
            ("du_max", &self.du_max),
        ] {
            if !bounds.is_empty() {
                check_len(field, "input", inputs, bounds.len())?;
            }
        }

        for (field, per, values) in [
            ("output_weight", "output", &self.output_weight),
            ("move_weight", "input", &self.move_weight),
        ] {
            for (index, &value) in values.iter().enumerate() {
                if !(value.is_finite() && value >= 0.0) {
                    return Err(invalid(field, per, index, value, "a finite number ≥ 0"));
                }
            }
        }
        if self.output_weight.iter().all(|&q| q <= 0.0) {
            return Err(MpcError::NoOutputWeighted {
                field: "output_weight",
            });
        }
        for (index, &value) in self.setpoint.iter().enumerate() {
            if !value.is_finite() {
                return Err(invalid(
                    "setpoint",
                    "output",
                    index,
                    value,
                    "a finite number",
                ));
            }
        }
        for j in 0..inputs {
            let lower = bound(&self.u_min, j);
            let upper = bound(&self.u_max, j);
            for (field, value) in [("u_min", lower), ("u_max", upper)] {
                if let Some(value) = value.filter(|v| !v.is_finite()) {
                    return Err(invalid(
                        field,
                        "input",
                        j,
                        value,
                        "a finite number (leave the bound out for none)",
                    ));
                }
            }
            if let (Some(lo), Some(hi)) = (lower, upper)
                && lo > hi
            {
                return Err(invalid(
                    "u_min",
                    "input",
                    j,
                    lo,
                    &format!("at most u_max = {hi}"),
                ));
            }
            if let Some(rate) = bound(&self.du_max, j)
                && !(rate.is_finite() && rate > 0.0)
            {
                return Err(invalid(
                    "du_max",
                    "input",
                    j,
                    rate,
                    "a finite number > 0 (leave the bound out for none)",
                ));
            }
        }
        // Bounds are tunable, so a running controller's new bounds are checked too.
        self.check_constraint_rows(inputs)
    }

    /// Whether any input has any bound (only then can the fast path be refused).
    pub fn has_bounds(&self) -> bool {
        [&self.u_min, &self.u_max, &self.du_max]
            .iter()
            .any(|bounds| bounds.iter().any(Option::is_some))
    }
}

/// The bound of input `j`, `None` when absent or when the whole list is empty.
pub(crate) fn bound(bounds: &[Option<f64>], j: usize) -> Option<f64> {
    bounds.get(j).copied().flatten()
}

fn check_len(
    field: &'static str,
    per: &'static str,
    expected: usize,
    found: usize,
) -> Result<(), MpcError> {
    if expected == found {
        Ok(())
    } else {
        Err(MpcError::Dimension {
            field,
            per,
            expected,
            found,
        })
    }
}

fn invalid(
    field: &'static str,
    per: &'static str,
    index: usize,
    value: f64,
    expected: &str,
) -> MpcError {
    MpcError::InvalidValue {
        field,
        per,
        index: index + 1,
        value,
        expected: expected.to_owned(),
    }
}
