//! Raw serde structures: exactly the keys of the scenario file, unknown keys
//! rejected. Validation happens in `validate.rs`.

use serde::Deserialize;
use toml::Spanned;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawFile {
    pub(super) name: Option<String>,
    pub(super) description: Option<String>,
    pub(super) sample_time: Spanned<f64>,
    pub(super) model: RawModel,
    #[serde(default)]
    pub(super) mismatch: Vec<Spanned<RawMismatch>>,
    #[serde(default)]
    pub(super) plant_channel: Vec<Spanned<RawChannel>>,
    pub(super) noise: Option<Spanned<RawNoise>>,
    pub(super) plant_noise: Option<Spanned<RawNoise>>,
    #[serde(default)]
    pub(super) setpoint: Vec<Spanned<RawSetpointStep>>,
    #[serde(default)]
    pub(super) setpoint_prbs: Vec<Spanned<RawSetpointPrbs>>,
    #[serde(default)]
    pub(super) dither: Vec<Spanned<RawDither>>,
    #[serde(default)]
    pub(super) load: Vec<Spanned<RawLoad>>,
    pub(super) mpc: Option<Spanned<RawMpc>>,
    pub(super) simulation: Option<Spanned<RawSimulation>>,
    pub(super) analysis: Option<Spanned<RawAnalysis>>,
    pub(super) data: Option<Spanned<RawData>>,
    /// `[tags]`: model name → the column header a data file has for it.
    pub(super) tags: Option<Spanned<std::collections::BTreeMap<String, String>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawModel {
    pub(super) inputs: Spanned<Vec<String>>,
    pub(super) outputs: Spanned<Vec<String>>,
    /// The FOPDT matrices; all three or none (then every channel is a
    /// `[[model.channel]]`).
    pub(super) gain: Option<Spanned<Vec<Vec<f64>>>>,
    pub(super) tau: Option<Spanned<Vec<Vec<f64>>>>,
    pub(super) delay: Option<Spanned<Vec<Vec<f64>>>>,
    /// Channels of other kinds (or FOPDT channels given one by one), overriding
    /// the matrices' entry.
    #[serde(default)]
    pub(super) channel: Vec<Spanned<RawChannel>>,
    /// A CSV of step-response curves, one column per channel (read by `mpm`).
    pub(super) step_response_file: Option<Spanned<String>>,
}

/// One `[[model.channel]]` (or `[[plant_channel]]`): its position, kind and the
/// keys of that kind.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawChannel {
    pub(super) output: i64,
    pub(super) input: i64,
    pub(super) kind: String,
    pub(super) gain: Option<f64>,
    pub(super) tau: Option<f64>,
    pub(super) tau2: Option<f64>,
    pub(super) damping: Option<f64>,
    pub(super) lead: Option<f64>,
    pub(super) slope: Option<f64>,
    pub(super) delay: Option<f64>,
    pub(super) coefficients: Option<Vec<f64>>,
    pub(super) column: Option<String>,
    pub(super) ramps: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMismatch {
    pub(super) output: i64,
    pub(super) input: i64,
    #[serde(default = "one")]
    pub(super) gain: f64,
    #[serde(default = "one")]
    pub(super) tau: f64,
    #[serde(default)]
    pub(super) delay: f64,
    pub(super) at: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSetpointStep {
    pub(super) output: i64,
    pub(super) at: f64,
    pub(super) value: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSetpointPrbs {
    pub(super) output: i64,
    pub(super) amplitude: f64,
    pub(super) hold: Option<i64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawDither {
    pub(super) input: i64,
    pub(super) signal: String,
    pub(super) amplitude: f64,
    pub(super) hold: Option<i64>,
    pub(super) at: Option<f64>,
    pub(super) until: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLoad {
    pub(super) output: i64,
    pub(super) at: f64,
    pub(super) shape: Option<String>,
    pub(super) size: f64,
    pub(super) gain: Option<f64>,
    pub(super) tau: Option<f64>,
    pub(super) delay: Option<f64>,
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawNoise {
    pub(super) ar: Vec<Vec<f64>>,
    #[serde(default)]
    pub(super) ma: Option<Vec<Vec<f64>>>,
    pub(super) variance: Vec<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMpc {
    pub(super) prediction_horizon: Option<i64>,
    pub(super) control_horizon: Option<i64>,
    pub(super) output_weight: Option<Vec<f64>>,
    pub(super) move_weight: Option<Vec<f64>>,
    pub(super) setpoint: Option<Vec<f64>>,
    pub(super) u_min: Option<Vec<f64>>,
    pub(super) u_max: Option<Vec<f64>>,
    pub(super) du_max: Option<Vec<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSimulation {
    pub(super) samples: Option<i64>,
    pub(super) burn_in: Option<i64>,
    pub(super) seed: Option<i64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAnalysis {
    pub(super) max_order: Option<i64>,
    pub(super) test_order: Option<i64>,
    pub(super) alpha: Option<f64>,
    pub(super) band_z: Option<f64>,
    pub(super) coefficient_tolerance: Option<f64>,
    pub(super) max_over_limit: Option<i64>,
    pub(super) mqi_threshold: Option<f64>,
    pub(super) caid_threshold: Option<f64>,
    pub(super) mean: Option<String>,
    pub(super) solver: Option<String>,
    pub(super) coefficients: Option<bool>,
    pub(super) settling_time: Option<f64>,
    pub(super) time_unit: Option<String>,
    /// Whose `located` verdicts are estimated: `"wald"`, `"paper"`, `"joint"`.
    pub(super) estimate_rule: Option<String>,
    /// The estimates' split-half bias correction of `K` and `τ`.
    pub(super) bias_correction: Option<bool>,
}

/// `[data]`: the screen of recorded data (crate `quality`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawData {
    #[serde(default)]
    pub(super) bad_values: Vec<f64>,
    pub(super) spike_threshold: Option<f64>,
    pub(super) spike_max_time: Option<f64>,
    pub(super) flatline_time: Option<f64>,
    pub(super) max_screened_share: Option<f64>,
    pub(super) resample: Option<String>,
    pub(super) max_gap: Option<f64>,
    pub(super) max_interpolated_share: Option<f64>,
    #[serde(default)]
    pub(super) flatline: std::collections::BTreeMap<String, f64>,
    #[serde(default)]
    pub(super) hold: std::collections::BTreeMap<String, f64>,
    /// How the time column is written (`"excel"`, `"unix"`, a strftime pattern).
    pub(super) time_format: Option<String>,
    /// The zone of stamps without an offset (`"Europe/Berlin"`).
    pub(super) time_zone: Option<String>,
    /// Rows with one stamp and different values: `"refuse"`, `"first"`, `"last"`.
    pub(super) duplicates: Option<String>,
}
