//! The assistant noise model of a causal pair (SPEC §4.3): the ARX fit's AR part
//! against the output's noise reference — the paper's `over_limit` count and the
//! Wald statistic — and the noise references themselves.

use faer::{Mat, Side};
use serde::Serialize;

use crate::distributions::chi_square_survival;
use crate::error::CausalityError;
use crate::least_squares::{ArSpec, NestedFactor, fit_ar_segments, sub_block};
use crate::sample::{MeanHandling, Segments};
use crate::settings::{GrangerSettings, NoiseReference};
use signal::{Panel, one_based};

/// The assistant noise model of one causal pair: ARX(n_t, full)'s AR part against
/// the reference.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AssistantPair {
    /// Output `i`, 0-based (serialized 1-based).
    #[serde(serialize_with = "one_based::index")]
    pub output: usize,
    /// Input `j`, 0-based (serialized 1-based).
    #[serde(serialize_with = "one_based::index")]
    pub input: usize,
    /// `α̂_1 … α̂_{n_t}` of ARX(n_t, full).
    pub ar_coefficients: Vec<f64>,
    /// Their standard errors `√C_kk` (without the reference's part).
    pub standard_errors: Vec<f64>,
    /// `α^ref_1 … α^ref_{n_t}`.
    pub reference: Vec<f64>,
    /// Number of `k` with `|α̂_k − α^ref_k| > coefficient_tolerance`.
    pub over_limit: usize,
    /// `W = δᵀ C⁻¹ δ`, `δ = α̂ − α^ref`.
    pub wald: f64,
    /// `P(χ²_{n_t} > W)`.
    pub wald_p: f64,
    /// Paper rule: `over_limit ≤ max_over_limit`.
    pub located_paper: bool,
    /// Wald rule: the smallest `W` among the output's causal inputs.
    pub located_wald: bool,
}

struct AssistantFit {
    coefficients: Vec<f64>,
    /// AR block of `σ̂² (XᵀX)⁻¹`, `n_t × n_t` row-major.
    covariance: Vec<f64>,
}

/// One reference per output.
pub(crate) fn check_reference(
    reference: &NoiseReference<'_>,
    outputs: usize,
) -> Result<(), CausalityError> {
    let (what, got) = match reference {
        NoiseReference::Configured(r) => ("configured noise reference", r.len()),
        NoiseReference::Baseline(r) | NoiseReference::BaselineSegments { ds: r, .. } => {
            ("baseline ds", r.count())
        }
        NoiseReference::None => return Ok(()),
    };
    if got == outputs {
        Ok(())
    } else {
        Err(CausalityError::Dimension {
            what: what.to_owned(),
            got,
            expected: outputs,
        })
    }
}

/// The reference `α^ref` of one output, and its covariance when it was estimated.
pub(crate) struct OutputReference {
    pub(crate) coefficients: Vec<f64>,
    pub(crate) covariance: Option<Vec<f64>>,
}

/// Per output: the configured coefficients zero-padded or truncated to `n_t`, or the
/// AR(n_t) fit of the baseline `ds_i` on `t = L … N_b−1`. `None` without a reference.
pub(crate) fn output_references(
    reference: &NoiseReference<'_>,
    n_t: usize,
    start: usize,
    mean: MeanHandling,
) -> Result<Option<Vec<OutputReference>>, CausalityError> {
    let baseline = |series: &Panel<'_>, segments: Option<&Segments>| {
        series
            .series()
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let whole = Segments::whole(s.len());
                let fit = fit_ar_segments(
                    s,
                    &format!("baseline ds_{}", i + 1),
                    &ArSpec {
                        order: n_t,
                        largest_lag: start,
                    },
                    segments.unwrap_or(&whole),
                    mean,
                )?;
                Ok(OutputReference {
                    coefficients: fit.coefficients,
                    covariance: Some(fit.covariance),
                })
            })
            .collect::<Result<Vec<_>, _>>()
            .map(Some)
    };
    match reference {
        NoiseReference::None => Ok(None),
        NoiseReference::Configured(coefficients) => coefficients
            .iter()
            .enumerate()
            .map(|(i, c)| {
                signal::check_finite(
                    c,
                    &format!("configured noise reference of output {}", i + 1),
                )?;
                let mut padded = vec![0.0; n_t];
                padded.iter_mut().zip(c).for_each(|(p, v)| *p = *v);
                Ok(OutputReference {
                    coefficients: padded,
                    covariance: None,
                })
            })
            .collect::<Result<Vec<_>, _>>()
            .map(Some),
        NoiseReference::Baseline(series) => baseline(series, None),
        NoiseReference::BaselineSegments { ds, segments } => baseline(ds, Some(segments)),
    }
}

