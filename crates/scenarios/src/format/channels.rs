//! The model's channels: the FOPDT matrices `gain`, `tau`, `delay` (every existing
//! file), overridden channel by channel by `[[model.channel]]` tables of any kind,
//! and step-response curves from a CSV named by `model.step_response_file` (read
//! by the caller: this crate does no IO).

use plant::{
    Channel, ChannelModel, Fopdt, Integrating, PlantError, Sopdt, StepResponse, TransferMatrix,
};
use toml::Spanned;

use crate::error::ScenarioError;

use super::curves::CurveTable;
use super::raw::{RawChannel, RawFile};
use super::spans::Context;

/// What reads a file a model names (`model.step_response_file`): its path as
/// written, to the text or a message why not. `mpm` reads it beside the TOML file.
pub type FileReader<'a> = &'a dyn Fn(&str) -> Result<String, String>;

/// The keys each kind takes (besides `output`, `input`, `kind`).
fn kind_keys(kind: &str) -> Option<&'static [&'static str]> {
    Some(match kind {
        "fopdt" => &["gain", "tau", "delay"],
        "sopdt" => &["gain", "tau", "tau2", "damping", "lead", "delay"],
        "integrating" => &["slope", "tau", "delay"],
        "step_response" => &["coefficients", "column", "ramps"],
        "none" => &[],
        _ => return None,
    })
}

/// The key of a `plant` field in a channel table.
fn channel_key(field: &str) -> &str {
    match field {
        "time_constant" => "tau",
        "dead_time" => "delay",
        other => other,
    }
}

