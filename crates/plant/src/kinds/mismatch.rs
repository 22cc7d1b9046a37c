//! A channel changed by a mismatch's factors (gain ×, time constant ×, dead time
//! +), a step-response curve by stretching and shifting it.

use super::{ChannelModel, Integrating, Sopdt, StepResponse};
use crate::error::PlantError;
use signal::Channel;

impl ChannelModel {
    /// This channel changed by `change`'s factors (gain ×, time constant ×, dead
    /// time +); for a curve: values × gain, time stretched by the time-constant
    /// factor (linear interpolation between samples, `s_0 = 0`), shifted by whole
    /// samples of dead time. The result is validated by the caller.
    pub(crate) fn changed(
        &self,
        gain: f64,
        time_constant: f64,
        dead_time_added: f64,
        sample_time: f64,
        channel: Channel,
    ) -> Result<ChannelModel, PlantError> {
        let no_lag = |field| PlantError::InvalidMismatch {
            channel,
            field,
            value: time_constant,
            expected: "1 (this integrating channel has no lag for a time-constant factor to act on)",
        };
        Ok(match self {
            ChannelModel::Fopdt(f) => {
                let mut slot = *f;
                slot.gain *= gain;
                slot.time_constant *= time_constant;
                slot.dead_time += dead_time_added;
                ChannelModel::Fopdt(slot)
            }
            ChannelModel::Sopdt(s) => ChannelModel::Sopdt(Sopdt {
                gain: s.gain * gain,
                time_constant: s.time_constant * time_constant,
                dead_time: s.dead_time + dead_time_added,
                ..*s
            }),
            ChannelModel::Integrating(i) => {
                if i.time_constant == 0.0 && (time_constant - 1.0).abs() > 1e-12 {
                    return Err(no_lag("time_constant"));
                }
                ChannelModel::Integrating(Integrating {
                    slope: i.slope * gain,
                    time_constant: i.time_constant * time_constant,
                    dead_time: i.dead_time + dead_time_added,
                })
            }
            ChannelModel::StepResponse(c) => ChannelModel::StepResponse(changed_curve(
                c,
                gain,
                time_constant,
                dead_time_added,
                sample_time,
                channel,
            )?),
            ChannelModel::None => ChannelModel::None,
        })
    }
}

/// A curve × `gain`, stretched in time by `stretch`, shifted by `shift` time units
/// (whole samples only: a fraction of a sample has no exact meaning for sampled data).
fn changed_curve(
    curve: &StepResponse,
    gain: f64,
    stretch: f64,
    shift: f64,
    sample_time: f64,
    channel: Channel,
) -> Result<StepResponse, PlantError> {
    let samples = shift / sample_time;
    let whole = samples.round();
    if (samples - whole).abs() > 1e-9 {
        return Err(PlantError::InvalidMismatch {
            channel,
            field: "dead_time",
            value: shift,
            expected: "a whole number of sample times (a step-response curve is sampled)",
        });
    }
    let original = &curve.coefficients;
    let at = |t: f64| -> f64 {
        // s(t) by linear interpolation, s(0) = 0; past the end: held or ramped.
        let n = original.len();
        let value = |l: usize| -> f64 {
            if l == 0 {
                0.0
            } else if l <= n {
                original[l - 1]
            } else if curve.ramps {
                original[n - 1] + (l - n) as f64 * (original[n - 1] - original[n - 2])
            } else {
                original[n - 1]
            }
        };
        let below = t.floor();
        let weight = t - below;
        let l = below as usize;
        if weight == 0.0 {
            value(l)
        } else {
            (1.0 - weight) * value(l) + weight * value(l + 1)
        }
    };
    let stretched_len = ((original.len() as f64) * stretch).ceil().max(1.0) as usize;
    let stretched: Vec<f64> = (1..=stretched_len)
        .map(|l| gain * at(l as f64 / stretch))
        .collect();
    let coefficients = if whole >= 0.0 {
        let mut shifted = vec![0.0; whole as usize];
        shifted.extend(stretched);
        shifted
    } else {
        let drop = (-whole) as usize;
        if stretched.iter().take(drop).any(|&s| s != 0.0) {
            return Err(PlantError::InvalidMismatch {
                channel,
                field: "dead_time",
                value: shift,
                expected: "a shift that keeps the curve's non-zero samples (only leading zeros can be removed)",
            });
        }
        stretched[drop.min(stretched.len())..].to_vec()
    };
    Ok(StepResponse {
        coefficients,
        ramps: curve.ramps,
    })
}
