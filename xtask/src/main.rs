//! Project automation, the matklad way: `cargo xtask <command>`.
//!
//! - `cargo xtask ci`: run the CI script `.ci/run` (formatting, lints, docs, the
//!   README's test command, benchmark compilation) from the workspace root.
//! - `cargo xtask reproduce-figures [--out DIR] [--quick] [--doc FILE]`: run the
//!   paper's three Wood-Berry cases and write every figure of §4.1 (SVG and PNG,
//!   numbered as in the paper) plus our own charts into DIR (default
//!   `docs/figures/`), and the tables into the marked block of FILE (default
//!   `docs/reproduction.md` when `--out` is not given; with `--out` and no
//!   `--doc`, the block goes to `DIR/tables.md`). `--quick` uses fewer samples.
//!   It also runs the built-in `mpm sweep` families and writes
//!   `docs/evaluation.md` with `docs/evaluation-rates.csv` (with `--out`: both in
//!   DIR) and the sweep plots; full mode runs 100 runs per cell (minutes),
//!   `--quick` two. At the end of `docs/evaluation.md` it writes the block of
//!   `estimate-accuracy`.
//! - `cargo xtask estimate-accuracy [--quick] [--doc FILE] [--out DIR]`: the
//!   channel estimates over seeds (issue 24): rewrites only the marked block of
//!   FILE (default `docs/evaluation.md`; appended when it has none) and writes
//!   the chart `estimate-accuracy.svg`/`.png` into DIR (default `docs/figures/`).
//!   Full mode: 100 runs per case at N = 5 000 (a minute or two).

mod case;
mod estimates;
mod evaluation;
mod markdown;
mod reproduce;
mod tables;

use std::path::PathBuf;
use std::process::{Command, ExitCode};

use anyhow::{Result, bail};

const USAGE: &str = "usage: cargo xtask ci\n       cargo xtask reproduce-figures [--out DIR] [--quick] [--doc FILE]\n       cargo xtask estimate-accuracy [--quick] [--doc FILE] [--out DIR]";

fn workspace_root() -> PathBuf {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().map_or(manifest.clone(), PathBuf::from)
}

fn ci() -> ExitCode {
    let root = workspace_root();
    match Command::new("bash")
        .arg(root.join(".ci/run"))
        .current_dir(&root)
        .status()
    {
        Ok(status) if status.success() => ExitCode::SUCCESS,
        Ok(_) => ExitCode::FAILURE,
        Err(err) => {
            eprintln!("xtask: cannot run .ci/run: {err}");
            ExitCode::FAILURE
        }
    }
}

fn reproduce_options(args: &[String]) -> Result<reproduce::Options> {
    let root = workspace_root();
    let mut out = None;
    let mut doc = None;
    let mut quick = false;
    let mut rest = args.iter();
    while let Some(arg) = rest.next() {
        match arg.as_str() {
            "--quick" => quick = true,
            "--out" | "--doc" => {
                let Some(value) = rest.next() else {
                    bail!("{arg} needs a path");
                };
                if arg == "--out" {
                    out = Some(PathBuf::from(value));
                } else {
                    doc = Some(PathBuf::from(value));
                }
            }
            other => bail!("unknown argument `{other}`"),
        }
    }
    let doc = match (&out, doc) {
        (_, Some(doc)) => Some(doc),
        (None, None) => Some(root.join(reproduce::REPRODUCTION_DOC)),
        (Some(_), None) => None,
    };
    let evaluation = match &out {
        Some(dir) => dir.join("evaluation.md"),
        None => root.join(evaluation::EVALUATION_DOC),
    };
    Ok(reproduce::Options {
        evaluation,
        out: out.unwrap_or_else(|| root.join("docs/figures")),
        quick,
        doc,
    })
}

/// `estimate-accuracy`: the marked block of the document and the chart.
fn estimate_accuracy(args: &[String]) -> Result<()> {
    let root = workspace_root();
    let (mut quick, mut doc, mut out) = (false, None, None);
    let mut args = args.iter();
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--quick" => quick = true,
            "--doc" | "--out" => {
                let value = args
                    .next()
                    .ok_or_else(|| anyhow::anyhow!("{arg} needs a path"))?;
                if arg == "--doc" {
                    doc = Some(PathBuf::from(value));
                } else {
                    out = Some(PathBuf::from(value));
                }
            }
            other => bail!("unknown argument `{other}`"),
        }
    }
    let doc = doc.unwrap_or_else(|| root.join(evaluation::EVALUATION_DOC));
    let out = out.unwrap_or_else(|| root.join("docs/figures"));
    let accuracy = estimates::evaluate(quick)?;
    let chart = estimates::chart(&accuracy)?;
    std::fs::create_dir_all(&out)?;
    std::fs::write(
        out.join(format!("{}.svg", estimates::CHART)),
        chart.svg.as_bytes(),
    )?;
    std::fs::write(out.join(format!("{}.png", estimates::CHART)), &chart.png)?;
    let prefix = if doc.parent() == Some(out.as_path()) {
        ""
    } else {
        "figures/"
    };
    let text = std::fs::read_to_string(&doc).unwrap_or_default();
    let updated = estimates::replace_or_append(&text, &estimates::block(&accuracy, quick, prefix))?;
    std::fs::write(&doc, updated)?;
    eprintln!(
        "xtask: {} and {}/{}.svg written",
        doc.display(),
        out.display(),
        estimates::CHART
    );
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("ci") => ci(),
        Some("reproduce-figures") => {
            let options = match reproduce_options(&args[1..]) {
                Ok(options) => options,
                Err(err) => {
                    eprintln!("xtask: {err}\n{USAGE}");
                    return ExitCode::from(2);
                }
            };
            match reproduce::reproduce(&options) {
                Ok(_) => ExitCode::SUCCESS,
                Err(err) => {
                    eprintln!("xtask: {err:#}");
                    ExitCode::FAILURE
                }
            }
        }
        Some("estimate-accuracy") => match estimate_accuracy(&args[1..]) {
            Ok(()) => ExitCode::SUCCESS,
            Err(err) => {
                eprintln!("xtask: {err:#}\n{USAGE}");
                ExitCode::FAILURE
            }
        },
        _ => {
            eprintln!("{USAGE}");
            ExitCode::from(2)
        }
    }
}
