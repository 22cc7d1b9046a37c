//! The named choices of our reading of Badwe et al. (2009).

use causality::CausalityError;

use crate::error::PartialCorrelationError;

/// Settings of the partial-correlation method. `Default` is our reading of the
/// paper (its exact pre-whitening, lags and threshold are not available to us).
#[derive(Clone, Debug, PartialEq)]
pub struct PartialCorrelationSettings {
    /// Order `p` of the AR pre-whitening filter `A_i(q) = 1 − Σ_{k=1}^{p} α_k q^{-k}`,
    /// fitted to `ds_i` and applied to every signal of output `i`. Default 20 (the
    /// Granger test order). At least 1.
    pub whitening_order: usize,
    /// Family-wise significance `α`, Bonferroni-split over the `n_y n_u` channels.
    /// Default 0.01.
    pub alpha: f64,
    /// Condition each (ds_i, u_j) correlation on the other whitened inputs at their
    /// own lags (the partial correlation); `false` gives the plain correlation of the
    /// whitened pair. Default `true`.
    pub condition_on_other_inputs: bool,
    /// A p-value within this factor of the corrected `α` (`α/f ≤ p ≤ f α`) makes
    /// the output's verdict `ambiguous`. Default 10. Above 1.
    pub ambiguity_factor: f64,
}

impl Default for PartialCorrelationSettings {
    fn default() -> Self {
        Self {
            whitening_order: 20,
            alpha: 0.01,
            condition_on_other_inputs: true,
            ambiguity_factor: 10.0,
        }
    }
}

impl PartialCorrelationSettings {
    /// `Ok` when every field is in its domain; otherwise the error names the field.
    pub fn validate(&self) -> Result<(), PartialCorrelationError> {
        let invalid = |field, value: String, expected| {
            Err(PartialCorrelationError::Causality(
                CausalityError::InvalidSetting {
                    field,
                    value,
                    expected,
                },
            ))
        };
        if self.whitening_order == 0 || self.whitening_order > causality::MAX_ORDER {
            return invalid(
                "whitening_order",
                self.whitening_order.to_string(),
                "between 1 and 500",
            );
        }
        if !(self.alpha > 0.0 && self.alpha < 1.0) {
            return invalid("alpha", self.alpha.to_string(), "strictly between 0 and 1");
        }
        if !(self.ambiguity_factor.is_finite() && self.ambiguity_factor >= 1.0) {
            return invalid(
                "ambiguity_factor",
                self.ambiguity_factor.to_string(),
                "finite and ≥ 1",
            );
        }
        Ok(())
    }
}
