//! Samples the resampler made (no row at their grid time) filled so that the
//! tests cannot read the filling as causality (`[data] resample = "linear"`).
//!
//! A straight line between two rows is a poor guess for the Granger tests in two
//! ways, both measured (`crates/mpm/tests/it/resample.rs`):
//! - **an output's line carries the inputs' future**: the line through `y(a)` and
//!   `y(b)` puts into `y(g)` the model's response to inputs after `g`, so
//!   `ds = y − ŷ` at `g` holds the inputs' own history — a healthy channel
//!   looks mismatched. Filled as **the model's own path plus the line of the
//!   residual** (`y(g) = ŷ(g) + r(a) + w (r(b) − r(a))`, `r = y − ŷ`), `ds` at
//!   `g` is the line of `ds` alone, which no input predicts;
//! - **an input's line is correlated with its error**: `u_grid − u_true` reaches
//!   `ds` through the model as `−G (u_grid − u_true)`; a line's error is
//!   correlated with the observed inputs around it (it ignores how the input
//!   reverts), so again a function of the input's history. Filled as **the
//!   input's conditional expectation** given every observed sample of its run,
//!   under an AR(p) model fitted to the observed samples, the error is
//!   uncorrelated with every observed value — noise, not causality.
//!
//! Each fill works within a *run*: consecutive grid samples, all finite. A
//! sample whose neighbours the run does not hold keeps its line.

use std::ops::Range;

use plant::{DiscreteModel, InitialCondition};
use serde::Serialize;

/// The largest AR order fitted to an input's observed samples (the order itself
/// is chosen by BIC, from 0 up, stopping at the first order that does not improve it).
pub const MAX_FILL_ORDER: usize = 4;

/// At most this many grid samples (the first of the column's runs) are used to
/// fit an input's AR model: plenty for four coefficients, and a year of
/// one-minute rows costs no more than a week.
pub const FIT_SAMPLES: usize = 20_000;

/// The maximal stretches within `runs` where `keep(k)` holds.
fn runs_where(runs: &[Range<usize>], keep: impl Fn(usize) -> bool) -> Vec<Range<usize>> {
    let mut out = Vec::new();
    for run in runs {
        let mut start = None;
        for k in run.clone() {
            match (keep(k), start) {
                (true, None) => start = Some(k),
                (false, Some(s)) => {
                    out.push(s..k);
                    start = None;
                }
                _ => {}
            }
        }
        if let Some(s) = start {
            out.push(s..run.end);
        }
    }
    out
}

/// Runs of `values` that are finite, within the contiguous stretches `runs`.
fn finite_runs(values: &[f64], runs: &[Range<usize>]) -> Vec<Range<usize>> {
    runs_where(runs, |k| values[k].is_finite())
}

/// An AR model of a series about its mean: `x(t) − μ = Σ_k a_k (x(t−k) − μ) + e(t)`.
#[derive(Debug, Clone, PartialEq)]
pub struct ArModel {
    /// `μ`.
    pub mean: f64,
    /// `a_1 … a_p` (empty: white about the mean).
    pub coefficients: Vec<f64>,
}

/// Reflection coefficients `κ_1 … κ_p` (each in (−1, 1)) as AR coefficients and
/// the autocovariances `γ(0) … γ(p)` of the process with unit innovations
/// (Levinson–Durbin run backwards).
fn from_reflections(kappa: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let gamma0 = 1.0 / kappa.iter().map(|k| 1.0 - k * k).product::<f64>();
    let mut gamma = vec![gamma0];
    let mut phi: Vec<f64> = Vec::with_capacity(kappa.len());
    let mut v = gamma0;
    for (m, &k) in kappa.iter().enumerate() {
        let m = m + 1;
        let g = k * v + (1..m).map(|j| phi[j - 1] * gamma[m - j]).sum::<f64>();
        gamma.push(g);
        let previous = phi.clone();
        for j in 1..m {
            phi[j - 1] = previous[j - 1] - k * previous[m - j - 1];
        }
        phi.push(k);
        v *= 1.0 - k * k;
    }
    (phi, gamma)
}

