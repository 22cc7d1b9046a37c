//! Progress on stderr (hidden when stderr is not a terminal) and the parallel
//! execution of several scenario runs.

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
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

/// Runs every scenario: its data and baseline simulations on their own threads,
/// then its diagnosis. Results come back in the order given.
pub fn run_all(scenarios: &[Scenario], progress: &Progress) -> Result<Vec<RunOutcome>> {
    let simulations: Vec<(Result<ClosedLoopData>, Result<ClosedLoopData>)> =
        std::thread::scope(|scope| {
            let handles: Vec<_> = scenarios
                .iter()
                .map(|scenario| {
                    let data = scope.spawn(move || {
                        let run = scenario.simulate_data();
                        progress.step(format!("simulated {}", scenario.name));
                        run
                    });
                    let baseline = scope.spawn(move || {
                        let run = scenario.simulate_baseline();
                        progress.step(format!("simulated {} baseline", scenario.name));
                        run
                    });
                    (data, baseline)
                })
                .collect();
            handles
                .into_iter()
                .map(|(data, baseline)| (join(data), join(baseline)))
                .collect()
        });
    std::thread::scope(|scope| {
        let handles: Vec<_> = scenarios
            .iter()
            .zip(simulations)
            .map(|(scenario, (data, baseline))| {
                scope.spawn(move || -> Result<RunOutcome> {
                    let context = || format!("scenario {}", scenario.name);
                    let data = data.with_context(context)?;
                    let baseline = baseline.with_context(context)?;
                    let report = scenario
                        .diagnose_runs(&data, &baseline)
                        .with_context(context)?;
                    progress.step(format!("diagnosed {}", scenario.name));
                    Ok(RunOutcome {
                        data,
                        baseline,
                        report,
                    })
                })
            })
            .collect();
        handles.into_iter().map(join_result).collect()
    })
}

fn join<T>(
    handle: std::thread::ScopedJoinHandle<'_, Result<T, scenarios::ScenarioError>>,
) -> Result<T> {
    match handle.join() {
        Ok(result) => result.map_err(Into::into),
        Err(_) => Err(anyhow::anyhow!(
            "internal error: a simulation thread panicked"
        )),
    }
}

fn join_result<T>(handle: std::thread::ScopedJoinHandle<'_, Result<T>>) -> Result<T> {
    match handle.join() {
        Ok(result) => result,
        Err(_) => Err(anyhow::anyhow!(
            "internal error: a diagnosis thread panicked"
        )),
    }
}
