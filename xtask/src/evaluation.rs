//! `docs/evaluation.md`: the built-in sweep families of `mpm sweep` at 100 runs,
//! their plots and a reading, generated from `scenarios::sweep` so the document
//! never drifts from the code. Files, arrows one way: `document.rs` (the text)
//! → `reading.rs` (its reading) → this file (the sweep, its rows, charts and CSV).

use std::fmt::Write;
use std::sync::atomic::AtomicBool;

use anyhow::{Result, anyhow};
use figures::Chart;
use scenarios::sweep::{self, FAMILIES, Method, Plan, RATES, Rate, RateRow};

mod document;
mod reading;

pub use document::document;

/// Runs per cell of the full evaluation.
pub const RUNS: usize = 100;
/// Lengths of the full evaluation.
pub const SAMPLES: [usize; 4] = [1000, 2000, 5000, 20000];
/// Runs per cell with `--quick`.
pub const QUICK_RUNS: usize = 2;
/// Lengths with `--quick`.
pub const QUICK_SAMPLES: [usize; 1] = [1000];
/// The seed of every family.
pub const SEED: u64 = 1;
/// The length of the headline numbers.
const HEADLINE_SAMPLES: usize = 5000;
/// Where the document lives, relative to the workspace root.
pub const EVALUATION_DOC: &str = "docs/evaluation.md";

/// The sweeps of every family.
pub struct Evaluation {
    /// Every row, family by family.
    pub rows: Vec<RateRow>,
    /// Runs per cell.
    pub runs: usize,
    /// Lengths.
    pub samples: Vec<usize>,
    /// `mpm run wood-berry-g11-tau` (seed 1): each assistant pair of y1 as
    /// (channel, `over_limit`, `W`), for the reading.
    pub g11_example: Vec<(String, usize, f64)>,
}

/// Runs every built-in family (on the global rayon pool).
pub fn evaluate(quick: bool) -> Result<Evaluation> {
    let (runs, samples): (usize, &[usize]) = if quick {
        (QUICK_RUNS, &QUICK_SAMPLES)
    } else {
        (RUNS, &SAMPLES)
    };
    let magnitudes: &[f64] = if quick {
        &[1.0, 1.5]
    } else {
        &sweep::DEFAULT_MAGNITUDES
    };
    let cancel = AtomicBool::new(false);
    let mut rows = Vec::new();
    for family in FAMILIES {
        let scenario = scenarios::builtin(family.scenario)?;
        let plan = Plan::new(vec![scenario], magnitudes, samples, runs, SEED)?;
        let tally = sweep::sweep(
            &plan,
            0..runs,
            &sweep::Control {
                cancel: &cancel,
                progress: &|| {},
            },
        )?;
        rows.extend(sweep::rows(&tally.cells));
    }
    let example = scenarios::builtin(FAMILIES[3].scenario)?.run()?.report;
    let g11_example = example
        .assistant
        .iter()
        .filter(|a| a.output == 0)
        .map(|a| {
            (
                plant::Channel::new(a.output, a.input).to_string(),
                a.over_limit,
                a.wald,
            )
        })
        .collect();
    Ok(Evaluation {
        rows,
        runs,
        samples: samples.to_vec(),
        g11_example,
    })
}

/// Every chart: `sweep-<scenario>-<rate>`.
pub fn charts(evaluation: &Evaluation) -> Result<Vec<(String, Chart)>> {
    let mut out = Vec::new();
    for family in FAMILIES {
        for chart in figures::sweep_charts(family.scenario, &evaluation.rows)? {
            out.push((format!("sweep-{}", chart.stem), chart.chart));
        }
    }
    Ok(out)
}

/// The file stem of a chart of [`charts`].
fn stem(scenario: &str, rate: Rate) -> String {
    format!("sweep-{}", figures::sweep_stem(scenario, rate))
}

fn find<'a>(
    evaluation: &'a Evaluation,
    scenario: &str,
    method: Method,
    magnitude: f64,
    samples: usize,
) -> Option<&'a RateRow> {
    evaluation.rows.iter().find(|r| {
        r.scenario == scenario
            && r.method == method.key()
            && r.samples == samples
            && (r.magnitude - magnitude).abs() < 1e-9
    })
}

/// `0.93 [0.86, 0.97]` or `not computed`.
fn cell(row: Option<&RateRow>, rate: Rate) -> String {
    match row.map(|r| rate.of(r)) {
        Some([Some(v), Some(lo), Some(hi)]) => format!("{v:.2} [{lo:.2}, {hi:.2}]"),
        _ => "not computed".to_owned(),
    }
}

fn value(row: Option<&RateRow>, rate: Rate) -> Option<f64> {
    row.and_then(|r| rate.of(r)[0])
}

/// The CSV of every row (`docs/evaluation-rates.csv`).
pub fn rates_csv(evaluation: &Evaluation) -> String {
    let mut out = String::from("method,scenario,magnitude,samples,runs");
    for rate in RATES {
        let key = rate.key();
        let _ = write!(out, ",{key},{key}_lo,{key}_hi");
    }
    out.push('\n');
    let f = |x: Option<f64>| x.map_or_else(String::new, |v| format!("{v}"));
    for r in &evaluation.rows {
        let _ = write!(
            out,
            "{},{},{},{},{}",
            r.method, r.scenario, r.magnitude, r.samples, r.runs
        );
        for rate in RATES {
            for v in rate.of(r) {
                let _ = write!(out, ",{}", f(v));
            }
        }
        out.push('\n');
    }
    out
}

/// The magnitudes of a family in the rows, ascending.
fn magnitudes(evaluation: &Evaluation, scenario: &str) -> Vec<f64> {
    let mut m: Vec<f64> = evaluation
        .rows
        .iter()
        .filter(|r| r.scenario == scenario)
        .map(|r| r.magnitude)
        .collect();
    m.sort_by(f64::total_cmp);
    m.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    m
}

/// The headline length, or the longest swept when it was not swept (`--quick`).
fn headline_samples(evaluation: &Evaluation) -> usize {
    if evaluation.samples.contains(&HEADLINE_SAMPLES) {
        HEADLINE_SAMPLES
    } else {
        evaluation.samples.iter().copied().max().unwrap_or(0)
    }
}

/// The largest confidently-false rate of `method` over the family's magnitudes at
/// `n`, as its row (the cell to print), or `None` when no row has the rate.
fn worst_confident<'a>(
    evaluation: &'a Evaluation,
    scenario: &str,
    method: Method,
    n: usize,
) -> Option<&'a RateRow> {
    magnitudes(evaluation, scenario)
        .into_iter()
        .filter_map(|m| find(evaluation, scenario, method, m, n))
        .filter(|r| Rate::ConfidentFalse.of(r)[0].is_some())
        .max_by(|a, b| {
            let v = |r: &RateRow| Rate::ConfidentFalse.of(r)[0].unwrap_or(0.0);
            v(a).total_cmp(&v(b))
        })
}

/// The smallest swept length at which `method`'s exact rate reaches 0.9.
fn data_needed(evaluation: &Evaluation, scenario: &str, method: Method, m: f64) -> Option<usize> {
    evaluation.samples.iter().copied().find(|&n| {
        value(find(evaluation, scenario, method, m, n), Rate::Exact).is_some_and(|v| v >= 0.9)
    })
}
