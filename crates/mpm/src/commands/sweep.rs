//! `mpm sweep`: Monte-Carlo rates of every method. The computing is
//! `scenarios::sweep`; here are the flags, the thread pool, the progress bar,
//! Ctrl-C, the files (`rates.json`, `rates.csv`, `counts.json`, the plots) and the
//! merge of shards.

//!
//! Files, arrows one way: this file (the flags, the run) → `merge.rs` (`--merge`)
//! → `emit.rs` (the files and the table) → `counts.rs` (`counts.json`).

mod counts;
mod emit;
mod merge;

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use scenarios::sweep::{self, METHODS, Plan};

use crate::csv_io::create_dir;
use crate::error::BadInput;
use counts::{COUNTS_FORMAT, CountsFile};
use emit::emit_results;

/// The flags of `mpm sweep`, as parsed.
#[derive(clap::Args)]
pub struct SweepArgs {
    /// A sweep family, built-in scenario or scenario TOML file (repeatable;
    /// default: the g21-gain family).
    #[arg(long = "scenario", value_name = "NAME|FILE")]
    pub scenarios: Vec<String>,
    /// Multipliers of every mismatch (gain, τ; plant dead time = magnitude × model
    /// dead time); 1 is the healthy plant. Default 1.0,1.1,1.2,1.3,1.5,2.0.
    #[arg(long, value_delimiter = ',', value_name = "M,...")]
    pub magnitudes: Option<Vec<f64>>,
    /// Analysed samples per run. Default 1000,2000,5000.
    #[arg(long, value_delimiter = ',', value_name = "N,...")]
    pub samples: Option<Vec<usize>>,
    /// Runs per cell.
    #[arg(long, default_value_t = scenarios::sweep::DEFAULT_RUNS)]
    pub runs: usize,
    /// First seed.
    #[arg(long, default_value_t = scenarios::sweep::DEFAULT_SEED)]
    pub seed: u64,
    /// Worker threads (default: one per core). The rates do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Write rates.json, rates.csv, counts.json (for --merge) and the plots here.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the rows of rates.json instead of the markdown table.
    #[arg(long)]
    pub json: bool,
    /// Run only shard K of N (runs split in N consecutive blocks).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Join the shards' output folders into the files of one whole sweep.
    #[arg(long, value_name = "DIR", num_args = 1..)]
    pub merge: Vec<PathBuf>,
}

/// Ctrl-C: the first sets this (running runs finish, the rest are skipped), the
/// second ends the program.
static CANCEL: AtomicBool = AtomicBool::new(false);

fn parse_shard(text: &str) -> Result<sweep::Shard> {
    let bad = || {
        BadInput::new(format!(
            "--shard {text}: expected K/N with 1 ≤ K ≤ N (e.g. --shard 2/4)"
        ))
    };
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let k: usize = k.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    Ok(sweep::Shard::new(sweep::ShardOf { index: k, count: n }).ok_or_else(bad)?)
}

/// A family name, a built-in scenario name or a scenario file.
fn load(spec: &str) -> Result<scenarios::Scenario> {
    match sweep::family(spec) {
        Some(family) => Ok(scenarios::builtin(family.scenario)?),
        None => super::load_scenario(spec, None, None).map_err(|err| {
            let families: Vec<&str> = sweep::FAMILIES.iter().map(|f| f.name).collect();
            err.context(format!(
                "--scenario {spec}: not a sweep family ({}), a built-in scenario or a \
                 scenario file",
                families.join(", ")
            ))
        }),
    }
}

pub fn run(args: SweepArgs) -> Result<()> {
    if !args.merge.is_empty() {
        if !args.scenarios.is_empty()
            || args.magnitudes.is_some()
            || args.samples.is_some()
            || args.shard.is_some()
        {
            return Err(BadInput::new(
                "--merge takes the settings from the shards' counts.json: give only --out and \
                 --json beside it",
            )
            .into());
        }
        return merge::merge(&args.merge, args.out.as_deref(), args.json);
    }
    let specs = if args.scenarios.is_empty() {
        vec![sweep::FAMILIES[0].name.to_owned()]
    } else {
        args.scenarios.clone()
    };
    let scenarios = specs.iter().map(|s| load(s)).collect::<Result<Vec<_>>>()?;
    let magnitudes = args
        .magnitudes
        .clone()
        .unwrap_or_else(|| sweep::DEFAULT_MAGNITUDES.to_vec());
    let samples = args
        .samples
        .clone()
        .unwrap_or_else(|| sweep::DEFAULT_SAMPLES.to_vec());
    let plan = Plan::new(scenarios, &magnitudes, &samples, args.runs, args.seed)?;
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    let runs = match shard {
        Some(shard) => shard.runs(plan.runs),
        None => 0..plan.runs,
    };
    if let Some(dir) = &args.out {
        create_dir(dir)?;
    }
    let pool = {
        let mut builder = rayon::ThreadPoolBuilder::new();
        if let Some(threads) = args.threads {
            if threads == 0 {
                return Err(BadInput::new("--threads 0: expected at least 1").into());
            }
            builder = builder.num_threads(threads);
        }
        builder.build().context("cannot start the thread pool")?
    };
    // A second handler cannot be installed in one process; `mpm` runs one sweep.
    let _ = ctrlc::set_handler(|| {
        if CANCEL.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        eprintln!(
            "\nmpm: stopping: the running runs finish, then what is finished is written \
             (marked partial); Ctrl-C again to quit at once"
        );
    });
    let jobs = (plan.scenarios.len() * runs.len()) as u64;
    let bar = ProgressBar::with_draw_target(Some(jobs), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let progress = || bar.inc(1);
    let tally = pool.install(|| {
        sweep::sweep(
            &plan,
            runs.clone(),
            &sweep::Control {
                cancel: &CANCEL,
                progress: &progress,
            },
        )
    })?;
    bar.finish_and_clear();
    let file = CountsFile {
        format: COUNTS_FORMAT.to_owned(),
        seed: plan.seed,
        runs: plan.runs,
        scenarios: plan.scenarios.iter().map(|s| s.name.clone()).collect(),
        magnitudes: plan.magnitudes.clone(),
        samples: plan.samples.clone(),
        methods: METHODS.iter().map(|m| m.key().to_owned()).collect(),
        shard: shard.map(|s| [s.index(), s.count()]),
        run_range: [runs.start, runs.end],
        partial: tally.partial,
        cells: tally.cells.clone(),
    };
    let wanted = jobs as usize;
    emit_results(&file, &tally, wanted, args.out.as_deref(), args.json)?;
    if tally.partial {
        eprintln!(
            "mpm: interrupted: {} of {wanted} runs finished; the rates above and in the files \
             are of those runs only (marked partial)",
            tally.finished_runs
        );
        std::process::exit(130);
    }
    Ok(())
}
