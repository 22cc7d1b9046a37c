//! The diagnosis of one window by every method into the [`Report`].

use causality::{CausalityError, Diagnosis, NoiseReference, Problem, ReferenceKind, SeriesNames};
use signal::{Channel, Panel};

use super::inputs::{InputMap, RemapInputs};
use super::methods::{self, Context, MethodRun};
use super::types::{ChannelName, LocatedReport, Report, SettingsReport, VerdictsReport};
use crate::error::ScenarioError;
use crate::format::ModelSpec;
use crate::window::Window;

/// Diagnoses `data` against `model` by every method. The noise reference of the
/// assistant model and the whitening of the MQI are the configured noise model
/// when the model has one, else the baseline's; without either, the Granger tests
/// still run and the report says what could not be computed. Decussation needs
/// the baseline (its CAID reference). An auxiliary method (joint rule, partial
/// correlation, decussation, leave-one-out) that cannot run on the data is a note,
/// never an error: only the pairwise Granger diagnosis can fail the report.
pub fn diagnose(
    model: &ModelSpec,
    data: &Window,
    baseline: Option<&Window>,
) -> Result<Report, ScenarioError> {
    let settings = &model.analysis;
    let all_lags = model.matrix.discretize().nominal_lags();
    let mut notes = Vec::new();
    // Inputs constant over the analysed samples cannot be regressors.
    let (map, untestable) = InputMap::of_varying(&data.inputs, &data.segments, &model.input_names);
    if map.tested().is_empty() {
        return Err(ScenarioError::Data(format!(
            "every input ({}) is constant over the analysed samples: nothing can be tested",
            model.input_names.join(", ")
        )));
    }
    for u in &untestable {
        notes.push(format!(
            "input {} ({}) is {}",
            u.input + 1,
            u.name,
            u.reason
        ));
    }
    let data_tested;
    let base_tested;
    let (data, baseline) = if map.is_all() {
        (data, baseline)
    } else {
        data_tested = data.with_inputs(map.tested());
        base_tested = baseline.map(|b| b.with_inputs(map.tested()));
        (&data_tested, base_tested.as_ref())
    };
    let nominal_lags = all_lags
        .select_inputs(map.tested())
        .map_err(CausalityError::from)?;
    let names = SeriesNames {
        ds: model
            .output_names
            .iter()
            .map(|y| format!("ds_{y}"))
            .collect(),
        inputs: map.select(&model.input_names),
    };
    let reference = noise_reference(model, baseline, &mut notes);
    let problem = Problem::builder(data.data(), nominal_lags)
        .segments(data.segments.clone())
        .names(names)
        .build()
        .map_err(CausalityError::from)?;
    let mut granger = causality::diagnose(&problem, &reference, &settings.granger)?;
    granger.granger.remap_inputs(&map);
    granger.assistant.remap_inputs(&map);
    granger.located.remap_inputs(&map);

    let context = Context {
        model,
        map: &map,
        problem: &problem,
        reference: &reference,
    };
    // The joint rule and the partial correlation regress across one continuous
    // window: on segmented data they read the problem's longest segment.
    if data.segments.ranges().len() > 1 {
        notes.push(
            "the joint Granger rule and the partial correlation regress across one \
             continuous window: they were computed on the longest segment"
                .to_owned(),
        );
    }
    // Decussation whitens recursively, which cannot cross a gap.
    let segmented = !data.is_whole() || baseline.is_some_and(|b| !b.is_whole());
    let data_longest;
    let base_longest;
    let (data, baseline) = if segmented {
        data_longest = data.longest_segment();
        base_longest = baseline.map(Window::longest_segment);
        (&data_longest, base_longest.as_ref())
    } else {
        (data, baseline)
    };
    // The auxiliary methods read the same inputs and share nothing else: they
    // run side by side on the rayon pool (partial correlation and decussation
    // are sequential inside), and their notes are taken in the fixed order.
    let (joint, (partial, (decussation, leave_one_out))) = rayon::join(
        || methods::joint(&context),
        || {
            rayon::join(
                || methods::partial_correlation(&context),
                || {
                    let decussation = methods::decussation(&context, baseline);
                    let leave_one_out = match &decussation {
                        MethodRun::Ran(d) => methods::leave_one_out(&context, data, Some(d)),
                        MethodRun::Skipped(_) => None,
                    };
                    (decussation, leave_one_out)
                },
            )
        },
    );
    let joint = joint.into_result(&mut notes);
    let partial = partial.into_result(&mut notes);
    if segmented {
        notes.push(
            "decussation whitens ds with a recursive filter, which cannot cross a gap: it \
             was computed on the longest segment of each file"
                .to_owned(),
        );
    }
    let decussation = decussation.into_result(&mut notes);
    let leave_one_out = leave_one_out.and_then(|run| run.into_result(&mut notes));

    let located = LocatedReport {
        granger: has_reference(&granger).then(|| sorted(&granger.located.granger)),
        granger_wald: has_reference(&granger).then(|| sorted(&granger.located.granger_wald)),
        decussation: decussation.as_ref().map(|d| sorted(&d.located)),
        granger_joint: joint.as_ref().map(|j| sorted(&j.located)),
        decussation_loo: leave_one_out.as_ref().map(|l| sorted(&l.located)),
        partial_correlation: partial.as_ref().map(|p| sorted(&p.located)),
    };
    let granger_verdicts =
        causality::granger_verdicts(&granger, &settings.granger, &settings.verdicts);
    let verdicts = VerdictsReport {
        f_test: granger_verdicts.f_test,
        granger: has_reference(&granger).then_some(granger_verdicts.paper),
        granger_wald: has_reference(&granger).then_some(granger_verdicts.wald),
        granger_joint: joint.as_ref().map(|j| j.verdicts.clone()),
        decussation: decussation
            .as_ref()
            .map(|d| decussation::crossing_verdicts(d, &settings.decussation)),
        decussation_loo: leave_one_out.as_ref().map(|l| l.verdicts.clone()),
        partial_correlation: partial.as_ref().map(|p| p.verdicts.clone()),
    };
    let g = &settings.granger;
    Ok(Report {
        scenario: model.name.clone(),
        samples: granger.samples,
        effective_samples: granger.effective_samples,
        truth: None,
        mismatched_outputs: granger.mismatched_outputs,
        reference: granger.reference,
        not_located: granger.not_located,
        granger: granger.granger,
        assistant: granger.assistant,
        decussation,
        joint,
        leave_one_out,
        partial_correlation: partial,
        located,
        verdicts,
        estimates: None,
        controller: None,
        notes,
        inputs: model.input_names.clone(),
        outputs: model.output_names.clone(),
        channels: channel_names(model),
        untestable_inputs: untestable,
        settings: SettingsReport {
            alpha: g.alpha,
            test_order: g.test_order,
            max_order: g.max_order,
            largest_lag: causality::largest_lag(g, &all_lags),
            lag_window: "full",
            mean: g.mean.name(),
            solver: g.solver.name(),
            ..SettingsReport::default()
        },
        segments: None,
        files: None,
        quality: None,
        version: env!("CARGO_PKG_VERSION"),
    })
}

