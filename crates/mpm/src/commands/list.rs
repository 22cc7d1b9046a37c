//! `mpm scenarios`: the built-in scenarios, or one of them as TOML.

use anyhow::Result;
use scenarios::{BUILTINS, Scenario};

use crate::output::emit;

/// The flags of `mpm scenarios`.
#[derive(clap::Args)]
pub struct ScenariosArgs {
    /// Print this built-in scenario's TOML.
    #[arg(long, value_name = "NAME")]
    pub show: Option<String>,
}

pub fn run(args: &ScenariosArgs) -> Result<()> {
    if let Some(name) = &args.show {
        let found = scenarios::find_builtin(name)?;
        emit(found.text)?;
        emit(scenarios::TABLES_HELP)?;
        return Ok(());
    }
    for builtin in BUILTINS {
        let scenario = Scenario::from_toml(builtin.text, builtin.name)?;
        emit(&format!("{:<30} {}\n", builtin.name, scenario.description))?;
    }
    Ok(())
}
