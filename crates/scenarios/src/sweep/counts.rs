//! Counts of each method in each cell, added up over runs.

use serde::{Deserialize, Serialize};

use super::compare::{METHODS, Method, Outcome};
use super::magnitude::NEUTRAL;
use super::plan::{Cell, Plan};

/// One run of one cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RunResult {
    /// Diagnosed: every method's outcome (`None`: the method did not run).
    Diagnosed([Option<Outcome>; METHODS.len()]),
    /// The closed loop diverged at this magnitude: nothing to diagnose.
    Diverged,
}

/// Counts of one method in one cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Counts {
    /// Runs the method was computed on (the denominator).
    pub runs: u64,
    /// Runs with [`Outcome::detected`].
    pub detected: u64,
    /// Runs with [`Outcome::exact`].
    pub exact: u64,
    /// Runs with [`Outcome::false_channel`].
    pub false_channel: u64,
    /// Runs with [`Outcome::ambiguous`].
    pub ambiguous: u64,
    /// Runs with [`Outcome::confident_false`] (0 when read from counts written
    /// before it was counted).
    #[serde(default)]
    pub confident_false: u64,
}

impl Counts {
    /// Adds one run's outcome.
    pub fn add(&mut self, outcome: Outcome) {
        self.runs += 1;
        self.detected += u64::from(outcome.detected);
        self.exact += u64::from(outcome.exact);
        self.false_channel += u64::from(outcome.false_channel);
        self.ambiguous += u64::from(outcome.ambiguous);
        self.confident_false += u64::from(outcome.confident_false);
    }

    /// Adds another set of counts (a shard, a thread's share).
    pub fn merge(&mut self, other: &Counts) {
        self.runs += other.runs;
        self.detected += other.detected;
        self.exact += other.exact;
        self.false_channel += other.false_channel;
        self.ambiguous += other.ambiguous;
        self.confident_false += other.confident_false;
    }
}

/// The counts of one cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CellCounts {
    /// Scenario name.
    pub scenario: String,
    /// Magnitude.
    pub magnitude: f64,
    /// Analysed samples.
    pub samples: usize,
    /// Runs finished (diagnosed or diverged).
    pub finished: u64,
    /// Runs whose closed loop diverged.
    pub diverged: u64,
    /// Per method, in [`METHODS`] order.
    pub methods: Vec<Counts>,
}

impl CellCounts {
    pub(super) fn empty(plan: &Plan, cell: &Cell) -> Self {
        Self {
            scenario: plan.scenarios[cell.scenario].name.clone(),
            magnitude: cell.magnitude,
            samples: cell.samples,
            finished: 0,
            diverged: 0,
            methods: vec![Counts::default(); METHODS.len()],
        }
    }

    pub(super) fn add(&mut self, result: &RunResult) {
        self.finished += 1;
        match result {
            RunResult::Diverged => self.diverged += 1,
            RunResult::Diagnosed(outcomes) => {
                for (counts, outcome) in self.methods.iter_mut().zip(outcomes) {
                    if let Some(o) = outcome {
                        counts.add(*o);
                    }
                }
            }
        }
    }

    /// Whether `other` is the same cell.
    pub fn same_cell(&self, other: &CellCounts) -> bool {
        self.scenario == other.scenario
            && self.samples == other.samples
            && (self.magnitude - other.magnitude).abs() <= NEUTRAL
    }

    /// Adds the counts of the same cell from another shard.
    pub fn merge(&mut self, other: &CellCounts) {
        self.finished += other.finished;
        self.diverged += other.diverged;
        for (a, b) in self.methods.iter_mut().zip(&other.methods) {
            a.merge(b);
        }
    }

    /// The counts of `method`.
    pub fn method(&self, method: Method) -> Counts {
        self.methods
            .get(method.index())
            .copied()
            .unwrap_or_default()
    }
}

/// The counts of a sweep (or of a shard of one).
#[derive(Debug, Clone, PartialEq)]
pub struct Tally {
    /// Every cell, in [`Plan::cells`] order.
    pub cells: Vec<CellCounts>,
    /// (scenario, run) jobs that finished, every cell of the scenario counted.
    pub finished_runs: usize,
    /// Stopped before every run finished.
    pub partial: bool,
}
