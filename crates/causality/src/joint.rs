//! The joint Granger rule: per output one ARX model on its own lags and every
//! input's block, each block tested given all the others, and the assistant noise
//! model checked on the joint fit.
//!
//! For output `i` at the test order `n = n_t`:
//! `ds_i(t) = Σ_{k=1}^{n} α_k ds_i(t−k) + Σ_j Σ_{k=1}^{n} β_jk u_j(t−k) + ε(t)`,
//! on the same sample `t = L … N−1` as [`crate::diagnose`] (of the problem's
//! longest segment: the model regresses across one continuous window). Block `j`
//! is tested by `F_j = ((RSS_{−j} − RSS)/n) / (RSS/(N_eff − c − n(1 + n_u)))`
//! against `F(n, N_eff − c − n(1 + n_u))`, `c` the intercept (1 with
//! `MeanHandling::Intercept`, 0 with `Demean`), `RSS_{−j}` the fit without block
//! `j`. One factor of the whole design serves every block: what block `j`
//! explains given the others is a sum of squares read from it
//! (`least_squares/blocks.rs`), the number a factor with block `j` last gives.
//! Located:
//! blocks with `p < α/(n_y n_u)`. The AR part `α̂` of the joint fit is compared
//! with the noise reference by the same Wald statistic as the pairwise rule: when
//! every wrong channel of the output is among the blocks, `α̂` estimates the noise
//! model and `W` does not reject.

use serde::Serialize;
use std::ops::Range;

use crate::assistant::{OutputReference, check_reference, output_references, wald_statistic};
use crate::bonferroni::pair_alpha;
use crate::diagnosis::{largest_lag, map_pairs};
use crate::distributions::{chi_square_survival, f_survival};
use crate::error::CausalityError;
use crate::gram::{LaggedSums, all_lags};
use crate::least_squares::{check_qr_memory, check_samples, leave_each_block_out};
use crate::sample::{Column, Design, demeaned_by_segment, intercept_label};
use crate::settings::{GrangerSettings, NoiseReference, Solver};
use crate::verdict::{OutputVerdict, Verdict, VerdictSettings, p_value_verdict};

use signal::{Channel, Problem, one_based};

/// The test of one input's block in the joint model of an output.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointBlock {
    /// Output `i`, 0-based (serialized 1-based).
    #[serde(serialize_with = "one_based::index")]
    pub output: usize,
    /// Input `j`, 0-based (serialized 1-based).
    #[serde(serialize_with = "one_based::index")]
    pub input: usize,
    /// `F_j` of the block given the others.
    pub f_stat: f64,
    /// `P(F(n, N_eff − c − n(1 + n_u)) > F_j)`.
    pub p_value: f64,
    /// `p < α/(n_y n_u)`.
    pub causal: bool,
}

/// The joint model of one output.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointOutput {
    /// Output `i`, 0-based (serialized 1-based).
    #[serde(serialize_with = "one_based::index")]
    pub output: usize,
    /// `σ² = RSS/N_eff` of the joint model.
    pub residual_variance: f64,
    /// `α̂_1 … α̂_n` of the joint model.
    pub ar_coefficients: Vec<f64>,
    /// Wald `W = δᵀC⁻¹δ` of `α̂` against the noise reference; `null` without one.
    pub wald: Option<f64>,
    /// `P(χ²_n > W)`; `null` without a reference.
    pub wald_p: Option<f64>,
    /// One test per input.
    pub blocks: Vec<JointBlock>,
}

/// The joint rule on every output.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointDiagnosis {
    /// `N_eff = N − L`.
    pub effective_samples: usize,
    /// `α/(n_y n_u)`.
    pub pair_alpha: f64,
    /// One joint model per output.
    pub outputs: Vec<JointOutput>,
    /// Causal blocks, `(output, input)` 0-based (serialized `[[o, i], …]` 1-based),
    /// sorted.
    pub located: Vec<Channel>,
    /// One verdict per output: **ambiguous** when a block's p-value is within
    /// `p_factor` of `α/(n_y n_u)`, or when blocks are located but the joint fit's
    /// AR part still rejects the noise model at `wald_alpha` (the blocks do not
    /// explain the output's mismatch); **none** without a causal block; else
    /// **located**. Margin: the smallest `|log10(p/α)|` over the blocks (decades).
    pub verdicts: Vec<OutputVerdict>,
}

