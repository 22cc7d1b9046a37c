//! `mpm`: find model-plant mismatch in MPC loops from closed-loop data.
//!
//! The command-line program of SPEC §7. All file IO and printing of the project
//! happen here; the library crates compute.

mod charts;
mod csv_io;
mod error;
mod progress;
mod sweep;
mod text;
mod time;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Result;
use clap::{Parser, Subcommand};
use scenarios::{BUILTINS, ModelSpec, PAPER_CASES, Report, Scenario, Window};

use crate::csv_io::{
    ReadOptions, Recorded, create_dir, format_run, read_recorded, read_source, shown,
    write_atomically,
};
use crate::error::{BadInput, exit_code};

#[derive(Parser)]
#[command(
    name = "mpm",
    version,
    about = "Locate model-plant mismatch in MPC loops (Granger causality, assistant noise model, decussation)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate scenarios under MPC, diagnose them by every method, print a report.
    /// With no scenario: the paper's three Wood-Berry cases in one table.
    Run {
        /// Built-in scenario names or scenario TOML files.
        scenarios: Vec<String>,
        /// Noise seed (the baseline uses seed + 1).
        #[arg(long)]
        seed: Option<u64>,
        /// Analysed samples (after burn-in).
        #[arg(long)]
        samples: Option<usize>,
        /// Print the JSON report (an array for several scenarios) instead of text.
        #[arg(long)]
        json: bool,
        /// Also write each scenario's data CSV, baseline CSV, JSON report and charts
        /// (SVG and PNG per pair, named `<scenario>-G21-y2-u1-variance.svg`, …) here.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Samples to drop before the diagnosed window (data and baseline). Default:
        /// the burn-in, or the latest mismatch onset `at` when that is later.
        #[arg(long)]
        skip: Option<usize>,
        /// Also write every order's coefficients of every model (AR, ARX full,
        /// paper-1, paper-2) into the JSON report (`granger[].coefficients`); without
        /// it a pair keeps the test order's AR part (`ar_coefficients_test`).
        #[arg(long)]
        coefficients: bool,
    },
    /// Simulate one scenario and write the closed-loop data CSV.
    Simulate {
        /// Built-in scenario name or scenario TOML file.
        scenario: String,
        /// Where to write the CSV (`-` for standard output).
        #[arg(long, value_name = "FILE")]
        out: PathBuf,
        /// Noise seed.
        #[arg(long)]
        seed: Option<u64>,
        /// Analysed samples (after burn-in).
        #[arg(long)]
        samples: Option<usize>,
        /// Write the healthy baseline run (seed + 1) instead of the mismatched plant.
        #[arg(long)]
        baseline: bool,
    },
    /// Diagnose recorded data against the controller's model.
    Diagnose {
        /// Model file (TOML): sample_time, the model table, optional noise and analysis tables.
        #[arg(long, value_name = "FILE")]
        model: PathBuf,
        /// Closed-loop data CSV with the model's input and output columns (`-` for
        /// standard input).
        #[arg(long, value_name = "FILE")]
        data: PathBuf,
        /// Data from a period when the model was known to be good.
        #[arg(long, value_name = "FILE")]
        baseline: Option<PathBuf>,
        /// Rows to drop at the start of the data (after --from) once ds is computed.
        #[arg(long, default_value_t = 0)]
        skip: usize,
        /// Rows to drop at the start of the baseline (default: --skip).
        #[arg(long, value_name = "ROWS")]
        baseline_skip: Option<usize>,
        /// First time stamp to analyse (a number or an ISO 8601 date-time).
        #[arg(long, value_name = "TIME")]
        from: Option<String>,
        /// Last time stamp to analyse.
        #[arg(long, value_name = "TIME")]
        to: Option<String>,
        /// The time column (default `t`, when present).
        #[arg(long, value_name = "NAME")]
        time_column: Option<String>,
        /// Field delimiter: `,`, `;`, `tab` or any single character (default: `,`, or
        /// `;`/tab when the header shows it).
        #[arg(long, value_name = "CHAR")]
        delimiter: Option<String>,
        /// Print the JSON report instead of text.
        #[arg(long)]
        json: bool,
        /// Also write report.json, report.txt, the ds series (ds.csv,
        /// baseline-ds.csv) and the charts of every pair (variance against order,
        /// coefficients against the noise reference; SVG and PNG, named
        /// `G21-y2-u1-variance.svg`, …) and of the Wald statistics here.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Also write every order's coefficients of every model (AR, ARX full,
        /// paper-1, paper-2) into the JSON report (`granger[].coefficients`); without
        /// it a pair keeps the test order's AR part (`ar_coefficients_test`).
        #[arg(long)]
        coefficients: bool,
        /// A value the historian writes for "no value" (a sentinel such as -9999):
        /// cells equal to it are missing. Repeat for several; adds to the model
        /// file's `[data] bad_values`.
        #[arg(
            long = "bad-value",
            value_name = "NUMBER",
            allow_negative_numbers = true
        )]
        bad_values: Vec<f64>,
    },
    /// Monte-Carlo rates of every method: detected, exact location, false channel and
    /// ambiguous, with Wilson 95 % intervals, per magnitude and data length.
    ///
    /// Families (--scenario NAME): g21-gain, two-mismatch, noise-change (false alarms
    /// only), g11-tau; or any built-in scenario or scenario file. Run r uses data seed
    /// SEED + 2r and baseline seed SEED + 2r + 1, so `mpm run --seed` reproduces it.
    Sweep(sweep::SweepArgs),
    /// List the built-in scenarios, or print one as TOML to copy and edit.
    Scenarios {
        /// Print this built-in scenario's TOML.
        #[arg(long, value_name = "NAME")]
        show: Option<String>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match dispatch(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("mpm: {err:#}");
            if let Some(hint) = error::hint(&err) {
                eprintln!("hint: {hint}");
            }
            ExitCode::from(exit_code(&err) as u8)
        }
    }
}

