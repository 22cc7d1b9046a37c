//! Monte-Carlo sweeps (issue 16): how often each method finds a mismatch, locates
//! it exactly, blames a healthy channel or says "ambiguous", as the mismatch grows
//! and the data shorten — with Wilson 95 % intervals.
//!
//! A sweep runs one scenario `runs` times per cell `(magnitude, samples)`:
//! - **Magnitude** `m` replaces the multiplier of every mismatch of the scenario:
//!   a gain or time-constant multiplier other than 1 becomes `m`, an added dead
//!   time becomes `(m − 1) θ̂` (the plant's dead time is `m θ̂`). `m = 1` is the
//!   healthy plant (the false-alarm case) and its truth is empty. A scenario with
//!   no mismatch (a changed disturbance) has nothing to scale and runs at `m = 1`
//!   only.
//! - **Runs** are independent: run `r` simulates the data with seed
//!   `seed + 2r` and, as every run does, its baseline with `seed + 2r + 1`, so
//!   `mpm run --seed <seed + 2r> --samples N` on the scenario at that magnitude
//!   reproduces the run. The same noise is used for every magnitude and length
//!   (common random numbers: the differences between cells are the mismatch and
//!   the length, not the draw), and a length `N` diagnoses the first `N` analysed
//!   samples of the longest simulation, which are bit for bit the samples of a
//!   simulation of length `N` (the loop is causal; tested).
//! - **Counting** ([`compare`]): per method and run, *detected* (an output the
//!   method flags has a mismatched channel), *exact* (the located set equals the
//!   truth), *false channel* (some located channel is not in the truth) and
//!   *ambiguous* (some output's verdict is `ambiguous`). A method that could not
//!   run on a window (too short for the joint model, …) is left out of that
//!   cell's denominator; a run whose closed loop diverges is counted apart.
//! - **Rates** are fractions `k/n` with the Wilson score interval ([`wilson`]).
//!
//! Counts are integers added up, so the result does not depend on the thread
//! count, the order the runs finish in or how the runs are split into shards.

use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};

use plant::Channel;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::ScenarioError;
use crate::format::Scenario;
use crate::report::{Report, diagnose};
use crate::simulation::ClosedLoopData;
use crate::window::Window;

/// `z` of a two-sided 95 % interval, the 0.975 quantile of the standard normal.
pub const Z_95: f64 = 1.959_963_984_540_054;

/// Default magnitudes of `mpm sweep`.
pub const DEFAULT_MAGNITUDES: [f64; 6] = [1.0, 1.1, 1.2, 1.3, 1.5, 2.0];

/// Default data lengths of `mpm sweep` (analysed samples after the burn-in).
pub const DEFAULT_SAMPLES: [usize; 3] = [1000, 2000, 5000];

/// Default runs per cell.
pub const DEFAULT_RUNS: usize = 100;

/// A multiplier closer to 1 than this (or an added dead time closer to 0) is no
/// change: the channel is healthy.
const NEUTRAL: f64 = 1e-12;

/// The Wilson score interval of `successes` out of `trials` at normal quantile `z`
/// (`z = 1.96` for 95 %): with `p̂ = k/n`,
/// `(p̂ + z²/2n ± z √(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n)`. It stays inside `[0, 1]`
/// and is not empty at `k = 0` or `k = n`, where the normal interval collapses.
/// `None` without trials.
pub fn wilson(successes: u64, trials: u64, z: f64) -> Option<(f64, f64)> {
    if trials == 0 {
        return None;
    }
    let n = trials as f64;
    let p = successes.min(trials) as f64 / n;
    let z2 = z * z;
    let denominator = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denominator;
    let half = z / denominator * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    Some(((centre - half).max(0.0), (centre + half).min(1.0)))
}

/// The methods a sweep counts: every method of the report's `located` and
/// `verdicts` blocks (the keys are theirs), and the paper's limit-band rule of the
/// Granger tests (`granger[].band_causal`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Granger F-test (Bonferroni): the causal pairs are its located set.
    FTest,
    /// Granger limit band of the paper: pairs with `σ²_F(n_t)` below the band.
    Band,
    /// Granger + assistant noise model, paper rule (`over_limit`).
    Granger,
    /// Granger + assistant noise model, Wald rule.
    GrangerWald,
    /// Joint Granger rule.
    GrangerJoint,
    /// Partial correlation (Badwe et al. 2009).
    PartialCorrelation,
    /// Decussation: MQI × CAID crossing.
    Decussation,
    /// Leave-one-out MQI.
    DecussationLoo,
}