impl Context<'_> {
    /// The transfer matrix of `[model]`: the FOPDT matrices with every
    /// `[[model.channel]]` and every curve of the step-response file in its place;
    /// and the file's curves (for `[[plant_channel]]`).
    pub(super) fn transfer_matrix(
        &self,
        raw: &RawFile,
        read: Option<FileReader<'_>>,
    ) -> Result<(TransferMatrix, Option<CurveTable>), ScenarioError> {
        let m = &raw.model;
        let ts = *raw.sample_time.get_ref();
        let (outputs, inputs) = (m.outputs.get_ref().len(), m.inputs.get_ref().len());
        let table = match &m.step_response_file {
            None => None,
            Some(file) => Some(self.curve_table(file, read)?),
        };
        let mut overrides: Vec<(Channel, ChannelModel, String, std::ops::Range<usize>)> =
            Vec::new();
        // Curves of the file named like a channel (G21, or `output/input` by tag).
        if let Some(table) = &table {
            for (index, name) in table.names.iter().enumerate() {
                let Some(channel) = self.channel_named(name, raw) else {
                    continue;
                };
                let curve = StepResponse {
                    coefficients: table.columns[index].clone(),
                    ramps: false,
                };
                let file = m.step_response_file.as_ref().expect("a table has a file");
                overrides.push((
                    channel,
                    curve.into(),
                    format!("model.step_response_file ({name})"),
                    file.span(),
                ));
            }
        }
        for (index, entry) in m.channel.iter().enumerate() {
            let key = format!("model.channel[{}]", index + 1);
            let (channel, model) = self.channel_entry(entry, &key, raw, table.as_ref())?;
            if overrides
                .iter()
                .any(|(c, _, k, _)| *c == channel && k.starts_with("model.channel"))
            {
                return Err(self.invalid(
                    key,
                    Some(entry.span()),
                    format!("{channel} already has a [[model.channel]]; give each channel one"),
                ));
            }
            overrides.retain(|(c, ..)| *c != channel);
            overrides.push((channel, model, key, entry.span()));
        }

        // The matrices, with the overridden entries neutral (they are not read).
        let matrices = [&m.gain, &m.tau, &m.delay];
        let mut base = match matrices {
            [Some(gain), Some(tau), Some(delay)] => {
                let neutral = |matrix: &Spanned<Vec<Vec<f64>>>, value: f64| {
                    let mut copy = matrix.get_ref().clone();
                    for (channel, ..) in &overrides {
                        if let Some(entry) = copy
                            .get_mut(channel.output)
                            .and_then(|row| row.get_mut(channel.input))
                        {
                            *entry = value;
                        }
                    }
                    copy
                };
                TransferMatrix::from_parameters(
                    &neutral(gain, 0.0),
                    &neutral(tau, 1.0),
                    &neutral(delay, 0.0),
                    ts,
                )
                .map_err(|err| self.plant_error(raw, err))?
            }
            [None, None, None] => {
                let mut rows = vec![vec![None; inputs]; outputs];
                for (channel, ..) in &overrides {
                    rows[channel.output][channel.input] = Some(());
                }
                if let Some((i, j)) = (0..outputs)
                    .flat_map(|i| (0..inputs).map(move |j| (i, j)))
                    .find(|&(i, j)| rows[i][j].is_none())
                {
                    return Err(self.invalid(
                        "model.channel",
                        Some(m.outputs.span()),
                        format!(
                            "{} has no entry: without model.gain, model.tau and model.delay every \
                             channel needs a [[model.channel]] (kind = \"none\" for a blank one) \
                             or a column of model.step_response_file",
                            Channel::new(i, j)
                        ),
                    ));
                }
                TransferMatrix::new(vec![vec![Fopdt::ABSENT; inputs]; outputs], ts)
                    .map_err(|err| self.plant_error(raw, err))?
            }
            _ => {
                let missing = ["gain", "tau", "delay"]
                    .iter()
                    .zip(matrices)
                    .find(|(_, m)| m.is_none())
                    .map(|(k, _)| *k)
                    .unwrap_or("gain");
                return Err(self.invalid(
                    format!("model.{missing}"),
                    Some(m.outputs.span()),
                    "missing: give all three FOPDT matrices (gain, tau, delay) or none (every \
                     channel a [[model.channel]])",
                ));
            }
        };
        if base.outputs() != outputs || base.inputs() != inputs {
            // The names' checks say which list is off.
            return Ok((base, table));
        }
        for (channel, model, key, span) in overrides {
            base = base.with_channel(channel, model).map_err(|err| {
                let field = match &err {
                    PlantError::InvalidChannel { field, .. } => channel_key(field).to_owned(),
                    _ => "kind".to_owned(),
                };
                let key = if key.starts_with("model.channel") {
                    format!("{key}.{field}")
                } else {
                    key
                };
                self.invalid(key, Some(span), err.to_string())
            })?;
        }
        Ok((base, table))
    }

    /// `[[plant_channel]]`: channels of the plant given whole (a channel the model
    /// leaves blank but the process has, or one of another kind), in the model's keys.
    pub(super) fn plant_channels(
        &self,
        raw: &RawFile,
        model: &TransferMatrix,
        table: Option<&CurveTable>,
    ) -> Result<Vec<(Channel, ChannelModel)>, ScenarioError> {
        let mut channels: Vec<(Channel, ChannelModel)> = Vec::new();
        for (index, entry) in raw.plant_channel.iter().enumerate() {
            let key = format!("plant_channel[{}]", index + 1);
            let (channel, plant) = self.channel_entry(entry, &key, raw, table)?;
            if channels.iter().any(|(c, _)| *c == channel) {
                return Err(self.invalid(
                    key,
                    Some(entry.span()),
                    format!("{channel} already has a [[plant_channel]]; give each channel one"),
                ));
            }
            if raw.mismatch.iter().any(|m| {
                let m = m.get_ref();
                m.output == channel.output as i64 + 1 && m.input == channel.input as i64 + 1
            }) {
                return Err(self.invalid(
                    key,
                    Some(entry.span()),
                    format!(
                        "{channel} also has a [[mismatch]]: give the plant's channel whole here,                          or change the model's by factors there, not both"
                    ),
                ));
            }
            model
                .with_channel(channel, plant.clone())
                .map_err(|err| self.invalid(key.clone(), Some(entry.span()), err.to_string()))?;
            channels.push((channel, plant));
        }
        Ok(channels)
    }

    /// The channel a curve column's name means: `G<out><in>` as channels display, or
    /// `<output name>/<input name>`.
    fn channel_named(&self, name: &str, raw: &RawFile) -> Option<Channel> {
        let (outputs, inputs) = (raw.model.outputs.get_ref(), raw.model.inputs.get_ref());
        (0..outputs.len())
            .flat_map(|i| (0..inputs.len()).map(move |j| Channel::new(i, j)))
            .find(|c| {
                c.to_string() == name
                    || format!("{}/{}", outputs[c.output], inputs[c.input]) == name
            })
    }

    /// One channel table: its position and its model, every key checked against
    /// its kind.
    pub(super) fn channel_entry(
        &self,
        entry: &Spanned<RawChannel>,
        key: &str,
        raw: &RawFile,
        table: Option<&CurveTable>,
    ) -> Result<(Channel, ChannelModel), ScenarioError> {
        let span = Some(entry.span());
        let c = entry.get_ref();
        let invalid = |field: &str, message: String| {
            let key = if field.is_empty() {
                key.to_owned()
            } else {
                format!("{key}.{field}")
            };
            self.invalid(key, span.clone(), message)
        };
        let (outputs, inputs) = (
            raw.model.outputs.get_ref().len(),
            raw.model.inputs.get_ref().len(),
        );
        let position = |value: i64, field: &str, count: usize| {
            if value >= 1 && (value as usize) <= count {
                Ok(value as usize - 1)
            } else {
                Err(invalid(
                    field,
                    format!("{value} is not a {field} of the model: expected 1 to {count}"),
                ))
            }
        };
        let channel = Channel::new(
            position(c.output, "output", outputs)?,
            position(c.input, "input", inputs)?,
        );
        let Some(allowed) = kind_keys(&c.kind) else {
            return Err(invalid(
                "kind",
                format!(
                    "`{}`: expected fopdt, sopdt, integrating, step_response or none",
                    c.kind
                ),
            ));
        };
        let present = [
            ("gain", c.gain.is_some()),
            ("tau", c.tau.is_some()),
            ("tau2", c.tau2.is_some()),
            ("damping", c.damping.is_some()),
            ("lead", c.lead.is_some()),
            ("slope", c.slope.is_some()),
            ("delay", c.delay.is_some()),
            ("coefficients", c.coefficients.is_some()),
            ("column", c.column.is_some()),
            ("ramps", c.ramps.is_some()),
        ];
        if let Some((field, _)) = present
            .iter()
            .find(|(field, set)| *set && !allowed.contains(field))
        {
            return Err(invalid(
                field,
                format!(
                    "not a key of a `{}` channel (its keys: {})",
                    c.kind,
                    if allowed.is_empty() {
                        "none".to_owned()
                    } else {
                        allowed.join(", ")
                    }
                ),
            ));
        }
        let required = |value: Option<f64>, field: &str| {
            value.ok_or_else(|| invalid(field, format!("missing: a `{}` channel needs it", c.kind)))
        };
        let delay = c.delay.unwrap_or(0.0);
        let model = match c.kind.as_str() {
            "fopdt" => {
                let gain = required(c.gain, "gain")?;
                ChannelModel::Fopdt(Fopdt {
                    gain,
                    time_constant: if gain == 0.0 {
                        c.tau.unwrap_or(1.0)
                    } else {
                        required(c.tau, "tau")?
                    },
                    dead_time: delay,
                })
            }
            "sopdt" => {
                let gain = required(c.gain, "gain")?;
                let tau = required(c.tau, "tau")?;
                let lead = c.lead.unwrap_or(0.0);
                match (c.tau2, c.damping) {
                    (Some(tau2), None) => {
                        if !(tau > 0.0 && tau2 > 0.0) {
                            return Err(invalid(
                                if tau > 0.0 { "tau2" } else { "tau" },
                                format!("tau = {tau}, tau2 = {tau2}: two lags, both > 0"),
                            ));
                        }
                        ChannelModel::Sopdt(Sopdt::from_lags(gain, [tau, tau2], lead, delay))
                    }
                    (None, Some(damping)) => ChannelModel::Sopdt(Sopdt {
                        gain,
                        time_constant: tau,
                        damping,
                        lead,
                        dead_time: delay,
                    }),
                    _ => {
                        return Err(invalid(
                            "damping",
                            "a `sopdt` channel takes either tau2 (two lags tau, tau2) or damping \
                             (tau and ζ), exactly one"
                                .to_owned(),
                        ));
                    }
                }
            }
            "integrating" => ChannelModel::Integrating(Integrating {
                slope: required(c.slope, "slope")?,
                time_constant: c.tau.unwrap_or(0.0),
                dead_time: delay,
            }),
            "step_response" => {
                let coefficients = match (&c.coefficients, &c.column) {
                    (Some(inline), None) => inline.clone(),
                    (None, column) => {
                        let name = column.clone().unwrap_or_else(|| channel.to_string());
                        let Some(table) = table else {
                            return Err(invalid(
                                "coefficients",
                                "missing: give the curve inline (coefficients = [...]) or name \
                                 a CSV in model.step_response_file"
                                    .to_owned(),
                            ));
                        };
                        let Some(curve) = table.column(&name) else {
                            return Err(invalid(
                                "column",
                                format!("`{name}` is not a column of model.step_response_file"),
                            ));
                        };
                        curve.to_vec()
                    }
                    (Some(_), Some(_)) => {
                        return Err(invalid(
                            "column",
                            "give the curve inline (coefficients) or by column, not both"
                                .to_owned(),
                        ));
                    }
                };
                ChannelModel::StepResponse(StepResponse {
                    coefficients,
                    ramps: c.ramps.unwrap_or(false),
                })
            }
            _ => ChannelModel::None,
        };
        model.validate(channel).map_err(|err| {
            let field = match &err {
                PlantError::InvalidChannel { field, .. } => channel_key(field),
                _ => "kind",
            };
            invalid(field, err.to_string())
        })?;
        Ok((channel, model))
    }
}
