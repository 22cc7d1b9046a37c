//! Scenarios for mpm: the scenario and model TOML formats, closed-loop
//! simulations (plant + noise + MPC), and the diagnosis of a data set by every
//! method, as the report of SPEC §6.
//!
//! A run (SPEC §6) simulates `burn_in + samples` samples of the closed loop on the
//! mismatched plant with noise seed `seed`, and the baseline ("data base benchmark")
//! on the healthy plant with `seed + 1`; it computes `ds = y − Ĝ u` from the
//! recorded signals (SPEC §2.6), drops the burn-in, and diagnoses the window with
//! the Granger tests and assistant noise model (SPEC §4) and with decussation
//! (SPEC §5). This crate prints nothing and touches no file.
//!
//! ```
//! let scenario = scenarios::builtin("wood-berry-g21-gain")?;
//! assert_eq!(scenario.truth(), vec![plant::Channel::new(1, 0)]);
//! assert_eq!(scenario.mpc.prediction_horizon, 100);
//! assert_eq!(scenario.simulation.samples, 5000);
//! # Ok::<(), scenarios::ScenarioError>(())
//! ```
#![warn(missing_docs)]
#![warn(clippy::print_stdout, clippy::print_stderr)]

mod corrected;
mod error;
mod format;
mod recorded;
mod report;
mod run;
mod simulation;
pub mod sweep;
mod window;

pub use corrected::corrected_model;
pub use error::{Location, ScenarioError};
pub use format::{
    AnalysisSettings, BUILTINS, Builtin, DATA_KEYS, DataSettings, Dither, DitherSignal, Duplicates,
    Excitation, Load, LoadShape, MAX_SCREENED_SHARE, MAX_SIMULATED_SAMPLES, ModelSpec, PAPER_CASES,
    PaperOutcome, Prbs, SETTLING_MULTIPLE, Scenario, SetpointPrbs, SetpointStep,
    SimulationSettings, TABLES_HELP, TimeFormat, builtin, find_builtin, sample_at, time_zone,
};
pub use recorded::{
    GAP_FACTOR, INTERVAL_TOLERANCE, IRREGULAR_FACTOR, InputFeedback, MAX_GAP_SAMPLE_TIMES,
    MAX_INTERPOLATED_SHARE, RecordOptions, RecordReport, RecordedData, Resample, ResampleReport,
    RowsLost, ScreenOutcome, ScreenVerdicts, SegmentReport, UntestedOutput, grid_record,
    interpolation_verdicts, resample_record, screen_record, screen_settings, segment_record,
};
pub use report::{
    ChannelName, EstimateOptions, EstimateRow, EstimateRule, EstimatesReport, FilesReport,
    LocatedReport, MethodRun, NotEstimated, Report, SegmentsReport, SettingsReport,
    UntestableInput, VerdictsReport, WrittenReport, diagnose, diagnose_screened, estimate_located,
    report_json,
};
pub use run::RunOutcome;
// The types this crate's API takes and returns, so that one dependency suffices to
// read a report or build a scenario by hand.
pub use causality::{
    AssistantPair, GrangerPair, GrangerSettings, JointDiagnosis, NotLocated, OutputVerdict,
    ReferenceKind, Segments, Solver,
};
pub use decussation::{DecussationResult, DecussationSettings, LeaveOneOut};
pub use estimate::{
    BiasCorrection, ChannelEstimate, EstimateSettings, GainAndTau, IllPosed, Interval,
};
pub use mpc::MpcSettings;
pub use partial_correlation::PartialCorrelationResult;
pub use plant::{Channel, Mismatch, NoiseModel, TransferMatrix};
pub use simulation::{ClosedLoopData, ControllerReport, Sample, simulate, simulate_each};
pub use window::Window;

/// The README's program, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
