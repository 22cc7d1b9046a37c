//! Reading a user's data file: the model's columns, the time column, every
//! cell through the data screen's classification, and what a user should know
//! about the file as notes.

use crate::Result;
use scenarios::{ModelSpec, RecordedData};

use crate::IngestError;
use crate::cells::{At, CellReader};
use crate::header::{columns, guess_delimiter};
use crate::header_rows;
use crate::lines::{LineCounter, field_is_quoted};
use crate::rows::Rows;
use crate::stamps::TimeColumn;

/// How to read a data file.
#[derive(Debug, Clone, Default)]
pub struct ReadOptions {
    /// `--time-column`: that column must exist. `None`: `t` when present.
    pub time_column: Option<String>,
    /// `--delimiter`; `None`: `,`, or `;` / tab when the header is one column
    /// that contains them.
    pub delimiter: Option<u8>,
    /// `--from`, `--to` as typed (numbers or date-times).
    pub from: Option<String>,
    /// See `from`.
    pub to: Option<String>,
    /// A baseline file: messages name `--baseline-from`/`--baseline-to`.
    pub baseline: bool,
    /// `--decimal-comma`: `12,5` is 12.5. Without it a decimal comma is read in
    /// `;`-separated files only.
    pub decimal_comma: bool,
    /// `--header-rows N`: rows after the header that are no data (units,
    /// descriptions), skipped. `None`: detected (`header_rows`).
    pub header_rows: Option<usize>,
    /// `--time-format` (`--baseline-time-format`): overrides the model file's
    /// `[data] time_format` for this file.
    pub time_format: Option<scenarios::TimeFormat>,
    /// `--time-zone` (`--baseline-time-zone`): overrides `[data] time_zone`.
    pub time_zone: Option<jiff::tz::TimeZone>,
}

/// A data file as read: the rows, and what the reader noticed.
#[derive(Debug)]
pub struct Recorded {
    /// Rows for the segmentation (NaN for a missing or bad cell; the data screen
    /// adds its own NaN cells).
    pub data: RecordedData,
    /// What a user should know: delimiter guessed, bad cells, repeated rows.
    pub notes: Vec<String>,
    /// `ds` CSV / report: the time column's name.
    pub time_name: Option<String>,
    /// Per used column (inputs, then outputs, in model order), per row: why the
    /// cell's text is not a value (`quality::classify`), `None` for a number.
    pub flags: Vec<Vec<Option<quality::Kind>>>,
}

/// Reads the model's input and output columns (found by name) and the time column
/// from a CSV file's text (UTF-8; [`crate::decode`] makes it from a file's
/// bytes); `shown` names the file in messages. Every error names the file, and
/// where it applies the line, column and name.
pub fn parse_recorded(
    text: &str,
    shown: &str,
    model: &ModelSpec,
    options: &ReadOptions,
) -> Result<Recorded> {
    parse(text, shown, model, options, false)
}

/// Reads a data file from its bytes: a workbook's worksheet (`.xlsx`, `.xls`,
/// `.ods`, … by the extension of `shown`; `sheet`, default the first) or CSV
/// text in any encoding [`crate::decode`] knows, then as [`parse_recorded`].
/// A workbook's numeric cells are numbers: a delimiter does not apply (an
/// error), and their decimal point is no decimal-mark question.
pub fn read_recorded(
    bytes: Vec<u8>,
    shown: &str,
    sheet: Option<&str>,
    model: &ModelSpec,
    options: &ReadOptions,
) -> Result<Recorded> {
    let workbook = crate::is_workbook(shown);
    if workbook && let Some(d) = options.delimiter {
        return Err(IngestError::new(format!(
            "{shown}: a workbook has cells, not fields: the delimiter `{}` does not apply \
             (leave it out)",
            if d == b'\t' {
                "tab".to_owned()
            } else {
                (d as char).to_string()
            }
        )));
    }
    let text = crate::data_text(bytes, shown, sheet)?;
    parse(&text, shown, model, options, workbook)
}

