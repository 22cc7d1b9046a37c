//! The readable reports `mpm run` and `mpm diagnose` print. Files, arrows one
//! way: this file (the entry points and the small formatters) → `analysis.rs`
//! (the statistics), `verdicts.rs` (verdict lines, located sets), `header.rs`
//! (what was read, the screen summary).

use std::io::{self, Write};

use plant::Channel;
use scenarios::{ModelSpec, Report, Scenario};

mod analysis;
mod estimates;
mod header;
mod verdicts;

use analysis::*;
use header::*;
use verdicts::*;

/// `G21, G12` or `none`.
fn channels(list: &[Channel]) -> String {
    if list.is_empty() {
        "none".to_owned()
    } else {
        list.iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// Left-aligned columns separated by two spaces.
fn table(out: &mut dyn Write, rows: &[Vec<String>]) -> io::Result<()> {
    let width = rows.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> = (0..width)
        .map(|c| {
            rows.iter()
                .filter_map(|r| r.get(c))
                .map(|s| s.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    for row in rows {
        let mut line = String::from("  ");
        for (c, cell) in row.iter().enumerate() {
            line.push_str(cell);
            if c + 1 < row.len() {
                line.push_str(&" ".repeat(widths[c] - cell.chars().count() + 2));
            }
        }
        writeln!(out, "{}", line.trim_end())?;
    }
    Ok(())
}

/// A method's located channels, or why there are none.
fn yes(flag: bool) -> String {
    if flag { "yes" } else { "no" }.to_owned()
}

fn p_value(p: f64) -> String {
    if p < 1e-3 {
        format!("{p:.1e}")
    } else {
        format!("{p:.4}")
    }
}

/// One scenario of `mpm run`.
pub fn scenario_report(
    out: &mut dyn Write,
    scenario: &Scenario,
    report: &Report,
) -> io::Result<()> {
    writeln!(out, "== {}: {}", scenario.name, scenario.description)?;
    writeln!(
        out,
        "truth: {}; {} analysed samples after {} burn-in ({} in every regression), seed {} (baseline seed {})",
        channels(&scenario.truth()),
        report.samples,
        scenario.simulation.burn_in,
        report.effective_samples,
        scenario.simulation.seed,
        scenario.simulation.seed.wrapping_add(1)
    )?;
    if let Some(c) = &report.controller {
        writeln!(
            out,
            "controller (P = {}, M = {}): {} fast-path steps, {} QP solves ({} warm starts, \
             {} polish fallbacks), {} failed steps",
            scenario.mpc.prediction_horizon,
            scenario.mpc.control_horizon,
            c.fast_path,
            c.qp_solves,
            c.warm_starts,
            c.polish_fallbacks,
            c.failed_steps
        )?;
    }
    analysis_body(out, &scenario.model, report)?;
    if let Some(paper) = scenario.paper {
        writeln!(
            out,
            "Paper §{}: Granger + assistant model: {}; decussation: {}",
            paper.section, paper.granger, paper.decussation
        )?;
    }
    writeln!(out)?;
    Ok(())
}

/// The closing table of `mpm run`: truth and every method's located channels,
/// beside what the paper reports.
pub fn summary_table(
    out: &mut dyn Write,
    scenarios: &[Scenario],
    reports: &[&Report],
) -> io::Result<()> {
    let mut rows = vec![vec![
        "scenario".to_owned(),
        "truth".to_owned(),
        "Granger+paper".to_owned(),
        "Granger+Wald".to_owned(),
        "Granger+joint".to_owned(),
        "partial corr.".to_owned(),
        "decussation".to_owned(),
        "decussation LOO".to_owned(),
        "paper: Granger".to_owned(),
        "paper: decussation".to_owned(),
    ]];
    for (scenario, report) in scenarios.iter().zip(reports) {
        let paper = scenario.paper;
        rows.push(vec![
            scenario.name.clone(),
            channels(&scenario.truth()),
            located_with_verdict(
                &report.located.granger,
                &report.verdicts.granger,
                &report.outputs,
            ),
            located_with_verdict(
                &report.located.granger_wald,
                &report.verdicts.granger_wald,
                &report.outputs,
            ),
            located_with_verdict(
                &report.located.granger_joint,
                &report.verdicts.granger_joint,
                &report.outputs,
            ),
            located_with_verdict(
                &report.located.partial_correlation,
                &report.verdicts.partial_correlation,
                &report.outputs,
            ),
            located_with_verdict(
                &report.located.decussation,
                &report.verdicts.decussation,
                &report.outputs,
            ),
            located_with_verdict(
                &report.located.decussation_loo,
                &report.verdicts.decussation_loo,
                &report.outputs,
            ),
            paper.map_or("-".to_owned(), |p| p.granger.to_owned()),
            paper.map_or("-".to_owned(), |p| p.decussation.to_owned()),
        ]);
    }
    writeln!(
        out,
        "Summary: located channels by method (G21|G22?: an ambiguous verdict, one of these or none — collect more data)"
    )?;
    table(out, &rows)
}

/// `mpm diagnose`.
pub fn diagnosis_report(out: &mut dyn Write, model: &ModelSpec, report: &Report) -> io::Result<()> {
    writeln!(
        out,
        "== {}: {} samples analysed ({} in every regression)",
        report.scenario, report.samples, report.effective_samples
    )?;
    header(out, report)?;
    analysis_body(out, model, report)?;
    Ok(())
}
