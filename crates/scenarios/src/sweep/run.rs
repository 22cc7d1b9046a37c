//! One run of a scenario at every magnitude and length, and the parallel sweep.

use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use super::compare::outcomes;
use super::counts::{CellCounts, RunResult, Tally};
use super::magnitude::{at_magnitude, effective_truth};
use super::plan::{Plan, run_seed};
use crate::error::ScenarioError;
use crate::format::Scenario;
use crate::report::diagnose;
use crate::simulation::ClosedLoopData;
use crate::window::Window;

/// The window a run of `samples` analysed samples diagnoses, cut from a longer
/// run: from [`Scenario::window_start`] to `burn_in + samples` (shorter than
/// `samples` when a mismatch onset comes after the burn-in, as in `mpm run`).
pub(super) fn prefix_window(scenario: &Scenario, run: &ClosedLoopData, samples: usize) -> Window {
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

/// Which run of which of a plan's scenarios: indices into [`Plan::scenarios`]
/// and `0..runs`, by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunOf {
    /// Index of the scenario in the plan.
    pub scenario: usize,
    /// The run (its seeds are [`run_seed`] of it).
    pub run: usize,
}

/// Run `run` of scenario `index` at every magnitude and length of the plan: one
/// baseline and one data simulation per magnitude at the longest length, each
/// length diagnosed on its prefix. Results in [`Plan::cells`] order for this
/// scenario.
pub fn simulate_run(
    plan: &Plan,
    RunOf {
        scenario: index,
        run,
    }: RunOf,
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

/// How a running sweep is watched and stopped.
pub struct Control<'a> {
    /// Set to stop: runs not started yet are skipped, the result is partial.
    pub cancel: &'a AtomicBool,
    /// Called once per finished run of a scenario (all its cells).
    pub progress: &'a (dyn Fn() + Sync),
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
            let result = simulate_run(
                plan,
                RunOf {
                    scenario: s,
                    run: r,
                },
            )?;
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
