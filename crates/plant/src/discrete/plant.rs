//! The simulation state of a discretized plant and its step.

use super::channel::DiscreteChannel;
use super::model::DiscreteModel;
use crate::error::PlantError;

/// The simulation state of a discretized plant: one output state per channel (its
/// contribution to `y`, plus the internal states of a second-order section or a
/// curve's ramp sum) and one delay line (ring buffer) per input, sized by the
/// deepest lag any channel reads (`d + 1`, or a curve's length).
///
/// Timing (SPEC §2.4): [`DiscretePlant::output`] is `y(k)` (noise-free);
/// [`DiscretePlant::step`] takes `u(k)`, advances every state to `k + 1` and writes
/// `y(k+1)`. Initial state zero and `u(k < 0) = 0`.
#[derive(Debug, Clone)]
pub struct DiscretePlant {
    model: DiscreteModel,
    /// `x_ij(k)`, each channel's contribution to `y_i(k)`, row-major like the channels.
    states: Vec<f64>,
    /// The channels' internal states, channel after channel.
    internal: Vec<f64>,
    /// Where each channel's internal states start in `internal` (one more entry at
    /// the end).
    internal_start: Vec<usize>,
    /// Delay lines, `ring_len` slots per input; slot `head` holds the latest `u_j`.
    history: Vec<f64>,
    ring_len: usize,
    head: usize,
}

impl DiscretePlant {
    /// A plant at rest. Allocates its states and delay lines here, once; `step`
    /// does not allocate.
    pub fn new(model: DiscreteModel) -> Self {
        let deepest = model
            .channels()
            .iter()
            .map(DiscreteChannel::deepest_lag)
            .max()
            .unwrap_or(0);
        // u(k − deepest) must still be in the ring after u(k) is pushed (at least
        // two slots, as for an FOPDT channel without delay).
        let ring_len = deepest.max(1) + 1;
        let mut internal_start = Vec::with_capacity(model.channels().len() + 1);
        let mut total = 0;
        for channel in model.channels() {
            internal_start.push(total);
            total += channel.internal_len();
        }
        internal_start.push(total);
        Self {
            states: vec![0.0; model.outputs() * model.inputs()],
            internal: vec![0.0; total],
            internal_start,
            history: vec![0.0; model.inputs() * ring_len],
            ring_len,
            head: 0,
            model,
        }
    }

    /// The discretized model this plant simulates.
    pub fn model(&self) -> &DiscreteModel {
        &self.model
    }

    /// Back to rest: zero states, zero input history.
    pub fn reset(&mut self) {
        self.states.fill(0.0);
        self.internal.fill(0.0);
        self.history.fill(0.0);
        self.head = 0;
    }

    /// The steady state of a constant input `u`: every delay line holds `u_j`
    /// and every channel state its fixed point (FOPDT: `x_ij = (b1 + b2) u_j / (1 − a)`,
    /// that is `K_ij u_j`), so with `u` held the output stays at `Σ_j K_ij u_j`.
    /// The initial condition of `lsim` started "from steady state". An integrating
    /// channel has no steady state: its integral starts at zero
    /// ([`DiscreteChannel::steady_state`]), so its output ramps by its slope × `u_j`.
    pub fn set_steady_state(&mut self, u: &[f64]) -> Result<(), PlantError> {
        check_length("u", self.model.inputs(), u.len())?;
        let ring = self.ring_len;
        for (j, &value) in u.iter().enumerate() {
            self.history[j * ring..(j + 1) * ring].fill(value);
        }
        for (index, channel) in self.model.channels().iter().enumerate() {
            let j = index % self.model.inputs();
            let internal =
                &mut self.internal[self.internal_start[index]..self.internal_start[index + 1]];
            self.states[index] = if channel.is_absent() {
                0.0
            } else {
                channel.steady_state(u[j], internal)
            };
        }
        Ok(())
    }

    /// Copies the state of `other` (same model shape) without allocating: used to
    /// predict ahead from the current state.
    pub fn copy_state_from(&mut self, other: &DiscretePlant) {
        self.states.copy_from_slice(&other.states);
        self.internal.copy_from_slice(&other.internal);
        self.history.copy_from_slice(&other.history);
        self.head = other.head;
    }

    /// Writes the noise-free output `y(k) = Σ_j x_ij(k)`.
    pub fn output(&self, y: &mut [f64]) -> Result<(), PlantError> {
        check_length("y", self.model.outputs(), y.len())?;
        for (i, yi) in y.iter_mut().enumerate() {
            *yi = self.states[i * self.model.inputs()..(i + 1) * self.model.inputs()]
                .iter()
                .sum();
        }
        Ok(())
    }

    /// Applies `u(k)`, advances to `k + 1`, writes `y(k+1)` (noise-free).
    pub fn step(&mut self, u: &[f64], y: &mut [f64]) -> Result<(), PlantError> {
        check_length("u", self.model.inputs(), u.len())?;
        check_length("y", self.model.outputs(), y.len())?;
        self.advance(u);
        self.output(y)
    }

    /// Applies `u(k)` and advances every state to `k + 1`. `u` must have `n_u`
    /// entries (checked by [`DiscretePlant::step`]; a debug assertion here).
    pub fn advance(&mut self, u: &[f64]) {
        debug_assert_eq!(u.len(), self.model.inputs());
        let ring = self.ring_len;
        self.head = (self.head + 1) % ring;
        for (j, &value) in u.iter().enumerate() {
            self.history[j * ring + self.head] = value;
        }
        let head = self.head;
        for (index, channel) in self.model.channels().iter().enumerate() {
            let j = index % self.model.inputs();
            let line = &self.history[j * ring..(j + 1) * ring];
            let internal =
                &mut self.internal[self.internal_start[index]..self.internal_start[index + 1]];
            channel.advance(&mut self.states[index], internal, |lag| {
                line[(head + ring - lag) % ring]
            });
        }
    }
}

pub(super) fn check_length(what: &str, expected: usize, found: usize) -> Result<(), PlantError> {
    if expected == found {
        Ok(())
    } else {
        Err(PlantError::Length {
            what: what.to_owned(),
            expected,
            found,
        })
    }
}
