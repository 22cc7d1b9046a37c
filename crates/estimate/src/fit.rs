//! The estimator of one channel: a grid over the dead time, Levenberg–Marquardt
//! over gain and time constant at each grid point, intervals from the Jacobian at
//! the optimum. One algorithm, read top to bottom: [`estimate`] prepares the fixed
//! parts of the objective, `fit_at` solves one dead time, `conclude` checks the
//! optimum and computes the intervals.

use std::cell::RefCell;
use std::ops::Range;

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::storage::Owned;
use nalgebra::{DVector, Dyn, OMatrix, U2, Vector2};
use plant::{DiscreteChannel, Fopdt, TransferMatrix};
use signal::{Channel, Problem, Segments};
use statrs::distribution::{ContinuousCDF, StudentsT};

use crate::error::EstimateError;
use crate::response::{Whitening, respond, respond_each};
use crate::result::{
    BiasCorrection, ChannelEstimate, DeadTimeProfile, GainAndTau, IllPosed, Interval, Outcome,
};
use crate::settings::EstimateSettings;

/// Parameters of the fit: `K`, `τ`, `θ`.
const PARAMETERS: usize = 3;

/// Estimates channel `channel`'s FOPDT parameters from `problem`'s data: the
/// prediction-error fit
///
/// `min Σ_t [H_i⁻¹(q)(ds_i(t) − (G(K, τ, θ) − Ĝ_ij)(q) u_j(t))]²`
///
/// over the residual rows of every segment, with `Ĝ_ij` the model's channel,
/// the other channels of output `i` taken as right, and `H_i⁻¹(q) = 1 − Σ_k α_k
/// q^{−k}` from `noise` (`α_1 … α_n`, the AR form of output `i`'s noise model, as
/// the assistant noise model uses: `signal::Arma::ar_expansion`, or the AR fit of
/// the baseline's `ds_i`). `G(K, τ, θ)` is `plant::Fopdt::discretize`, the plant's
/// exact ZOH discretization.
///
/// An ill-posed fit is an `Ok(Outcome::IllPosed(reason))`; `Err` is bad input.
pub fn estimate(
    problem: &Problem<'_>,
    model: &TransferMatrix,
    channel: Channel,
    noise: &[f64],
    settings: &EstimateSettings,
) -> Result<Outcome, EstimateError> {
    estimate_by(problem, model, channel, noise, settings, Path::Prewhitened)
}

/// How the whitened unit response `H⁻¹ G(1, τ, θ) u` is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Path {
    /// `G` run on `v = H⁻¹ u`, filtered once per estimate (the filters commute,
    /// [`crate::response::Whitening::filter_input`]): two first-order passes per
    /// evaluation instead of a pass and the `n`-tap filter.
    Prewhitened,
    /// `H⁻¹` applied to `G u` at every evaluation, as the objective reads: the
    /// straightforward path the differential test compares against.
    #[cfg(test)]
    Direct,
}

