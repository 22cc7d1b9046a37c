//! One discretized channel: a first-order or second-order section, a step-response
//! FIR or nothing, behind a whole-sample delay, and the one recurrence that
//! advances it.

/// One first-order section: `x(k+1) = a x(k) + b1 u(k−d) + b2 u(k−d−1)`, the
/// channel's output is `x` (SPEC §2.2; `a = 1` is an integrator).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstOrder {
    /// Pole `a = e^{−Ts/τ}` (1 for an integrator).
    pub a: f64,
    /// Weight of `u(k−d)`.
    pub b1: f64,
    /// Weight of `u(k−d−1)`; zero unless the dead time has a fractional part.
    pub b2: f64,
}

impl FirstOrder {
    /// `x(k+1) = a x(k) + b1 u(k−d) + b2 u(k−d−1)`, the one recurrence of the
    /// section ([`DiscreteChannel::advance`] calls it; so does a caller that runs
    /// many sections side by side without the dynamics' dispatch).
    #[inline]
    pub fn next(&self, x: f64, delayed: f64, older: f64) -> f64 {
        self.a * x + self.b1 * delayed + self.b2 * older
    }
}

/// A second-order section: `x(k+1) = Φ x(k) + Γ_new u(k−d) + Γ_old u(k−d−1)`, the
/// channel's output is `C x`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SecondOrder {
    /// `Φ = e^{A Ts}`.
    pub transition: [[f64; 2]; 2],
    /// `Γ_new`, the weight of `u(k−d)`.
    pub input_new: [f64; 2],
    /// `Γ_old`, the weight of `u(k−d−1)` (zero without a fractional dead time).
    pub input_old: [f64; 2],
    /// `C`.
    pub output: [f64; 2],
    /// Whether the section integrates (an integrator behind a lag: state 0 the
    /// lag's output, state 1 its integral; `Φ` has the eigenvalue 1).
    pub integrating: bool,
}

impl SecondOrder {
    fn integrates(&self) -> bool {
        self.integrating
    }
}

/// A step-response curve as a channel: the FIR of its impulse response
/// `h_l = s_l − s_{l−1}` (`s_0 = 0`) over `u(k−1) … u(k−N)`, plus the ramp
/// `ρ Σ_{l > N} u(k−l)` of an integrating curve (`ρ = s_N − s_{N−1}`).
#[derive(Debug, Clone, PartialEq)]
pub struct StepCurve {
    coefficients: Vec<f64>,
    impulse: Vec<f64>,
    ramp: f64,
}

impl StepCurve {
    pub(crate) fn new(coefficients: &[f64], ramps: bool) -> Self {
        let n = coefficients.len();
        let impulse = (0..n)
            .map(|l| coefficients[l] - if l == 0 { 0.0 } else { coefficients[l - 1] })
            .collect();
        let ramp = if ramps && n >= 2 {
            coefficients[n - 1] - coefficients[n - 2]
        } else {
            0.0
        };
        Self {
            coefficients: coefficients.to_vec(),
            impulse,
            ramp,
        }
    }

    /// `s_1 … s_N` as given.
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// The slope per sample after the curve ends (0 when it settles).
    pub fn ramp(&self) -> f64 {
        self.ramp
    }

    /// `s_l` for any `l ≥ 0`: 0 at `l = 0`, the curve, then held or ramped.
    pub fn at(&self, l: usize) -> f64 {
        let n = self.coefficients.len();
        if l == 0 {
            0.0
        } else if l <= n {
            self.coefficients[l - 1]
        } else if self.ramp == 0.0 {
            self.coefficients[n - 1]
        } else {
            self.coefficients[n - 1] + (l - n) as f64 * self.ramp
        }
    }
}

/// What a discretized channel computes.
#[derive(Debug, Clone, PartialEq)]
pub enum Dynamics {
    /// Exactly zero.
    Absent,
    /// FOPDT and the pure integrator.
    FirstOrder(FirstOrder),
    /// SOPDT and the integrator with a lag.
    SecondOrder(SecondOrder),
    /// A step-response curve.
    StepResponse(StepCurve),
}

/// One discretized channel: its whole-sample delay and its dynamics.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteChannel {
    /// Whole-sample delay `d` (a curve's leading zeros).
    pub delay: usize,
    /// Whether the dead time has a fractional part `f > 0`.
    pub fractional: bool,
    /// The recurrence.
    pub dynamics: Dynamics,
}

impl DiscreteChannel {
    /// The discretization of an absent channel: contributes nothing.
    pub const ABSENT: DiscreteChannel = DiscreteChannel {
        delay: 0,
        fractional: false,
        dynamics: Dynamics::Absent,
    };

    /// The first-order section, when the channel is one (FOPDT, pure integrator).
    pub fn first_order(&self) -> Option<&FirstOrder> {
        match &self.dynamics {
            Dynamics::FirstOrder(f) => Some(f),
            _ => None,
        }
    }

    /// Whether the channel contributes nothing.
    pub fn is_absent(&self) -> bool {
        match &self.dynamics {
            Dynamics::Absent => true,
            Dynamics::FirstOrder(f) => f.b1 == 0.0 && f.b2 == 0.0,
            Dynamics::SecondOrder(s) => s.output == [0.0, 0.0],
            Dynamics::StepResponse(c) => c.coefficients.iter().all(|&s| s == 0.0),
        }
    }

    /// Whether the channel integrates (no steady state under a constant input).
    pub fn is_integrating(&self) -> bool {
        !self.is_absent()
            && match &self.dynamics {
                Dynamics::Absent => false,
                #[allow(clippy::float_cmp)]
                Dynamics::FirstOrder(f) => f.a == 1.0,
                Dynamics::SecondOrder(s) => s.integrates(),
                Dynamics::StepResponse(c) => c.ramp != 0.0,
            }
    }

