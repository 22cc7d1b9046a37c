//! The scenario and model TOML formats (SPEC §6): parsing with positions, and
//! validation that names the key.
//!
//! One concern a file: `raw.rs` the serde structures (exactly the TOML keys),
//! `spans.rs` the positions and error construction, `validate.rs` the checks that
//! turn raw tables into validated settings, `signals.rs` those of the known
//! signals (set-points, dither, loads), `[plant_noise]` and mismatch onsets,
//! `channels.rs` the channel kinds and `curves.rs` the step-response file,
//! `load.rs` the `from_toml` entry points that put the checked tables together.

mod analysis;
mod builtin;
mod channels;
mod curves;
mod data;
mod excitation;
mod load;
mod mpc_table;
mod raw;
mod signals;
mod spans;
mod time;
mod validate;

use causality::GrangerSettings;
use decussation::DecussationSettings;
use mpc::MpcSettings;
use plant::{Channel, ChannelModel, Mismatch, NoiseModel, TransferMatrix};

use crate::error::ScenarioError;

pub use builtin::{
    BUILTINS, Builtin, PAPER_CASES, PaperOutcome, TABLES_HELP, builtin, find_builtin,
};
pub use channels::FileReader;
pub use data::DATA_KEYS;
pub use excitation::{
    Dither, DitherSignal, Excitation, Load, LoadShape, Prbs, SetpointPrbs, SetpointStep, sample_at,
};
pub use time::{TimeFormat, time_zone};

/// What `mpm diagnose` needs to know about a plant: the controller's model, the
/// signal names that find the CSV columns, the noise model when one is known, and
/// the analysis settings.
#[derive(Debug, Clone)]
pub struct ModelSpec {
    /// Name for reports (the file's `name`, or the file name).
    pub name: String,
    /// The nominal model the controller uses.
    pub matrix: TransferMatrix,
    /// Input names, in model column order (CSV column names).
    pub input_names: Vec<String>,
    /// Output names, in model row order (CSV column names).
    pub output_names: Vec<String>,
    /// The configured noise model, when the file has a `[noise]` table.
    pub noise: Option<NoiseModel>,
    /// Granger and decussation settings (`[analysis]`).
    pub analysis: AnalysisSettings,
    /// The screen of recorded data (`[data]`).
    pub data: DataSettings,
}

/// The `[data]` table: how recorded data are screened before the diagnosis
/// (rules and defaults in the `quality` crate's documentation). Times are in the
/// model's time unit.
#[derive(Debug, Clone, PartialEq)]
pub struct DataSettings {
    /// Declared bad values (`bad_values`, plus `mpm diagnose --bad-value`).
    pub bad_values: Vec<f64>,
    /// Spike threshold `T` in robust σ of the first differences; `None`: off
    /// (`spike_threshold = 0`). Default 10.
    pub spike_threshold: Option<f64>,
    /// Longest excursion the spike test removes (`spike_max_time`). Default 30
    /// sample times.
    pub spike_max_time: Option<f64>,
    /// Flatline limit of outputs (`flatline_time`; 0: off). Default 5 sample
    /// times.
    pub flatline_time: Option<f64>,
    /// Per-tag flatline limits (`[data.flatline] TAG = time`; 0: off).
    pub flatline: Vec<(String, f64)>,
    /// Declared hold periods (`[data.hold] TAG = time`; one sample time: not held).
    pub hold: Vec<(String, f64)>,
    /// An output whose screen removed more than this share of its cells gets
    /// no confident location (`max_screened_share`). Default 0.2.
    pub max_screened_share: f64,
    /// The column header of a model name in data files (`[tags]` at the top of
    /// the model file: `"FIC-101" = "\\\\PISRV01\\FIC-101.SP"`), model name first.
    /// Without an entry a name matches its header exactly, or after trimming,
    /// case folding, a PI path and a unit suffix (`mpm`'s reader).
    pub tags: Vec<(String, String)>,
    /// How the time column is written (`time_format`); `None`: numbers in
    /// model time units, ISO 8601 and the common historian forms, detected.
    pub time_format: Option<TimeFormat>,
    /// The zone of stamps without an offset (`time_zone`); `None`: UTC. A stamp
    /// with an offset is that instant whatever the zone.
    pub time_zone: Option<jiff::tz::TimeZone>,
    /// How rows become samples on the model's grid (`resample = "none"`,
    /// `"linear"`, `"hold"`). Default `none`: the rows are the samples.
    pub resample: crate::recorded::Resample,
    /// The longest step between rows that resampling fills (`max_gap`, model
    /// time units); a longer one is a gap. Default
    /// [`crate::recorded::MAX_GAP_SAMPLE_TIMES`] sample times.
    pub max_gap: Option<f64>,
    /// Above this share of interpolated or held grid samples in an output's
    /// column or any input's, the output gets no confident location
    /// (`max_interpolated_share`). Default
    /// [`crate::recorded::MAX_INTERPOLATED_SHARE`].
    pub max_interpolated_share: f64,
    /// Rows with one stamp and different values (an overlapping re-export):
    /// refused (default), or the first or the last in the file kept
    /// (`duplicates = "first"`, `"last"`).
    pub duplicates: Duplicates,
}

