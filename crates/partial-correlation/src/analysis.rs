//! Pre-whitening, partial correlations, Fisher z and the located channels.

use causality::{ArSpec, OutputVerdict, p_value_verdict};
use serde::Serialize;
use statrs::function::erf::erfc;

use crate::error::PartialCorrelationError;
use crate::precision::{self, centred};
use crate::settings::PartialCorrelationSettings;

// Every regressor needs `SAMPLES_PER_REGRESSOR` samples: the rule of `causality`.
use causality::SAMPLES_PER_REGRESSOR;
use signal::{Channel, Problem, one_based};

/// The test of one channel `(i, j)`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ChannelCorrelation {
    /// Output `i`, 0-based (serialized 1-based).
    #[serde(serialize_with = "one_based::index")]
    pub output: usize,
    /// Input `j`, 0-based (serialized 1-based).
    #[serde(serialize_with = "one_based::index")]
    pub input: usize,
    /// Lag `s_ij` of the whitened input, `u_j(t − s_ij)`.
    pub lag: usize,
    /// Partial correlation `r` of whitened `ds_i(t)` and `u_j(t − s_ij)` given the
    /// controls.
    pub r: f64,
    /// Fisher `z = atanh(r) √(n − k − 3)`, `n` samples, `k` controls.
    pub z: f64,
    /// Two-sided `p = erfc(|z|/√2)`.
    pub p_value: f64,
    /// `p < α/(n_y n_u)`.
    pub significant: bool,
}

/// The partial-correlation method on one window.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PartialCorrelationResult {
    /// `α/(n_y n_u)`.
    pub pair_alpha: f64,
    /// Samples in each output's regression, per output.
    pub samples: Vec<usize>,
    /// Every channel, row-major over (output, input).
    pub channels: Vec<ChannelCorrelation>,
    /// Significant channels, sorted.
    pub located: Vec<Channel>,
    /// One verdict per output: **ambiguous** when a channel's p-value lies within
    /// `ambiguity_factor` of `α/(n_y n_u)`, **none** without a significant
    /// channel, else **located**. Margin: the smallest `|log10(p/α)|` (decades).
    pub verdicts: Vec<OutputVerdict>,
}

/// The sample partial correlation of `x` and `y` given `controls`: the Pearson
/// correlation of the residuals of `x` and `y` after least squares on the
/// controls and a constant. Every slice has the same length, which exceeds
/// `controls.len() + 3`. Errors name `x`, `y` and `control k` (1-based).
pub fn partial_correlation(
    x: &[f64],
    y: &[f64],
    controls: &[&[f64]],
) -> Result<f64, PartialCorrelationError> {
    signal::check_same_length(x, "x", y, "y")?;
    signal::check_finite(x, "x")?;
    signal::check_finite(y, "y")?;
    let mut names: Vec<String> = (0..controls.len())
        .map(|k| format!("control {}", k + 1))
        .collect();
    for (c, name) in controls.iter().zip(&names) {
        signal::check_same_length(x, "x", c, name)?;
        signal::check_finite(c, name)?;
    }
    if x.len() < controls.len() + 4 {
        return Err(PartialCorrelationError::TooFewSamples {
            what: "partial correlation of x and y".to_owned(),
            samples: x.len(),
            usable: x.len(),
            needed: controls.len() + 4,
        });
    }
    names.extend(["y".to_owned(), "x".to_owned()]);
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    precision::given(x, y, controls, &names)
}

/// The sample of a partial correlation: `n` samples, `k` controls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FisherSample {
    /// `n`, the samples of the regression.
    pub samples: usize,
    /// `k`, the controls the correlation is conditioned on.
    pub controls: usize,
}

/// Fisher's `z = atanh(r) √(n − k − 3)` and its two-sided normal p-value
/// `erfc(|z|/√2)`, for a partial correlation on `sample`.
pub fn fisher_z(r: f64, sample: FisherSample) -> (f64, f64) {
    let dof = sample.samples as f64 - sample.controls as f64 - 3.0;
    let z = r.atanh() * dof.max(0.0).sqrt();
    (z, erfc(z.abs() / std::f64::consts::SQRT_2))
}

