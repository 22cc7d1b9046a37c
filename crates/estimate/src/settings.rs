//! Settings of the channel estimator.

use crate::error::EstimateError;

/// How a channel is estimated. `Default` is the documented setup
/// (`docs/method.md`, "Estimating a located channel").
#[derive(Clone, Debug, PartialEq)]
pub struct EstimateSettings {
    /// Half-width of the dead-time grid in samples: `θ ∈ θ̂ + k Ts`,
    /// `k = −span … span`, `θ ≥ 0` (so a fractional model dead time keeps its
    /// fraction). Default 10.
    pub dead_time_span: usize,
    /// `τ` is kept in `[τ̂ / range, τ̂ · range]` (`τ̂` the model's); an optimum on
    /// either bound is ill-posed. Default 100, at least 1.
    pub time_constant_range: f64,
    /// Samples at the start of each segment read as the channel responses'
    /// start-up and the noise filter's lags only, not as residuals. `None`
    /// (default): `max(n_α, ⌈5 τ̂/Ts + θ̂/Ts⌉)`, the model channel's settling time
    /// and at least the noise filter's order `n_α`.
    pub warm_up: Option<usize>,
    /// Coverage of the intervals of `K` and `τ`. Default 0.95.
    pub confidence: f64,
    /// A fit whose interval half-width exceeds this fraction of its value (for `K`
    /// or `τ`) is ill-posed ("the data do not determine it"). Default 0.5.
    pub max_relative_half_width: f64,
    /// Residual evaluations allowed to Levenberg–Marquardt per dead time. Default 200.
    pub max_evaluations: usize,
    /// Whether `K` and `τ` get the split-half bias correction
    /// ([`crate::BiasCorrection`]). Default `true`.
    pub bias_correction: bool,
}

impl Default for EstimateSettings {
    fn default() -> Self {
        Self {
            dead_time_span: 10,
            time_constant_range: 100.0,
            warm_up: None,
            confidence: 0.95,
            max_relative_half_width: 0.5,
            max_evaluations: 200,
            bias_correction: true,
        }
    }
}

impl EstimateSettings {
    /// `Ok` when every field is in range; otherwise the error names the field.
    pub fn validate(&self) -> Result<(), EstimateError> {
        let invalid = |field, value: String, expected| {
            Err(EstimateError::InvalidSetting {
                field,
                value,
                expected,
            })
        };
        if self.dead_time_span > 10_000 {
            return invalid(
                "dead_time_span",
                self.dead_time_span.to_string(),
                "at most 10000 samples",
            );
        }
        if !(self.time_constant_range.is_finite() && self.time_constant_range >= 1.0) {
            return invalid(
                "time_constant_range",
                self.time_constant_range.to_string(),
                "a finite number ≥ 1",
            );
        }
        if !(self.confidence > 0.0 && self.confidence < 1.0) {
            return invalid(
                "confidence",
                self.confidence.to_string(),
                "strictly between 0 and 1",
            );
        }
        if !(self.max_relative_half_width.is_finite() && self.max_relative_half_width > 0.0) {
            return invalid(
                "max_relative_half_width",
                self.max_relative_half_width.to_string(),
                "a finite number > 0",
            );
        }
        if self.max_evaluations == 0 {
            return invalid("max_evaluations", "0".to_owned(), "at least 1");
        }
        Ok(())
    }
}