/// What a data file's rows with one stamp and different values become.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Duplicates {
    /// An error naming both lines (the default: which one is right is the
    /// user's call).
    #[default]
    Refuse,
    /// The first in the file is kept, the others dropped with a note.
    First,
    /// The last in the file is kept (a re-export that corrects the earlier one).
    Last,
}

impl Duplicates {
    /// The setting a `[data] duplicates` value names.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "refuse" => Some(Self::Refuse),
            "first" => Some(Self::First),
            "last" => Some(Self::Last),
            _ => None,
        }
    }
}

/// Default of [`DataSettings::max_screened_share`].
pub const MAX_SCREENED_SHARE: f64 = 0.2;

impl Default for DataSettings {
    fn default() -> Self {
        Self {
            bad_values: Vec::new(),
            spike_threshold: quality::ScreenSettings::default().spike_threshold,
            spike_max_time: None,
            flatline_time: None,
            flatline: Vec::new(),
            hold: Vec::new(),
            max_screened_share: MAX_SCREENED_SHARE,
            tags: Vec::new(),
            time_format: None,
            time_zone: None,
            resample: crate::recorded::Resample::None,
            max_gap: None,
            max_interpolated_share: crate::recorded::MAX_INTERPOLATED_SHARE,
            duplicates: Duplicates::Refuse,
        }
    }
}

/// The `[analysis]` table: settings of every diagnosis method.
#[derive(Debug, Clone, Default)]
pub struct AnalysisSettings {
    /// Granger tests and the assistant noise model (SPEC §4).
    pub granger: GrangerSettings,
    /// MQI / CAID decussation (SPEC §5).
    pub decussation: DecussationSettings,
    /// Partial correlation (Badwe et al. 2009); its whitening order is the Granger
    /// test order (set by [`crate::diagnose()`]).
    pub partial_correlation: partial_correlation::PartialCorrelationSettings,
    /// Ambiguity bands of the Granger rules' verdicts.
    pub verdicts: causality::VerdictSettings,
    /// Recorded data: time dropped at the start of every segment, in the model's
    /// time unit (`settling_time`). `None`: [`SETTLING_MULTIPLE`] × the slowest
    /// channel's `θ + τ`.
    pub settling_time: Option<f64>,
    /// Recorded data: the model's time unit in seconds (`time_unit = "s"`, `"min"`,
    /// `"h"`, `"d"`), needed to read date-time stamps. `None` when not given.
    pub time_unit_seconds: Option<f64>,
    /// Which located channels are estimated, and how (`estimate_rule`,
    /// `bias_correction`).
    pub estimates: crate::EstimateOptions,
}

/// The default settling time is this many times the slowest channel's `θ + τ`:
/// after it, a start-up error of the steady-state initial condition has decayed
/// below `e^{-5} ≈ 0.7 %` of its size.
pub const SETTLING_MULTIPLE: f64 = 5.0;

