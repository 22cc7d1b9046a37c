//! The charts of a diagnosis report (feature `report`): for every (output,
//! input) pair the variance against order and the AR coefficients against the
//! noise reference, and one chart of the Wald statistics, each named by channel
//! and tags (`G21-y2-u1-variance`), so users look at their own plant the way the
//! paper looks at Wood-Berry. `mpm diagnose --out` writes them; the Python
//! front returns their SVG.

use plant::Channel;
use scenarios::{ModelSpec, Report};

use crate::{Chart, CoefficientCheck, FigureError, Names};

/// A tag as a file-name part: letters, digits, `.`, `-` and `_` kept, anything
/// else `_`.
fn file_part(tag: &str) -> String {
    tag.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// `G21-y2-u1` for output 2 and input 1 (0-based 1 and 0), prefixed when asked.
pub fn pair_stem(prefix: Option<&str>, model: &ModelSpec, channel: Channel) -> String {
    let stem = format!(
        "{}-{}-{}",
        file_part(&channel.to_string()),
        file_part(&model.output_names[channel.output]),
        file_part(&model.input_names[channel.input])
    );
    match prefix {
        Some(p) => format!("{}-{stem}", file_part(p)),
        None => stem,
    }
}

/// The reference of `output`: the assistant model's when the output had a causal
/// pair, else the model's configured noise (the same expansion the diagnosis
/// uses), else none (a baseline-fitted reference exists only inside the
/// diagnosis of causal pairs).
fn reference(model: &ModelSpec, report: &Report, output: usize) -> Option<Vec<f64>> {
    let test_order = model.analysis.granger.test_order;
    report
        .assistant
        .iter()
        .find(|a| a.output == output)
        .map(|a| a.reference.clone())
        .or_else(|| {
            model
                .noise
                .as_ref()
                .map(|noise| noise.filters()[output].ar_expansion(test_order))
        })
}

/// Every chart of `report`, each with its file stem; stems start with `prefix`
/// when given (`mpm run` writes several scenarios into one folder).
pub fn report_charts(
    prefix: Option<&str>,
    model: &ModelSpec,
    report: &Report,
) -> Result<Vec<(String, Chart)>, FigureError> {
    let mut charts = Vec::new();
    let names = Names {
        inputs: &model.input_names,
        outputs: &model.output_names,
    };
    let settings = &model.analysis.granger;
    let references: Vec<Option<Vec<f64>>> = (0..model.output_names.len())
        .map(|i| reference(model, report, i))
        .collect();
    for pair in &report.granger {
        let (o, i) = (pair.output, pair.input);
        let stem = pair_stem(prefix, model, pair.channel());
        let title = format!("{}: {}", report.scenario, names.channel(pair.channel()));
        let variance = crate::variance_orders(&title, names, &[pair])?;
        charts.push((format!("{stem}-variance"), variance));
        let check = match report
            .assistant
            .iter()
            .find(|a| a.output == o && a.input == i)
        {
            Some(a) => CoefficientCheck::from_assistant(a, settings.coefficient_tolerance),
            None => CoefficientCheck {
                output: o,
                input: i,
                estimate: &pair.test_ar_coefficients,
                reference: references[o].as_deref(),
                standard_errors: None,
                tolerance: settings.coefficient_tolerance,
                over_limit: None,
                wald: None,
            },
        };
        let coefficients = crate::coefficients_vs_reference(&title, names, check)?;
        charts.push((format!("{stem}-coefficients"), coefficients));
    }
    let wald = crate::wald_statistics(
        &format!("{}: assistant noise model, Wald rule", report.scenario),
        names,
        &report.assistant,
        settings.alpha,
    )?;
    let stem = match prefix {
        Some(p) => format!("{}-wald", file_part(p)),
        None => "wald".to_owned(),
    };
    charts.push((stem, wald));
    Ok(charts)
}

#[cfg(test)]
mod tests {
    use super::file_part;

    #[test]
    fn tags_become_safe_file_names() {
        assert_eq!(file_part("FIC-101.PV"), "FIC-101.PV");
        assert_eq!(file_part("reflux/flow rate"), "reflux_flow_rate");
        assert_eq!(file_part("G10,2"), "G10_2");
    }
}
