//! Recorded (historian) data: time stamps, gaps and missing values become
//! segments, each simulated from its own steady state (SPEC §2.6 on real data).
//!
//! Rows are the data rows of a file, in order. A row with a non-finite value in a
//! used column (a missing, empty or non-numeric cell, read as NaN) is unusable; a
//! step between time stamps of more than 1.5 sample times is a gap. Both end a
//! segment. In each segment the model is simulated from the steady state of the
//! segment's first input sample, so `ds` holds the operating point's offset, the
//! mismatch and the noise, and no start-up ramp. The first `settling` samples of
//! each segment are dropped (what the steady-state start cannot know: the plant's
//! real state, which depends on inputs before the segment); so are the rows before
//! `skip`. A segment with fewer than `2 L` rows left (`L` the largest lag) is
//! dropped as too short.

use std::ops::Range;

use causality::Segments;
use plant::InitialCondition;
use serde::Serialize;

use crate::error::ScenarioError;
use crate::format::ModelSpec;
use crate::window::Window;

mod fill;
pub use fill::InputFeedback;
mod resample;
mod screen;
mod stamps;

use stamps::check_time;

pub use resample::{
    MAX_GAP_SAMPLE_TIMES, MAX_INTERPOLATED_SHARE, Resample, ResampleReport, grid_record,
    interpolation_verdicts, resample_record,
};
pub use screen::{ScreenOutcome, ScreenVerdicts, UntestedOutput, screen_record, screen_settings};

/// A step between stamps above this many sample times is a gap.
pub const GAP_FACTOR: f64 = 1.5;
/// A step between stamps below this many sample times is irregular sampling.
pub const IRREGULAR_FACTOR: f64 = 0.5;
/// The data's median interval must equal `sample_time` within this fraction.
pub const INTERVAL_TOLERANCE: f64 = 0.01;

/// The rows of a data file, as read: every used column, NaN where a cell was
/// missing or not a number.
#[derive(Debug, Clone, Default)]
pub struct RecordedData {
    /// Time of each row in the model's time unit, when the file has a time column.
    pub time: Option<Vec<f64>>,
    /// The time column's cell of each row as written, for messages (which quote
    /// a stamp as the user wrote it, never as seconds); `None`: the numbers of
    /// `time` are quoted.
    pub time_text: Option<Vec<String>>,
    /// `u_j` per row, `[input][row]`.
    pub inputs: Vec<Vec<f64>>,
    /// `y_i` per row, `[output][row]`.
    pub outputs: Vec<Vec<f64>>,
    /// The file line of each row (1-based; the header is line 1), for messages.
    pub lines: Vec<usize>,
}

/// How recorded rows become the analysis window.
#[derive(Debug, Clone, Copy, Default)]
pub struct RecordOptions {
    /// Rows dropped at the start of the record (after `ds` is computed).
    pub skip: usize,
}

/// One segment of a record, in rows and file lines.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SegmentReport {
    /// First file line of the segment (before the settling time is dropped).
    pub first_line: usize,
    /// Last file line.
    pub last_line: usize,
    /// Time of the first row, when the file has stamps.
    pub first_time: Option<f64>,
    /// Time of the last row.
    pub last_time: Option<f64>,
    /// The first row's stamp as the data write it (a file's cell, a table's
    /// time in ISO 8601); absent without stamps or on a resampled grid.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_stamp: Option<String>,
    /// The last row's stamp.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub last_stamp: Option<String>,
    /// Rows of the segment.
    pub rows: usize,
    /// Rows analysed (after the settling time and `--skip`); 0 when dropped.
    pub rows_used: usize,
}

/// Rows lost, by reason.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize)]
pub struct RowsLost {
    /// Rows with a missing or non-numeric value in a used column.
    pub missing_value: usize,
    /// Samples missing from gaps in the time stamps (rows that are not in the file).
    pub gap_samples: usize,
    /// Rows dropped as settling time at the start of the segments.
    pub settling: usize,
    /// Rows dropped by `--skip` (beyond the settling time).
    pub skip: usize,
    /// Rows of segments too short to analyse.
    pub short_segments: usize,
}

