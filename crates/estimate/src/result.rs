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
    /// Fewer residual rows than 10 per parameter after the warm-up.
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
