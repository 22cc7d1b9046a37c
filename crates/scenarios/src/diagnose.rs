//! The diagnosis of one data set by every method, and the report of SPEC §6.

use causality::{AssistantPair, GrangerPair, NoiseReference, NotLocated, ReferenceKind};
use decussation::{DecussationResult, Whitening};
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
    /// Outputs with at least one causal pair (1-based), whatever the location rules
    /// could say.
    #[serde(serialize_with = "one_based_outputs")]
    pub mismatched_outputs: Vec<usize>,
    /// Located channels per method.
    pub located: LocatedReport,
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
        located,
        controller: None,
        notes,
    })
}
