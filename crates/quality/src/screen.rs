//! The screen of numeric columns: spikes, sample-and-hold, flatlines, constant
//! columns, and the rows of the report. The rules are stated in the crate doc.
//!
//! Files, arrows one way: this file (the screen of every column, its summary
//! and rows) → `rules.rs` (the detection rules) → `types.rs` (what is taken and
//! returned).

mod rules;
mod types;

pub use types::{Column, ColumnScreen, Hold, QualityRow, Role, Screen, ScreenSettings, Untestable};

use crate::cell::Kind;
use crate::error::QualityError;
use rules::{detect_hold, flag_flatlines, flag_spikes, hold_at, is_constant};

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
