//! The readable reports `mpm run` and `mpm diagnose` print.

use std::io::{self, Write};

use plant::Channel;
use scenarios::{ModelSpec, Report, Scenario};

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
fn located(list: &Option<Vec<Channel>>) -> String {
    list.as_deref()
        .map_or_else(|| "not computed".to_owned(), channels)
}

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

/// The statistics every report shows: Granger tests, assistant model, decussation
/// and the located channels.
fn analysis_body(out: &mut dyn Write, model: &ModelSpec, report: &Report) -> io::Result<()> {
    let settings = &model.analysis.granger;
    // Bonferroni over the pairs actually tested (untestable inputs are left out).
    let pairs = report.granger.len();
    writeln!(
        out,
        "Granger tests at order {} (F-test, Bonferroni α = {}/{pairs}; `band` is the paper's limit rule):",
        settings.test_order, settings.alpha
    )?;
    let mut rows = vec![vec![
        "channel".to_owned(),
        "σ²_AR".to_owned(),
        "σ²_ARX".to_owned(),
        "index".to_owned(),
        "F".to_owned(),
        "p-value".to_owned(),
        "causal".to_owned(),
        "band".to_owned(),
    ]];
    for pair in &report.granger {
        let sweep = &pair.sweep;
        let at = sweep
            .orders
            .iter()
            .position(|&n| n == settings.test_order)
            .unwrap_or(sweep.orders.len().saturating_sub(1));
        rows.push(vec![
            Channel::new(pair.output, pair.input).to_string(),
            format!("{:.4}", sweep.ar_variance[at]),
            format!("{:.4}", sweep.full.residual_variance[at]),
            format!("{:.4}", sweep.full.index[at]),
            format!("{:.2}", sweep.full.f_stat[at]),
            p_value(sweep.full.p_value[at]),
            yes(pair.causal),
            yes(pair.band_causal),
        ]);
    }
    table(out, &rows)?;
    let mut bands = Vec::new();
    for (i, name) in model.output_names.iter().enumerate() {
        if let Some(pair) = report.granger.iter().find(|p| p.output == i) {
            bands.push(format!("{name} [{:.4}, {:.4}]", pair.band[0], pair.band[1]));
        }
    }
    writeln!(
        out,
        "  limit bands (AR-variance benchmark ± {}σ): {}",
        settings.band_z,
        bands.join(", ")
    )?;

    if !report.assistant.is_empty() {
        writeln!(
            out,
            "Assistant noise model of the causal pairs (AR part of ARX({}) vs the noise reference):",
            settings.test_order
        )?;
        let mut rows = vec![vec![
            "channel".to_owned(),
            format!("over_limit (>{})", settings.coefficient_tolerance),
            "paper rule".to_owned(),
            "Wald W".to_owned(),
            "p".to_owned(),
            "Wald rule".to_owned(),
        ]];
        for a in &report.assistant {
            rows.push(vec![
                Channel::new(a.output, a.input).to_string(),
                a.over_limit.to_string(),
                yes(a.located_paper),
                format!("{:.2}", a.wald),
                p_value(a.wald_p),
                yes(a.located_wald),
            ]);
        }
        table(out, &rows)?;
    }

    if let Some(d) = &report.decussation {
        {
            let settings = &model.analysis.decussation;
            let mqi: Vec<String> = model
                .output_names
                .iter()
                .zip(&d.mqi)
                .map(|(name, m)| format!("{name} {m:.4}"))
                .collect();
            writeln!(
                out,
                "Decussation: MQI {} (row abnormal below {}); CAID now / baseline (column abnormal when it moves by more than {}):",
                mqi.join(", "),
                settings.mqi_threshold,
                settings.caid_threshold
            )?;
            let mut rows = vec![{
                let mut header = vec![String::new()];
                header.extend(model.input_names.iter().cloned());
                header
            }];
            for (i, name) in model.output_names.iter().enumerate() {
                let mut row = vec![format!("ds_{name}")];
                for j in 0..model.input_names.len() {
                    row.push(format!(
                        "{:+.4} / {:+.4}",
                        d.caid[i][j], d.caid_baseline[i][j]
                    ));
                }
                rows.push(row);
            }
            table(out, &rows)?;
        }
    }
    let mismatched: Vec<&str> = report
        .mismatched_outputs
        .iter()
        .filter_map(|&o| model.output_names.get(o).map(String::as_str))
        .collect();
    writeln!(
        out,
        "Mismatched outputs (some causal pair): {}",
        if mismatched.is_empty() {
            "none".to_owned()
        } else {
            mismatched.join(", ")
        }
    )?;
    writeln!(
        out,
        "Located: Granger + paper rule: {}; Granger + Wald rule: {}; decussation: {}",
        located(&report.located.granger),
        located(&report.located.granger_wald),
        located(&report.located.decussation)
    )?;
    for (rule, outputs) in [
        ("paper rule", &report.not_located.granger),
        ("Wald rule", &report.not_located.granger_wald),
    ] {
        if !outputs.is_empty() {
            let names: Vec<&str> = outputs
                .iter()
                .filter_map(|&o| model.output_names.get(o).map(String::as_str))
                .collect();
            writeln!(
                out,
                "Mismatched, input not located by the {rule}: {}",
                names.join(", ")
            )?;
        }
    }
    other_methods(out, report)?;
    verdict_lines(out, model, report)?;
    crate::estimates_text::write_estimates(out, report)?;
    for note in &report.notes {
        writeln!(out, "Note: {note}")?;
    }
    Ok(())
}