fn dispatch(command: Command) -> Result<()> {
    match command {
        Command::Run {
            scenarios,
            seed,
            samples,
            json,
            out,
            skip,
            coefficients,
        } => run(
            &scenarios,
            &RunOptions {
                seed,
                samples,
                skip,
                json,
                coefficients,
            },
            out.as_deref(),
        ),
        Command::Simulate {
            scenario,
            out,
            seed,
            samples,
            baseline,
        } => simulate(&scenario, &out, seed, samples, baseline),
        Command::Diagnose {
            model,
            data,
            baseline,
            skip,
            baseline_skip,
            from,
            to,
            time_column,
            delimiter,
            json,
            out,
            coefficients,
            bad_values,
        } => {
            let options = ReadOptions {
                time_column,
                delimiter: delimiter.as_deref().map(parse_delimiter).transpose()?,
                from,
                to,
            };
            diagnose(&DiagnoseArgs {
                model: &model,
                data: &data,
                baseline: baseline.as_deref(),
                skip,
                baseline_skip: baseline_skip.unwrap_or(skip),
                options,
                json,
                coefficients,
                bad_values,
                out: out.as_deref(),
            })
        }
        Command::Sweep(args) => sweep::run(args),
        Command::Scenarios { show } => list_scenarios(show.as_deref()),
    }
}

/// Writes to standard output. A reader that went away (`mpm run | head`) ends the
/// program quietly with success, as for any Unix filter, instead of a panic.
fn emit(text: &str) -> Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(err) if err.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(err) => Err(anyhow::anyhow!("cannot write to standard output: {err}")),
    }
}

/// A built-in name, or a path to a scenario TOML file.
fn load_scenario(spec: &str, seed: Option<u64>, samples: Option<usize>) -> Result<Scenario> {
    let mut scenario = if spec.ends_with(".toml") || Path::new(spec).is_file() {
        let text = std::fs::read_to_string(spec)
            .map_err(|err| BadInput::new(format!("{spec}: cannot read: {err}")))?;
        Scenario::from_toml(&text, spec)?
    } else {
        scenarios::builtin(spec)?
    };
    if let Some(seed) = seed {
        scenario.simulation.seed = seed;
    }
    if let Some(samples) = samples {
        let most = scenarios::MAX_SIMULATED_SAMPLES - scenario.simulation.burn_in;
        if samples == 0 || samples > most {
            return Err(BadInput::new(format!(
                "--samples {samples}: expected 1 to {most} (with {} burn-in samples)",
                scenario.simulation.burn_in
            ))
            .into());
        }
        scenario.simulation.samples = samples;
        scenario
            .check_length()
            .map_err(|message| BadInput::new(format!("--samples {samples}: {message}")))?;
    }
    Ok(scenario)
}

/// The flags of `mpm run` that change what is simulated or reported.
struct RunOptions {
    seed: Option<u64>,
    samples: Option<usize>,
    skip: Option<usize>,
    json: bool,
    coefficients: bool,
}

