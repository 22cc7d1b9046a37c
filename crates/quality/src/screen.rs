//! The screen of numeric columns: spikes, sample-and-hold, flatlines, constant
//! columns, and the rows of the report. The rules are stated in the crate doc.

use serde::Serialize;

use crate::cell::Kind;
use crate::error::QualityError;

/// `1.4826 · MAD` estimates σ of a normal sample.
const MAD_TO_SIGMA: f64 = 1.4826;

/// Whether a column is a manipulated input or a measured output: a held or
/// constant *output* is untestable, a held *input* is what the plant received.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Role {
    /// A model input (manipulated variable).
    Input,
    /// A model output (controlled variable).
    Output,
}

/// Settings of the whole screen. `Default` gives the documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct ScreenSettings {
    /// Spike threshold `T` in robust standard deviations of the first
    /// differences; `None` turns the spike test off. Default 10.
    pub spike_threshold: Option<f64>,
    /// Longest excursion the spike test removes, in samples. Default 30.
    pub spike_max_samples: usize,
    /// Flatline limit of outputs, in samples; `None`: off. Default 5.
    pub output_flatline_samples: Option<usize>,
    /// Flatline limit of inputs, in samples; `None`: off (the default: a
    /// manipulated variable rests at a limit or between moves for real).
    pub input_flatline_samples: Option<usize>,
    /// Longest hold period the detection looks for, in samples. Default 120.
    pub max_hold_period: usize,
}

impl Default for ScreenSettings {
    fn default() -> Self {
        Self {
            spike_threshold: Some(10.0),
            spike_max_samples: 30,
            output_flatline_samples: Some(5),
            input_flatline_samples: None,
            max_hold_period: 120,
        }
    }
}

impl ScreenSettings {
    /// Checks every field; the error names it as `data.<field>`.
    pub fn validate(&self) -> Result<(), QualityError> {
        if let Some(t) = self.spike_threshold
            && !(t.is_finite() && t > 0.0)
        {
            return Err(QualityError::Setting {
                field: "data.spike_threshold".to_owned(),
                value: t.to_string(),
                expected: "a number > 0 (or no key for the default)",
            });
        }
        if self.spike_max_samples == 0 {
            return Err(QualityError::Setting {
                field: "data.spike_max_time".to_owned(),
                value: "0 samples".to_owned(),
                expected: "at least one sample",
            });
        }
        if self.max_hold_period < 2 {
            return Err(QualityError::Setting {
                field: "data.max_hold_period".to_owned(),
                value: self.max_hold_period.to_string(),
                expected: "at least 2 samples",
            });
        }
        Ok(())
    }
}

/// One column handed to the screen.
#[derive(Debug, Clone)]
pub struct Column {
    /// The tag.
    pub name: String,
    /// Input or output.
    pub role: Role,
    /// One value per row; NaN where `flags` has a kind.
    pub values: Vec<f64>,
    /// Per row: `None` for a usable value, else why it is not used. The reader
    /// fills the cell kinds ([`crate::classify`]); the screen adds its own and
    /// sets the value to NaN.
    pub flags: Vec<Option<Kind>>,
    /// The column's flatline limit in samples, overriding the role's default
    /// (`Some(None)`: off for this column).
    pub flatline_samples: Option<Option<usize>>,
    /// A declared hold period in samples (`[data.hold]`), overriding the
    /// detection; `Some(1)` declares the column not held.
    pub hold: Option<usize>,
}

impl Column {
    /// A column from values (NaN = missing of kind [`Kind::Nan`]) without
    /// per-column settings.
    pub fn from_values(name: &str, role: Role, values: Vec<f64>) -> Self {
        let flags = values
            .iter()
            .map(|v| (!v.is_finite()).then_some(Kind::Nan))
            .collect();
        Self {
            name: name.to_owned(),
            role,
            values,
            flags,
            flatline_samples: None,
            hold: None,
        }
    }
}

