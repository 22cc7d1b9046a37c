//! The whole Granger diagnosis of a data set: every (output, input) sweep, the
//! decisions, the assistant noise model and the located channels (SPEC §4), in a
//! value that serializes to the report keys of SPEC §6.
//!
//! Rust fields hold 0-based indices; serialization writes them 1-based.

use faer::{Mat, Side};
use serde::Serialize;
use serde::ser::Serializer;

use crate::bonferroni::pair_alpha;
use crate::distributions::chi_square_survival;
use crate::error::CausalityError;
use crate::least_squares::{ArSpec, NestedFactor, check_design, fit_ar_segments, sub_block};
use crate::sample::{Design, MeanHandling, Segments, demeaned_by_segment};
use crate::settings::{GrangerSettings, NoiseReference};
use crate::sweep::{
    ArFamily, OrderSweep, PairNames, WindowSweep, largest_regressor_count, sweep_prepared,
};
use signal::{Channel, LagMatrix, Panel, Problem, one_based};

/// The Granger sweep and decisions of one (output, input) pair.
#[derive(Clone, Debug, PartialEq)]
pub struct GrangerPair {
    /// Output `i`, 0-based (serialized 1-based).
    pub output: usize,
    /// Input `j`, 0-based (serialized 1-based).
    pub input: usize,
    /// All orders, all windows, with coefficients.
    pub sweep: OrderSweep,
    /// The output's limit band `[b(1 − z√(2/N_eff)), b(1 + z√(2/N_eff))]`.
    pub band: [f64; 2],
    /// F-test (window `full`, order `n_t`) p-value below `α/(n_y n_u)`.
    pub causal: bool,
    /// The paper's band rule: `σ²_F(n_t)` (window `full`) below the band.
    pub band_causal: bool,
    /// The test order `n_t` of the decisions.
    pub test_order: usize,
    /// `α̂_1 … α̂_{n_t}`, the AR part of ARX(n_t, full): what the assistant noise
    /// model compares with its reference (kept when the sweep's every-order
    /// coefficients are not, see [`GrangerSettings::coefficients`]).
    pub test_ar_coefficients: Vec<f64>,
}

impl GrangerPair {
    /// The channel of the pair.
    pub fn channel(&self) -> Channel {
        Channel::new(self.output, self.input)
    }

    /// `F` of window `full` at the test order.
    pub fn f_stat(&self) -> f64 {
        self.sweep.full.f_stat[self.test_order - 1]
    }

    /// The p-value of window `full` at the test order, which decides `causal`.
    pub fn p_value(&self) -> f64 {
        self.sweep.full.p_value[self.test_order - 1]
    }

    /// `σ²_F(n_t)` of window `full`, which the band rule compares with the band.
    pub fn residual_variance(&self) -> f64 {
        self.sweep.full.residual_variance[self.test_order - 1]
    }
}

/// The serialized form: SPEC §6 keys first, then the paper windows and coefficients.
#[derive(Serialize)]
struct GrangerPairReport<'a> {
    output: usize,
    input: usize,
    orders: &'a [usize],
    var_ar: &'a [f64],
    var_arx: &'a [f64],
    index: &'a [f64],
    f_stat: &'a [f64],
    p_value: &'a [f64],
    band: [f64; 2],
    causal: bool,
    band_causal: bool,
    nominal_lag: usize,
    var_arx_paper1: &'a [f64],
    index_paper1: &'a [f64],
    f_stat_paper1: &'a [f64],
    p_value_paper1: &'a [f64],
    var_arx_paper2: &'a [f64],
    index_paper2: &'a [f64],
    f_stat_paper2: &'a [f64],
    p_value_paper2: &'a [f64],
    ar_coefficients_test: &'a [f64],
    #[serde(skip_serializing_if = "Option::is_none")]
    coefficients: Option<CoefficientsReport<'a>>,
}

#[derive(Serialize)]
struct CoefficientsReport<'a> {
    ar: &'a [Vec<f64>],
    full: WindowCoefficients<'a>,
    paper1: WindowCoefficients<'a>,
    paper2: WindowCoefficients<'a>,
}

