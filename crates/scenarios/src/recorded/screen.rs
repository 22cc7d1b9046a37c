//! The data-quality screen (crate `quality`) applied to a record before `ds`:
//! the model's `[data]` table becomes the screen's settings, screened cells
//! become missing (NaN), and whole columns the screen makes untestable are taken
//! out of the segmentation so they do not cost the other columns their rows.
//!
//! Missing cells are decided **per row** for the columns that stay (a missing
//! cell in a used column ends the segment, as before): `ds_i = y_i − ŷ_i` needs
//! every input with a channel to output `i` at every lag of the simulation, so
//! an input's missing cell breaks every output it drives, and the stacked
//! regressions share one set of segments. A column the screen makes untestable
//! as a whole (constant, or a held output) does not split rows: its missing
//! cells are filled (a constant column with its value; a held output's `ds` is
//! not analysed, so with the last value) and its channels are reported
//! `not tested`.

use quality::{Column, Kind, Role, Screen, ScreenSettings, Untestable};

use crate::error::ScenarioError;
use crate::format::{DataSettings, ModelSpec};
use crate::recorded::RecordedData;

/// An output whose channels are not tested, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct UntestedOutput {
    /// 0-based output.
    pub output: usize,
    /// Why, in a sentence a user can act on.
    pub reason: String,
}

/// What the screen decided for the diagnosis.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ScreenVerdicts {
    /// Outputs not tested (constant, held).
    pub untested: Vec<UntestedOutput>,
    /// Outputs the screen weakened (more than `max_screened_share` of their
    /// cells removed): their verdicts are never `located`.
    pub weakened: Vec<UntestedOutput>,
}

/// The screen of one file.
#[derive(Debug, Clone)]
pub struct ScreenOutcome {
    /// Per column and the report rows.
    pub screen: Screen,
    /// For the diagnosis.
    pub verdicts: ScreenVerdicts,
    /// A per-column, per-kind summary, one line a column with findings.
    pub summary: Vec<String>,
}

fn samples(time: f64, sample_time: f64) -> usize {
    (time / sample_time).round() as usize
}

/// The screen's settings from `[data]` (times → samples at `sample_time`).
pub fn screen_settings(data: &DataSettings, sample_time: f64) -> ScreenSettings {
    let defaults = ScreenSettings::default();
    ScreenSettings {
        spike_threshold: data.spike_threshold,
        spike_max_samples: data.spike_max_time.map_or(defaults.spike_max_samples, |t| {
            samples(t, sample_time).max(1)
        }),
        output_flatline_samples: match data.flatline_time {
            None => defaults.output_flatline_samples,
            Some(t) => Some(samples(t, sample_time)).filter(|&n| n > 0),
        },
        ..defaults
    }
}

