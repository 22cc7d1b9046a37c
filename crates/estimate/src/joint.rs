//! The joint fit of every located channel of one output (issue 24's variant):
//! with channels `J` of output `i` wrong together, `ds_i` carries all their
//! errors, and fitting one at a time leaves the others' in its residual (biased
//! wherever the inputs are correlated, as under feedback). Here
//!
//! `min Σ_t [H_i⁻¹(q)(ds_i + Σ_{j∈J} Ĝ_ij u_j − Σ_{j∈J} G(K_j, τ_j, θ_j) u_j)]²`
//!
//! over all `(K_j, τ_j)` by one Levenberg–Marquardt run at a time, the dead
//! times by coordinate search on each channel's grid `θ̂_j + k Ts`: each sweep
//! takes every channel in turn, tries each point of its grid with the other
//! dead times held, every run starting from the model's values (as the
//! one-channel fit does), and keeps the least `S`; the sweeps stop when one
//! changes nothing (at most [`MAX_SWEEPS`]). With one channel that is exactly
//! the one-channel grid search. A coordinate search finds a point no single
//! dead time improves, not necessarily the least `S` over the whole product
//! grid; the profile `S(θ_j ± Ts)` (others held) is reported per channel.
//! Intervals: `σ̂² = S/(N_r − 3m)`, `C = σ̂² (JᵀJ)⁻¹` with `J` the `N_r × 2m`
//! Jacobian at the optimum.

use std::ops::Range;

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::storage::Owned;
use nalgebra::{DMatrix, DVector, Dyn};
use plant::{DiscreteChannel, Fopdt, TransferMatrix};
use signal::{Channel, Problem, Segments};
use statrs::distribution::{ContinuousCDF, StudentsT};

use crate::error::EstimateError;
use crate::fit::{bound_reached, check_sizes, dead_time_grid};
use crate::response::{Whitening, respond, respond_each};
use crate::result::{
    BiasCorrection, ChannelEstimate, DeadTimeProfile, GainAndTau, IllPosed, Interval, Outcome,
};
use crate::settings::EstimateSettings;

/// Sweeps of the coordinate search over the dead times before it gives up
/// (`not-converged`).
pub const MAX_SWEEPS: usize = 6;

/// Estimates channels `(output, j)` for every `j` of `inputs` jointly
/// (module docs). Returns one outcome per input, in `inputs`' order. A channel
/// that cannot be fitted at all (not FOPDT, a constant input) gets its reason
/// and the others are fitted without it; a joint fit that is ill-posed gives
/// every channel the reason, or the one channel whose parameter it concerns
/// (`τ` on its bound, its dead time on its grid's edge) with the others marked
/// by the same reason, so no channel of a failed fit carries numbers.
/// `noise` is output `i`'s AR form, as for [`crate::estimate`].
pub fn estimate_joint(
    problem: &Problem<'_>,
    model: &TransferMatrix,
    output: usize,
    inputs: &[usize],
    noise: &[f64],
    settings: &EstimateSettings,
) -> Result<Vec<(Channel, Outcome)>, EstimateError> {
    settings.validate()?;
    let channels: Vec<Channel> = inputs.iter().map(|&j| Channel::new(output, j)).collect();
    for &c in &channels {
        check_sizes(problem, model, c)?;
    }
    if let Some(index) = noise.iter().position(|a| !a.is_finite()) {
        return Err(EstimateError::NoiseFilter {
            output: output + 1,
            index: index + 1,
        });
    }
    let segments = problem.segments();
    let mut outcomes: Vec<(Channel, Option<Outcome>)> = Vec::new();
    let mut fitted: Vec<(Channel, Fopdt)> = Vec::new();
    for &c in &channels {
        if outcomes.iter().any(|(d, _)| *d == c) {
            continue;
        }
        let model_channel = model.channel(c);
        let reason = match model_channel.as_fopdt() {
            Some(f) if !f.is_absent() => {
                if signal::is_constant(problem.data().inputs.series()[c.input], segments) {
                    Some(IllPosed::NoExcitation)
                } else {
                    fitted.push((c, *f));
                    None
                }
            }
            _ => Some(IllPosed::UnsupportedChannel {
                model_kind: if model_channel.is_absent() {
                    "absent"
                } else {
                    model_channel.kind()
                },
            }),
        };
        outcomes.push((c, reason.map(Outcome::IllPosed)));
    }
    if !fitted.is_empty() {
        let joint = fit_jointly(problem, model, &fitted, noise, settings);
        for (c, outcome) in joint {
            if let Some(slot) = outcomes.iter_mut().find(|(d, _)| *d == c) {
                slot.1 = Some(outcome);
            }
        }
    }
    Ok(outcomes
        .into_iter()
        .map(|(c, o)| (c, o.expect("every channel has an outcome")))
        .collect())
}