/// The configured noise model's AR expansion, else the baseline's `ds`; without
/// either, none (and a note).
fn noise_reference<'a>(
    model: &ModelSpec,
    baseline: Option<&'a Window>,
    notes: &mut Vec<String>,
) -> NoiseReference<'a> {
    match (&model.noise, baseline) {
        (Some(noise), _) => NoiseReference::Configured(
            noise
                .filters()
                .iter()
                .map(|h| h.ar_expansion(model.analysis.granger.test_order))
                .collect(),
        ),
        (None, Some(base)) if base.is_whole() => {
            NoiseReference::Baseline(Panel::new(&base.disturbance))
        }
        (None, Some(base)) => NoiseReference::BaselineSegments {
            ds: Panel::new(&base.disturbance),
            segments: base.segments.clone(),
        },
        (None, None) => {
            notes.push(
                "no [noise] table and no baseline data: the assistant noise model (paper and \
                 Wald rules) needs a noise reference, so only the Granger tests were run"
                    .to_owned(),
            );
            NoiseReference::None
        }
    }
}

fn has_reference(granger: &Diagnosis) -> bool {
    !matches!(granger.reference, ReferenceKind::None)
}

fn sorted(channels: &[Channel]) -> Vec<Channel> {
    let mut sorted = channels.to_vec();
    sorted.sort();
    sorted
}

/// Every channel, row-major over (output, input), named by `signal::Channel`'s
/// rule (unique at any size) with its tags.
pub(super) fn channel_names(model: &ModelSpec) -> Vec<ChannelName> {
    (0..model.output_names.len())
        .flat_map(|i| {
            model
                .input_names
                .iter()
                .enumerate()
                .map(move |(j, input)| ChannelName {
                    name: Channel::new(i, j).to_string(),
                    output: model.output_names[i].clone(),
                    input: input.clone(),
                })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::channel_names;
    use crate::format::ModelSpec;

    #[test]
    fn channel_names_of_a_12_by_12_model_are_unique_and_comma_separated_past_9() {
        let n = 12;
        let matrix = |v: f64| {
            let row = format!("[{}]", vec![v.to_string(); n].join(", "));
            format!("[{}]", vec![row; n].join(", "))
        };
        let names = |p: &str| {
            (1..=n)
                .map(|k| format!("\"{p}{k}\""))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let model = ModelSpec::from_toml(
            &format!(
                "sample_time = 1.0\n[model]\ninputs = [{}]\noutputs = [{}]\ngain = {}\n\
                 tau = {}\ndelay = {}\n",
                names("u"),
                names("y"),
                matrix(1.0),
                matrix(3.0),
                matrix(1.0)
            ),
            "m",
        )
        .unwrap();
        let channels = channel_names(&model);
        assert_eq!(channels.len(), n * n);
        let mut seen: Vec<&str> = channels.iter().map(|c| c.name.as_str()).collect();
        seen.sort_unstable();
        seen.dedup();
        assert_eq!(seen.len(), n * n, "two channels share a name");
        // (1, 11) and (11, 1): the names the old `G{}{}` made equal (G111).
        let of = |o: usize, i: usize| &channels[(o - 1) * n + (i - 1)];
        assert_eq!(of(1, 11).name, "G1,11");
        assert_eq!(of(11, 1).name, "G11,1");
        assert_eq!(of(3, 4).name, "G34");
        assert_eq!(
            (of(11, 1).output.as_str(), of(11, 1).input.as_str()),
            ("y11", "u1")
        );
    }
}