/// Every method, in the order of tables and plots.
pub const METHODS: [Method; 8] = [
    Method::FTest,
    Method::Band,
    Method::Granger,
    Method::GrangerWald,
    Method::GrangerJoint,
    Method::PartialCorrelation,
    Method::Decussation,
    Method::DecussationLoo,
];

impl Method {
    /// The report key: `f_test`, `band`, `granger`, `granger_wald`, ….
    pub fn key(self) -> &'static str {
        match self {
            Self::FTest => "f_test",
            Self::Band => "band",
            Self::Granger => "granger",
            Self::GrangerWald => "granger_wald",
            Self::GrangerJoint => "granger_joint",
            Self::PartialCorrelation => "partial_correlation",
            Self::Decussation => "decussation",
            Self::DecussationLoo => "decussation_loo",
        }
    }

    /// The name tables and plots show (as `mpm run`'s summary names them).
    pub fn label(self) -> &'static str {
        match self {
            Self::FTest => "F-test",
            Self::Band => "band rule",
            Self::Granger => "Granger+paper",
            Self::GrangerWald => "Granger+Wald",
            Self::GrangerJoint => "Granger+joint",
            Self::PartialCorrelation => "partial corr.",
            Self::Decussation => "decussation",
            Self::DecussationLoo => "decussation LOO",
        }
    }

    /// The method with report key `key`.
    pub fn from_key(key: &str) -> Option<Self> {
        METHODS.into_iter().find(|m| m.key() == key)
    }

    fn index(self) -> usize {
        METHODS
            .iter()
            .position(|&m| m == self)
            .expect("METHODS lists every method")
    }
}

/// What one method's answer in one run counts as.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Outcome {
    /// Some output the method flags has a mismatched channel (never on a healthy
    /// plant: there, every flag is a false alarm and shows in `false_channel`).
    pub detected: bool,
    /// The located set equals the truth (on a healthy plant: nothing located).
    pub exact: bool,
    /// Some located channel is not in the truth.
    pub false_channel: bool,
    /// Some output's verdict is `ambiguous`.
    pub ambiguous: bool,
}

/// The one comparison of a method's answer with the truth. `located`: the
/// channels it locates; `flagged`: the outputs it calls mismatched (the outputs of
/// `located` count whether listed or not; the Granger rules also flag an output
/// whose input they cannot locate); `ambiguous`: some verdict of it is
/// ambiguous; `truth`: the mismatched channels.
pub fn compare(
    located: &[Channel],
    flagged: &[usize],
    ambiguous: bool,
    truth: &[Channel],
) -> Outcome {
    let in_truth = |c: &Channel| truth.contains(c);
    let truth_output = |o: usize| truth.iter().any(|t| t.output == o);
    let detected =
        flagged.iter().any(|&o| truth_output(o)) || located.iter().any(|c| truth_output(c.output));
    let false_channel = located.iter().any(|c| !in_truth(c));
    let exact = !false_channel && truth.iter().all(|t| located.contains(t));
    Outcome {
        detected,
        exact,
        false_channel,
        ambiguous,
    }
}

