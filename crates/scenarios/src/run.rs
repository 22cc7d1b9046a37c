//! Running a scenario: data and baseline simulations, then the diagnosis.

use crate::error::ScenarioError;
use crate::format::Scenario;
use crate::report::{Report, diagnose, estimate_located};
use crate::simulation::{ClosedLoopData, ControllerReport, Sample, healthy, scenario_plant};
use crate::window::Window;

/// Everything one `mpm run` of a scenario produces.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// The closed loop on the (mismatched) plant, seed `seed`.
    pub data: ClosedLoopData,
    /// The closed loop on the healthy plant, seed `seed + 1` ("data base benchmark").
    pub baseline: ClosedLoopData,
    /// The diagnosis of `data` against `baseline`.
    pub report: Report,
}

impl Scenario {
    /// Simulates the closed loop on this scenario's plant with its seed: each
    /// mismatch from its onset, the plant noise (`[plant_noise]`, else `[noise]`).
    pub fn simulate_data(&self) -> Result<ClosedLoopData, ScenarioError> {
        scenario_plant(self)?.in_memory(self, self.simulation.seed)
    }

    /// [`Scenario::simulate_data`] streamed: each sample goes to `sink` as it is
    /// computed, nothing per sample is kept (see [`crate::simulate_each`]).
    pub fn simulate_data_each<E: From<ScenarioError>>(
        &self,
        sink: impl FnMut(&Sample<'_>) -> Result<(), E>,
    ) -> Result<ControllerReport, E> {
        scenario_plant(self)?.stream(self, self.simulation.seed, sink)
    }

    /// Simulates the baseline: the healthy plant (the model itself) with the
    /// model's `[noise]` and `seed + 1`; set-points, dither and loads as in the data.
    pub fn simulate_baseline(&self) -> Result<ClosedLoopData, ScenarioError> {
        healthy(self).in_memory(self, self.simulation.seed.wrapping_add(1))
    }

    /// [`Scenario::simulate_baseline`] streamed into `sink`.
    pub fn simulate_baseline_each<E: From<ScenarioError>>(
        &self,
        sink: impl FnMut(&Sample<'_>) -> Result<(), E>,
    ) -> Result<ControllerReport, E> {
        healthy(self).stream(self, self.simulation.seed.wrapping_add(1), sink)
    }

    /// The analysis window of a run of this scenario: from
    /// [`Scenario::window_start`] (the burn-in, the latest mismatch onset, or
    /// `simulation.skip`) to the end.
    pub fn window(&self, run: &ClosedLoopData) -> Window {
        Window::from_record(&run.inputs, &run.disturbance, self.window_start())
    }

    /// What a report says about the window choice, when there is one to explain.
    pub fn window_notes(&self) -> Vec<String> {
        let ts = self.model.matrix.sample_time();
        let Some((_, onset)) = self.latest_onset() else {
            return Vec::new();
        };
        let start = self.window_start();
        let length = self.total_samples().saturating_sub(start);
        let when = format!(
            "the plant changes at t = {} (sample {onset})",
            onset as f64 * ts
        );
        vec![match self.simulation.skip {
            Some(skip) => format!(
                "{when}; --skip {skip} was given, so the diagnosed window is samples \
                 {skip} to {} ({length} samples) whatever the onset",
                self.total_samples()
            ),
            None => format!(
                "{when}: the diagnosed window starts there, samples {start} to {} \
                 ({length} samples); give --skip to choose another",
                self.total_samples()
            ),
        }]
    }

    /// Diagnoses `data` against `baseline`, both runs of this scenario, and fills
    /// in the truth and the controller counters of `data`.
    pub fn diagnose_runs(
        &self,
        data: &ClosedLoopData,
        baseline: &ClosedLoopData,
    ) -> Result<Report, ScenarioError> {
        let window = self.window(data);
        let mut report = diagnose(&self.model, &window, Some(&self.window(baseline)))?;
        report.estimates = estimate_located(
            &self.model,
            &window,
            &report,
            &self.model.analysis.estimates,
        );
        report.scenario = self.name.clone();
        report.notes.extend(self.window_notes());
        report.truth = Some(self.truth());
        report.controller = Some(data.controller);
        report.settings.skip = Some(self.simulation.burn_in);
        report.settings.baseline_skip = Some(self.simulation.burn_in);
        Ok(report)
    }

    /// Simulates data and baseline and diagnoses them.
    pub fn run(&self) -> Result<RunOutcome, ScenarioError> {
        let data = self.simulate_data()?;
        let baseline = self.simulate_baseline()?;
        let report = self.diagnose_runs(&data, &baseline)?;
        Ok(RunOutcome {
            data,
            baseline,
            report,
        })
    }
}
