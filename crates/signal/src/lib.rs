//! Signal processing for mpm: monic ARMA filters in regression signs, their
//! inverses and sample statistics; and the data types every method takes: the
//! borrowed views [`Data`]/[`Panel`], [`Segments`], [`LagMatrix`] and the
//! validated [`Problem`].
//!
//! The noise model of SPEC §2.3 is a monic ARMA filter written in regression signs,
//!
//! `v(k) = Σ_l φ_l v(k−l) + e(k) + Σ_l ϑ_l e(k−l)`,
//!
//! i.e. `H(q) = (1 + Σ ϑ_l q^{-l}) / (1 − Σ φ_l q^{-l})`. [`Arma::filter`] computes
//! `v = H e`, [`Arma::inverse_filter`] whitens `e = H⁻¹ v`, and
//! [`Arma::ar_expansion`] gives the infinite AR form `v(k) = Σ α_k v(k−k') + e(k)`
//! used as the reference of the assistant noise model (SPEC §4).
//!
//! ```
//! use signal::Arma;
//! let h = Arma::new(vec![0.8], vec![0.5])?;
//! let e = [1.0, 0.0, 0.0];
//! let v = h.filter(&e);
//! // v(0) = 1, v(1) = 0.8·1 + 0.5·1, v(2) = 0.8·1.3
//! assert!((v[1] - 1.3).abs() < 1e-12 && (v[2] - 1.04).abs() < 1e-12);
//! let back = h.inverse_filter(&v)?;
//! assert!(back.iter().zip(&e).all(|(a, b)| (a - b).abs() < 1e-12));
//! # Ok::<(), signal::SignalError>(())
//! ```
#![warn(missing_docs)]
#![warn(clippy::print_stdout, clippy::print_stderr)]

mod arma;
mod channel;
mod error;
mod lag;
mod panel;
mod problem;
mod segments;
mod stats;

pub use arma::{Arma, ArmaFilter, ArmaInverse};
pub use channel::{Channel, one_based};
pub use error::SignalError;
pub use lag::LagMatrix;
pub use panel::{Data, Panel};
pub use problem::{Problem, ProblemBuilder, SeriesNames};
pub use segments::Segments;
pub use stats::{
    CONSTANT_RELATIVE_RANGE, check_finite, check_same_length, check_varying, check_varying_in,
    correlation, correlation_named, covariance, demeaned, is_constant, mean, variance,
};

/// The README's program, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
