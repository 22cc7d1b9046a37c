//! Workbooks (`.xlsx`, `.xlsm`, `.xlsb`, `.xls`, `.ods`) as the CSV text of one
//! worksheet, which [`parse_recorded`](crate::parse_recorded) then reads like
//! any export: tags, the time column by name or content, header and units rows,
//! status strings, bad values and segments follow the CSV rules unchanged.
//!
//! **Rows are lines.** Line N of the text is row N of the sheet as Excel
//! numbers it, field k column k counted from A: rows above the first used one
//! and blank rows are empty lines (the reader skips them and counts them), so
//! every line a note or an error names is the sheet's row. A line break inside
//! a text cell (a wrapped header, Alt+Enter) is written as a space, since a
//! quoted line break would shift every later line. A workbook does not store
//! trailing empty cells: short rows are padded with empty fields to the widest
//! row, as a CSV export writes them.
//!
//! **Cells.** Numbers in Rust's shortest round-trip form, so a value is the
//! same `f64` as a CSV export's text of it; date-time cells (a number with a
//! date format) as ISO 8601 without an offset, `YYYY-MM-DDTHH:MM:SS[.fff]`,
//! Excel's millisecond, from the 1900 or the 1904 date system — local time in
//! `[data] time_zone` then, UTC when none is set, as in a CSV file; a date cell
//! outside 1900-03-01 … 9999-12-31 (a time of day alone) and a duration cell
//! as their number of days. Text cells as written, quoted when they hold a
//! comma or a quote; booleans `TRUE`/`FALSE`; error cells as Excel shows them
//! (`#N/A`, `#DIV/0!`), so the data screen flags them; empty cells empty.
//!
//! **Memory.** `.xlsx` and `.xlsm` sheets are streamed cell by cell
//! (calamine's cell reader; the workbook's shared strings are held): beside
//! the file's bytes, the text and 16 bytes per row. A sheet whose cells are not
//! stored row by row, and `.xlsb`, `.xls` and `.ods` sheets are read whole
//! (calamine's `Range`, a cell per row and column of the used area).

use std::fmt::Write as _;
use std::io::Cursor;

use calamine::{CellErrorType, Data, DataRef, Ods, Range, Reader, SheetType, Xls, Xlsb, Xlsx};
use jiff::Timestamp;
use jiff::tz::Offset;

use crate::{IngestError, Result};

/// The file name endings read as workbooks (any case).
const EXTENSIONS: [&str; 5] = ["xlsx", "xlsm", "xlsb", "xls", "ods"];

/// Excel's limits (rows, columns): a cell beyond them is a broken file, and
/// would otherwise ask for millions of empty lines or fields.
const MAX_ROWS: u32 = 1_048_576;
const MAX_COLUMNS: u32 = 16_384;

/// Days from the 1900 date system's day 0 to the 1904 system's.
const DAYS_1900_TO_1904: f64 = 1_462.0;

type Bytes<'a> = Cursor<&'a [u8]>;

/// Whether a file of this name is read as a workbook: it ends in `.xlsx`,
/// `.xlsm`, `.xlsb`, `.xls` or `.ods`, in any case.
pub fn is_workbook(name: &str) -> bool {
    name.rsplit_once('.').is_some_and(|(_, ending)| {
        EXTENSIONS
            .iter()
            .any(|known| ending.eq_ignore_ascii_case(known))
    })
}

/// A data file's bytes as text for [`parse_recorded`](crate::parse_recorded):
/// a workbook by its name ([`is_workbook`], then [`workbook_text`] of `sheet`),
/// any other file through [`decode`](crate::decode). A sheet named for a file
/// that is no workbook is an error.
pub fn data_text(bytes: Vec<u8>, shown: &str, sheet: Option<&str>) -> Result<String> {
    if is_workbook(shown) {
        workbook_text(&bytes, shown, sheet)
    } else if let Some(sheet) = sheet {
        Err(IngestError::new(format!(
            "{shown}: sheet `{sheet}` asked for, but the file is no workbook (read as one when \
             its name ends in .xlsx, .xlsm, .xlsb, .xls or .ods)"
        )))
    } else {
        crate::decode(bytes, shown)
    }
}