/// Each method's outcome on `report` against `truth`, in [`METHODS`] order;
/// `None` where the method did not run on this window.
pub fn outcomes(report: &Report, truth: &[Channel]) -> [Option<Outcome>; METHODS.len()] {
    let ambiguous = |verdicts: &[causality::OutputVerdict]| {
        verdicts
            .iter()
            .any(|v| v.verdict == causality::Verdict::Ambiguous)
    };
    let v = &report.verdicts;
    let l = &report.located;
    let mismatched = &report.mismatched_outputs;
    METHODS.map(|method| match method {
        Method::FTest => {
            let located: Vec<Channel> = v
                .f_test
                .iter()
                .flat_map(|o| o.inputs.iter().map(|&j| Channel::new(o.output, j)))
                .collect();
            Some(compare(&located, mismatched, ambiguous(&v.f_test), truth))
        }
        Method::Band => {
            let located: Vec<Channel> = report
                .granger
                .iter()
                .filter(|p| p.band_causal)
                .map(|p| Channel::new(p.output, p.input))
                .collect();
            Some(compare(&located, &[], false, truth))
        }
        Method::Granger => l
            .granger
            .as_ref()
            .zip(v.granger.as_ref())
            .map(|(c, v)| compare(c, mismatched, ambiguous(v), truth)),
        Method::GrangerWald => l
            .granger_wald
            .as_ref()
            .zip(v.granger_wald.as_ref())
            .map(|(c, v)| compare(c, mismatched, ambiguous(v), truth)),
        Method::GrangerJoint => l
            .granger_joint
            .as_ref()
            .zip(v.granger_joint.as_ref())
            .map(|(c, v)| compare(c, &[], ambiguous(v), truth)),
        Method::PartialCorrelation => l
            .partial_correlation
            .as_ref()
            .zip(v.partial_correlation.as_ref())
            .map(|(c, v)| compare(c, &[], ambiguous(v), truth)),
        Method::Decussation => l
            .decussation
            .as_ref()
            .zip(v.decussation.as_ref())
            .map(|(c, v)| {
                let rows = report
                    .decussation
                    .as_ref()
                    .map_or(&[][..], |d| &d.abnormal_rows[..]);
                compare(c, rows, ambiguous(v), truth)
            }),
        Method::DecussationLoo => l
            .decussation_loo
            .as_ref()
            .zip(v.decussation_loo.as_ref())
            .map(|(c, v)| compare(c, &[], ambiguous(v), truth)),
    })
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
}

impl Counts {
    /// Adds one run's outcome.
    pub fn add(&mut self, outcome: Outcome) {
        self.runs += 1;
        self.detected += u64::from(outcome.detected);
        self.exact += u64::from(outcome.exact);
        self.false_channel += u64::from(outcome.false_channel);
        self.ambiguous += u64::from(outcome.ambiguous);
    }

    /// Adds another set of counts (a shard, a thread's share).
    pub fn merge(&mut self, other: &Counts) {
        self.runs += other.runs;
        self.detected += other.detected;
        self.exact += other.exact;
        self.false_channel += other.false_channel;
        self.ambiguous += other.ambiguous;
    }
}

/// A scenario at magnitude `magnitude` ([module docs](self)): every changed factor
/// of every mismatch replaced. Errors when `magnitude` is not a finite positive
/// number or a mismatch adds dead time to a channel without any (nothing to
/// scale).
pub fn at_magnitude(scenario: &Scenario, magnitude: f64) -> Result<Scenario, ScenarioError> {
    if !(magnitude.is_finite() && magnitude > 0.0) {
        return Err(ScenarioError::Sweep {
            key: "magnitudes".to_owned(),
            message: format!("{magnitude}: expected a finite multiplier above 0"),
        });
    }
    let mut scaled = scenario.clone();
    for m in &mut scaled.mismatches {
        if (m.gain - 1.0).abs() > NEUTRAL {
            m.gain = magnitude;
        }
        if (m.time_constant - 1.0).abs() > NEUTRAL {
            m.time_constant = magnitude;
        }
        if m.dead_time.abs() > NEUTRAL {
            let nominal = scenario.model.matrix.channel(m.channel).dead_time;
            if nominal <= NEUTRAL {
                return Err(ScenarioError::Sweep {
                    key: "scenario".to_owned(),
                    message: format!(
                        "{}: the mismatch of {} adds dead time to a channel without any, so \
                         a magnitude (plant dead time = magnitude × model dead time) cannot \
                         scale it",
                        scenario.name, m.channel
                    ),
                });
            }
            m.dead_time = (magnitude - 1.0) * nominal;
        }
    }
    Ok(scaled)
}

/// The channels a scenario's plant really changes, sorted: its mismatches with a
/// factor other than neutral (so none at magnitude 1).
pub fn effective_truth(scenario: &Scenario) -> Vec<Channel> {
    let mut truth: Vec<Channel> = scenario
        .mismatches
        .iter()
        .filter(|m| {
            (m.gain - 1.0).abs() > NEUTRAL
                || (m.time_constant - 1.0).abs() > NEUTRAL
                || m.dead_time.abs() > NEUTRAL
        })
        .map(|m| m.channel)
        .collect();
    truth.sort();
    truth.dedup();
    truth
}

/// Whether the scenario has a mismatch a magnitude can scale.
pub fn has_mismatch(scenario: &Scenario) -> bool {
    !effective_truth(scenario).is_empty()
}

