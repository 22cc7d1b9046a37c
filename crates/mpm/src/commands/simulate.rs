//! `mpm simulate`: one scenario's closed loop as the data CSV.

use std::path::PathBuf;

use anyhow::Result;

use super::load_scenario;
use crate::csv_io::write_run;
use crate::output::{to_file, to_stdout};

/// The flags of `mpm simulate`.
#[derive(clap::Args)]
pub struct SimulateArgs {
    /// Built-in scenario name or scenario TOML file.
    pub scenario: String,
    /// Where to write the CSV (`-` for standard output).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Noise seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Analysed samples (after burn-in).
    #[arg(long)]
    pub samples: Option<usize>,
    /// Write the healthy baseline run (seed + 1) instead of the mismatched plant.
    #[arg(long)]
    pub baseline: bool,
}

pub fn run(args: &SimulateArgs) -> Result<()> {
    let scenario = load_scenario(&args.scenario, args.seed, args.samples)?;
    let data = if args.baseline {
        scenario.simulate_baseline()?
    } else {
        scenario.simulate_data()?
    };
    let write = |out: &mut dyn std::io::Write| Ok(write_run(out, &scenario.model, &data)?);
    if args.out.as_os_str() == "-" {
        to_stdout(write)?;
    } else {
        to_file(&args.out, write)?;
    }
    eprintln!(
        "mpm: wrote {} ({} samples: {} burn-in + {} after it; diagnose with --skip {})",
        args.out.display(),
        data.len(),
        scenario.simulation.burn_in,
        scenario.simulation.samples,
        scenario.window_start()
    );
    Ok(())
}