/// One channel of the joint fit: its data and its dead-time grid.
struct Member<'a> {
    channel: Channel,
    start: Fopdt,
    input: &'a [f64],
    filtered_input: Vec<f64>,
    grid: Vec<f64>,
    bounds: (f64, f64),
}

struct Joint<'a> {
    members: Vec<Member<'a>>,
    segments: &'a Segments,
    whitening: Whitening,
    target: Vec<f64>,
    sample_time: f64,
}

impl Joint<'_> {
    fn unit(&self, time_constant: f64, dead_time: f64) -> DiscreteChannel {
        Fopdt {
            gain: 1.0,
            time_constant,
            dead_time,
        }
        .discretize(self.sample_time)
    }

    /// `H⁻¹ G(1, τ, θ) u_j` on the rows, and its central difference in `τ`
    /// (relative step 1e-5), in one pass.
    fn responses(&self, member: &Member<'_>, tau: f64, dead_time: f64) -> (Vec<f64>, Vec<f64>) {
        let h = 1e-5 * tau;
        let [at, up, down] = [tau, tau + h, tau - h].map(|t| self.unit(t, dead_time));
        let n = member.input.len();
        let mut buffers: [Vec<f64>; 6] = std::array::from_fn(|_| vec![0.0; n]);
        {
            let [a, b, c, d, e, f] = &mut buffers;
            respond_each(
                [
                    (&at, member.input),
                    (&at, &member.filtered_input[..]),
                    (&up, member.input),
                    (&up, &member.filtered_input[..]),
                    (&down, member.input),
                    (&down, &member.filtered_input[..]),
                ],
                self.segments,
                [a, b, c, d, e, f],
            );
        }
        let rows = self.whitening.rows();
        let whiten = |filtered: &[f64], response: &[f64]| {
            let mut out = vec![0.0; rows];
            self.whitening
                .rows_of_whitened(filtered, response, &mut out);
            out
        };
        let value = whiten(&buffers[1], &buffers[0]);
        let plus = whiten(&buffers[3], &buffers[2]);
        let minus = whiten(&buffers[5], &buffers[4]);
        let derivative = plus
            .iter()
            .zip(&minus)
            .map(|(p, m)| (p - m) / (2.0 * h))
            .collect();
        (value, derivative)
    }
}

/// Levenberg–Marquardt's view at one vector of dead times: parameters
/// `[K_1, τ_1, …, K_m, τ_m]`.
struct JointProblem<'a> {
    joint: &'a Joint<'a>,
    dead_times: Vec<f64>,
    parameters: DVector<f64>,
    /// Per member: the whitened unit response and its `τ` derivative.
    responses: Vec<(Vec<f64>, Vec<f64>)>,
    /// The residual rows the objective sums: all, or one half for the
    /// split-half bias correction.
    rows: Range<usize>,
}

