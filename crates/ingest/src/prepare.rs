//! A data set made ready for the methods — screened, put on the sample grid
//! when `[data] resample` asks, split into segments with its `ds` — and the
//! diagnosis of one (with a baseline) with every note a user should read, the
//! same for every front.

use scenarios::{ModelSpec, Report, UntestedOutput, Window};

use crate::{IngestError, Recorded, Result};

/// A data set read, screened, resampled, split into segments, with its ds.
#[derive(Debug)]
pub struct Prepared {
    /// The name of the data set in messages (a file's path, `standard input`).
    pub name: String,
    /// The rows (the resampled grid when `[data] resample` is set) and the
    /// reader's notes.
    pub recorded: Recorded,
    /// The data screen's findings: flagged cells, outputs not tested or weakened.
    pub screen: scenarios::ScreenOutcome,
    /// The analysed window: segments and their ds.
    pub window: Window,
    /// The segments, gaps and resampling, as the report gives them.
    pub record: scenarios::RecordReport,
}

/// Screens `recorded` (its cell flags and the model's `[data]` checks), puts it
/// on the sample grid (`[data] resample`; an output whose data were mostly
/// filled in is weakened), then splits it into segments and computes ds after
/// dropping the first `skip` rows. `name` names the data set in errors.
pub fn prepare(
    mut recorded: Recorded,
    name: &str,
    model: &ModelSpec,
    skip: usize,
) -> Result<Prepared> {
    let rows = recorded.data.lines.len();
    if skip >= rows {
        return Err(IngestError::new(format!(
            "{name}: --skip {skip} drops every row (the data have {rows} rows)"
        )));
    }
    let flags = std::mem::take(&mut recorded.flags);
    let in_data = |err: &dyn std::fmt::Display| IngestError::new(format!("{name}: {err}"));
    let mut screen =
        scenarios::screen_record(model, &mut recorded.data, flags).map_err(|e| in_data(&e))?;
    let resampled = scenarios::grid_record(model, &recorded.data).map_err(|e| in_data(&e))?;
    if let Some((_, resample)) = &resampled {
        // The grid replaces the rows: the ds CSV gives each sample's grid time
        // (model time units) beside the line of the row at or before it.
        recorded.time_name = Some("grid_time".to_owned());
        recorded.notes.push(resample_note(resample, model));
        let names: Vec<&str> = model
            .input_names
            .iter()
            .chain(&model.output_names)
            .map(String::as_str)
            .collect();
        for weak in scenarios::interpolation_verdicts(
            resample,
            &names,
            model.output_names.len(),
            model.data.max_interpolated_share,
        ) {
            add_once(&mut screen.verdicts.weakened, weak);
        }
    }
    let (grid, resample) = resampled.unzip();
    if let Some(grid) = grid {
        recorded.data = grid;
    }
    let (window, mut record) =
        scenarios::segment_record(model, &recorded.data, &scenarios::RecordOptions { skip })
            .map_err(|e| in_data(&e))?;
    record.resampled = resample;
    Ok(Prepared {
        name: name.to_owned(),
        recorded,
        screen,
        window,
        record,
    })
}

/// What resampling did, in one note: rows moved, made and unused, and how the
/// made samples were filled.
fn resample_note(report: &scenarios::ResampleReport, model: &ModelSpec) -> String {
    let mut note = format!(
        "put on the model's grid ([data] resample = \"{}\"): {} rows → {} samples, {} made \
         ({:.1} %), {} gaps longer than max_gap = {}",
        match report.method {
            scenarios::Resample::Hold => "hold",
            _ => "linear",
        },
        report.rows,
        report.samples,
        report.interpolated,
        100.0 * report.interpolated as f64 / report.samples.max(1) as f64,
        report.gaps,
        report.max_gap
    );
    if report.moved_rows > 0 {
        note.push_str(&format!(
            "; {} rows taken as the sample of their nearest grid time (moved by up to {:.3} \
             time units)",
            report.moved_rows, report.largest_move
        ));
    }
    if report.unused_rows > 0 {
        note.push_str(&format!(
            "; {} rows not used (another row was nearer their grid time)",
            report.unused_rows
        ));
    }
    if report.interpolated > 0 && report.method == scenarios::Resample::Linear {
        note.push_str(
            "; made samples: each input its conditional expectation given its observed \
             samples (an AR model fitted to them), each output the model's path plus the line \
             of its residual",
        );
        match &report.input_feedback {
            Some(scenarios::InputFeedback::None { smallest_p }) => note.push_str(&format!(
                "; no output's past predicts an input (smallest p = {smallest_p:.2}), so the \
                 fill is sound for the tests"
            )),
            Some(scenarios::InputFeedback::Found {
                input,
                output,
                p_value,
            }) => {
                let name =
                    |names: &[String], k: usize| names.get(k - 1).cloned().unwrap_or_default();
                note.push_str(&format!(
                    "; {}'s past predicts {} (p = {p_value:.1e}: a controller in the loop)",
                    name(&model.output_names, *output),
                    name(&model.input_names, *input)
                ));
            }
            _ => note.push_str("; the inputs could not be tested for feedback"),
        }
    }
    note
}

/// `verdict` unless its output already has one.
fn add_once(verdicts: &mut Vec<UntestedOutput>, verdict: UntestedOutput) {
    if !verdicts.iter().any(|v| v.output == verdict.output) {
        verdicts.push(verdict);
    }
}

/// The diagnosis of `data` (with `baseline`, a period when the model was
/// good): an output the screen made untestable, or weakened, in either data set
/// is so in the report; the notes are the reader's and the screen's of each
/// data set, then the methods'; the report's segments and quality rows are
/// filled in. The fronts add the files and their own settings.
pub fn diagnose(model: &ModelSpec, data: &Prepared, baseline: Option<&Prepared>) -> Result<Report> {
    let mut verdicts = data.screen.verdicts.clone();
    if let Some(b) = baseline {
        for u in &b.screen.verdicts.untested {
            add_once(
                &mut verdicts.untested,
                UntestedOutput {
                    output: u.output,
                    reason: format!("in the baseline, {}", u.reason),
                },
            );
        }
        for w in &b.screen.verdicts.weakened {
            add_once(
                &mut verdicts.weakened,
                UntestedOutput {
                    output: w.output,
                    reason: format!("in the baseline, {}", w.reason),
                },
            );
        }
    }
    let mut report =
        scenarios::diagnose_screened(model, &data.window, baseline.map(|b| &b.window), &verdicts)
            .map_err(|err| {
            let names = match baseline {
                Some(b) => format!("{} with baseline {}", data.name, b.name),
                None => data.name.clone(),
            };
            IngestError::new(format!("{names}: {err}"))
        })?;
    let mut notes = Vec::new();
    for set in std::iter::once(data).chain(baseline) {
        notes.extend(set.recorded.notes.iter().cloned());
        notes.extend(
            set.screen
                .summary
                .iter()
                .map(|line| format!("{}: screen: {line}", set.name)),
        );
    }
    notes.append(&mut report.notes);
    report.notes = notes;
    report.settings.settling_samples = Some(data.record.settling_samples);
    report.segments = Some(scenarios::SegmentsReport {
        data: data.record.clone(),
        baseline: baseline.map(|b| b.record.clone()),
    });
    report.quality = Some(data.screen.screen.rows.clone());
    Ok(report)
}