/// The joint rule (see the module documentation) on `problem`'s longest segment
/// ([`Problem::longest_segment`]); the order is `settings.test_order`. It needs
/// `N − L ≥ 10 n_t (1 + n_u)` samples in that segment.
pub fn diagnose_joint(
    problem: &Problem<'_>,
    reference: &NoiseReference<'_>,
    settings: &GrangerSettings,
    verdict_settings: &VerdictSettings,
) -> Result<JointDiagnosis, CausalityError> {
    settings.validate()?;
    check_reference(reference, problem.outputs())?;
    let continuous = problem.longest_segment();
    let segments = continuous.segments();
    let (n_y, n_u) = (problem.outputs(), problem.inputs());
    let n = settings.test_order;
    let samples = segments.samples();
    let (ds_names, u_names) = (&problem.names().ds[..], &problem.names().inputs[..]);
    let start = largest_lag(settings, problem.lags());
    let regressors = n * (1 + n_u);
    let model = format!("joint ARX({n}) on {n_u} inputs");
    check_samples(&model, regressors, samples, start)?;
    // Before the inputs' lagged sums: a design too wide for memory is refused
    // before any of its sums are computed.
    let design = Design::new(segments, start, settings.mean);
    check_qr_memory(
        &model,
        design.intercepts + regressors + 1,
        design.effective_samples,
    )?;
    let prepared = |panel: &signal::Panel<'_>, names: &[String]| {
        panel
            .series()
            .iter()
            .zip(names)
            .map(|(s, name)| demeaned_by_segment(s, segments, name))
            .collect::<Result<Vec<_>, _>>()
    };
    let x_all = prepared(&continuous.data().disturbance, ds_names)?;
    let z_all = prepared(&continuous.data().inputs, u_names)?;
    let n_eff = samples - start;
    let pair_alpha = pair_alpha(settings.alpha, problem);
    let references = output_references(reference, n, start, settings.mean)?;
    // Intercept columns first (none when the series are demeaned), as in the sweep.
    let c = design.intercepts;
    let width = c + regressors;
    let denominator_df = (n_eff - width) as f64;

    // Own lags, then the blocks of inputs 1 … n_u − 1 and input 0 last: the design
    // of input 0's test, which one factor serves for every block.
    let order: Vec<usize> = (1..n_u).chain([0]).collect();
    let block_columns: Vec<Range<usize>> =
        (0..n_u).map(|b| c + n * (1 + b)..c + n * (2 + b)).collect();
    // The inputs' lagged sums serve every output; each adds its own series.
    let input_sums = (settings.solver == Solver::Gram)
        .then(|| {
            let series = z_all.iter().map(|z| (z.as_slice(), all_lags(n))).collect();
            LaggedSums::new(series, &design)
        })
        .flatten();

    let output = Output {
        settings,
        verdict_settings,
        references: references.as_deref(),
        design: &design,
        input_sums: input_sums.as_ref(),
        inputs: &z_all,
        order: &order,
        block_columns: &block_columns,
        ds_names,
        u_names,
        pair_alpha,
        denominator_df,
        n_eff,
    };
    // Outputs are independent: on the rayon pool like the pairs, the first error
    // in output order reported.
    let fitted = map_pairs(n_y, settings.parallel, |i| output.fit(i, &x_all[i]));
    let mut outputs = Vec::with_capacity(n_y);
    let mut verdicts = Vec::with_capacity(n_y);
    for result in fitted {
        let (joint_output, verdict) = result?;
        outputs.push(joint_output);
        verdicts.push(verdict);
    }
    let located = outputs
        .iter()
        .flat_map(|o| &o.blocks)
        .filter(|b| b.causal)
        .map(|b| Channel::new(b.output, b.input))
        .collect();
    Ok(JointDiagnosis {
        effective_samples: n_eff,
        pair_alpha,
        outputs,
        located,
        verdicts,
    })
}

/// What the joint model of every output shares.
struct Output<'a> {
    settings: &'a GrangerSettings,
    verdict_settings: &'a VerdictSettings,
    references: Option<&'a [OutputReference]>,
    design: &'a Design,
    /// The inputs' lagged sums (Gram solver).
    input_sums: Option<&'a LaggedSums<'a>>,
    /// The inputs, demeaned by segment.
    inputs: &'a [Vec<f64>],
    /// The inputs in the design's order.
    order: &'a [usize],
    /// The columns of each input's block, in the design's order.
    block_columns: &'a [Range<usize>],
    ds_names: &'a [String],
    u_names: &'a [String],
    pair_alpha: f64,
    denominator_df: f64,
    n_eff: usize,
}

