//! The plant of a closed-loop run: fixed from sample 0, or switching channels at
//! the mismatch onsets.

use plant::{Channel, DiscreteModel, DiscretePlant, Mismatch};

use crate::error::ScenarioError;
use crate::format::{Scenario, sample_at};

/// The plant of a run: fixed from sample 0, or switching channels at the
/// mismatch onsets.
pub(super) enum Process {
    Fixed(DiscretePlant),
    Switching(SwitchingPlant),
}

impl Process {
    pub(super) fn output(&self, y: &mut [f64]) -> Result<(), ScenarioError> {
        match self {
            Process::Fixed(plant) => plant.output(y)?,
            Process::Switching(plant) => plant.output(y),
        }
        Ok(())
    }

    /// Applies `u(k)`.
    pub(super) fn advance(&mut self, k: usize, u: &[f64]) {
        match self {
            Process::Fixed(plant) => plant.advance(u),
            Process::Switching(plant) => plant.advance(k, u),
        }
    }
}

/// A plant whose channels change at given samples: the ZOH recursion of
/// `plant::DiscretePlant` (same arithmetic, same bits), with each channel's state
/// carried over when its parameters change (a fault changes the process, not its
/// current condition). The advance from `k` to `k + 1` uses the parameters of the
/// phase that has begun by `k`, so `y(k_at)` is still the old plant's output.
pub(super) struct SwitchingPlant {
    /// `(first sample, model)`, sorted; the first phase starts at 0.
    phases: Vec<(usize, DiscreteModel)>,
    phase: usize,
    states: Vec<f64>,
    /// The channels' internal states (second-order sections, a curve's ramp sum),
    /// channel after channel; a mismatch keeps each channel's kind, so the layout is
    /// the same in every phase.
    internal: Vec<f64>,
    internal_start: Vec<usize>,
    inputs: usize,
    /// The latest applied inputs, `u_j(k)` at `past[j * depth + k % depth]`:
    /// `depth` is the deepest lag any channel of any phase reads + 1 (the longest
    /// dead time + 2 for FOPDT channels), so `u_j(k − d − 1)` is still there when
    /// `u_j(k)` has been stored.
    past: Vec<f64>,
    depth: usize,
}

impl SwitchingPlant {
    pub(super) fn new(scenario: &Scenario) -> Result<Self, ScenarioError> {
        let ts = scenario.model.matrix.sample_time();
        let onset = |at: &Option<f64>| at.map_or(0, |t| sample_at(t, ts));
        let mut starts: Vec<usize> = scenario.mismatch_onsets.iter().map(onset).collect();
        starts.push(0);
        let base = scenario.plant_channels_applied()?;
        starts.sort_unstable();
        starts.dedup();
        let phases = starts
            .into_iter()
            .map(|start| {
                let changes: Vec<Mismatch> = scenario
                    .mismatches
                    .iter()
                    .zip(&scenario.mismatch_onsets)
                    .filter(|(_, at)| onset(at) <= start)
                    .map(|(m, _)| *m)
                    .collect();
                Ok((start, base.with_mismatch(&changes)?.discretize()))
            })
            .collect::<Result<Vec<_>, ScenarioError>>()?;
        let (ny, nu) = (
            scenario.model.matrix.outputs(),
            scenario.model.matrix.inputs(),
        );
        let depth = phases
            .iter()
            .flat_map(|(_, model)| {
                (0..ny).flat_map(move |i| {
                    (0..nu).map(move |j| model.channel(Channel::new(i, j)).deepest_lag())
                })
            })
            .max()
            .unwrap_or(0)
            .max(1)
            + 1;
        let mut internal_start = vec![0];
        for index in 0..ny * nu {
            let channel = phases[0].1.channel(Channel::new(index / nu, index % nu));
            internal_start.push(internal_start[index] + channel.internal_len());
        }
        Ok(Self {
            phases,
            phase: 0,
            states: vec![0.0; ny * nu],
            internal: vec![0.0; internal_start[ny * nu]],
            internal_start,
            inputs: nu,
            past: vec![0.0; nu * depth],
            depth,
        })
    }

    pub(super) fn output(&self, y: &mut [f64]) {
        for (i, yi) in y.iter_mut().enumerate() {
            *yi = self.states[i * self.inputs..(i + 1) * self.inputs]
                .iter()
                .sum();
        }
    }

    /// Applies `u(k)`.
    pub(super) fn advance(&mut self, k: usize, u: &[f64]) {
        let depth = self.depth;
        for (j, &value) in u.iter().enumerate() {
            self.past[j * depth + k % depth] = value;
        }
        while self
            .phases
            .get(self.phase + 1)
            .is_some_and(|&(start, _)| start <= k)
        {
            self.phase += 1;
        }
        let model = &self.phases[self.phase].1;
        let history = &self.past;
        let past = |j: usize, lag: usize| {
            if k >= lag {
                history[j * depth + (k - lag) % depth]
            } else {
                0.0
            }
        };
        for (index, state) in self.states.iter_mut().enumerate() {
            let (i, j) = (index / self.inputs, index % self.inputs);
            let channel = model.channel(Channel::new(i, j));
            let internal =
                &mut self.internal[self.internal_start[index]..self.internal_start[index + 1]];
            debug_assert_eq!(internal.len(), channel.internal_len());
            channel.advance(state, internal, |lag| past(j, lag));
        }
    }
}