#[derive(Serialize)]
struct WindowCoefficients<'a> {
    ar: &'a [Vec<f64>],
    input: &'a [Vec<f64>],
}

fn window_coefficients(w: &WindowSweep) -> WindowCoefficients<'_> {
    WindowCoefficients {
        ar: &w.ar_coefficients,
        input: &w.input_coefficients,
    }
}

impl Serialize for GrangerPair {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let s = &self.sweep;
        GrangerPairReport {
            output: self.output + 1,
            input: self.input + 1,
            orders: &s.orders,
            var_ar: &s.ar_variance,
            var_arx: &s.full.residual_variance,
            index: &s.full.index,
            f_stat: &s.full.f_stat,
            p_value: &s.full.p_value,
            band: self.band,
            causal: self.causal,
            band_causal: self.band_causal,
            nominal_lag: s.nominal_lag,
            var_arx_paper1: &s.paper1.residual_variance,
            index_paper1: &s.paper1.index,
            f_stat_paper1: &s.paper1.f_stat,
            p_value_paper1: &s.paper1.p_value,
            var_arx_paper2: &s.paper2.residual_variance,
            index_paper2: &s.paper2.index,
            f_stat_paper2: &s.paper2.f_stat,
            p_value_paper2: &s.paper2.p_value,
            ar_coefficients_test: &self.test_ar_coefficients,
            coefficients: (!s.ar_coefficients.is_empty()).then(|| CoefficientsReport {
                ar: &s.ar_coefficients,
                full: window_coefficients(&s.full),
                paper1: window_coefficients(&s.paper1),
                paper2: window_coefficients(&s.paper2),
            }),
        }
        .serialize(serializer)
    }
}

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

/// Where the assistant reference came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ReferenceKind {
    /// The configured noise model.
    Configured,
    /// AR(n_t) fits of baseline data.
    Baseline,
    /// No reference: the assistant rules did not run.
    None,
}

/// Located channels per method as `(output, input)`, 0-based (serialized as
/// `[[output, input], …]` 1-based), sorted.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Located {
    /// Paper rule: causal pairs with `over_limit ≤ max_over_limit`.
    pub granger: Vec<Channel>,
    /// Wald rule: per mismatched output, the causal input with the smallest `W`.
    pub granger_wald: Vec<Channel>,
}

/// Mismatched outputs for which a method located no input ("input not located").
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct NotLocated {
    /// Outputs, 0-based (serialized 1-based), left unlocated by the paper rule.
    #[serde(serialize_with = "one_based::list")]
    pub granger: Vec<usize>,
    /// Outputs, 0-based (serialized 1-based), left unlocated by the Wald rule.
    #[serde(serialize_with = "one_based::list")]
    pub granger_wald: Vec<usize>,
}

/// The Granger diagnosis of a data set.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Diagnosis {
    /// Number of outputs `n_y`.
    #[serde(skip)]
    pub outputs: usize,
    /// Number of inputs `n_u`.
    #[serde(skip)]
    pub inputs: usize,
    /// Samples `N` in the analysis window.
    pub samples: usize,
    /// `N_eff = N − L`.
    pub effective_samples: usize,
    /// `L`, the largest lag of any model: every model is fitted on `t = L … N−1`.
    pub largest_lag: usize,
    /// `α/(n_y n_u)`, the per-pair significance level.
    pub pair_alpha: f64,
    /// All pairs, row-major over (output, input).
    pub granger: Vec<GrangerPair>,
    /// Where the assistant reference came from.
    pub reference: ReferenceKind,
    /// The assistant noise model of every causal pair (empty without a reference).
    pub assistant: Vec<AssistantPair>,
    /// Outputs with at least one causal pair, 0-based (serialized 1-based).
    #[serde(serialize_with = "one_based::list")]
    pub mismatched_outputs: Vec<usize>,
    /// Mismatched outputs without a located input, per method (empty without a
    /// reference, since no rule ran).
    pub not_located: NotLocated,
    /// Located channels per method.
    pub located: Located,
    /// The settings of the diagnosis.
    #[serde(skip)]
    pub settings: GrangerSettings,
}

