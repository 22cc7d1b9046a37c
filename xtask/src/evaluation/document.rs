//! The text of `docs/evaluation.md`: a section per family (its tables and plots),
//! the choice of the fourth family, and the reading (`reading.rs`).

use std::fmt::Write;

use anyhow::Result;
use scenarios::sweep::{self, FAMILIES, METHODS, Method, RATES, Rate};

use super::reading::reading;
use super::*;
use crate::markdown::{Align, table};

fn rate_table(out: &mut String, evaluation: &Evaluation, scenario: &str, rate: Rate, n: usize) {
    let ms = magnitudes(evaluation, scenario);
    let rows: Vec<Vec<String>> = METHODS
        .iter()
        .map(|&method| {
            let mut row = vec![method.label().to_owned()];
            row.extend(
                ms.iter()
                    .map(|&m| cell(find(evaluation, scenario, method, m, n), rate)),
            );
            row
        })
        .collect();
    table(
        out,
        &magnitude_header(&ms),
        &aligned(ms.len(), Align::Left),
        &rows,
    );
}

/// Per method and swept length, the worst confidently-false rate over the
/// magnitudes (with the magnitude where it happens): how often a verdict says
/// `located` and names a healthy channel.
fn confident_table(out: &mut String, evaluation: &Evaluation, scenario: &str) {
    let _ = writeln!(
        out,
        "Confidently false (a healthy channel in the located set of an output whose verdict \
         is `located`), the worst magnitude at each N:\n"
    );
    let mut header = vec!["method".to_owned()];
    header.extend(evaluation.samples.iter().map(|n| format!("N = {n}")));
    let rows: Vec<Vec<String>> = METHODS
        .iter()
        .map(|&method| {
            let mut row = vec![method.label().to_owned()];
            row.extend(evaluation.samples.iter().map(|&n| {
                worst_confident(evaluation, scenario, method, n).map_or_else(
                    || "not computed".to_owned(),
                    |r| {
                        format!(
                            "{} (m = {})",
                            cell(Some(r), Rate::ConfidentFalse),
                            r.magnitude
                        )
                    },
                )
            }));
            row
        })
        .collect();
    table(
        out,
        &header,
        &aligned(evaluation.samples.len(), Align::Left),
        &rows,
    );
}

/// The swept lengths, joined by `separator`.
fn lengths(evaluation: &Evaluation, separator: &str) -> String {
    evaluation
        .samples
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(separator)
}

/// `method`, then `m = …` per magnitude.
fn magnitude_header(ms: &[f64]) -> Vec<String> {
    let mut header = vec!["method".to_owned()];
    header.extend(ms.iter().map(|m| format!("m = {m}")));
    header
}

/// The method column, then `columns` aligned as `rest`.
fn aligned(columns: usize, rest: Align) -> Vec<Align> {
    let mut align = vec![Align::Left];
    align.extend(std::iter::repeat_n(rest, columns));
    align
}

fn plots(out: &mut String, scenario: &str, prefix: &str) {
    let _ = writeln!(
        out,
        "![exact rate, {scenario}]({prefix}{}.svg)\n",
        stem(scenario, Rate::Exact)
    );
    let links: Vec<String> = RATES
        .iter()
        .map(|&r| format!("[{}]({prefix}{}.svg)", r.key(), stem(scenario, r)))
        .collect();
    let _ = writeln!(out, "Plots of every rate: {}.\n", links.join(", "));
}

fn family_section(out: &mut String, evaluation: &Evaluation, family: &sweep::Family, prefix: &str) {
    let scenario = family.scenario;
    let _ = writeln!(
        out,
        "### `{}` — {}\n\n`mpm sweep --scenario {} --samples {} --runs {} --seed {SEED}`\n",
        family.name,
        family.description,
        family.name,
        lengths(evaluation, ","),
        evaluation.runs
    );
    plots(out, scenario, prefix);
    let many = magnitudes(evaluation, scenario).len() > 1;
    if many {
        for &n in &evaluation.samples {
            let _ = writeln!(
                out,
                "Exact-location rate, N = {n} (m = 1: nothing located on the healthy plant):\n"
            );
            rate_table(out, evaluation, scenario, Rate::Exact, n);
        }
        let n = headline_samples(evaluation);
        let _ = writeln!(out, "False-channel rate, N = {n}:\n");
        rate_table(out, evaluation, scenario, Rate::FalseChannel, n);
        confident_table(out, evaluation, scenario);
        let ms: Vec<f64> = magnitudes(evaluation, scenario)
            .into_iter()
            .filter(|&m| (m - 1.0).abs() > 1e-9)
            .collect();
        let _ = writeln!(
            out,
            "Data needed: the shortest swept N at which the exact rate reaches 0.90 (`—`: none \
             of {}):\n",
            lengths(evaluation, ", ")
        );
        let rows: Vec<Vec<String>> = METHODS
            .iter()
            .map(|&method| {
                let mut row = vec![method.label().to_owned()];
                row.extend(ms.iter().map(|&m| {
                    data_needed(evaluation, scenario, method, m)
                        .map_or("—".to_owned(), |n| n.to_string())
                }));
                row
            })
            .collect();
        table(
            out,
            &magnitude_header(&ms),
            &aligned(ms.len(), Align::Right),
            &rows,
        );
    } else {
        let _ = writeln!(
            out,
            "No mismatch to scale: every located channel is a false alarm.\n"
        );
        let header = ["method", "N", "false channel", "ambiguous"].map(str::to_owned);
        let mut rows = Vec::new();
        for method in METHODS {
            for &n in &evaluation.samples {
                let row = find(evaluation, scenario, method, 1.0, n);
                rows.push(vec![
                    method.label().to_owned(),
                    n.to_string(),
                    cell(row, Rate::FalseChannel),
                    cell(row, Rate::Ambiguous),
                ]);
            }
        }
        let align = [Align::Left, Align::Right, Align::Left, Align::Left];
        table(out, &header, &align, &rows);
    }
}

