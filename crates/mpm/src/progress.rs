//! Progress on stderr (hidden when stderr is not a terminal) and the parallel
//! execution of several scenario runs.

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use scenarios::{ClosedLoopData, RunOutcome, Scenario};

/// A progress bar over simulation and diagnosis steps.
pub struct Progress {
    bar: ProgressBar,
}

impl Progress {
    pub fn new(steps: u64) -> Self {
        let bar = ProgressBar::with_draw_target(Some(steps), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template("{spinner} {wide_msg} {pos}/{len}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        Self { bar }
    }

    fn step(&self, message: String) {
        self.bar.set_message(message);
        self.bar.inc(1);
    }

    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// Runs every scenario: all data and baseline simulations in parallel on the
/// rayon pool (as many threads as cores), then the diagnoses. Results come back in
/// the order given.
pub fn run_all(scenarios: &[Scenario], progress: &Progress) -> Result<Vec<RunOutcome>> {
    let jobs: Vec<(&Scenario, bool)> = scenarios
        .iter()
        .flat_map(|s| [(s, false), (s, true)])
        .collect();
    let runs: Vec<Result<ClosedLoopData>> = jobs
        .par_iter()
        .map(|&(scenario, baseline)| {
            let run = if baseline {
                scenario.simulate_baseline()
            } else {
                scenario.simulate_data()
            };
            let what = if baseline { " baseline" } else { "" };
            progress.step(format!("simulated {}{what}", scenario.name));
            run.with_context(|| format!("scenario {}", scenario.name))
        })
        .collect();
    // Pairs (data, baseline) in scenario order.
    let mut runs = runs.into_iter();
    let mut pairs = Vec::with_capacity(scenarios.len());
    while let (Some(data), Some(baseline)) = (runs.next(), runs.next()) {
        pairs.push((data?, baseline?));
    }
    scenarios
        .par_iter()
        .zip(pairs)
        .map(|(scenario, (data, baseline))| {
            let report = scenario
                .diagnose_runs(&data, &baseline)
                .with_context(|| format!("scenario {}", scenario.name))?;
            progress.step(format!("diagnosed {}", scenario.name));
            Ok(RunOutcome {
                data,
                baseline,
                report,
            })
        })
        .collect()
}
