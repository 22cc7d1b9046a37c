//! Validation of the raw tables into the settings of the scenario: every error
//! names the key.

use mpc::MpcSettings;
use plant::{Channel, Mismatch, NoiseModel, PlantError, TransferMatrix};
use signal::Arma;
use toml::Spanned;

use crate::error::ScenarioError;

use super::channels::{CurveTable, FileReader};
use super::raw::{RawAnalysis, RawData, RawFile, RawMpc, RawNoise, RawSimulation};
use super::spans::Context;
use super::{
    AnalysisSettings, DataSettings, MAX_SIMULATED_SAMPLES, ModelSpec, SimulationSettings,
    check_scenario_name,
};

impl Context<'_> {
    pub(super) fn model_spec(
        &self,
        raw: &RawFile,
        read: Option<FileReader<'_>>,
    ) -> Result<(ModelSpec, Option<CurveTable>), ScenarioError> {
        let m = &raw.model;
        let (matrix, curves) = self.transfer_matrix(raw, read)?;
        let inputs = self.names(&m.inputs, "model.inputs", matrix.inputs(), "columns")?;
        let outputs = self.names(&m.outputs, "model.outputs", matrix.outputs(), "rows")?;
        if let Some(dup) = inputs.iter().find(|name| outputs.contains(name)) {
            return Err(self.invalid(
                "model.outputs",
                Some(m.outputs.span()),
                format!(
                    "`{dup}` names both an input and an output; every signal needs its own column"
                ),
            ));
        }
        let generated = std::iter::once("t".to_owned())
            .chain(outputs.iter().flat_map(|y| {
                [
                    format!("r_{y}"),
                    format!("v_{y}"),
                    format!("ds_{y}"),
                    format!("load_{y}"),
                ]
            }))
            .chain(inputs.iter().map(|u| format!("dither_{u}")));
        for column in generated {
            if inputs.contains(&column) || outputs.contains(&column) {
                return Err(self.invalid(
                    "model",
                    Some(m.inputs.span()),
                    format!(
                        "signal name `{column}` is also a column the data CSV generates \
                         (t, r_<output>, v_<output>, ds_<output>, load_<output>, dither_<input>); rename the signal"
                    ),
                ));
            }
        }
        let noise = match &raw.noise {
            None => None,
            Some(noise) => Some(self.noise(noise, matrix.outputs(), "noise")?),
        };
        let analysis = self.analysis(raw.analysis.as_ref())?;
        let data = self.data(raw.data.as_ref(), &inputs, &outputs)?;
        if let Some(name) = &raw.name {
            check_scenario_name(name).map_err(|message| self.invalid("name", None, message))?;
        }
        let name = raw.name.clone().unwrap_or_else(|| {
            let file = self
                .source_name
                .rsplit('/')
                .next()
                .unwrap_or(self.source_name);
            file.strip_suffix(".toml").unwrap_or(file).to_owned()
        });
        Ok((
            ModelSpec {
                name,
                matrix,
                input_names: inputs,
                output_names: outputs,
                noise,
                analysis,
                data,
            },
            curves,
        ))
    }

    /// `[data]`: finite bad values, positive times, tags of the model.
    pub(super) fn data(
        &self,
        raw: Option<&Spanned<RawData>>,
        inputs: &[String],
        outputs: &[String],
    ) -> Result<DataSettings, ScenarioError> {
        let mut settings = DataSettings::default();
        let Some(raw) = raw else { return Ok(settings) };
        let span = Some(raw.span());
        let r = raw.get_ref();
        let bad = |key: String, message: String| self.invalid(key, span.clone(), message);
        for v in &r.bad_values {
            if !v.is_finite() {
                return Err(bad(
                    "data.bad_values".to_owned(),
                    format!("{v}: expected finite numbers"),
                ));
            }
        }
        settings.bad_values = r.bad_values.clone();
        let time = |key: &str, v: f64, zero: bool| {
            if v.is_finite() && (v > 0.0 || (zero && v == 0.0)) {
                Ok(v)
            } else {
                Err(bad(
                    key.to_owned(),
                    format!(
                        "{v}: expected a finite time {} (model time units)",
                        if zero { "≥ 0" } else { "> 0" }
                    ),
                ))
            }
        };
        if let Some(v) = r.spike_threshold {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(
                    "data.spike_threshold".to_owned(),
                    format!("{v}: expected a number > 0 (robust σ), or 0 to turn the test off"),
                ));
            }
            settings.spike_threshold = (v > 0.0).then_some(v);
        }
        if let Some(v) = r.spike_max_time {
            settings.spike_max_time = Some(time("data.spike_max_time", v, false)?);
        }
        if let Some(v) = r.flatline_time {
            settings.flatline_time = Some(time("data.flatline_time", v, true)?);
        }
        if let Some(v) = r.max_screened_share {
            if !(0.0..=1.0).contains(&v) {
                return Err(bad(
                    "data.max_screened_share".to_owned(),
                    format!("{v}: expected a share between 0 and 1"),
                ));
            }
            settings.max_screened_share = v;
        }
        let tag = |table: &str, name: &str| {
            if inputs.iter().chain(outputs).any(|t| t == name) {
                Ok(())
            } else {
                Err(bad(
                    format!("data.{table}.{name}"),
                    format!(
                        "`{name}` is not a tag of the model; expected one of: {}",
                        inputs
                            .iter()
                            .chain(outputs)
                            .cloned()
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ))
            }
        };
        for (name, &v) in &r.flatline {
            tag("flatline", name)?;
            settings.flatline.push((
                name.clone(),
                time(&format!("data.flatline.{name}"), v, true)?,
            ));
        }
        for (name, &v) in &r.hold {
            tag("hold", name)?;
            settings
                .hold
                .push((name.clone(), time(&format!("data.hold.{name}"), v, false)?));
        }
        Ok(settings)
    }

    pub(super) fn plant_error(&self, raw: &RawFile, err: PlantError) -> ScenarioError {
        let m = &raw.model;
        let span_of = |matrix: &Option<Spanned<Vec<Vec<f64>>>>| {
            matrix
                .as_ref()
                .map_or_else(|| m.outputs.span(), Spanned::span)
        };
        let (key, span) = match &err {
            PlantError::InvalidSampleTime { .. } => ("sample_time", raw.sample_time.span()),
            PlantError::InvalidChannel { field, .. }
            | PlantError::RaggedMatrix { field, .. }
            | PlantError::ShapeMismatch { field, .. }
            | PlantError::EmptyMatrix { field } => match *field {
                "time_constant" => ("model.tau", span_of(&m.tau)),
                "dead_time" => ("model.delay", span_of(&m.delay)),
                _ => ("model.gain", span_of(&m.gain)),
            },
            _ => ("model", span_of(&m.gain)),
        };
        let message = match &err {
            PlantError::InvalidChannel {
                channel,
                value,
                expected,
                ..
            } => {
                format!("{channel} is {value}: expected {expected}")
            }
            other => other.to_string(),
        };
        self.invalid(key, Some(span), message)
    }

    pub(super) fn names(
        &self,
        names: &Spanned<Vec<String>>,
        key: &str,
        expected: usize,
        what: &str,
    ) -> Result<Vec<String>, ScenarioError> {
        let list = names.get_ref();
        if list.len() != expected {
            return Err(self.invalid(
                key,
                Some(names.span()),
                format!(
                    "{} names for a model with {expected} {what} (model.gain is {expected} {what} wide)",
                    list.len()
                ),
            ));
        }
        for (index, name) in list.iter().enumerate() {
            let bad = name.trim().is_empty() || name.contains(',') || name.trim() != name;
            if bad {
                return Err(self.invalid(
                    key,
                    Some(names.span()),
                    format!(
                        "name {} `{name}` must be non-empty, without commas or surrounding spaces",
                        index + 1
                    ),
                ));
            }
            if list[..index].contains(name) {
                return Err(self.invalid(
                    key,
                    Some(names.span()),
                    format!("`{name}` appears twice"),
                ));
            }
        }
        Ok(list.clone())
    }

    pub(super) fn noise(
        &self,
        noise: &Spanned<RawNoise>,
        outputs: usize,
        table: &str,
    ) -> Result<NoiseModel, ScenarioError> {
        let span = Some(noise.span());
        let raw = noise.get_ref();
        let ma = raw.ma.clone().unwrap_or_else(|| vec![Vec::new(); outputs]);
        for (key, len) in [
            (format!("{table}.ar"), raw.ar.len()),
            (format!("{table}.ma"), ma.len()),
            (format!("{table}.variance"), raw.variance.len()),
        ] {
            if len != outputs {
                return Err(self.invalid(
                    key,
                    span.clone(),
                    format!("{len} entries for a model with {outputs} outputs (one per output)"),
                ));
            }
        }
        let mut filters = Vec::with_capacity(outputs);
        for (i, (ar, ma)) in raw.ar.iter().zip(&ma).enumerate() {
            let filter = Arma::new(ar.clone(), ma.clone()).map_err(|err| {
                self.invalid(
                    format!("{table} (output {})", i + 1),
                    span.clone(),
                    err.to_string(),
                )
            })?;
            filter.check_invertible().map_err(|err| {
                self.invalid(
                    format!("{table}.ma (output {})", i + 1),
                    span.clone(),
                    err.to_string(),
                )
            })?;
            filters.push(filter);
        }
        NoiseModel::new(filters, raw.variance.clone()).map_err(|err| {
            let key = match err {
                PlantError::InvalidVariance { .. } => format!("{table}.variance"),
                _ => format!("{table}.ar"),
            };
            self.invalid(key, span, err.to_string())
        })
    }

    pub(super) fn mismatches(
        &self,
        raw: &RawFile,
        model: &TransferMatrix,
    ) -> Result<Vec<Mismatch>, ScenarioError> {
        let mut changes = Vec::with_capacity(raw.mismatch.len());
        for (index, entry) in raw.mismatch.iter().enumerate() {
            let key = format!("mismatch[{}]", index + 1);
            let span = Some(entry.span());
            let m = entry.get_ref();
            let position = |value: i64, field: &str, count: usize| {
                if value >= 1 && (value as usize) <= count {
                    Ok(value as usize - 1)
                } else {
                    Err(self.invalid(
                        format!("{key}.{field}"),
                        span.clone(),
                        format!("{value} is not a {field} of the model: expected 1 to {count}"),
                    ))
                }
            };
            let change = Mismatch {
                channel: Channel::new(
                    position(m.output, "output", model.outputs())?,
                    position(m.input, "input", model.inputs())?,
                ),
                gain: m.gain,
                time_constant: m.tau,
                dead_time: m.delay,
            };
            model.with_mismatch(&[change]).map_err(|err| {
                let field = match &err {
                    PlantError::InvalidMismatch { field, .. }
                    | PlantError::InvalidChannel { field, .. } => match *field {
                        "time_constant" => "tau",
                        "dead_time" => "delay",
                        other => other,
                    },
                    _ => "gain",
                };
                self.invalid(format!("{key}.{field}"), span.clone(), err.to_string())
            })?;
            if changes
                .iter()
                .any(|c: &Mismatch| c.channel == change.channel)
            {
                return Err(self.invalid(
                    key,
                    span,
                    format!(
                        "{} already has a mismatch entry; give each channel one entry",
                        change.channel
                    ),
                ));
            }
            changes.push(change);
        }
        Ok(changes)
    }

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

    pub(super) fn simulation(
        &self,
        raw: Option<&Spanned<RawSimulation>>,
    ) -> Result<SimulationSettings, ScenarioError> {
        let mut settings = SimulationSettings::default();
        let Some(raw) = raw else { return Ok(settings) };
        let span = Some(raw.span());
        let r = raw.get_ref();
        let non_negative = |value: i64, key: &str| {
            usize::try_from(value).map_err(|_| {
                self.invalid(
                    format!("simulation.{key}"),
                    span.clone(),
                    format!("{value}: expected a whole number ≥ 0"),
                )
            })
        };
        if let Some(v) = r.samples {
            settings.samples = non_negative(v, "samples")?;
        }
        if let Some(v) = r.burn_in {
            settings.burn_in = non_negative(v, "burn_in")?;
        }
        if let Some(v) = r.seed {
            settings.seed = non_negative(v, "seed")? as u64;
        }
        if settings.samples == 0 {
            return Err(self.invalid(
                "simulation.samples",
                span,
                "0: expected at least one analysed sample",
            ));
        }
        if settings.samples.saturating_add(settings.burn_in) > MAX_SIMULATED_SAMPLES {
            return Err(self.invalid(
                "simulation.samples",
                span,
                format!(
                    "samples + burn_in must be at most {MAX_SIMULATED_SAMPLES} \
                     (`mpm run` keeps every sample in memory)"
                ),
            ));
        }
        Ok(settings)
    }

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