impl JointProblem<'_> {
    fn residual(&self) -> Vec<f64> {
        let mut e = self.joint.target[self.rows.clone()].to_vec();
        for (m, (g, _)) in self.responses.iter().enumerate() {
            let k = self.parameters[2 * m];
            e.iter_mut()
                .zip(&g[self.rows.clone()])
                .for_each(|(e, g)| *e -= k * g);
        }
        e
    }

    fn objective(&self) -> f64 {
        self.residual().iter().map(|e| e * e).sum()
    }

    fn jacobian_matrix(&self) -> DMatrix<f64> {
        let first = self.rows.start;
        DMatrix::from_fn(self.rows.len(), 2 * self.responses.len(), |r, c| {
            let (g, d) = &self.responses[c / 2];
            let r = first + r;
            if c % 2 == 0 {
                -g[r]
            } else {
                -self.parameters[c - 1] * d[r]
            }
        })
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for JointProblem<'_> {
    type ParameterStorage = Owned<f64, Dyn>;
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;

    fn set_params(&mut self, parameters: &DVector<f64>) {
        let mut p = parameters.clone();
        for (m, member) in self.joint.members.iter().enumerate() {
            let (low, high) = member.bounds;
            p[2 * m + 1] = p[2 * m + 1].clamp(low, high);
        }
        self.responses = self
            .joint
            .members
            .iter()
            .zip(&self.dead_times)
            .enumerate()
            .map(|(m, (member, &theta))| self.joint.responses(member, p[2 * m + 1], theta))
            .collect();
        self.parameters = p;
    }

    fn params(&self) -> DVector<f64> {
        self.parameters.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let e = DVector::from_vec(self.residual());
        e.iter().all(|v| v.is_finite()).then_some(e)
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let j = self.jacobian_matrix();
        j.iter().all(|v| v.is_finite()).then_some(j)
    }
}

/// The optimum at one vector of dead times.
struct Fit {
    parameters: DVector<f64>,
    objective: f64,
    information: DMatrix<f64>,
    converged: Result<(), String>,
}

/// The model's `[K_1, τ_1, …, K_m, τ_m]`, where every fit of the search starts.
fn model_values(joint: &Joint<'_>) -> DVector<f64> {
    DVector::from_iterator(
        2 * joint.members.len(),
        joint
            .members
            .iter()
            .flat_map(|m| [m.start.gain, m.start.time_constant]),
    )
}

/// The optimum at `dead_times` over the residual rows `rows`, from `start`.
fn fit_at(
    joint: &Joint<'_>,
    start: &DVector<f64>,
    dead_times: &[f64],
    rows: Range<usize>,
    settings: &EstimateSettings,
) -> Fit {
    let mut problem = JointProblem {
        joint,
        dead_times: dead_times.to_vec(),
        parameters: DVector::zeros(start.len()),
        responses: Vec::new(),
        rows,
    };
    problem.set_params(start);
    let (problem, report) = LevenbergMarquardt::new()
        .with_patience(settings.max_evaluations)
        .minimize(problem);
    let j = problem.jacobian_matrix();
    Fit {
        objective: problem.objective(),
        information: j.transpose() * &j,
        parameters: problem.parameters,
        converged: if report.termination.was_successful() {
            Ok(())
        } else {
            Err(format!("{:?}", report.termination))
        },
    }
}