/// The whole of `docs/evaluation.md`; `prefix` is the path of the figure folder
/// relative to it (`figures/`, or empty when both are in one folder).
pub fn document(evaluation: &Evaluation, quick: bool, prefix: &str) -> Result<String> {
    let g21 = FAMILIES[0].scenario;
    let noise = FAMILIES
        .iter()
        .find(|f| f.name == "noise-change")
        .ok_or_else(|| anyhow!("no noise-change family"))?
        .scenario;
    let n = headline_samples(evaluation);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Evaluation: Monte-Carlo rates of every method\n\n\
         <!-- Generated by `cargo xtask reproduce-figures` from `scenarios::sweep`; edits are \
         overwritten. -->\n"
    );
    if quick {
        let _ = writeln!(
            out,
            "**Quick mode** ({} runs per cell, N = {}): for the tests only; the numbers say \
             nothing.\n",
            evaluation.runs,
            lengths(evaluation, ", ")
        );
    }
    let _ = writeln!(
        out,
        "The paper judges each method on one noise realization. These are rates over {runs} \
         independent runs per cell, with Wilson 95 % intervals, from `mpm sweep` (definitions in \
         `docs/method.md`, *Monte-Carlo sweeps*). Per method and cell (scenario, magnitude `m`, \
         analysed samples `N`):\n\n\
         - **detected**: an output the method flags has a mismatched channel (0 on the healthy \
         plant by definition);\n\
         - **exact**: the located set equals the truth (on the healthy plant: nothing located);\n\
         - **false channel**: some located channel is healthy — on the healthy plant and under \
         the noise change, the false-alarm rate;\n\
         - **ambiguous**: some output's verdict is `ambiguous`.\n\n\
         A magnitude replaces every mismatch factor of the scenario (`m = 1`: the healthy \
         plant). Run `r` uses data seed `{SEED} + 2r` and baseline seed `{SEED} + 2r + 1`, the \
         same for every magnitude and length, so `mpm run --seed <1 + 2r> --samples N` \
         reproduces any run. Methods: the Granger F-test (its causal pairs), the paper's limit \
         band (`band rule`), Granger + assistant noise model with the paper's coefficient rule \
         and with the Wald rule, the joint Granger rule, partial correlation, decussation \
         (MQI × CAID) and its leave-one-out variant. Every row is in \
         [`evaluation-rates.csv`](evaluation-rates.csv).\n",
        runs = evaluation.runs
    );

    let _ = writeln!(
        out,
        "## Headline numbers (N = {n}, {} runs)\n",
        evaluation.runs
    );
    let header = [
        "method",
        "false alarm, healthy plant",
        "false alarm, noise change",
        "exact on G21 × 1.5",
    ]
    .map(str::to_owned);
    let rows: Vec<Vec<String>> = METHODS
        .iter()
        .map(|&method| {
            vec![
                method.label().to_owned(),
                cell(find(evaluation, g21, method, 1.0, n), Rate::FalseChannel),
                cell(find(evaluation, noise, method, 1.0, n), Rate::FalseChannel),
                cell(find(evaluation, g21, method, 1.5, n), Rate::Exact),
            ]
        })
        .collect();
    table(&mut out, &header, &[Align::Left; 4], &rows);
    let _ = writeln!(
        out,
        "The F-test's false-alarm rate is `false channel` of the F-test: {} on the healthy \
         plant and {} under the noise change (a right model, y2's disturbance changed).\n",
        cell(
            find(evaluation, g21, Method::FTest, 1.0, n),
            Rate::FalseChannel
        ),
        cell(
            find(evaluation, noise, Method::FTest, 1.0, n),
            Rate::FalseChannel
        ),
    );

    out.push_str(&reading(evaluation));

    let _ = writeln!(out, "## The families\n");
    for family in &FAMILIES {
        family_section(&mut out, evaluation, family, prefix);
        if family.name == "g11-tau" {
            out.push_str(CHOICE);
        }
    }
    Ok(out)
}

/// How the fourth family was chosen (an experiment run once, by hand).
const CHOICE: &str = "How this family was chosen: single-channel mismatches of Wood-Berry — \
each channel's gain and time constant, and G21's dead time — were swept at m = 1.5 and 2, \
N = 5000, 30 runs (`mpm sweep --scenario FILE ... --magnitudes 1.5,2.0 --samples 5000 --runs \
30`, one scenario file per candidate). The paper's band rule and the Wald rule disagree on \
every time-constant error at m = 1.5 (the band flags nothing, the Wald rule locates the \
channel in 30 of 30 runs) and on every diagonal-channel error (the band flags both inputs of \
the output). G11's time constant is the candidate where, in addition, the paper's coefficient \
rule blames the wrong channel (G12 in 29 of 30 runs at m = 1.5), so all three Granger-based \
location rules give different answers on the same data.\n\n";
