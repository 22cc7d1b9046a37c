//! Validation of the raw tables into the settings of the scenario: every error
//! names the key.

use plant::{Channel, Mismatch, NoiseModel, PlantError, TransferMatrix};
use signal::Arma;
use toml::Spanned;

use crate::error::ScenarioError;

use super::channels::FileReader;
use super::curves::CurveTable;
use super::raw::{RawFile, RawNoise, RawSimulation};
use super::spans::Context;
use super::{MAX_SIMULATED_SAMPLES, ModelSpec, SimulationSettings};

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
        let mut data = self.data(raw.data.as_ref(), &inputs, &outputs)?;
        data.tags = self.tags(raw.tags.as_ref(), &inputs, &outputs)?;
        if let Some(gap) = data.max_gap.filter(|&gap| gap < matrix.sample_time()) {
            return Err(self.invalid(
                "data.max_gap",
                raw.data.as_ref().map(Spanned::span),
                format!(
                    "{gap}: expected at least sample_time ({}): a step of one sample is no gap",
                    matrix.sample_time()
                ),
            ));
        }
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
}

/// A scenario name becomes file names under `--out`: letters, digits, `-`, `_`
/// and `.`, not starting with `.`.
fn check_scenario_name(name: &str) -> Result<(), String> {
    let allowed = |c: char| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.');
    if name.is_empty() || name.starts_with('.') || !name.chars().all(allowed) {
        return Err(format!(
            "`{name}`: expected letters, digits, `-`, `_` or `.` (not first), since it names \
             the files `mpm run --out` writes"
        ));
    }
    Ok(())
}
