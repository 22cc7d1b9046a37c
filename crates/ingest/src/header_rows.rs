//! Extra header rows under the header: a units row (`s,t/h,degC`) or a
//! description row (`Time,Feed flow,Top temperature`), as many historians and
//! spreadsheets write them.
//!
//! `--header-rows N` skips the N rows after the header, whatever they hold
//! (one with another number of fields too). Without it, the rows at the top of
//! the data are skipped while they look like header rows (at most
//! [`MAX_DETECTED`]): no cell of a model column holds a number (not even with a
//! decimal comma or thousands separators), at least one holds text that is no
//! status string, and the time cell, when the time column is known by its
//! name, is no number or date-time. A row with a stamp is data, so a broken row
//! is never taken for a header. Every skipped row is quoted in a note; line
//! numbers stay the file's.

use std::iter::Peekable;

use crate::Result;
use csv::StringRecord;

use crate::IngestError;
use crate::cells::{decimal_comma, grouped};
use crate::lines::{LineCounter, line_text};

/// The most header rows detected; a file with more needs `--header-rows`.
pub(super) const MAX_DETECTED: usize = 10;

/// A cell that reads as a number in some dialect mpm reads.
fn holds_number(raw: &str) -> bool {
    matches!(quality::classify(raw, &[]), quality::Cell::Value(_))
        || decimal_comma(raw)
        || grouped(raw, '.').is_some()
        || grouped(raw, ',').is_some()
}

/// See the module doc; `used` are the model's columns, `time` the time column
/// when found by name.
fn looks_like_header(record: &StringRecord, used: &[usize], time: Option<usize>) -> bool {
    let cells = || used.iter().map(|&c| record.get(c).unwrap_or(""));
    let stamp = time
        .map(|c| record.get(c).unwrap_or(""))
        .is_some_and(|raw| {
            raw.trim().parse::<f64>().is_ok() || crate::time::parse_date_time(raw).is_ok()
        });
    !stamp
        && !cells().any(holds_number)
        && cells()
            .any(|raw| quality::classify(raw, &[]) == quality::Cell::Missing(quality::Kind::Text))
}

/// The rows skipped: their file lines and text as written.
pub(super) struct HeaderRows {
    rows: Vec<(usize, String)>,
    /// `--header-rows` was given.
    counted: Option<usize>,
}

/// Takes the extra header rows off the front of `records` (see the module
/// doc): `count` from `--header-rows`, else detected.
pub(super) fn skip<I>(
    records: &mut Peekable<I>,
    count: Option<usize>,
    used: &[usize],
    time: Option<usize>,
    text: &str,
    lines: &mut LineCounter<'_>,
    shown: &str,
) -> Result<HeaderRows>
where
    I: Iterator<Item = csv::Result<StringRecord>>,
{
    let mut rows = Vec::new();
    let keep = |rows: &mut Vec<(usize, String)>, start: usize, lines: &mut LineCounter<'_>| {
        let written: String = line_text(text, start).chars().take(60).collect();
        rows.push((lines.line_at(start), written));
    };
    let start = |r: &StringRecord| r.position().map_or(0, |p| p.byte() as usize);
    match count {
        Some(n) => {
            for _ in 0..n {
                match records.next() {
                    None => break,
                    Some(Ok(record)) => keep(&mut rows, start(&record), lines),
                    // A units row often has fewer fields than the header.
                    Some(Err(err))
                        if matches!(err.kind(), csv::ErrorKind::UnequalLengths { .. }) =>
                    {
                        keep(
                            &mut rows,
                            err.position().map_or(0, |p| p.byte() as usize),
                            lines,
                        );
                    }
                    Some(Err(err)) => {
                        let at = err.position().map_or(0, |p| p.byte() as usize);
                        return Err(IngestError::new(format!(
                            "{shown}: line {}: {err}",
                            lines.line_at(at)
                        )));
                    }
                }
            }
        }
        None => {
            while rows.len() < MAX_DETECTED {
                let Some(record) =
                    records.next_if(|r| r.as_ref().is_ok_and(|r| looks_like_header(r, used, time)))
                else {
                    break;
                };
                if let Ok(record) = record {
                    keep(&mut rows, start(&record), lines);
                }
            }
        }
    }
    Ok(HeaderRows {
        rows,
        counted: count,
    })
}

