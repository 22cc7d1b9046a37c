//! `mpm run`: simulate scenarios, diagnose them by every method, print the report.

use std::path::PathBuf;

use anyhow::Result;
use scenarios::{PAPER_CASES, Report};

use super::load_scenario;
use crate::csv_io::write_run;
use crate::error::BadInput;
use crate::out_dir::OutDir;
use crate::output::{to_stdout, write_json};
use crate::{charts, progress, text};

/// The flags of `mpm run`.
#[derive(clap::Args)]
pub struct RunArgs {
    /// Built-in scenario names or scenario TOML files.
    pub scenarios: Vec<String>,
    /// Noise seed (the baseline uses seed + 1).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Analysed samples (after burn-in).
    #[arg(long)]
    pub samples: Option<usize>,
    /// Print the JSON report (an array for several scenarios) instead of text.
    #[arg(long)]
    pub json: bool,
    /// Also write each scenario's data CSV, baseline CSV, JSON report and charts
    /// (SVG and PNG per pair, named `<scenario>-G21-y2-u1-variance.svg`, …) here,
    /// and `<scenario>-model-corrected.toml` when a located channel was estimated
    /// (the scenario file with its `[model]` channels replaced by the estimates).
    /// The files are listed in DIR/mpm-manifest.txt; an earlier run's files of
    /// that list not written again are removed, no other file.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Samples to drop before the diagnosed window (data and baseline). Default:
    /// the burn-in, or the latest mismatch onset `at` when that is later.
    #[arg(long)]
    pub skip: Option<usize>,
    /// Also write every order's coefficients of every model (AR, ARX full,
    /// paper-1, paper-2) into the JSON report (`granger[].coefficients`); without
    /// it a pair keeps the test order's AR part (`ar_coefficients_test`).
    #[arg(long)]
    pub coefficients: bool,
}

pub fn run(args: &RunArgs) -> Result<()> {
    let paper_table = args.scenarios.is_empty();
    let names: Vec<String> = if paper_table {
        PAPER_CASES.iter().map(|s| (*s).to_owned()).collect()
    } else {
        args.scenarios.clone()
    };
    let scenarios = names
        .iter()
        .map(|n| {
            let mut scenario = load_scenario(n, args.seed, args.samples)?;
            scenario.model.analysis.granger.coefficients |= args.coefficients;
            if let Some(skip) = args.skip {
                scenario.simulation.skip = Some(skip);
                scenario.check_length().map_err(|message| {
                    BadInput::new(format!("{}: --skip {skip}: {message}", scenario.name))
                })?;
            }
            Ok(scenario)
        })
        .collect::<Result<Vec<_>>>()?;
    let mut out_dir = args.out.as_deref().map(OutDir::open).transpose()?;
    let progress = progress::Progress::new(scenarios.len() as u64 * 3);
    let outcomes = progress::run_all(&scenarios, &progress)?;
    progress.finish();

    if let Some(dir) = &mut out_dir {
        for ((scenario, outcome), spec) in scenarios.iter().zip(&outcomes).zip(&names) {
            let name = &scenario.name;
            dir.write(&format!("{name}.csv"), |out| {
                Ok(write_run(out, &scenario.model, &outcome.data)?)
            })?;
            dir.write(&format!("{name}-baseline.csv"), |out| {
                Ok(write_run(out, &scenario.model, &outcome.baseline)?)
            })?;
            dir.write(&format!("{name}.json"), |out| {
                write_json(out, &scenarios::report_json(&outcome.report))
            })?;
            charts::write_charts(dir, Some(name), &scenario.model, &outcome.report)?;
            crate::corrected::write_corrected(
                dir,
                &format!("{name}-model-corrected.toml"),
                &crate::corrected::scenario_text(spec)?,
                spec,
                &outcome.report,
            )?;
        }
        dir.remove_earlier(&[])?;
    }
    if let Some(dir) = out_dir {
        dir.finish()?;
    }
    let reports: Vec<&Report> = outcomes.iter().map(|o| &o.report).collect();
    to_stdout(|out| {
        if args.json {
            return match reports.as_slice() {
                [one] => write_json(out, &scenarios::report_json(one)),
                all => write_json(
                    out,
                    &all.iter()
                        .map(|r| scenarios::report_json(r))
                        .collect::<Vec<_>>(),
                ),
            };
        }
        for (scenario, report) in scenarios.iter().zip(&reports) {
            text::scenario_report(out, scenario, report)?;
        }
        Ok(text::summary_table(out, &scenarios, &reports)?)
    })
}
