//! The Clarabel path: one `DefaultSolver` built at construction, per sample only
//! `update_q` / `update_b` and `solve()`.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, SupportedConeT,
};
use faer::MatRef;

use crate::error::MpcError;
use crate::qp::Constraints;

/// How a step's QP ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum QpStatus {
    /// Solved to full accuracy (the fast path always is).
    Solved,
    /// Solved to Clarabel's reduced accuracy; the solution is applied.
    AlmostSolved,
    /// Not solved: the previous input was held.
    Failed(QpFailure),
}

impl QpStatus {
    /// Whether the step applied the QP's solution (`Solved` or `AlmostSolved`).
    pub fn is_solved(&self) -> bool {
        matches!(self, QpStatus::Solved | QpStatus::AlmostSolved)
    }
}

/// Why a QP was not solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum QpFailure {
    /// The constraints cannot all hold (e.g. `u(k−1)` far outside tightened bounds
    /// with a small `du_max`); also Clarabel's reduced-accuracy certificate.
    PrimalInfeasible,
    /// Unbounded below (cannot happen with `H` positive definite; reported as is).
    DualInfeasible,
    /// Clarabel's iteration limit.
    MaxIterations,
    /// Clarabel's time limit.
    MaxTime,
    /// Clarabel reported a numerical error or lack of progress, or a solution was
    /// not finite.
    Numerical,
}

impl QpStatus {
    fn from_clarabel(status: SolverStatus) -> Self {
        use QpFailure::*;
        match status {
            SolverStatus::Solved => QpStatus::Solved,
            SolverStatus::AlmostSolved => QpStatus::AlmostSolved,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                QpStatus::Failed(PrimalInfeasible)
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                QpStatus::Failed(DualInfeasible)
            }
            SolverStatus::MaxIterations => QpStatus::Failed(MaxIterations),
            SolverStatus::MaxTime => QpStatus::Failed(MaxTime),
            _ => QpStatus::Failed(Numerical),
        }
    }
}

/// Clarabel on the condensed QP, built once.
pub(crate) struct QpSolver {
    solver: DefaultSolver<f64>,
}

impl QpSolver {
    /// The settings: verbose and presolve off (presolve would make `update_q` /
    /// `update_b` illegal), the rest chosen by measurement for this small dense QP.
    pub(crate) fn settings() -> DefaultSettings<f64> {
        DefaultSettings {
            verbose: false,
            presolve_enable: false,
            // Measured on the `mpc_step/clarabel` case (Wood-Berry, P = 100, M = 10,
            // 40 rate rows, noise of unit variance), median per step with defaults
            // 134 µs / 9.1 iterations; iterative refinement off 89 µs; refinement off
            // and 2 equilibration passes instead of 10, 72 µs / 7.6 iterations. The
            // gap and feasibility tolerances stay at 1e-8: looser ones (1e-6) save
            // another 10 µs but now and then leave the active set unclear, and the
            // polishing step (see `polish.rs`) then falls back to the raw answer.
            // Accuracy is the polisher's: the applied ΔU is the exact optimum.
            iterative_refinement_enable: false,
            equilibrate_max_iter: 2,
            ..DefaultSettings::default()
        }
    }

    /// Builds the solver for `H` (full dense upper triangle, so `update_P` is never
    /// needed) and the constraint rows. Allocates all of Clarabel's memory here.
    pub(crate) fn new(
        hessian: MatRef<'_, f64>,
        constraints: &Constraints,
    ) -> Result<Self, MpcError> {
        let size = hessian.ncols();
        let mut colptr = Vec::with_capacity(size + 1);
        let mut rowval = Vec::with_capacity(size * (size + 1) / 2);
        let mut nzval = Vec::with_capacity(size * (size + 1) / 2);
        colptr.push(0);
        for c in 0..size {
            for r in 0..=c {
                rowval.push(r);
                nzval.push(hessian[(r, c)]);
            }
            colptr.push(rowval.len());
        }
        let p = CscMatrix::new(size, size, colptr, rowval, nzval);
        let (colptr, rowval, nzval) = constraints.csc();
        let a = CscMatrix::new(constraints.len(), size, colptr, rowval, nzval);
        let cones: Vec<SupportedConeT<f64>> = if constraints.len() > 0 {
            vec![NonnegativeConeT(constraints.len())]
        } else {
            Vec::new()
        };
        let q = vec![0.0; size];
        let solver = DefaultSolver::new(&p, &q, &a, constraints.bound(), &cones, Self::settings())
            .map_err(|e| MpcError::Solver(e.to_string()))?;
        Ok(Self { solver })
    }

    /// Solves with new `g` and `b` (same `H` and `A`); returns the status and the
    /// number of iterations. The solution is in [`QpSolver::solution`].
    pub(crate) fn solve(&mut self, gradient: &Vec<f64>, bound: &Vec<f64>) -> (QpStatus, u32) {
        let updated = self
            .solver
            .update_q(gradient)
            .and_then(|()| self.solver.update_b(bound));
        if updated.is_err() {
            // Cannot happen with presolve off and the lengths fixed here.
            return (QpStatus::Failed(QpFailure::Numerical), 0);
        }
        self.solver.solve();
        let solution = &self.solver.solution;
        let mut status = QpStatus::from_clarabel(solution.status);
        if status.is_solved() && !solution.x.iter().all(|x| x.is_finite()) {
            status = QpStatus::Failed(QpFailure::Numerical);
        }
        (status, solution.iterations)
    }

    /// `ΔU` of the last solve.
    pub(crate) fn solution(&self) -> &[f64] {
        &self.solver.solution.x
    }

    /// Multipliers `z ≥ 0` of the constraint rows, last solve.
    pub(crate) fn multipliers(&self) -> &[f64] {
        &self.solver.solution.z
    }

    /// Slacks `s = b − A ΔU ≥ 0` of the constraint rows, last solve.
    pub(crate) fn slacks(&self) -> &[f64] {
        &self.solver.solution.s
    }
}
