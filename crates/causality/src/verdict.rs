//! How sure a location is: a verdict `located`, `ambiguous` or `none` and a margin
//! per output, for every method of the report.
//!
//! The rules of the Granger-based methods live here; `decussation` and
//! `partial-correlation` apply the same [`Verdict`] type to their own statistics.
//! Margins are numbers in the unit of each method's statistic (documented on each
//! function), so a user sees how far from a tie or a threshold a location is.

use serde::Serialize;
use signal::one_based;

use crate::assistant::AssistantPair;
use crate::diagnosis::Diagnosis;
use crate::pair::GrangerPair;
use crate::settings::GrangerSettings;

/// How sure a method is about the channels it locates in one output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// A clear location, outside every ambiguity band.
    Located,
    /// The statistics do not separate the candidates (or sit near a threshold):
    /// the channels listed are candidates, not a pick. Collect more data.
    Ambiguous,
    /// Nothing located in this output.
    None,
    /// The output was not tested: the data screen made it untestable (a
    /// constant or sample-and-hold output); the report's notes say why.
    #[serde(rename = "not tested")]
    NotTested,
}

impl Verdict {
    /// `located`, `ambiguous`, `none`, `not tested`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Located => "located",
            Self::Ambiguous => "ambiguous",
            Self::None => "none",
            Self::NotTested => "not tested",
        }
    }
}

/// A method's verdict on one output: the channels it points at (the pick when
/// located, every candidate when ambiguous, empty when none) and the margin.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OutputVerdict {
    /// Output `i`, 0-based (serialized 1-based).
    #[serde(serialize_with = "one_based::index")]
    pub output: usize,
    /// `located`, `ambiguous` or `none`.
    pub verdict: Verdict,
    /// Inputs `j`, 0-based (serialized 1-based), ascending.
    #[serde(serialize_with = "one_based::list")]
    pub inputs: Vec<usize>,
    /// How far the decision is from flipping, in the unit each method documents;
    /// `None` (serialized `null`) when there was nothing to compare.
    pub margin: Option<f64>,
}

/// Bands of the verdicts of the Granger-based rules.
#[derive(Clone, Debug, PartialEq)]
pub struct VerdictSettings {
    /// Wald rule: the pick is ambiguous when a second candidate's `W` is below
    /// `wald_factor ×` the smallest `W`. Default 2 (a ratio of two χ² statistics
    /// with `n_t = 20` degrees of freedom under the same hypothesis exceeds 2 with
    /// probability about 0.07, so closer values do not separate).
    pub wald_factor: f64,
    /// Significance of each Wald test (`P(χ²_{n_t} > W) < wald_alpha` rejects the
    /// noise model). Default 0.01.
    pub wald_alpha: f64,
    /// F-type tests (the Granger F-test, the joint block test, the partial
    /// correlation's Fisher z): a p-value within this factor of its corrected `α`
    /// (`α/f ≤ p ≤ f α`) is ambiguous. Default 10.
    pub p_factor: f64,
    /// Paper rule: ambiguous when a candidate's `over_limit` is within this many
    /// coefficients of `max_over_limit`. Default 1.
    pub over_limit_band: usize,
}

impl Default for VerdictSettings {
    fn default() -> Self {
        Self {
            wald_factor: 2.0,
            wald_alpha: 0.01,
            p_factor: 10.0,
            over_limit_band: 1,
        }
    }
}

/// Decades between a p-value and its threshold, `|log10(p/α)|`: the margin of every
/// p-value rule.
pub fn decades(p: f64, alpha: f64) -> f64 {
    (p.max(f64::MIN_POSITIVE) / alpha).log10().abs()
}

/// Whether `p` lies in the ambiguity band `[α/f, f α]`.
pub fn near_threshold(p: f64, alpha: f64, factor: f64) -> bool {
    p >= alpha / factor && p <= alpha * factor
}

