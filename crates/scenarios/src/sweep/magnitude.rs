//! A scenario at a mismatch magnitude, and the channels its plant really changes.

use plant::Channel;

use crate::error::ScenarioError;
use crate::format::Scenario;

/// A multiplier closer to 1 than this (or an added dead time closer to 0) is no
/// change: the channel is healthy.
pub(super) const NEUTRAL: f64 = 1e-12;

/// A scenario at magnitude `magnitude` ([module docs](crate::sweep)): every changed factor
/// of every mismatch replaced. Errors when `magnitude` is not a finite positive
/// number or a mismatch adds dead time to a channel without any (nothing to
/// scale).
pub fn at_magnitude(scenario: &Scenario, magnitude: f64) -> Result<Scenario, ScenarioError> {
    if !(magnitude.is_finite() && magnitude > 0.0) {
        return Err(ScenarioError::Sweep {
            key: "magnitudes".to_owned(),
            message: format!("{magnitude}: expected a finite multiplier above 0"),
        });
    }
    let mut scaled = scenario.clone();
    for m in &mut scaled.mismatches {
        if (m.gain - 1.0).abs() > NEUTRAL {
            m.gain = magnitude;
        }
        if (m.time_constant - 1.0).abs() > NEUTRAL {
            m.time_constant = magnitude;
        }
        if m.dead_time.abs() > NEUTRAL {
            let nominal = scenario.model.matrix.channel(m.channel).dead_time;
            if nominal <= NEUTRAL {
                return Err(ScenarioError::Sweep {
                    key: "scenario".to_owned(),
                    message: format!(
                        "{}: the mismatch of {} adds dead time to a channel without any, so \
                         a magnitude (plant dead time = magnitude × model dead time) cannot \
                         scale it",
                        scenario.name, m.channel
                    ),
                });
            }
            m.dead_time = (magnitude - 1.0) * nominal;
        }
    }
    Ok(scaled)
}

/// The channels a scenario's plant really changes, sorted: its mismatches with a
/// factor other than neutral (so none at magnitude 1).
pub fn effective_truth(scenario: &Scenario) -> Vec<Channel> {
    let mut truth: Vec<Channel> = scenario
        .mismatches
        .iter()
        .filter(|m| {
            (m.gain - 1.0).abs() > NEUTRAL
                || (m.time_constant - 1.0).abs() > NEUTRAL
                || m.dead_time.abs() > NEUTRAL
        })
        .map(|m| m.channel)
        .collect();
    truth.sort();
    truth.dedup();
    truth
}

/// Whether the scenario has a mismatch a magnitude can scale.
pub fn has_mismatch(scenario: &Scenario) -> bool {
    !effective_truth(scenario).is_empty()
}
