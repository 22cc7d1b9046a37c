//! `model-corrected.toml` beside the reports of `--out`: the model (or scenario)
//! file as the user wrote it, with the estimated channels replaced
//! (`scenarios::corrected_model`, comments and other keys kept).

use std::path::Path;

use anyhow::Result;
use scenarios::Report;

use crate::error::BadInput;
use crate::out_dir::OutDir;

/// Writes the file `name` into `dir` when the report estimated at least one
/// channel; returns whether it did. `text` is the file the model came from,
/// `source_name` its name.
pub fn write_corrected(
    dir: &mut OutDir,
    name: &str,
    text: &str,
    source_name: &str,
    report: &Report,
) -> Result<bool> {
    let Some(estimates) = report.estimates.as_ref().filter(|e| !e.rows.is_empty()) else {
        return Ok(false);
    };
    let corrected = scenarios::corrected_model(text, estimates, source_name)
        .map_err(|err| BadInput::new(err.to_string()))?;
    dir.write(name, |out| Ok(out.write_all(corrected.as_bytes())?))?;
    Ok(true)
}

/// The text a scenario was loaded from: the built-in's, or the file's.
pub fn scenario_text(spec: &str) -> Result<String> {
    if spec.ends_with(".toml") || Path::new(spec).is_file() {
        std::fs::read_to_string(spec)
            .map_err(|err| BadInput::new(format!("{spec}: cannot read: {err}")).into())
    } else {
        Ok(scenarios::find_builtin(spec)?.text.to_owned())
    }
}