fn fit_jointly(
    problem: &Problem<'_>,
    model: &TransferMatrix,
    fitted: &[(Channel, Fopdt)],
    noise: &[f64],
    settings: &EstimateSettings,
) -> Vec<(Channel, Outcome)> {
    let everyone = |reason: IllPosed| -> Vec<(Channel, Outcome)> {
        fitted
            .iter()
            .map(|(c, _)| (*c, Outcome::IllPosed(reason.clone())))
            .collect()
    };
    let ts = model.sample_time();
    let segments = problem.segments();
    let output = fitted[0].0.output;
    let warm_up = settings
        .warm_up
        .unwrap_or_else(|| {
            fitted
                .iter()
                .map(|(_, s)| (5.0 * s.time_constant / ts + s.dead_time / ts).ceil() as usize)
                .max()
                .unwrap_or(0)
        })
        .max(noise.len());
    let whitening = Whitening::new(noise, segments, warm_up);
    let parameters = 3 * fitted.len();
    if whitening.rows() < 10 * parameters {
        return everyone(IllPosed::TooFewSamples {
            rows: whitening.rows(),
        });
    }
    let ds = problem.data().disturbance.series()[output];
    let mut base = ds.to_vec();
    let mut response = vec![0.0; ds.len()];
    for (c, _) in fitted {
        let input = problem.data().inputs.series()[c.input];
        respond(
            &model.channel(*c).discretize(ts),
            input,
            segments,
            &mut response,
        );
        base.iter_mut().zip(&response).for_each(|(b, r)| *b += r);
    }
    let mut target = vec![0.0; whitening.rows()];
    whitening.apply(&base, &mut target);
    let members: Vec<Member<'_>> = fitted
        .iter()
        .map(|(c, start)| {
            let input = problem.data().inputs.series()[c.input];
            Member {
                channel: *c,
                start: *start,
                input,
                filtered_input: whitening.filter_input(input),
                grid: dead_time_grid(start.dead_time, ts, settings.dead_time_span),
                bounds: (
                    start.time_constant / settings.time_constant_range,
                    start.time_constant * settings.time_constant_range,
                ),
            }
        })
        .collect();
    let joint = Joint {
        members,
        segments,
        whitening,
        target,
        sample_time: ts,
    };

    // The model's dead time is a grid point of each channel's grid.
    let mut index: Vec<usize> = joint
        .members
        .iter()
        .map(|m| {
            m.grid
                .iter()
                .position(|&g| (g - m.start.dead_time).abs() <= 1e-6 * ts)
                .unwrap_or(0)
        })
        .collect();
    let dead_times = |index: &[usize]| -> Vec<f64> {
        joint
            .members
            .iter()
            .zip(index)
            .map(|(m, &k)| m.grid[k])
            .collect()
    };
    let start = model_values(&joint);
    let mut profiles: Vec<Vec<f64>> = vec![Vec::new(); joint.members.len()];
    let mut settled = false;
    let mut best: Option<Fit> = None;
    for _ in 0..MAX_SWEEPS {
        let mut changed = false;
        for m in 0..joint.members.len() {
            let fits: Vec<Fit> = (0..joint.members[m].grid.len())
                .map(|k| {
                    let mut trial = index.clone();
                    trial[m] = k;
                    let all = 0..joint.whitening.rows();
                    fit_at(&joint, &start, &dead_times(&trial), all, settings)
                })
                .collect();
            let Some((k, _)) = fits
                .iter()
                .enumerate()
                .filter(|(_, f)| f.objective.is_finite())
                .min_by(|a, b| a.1.objective.total_cmp(&b.1.objective))
            else {
                return everyone(IllPosed::FlatObjective);
            };
            profiles[m] = fits.iter().map(|f| f.objective).collect();
            if k != index[m] {
                changed = true;
                index[m] = k;
            }
            best = fits.into_iter().nth(k);
        }
        if !changed {
            settled = true;
            break;
        }
    }
    let Some(best) = best.filter(|_| settled) else {
        return everyone(IllPosed::NotConverged {
            termination: format!("the dead times did not settle in {MAX_SWEEPS} sweeps"),
        });
    };
    let halves = settings
        .bias_correction
        .then(|| split_halves(&joint, &best, &dead_times(&index), settings));
    conclude(&joint, &index, &profiles, &best, halves, settings)
}

/// One member's `(K, τ)` in each half's refit, or why that half gives none.
type Halves = Vec<[Result<GainAndTau, String>; 2]>;

/// The joint fit refitted on each half of the residual rows at the chosen dead
/// times, from the whole fit's optimum (the split-half bias correction).
fn split_halves(
    joint: &Joint<'_>,
    best: &Fit,
    dead_times: &[f64],
    settings: &EstimateSettings,
) -> Halves {
    let rows = joint.whitening.rows();
    let middle = rows / 2;
    let half = |range: Range<usize>| -> Vec<Result<GainAndTau, String>> {
        let everyone = |reason: String| vec![Err(reason); joint.members.len()];
        if range.len() < 10 * 3 * joint.members.len() {
            return everyone(IllPosed::TooFewSamples { rows: range.len() }.describe());
        }
        let fit = fit_at(joint, &best.parameters, dead_times, range, settings);
        if let Err(termination) = fit.converged {
            return everyone(IllPosed::NotConverged { termination }.describe());
        }
        joint
            .members
            .iter()
            .enumerate()
            .map(|(m, member)| {
                let tau = fit.parameters[2 * m + 1];
                match bound_reached(tau, member.bounds) {
                    Some(bound) => Err(IllPosed::TimeConstantAtBound { bound }.describe()),
                    None => Ok(GainAndTau {
                        gain: fit.parameters[2 * m],
                        time_constant: tau,
                    }),
                }
            })
            .collect()
    };
    let (first, second) = (half(0..middle), half(middle..rows));
    first.into_iter().zip(second).map(|(a, b)| [a, b]).collect()
}

