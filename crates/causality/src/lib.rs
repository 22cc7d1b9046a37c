//! AR/ARX least squares, Granger-causality tests and the assistant noise model
//! (SPEC §4).
//!
//! ```
//! let x: Vec<f64> = (0..400).map(|t| ((t * 7919) % 101) as f64 / 101.0 - 0.5).collect();
//! let fit = causality::fit_ar(&x, 2, 20)?;
//! assert_eq!(fit.effective_samples, 380);
//! # Ok::<(), causality::CausalityError>(())
//! ```
#![warn(missing_docs)]
#![warn(clippy::print_stdout, clippy::print_stderr)]

mod error;
mod least_squares;

pub use error::CausalityError;
pub use least_squares::{ArFit, ArxFit, RANK_TOLERANCE, SAMPLES_PER_REGRESSOR, fit_ar, fit_arx};