/// The Wald rule's verdict on one mismatched output from its causal candidates
/// (the assistant pairs of that output).
///
/// Sorted by `W`: the pick is the smallest. **Ambiguous** (all candidates listed
/// that are within `wald_factor` of the smallest, or all of them when the smallest
/// rejects) when even the smallest `W` rejects the noise model at `wald_alpha`
/// (no candidate's AR part matches the noise: the mismatch is not in one
/// channel), when a second `W` is within `wald_factor ×` the smallest, or when a
/// second candidate does not reject either (the tests do not separate).
/// **Located** otherwise. Margin: `W_2/W_1`, the ratio of the two smallest `W`
/// (`null` with a single candidate).
pub fn wald_verdict(
    output: usize,
    candidates: &[&AssistantPair],
    settings: &VerdictSettings,
) -> OutputVerdict {
    let mut sorted: Vec<&AssistantPair> = candidates.to_vec();
    sorted.sort_by(|a, b| a.wald.total_cmp(&b.wald).then(a.input.cmp(&b.input)));
    let Some(best) = sorted.first() else {
        return OutputVerdict {
            output,
            verdict: Verdict::None,
            inputs: Vec::new(),
            margin: None,
        };
    };
    let margin = sorted.get(1).map(|second| second.wald / best.wald);
    let best_rejects = best.wald_p < settings.wald_alpha;
    let mut inputs: Vec<usize> = if best_rejects {
        sorted.iter().map(|a| a.input).collect()
    } else {
        sorted
            .iter()
            .filter(|a| {
                a.wald < settings.wald_factor * best.wald || a.wald_p >= settings.wald_alpha
            })
            .map(|a| a.input)
            .collect()
    };
    inputs.sort_unstable();
    let verdict = if best_rejects || inputs.len() > 1 {
        Verdict::Ambiguous
    } else {
        Verdict::Located
    };
    OutputVerdict {
        output,
        verdict,
        inputs,
        margin,
    }
}

/// The verdicts of the F-test, the paper rule and the Wald rule on every output
/// of a diagnosis; all three empty without a noise reference for the two
/// assistant rules.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GrangerVerdicts {
    /// F-test (Bonferroni): causal inputs per output. Ambiguous when some pair's
    /// p-value is within `p_factor` of the corrected `α`; margin: the smallest
    /// `|log10(p/α)|` over the output's pairs, in decades.
    pub f_test: Vec<OutputVerdict>,
    /// Paper rule (`over_limit ≤ max_over_limit`) on the mismatched outputs.
    /// Ambiguous when the F-test is ambiguous on the output, when more than one
    /// input is located, or when a candidate's `over_limit` is within
    /// `over_limit_band` of `max_over_limit`; margin: the smallest
    /// `|over_limit − max_over_limit|` (coefficients).
    pub paper: Vec<OutputVerdict>,
    /// Wald rule ([`wald_verdict`]) on the mismatched outputs; also ambiguous
    /// when the F-test is ambiguous on the output (the causal candidates are
    /// undecided), its inputs then including those whose p-value is in the band.
    pub wald: Vec<OutputVerdict>,
}

impl Diagnosis {
    /// The verdict and margin per output of the F-test and of both assistant rules
    /// ([`granger_verdicts`]). Defined here, beside the rules, so that the
    /// diagnosis does not depend on its verdicts.
    pub fn verdicts(&self, verdict_settings: &VerdictSettings) -> GrangerVerdicts {
        granger_verdicts(self, &self.settings, verdict_settings)
    }
}