/// `n ln(S/n) + Σ ln F` (−2 × the Gaussian log-likelihood with σ² concentrated
/// out, less a constant) of the observed samples of `z` (centred) in `runs`,
/// under the AR model of reflection coefficients `kappa`, by the Kalman filter
/// on the state `(z(t), …, z(t−p+1))` from the stationary distribution at each
/// run's start; a sample not observed is predicted through. Also the count `n`.
fn neg2_log_likelihood(
    x: &[f64],
    mean: f64,
    observed: &[bool],
    runs: &[Range<usize>],
    kappa: &[f64],
) -> (f64, usize) {
    let z = |t: usize| x[t] - mean;
    let p = kappa.len();
    let (a, gamma) = from_reflections(kappa);
    let (mut sum_sq, mut sum_ln, mut n) = (0.0, 0.0, 0usize);
    if p == 0 {
        for run in runs {
            for t in run.clone().filter(|&t| observed[t]) {
                sum_sq += z(t) * z(t);
                n += 1;
            }
        }
        return (n as f64 * (sum_sq / n.max(1) as f64).ln(), n);
    }
    let mut state = vec![0.0; p];
    let mut cov = vec![0.0; p * p];
    let mut next_cov = vec![0.0; p * p];
    let mut pa = vec![0.0; p];
    let mut gain = vec![0.0; p];
    for run in runs {
        state.iter_mut().for_each(|v| *v = 0.0);
        for i in 0..p {
            for j in 0..p {
                cov[i * p + j] = gamma[i.abs_diff(j)];
            }
        }
        for t in run.clone() {
            if observed[t] {
                let f = cov[0];
                let v = z(t) - state[0];
                sum_sq += v * v / f;
                sum_ln += f.ln();
                n += 1;
                for (i, g) in gain.iter_mut().enumerate() {
                    *g = cov[i * p] / f;
                }
                for i in 0..p {
                    state[i] += gain[i] * v;
                }
                for i in 0..p {
                    for j in 0..p {
                        next_cov[i * p + j] = cov[i * p + j] - gain[i] * cov[j];
                    }
                }
                std::mem::swap(&mut cov, &mut next_cov);
            }
            // Predict: x ← T x, P ← T P Tᵀ + e₁e₁ᵀ (T the companion matrix of a).
            for i in 0..p {
                pa[i] = (0..p).map(|j| cov[i * p + j] * a[j]).sum();
            }
            let top: f64 = (0..p).map(|i| a[i] * pa[i]).sum::<f64>() + 1.0;
            let first: f64 = (0..p).map(|i| a[i] * state[i]).sum();
            for i in (1..p).rev() {
                state[i] = state[i - 1];
            }
            state[0] = first;
            for i in 0..p {
                for j in 0..p {
                    next_cov[i * p + j] = match (i, j) {
                        (0, 0) => top,
                        (0, j) => pa[j - 1],
                        (i, 0) => pa[i - 1],
                        (i, j) => cov[(i - 1) * p + j - 1],
                    };
                }
            }
            std::mem::swap(&mut cov, &mut next_cov);
        }
    }
    let n_f = n.max(1) as f64;
    (n_f * (sum_sq / n_f).ln() + sum_ln, n)
}

/// Minimises `f` from `start` by Nelder–Mead (unit steps of `step`), at most
/// `max_evaluations` calls; the best point found.
fn nelder_mead(
    f: impl Fn(&[f64]) -> f64,
    start: &[f64],
    step: f64,
    max_evaluations: usize,
) -> Vec<f64> {
    let d = start.len();
    let mut simplex: Vec<(Vec<f64>, f64)> = (0..=d)
        .map(|i| {
            let mut point = start.to_vec();
            if i > 0 {
                point[i - 1] += step;
            }
            let value = f(&point);
            (point, value)
        })
        .collect();
    let mut evaluations = d + 1;
    let by_value = |a: &(Vec<f64>, f64), b: &(Vec<f64>, f64)| a.1.total_cmp(&b.1);
    while evaluations < max_evaluations {
        simplex.sort_by(by_value);
        if (simplex[d].1 - simplex[0].1).abs() <= 1e-9 * (1.0 + simplex[0].1.abs()) {
            break;
        }
        let centroid: Vec<f64> = (0..d)
            .map(|k| simplex[..d].iter().map(|(p, _)| p[k]).sum::<f64>() / d as f64)
            .collect();
        let toward = |t: f64| -> Vec<f64> {
            (0..d)
                .map(|k| centroid[k] + t * (simplex[d].0[k] - centroid[k]))
                .collect()
        };
        let reflected = toward(-1.0);
        let fr = f(&reflected);
        evaluations += 1;
        if fr < simplex[0].1 {
            let expanded = toward(-2.0);
            let fe = f(&expanded);
            evaluations += 1;
            simplex[d] = if fe < fr {
                (expanded, fe)
            } else {
                (reflected, fr)
            };
        } else if fr < simplex[d - 1].1 {
            simplex[d] = (reflected, fr);
        } else {
            let contracted = toward(if fr < simplex[d].1 { -0.5 } else { 0.5 });
            let fc = f(&contracted);
            evaluations += 1;
            if fc < fr.min(simplex[d].1) {
                simplex[d] = (contracted, fc);
            } else {
                let best = simplex[0].0.clone();
                for (point, value) in simplex.iter_mut().skip(1) {
                    for k in 0..d {
                        point[k] = best[k] + 0.5 * (point[k] - best[k]);
                    }
                    *value = f(point);
                }
                evaluations += d;
            }
        }
    }
    simplex.sort_by(by_value);
    simplex.swap_remove(0).0
}