/// `w(t) = x(t) − Σ α_k x(t−k)` for `t = p … N−1` (exact, no start-up transient),
/// `x` demeaned.
fn whiten(x: &[f64], ar: &[f64]) -> Vec<f64> {
    let p = ar.len();
    (p..x.len())
        .map(|t| {
            x[t] - ar
                .iter()
                .enumerate()
                .map(|(k, a)| a * x[t - k - 1])
                .sum::<f64>()
        })
        .collect()
}

/// The partial-correlation method (Badwe et al. 2009, our reading; see the crate
/// documentation) on `problem`'s longest segment ([`Problem::longest_segment`]:
/// the whitening filter and the regressions run across one continuous window),
/// with the lags `s_ij = d_ij + 1` of the problem and its names in every error.
pub fn diagnose(
    problem: &Problem<'_>,
    settings: &PartialCorrelationSettings,
) -> Result<PartialCorrelationResult, PartialCorrelationError> {
    settings.validate()?;
    let continuous = problem.longest_segment();
    let ds = continuous.data().disturbance.series();
    let inputs = continuous.data().inputs.series();
    let (n_y, n_u) = (problem.outputs(), problem.inputs());
    let lags = problem.lags();
    let ds_names = &problem.names().ds;
    let u_names = &problem.names().inputs;
    for (series, name) in ds.iter().zip(ds_names).chain(inputs.iter().zip(u_names)) {
        signal::check_varying(series, name)?;
    }
    let samples = ds[0].len();
    let p = settings.whitening_order;
    let pair_alpha = causality::pair_alpha(settings.alpha, problem);
    let centred_inputs: Vec<Vec<f64>> = inputs.iter().map(|u| centred(u)).collect();

    let mut channels = Vec::with_capacity(n_y * n_u);
    let mut located = Vec::new();
    let mut verdicts = Vec::with_capacity(n_y);
    let mut used = Vec::with_capacity(n_y);
    for (i, disturbance) in ds.iter().enumerate() {
        let spec = ArSpec {
            order: p,
            largest_lag: p,
        };
        let fit = causality::fit_ar(disturbance, &spec).map_err(|source| {
            PartialCorrelationError::Whitening {
                series: ds_names[i].clone(),
                source,
            }
        })?;
        let whitened_ds = whiten(&centred(disturbance), &fit.coefficients);
        let whitened_u: Vec<Vec<f64>> = centred_inputs
            .iter()
            .map(|u| whiten(u, &fit.coefficients))
            .collect();
        // Whitened index w = t − p; the regression runs over w = s_max … len−1.
        let s_max = lags.row(i).iter().copied().max().unwrap_or(1);
        let length = whitened_ds.len();
        let controls_count = if settings.condition_on_other_inputs {
            n_u - 1
        } else {
            0
        };
        let needed = SAMPLES_PER_REGRESSOR * (controls_count + 1);
        let usable = length.saturating_sub(s_max);
        if usable < needed {
            return Err(PartialCorrelationError::TooFewSamples {
                what: format!("output {}", i + 1),
                samples,
                usable,
                needed,
            });
        }
        let target = &whitened_ds[s_max..];
        let lagged: Vec<&[f64]> = (0..n_u)
            .map(|j| {
                let s = lags.row(i)[j];
                &whitened_u[j][s_max - s..length - s]
            })
            .collect();
        let lagged_names: Vec<String> = (0..n_u)
            .map(|j| format!("whitened {}(t−{})", u_names[j], lags.row(i)[j]))
            .collect();
        let first = channels.len();
        let target_name = format!("whitened {}", ds_names[i]);
        let correlations = if settings.condition_on_other_inputs {
            let mut names: Vec<&str> = lagged_names.iter().map(String::as_str).collect();
            names.push(&target_name);
            precision::each_given_the_others(target, &lagged, &names)?
        } else {
            lagged
                .iter()
                .zip(&lagged_names)
                .map(|(input, name)| precision::given(target, input, &[], &[name, &target_name]))
                .collect::<Result<Vec<f64>, _>>()?
        };
        for (j, r) in correlations.into_iter().enumerate() {
            let (z, p_value) = fisher_z(
                r,
                FisherSample {
                    samples: usable,
                    controls: controls_count,
                },
            );
            let significant = p_value < pair_alpha;
            if significant {
                located.push(Channel::new(i, j));
            }
            channels.push(ChannelCorrelation {
                output: i,
                input: j,
                lag: lags.row(i)[j],
                r,
                z,
                p_value,
                significant,
            });
        }
        verdicts.push(output_verdict(
            i,
            &channels[first..],
            pair_alpha,
            settings.ambiguity_factor,
        ));
        used.push(usable);
    }
    Ok(PartialCorrelationResult {
        pair_alpha,
        samples: used,
        channels,
        located,
        verdicts,
    })
}

