//! What an estimate returns: the numbers with their intervals, or why there are
//! none.

use plant::Fopdt;
use serde::Serialize;
use signal::Channel;

/// An estimate with its two-sided interval `[low, high]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Interval {
    /// The estimate.
    pub value: f64,
    /// Lower end.
    pub low: f64,
    /// Upper end.
    pub high: f64,
}

impl Interval {
    /// Whether `x` lies in `[low, high]`.
    pub fn contains(&self, x: f64) -> bool {
        self.low <= x && x <= self.high
    }
}

/// The objective `S(θ)` at the chosen dead time and one sample either side
/// (`None` off the grid or below zero): how sharply the data pick `θ`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DeadTimeProfile {
    /// `S(θ − Ts)`.
    pub below: Option<f64>,
    /// `S(θ)`, the minimum over the grid.
    pub at: f64,
    /// `S(θ + Ts)`.
    pub above: Option<f64>,
}

/// The FOPDT estimate of one channel (`docs/method.md`, "Estimating a located
/// channel").
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ChannelEstimate {
    /// The channel, 0-based (serialized `[output, input]`, 1-based).
    pub channel: Channel,
    /// The model's channel, the fit's starting point (serialized
    /// `{gain, time_constant, dead_time}`).
    #[serde(serialize_with = "serialize_fopdt")]
    pub model: Fopdt,
    /// `K` and its asymptotic interval.
    pub gain: Interval,
    /// `τ` (time units) and its asymptotic interval.
    pub time_constant: Interval,
    /// `θ` (time units), a point of the grid `θ̂ + k Ts`.
    pub dead_time: f64,
    /// `S` around the chosen `θ`.
    pub dead_time_profile: DeadTimeProfile,
    /// `σ̂² = S/(N_r − 3)`, the whitened residuals' variance.
    pub residual_variance: f64,
    /// `N_r`, the residual rows.
    pub residual_rows: usize,
    /// The split-half bias correction of `K` and `τ`: the values above are
    /// corrected when it is [`BiasCorrection::SplitHalf`].
    pub bias_correction: BiasCorrection,
}

/// `K` and `τ` of one fit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct GainAndTau {
    /// `K`.
    pub gain: f64,
    /// `τ` (time units).
    pub time_constant: f64,
}

/// Quenouille's split-half jackknife of `K` and `τ` (`docs/method.md`,
/// "Estimating a located channel"): at the chosen dead time, `(K, τ)` refitted
/// on the first and on the second half of the residual rows; the estimate is
/// `2 x̂ − (x̂₁ + x̂₂)/2`, which removes the `O(1/N)` term of the fit's bias, and
/// its interval is the whole fit's interval moved with it.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum BiasCorrection {
    /// Applied.
    SplitHalf {
        /// The whole window's optimum, before the correction.
        whole: GainAndTau,
        /// The optimum on the first half of the residual rows.
        first_half: GainAndTau,
        /// The optimum on the second half.
        second_half: GainAndTau,
    },
    /// Not applied (the values are the whole window's optimum): why.
    NotApplied {
        /// One sentence.
        reason: String,
    },
    /// Turned off ([`crate::EstimateSettings::bias_correction`]).
    Off,
}

impl BiasCorrection {
    /// `2 whole − (first + second)/2` for `K` and `τ`, with the halves' checks:
    /// each half converged, its `τ` inside `bounds`, and the corrected `τ` inside
    /// them too and `K` of the whole's sign; otherwise `NotApplied` with the
    /// reason. Returns the values to report with the correction's record.
    pub(crate) fn split_half(
        whole: GainAndTau,
        halves: [Result<GainAndTau, String>; 2],
        (low, high): (f64, f64),
    ) -> (GainAndTau, Self) {
        let not_applied = |reason: String| (whole, Self::NotApplied { reason });
        let [first, second] = halves;
        let (first_half, second_half) = match (first, second) {
            (Ok(a), Ok(b)) => (a, b),
            (Err(reason), _) => return not_applied(format!("first half: {reason}")),
            (_, Err(reason)) => return not_applied(format!("second half: {reason}")),
        };
        let corrected = |w: f64, a: f64, b: f64| 2.0 * w - (a + b) / 2.0;
        let value = GainAndTau {
            gain: corrected(whole.gain, first_half.gain, second_half.gain),
            time_constant: corrected(
                whole.time_constant,
                first_half.time_constant,
                second_half.time_constant,
            ),
        };
        if !(value.time_constant > low && value.time_constant < high) {
            return not_applied(format!(
                "the corrected time constant {:.4} leaves the bounds [{low:.4}, {high:.4}]",
                value.time_constant
            ));
        }
        if value.gain.signum() != whole.gain.signum() || !value.gain.is_finite() {
            return not_applied(format!(
                "the corrected gain {:.4} changes the sign of the whole fit's {:.4}",
                value.gain, whole.gain
            ));
        }
        (
            value,
            Self::SplitHalf {
                whole,
                first_half,
                second_half,
            },
        )
    }
}

impl ChannelEstimate {
    /// The estimate as a channel of a model.
    pub fn fopdt(&self) -> Fopdt {
        Fopdt {
            gain: self.gain.value,
            time_constant: self.time_constant.value,
            dead_time: self.dead_time,
        }
    }
}