/// The AR model of the observed samples of `x` within `runs` (finite runs, the
/// first [`FIT_SAMPLES`] samples of them): exact Gaussian maximum likelihood
/// with the samples not observed skipped by the Kalman filter (the reflection
/// coefficients by Nelder–Mead), the order by BIC from 0 up to
/// [`MAX_FILL_ORDER`], stopping at the first order that does not lower it.
/// `None` when the observed samples do not vary. Moment (Yule–Walker) fits on
/// the pairs a lag has were tried first: with half the samples missing each lag
/// has its own pairs, the autocovariances are not one sequence, and AIC or BIC
/// then chose orders of 4–10 with spurious coefficients — enough for the
/// fill's error to read as causality (measured on compressed exports).
pub fn fit_ar(x: &[f64], observed: &[bool], runs: &[Range<usize>]) -> Option<ArModel> {
    let mut window = Vec::new();
    let mut total = 0;
    for run in runs {
        if total >= FIT_SAMPLES {
            break;
        }
        let end = run.end.min(run.start + FIT_SAMPLES - total);
        total += end - run.start;
        window.push(run.start..end);
    }
    let (mut sum, mut n) = (0.0, 0usize);
    for run in &window {
        for k in run.clone().filter(|&k| observed[k]) {
            sum += x[k];
            n += 1;
        }
    }
    if n < 2 {
        return None;
    }
    let mean = sum / n as f64;
    let variance = window
        .iter()
        .flat_map(|r| r.clone())
        .filter(|&k| observed[k])
        .map(|k| (x[k] - mean) * (x[k] - mean))
        .sum::<f64>();
    // Not finite (values near f64::MAX): no model; the lines stay.
    if !(mean.is_finite() && variance.is_finite() && variance > 0.0) {
        return None;
    }
    let bic = |kappa: &[f64]| {
        let (neg2, n) = neg2_log_likelihood(x, mean, observed, &window, kappa);
        neg2 + kappa.len() as f64 * (n as f64).ln()
    };
    // κ = BOUND · tanh(θ): every θ a stationary model.
    const BOUND: f64 = 0.999;
    let kappa_of = |theta: &[f64]| -> Vec<f64> { theta.iter().map(|t| BOUND * t.tanh()).collect() };
    let mut best: Vec<f64> = Vec::new();
    let mut best_bic = bic(&best);
    for order in 1..=MAX_FILL_ORDER {
        let mut start: Vec<f64> = best.iter().map(|k| (k / BOUND).atanh()).collect();
        start.push(0.0);
        let theta = nelder_mead(|t| bic(&kappa_of(t)), &start, 0.2, 150 * order);
        let kappa = kappa_of(&theta);
        let score = bic(&kappa);
        if score.is_nan() || score >= best_bic {
            break;
        }
        best = kappa;
        best_bic = score;
    }
    let coefficients = from_reflections(&best).0;
    coefficients
        .iter()
        .all(|a| a.is_finite())
        .then_some(ArModel { mean, coefficients })
}