fn estimate_by(
    problem: &Problem<'_>,
    model: &TransferMatrix,
    channel: Channel,
    noise: &[f64],
    settings: &EstimateSettings,
    path: Path,
) -> Result<Outcome, EstimateError> {
    settings.validate()?;
    check_sizes(problem, model, channel)?;
    if let Some(index) = noise.iter().position(|a| !a.is_finite()) {
        return Err(EstimateError::NoiseFilter {
            output: channel.output + 1,
            index: index + 1,
        });
    }
    let model_channel = model.channel(channel);
    let start = match model_channel.as_fopdt() {
        Some(f) if !f.is_absent() => *f,
        _ => {
            let model_kind = if model_channel.is_absent() {
                "absent"
            } else {
                model_channel.kind()
            };
            return Ok(Outcome::IllPosed(IllPosed::UnsupportedChannel {
                model_kind,
            }));
        }
    };
    let segments = problem.segments();
    let input = problem.data().inputs.series()[channel.input];
    if signal::is_constant(input, segments) {
        return Ok(Outcome::IllPosed(IllPosed::NoExcitation));
    }
    let ts = model.sample_time();
    let warm_up = settings
        .warm_up
        .unwrap_or_else(|| (5.0 * start.time_constant / ts + start.dead_time / ts).ceil() as usize)
        .max(noise.len());
    let whitening = Whitening::new(noise, segments, warm_up);
    if whitening.rows() < 10 * PARAMETERS {
        return Ok(Outcome::IllPosed(IllPosed::TooFewSamples {
            rows: whitening.rows(),
        }));
    }

    // ds_i + Ĝ_ij u_j: what the estimated channel must explain, whitened once.
    let ds = problem.data().disturbance.series()[channel.output];
    let mut base = vec![0.0; ds.len()];
    respond(&model_channel.discretize(ts), input, segments, &mut base);
    base.iter_mut().zip(ds).for_each(|(b, d)| *b += d);
    let mut target = vec![0.0; whitening.rows()];
    whitening.apply(&base, &mut target);

    let fixed = Fixed {
        input,
        filtered_input: whitening.filter_input(input),
        path,
        segments,
        whitening,
        target,
        sample_time: ts,
        bounds: (
            start.time_constant / settings.time_constant_range,
            start.time_constant * settings.time_constant_range,
        ),
    };
    let grid = dead_time_grid(start.dead_time, ts, settings.dead_time_span);
    let fits: Vec<GridFit> = map_in_order(&grid, fixed.whitening.rows(), |&dead_time| {
        let all = 0..fixed.whitening.rows();
        fit_at(
            &fixed,
            (start.gain, start.time_constant),
            dead_time,
            all,
            settings,
        )
    });
    Ok(conclude(&fixed, &start, channel, &fits, settings))
}

pub(crate) fn check_sizes(
    problem: &Problem<'_>,
    model: &TransferMatrix,
    channel: Channel,
) -> Result<(), EstimateError> {
    for (what, m, d) in [
        ("outputs", model.outputs(), problem.outputs()),
        ("inputs", model.inputs(), problem.inputs()),
    ] {
        if m != d {
            return Err(EstimateError::Dimension {
                what,
                model: m,
                data: d,
            });
        }
    }
    if channel.output >= model.outputs() || channel.input >= model.inputs() {
        return Err(EstimateError::UnknownChannel {
            channel,
            outputs: model.outputs(),
            inputs: model.inputs(),
        });
    }
    Ok(())
}

/// Above this many residual rows the fits run one after another: each fit holds
/// several row-long series (its responses and residuals), and on a year of
/// one-minute rows two at once raised `mpm diagnose`'s peak from 256 MB to
/// 326 MB (over the 300 MB target) for 30 % less wall time.
pub const PARALLEL_ROWS_LIMIT: usize = 100_000;

/// `f` of every item, in order: on the current rayon pool with the `parallel`
/// feature when `rows ≤ PARALLEL_ROWS_LIMIT` (each fit is independent, so the
/// results are the same bit for bit either way).
fn map_in_order<T: Sync, R: Send>(
    items: &[T],
    rows: usize,
    f: impl Fn(&T) -> R + Sync + Send,
) -> Vec<R> {
    #[cfg(feature = "parallel")]
    if rows <= PARALLEL_ROWS_LIMIT {
        use rayon::prelude::*;
        return items.par_iter().map(f).collect();
    }
    let _ = rows;
    items.iter().map(f).collect()
}

/// `θ̂ + k Ts` for `k = −span … span`, the negative ones left out.
pub(crate) fn dead_time_grid(model: f64, ts: f64, span: usize) -> Vec<f64> {
    let span = span as i64;
    (-span..=span)
        .map(|k| model + k as f64 * ts)
        // A tolerance of a millionth of a sample keeps θ̂ − θ̂ = 0 on the grid.
        .filter(|&theta| theta >= -1e-6 * ts)
        .map(|theta| theta.max(0.0))
        .collect()
}