/// Both assistant rules' statistics for one causal pair; `located_wald` is decided
/// later, across the output's causal pairs.
pub(crate) fn assistant_pair(
    full_factor: &NestedFactor,
    intercepts: usize,
    reference: &OutputReference,
    (output, input): (usize, usize),
    settings: &GrangerSettings,
) -> Result<AssistantPair, CausalityError> {
    let n_t = settings.test_order;
    let fit = assistant_fit(full_factor, intercepts, n_t);
    let standard_errors = (0..n_t)
        .map(|k| fit.covariance[k * n_t + k].sqrt())
        .collect();
    let mut covariance = fit.covariance;
    if let Some(extra) = &reference.covariance {
        covariance.iter_mut().zip(extra).for_each(|(c, e)| *c += e);
    }
    let delta: Vec<f64> = fit
        .coefficients
        .iter()
        .zip(&reference.coefficients)
        .map(|(a, r)| a - r)
        .collect();
    let over_limit = delta
        .iter()
        .filter(|d| d.abs() > settings.coefficient_tolerance)
        .count();
    let wald = wald_statistic(&delta, &covariance).ok_or(
        CausalityError::CovarianceNotPositiveDefinite {
            output: output + 1,
            input: input + 1,
        },
    )?;
    Ok(AssistantPair {
        output,
        input,
        ar_coefficients: fit.coefficients,
        standard_errors,
        reference: reference.coefficients.clone(),
        over_limit,
        wald,
        wald_p: chi_square_survival(wald, n_t as f64),
        located_paper: over_limit <= settings.max_over_limit,
        located_wald: false,
    })
}

/// ARX(n_t, full) from the pair's interleaved factor: its first `c + 2 n_t`
/// columns (`c` intercepts first), AR coefficients at the even positions after
/// them; `σ̂² = RSS/(N_eff − c − 2 n_t)`.
fn assistant_fit(full_factor: &NestedFactor, intercepts: usize, n_t: usize) -> AssistantFit {
    let k = intercepts + 2 * n_t;
    let beta = full_factor.coefficients(k);
    let scale = full_factor.rss(k) / (full_factor.effective_samples() - k) as f64;
    let positions: Vec<usize> = (0..n_t).map(|e| intercepts + 2 * e).collect();
    let covariance = sub_block(&full_factor.unscaled_covariance(k), k, &positions);
    AssistantFit {
        coefficients: positions.iter().map(|&p| beta[p]).collect(),
        covariance: covariance.iter().map(|c| c * scale).collect(),
    }
}

/// `δᵀ C⁻¹ δ` through a Cholesky factorization; `None` when `C` is not positive
/// definite.
pub(crate) fn wald_statistic(delta: &[f64], covariance: &[f64]) -> Option<f64> {
    let n = delta.len();
    let c = Mat::from_fn(n, n, |a, b| covariance[a * n + b]);
    let llt = c.llt(Side::Lower).ok()?;
    // W = ‖L⁻¹ δ‖², by forward substitution on L.
    let l = llt.L();
    let mut y = vec![0.0; n];
    for a in 0..n {
        let known: f64 = (0..a).map(|b| l[(a, b)] * y[b]).sum();
        y[a] = (delta[a] - known) / l[(a, a)];
    }
    Some(y.iter().map(|v| v * v).sum())
}