fn conclude(
    joint: &Joint<'_>,
    index: &[usize],
    profiles: &[Vec<f64>],
    best: &Fit,
    halves: Option<Halves>,
    settings: &EstimateSettings,
) -> Vec<(Channel, Outcome)> {
    let members = &joint.members;
    let everyone = |reason: IllPosed| -> Vec<(Channel, Outcome)> {
        members
            .iter()
            .map(|m| (m.channel, Outcome::IllPosed(reason.clone())))
            .collect()
    };
    if let Err(termination) = &best.converged {
        return everyone(IllPosed::NotConverged {
            termination: termination.clone(),
        });
    }
    for (m, member) in members.iter().enumerate() {
        let tau = best.parameters[2 * m + 1];
        if let Some(bound) = bound_reached(tau, member.bounds) {
            return everyone(IllPosed::TimeConstantAtBound { bound });
        }
        let k = index[m];
        let profile = &profiles[m];
        let at = profile[k];
        let below = k.checked_sub(1).map(|i| profile[i]);
        let above = profile.get(k + 1).copied();
        let flat = |s: Option<f64>| s.is_none_or(|s| s - at <= 1e-12 * at);
        if flat(below) && flat(above) {
            return everyone(IllPosed::FlatObjective);
        }
        let dead_time = member.grid[k];
        if (k == 0 && dead_time > 0.0) || k + 1 == profile.len() {
            return everyone(IllPosed::DeadTimeAtGridEdge { dead_time });
        }
    }
    let rows = joint.whitening.rows();
    let dof = rows - 3 * members.len();
    let Some(inverse) = best.information.clone().try_inverse() else {
        return everyone(IllPosed::FlatObjective);
    };
    let residual_variance = best.objective / dof as f64;
    let quantile = StudentsT::new(0.0, 1.0, dof as f64)
        .map(|t| t.inverse_cdf(0.5 + settings.confidence / 2.0))
        .unwrap_or(f64::NAN);
    let mut halves = halves.map(Vec::into_iter);
    let mut out = Vec::new();
    for (m, member) in members.iter().enumerate() {
        let gain = best.parameters[2 * m];
        let tau = best.parameters[2 * m + 1];
        let half = |i: usize| quantile * (residual_variance * inverse[(i, i)]).sqrt();
        let (half_gain, half_tau) = (half(2 * m), half(2 * m + 1));
        for (parameter, half, value) in
            [("gain", half_gain, gain), ("time_constant", half_tau, tau)]
        {
            let relative_half_width = half / value.abs();
            if relative_half_width.is_nan()
                || relative_half_width > settings.max_relative_half_width
            {
                return everyone(IllPosed::LittleExcitation {
                    parameter,
                    relative_half_width,
                });
            }
        }
        let whole = GainAndTau {
            gain,
            time_constant: tau,
        };
        let (value, bias_correction) = match halves.as_mut().and_then(Iterator::next) {
            Some(member_halves) => BiasCorrection::split_half(whole, member_halves, member.bounds),
            None => (whole, BiasCorrection::Off),
        };
        let interval = |value: f64, half: f64| Interval {
            value,
            low: value - half,
            high: value + half,
        };
        let k = index[m];
        let profile = &profiles[m];
        out.push((
            member.channel,
            Outcome::Estimated(ChannelEstimate {
                channel: member.channel,
                model: member.start,
                gain: interval(value.gain, half_gain),
                time_constant: interval(value.time_constant, half_tau),
                dead_time: member.grid[k],
                dead_time_profile: DeadTimeProfile {
                    below: k.checked_sub(1).map(|i| profile[i]),
                    at: profile[k],
                    above: profile.get(k + 1).copied(),
                },
                residual_variance,
                residual_rows: rows,
                bias_correction,
            }),
        ));
    }
    out
}