/// The samples of `x[run]` not `observed` replaced by their conditional
/// expectation given the observed ones under `model`: the values that minimise
/// the sum of squared innovations `Σ_t e(t)²` over the run (`t ≥ p`), solved as
/// one banded positive definite system (Cholesky, bandwidth p). Returns `false`
/// (and changes nothing) when the run is too short or the system is singular.
pub fn conditional_fill(
    x: &mut [f64],
    observed: &[bool],
    run: Range<usize>,
    model: &ArModel,
) -> bool {
    let p = model.coefficients.len();
    let len = run.len();
    let unknown: Vec<usize> = run
        .clone()
        .filter(|&k| !observed[k])
        .map(|k| k - run.start)
        .collect();
    if unknown.is_empty() {
        return true;
    }
    if p == 0 {
        for &m in &unknown {
            x[run.start + m] = model.mean;
        }
        return true;
    }
    if len <= 2 * p {
        return false;
    }
    // c_0 = 1, c_k = −a_k: e(t) = Σ_k c_k z(t − k), z = x − μ, for t in p..len.
    let c: Vec<f64> = std::iter::once(1.0)
        .chain(model.coefficients.iter().map(|a| -a))
        .collect();
    let z: Vec<f64> = run
        .clone()
        .map(|k| if observed[k] { x[k] - model.mean } else { 0.0 })
        .collect();
    // The innovations with every unknown at zero.
    let e0: Vec<f64> = (p..len)
        .map(|t| (0..=p).map(|k| c[k] * z[t - k]).sum())
        .collect();
    let q = |m: usize, n: usize| -> f64 {
        let (lo, hi) = (m.min(n), m.max(n));
        if hi - lo > p {
            return 0.0;
        }
        (hi.max(p)..=(lo + p).min(len - 1))
            .map(|t| c[t - m] * c[t - n])
            .sum()
    };
    let count = unknown.len();
    let width = p + 1;
    let mut l = vec![0.0; count * width];
    let at = |i: usize, j: usize| i * width + (i - j);
    for i in 0..count {
        for j in i.saturating_sub(p)..=i {
            let mut s = q(unknown[i], unknown[j]);
            for k in i.saturating_sub(p).max(j.saturating_sub(p))..j {
                s -= l[at(i, k)] * l[at(j, k)];
            }
            if i == j {
                if s.is_nan() || s <= 0.0 {
                    return false;
                }
                l[at(i, i)] = s.sqrt();
            } else {
                l[at(i, j)] = s / l[at(j, j)];
            }
        }
    }
    let rhs: Vec<f64> = unknown
        .iter()
        .map(|&m| {
            -(m.max(p)..=(m + p).min(len - 1))
                .map(|t| c[t - m] * e0[t - p])
                .sum::<f64>()
        })
        .collect();
    let mut y = vec![0.0; count];
    for i in 0..count {
        let s: f64 = (i.saturating_sub(p)..i).map(|k| l[at(i, k)] * y[k]).sum();
        y[i] = (rhs[i] - s) / l[at(i, i)];
    }
    for i in (0..count).rev() {
        let s: f64 = (i + 1..(i + width).min(count))
            .map(|k| l[at(k, i)] * y[k])
            .sum();
        y[i] = (y[i] - s) / l[at(i, i)];
    }
    if y.iter().any(|v| !v.is_finite()) {
        return false;
    }
    for (&m, v) in unknown.iter().zip(&y) {
        x[run.start + m] = model.mean + v;
    }
    true
}

/// Every input column's made samples refilled by [`conditional_fill`] and every
/// output's by the model's path plus the residual's line (see the module's
/// text). `runs`: the grid's contiguous stretches; `observed[k]`: sample k is a
/// row's own. The outputs' fill uses the refilled inputs.
pub fn refill(
    model: &DiscreteModel,
    inputs: &mut [Vec<f64>],
    outputs: &mut [Vec<f64>],
    observed: &[bool],
    runs: &[Range<usize>],
) {
    let made = |column: &[f64]| {
        column
            .iter()
            .zip(observed)
            .any(|(v, &own)| !own && v.is_finite())
    };
    for column in inputs.iter_mut().filter(|c| made(c)) {
        let finite = finite_runs(column, runs);
        if let Some(ar) = fit_ar(column, observed, &finite) {
            for run in finite {
                conditional_fill(column, observed, run, &ar);
            }
        }
    }
    if !outputs.iter().any(|c| made(c)) {
        return;
    }
    // Stretches where every input is finite: the model runs on those.
    for run in runs_where(runs, |k| inputs.iter().all(|c| c[k].is_finite())) {
        let part: Vec<Vec<f64>> = inputs.iter().map(|c| c[run.clone()].to_vec()).collect();
        let Ok(predicted) =
            plant::simulate_from(model, &part, InitialCondition::SteadyAtFirstInput)
        else {
            continue;
        };
        for (column, y_hat) in outputs.iter_mut().zip(&predicted) {
            residual_line(&mut column[run.clone()], &observed[run.clone()], y_hat);
        }
    }
}

