//! The controller: one `step` per sample (SPEC §2.4, §3).

use faer::Mat;
use plant::DiscreteModel;

use crate::error::MpcError;
use crate::polish::Polisher;
use crate::prediction::Predictor;
use crate::qp::{CondensedQp, Constraints};
use crate::settings::MpcSettings;
use crate::solver::{QpFailure, QpSolver, QpStatus};

/// Which path produced a step's input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolvePath {
    /// The unconstrained optimum `−H⁻¹g`, which met every constraint.
    FastPath,
    /// The constrained QP's optimum on the previous sample's active set, accepted
    /// because its KKT conditions hold (no Clarabel call).
    WarmStart,
    /// Clarabel, on the constrained QP, then polished to its exact optimum.
    Clarabel,
}

/// Event counts since construction.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counters {
    /// Steps answered by the fast path.
    pub fast_path: u64,
    /// Steps whose unconstrained optimum broke a bound, so the constrained QP was
    /// solved (warm start or Clarabel, solved or not): `fast_path + qp_solves` = steps.
    pub qp_solves: u64,
    /// Part of `qp_solves`: steps answered by the warm start (the previous sample's
    /// active set met the KKT conditions); the other `qp_solves − warm_starts` went to
    /// Clarabel.
    pub warm_starts: u64,
    /// Part of the Clarabel steps: solved by Clarabel, but the polish to the exact
    /// optimum gave up, so Clarabel's own answer (first move clipped into its bounds,
    /// accurate to Clarabel's tolerances only) was applied.
    pub polish_fallbacks: u64,
    /// Steps whose QP was not solved; the previous input was held. Part of `qp_solves`
    /// (or of `fast_path` in the rare case of a non-finite unconstrained optimum).
    pub failed_steps: u64,
}

/// What one [`Mpc::step`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutcome<'a> {
    /// `u(k)`, the input applied (held at `u(k−1)` when the QP failed).
    pub input: &'a [f64],
    /// Which path solved the step.
    pub path: SolvePath,
    /// How the QP ended (`Solved` on the fast path).
    pub status: QpStatus,
    /// Clarabel's iterations (0 on the fast path and on a warm start).
    pub iterations: u32,
}

/// Dynamic-matrix MPC on a discretized nominal model (SPEC §3).
///
/// Per sample, [`Mpc::step`] takes `y(k)`, estimates `d̂(k) = y(k) − ŷ_model(k)`, builds
/// the free response and `g`, solves the condensed QP (fast path or Clarabel),
/// applies `u(k) = u(k−1) + Δu*(k)` and advances its model with `u(k)`.
pub struct Mpc {
    settings: MpcSettings,
    outputs: usize,
    inputs: usize,
    predictor: Predictor,
    qp: CondensedQp,
    constraints: Constraints,
    solver: QpSolver,
    polisher: Polisher,
    fast_path_enabled: bool,
    warm_start_enabled: bool,
    warm_start_rounds: usize,
    /// Prediction state `z`: the model's channel states and input history, then
    /// `d̂_i − r_i` (see [`CondensedQp`]).
    state: Vec<f64>,
    gradient: Vec<f64>,
    /// The step-response curves' part of `g` (zeros without curves).
    curve_gradient: Vec<f64>,
    /// `−H⁻¹g` of the last step.
    unconstrained: Vec<f64>,
    /// `ΔU*` of the last step (zeros when it failed).
    moves: Vec<f64>,
    /// `u(k)` last applied.
    input: Vec<f64>,
    disturbance: Vec<f64>,
    model_output: Vec<f64>,
    counters: Counters,
}

impl std::fmt::Debug for Mpc {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mpc")
            .field("settings", &self.settings)
            .field("input", &self.input)
            .field("disturbance", &self.disturbance)
            .field("counters", &self.counters)
            .finish_non_exhaustive()
    }
}

