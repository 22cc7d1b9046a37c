//! A table already in memory — a pandas DataFrame, a dict of NumPy arrays —
//! read like a data file: the model's columns found by tag ([`crate::header`]),
//! the time column by name, by the table's index, or as the one column of
//! date-times; every cell classified (NaN and `[data] bad_values` are
//! missing); the stamps through the same window, repeat and order checks as a
//! file's ([`crate::rows`]). The columns are borrowed: nothing is copied but
//! the values kept.

use scenarios::ModelSpec;

use crate::header::{TIME_NAMES, columns};
use crate::rows::Rows;
use crate::stamps::TimeColumn;
use crate::{IngestError, ReadOptions, Recorded, Result};

/// One column of a table in memory.
#[derive(Debug, Clone, Copy)]
pub enum FrameColumn<'a> {
    /// Numbers: values of a tag, or times in model time units.
    Numbers(&'a [f64]),
    /// Date-times as nanoseconds since 1970-01-01T00:00:00 (NumPy's
    /// `datetime64[ns]`): instants when `zoned` (a column with a time zone,
    /// given in UTC), else wall-clock times, read in `[data] time_zone` like a
    /// file's stamps without an offset. `i64::MIN` (NaT) is no time.
    Nanos {
        /// The nanoseconds.
        values: &'a [i64],
        /// The values are instants (UTC).
        zoned: bool,
    },
    /// Cells as text (a column of Python objects: numbers mixed with status
    /// strings such as `Bad Input`), classified like a file's cells.
    Text(&'a [String]),
}

impl FrameColumn<'_> {
    fn len(&self) -> usize {
        match self {
            Self::Numbers(v) => v.len(),
            Self::Nanos { values, .. } => values.len(),
            Self::Text(cells) => cells.len(),
        }
    }
}

