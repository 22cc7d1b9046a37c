//! What a sweep runs: the plan, its cells, run seeds and shards.

use std::ops::Range;

use super::magnitude::{NEUTRAL, at_magnitude, has_mismatch};
use crate::error::ScenarioError;
use crate::format::Scenario;

/// Default magnitudes of `mpm sweep`.
pub const DEFAULT_MAGNITUDES: [f64; 6] = [1.0, 1.1, 1.2, 1.3, 1.5, 2.0];

/// Default data lengths of `mpm sweep` (analysed samples after the burn-in).
pub const DEFAULT_SAMPLES: [usize; 3] = [1000, 2000, 5000];

/// Default runs per cell.
pub const DEFAULT_RUNS: usize = 100;

/// The first seed of a sweep (`mpm sweep --seed`).
pub const DEFAULT_SEED: u64 = 1;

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

/// Shard `index` of `count` (1-based `index`, `1 ≤ index ≤ count`): the
/// `index`-th of `count` nearly equal consecutive blocks of a sweep's runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    index: usize,
    count: usize,
}

/// The two numbers of `--shard K/N`, by name, before they are checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShardOf {
    /// The 1-based index `K`.
    pub index: usize,
    /// How many shards, `N`.
    pub count: usize,
}

impl Shard {
    /// Shard `index` of `count`; `None` unless `1 ≤ index ≤ count`.
    pub fn new(ShardOf { index, count }: ShardOf) -> Option<Self> {
        (1..=count)
            .contains(&index)
            .then_some(Self { index, count })
    }

    /// The 1-based index.
    pub fn index(self) -> usize {
        self.index
    }

    /// How many shards there are.
    pub fn count(self) -> usize {
        self.count
    }

    /// This shard's runs of `0..runs`.
    pub fn runs(self, runs: usize) -> Range<usize> {
        let start = runs * (self.index - 1) / self.count;
        let end = runs * self.index / self.count;
        start..end
    }
}