    /// The longest lag through which `u` reaches `y` at the start of the response:
    /// `d + 1`, `+1` with a fractional dead time (the `b2 u(k−d−1)` term). Zero for
    /// an absent channel.
    pub fn total_lag(&self) -> usize {
        if self.is_absent() {
            0
        } else {
            self.delay + 1 + usize::from(self.fractional)
        }
    }

    /// The oldest input the recurrence reads after `u(k)` is pushed: `u(k − lag)`
    /// with this lag (`d + 1`; `N` for a curve of `N` samples).
    pub fn deepest_lag(&self) -> usize {
        match &self.dynamics {
            Dynamics::Absent => 0,
            Dynamics::FirstOrder(_) | Dynamics::SecondOrder(_) => self.delay + 1,
            Dynamics::StepResponse(c) => c.coefficients.len(),
        }
    }

    /// States the channel keeps besides its output (2 for a second-order section,
    /// 1 for a curve's ramp sum).
    pub fn internal_len(&self) -> usize {
        match &self.dynamics {
            Dynamics::Absent | Dynamics::FirstOrder(_) => 0,
            Dynamics::SecondOrder(_) => 2,
            Dynamics::StepResponse(_) => 1,
        }
    }

    /// Advances the channel from `k` to `k + 1`: `output` is its contribution
    /// `x(k)` to the output on entry and `x(k+1)` on return, `internal` its other
    /// states ([`DiscreteChannel::internal_len`]), `past(lag)` is `u(k − lag)` with
    /// `u(k)` the input just applied (lags up to [`DiscreteChannel::deepest_lag`]).
    #[inline]
    pub fn advance(&self, output: &mut f64, internal: &mut [f64], past: impl Fn(usize) -> f64) {
        match &self.dynamics {
            Dynamics::Absent => {}
            Dynamics::FirstOrder(f) => {
                let delayed = past(self.delay);
                let older = past(self.delay + 1);
                *output = f.next(*output, delayed, older);
            }
            Dynamics::SecondOrder(s) => {
                let delayed = past(self.delay);
                let older = past(self.delay + 1);
                let (x0, x1) = (internal[0], internal[1]);
                let phi = &s.transition;
                internal[0] = phi[0][0] * x0
                    + phi[0][1] * x1
                    + s.input_new[0] * delayed
                    + s.input_old[0] * older;
                internal[1] = phi[1][0] * x0
                    + phi[1][1] * x1
                    + s.input_new[1] * delayed
                    + s.input_old[1] * older;
                *output = s.output[0] * internal[0] + s.output[1] * internal[1];
            }
            Dynamics::StepResponse(c) => {
                let n = c.coefficients.len();
                internal[0] += past(n);
                let mut sum = c.ramp * internal[0];
                for lag in self.delay..n {
                    sum += c.impulse[lag] * past(lag);
                }
                *output = sum;
            }
        }
    }

    /// The steady state of a constant input `u`: `(output, internal)` with which the
    /// channel stays put. An integrating channel has none: its integral starts at
    /// zero (its output 0, a ramp's sum 0), its lag at the lag's steady state.
    pub fn steady_state(&self, u: f64, internal: &mut [f64]) -> f64 {
        match &self.dynamics {
            Dynamics::Absent => 0.0,
            Dynamics::FirstOrder(f) => {
                if self.is_integrating() || self.is_absent() {
                    0.0
                } else {
                    (f.b1 + f.b2) * u / (1.0 - f.a)
                }
            }
            Dynamics::SecondOrder(s) => {
                let g = [
                    (s.input_new[0] + s.input_old[0]) * u,
                    (s.input_new[1] + s.input_old[1]) * u,
                ];
                let phi = &s.transition;
                if s.integrates() {
                    internal[0] = g[0] / (1.0 - phi[0][0]);
                    internal[1] = 0.0;
                } else {
                    // (I − Φ) x = g, by Cramer's rule.
                    let (m00, m01, m10, m11) =
                        (1.0 - phi[0][0], -phi[0][1], -phi[1][0], 1.0 - phi[1][1]);
                    let det = m00 * m11 - m01 * m10;
                    internal[0] = (g[0] * m11 - m01 * g[1]) / det;
                    internal[1] = (m00 * g[1] - m10 * g[0]) / det;
                }
                s.output[0] * internal[0] + s.output[1] * internal[1]
            }
            Dynamics::StepResponse(c) => {
                internal[0] = 0.0;
                c.impulse[self.delay..].iter().sum::<f64>() * u
            }
        }
    }

    /// `S_1 … S_horizon` of this channel alone.
    pub fn step_response(&self, horizon: usize) -> Vec<f64> {
        match &self.dynamics {
            Dynamics::StepResponse(c) => (1..=horizon).map(|l| c.at(l)).collect(),
            Dynamics::FirstOrder(f) => {
                // With u(k) = 1 for k ≥ 0: x(l) = a x(l−1) + b1 [l−1 ≥ d] + b2 [l−1 ≥ d+1].
                let mut x = 0.0;
                (1..=horizon)
                    .map(|l| {
                        let k = l - 1;
                        x = f.a * x
                            + if k >= self.delay { f.b1 } else { 0.0 }
                            + if k > self.delay { f.b2 } else { 0.0 };
                        x
                    })
                    .collect()
            }
            _ => {
                let mut output = 0.0;
                let mut internal = [0.0; 2];
                (1..=horizon)
                    .map(|l| {
                        let k = l - 1;
                        self.advance(
                            &mut output,
                            &mut internal,
                            |lag| {
                                if lag <= k { 1.0 } else { 0.0 }
                            },
                        );
                        output
                    })
                    .collect()
            }
        }
    }
}