impl Diagnosis {
    /// The causal pairs (F-test at the test order).
    pub fn causal_channels(&self) -> Vec<Channel> {
        self.granger
            .iter()
            .filter(|p| p.causal)
            .map(GrangerPair::channel)
            .collect()
    }

    /// The pair of `channel`; `None` outside the diagnosis.
    pub fn pair(&self, channel: Channel) -> Option<&GrangerPair> {
        if channel.output < self.outputs && channel.input < self.inputs {
            self.granger
                .get(channel.output * self.inputs + channel.input)
        } else {
            None
        }
    }
}

/// `L = max(max_order, max s_ij + 1)`, the largest lag of any model of a
/// diagnosis: every model is fitted on `t = L … N−1` (of each segment).
pub fn largest_lag(settings: &GrangerSettings, nominal_lags: &LagMatrix) -> usize {
    settings
        .max_order
        .max(nominal_lags.largest().saturating_add(1))
}

/// The Granger diagnosis (SPEC §4) of `problem`: its data `ds_i`, `u_j`, its
/// nominal lags `s_ij = d_ij + 1` (the start of the `paper-1`/`paper-2` windows)
/// and its names in every error.
///
/// Every model uses the rows whose whole lag window lies inside one segment
/// (`t = a + L … b − 1` of each segment `[a, b)`, `L = max(max_order, max s_ij + 1)`,
/// [`largest_lag`]), stacked; one segment over every sample gives `t = L … N−1`.
/// Each series is demeaned per segment, and with [`MeanHandling::Intercept`] every
/// regression has one intercept per segment. The pairs' sweeps run on the current
/// rayon pool when [`GrangerSettings::parallel`] is set and the `parallel` feature
/// is on; the result is the same bit for bit either way.
pub fn diagnose(
    problem: &Problem<'_>,
    reference: &NoiseReference<'_>,
    settings: &GrangerSettings,
) -> Result<Diagnosis, CausalityError> {
    settings.validate()?;
    check_reference(reference, problem.outputs())?;
    let ds = problem.data().disturbance.series();
    let inputs = problem.data().inputs.series();
    let segments = problem.segments();
    let nominal_lags = problem.lags();
    let (n_y, n_u) = (problem.outputs(), problem.inputs());
    let ds_names = &problem.names().ds;
    let u_names = &problem.names().inputs;
    let samples = segments.samples();
    let start = largest_lag(settings, nominal_lags);
    let max_order = settings.max_order;
    let design = Design::new(segments, start, settings.mean);
    check_design(
        &format!("ARX({max_order}, full)"),
        largest_regressor_count(max_order),
        segments,
        start,
        &design,
    )?;
    let x_all = ds
        .iter()
        .zip(ds_names)
        .map(|(s, name)| demeaned_by_segment(s, segments, name))
        .collect::<Result<Vec<_>, _>>()?;
    let z_all = inputs
        .iter()
        .zip(u_names)
        .map(|(s, name)| demeaned_by_segment(s, segments, name))
        .collect::<Result<Vec<_>, _>>()?;
    let n_eff = design.effective_samples;
    let pair_alpha = pair_alpha(settings.alpha, problem);
    let n_t = settings.test_order;
    let references = output_references(reference, n_t, start, settings.mean)?;

    // The AR family and band of each output, then every pair's sweeps in parallel
    // (each pair is computed alone, so the bits do not depend on the thread count;
    // the first failing pair in (output, input) order is the error reported).
    let mut families = Vec::with_capacity(n_y);
    for (i, x) in x_all.iter().enumerate() {
        let ar = ArFamily::new(x, &ds_names[i], max_order, &design, settings.solver)?;
        let band_orders = settings.band_orders_used();
        let benchmark = (1..=band_orders)
            .map(|n| ar.factor.rss(design.intercepts + n))
            .sum::<f64>()
            / (band_orders as f64 * n_eff as f64);
        let half_width = settings.band_z * (2.0 / n_eff as f64).sqrt();
        let band = [
            benchmark * (1.0 - half_width),
            benchmark * (1.0 + half_width),
        ];
        families.push((ar, band));
    }
    let results: Vec<Result<(OrderSweep, NestedFactor), CausalityError>> =
        map_pairs(n_y * n_u, settings.parallel, |pair| {
            let (i, j) = (pair / n_u, pair % n_u);
            let names = PairNames {
                target: &ds_names[i],
                input: &u_names[j],
            };
            sweep_prepared(
                &families[i].0,
                &x_all[i],
                &z_all[j],
                nominal_lags[Channel::new(i, j)],
                &design,
                &names,
                settings.solver,
            )
        });
    let mut granger = Vec::with_capacity(n_y * n_u);
    let mut full_factors: Vec<NestedFactor> = Vec::with_capacity(n_y * n_u);
    for (pair, result) in results.into_iter().enumerate() {
        let (i, j) = (pair / n_u, pair % n_u);
        let (sweep, full_factor) = result?;
        let band = families[i].1;
        let causal = sweep.full.p_value[n_t - 1] < pair_alpha;
        let band_causal = sweep.full.residual_variance[n_t - 1] < band[0];
        let test_ar_coefficients = sweep.full.ar_coefficients[n_t - 1].clone();
        granger.push(GrangerPair {
            output: i,
            input: j,
            sweep,
            band,
            causal,
            band_causal,
            test_order: n_t,
            test_ar_coefficients,
        });
        full_factors.push(full_factor);
    }

    let mismatched_outputs: Vec<usize> = (0..n_y)
        .filter(|&i| granger[i * n_u..(i + 1) * n_u].iter().any(|p| p.causal))
        .collect();

    let reference_kind = match reference {
        NoiseReference::Configured(_) => ReferenceKind::Configured,
        NoiseReference::Baseline(_) | NoiseReference::BaselineSegments { .. } => {
            ReferenceKind::Baseline
        }
        NoiseReference::None => ReferenceKind::None,
    };
    let mut assistant = Vec::new();
    let mut located = Located::default();
    let mut not_located = NotLocated::default();
    if let Some(references) = &references {
        for &i in &mismatched_outputs {
            let first = assistant.len();
            for j in (0..n_u).filter(|&j| granger[i * n_u + j].causal) {
                assistant.push(assistant_pair(
                    &full_factors[i * n_u + j],
                    design.intercepts,
                    &references[i],
                    (i, j),
                    settings,
                )?);
            }
            // Output i is mismatched, so it has at least one causal pair.
            let candidates = &mut assistant[first..];
            if let Some(best) = (0..candidates.len())
                .min_by(|&a, &b| candidates[a].wald.total_cmp(&candidates[b].wald))
            {
                candidates[best].located_wald = true;
            }
            for a in candidates.iter() {
                let channel = Channel::new(a.output, a.input);
                if a.located_paper {
                    located.granger.push(channel);
                }
                if a.located_wald {
                    located.granger_wald.push(channel);
                }
            }
            if !candidates.iter().any(|a| a.located_paper) {
                not_located.granger.push(i);
            }
            if !candidates.iter().any(|a| a.located_wald) {
                not_located.granger_wald.push(i);
            }
        }
    }
    located.granger.sort();
    located.granger_wald.sort();
    if !settings.coefficients {
        for pair in &mut granger {
            pair.sweep.drop_coefficients();
        }
    }

    Ok(Diagnosis {
        outputs: n_y,
        inputs: n_u,
        samples,
        effective_samples: n_eff,
        largest_lag: start,
        pair_alpha,
        granger,
        reference: reference_kind,
        assistant,
        mismatched_outputs,
        not_located,
        located,
        settings: settings.clone(),
    })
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

/// `f` of every pair `0 … count − 1`, in that order: on the current rayon pool
/// when `parallel` is set and the `parallel` feature is on, else one after the
/// other. Each pair is computed alone, so the bits do not depend on which.
fn map_pairs<T: Send>(
    count: usize,
    parallel: bool,
    f: impl Fn(usize) -> T + Sync + Send,
) -> Vec<T> {
    #[cfg(feature = "parallel")]
    if parallel {
        use rayon::prelude::*;
        return (0..count).into_par_iter().map(f).collect();
    }
    #[cfg(not(feature = "parallel"))]
    let _ = parallel;
    (0..count).map(f).collect()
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
fn assistant_pair(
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