/// The order of the feedback test: lags of the input and of the output.
pub const FEEDBACK_ORDER: usize = 10;

/// Family-wise level of the feedback test over every (input, output) pair.
pub const FEEDBACK_ALPHA: f64 = 1e-3;

/// Do the inputs follow the outputs' past — a controller in the loop? The input
/// fill's error is uncorrelated with the observed inputs, but under feedback an
/// input also depends on the outputs, so its error does too, and reaches `ds`
/// as causality (measured on the Wood-Berry column under MPC); the fill is sound
/// only for inputs no output drives.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum InputFeedback {
    /// No output's past predicts an input beyond the input's own past: every
    /// pair's p-value at least `FEEDBACK_ALPHA / pairs`; the smallest.
    None {
        /// The smallest p-value of the pairs.
        smallest_p: f64,
    },
    /// Output `output`'s past predicts input `input`'s (1-based), at `p_value`.
    Found {
        /// 1-based input.
        input: usize,
        /// 1-based output.
        output: usize,
        /// The pair's p-value.
        p_value: f64,
    },
    /// Not tested: no stretch of the grid long enough for the test.
    Untested,
}

/// [`InputFeedback`] of the grid: [`causality::granger_test`] at order
/// [`FEEDBACK_ORDER`] of each input on each output, on the longest run where
/// every column is finite (its first [`FIT_SAMPLES`] samples), Bonferroni over
/// the pairs; stops at the first pair found.
pub fn input_feedback(
    inputs: &[Vec<f64>],
    outputs: &[Vec<f64>],
    runs: &[Range<usize>],
) -> InputFeedback {
    let all_finite = |k: usize| inputs.iter().chain(outputs).all(|c| c[k].is_finite());
    let Some(run) = runs_where(runs, all_finite)
        .into_iter()
        .max_by_key(Range::len)
    else {
        return InputFeedback::Untested;
    };
    let run = run.start..run.end.min(run.start + FIT_SAMPLES);
    let pairs = (inputs.len() * outputs.len()).max(1) as f64;
    let settings = causality::GrangerTestSettings::default();
    let mut smallest: Option<f64> = None;
    for (j, u) in inputs.iter().enumerate() {
        for (i, y) in outputs.iter().enumerate() {
            let Ok(test) = causality::granger_test(
                &u[run.clone()],
                &y[run.clone()],
                FEEDBACK_ORDER,
                &settings,
            ) else {
                continue;
            };
            if test.p_value < FEEDBACK_ALPHA / pairs {
                return InputFeedback::Found {
                    input: j + 1,
                    output: i + 1,
                    p_value: test.p_value,
                };
            }
            smallest = Some(smallest.map_or(test.p_value, |s: f64| s.min(test.p_value)));
        }
    }
    smallest.map_or(InputFeedback::Untested, |smallest_p| InputFeedback::None {
        smallest_p,
    })
}

/// `y` between two finite observed samples `a < g < b` moved by the model
/// path's departure from its own chord: `y(g) += ŷ(g) − ŷ(a) − w (ŷ(b) − ŷ(a))`,
/// `w = (g − a)/(b − a)`. On a line between `y(a)` and `y(b)` this makes
/// `y(g) − ŷ(g)` the line between the residuals.
fn residual_line(y: &mut [f64], observed: &[bool], y_hat: &[f64]) {
    let mut previous: Option<usize> = None;
    for b in 0..y.len() {
        if !(observed[b] && y[b].is_finite()) {
            continue;
        }
        if let Some(a) = previous
            && b > a + 1
            && (a + 1..b).all(|g| y[g].is_finite())
        {
            let span = (b - a) as f64;
            for g in a + 1..b {
                let w = (g - a) as f64 / span;
                y[g] += y_hat[g] - y_hat[a] - w * (y_hat[b] - y_hat[a]);
            }
        }
        previous = Some(b);
    }
}

#[cfg(test)]
// `&[0..n]`: one run, the whole series (a slice of runs, not a range's values).
#[allow(clippy::single_range_in_vec_init)]
mod tests {
    use super::*;