/// The data seed of run `run`: `seed + 2 run` (its baseline takes the next one).
pub fn run_seed(seed: u64, run: usize) -> u64 {
    seed.wrapping_add(2 * run as u64)
}

/// What a sweep runs: scenarios, magnitudes, lengths, runs, seed.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The scenarios, each swept on its own.
    pub scenarios: Vec<Scenario>,
    /// Magnitudes (for scenarios with a mismatch).
    pub magnitudes: Vec<f64>,
    /// Analysed samples per run, ascending.
    pub samples: Vec<usize>,
    /// Runs per cell.
    pub runs: usize,
    /// First seed.
    pub seed: u64,
}

/// One cell of a sweep: a scenario (its index in the plan), a magnitude and a
/// length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// Index into [`Plan::scenarios`].
    pub scenario: usize,
    /// The magnitude.
    pub magnitude: f64,
    /// Analysed samples.
    pub samples: usize,
}

impl Plan {
    /// Checks and normalizes the plan: at least one scenario, magnitude and length;
    /// magnitudes finite and positive, lengths long enough for every scenario's
    /// diagnosis; both sorted and without repeats; at least one run.
    pub fn new(
        scenarios: Vec<Scenario>,
        magnitudes: &[f64],
        samples: &[usize],
        runs: usize,
        seed: u64,
    ) -> Result<Self, ScenarioError> {
        let invalid = |key: &str, message: String| ScenarioError::Sweep {
            key: key.to_owned(),
            message,
        };
        if scenarios.is_empty() {
            return Err(invalid("scenario", "no scenario to sweep".to_owned()));
        }
        if magnitudes.is_empty() {
            return Err(invalid("magnitudes", "no magnitude given".to_owned()));
        }
        if samples.is_empty() {
            return Err(invalid("samples", "no length given".to_owned()));
        }
        if runs == 0 {
            return Err(invalid("runs", "0: expected at least 1 run".to_owned()));
        }
        let mut magnitudes = magnitudes.to_vec();
        for &m in &magnitudes {
            if !(m.is_finite() && m > 0.0) {
                return Err(invalid(
                    "magnitudes",
                    format!("{m}: expected a finite multiplier above 0"),
                ));
            }
        }
        magnitudes.sort_by(f64::total_cmp);
        magnitudes.dedup_by(|a, b| (*a - *b).abs() <= NEUTRAL);
        let mut samples = samples.to_vec();
        samples.sort_unstable();
        samples.dedup();
        let longest = samples[samples.len() - 1];
        for scenario in &scenarios {
            let mut s = scenario.clone();
            for &n in &samples {
                s.simulation.samples = n;
                if n == 0 || s.total_samples() > crate::MAX_SIMULATED_SAMPLES {
                    return Err(invalid(
                        "samples",
                        format!(
                            "{n}: expected 1 to {} (with {} burn-in samples)",
                            crate::MAX_SIMULATED_SAMPLES - s.simulation.burn_in,
                            s.simulation.burn_in
                        ),
                    ));
                }
                s.check_length()
                    .map_err(|message| invalid("samples", format!("{}: {message}", s.name)))?;
            }
            for &m in &magnitudes {
                at_magnitude(scenario, m)?;
            }
        }
        let mut scenarios = scenarios;
        for s in &mut scenarios {
            s.simulation.samples = longest;
            s.simulation.skip = None;
        }
        Ok(Self {
            scenarios,
            magnitudes,
            samples,
            runs,
            seed,
        })
    }

    /// The magnitudes of scenario `index`: the plan's, or only 1 when it has no
    /// mismatch to scale.
    pub fn magnitudes_of(&self, index: usize) -> &[f64] {
        if has_mismatch(&self.scenarios[index]) {
            &self.magnitudes
        } else {
            &[1.0]
        }
    }

    /// Every cell, scenario by scenario, magnitude by magnitude, length by length.
    pub fn cells(&self) -> Vec<Cell> {
        (0..self.scenarios.len())
            .flat_map(|scenario| {
                self.magnitudes_of(scenario).iter().flat_map(move |&m| {
                    self.samples.iter().map(move |&n| Cell {
                        scenario,
                        magnitude: m,
                        samples: n,
                    })
                })
            })
            .collect()
    }
}

