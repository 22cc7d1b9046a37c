//! Running a scenario: data and baseline simulations, then the diagnosis.

use crate::diagnose::{Report, Window, diagnose};
use crate::error::ScenarioError;
use crate::file::Scenario;
use crate::simulate::{ClosedLoopData, simulate};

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
    /// Simulates the closed loop on this scenario's plant with its seed.
    pub fn simulate_data(&self) -> Result<ClosedLoopData, ScenarioError> {
        simulate(self, &self.plant()?, self.simulation.seed)
    }

    /// Simulates the baseline: the healthy plant (the model itself) with `seed + 1`.
    pub fn simulate_baseline(&self) -> Result<ClosedLoopData, ScenarioError> {
        simulate(
            self,
            &self.model.matrix,
            self.simulation.seed.wrapping_add(1),
        )
    }

    /// The analysis window (after burn-in) of a run of this scenario.
    pub fn window(&self, run: &ClosedLoopData) -> Window {
        Window::from_record(&run.inputs, &run.disturbance, self.simulation.burn_in)
    }

    /// Diagnoses `data` against `baseline`, both runs of this scenario, and fills
    /// in the truth and the controller counters of `data`.
    pub fn diagnose_runs(
        &self,
        data: &ClosedLoopData,
        baseline: &ClosedLoopData,
    ) -> Result<Report, ScenarioError> {
        let mut report = diagnose(
            &self.model,
            &self.window(data),
            Some(&self.window(baseline)),
        )?;
        report.scenario = self.name.clone();
        report.truth = Some(self.truth());
        report.controller = Some(data.controller);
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
