//! The paper's three Wood-Berry cases as run here: what `reproduce.rs` draws and
//! `tables.rs` tabulates (both read them; neither reads the other's items).

use anyhow::{Context, Result, anyhow};
use causality::GrangerPair;
use figures::Names;
use scenarios::{Report, RunOutcome, Scenario};
use signal::Channel;

/// Analysed samples of `--quick` (the burn-in stays): enough for ARX(20, full),
/// small enough for the test suite.
pub const QUICK_SAMPLES: usize = 1000;

/// One paper case as run here.
pub struct Case {
    /// The scenario (samples shortened with `--quick`).
    pub scenario: Scenario,
    /// Its run: data, baseline, report.
    pub outcome: RunOutcome,
    /// How the figure titles name the case.
    pub label: &'static str,
}

impl Case {
    pub fn report(&self) -> &Report {
        &self.outcome.report
    }

    pub fn names(&self) -> Names<'_> {
        Names {
            inputs: &self.scenario.model.input_names,
            outputs: &self.scenario.model.output_names,
        }
    }

    /// The Granger pair of `channel`.
    pub fn pair(&self, channel: Channel) -> Result<&GrangerPair> {
        self.report()
            .granger
            .iter()
            .find(|p| p.output == channel.output && p.input == channel.input)
            .ok_or_else(|| anyhow!("{}: no pair {channel}", self.scenario.name))
    }

    /// The assistant reference of `output`: the one the diagnosis used when the
    /// output had a causal pair, else the configured noise model's AR expansion
    /// (the same reference `scenarios::diagnose` builds).
    pub fn reference(&self, output: usize) -> Vec<f64> {
        let test_order = self.scenario.model.analysis.granger.test_order;
        self.report()
            .assistant
            .iter()
            .find(|a| a.output == output)
            .map(|a| a.reference.clone())
            .unwrap_or_else(|| self.scenario.noise.filters()[output].ar_expansion(test_order))
    }
}

/// The paper's cases with the figure titles' names for them.
const CASES: [(&str, &str); 3] = [
    ("wood-berry-healthy", "healthy plant (§4.1.1)"),
    ("wood-berry-g21-gain", "G21 gain 50 % high (§4.1.2)"),
    (
        "wood-berry-g12-gain-g21-tau",
        "G12 gain 50 % high, G21 τ doubled (§4.1.3)",
    ),
];

/// Runs the three cases, one thread each.
pub fn run_cases(quick: bool) -> Result<Vec<Case>> {
    let scenarios = CASES
        .iter()
        .map(|(name, _)| {
            let mut scenario = scenarios::builtin(name)?;
            // The convergence figures draw every order's coefficients.
            scenario.model.analysis.granger.coefficients = true;
            if quick {
                scenario.simulation.samples = QUICK_SAMPLES;
            }
            Ok(scenario)
        })
        .collect::<Result<Vec<_>>>()?;
    let outcomes = std::thread::scope(|scope| {
        let handles: Vec<_> = scenarios
            .iter()
            .map(|s| scope.spawn(move || s.run()))
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .map_err(|_| anyhow!("a simulation thread panicked"))
            })
            .collect::<Result<Vec<_>>>()
    })?;
    scenarios
        .into_iter()
        .zip(outcomes)
        .zip(CASES)
        .map(|((scenario, outcome), (_, label))| {
            let outcome = outcome.with_context(|| scenario.name.clone())?;
            Ok(Case {
                scenario,
                outcome,
                label,
            })
        })
        .collect()
}