/// One run of one cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RunResult {
    /// Diagnosed: every method's outcome (`None`: the method did not run).
    Diagnosed([Option<Outcome>; METHODS.len()]),
    /// The closed loop diverged at this magnitude: nothing to diagnose.
    Diverged,
}

/// The window a run of `samples` analysed samples diagnoses, cut from a longer
/// run: from [`Scenario::window_start`] to `burn_in + samples` (shorter than
/// `samples` when a mismatch onset comes after the burn-in, as in `mpm run`).
fn prefix_window(scenario: &Scenario, run: &ClosedLoopData, samples: usize) -> Window {
    let start = scenario.window_start();
    let end = (scenario.simulation.burn_in + samples).min(run.len());
    let cut = |series: &[Vec<f64>]| -> Vec<Vec<f64>> {
        series
            .iter()
            .map(|s| s[start.min(end)..end].to_vec())
            .collect()
    };
    Window {
        inputs: cut(&run.inputs),
        disturbance: cut(&run.disturbance),
        segments: causality::Segments::whole(end.saturating_sub(start)),
    }
}

/// Run `run` of scenario `index` at every magnitude and length of the plan: one
/// baseline and one data simulation per magnitude at the longest length, each
/// length diagnosed on its prefix. Results in [`Plan::cells`] order for this
/// scenario.
pub fn simulate_run(
    plan: &Plan,
    index: usize,
    run: usize,
) -> Result<Vec<RunResult>, ScenarioError> {
    let mut scenario = plan.scenarios[index].clone();
    let seed = run_seed(plan.seed, run);
    scenario.simulation.seed = seed;
    let context =
        |magnitude: f64, samples: Option<usize>, source: ScenarioError| ScenarioError::SweepRun {
            scenario: scenario.name.clone(),
            run,
            seed,
            magnitude,
            samples,
            source: Box::new(source),
        };
    let baseline = scenario
        .simulate_baseline()
        .map_err(|e| context(1.0, None, e))?;
    let mut results = Vec::new();
    for &magnitude in plan.magnitudes_of(index) {
        let scaled = at_magnitude(&scenario, magnitude)?;
        let truth = effective_truth(&scaled);
        let data = match scaled.simulate_data() {
            Ok(data) => data,
            Err(ScenarioError::Diverged { .. }) => {
                results.extend(plan.samples.iter().map(|_| RunResult::Diverged));
                continue;
            }
            Err(other) => return Err(context(magnitude, None, other)),
        };
        for &n in &plan.samples {
            let report = diagnose(
                &scaled.model,
                &prefix_window(&scaled, &data, n),
                Some(&prefix_window(&scaled, &baseline, n)),
            )
            .map_err(|e| context(magnitude, Some(n), e))?;
            results.push(RunResult::Diagnosed(outcomes(&report, &truth)));
        }
    }
    Ok(results)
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
    fn empty(plan: &Plan, cell: &Cell) -> Self {
        Self {
            scenario: plan.scenarios[cell.scenario].name.clone(),
            magnitude: cell.magnitude,
            samples: cell.samples,
            finished: 0,
            diverged: 0,
            methods: vec![Counts::default(); METHODS.len()],
        }
    }

    fn add(&mut self, result: &RunResult) {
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

/// How a running sweep is watched and stopped.
pub struct Control<'a> {
    /// Set to stop: runs not started yet are skipped, the result is partial.
    pub cancel: &'a AtomicBool,
    /// Called once per finished run of a scenario (all its cells).
    pub progress: &'a (dyn Fn() + Sync),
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

/// Runs `runs` (a sub-range of `0..plan.runs`, a shard) of every scenario of the
/// plan, in parallel over runs on the current rayon pool.
pub fn sweep(
    plan: &Plan,
    runs: Range<usize>,
    control: &Control<'_>,
) -> Result<Tally, ScenarioError> {
    let cells = plan.cells();
    let mut tally: Vec<CellCounts> = cells.iter().map(|c| CellCounts::empty(plan, c)).collect();
    let jobs: Vec<(usize, usize)> = (0..plan.scenarios.len())
        .flat_map(|s| runs.clone().map(move |r| (s, r)))
        .collect();
    let results: Vec<Option<(usize, Vec<RunResult>)>> = jobs
        .par_iter()
        .map(|&(s, r)| {
            if control.cancel.load(Ordering::Relaxed) {
                return Ok(None);
            }
            let result = simulate_run(plan, s, r)?;
            (control.progress)();
            Ok(Some((s, result)))
        })
        .collect::<Result<_, ScenarioError>>()?;
    let mut partial = false;
    let mut finished = 0;
    for item in &results {
        let Some((s, run)) = item else {
            partial = true;
            continue;
        };
        finished += 1;
        let first = cells
            .iter()
            .position(|c| c.scenario == *s)
            .expect("every scenario has cells");
        for (k, result) in run.iter().enumerate() {
            tally[first + k].add(result);
        }
    }
    Ok(Tally {
        cells: tally,
        finished_runs: finished,
        partial,
    })
}

/// One row of `rates.json` / `rates.csv`: a method in a cell, each rate with its
/// Wilson 95 % bounds (`null` when the method ran on no run of the cell).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RateRow {
    /// Method key ([`Method::key`]).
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
}

/// A rate `k/n` with its Wilson 95 % bounds; `None`s without runs.
pub fn rate(successes: u64, runs: u64) -> [Option<f64>; 3] {
    match wilson(successes, runs, Z_95) {
        Some((lo, hi)) => [Some(successes as f64 / runs as f64), Some(lo), Some(hi)],
        None => [None; 3],
    }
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
                }
            })
        })
        .collect()
}

