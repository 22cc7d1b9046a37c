//! `cargo xtask estimate-accuracy`: how close the channel estimates (issue 24,
//! `docs/method.md` "Estimating a located channel") come to the plant over
//! seeds. Each case is simulated at `N` analysed samples for `runs` seeds
//! (`1 + 2r`, the sweep's data seeds), diagnosed with the configured noise
//! model (no baseline), and every located channel estimated
//! (`scenarios::estimate_located`, the report's own path). The block of
//! `docs/evaluation.md` between the markers and the chart
//! `estimate-accuracy.svg` are generated here; `reproduce-figures` writes the
//! same block at the end of the document it rewrites.

use std::fmt::Write;

use anyhow::{Result, anyhow};
use figures::{Chart, EstimatePoint};
use plant::Mismatch;
use scenarios::{BiasCorrection, Channel, EstimateOptions, EstimateRow, NotEstimated, Scenario};

/// First line of the generated block.
pub const BEGIN: &str = "<!-- estimate-accuracy: begin -->";
/// Last line of the generated block.
pub const END: &str = "<!-- estimate-accuracy: end -->";
/// Runs per case of the full evaluation.
pub const RUNS: usize = 100;
/// Analysed samples of every run.
pub const SAMPLES: usize = 5000;
/// Runs with `--quick`.
pub const QUICK_RUNS: usize = 3;
/// The chart's file stem.
pub const CHART: &str = "estimate-accuracy";

/// A case: a scenario and its name in the document.
struct Case {
    label: &'static str,
    scenario: Scenario,
}

fn cases() -> Result<Vec<Case>> {
    let g21 = Channel::new(1, 0);
    let mut tau = scenarios::builtin("wood-berry-g21-gain")?;
    tau.name = "wood-berry-g21-tau".to_owned();
    tau.mismatches = vec![Mismatch {
        time_constant: 2.0,
        ..Mismatch::none(g21)
    }];
    Ok(vec![
        Case {
            label: "G21 gain × 1.5",
            scenario: scenarios::builtin("wood-berry-g21-gain")?,
        },
        Case {
            label: "G21 τ × 2",
            scenario: tau,
        },
        Case {
            label: "G12 gain × 1.5, G21 τ × 2",
            scenario: scenarios::builtin("wood-berry-g12-gain-g21-tau")?,
        },
        Case {
            label: "healthy plant",
            scenario: scenarios::builtin("wood-berry-healthy")?,
        },
    ])
}

/// One run of one case: what the report's estimates say.
struct Run {
    rows: Vec<EstimateRow>,
    not_estimated: Vec<NotEstimated>,
    /// The channels the Wald rule points at (located or ambiguous).
    candidates: Vec<Channel>,
}

impl Run {
    /// Whether the Wald rule's verdict on `c` is `located` (estimated, or
    /// ill-posed, but not `ambiguous`).
    fn located(&self, c: Channel) -> bool {
        self.rows.iter().any(|r| r.estimate.channel == c)
            || self
                .not_estimated
                .iter()
                .any(|n| n.channel == c && n.kind != "ambiguous")
    }
}

/// Every run of every case.
pub struct Accuracy {
    cases: Vec<(Case, Vec<Run>)>,
    runs: usize,
    samples: usize,
}

fn run_one(scenario: &Scenario, seed: u64, samples: usize) -> Result<Run> {
    let mut scenario = scenario.clone();
    scenario.simulation.seed = seed;
    scenario.simulation.samples = samples;
    let data = scenario.simulate_data()?;
    let window = scenario.window(&data);
    let report = scenarios::diagnose(&scenario.model, &window, None)?;
    let estimates = scenarios::estimate_located(
        &scenario.model,
        &window,
        &report,
        &EstimateOptions::default(),
    )
    .ok_or_else(|| anyhow!("{}: the Wald rule did not run", scenario.name))?;
    Ok(Run {
        rows: estimates.rows,
        not_estimated: estimates.not_estimated,
        candidates: report.located.granger_wald.clone().unwrap_or_default(),
    })
}

