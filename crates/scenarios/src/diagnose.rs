//! The diagnosis of one data set by every method, and the report of SPEC §6.

use causality::{
    AssistantPair, CausalityError, GrangerPair, JointDiagnosis, NoiseReference, NotLocated,
    OutputVerdict, ReferenceKind,
};
use decussation::{DecussationResult, LeaveOneOut, Whitening};
use partial_correlation::{PartialCorrelationError, PartialCorrelationResult};
use plant::Channel;
use serde::{Serialize, Serializer};

use crate::error::ScenarioError;
use crate::file::ModelSpec;
use crate::simulate::ControllerReport;

/// The analysis window of one data set: inputs and estimated disturbances, indexed
/// `[signal][t]`, all of the same length.
#[derive(Debug, Clone)]
pub struct Window {
    /// `u_j(t)` over the window.
    pub inputs: Vec<Vec<f64>>,
    /// `ds_i(t)` over the window.
    pub disturbance: Vec<Vec<f64>>,
}

impl Window {
    /// Samples in the window.
    pub fn len(&self) -> usize {
        self.inputs.first().map_or(0, Vec::len)
    }

    /// Whether the window is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The window `[skip, N)` of whole-record series.
    pub fn from_record(inputs: &[Vec<f64>], disturbance: &[Vec<f64>], skip: usize) -> Self {
        let cut = |series: &[Vec<f64>]| -> Vec<Vec<f64>> {
            series
                .iter()
                .map(|s| s[skip.min(s.len())..].to_vec())
                .collect()
        };
        Self {
            inputs: cut(inputs),
            disturbance: cut(disturbance),
        }
    }
}

/// Channels located by each method, 1-based `[output, input]`, sorted; `null` for a
/// method that could not run (no noise reference for the Granger rules, no
/// baseline for decussation).
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize)]
pub struct LocatedReport {
    /// Granger test + assistant noise model, paper rule (`over_limit`).
    #[serde(serialize_with = "one_based_option")]
    pub granger: Option<Vec<Channel>>,
    /// Granger test + assistant noise model, Wald rule.
    #[serde(serialize_with = "one_based_option")]
    pub granger_wald: Option<Vec<Channel>>,
    /// MQI × CAID crossing.
    #[serde(serialize_with = "one_based_option")]
    pub decussation: Option<Vec<Channel>>,
    /// Joint Granger rule: causal input blocks given the others; `null` when the
    /// window is too short for the joint model.
    #[serde(serialize_with = "one_based_option")]
    pub granger_joint: Option<Vec<Channel>>,
    /// Leave-one-out MQI; `null` without a baseline.
    #[serde(serialize_with = "one_based_option")]
    pub decussation_loo: Option<Vec<Channel>>,
    /// Partial correlation (Badwe et al. 2009); `null` when the window is too short.
    #[serde(serialize_with = "one_based_option")]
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
    #[serde(serialize_with = "one_based_option")]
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
    #[serde(serialize_with = "one_based_outputs")]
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
}

fn one_based_outputs<S: Serializer>(outputs: &[usize], serializer: S) -> Result<S::Ok, S::Error> {
    serializer.collect_seq(outputs.iter().map(|o| o + 1))
}

fn one_based<S: Serializer>(channels: &[Channel], serializer: S) -> Result<S::Ok, S::Error> {
    serializer.collect_seq(channels.iter().map(|c| [c.output + 1, c.input + 1]))
}

fn one_based_option<S: Serializer>(
    channels: &Option<Vec<Channel>>,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    match channels {
        Some(c) => one_based(c, serializer),
        None => serializer.serialize_none(),
    }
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
    let nominal_lags = model.matrix.discretize().nominal_lags();
    let mut notes = Vec::new();
    let reference = match (&model.noise, baseline) {
        (Some(noise), _) => NoiseReference::Configured(
            noise
                .filters()
                .iter()
                .map(|h| h.ar_expansion(settings.granger.test_order))
                .collect(),
        ),
        (None, Some(base)) => NoiseReference::Baseline(base.disturbance.clone()),
        (None, None) => {
            notes.push(
                "no [noise] table and no baseline data: the assistant noise model (paper and \
                 Wald rules) needs a noise reference, so only the Granger tests were run"
                    .to_owned(),
            );
            NoiseReference::None
        }
    };
    let granger = causality::diagnose(
        &data.disturbance,
        &data.inputs,
        &nominal_lags,
        &reference,
        &settings.granger,
    )?;

    let joint = match causality::joint_diagnose(
        &data.disturbance,
        &data.inputs,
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
    let partial = match partial_correlation::analyse(
        &data.disturbance,
        &data.inputs,
        &nominal_lags,
        &partial_settings,
    ) {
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

    let decussation = match baseline {
        Some(base) => {
            let whitening = match &model.noise {
                Some(noise) => Whitening::Configured {
                    filters: noise.filters(),
                    variances: noise.variances(),
                },
                None => Whitening::Baseline,
            };
            Some(decussation::analyse(
                &data.disturbance,
                &data.inputs,
                &base.disturbance,
                &base.inputs,
                &whitening,
                &settings.decussation,
            )?)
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
        Some(result) => {
            let contributions = channel_contributions(&model.matrix.discretize(), &data.inputs)?;
            Some(decussation::leave_one_out(
                &data.disturbance,
                &contributions,
                result,
                &settings.decussation,
            )?)
        }
        None => None,
    };
    let granger_verdicts =
        causality::granger_verdicts(&granger, &settings.granger, &settings.verdicts);

    let to_channels = |pairs: &[(usize, usize)]| -> Vec<Channel> {
        let mut c: Vec<Channel> = pairs.iter().map(|&(o, i)| Channel::new(o, i)).collect();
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
    Ok(Report {
        scenario: model.name.clone(),
        samples: data.len(),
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