    /// A seeded AR(1) series about `mean` (splitmix64 uniforms summed to a rough normal).
    fn ar1(phi: f64, mean: f64, len: usize, seed: u64) -> Vec<f64> {
        let mut state = seed;
        let mut uniform = || {
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut x = 0.0;
        (0..len)
            .map(|_| {
                let e: f64 = (0..12).map(|_| uniform()).sum::<f64>() - 6.0;
                x = phi * x + e;
                mean + x
            })
            .collect()
    }

    #[test]
    fn the_ar_fit_recovers_an_ar1_from_half_its_samples() {
        let x = ar1(0.7, 40.0, 20_000, 3);
        let observed: Vec<bool> = (0..x.len()).map(|k| k % 3 != 1 || k % 7 == 0).collect();
        let ar = fit_ar(&x, &observed, &[0..x.len()]).unwrap();
        assert!((ar.mean - 40.0).abs() < 0.1, "{ar:?}");
        assert!(!ar.coefficients.is_empty(), "{ar:?}");
        assert!((ar.coefficients[0] - 0.7).abs() < 0.03, "{ar:?}");
        assert!(
            ar.coefficients[1..].iter().all(|a| a.abs() < 0.05),
            "{ar:?}"
        );
    }

    #[test]
    fn reflections_give_the_ar_coefficients_and_autocovariances() {
        // AR(1): a = κ, γ(0) = 1/(1 − κ²), γ(1) = κ γ(0).
        let (a, gamma) = from_reflections(&[0.6]);
        assert_eq!(a, [0.6]);
        assert!((gamma[0] - 1.0 / 0.64).abs() < 1e-12 && (gamma[1] - 0.6 / 0.64).abs() < 1e-12);
        // AR(2) a = (0.5, 0.3): κ₂ = a₂, κ₁ = a₁/(1 − a₂); γ satisfies Yule–Walker.
        let (a, g) = from_reflections(&[0.5 / 0.7, 0.3]);
        assert!(
            (a[0] - 0.5).abs() < 1e-12 && (a[1] - 0.3).abs() < 1e-12,
            "{a:?}"
        );
        assert!((g[1] - (0.5 * g[0] + 0.3 * g[1])).abs() < 1e-12);
        assert!((g[2] - (0.5 * g[1] + 0.3 * g[0])).abs() < 1e-12);
        assert!((g[0] - (0.5 * g[1] + 0.3 * g[2] + 1.0)).abs() < 1e-12);
    }

    /// `(S, ln det Γ_OO, n)` with `S = zᵀ Γ_OO⁻¹ z`, `Γ_OO` the dense covariance
    /// of the observed samples of one run (unit innovations; a Cholesky factor).
    fn dense_parts(z: &[f64], observed: &[bool], kappa: &[f64]) -> (f64, f64, usize) {
        let (a, mut gamma) = from_reflections(kappa);
        while gamma.len() < z.len() {
            let k = gamma.len();
            let next = (1..=a.len()).map(|j| a[j - 1] * gamma[k - j]).sum();
            gamma.push(next);
        }
        let seen: Vec<usize> = (0..z.len()).filter(|&t| observed[t]).collect();
        let n = seen.len();
        let mut l = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..=i {
                let mut s = gamma[seen[i].abs_diff(seen[j])];
                for k in 0..j {
                    s -= l[i * n + k] * l[j * n + k];
                }
                l[i * n + j] = if i == j { s.sqrt() } else { s / l[j * n + j] };
            }
        }
        let mut w = vec![0.0; n];
        for i in 0..n {
            let s: f64 = (0..i).map(|k| l[i * n + k] * w[k]).sum();
            w[i] = (z[seen[i]] - s) / l[i * n + i];
        }
        let quadratic: f64 = w.iter().map(|v| v * v).sum();
        let log_det: f64 = (0..n).map(|i| 2.0 * l[i * n + i].ln()).sum();
        (quadratic, log_det, n)
    }

    #[test]
    fn nelder_mead_starts_one_step_up_each_axis_and_keeps_its_budget() {
        let f = |x: &[f64]| (x[0] - 3.0).powi(2) + (x[1] + 1.0).powi(2);
        // A budget of the first simplex alone: its best vertex, (0, 0) + 1 e₁.
        assert_eq!(nelder_mead(f, &[0.0, 0.0], 1.0, 3), [1.0, 0.0]);
        // Enough of a budget: the minimum.
        let x = nelder_mead(f, &[0.0, 0.0], 1.0, 400);
        assert!(
            (x[0] - 3.0).abs() < 1e-3 && (x[1] + 1.0).abs() < 1e-3,
            "{x:?}"
        );
    }