/// A sample-and-hold column: it changes only at rows `r` with
/// `r mod period = phase` (rows 0-based in the file's data rows).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Hold {
    /// Samples between updates, `k ≥ 2`.
    pub period: usize,
    /// Row residue of the updates, `0 ≤ phase < period`.
    pub phase: usize,
    /// Whether the period was declared (`[data.hold]`) rather than detected.
    pub declared: bool,
    /// The first row that changes at the phase (`None`: no change there).
    pub first_update: Option<usize>,
}

/// Why a whole column cannot be used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Untestable {
    /// Constant over the analysed window (after the bad cells are removed).
    Constant,
    /// A held output: the regressions need a measurement at every sample.
    Held(Hold),
}

/// What the screen found in one column.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnScreen {
    /// The tag.
    pub name: String,
    /// Input or output.
    pub role: Role,
    /// Rows of the column.
    pub rows: usize,
    /// Cells not used (every cell kind, from the reader and the screen).
    pub screened: usize,
    /// Cells per kind, in [`Kind`] order, only kinds that occur.
    pub counts: Vec<(Kind, usize)>,
    /// The detected or declared hold, if any.
    pub hold: Option<Hold>,
    /// Set when the whole column cannot be used.
    pub untestable: Option<Untestable>,
    /// The robust σ of the first differences the spike test used (`None` when
    /// the test did not run: off, or too few changes).
    pub spike_sigma: Option<f64>,
}

impl ColumnScreen {
    /// Share of the column's cells not used, `screened / rows`.
    pub fn screened_share(&self) -> f64 {
        if self.rows == 0 {
            0.0
        } else {
            self.screened as f64 / self.rows as f64
        }
    }
}

/// One screened stretch of one column, for the report.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct QualityRow {
    /// The column's tag.
    pub column: String,
    /// What was found.
    pub kind: Kind,
    /// File line of the first cell.
    pub first_line: usize,
    /// File line of the last cell.
    pub last_line: usize,
    /// Cells in the stretch (rows of the column for a column kind).
    pub count: usize,
}

/// The result of the screen.
#[derive(Debug, Clone, PartialEq)]
pub struct Screen {
    /// Per column, in the order given.
    pub columns: Vec<ColumnScreen>,
    /// Every screened stretch: by column, then by first line.
    pub rows: Vec<QualityRow>,
}

/// Screens `columns` in place (flags and NaN values added) and reports what it
/// found. `lines[r]` is the file line of row `r`, for the report rows.
pub fn screen(
    columns: &mut [Column],
    lines: &[usize],
    settings: &ScreenSettings,
) -> Result<Screen, QualityError> {
    settings.validate()?;
    let rows = lines.len();
    for column in columns.iter() {
        for len in [column.values.len(), column.flags.len()] {
            if len != rows {
                return Err(QualityError::Length {
                    column: column.name.clone(),
                    len,
                    rows,
                });
            }
        }
        if let Some(k) = column.hold
            && k == 0
        {
            return Err(QualityError::Setting {
                field: format!("data.hold.{}", column.name),
                value: "0".to_owned(),
                expected: "a period of at least 1 sample (1: not held)",
            });
        }
    }
    let mut out = Screen {
        columns: Vec::with_capacity(columns.len()),
        rows: Vec::new(),
    };
    for column in columns.iter_mut() {
        let (summary, mut rows) = screen_column(column, lines, settings);
        out.columns.push(summary);
        out.rows.append(&mut rows);
    }
    Ok(out)
}