/// What every grid point shares.
struct Fixed<'a> {
    input: &'a [f64],
    /// `v = H⁻¹ u` over each whole segment.
    filtered_input: Vec<f64>,
    path: Path,
    segments: &'a Segments,
    whitening: Whitening,
    /// `H⁻¹(ds + Ĝ u)` on the residual rows.
    target: Vec<f64>,
    sample_time: f64,
    /// `τ`'s bounds.
    bounds: (f64, f64),
}

impl Fixed<'_> {
    /// `G(1, τ, θ)`, the plant's ZOH of a unit-gain FOPDT.
    fn unit_channel(&self, time_constant: f64, dead_time: f64) -> DiscreteChannel {
        Fopdt {
            gain: 1.0,
            time_constant,
            dead_time,
        }
        .discretize(self.sample_time)
    }

    /// `H⁻¹ G(1, τ, θ) u` on the residual rows by the direct path: `H⁻¹`
    /// applied to `G u`.
    #[cfg(test)]
    fn unit_response_direct(
        &self,
        time_constant: f64,
        dead_time: f64,
        scratch: &mut Scratch,
    ) -> Vec<f64> {
        let unit = self.unit_channel(time_constant, dead_time);
        let mut whitened = vec![0.0; self.whitening.rows()];
        let [response, ..] = &mut scratch.buffers;
        respond(&unit, self.input, self.segments, response);
        self.whitening.apply(response, &mut whitened);
        whitened
    }
}

impl Fixed<'_> {
    /// `H⁻¹ G(1, τ, θ) u` on the residual rows at three time constants (the
    /// point and its central difference), in one pass over the data: `G` run on
    /// `u` (for the segment means) and on `v = H⁻¹ u`
    /// ([`Whitening::rows_of_whitened`]). The response is linear in `K`.
    fn unit_responses3(
        &self,
        time_constants: [f64; 3],
        dead_time: f64,
        scratch: &mut Scratch,
    ) -> [Vec<f64>; 3] {
        let [a, b, c] = time_constants.map(|tau| self.unit_channel(tau, dead_time));
        let [ra, fa, rb, fb, rc, fc] = &mut scratch.buffers;
        respond_each(
            [
                (&a, self.input),
                (&a, &self.filtered_input),
                (&b, self.input),
                (&b, &self.filtered_input),
                (&c, self.input),
                (&c, &self.filtered_input),
            ],
            self.segments,
            [ra, fa, rb, fb, rc, fc],
        );
        [(fa, ra), (fb, rb), (fc, rc)].map(|(f, r)| {
            let mut whitened = vec![0.0; self.whitening.rows()];
            self.whitening.rows_of_whitened(f, r, &mut whitened);
            whitened
        })
    }
}

/// `(up − down) / 2h`, the central difference in `τ`.
fn central_difference(up: &[f64], down: &[f64], h: f64) -> Vec<f64> {
    up.iter()
        .zip(down)
        .map(|(u, d)| (u - d) / (2.0 * h))
        .collect()
}

/// Six responses' buffers, one sample per sample of the data: `G u` and
/// `G H⁻¹ u` at up to three time constants.
struct Scratch {
    buffers: [Vec<f64>; 6],
}

impl Scratch {
    fn new(samples: usize) -> Self {
        Self {
            buffers: std::array::from_fn(|_| vec![0.0; samples]),
        }
    }
}

/// Levenberg–Marquardt's view of one dead time: parameters `(K, τ)`, residuals
/// `e = H⁻¹(ds + Ĝu) − K H⁻¹ G(1, τ, θ) u`.
struct DeadTimeProblem<'a> {
    fixed: &'a Fixed<'a>,
    dead_time: f64,
    parameters: Vector2<f64>,
    /// `H⁻¹ G(1, τ, θ) u` at the current `τ`.
    unit: Vec<f64>,
    /// Borrowed by `set_params` and by `jacobian`, which Levenberg–Marquardt
    /// calls through `&self`.
    scratch: RefCell<Scratch>,
    /// `∂/∂τ` of `unit`, by a central difference (relative step 1e-5:
    /// truncation and rounding errors both near 1e-10).
    derivative: Vec<f64>,
    /// On the prewhitened path: the problem as Levenberg–Marquardt sees it,
    /// three residuals instead of `N_r` (see [`Compressed`]).
    compressed: Option<Compressed>,
    /// The residual rows the objective sums: all of them, or one half for the
    /// split-half bias correction.
    rows: Range<usize>,
}

