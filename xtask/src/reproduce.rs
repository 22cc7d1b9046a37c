//! `cargo xtask reproduce-figures`: the paper's three Wood-Berry cases through the
//! `scenarios` library (seeded, deterministic), every figure of §4.1 numbered as in
//! the paper's text plus our own, and the tables of `docs/reproduction.md`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, anyhow};
use figures::{Chart, CoefficientCheck, ConvergencePanel, DecussationThresholds, TrajectoryView};
use signal::Channel;

use crate::case::{Case, run_cases};
use crate::tables;

/// Samples after the burn-in drawn in the trajectory figures.
const TRAJECTORY_SAMPLES: usize = 1000;

/// Where the marked table block lives, relative to the workspace root.
pub const REPRODUCTION_DOC: &str = "docs/reproduction.md";

/// Options of the subcommand.
#[derive(Debug, Clone)]
pub struct Options {
    /// Figure folder.
    pub out: PathBuf,
    /// Fewer samples (for tests).
    pub quick: bool,
    /// Markdown file whose marked block receives the tables; `None` writes the
    /// block to `<out>/tables.md` instead.
    pub doc: Option<PathBuf>,
    /// `evaluation.md` (the sweep families), written whole; the CSV of its rows
    /// goes beside it as `evaluation-rates.csv`.
    pub evaluation: PathBuf,
}

/// Every figure: file stem and chart.
pub fn figures(cases: &[Case]) -> Result<Vec<(String, Chart)>> {
    let [healthy, g21, two] = cases else {
        return Err(anyhow!("expected the three paper cases"));
    };
    let mut out = Vec::new();
    for (number, case) in [(3, healthy), (4, g21), (8, two)] {
        out.push((
            format!("fig{number}"),
            figures::variance_orders(
                &format!(
                    "Figure {number} — {}: residual variance against model order",
                    case.label
                ),
                case.names(),
                &case.report().granger.iter().collect::<Vec<_>>(),
            )?,
        ));
    }
    let reference_2 = g21.reference(1);
    out.push((
        "fig5".to_owned(),
        figures::coefficient_convergence(
            &format!(
                "Figure 5 — {}: AR coefficients of ARX(n) against order",
                g21.label
            ),
            g21.names(),
            &[
                ConvergencePanel {
                    pair: g21.pair(Channel::new(1, 0))?,
                    reference: Some(&reference_2),
                },
                ConvergencePanel {
                    pair: g21.pair(Channel::new(1, 1))?,
                    reference: Some(&reference_2),
                },
            ],
        )?,
    ));
    let tolerance = g21.scenario.model.analysis.granger.coefficient_tolerance;
    for (number, input) in [(6, 0), (7, 1)] {
        let check = coefficient_check(g21, 1, input, &reference_2, tolerance)?;
        out.push((
            format!("fig{number}"),
            figures::coefficients_vs_reference(
                &format!(
                    "Figure {number} — {}: {} against the noise model",
                    g21.label,
                    g21.names().regression(plant::Channel::new(1, input))
                ),
                g21.names(),
                check,
            )?,
        ));
    }
    let references: Vec<Vec<f64>> = (0..2).map(|o| two.reference(o)).collect();
    let panels: Vec<ConvergencePanel<'_>> = two
        .report()
        .granger
        .iter()
        .map(|pair| ConvergencePanel {
            pair,
            reference: Some(&references[pair.output]),
        })
        .collect();
    out.push((
        "fig9".to_owned(),
        figures::coefficient_convergence(
            &format!(
                "Figure 9 — {}: AR coefficients of ARX(n) against order",
                two.label
            ),
            two.names(),
            &panels,
        )?,
    ));
    for case in cases {
        let name = &case.scenario.name;
        let burn_in = case.scenario.simulation.burn_in;
        let data = &case.outcome.data;
        out.push((
            format!("trajectories-{name}"),
            figures::trajectories(
                &format!(
                    "Closed loop — {}: seed {}, burn-in and {} analysed samples",
                    case.label,
                    case.scenario.simulation.seed,
                    TRAJECTORY_SAMPLES.min(data.len().saturating_sub(burn_in))
                ),
                case.names(),
                TrajectoryView {
                    data: figures::RunSeries {
                        outputs: &data.outputs,
                        inputs: &data.inputs,
                        disturbance: &data.disturbance,
                        sample_time: data.sample_time,
                    },
                    burn_in,
                    shown: 0..(burn_in + TRAJECTORY_SAMPLES).min(data.len()),
                    time_unit: "min",
                },
            )?,
        ));
        if !case.report().assistant.is_empty() {
            out.push((
                format!("wald-{name}"),
                figures::wald_statistics(
                    &format!("Assistant noise model, Wald rule — {}", case.label),
                    case.names(),
                    &case.report().assistant,
                    case.scenario.model.analysis.granger.alpha,
                )?,
            ));
        }
        if let Some(result) = &case.report().decussation {
            out.push((
                format!("decussation-{name}"),
                figures::decussation_indices(
                    &format!("Decussation (MQI × CAID) — {}", case.label),
                    case.names(),
                    result,
                    DecussationThresholds::from(&case.scenario.model.analysis.decussation),
                )?,
            ));
        }
    }
    Ok(out)
}

