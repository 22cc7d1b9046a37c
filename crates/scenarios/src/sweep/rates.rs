//! Rates with their intervals, one row per (scenario, magnitude, length, method).

use serde::{Deserialize, Serialize};

use super::compare::METHODS;
use super::counts::CellCounts;
use super::wilson::rate;

/// One row of `rates.json` / `rates.csv`: a method in a cell, each rate with its
/// Wilson 95 % bounds (`null` when the method ran on no run of the cell).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RateRow {
    /// Method key ([`Method::key`](crate::sweep::Method::key)).
    pub method: String,
    /// Scenario name.
    pub scenario: String,
    /// Magnitude.
    pub magnitude: f64,
    /// Analysed samples.
    pub samples: usize,
    /// Runs the method was computed on.
    pub runs: u64,
    /// Detection rate.
    pub detected: Option<f64>,
    /// Its lower bound.
    pub detected_lo: Option<f64>,
    /// Its upper bound.
    pub detected_hi: Option<f64>,
    /// Exact-location rate.
    pub exact: Option<f64>,
    /// Its lower bound.
    pub exact_lo: Option<f64>,
    /// Its upper bound.
    pub exact_hi: Option<f64>,
    /// False-channel rate.
    pub false_channel: Option<f64>,
    /// Its lower bound.
    pub false_channel_lo: Option<f64>,
    /// Its upper bound.
    pub false_channel_hi: Option<f64>,
    /// Ambiguous rate.
    pub ambiguous: Option<f64>,
    /// Its lower bound.
    pub ambiguous_lo: Option<f64>,
    /// Its upper bound.
    pub ambiguous_hi: Option<f64>,
    /// Confidently-false rate: a healthy channel located in an output whose
    /// verdict is `located`.
    pub confident_false: Option<f64>,
    /// Its lower bound.
    pub confident_false_lo: Option<f64>,
    /// Its upper bound.
    pub confident_false_hi: Option<f64>,
}

/// The rows of every cell and method: cell by cell, methods in [`METHODS`] order.
pub fn rows(cells: &[CellCounts]) -> Vec<RateRow> {
    cells
        .iter()
        .flat_map(|cell| {
            METHODS.iter().map(move |&method| {
                let c = cell.method(method);
                let [detected, detected_lo, detected_hi] = rate(c.detected, c.runs);
                let [exact, exact_lo, exact_hi] = rate(c.exact, c.runs);
                let [false_channel, false_channel_lo, false_channel_hi] =
                    rate(c.false_channel, c.runs);
                let [ambiguous, ambiguous_lo, ambiguous_hi] = rate(c.ambiguous, c.runs);
                let [confident_false, confident_false_lo, confident_false_hi] =
                    rate(c.confident_false, c.runs);
                RateRow {
                    method: method.key().to_owned(),
                    scenario: cell.scenario.clone(),
                    magnitude: cell.magnitude,
                    samples: cell.samples,
                    runs: c.runs,
                    detected,
                    detected_lo,
                    detected_hi,
                    exact,
                    exact_lo,
                    exact_hi,
                    false_channel,
                    false_channel_lo,
                    false_channel_hi,
                    ambiguous,
                    ambiguous_lo,
                    ambiguous_hi,
                    confident_false,
                    confident_false_lo,
                    confident_false_hi,
                }
            })
        })
        .collect()
}

/// The rates of a row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rate {
    /// [`Outcome::detected`](crate::sweep::Outcome::detected).
    Detected,
    /// [`Outcome::exact`](crate::sweep::Outcome::exact).
    Exact,
    /// [`Outcome::false_channel`](crate::sweep::Outcome::false_channel).
    FalseChannel,
    /// [`Outcome::ambiguous`](crate::sweep::Outcome::ambiguous).
    Ambiguous,
    /// [`Outcome::confident_false`].
    ConfidentFalse,
}

/// Every rate, in the order of tables.
pub const RATES: [Rate; 5] = [
    Rate::Detected,
    Rate::Exact,
    Rate::FalseChannel,
    Rate::Ambiguous,
    Rate::ConfidentFalse,
];

impl Rate {
    /// The row key: `detected`, `exact`, `false_channel`, `ambiguous`,
    /// `confident_false`.
    pub fn key(self) -> &'static str {
        match self {
            Self::Detected => "detected",
            Self::Exact => "exact",
            Self::FalseChannel => "false_channel",
            Self::Ambiguous => "ambiguous",
            Self::ConfidentFalse => "confident_false",
        }
    }

    /// What the rate is, for titles and table headers.
    pub fn label(self) -> &'static str {
        match self {
            Self::Detected => "detected (a mismatched output flagged)",
            Self::Exact => "exact (located set = truth)",
            Self::FalseChannel => "false channel (a healthy channel located)",
            Self::Ambiguous => "ambiguous (some verdict ambiguous)",
            Self::ConfidentFalse => {
                "confidently false (a healthy channel located, verdict located)"
            }
        }
    }

    /// `[rate, lo, hi]` of `row`.
    pub fn of(self, row: &RateRow) -> [Option<f64>; 3] {
        match self {
            Self::Detected => [row.detected, row.detected_lo, row.detected_hi],
            Self::Exact => [row.exact, row.exact_lo, row.exact_hi],
            Self::FalseChannel => [
                row.false_channel,
                row.false_channel_lo,
                row.false_channel_hi,
            ],
            Self::Ambiguous => [row.ambiguous, row.ambiguous_lo, row.ambiguous_hi],
            Self::ConfidentFalse => [
                row.confident_false,
                row.confident_false_lo,
                row.confident_false_hi,
            ],
        }
    }
}
