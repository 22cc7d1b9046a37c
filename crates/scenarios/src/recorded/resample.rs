//! Recorded rows put on the model's sampling grid (`[data] resample`): the
//! stamps of a historian export are often not the controller's grid —
//! compressed (stored only when a value moved), jittered by the scan, or with
//! rows missing. Each grid time `g · Ts` between two rows at most `max_gap`
//! apart takes its values from those rows, linearly or by holding the earlier
//! row; a longer step is a gap, and no grid sample is made inside it (the
//! segmentation then breaks there, as for any gap).
//!
//! A cell that is missing (NaN: empty, a status string, or removed by the
//! screen) stays missing: a grid sample needs every value it is made from, so
//! bad cells are never smeared into their neighbours.

use serde::Serialize;

use super::screen::UntestedOutput;
use super::{RecordedData, data_error};
use crate::error::ScenarioError;
use crate::format::ModelSpec;

/// How recorded rows become samples on the model's grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Resample {
    /// The rows are the samples: they must be `sample_time` apart (gaps allowed).
    #[default]
    None,
    /// Each grid sample is the line between the rows before and after it.
    Linear,
    /// Each grid sample is the row at or before it (a zero-order hold).
    Hold,
}

impl Resample {
    /// The method a `[data] resample` value names.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "none" => Some(Self::None),
            "linear" => Some(Self::Linear),
            "hold" => Some(Self::Hold),
            _ => None,
        }
    }
}

/// Default of `[data] max_gap`, in sample times: a step between rows of up to
/// this is filled; a longer one is a gap.
pub const MAX_GAP_SAMPLE_TIMES: f64 = 5.0;

/// Default of `[data] max_interpolated_share`: above this share of grid samples
/// made (not on a stamp) in an output's column or in any input's, the output gets
/// no confident location. Measured (`crates/mpm/tests/it/resample.rs`): the
/// interpolation error of an input, `u_grid − u_true`, reaches `ds` through the
/// model as `−G (u_grid − u_true)`, a function of the input's own history, which
/// the Granger tests read as causality: 10 % missing rows filled linearly, ±20 s
/// jitter on one-minute rows or compressed stamps located healthy channels in
/// 10 of 10 seeds.
pub const MAX_INTERPOLATED_SHARE: f64 = 0.01;

/// A grid time within this fraction of a sample time of a row's stamp is that
/// row's sample (copied, not interpolated).
const ON_STAMP: f64 = 1e-6;

/// What resampling did to one file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResampleReport {
    /// `linear` or `hold`.
    pub method: Resample,
    /// The longest step filled, in the model's time unit.
    pub max_gap: f64,
    /// Rows of the file.
    pub rows: usize,
    /// Samples on the grid.
    pub samples: usize,
    /// Grid samples not at a row's stamp (made from two rows, or held).
    pub interpolated: usize,
    /// Per column (inputs, then outputs, in model order): grid samples of that
    /// column made by interpolation or hold and not missing.
    pub interpolated_per_column: Vec<usize>,
    /// Steps longer than `max_gap` (each breaks a segment).
    pub gaps: usize,
}

/// `record` put on the grid when `[data] resample` asks for it (`None` for
/// `none`): the default `max_gap` applied.
pub fn grid_record(
    model: &ModelSpec,
    record: &RecordedData,
) -> Result<Option<(RecordedData, ResampleReport)>, ScenarioError> {
    let sample_time = model.matrix.sample_time();
    match model.data.resample {
        Resample::None => Ok(None),
        method => {
            let max_gap = model
                .data
                .max_gap
                .unwrap_or(MAX_GAP_SAMPLE_TIMES * sample_time);
            resample_record(record, sample_time, method, max_gap).map(Some)
        }
    }
}

/// The outputs resampling leaves with no confident location: every output when
/// an input's column has more than `max_share` of its grid samples made, else
/// each output whose own column has. `names`: the model's inputs, then outputs.
pub fn interpolation_verdicts(
    report: &ResampleReport,
    names: &[&str],
    outputs: usize,
    max_share: f64,
) -> Vec<UntestedOutput> {
    let n_u = names.len().saturating_sub(outputs);
    let share = |c: usize| report.interpolated_per_column[c] as f64 / report.samples.max(1) as f64;
    let over = |c: usize| share(c) > max_share;
    let why = |c: usize, whom: &str| {
        format!(
            "{:.1} % of {}'s grid samples are interpolated or held (more than [data] \
             max_interpolated_share = {} %){whom}: an interpolation error reaches ds as a \
             function of the input's history, which the tests read as causality; no verdict \
             on it is `located`",
            100.0 * share(c),
            names[c],
            100.0 * max_share
        )
    };
    if let Some(c) = (0..n_u.min(report.interpolated_per_column.len())).find(|&c| over(c)) {
        return (0..outputs)
            .map(|output| UntestedOutput {
                output,
                reason: why(c, ", an input of every output"),
            })
            .collect();
    }
    (0..outputs)
        .filter(|&i| n_u + i < report.interpolated_per_column.len() && over(n_u + i))
        .map(|output| UntestedOutput {
            output,
            reason: why(n_u + output, ""),
        })
        .collect()
}

