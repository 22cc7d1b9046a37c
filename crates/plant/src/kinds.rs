//! The channel kinds beyond FOPDT: second order plus dead time, integrating, a
//! step-response curve as a controller stores it, and the blank channel.
//!
//! Files, arrows one way: `validate.rs` (the domain of every parameter, and the
//! checks against the sample time) and `mismatch.rs` (a channel changed by a
//! mismatch's factors) add methods to [`ChannelModel`] and read this file.

use crate::discrete::{DiscreteChannel, Dynamics, FirstOrder, SecondOrder, StepCurve};
use crate::expm;
use crate::model::{Fopdt, split_dead_time};

mod mismatch;
mod validate;

/// Second order plus dead time with an optional lead:
/// `G(s) = K (τ_lead s + 1) e^{−θ s} / (τ² s² + 2ζτ s + 1)`.
///
/// Two time constants `τ₁, τ₂` are `τ = √(τ₁τ₂)`, `ζ = (τ₁ + τ₂) / (2τ) ≥ 1`
/// ([`Sopdt::from_lags`]); `ζ < 1` is underdamped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sopdt {
    /// Steady-state gain `K`.
    pub gain: f64,
    /// Natural time constant `τ > 0`.
    pub time_constant: f64,
    /// Damping ratio `ζ > 0`.
    pub damping: f64,
    /// Lead time `τ_lead` (0: none; negative: an inverse response).
    pub lead: f64,
    /// Dead time `θ ≥ 0`.
    pub dead_time: f64,
}

impl Sopdt {
    /// `K (τ_lead s + 1) e^{−θs} / ((τ₁ s + 1)(τ₂ s + 1))`.
    pub fn from_lags(gain: f64, lags: [f64; 2], lead: f64, dead_time: f64) -> Self {
        let time_constant = (lags[0] * lags[1]).sqrt();
        Self {
            gain,
            time_constant,
            damping: (lags[0] + lags[1]) / (2.0 * time_constant),
            lead,
            dead_time,
        }
    }

    /// Exact ZOH of the realization `ẋ = v/τ`, `v̇ = (u − x − 2ζ v)/τ`,
    /// `y = K (x + (τ_lead/τ) v)` (states of the output's scale for any τ).
    fn discretize(&self, ts: f64) -> DiscreteChannel {
        let tau = self.time_constant;
        let a = [[0.0, 1.0 / tau], [-1.0 / tau, -2.0 * self.damping / tau]];
        let b = [0.0, 1.0 / tau];
        let output = [self.gain, self.gain * self.lead / tau];
        second_order_hold(a, b, output, self.dead_time, ts, false)
    }
}

/// An integrating channel: `G(s) = k e^{−θ s} / (s (τ s + 1))` (`τ = 0`: `k e^{−θs}/s`),
/// the output's rate of change per unit input is the slope `k` once the lag settled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Integrating {
    /// Slope `k`: output units per time unit per input unit.
    pub slope: f64,
    /// Lag `τ ≥ 0` (0: a pure integrator).
    pub time_constant: f64,
    /// Dead time `θ ≥ 0`.
    pub dead_time: f64,
}

impl Integrating {
    fn discretize(&self, ts: f64) -> DiscreteChannel {
        let (delay, fraction) = split_dead_time(self.dead_time, ts);
        if self.time_constant == 0.0 {
            // x(k+1) = x(k) + k (1 − f) Ts u(k−d) + k f Ts u(k−d−1), exactly.
            return DiscreteChannel {
                delay,
                fractional: fraction > 0.0,
                dynamics: Dynamics::FirstOrder(FirstOrder {
                    a: 1.0,
                    b1: self.slope * (1.0 - fraction) * ts,
                    b2: self.slope * fraction * ts,
                }),
            };
        }
        // x₁ the lag's output, x₂ its integral; y = k x₂.
        let tau = self.time_constant;
        let a = [[-1.0 / tau, 0.0], [1.0, 0.0]];
        second_order_hold(
            a,
            [1.0 / tau, 0.0],
            [0.0, self.slope],
            self.dead_time,
            ts,
            true,
        )
    }
}

