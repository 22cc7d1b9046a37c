//! The report of one diagnosed data set (SPEC §6 keys) and its parts.

use causality::{
    AssistantPair, GrangerPair, JointDiagnosis, NotLocated, OutputVerdict, ReferenceKind,
};
use decussation::{DecussationResult, LeaveOneOut};
use partial_correlation::PartialCorrelationResult;
use serde::Serialize;
use signal::{Channel, one_based};

use crate::recorded::RecordReport;
use crate::simulation::ControllerReport;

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
    /// The files written with `--out`; the key is left out without `--out`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub written: Option<WrittenReport>,
}

/// What a diagnosis wrote into its `--out` folder (and its manifest lists).
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize)]
pub struct WrittenReport {
    /// The folder.
    pub dir: String,
    /// Every file written there, by name, in the order written.
    pub files: Vec<String>,
    /// The files an earlier run had written there, named by its manifest and
    /// not written again, removed by this run.
    pub removed: Vec<String>,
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
    /// The FOPDT estimates of the located channels and the channels not estimated
    /// (`null` when the location rule did not run, and from [`crate::diagnose()`]
    /// alone: a run and `diagnose_screened` fill it, sweeps do not).
    pub estimates: Option<super::EstimatesReport>,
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