/// The verdict of one output (see [`PartialCorrelationResult::verdicts`]).
pub(crate) fn output_verdict(
    output: usize,
    channels: &[ChannelCorrelation],
    pair_alpha: f64,
    factor: f64,
) -> OutputVerdict {
    let tests = channels.iter().map(|c| (c.input, c.p_value, c.significant));
    p_value_verdict(output, tests, pair_alpha, factor)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use causality::Verdict;

    #[test]
    fn fisher_z_of_known_values() {
        // atanh(0.5) = 0.549306…; with n − k − 3 = 100, z = 5.49306.
        let (z, p) = fisher_z(
            0.5,
            FisherSample {
                samples: 104,
                controls: 1,
            },
        );
        assert_abs_diff_eq!(z, 5.493_061_443_340_549, epsilon = 1e-12);
        // Two-sided normal tail at 5.49306: 3.951e-8.
        assert!((p - 3.951e-8).abs() < 0.01e-8, "p = {p}");
        let (z0, p0) = fisher_z(
            0.0,
            FisherSample {
                samples: 50,
                controls: 0,
            },
        );
        assert_abs_diff_eq!(z0, 0.0);
        assert_abs_diff_eq!(p0, 1.0, epsilon = 1e-15);
    }

    #[test]
    fn whitening_is_the_exact_ar_residual() {
        let x = [1.0, 2.0, 0.5, -1.0, 3.0];
        let w = whiten(&x, &[0.5, -0.25]);
        assert_eq!(w.len(), 3);
        assert_abs_diff_eq!(w[0], 0.5 - 0.5 * 2.0 + 0.25 * 1.0, epsilon = 1e-15);
        assert_abs_diff_eq!(w[2], 3.0 + 0.5 + 0.25 * 0.5, epsilon = 1e-15);
    }

    #[test]
    fn a_control_equal_to_another_is_refused_by_name() {
        let x: Vec<f64> = (0..40).map(|t| (t as f64 * 0.7).sin()).collect();
        let y: Vec<f64> = (0..40).map(|t| (t as f64 * 1.3).cos()).collect();
        let c: Vec<f64> = (0..40).map(|t| (t as f64 * 0.3).sin()).collect();
        let err = partial_correlation(&x, &y, &[&c, &c]).unwrap_err();
        assert!(err.to_string().contains("control 2"), "{err}");
    }

    fn channel(input: usize, p_value: f64, alpha: f64) -> ChannelCorrelation {
        ChannelCorrelation {
            output: 0,
            input,
            lag: 1,
            r: 0.0,
            z: 0.0,
            p_value,
            significant: p_value < alpha,
        }
    }

    #[test]
    fn verdicts_located_ambiguous_and_none() {
        let alpha = 1e-3;
        let clear = [channel(0, 1e-9, alpha), channel(1, 0.5, alpha)];
        let v = output_verdict(0, &clear, alpha, 10.0);
        assert_eq!(v.verdict, Verdict::Located);
        assert_eq!(v.inputs, vec![0]);
        // min(|log10(1e-9/1e-3)|, |log10(0.5/1e-3)|) = min(6, 2.699)
        assert_abs_diff_eq!(v.margin.unwrap(), 500f64.log10(), epsilon = 1e-12);
        // p = 5e-3 is within a factor 10 above α: not significant, but ambiguous.
        let near = [channel(0, 1e-9, alpha), channel(1, 5e-3, alpha)];
        assert_eq!(
            output_verdict(0, &near, alpha, 10.0).verdict,
            Verdict::Ambiguous
        );
        // p = 2e-4 is significant but within a factor 10 below α.
        let weak = [channel(0, 2e-4, alpha), channel(1, 0.5, alpha)];
        assert_eq!(
            output_verdict(0, &weak, alpha, 10.0).verdict,
            Verdict::Ambiguous
        );
        let nothing = [channel(0, 0.3, alpha), channel(1, 0.5, alpha)];
        let v = output_verdict(0, &nothing, alpha, 10.0);
        assert_eq!(v.verdict, Verdict::None);
        assert!(v.inputs.is_empty());
    }
}