fn run(specs: &[String], options: &RunOptions, out: Option<&Path>) -> Result<()> {
    let &RunOptions {
        seed,
        samples,
        skip,
        json,
        coefficients,
    } = options;
    let paper_table = specs.is_empty();
    let names: Vec<String> = if paper_table {
        PAPER_CASES.iter().map(|s| (*s).to_owned()).collect()
    } else {
        specs.to_vec()
    };
    let scenarios = names
        .iter()
        .map(|n| {
            let mut scenario = load_scenario(n, seed, samples)?;
            scenario.model.analysis.granger.coefficients |= coefficients;
            if let Some(skip) = skip {
                scenario.simulation.skip = Some(skip);
                scenario.check_length().map_err(|message| {
                    BadInput::new(format!("{}: --skip {skip}: {message}", scenario.name))
                })?;
            }
            Ok(scenario)
        })
        .collect::<Result<Vec<_>>>()?;
    if let Some(dir) = out {
        create_dir(dir)?;
    }
    let progress = progress::Progress::new(scenarios.len() as u64 * 3);
    let outcomes = progress::run_all(&scenarios, &progress)?;
    progress.finish();

    if let Some(dir) = out {
        for (scenario, outcome) in scenarios.iter().zip(&outcomes) {
            let name = &scenario.name;
            write_atomically(
                &dir.join(format!("{name}.csv")),
                &format_run(&scenario.model, &outcome.data),
            )?;
            write_atomically(
                &dir.join(format!("{name}-baseline.csv")),
                &format_run(&scenario.model, &outcome.baseline),
            )?;
            write_atomically(
                &dir.join(format!("{name}.json")),
                &(serde_json::to_string_pretty(&outcome.report)? + "\n"),
            )?;
            charts::write_charts(dir, Some(name), &scenario.model, &outcome.report)?;
        }
    }
    let reports: Vec<&Report> = outcomes.iter().map(|o| &o.report).collect();
    if json {
        let text = if reports.len() == 1 {
            serde_json::to_string_pretty(reports[0])?
        } else {
            serde_json::to_string_pretty(&reports)?
        };
        emit(&format!("{text}\n"))?;
        return Ok(());
    }
    for (scenario, report) in scenarios.iter().zip(&reports) {
        emit(&text::scenario_report(scenario, report))?;
    }
    emit(&text::summary_table(&scenarios, &reports))?;
    Ok(())
}

fn simulate(
    spec: &str,
    out: &Path,
    seed: Option<u64>,
    samples: Option<usize>,
    baseline: bool,
) -> Result<()> {
    let scenario = load_scenario(spec, seed, samples)?;
    let data = if baseline {
        scenario.simulate_baseline()?
    } else {
        scenario.simulate_data()?
    };
    let text = format_run(&scenario.model, &data);
    if out.as_os_str() == "-" {
        emit(&text)?;
    } else {
        write_atomically(out, &text)?;
    }
    eprintln!(
        "mpm: wrote {} ({} samples: {} burn-in + {} after it; diagnose with --skip {})",
        out.display(),
        data.len(),
        scenario.simulation.burn_in,
        scenario.simulation.samples,
        scenario.window_start()
    );
    Ok(())
}

fn parse_delimiter(text: &str) -> Result<u8> {
    match text {
        "tab" | "\\t" | "\t" => Ok(b'\t'),
        other if other.len() == 1 && other.is_ascii() => Ok(other.as_bytes()[0]),
        other => Err(BadInput::new(format!(
            "--delimiter {other}: expected one character (`,`, `;`, `|`) or `tab`"
        ))
        .into()),
    }
}

struct DiagnoseArgs<'a> {
    model: &'a Path,
    data: &'a Path,
    baseline: Option<&'a Path>,
    skip: usize,
    baseline_skip: usize,
    options: ReadOptions,
    json: bool,
    coefficients: bool,
    bad_values: Vec<f64>,
    out: Option<&'a Path>,
}

/// A file read, screened, split into segments, with its ds.
struct Prepared {
    recorded: Recorded,
    screen: scenarios::ScreenOutcome,
    window: Window,
    record: scenarios::RecordReport,
}

