//! The statistics every report shows: the Granger tables, the assistant model,
//! the other methods and the located channels.

use super::*;

/// The statistics every report shows: Granger tests, assistant model, decussation
/// and the located channels.
pub(super) fn analysis_body(
    out: &mut dyn Write,
    model: &ModelSpec,
    report: &Report,
) -> io::Result<()> {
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
        located_with_verdict(
            &report.located.granger,
            &report.verdicts.granger,
            &report.outputs
        ),
        located_with_verdict(
            &report.located.granger_wald,
            &report.verdicts.granger_wald,
            &report.outputs
        ),
        located_with_verdict(
            &report.located.decussation,
            &report.verdicts.decussation,
            &report.outputs
        )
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
    super::estimates::write_estimates(out, report)?;
    for note in &report.notes {
        writeln!(out, "Note: {note}")?;
    }
    Ok(())
}

/// The joint Granger rule, the partial correlation and the leave-one-out MQI.
pub(super) fn other_methods(out: &mut dyn Write, report: &Report) -> io::Result<()> {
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