/// What the segmentation did to one file.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct RecordReport {
    /// Data rows read.
    pub rows: usize,
    /// Rows analysed.
    pub rows_used: usize,
    /// Settling time dropped at each segment start, in samples.
    pub settling_samples: usize,
    /// Minimum rows a segment needs after the drops (`2 L`).
    pub min_segment_rows: usize,
    /// Segments analysed.
    pub used: Vec<SegmentReport>,
    /// Segments dropped as too short.
    pub dropped: Vec<SegmentReport>,
    /// Rows lost, by reason.
    pub lost: RowsLost,
    /// Outputs (1-based) with an integrating channel, whose `ds` was detrended per
    /// segment (the integrator's balance point is unknown); absent when none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub detrended_outputs: Vec<usize>,
    /// What `[data] resample` did (absent for `none`; set by the caller of
    /// [`grid_record`]): the rows of the file put on the model's grid; `rows` and
    /// every count above are then grid samples.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub resampled: Option<ResampleReport>,
}

/// Subtracts the least-squares line `a + b k` from `series`.
///
/// An output with an integrating channel has no steady state: simulated from the
/// segment's first input, the model's integral starts at zero and ramps by
/// `slope × (u_j(0) − u_balance)` wherever `u_j(0)` is not the (unknown) input at
/// which the real level stands still, so `ds` carries a line besides the noise and
/// the mismatch. The line is removed; differencing instead is not used, since with
/// stationary output noise `Δds` depends on the level `v(k−1)`, which the
/// controller's past inputs know about (a spurious `u → Δds` causality).
fn remove_line(series: &mut [f64]) {
    let n = series.len();
    if n < 2 {
        return;
    }
    let centre = (n as f64 - 1.0) / 2.0;
    let mean = series.iter().sum::<f64>() / n as f64;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (k, y) in series.iter().enumerate() {
        let x = k as f64 - centre;
        sxy += x * (y - mean);
        sxx += x * x;
    }
    let slope = sxy / sxx;
    for (k, y) in series.iter_mut().enumerate() {
        *y -= mean + slope * (k as f64 - centre);
    }
}

fn data_error(message: String) -> ScenarioError {
    ScenarioError::Data(message)
}

