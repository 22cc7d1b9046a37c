//! The diagnosis of one data set by every method, and the report of SPEC §6.
//!
//! Arrows inside: `diagnose` runs the pairwise Granger diagnosis and, through
//! `methods` (one [`MethodRun`] rule for every auxiliary method), the others;
//! `inputs` maps the tested inputs back to the model's once; `types` holds what
//! is serialized; `contributions` the leave-one-out MQI's channel contributions;
//! `estimates` the FOPDT estimates of the located channels.

mod contributions;
mod diagnose;
mod estimates;
mod inputs;
mod json;
mod methods;
mod types;

pub use diagnose::diagnose;
pub use estimates::{
    EstimateOptions, EstimateRow, EstimateRule, EstimatesReport, NotEstimated, estimate_located,
};
pub use json::report_json;
pub use methods::MethodRun;
pub use types::{
    ChannelName, FilesReport, LocatedReport, Report, SegmentsReport, SettingsReport,
    UntestableInput, VerdictsReport, WrittenReport,
};

mod screened;
pub use screened::diagnose_screened;
