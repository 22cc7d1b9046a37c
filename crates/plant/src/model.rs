//! Continuous FOPDT channels and the validated transfer matrix.

use crate::discrete::{DiscreteChannel, DiscreteModel, Dynamics, FirstOrder};
use crate::error::PlantError;
use crate::kinds::ChannelModel;
use signal::Channel;

/// First order plus dead time: `G(s) = K e^{−θ s} / (τ s + 1)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fopdt {
    /// Steady-state gain `K`; zero means the channel is absent.
    pub gain: f64,
    /// Time constant `τ` (time units of the model), `> 0` for a present channel.
    pub time_constant: f64,
    /// Dead time `θ ≥ 0` (time units of the model).
    pub dead_time: f64,
}

impl Fopdt {
    /// An absent channel (zero gain).
    pub const ABSENT: Fopdt = Fopdt {
        gain: 0.0,
        time_constant: 1.0,
        dead_time: 0.0,
    };

    /// Whether the channel is absent (`K = 0`).
    pub fn is_absent(&self) -> bool {
        self.gain == 0.0
    }

    /// Checks the domain of each parameter; the error names `channel` and the field.
    pub fn validate(&self, channel: Channel) -> Result<(), PlantError> {
        let invalid = |field, value, expected| PlantError::InvalidChannel {
            channel,
            field,
            value,
            expected,
        };
        if !self.gain.is_finite() {
            return Err(invalid("gain", self.gain, "a finite number"));
        }
        if !self.dead_time.is_finite() || self.dead_time < 0.0 {
            return Err(invalid("dead_time", self.dead_time, "a finite number ≥ 0"));
        }
        if !self.time_constant.is_finite() {
            return Err(invalid(
                "time_constant",
                self.time_constant,
                "a finite number > 0",
            ));
        }
        if !self.is_absent() && self.time_constant <= 0.0 {
            return Err(invalid(
                "time_constant",
                self.time_constant,
                "a number > 0 (the channel has a non-zero gain)",
            ));
        }
        if self.time_constant < 0.0 {
            return Err(invalid("time_constant", self.time_constant, "a number ≥ 0"));
        }
        Ok(())
    }

    /// Exact zero-order-hold discretization at sample time `ts` (SPEC §2.2):
    /// `θ = (d + f) Ts`, `a = e^{−Ts/τ}`, `c = e^{−(1−f) Ts/τ}`, `b1 = K (1 − c)`,
    /// `b2 = K (c − a)`, and `x(k+1) = a x(k) + b1 u(k−d) + b2 u(k−d−1)`.
    pub fn discretize(&self, ts: f64) -> DiscreteChannel {
        if self.is_absent() {
            return DiscreteChannel::ABSENT;
        }
        let (delay, fraction) = split_dead_time(self.dead_time, ts);
        let a = (-ts / self.time_constant).exp();
        let c = (-(1.0 - fraction) * ts / self.time_constant).exp();
        // 1 − c and c − a = c (1 − e^{−f Ts/τ}) through expm1: the direct
        // differences cancel to a few digits when τ ≫ Ts.
        let b2 = if fraction > 0.0 {
            -self.gain * c * (-fraction * ts / self.time_constant).exp_m1()
        } else {
            0.0
        };
        DiscreteChannel {
            delay,
            fractional: fraction > 0.0,
            dynamics: Dynamics::FirstOrder(FirstOrder {
                a,
                b1: -self.gain * (-(1.0 - fraction) * ts / self.time_constant).exp_m1(),
                b2,
            }),
        }
    }
}

/// Dead times this close to a whole number of samples count as whole, so that
/// `θ = 3.0` with `Ts = 0.1` is 30 samples, not 29 and a fraction of 0.9999….
const WHOLE_SAMPLE_TOLERANCE: f64 = 1e-9;

/// `θ / Ts = d + f` with integer `d ≥ 0` and `0 ≤ f < 1`.
pub(crate) fn split_dead_time(dead_time: f64, ts: f64) -> (usize, f64) {
    let samples = dead_time / ts;
    let nearest = samples.round();
    if (samples - nearest).abs() < WHOLE_SAMPLE_TOLERANCE {
        return (nearest as usize, 0.0);
    }
    let whole = samples.floor();
    (whole as usize, samples - whole)
}

/// A validated `n_y × n_u` matrix of channels (of any [`ChannelModel`] kind) with a
/// sample time.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferMatrix {
    outputs: usize,
    inputs: usize,
    /// Row-major: channel (i, j) at `i * inputs + j`.
    channels: Vec<ChannelModel>,
    sample_time: f64,
}

