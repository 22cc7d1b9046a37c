//! The diagnosis after the data screen: outputs the screen made untestable are
//! left out of every method and reported `not tested`; outputs it weakened get
//! no confident location.

use causality::{OutputVerdict, Verdict};
use signal::Channel;

use super::diagnose::channel_names;
use super::{Report, diagnose};
use crate::error::ScenarioError;
use crate::format::ModelSpec;
use crate::recorded::ScreenVerdicts;
use crate::window::Window;

/// [`diagnose()`] with the screen's verdicts: every method runs on the outputs
/// that stay (decussation and the leave-one-out MQI, which need every output's
/// whitening, are not computed when one is left out); each untested output gets
/// a `not tested` verdict in every method and a note with the reason; a weakened
/// output's channels leave the `located` lists and its `located` verdicts become
/// `ambiguous`, with a note.
pub fn diagnose_screened(
    model: &ModelSpec,
    data: &Window,
    baseline: Option<&Window>,
    screen: &ScreenVerdicts,
) -> Result<Report, ScenarioError> {
    let outputs = model.output_names.len();
    let untested: Vec<usize> = (0..outputs)
        .filter(|i| screen.untested.iter().any(|u| u.output == *i))
        .collect();
    let mut report = if untested.is_empty() {
        diagnose(model, data, baseline)?
    } else {
        let keep: Vec<usize> = (0..outputs).filter(|i| !untested.contains(i)).collect();
        if keep.is_empty() {
            return Err(ScenarioError::Data(format!(
                "every output ({}) is untestable after the data screen: nothing can be tested \
                 ({})",
                model.output_names.join(", "),
                screen
                    .untested
                    .iter()
                    .map(|u| format!("{}: {}", model.output_names[u.output], u.reason))
                    .collect::<Vec<_>>()
                    .join("; ")
            )));
        }
        let sub_model = model.with_outputs(&keep)?;
        let sub_base = baseline.map(|b| b.with_outputs(&keep));
        let mut report = diagnose(&sub_model, &data.with_outputs(&keep), sub_base.as_ref())?;
        widen_outputs(&mut report, model, &keep);
        report
    };
    for u in &screen.untested {
        report.notes.push(format!(
            "output {} ({}) is not tested: {}",
            u.output + 1,
            model.output_names[u.output],
            u.reason
        ));
    }
    if !untested.is_empty() {
        add_not_tested(&mut report, &untested);
    }
    for w in &screen.weakened {
        if untested.contains(&w.output) {
            continue;
        }
        weaken(&mut report, w.output);
        report.notes.push(format!(
            "output {} ({}): {}",
            w.output + 1,
            model.output_names[w.output],
            w.reason
        ));
    }
    // Estimated last, from the final verdicts (a weakened output locates nothing).
    report.estimates = super::estimate_located(model, data, &report, &model.analysis.estimates);
    Ok(report)
}

/// Every located list and verdict list of the report, for one edit.
fn for_each_list(
    report: &mut Report,
    mut channels: impl FnMut(&mut Vec<Channel>),
    mut verdicts: impl FnMut(&mut Vec<OutputVerdict>),
) {
    let l = &mut report.located;
    for list in [
        &mut l.granger,
        &mut l.granger_wald,
        &mut l.decussation,
        &mut l.granger_joint,
        &mut l.decussation_loo,
        &mut l.partial_correlation,
    ]
    .into_iter()
    .flatten()
    {
        channels(list);
    }
    let v = &mut report.verdicts;
    verdicts(&mut v.f_test);
    for list in [
        &mut v.granger,
        &mut v.granger_wald,
        &mut v.granger_joint,
        &mut v.decussation,
        &mut v.decussation_loo,
        &mut v.partial_correlation,
    ]
    .into_iter()
    .flatten()
    {
        verdicts(list);
    }
    if let Some(joint) = &mut report.joint {
        channels(&mut joint.located);
        verdicts(&mut joint.verdicts);
    }
    if let Some(partial) = &mut report.partial_correlation {
        channels(&mut partial.located);
        verdicts(&mut partial.verdicts);
    }
}

/// Output numbers of a diagnosis on the outputs `keep` back to the model's.
fn widen_outputs(report: &mut Report, model: &ModelSpec, keep: &[usize]) {
    let to = |i: &mut usize| *i = keep[*i];
    report.granger.iter_mut().for_each(|p| to(&mut p.output));
    report.assistant.iter_mut().for_each(|p| to(&mut p.output));
    report.mismatched_outputs.iter_mut().for_each(to);
    report.not_located.granger.iter_mut().for_each(to);
    report.not_located.granger_wald.iter_mut().for_each(to);
    if let Some(joint) = &mut report.joint {
        for o in &mut joint.outputs {
            to(&mut o.output);
            o.blocks.iter_mut().for_each(|b| to(&mut b.output));
        }
    }
    if let Some(partial) = &mut report.partial_correlation {
        partial.channels.iter_mut().for_each(|c| to(&mut c.output));
    }
    // The located lists of the joint and partial results are the report's own
    // lists' sources: both are edited once through `for_each_list`.
    for_each_list(
        report,
        |list| list.iter_mut().for_each(|c| to(&mut c.output)),
        |list| list.iter_mut().for_each(|v| to(&mut v.output)),
    );
    if report.decussation.is_some() || report.leave_one_out.is_some() {
        report.notes.push(
            "decussation and the leave-one-out MQI whiten and compare every output \
             together: with an output not tested they were not computed"
                .to_owned(),
        );
    }
    report.decussation = None;
    report.leave_one_out = None;
    report.located.decussation = None;
    report.located.decussation_loo = None;
    report.verdicts.decussation = None;
    report.verdicts.decussation_loo = None;
    report.outputs = model.output_names.clone();
    report.channels = channel_names(model);
}

/// A `not tested` verdict for each of `untested` in every verdict list.
fn add_not_tested(report: &mut Report, untested: &[usize]) {
    for_each_list(
        report,
        |_| {},
        |list| {
            for &output in untested {
                list.push(OutputVerdict {
                    output,
                    verdict: Verdict::NotTested,
                    inputs: Vec::new(),
                    margin: None,
                });
            }
            list.sort_by_key(|v| v.output);
        },
    );
}

/// No confident location from `output`: its channels leave the located lists
/// and `located` becomes `ambiguous`.
fn weaken(report: &mut Report, output: usize) {
    for_each_list(
        report,
        |list| list.retain(|c| c.output != output),
        |list| {
            for v in list.iter_mut().filter(|v| v.output == output) {
                if v.verdict == Verdict::Located {
                    v.verdict = Verdict::Ambiguous;
                }
            }
        },
    );
}