/// The four rates of a row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rate {
    /// [`Outcome::detected`].
    Detected,
    /// [`Outcome::exact`].
    Exact,
    /// [`Outcome::false_channel`].
    FalseChannel,
    /// [`Outcome::ambiguous`].
    Ambiguous,
}

/// Every rate, in the order of tables.
pub const RATES: [Rate; 4] = [
    Rate::Detected,
    Rate::Exact,
    Rate::FalseChannel,
    Rate::Ambiguous,
];

impl Rate {
    /// The row key: `detected`, `exact`, `false_channel`, `ambiguous`.
    pub fn key(self) -> &'static str {
        match self {
            Self::Detected => "detected",
            Self::Exact => "exact",
            Self::FalseChannel => "false_channel",
            Self::Ambiguous => "ambiguous",
        }
    }

    /// What the rate is, for titles and table headers.
    pub fn label(self) -> &'static str {
        match self {
            Self::Detected => "detected (a mismatched output flagged)",
            Self::Exact => "exact (located set = truth)",
            Self::FalseChannel => "false channel (a healthy channel located)",
            Self::Ambiguous => "ambiguous (some verdict ambiguous)",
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
        }
    }
}

/// The runs of shard `k` of `n` (1-based `k`): the `k`-th of `n` nearly equal
/// consecutive blocks of `0..runs`.
pub fn shard_runs(runs: usize, k: usize, n: usize) -> Range<usize> {
    let start = runs * (k - 1) / n;
    let end = runs * k / n;
    start..end
}

/// A built-in sweep family: a built-in scenario and its magnitudes.
#[derive(Debug, Clone, Copy)]
pub struct Family {
    /// The family's name, as `mpm sweep --scenario` takes it.
    pub name: &'static str,
    /// The built-in scenario swept.
    pub scenario: &'static str,
    /// What the family shows.
    pub description: &'static str,
}

/// The built-in families: the ones `cargo xtask reproduce-figures` writes into
/// `docs/evaluation.md`.
pub const FAMILIES: [Family; 4] = [
    Family {
        name: "g21-gain",
        scenario: "wood-berry-g21-gain",
        description: "Wood-Berry, G21 gain × magnitude (the paper's §4.1.2 case)",
    },
    Family {
        name: "two-mismatch",
        scenario: "wood-berry-g12-gain-g21-tau",
        description: "Wood-Berry, G12 gain × magnitude and G21 τ × magnitude (§4.1.3)",
    },
    Family {
        name: "noise-change",
        scenario: "wood-berry-noise-change",
        description: "Wood-Berry, model right, y2's disturbance changed: false alarms only",
    },
    Family {
        name: "g11-tau",
        scenario: "wood-berry-g11-tau",
        description: "Wood-Berry, G11 τ × magnitude: the paper's band misses it, its \
                      coefficient rule blames G12, the Wald rule locates it",
    },
];

/// The family named `name` (family name or its scenario's name).
pub fn family(name: &str) -> Option<&'static Family> {
    FAMILIES
        .iter()
        .find(|f| f.name == name || f.scenario == name)
}

#[cfg(test)]
mod tests;
