//! The decussation baseline (SPEC §5): the model quality index (MQI) of each
//! output, the correlation index (CAID) of each input–output pair, and the cross
//! rule that locates model-plant mismatch where an abnormal row meets an
//! abnormal column. It is the method the paper compares Granger causality with.
//!
//! Definitions (our own, the paper's formulas being lost; SPEC §5):
//!
//! - whitened residual `ê_i = Ĥ_i⁻¹ ds_i`: `ds_i` demeaned over the window, the
//!   filter started at rest, its first `skip` (20) outputs dropped; `Ĥ_i` is the
//!   configured noise model ([`Whitening::Configured`]) or, without one, the AR
//!   fit of the baseline `ds_i`, `Ĥ_i⁻¹ = 1 − Σ α_k q^{-k}`. Variances divide by
//!   the number of samples.
//! - `MQI_i = σ²_ref,i / var(ê_i)`, `σ²_ref,i` the configured innovation variance
//!   or the variance of the baseline's own whitened residual: 1 for a perfect
//!   model, below 1 when mismatch adds to `ds_i`.
//! - `CAID_ij = corr(u_j(t), ds_i(t))`, Pearson at lag 0, on the data and on the
//!   baseline (`CAID^base_ij`).
//! - row `i` is abnormal when `MQI_i < 0.95`; column `j` is abnormal when
//!   `max_i |CAID_ij − CAID^base_ij| > 0.1` (both tunable in
//!   [`DecussationSettings`]); **located** = abnormal rows × abnormal columns
//!   ([`cross`]).
//!
//! Why the crossing can mislead: a row says *some* channel into that output is
//! wrong, a column says *some* output's correlation with that input moved, and
//! the product pairs them blindly. A row flagged by one mismatch and a column
//! flagged by a different one produce a located channel that is perfectly
//! modelled, and two mismatches on the diagonal also locate both off-diagonal
//! channels.
//!
//! ```
//! use decussation::{diagnose, Channel, Data, DecussationSettings, LagMatrix, Problem, Whitening};
//! use signal::Arma;
//!
//! // Deterministic, broadband test signals (a linear congruential sequence).
//! let mut state = 12345_u64;
//! let mut draw = move || {
//!     state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
//!     (state >> 11) as f64 / (1_u64 << 53) as f64 - 0.5
//! };
//! let n = 2000;
//! let u: Vec<f64> = (0..n).map(|_| draw()).collect();
//! let e: Vec<f64> = (0..n).map(|_| draw()).collect();
//! let noise = Arma::autoregressive(vec![0.8])?;
//! let innovation_variance = 1.0 / 12.0; // uniform on [−½, ½)
//! let v = noise.filter(&e);
//! let baseline_u: Vec<f64> = (0..n).map(|_| draw()).collect();
//! let baseline_v = noise.filter(&(0..n).map(|_| draw()).collect::<Vec<_>>());
//! // The data's ds carries a mismatch term 0.5 u(t) the baseline does not.
//! let ds: Vec<f64> = v.iter().zip(&u).map(|(v, u)| v + 0.5 * u).collect();
//!
//! // The lags are not read by decussation; the problem checks the data once.
//! let (ds, u) = (vec![ds], vec![u]);
//! let problem = Problem::new(Data::new(&ds, &u), LagMatrix::new(vec![vec![1]])?)?;
//! let result = diagnose(
//!     &problem,
//!     &Data::new(&[baseline_v], &[baseline_u]),
//!     &Whitening::Configured { filters: &[noise], variances: &[innovation_variance] },
//!     &DecussationSettings::default(),
//! )?;
//! assert!(result.mqi[0] < 0.95);
//! assert_eq!(result.located, vec![Channel::new(0, 0)]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]
#![warn(clippy::print_stdout, clippy::print_stderr)]

mod analysis;
mod cross;
mod error;
mod indices;
mod loo;
mod result;
mod settings;

pub use analysis::{Whitening, diagnose};
pub use cross::{Abnormal, cross};
pub use error::DecussationError;
pub use loo::{LeaveOneOut, crossing_verdicts, leave_one_out};
pub use result::DecussationResult;
pub use settings::DecussationSettings;
pub use signal::{Channel, Data, LagMatrix, Panel, Problem};

/// The README's program, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
