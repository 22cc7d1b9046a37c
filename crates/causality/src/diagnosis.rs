//! The whole Granger diagnosis of a data set: every (output, input) sweep, the
//! decisions, the assistant noise model and the located channels (SPEC §4), in a
//! value that serializes to the report keys of SPEC §6.
//!
//! Rust fields hold 0-based indices; serialization writes them 1-based.

use serde::Serialize;

use crate::assistant::{AssistantPair, assistant_pair, check_reference, output_references};
use crate::bonferroni::pair_alpha;
use crate::error::CausalityError;
use crate::least_squares::{NestedFactor, check_design};
use crate::pair::GrangerPair;
use crate::sample::{Design, demeaned_by_segment};
use crate::settings::{GrangerSettings, NoiseReference};
use crate::sweep::{ArFamily, OrderSweep, PairNames, largest_regressor_count, sweep_prepared};
use signal::{Channel, LagMatrix, Problem, one_based};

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
/// Each series is demeaned per segment, and with [`MeanHandling::Intercept`](crate::MeanHandling::Intercept) every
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
    // Inside the map each pair keeps only what a later step reads: the test
    // order's AR part, the coefficients when asked for, and the full ARX factor
    // when the assistant rules will read it (a causal pair with a reference), so
    // the memory of the whole map is not pairs × (the factors' P² and every
    // order's coefficients).
    let keep_factors = references.is_some();
    let results: Vec<Result<PairSweep, CausalityError>> =
        map_pairs(n_y * n_u, settings.parallel, |pair| {
            let (i, j) = (pair / n_u, pair % n_u);
            let names = PairNames {
                target: &ds_names[i],
                input: &u_names[j],
            };
            let (mut sweep, full_factor) = sweep_prepared(
                &families[i].0,
                &x_all[i],
                &z_all[j],
                nominal_lags[Channel::new(i, j)],
                &design,
                &names,
                settings.solver,
            )?;
            let causal = sweep.full.p_value[n_t - 1] < pair_alpha;
            let test_ar_coefficients = sweep.full.ar_coefficients[n_t - 1].clone();
            if !settings.coefficients {
                sweep.drop_coefficients();
            }
            Ok(PairSweep {
                sweep,
                causal,
                test_ar_coefficients,
                full_factor: (keep_factors && causal).then_some(full_factor),
            })
        });
    let mut granger = Vec::with_capacity(n_y * n_u);
    let mut full_factors: Vec<Option<NestedFactor>> = Vec::with_capacity(n_y * n_u);
    for (pair, result) in results.into_iter().enumerate() {
        let (i, j) = (pair / n_u, pair % n_u);
        let PairSweep {
            sweep,
            causal,
            test_ar_coefficients,
            full_factor,
        } = result?;
        let band = families[i].1;
        let band_causal = sweep.full.residual_variance[n_t - 1] < band[0];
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
            // Every causal pair kept its factor (a reference exists here).
            for (j, factor) in full_factors[i * n_u..(i + 1) * n_u].iter().enumerate() {
                if let Some(factor) = factor {
                    assistant.push(assistant_pair(
                        factor,
                        design.intercepts,
                        &references[i],
                        (i, j),
                        settings,
                    )?);
                }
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

/// What the parallel map keeps of one pair.
struct PairSweep {
    sweep: OrderSweep,
    /// The F-test's decision at the test order.
    causal: bool,
    /// The test order's AR coefficients of the full ARX (kept when the sweep's
    /// coefficients are dropped).
    test_ar_coefficients: Vec<f64>,
    /// The full ARX factor of the test order's family, for the assistant rules:
    /// kept only for a causal pair with a reference.
    full_factor: Option<NestedFactor>,
}

/// `f` of every pair (or output, for the joint rule) `0 … count − 1`, in that
/// order: on the current rayon pool when `parallel` is set and the `parallel`
/// feature is on, else one after the other. Each is computed alone, so the bits
/// do not depend on which.
pub(crate) fn map_pairs<T: Send>(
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
