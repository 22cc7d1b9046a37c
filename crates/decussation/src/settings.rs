//! Tunable settings of the decussation rule (SPEC §5 defaults).

use crate::error::DecussationError;

/// Thresholds and whitening lengths of the decussation baseline.
///
/// `Default` gives SPEC §5's values. [`DecussationSettings::validate`] names the
/// first field out of its domain; [`crate::diagnose`] calls it.
#[derive(Clone, Debug, PartialEq)]
pub struct DecussationSettings {
    /// Row `i` is abnormal when `MQI_i < mqi_threshold` (default 0.95). Positive
    /// and finite.
    pub mqi_threshold: f64,
    /// Column `j` is abnormal when `max_i |CAID_ij − CAID^base_ij| > caid_threshold`
    /// (default 0.1). Finite and ≥ 0 (a correlation difference lies in [0, 2]).
    pub caid_threshold: f64,
    /// Number of whitened samples skipped at the start of each window, where the
    /// filter started at rest is still in its transient (default 20).
    pub skip: usize,
    /// Order of the AR fit of the baseline `ds_i` used by
    /// [`crate::Whitening::Baseline`] (default 20). At least 1.
    pub baseline_ar_order: usize,
    /// Verdicts: a row whose `MQI_i` is within this distance of `mqi_threshold`
    /// is ambiguous (default 0.01). Finite and ≥ 0.
    pub mqi_band: f64,
    /// Verdicts: an abnormal row is ambiguous when some column shift is within this
    /// distance of `caid_threshold` (default 0.02). Finite and ≥ 0.
    pub caid_band: f64,
    /// Leave-one-out rule: ambiguous when the two largest `MQI_i^{(−ij)}` of an
    /// abnormal row differ by less than this (default 0.01). Finite and ≥ 0.
    pub loo_band: f64,
}

impl Default for DecussationSettings {
    fn default() -> Self {
        Self {
            mqi_threshold: 0.95,
            caid_threshold: 0.1,
            skip: 20,
            baseline_ar_order: 20,
            mqi_band: 0.01,
            caid_band: 0.02,
            loo_band: 0.01,
        }
    }
}

impl DecussationSettings {
    /// `Ok` when every field is in its domain; otherwise the error names the field.
    pub fn validate(&self) -> Result<(), DecussationError> {
        if !(self.mqi_threshold.is_finite() && self.mqi_threshold > 0.0) {
            return Err(DecussationError::InvalidSetting {
                field: "mqi_threshold",
                value: self.mqi_threshold.to_string(),
                expected: "a positive finite number",
            });
        }
        if !(self.caid_threshold.is_finite() && self.caid_threshold >= 0.0) {
            return Err(DecussationError::InvalidSetting {
                field: "caid_threshold",
                value: self.caid_threshold.to_string(),
                expected: "a finite number ≥ 0",
            });
        }
        if self.baseline_ar_order == 0 {
            return Err(DecussationError::InvalidSetting {
                field: "baseline_ar_order",
                value: self.baseline_ar_order.to_string(),
                expected: "an order ≥ 1",
            });
        }
        for (field, value) in [
            ("mqi_band", self.mqi_band),
            ("caid_band", self.caid_band),
            ("loo_band", self.loo_band),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(DecussationError::InvalidSetting {
                    field,
                    value: value.to_string(),
                    expected: "a finite number ≥ 0",
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_spec_values_and_valid() {
        let settings = DecussationSettings::default();
        approx::assert_abs_diff_eq!(settings.mqi_threshold, 0.95);
        approx::assert_abs_diff_eq!(settings.caid_threshold, 0.1);
        assert_eq!(settings.skip, 20);
        assert_eq!(settings.baseline_ar_order, 20);
        assert!(settings.validate().is_ok());
    }

    #[test]
    fn each_bad_field_is_named() {
        let cases = [
            (
                DecussationSettings {
                    mqi_threshold: f64::NAN,
                    ..Default::default()
                },
                "mqi_threshold",
            ),
            (
                DecussationSettings {
                    mqi_threshold: 0.0,
                    ..Default::default()
                },
                "mqi_threshold",
            ),
            (
                DecussationSettings {
                    caid_threshold: -0.1,
                    ..Default::default()
                },
                "caid_threshold",
            ),
            (
                DecussationSettings {
                    baseline_ar_order: 0,
                    ..Default::default()
                },
                "baseline_ar_order",
            ),
            (
                DecussationSettings {
                    loo_band: -1.0,
                    ..Default::default()
                },
                "loo_band",
            ),
            (
                DecussationSettings {
                    caid_band: f64::INFINITY,
                    ..Default::default()
                },
                "caid_band",
            ),
        ];
        for (settings, name) in cases {
            match settings.validate() {
                Err(DecussationError::InvalidSetting { field, .. }) => assert_eq!(field, name),
                other => panic!("{name}: expected InvalidSetting, got {other:?}"),
            }
        }
    }
}