impl TransferMatrix {
    /// A matrix from rows of channels (`rows[i][j]` is the channel input j → output i):
    /// [`Fopdt`]s, or [`ChannelModel`]s of any kind.
    pub fn new<T: Into<ChannelModel>>(
        rows: Vec<Vec<T>>,
        sample_time: f64,
    ) -> Result<Self, PlantError> {
        let inputs = check_rectangular(&rows, "channels")?;
        if !(sample_time.is_finite() && sample_time > 0.0) {
            return Err(PlantError::InvalidSampleTime { value: sample_time });
        }
        let outputs = rows.len();
        let channels: Vec<ChannelModel> = rows.into_iter().flatten().map(Into::into).collect();
        for (index, channel) in channels.iter().enumerate() {
            let position = Channel::new(index / inputs, index % inputs);
            channel.validate(position)?;
            channel.check_against_sample_time(position, sample_time)?;
        }
        Ok(Self {
            outputs,
            inputs,
            channels,
            sample_time,
        })
    }

    /// A matrix from separate gain, time-constant and dead-time matrices, as in a
    /// scenario file. Every matrix must be rectangular and of the gain's shape.
    pub fn from_parameters(
        gain: &[Vec<f64>],
        time_constant: &[Vec<f64>],
        dead_time: &[Vec<f64>],
        sample_time: f64,
    ) -> Result<Self, PlantError> {
        let cols = check_rectangular(gain, "gain")?;
        for (field, matrix) in [("time_constant", time_constant), ("dead_time", dead_time)] {
            let found_cols = check_rectangular(matrix, field)?;
            if matrix.len() != gain.len() || found_cols != cols {
                return Err(PlantError::ShapeMismatch {
                    field,
                    expected_rows: gain.len(),
                    expected_cols: cols,
                    rows: matrix.len(),
                    cols: found_cols,
                });
            }
        }
        let rows: Vec<Vec<Fopdt>> = (0..gain.len())
            .map(|i| {
                (0..cols)
                    .map(|j| Fopdt {
                        gain: gain[i][j],
                        time_constant: time_constant[i][j],
                        dead_time: dead_time[i][j],
                    })
                    .collect()
            })
            .collect();
        Self::new(rows, sample_time)
    }

    /// The Wood-Berry distillation column (time in minutes, `Ts = 1`):
    /// `G11 = 12.8 e^{−s}/(16.7s+1)`, `G12 = −18.9 e^{−3s}/(21s+1)`,
    /// `G21 = 6.6 e^{−7s}/(10.9s+1)`, `G22 = −19.4 e^{−3s}/(14.4s+1)`.
    pub fn wood_berry() -> Self {
        let f = |gain, time_constant, dead_time| {
            ChannelModel::Fopdt(Fopdt {
                gain,
                time_constant,
                dead_time,
            })
        };
        Self {
            outputs: 2,
            inputs: 2,
            channels: vec![
                f(12.8, 16.7, 1.0),
                f(-18.9, 21.0, 3.0),
                f(6.6, 10.9, 7.0),
                f(-19.4, 14.4, 3.0),
            ],
            sample_time: 1.0,
        }
    }

    /// Number of outputs `n_y`.
    pub fn outputs(&self) -> usize {
        self.outputs
    }

    /// Number of inputs `n_u`.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// Sample time `Ts`.
    pub fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// The channel from input `channel.input` to output `channel.output`.
    /// Panics when out of range (an index bug, not user input).
    pub fn channel(&self, channel: Channel) -> &ChannelModel {
        assert!(channel.output < self.outputs && channel.input < self.inputs);
        &self.channels[channel.output * self.inputs + channel.input]
    }

    /// Every channel with its position, row-major.
    pub fn channels(&self) -> impl Iterator<Item = (Channel, &ChannelModel)> {
        self.channels.iter().enumerate().map(|(index, model)| {
            (
                Channel::new(index / self.inputs, index % self.inputs),
                model,
            )
        })
    }

    /// Whether output `output` (0-based) has an integrating channel.
    pub fn output_integrates(&self, output: usize) -> bool {
        (0..self.inputs).any(|j| self.channels[output * self.inputs + j].is_integrating())
    }