/// Why a channel has no estimate: the fit is ill-posed, and numbers would mislead.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum IllPosed {
    /// `u_j` is constant over the analysed samples: nothing to fit.
    NoExcitation,
    /// The interval of `K` or `τ` is wider than the setting allows: `u_j` moves
    /// too little (or too collinearly with the noise) to determine it.
    LittleExcitation {
        /// `gain` or `time_constant`.
        parameter: &'static str,
        /// Interval half-width over the estimate.
        relative_half_width: f64,
    },
    /// The objective does not change with the parameters (singular `JᵀJ`, or the
    /// same `S` at neighbouring dead times).
    FlatObjective,
    /// The optimum of `τ` lies on a bound of [`crate::EstimateSettings::time_constant_range`].
    TimeConstantAtBound {
        /// The bound reached.
        bound: f64,
    },
    /// The best dead time is the last point of the grid: the minimum may lie
    /// beyond it.
    DeadTimeAtGridEdge {
        /// The edge reached.
        dead_time: f64,
    },
    /// Levenberg–Marquardt stopped without converging.
    NotConverged {
        /// The solver's termination reason.
        termination: String,
    },
    /// Fewer residual rows than 10 per parameter after the warm-up (a half of
    /// the rows, for the bias correction: then it is not applied).
    TooFewSamples {
        /// Residual rows left.
        rows: usize,
    },
    /// The model's channel is not a present FOPDT channel (no starting values).
    UnsupportedChannel {
        /// `absent`, `sopdt`, `integrating`, `step-response`.
        model_kind: &'static str,
    },
}

impl IllPosed {
    /// The reason's key, as serialized in `kind`: `no-excitation`, …
    pub fn kind(&self) -> &'static str {
        match self {
            Self::NoExcitation => "no-excitation",
            Self::LittleExcitation { .. } => "little-excitation",
            Self::FlatObjective => "flat-objective",
            Self::TimeConstantAtBound { .. } => "time-constant-at-bound",
            Self::DeadTimeAtGridEdge { .. } => "dead-time-at-grid-edge",
            Self::NotConverged { .. } => "not-converged",
            Self::TooFewSamples { .. } => "too-few-samples",
            Self::UnsupportedChannel { .. } => "unsupported-channel",
        }
    }

    /// One sentence for a report.
    pub fn describe(&self) -> String {
        match self {
            Self::NoExcitation => "the input is constant over the analysed samples".to_owned(),
            Self::LittleExcitation {
                parameter,
                relative_half_width,
            } => format!(
                "too little excitation: the {} interval is ±{:.0} % of the estimate",
                parameter.replace('_', " "),
                100.0 * relative_half_width
            ),
            Self::FlatObjective => "the objective is flat in the parameters".to_owned(),
            Self::TimeConstantAtBound { bound } => {
                format!("the time constant ran to its bound {bound}")
            }
            Self::DeadTimeAtGridEdge { dead_time } => {
                format!("the best dead time {dead_time} is the edge of the grid")
            }
            Self::NotConverged { termination } => {
                format!("Levenberg–Marquardt did not converge ({termination})")
            }
            Self::TooFewSamples { rows } => {
                format!("only {rows} residual rows after the warm-up")
            }
            Self::UnsupportedChannel { model_kind } => {
                format!("the model's channel is {model_kind}, not a present FOPDT channel")
            }
        }
    }
}

/// The estimate of one channel, or why there is none.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Outcome {
    /// The fit is well posed.
    Estimated(ChannelEstimate),
    /// The fit is ill-posed.
    IllPosed(IllPosed),
}

impl Outcome {
    /// The estimate, when there is one.
    pub fn estimate(&self) -> Option<&ChannelEstimate> {
        match self {
            Self::Estimated(e) => Some(e),
            Self::IllPosed(_) => None,
        }
    }
}

fn serialize_fopdt<S: serde::Serializer>(model: &Fopdt, serializer: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeStruct;
    let mut s = serializer.serialize_struct("Fopdt", 3)?;
    s.serialize_field("gain", &model.gain)?;
    s.serialize_field("time_constant", &model.time_constant)?;
    s.serialize_field("dead_time", &model.dead_time)?;
    s.end()
}

#[cfg(test)]
mod tests {
    use super::{BiasCorrection, GainAndTau};

    fn pair(gain: f64, time_constant: f64) -> GainAndTau {
        GainAndTau {
            gain,
            time_constant,
        }
    }

    /// Each check of the split-half rule, by hand: applied inside the bounds;
    /// refused when the corrected `τ` leaves them, when the corrected `K`
    /// changes sign, and when a half gave no fit (the whole's values kept).
    #[test]
    fn every_check_of_the_split_half_rule() {
        let whole = pair(2.0, 10.0);
        let bounds = (1.0, 100.0);
        let (value, record) =
            BiasCorrection::split_half(whole, [Ok(pair(1.8, 9.0)), Ok(pair(2.0, 10.0))], bounds);
        assert_eq!(value, pair(2.1, 10.5));
        assert!(matches!(record, BiasCorrection::SplitHalf { .. }));

        let cases = [
            // 2·10 − (19 + 19)/2 = 1 is on the lower bound: out.
            (
                [Ok(pair(2.0, 19.0)), Ok(pair(2.0, 19.0))],
                "leaves the bounds",
            ),
            // 2·2 − (4.5 + 4.5)/2 = −0.5: the sign changed.
            (
                [Ok(pair(4.5, 10.0)), Ok(pair(4.5, 10.0))],
                "changes the sign",
            ),
            (
                [Err("no fit".to_owned()), Ok(pair(2.0, 10.0))],
                "first half: no fit",
            ),
            (
                [Ok(pair(2.0, 10.0)), Err("no fit".to_owned())],
                "second half: no fit",
            ),
        ];
        for (halves, expected) in cases {
            let (value, record) = BiasCorrection::split_half(whole, halves, bounds);
            assert_eq!(value, whole);
            let BiasCorrection::NotApplied { reason } = record else {
                panic!("{record:?}")
            };
            assert!(reason.contains(expected), "{reason}");
        }
    }
}
