//! The domain checks of a channel's parameters, alone and against the model's
//! sample time; errors name the channel and the field.

use super::{ChannelModel, MAX_STEP_RESPONSE_SAMPLES};
use crate::error::PlantError;
use signal::Channel;

impl ChannelModel {
    /// Checks the domain of each parameter; the error names `channel` and the field.
    pub fn validate(&self, channel: Channel) -> Result<(), PlantError> {
        let invalid = |field, value, expected| PlantError::InvalidChannel {
            channel,
            field,
            value,
            expected,
        };
        let finite = |field, value: f64| {
            if value.is_finite() {
                Ok(())
            } else {
                Err(invalid(field, value, "a finite number"))
            }
        };
        let dead_time = |value: f64| {
            if value.is_finite() && value >= 0.0 {
                Ok(())
            } else {
                Err(invalid("dead_time", value, "a finite number ≥ 0"))
            }
        };
        match self {
            ChannelModel::Fopdt(f) => f.validate(channel),
            ChannelModel::Sopdt(s) => {
                finite("gain", s.gain)?;
                if !(s.time_constant.is_finite() && s.time_constant > 0.0) {
                    return Err(invalid(
                        "time_constant",
                        s.time_constant,
                        "a finite number > 0 (two lags: both > 0)",
                    ));
                }
                if !(s.damping.is_finite() && s.damping > 0.0) {
                    return Err(invalid("damping", s.damping, "a finite number > 0"));
                }
                finite("lead", s.lead)?;
                dead_time(s.dead_time)
            }
            ChannelModel::Integrating(i) => {
                finite("slope", i.slope)?;
                if !(i.time_constant.is_finite() && i.time_constant >= 0.0) {
                    return Err(invalid(
                        "time_constant",
                        i.time_constant,
                        "a finite number ≥ 0 (0: no lag)",
                    ));
                }
                dead_time(i.dead_time)
            }
            ChannelModel::StepResponse(c) => {
                if c.coefficients.is_empty() {
                    return Err(invalid("coefficients", 0.0, "at least one coefficient"));
                }
                if c.coefficients.len() > MAX_STEP_RESPONSE_SAMPLES {
                    return Err(invalid(
                        "coefficients",
                        c.coefficients.len() as f64,
                        "at most 1e6 coefficients (each input keeps a delay line that long)",
                    ));
                }
                if let Some(&bad) = c.coefficients.iter().find(|s| !s.is_finite()) {
                    return Err(invalid("coefficients", bad, "finite numbers"));
                }
                if c.ramps && c.coefficients.len() < 2 {
                    return Err(invalid(
                        "coefficients",
                        c.coefficients.len() as f64,
                        "at least two coefficients for a ramping (integrating) curve: its slope is s_N − s_{N−1}",
                    ));
                }
                Ok(())
            }
            ChannelModel::None => Ok(()),
        }
    }

    /// Checks what only makes sense against the sample time: the delay line fits in
    /// memory and the discretized channel does not round away.
    pub(crate) fn check_against_sample_time(
        &self,
        channel: Channel,
        sample_time: f64,
    ) -> Result<(), PlantError> {
        if self.is_absent() {
            return Ok(());
        }
        if self.time_constant() / sample_time > crate::MAX_TIME_CONSTANT_SAMPLES {
            return Err(PlantError::InvalidChannel {
                channel,
                field: "time_constant",
                value: self.time_constant(),
                expected: "at most 1e9 sample times (longer, and the sampled channel rounds to nothing)",
            });
        }
        if self.dead_time(sample_time) / sample_time > crate::MAX_DELAY_SAMPLES {
            return Err(PlantError::InvalidChannel {
                channel,
                field: "dead_time",
                value: self.dead_time(sample_time),
                expected: "at most 1e6 sample times (each input keeps a delay line that long)",
            });
        }
        Ok(())
    }
}