    /// The plant: this model with `changes` applied (gain ×, time constant ×, dead
    /// time +, per kind as [`Mismatch`] says). Channels not named are left exactly
    /// as they are.
    pub fn with_mismatch(&self, changes: &[Mismatch]) -> Result<Self, PlantError> {
        let mut plant = self.clone();
        for change in changes {
            change.validate(self)?;
            let index = change.channel.output * self.inputs + change.channel.input;
            let changed = plant.channels[index].changed(
                change.gain,
                change.time_constant,
                change.dead_time,
                self.sample_time,
                change.channel,
            )?;
            changed.validate(change.channel)?;
            changed.check_against_sample_time(change.channel, self.sample_time)?;
            plant.channels[index] = changed;
        }
        Ok(plant)
    }

    /// The plant: this model with `channel` replaced by `model` (e.g. a channel the
    /// model leaves blank but the process has: a missing channel).
    pub fn with_channel(&self, channel: Channel, model: ChannelModel) -> Result<Self, PlantError> {
        if channel.output >= self.outputs || channel.input >= self.inputs {
            return Err(PlantError::MismatchOutOfRange {
                channel,
                outputs: self.outputs,
                inputs: self.inputs,
            });
        }
        model.validate(channel)?;
        model.check_against_sample_time(channel, self.sample_time)?;
        let mut plant = self.clone();
        plant.channels[channel.output * self.inputs + channel.input] = model;
        Ok(plant)
    }

    /// Exact ZOH discretization of every channel at the model's sample time.
    pub fn discretize(&self) -> DiscreteModel {
        DiscreteModel::from_channels(
            self.outputs,
            self.inputs,
            self.channels
                .iter()
                .map(|c| c.discretize(self.sample_time))
                .collect(),
            self.sample_time,
        )
    }
}

/// The longest dead time a channel may have, in samples: every input keeps a delay
/// line that long in memory.
pub const MAX_DELAY_SAMPLES: f64 = 1e6;

/// The longest time constant a present channel may have, in sample times: beyond it
/// `a = e^{−Ts/τ}` rounds to 1 and the channel would vanish from the discrete model.
pub const MAX_TIME_CONSTANT_SAMPLES: f64 = 1e9;

/// Checks that `rows` is non-empty and rectangular; returns the number of columns.
fn check_rectangular<T>(rows: &[Vec<T>], field: &'static str) -> Result<usize, PlantError> {
    let cols = rows.first().map_or(0, Vec::len);
    if cols == 0 {
        return Err(PlantError::EmptyMatrix { field });
    }
    for (index, row) in rows.iter().enumerate() {
        if row.len() != cols {
            return Err(PlantError::RaggedMatrix {
                field,
                row: index + 1,
                expected: cols,
                found: row.len(),
            });
        }
    }
    Ok(cols)
}

/// A change on one channel that turns the nominal model into the plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mismatch {
    /// Which channel changes.
    pub channel: Channel,
    /// Gain multiplier (1 = unchanged).
    pub gain: f64,
    /// Time-constant multiplier (1 = unchanged), `> 0`.
    pub time_constant: f64,
    /// Dead time added, in time units (0 = unchanged); the result must stay `≥ 0`.
    pub dead_time: f64,
}

impl Mismatch {
    /// No change on `channel`; set the fields to make it one.
    pub fn none(channel: Channel) -> Self {
        Self {
            channel,
            gain: 1.0,
            time_constant: 1.0,
            dead_time: 0.0,
        }
    }

    /// Checks the factors and that the channel exists and is present in `model`.
    pub fn validate(&self, model: &TransferMatrix) -> Result<(), PlantError> {
        let channel = self.channel;
        if channel.output >= model.outputs || channel.input >= model.inputs {
            return Err(PlantError::MismatchOutOfRange {
                channel,
                outputs: model.outputs,
                inputs: model.inputs,
            });
        }
        let invalid = |field, value, expected| PlantError::InvalidMismatch {
            channel,
            field,
            value,
            expected,
        };
        if !self.gain.is_finite() {
            return Err(invalid("gain", self.gain, "a finite multiplier"));
        }
        if !(self.time_constant.is_finite() && self.time_constant > 0.0) {
            return Err(invalid(
                "time_constant",
                self.time_constant,
                "a finite multiplier > 0",
            ));
        }
        if !self.dead_time.is_finite() {
            return Err(invalid(
                "dead_time",
                self.dead_time,
                "a finite number of time units",
            ));
        }
        if model.channel(channel).is_absent() {
            return Err(invalid(
                "gain",
                self.gain,
                "a present channel (the model's gain here is 0, so a change has nothing to act on)",
            ));
        }
        Ok(())
    }
}