/// A tag's column: its values.
enum Cells<'a> {
    Numbers(&'a [f64]),
    Text(&'a [String]),
}

/// A table in memory: named columns of equal length, and an index (a pandas
/// `DatetimeIndex`, or a numeric index named like a time column).
#[derive(Debug, Clone, Default)]
pub struct Frame<'a> {
    /// The columns' names, in table order.
    pub names: Vec<String>,
    /// The columns, as `names`.
    pub columns: Vec<FrameColumn<'a>>,
    /// The index: its name (empty when it has none) and its values.
    pub index: Option<(String, FrameColumn<'a>)>,
}

/// Reads the model's columns and the time from `frame` (see [`Frame`]);
/// `shown` names the table in messages, which give 1-based row numbers where a
/// file's give lines. Of `options`, `time_column`, `from`, `to`, `baseline`,
/// `time_zone` apply.
pub fn read_frame(
    frame: &Frame<'_>,
    shown: &str,
    model: &ModelSpec,
    options: &ReadOptions,
) -> Result<Recorded> {
    if frame.names.len() != frame.columns.len() {
        return Err(IngestError::new(format!(
            "{shown}: {} column names for {} columns",
            frame.names.len(),
            frame.columns.len()
        )));
    }
    let rows_n = frame
        .columns
        .first()
        .or(frame.index.as_ref().map(|(_, c)| c))
        .map_or(0, FrameColumn::len);
    let lengths = frame
        .columns
        .iter()
        .zip(&frame.names)
        .map(|(c, n)| (c.len(), n.as_str()));
    let index = frame.index.as_ref().map(|(n, c)| (c.len(), n.as_str()));
    if let Some((len, name)) = lengths.chain(index).find(|(len, _)| *len != rows_n) {
        return Err(IngestError::new(format!(
            "{shown}: column `{name}` has {len} rows, the first has {rows_n}"
        )));
    }
    let mut notes = Vec::new();
    let names: Vec<&str> = frame.names.iter().map(String::as_str).collect();
    let found = columns(
        &names,
        None,
        model,
        options.time_column.as_deref(),
        shown,
        &mut notes,
    )?;
    let used: Vec<usize> = found.inputs.iter().chain(&found.outputs).copied().collect();
    let mut values_of = Vec::with_capacity(used.len());
    for &c in &used {
        match frame.columns[c] {
            FrameColumn::Numbers(values) => values_of.push(Cells::Numbers(values)),
            FrameColumn::Text(cells) => values_of.push(Cells::Text(cells)),
            FrameColumn::Nanos { .. } => {
                return Err(IngestError::new(format!(
                    "{shown}: column `{}` holds date-times, not a tag's values",
                    names[c]
                )));
            }
        }
    }
    let (time, time_name) = time_of(frame, &found.time, &used, shown, &mut notes)?;
    let (from_flag, to_flag) = if options.baseline {
        ("--baseline-from", "--baseline-to")
    } else {
        ("--from", "--to")
    };
    let mut stamps = time.map(|_| {
        TimeColumn::new(
            model.analysis.time_unit_seconds,
            None,
            options
                .time_zone
                .clone()
                .or_else(|| model.data.time_zone.clone()),
        )
    });
    if stamps.is_none() && (options.from.is_some() || options.to.is_some()) {
        return Err(IngestError::new(format!(
            "{shown}: {from_flag}/{to_flag} need a time: a DatetimeIndex, or a column named \
             `t`, `time`, `timestamp`, `date` or `datetime`"
        )));
    }
    let mut rows = Rows::new(
        shown,
        found.inputs.len(),
        found.outputs.len(),
        time.is_some(),
    );
    let bad_values = &model.data.bad_values;
    let mut values = vec![0.0; used.len()];
    let mut kinds: Vec<Option<quality::Kind>> = vec![None; used.len()];
    for row in 0..rows_n {
        let line = row + 1;
        for ((value, kind), column) in values.iter_mut().zip(kinds.iter_mut()).zip(&values_of) {
            let cell = match column {
                Cells::Numbers(v) => quality::classify_number(v[row], bad_values),
                Cells::Text(cells) => quality::classify(&cells[row], bad_values),
            };
            (*value, *kind) = match cell {
                quality::Cell::Value(v) => (v, None),
                quality::Cell::Missing(k) => (f64::NAN, Some(k)),
            };
        }
        let text: String;
        let mut stamp = None;
        if let (Some(time), Some(stamps)) = (time, stamps.as_mut()) {
            let at = |why: String| {
                IngestError::new(format!(
                    "{shown}: row {line}, `{}`: {why}",
                    time_name.as_str()
                ))
            };
            let t;
            (t, text) = match time {
                FrameColumn::Numbers(v) => {
                    let t = stamps.number(v[row]).map_err(at)?;
                    (t, t.to_string())
                }
                FrameColumn::Nanos { values, .. } if values[row] == i64::MIN => {
                    return Err(at("NaT: no time".to_owned()));
                }
                FrameColumn::Nanos { values, zoned } => {
                    stamps.parse_nanos(values[row], zoned).map_err(at)?
                }
                FrameColumn::Text(cells) => {
                    let raw = cells[row].trim();
                    (stamps.parse(raw).map_err(at)?, raw.to_owned())
                }
            };
            if row == 0 {
                rows.window = (
                    stamps.window_bound(&options.from, from_flag)?,
                    stamps.window_bound(&options.to, to_flag)?,
                );
            }
            stamp = Some((t, text.as_str()));
        }
        rows.push(line, stamp, &values, &kinds)?;
    }
    if rows.data.lines.is_empty() {
        let why = if options.from.is_some() || options.to.is_some() {
            format!(" in the {from_flag}/{to_flag} window")
        } else {
            String::new()
        };
        return Err(IngestError::new(format!("{shown}: no data rows{why}")));
    }
    let (mut data, flags) = rows.finish(model.data.duplicates, &mut notes)?;
    if let (Some(stamps), Some(time)) = (&stamps, data.time.as_mut()) {
        stamps.finish(time);
    }
    Ok(Recorded {
        data,
        notes,
        time_name: time.map(|_| time_name),
        flags,
    })
}

/// The table's time: the column found by name (or `time_column`), else the
/// index when it holds date-times or is named like a time column, else the one
/// column of date-times that is no tag (noted). Its name for reports.
fn time_of<'a>(
    frame: &Frame<'a>,
    named: &Option<usize>,
    used: &[usize],
    shown: &str,
    notes: &mut Vec<String>,
) -> Result<(Option<FrameColumn<'a>>, String)> {
    if let Some(c) = *named {
        return Ok((Some(frame.columns[c]), frame.names[c].clone()));
    }
    if let Some((name, index)) = &frame.index {
        let time_name = TIME_NAMES.contains(&name.trim().to_lowercase().as_str());
        if matches!(index, FrameColumn::Nanos { .. }) || time_name {
            let name = if name.is_empty() { "index" } else { name };
            return Ok((Some(*index), name.to_owned()));
        }
    }
    let dates: Vec<usize> = (0..frame.columns.len())
        .filter(|c| !used.contains(c) && matches!(frame.columns[*c], FrameColumn::Nanos { .. }))
        .collect();
    match dates.as_slice() {
        [] => Ok((None, String::new())),
        [c] => {
            notes.push(format!(
                "{shown}: column `{}` is read as the time: it is no model tag and holds \
                 date-times",
                frame.names[*c]
            ));
            Ok((Some(frame.columns[*c]), frame.names[*c].clone()))
        }
        several => Err(IngestError::new(format!(
            "{shown}: {} all hold date-times; name the time column (time_column=…)",
            several
                .iter()
                .map(|&c| format!("`{}`", frame.names[c]))
                .collect::<Vec<_>>()
                .join(", ")
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> ModelSpec {
        ModelSpec::from_toml(
            "sample_time = 1.0\n[model]\ninputs = [\"u\"]\noutputs = [\"y\"]\n\
             gain = [[1.0]]\ntau = [[2.0]]\ndelay = [[1.0]]\n\
             [analysis]\ntime_unit = \"min\"\n[data]\nbad_values = [-9999.0]\n",
            "m",
        )
        .unwrap()
    }

    const MINUTE: i64 = 60_000_000_000;
    /// 2026-03-01T00:00:00 in nanoseconds since 1970.
    const MARCH_1: i64 = 1_772_323_200 * 1_000_000_000;

    fn frame<'a>(u: &'a [f64], y: &'a [f64], index: Option<FrameColumn<'a>>) -> Frame<'a> {
        Frame {
            names: vec!["U".to_owned(), "y".to_owned()],
            columns: vec![FrameColumn::Numbers(u), FrameColumn::Numbers(y)],
            index: index.map(|c| ("Timestamp".to_owned(), c)),
        }
    }

    #[test]
    fn a_datetime_index_is_the_time_in_model_units_and_iso_text() {
        let stamps = [MARCH_1, MARCH_1 + MINUTE, MARCH_1 + 3 * MINUTE];
        let index = FrameColumn::Nanos {
            values: &stamps,
            zoned: true,
        };
        let (u, y) = ([1.0, 2.0, 3.0], [0.5, -9999.0, f64::NAN]);
        let read = read_frame(
            &frame(&u, &y, Some(index)),
            "df",
            &model(),
            &ReadOptions::default(),
        )
        .unwrap();
        assert_eq!(read.data.time, Some(vec![0.0, 1.0, 3.0]));
        assert_eq!(read.time_name.as_deref(), Some("Timestamp"));
        let texts = read.data.time_text.unwrap();
        assert_eq!(texts[2], "2026-03-01T00:03:00Z");
        assert_eq!(read.data.lines, vec![1, 2, 3]);
        // `U` matched `u` after folding, with a note.
        assert!(
            read.notes.iter().any(|n| n.contains("`U` → u")),
            "{:?}",
            read.notes
        );
        assert_eq!(
            read.flags[1],
            vec![
                None,
                Some(quality::Kind::BadValue),
                Some(quality::Kind::Nan)
            ]
        );
        assert!(read.data.outputs[0][1].is_nan());
    }

    #[test]
    fn wall_clock_stamps_are_read_in_the_zone() {
        // 2026-03-29 01:59 and 03:00 Berlin are one minute apart (spring change).
        let before = MARCH_1 + (28 * 24 * 60 + 60 + 59) * MINUTE;
        let after = MARCH_1 + (28 * 24 * 60 + 3 * 60) * MINUTE;
        let stamps = [before, after];
        let index = FrameColumn::Nanos {
            values: &stamps,
            zoned: false,
        };
        let options = ReadOptions {
            time_zone: Some(jiff::tz::TimeZone::get("Europe/Berlin").unwrap()),
            ..ReadOptions::default()
        };
        let (u, y) = ([1.0, 2.0], [0.5, 0.6]);
        let read = read_frame(&frame(&u, &y, Some(index)), "df", &model(), &options).unwrap();
        assert_eq!(read.data.time, Some(vec![0.0, 1.0]));
        assert_eq!(read.data.time_text.unwrap()[1], "2026-03-29T03:00:00");
        // Without the zone the same digits are an hour apart.
        let index = FrameColumn::Nanos {
            values: &stamps,
            zoned: false,
        };
        let read = read_frame(
            &frame(&u, &y, Some(index)),
            "df",
            &model(),
            &ReadOptions::default(),
        )
        .unwrap();
        assert_eq!(read.data.time, Some(vec![0.0, 61.0]));
    }

    #[test]
    fn the_stamp_checks_are_the_files() {
        let (u, y) = ([1.0, 1.0, 2.0], [0.5, 0.5, 0.6]);
        // A repeated row is dropped with a note; a decreasing stamp is an error.
        let repeated = [0.0, 0.0, 1.0];
        let read = read_frame(
            &frame(&u, &y, Some(FrameColumn::Numbers(&repeated))),
            "df",
            &model(),
            &ReadOptions::default(),
        )
        .unwrap();
        assert_eq!(read.data.lines, vec![1, 3]);
        assert!(read.notes.iter().any(|n| n.contains("1 rows repeat a row")));
        // Rows out of order are sorted, with a note.
        let back = [0.0, 2.0, 1.0];
        let read = read_frame(
            &frame(&u, &y, Some(FrameColumn::Numbers(&back))),
            "df",
            &model(),
            &ReadOptions::default(),
        )
        .unwrap();
        assert_eq!(read.data.lines, vec![1, 3, 2]);
        assert_eq!(read.data.time, Some(vec![0.0, 1.0, 2.0]));
        assert!(
            read.notes
                .iter()
                .any(|n| n.contains("line 3, `1`, is before `2` on line 2"))
        );
        // The window.
        let times = [0.0, 1.0, 2.0];
        let options = ReadOptions {
            from: Some("1".to_owned()),
            ..ReadOptions::default()
        };
        let read = read_frame(
            &frame(&u, &y, Some(FrameColumn::Numbers(&times))),
            "df",
            &model(),
            &options,
        )
        .unwrap();
        assert_eq!(read.data.lines, vec![2, 3]);
    }

    #[test]
    fn bad_tables_are_errors_naming_the_column() {
        let (u, y, short) = ([1.0, 2.0], [0.5, 0.6], [0.0]);
        let mut f = frame(&u, &y, None);
        f.columns.push(FrameColumn::Numbers(&short));
        f.names.push("t".to_owned());
        let err = read_frame(&f, "df", &model(), &ReadOptions::default()).unwrap_err();
        assert!(
            err.message()
                .contains("column `t` has 1 rows, the first has 2"),
            "{err}"
        );
        let nat = [MARCH_1, i64::MIN];
        let index = FrameColumn::Nanos {
            values: &nat,
            zoned: true,
        };
        let err = read_frame(
            &frame(&u, &y, Some(index)),
            "df",
            &model(),
            &ReadOptions::default(),
        )
        .unwrap_err();
        assert!(err.message().contains("row 2, `Timestamp`: NaT"), "{err}");
        let stamps = [MARCH_1, MARCH_1 + MINUTE];
        let dates = Frame {
            names: vec!["u".to_owned(), "y".to_owned()],
            columns: vec![
                FrameColumn::Nanos {
                    values: &stamps,
                    zoned: true,
                },
                FrameColumn::Numbers(&y),
            ],
            index: None,
        };
        let err = read_frame(&dates, "df", &model(), &ReadOptions::default()).unwrap_err();
        assert!(err.message().contains("`u` holds date-times"), "{err}");
        let no_y = Frame {
            names: vec!["u".to_owned()],
            columns: vec![FrameColumn::Numbers(&u)],
            index: None,
        };
        let err = read_frame(&no_y, "df", &model(), &ReadOptions::default()).unwrap_err();
        assert!(err.message().contains("no column `y`"), "{err}");
    }

    #[test]
    fn text_cells_and_a_date_column_found_by_content() {
        let cells = ["1.5".to_owned(), "Bad Input".to_owned(), String::new()];
        let stamps = [MARCH_1, MARCH_1 + MINUTE, MARCH_1 + 2 * MINUTE];
        let f = Frame {
            names: vec!["when".to_owned(), "u".to_owned(), "y".to_owned()],
            columns: vec![
                FrameColumn::Nanos {
                    values: &stamps,
                    zoned: true,
                },
                FrameColumn::Numbers(&[1.0, 2.0, 3.0]),
                FrameColumn::Text(&cells),
            ],
            index: None,
        };
        let read = read_frame(&f, "df", &model(), &ReadOptions::default()).unwrap();
        assert_eq!(read.time_name.as_deref(), Some("when"));
        assert!(
            read.notes
                .iter()
                .any(|n| n.contains("`when` is read as the time"))
        );
        assert_eq!(read.data.outputs[0][0].to_bits(), 1.5f64.to_bits());
        assert_eq!(
            read.flags[1],
            vec![
                None,
                Some(quality::Kind::Status),
                Some(quality::Kind::Empty)
            ]
        );
    }
}
