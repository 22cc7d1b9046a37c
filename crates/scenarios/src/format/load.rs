//! Reading a scenario or model file: TOML parsed with positions
//! (`spans.rs`), each table validated (`validate.rs`, `signals.rs`,
//! `channels.rs`) and the settings assembled; the scenario's length checked
//! against its onsets and windows.

use toml::Spanned;

use crate::error::ScenarioError;

use super::raw::RawFile;
use super::spans::Context;
use super::{FileReader, ModelSpec, Scenario, signals};

impl Scenario {
    /// Parses and validates a scenario file. `source_name` (a path or built-in
    /// name) prefixes every error message.
    pub fn from_toml(text: &str, source_name: &str) -> Result<Self, ScenarioError> {
        Self::from_toml_reading(text, source_name, None)
    }

    /// [`Scenario::from_toml`] for a file that may name other files
    /// (`model.step_response_file`): `read` gets the name as written and returns
    /// the text (the caller does the IO and resolves the path).
    pub fn from_toml_with_files(
        text: &str,
        source_name: &str,
        read: FileReader<'_>,
    ) -> Result<Self, ScenarioError> {
        Self::from_toml_reading(text, source_name, Some(read))
    }

    fn from_toml_reading(
        text: &str,
        source_name: &str,
        read: Option<FileReader<'_>>,
    ) -> Result<Self, ScenarioError> {
        let ctx = Context { text, source_name };
        let raw: RawFile = ctx.parse()?;
        let (model, curves) = ctx.model_spec(&raw, read)?;
        let Some(noise) = model.noise.clone() else {
            return Err(ctx.invalid(
                "noise",
                None,
                "missing table [noise]: a simulation needs a noise model (ar, ma, variance)",
            ));
        };
        let plant_channels = ctx.plant_channels(&raw, &model.matrix, curves.as_ref())?;
        let mismatches = ctx.mismatches(&raw, &model.matrix)?;
        let mismatch_onsets = ctx.mismatch_onsets(&raw)?;
        let plant_noise = ctx.plant_noise(&raw, model.matrix.outputs())?;
        let excitation = ctx.excitation(&raw, &model.matrix)?;
        let mpc = ctx.mpc(raw.mpc.as_ref(), &model)?;
        let simulation = ctx.simulation(raw.simulation.as_ref())?;
        let scenario = Self {
            name: model.name.clone(),
            description: raw.description.clone().unwrap_or_default(),
            model,
            mismatches,
            plant_channels,
            mismatch_onsets,
            noise,
            plant_noise,
            excitation,
            mpc,
            simulation,
            paper: None,
        };
        scenario.check_length().map_err(|message| {
            let key = match scenario.latest_onset() {
                Some((index, _)) => signals::onset_key(index),
                None => "simulation.samples".to_owned(),
            };
            let span = match scenario.latest_onset() {
                Some((index, _)) => Some(raw.mismatch[index].span()),
                None => raw.simulation.as_ref().map(Spanned::span),
            };
            ctx.invalid(key, span, message)
        })?;
        Ok(scenario)
    }
}

impl ModelSpec {
    /// Parses a model file for `mpm diagnose`: `sample_time`, `[model]`, optional
    /// `[noise]` and `[analysis]`. A whole scenario file is accepted too; its
    /// `[[mismatch]]`, `[mpc]`, `[simulation]`, `[plant_noise]` and known-signal
    /// tables are checked and ignored.
    pub fn from_toml(text: &str, source_name: &str) -> Result<Self, ScenarioError> {
        Self::from_toml_reading(text, source_name, None)
    }

    /// [`ModelSpec::from_toml`] for a file that may name other files
    /// (`model.step_response_file`); see [`Scenario::from_toml_with_files`].
    pub fn from_toml_with_files(
        text: &str,
        source_name: &str,
        read: FileReader<'_>,
    ) -> Result<Self, ScenarioError> {
        Self::from_toml_reading(text, source_name, Some(read))
    }

    fn from_toml_reading(
        text: &str,
        source_name: &str,
        read: Option<FileReader<'_>>,
    ) -> Result<Self, ScenarioError> {
        let ctx = Context { text, source_name };
        let raw: RawFile = ctx.parse()?;
        let (model, curves) = ctx.model_spec(&raw, read)?;
        ctx.plant_channels(&raw, &model.matrix, curves.as_ref())?;
        ctx.mismatches(&raw, &model.matrix)?;
        ctx.mismatch_onsets(&raw)?;
        ctx.plant_noise(&raw, model.matrix.outputs())?;
        ctx.excitation(&raw, &model.matrix)?;
        // Controller settings matter only to simulations: checked when present, and
        // never defaulted here (a model with long dead times needs no horizon).
        if raw.mpc.is_some() {
            ctx.mpc(raw.mpc.as_ref(), &model)?;
        }
        ctx.simulation(raw.simulation.as_ref())?;
        Ok(model)
    }
}