/// The check of a pair at the test order: the assistant model's own numbers when
/// the pair is causal, else the sweep's coefficients against the reference.
fn coefficient_check<'a>(
    case: &'a Case,
    output: usize,
    input: usize,
    reference: &'a [f64],
    tolerance: f64,
) -> Result<CoefficientCheck<'a>> {
    if let Some(a) = case
        .report()
        .assistant
        .iter()
        .find(|a| a.output == output && a.input == input)
    {
        return Ok(CoefficientCheck::from_assistant(a, tolerance));
    }
    let pair = case.pair(Channel::new(output, input))?;
    Ok(CoefficientCheck {
        output,
        input,
        estimate: &pair.test_ar_coefficients,
        reference: Some(reference),
        standard_errors: None,
        tolerance,
        over_limit: None,
        wald: None,
    })
}

fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    std::fs::write(path, bytes).with_context(|| format!("cannot write {}", path.display()))
}

/// The whole subcommand. Returns the files written.
pub fn reproduce(options: &Options) -> Result<Vec<PathBuf>> {
    let start = Instant::now();
    let cases = run_cases(options.quick)?;
    let simulated = start.elapsed();
    let charts = figures(&cases)?;
    std::fs::create_dir_all(&options.out)
        .with_context(|| format!("cannot create {}", options.out.display()))?;
    let mut written = Vec::new();
    for (stem, chart) in &charts {
        let svg = options.out.join(format!("{stem}.svg"));
        write(&svg, chart.svg.as_bytes())?;
        let png = options.out.join(format!("{stem}.png"));
        write(&png, &chart.png)?;
        written.extend([svg, png]);
    }
    let block = tables::block(&cases, options.quick)?;
    match &options.doc {
        Some(doc) => {
            let text = std::fs::read_to_string(doc)
                .with_context(|| format!("cannot read {}", doc.display()))?;
            let updated = tables::replace_block(&text, &block)
                .with_context(|| format!("{}", doc.display()))?;
            write(doc, updated.as_bytes())?;
            written.push(doc.clone());
        }
        None => {
            let path = options.out.join("tables.md");
            write(&path, block.as_bytes())?;
            written.push(path);
        }
    }
    let swept = Instant::now();
    let evaluation = crate::evaluation::evaluate(options.quick)?;
    let sweep_time = swept.elapsed();
    for (stem, chart) in crate::evaluation::charts(&evaluation)? {
        let svg = options.out.join(format!("{stem}.svg"));
        write(&svg, chart.svg.as_bytes())?;
        let png = options.out.join(format!("{stem}.png"));
        write(&png, &chart.png)?;
        written.extend([svg, png]);
    }
    let prefix = if options.evaluation.parent() == Some(options.out.as_path()) {
        ""
    } else {
        "figures/"
    };
    let document = crate::evaluation::document(&evaluation, options.quick, prefix)?;
    let accuracy = crate::estimates::evaluate(options.quick)?;
    let chart = crate::estimates::chart(&accuracy)?;
    for (extension, bytes) in [("svg", chart.svg.as_bytes()), ("png", &chart.png[..])] {
        let path = options
            .out
            .join(format!("{}.{extension}", crate::estimates::CHART));
        write(&path, bytes)?;
        written.push(path);
    }
    let document = crate::estimates::replace_or_append(
        &document,
        &crate::estimates::block(&accuracy, options.quick, prefix),
    )?;
    write(&options.evaluation, document.as_bytes())?;
    let csv = options.evaluation.with_file_name("evaluation-rates.csv");
    write(&csv, crate::evaluation::rates_csv(&evaluation).as_bytes())?;
    written.extend([options.evaluation.clone(), csv]);
    eprintln!(
        "xtask: {} files in {} ({} samples per case; simulation and diagnosis {:.2} s; sweeps \
         of {} runs per cell {:.2} s; total {:.2} s)",
        written.len(),
        options.out.display(),
        cases[0].scenario.simulation.samples,
        simulated.as_secs_f64(),
        evaluation.runs,
        sweep_time.as_secs_f64(),
        start.elapsed().as_secs_f64()
    );
    Ok(written)
}
