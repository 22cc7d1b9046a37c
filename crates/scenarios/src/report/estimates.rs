//! The estimates of the located channels (`docs/method.md`, "Estimating a
//! located channel"): for every channel a location rule calls `located`, the
//! `estimate` crate's FOPDT fit on the diagnosed window, whitened by the noise
//! reference the assistant model used for that pair — the located channels of
//! one output fitted together (`estimate::estimate_joint`) when there are
//! several; for the channels a rule only suspects (`ambiguous`) and the fits
//! that are ill-posed, the reason.

use causality::{OutputVerdict, Verdict};
use estimate::{ChannelEstimate, EstimateSettings, Outcome};
use serde::Serialize;
use signal::{Channel, Problem};

use super::types::Report;
use crate::format::ModelSpec;
use crate::window::Window;

/// Whose `located` verdicts are estimated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum EstimateRule {
    /// The Wald rule of the assistant noise model (the default).
    #[default]
    Wald,
    /// The paper's `over_limit` rule.
    Paper,
    /// The joint Granger rule (one ARX per output on every input's block): the
    /// one rule that locates several channels of one output, which are then
    /// fitted together. It runs only with 10 samples per regressor.
    Joint,
}

impl EstimateRule {
    /// The report's key of the rule's verdicts: `granger_wald`, `granger` or
    /// `granger_joint`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Wald => "granger_wald",
            Self::Paper => "granger",
            Self::Joint => "granger_joint",
        }
    }
}

/// What [`estimate_located`] estimates, and how.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EstimateOptions {
    /// The location rule whose `located` channels are estimated. Default Wald.
    pub rule: EstimateRule,
    /// The estimator's settings.
    pub settings: EstimateSettings,
}

/// One estimated channel: the estimate with the model's values beside it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EstimateRow {
    /// `G21`.
    pub name: String,
    /// The estimate (`channel`, `model`, `gain`, `time_constant`, `dead_time`,
    /// `dead_time_profile`, `residual_variance`, `residual_rows`).
    #[serde(flatten)]
    pub estimate: ChannelEstimate,
    /// `K / K̂`.
    pub gain_ratio: f64,
    /// `τ / τ̂`.
    pub time_constant_ratio: f64,
    /// The other located channels of the output fitted together with this one
    /// (`estimate::estimate_joint`); empty (and not serialized) for a
    /// one-channel fit.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub jointly_with: Vec<String>,
}

impl EstimateRow {
    fn new(estimate: ChannelEstimate, jointly_with: Vec<String>) -> Self {
        Self {
            name: estimate.channel.to_string(),
            gain_ratio: estimate.gain.value / estimate.model.gain,
            time_constant_ratio: estimate.time_constant.value / estimate.model.time_constant,
            estimate,
            jointly_with,
        }
    }
}

/// A channel the rule points at that has no estimate, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NotEstimated {
    /// The channel (serialized `[output, input]`, 1-based).
    pub channel: Channel,
    /// `G21`.
    pub name: String,
    /// A short key: `ambiguous`, an ill-posed kind (`no-excitation`, …) or `error`.
    pub kind: String,
    /// One sentence.
    pub reason: String,
}

/// The `estimates` key of the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EstimatesReport {
    /// The rule whose located channels were estimated (`granger_wald`, `granger`).
    pub rule: &'static str,
    /// The estimated channels, in the verdicts' order (by output, then input).
    pub rows: Vec<EstimateRow>,
    /// The channels the rule located or suspected that have no estimate.
    pub not_estimated: Vec<NotEstimated>,
}