impl ModelSpec {
    /// The model with only the outputs `keep` (rows of the matrix, names, noise
    /// filters), in that order: for a diagnosis that leaves untestable outputs out.
    pub(crate) fn with_outputs(&self, keep: &[usize]) -> Result<ModelSpec, ScenarioError> {
        let rows = keep
            .iter()
            .map(|&i| {
                (0..self.matrix.inputs())
                    .map(|j| self.matrix.channel(Channel::new(i, j)).clone())
                    .collect()
            })
            .collect();
        let matrix = TransferMatrix::new(rows, self.matrix.sample_time())?;
        let noise = self
            .noise
            .as_ref()
            .map(|n| {
                NoiseModel::new(
                    keep.iter().map(|&i| n.filters()[i].clone()).collect(),
                    keep.iter().map(|&i| n.variances()[i]).collect(),
                )
            })
            .transpose()?;
        Ok(ModelSpec {
            matrix,
            output_names: keep.iter().map(|&i| self.output_names[i].clone()).collect(),
            noise,
            ..self.clone()
        })
    }
    /// The settling time in model time units: `[analysis] settling_time`, or
    /// [`SETTLING_MULTIPLE`] × the largest `θ + τ` of the present channels (per kind:
    /// [`plant::ChannelModel::settling_time`]).
    pub fn settling_time(&self) -> f64 {
        self.analysis.settling_time.unwrap_or_else(|| {
            let ts = self.matrix.sample_time();
            SETTLING_MULTIPLE
                * self
                    .matrix
                    .channels()
                    .filter(|(_, c)| !c.is_absent())
                    .map(|(_, c)| c.settling_time(ts))
                    .fold(0.0, f64::max)
        })
    }

    /// [`ModelSpec::settling_time`] in samples, rounded up.
    pub fn settling_samples(&self) -> usize {
        sample_at(self.settling_time(), self.matrix.sample_time())
    }
}

/// The longest simulation a scenario may ask for, burn-in included. A streamed
/// simulation (`simulate_each`, `mpm simulate`) keeps nothing per sample; the
/// in-memory runs of `mpm run` and the sweeps keep every sample of every signal
/// (`8 · (5 n_y + 2 n_u)` bytes a sample, 1.1 GB for Wood-Berry at 10 M), so this
/// bound is a size a workstation holds for a small plant: 10 M analysed samples
/// and their burn-in, with room to spare.
pub const MAX_SIMULATED_SAMPLES: usize = 20_000_000;

/// The `[simulation]` table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SimulationSettings {
    /// Analysed samples, after burn-in.
    pub samples: usize,
    /// Samples simulated and dropped before the analysis window.
    pub burn_in: usize,
    /// Seed of the noise stream; the baseline uses `seed + 1`.
    pub seed: u64,
    /// Samples dropped before the analysis window instead of the default (the
    /// burn-in, or the latest mismatch onset): `mpm run --skip`; not a TOML key.
    pub skip: Option<usize>,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        Self {
            samples: 5000,
            burn_in: 500,
            seed: 1,
            skip: None,
        }
    }
}

/// A closed-loop experiment: a model, the plant's mismatch, noise, controller
/// settings and simulation length.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Short name (`wood-berry-g21-gain`).
    pub name: String,
    /// One line for listings.
    pub description: String,
    /// The controller's model with names, noise and analysis settings.
    pub model: ModelSpec,
    /// Changes that make the plant from the model; empty for a healthy plant.
    pub mismatches: Vec<Mismatch>,
    /// `[[plant_channel]]`: channels of the plant given whole, in place of the
    /// model's (a missing channel: blank in the model, present in the process).
    pub plant_channels: Vec<(Channel, ChannelModel)>,
    /// When each entry of `mismatches` starts (same order; `None`: from sample 0,
    /// else the time `at`, before which that channel is the model's).
    pub mismatch_onsets: Vec<Option<f64>>,
    /// The noise model of the controller's `[noise]` table: the baseline's noise,
    /// and the data's unless `plant_noise` is given.
    pub noise: NoiseModel,
    /// `[plant_noise]`: the noise acting in the plant of the data run when it
    /// differs from the model's (a changed disturbance, not a wrong model).
    pub plant_noise: Option<NoiseModel>,
    /// Set-point steps and PRBS, dither and loads (empty: a regulator at fixed
    /// set-points).
    pub excitation: Excitation,
    /// Controller settings.
    pub mpc: MpcSettings,
    /// Simulation length and seed.
    pub simulation: SimulationSettings,
    /// What the paper reports for this case: set only for a built-in scenario
    /// loaded by name, never for a file (whatever its `name`).
    pub paper: Option<PaperOutcome>,
}