/// Screens `record` in place by `model.data` (`flags[c]`: the reader's cell
/// kinds, inputs then outputs, in model order) and returns what it found.
pub fn screen_record(
    model: &ModelSpec,
    record: &mut RecordedData,
    flags: Vec<Vec<Option<Kind>>>,
) -> Result<ScreenOutcome, ScenarioError> {
    let sample_time = model.matrix.sample_time();
    let data = &model.data;
    let n_u = record.inputs.len();
    let names: Vec<&String> = model
        .input_names
        .iter()
        .chain(&model.output_names)
        .collect();
    if flags.len() != names.len() {
        return Err(ScenarioError::Data(
            "screen: one flag column per model signal expected".to_owned(),
        ));
    }
    let mut columns: Vec<Column> = record
        .inputs
        .iter()
        .chain(&record.outputs)
        .zip(flags)
        .zip(&names)
        .enumerate()
        .map(|(c, ((values, flags), name))| {
            let per_tag =
                |table: &[(String, f64)]| table.iter().find(|(t, _)| t == *name).map(|(_, v)| *v);
            Column {
                name: (*name).clone(),
                role: if c < n_u { Role::Input } else { Role::Output },
                values: values.clone(),
                flags,
                flatline_samples: per_tag(&data.flatline)
                    .map(|t| Some(samples(t, sample_time)).filter(|&n| n > 0)),
                hold: per_tag(&data.hold).map(|t| samples(t, sample_time).max(1)),
            }
        })
        .collect();
    let screen = quality::screen(
        &mut columns,
        &record.lines,
        &screen_settings(data, sample_time),
    )
    .map_err(|err| ScenarioError::Data(err.to_string()))?;
    let mut verdicts = ScreenVerdicts::default();
    for (c, (column, result)) in columns.into_iter().zip(&screen.columns).enumerate() {
        let mut values = column.values;
        if let Some(why) = result.untestable {
            fill(&mut values);
            if c >= n_u {
                verdicts.untested.push(UntestedOutput {
                    output: c - n_u,
                    reason: untested_reason(&result.name, why, &record.lines, sample_time),
                });
            }
        } else if c >= n_u && result.screened_share() > data.max_screened_share {
            verdicts.weakened.push(UntestedOutput {
                output: c - n_u,
                reason: format!(
                    "the screen removed {:.1} % of {}'s cells (more than [data] \
                     max_screened_share = {} %): no verdict on it is `located`",
                    100.0 * result.screened_share(),
                    result.name,
                    100.0 * data.max_screened_share
                ),
            });
        }
        if c < n_u {
            record.inputs[c] = values;
        } else {
            record.outputs[c - n_u] = values;
        }
    }
    let summary = summary(&screen, &record.lines, sample_time);
    Ok(ScreenOutcome {
        screen,
        verdicts,
        summary,
    })
}

/// Fills the missing cells of a column taken out of the segmentation: the last
/// value before (the first value for leading cells), 0 when none is finite.
fn fill(values: &mut [f64]) {
    let first = values
        .iter()
        .copied()
        .find(|v| v.is_finite())
        .unwrap_or(0.0);
    let mut last = first;
    for v in values.iter_mut() {
        if v.is_finite() {
            last = *v;
        } else {
            *v = last;
        }
    }
}

fn hold_text(tag: &str, hold: quality::Hold, lines: &[usize], sample_time: f64) -> String {
    let first = hold.first_update.and_then(|r| lines.get(r)).map_or_else(
        || "no update found".to_owned(),
        |l| format!("first update on line {l}"),
    );
    format!(
        "changes only every {} samples ({} time units; {first}, then every {} rows{}): a \
         sample-and-hold analyzer. Declare its period with `[data.hold] \"{tag}\" = {}` (one \
         sample time: not held)",
        hold.period,
        hold.period as f64 * sample_time,
        hold.period,
        if hold.declared {
            ", as declared in [data.hold]"
        } else {
            ", detected"
        },
        hold.period as f64 * sample_time,
    )
}

fn untested_reason(tag: &str, why: Untestable, lines: &[usize], sample_time: f64) -> String {
    match why {
        Untestable::Constant => {
            "constant over the analysed window (a frozen or stale tag, or the analyzer out of \
             service): its channels were not tested"
                .to_owned()
        }
        Untestable::Held(hold) => format!(
            "{}; every regression needs a measurement at every sample (between updates `ds` \
             carries the plant's response to recent inputs), so its channels were not tested",
            hold_text(tag, hold, lines, sample_time)
        ),
    }
}

/// One line per column with findings: the counts per kind, and the hold.
fn summary(screen: &Screen, lines: &[usize], sample_time: f64) -> Vec<String> {
    screen
        .columns
        .iter()
        .filter(|c| !c.counts.is_empty() || c.hold.is_some() || c.untestable.is_some())
        .map(|c| {
            let mut parts: Vec<String> = c
                .counts
                .iter()
                .map(|(kind, n)| format!("{n} {}", kind.name()))
                .collect();
            if c.untestable == Some(Untestable::Constant) {
                parts.push("constant".to_owned());
            }
            if let Some(hold) = c.hold {
                parts.push(format!(
                    "held: {}",
                    hold_text(&c.name, hold, lines, sample_time)
                ));
            }
            format!(
                "{}: {} ({:.1} % of {} cells screened)",
                c.name,
                parts.join(", "),
                100.0 * c.screened_share(),
                c.rows
            )
        })
        .collect()
}
