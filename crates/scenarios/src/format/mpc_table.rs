//! `[mpc]`: the controller's settings, bounds and their checks against the model.

use mpc::MpcSettings;
use toml::Spanned;

use crate::error::ScenarioError;

use super::ModelSpec;
use super::raw::RawMpc;
use super::spans::Context;

impl Context<'_> {
    pub(super) fn mpc(
        &self,
        raw: Option<&Spanned<RawMpc>>,
        model: &ModelSpec,
    ) -> Result<MpcSettings, ScenarioError> {
        let (ny, nu) = (model.matrix.outputs(), model.matrix.inputs());
        let mut settings = MpcSettings::paper(mpc::Size {
            outputs: ny,
            inputs: nu,
        });
        let Some(raw) = raw else {
            self.check_mpc(&settings, model, None)?;
            return Ok(settings);
        };
        let span = Some(raw.span());
        let r = raw.get_ref();
        let count =
            |value: Option<i64>, key: &str, default: usize| -> Result<usize, ScenarioError> {
                match value {
                    None => Ok(default),
                    Some(v) if v >= 1 => Ok(v as usize),
                    Some(v) => Err(self.invalid(
                        format!("mpc.{key}"),
                        span.clone(),
                        format!("{v}: expected a whole number ≥ 1"),
                    )),
                }
            };
        settings.prediction_horizon = count(
            r.prediction_horizon,
            "prediction_horizon",
            settings.prediction_horizon,
        )?;
        settings.control_horizon = count(
            r.control_horizon,
            "control_horizon",
            settings.control_horizon,
        )?;
        let vector = |value: &Option<Vec<f64>>,
                      key: &str,
                      len: usize,
                      per: &str|
         -> Result<Option<Vec<f64>>, ScenarioError> {
            match value {
                None => Ok(None),
                Some(v) if v.len() == len => Ok(Some(v.clone())),
                Some(v) => Err(self.invalid(
                    format!("mpc.{key}"),
                    span.clone(),
                    format!("{} entries: expected {len}, one per {per}", v.len()),
                )),
            }
        };
        if let Some(v) = vector(&r.output_weight, "output_weight", ny, "output")? {
            settings.output_weight = v;
        }
        if let Some(v) = vector(&r.move_weight, "move_weight", nu, "input")? {
            settings.move_weight = v;
        }
        if let Some(v) = vector(&r.setpoint, "setpoint", ny, "output")? {
            settings.setpoint = v;
        }
        // A bound of ±inf (TOML `inf`, `-inf`) leaves that input unbounded.
        settings.u_min = self.bounds(
            vector(&r.u_min, "u_min", nu, "input")?,
            "u_min",
            f64::NEG_INFINITY,
            nu,
            &span,
        )?;
        settings.u_max = self.bounds(
            vector(&r.u_max, "u_max", nu, "input")?,
            "u_max",
            f64::INFINITY,
            nu,
            &span,
        )?;
        settings.du_max = self.bounds(
            vector(&r.du_max, "du_max", nu, "input")?,
            "du_max",
            f64::INFINITY,
            nu,
            &span,
        )?;
        self.check_mpc(&settings, model, span)?;
        Ok(settings)
    }

    /// Per-input bounds: a finite value, or `unbounded` (`-inf` for `u_min`, `inf`
    /// for `u_max` and `du_max`) for no bound on that input. NaN and an infinity of
    /// the other sign are errors, not silently "no bound".
    pub(super) fn bounds(
        &self,
        values: Option<Vec<f64>>,
        key: &str,
        unbounded: f64,
        inputs: usize,
        span: &Option<std::ops::Range<usize>>,
    ) -> Result<Vec<Option<f64>>, ScenarioError> {
        let Some(values) = values else {
            return Ok(vec![None; inputs]);
        };
        values
            .into_iter()
            .enumerate()
            .map(|(j, x)| {
                if x.is_finite() {
                    Ok(Some(x))
                } else if x.is_infinite() && (x > 0.0) == (unbounded > 0.0) {
                    Ok(None)
                } else {
                    Err(self.invalid(
                        format!("mpc.{key}"),
                        span.clone(),
                        format!(
                            "entry {} is {x}: expected a finite bound, or {unbounded} for none",
                            j + 1
                        ),
                    ))
                }
            })
            .collect()
    }

    pub(super) fn check_mpc(
        &self,
        settings: &MpcSettings,
        model: &ModelSpec,
        span: Option<std::ops::Range<usize>>,
    ) -> Result<(), ScenarioError> {
        settings
            .validate(&model.matrix.discretize())
            .map_err(|err| {
                let key = err
                    .field()
                    .map_or_else(|| "mpc".to_owned(), |f| format!("mpc.{f}"));
                self.invalid(key, span, err.to_string())
            })
    }
}