/// The longest record the grid may hold (as for simulations).
const MAX_GRID_SAMPLES: usize = crate::format::MAX_SIMULATED_SAMPLES;

/// `record` on the grid of `sample_time` (grid times `g · sample_time`, the
/// first at or after the first stamp). `record.time` must be present and
/// increasing. A grid sample's line is the line of the row at or before it; it has
/// no `time_text` (its stamp is the grid time, quoted as a number).
pub fn resample_record(
    record: &RecordedData,
    sample_time: f64,
    method: Resample,
    max_gap: f64,
) -> Result<(RecordedData, ResampleReport), ScenarioError> {
    let Some(time) = record.time.as_deref() else {
        return Err(data_error(
            "[data] resample needs a time column: the file has none".to_owned(),
        ));
    };
    let rows = time.len();
    if method == Resample::None {
        return Err(data_error(
            "resample: `none` keeps the rows as they are; nothing to put on a grid".to_owned(),
        ));
    }
    if !(sample_time > 0.0 && sample_time.is_finite()) {
        return Err(data_error(format!(
            "resample: sample_time {sample_time} is not a positive number"
        )));
    }
    if !(max_gap >= sample_time && max_gap.is_finite()) {
        return Err(data_error(format!(
            "resample: max_gap {max_gap} must be at least sample_time ({sample_time})"
        )));
    }
    for r in 1..rows {
        if time[r].partial_cmp(&time[r - 1]) != Some(std::cmp::Ordering::Greater) {
            return Err(data_error(format!(
                "line {}: time stamp {} is not after the one on line {} ({}); resampling needs \
                 increasing stamps",
                record.lines[r],
                time[r],
                record.lines[r - 1],
                time[r - 1]
            )));
        }
    }
    let columns: Vec<&[f64]> = record
        .inputs
        .iter()
        .chain(&record.outputs)
        .map(Vec::as_slice)
        .collect();
    let tolerance = ON_STAMP * sample_time;
    // Grid indices as f64, exact below 2^52: stamps of date-times in minutes
    // since 1970 are ~3e7.
    const LARGEST_INDEX: f64 = 4_503_599_627_370_496.0; // 2^52
    if let Some(r) = (0..rows).find(|&r| {
        (time[r] / sample_time).abs().partial_cmp(&LARGEST_INDEX) != Some(std::cmp::Ordering::Less)
    }) {
        return Err(data_error(format!(
            "line {}: time stamp {} is too large to put on a grid of sample_time {sample_time}",
            record.lines[r], time[r]
        )));
    }
    // The first grid index at or after `t`.
    let first_at = |t: f64| ((t - tolerance) / sample_time).ceil();
    // The grid indices `from..to` row `r` makes, and the row after it unless a
    // gap follows: up to (not at) the next row's stamp; for the last row and a
    // row before a gap, only a grid time on its own stamp.
    let span = |r: usize| -> (f64, f64, Option<usize>) {
        let from = first_at(time[r]);
        let next = (r + 1 < rows && time[r + 1] - time[r] <= max_gap).then_some(r + 1);
        let to = match next {
            Some(b) => first_at(time[b]),
            None if from * sample_time - time[r] <= tolerance => from + 1.0,
            None => from,
        };
        (from, to.max(from), next)
    };
    // Count first: the grid of a sparse record can be much longer than it.
    let samples: f64 = (0..rows)
        .map(|r| {
            let (from, to, _) = span(r);
            to - from
        })
        .sum();
    let gaps = (1..rows)
        .filter(|&r| time[r] - time[r - 1] > max_gap)
        .count();
    if samples > MAX_GRID_SAMPLES as f64 {
        return Err(data_error(format!(
            "resample: {rows} rows make {samples} grid samples at sample_time {sample_time}, \
             more than the {MAX_GRID_SAMPLES} a record may hold"
        )));
    }
    let capacity = samples as usize;
    let mut grid_time = Vec::with_capacity(capacity);
    let mut out = RecordedData {
        time: None,
        // Grid times are quoted as the numbers of `time` (model time units).
        time_text: None,
        inputs: vec![Vec::with_capacity(capacity); record.inputs.len()],
        outputs: vec![Vec::with_capacity(capacity); record.outputs.len()],
        lines: Vec::with_capacity(capacity),
    };
    let mut report = ResampleReport {
        method,
        max_gap,
        rows,
        samples: 0,
        interpolated: 0,
        interpolated_per_column: vec![0; columns.len()],
        gaps,
    };
    let n_u = record.inputs.len();
    for r in 0..rows {
        let t_a = time[r];
        let (from, to, next) = span(r);
        let mut g = from;
        while g < to {
            let t = g * sample_time;
            let on_a = (t - t_a).abs() <= tolerance;
            grid_time.push(t);
            out.lines.push(record.lines[r]);
            if !on_a {
                report.interpolated += 1;
            }
            for (c, column) in columns.iter().enumerate() {
                let value = match (on_a, method, next) {
                    (false, Resample::Linear, Some(b)) => {
                        let w = (t - t_a) / (time[b] - t_a);
                        column[r] + w * (column[b] - column[r])
                    }
                    _ => column[r],
                };
                if !on_a && value.is_finite() {
                    report.interpolated_per_column[c] += 1;
                }
                if c < n_u {
                    out.inputs[c].push(value);
                } else {
                    out.outputs[c - n_u].push(value);
                }
            }
            g += 1.0;
        }
    }
    out.time = Some(grid_time);
    report.samples = out.lines.len();
    Ok((out, report))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bit-equal: the values are copied or exact.
    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits()
    }

    fn record(time: &[f64], u: &[f64]) -> RecordedData {
        RecordedData {
            time: Some(time.to_vec()),
            time_text: None,
            inputs: vec![u.to_vec()],
            outputs: vec![u.iter().map(|x| -x).collect()],
            lines: (2..time.len() + 2).collect(),
        }
    }

    #[test]
    fn jittered_stamps_are_put_on_the_grid_by_the_line_between_rows() {
        // u = 2 t at every stamp: on the grid the line gives exactly 2 g.
        let time = [0.2, 0.9, 2.1, 3.0];
        let u: Vec<f64> = time.iter().map(|t| 2.0 * t).collect();
        let (grid, report) =
            resample_record(&record(&time, &u), 1.0, Resample::Linear, 5.0).unwrap();
        assert_eq!(grid.time.as_deref(), Some(&[1.0, 2.0, 3.0][..]));
        for (got, want) in grid.inputs[0].iter().zip([2.0, 4.0, 6.0]) {
            assert!((got - want).abs() < 1e-12, "{got} {want}");
        }
        assert!(same(grid.outputs[0][1], -grid.inputs[0][1]));
        // g = 1 and 2 lie after the row of line 3 (t = 0.9); g = 3 is line 5's.
        assert_eq!(grid.lines, [3, 3, 5]);
        assert_eq!(report.samples, 3);
        assert_eq!(report.rows, 4);
        assert_eq!(report.interpolated, 2);
        assert_eq!(report.interpolated_per_column, [2, 2]);
        assert_eq!(report.gaps, 0);
    }

    #[test]
    fn hold_takes_the_row_at_or_before_each_grid_time() {
        let time = [0.2, 0.9, 2.1, 3.0];
        let u = [1.0, 5.0, 7.0, 9.0];
        let (grid, report) = resample_record(&record(&time, &u), 1.0, Resample::Hold, 5.0).unwrap();
        assert_eq!(grid.inputs[0], [5.0, 5.0, 9.0]);
        assert_eq!(report.interpolated, 2);
    }

    #[test]
    fn a_missing_row_is_filled_and_a_long_step_is_a_gap() {
        // Rows at 0, 1, 3, 4 (the row of 2 missing), then a 6-unit hole to 10.
        let time = [0.0, 1.0, 3.0, 4.0, 10.0, 11.0];
        let u = [0.0, 1.0, 5.0, 6.0, 7.0, 8.0];
        let (grid, report) =
            resample_record(&record(&time, &u), 1.0, Resample::Linear, 5.0).unwrap();
        assert_eq!(
            grid.time.as_deref(),
            Some(&[0.0, 1.0, 2.0, 3.0, 4.0, 10.0, 11.0][..])
        );
        assert_eq!(grid.inputs[0], [0.0, 1.0, 3.0, 5.0, 6.0, 7.0, 8.0]);
        assert_eq!(report.gaps, 1);
        assert_eq!(report.interpolated, 1);
        // A max_gap of 6 fills the hole too.
        let (grid, report) =
            resample_record(&record(&time, &u), 1.0, Resample::Linear, 6.0).unwrap();
        assert_eq!(grid.lines.len(), 12);
        assert_eq!(report.gaps, 0);
        assert_eq!(report.interpolated, 6);
        assert!((grid.inputs[0][7] - (6.0 + 3.0 / 6.0)).abs() < 1e-12);
    }

    #[test]
    fn a_missing_cell_stays_missing_and_is_not_counted() {
        let time = [0.0, 1.5, 3.0];
        let u = [0.0, f64::NAN, 3.0];
        let (grid, report) =
            resample_record(&record(&time, &u), 1.0, Resample::Linear, 5.0).unwrap();
        // g = 1 lies between 0 and the NaN row, g = 2 after it: both missing.
        assert!(same(grid.inputs[0][0], 0.0));
        assert!(grid.inputs[0][1].is_nan() && grid.inputs[0][2].is_nan());
        assert!(same(grid.inputs[0][3], 3.0));
        assert_eq!(report.interpolated, 2);
        assert_eq!(report.interpolated_per_column, [0, 0]);
        // Held, g = 1 is the row at 0 (finite), g = 2 the NaN row's.
        let (grid, report) = resample_record(&record(&time, &u), 1.0, Resample::Hold, 5.0).unwrap();
        assert!(same(grid.inputs[0][1], 0.0));
        assert!(grid.inputs[0][2].is_nan());
        assert_eq!(report.interpolated_per_column, [1, 1]);
    }

    #[test]
    fn rows_on_the_grid_are_kept_as_they_are() {
        let time: Vec<f64> = (0..50).map(|k| 2.0 * k as f64 + 4.0).collect();
        let u: Vec<f64> = (0..50).map(|k| (k as f64 * 0.37).sin()).collect();
        let data = record(&time, &u);
        for method in [Resample::Linear, Resample::Hold] {
            let (grid, report) = resample_record(&data, 2.0, method, 10.0).unwrap();
            assert_eq!(grid.time, data.time);
            assert_eq!(grid.inputs, data.inputs);
            assert_eq!(grid.outputs, data.outputs);
            assert_eq!(grid.lines, data.lines);
            assert_eq!(report.interpolated, 0);
        }
    }

    #[test]
    fn bad_records_are_refused_with_the_line() {
        let u = [0.0, 1.0, 2.0];
        let err = resample_record(&record(&[0.0, 2.0, 1.0], &u), 1.0, Resample::Linear, 5.0)
            .unwrap_err()
            .to_string();
        assert!(err.contains("line 4") && err.contains("line 3"), "{err}");
        let err = resample_record(&record(&[0.0, 1.0, 1e300], &u), 1.0, Resample::Linear, 5.0)
            .unwrap_err()
            .to_string();
        assert!(err.contains("line 4") && err.contains("too large"), "{err}");
        let err = resample_record(&record(&[0.0, 1e8, 2e8], &u), 1.0, Resample::Linear, 1e9)
            .unwrap_err()
            .to_string();
        assert!(err.contains("more than"), "{err}");
        let mut no_time = record(&[0.0, 1.0, 2.0], &u);
        no_time.time = None;
        assert!(resample_record(&no_time, 1.0, Resample::Hold, 5.0).is_err());
        assert!(resample_record(&record(&[0.0, 1.0, 2.0], &u), 1.0, Resample::Hold, 0.5).is_err());
        assert!(resample_record(&record(&[0.0, 1.0, 2.0], &u), 1.0, Resample::None, 5.0).is_err());
    }

    #[test]
    fn an_interpolated_input_weakens_every_output_and_an_output_only_itself() {
        let report = |per_column: Vec<usize>| ResampleReport {
            method: Resample::Linear,
            max_gap: 5.0,
            rows: 900,
            samples: 1000,
            interpolated: 0,
            interpolated_per_column: per_column,
            gaps: 0,
        };
        let names = ["u1", "u2", "y1", "y2"];
        // 1 % exactly is allowed; 1.1 % of u2 weakens both outputs.
        assert!(interpolation_verdicts(&report(vec![10, 10, 10, 10]), &names, 2, 0.01).is_empty());
        let weak = interpolation_verdicts(&report(vec![0, 11, 0, 0]), &names, 2, 0.01);
        assert_eq!(weak.iter().map(|w| w.output).collect::<Vec<_>>(), [0, 1]);
        assert!(weak[0].reason.contains("1.1 % of u2"), "{}", weak[0].reason);
        // Only y2's own column: only y2.
        let weak = interpolation_verdicts(&report(vec![0, 0, 5, 50]), &names, 2, 0.01);
        assert_eq!(weak.iter().map(|w| w.output).collect::<Vec<_>>(), [1]);
        assert!(weak[0].reason.contains("5.0 % of y2"), "{}", weak[0].reason);
    }
}