/// The joint Granger rule, the partial correlation and the leave-one-out MQI.
fn other_methods(out: &mut dyn Write, report: &Report) -> io::Result<()> {
    if let Some(joint) = &report.joint {
        writeln!(
            out,
            "Joint Granger rule (one ARX per output on every input's block; F of each block given the others, Bonferroni α/{}):",
            joint.outputs.len() * joint.outputs.first().map_or(0, |o| o.blocks.len())
        )?;
        let mut rows = vec![vec![
            "channel".to_owned(),
            "F".to_owned(),
            "p-value".to_owned(),
            "causal".to_owned(),
            "noise check W".to_owned(),
            "p".to_owned(),
        ]];
        for o in &joint.outputs {
            for b in &o.blocks {
                rows.push(vec![
                    Channel::new(b.output, b.input).to_string(),
                    format!("{:.2}", b.f_stat),
                    p_value(b.p_value),
                    yes(b.causal),
                    o.wald.map_or("-".to_owned(), |w| format!("{w:.2}")),
                    o.wald_p.map_or("-".to_owned(), p_value),
                ]);
            }
        }
        table(out, &rows)?;
    }
    if let Some(pc) = &report.partial_correlation {
        writeln!(
            out,
            "Partial correlation (Badwe et al. 2009, our reading: AR pre-whitening by ds_i's filter, u_j at lag d+1 given the other inputs; Fisher z, Bonferroni):"
        )?;
        let mut rows = vec![vec![
            "channel".to_owned(),
            "lag".to_owned(),
            "r".to_owned(),
            "z".to_owned(),
            "p-value".to_owned(),
            "significant".to_owned(),
        ]];
        for c in &pc.channels {
            rows.push(vec![
                Channel::new(c.output, c.input).to_string(),
                c.lag.to_string(),
                format!("{:+.4}", c.r),
                format!("{:+.2}", c.z),
                p_value(c.p_value),
                yes(c.significant),
            ]);
        }
        table(out, &rows)?;
    }
    if let Some(loo) = &report.leave_one_out {
        writeln!(
            out,
            "Leave-one-out MQI (channel moved into the disturbance, disturbance model refitted): MQI refit {}",
            loo.mqi_refit
                .iter()
                .map(|m| format!("{m:.4}"))
                .collect::<Vec<_>>()
                .join(", ")
        )?;
        let mut rows = vec![vec!["channel".to_owned(), "MQI without it".to_owned()]];
        for (i, row) in loo.mqi.iter().enumerate() {
            for (j, m) in row.iter().enumerate() {
                rows.push(vec![Channel::new(i, j).to_string(), format!("{m:.4}")]);
            }
        }
        table(out, &rows)?;
    }
    Ok(())
}

/// `G12` / `G11, G12` from an output and its inputs.
fn verdict_channels(output: usize, inputs: &[usize]) -> String {
    let list: Vec<Channel> = inputs.iter().map(|&j| Channel::new(output, j)).collect();
    channels(&list)
}

fn verdict_word(v: &causality::OutputVerdict) -> &'static str {
    match v.verdict {
        causality::Verdict::Ambiguous => "ambiguous — collect more data",
        other => other.name(),
    }
}