impl Mpc {
    /// A controller at rest (`u(−1) = 0`, model state zero) for `model`.
    ///
    /// Validates `settings` ([`MpcSettings::validate`]), then allocates everything
    /// `step` needs: the step response and `Θ` (`n_y P × n_u M`), the free-response
    /// map `F` (`n_y P × n_z`), `H` and its Cholesky factor, the per-sample maps `GF`
    /// and `−H⁻¹GF` (`n_u M × n_z`), the constraint rows, Clarabel's solver with its
    /// KKT workspace, and the per-sample buffers. `step` allocates nothing itself
    /// (Clarabel's `solve` makes one small allocation per call for its internal
    /// timers; see the crate docs).
    pub fn new(model: &DiscreteModel, settings: MpcSettings) -> Result<Mpc, MpcError> {
        settings.validate(model)?;
        let (outputs, inputs) = (model.outputs(), model.inputs());
        let horizon = settings.prediction_horizon;
        let mut predictor = Predictor::new(model, horizon);
        predictor.set_weights(&settings.output_weight);
        // F: the model's free response per state coordinate, then d̂_i − r_i, which
        // adds to output i over the whole horizon.
        let model_basis = predictor.free_response_basis();
        let model_states = model_basis.len();
        let basis = Mat::from_fn(outputs * horizon, model_states + outputs, |row, col| {
            if col < model_states {
                model_basis[col][row]
            } else if row % outputs == col - model_states {
                1.0
            } else {
                0.0
            }
        });
        let qp = CondensedQp::new(model, &settings, basis, predictor.has_curves())?;
        let constraints = Constraints::new(&settings, inputs);
        let solver = QpSolver::new(qp.hessian(), &constraints)?;
        let polisher = Polisher::new(&qp, &constraints);
        let size = qp.size();
        Ok(Mpc {
            state: vec![0.0; model_states + outputs],
            predictor,
            gradient: vec![0.0; size],
            curve_gradient: vec![0.0; size],
            unconstrained: vec![0.0; size],
            moves: vec![0.0; size],
            input: vec![0.0; inputs],
            disturbance: vec![0.0; outputs],
            model_output: vec![0.0; outputs],
            counters: Counters::default(),
            fast_path_enabled: true,
            warm_start_enabled: true,
            warm_start_rounds: crate::polish::WARM_START_ROUNDS,
            settings,
            outputs,
            inputs,
            qp,
            constraints,
            solver,
            polisher,
        })
    }

    /// One sample: `y` is the measured `y(k)`. Computes and applies `u(k)` and
    /// advances the internal model with it. Does not allocate.
    ///
    /// A QP that Clarabel does not solve is not an error: the outcome's status says
    /// why, `u(k) = u(k−1)` is held and [`Counters::failed_steps`] grows. `Err` only
    /// for a `y` of the wrong length or with a non-finite entry (nothing changes then).
    pub fn step(&mut self, y: &[f64]) -> Result<StepOutcome<'_>, MpcError> {
        check_signal("y", self.outputs, y)?;
        self.predictor.output(&mut self.model_output);
        for ((d, &yi), &model) in self.disturbance.iter_mut().zip(y).zip(&self.model_output) {
            *d = yi - model;
        }

        let (model_state, offset) = self.state.split_at_mut(self.predictor.state_len());
        self.predictor.write_state(model_state);
        for ((z, d), r) in offset
            .iter_mut()
            .zip(&self.disturbance)
            .zip(&self.settings.setpoint)
        {
            *z = d - r;
        }
        self.qp.gradient(&self.state, &mut self.gradient);
        if self.predictor.has_curves() {
            self.curve_gradient.fill(0.0);
            self.predictor.add_curve_gradient(&mut self.curve_gradient);
            for (g, c) in self.gradient.iter_mut().zip(&self.curve_gradient) {
                *g += c;
            }
        }

