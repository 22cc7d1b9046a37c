//! The diagnosis of one data set by every method, and the report of SPEC §6.

use causality::{
    AssistantPair, CausalityError, GrangerPair, JointDiagnosis, NoiseReference, NotLocated,
    OutputVerdict, ReferenceKind, Segments, SeriesNames,
};
use decussation::{DecussationResult, LeaveOneOut, Whitening};
use partial_correlation::{PartialCorrelationError, PartialCorrelationResult};
use serde::Serialize;
use signal::{Channel, Panel, one_based};

use crate::error::ScenarioError;
use crate::format::ModelSpec;
use crate::recorded::RecordReport;
use crate::simulation::ControllerReport;
use crate::window::Window;

mod screened;

pub use screened::diagnose_screened;

/// A channel as the report names it: `G<output><input>` (1-based) with the tags.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ChannelName {
    /// `G21` for input 1 → output 2.
    pub name: String,
    /// The output's tag.
    pub output: String,
    /// The input's tag.
    pub input: String,
}

/// An input that cannot be tested and was left out of every regression.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct UntestableInput {
    /// 1-based input number.
    #[serde(serialize_with = "one_based::index")]
    pub input: usize,
    /// The input's tag.
    pub name: String,
    /// Why.
    pub reason: String,
}

/// The settings a diagnosis used. The data-window keys (`skip`, `baseline_skip`,
/// `from`, `to`, `settling_samples`) are `null` where they do not apply.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct SettingsReport {
    /// Rows dropped at the start of the data (burn-in for a simulation).
    pub skip: Option<usize>,
    /// Rows dropped at the start of the baseline.
    pub baseline_skip: Option<usize>,
    /// `--from` as given.
    pub from: Option<String>,
    /// `--to` as given.
    pub to: Option<String>,
    /// Family-wise significance `α`.
    pub alpha: f64,
    /// Test order `n_t`.
    pub test_order: usize,
    /// Largest order `P` of the sweep.
    pub max_order: usize,
    /// `L`, the largest lag: each segment's first `L` samples are lags only.
    pub largest_lag: usize,
    /// The lag window of the decisions.
    pub lag_window: &'static str,
    /// Mean handling: `intercept` or `demean`.
    pub mean: &'static str,
    /// The least-squares path of the order sweeps: `gram` (QR for the pairs it
    /// hands back as ill-conditioned) or `qr`.
    pub solver: &'static str,
    /// Settling time dropped at each segment start, in samples (recorded data).
    pub settling_samples: Option<usize>,
}

/// What the segmentation of the files did (recorded data).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct SegmentsReport {
    /// The data file.
    pub data: RecordReport,
    /// The baseline file, when one was given.
    pub baseline: Option<RecordReport>,
}

/// The files a diagnosis read (recorded data): `-` for standard input.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize)]
pub struct FilesReport {
    /// Model TOML.
    pub model: String,
    /// Data CSV.
    pub data: String,
    /// Baseline CSV.
    pub baseline: Option<String>,
}

/// Channels located by each method, 1-based `[output, input]`, sorted; `null` for a
/// method that could not run (no noise reference for the Granger rules, no
/// baseline for decussation).
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize)]
pub struct LocatedReport {
    /// Granger test + assistant noise model, paper rule (`over_limit`).
    pub granger: Option<Vec<Channel>>,
    /// Granger test + assistant noise model, Wald rule.
    pub granger_wald: Option<Vec<Channel>>,
    /// MQI × CAID crossing.
    pub decussation: Option<Vec<Channel>>,
    /// Joint Granger rule: causal input blocks given the others; `null` when the
    /// window is too short for the joint model.
    pub granger_joint: Option<Vec<Channel>>,
    /// Leave-one-out MQI; `null` without a baseline.
    pub decussation_loo: Option<Vec<Channel>>,
    /// Partial correlation (Badwe et al. 2009); `null` when the window is too short.
    pub partial_correlation: Option<Vec<Channel>>,
}