/// One line per output and method: the channels, the margin and the verdict, e.g.
/// `y1: Wald: G12 (Wald 35.6 vs 35.4 for G11: ambiguous — collect more data)`.
fn verdict_lines(out: &mut dyn Write, model: &ModelSpec, report: &Report) -> io::Result<()> {
    let name = |o: usize| {
        model
            .output_names
            .get(o)
            .cloned()
            .unwrap_or_else(|| format!("y{}", o + 1))
    };
    writeln!(
        out,
        "Verdicts per output (margins: F-type tests in decades of p from the corrected α; Wald the ratio of the two smallest W; MQI rules in MQI units):"
    )?;
    let v = &report.verdicts;
    let methods: [(&str, &str, Option<&Vec<causality::OutputVerdict>>); 6] = [
        ("F-test", "decades", Some(&v.f_test)),
        ("paper rule", "coefficients", v.granger.as_ref()),
        ("joint rule", "decades", v.granger_joint.as_ref()),
        (
            "partial correlation",
            "decades",
            v.partial_correlation.as_ref(),
        ),
        ("decussation", "MQI/CAID", v.decussation.as_ref()),
        ("leave-one-out MQI", "MQI", v.decussation_loo.as_ref()),
    ];
    if let Some(wald) = &v.granger_wald {
        for w in wald {
            if w.verdict == causality::Verdict::NotTested {
                writeln!(
                    out,
                    "  {}: Wald rule: not tested (the data screen; see the notes)",
                    name(w.output)
                )?;
                continue;
            }
            let mut candidates: Vec<&causality::AssistantPair> = report
                .assistant
                .iter()
                .filter(|a| a.output == w.output)
                .collect();
            candidates.sort_by(|a, b| a.wald.total_cmp(&b.wald));
            let detail = match candidates.as_slice() {
                [best, second, ..] => format!(
                    "Wald {:.1} vs {:.1} for {}",
                    best.wald,
                    second.wald,
                    Channel::new(second.output, second.input)
                ),
                [best] => format!("Wald {:.1}, p {}", best.wald, p_value(best.wald_p)),
                [] => "no causal input".to_owned(),
            };
            let pick = candidates.first().map_or("none".to_owned(), |b| {
                Channel::new(b.output, b.input).to_string()
            });
            writeln!(
                out,
                "  {}: Wald rule: {} ({detail}: {})",
                name(w.output),
                if w.verdict == causality::Verdict::Ambiguous {
                    verdict_channels(w.output, &w.inputs)
                } else {
                    pick
                },
                verdict_word(w)
            )?;
        }
    }
    for (method, unit, verdicts) in methods {
        for verdict in verdicts.into_iter().flatten() {
            if verdict.verdict == causality::Verdict::NotTested {
                writeln!(
                    out,
                    "  {}: {method}: not tested (the data screen; see the notes)",
                    name(verdict.output)
                )?;
                continue;
            }
            writeln!(
                out,
                "  {}: {method}: {} ({}{})",
                name(verdict.output),
                verdict_channels(verdict.output, &verdict.inputs),
                verdict_word(verdict),
                verdict
                    .margin
                    .map_or(String::new(), |m| format!(", margin {m:.3} {unit}"))
            )?;
        }
    }
    Ok(())
}