/// The residuals and Jacobian of one point in an orthonormal basis `B = [Q, q]`
/// of `N_r` space whose `Q` spans the Jacobian's columns (`J = Q R`) and `q`
/// the rest of the residual: `r̃ = [Qᵀe; ‖e − QQᵀe‖]`, `J̃ = [R; 0]`. Every
/// quantity Levenberg–Marquardt reads is one of `‖e‖ = ‖r̃‖`, `JᵀJ = J̃ᵀJ̃`,
/// `Jᵀe = J̃ᵀr̃`, `‖J_i‖`, `‖J p‖`, so its iterates are those of the full
/// problem (in exact arithmetic; the differential test bounds the rounding),
/// and its pivoted QR runs on 3 rows instead of `N_r`. `R` comes from the 2 × 2
/// Cholesky of `JᵀJ`, all six inner products in one pass over the rows.
#[derive(Clone, Copy, Debug)]
struct Compressed {
    residuals: [f64; 3],
    jacobian: [[f64; 2]; 3],
}

impl Compressed {
    /// `e = t − K g`, `J = [−g, −K d]`.
    fn new(target: &[f64], gain: f64, unit: &[f64], derivative: &[f64]) -> Self {
        let mut sums = [0.0; 6];
        for ((t, g), d) in target.iter().zip(unit).zip(derivative) {
            let e = t - gain * g;
            sums[0] += g * g;
            sums[1] += g * d;
            sums[2] += d * d;
            sums[3] += g * e;
            sums[4] += d * e;
            sums[5] += e * e;
        }
        let [gg, gd, dd, ge, de, ee] = sums;
        // JᵀJ = [[gg, K gd], [K gd, K² dd]], Jᵀe = [−ge, −K de].
        let (a11, a12, a22) = (gg, gain * gd, gain * gain * dd);
        let (b1, b2) = (-ge, -gain * de);
        let (r11, r12, r22, q1, q2);
        if a11 > 0.0 {
            r11 = a11.sqrt();
            r12 = a12 / r11;
            r22 = (a22 - r12 * r12).max(0.0).sqrt();
            q1 = b1 / r11;
            q2 = if r22 > 0.0 {
                (b2 - r12 * q1) / r22
            } else {
                0.0
            };
        } else {
            (r11, r12, q1) = (0.0, 0.0, 0.0);
            r22 = a22.max(0.0).sqrt();
            q2 = if r22 > 0.0 { b2 / r22 } else { 0.0 };
        }
        let rest = (ee - q1 * q1 - q2 * q2).max(0.0).sqrt();
        Self {
            residuals: [q1, q2, rest],
            jacobian: [[r11, r12], [0.0, r22], [0.0, 0.0]],
        }
    }
}

impl DeadTimeProblem<'_> {
    /// `H⁻¹(ds + Ĝ u)` on the problem's rows.
    fn target(&self) -> &[f64] {
        &self.fixed.target[self.rows.clone()]
    }

    /// `H⁻¹ G(1, τ, θ) u` on the problem's rows.
    fn unit(&self) -> &[f64] {
        &self.unit[self.rows.clone()]
    }

    /// `∂/∂τ` of [`Self::unit`].
    fn derivative(&self) -> &[f64] {
        &self.derivative[self.rows.clone()]
    }

    fn objective(&self) -> f64 {
        let k = self.parameters[0];
        self.target()
            .iter()
            .zip(self.unit())
            .map(|(t, g)| (t - k * g).powi(2))
            .sum()
    }
}