fn prepare(path: &Path, model: &ModelSpec, options: &ReadOptions, skip: usize) -> Result<Prepared> {
    let name = shown(path);
    let mut recorded = read_recorded(path, model, options)?;
    let rows = recorded.data.lines.len();
    if skip >= rows {
        return Err(BadInput::new(format!(
            "{name}: --skip {skip} drops every row (the file has {rows} data rows)"
        ))
        .into());
    }
    let flags = std::mem::take(&mut recorded.flags);
    let screen = scenarios::screen_record(model, &mut recorded.data, flags)
        .map_err(|err| BadInput::new(format!("{name}: {err}")))?;
    let (window, record) =
        scenarios::segment_record(model, &recorded.data, &scenarios::RecordOptions { skip })
            .map_err(|err| BadInput::new(format!("{name}: {err}")))?;
    Ok(Prepared {
        recorded,
        screen,
        window,
        record,
    })
}

fn diagnose(args: &DiagnoseArgs<'_>) -> Result<()> {
    let model_name = shown(args.model);
    if args.baseline.is_some_and(|b| b.as_os_str() == "-") && args.data.as_os_str() == "-" {
        return Err(BadInput::new(
            "--data - and --baseline - cannot both read standard input".to_owned(),
        )
        .into());
    }
    let text = read_source(args.model)?;
    let mut model = ModelSpec::from_toml(&text, &model_name)?;
    model.analysis.granger.coefficients |= args.coefficients;
    model.data.bad_values.extend(&args.bad_values);
    let data = prepare(args.data, &model, &args.options, args.skip)?;
    let base = args
        .baseline
        .map(|path| prepare(path, &model, &args.options, args.baseline_skip))
        .transpose()?;
    // An output the screen made untestable in either file is not tested.
    let mut verdicts = data.screen.verdicts.clone();
    if let Some(b) = &base {
        for u in &b.screen.verdicts.untested {
            if !verdicts.untested.iter().any(|d| d.output == u.output) {
                verdicts.untested.push(scenarios::UntestedOutput {
                    output: u.output,
                    reason: format!("in the baseline, {}", u.reason),
                });
            }
        }
    }
    let mut report = scenarios::diagnose_screened(
        &model,
        &data.window,
        base.as_ref().map(|b| &b.window),
        &verdicts,
    )
    .map_err(|err| {
        let files = match args.baseline {
            Some(b) => format!("{} with baseline {}", shown(args.data), shown(b)),
            None => shown(args.data),
        };
        BadInput::new(format!("{files}: {err}"))
    })?;
    let mut notes = data.recorded.notes.clone();
    let data_name = shown(args.data);
    notes.extend(
        data.screen
            .summary
            .iter()
            .map(|line| format!("{data_name}: screen: {line}")),
    );
    if let Some(b) = &base {
        notes.extend(b.recorded.notes.iter().cloned());
        let base_name = args.baseline.map(shown).unwrap_or_default();
        notes.extend(
            b.screen
                .summary
                .iter()
                .map(|line| format!("{base_name}: screen: {line}")),
        );
    }
    notes.append(&mut report.notes);
    report.notes = notes;
    report.settings.skip = Some(args.skip);
    report.settings.baseline_skip = args.baseline.map(|_| args.baseline_skip);
    report.settings.from = args.options.from.clone();
    report.settings.to = args.options.to.clone();
    report.settings.settling_samples = Some(data.record.settling_samples);
    report.segments = Some(scenarios::SegmentsReport {
        data: data.record.clone(),
        baseline: base.as_ref().map(|b| b.record.clone()),
    });
    report.quality = Some(data.screen.screen.rows.clone());
    report.files = Some(scenarios::FilesReport {
        model: model_name,
        data: shown(args.data),
        baseline: args.baseline.map(shown),
    });
    let json = serde_json::to_string_pretty(&report)? + "\n";
    let text = text::diagnosis_report(&model, &report);
    if let Some(dir) = args.out {
        create_dir(dir)?;
        charts::write_charts(dir, None, &model, &report)?;
        write_atomically(&dir.join("report.json"), &json)?;
        write_atomically(&dir.join("report.txt"), &text)?;
        write_atomically(
            &dir.join("ds.csv"),
            &csv_io::format_ds(&model, &data.recorded, &data.window),
        )?;
        if let Some(b) = &base {
            write_atomically(
                &dir.join("baseline-ds.csv"),
                &csv_io::format_ds(&model, &b.recorded, &b.window),
            )?;
        }
    }
    if args.json {
        emit(&json)?;
    } else {
        emit(&text)?;
    }
    Ok(())
}

fn list_scenarios(show: Option<&str>) -> Result<()> {
    if let Some(name) = show {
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