/// A located set with `[ambiguous]` when some output's verdict is ambiguous.
fn located_with_verdict(
    list: &Option<Vec<Channel>>,
    verdicts: &Option<Vec<causality::OutputVerdict>>,
) -> String {
    let ambiguous = verdicts
        .iter()
        .flatten()
        .any(|v| v.verdict == causality::Verdict::Ambiguous);
    let base = located(list);
    if ambiguous {
        format!("{base} [ambiguous]")
    } else {
        base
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
            located_with_verdict(&report.located.granger, &report.verdicts.granger),
            located_with_verdict(&report.located.granger_wald, &report.verdicts.granger_wald),
            located_with_verdict(
                &report.located.granger_joint,
                &report.verdicts.granger_joint,
            ),
            located_with_verdict(
                &report.located.partial_correlation,
                &report.verdicts.partial_correlation,
            ),
            located_with_verdict(&report.located.decussation, &report.verdicts.decussation),
            located_with_verdict(
                &report.located.decussation_loo,
                &report.verdicts.decussation_loo,
            ),
            paper.map_or("-".to_owned(), |p| p.granger.to_owned()),
            paper.map_or("-".to_owned(), |p| p.decussation.to_owned()),
        ]);
    }
    writeln!(
        out,
        "Summary: located channels by method ([ambiguous]: some output's verdict is ambiguous)"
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

/// What the diagnosis read and how: files, tags, channels, settings, segments.
fn header(out: &mut dyn Write, report: &Report) -> io::Result<()> {
    writeln!(out, "mpm {}", report.version)?;
    if let Some(files) = &report.files {
        write!(out, "model {}, data {}", files.model, files.data)?;
        if let Some(b) = &files.baseline {
            write!(out, ", baseline {b}")?;
        }
        writeln!(out)?;
    }
    writeln!(
        out,
        "inputs: {}; outputs: {}",
        report.inputs.join(", "),
        report.outputs.join(", ")
    )?;
    let channels: Vec<String> = report
        .channels
        .iter()
        .map(|c| format!("{} = {} → {}", c.name, c.input, c.output))
        .collect();
    writeln!(out, "channels: {}", channels.join(", "))?;
    let s = &report.settings;
    let opt = |v: Option<usize>| v.map_or_else(|| "-".to_owned(), |v| v.to_string());
    writeln!(
        out,
        "settings: skip {}, baseline skip {}, from {}, to {}, settling {} samples, α {}, test order {}, max order {}, L {}, window {}, mean {}",
        opt(s.skip),
        opt(s.baseline_skip),
        s.from.as_deref().unwrap_or("-"),
        s.to.as_deref().unwrap_or("-"),
        opt(s.settling_samples),
        s.alpha,
        s.test_order,
        s.max_order,
        s.largest_lag,
        s.lag_window,
        s.mean
    )?;
    if let Some(segments) = &report.segments {
        let mut files = vec![("data", &segments.data)];
        if let Some(b) = &segments.baseline {
            files.push(("baseline", b));
        }
        for (which, r) in files {
            writeln!(
                out,
                "{which}: {} rows read, {} analysed in {} segments ({} dropped as shorter than {} rows); lost: {} with a missing value, {} samples in gaps, {} settling, {} skipped, {} in short segments",
                r.rows,
                r.rows_used,
                r.used.len(),
                r.dropped.len(),
                r.min_segment_rows,
                r.lost.missing_value,
                r.lost.gap_samples,
                r.lost.settling,
                r.lost.skip,
                r.lost.short_segments
            )?;
            for (n, seg) in r.used.iter().enumerate() {
                let cause = match which {
                    "data" => screen_cause(report, seg.first_line),
                    _ => String::new(),
                };
                writeln!(
                    out,
                    "  segment {}: lines {}–{}, {} rows, {} analysed{cause}",
                    n + 1,
                    seg.first_line,
                    seg.last_line,
                    seg.rows,
                    seg.rows_used
                )?;
            }
            for seg in &r.dropped {
                writeln!(
                    out,
                    "  dropped: lines {}–{}, {} rows (too short)",
                    seg.first_line, seg.last_line, seg.rows
                )?;
            }
        }
    }
    if let Some(rows) = &report.quality {
        screen_summary(out, rows)?;
    }
    for u in &report.untestable_inputs {
        writeln!(out, "not testable: {} — {}", u.name, u.reason)?;
    }
    Ok(())
}

/// `screen: TI-1: 1 spike (line 4002); AI-2: 1440 flatline (lines 3002–4441)`:
/// per column and kind, the cells and the lines of the first stretch.
fn screen_summary(out: &mut dyn Write, rows: &[quality::QualityRow]) -> io::Result<()> {
    if rows.is_empty() {
        return writeln!(out, "screen: nothing found");
    }
    writeln!(
        out,
        "screen (cells per column and kind; every stretch is in the JSON `quality`):"
    )?;
    let mut columns: Vec<&str> = Vec::new();
    for row in rows {
        if !columns.contains(&row.column.as_str()) {
            columns.push(&row.column);
        }
    }
    for column in columns {
        let mut kinds: Vec<quality::Kind> = Vec::new();
        for row in rows.iter().filter(|r| r.column == column) {
            if !kinds.contains(&row.kind) {
                kinds.push(row.kind);
            }
        }
        let parts: Vec<String> = kinds
            .iter()
            .map(|&kind| {
                let of_kind: Vec<_> = rows
                    .iter()
                    .filter(|r| r.column == column && r.kind == kind)
                    .collect();
                if kind.is_column_kind() {
                    return format!("{} (the whole column)", kind.name());
                }
                let cells: usize = of_kind.iter().map(|r| r.count).sum();
                let first = of_kind[0];
                let lines = if first.first_line == first.last_line {
                    format!("line {}", first.first_line)
                } else {
                    format!("lines {}–{}", first.first_line, first.last_line)
                };
                let more = if of_kind.len() > 1 {
                    format!(", first of {} stretches", of_kind.len())
                } else {
                    String::new()
                };
                format!("{cells} {} ({lines}{more})", kind.name())
            })
            .collect();
        writeln!(out, "  {column}: {}", parts.join(", "))?;
    }
    Ok(())
}

/// ` (starts after the screened TI-1 spike, line 4002)` when a screened stretch
/// of the data ends on the line before a segment's first line.
fn screen_cause(report: &Report, first_line: usize) -> String {
    let Some(rows) = &report.quality else {
        return String::new();
    };
    let causes: Vec<String> = rows
        .iter()
        .filter(|r| !r.kind.is_column_kind() && r.last_line + 1 == first_line)
        .map(|r| format!("{} {} on line {}", r.column, r.kind.name(), r.last_line))
        .collect();
    if causes.is_empty() {
        String::new()
    } else {
        format!(" (starts after the screened {})", causes.join(", "))
    }
}