impl HeaderRows {
    /// The note quoting the skipped rows, when there are any.
    pub(super) fn note(&self, shown: &str) -> Option<String> {
        let (first, last) = (self.rows.first()?, self.rows.last()?);
        let lines = if self.rows.len() == 1 {
            format!("line {} is an extra header row", first.0)
        } else {
            format!("lines {}–{} are extra header rows", first.0, last.0)
        };
        let quoted: Vec<String> = self
            .rows
            .iter()
            .map(|(line, text)| format!("line {line}: `{text}`"))
            .collect();
        let why = match self.counted {
            Some(n) => format!("--header-rows {n}"),
            None => "no number in any model column; --header-rows N sets how many, \
                     --header-rows 0 reads them as data"
                .to_owned(),
        };
        Some(format!(
            "{shown}: {lines}, skipped ({why}): {}",
            quoted.join("; ")
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::{MAX_DETECTED, looks_like_header, skip};
    use crate::lines::LineCounter;
    use csv::StringRecord;

    fn row(cells: &[&str]) -> StringRecord {
        StringRecord::from(cells.to_vec())
    }

    #[test]
    fn a_header_row_has_text_no_number_and_no_stamp() {
        // Column 0 the time, 1–3 the model's.
        let used = [1, 2, 3];
        assert!(looks_like_header(
            &row(&["s", "t/h", "degC", "%"]),
            &used,
            Some(0)
        ));
        assert!(looks_like_header(
            &row(&["", "Feed flow", "", "Bad"]),
            &used,
            Some(0)
        ));
        // A number in one model column, in any dialect: data.
        for number in ["12.5", "12,5", "3,498.5", "3.498,5", "1 234"] {
            assert!(
                !looks_like_header(&row(&["s", "t/h", number, "%"]), &used, Some(0)),
                "{number}"
            );
        }
        // Only status strings and empty cells: data with missing values.
        assert!(!looks_like_header(
            &row(&["s", "Bad Input", "", "NaN"]),
            &used,
            Some(0)
        ));
        // A stamp, numeric or a date-time: data, whatever its cells.
        assert!(!looks_like_header(
            &row(&["12", "x", "y", "z"]),
            &used,
            Some(0)
        ));
        assert!(!looks_like_header(
            &row(&["2026-03-01 00:00", "x", "y", "z"]),
            &used,
            Some(0)
        ));
        // Without a known time column the model cells decide.
        assert!(looks_like_header(&row(&["12", "x", "y", "z"]), &used, None));
    }

    #[test]
    fn detection_stops_at_the_first_data_row_and_after_the_most_rows() {
        let mut text = "t,u\n".to_owned();
        for _ in 0..MAX_DETECTED + 2 {
            text.push_str("s,t/h\n");
        }
        text.push_str("0,1\n");
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let mut records = reader.records().peekable();
        let mut lines = LineCounter::new(&text);
        let rows = skip(&mut records, None, &[1], Some(0), &text, &mut lines, "f").unwrap();
        assert_eq!(rows.rows.len(), MAX_DETECTED);
        assert_eq!(rows.rows[0], (2, "s,t/h".to_owned()));
        assert_eq!(records.next().unwrap().unwrap().get(0), Some("s"));
        let note = rows.note("f").unwrap();
        assert!(
            note.starts_with("f: lines 2–11 are extra header rows, skipped (no number"),
            "{note}"
        );
        // Counted: exactly N rows, whatever they hold.
        let mut reader = csv::Reader::from_reader("t,u\n1,2\n3\n4,5\n".as_bytes());
        let mut records = reader.records().peekable();
        let mut lines = LineCounter::new("t,u\n1,2\n3\n4,5\n");
        let rows = skip(
            &mut records,
            Some(2),
            &[1],
            Some(0),
            "t,u\n1,2\n3\n4,5\n",
            &mut lines,
            "f",
        )
        .unwrap();
        assert_eq!(rows.rows, [(2, "1,2".to_owned()), (3, "3".to_owned())]);
        assert_eq!(records.next().unwrap().unwrap().get(0), Some("4"));
        assert!(rows.note("f").unwrap().contains("(--header-rows 2)"));
    }
}
