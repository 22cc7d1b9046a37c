//! Charts of mpm's diagnoses: the figures of the paper's §4.1 and the per-pair
//! charts `mpm diagnose --out` writes.
//!
//! Every chart function takes the result types of `causality` and `decussation`,
//! or plain series and names (a run's trajectories, a sweep's rates: this crate
//! does not depend on `scenarios`, so it builds without the MPC and its QP
//! solver), and returns a [`Chart`]: the SVG text and the PNG bytes of the same
//! drawing. This crate does no file IO and prints nothing; `mpm` and `xtask` write
//! the files. Text is laid out with an embedded DejaVu Sans (plotters' `ab_glyph`
//! backend), so no system font library is needed, and the same data give the
//! same bytes on every machine.
//!
//! The charts (symbols of SPEC §4–§5):
//! - [`variance_orders`]: `σ²_R(n)` and `σ²_F(n)` (`full`, `paper-1`, `paper-2`)
//!   against the order `n`, limit band `b_i (1 ± z √(2/N_eff))` shaded (Figures 3,
//!   4, 8);
//! - [`coefficient_convergence`]: `α̂_k` of ARX(n, full) against `n` with the
//!   reference dashed (Figures 5, 9);
//! - [`coefficients_vs_reference`]: `α̂_1 … α̂_{n_t}` against `α^ref`, `±0.05`
//!   limits (Figures 6, 7);
//! - [`trajectories`]: `y`, `u`, `ds` against time;
//! - [`wald_statistics`]: `W` per assistant-model pair, `χ²_{n_t}` critical value;
//! - [`decussation_indices`]: MQI per output and the CAID heat maps;
//! - [`sweep_rates`]: a Monte-Carlo rate of `mpm sweep` against the magnitude, a
//!   line and Wilson band per method, a panel per data length.
//!
//! ```
//! use figures::{Names, chi_square_critical, wald_statistics};
//!
//! // The 0.99 quantile of χ²_20 (tables: 37.566).
//! assert!((chi_square_critical(20, 0.01) - 37.5662).abs() < 1e-3);
//!
//! let inputs = ["u1".to_owned(), "u2".to_owned()];
//! let outputs = ["y1".to_owned(), "y2".to_owned()];
//! let names = Names { inputs: &inputs, outputs: &outputs };
//! // No causal pair: the chart says so instead of drawing empty bars.
//! let chart = wald_statistics("healthy plant", names, &[], 0.01)?;
//! assert!(chart.svg.starts_with("<svg"));
//! assert!(chart.svg.contains("no causal pair"));
//! assert_eq!(&chart.png[1..4], b"PNG");
//! # Ok::<(), figures::FigureError>(())
//! ```
#![warn(missing_docs)]
#![warn(clippy::print_stdout, clippy::print_stderr)]

mod coefficients;
mod error;
mod estimates;
mod indices;
mod layout;
mod names;
mod rates;
mod render;
#[cfg(feature = "report")]
mod report;
#[cfg(feature = "sweep")]
mod sweep;
mod trajectory;
mod variance;
mod wald;

pub use coefficients::{
    CoefficientCheck, ConvergencePanel, coefficient_convergence, coefficients_vs_reference,
};
pub use error::FigureError;
pub use estimates::{EstimatePoint, estimate_accuracy};
pub use indices::{DecussationThresholds, decussation_indices};
pub use names::Names;
pub use rates::{RateMethod, RateName, RatePoint, sweep_rates};
pub use render::{Chart, register_font};
#[cfg(feature = "report")]
pub use report::{pair_stem, report_charts};
#[cfg(feature = "sweep")]
pub use sweep::{SweepChart, sweep_charts, sweep_stem};
pub use trajectory::{RunSeries, TrajectoryView, trajectories};
pub use variance::variance_orders;
pub use wald::{chi_square_critical, wald_statistics};

/// A p-value as the reports print it: four decimals, or two significant digits in
/// scientific notation below 1e-4.
pub(crate) fn format_p(p: f64) -> String {
    if p >= 1e-4 {
        format!("{p:.4}")
    } else {
        format!("{p:.1e}")
    }
}

/// The README's program, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