/// The first worksheet of a workbook, or the one named `sheet` (exactly, else
/// the one name equal to it in any case), as CSV text whose line N is the
/// sheet's row N (see the module doc for how cells are written). The format is
/// known from the bytes: a zip archive is `.xlsx`/`.xlsm`, `.xlsb` or `.ods`, an
/// OLE file `.xls`. A corrupt or truncated file, an unknown sheet (the message
/// lists the worksheets) or a cell beyond Excel's limits is an error naming
/// `shown`.
///
/// ```
/// // The smallest workbook is no workbook at all: the error names the file.
/// let err = ingest::workbook_text(b"t,u,y\n", "unit.xlsx", None).unwrap_err();
/// assert!(err.message().starts_with("unit.xlsx: not a workbook"));
/// ```
pub fn workbook_text(bytes: &[u8], shown: &str, sheet: Option<&str>) -> Result<String> {
    let cannot = |err: &dyn std::fmt::Display| {
        IngestError::new(format!("{shown}: cannot read the workbook: {err}"))
    };
    match Container::of(bytes) {
        Some(Container::Ole) => {
            let mut book = Xls::new(Cursor::new(bytes)).map_err(|e| cannot(&e))?;
            let is_1904 = book.has_1904_epoch();
            read_whole(&mut book, is_1904, shown, sheet)
        }
        Some(Container::Zip) if is_ods(bytes) => {
            let mut book: Ods<Bytes<'_>> = Ods::new(Cursor::new(bytes)).map_err(|e| cannot(&e))?;
            read_whole(&mut book, false, shown, sheet)
        }
        Some(Container::Zip) => match Xlsx::new(Cursor::new(bytes)) {
            Ok(mut book) => streamed(&mut book, shown, sheet),
            // An .xlsb is a zip of binary parts; any other zip gets the error
            // of the common case, .xlsx.
            Err(xlsx_error) => match Xlsb::new(Cursor::new(bytes)) {
                Ok(mut book) => {
                    let is_1904 = book.has_1904_epoch();
                    read_whole(&mut book, is_1904, shown, sheet)
                }
                Err(_) => Err(cannot(&xlsx_error)),
            },
        },
        None if bytes.is_empty() => Err(IngestError::new(format!(
            "{shown}: not a workbook: the file is empty"
        ))),
        None => Err(IngestError::new(format!(
            "{shown}: not a workbook: an .xlsx, .xlsm, .xlsb or .ods file is a zip archive \
             (its first bytes `PK`), an .xls an OLE file; this file starts with {:02x?}",
            &bytes[..bytes.len().min(8)]
        ))),
    }
}

/// What the file's first bytes say it is.
enum Container {
    Zip,
    Ole,
}

impl Container {
    fn of(bytes: &[u8]) -> Option<Self> {
        if bytes.starts_with(b"PK\x03\x04") {
            Some(Self::Zip)
        } else if bytes.starts_with(&[0xd0, 0xcf, 0x11, 0xe0, 0xa1, 0xb1, 0x1a, 0xe1]) {
            Some(Self::Ole)
        } else {
            None
        }
    }
}

/// An OpenDocument file's first member is `mimetype`, stored, holding
/// `application/vnd.oasis.opendocument…` (its name at byte 30 of the zip).
fn is_ods(bytes: &[u8]) -> bool {
    bytes
        .get(30..)
        .is_some_and(|rest| rest.starts_with(b"mimetypeapplication/vnd.oasis.opendocument"))
}

/// The chosen worksheet of a format read whole (`.xls`, `.xlsb`, `.ods`) as CSV text.
fn read_whole<RS, R>(
    book: &mut R,
    is_1904: bool,
    shown: &str,
    sheet: Option<&str>,
) -> Result<String>
where
    RS: std::io::Read + std::io::Seek,
    R: Reader<RS>,
    R::Error: std::fmt::Display,
{
    let name = chosen(book.sheets_metadata(), shown, sheet)?;
    let range = book
        .worksheet_range(&name)
        .map_err(|e| in_sheet(shown, &name, &e))?;
    whole(&range, is_1904, shown)
}

fn in_sheet(shown: &str, name: &str, err: &dyn std::fmt::Display) -> IngestError {
    IngestError::new(format!("{shown}: sheet `{name}`: cannot read: {err}"))
}

/// The worksheet to read: `wanted` exactly, else the one worksheet of that
/// name in any case (spaces around it ignored), else an error listing them;
/// the first worksheet (chart and macro sheets passed over) without one.
fn chosen(sheets: &[calamine::Sheet], shown: &str, wanted: Option<&str>) -> Result<String> {
    let names: Vec<&str> = sheets
        .iter()
        .filter(|sheet| sheet.typ == SheetType::WorkSheet)
        .map(|sheet| sheet.name.as_str())
        .collect();
    let Some(wanted) = wanted else {
        return names
            .first()
            .map(|name| (*name).to_owned())
            .ok_or_else(|| IngestError::new(format!("{shown}: the workbook has no worksheet")));
    };
    if let Some(name) = names.iter().find(|name| **name == wanted) {
        return Ok((*name).to_owned());
    }
    let folded: Vec<&&str> = names
        .iter()
        .filter(|name| name.trim().to_lowercase() == wanted.trim().to_lowercase())
        .collect();
    match folded.as_slice() {
        [one] => Ok((**one).to_owned()),
        _ => Err(IngestError::new(format!(
            "{shown}: no worksheet `{wanted}`; the workbook has {}",
            names
                .iter()
                .map(|name| format!("`{name}`"))
                .collect::<Vec<_>>()
                .join(", ")
        ))),
    }
}