fn screen_column(
    column: &mut Column,
    lines: &[usize],
    settings: &ScreenSettings,
) -> (ColumnScreen, Vec<QualityRow>) {
    for (v, f) in column.values.iter_mut().zip(&column.flags) {
        if f.is_some() {
            *v = f64::NAN;
        }
    }
    let spike_sigma = settings
        .spike_threshold
        .and_then(|t| flag_spikes(column, t, settings.spike_max_samples));
    let constant = is_constant(&column.values);
    let hold = if constant {
        None
    } else {
        match column.hold {
            Some(1) => None,
            Some(period) => Some(hold_at(&column.values, period, true)),
            None => detect_hold(&column.values, settings.max_hold_period),
        }
    };
    if !constant {
        let limit = column.flatline_samples.unwrap_or(match column.role {
            Role::Input => settings.input_flatline_samples,
            Role::Output => settings.output_flatline_samples,
        });
        if let Some(limit) = limit {
            flag_flatlines(column, (limit + 1) * hold.map_or(1, |h| h.period));
        }
    }
    let untestable = if constant {
        Some(Untestable::Constant)
    } else {
        match (hold, column.role) {
            (Some(h), Role::Output) => Some(Untestable::Held(h)),
            _ => None,
        }
    };
    let mut rows = stretches(column, lines);
    let mut counts: Vec<(Kind, usize)> = Vec::new();
    for row in &rows {
        match counts.iter_mut().find(|(k, _)| *k == row.kind) {
            Some((_, n)) => *n += row.count,
            None => counts.push((row.kind, row.count)),
        }
    }
    counts.sort();
    let screened = counts.iter().map(|(_, n)| n).sum();
    let whole = |kind| QualityRow {
        column: column.name.clone(),
        kind,
        first_line: lines.first().copied().unwrap_or(0),
        last_line: lines.last().copied().unwrap_or(0),
        count: lines.len(),
    };
    if constant {
        rows.push(whole(Kind::Constant));
    }
    if hold.is_some() {
        rows.push(whole(Kind::Hold));
    }
    (
        ColumnScreen {
            name: column.name.clone(),
            role: column.role,
            rows: lines.len(),
            screened,
            counts,
            hold,
            untestable,
            spike_sigma,
        },
        rows,
    )
}

/// Runs of consecutive rows with the same flag, as report rows.
fn stretches(column: &Column, lines: &[usize]) -> Vec<QualityRow> {
    let mut rows = Vec::new();
    let mut r = 0;
    let n = column.flags.len();
    while r < n {
        let Some(kind) = column.flags[r] else {
            r += 1;
            continue;
        };
        let start = r;
        while r < n && column.flags[r] == Some(kind) {
            r += 1;
        }
        rows.push(QualityRow {
            column: column.name.clone(),
            kind,
            first_line: lines[start],
            last_line: lines[r - 1],
            count: r - start,
        });
    }
    rows
}