/// Runs every case (`QUICK_RUNS` with `quick`), on every core.
pub fn evaluate(quick: bool) -> Result<Accuracy> {
    let runs = if quick { QUICK_RUNS } else { RUNS };
    let samples = if quick { 1000 } else { SAMPLES };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut out = Vec::new();
    for case in cases()? {
        let seeds: Vec<u64> = (0..runs as u64).map(|r| 1 + 2 * r).collect();
        let chunk = seeds.len().div_ceil(threads).max(1);
        let results: Vec<Result<Vec<Run>>> = std::thread::scope(|scope| {
            let handles: Vec<_> = seeds
                .chunks(chunk)
                .map(|part| {
                    let scenario = &case.scenario;
                    scope.spawn(move || {
                        part.iter()
                            .map(|&seed| run_one(scenario, seed, samples))
                            .collect::<Result<Vec<Run>>>()
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().map_err(|_| anyhow!("a run panicked"))?)
                .collect()
        });
        let mut all = Vec::with_capacity(runs);
        for part in results {
            all.extend(part?);
        }
        out.push((case, all));
    }
    Ok(Accuracy {
        cases: out,
        runs,
        samples,
    })
}

fn median(mut values: Vec<f64>) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    Some(if n % 2 == 1 {
        values[n / 2]
    } else {
        (values[n / 2 - 1] + values[n / 2]) / 2.0
    })
}

/// One channel's summary over the runs of a case.
struct Summary {
    channel: Channel,
    mismatch: Mismatch,
    located: usize,
    estimated: usize,
    gain_ratio: Option<f64>,
    tau_ratio: Option<f64>,
    gain_covered: usize,
    tau_covered: usize,
    dead_time_right: usize,
    reasons: Vec<(String, usize)>,
}

fn summaries(case: &Case, runs: &[Run]) -> Vec<Summary> {
    let model = &case.scenario.model.matrix;
    case.scenario
        .mismatches
        .iter()
        .map(|m| {
            let c = m.channel;
            let nominal = model.channel(c).as_fopdt().copied();
            let rows: Vec<&EstimateRow> = runs
                .iter()
                .filter_map(|r| r.rows.iter().find(|row| row.estimate.channel == c))
                .collect();
            let (true_gain, true_tau, true_dead) =
                nominal.map_or((f64::NAN, f64::NAN, f64::NAN), |f| {
                    (
                        f.gain * m.gain,
                        f.time_constant * m.time_constant,
                        f.dead_time + m.dead_time,
                    )
                });
            let mut reasons: Vec<(String, usize)> = Vec::new();
            for n in runs
                .iter()
                .flat_map(|r| r.not_estimated.iter().filter(|n| n.channel == c))
            {
                match reasons.iter_mut().find(|(k, _)| *k == n.kind) {
                    Some((_, count)) => *count += 1,
                    None => reasons.push((n.kind.clone(), 1)),
                }
            }
            Summary {
                channel: c,
                mismatch: *m,
                located: runs.iter().filter(|r| r.located(c)).count(),
                estimated: rows.len(),
                gain_ratio: median(rows.iter().map(|r| r.gain_ratio).collect()),
                tau_ratio: median(rows.iter().map(|r| r.time_constant_ratio).collect()),
                gain_covered: rows
                    .iter()
                    .filter(|r| r.estimate.gain.contains(true_gain))
                    .count(),
                tau_covered: rows
                    .iter()
                    .filter(|r| r.estimate.time_constant.contains(true_tau))
                    .count(),
                dead_time_right: rows
                    .iter()
                    .filter(|r| (r.estimate.dead_time - true_dead).abs() < 1e-9)
                    .count(),
                reasons,
            }
        })
        .collect()
}

/// Estimates of a channel the case leaves healthy, over its runs.
fn false_estimates(case: &Case, runs: &[Run]) -> usize {
    let truth = case.scenario.truth();
    runs.iter()
        .filter(|r| {
            r.rows
                .iter()
                .any(|row| !truth.contains(&row.estimate.channel))
        })
        .count()
}

/// The chart of every estimate against its truth.
pub fn chart(accuracy: &Accuracy) -> Result<Chart> {
    let mut labels = Vec::new();
    let mut points = Vec::new();
    for (case, runs) in &accuracy.cases {
        for m in &case.scenario.mismatches {
            let series = labels.len();
            labels.push(format!("{}: {}", case.label, m.channel));
            for row in runs
                .iter()
                .filter_map(|r| r.rows.iter().find(|row| row.estimate.channel == m.channel))
            {
                let e = &row.estimate;
                let ratio = |i: &scenarios::Interval, model: f64| {
                    [i.value / model, i.low / model, i.high / model]
                };
                points.push(EstimatePoint {
                    series,
                    true_gain: m.gain,
                    gain: ratio(&e.gain, e.model.gain),
                    true_time_constant: m.time_constant,
                    time_constant: ratio(&e.time_constant, e.model.time_constant),
                });
            }
        }
    }
    let labels: Vec<&str> = labels.iter().map(String::as_str).collect();
    Ok(figures::estimate_accuracy(
        &format!(
            "Channel estimates against the plant: Wood-Berry, N = {}, {} runs per case",
            accuracy.samples, accuracy.runs
        ),
        &labels,
        &points,
    )?)
}

/// A median ratio and how far it lies from the plant's, e.g. `1.484 (−1.1 %)`.
fn cell(value: Option<f64>, truth: f64) -> String {
    value.map_or_else(
        || "—".to_owned(),
        |v| {
            let off = 100.0 * (v / truth - 1.0);
            let sign = if off < 0.0 { "−" } else { "+" };
            format!("{v:.3} ({sign}{:.1} %)", off.abs())
        },
    )
}

/// The marked block: a table per case, the chart, the reading.
pub fn block(accuracy: &Accuracy, quick: bool, prefix: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{BEGIN}");
    let _ = writeln!(
        out,
        "## Channel estimates over seeds (issue 24)\n\n\
         <!-- Generated by `cargo xtask estimate-accuracy` (and at the end of \
         `reproduce-figures`); edits are overwritten. -->\n"
    );
    if quick {
        let _ = writeln!(
            out,
            "**Quick mode**: for the tests only; the numbers say nothing.\n"
        );
    }
    let all_rows = || {
        accuracy
            .cases
            .iter()
            .flat_map(|(_, runs)| runs.iter().flat_map(|r| &r.rows))
    };
    let estimates = all_rows().count();
    let applied = all_rows()
        .filter(|r| matches!(r.estimate.bias_correction, BiasCorrection::SplitHalf { .. }))
        .count();
    let _ = writeln!(
        out,
        "{runs} runs per case (data seeds `1 + 2r`), N = {n} analysed samples, the paper's MPC, \
         the configured noise model as the noise reference (no baseline); every channel the \
         Wald rule locates is estimated as the report does (`scenarios::estimate_located`, \
         `docs/method.md` *Estimating a located channel*). Ratios are estimate / model; \
         *coverage* counts the runs whose 95 % interval contains the plant's value, among the \
         runs that gave an estimate. A channel the rule calls `ambiguous`, or a fit that is \
         ill-posed, gives a reason instead (*not estimated*). `K` and `τ` carry the split-half \
         bias correction (the default), applied on {applied} of the {estimates} estimates.\n",
        runs = accuracy.runs,
        n = accuracy.samples,
    );
    let _ = writeln!(
        out,
        "| case | channel | plant / model (K, τ) | located | estimated | median K ratio | median τ ratio | K coverage | τ coverage | dead time right | not estimated | estimates of a healthy channel |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for (case, runs) in &accuracy.cases {
        let false_runs = false_estimates(case, runs);
        let rows = summaries(case, runs);
        if rows.is_empty() {
            let _ = writeln!(
                out,
                "| {} | — | — | {} | {} | — | — | — | — | — | — | {false_runs} of {} runs |",
                case.label,
                runs.iter().filter(|r| !r.candidates.is_empty()).count(),
                runs.iter().map(|r| r.rows.len()).sum::<usize>(),
                runs.len()
            );
            continue;
        }
        for s in rows {
            let reasons = if s.reasons.is_empty() {
                "—".to_owned()
            } else {
                s.reasons
                    .iter()
                    .map(|(k, n)| format!("{k} {n}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let _ = writeln!(
                out,
                "| {} | {} | {}, {} | {} | {} | {} | {} | {} of {} | {} of {} | {} of {} | {reasons} | {false_runs} of {} runs |",
                case.label,
                s.channel,
                s.mismatch.gain,
                s.mismatch.time_constant,
                s.located,
                s.estimated,
                cell(s.gain_ratio, s.mismatch.gain),
                cell(s.tau_ratio, s.mismatch.time_constant),
                s.gain_covered,
                s.estimated,
                s.tau_covered,
                s.estimated,
                s.dead_time_right,
                s.estimated,
                runs.len()
            );
        }
    }
    let _ = writeln!(out);
    for (case, runs) in &accuracy.cases {
        for s in summaries(case, runs) {
            if let Some((_, n)) = s.reasons.iter().find(|(k, _)| k == "ambiguous") {
                let _ = writeln!(
                    out,
                    "- {}: the Wald rule calls {} `ambiguous` on {n} of {} runs, and there it has \
                     no estimate: the corrected model leaves that output as the data found it, \
                     rather than correct a channel the location did not single out.",
                    case.label,
                    s.channel,
                    runs.len()
                );
            }
        }
        if case.scenario.mismatches.is_empty() {
            let _ = writeln!(
                out,
                "- {}: {} of {} runs estimate any channel.",
                case.label,
                runs.iter().filter(|r| !r.rows.is_empty()).count(),
                runs.len()
            );
        }
    }
    let _ = writeln!(
        out,
        "\n![Estimates against the plant]({prefix}{CHART}.svg)\n"
    );
    let _ = writeln!(out, "{END}");
    out
}

/// `text` with the marked block replaced by `block`, or `block` appended when
/// `text` has none.
pub fn replace_or_append(text: &str, block: &str) -> Result<String> {
    let Some(start) = text.find(BEGIN) else {
        return Ok(format!("{}\n\n{}", text.trim_end(), block.trim_end()) + "\n");
    };
    let end = text[start..]
        .find(END)
        .map(|e| start + e + END.len())
        .ok_or_else(|| anyhow!("the block opened by `{BEGIN}` has no `{END}` line"))?;
    Ok(format!(
        "{}{}{}",
        &text[..start],
        block.trim_end(),
        &text[end..]
    ))
}