fn parse(
    text: &str,
    shown: &str,
    model: &ModelSpec,
    options: &ReadOptions,
    workbook: bool,
) -> Result<Recorded> {
    let mut notes = Vec::new();
    let (from_flag, to_flag) = if options.baseline {
        ("--baseline-from", "--baseline-to")
    } else {
        ("--from", "--to")
    };
    let delimiter = match options.delimiter {
        Some(d) => d,
        None => {
            let (d, guessed) = guess_delimiter(text);
            if let Some(name) = guessed {
                notes.push(format!(
                    "{shown}: the header has no comma; read as {name}-separated (--delimiter to choose)"
                ));
            }
            d
        }
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .delimiter(delimiter)
        .from_reader(text.as_bytes());
    let header = reader
        .headers()
        .map_err(|err| IngestError::new(format!("{shown}: cannot read the header row: {err}")))?
        .clone();
    let names: Vec<&str> = header.iter().collect();
    let mut lines = LineCounter::new(text);
    let mut records = reader.records().peekable();
    // The model's columns do not depend on the data rows; the header rows are
    // found from them, then the columns again with the first data row (for a
    // time column known by its content), so that its notes are given once.
    let named = columns(
        &names,
        None,
        model,
        options.time_column.as_deref(),
        shown,
        &mut Vec::new(),
    )?;
    let model_columns: Vec<usize> = named.inputs.iter().chain(&named.outputs).copied().collect();
    let header_rows = header_rows::skip(
        &mut records,
        options.header_rows,
        &model_columns,
        named.time,
        text,
        &mut lines,
        shown,
    )?;
    notes.extend(header_rows.note(shown));
    let first = records.peek().and_then(|r| r.as_ref().ok()).cloned();
    let columns = columns(
        &names,
        first.as_ref(),
        model,
        options.time_column.as_deref(),
        shown,
        &mut notes,
    )?;
    let (input_cols, output_cols, time_col) = (columns.inputs, columns.outputs, columns.time);
    let time_name = time_col.map(|c| names[c].to_owned());
    let unit = model.analysis.time_unit_seconds;
    let mut stamps = time_col.map(|_| {
        TimeColumn::new(
            unit,
            options
                .time_format
                .clone()
                .or_else(|| model.data.time_format.clone()),
            options
                .time_zone
                .clone()
                .or_else(|| model.data.time_zone.clone()),
        )
    });
    if let (Some(col), Some(stamps)) = (time_col, stamps.as_mut()) {
        let first_cell = first.as_ref().and_then(|r| r.get(col)).unwrap_or("");
        if stamps.date_times().needs_day_order(first_cell) {
            decide_day_order(text, delimiter, col, stamps).map_err(|why| {
                IngestError::new(format!(
                    "{shown}: column {} (`{}`): {why}",
                    col + 1,
                    names[col]
                ))
            })?;
        }
    }
    if stamps.is_none() && (options.from.is_some() || options.to.is_some()) {
        return Err(IngestError::new(format!(
            "{shown}: {from_flag}/{to_flag} need a time column (a header `t`, `time`, `timestamp`, `date` \
             or `datetime`, or name it with --time-column)"
        )));
    }
    let used: Vec<usize> = input_cols.iter().chain(&output_cols).copied().collect();
    let mut rows = Rows::new(shown, input_cols.len(), output_cols.len(), stamps.is_some());
    // A decimal comma cannot be a `;` file's delimiter, so it is read there.
    let comma_decimals = options.decimal_comma || delimiter == b';';
    let mut cells = CellReader::new(&model.data.bad_values, comma_decimals);
    let mut values = vec![0.0; used.len()];
    let mut kinds: Vec<Option<quality::Kind>> = vec![None; used.len()];
    let mut bounded = false;
    while let Some(record) = records.next() {
        let record = match record {
            Ok(record) => record,
            Err(err) => {
                let byte = err.position().map_or(0, |p| p.byte() as usize);
                let line = lines.line_at(byte);
                // A last line with too few or too many fields is a truncated
                // export or a footer (`End of data`): left out, with a note.
                if matches!(err.kind(), csv::ErrorKind::UnequalLengths { .. })
                    && records.peek().is_none()
                {
                    let written: String = text
                        .get(byte..)
                        .unwrap_or("")
                        .trim()
                        .chars()
                        .take(60)
                        .collect();
                    notes.push(format!(
                        "{shown}: line {line}, the last line (`{written}`): {}; left out as a \
                         truncated line or a footer",
                        csv_error_text(&err)
                    ));
                    break;
                }
                // Before any data row, a short row is most often a units row.
                let hint = if rows.data.lines.is_empty()
                    && matches!(err.kind(), csv::ErrorKind::UnequalLengths { .. })
                {
                    " (a units or description row under the header? --header-rows N skips N rows)"
                } else {
                    ""
                };
                return Err(IngestError::new(format!(
                    "{shown}: line {line}: {}{hint}",
                    csv_error_text(&err)
                )));
            }
        };
        let record_start = record.position().map_or(0, |p| p.byte() as usize);
        let line = lines.line_at(record_start);
        for ((value, kind), &col) in values.iter_mut().zip(kinds.iter_mut()).zip(&used) {
            let raw = record.get(col).unwrap_or("");
            let at = At {
                line,
                column: col,
                name: names[col],
            };
            let quoted = || field_is_quoted(text, record_start, col, delimiter);
            (*value, *kind) = cells.read(raw, quoted, &at, shown)?;
        }
        let mut stamp = None;
        if let (Some(col), Some(stamps)) = (time_col, stamps.as_mut()) {
            let raw = record.get(col).unwrap_or("");
            let t = stamps.parse(raw).map_err(|why| {
                IngestError::new(format!(
                    "{shown}: line {line}, column {} (`{}`): `{raw}`: {why}",
                    col + 1,
                    names[col]
                ))
            })?;
            // The bounds are read in the column's form, known from its first stamp.
            if !bounded {
                rows.window = (
                    stamps.window_bound(&options.from, from_flag)?,
                    stamps.window_bound(&options.to, to_flag)?,
                );
                bounded = true;
            }
            stamp = Some((t, raw));
        }
        rows.push(line, stamp, &values, &kinds)?;
    }
    if rows.data.lines.is_empty() {
        let why = if options.from.is_some() || options.to.is_some() {
            &format!(" in the {from_flag}/{to_flag} window")
        } else {
            " after the header"
        };
        return Err(IngestError::new(format!("{shown}: no data rows{why}")));
    }
    if !workbook {
        cells.check_marks(shown, options.decimal_comma)?;
    }
    cells.notes(shown, options.decimal_comma, &mut notes);
    let (mut data, flags) = rows.finish(model.data.duplicates, &mut notes)?;
    // Date-times become model time units relative to the first stamp.
    if let (Some(stamps), Some(time)) = (&stamps, data.time.as_mut()) {
        stamps.finish(time);
    }
    Ok(Recorded {
        data,
        notes,
        time_name,
        flags,
    })
}

/// `a/b/year` stamps: month or day first, decided from the whole time column
/// (a scan that stops at the first stamp with a field above 12).
fn decide_day_order(
    text: &str,
    delimiter: u8,
    col: usize,
    stamps: &mut TimeColumn,
) -> Result<(), String> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .delimiter(delimiter)
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut lines = LineCounter::new(text);
    let cells = reader.records().map_while(Result::ok).map(|record| {
        let line = lines.line_at(record.position().map_or(0, |p| p.byte() as usize));
        (line, record.get(col).unwrap_or("").to_owned())
    });
    stamps.date_times().decide_day_order(cells)
}

fn csv_error_text(err: &csv::Error) -> String {
    match err.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!("{len} fields, but the header has {expected_len}"),
        csv::ErrorKind::Utf8 { .. } => "not valid UTF-8 text".to_owned(),
        _ => err.to_string(),
    }
}
