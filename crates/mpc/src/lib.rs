//! Dynamic-matrix MPC for mpm (SPEC §3): a condensed QP on the discretized nominal
//! model, answered by an exact unconstrained fast path when no bound is active and by
//! Clarabel otherwise.
//!
//! At sample k, with `y(k)` measured (SPEC §2.4):
//!
//! - disturbance estimate `d̂(k) = y(k) − ŷ_model(k)`;
//! - free response `ŷ_free(k+l)`, `l = 1..P`: the model from its current state with
//!   every future input held at `u(k−1)`, plus `d̂(k)`;
//! - prediction `ŷ(k+l) = ŷ_free(k+l) + Σ_{m=0}^{min(l,M)−1} S_{l−m} Δu(k+m)`, with
//!   `S_l` the step-response coefficients, i.e. `Ŷ = Ŷ_free + Θ ΔU`;
//! - cost `J = Σ_l Σ_i q_i (ŷ_i(k+l) − r_i)² + Σ_m Σ_j λ_j Δu_j(k+m)²`;
//! - condensed QP in `ΔU ∈ R^{n_u M}`:
//!
//!   `min ½ ΔUᵀ H ΔU + gᵀ ΔU`, `H = 2(ΘᵀQ̄Θ + Λ̄)`, `g = 2ΘᵀQ̄(Ŷ_free − R̄)`,
//!
//!   subject to, per input with that bound and for `m < M`,
//!   `u_min ≤ u(k−1) + Σ_{m' ≤ m} Δu(k+m') ≤ u_max` and `|Δu(k+m)| ≤ du_max`;
//! - applied input `u(k) = u(k−1) + Δu*(k)`, then the model advances with `u(k)`.
//!
//! **Fast path**: `ΔU = −H⁻¹g` (Cholesky of `H` once); if it meets every bound it is
//! the QP's optimum. **Warm start**: otherwise the equality-constrained QP on the
//! previous sample's active set is solved exactly and accepted when its KKT
//! conditions hold ([`SolvePath::WarmStart`], [`Counters::warm_starts`]).
//! **Clarabel path**: else one solver built at construction, per sample only `q` and
//! `b` updated, then its answer is *polished*: the equality-constrained QP on the rows
//! Clarabel found active is solved exactly and corrected by a dual active-set method
//! that cannot cycle until the KKT conditions hold to round-off (an interior-point
//! `ΔU` on this ill-conditioned `H` is otherwise off by up to 1e-3); a polish that
//! gives up leaves Clarabel's answer, counted in [`Counters::polish_fallbacks`]. The
//! first move is then clipped into its own bounds so the applied input meets them
//! exactly. A QP that does not solve is a [`QpStatus`], not an error: the previous
//! input is held and counted in [`Counters::failed_steps`].
//!
//! Cost per step: the free response is linear in the model's state (channel states,
//! input history) and in `d̂ − r`, so `g` and `−H⁻¹g` are two precomputed
//! `n_u M × n_z` products (Wood-Berry: 20 × 24), about 0.3 µs; no simulation over the
//! horizon; a warm-start hit adds an equality-constrained solve on the active rows.
//! `step` allocates nothing itself; Clarabel 0.11's `solve` makes one small
//! allocation per call for its internal timers, which cannot be turned off.
//!
//! ```
//! use mpc::{Mpc, MpcSettings, SolvePath};
//! use plant::{DiscretePlant, TransferMatrix};
//!
//! let model = TransferMatrix::wood_berry().discretize();
//! let mut settings = MpcSettings::paper(mpc::Size { outputs: 2, inputs: 2 });
//! settings.setpoint = vec![1.0, 0.0];
//! settings.du_max = vec![Some(0.05), Some(0.05)];
//! let mut mpc = Mpc::new(&model, settings)?;
//! let mut plant = DiscretePlant::new(model);
//! let mut y = [0.0; 2];
//! // The first move wants more than du_max: the active-set solve answers (from the
//! // empty set: nothing was active before), within the bound; Clarabel is not needed.
//! let outcome = mpc.step(&y)?;
//! assert_eq!(outcome.path, SolvePath::WarmStart);
//! assert!(outcome.status.is_solved());
//! assert!(outcome.input.iter().all(|u| u.abs() <= 0.05));
//! // Closed loop, noise-free: y1 settles on its set-point, y2 comes back to 0.
//! for _ in 0..400 {
//!     plant.output(&mut y)?;
//!     let u = mpc.step(&y)?.input.to_vec();
//!     plant.advance(&u);
//! }
//! plant.output(&mut y)?;
//! assert!((y[0] - 1.0).abs() < 1e-6 && y[1].abs() < 1e-6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]
#![warn(clippy::print_stdout, clippy::print_stderr)]

mod controller;
mod error;
mod polish;
mod prediction;
mod qp;
mod settings;
mod solver;
#[cfg(test)]
mod tests;

pub use controller::{Counters, Mpc, SolvePath, StepOutcome};
pub use error::MpcError;
pub use qp::dynamic_matrix;
pub use settings::{
    MAX_CONSTRAINT_ENTRIES, MAX_DECISION_VARIABLES, MAX_FREE_RESPONSE_ENTRIES,
    MAX_PREDICTED_VALUES, MpcSettings, Size,
};
pub use solver::{QpFailure, QpStatus};

/// The README's program, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