impl LeastSquaresProblem<f64, Dyn, U2> for DeadTimeProblem<'_> {
    type ParameterStorage = Owned<f64, U2>;
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, U2>;

    fn set_params(&mut self, parameters: &Vector2<f64>) {
        let (low, high) = self.fixed.bounds;
        self.parameters = Vector2::new(parameters[0], parameters[1].clamp(low, high));
        let tau = self.parameters[1];
        match self.fixed.path {
            Path::Prewhitened => {
                // The residuals and the Jacobian of this point in one pass.
                let h = 1e-5 * tau;
                let [unit, up, down] = self.fixed.unit_responses3(
                    [tau, tau + h, tau - h],
                    self.dead_time,
                    self.scratch.get_mut(),
                );
                self.derivative = central_difference(&up, &down, h);
                self.unit = unit;
                self.compressed = Some(Compressed::new(
                    self.target(),
                    self.parameters[0],
                    self.unit(),
                    self.derivative(),
                ));
            }
            #[cfg(test)]
            Path::Direct => {
                let scratch = self.scratch.get_mut();
                let h = 1e-5 * tau;
                let [unit, up, down] = [tau, tau + h, tau - h]
                    .map(|t| self.fixed.unit_response_direct(t, self.dead_time, scratch));
                self.derivative = central_difference(&up, &down, h);
                self.unit = unit;
            }
        }
    }

    fn params(&self) -> Vector2<f64> {
        self.parameters
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        if let Some(c) = &self.compressed {
            let e = DVector::from_row_slice(&c.residuals);
            return e.iter().all(|v| v.is_finite()).then_some(e);
        }
        let k = self.parameters[0];
        let e = DVector::from_iterator(
            self.rows.len(),
            self.target()
                .iter()
                .zip(self.unit())
                .map(|(t, g)| t - k * g),
        );
        e.iter().all(|v| v.is_finite()).then_some(e)
    }

    fn jacobian(&self) -> Option<OMatrix<f64, Dyn, U2>> {
        if let Some(c) = &self.compressed {
            let j = OMatrix::<f64, Dyn, U2>::from_fn(3, |r, col| c.jacobian[r][col]);
            return j.iter().all(|v| v.is_finite()).then_some(j);
        }
        let (unit, d_tau) = (self.unit(), self.derivative());
        let k = self.parameters[0];
        let jacobian = OMatrix::<f64, Dyn, U2>::from_fn(self.rows.len(), |r, c| {
            if c == 0 { -unit[r] } else { -k * d_tau[r] }
        });
        jacobian.iter().all(|v| v.is_finite()).then_some(jacobian)
    }
}

/// The optimum at one dead time.
struct GridFit {
    dead_time: f64,
    gain: f64,
    time_constant: f64,
    objective: f64,
    /// `JᵀJ` at the optimum, `[[a, b], [b, c]]`.
    information: [f64; 3],
    converged: Result<(), String>,
}

/// The optimum of `(K, τ)` at one dead time over the residual rows `rows`, from
/// `(gain, time_constant)`.
fn fit_at(
    fixed: &Fixed<'_>,
    (gain, time_constant): (f64, f64),
    dead_time: f64,
    rows: Range<usize>,
    settings: &EstimateSettings,
) -> GridFit {
    let mut problem = DeadTimeProblem {
        fixed,
        dead_time,
        parameters: Vector2::zeros(),
        unit: Vec::new(),
        scratch: RefCell::new(Scratch::new(fixed.input.len())),
        derivative: Vec::new(),
        compressed: None,
        rows,
    };
    problem.set_params(&Vector2::new(gain, time_constant));
    let (problem, report) = LevenbergMarquardt::new()
        .with_patience(settings.max_evaluations)
        .minimize(problem);
    let converged = if report.termination.was_successful() {
        Ok(())
    } else {
        Err(format!("{:?}", report.termination))
    };
    let (unit, d_tau) = (problem.unit(), problem.derivative());
    let k = problem.parameters[0];
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let information = [
        dot(unit, unit),
        k * dot(unit, d_tau),
        k * k * dot(d_tau, d_tau),
    ];
    GridFit {
        dead_time,
        gain: k,
        time_constant: problem.parameters[1],
        objective: problem.objective(),
        information,
        converged,
    }
}