    #[test]
    fn the_kalman_likelihood_equals_the_dense_one() {
        let concentrated = |(q, d, n): (f64, f64, usize)| n as f64 * (q / n as f64).ln() + d;
        let z = ar1(0.6, 0.0, 14, 31);
        let observed: Vec<bool> = (0..14).map(|t| !matches!(t, 2 | 5 | 6 | 11)).collect();
        let orders = [vec![], vec![0.6], vec![0.5, -0.3], vec![0.4, 0.2, -0.5]];
        for kappa in &orders {
            let (kalman, n) = neg2_log_likelihood(&z, 0.0, &observed, &[0..14], kappa);
            assert_eq!(n, 10);
            let dense = concentrated(dense_parts(&z, &observed, kappa));
            assert!(
                (kalman - dense).abs() < 1e-9,
                "{kappa:?}: {kalman} vs {dense}"
            );
        }
        // The mean is taken off, and each run starts afresh from the stationary
        // state: two runs are independent blocks, their S and ln det add.
        let shifted: Vec<f64> = z.iter().map(|v| v + 3.0).collect();
        for kappa in &orders[1..] {
            let (kalman, n) = neg2_log_likelihood(&shifted, 3.0, &observed, &[0..7, 7..14], kappa);
            let (q1, d1, n1) = dense_parts(&z[..7], &observed[..7], kappa);
            let (q2, d2, n2) = dense_parts(&z[7..], &observed[7..], kappa);
            assert_eq!(n, n1 + n2);
            let dense = concentrated((q1 + q2, d1 + d2, n1 + n2));
            assert!(
                (kalman - dense).abs() < 1e-9,
                "{kappa:?}: {kalman} vs {dense}"
            );
        }
    }

    #[test]
    fn the_order_is_chosen_by_bic_an_ar2_from_two_thirds_of_its_samples() {
        let mut x = vec![0.0; 20_000];
        let e = ar1(0.0, 0.0, 20_000, 5);
        for t in 2..x.len() {
            x[t] = 0.5 * x[t - 1] + 0.3 * x[t - 2] + e[t];
        }
        let observed: Vec<bool> = (0..x.len()).map(|k| k % 3 != 2).collect();
        let ar = fit_ar(&x, &observed, &[0..x.len()]).unwrap();
        assert_eq!(ar.coefficients.len(), 2, "{ar:?}");
        assert!((ar.coefficients[0] - 0.5).abs() < 0.04, "{ar:?}");
        assert!((ar.coefficients[1] - 0.3).abs() < 0.04, "{ar:?}");
        // White noise: order 0.
        let white = ar1(0.0, 2.0, 5_000, 8);
        let ar = fit_ar(&white, &vec![true; 5_000], &[0..5_000]).unwrap();
        assert!(ar.coefficients.is_empty(), "{ar:?}");
    }

    #[test]
    fn feedback_is_found_when_an_input_follows_an_output_and_not_otherwise() {
        let y = ar1(0.8, 0.0, 4_000, 21);
        let free = ar1(0.5, 0.0, 4_000, 22);
        let driven: Vec<f64> = (0..4_000)
            .map(|t| free[t] + if t > 0 { -0.5 * y[t - 1] } else { 0.0 })
            .collect();
        let runs = [0..4_000];
        match input_feedback(&[free.clone(), driven], std::slice::from_ref(&y), &runs) {
            InputFeedback::Found {
                input,
                output,
                p_value,
            } => {
                assert_eq!((input, output), (2, 1));
                assert!(p_value < 1e-20, "{p_value}");
            }
            other => panic!("{other:?}"),
        }
        match input_feedback(&[free], &[y], &runs) {
            InputFeedback::None { smallest_p } => assert!(smallest_p > 1e-3, "{smallest_p}"),
            other => panic!("{other:?}"),
        }
        assert_eq!(
            input_feedback(&[vec![1.0; 5]], &[vec![2.0; 5]], &[0..5]),
            InputFeedback::Untested
        );
    }

    #[test]
    fn a_constant_series_has_no_ar_model() {
        let x = vec![5.0; 100];
        assert!(fit_ar(&x, &[true; 100], &[0..100]).is_none());
        // Nor one whose squares overflow: the lines stay.
        let huge: Vec<f64> = (0..100)
            .map(|k| f64::MAX * if k % 2 == 0 { 0.9 } else { -0.9 })
            .collect();
        assert!(fit_ar(&huge, &[true; 100], &[0..100]).is_none());
    }