/// `x(k+1) = Φ x(k) + Γ_new u(k−d) + Γ_old u(k−d−1)`, `y = C x`, with
/// `Φ = e^{A Ts}`, `Γ_new = ∫₀^{(1−f)Ts} e^{Aη} dη B`,
/// `Γ_old = e^{A(1−f)Ts} ∫₀^{fTs} e^{Aη} dη B`: over a sample the delayed input is
/// `u(k−d−1)` for the first `f Ts` and `u(k−d)` for the rest.
fn second_order_hold(
    a: [[f64; 2]; 2],
    b: [f64; 2],
    output: [f64; 2],
    dead_time: f64,
    ts: f64,
    integrating: bool,
) -> DiscreteChannel {
    let (delay, fraction) = split_dead_time(dead_time, ts);
    let (transition, _) = expm::hold(a, b, ts);
    let (late, input_new) = expm::hold(a, b, (1.0 - fraction) * ts);
    let input_old = if fraction > 0.0 {
        let (_, early) = expm::hold(a, b, fraction * ts);
        [
            late[0][0] * early[0] + late[0][1] * early[1],
            late[1][0] * early[0] + late[1][1] * early[1],
        ]
    } else {
        [0.0, 0.0]
    };
    DiscreteChannel {
        delay,
        fractional: fraction > 0.0,
        dynamics: Dynamics::SecondOrder(SecondOrder {
            transition,
            input_new,
            input_old,
            output,
            integrating,
        }),
    }
}

/// A step-response curve at the model's sample time, as a DMC controller stores
/// it: `coefficients[l − 1]` is the response at sample `l` to a unit step applied
/// at sample 0 (leading zeros are the dead time). After the last coefficient the
/// response stays at it, or, for an integrating channel (`ramps`), goes on rising
/// by the last slope `s_N − s_{N−1}` per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct StepResponse {
    /// `s_1 … s_N`.
    pub coefficients: Vec<f64>,
    /// Whether the curve continues as a ramp after `s_N` (an integrating channel).
    pub ramps: bool,
}

/// The longest step-response curve, in samples: every input keeps a delay line
/// that long in memory.
pub const MAX_STEP_RESPONSE_SAMPLES: usize = 1_000_000;

/// One channel of the model: its kind and parameters.
#[derive(Debug, Clone, PartialEq)]
pub enum ChannelModel {
    /// First order plus dead time (the default of a model file).
    Fopdt(Fopdt),
    /// Second order plus dead time, optionally with a lead.
    Sopdt(Sopdt),
    /// Integrating, optionally with a lag.
    Integrating(Integrating),
    /// A step-response curve at the model's sample time.
    StepResponse(StepResponse),
    /// A blank channel: exactly zero.
    None,
}

impl From<Fopdt> for ChannelModel {
    fn from(fopdt: Fopdt) -> Self {
        ChannelModel::Fopdt(fopdt)
    }
}

impl From<Sopdt> for ChannelModel {
    fn from(sopdt: Sopdt) -> Self {
        ChannelModel::Sopdt(sopdt)
    }
}

impl From<Integrating> for ChannelModel {
    fn from(integrating: Integrating) -> Self {
        ChannelModel::Integrating(integrating)
    }
}

impl From<StepResponse> for ChannelModel {
    fn from(curve: StepResponse) -> Self {
        ChannelModel::StepResponse(curve)
    }
}