impl Output<'_> {
    /// The joint model of output `i` (`x` its demeaned `ds`) and its verdict.
    fn fit(&self, i: usize, x: &[f64]) -> Result<(JointOutput, OutputVerdict), CausalityError> {
        let settings = self.settings;
        let n = settings.test_order;
        let n_u = self.inputs.len();
        let c = self.design.intercepts;
        let width = c + n * (1 + n_u);
        let (ds_names, u_names) = (self.ds_names, self.u_names);
        let model = format!("joint ARX({n}) of {}", ds_names[i]);
        let sums = self
            .input_sums
            .and_then(|sums| sums.with_series(x, all_lags(n)));
        let mut columns: Vec<Column<'_>> = (0..c).map(Column::Intercept).collect();
        let mut names: Vec<String> = (0..c).map(intercept_label).collect();
        for lag in 1..=n {
            columns.push(Column::Lag { series: x, lag });
            names.push(format!("{}(t−{lag})", ds_names[i]));
        }
        for &l in self.order {
            for lag in 1..=n {
                columns.push(Column::Lag {
                    series: &self.inputs[l],
                    lag,
                });
                names.push(format!("{}(t−{lag})", u_names[l]));
            }
        }
        let fit = leave_each_block_out(
            settings.solver,
            sums.as_ref(),
            &columns,
            Column::Lag { series: x, lag: 0 },
            self.design,
            &model,
            &|k| names[k].clone(),
            self.block_columns,
        )?;
        let factor = fit.factor();
        let rss_full = factor.rss(width);
        let denominator_df = self.denominator_df;
        let mut blocks = Vec::with_capacity(n_u);
        for (j, u_name) in u_names.iter().enumerate() {
            let position = self
                .order
                .iter()
                .position(|&l| l == j)
                .expect("every input");
            let explained = fit.explained(position);
            let rss_restricted = rss_full + explained;
            let f_stat = (explained / n as f64) / (rss_full / denominator_df);
            if !(f_stat.is_finite() && rss_full > 0.0) {
                return Err(CausalityError::DegenerateTest {
                    pair: format!("{} on {u_name} given the other inputs", ds_names[i]),
                    window: "joint",
                    order: n,
                    rss_restricted,
                    rss_full,
                });
            }
            let p_value = f_survival(f_stat, n as f64, denominator_df);
            blocks.push(JointBlock {
                output: i,
                input: j,
                f_stat,
                p_value,
                causal: p_value < self.pair_alpha,
            });
        }
        let ar_coefficients = factor.coefficients(width)[c..c + n].to_vec();
        let scale = rss_full / denominator_df;
        let mut covariance: Vec<f64> = fit
            .unscaled_covariance(c..c + n)
            .into_iter()
            .map(|v| scale * v)
            .collect();
        let (wald, wald_p) = match self.references {
            Some(references) => {
                let reference = &references[i];
                if let Some(extra) = &reference.covariance {
                    covariance.iter_mut().zip(extra).for_each(|(c, e)| *c += e);
                }
                let delta: Vec<f64> = ar_coefficients
                    .iter()
                    .zip(&reference.coefficients)
                    .map(|(a, r)| a - r)
                    .collect();
                let w = wald_statistic(&delta, &covariance)
                    .ok_or(CausalityError::JointCovarianceNotPositiveDefinite { output: i + 1 })?;
                (Some(w), Some(chi_square_survival(w, n as f64)))
            }
            None => (None, None),
        };
        let verdict = joint_verdict(i, &blocks, wald_p, self.pair_alpha, self.verdict_settings);
        let output = JointOutput {
            output: i,
            residual_variance: rss_full / self.n_eff as f64,
            ar_coefficients,
            wald,
            wald_p,
            blocks,
        };
        Ok((output, verdict))
    }
}

/// The joint rule's verdict on one output (see [`JointDiagnosis::verdicts`]).
pub(crate) fn joint_verdict(
    output: usize,
    blocks: &[JointBlock],
    wald_p: Option<f64>,
    pair_alpha: f64,
    settings: &VerdictSettings,
) -> OutputVerdict {
    let tests = blocks.iter().map(|b| (b.input, b.p_value, b.causal));
    let mut verdict = p_value_verdict(output, tests, pair_alpha, settings.p_factor);
    // Located blocks that leave the noise model rejected do not explain the output.
    if verdict.verdict == Verdict::Located && wald_p.is_some_and(|p| p < settings.wald_alpha) {
        verdict.verdict = Verdict::Ambiguous;
    }
    verdict
}
