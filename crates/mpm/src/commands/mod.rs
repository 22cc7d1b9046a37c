//! The body of each `mpm` command, one module each; `main.rs` parses the command
//! line and dispatches here.

pub mod diagnose;
pub mod list;
pub mod run;
pub mod simulate;
pub mod sweep;

use std::path::Path;

use anyhow::Result;
use scenarios::Scenario;

use crate::error::BadInput;

/// A built-in name, or a path to a scenario TOML file, with `--seed` and
/// `--samples` applied (`mpm run`, `mpm simulate`, `mpm sweep --scenario FILE`).
pub fn load_scenario(spec: &str, seed: Option<u64>, samples: Option<usize>) -> Result<Scenario> {
    let mut scenario = if spec.ends_with(".toml") || Path::new(spec).is_file() {
        let text = std::fs::read_to_string(spec)
            .map_err(|err| BadInput::new(format!("{spec}: cannot read: {err}")))?;
        Scenario::from_toml_with_files(&text, spec, &|name| {
            crate::csv_io::read_beside(Path::new(spec), name)
        })?
    } else {
        scenarios::builtin(spec)?
    };
    // Messages say `--samples`, the flag.
    scenario
        .set_run(seed, samples)
        .map_err(|message| BadInput::new(format!("--{message}")))?;
    Ok(scenario)
}