impl ChannelModel {
    /// The kind's name as a model file writes it: `fopdt`, `sopdt`, `integrating`,
    /// `step_response`, `none`.
    pub fn kind(&self) -> &'static str {
        match self {
            ChannelModel::Fopdt(_) => "fopdt",
            ChannelModel::Sopdt(_) => "sopdt",
            ChannelModel::Integrating(_) => "integrating",
            ChannelModel::StepResponse(_) => "step_response",
            ChannelModel::None => "none",
        }
    }

    /// The FOPDT parameters, when the channel is one.
    pub fn as_fopdt(&self) -> Option<&Fopdt> {
        match self {
            ChannelModel::Fopdt(f) => Some(f),
            _ => None,
        }
    }

    /// Whether the channel is exactly zero (`none`, or an FOPDT/SOPDT/integrating
    /// channel with zero gain or slope, or a curve of zeros that does not ramp).
    pub fn is_absent(&self) -> bool {
        match self {
            ChannelModel::Fopdt(f) => f.is_absent(),
            ChannelModel::Sopdt(s) => s.gain == 0.0,
            ChannelModel::Integrating(i) => i.slope == 0.0,
            ChannelModel::StepResponse(c) => c.coefficients.iter().all(|&s| s == 0.0),
            ChannelModel::None => true,
        }
    }

    /// Whether the channel integrates (no steady state under a constant input).
    pub fn is_integrating(&self) -> bool {
        match self {
            ChannelModel::Integrating(i) => i.slope != 0.0,
            ChannelModel::StepResponse(c) => c.ramps && !self.is_absent(),
            _ => false,
        }
    }

    /// The steady-state gain; `None` for an integrating channel (it has none).
    pub fn steady_state_gain(&self) -> Option<f64> {
        match self {
            ChannelModel::Fopdt(f) => Some(f.gain),
            ChannelModel::Sopdt(s) => Some(s.gain),
            ChannelModel::Integrating(_) | ChannelModel::StepResponse(_)
                if self.is_integrating() =>
            {
                None
            }
            ChannelModel::Integrating(_) => Some(0.0),
            ChannelModel::StepResponse(c) => Some(c.coefficients.last().copied().unwrap_or(0.0)),
            ChannelModel::None => Some(0.0),
        }
    }

    /// The size of the response `time` time units after a unit step, for scales:
    /// the steady-state gain, or for an integrating channel its slope × `time`.
    pub fn gain_over(&self, time: f64, sample_time: f64) -> f64 {
        match (self.steady_state_gain(), self) {
            (Some(gain), _) => gain,
            (None, ChannelModel::Integrating(i)) => i.slope * time,
            (None, ChannelModel::StepResponse(c)) => {
                let n = c.coefficients.len();
                c.coefficients[n - 1]
                    + (c.coefficients[n - 1] - c.coefficients[n - 2]) * (time / sample_time)
            }
            (None, _) => 0.0,
        }
    }

    /// The time (in time units) after which the response to a step has about
    /// settled, or for an integrating channel ramps at its slope: dead time plus
    /// the slowest time constant's span (`τ`, or `τ/ζ` underdamped; the curve's
    /// length for a step response).
    pub fn settling_time(&self, sample_time: f64) -> f64 {
        match self {
            ChannelModel::Fopdt(f) => f.dead_time + f.time_constant,
            ChannelModel::Sopdt(s) => {
                let slowest = if s.damping >= 1.0 {
                    s.time_constant * (s.damping + (s.damping * s.damping - 1.0).sqrt())
                } else {
                    s.time_constant / s.damping
                };
                s.dead_time + slowest
            }
            ChannelModel::Integrating(i) => i.dead_time + i.time_constant,
            ChannelModel::StepResponse(c) => c.coefficients.len() as f64 * sample_time,
            ChannelModel::None => 0.0,
        }
    }

    /// The dead time, in time units (a curve's leading zeros count as dead time).
    pub fn dead_time(&self, sample_time: f64) -> f64 {
        match self {
            ChannelModel::Fopdt(f) => f.dead_time,
            ChannelModel::Sopdt(s) => s.dead_time,
            ChannelModel::Integrating(i) => i.dead_time,
            ChannelModel::StepResponse(c) => {
                c.coefficients.iter().take_while(|&&s| s == 0.0).count() as f64 * sample_time
            }
            ChannelModel::None => 0.0,
        }
    }

    /// The slowest time constant (time units) a present channel has, for the check
    /// against the sample time; 0 when it has none.
    fn time_constant(&self) -> f64 {
        match self {
            ChannelModel::Fopdt(f) if !f.is_absent() => f.time_constant,
            ChannelModel::Sopdt(s) => s.time_constant * s.damping.max(1.0) * 2.0,
            ChannelModel::Integrating(i) => i.time_constant,
            _ => 0.0,
        }
    }

    /// Exact zero-order-hold discretization at sample time `ts` (a curve is taken as
    /// given: it is already at the model's sample time).
    pub fn discretize(&self, ts: f64) -> DiscreteChannel {
        if self.is_absent() {
            return DiscreteChannel::ABSENT;
        }
        match self {
            ChannelModel::Fopdt(f) => f.discretize(ts),
            ChannelModel::Sopdt(s) => s.discretize(ts),
            ChannelModel::Integrating(i) => i.discretize(ts),
            ChannelModel::StepResponse(c) => DiscreteChannel {
                delay: c.coefficients.iter().take_while(|&&s| s == 0.0).count(),
                fractional: false,
                dynamics: Dynamics::StepResponse(StepCurve::new(&c.coefficients, c.ramps)),
            },
            ChannelModel::None => DiscreteChannel::ABSENT,
        }
    }
}
