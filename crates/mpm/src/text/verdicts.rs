//! The verdict lines per output and the located sets with their verdicts.

use super::*;

/// `G12` / `G11, G12` from an output and its inputs.
pub(super) fn verdict_channels(output: usize, inputs: &[usize]) -> String {
    let list: Vec<Channel> = inputs.iter().map(|&j| Channel::new(output, j)).collect();
    channels(&list)
}

pub(super) fn verdict_word(v: &causality::OutputVerdict) -> &'static str {
    match v.verdict {
        causality::Verdict::Ambiguous => "ambiguous — collect more data",
        other => other.name(),
    }
}

/// One line per output and method: the channels, the margin and the verdict, e.g.
/// `y1: Wald: G12 (Wald 35.6 vs 35.4 for G11: ambiguous — collect more data)`.
pub(super) fn verdict_lines(
    out: &mut dyn Write,
    model: &ModelSpec,
    report: &Report,
) -> io::Result<()> {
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

/// A located set as a reader must take it: the channels of outputs whose
/// verdict is `located`, and for an `ambiguous` output its candidates as
/// `G21|G22?` (one of these, or none: collect more data; `y2?` without
/// candidates), by output; `none`
/// when neither, `not computed` when the method did not run.
pub(super) fn located_with_verdict(
    list: &Option<Vec<Channel>>,
    verdicts: &Option<Vec<causality::OutputVerdict>>,
    outputs: &[String],
) -> String {
    let Some(list) = list else {
        return "not computed".to_owned();
    };
    let ambiguous: Vec<&causality::OutputVerdict> = verdicts
        .iter()
        .flatten()
        .filter(|v| v.verdict == causality::Verdict::Ambiguous)
        .collect();
    let mut parts: Vec<(usize, String)> = list
        .iter()
        .filter(|c| !ambiguous.iter().any(|v| v.output == c.output))
        .map(|c| (c.output, c.to_string()))
        .collect();
    for v in ambiguous {
        let names: Vec<String> = v
            .inputs
            .iter()
            .map(|&j| Channel::new(v.output, j).to_string())
            .collect();
        let shown = if names.is_empty() {
            // No candidate input (an MQI rule): the output.
            format!(
                "{}?",
                outputs.get(v.output).map_or("output", String::as_str)
            )
        } else {
            format!("{}?", names.join("|"))
        };
        parts.push((v.output, shown));
    }
    parts.sort_by_key(|(output, _)| *output);
    if parts.is_empty() {
        "none".to_owned()
    } else {
        parts
            .into_iter()
            .map(|(_, s)| s)
            .collect::<Vec<_>>()
            .join(", ")
    }
}
