//! Validation of the known-signal tables (`[[setpoint]]`, `[[setpoint_prbs]]`,
//! `[[dither]]`, `[[load]]`), `[plant_noise]` and the mismatch onsets `at`.

use plant::{Fopdt, NoiseModel, TransferMatrix};
use toml::Spanned;

use super::excitation::{
    Dither, DitherSignal, Excitation, Load, LoadShape, Prbs, SetpointPrbs, SetpointStep,
};
use crate::error::ScenarioError;

use super::MAX_SIMULATED_SAMPLES;
use super::raw::RawFile;
use super::spans::Context;

type Span = Option<std::ops::Range<usize>>;

impl Context<'_> {
    /// A 1-based index in `1..=count`, as 0-based.
    fn position(
        &self,
        key: &str,
        span: &Span,
        value: i64,
        what: &str,
        count: usize,
    ) -> Result<usize, ScenarioError> {
        if value >= 1 && (value as usize) <= count {
            Ok(value as usize - 1)
        } else {
            Err(self.invalid(
                key,
                span.clone(),
                format!("{value} is not an {what} of the model: expected 1 to {count}"),
            ))
        }
    }

    /// A time `≥ 0` (model time units).
    fn time(&self, key: &str, span: &Span, value: f64) -> Result<f64, ScenarioError> {
        if value.is_finite() && value >= 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(
                key,
                span.clone(),
                format!("{value}: expected a finite time ≥ 0 (model time units, t = k · Ts)"),
            ))
        }
    }

    fn finite(&self, key: &str, span: &Span, value: f64) -> Result<f64, ScenarioError> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.invalid(
                key,
                span.clone(),
                format!("{value}: expected a finite number"),
            ))
        }
    }

    fn positive(&self, key: &str, span: &Span, value: f64) -> Result<f64, ScenarioError> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(
                key,
                span.clone(),
                format!("{value}: expected a finite number > 0"),
            ))
        }
    }

    fn hold(&self, key: &str, span: &Span, value: Option<i64>) -> Result<usize, ScenarioError> {
        match value {
            None => Ok(1),
            Some(v) if v >= 1 && (v as usize) <= MAX_SIMULATED_SAMPLES => Ok(v as usize),
            Some(v) => Err(self.invalid(
                key,
                span.clone(),
                format!("{v}: expected a whole number of samples, 1 to {MAX_SIMULATED_SAMPLES}"),
            )),
        }
    }

    /// `[[setpoint]]`, `[[setpoint_prbs]]`, `[[dither]]` and `[[load]]`.
    pub(super) fn excitation(
        &self,
        raw: &RawFile,
        model: &TransferMatrix,
    ) -> Result<Excitation, ScenarioError> {
        let (ny, nu) = (model.outputs(), model.inputs());
        let mut excitation = Excitation::default();
        for (index, entry) in raw.setpoint.iter().enumerate() {
            let key = format!("setpoint[{}]", index + 1);
            let span = Some(entry.span());
            let s = entry.get_ref();
            excitation.setpoint_steps.push(SetpointStep {
                output: self.position(&format!("{key}.output"), &span, s.output, "output", ny)?,
                at: self.time(&format!("{key}.at"), &span, s.at)?,
                value: self.finite(&format!("{key}.value"), &span, s.value)?,
            });
        }
        for (index, entry) in raw.setpoint_prbs.iter().enumerate() {
            let key = format!("setpoint_prbs[{}]", index + 1);
            let span = Some(entry.span());
            let s = entry.get_ref();
            let output = self.position(&format!("{key}.output"), &span, s.output, "output", ny)?;
            if excitation.setpoint_prbs.iter().any(|p| p.output == output) {
                return Err(self.invalid(
                    key,
                    span,
                    format!("output {} already has a set-point PRBS", output + 1),
                ));
            }
            excitation.setpoint_prbs.push(SetpointPrbs {
                output,
                prbs: Prbs {
                    amplitude: self.positive(&format!("{key}.amplitude"), &span, s.amplitude)?,
                    hold: self.hold(&format!("{key}.hold"), &span, s.hold)?,
                },
            });
        }
        for (index, entry) in raw.dither.iter().enumerate() {
            excitation
                .dither
                .push(self.dither(index, entry, nu, &excitation.dither)?);
        }
        for (index, entry) in raw.load.iter().enumerate() {
            excitation
                .loads
                .push(self.load(index, entry, ny, model.sample_time())?);
        }
        Ok(excitation)
    }

    fn dither(
        &self,
        index: usize,
        entry: &Spanned<super::raw::RawDither>,
        inputs: usize,
        earlier: &[Dither],
    ) -> Result<Dither, ScenarioError> {
        let key = format!("dither[{}]", index + 1);
        let span = Some(entry.span());
        let d = entry.get_ref();
        let input = self.position(&format!("{key}.input"), &span, d.input, "input", inputs)?;
        if earlier.iter().any(|e| e.input == input) {
            return Err(self.invalid(
                key,
                span,
                format!(
                    "input {} already has a dither; give each input one",
                    input + 1
                ),
            ));
        }
        let amplitude = self.positive(&format!("{key}.amplitude"), &span, d.amplitude)?;
        let signal = match d.signal.as_str() {
            "prbs" => DitherSignal::Prbs(Prbs {
                amplitude,
                hold: self.hold(&format!("{key}.hold"), &span, d.hold)?,
            }),
            "gaussian" => {
                if d.hold.is_some() {
                    return Err(self.invalid(
                        format!("{key}.hold"),
                        span,
                        "a hold time applies to signal = \"prbs\" only (white Gaussian \
                         dither is drawn every sample)",
                    ));
                }
                DitherSignal::Gaussian { std_dev: amplitude }
            }
            other => {
                return Err(self.invalid(
                    format!("{key}.signal"),
                    span,
                    format!("`{other}`: expected \"prbs\" or \"gaussian\""),
                ));
            }
        };
        let at = self.time(&format!("{key}.at"), &span, d.at.unwrap_or(0.0))?;
        let until = match d.until {
            None => None,
            Some(t) => {
                let t = self.time(&format!("{key}.until"), &span, t)?;
                if t <= at {
                    return Err(self.invalid(
                        format!("{key}.until"),
                        span,
                        format!("{t} is not after at = {at}: the dither would never act"),
                    ));
                }
                Some(t)
            }
        };
        Ok(Dither {
            input,
            signal,
            at,
            until,
        })
    }

    fn load(
        &self,
        index: usize,
        entry: &Spanned<super::raw::RawLoad>,
        outputs: usize,
        sample_time: f64,
    ) -> Result<Load, ScenarioError> {
        let key = format!("load[{}]", index + 1);
        let span = Some(entry.span());
        let l = entry.get_ref();
        let output = self.position(&format!("{key}.output"), &span, l.output, "output", outputs)?;
        let shape = match l.shape.as_deref() {
            None | Some("step") => LoadShape::Step,
            Some("ramp") => LoadShape::Ramp,
            Some(other) => {
                return Err(self.invalid(
                    format!("{key}.shape"),
                    span,
                    format!("`{other}`: expected \"step\" or \"ramp\""),
                ));
            }
        };
        let channel = if l.gain.is_none() && l.tau.is_none() && l.delay.is_none() {
            None
        } else {
            let Some(tau) = l.tau else {
                return Err(self.invalid(
                    format!("{key}.tau"),
                    span,
                    "a filtered load needs its channel's time constant tau (gain and delay \
                     default to 1 and 0); leave out gain, tau and delay for a load added \
                     to the output directly",
                ));
            };
            let channel = Fopdt {
                gain: l.gain.unwrap_or(1.0),
                time_constant: tau,
                dead_time: l.delay.unwrap_or(0.0),
            };
            let check = if channel.gain == 0.0 || !channel.gain.is_finite() {
                Err(format!(
                    "gain {}: expected a finite non-zero gain",
                    channel.gain
                ))
            } else {
                TransferMatrix::new(vec![vec![channel]], sample_time)
                    .map(|_| ())
                    .map_err(|err| err.to_string())
            };
            check.map_err(|message| {
                self.invalid(
                    key.clone(),
                    span.clone(),
                    format!("the load channel: {message}"),
                )
            })?;
            Some(channel)
        };
        Ok(Load {
            output,
            at: self.time(&format!("{key}.at"), &span, l.at)?,
            shape,
            size: self.finite(&format!("{key}.size"), &span, l.size)?,
            channel,
        })
    }

    /// `[plant_noise]`, same shape as `[noise]`.
    pub(super) fn plant_noise(
        &self,
        raw: &RawFile,
        outputs: usize,
    ) -> Result<Option<NoiseModel>, ScenarioError> {
        raw.plant_noise
            .as_ref()
            .map(|noise| self.noise(noise, outputs, "plant_noise"))
            .transpose()
    }

    /// The `at` of every `[[mismatch]]`, in file order (`None`: from sample 0).
    pub(super) fn mismatch_onsets(&self, raw: &RawFile) -> Result<Vec<Option<f64>>, ScenarioError> {
        raw.mismatch
            .iter()
            .enumerate()
            .map(|(index, entry)| {
                entry
                    .get_ref()
                    .at
                    .map(|at| {
                        self.time(
                            &format!("mismatch[{}].at", index + 1),
                            &Some(entry.span()),
                            at,
                        )
                    })
                    .transpose()
            })
            .collect()
    }
}

/// Names the channel in messages about a mismatch onset.
pub(super) fn onset_key(index: usize) -> String {
    format!("mismatch[{}].at", index + 1)
}