        let (path, status, iterations, polished) = self.solve();
        match path {
            SolvePath::FastPath => self.counters.fast_path += 1,
            SolvePath::WarmStart => {
                self.counters.qp_solves += 1;
                self.counters.warm_starts += 1;
            }
            SolvePath::Clarabel => self.counters.qp_solves += 1,
        }
        if !polished {
            self.counters.polish_fallbacks += 1;
        }
        if !status.is_solved() {
            self.counters.failed_steps += 1;
            self.moves.fill(0.0);
        }
        for (j, u) in self.input.iter_mut().enumerate() {
            *u = self.predictor.last_input(j) + self.moves[j];
        }
        self.predictor.advance(&self.input);
        Ok(StepOutcome {
            input: &self.input,
            path,
            status,
            iterations,
        })
    }

    /// Fills `self.moves` with `ΔU*` (off the fast path the exact optimum, from the
    /// warm start or Clarabel polished, first move clipped into its bounds); on
    /// failure `self.moves` is left for the caller to zero. The last flag is `false`
    /// when Clarabel's answer could not be polished.
    fn solve(&mut self) -> (SolvePath, QpStatus, u32, bool) {
        let predictor = &self.predictor;
        self.constraints.update(|j| predictor.last_input(j));
        self.qp
            .unconstrained(&self.state, &self.curve_gradient, &mut self.unconstrained);
        if !self.unconstrained.iter().all(|du| du.is_finite()) {
            return (
                SolvePath::FastPath,
                QpStatus::Failed(QpFailure::Numerical),
                0,
                true,
            );
        }
        if self.fast_path_enabled && self.constraints.satisfied(&self.unconstrained) {
            self.moves.copy_from_slice(&self.unconstrained);
            self.polisher.clear_previous();
            return (SolvePath::FastPath, QpStatus::Solved, 0, true);
        }
        if self.warm_start_enabled
            && self
                .polisher
                .warm_start(&self.constraints, &self.unconstrained, &mut self.moves)
        {
            self.constraints
                .clip_first_move(&mut self.moves[..self.inputs], |j| predictor.last_input(j));
            return (SolvePath::WarmStart, QpStatus::Solved, 0, true);
        }
        let (status, iterations) = self.solver.solve(&self.gradient, self.constraints.bound());
        let mut polished = true;
        if status.is_solved() {
            self.moves.copy_from_slice(self.solver.solution());
            polished = self.polisher.polish(
                &self.constraints,
                &self.unconstrained,
                self.solver.slacks(),
                self.solver.multipliers(),
                &mut self.moves,
            );
            self.constraints
                .clip_first_move(&mut self.moves[..self.inputs], |j| predictor.last_input(j));
        }
        (SolvePath::Clarabel, status, iterations, polished)
    }

    /// Event counts since construction.
    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// `d̂(k) = y(k) − ŷ_model(k)` of the last step (zeros before the first).
    pub fn disturbance_estimate(&self) -> &[f64] {
        &self.disturbance
    }

    /// `u(k)` last applied (`u(−1) = 0` before any step).
    pub fn input(&self) -> &[f64] {
        &self.input
    }

    /// `ΔU*` of the last step, move-major (`Δu_j(k+m)` at `m n_u + j`); zeros after a
    /// failed step.
    pub fn planned_moves(&self) -> &[f64] {
        &self.moves
    }

    /// The settings in force.
    pub fn settings(&self) -> &MpcSettings {
        &self.settings
    }

    /// Changes the set-points `r` (held over the horizon from the next step on). Does
    /// not allocate.
    pub fn set_setpoint(&mut self, setpoint: &[f64]) -> Result<(), MpcError> {
        check_signal("setpoint", self.outputs, setpoint)?;
        self.settings.setpoint.copy_from_slice(setpoint);
        Ok(())
    }

    /// Replaces the tunable settings (weights, set-points, bounds) of a running
    /// controller; its model state, input and counters carry on. The init-only fields
    /// (`prediction_horizon`, `control_horizon`) must be unchanged. Rebuilds `H`, its
    /// factor and the Clarabel solver (this allocates). On error nothing changes.
    pub fn update_settings(&mut self, settings: MpcSettings) -> Result<(), MpcError> {
        for (field, current, requested) in [
            (
                "prediction_horizon",
                self.settings.prediction_horizon,
                settings.prediction_horizon,
            ),
            (
                "control_horizon",
                self.settings.control_horizon,
                settings.control_horizon,
            ),
        ] {
            if current != requested {
                return Err(MpcError::InitOnly {
                    field,
                    current,
                    requested,
                });
            }
        }
        // The unchanged horizons already met the lag rule of `MpcSettings::validate`.
        settings.validate_tunable(self.outputs, self.inputs)?;
        let mut qp = self.qp.clone();
        qp.set_weights(&settings.output_weight, &settings.move_weight)?;
        let constraints = Constraints::new(&settings, self.inputs);
        let solver = QpSolver::new(qp.hessian(), &constraints)?;
        self.polisher = Polisher::new(&qp, &constraints);
        self.polisher.set_warm_start_rounds(self.warm_start_rounds);
        self.predictor.set_weights(&settings.output_weight);
        self.qp = qp;
        self.constraints = constraints;
        self.solver = solver;
        self.settings = settings;
        Ok(())
    }

    /// Turns the fast path off (`false`: every step goes to Clarabel) or back on.
    /// For tests and benchmarks of the Clarabel path; the answer is the same either
    /// way, to the solver's tolerance.
    pub fn set_fast_path(&mut self, enabled: bool) {
        self.fast_path_enabled = enabled;
    }

    /// Turns the warm start off (`false`: every constrained step goes to Clarabel, as
    /// before the warm start existed) or back on. For the differential test and the
    /// benchmarks; the answer is the same either way, to round-off.
    pub fn set_warm_start(&mut self, enabled: bool) {
        self.warm_start_enabled = enabled;
    }

    /// Sets how many active-set corrections a warm start may make from the previous
    /// sample's active set before the step goes to Clarabel (default 12; `0`: only
    /// the previous set itself, unchanged, is tried). For tests and benchmarks of the
    /// paths; the answer is the same either way, to round-off. Kept across
    /// [`Mpc::update_settings`].
    pub fn set_warm_start_rounds(&mut self, rounds: usize) {
        self.warm_start_rounds = rounds;
        self.polisher.set_warm_start_rounds(rounds);
    }

    /// Caps the polisher's correction rounds (tests of the give-up path).
    #[cfg(test)]
    pub(crate) fn set_polish_round_limit(&mut self, limit: usize) {
        self.polisher.set_round_limit(limit);
    }

    /// Solves the last step's QP again, with Clarabel, whatever path the step took:
    /// the status and `ΔU` (not clipped).
    #[cfg(test)]
    pub(crate) fn resolve_with_clarabel(&mut self) -> (QpStatus, Vec<f64>) {
        let (status, _) = self.solver.solve(&self.gradient, self.constraints.bound());
        (status, self.solver.solution().to_vec())
    }

    #[cfg(test)]
    pub(crate) fn internals(&self) -> Internals<'_> {
        Internals {
            qp: &self.qp,
            constraints: &self.constraints,
            solver: &self.solver,
            polisher: &self.polisher,
            gradient: &self.gradient,
            unconstrained: &self.unconstrained,
        }
    }
}

#[cfg(test)]
pub(crate) struct Internals<'a> {
    pub(crate) qp: &'a CondensedQp,
    pub(crate) constraints: &'a Constraints,
    pub(crate) solver: &'a QpSolver,
    pub(crate) polisher: &'a Polisher,
    pub(crate) gradient: &'a [f64],
    pub(crate) unconstrained: &'a [f64],
}

fn check_signal(what: &'static str, expected: usize, values: &[f64]) -> Result<(), MpcError> {
    if values.len() != expected {
        return Err(MpcError::Length {
            what,
            expected,
            found: values.len(),
        });
    }
    if let Some(index) = values.iter().position(|v| !v.is_finite()) {
        return Err(MpcError::NonFinite {
            what,
            index: index + 1,
            value: values[index],
        });
    }
    Ok(())
}