/// An `.xlsx` sheet cell by cell, or whole when its cells are not stored row
/// by row.
fn streamed(book: &mut Xlsx<Bytes<'_>>, shown: &str, sheet: Option<&str>) -> Result<String> {
    let name = chosen(book.sheets_metadata(), shown, sheet)?;
    let is_1904 = book.has_1904_epoch();
    let in_order = {
        let mut reader = book
            .worksheet_cells_reader(&name)
            .map_err(|e| in_sheet(shown, &name, &e))?;
        let mut text = SheetText::new(is_1904);
        loop {
            match reader.next_cell().map_err(|e| in_sheet(shown, &name, &e))? {
                None => break Some(text),
                Some(cell) => {
                    let (row, column) = cell.get_position();
                    let value = Value::of_ref(cell.get_value());
                    if !text.cell(row, column, value, shown)? {
                        break None;
                    }
                }
            }
        }
    };
    match in_order {
        Some(text) => Ok(text.finish()),
        None => {
            let range = book.worksheet_range(&name);
            whole(
                &range.map_err(|e| in_sheet(shown, &name, &e))?,
                is_1904,
                shown,
            )
        }
    }
}

/// A sheet read whole.
fn whole(range: &Range<Data>, is_1904: bool, shown: &str) -> Result<String> {
    let mut text = SheetText::new(is_1904);
    if let Some((top, left)) = range.start() {
        for (row, column, data) in range.used_cells() {
            // Positions inside a range calamine built fit in u32 plus its start.
            let (row, column) = (
                top.saturating_add(u32::try_from(row).unwrap_or(u32::MAX)),
                left.saturating_add(u32::try_from(column).unwrap_or(u32::MAX)),
            );
            // `used_cells` runs row by row, left to right.
            text.cell(row, column, Value::of_data(data), shown)?;
        }
    }
    Ok(text.finish())
}

