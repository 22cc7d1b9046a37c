//! The partial-correlation method of Badwe, Gudi, Patwardhan, Shah & Patwardhan,
//! "Detection of model-plant mismatch in MPC applications", J. Process Control
//! 19(8), 2009, 1305–1313, in our reading.
//!
//! What is published of it: the model residuals (our `ds`) and the manipulated
//! inputs from closed-loop data; the inputs are decorrelated from each other and
//! each (residual, input) pair gets a partial correlation; a significant one flags
//! that channel. The paper's exact pre-whitening, lags and threshold are not
//! available to us, so each is a named setting ([`PartialCorrelationSettings`]):
//!
//! - pre-whitening: `A_i(q) = 1 − Σ_{k=1}^{p} α_k q^{-k}`, the AR(p) least-squares
//!   fit of `ds_i` (`p` = `whitening_order`, default 20 = the test order), applied
//!   to the demeaned `ds_i` and to every demeaned `u_j`: `w(t) = x(t) − Σ α_k x(t−k)`;
//! - for channel `(i, j)`: `r_ij` = partial correlation of whitened `ds_i(t)` and
//!   whitened `u_j(t − s_ij)`, `s_ij = d_ij + 1`, given the other whitened inputs
//!   `u_l(t − s_il)`, `l ≠ j` (the residual correlation after least squares on them
//!   and a constant);
//! - Fisher `z = atanh(r) √(n − k − 3)` (`n` samples, `k = n_u − 1` controls),
//!   two-sided normal p-value, Bonferroni over the `n_y n_u` channels:
//!   located ⇔ `p < α/(n_y n_u)`.
//!
//! ```
//! use partial_correlation::partial_correlation;
//! // y = x + c exactly, with x and c orthogonal: given c, x and y are perfectly
//! // correlated; without c, only partially.
//! let x = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0];
//! let c = [1.0, 1.0, -1.0, -1.0, 1.0, 1.0, -1.0, -1.0];
//! let y: Vec<f64> = x.iter().zip(&c).map(|(a, b)| a + b).collect();
//! let given_c = partial_correlation(&x, &y, &[&c])?;
//! assert!((given_c - 1.0).abs() < 1e-12);
//! let plain = partial_correlation(&x, &y, &[])?;
//! assert!((plain - 0.5f64.sqrt()).abs() < 1e-12);
//! # Ok::<(), partial_correlation::PartialCorrelationError>(())
//! ```
#![warn(missing_docs)]
#![warn(clippy::print_stdout, clippy::print_stderr)]

mod analysis;
mod error;
mod precision;
mod settings;

pub use analysis::{
    ChannelCorrelation, FisherSample, PartialCorrelationResult, diagnose, fisher_z,
    partial_correlation,
};
pub use error::PartialCorrelationError;
pub use settings::PartialCorrelationSettings;
pub use signal::{Channel, Data, LagMatrix, Panel, Problem};

/// The README's program, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