/// The median of `values` (reordered); `None` when empty.
fn median(values: &mut [f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mid = values.len() / 2;
    let (_, m, _) = values.select_nth_unstable_by(mid, f64::total_cmp);
    Some(*m)
}

/// The spike test (crate doc, rule 3). Returns the robust σ it used.
fn flag_spikes(column: &mut Column, threshold: f64, max_samples: usize) -> Option<f64> {
    let finite: Vec<usize> = (0..column.values.len())
        .filter(|&r| column.values[r].is_finite())
        .collect();
    if finite.len() < 3 {
        return None;
    }
    let value = |m: usize| column.values[finite[m]];
    let diffs: Vec<f64> = (1..finite.len()).map(|m| value(m) - value(m - 1)).collect();
    let mut changes: Vec<f64> = diffs.iter().copied().filter(|d| *d != 0.0).collect();
    if changes.len() < MIN_CHANGES {
        return None;
    }
    let centre = median(&mut changes)?;
    changes.iter_mut().for_each(|d| *d = (*d - centre).abs());
    let sigma = MAD_TO_SIGMA * median(&mut changes)?;
    if sigma.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let limit = threshold * sigma;
    // diffs[m] is the step from finite cell m to m + 1.
    let jump = |m: usize| {
        let d = diffs[m] - centre;
        (d.abs() > limit).then_some(d > 0.0)
    };
    let mut spikes: Vec<usize> = Vec::new();
    let mut m = 0;
    while m < diffs.len() {
        let Some(sign) = jump(m) else {
            m += 1;
            continue;
        };
        let before = value(m);
        let size = diffs[m].abs();
        let last = (m + max_samples).min(diffs.len() - 1);
        let back = (m + 1..=last).find(|&e| {
            jump(e).is_some_and(|s| s != sign)
                && (value(e + 1) - before).abs() < 0.5 * size.min(diffs[e].abs())
        });
        match back {
            Some(e) => {
                spikes.extend((m + 1..=e).map(|c| finite[c]));
                m = e + 1;
            }
            None => m += 1,
        }
    }
    for r in spikes {
        column.values[r] = f64::NAN;
        column.flags[r] = Some(Kind::Spike);
    }
    Some(sigma)
}

/// Fewer changes than this: too little to estimate a scale or a period.
const MIN_CHANGES: usize = 10;

/// Constant over the finite cells by the shared rule of `signal` (also when
/// fewer than two cells are left).
fn is_constant(values: &[f64]) -> bool {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    finite.len() < 2 || signal::check_varying(&finite, "column").is_err()
}

/// Row indices `r` where the value differs from row `r − 1` (both finite).
fn change_rows(values: &[f64]) -> Vec<usize> {
    (1..values.len())
        .filter(|&r| {
            let (a, b) = (values[r - 1], values[r]);
            a.is_finite() && b.is_finite() && a.to_bits() != b.to_bits()
        })
        .collect()
}

/// The most common residue of the change rows modulo `period`.
fn update_phase(values: &[f64], period: usize) -> usize {
    let mut counts = vec![0usize; period];
    for r in change_rows(values) {
        counts[r % period] += 1;
    }
    (0..period)
        .max_by_key(|&p| (counts[p], usize::MAX - p))
        .unwrap_or(0)
}

/// Share of the steps between changes that must be multiples of the period.
const HOLD_SHARE: f64 = 0.9;

/// The hold detection (crate doc, rule 4).
fn detect_hold(values: &[f64], max_period: usize) -> Option<Hold> {
    let changes = change_rows(values);
    let pairs = (1..values.len())
        .filter(|&r| values[r - 1].is_finite() && values[r].is_finite())
        .count();
    if changes.len() < MIN_CHANGES || 2 * changes.len() > pairs {
        return None;
    }
    let gaps: Vec<usize> = changes.windows(2).map(|w| w[1] - w[0]).collect();
    let mut histogram = vec![0usize; max_period + 1];
    for &g in &gaps {
        if g <= max_period {
            histogram[g] += 1;
        }
    }
    let period = (2..=max_period).max_by_key(|&p| (histogram[p], usize::MAX - p))?;
    if histogram[period] == 0 {
        return None;
    }
    let multiples = gaps.iter().filter(|&&g| g % period == 0).count();
    if (multiples as f64) < HOLD_SHARE * gaps.len() as f64 {
        return None;
    }
    Some(hold_at(values, period, false))
}

/// The hold of period `period`: the phase and the first change at it.
fn hold_at(values: &[f64], period: usize, declared: bool) -> Hold {
    let phase = update_phase(values, period);
    Hold {
        period,
        phase,
        declared,
        first_update: change_rows(values)
            .into_iter()
            .find(|r| r % period == phase),
    }
}

/// Flags runs of identical consecutive finite values longer than `limit` rows.
fn flag_flatlines(column: &mut Column, limit: usize) {
    let n = column.values.len();
    let mut r = 0;
    while r < n {
        let v = column.values[r];
        if !v.is_finite() {
            r += 1;
            continue;
        }
        let start = r;
        while r < n && column.values[r].to_bits() == v.to_bits() {
            r += 1;
        }
        if r - start > limit {
            for c in start..r {
                column.values[c] = f64::NAN;
                column.flags[c] = Some(Kind::Flatline);
            }
        }
    }
}
