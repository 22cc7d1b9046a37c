//! Tunable settings of the decussation rule (SPEC §5 defaults).

use crate::error::DecussationError;

/// Thresholds and whitening lengths of the decussation baseline.
///
/// `Default` gives SPEC §5's values. [`DecussationSettings::validate`] names the
/// first field out of its domain; [`crate::analyse`] calls it.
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
}

impl Default for DecussationSettings {
    fn default() -> Self {
        Self {
            mqi_threshold: 0.95,
            caid_threshold: 0.1,
            skip: 20,
            baseline_ar_order: 20,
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
        ];
        for (settings, name) in cases {
            match settings.validate() {
                Err(DecussationError::InvalidSetting { field, .. }) => assert_eq!(field, name),
                other => panic!("{name}: expected InvalidSetting, got {other:?}"),
            }
        }
    }
}