/// One cell's content, from either of calamine's cell types.
enum Value<'a> {
    Empty,
    Float(f64),
    Int(i64),
    Text(&'a str),
    Bool(bool),
    /// A number with a date format: serial days.
    Date(f64),
    /// A number with a duration format (`[h]:mm`): days.
    Duration(f64),
    Error(&'a CellErrorType),
}

impl<'a> Value<'a> {
    fn of_ref(data: &'a DataRef<'a>) -> Self {
        match data {
            DataRef::Empty => Self::Empty,
            DataRef::Int(i) => Self::Int(*i),
            DataRef::Float(f) => Self::Float(*f),
            DataRef::String(s) | DataRef::DateTimeIso(s) | DataRef::DurationIso(s) => Self::Text(s),
            DataRef::SharedString(s) => Self::Text(s),
            DataRef::Bool(b) => Self::Bool(*b),
            DataRef::DateTime(d) if d.is_duration() => Self::Duration(d.as_f64()),
            DataRef::DateTime(d) => Self::Date(d.as_f64()),
            DataRef::Error(e) => Self::Error(e),
        }
    }

    fn of_data(data: &'a Data) -> Self {
        match data {
            Data::Empty => Self::Empty,
            Data::Int(i) => Self::Int(*i),
            Data::Float(f) => Self::Float(*f),
            Data::String(s) | Data::DateTimeIso(s) | Data::DurationIso(s) => Self::Text(s),
            Data::Bool(b) => Self::Bool(*b),
            Data::DateTime(d) if d.is_duration() => Self::Duration(d.as_f64()),
            Data::DateTime(d) => Self::Date(d.as_f64()),
            Data::Error(e) => Self::Error(e),
        }
    }

    fn is_empty(&self) -> bool {
        match self {
            Self::Empty => true,
            Self::Text(text) => text.is_empty(),
            _ => false,
        }
    }
}

/// The CSV text of a sheet, written cell by cell in row order.
struct SheetText {
    text: String,
    is_1904: bool,
    /// The 0-based row being written, `None` before the first cell.
    row: Option<u32>,
    /// The fields written in that row so far.
    fields: u32,
    /// Every row written: the text's length at its end, and its fields.
    rows: Vec<(usize, u32)>,
}

impl SheetText {
    fn new(is_1904: bool) -> Self {
        Self {
            text: String::new(),
            is_1904,
            row: None,
            fields: 0,
            rows: Vec::new(),
        }
    }

    /// Writes a cell at 0-based `row` and `column`; `false` (nothing written)
    /// when it comes before a cell already written.
    fn cell(&mut self, row: u32, column: u32, value: Value<'_>, shown: &str) -> Result<bool> {
        if value.is_empty() {
            return Ok(true);
        }
        if row >= MAX_ROWS || column >= MAX_COLUMNS {
            return Err(IngestError::new(format!(
                "{shown}: a cell at row {} and column {} lies beyond Excel's {MAX_ROWS} rows and \
                 {MAX_COLUMNS} columns: the workbook is broken",
                u64::from(row) + 1,
                u64::from(column) + 1
            )));
        }
        let blank_rows = match self.row {
            None => row,
            Some(current) if row > current => {
                self.rows.push((self.text.len(), self.fields));
                row - current
            }
            Some(current) if row == current && column >= self.fields => 0,
            Some(_) => return Ok(false),
        };
        if self.row != Some(row) {
            self.text
                .extend(std::iter::repeat_n('\n', blank_rows as usize));
            self.row = Some(row);
            self.fields = 0;
        }
        let separators = if self.fields == 0 {
            column
        } else {
            column - self.fields + 1
        };
        self.text
            .extend(std::iter::repeat_n(',', separators as usize));
        self.write(value);
        self.fields = column + 1;
        Ok(true)
    }

    fn write(&mut self, value: Value<'_>) {
        let text = &mut self.text;
        // Writing into a String cannot fail.
        let _ = match value {
            Value::Empty => Ok(()),
            Value::Float(number) | Value::Duration(number) => write!(text, "{number}"),
            Value::Int(number) => write!(text, "{number}"),
            Value::Bool(true) => write!(text, "TRUE"),
            Value::Bool(false) => write!(text, "FALSE"),
            Value::Error(error) => write!(text, "{error}"),
            Value::Text(cell) => {
                write_text(text, cell);
                Ok(())
            }
            Value::Date(serial) => write_date(text, serial, self.is_1904),
        };
    }

    /// The text, every row padded to the widest.
    fn finish(mut self) -> String {
        if self.row.is_some() {
            self.rows.push((self.text.len(), self.fields));
            self.text.push('\n');
        }
        let widest = self
            .rows
            .iter()
            .map(|&(_, fields)| fields)
            .max()
            .unwrap_or(0);
        if self.rows.iter().all(|&(_, fields)| fields == widest) {
            return self.text;
        }
        let short: usize = self
            .rows
            .iter()
            .map(|&(_, fields)| (widest - fields) as usize)
            .sum();
        let mut padded = String::with_capacity(self.text.len() + short);
        let mut from = 0;
        for &(end, fields) in &self.rows {
            padded.push_str(&self.text[from..end]);
            padded.extend(std::iter::repeat_n(',', (widest - fields) as usize));
            from = end;
        }
        padded.push_str(&self.text[from..]);
        padded
    }
}

/// A text cell as a CSV field: line breaks as spaces (a line is a row),
/// quoted when it holds the delimiter or a quote.
fn write_text(text: &mut String, cell: &str) {
    let one_line = |c: char| if matches!(c, '\r' | '\n') { ' ' } else { c };
    if cell.contains([',', '"']) {
        text.push('"');
        for c in cell.chars().map(one_line) {
            if c == '"' {
                text.push('"');
            }
            text.push(c);
        }
        text.push('"');
    } else {
        text.extend(cell.chars().map(one_line));
    }
}

/// A date cell as ISO 8601 without an offset (the milliseconds when there are
/// any), or its serial number outside the dates Excel writes.
fn write_date(text: &mut String, serial: f64, is_1904: bool) -> std::fmt::Result {
    let serial_1900 = if is_1904 {
        serial + DAYS_1900_TO_1904
    } else {
        serial
    };
    let Some(stamp) = crate::time::excel_millis(serial_1900)
        .ok()
        .and_then(|millis| Timestamp::from_millisecond(millis as i64).ok())
    else {
        return write!(text, "{serial}");
    };
    let civil = Offset::UTC.to_datetime(stamp);
    write!(
        text,
        "{:04}-{:02}-{:02}T{:02}:{:02}:{:02}",
        civil.year(),
        civil.month(),
        civil.day(),
        civil.hour(),
        civil.minute(),
        civil.second()
    )?;
    match civil.subsec_nanosecond() / 1_000_000 {
        0 => Ok(()),
        millis => write!(text, ".{millis:03}"),
    }
}

#[cfg(test)]
mod tests;