/// Splits `record` into segments, computes `ds` in each from its own steady state,
/// and drops settling time, `skip` and short segments. Errors (exit code 2 in
/// `mpm`) for bad stamps, a wrong interval, or no usable segment.
pub fn segment_record(
    model: &ModelSpec,
    record: &RecordedData,
    options: &RecordOptions,
) -> Result<(Window, RecordReport), ScenarioError> {
    let sample_time = model.matrix.sample_time();
    let rows = record.lines.len();
    let n_u = model.matrix.inputs();
    let n_y = model.matrix.outputs();
    if record.inputs.len() != n_u
        || record.outputs.len() != n_y
        || record
            .inputs
            .iter()
            .chain(&record.outputs)
            .any(|s| s.len() != rows)
        || record.time.as_ref().is_some_and(|t| t.len() != rows)
        || record.time_text.as_ref().is_some_and(|t| t.len() != rows)
    {
        return Err(data_error(
            "recorded data: every column must have one value per row".to_owned(),
        ));
    }
    let breaks = match &record.time {
        Some(time) => check_time(
            time,
            record.time_text.as_deref(),
            &record.lines,
            sample_time,
            model.analysis.time_unit_seconds,
        )?,
        None => Vec::new(),
    };
    let usable = |r: usize| {
        record
            .inputs
            .iter()
            .chain(&record.outputs)
            .all(|s| s[r].is_finite())
    };
    let mut report = RecordReport {
        rows,
        ..RecordReport::default()
    };
    // Saturating: stamps near 1e19 make gaps of that many samples.
    report.lost.gap_samples = breaks
        .iter()
        .fold(0usize, |sum, &(_, m)| sum.saturating_add(m));
    let mut raw_segments: Vec<Range<usize>> = Vec::new();
    let mut open: Option<usize> = None;
    let mut next_break = breaks.iter().peekable();
    for r in 0..rows {
        let is_break = next_break.peek().is_some_and(|&&(b, _)| b == r);
        if is_break {
            next_break.next();
            if let Some(a) = open.take() {
                raw_segments.push(a..r);
            }
        }
        if usable(r) {
            open.get_or_insert(r);
        } else {
            report.lost.missing_value += 1;
            if let Some(a) = open.take() {
                raw_segments.push(a..r);
            }
        }
    }
    if let Some(a) = open {
        raw_segments.push(a..rows);
    }

    let settling = model.settling_samples();
    let nominal_lags = model.matrix.discretize().nominal_lags();
    let largest_lag = causality::largest_lag(&model.analysis.granger, &nominal_lags);
    let min_rows = 2 * largest_lag;
    report.settling_samples = settling;
    report.min_segment_rows = min_rows;
    report.detrended_outputs = (0..n_y)
        .filter(|&i| model.matrix.output_integrates(i))
        .map(|i| i + 1)
        .collect();

    let discrete = model.matrix.discretize();
    let mut inputs = vec![vec![0.0; rows]; n_u];
    let mut disturbance = vec![vec![0.0; rows]; n_y];
    let mut kept: Vec<Range<usize>> = Vec::new();
    for range in raw_segments {
        // Saturating: a settling time of 1e30 is usize::MAX samples.
        let settled_end = range.start.saturating_add(settling).min(range.end);
        let first_kept = settled_end.max(options.skip).min(range.end);
        let settled = settled_end - range.start;
        let skipped = first_kept - range.start - settled.min(first_kept - range.start);
        let segment = SegmentReport {
            first_line: record.lines[range.start],
            last_line: record.lines[range.end - 1],
            first_time: record.time.as_ref().map(|t| t[range.start]),
            last_time: record.time.as_ref().map(|t| t[range.end - 1]),
            first_stamp: record.time_text.as_ref().map(|t| t[range.start].clone()),
            last_stamp: record.time_text.as_ref().map(|t| t[range.end - 1].clone()),
            rows: range.len(),
            rows_used: range.end - first_kept,
        };
        if range.end - first_kept < min_rows {
            report.lost.short_segments += range.len();
            report.dropped.push(SegmentReport {
                rows_used: 0,
                ..segment
            });
            continue;
        }
        report.lost.settling += settled.min(first_kept - range.start);
        report.lost.skip += skipped;
        let seg_inputs: Vec<Vec<f64>> = record
            .inputs
            .iter()
            .map(|s| s[range.clone()].to_vec())
            .collect();
        let seg_outputs: Vec<Vec<f64>> = record
            .outputs
            .iter()
            .map(|s| s[range.clone()].to_vec())
            .collect();
        let ds = plant::estimated_disturbance_from(
            &discrete,
            &seg_inputs,
            &seg_outputs,
            InitialCondition::SteadyAtFirstInput,
        )?;
        let offset = first_kept - range.start;
        let mut ds = ds;
        for (i, series) in ds.iter_mut().enumerate() {
            if model.matrix.output_integrates(i) {
                remove_line(&mut series[offset..]);
            }
        }
        for (whole, part) in inputs.iter_mut().zip(&seg_inputs) {
            whole[first_kept..range.end].copy_from_slice(&part[offset..]);
        }
        for (whole, part) in disturbance.iter_mut().zip(&ds) {
            whole[first_kept..range.end].copy_from_slice(&part[offset..]);
        }
        report.rows_used += segment.rows_used;
        report.used.push(segment);
        kept.push(first_kept..range.end);
    }
    if kept.is_empty() {
        return Err(data_error(format!(
            "no usable segment: {} rows read, {} with a missing or non-numeric value, {} \
             samples missing in gaps; {} segments were shorter than the {min_rows} rows a \
             segment needs after dropping its first {settling} samples (settling time) and \
             the first {} rows of the file (--skip)",
            rows,
            report.lost.missing_value,
            report.lost.gap_samples,
            report.dropped.len(),
            options.skip
        )));
    }
    let segments = Segments::new(kept, rows).map_err(|e| ScenarioError::Causality(e.into()))?;
    Ok((
        Window {
            inputs,
            disturbance,
            segments,
        },
        report,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> ModelSpec {
        ModelSpec::from_toml(
            "sample_time = 1.0\n[model]\ninputs = [\"u1\"]\noutputs = [\"y1\"]\n\
             gain = [[2.0]]\ntau = [[3.0]]\ndelay = [[1.0]]\n\
             [analysis]\nmax_order = 2\ntest_order = 2\nsettling_time = 4.0\n",
            "m",
        )
        .unwrap()
    }

    fn record(rows: usize) -> RecordedData {
        RecordedData {
            time: Some((0..rows).map(|r| r as f64).collect()),
            time_text: None,
            inputs: vec![(0..rows).map(|r| (r as f64 * 0.7).sin()).collect()],
            outputs: vec![(0..rows).map(|r| (r as f64 * 0.3).cos()).collect()],
            lines: (2..rows + 2).collect(),
        }
    }

    #[test]
    fn missing_values_and_gaps_split_segments_and_settling_is_dropped() {
        let mut data = record(60);
        data.outputs[0][20] = f64::NAN;
        // A gap of 3 missing samples before row 40.
        for t in data.time.as_mut().unwrap()[40..].iter_mut() {
            *t += 3.0;
        }
        let model = model();
        // L = max(2, s + 1) = 3 (d = 1, s = 2): a segment needs 6 rows after
        // dropping its first 4.
        let (window, report) = segment_record(&model, &data, &RecordOptions { skip: 0 }).unwrap();
        assert_eq!(window.segments.ranges(), &[4..20, 25..40, 44..60]);
        assert_eq!(report.lost.missing_value, 1);
        assert_eq!(report.lost.gap_samples, 3);
        assert_eq!(report.lost.settling, 12);
        assert_eq!(report.used[1].first_line, 23);
        assert_eq!(report.rows_used, 16 + 15 + 16);
        // --skip reaching into the second segment.
        let (window, report) = segment_record(&model, &data, &RecordOptions { skip: 30 }).unwrap();
        assert_eq!(window.segments.ranges(), &[30..40, 44..60]);
        assert_eq!(report.dropped.len(), 1);
        assert_eq!(report.lost.short_segments, 20);
    }

    #[test]
    fn each_segment_starts_from_its_own_steady_state() {
        let model = model();
        let mut data = record(40);
        // A held input: the steady-state start makes ds = y − K u exactly.
        data.inputs[0].iter_mut().for_each(|u| *u = 5.0);
        data.outputs[0].iter_mut().for_each(|y| *y = 11.0);
        data.outputs[0][15] = f64::NAN;
        let (window, _) = segment_record(&model, &data, &RecordOptions::default()).unwrap();
        for range in window.segments.ranges() {
            for &ds in &window.disturbance[0][range.clone()] {
                assert!((ds - 1.0).abs() < 1e-12, "{ds}");
            }
        }
    }

    #[test]
    fn bad_stamps_and_wrong_intervals_are_refused() {
        let model = model();
        let mut data = record(30);
        data.time.as_mut().unwrap()[10] = 9.0;
        let err = segment_record(&model, &data, &RecordOptions::default()).unwrap_err();
        assert!(err.to_string().contains("line 12"), "{err}");
        assert!(err.to_string().contains("repeats"), "{err}");
        // With the cells as written, both stamps are quoted so, never as seconds.
        let mut data = record(30);
        data.time_text = Some((0..30).map(|r| format!("01.03.2026 00:{r:02}")).collect());
        data.time.as_mut().unwrap()[10] = 8.5;
        let err = segment_record(&model, &data, &RecordOptions::default())
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(
                "line 12: time stamp `01.03.2026 00:10` is before `01.03.2026 00:09` on line 11"
            ),
            "{err}"
        );
        let mut data = record(30);
        data.time_text = Some((0..30).map(|r| format!("t{r}")).collect());
        data.time.as_mut().unwrap()[10] = 9.25;
        let err = segment_record(&model, &data, &RecordOptions::default())
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("line 12: time stamp `t10` is only 0.25 time units after `t9` on line 11"),
            "{err}"
        );
        let mut data = record(30);
        data.time
            .as_mut()
            .unwrap()
            .iter_mut()
            .for_each(|t| *t *= 2.0);
        let err = segment_record(&model, &data, &RecordOptions::default()).unwrap_err();
        let text = err.to_string();
        assert!(
            text.contains("every 2 time units") && text.contains("sample_time is 1"),
            "{text}"
        );
        let mut data = record(30);
        data.outputs[0]
            .iter_mut()
            .step_by(5)
            .for_each(|y| *y = f64::NAN);
        let err = segment_record(&model, &data, &RecordOptions::default()).unwrap_err();
        assert!(err.to_string().contains("no usable segment"), "{err}");
    }
}
