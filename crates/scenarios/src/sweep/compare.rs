//! The methods a sweep counts and the one comparison of a located set with the truth.

use plant::Channel;
use serde::{Deserialize, Serialize};

use crate::report::Report;

/// The methods a sweep counts: every method of the report's `located` and
/// `verdicts` blocks (the keys are theirs), and the paper's limit-band rule of the
/// Granger tests (`granger[].band_causal`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Granger F-test (Bonferroni): the causal pairs are its located set.
    FTest,
    /// Granger limit band of the paper: pairs with `σ²_F(n_t)` below the band.
    Band,
    /// Granger + assistant noise model, paper rule (`over_limit`).
    Granger,
    /// Granger + assistant noise model, Wald rule.
    GrangerWald,
    /// Joint Granger rule.
    GrangerJoint,
    /// Partial correlation (Badwe et al. 2009).
    PartialCorrelation,
    /// Decussation: MQI × CAID crossing.
    Decussation,
    /// Leave-one-out MQI.
    DecussationLoo,
}

/// Every method, in the order of tables and plots.
pub const METHODS: [Method; 8] = [
    Method::FTest,
    Method::Band,
    Method::Granger,
    Method::GrangerWald,
    Method::GrangerJoint,
    Method::PartialCorrelation,
    Method::Decussation,
    Method::DecussationLoo,
];

impl Method {
    /// The report key: `f_test`, `band`, `granger`, `granger_wald`, ….
    pub fn key(self) -> &'static str {
        match self {
            Self::FTest => "f_test",
            Self::Band => "band",
            Self::Granger => "granger",
            Self::GrangerWald => "granger_wald",
            Self::GrangerJoint => "granger_joint",
            Self::PartialCorrelation => "partial_correlation",
            Self::Decussation => "decussation",
            Self::DecussationLoo => "decussation_loo",
        }
    }

    /// The name tables and plots show (as `mpm run`'s summary names them).
    pub fn label(self) -> &'static str {
        match self {
            Self::FTest => "F-test",
            Self::Band => "band rule",
            Self::Granger => "Granger+paper",
            Self::GrangerWald => "Granger+Wald",
            Self::GrangerJoint => "Granger+joint",
            Self::PartialCorrelation => "partial corr.",
            Self::Decussation => "decussation",
            Self::DecussationLoo => "decussation LOO",
        }
    }

    /// The method with report key `key`.
    pub fn from_key(key: &str) -> Option<Self> {
        METHODS.into_iter().find(|m| m.key() == key)
    }

    pub(super) fn index(self) -> usize {
        METHODS
            .iter()
            .position(|&m| m == self)
            .expect("METHODS lists every method")
    }
}

/// What one method's answer in one run counts as.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Outcome {
    /// Some output the method flags has a mismatched channel (never on a healthy
    /// plant: there, every flag is a false alarm and shows in `false_channel`).
    pub detected: bool,
    /// The located set equals the truth (on a healthy plant: nothing located).
    pub exact: bool,
    /// Some located channel is not in the truth.
    pub false_channel: bool,
    /// Some output's verdict is `ambiguous`.
    pub ambiguous: bool,
}

/// The one comparison of a method's answer with the truth. `located`: the
/// channels it locates; `flagged`: the outputs it calls mismatched (the outputs of
/// `located` count whether listed or not; the Granger rules also flag an output
/// whose input they cannot locate); `ambiguous`: some verdict of it is
/// ambiguous; `truth`: the mismatched channels.
pub fn compare(
    located: &[Channel],
    flagged: &[usize],
    ambiguous: bool,
    truth: &[Channel],
) -> Outcome {
    let in_truth = |c: &Channel| truth.contains(c);
    let truth_output = |o: usize| truth.iter().any(|t| t.output == o);
    let detected =
        flagged.iter().any(|&o| truth_output(o)) || located.iter().any(|c| truth_output(c.output));
    let false_channel = located.iter().any(|c| !in_truth(c));
    let exact = !false_channel && truth.iter().all(|t| located.contains(t));
    Outcome {
        detected,
        exact,
        false_channel,
        ambiguous,
    }
}

/// Each method's outcome on `report` against `truth`, in [`METHODS`] order;
/// `None` where the method did not run on this window.
pub fn outcomes(report: &Report, truth: &[Channel]) -> [Option<Outcome>; METHODS.len()] {
    let ambiguous = |verdicts: &[causality::OutputVerdict]| {
        verdicts
            .iter()
            .any(|v| v.verdict == causality::Verdict::Ambiguous)
    };
    let v = &report.verdicts;
    let l = &report.located;
    let mismatched = &report.mismatched_outputs;
    METHODS.map(|method| match method {
        Method::FTest => {
            let located: Vec<Channel> = v
                .f_test
                .iter()
                .flat_map(|o| o.inputs.iter().map(|&j| Channel::new(o.output, j)))
                .collect();
            Some(compare(&located, mismatched, ambiguous(&v.f_test), truth))
        }
        Method::Band => {
            let located: Vec<Channel> = report
                .granger
                .iter()
                .filter(|p| p.band_causal)
                .map(|p| Channel::new(p.output, p.input))
                .collect();
            Some(compare(&located, &[], false, truth))
        }
        Method::Granger => l
            .granger
            .as_ref()
            .zip(v.granger.as_ref())
            .map(|(c, v)| compare(c, mismatched, ambiguous(v), truth)),
        Method::GrangerWald => l
            .granger_wald
            .as_ref()
            .zip(v.granger_wald.as_ref())
            .map(|(c, v)| compare(c, mismatched, ambiguous(v), truth)),
        Method::GrangerJoint => l
            .granger_joint
            .as_ref()
            .zip(v.granger_joint.as_ref())
            .map(|(c, v)| compare(c, &[], ambiguous(v), truth)),
        Method::PartialCorrelation => l
            .partial_correlation
            .as_ref()
            .zip(v.partial_correlation.as_ref())
            .map(|(c, v)| compare(c, &[], ambiguous(v), truth)),
        Method::Decussation => l
            .decussation
            .as_ref()
            .zip(v.decussation.as_ref())
            .map(|(c, v)| {
                let rows = report
                    .decussation
                    .as_ref()
                    .map_or(&[][..], |d| &d.abnormal_rows[..]);
                compare(c, rows, ambiguous(v), truth)
            }),
        Method::DecussationLoo => l
            .decussation_loo
            .as_ref()
            .zip(v.decussation_loo.as_ref())
            .map(|(c, v)| compare(c, &[], ambiguous(v), truth)),
    })
}
