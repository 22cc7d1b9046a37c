//! The methods a sweep counts and the one comparison of a located set with the truth.

use plant::Channel;
use serde::{Deserialize, Serialize};

use causality::{OutputVerdict, Verdict};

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
    /// Confidently wrong: some located channel is not in the truth and its
    /// output's verdict is `located` (for a method without verdicts, every
    /// location is confident). What a reader would act on.
    pub confident_false: bool,
}

/// A method's answer in one run, as [`compare`] reads it.
#[derive(Debug, Clone, Copy)]
pub struct Answer<'a> {
    /// The channels it locates.
    pub located: &'a [Channel],
    /// The outputs it calls mismatched (the outputs of `located` count whether
    /// listed or not; the Granger rules also flag an output whose input they
    /// cannot locate).
    pub flagged: &'a [usize],
    /// Its verdict per output; `None` for a method without verdicts (the band
    /// rule), whose every location is confident.
    pub verdicts: Option<&'a [OutputVerdict]>,
}

/// The one comparison of a method's answer with the truth (the mismatched
/// channels).
pub fn compare(answer: Answer<'_>, truth: &[Channel]) -> Outcome {
    let in_truth = |c: &Channel| truth.contains(c);
    let truth_output = |o: usize| truth.iter().any(|t| t.output == o);
    let Answer {
        located, flagged, ..
    } = answer;
    let detected =
        flagged.iter().any(|&o| truth_output(o)) || located.iter().any(|c| truth_output(c.output));
    let false_channel = located.iter().any(|c| !in_truth(c));
    let exact = !false_channel && truth.iter().all(|t| located.contains(t));
    let verdict_of = |output: usize| {
        answer
            .verdicts
            .and_then(|v| v.iter().find(|v| v.output == output))
            .map(|v| v.verdict)
    };
    let confident =
        |c: &Channel| answer.verdicts.is_none() || verdict_of(c.output) == Some(Verdict::Located);
    let ambiguous = answer
        .verdicts
        .is_some_and(|v| v.iter().any(|v| v.verdict == Verdict::Ambiguous));
    Outcome {
        detected,
        exact,
        false_channel,
        ambiguous,
        confident_false: located.iter().any(|c| !in_truth(c) && confident(c)),
    }
}

/// Each method's outcome on `report` against `truth`, in [`METHODS`] order;
/// `None` where the method did not run on this window.
pub fn outcomes(report: &Report, truth: &[Channel]) -> [Option<Outcome>; METHODS.len()] {
    let v = &report.verdicts;
    let l = &report.located;
    let mismatched = &report.mismatched_outputs[..];
    let answer = |located: &[Channel], flagged: &[usize], verdicts: &[OutputVerdict]| {
        compare(
            Answer {
                located,
                flagged,
                verdicts: Some(verdicts),
            },
            truth,
        )
    };
    METHODS.map(|method| match method {
        Method::FTest => {
            let located: Vec<Channel> = v
                .f_test
                .iter()
                .flat_map(|o| o.inputs.iter().map(|&j| Channel::new(o.output, j)))
                .collect();
            Some(answer(&located, mismatched, &v.f_test))
        }
        Method::Band => {
            let located: Vec<Channel> = report
                .granger
                .iter()
                .filter(|p| p.band_causal)
                .map(|p| Channel::new(p.output, p.input))
                .collect();
            let band = Answer {
                located: &located,
                flagged: &[],
                verdicts: None,
            };
            Some(compare(band, truth))
        }
        Method::Granger => l
            .granger
            .as_ref()
            .zip(v.granger.as_ref())
            .map(|(c, v)| answer(c, mismatched, v)),
        Method::GrangerWald => l
            .granger_wald
            .as_ref()
            .zip(v.granger_wald.as_ref())
            .map(|(c, v)| answer(c, mismatched, v)),
        Method::GrangerJoint => l
            .granger_joint
            .as_ref()
            .zip(v.granger_joint.as_ref())
            .map(|(c, v)| answer(c, &[], v)),
        Method::PartialCorrelation => l
            .partial_correlation
            .as_ref()
            .zip(v.partial_correlation.as_ref())
            .map(|(c, v)| answer(c, &[], v)),
        Method::Decussation => l
            .decussation
            .as_ref()
            .zip(v.decussation.as_ref())
            .map(|(c, v)| {
                let rows = report
                    .decussation
                    .as_ref()
                    .map_or(&[][..], |d| &d.abnormal_rows[..]);
                answer(c, rows, v)
            }),
        Method::DecussationLoo => l
            .decussation_loo
            .as_ref()
            .zip(v.decussation_loo.as_ref())
            .map(|(c, v)| answer(c, &[], v)),
    })
}