/// The best grid point, checked for every ill-posed case, with its intervals.
fn conclude(
    fixed: &Fixed<'_>,
    start: &Fopdt,
    channel: Channel,
    fits: &[GridFit],
    settings: &EstimateSettings,
) -> Outcome {
    let ill = Outcome::IllPosed;
    let Some((best_index, best)) = fits
        .iter()
        .enumerate()
        .filter(|(_, f)| f.objective.is_finite())
        .min_by(|a, b| a.1.objective.total_cmp(&b.1.objective))
    else {
        return ill(IllPosed::FlatObjective);
    };
    if let Err(termination) = &best.converged {
        return ill(IllPosed::NotConverged {
            termination: termination.clone(),
        });
    }
    if let Some(bound) = bound_reached(best.time_constant, fixed.bounds) {
        return ill(IllPosed::TimeConstantAtBound { bound });
    }
    let below = best_index.checked_sub(1).map(|i| fits[i].objective);
    let above = fits.get(best_index + 1).map(|f| f.objective);
    let flat = |s: Option<f64>| s.is_none_or(|s| s - best.objective <= 1e-12 * best.objective);
    if flat(below) && flat(above) {
        return ill(IllPosed::FlatObjective);
    }
    // The lower end of the grid is an edge unless it is θ = 0, a true bound.
    let at_lower_edge = best_index == 0 && best.dead_time > 0.0;
    if at_lower_edge || best_index + 1 == fits.len() {
        return ill(IllPosed::DeadTimeAtGridEdge {
            dead_time: best.dead_time,
        });
    }
    let [a, b, c] = best.information;
    let determinant = a * c - b * b;
    if !(a > 0.0 && c > 0.0 && determinant > 1e-12 * a * c) {
        return ill(IllPosed::FlatObjective);
    }
    let rows = fixed.whitening.rows();
    let residual_variance = best.objective / (rows - PARAMETERS) as f64;
    let quantile = StudentsT::new(0.0, 1.0, (rows - PARAMETERS) as f64)
        .map(|t| t.inverse_cdf(0.5 + settings.confidence / 2.0))
        .unwrap_or(f64::NAN);
    let half_gain = quantile * (residual_variance * c / determinant).sqrt();
    let half_tau = quantile * (residual_variance * a / determinant).sqrt();
    for (parameter, half, value) in [
        ("gain", half_gain, best.gain),
        ("time_constant", half_tau, best.time_constant),
    ] {
        let relative_half_width = half / value.abs();
        // A NaN width (no quantile, a zero estimate) is ill-posed too.
        if relative_half_width.is_nan() || relative_half_width > settings.max_relative_half_width {
            return ill(IllPosed::LittleExcitation {
                parameter,
                relative_half_width,
            });
        }
    }
    let whole = GainAndTau {
        gain: best.gain,
        time_constant: best.time_constant,
    };
    let (value, bias_correction) = if settings.bias_correction {
        let half = |rows: Range<usize>| -> Result<GainAndTau, String> {
            if rows.len() < 10 * PARAMETERS {
                return Err(IllPosed::TooFewSamples { rows: rows.len() }.describe());
            }
            let fit = fit_at(
                fixed,
                (best.gain, best.time_constant),
                best.dead_time,
                rows,
                settings,
            );
            if let Err(termination) = fit.converged {
                return Err(IllPosed::NotConverged { termination }.describe());
            }
            if let Some(bound) = bound_reached(fit.time_constant, fixed.bounds) {
                return Err(IllPosed::TimeConstantAtBound { bound }.describe());
            }
            Ok(GainAndTau {
                gain: fit.gain,
                time_constant: fit.time_constant,
            })
        };
        let middle = rows / 2;
        let halves = map_in_order(&[0..middle, middle..rows], rows, |rows| half(rows.clone()));
        let [first, second] = <[_; 2]>::try_from(halves).expect("two halves");
        BiasCorrection::split_half(whole, [first, second], fixed.bounds)
    } else {
        (whole, BiasCorrection::Off)
    };
    let interval = |value: f64, half: f64| Interval {
        value,
        low: value - half,
        high: value + half,
    };
    Outcome::Estimated(ChannelEstimate {
        channel,
        model: *start,
        gain: interval(value.gain, half_gain),
        time_constant: interval(value.time_constant, half_tau),
        dead_time: best.dead_time,
        dead_time_profile: DeadTimeProfile {
            below,
            at: best.objective,
            above,
        },
        residual_variance,
        residual_rows: rows,
        bias_correction,
    })
}