/// How sure each method is, per output, beside [`LocatedReport`]: the same keys
/// (plus `f_test`), each a list of `{output, verdict, inputs, margin}` or `null`
/// where the method did not run. The Granger paper and Wald rules list the
/// mismatched outputs only; the others every output.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct VerdictsReport {
    /// The Granger F-test (which outputs are mismatched, through which inputs).
    pub f_test: Vec<OutputVerdict>,
    /// Paper rule; `null` without a noise reference.
    pub granger: Option<Vec<OutputVerdict>>,
    /// Wald rule; `null` without a noise reference.
    pub granger_wald: Option<Vec<OutputVerdict>>,
    /// Joint rule; `null` when it did not run.
    pub granger_joint: Option<Vec<OutputVerdict>>,
    /// Crossing; `null` without a baseline.
    pub decussation: Option<Vec<OutputVerdict>>,
    /// Leave-one-out MQI; `null` without a baseline.
    pub decussation_loo: Option<Vec<OutputVerdict>>,
    /// Partial correlation; `null` when it did not run.
    pub partial_correlation: Option<Vec<OutputVerdict>>,
}

/// The full report of one diagnosed data set (SPEC §6 keys). Every key is always
/// present; what does not apply is `null`.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Scenario or model name.
    pub scenario: String,
    /// Analysed samples.
    pub samples: usize,
    /// Samples in every regression, `N − L`.
    pub effective_samples: usize,
    /// The mismatched channels, when known (simulations); `null` for recorded data.
    pub truth: Option<Vec<Channel>>,
    /// Every (output, input) pair's order sweep and tests.
    pub granger: Vec<GrangerPair>,
    /// The assistant noise model of every causal pair.
    pub assistant: Vec<AssistantPair>,
    /// MQI / CAID; `null` when no baseline data were given.
    pub decussation: Option<DecussationResult>,
    /// The joint Granger rule; `null` when the window is too short for it.
    pub joint: Option<JointDiagnosis>,
    /// The leave-one-out MQI rule; `null` without a baseline.
    pub leave_one_out: Option<LeaveOneOut>,
    /// The partial-correlation method; `null` when the window is too short for it.
    pub partial_correlation: Option<PartialCorrelationResult>,
    /// Outputs with at least one causal pair (1-based), whatever the location rules
    /// could say.
    #[serde(serialize_with = "one_based::list")]
    pub mismatched_outputs: Vec<usize>,
    /// Located channels per method.
    pub located: LocatedReport,
    /// Verdict and margin per output, per method.
    pub verdicts: VerdictsReport,
    /// Which noise reference the assistant model used.
    pub reference: ReferenceKind,
    /// Mismatched outputs whose input a Granger rule did not locate.
    pub not_located: NotLocated,
    /// Controller counters of the simulated run; `null` for recorded data.
    pub controller: Option<ControllerReport>,
    /// What could not be computed and why.
    pub notes: Vec<String>,
    /// Input tags, in model order.
    pub inputs: Vec<String>,
    /// Output tags, in model order.
    pub outputs: Vec<String>,
    /// Every channel, row-major over (output, input), with its tags.
    pub channels: Vec<ChannelName>,
    /// Inputs left out of the regressions (constant over the analysed samples).
    pub untestable_inputs: Vec<UntestableInput>,
    /// The settings used.
    pub settings: SettingsReport,
    /// Segments of recorded data; `null` for a simulation.
    pub segments: Option<SegmentsReport>,
    /// Files read; `null` for a simulation.
    pub files: Option<FilesReport>,
    /// What the data screen found in the data file, one row per screened stretch
    /// of one column (`{column, kind, first_line, last_line, count}`, every row);
    /// `null` for a simulation.
    pub quality: Option<Vec<quality::QualityRow>>,
    /// The mpm version that wrote the report.
    pub version: &'static str,
}

