//! `mpm simulate`: one scenario's closed loop as the data CSV.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Result;
use scenarios::Sample;

use super::load_scenario;
use crate::csv_io::{sample_values, write_run_header, write_run_row};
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

/// Streams the run: each sample is written as a CSV row as soon as it is
/// simulated, so the memory does not grow with `--samples`. A run that diverges
/// midway leaves no file (the temporary file is removed); on standard output the
/// rows before the divergence have been written when the error is reported.
pub fn run(args: &SimulateArgs) -> Result<()> {
    let scenario = load_scenario(&args.scenario, args.seed, args.samples)?;
    let sample_time = scenario.model.matrix.sample_time();
    let write = |out: &mut dyn Write| -> Result<()> {
        write_run_header(out, &scenario.model)?;
        let row = |sample: &Sample<'_>| -> Result<()> {
            Ok(write_run_row(
                out,
                sample.k as f64 * sample_time,
                sample_values(sample),
            )?)
        };
        if args.baseline {
            scenario.simulate_baseline_each(row)?;
        } else {
            scenario.simulate_data_each(row)?;
        }
        Ok(())
    };
    if args.out.as_os_str() == "-" {
        to_stdout(write)?;
    } else {
        to_file(&args.out, write)?;
    }
    eprintln!(
        "mpm: wrote {} ({} samples: {} burn-in + {} after it; diagnose with --skip {})",
        args.out.display(),
        scenario.total_samples(),
        scenario.simulation.burn_in,
        scenario.simulation.samples,
        scenario.window_start()
    );
    Ok(())
}