impl Scenario {
    /// The fewest analysed samples the diagnosis can work with: every regression
    /// needs `N − L ≥ 10 ×` its regressors (SPEC §4), the largest model having
    /// `max(2P, P + 2)` of them, and `L` the largest lag of any model.
    pub fn minimum_samples(&self) -> usize {
        let order = self.model.analysis.granger.max_order;
        let discrete = self.model.matrix.discretize();
        let longest_window_lag = (0..discrete.outputs())
            .flat_map(|i| (0..discrete.inputs()).map(move |j| (i, j)))
            .map(|(i, j)| discrete.channel(Channel::new(i, j)).delay + 2)
            .max()
            .unwrap_or(0);
        let largest_lag = order.max(longest_window_lag);
        let regressors = (2 * order).max(order + 2);
        largest_lag + causality::SAMPLES_PER_REGRESSOR * regressors
    }

    /// A run's seed and length as a user sets them (`--seed`, `--samples`, the
    /// Python front's keywords): the length between 1 and
    /// [`MAX_SIMULATED_SAMPLES`] less the burn-in, and long enough for the
    /// diagnosis ([`Scenario::check_length`]); the message names `samples`.
    pub fn set_run(&mut self, seed: Option<u64>, samples: Option<usize>) -> Result<(), String> {
        if let Some(seed) = seed {
            self.simulation.seed = seed;
        }
        if let Some(samples) = samples {
            let most = MAX_SIMULATED_SAMPLES - self.simulation.burn_in;
            if samples == 0 || samples > most {
                return Err(format!(
                    "samples {samples}: expected 1 to {most} (with {} burn-in samples)",
                    self.simulation.burn_in
                ));
            }
            self.simulation.samples = samples;
            self.check_length()
                .map_err(|message| format!("samples {samples}: {message}"))?;
        }
        Ok(())
    }

    /// `Ok` when the analysis window is long enough for the diagnosis; otherwise a
    /// message saying how many samples are needed.
    pub fn check_length(&self) -> Result<(), String> {
        let needed = self.minimum_samples();
        let analysed = self.total_samples().saturating_sub(self.window_start());
        if analysed < needed {
            let after = match (self.simulation.skip, self.latest_onset()) {
                (Some(skip), _) => format!(" after the {skip} skipped samples"),
                (None, Some((_, sample))) if sample > self.simulation.burn_in => format!(
                    " after the mismatch starts at sample {sample} (the window a run diagnoses)"
                ),
                _ => String::new(),
            };
            return Err(format!(
                "{analysed} analysed samples{after} are too few: regressions up to order {} need \
                 at least {needed}",
                self.model.analysis.granger.max_order
            ));
        }
        Ok(())
    }

    /// Samples simulated, burn-in included.
    pub fn total_samples(&self) -> usize {
        self.simulation.burn_in + self.simulation.samples
    }

    /// The latest mismatch onset given with `at`: its entry index in `mismatches`
    /// and its sample `k = ⌈at / Ts⌉`.
    pub fn latest_onset(&self) -> Option<(usize, usize)> {
        let ts = self.model.matrix.sample_time();
        self.mismatch_onsets
            .iter()
            .enumerate()
            .filter_map(|(index, at)| at.map(|t| (index, sample_at(t, ts))))
            .max_by_key(|&(index, sample)| (sample, index))
    }

    /// The first sample of the analysis window of a run: `simulation.skip` when
    /// given (`mpm run --skip`), else the burn-in, or the latest mismatch onset
    /// when that comes later, so a run diagnoses the plant after it changed.
    pub fn window_start(&self) -> usize {
        match self.simulation.skip {
            Some(skip) => skip,
            None => self
                .latest_onset()
                .map_or(self.simulation.burn_in, |(_, sample)| {
                    sample.max(self.simulation.burn_in)
                }),
        }
    }

    /// The plant: the model with this scenario's mismatches applied.
    pub fn plant(&self) -> Result<TransferMatrix, ScenarioError> {
        Ok(self
            .plant_channels_applied()?
            .with_mismatch(&self.mismatches)?)
    }

    /// The model with the `[[plant_channel]]`s in place (before any mismatch).
    pub fn plant_channels_applied(&self) -> Result<TransferMatrix, ScenarioError> {
        let mut plant = self.model.matrix.clone();
        for (channel, model) in &self.plant_channels {
            plant = plant.with_channel(*channel, model.clone())?;
        }
        Ok(plant)
    }

    /// The mismatched channels, sorted.
    pub fn truth(&self) -> Vec<Channel> {
        let mut channels: Vec<Channel> = self
            .mismatches
            .iter()
            .map(|m| m.channel)
            .chain(self.plant_channels.iter().map(|(c, _)| *c))
            .collect();
        channels.sort();
        channels.dedup();
        channels
    }
}