    #[test]
    fn one_missing_sample_of_an_ar1_is_the_textbook_interpolator() {
        // Between observed neighbours, E[z(m) | z(m−1), z(m+1)] = φ/(1+φ²) (z(m−1) + z(m+1)).
        let model = ArModel {
            mean: 10.0,
            coefficients: vec![0.7],
        };
        let mut x = vec![10.0, 11.0, 12.5, 0.0, 9.0, 10.5, 10.0];
        let mut observed = [true; 7];
        observed[3] = false;
        assert!(conditional_fill(&mut x, &observed, 0..7, &model));
        let want = 10.0 + 0.7 / 1.49 * (2.5 - 1.0);
        assert!((x[3] - want).abs() < 1e-12, "{} vs {want}", x[3]);
        // Observed samples are untouched.
        assert_eq!(x[2].to_bits(), 12.5_f64.to_bits());
        assert_eq!(x[4].to_bits(), 9.0_f64.to_bits());
    }

    #[test]
    fn a_run_of_at_most_twice_the_order_keeps_its_line() {
        let model = ArModel {
            mean: 0.0,
            coefficients: vec![0.5, 0.2],
        };
        let mut x = [1.0, 2.0, 3.0, 4.0];
        let observed = [true, false, true, true];
        assert!(!conditional_fill(&mut x, &observed, 0..4, &model));
        assert_eq!(x.map(f64::to_bits), [1.0, 2.0, 3.0, 4.0].map(f64::to_bits));
        let mut x = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert!(conditional_fill(
            &mut x,
            &[true, false, true, true, true],
            0..5,
            &model
        ));
        assert!((x[1] - 2.0).abs() > 1e-6, "{x:?}");
    }

    #[test]
    fn the_banded_solve_equals_the_dense_normal_equations() {
        // AR(3), a run of 40 with 15 unknowns (some adjacent): the fill must make
        // the innovations' gradient zero at every unknown.
        let model = ArModel {
            mean: 1.0,
            coefficients: vec![0.5, -0.2, 0.1],
        };
        let mut x = ar1(0.5, 1.0, 40, 9);
        let observed: Vec<bool> = (0..40)
            .map(|k| !(k % 3 == 0 || k == 20 || k == 1))
            .collect();
        assert!(conditional_fill(&mut x, &observed, 0..40, &model));
        let c = [1.0, -0.5, 0.2, -0.1];
        let e: Vec<f64> = (3..40)
            .map(|t| (0..4).map(|k| c[k] * (x[t - k] - 1.0)).sum())
            .collect();
        for m in (0..40).filter(|&m| !observed[m]) {
            let gradient: f64 = (m.max(3)..=(m + 3).min(39))
                .map(|t| c[t - m] * e[t - 3])
                .sum();
            assert!(gradient.abs() < 1e-10, "sample {m}: gradient {gradient}");
        }
    }

    #[test]
    fn the_output_fill_follows_the_model_path_between_rows() {
        // ŷ curved, y = ŷ + a residual line: the fill gives back exactly y.
        let y_hat: Vec<f64> = (0..6).map(|k| (k * k) as f64).collect();
        let truth: Vec<f64> = (0..6).map(|k| y_hat[k] + 1.0 + 0.5 * k as f64).collect();
        let observed = [true, false, false, true, false, true];
        // The resampler's line between rows 0 and 3, and between 3 and 5.
        let mut y = truth.clone();
        for (g, a, b) in [(1, 0, 3), (2, 0, 3), (4, 3, 5)] {
            let w = (g - a) as f64 / (b - a) as f64;
            y[g] = truth[a] + w * (truth[b] - truth[a]);
        }
        residual_line(&mut y, &observed, &y_hat);
        for (got, want) in y.iter().zip(&truth) {
            assert!((got - want).abs() < 1e-12, "{y:?} vs {truth:?}");
        }
    }

    #[test]
    fn finite_runs_split_at_missing_cells_and_at_run_ends() {
        let v = [1.0, f64::NAN, 2.0, 3.0, 4.0, f64::NAN];
        assert_eq!(finite_runs(&v, &[0..4, 4..6]), vec![0..1, 2..4, 4..5]);
    }
}
