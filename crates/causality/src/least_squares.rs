//! Least squares for nested regressions (one factor `R` of `[X | x]` gives every
//! column prefix's model) and the AR/ARX fits built on it. Files, arrows one way:
//! `fit → {factor, checks}`, `blocks → factor`; `factor.rs` the factor
//! (Householder TSQR or the Gram path's Cholesky) and its rank test, `blocks.rs`
//! every block of columns tested given the others from that one factor (the
//! joint rule), `checks.rs` the sample-count rules and
//! the preparation of a series, `fit.rs` [`fit_ar`], [`fit_arx`], their specs and
//! results.

mod blocks;
mod checks;
mod factor;
mod fit;
#[cfg(test)]
mod tests;

pub(crate) use blocks::leave_each_block_out;
pub use checks::{MEMORY_LIMIT_BYTES, SAMPLES_PER_REGRESSOR};
pub(crate) use checks::{
    check_design, check_memory, check_samples, check_start, prepared, within_memory_limit,
};
pub use factor::RANK_TOLERANCE;
pub(crate) use factor::{NestedFactor, check_qr_memory, nested_factor};
pub use fit::{ArFit, ArSpec, ArxFit, ArxSpec, CovarianceEntry, InputLags, fit_ar, fit_arx};
pub(crate) use fit::{column_label, fit_ar_segments, sub_block};