/// The estimates of `report`'s located channels on `window` (the diagnosed
/// window, every model input). `None` when the rule did not run (no noise
/// reference). [`crate::diagnose()`] leaves the report's `estimates` `null` so that
/// sweeps do not pay for them; a scenario's run and `diagnose_screened` fill it.
pub fn estimate_located(
    model: &ModelSpec,
    window: &Window,
    report: &Report,
    options: &EstimateOptions,
) -> Option<EstimatesReport> {
    let verdicts = match options.rule {
        EstimateRule::Wald => report.verdicts.granger_wald.as_ref()?,
        EstimateRule::Paper => report.verdicts.granger.as_ref()?,
        EstimateRule::Joint => report.verdicts.granger_joint.as_ref()?,
    };
    let mut rows = Vec::new();
    let mut not_estimated = Vec::new();
    let problem = Problem::builder(window.data(), model.matrix.discretize().nominal_lags())
        .segments(window.segments.clone())
        .build();
    for verdict in verdicts {
        let mut located = Vec::new();
        for &input in &verdict.inputs {
            let channel = Channel::new(verdict.output, input);
            let refuse = |kind: &str, reason: String| NotEstimated {
                channel,
                name: channel.to_string(),
                kind: kind.to_owned(),
                reason,
            };
            if verdict.verdict != Verdict::Located {
                not_estimated.push(refuse(
                    verdict.verdict.name(),
                    not_located_reason(model, verdict, options.rule),
                ));
                continue;
            }
            if let Err(err) = &problem {
                not_estimated.push(refuse("error", err.to_string()));
                continue;
            }
            let Some(noise) = report
                .assistant
                .iter()
                .find(|a| a.output == channel.output && a.input == channel.input)
                .map(|a| a.reference.as_slice())
            else {
                not_estimated.push(refuse(
                    "error",
                    "the pair has no assistant noise model row (no noise reference)".to_owned(),
                ));
                continue;
            };
            located.push((channel, noise));
        }
        let Ok(problem) = &problem else { continue };
        // Several located channels of one output share its ds: fitted together
        // (docs/method.md), when their pairs read the same noise reference —
        // the output's, from `[noise]` or the baseline's ds_i.
        let joint = located.len() > 1 && located.iter().all(|(_, n)| *n == located[0].1);
        let fits: Vec<(Channel, Result<Outcome, String>)> = if joint {
            let inputs: Vec<usize> = located.iter().map(|(c, _)| c.input).collect();
            match estimate::estimate_joint(
                problem,
                &model.matrix,
                verdict.output,
                &inputs,
                located[0].1,
                &options.settings,
            ) {
                Ok(outcomes) => outcomes.into_iter().map(|(c, o)| (c, Ok(o))).collect(),
                Err(err) => located
                    .iter()
                    .map(|(c, _)| (*c, Err(err.to_string())))
                    .collect(),
            }
        } else {
            located
                .iter()
                .map(|&(c, noise)| {
                    let outcome =
                        estimate::estimate(problem, &model.matrix, c, noise, &options.settings);
                    (c, outcome.map_err(|err| err.to_string()))
                })
                .collect()
        };
        for (channel, fit) in fits {
            let refuse = |kind: &str, reason: String| NotEstimated {
                channel,
                name: channel.to_string(),
                kind: kind.to_owned(),
                reason,
            };
            match fit {
                Ok(Outcome::Estimated(estimate)) => {
                    let others = if joint {
                        located
                            .iter()
                            .filter(|(c, _)| *c != channel)
                            .map(|(c, _)| c.to_string())
                            .collect()
                    } else {
                        Vec::new()
                    };
                    rows.push(EstimateRow::new(estimate, others));
                }
                Ok(Outcome::IllPosed(reason)) => {
                    not_estimated.push(refuse(reason.kind(), reason.describe()));
                }
                Err(err) => not_estimated.push(refuse("error", err)),
            }
        }
    }
    Some(EstimatesReport {
        rule: options.rule.name(),
        rows,
        not_estimated,
    })
}

fn not_located_reason(model: &ModelSpec, verdict: &OutputVerdict, rule: EstimateRule) -> String {
    let rule = match rule {
        EstimateRule::Wald => "Wald rule",
        EstimateRule::Paper => "paper rule",
        EstimateRule::Joint => "joint rule",
    };
    let output = model
        .output_names
        .get(verdict.output)
        .map_or_else(|| (verdict.output + 1).to_string(), Clone::clone);
    format!(
        "the {rule}'s verdict on output {output} is {}: a candidate, not a location",
        verdict.verdict.name()
    )
}
