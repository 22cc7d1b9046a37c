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

use super::fill::InputFeedback;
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
/// made (no row at their grid time) in an output's column or in any input's, the
/// output gets no confident location, whatever the fill. The refill of a linear
/// grid (`fill.rs`) keeps the Granger tests clean when no output drives an input,
/// but not the MQI rules: on a healthy historian file with faults and 10 % rows
/// missing, lifting this limit let the leave-one-out MQI locate a channel and
/// the F-test call a held analyzer (which the row-counting screen no longer saw)
/// located. Measured (`crates/mpm/tests/it/resample.rs`): the
/// error of a fill, `u_grid − u_true`, reaches `ds` through the model as
/// `−G (u_grid − u_true)`; straight lines between rows (10 % missing rows,
/// compressed stamps) located healthy channels in 10 of 10 seeds of an
/// open-loop 3 × 3 unit, the conditional fill in none. Under feedback (the
/// Wood-Berry column under MPC, 10 % missing rows) an input depends on the
/// outputs as well, and even the conditional fill put healthy channels among
/// the candidates of every seed.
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
    /// Rows taken as the sample of a grid time off their stamp (jitter).
    pub moved_rows: usize,
    /// The largest such move, in the model's time unit (at most half a sample time).
    pub largest_move: f64,
    /// Rows not used: another row was nearer their grid time.
    pub unused_rows: usize,
    /// `linear` with samples made: whether the outputs' past predicts an input
    /// (the input fill is sound only when not); `None` for `hold` or nothing made.
    pub input_feedback: Option<InputFeedback>,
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
            let mut grid = on_grid(record, sample_time, method, max_gap)?;
            if method == Resample::Linear && grid.report.interpolated > 0 {
                let time = grid.data.time.as_deref().unwrap_or_default();
                let runs = contiguous_runs(time, sample_time);
                super::fill::refill(
                    &model.matrix.discretize(),
                    &mut grid.data.inputs,
                    &mut grid.data.outputs,
                    &grid.observed,
                    &runs,
                );
                grid.report.input_feedback = Some(super::fill::input_feedback(
                    &grid.data.inputs,
                    &grid.data.outputs,
                    &runs,
                ));
            }
            Ok(Some((grid.data, grid.report)))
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
    let feedback = match &report.input_feedback {
        Some(InputFeedback::Found {
            input,
            output,
            p_value,
        }) => format!(
            " — and the inputs follow the outputs' past ({} on {}: p = {p_value:.1e}; a \
             controller in the loop), so an input's fill depends on the outputs too",
            names.get(input - 1).copied().unwrap_or("an input"),
            names
                .get(names.len().saturating_sub(outputs) + output - 1)
                .copied()
                .unwrap_or("an output"),
        ),
        _ => String::new(),
    };
    let n_u = names.len().saturating_sub(outputs);
    let share = |c: usize| report.interpolated_per_column[c] as f64 / report.samples.max(1) as f64;
    let over = |c: usize| share(c) > max_share;
    let why = |c: usize, whom: &str| {
        format!(
            "{:.1} % of {}'s grid samples are interpolated or held (more than [data] \
             max_interpolated_share = {} %){whom}: a fill's error reaches ds as a \
             function of the data's history, which the tests read as causality{feedback}; \
             no verdict on it is `located`",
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

/// The rows on the grid, and which grid samples are a row's own.
struct Grid {
    data: RecordedData,
    report: ResampleReport,
    /// `observed[k]`: grid sample k is a row's (its values copied, not made).
    observed: Vec<bool>,
}

/// `record` on the grid of `sample_time` (grid times `g · sample_time`). Each
/// row is the sample of its nearest grid time — a row within half a sample time
/// of a grid time is that grid time's sample (a historian's scan jitter); of
/// two rows nearest one grid time, the nearer is kept (the earlier on a tie),
/// the other counted in `unused_rows`. The grid times between two kept rows at
/// most `max_gap` apart are filled (`Linear`: on the line between the two rows'
/// grid samples; `Hold`: the earlier row's); a longer step is a gap.
/// `record.time` must be present and increasing. A grid sample's line is the
/// line of the kept row at or before it; it has no `time_text` (its stamp is
/// the grid time, quoted as a number). The values are the rows' or their lines:
/// [`grid_record`] refills the made samples of a linear grid for the tests.
pub fn resample_record(
    record: &RecordedData,
    sample_time: f64,
    method: Resample,
    max_gap: f64,
) -> Result<(RecordedData, ResampleReport), ScenarioError> {
    on_grid(record, sample_time, method, max_gap).map(|grid| (grid.data, grid.report))
}

fn on_grid(
    record: &RecordedData,
    sample_time: f64,
    method: Resample,
    max_gap: f64,
) -> Result<Grid, ScenarioError> {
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
    // Exact: |t / Ts| < 2^52 was checked above.
    let index = |r: usize| (time[r] / sample_time).round() as i64;
    let shift = |r: usize| (time[r] - index(r) as f64 * sample_time).abs();
    // The kept rows: one per grid index, the nearest.
    let mut kept: Vec<usize> = Vec::with_capacity(rows);
    for r in 0..rows {
        match kept.last_mut() {
            Some(last) if index(*last) == index(r) => {
                if shift(r) < shift(*last) {
                    *last = r;
                }
            }
            _ => kept.push(r),
        }
    }
    // The kept row after `kept[k]`, unless a gap follows.
    let next = |k: usize| {
        kept.get(k + 1)
            .copied()
            .filter(|&b| time[b] - time[kept[k]] <= max_gap)
    };
    // Count first: the grid of a sparse record can be much longer than it.
    let samples: f64 = (0..kept.len())
        .map(|k| next(k).map_or(1.0, |b| (index(b) - index(kept[k])) as f64))
        .sum();
    let gaps = (0..kept.len().saturating_sub(1))
        .filter(|&k| next(k).is_none())
        .count();
    if samples > MAX_GRID_SAMPLES as f64 {
        return Err(data_error(format!(
            "resample: {rows} rows make {samples} grid samples at sample_time {sample_time}, \
             more than the {MAX_GRID_SAMPLES} a record may hold"
        )));
    }
    let capacity = samples as usize;
    let mut grid_time = Vec::with_capacity(capacity);
    let mut observed = Vec::with_capacity(capacity);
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
        moved_rows: kept.iter().filter(|&&r| shift(r) > tolerance).count(),
        largest_move: kept.iter().map(|&r| shift(r)).fold(0.0, f64::max),
        unused_rows: rows - kept.len(),
        input_feedback: None,
    };
    let n_u = record.inputs.len();
    for (k, &a) in kept.iter().enumerate() {
        let from = index(a);
        let b = next(k);
        let to = b.map_or(from + 1, index);
        for g in from..to {
            let own = g == from;
            grid_time.push(g as f64 * sample_time);
            observed.push(own);
            out.lines.push(record.lines[a]);
            if !own {
                report.interpolated += 1;
            }
            for (c, column) in columns.iter().enumerate() {
                let value = match (own, method, b) {
                    (false, Resample::Linear, Some(b)) => {
                        let w = (g - from) as f64 / (index(b) - from) as f64;
                        column[a] + w * (column[b] - column[a])
                    }
                    _ => column[a],
                };
                if !own && value.is_finite() {
                    report.interpolated_per_column[c] += 1;
                }
                if c < n_u {
                    out.inputs[c].push(value);
                } else {
                    out.outputs[c - n_u].push(value);
                }
            }
        }
    }
    out.time = Some(grid_time);
    report.samples = out.lines.len();
    Ok(Grid {
        data: out,
        report,
        observed,
    })
}

/// The grid's stretches of consecutive grid times (a gap ends one).
fn contiguous_runs(time: &[f64], sample_time: f64) -> Vec<std::ops::Range<usize>> {
    let mut runs = Vec::new();
    let mut start = 0;
    for k in 1..time.len() {
        if time[k] - time[k - 1] > 1.5 * sample_time {
            runs.push(start..k);
            start = k;
        }
    }
    if start < time.len() {
        runs.push(start..time.len());
    }
    runs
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
    fn jittered_stamps_are_the_samples_of_their_nearest_grid_times() {
        // Each row within half a sample of a grid time is that sample, copied.
        let time = [0.2, 0.9, 2.1, 3.0, 3.6];
        let u = [1.0, 5.0, 7.0, 9.0, 11.0];
        let (grid, report) =
            resample_record(&record(&time, &u), 1.0, Resample::Linear, 5.0).unwrap();
        assert_eq!(grid.time.as_deref(), Some(&[0.0, 1.0, 2.0, 3.0, 4.0][..]));
        assert_eq!(grid.inputs[0], u);
        assert_eq!(grid.lines, [2, 3, 4, 5, 6]);
        assert_eq!(report.samples, 5);
        assert_eq!(report.interpolated, 0);
        assert_eq!(report.moved_rows, 4);
        assert!(
            (report.largest_move - 0.4).abs() < 1e-12,
            "{}",
            report.largest_move
        );
        assert_eq!(report.unused_rows, 0);
        assert_eq!(report.gaps, 0);
    }

    #[test]
    fn of_two_rows_nearest_one_grid_time_the_nearer_is_kept() {
        // 0.8 and 1.1 both round to 1: 1.1 is nearer; 2.4 and 2.6 round to 2
        // and 3.
        let time = [0.0, 0.8, 1.1, 2.4, 2.6];
        let u = [0.0, 8.0, 11.0, 24.0, 26.0];
        let (grid, report) =
            resample_record(&record(&time, &u), 1.0, Resample::Linear, 5.0).unwrap();
        assert_eq!(grid.inputs[0], [0.0, 11.0, 24.0, 26.0]);
        assert_eq!(grid.lines, [2, 4, 5, 6]);
        assert_eq!(report.unused_rows, 1);
        // 0.625 and 1.375 are equally near 1: the earlier row is kept.
        let (grid, report) = resample_record(
            &record(&[0.0, 0.625, 1.375, 2.0], &[0.0, 1.0, 2.0, 3.0]),
            1.0,
            Resample::Hold,
            5.0,
        )
        .unwrap();
        assert_eq!(grid.inputs[0], [0.0, 1.0, 3.0]);
        assert_eq!(report.unused_rows, 1);
    }

    #[test]
    fn hold_takes_the_row_at_or_before_each_grid_time() {
        let time = [0.0, 1.0, 4.0, 5.0];
        let u = [1.0, 5.0, 7.0, 9.0];
        let (grid, report) = resample_record(&record(&time, &u), 1.0, Resample::Hold, 5.0).unwrap();
        assert_eq!(grid.inputs[0], [1.0, 5.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!(report.interpolated, 2);
        assert_eq!(grid.lines, [2, 3, 3, 3, 4, 5]);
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
        let time = [0.0, 2.0, 4.0];
        let u = [0.0, f64::NAN, 3.0];
        let (grid, report) =
            resample_record(&record(&time, &u), 1.0, Resample::Linear, 5.0).unwrap();
        // g = 1 lies between 0 and the NaN row, g = 2 is it, g = 3 after it: missing.
        assert!(same(grid.inputs[0][0], 0.0));
        assert!(grid.inputs[0][1..4].iter().all(|v| v.is_nan()));
        assert!(same(grid.inputs[0][4], 3.0));
        assert_eq!(report.interpolated, 2);
        assert_eq!(report.interpolated_per_column, [0, 0]);
        // Held, g = 1 is the row at 0 (finite), g = 3 the NaN row's.
        let (grid, report) = resample_record(&record(&time, &u), 1.0, Resample::Hold, 5.0).unwrap();
        assert!(same(grid.inputs[0][1], 0.0));
        assert!(grid.inputs[0][3].is_nan());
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
            moved_rows: 0,
            largest_move: 0.0,
            unused_rows: 0,
            input_feedback: None,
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
        // No feedback found does not lift the limit either: the refill passes the
        // Granger tests, not the MQI rules (a false `located` by the
        // leave-one-out MQI on a healthy file with 10 % rows missing).
        let mut open_loop = report(vec![500, 500, 500, 500]);
        open_loop.input_feedback = Some(InputFeedback::None { smallest_p: 0.3 });
        assert_eq!(interpolation_verdicts(&open_loop, &names, 2, 0.01).len(), 2);
        // Under feedback the limit holds, and the note says why.
        let mut looped = report(vec![0, 11, 0, 0]);
        looped.input_feedback = Some(InputFeedback::Found {
            input: 2,
            output: 1,
            p_value: 1e-30,
        });
        let weak = interpolation_verdicts(&looped, &names, 2, 0.01);
        assert_eq!(weak.len(), 2);
        assert!(
            weak[0].reason.contains("u2 on y1: p = 1.0e-30"),
            "{}",
            weak[0].reason
        );
        looped.input_feedback = Some(InputFeedback::Untested);
        assert_eq!(interpolation_verdicts(&looped, &names, 2, 0.01).len(), 2);
    }
}
