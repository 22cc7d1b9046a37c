//! `[analysis]`: the settings of every diagnosis method and of recorded data.

use toml::Spanned;

use crate::error::ScenarioError;

use super::AnalysisSettings;
use super::raw::RawAnalysis;
use super::spans::Context;

impl Context<'_> {
    pub(super) fn analysis(
        &self,
        raw: Option<&Spanned<RawAnalysis>>,
    ) -> Result<AnalysisSettings, ScenarioError> {
        let mut settings = AnalysisSettings::default();
        let Some(raw) = raw else { return Ok(settings) };
        let span = Some(raw.span());
        let r = raw.get_ref();
        let count = |value: i64, key: &str| {
            usize::try_from(value).map_err(|_| {
                self.invalid(
                    format!("analysis.{key}"),
                    span.clone(),
                    format!("{value}: expected a whole number ≥ 0"),
                )
            })
        };
        let g = &mut settings.granger;
        if let Some(v) = r.max_order {
            g.max_order = count(v, "max_order")?;
        }
        if let Some(v) = r.test_order {
            g.test_order = count(v, "test_order")?;
        }
        if let Some(v) = r.max_over_limit {
            g.max_over_limit = count(v, "max_over_limit")?;
        }
        if let Some(v) = r.alpha {
            g.alpha = v;
        }
        if let Some(v) = r.band_z {
            g.band_z = v;
        }
        if let Some(v) = r.coefficient_tolerance {
            g.coefficient_tolerance = v;
        }
        if let Some(v) = &r.mean {
            g.mean = match v.as_str() {
                "intercept" => causality::MeanHandling::Intercept,
                "demean" => causality::MeanHandling::Demean,
                other => {
                    return Err(self.invalid(
                        "analysis.mean",
                        span.clone(),
                        format!("`{other}`: expected \"intercept\" or \"demean\""),
                    ));
                }
            };
        }
        if let Some(v) = &r.solver {
            g.solver = match v.as_str() {
                "gram" => causality::Solver::Gram,
                "qr" => causality::Solver::Qr,
                other => {
                    return Err(self.invalid(
                        "analysis.solver",
                        span.clone(),
                        format!("`{other}`: expected \"gram\" or \"qr\""),
                    ));
                }
            };
        }
        if let Some(v) = r.coefficients {
            g.coefficients = v;
        }
        if let Some(v) = r.settling_time {
            if !(v.is_finite() && v >= 0.0) {
                return Err(self.invalid(
                    "analysis.settling_time",
                    span.clone(),
                    format!("{v}: expected a finite time ≥ 0 (model time units)"),
                ));
            }
            settings.settling_time = Some(v);
        }
        if let Some(v) = &r.time_unit {
            settings.time_unit_seconds = Some(match v.as_str() {
                "s" => 1.0,
                "min" => 60.0,
                "h" => 3600.0,
                "d" => 86400.0,
                other => {
                    return Err(self.invalid(
                        "analysis.time_unit",
                        span.clone(),
                        format!("`{other}`: expected \"s\", \"min\", \"h\" or \"d\""),
                    ));
                }
            });
        }
        if let Some(v) = &r.estimate_rule {
            settings.estimates.rule = match v.as_str() {
                "wald" => crate::EstimateRule::Wald,
                "paper" => crate::EstimateRule::Paper,
                "joint" => crate::EstimateRule::Joint,
                other => {
                    return Err(self.invalid(
                        "analysis.estimate_rule",
                        span.clone(),
                        format!("`{other}`: expected \"wald\", \"paper\" or \"joint\""),
                    ));
                }
            };
        }
        if let Some(v) = r.bias_correction {
            settings.estimates.settings.bias_correction = v;
        }
        let d = &mut settings.decussation;
        if let Some(v) = r.mqi_threshold {
            d.mqi_threshold = v;
        }
        if let Some(v) = r.caid_threshold {
            d.caid_threshold = v;
        }
        settings
            .granger
            .validate()
            .map_err(|err| self.invalid("analysis", span.clone(), err.to_string()))?;
        settings
            .decussation
            .validate()
            .map_err(|err| self.invalid("analysis", span, err.to_string()))?;
        Ok(settings)
    }
}