/// The verdict of one output from its tests, `(input, p-value, significant)` per
/// tested input: **ambiguous** when some p-value lies within `factor` of `alpha`
/// ([`near_threshold`]), **none** without a significant test, else **located**
/// (the significant inputs). Margin: the smallest `|log10(p/α)|` ([`decades`]),
/// `None` without a test. The F-test, the joint rule and the partial correlation
/// all decide this way.
pub fn p_value_verdict(
    output: usize,
    tests: impl IntoIterator<Item = (usize, f64, bool)>,
    alpha: f64,
    factor: f64,
) -> OutputVerdict {
    let mut inputs = Vec::new();
    let mut near = false;
    let mut margin = f64::INFINITY;
    for (input, p, significant) in tests {
        if significant {
            inputs.push(input);
        }
        near |= near_threshold(p, alpha, factor);
        margin = margin.min(decades(p, alpha));
    }
    let verdict = if near {
        Verdict::Ambiguous
    } else if inputs.is_empty() {
        Verdict::None
    } else {
        Verdict::Located
    };
    OutputVerdict {
        output,
        verdict,
        inputs,
        margin: margin.is_finite().then_some(margin),
    }
}

/// The F-test, paper-rule and Wald-rule verdicts of `diagnosis`, diagnosed with
/// `granger` (its test order and `max_over_limit`). The paper and Wald
/// lists have one entry per mismatched output and are empty without a reference.
pub fn granger_verdicts(
    diagnosis: &Diagnosis,
    granger: &GrangerSettings,
    settings: &VerdictSettings,
) -> GrangerVerdicts {
    let alpha = diagnosis.pair_alpha;
    let max_over_limit = granger.max_over_limit;
    let n_t = granger.test_order;
    let f_test: Vec<OutputVerdict> = (0..diagnosis.outputs)
        .map(|i| {
            let pairs = &diagnosis.granger[i * diagnosis.inputs..(i + 1) * diagnosis.inputs];
            let tests = pairs
                .iter()
                .map(|p: &GrangerPair| (p.input, p.sweep.full.p_value[n_t - 1], p.causal));
            p_value_verdict(i, tests, alpha, settings.p_factor)
        })
        .collect();
    let mut paper = Vec::new();
    let mut wald = Vec::new();
    if !diagnosis.assistant.is_empty() {
        for &i in &diagnosis.mismatched_outputs {
            let candidates: Vec<&AssistantPair> = diagnosis
                .assistant
                .iter()
                .filter(|a| a.output == i)
                .collect();
            let mut by_wald = wald_verdict(i, &candidates, settings);
            if f_test[i].verdict == Verdict::Ambiguous && by_wald.verdict != Verdict::None {
                // The candidates are the causal inputs; an input whose p-value
                // is at the threshold may be the wrong channel and is not among
                // them, or a candidate is not clearly causal: the candidate set
                // itself is undecided (the paper rule's own condition).
                by_wald.verdict = Verdict::Ambiguous;
                let pairs = &diagnosis.granger[i * diagnosis.inputs..(i + 1) * diagnosis.inputs];
                for pair in pairs {
                    let p = pair.sweep.full.p_value[n_t - 1];
                    if near_threshold(p, alpha, settings.p_factor)
                        && !by_wald.inputs.contains(&pair.input)
                    {
                        by_wald.inputs.push(pair.input);
                    }
                }
                by_wald.inputs.sort_unstable();
            }
            wald.push(by_wald);
            let inputs: Vec<usize> = candidates
                .iter()
                .filter(|a| a.located_paper)
                .map(|a| a.input)
                .collect();
            let margin = candidates
                .iter()
                .map(|a| a.over_limit.abs_diff(max_over_limit))
                .min();
            let near = margin.is_some_and(|m| m <= settings.over_limit_band);
            let verdict = if inputs.is_empty() && !near {
                Verdict::None
            } else if near || inputs.len() > 1 || f_test[i].verdict == Verdict::Ambiguous {
                Verdict::Ambiguous
            } else {
                Verdict::Located
            };
            paper.push(OutputVerdict {
                output: i,
                verdict,
                inputs,
                margin: margin.map(|m| m as f64),
            });
        }
    }
    GrangerVerdicts {
        f_test,
        paper,
        wald,
    }
}