/// The bound of `(low, high)` that `time_constant` sits on (to 1e-9 relative), if any.
pub(crate) fn bound_reached(time_constant: f64, (low, high): (f64, f64)) -> Option<f64> {
    [low, high]
        .into_iter()
        .find(|&bound| (time_constant - bound).abs() <= 1e-9 * bound)
}

#[cfg(test)]
mod differential;

#[cfg(test)]
mod tests {
    use super::*;

    /// The compressed problem keeps what Levenberg–Marquardt reads, against
    /// the explicit `N_r`-row products: `‖r̃‖ = ‖e‖`, `J̃ᵀJ̃ = JᵀJ`,
    /// `J̃ᵀr̃ = Jᵀe`, on strongly correlated columns (as `K` and `τ` are in
    /// closed loop) and on a zero first column.
    #[test]
    fn the_compressed_problem_keeps_the_normal_equations() {
        let rows = 500;
        let wave = |f: f64| (0..rows).map(move |t| (f * t as f64).sin());
        let target: Vec<f64> = wave(0.37)
            .zip(wave(0.011))
            .map(|(a, b)| a + 3.0 * b)
            .collect();
        let unit: Vec<f64> = wave(0.011).collect();
        let derivative: Vec<f64> = wave(0.0113)
            .zip(wave(0.9))
            .map(|(a, b)| a + 0.01 * b)
            .collect();
        for (gain, unit) in [(2.5, unit.clone()), (-0.7, vec![0.0; rows])] {
            let c = Compressed::new(&target, gain, &unit, &derivative);
            let e: Vec<f64> = target
                .iter()
                .zip(&unit)
                .map(|(t, g)| t - gain * g)
                .collect();
            let columns = [
                unit.iter().map(|g| -g).collect::<Vec<_>>(),
                derivative.iter().map(|d| -gain * d).collect::<Vec<_>>(),
            ];
            let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
            let norm2: f64 = c.residuals.iter().map(|r| r * r).sum();
            approx::assert_relative_eq!(norm2, dot(&e, &e), max_relative = 1e-12);
            for i in 0..2 {
                let compressed_je: f64 = (0..3).map(|r| c.jacobian[r][i] * c.residuals[r]).sum();
                approx::assert_abs_diff_eq!(
                    compressed_je,
                    dot(&columns[i], &e),
                    epsilon = 1e-9 * dot(&e, &e).sqrt() * dot(&columns[i], &columns[i]).sqrt()
                );
                for k in 0..2 {
                    let compressed_jj: f64 =
                        (0..3).map(|r| c.jacobian[r][i] * c.jacobian[r][k]).sum();
                    let full = dot(&columns[i], &columns[k]);
                    let scale =
                        (dot(&columns[i], &columns[i]) * dot(&columns[k], &columns[k])).sqrt();
                    approx::assert_abs_diff_eq!(
                        compressed_jj,
                        full,
                        epsilon = 1e-12 * scale.max(1.0)
                    );
                }
            }
        }
    }

    #[test]
    fn the_grid_keeps_the_fraction_and_stops_at_zero() {
        let grid = dead_time_grid(2.5, 1.0, 3);
        let expected = [0.5, 1.5, 2.5, 3.5, 4.5, 5.5];
        assert_eq!(grid.len(), expected.len());
        for (g, e) in grid.iter().zip(expected) {
            approx::assert_abs_diff_eq!(*g, e, epsilon = 1e-12);
        }
        assert_eq!(dead_time_grid(2.0, 1.0, 2).len(), 5);
    }
}