/// Diagnoses `data` against `model` by every method. The noise reference of the
/// assistant model and the whitening of the MQI are the configured noise model
/// when the model has one, else the baseline's; without either, the Granger tests
/// still run and the report says what could not be computed. Decussation needs
/// the baseline (its CAID reference).
pub fn diagnose(
    model: &ModelSpec,
    data: &Window,
    baseline: Option<&Window>,
) -> Result<Report, ScenarioError> {
    let settings = &model.analysis;
    let all_lags = model.matrix.discretize().nominal_lags();
    let mut notes = Vec::new();
    // Inputs constant over the analysed samples cannot be regressors.
    let untestable: Vec<UntestableInput> = (0..data.inputs.len())
        .filter(|&j| is_constant(&data.inputs[j], &data.segments))
        .map(|j| UntestableInput {
            input: j,
            name: model.input_names[j].clone(),
            reason: "constant over the analysed samples (saturated, in manual, or not \
                     recorded); it cannot be a regressor, so its channels were not tested"
                .to_owned(),
        })
        .collect();
    let tested: Vec<usize> = (0..data.inputs.len())
        .filter(|j| !untestable.iter().any(|u| u.input == *j))
        .collect();
    if tested.is_empty() {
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
    let (data, baseline) = if untestable.is_empty() {
        (data, baseline)
    } else {
        data_tested = data.with_inputs(&tested);
        base_tested = baseline.map(|b| b.with_inputs(&tested));
        (&data_tested, base_tested.as_ref())
    };
    let nominal_lags: Vec<Vec<usize>> = all_lags
        .iter()
        .map(|row| tested.iter().map(|&j| row[j]).collect())
        .collect();
    let names = SeriesNames {
        ds: model
            .output_names
            .iter()
            .map(|y| format!("ds_{y}"))
            .collect(),
        inputs: tested
            .iter()
            .map(|&j| model.input_names[j].clone())
            .collect(),
    };
    let reference = match (&model.noise, baseline) {
        (Some(noise), _) => NoiseReference::Configured(
            noise
                .filters()
                .iter()
                .map(|h| h.ar_expansion(settings.granger.test_order))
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
    };
    let mut granger = causality::diagnose_segments(
        &data.data(),
        &data.segments,
        &names,
        &nominal_lags,
        &reference,
        &settings.granger,
    )?;
    // Back to the model's input numbers.
    for pair in &mut granger.granger {
        pair.input = tested[pair.input];
    }
    for pair in &mut granger.assistant {
        pair.input = tested[pair.input];
    }
    for channel in granger
        .located
        .granger
        .iter_mut()
        .chain(granger.located.granger_wald.iter_mut())
    {
        channel.input = tested[channel.input];
    }

    // The joint rule and the partial correlation regress across one continuous
    // window: on segmented data they use the longest segment.
    let continuous_owned;
    let continuous = if data.is_whole() {
        data
    } else {
        if data.segments.ranges().len() > 1 {
            notes.push(
                "the joint Granger rule and the partial correlation regress across one \
                 continuous window: they were computed on the longest segment"
                    .to_owned(),
            );
        }
        continuous_owned = data.longest_segment();
        &continuous_owned
    };
    let joint = match causality::joint_diagnose(
        &continuous.data(),
        &nominal_lags,
        &reference,
        &settings.granger,
        &settings.verdicts,
    ) {
        Ok(joint) => Some(joint),
        Err(CausalityError::TooFewSamples {
            needed_samples,
            samples,
            ..
        }) => {
            notes.push(format!(
                "the joint Granger rule needs {needed_samples} samples for its model on every \
                 input's block; the window has {samples}, so it was not computed"
            ));
            None
        }
        Err(CausalityError::RankDeficient { column, .. }) => {
            notes.push(format!(
                "the joint Granger rule's design is rank deficient at {column}: in closed loop \
                 without external excitation a linear controller makes each input an exact \
                 linear function of the disturbances and the other inputs' past, so one model \
                 on every input's block cannot separate them; it was not computed"
            ));
            None
        }
        // The pairwise diagnosis has accepted the data, so what is left is specific
        // to the joint model (e.g. a Wald covariance that is not positive definite
        // on nearly noise-free data): a note, not a failed report.
        Err(other) => {
            notes.push(format!("the joint Granger rule was not computed: {other}"));
            None
        }
    };
    let partial_settings = partial_correlation::PartialCorrelationSettings {
        whitening_order: settings.granger.test_order,
        ..settings.partial_correlation.clone()
    };
    let partial =
        match partial_correlation::analyse(&continuous.data(), &nominal_lags, &partial_settings) {
            Ok(result) => Some(result),
            Err(PartialCorrelationError::TooFewSamples { what, .. }) => {
                notes.push(format!(
                "partial correlation: the window is too short for {what}, so it was not computed"
            ));
                None
            }
            Err(other @ PartialCorrelationError::Degenerate { .. }) => {
                notes.push(format!("partial correlation was not computed: {other}"));
                None
            }
            Err(other) => return Err(other.into()),
        };
    // Back to the model's input numbers.
    let mut joint = joint;
    let mut partial = partial;
    if let Some(j) = &mut joint {
        j.located.iter_mut().for_each(|c| c.input = tested[c.input]);
        for o in &mut j.outputs {
            o.blocks.iter_mut().for_each(|b| b.input = tested[b.input]);
        }
        for v in &mut j.verdicts {
            v.inputs
                .iter_mut()
                .for_each(|input| *input = tested[*input]);
        }
    }
    if let Some(p) = &mut partial {
        p.located.iter_mut().for_each(|c| c.input = tested[c.input]);
        p.channels
            .iter_mut()
            .for_each(|c| c.input = tested[c.input]);
        for v in &mut p.verdicts {
            v.inputs
                .iter_mut()
                .for_each(|input| *input = tested[*input]);
        }
    }

    let segmented = !data.is_whole() || baseline.is_some_and(|b| !b.is_whole());
    let data_longest;
    let base_longest;
    let (data, baseline) = if segmented {
        data_longest = data.longest_segment();
        base_longest = baseline.map(Window::longest_segment);
        notes.push(
            "decussation whitens ds with a recursive filter, which cannot cross a gap: it \
             was computed on the longest segment of each file"
                .to_owned(),
        );
        (&data_longest, base_longest.as_ref())
    } else {
        (data, baseline)
    };
    let decussation = match baseline {
        Some(base) => {
            let whitening = match &model.noise {
                Some(noise) => Whitening::Configured {
                    filters: noise.filters(),
                    variances: noise.variances(),
                },
                None => Whitening::Baseline,
            };
            let mut result = decussation::analyse(
                &data.data(),
                &base.data(),
                &whitening,
                &settings.decussation,
            )?;
            if tested.len() < model.input_names.len() {
                widen_to_model(&mut result, &tested, model.input_names.len());
            }
            Some(result)
        }
        None => {
            notes.push(
                "no baseline data: decussation (MQI and CAID) compares against a healthy \
                 baseline, so it was not computed"
                    .to_owned(),
            );
            None
        }
    };

    let leave_one_out = match &decussation {
        Some(_) if tested.len() < model.input_names.len() => {
            notes.push(
                "leave-one-out MQI: an untestable input was dropped, so the channel \
                 contributions of the model do not apply; not computed"
                    .to_owned(),
            );
            None
        }
        Some(result) => {
            let contributions = channel_contributions(&model.matrix.discretize(), &data.inputs)?;
            Some(decussation::leave_one_out(
                &Panel::new(&data.disturbance),
                &contributions,
                result,
                &settings.decussation,
            )?)
        }
        None => None,
    };
    let granger_verdicts =
        causality::granger_verdicts(&granger, &settings.granger, &settings.verdicts);

    let to_channels = |channels: &[Channel]| -> Vec<Channel> {
        let mut c = channels.to_vec();
        c.sort();
        c
    };
    let has_reference = !matches!(granger.reference, ReferenceKind::None);
    let located = LocatedReport {
        granger: has_reference.then(|| to_channels(&granger.located.granger)),
        granger_wald: has_reference.then(|| to_channels(&granger.located.granger_wald)),
        decussation: decussation.as_ref().map(|d| to_channels(&d.located)),
        granger_joint: joint.as_ref().map(|j| to_channels(&j.located)),
        decussation_loo: leave_one_out.as_ref().map(|l| to_channels(&l.located)),
        partial_correlation: partial.as_ref().map(|p| to_channels(&p.located)),
    };
    let verdicts = VerdictsReport {
        f_test: granger_verdicts.f_test,
        granger: has_reference.then_some(granger_verdicts.paper),
        granger_wald: has_reference.then_some(granger_verdicts.wald),
        granger_joint: joint.as_ref().map(|j| j.verdicts.clone()),
        decussation: decussation
            .as_ref()
            .map(|d| decussation::crossing_verdicts(d, &settings.decussation)),
        decussation_loo: leave_one_out.as_ref().map(|l| l.verdicts.clone()),
        partial_correlation: partial.as_ref().map(|p| p.verdicts.clone()),
    };
    let channels = (0..model.output_names.len())
        .flat_map(|i| {
            model
                .input_names
                .iter()
                .enumerate()
                .map(move |(j, input)| ChannelName {
                    name: format!("G{}{}", i + 1, j + 1),
                    output: model.output_names[i].clone(),
                    input: input.clone(),
                })
        })
        .collect();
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
        controller: None,
        notes,
        inputs: model.input_names.clone(),
        outputs: model.output_names.clone(),
        channels,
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

/// `contributions[i][j]` = the nominal model's contribution `ĝ_ij u_j` to output `i`
/// over the window: the model driven by input `j` alone, from rest at the window's
/// first sample (the leave-one-out MQI's `ds_i + ĝ_ij u_j`). *Choice:* starting at
/// rest leaves a transient of the channel's state at the window start, decaying
/// with its time constant; the whitening skips its first samples.
fn channel_contributions(
    model: &plant::DiscreteModel,
    inputs: &[Vec<f64>],
) -> Result<Vec<Vec<Vec<f64>>>, ScenarioError> {
    let samples = inputs.first().map_or(0, Vec::len);
    let mut contributions = vec![Vec::with_capacity(inputs.len()); model.outputs()];
    for j in 0..inputs.len() {
        let alone: Vec<Vec<f64>> = (0..inputs.len())
            .map(|l| {
                if l == j {
                    inputs[j].clone()
                } else {
                    vec![0.0; samples]
                }
            })
            .collect();
        for (row, output) in contributions
            .iter_mut()
            .zip(plant::simulate(model, &alone)?)
        {
            row.push(output);
        }
    }
    Ok(contributions)
}

/// Back to the model's input numbers; the untested inputs' CAID entries and column
/// shifts are NaN (`null` in JSON).
fn widen_to_model(result: &mut DecussationResult, tested: &[usize], inputs: usize) {
    let widen = |row: &[f64]| -> Vec<f64> {
        let mut full = vec![f64::NAN; inputs];
        for (value, &j) in row.iter().zip(tested) {
            full[j] = *value;
        }
        full
    };
    result.caid = result.caid.iter().map(|r| widen(r)).collect();
    result.caid_baseline = result.caid_baseline.iter().map(|r| widen(r)).collect();
    result.column_shift = widen(&result.column_shift);
    for j in &mut result.abnormal_columns {
        *j = tested[*j];
    }
    for channel in &mut result.located {
        channel.input = tested[channel.input];
    }
}

/// Constant within every segment (so also after demeaning per segment), by the
/// shared rule of `signal::check_varying` relative to the series' magnitude.
fn is_constant(series: &[f64], segments: &Segments) -> bool {
    let largest = segments
        .ranges()
        .iter()
        .flat_map(|r| series[r.clone()].iter())
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let widest = segments
        .ranges()
        .iter()
        .map(|r| {
            let part = &series[r.clone()];
            let (lo, hi) = part
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                    (lo.min(v), hi.max(v))
                });
            hi - lo
        })
        .fold(0.0_f64, f64::max);
    widest <= signal::CONSTANT_RELATIVE_RANGE * largest || widest * widest < f64::MIN_POSITIVE
}
