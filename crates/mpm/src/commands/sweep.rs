//! `mpm sweep`: Monte-Carlo rates of every method. The computing is
//! `scenarios::sweep`; here are the flags, the thread pool, the progress bar,
//! Ctrl-C, the files (`rates.json`, `rates.csv`, `counts.json`, the plots) and the
//! merge of shards.

use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use scenarios::sweep::{self, CellCounts, METHODS, Plan, RATES, Rate, RateRow, Tally};
use serde::{Deserialize, Serialize};

use crate::csv_io::create_dir;
use crate::error::BadInput;
use crate::output::{to_file, to_stdout, write_atomically, write_json};

mod merge;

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
    #[arg(long, default_value_t = 1)]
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

/// Format tag of `counts.json`.
const COUNTS_FORMAT: &str = "mpm-sweep-counts-1";

/// `counts.json`: everything needed to merge shards into the result of one run.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct CountsFile {
    format: String,
    seed: u64,
    runs: usize,
    scenarios: Vec<String>,
    magnitudes: Vec<f64>,
    samples: Vec<usize>,
    /// Method keys, the order of every cell's `methods`.
    methods: Vec<String>,
    /// `[K, N]` of `--shard K/N`; `null` for a whole sweep or a merge.
    shard: Option<[usize; 2]>,
    /// The runs this file covers, `[first, end)`.
    run_range: [usize; 2],
    /// Interrupted (Ctrl-C): some runs of the range are missing.
    partial: bool,
    cells: Vec<CellCounts>,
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
    Ok(sweep::Shard::new(k, n).ok_or_else(bad)?)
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
        return merge::merge(&args);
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

/// Writes the files and prints the table (or the JSON rows).
fn emit_results(
    file: &CountsFile,
    tally: &Tally,
    wanted: usize,
    out: Option<&Path>,
    json: bool,
) -> Result<()> {
    let rows = sweep::rows(&file.cells);
    if let Some(dir) = out {
        to_file(&dir.join("rates.json"), |out| write_json(out, &rows))?;
        to_file(&dir.join("rates.csv"), |out| write_rates_csv(out, &rows))?;
        to_file(&dir.join("counts.json"), |out| write_json(out, file))?;
        for (stem, chart) in plots(&file.scenarios, &rows)? {
            write_atomically(&dir.join(format!("{stem}.svg")), chart.svg.as_bytes())?;
            write_atomically(&dir.join(format!("{stem}.png")), &chart.png)?;
        }
    }
    to_stdout(|out| {
        if json {
            write_json(out, &rows)
        } else {
            Ok(write_markdown(out, file, tally, wanted, &rows)?)
        }
    })
}

/// One chart per scenario and rate: `<scenario>-<rate>` (e.g.
/// `wood-berry-g21-gain-exact`).
pub fn plots(scenarios: &[String], rows: &[RateRow]) -> Result<Vec<(String, figures::Chart)>> {
    let mut charts = Vec::new();
    for name in scenarios {
        let mine: Vec<&RateRow> = rows.iter().filter(|r| &r.scenario == name).collect();
        for rate in RATES {
            let chart = figures::sweep_rates(
                name,
                &chart_methods(),
                &chart_points(&mine, rate),
                chart_rate(rate),
            )?;
            charts.push((format!("{name}-{}", rate.key().replace('_', "-")), chart));
        }
    }
    Ok(charts)
}

/// `rate` of each row, as the chart reads it.
fn chart_points<'a>(rows: &[&'a RateRow], rate: Rate) -> Vec<figures::RatePoint<'a>> {
    rows.iter()
        .map(|r| figures::RatePoint {
            method: &r.method,
            magnitude: r.magnitude,
            samples: r.samples,
            runs: r.runs,
            rate: rate.of(r),
        })
        .collect()
}

fn chart_rate(rate: Rate) -> figures::RateName<'static> {
    figures::RateName {
        key: rate.key(),
        label: rate.label(),
    }
}

/// The sweep's methods as the chart draws them, in [`METHODS`] order.
fn chart_methods() -> Vec<figures::RateMethod<'static>> {
    METHODS
        .iter()
        .map(|m| figures::RateMethod {
            key: m.key(),
            label: m.label(),
        })
        .collect()
}

fn write_rates_csv(out: &mut dyn Write, rows: &[RateRow]) -> Result<()> {
    let mut writer = csv::Writer::from_writer(out);
    for row in rows {
        // An IO error inside the csv error becomes the io::Error it wraps.
        writer.serialize(row).map_err(io::Error::from)?;
    }
    writer.flush()?;
    Ok(())
}

/// `0.93 [0.86, 0.97]`, or `-` without runs.
fn cell(rate: [Option<f64>; 3]) -> String {
    match rate {
        [Some(r), Some(lo), Some(hi)] => format!("{r:.2} [{lo:.2}, {hi:.2}]"),
        _ => "-".to_owned(),
    }
}

/// The markdown table of every row.
fn write_markdown_table(out: &mut dyn Write, rows: &[RateRow]) -> io::Result<()> {
    out.write_all(
        b"| scenario | magnitude | N | method | runs | detected | exact | false channel | ambiguous \
          | confidently false |\n\
          |---|---:|---:|---|---:|---|---|---|---|---|\n",
    )?;
    for row in rows {
        let label = sweep::Method::from_key(&row.method).map_or(row.method.as_str(), |m| m.label());
        writeln!(
            out,
            "| {} | {} | {} | {label} | {} | {} | {} | {} | {} | {} |",
            row.scenario,
            row.magnitude,
            row.samples,
            row.runs,
            cell(sweep::Rate::Detected.of(row)),
            cell(sweep::Rate::Exact.of(row)),
            cell(sweep::Rate::FalseChannel.of(row)),
            cell(sweep::Rate::Ambiguous.of(row)),
            cell(sweep::Rate::ConfidentFalse.of(row)),
        )?;
    }
    Ok(())
}

/// What `mpm sweep` prints: the run range and seeds, notes, the table.
fn write_markdown(
    out: &mut dyn Write,
    file: &CountsFile,
    tally: &Tally,
    wanted: usize,
    rows: &[RateRow],
) -> io::Result<()> {
    let [first, end] = file.run_range;
    writeln!(
        out,
        "mpm sweep: runs {first}..{end} of {} per cell{}, seed {} (run r: data seed {} + 2r, \
         baseline + 1); rates with Wilson 95 % intervals",
        file.runs,
        file.shard
            .map_or_else(String::new, |[k, n]| format!(" (shard {k}/{n})")),
        file.seed,
        file.seed
    )?;
    if file.partial {
        writeln!(
            out,
            "PARTIAL: interrupted, {} of {wanted} runs finished",
            tally.finished_runs
        )?;
    }
    for c in &file.cells {
        if c.diverged > 0 {
            writeln!(
                out,
                "note: {} at magnitude {}: the closed loop diverged in {} of {} runs (not in \
                 the rates)",
                c.scenario, c.magnitude, c.diverged, c.finished
            )?;
        }
    }
    writeln!(out)?;
    write_markdown_table(out, rows)
}
