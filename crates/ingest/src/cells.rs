//! One cell of a model column: a number, or why it is not one.
//!
//! A cell goes through `quality::classify` first. Text it calls unknown gets
//! two more readings, each counted for a note:
//!
//! - a **decimal comma** (`12,5`): read when the file has one (`;`-separated,
//!   or `--decimal-comma`), otherwise an error naming the cell;
//! - **thousands separators** in a *quoted* field (`"3,498.89"`, `"3.498,89"`
//!   with a decimal comma, `"1 234.5"` with a space, a no-break space or a
//!   narrow no-break space): read when every group after the first has three
//!   digits and the first one to three (see [`grouped`]). A malformed grouping
//!   (`"3,49,8.89"`) stays text. A comma-grouped number without a decimal point
//!   (`"3,498"`) in a file with a decimal point is ambiguous (3498 or 3.498) and
//!   is the decimal-comma error. Unquoted, `3,498.89` is two fields of a
//!   comma-separated file, so a grouped number must be quoted to be one.

use crate::Result;

use crate::IngestError;

/// Separators written between groups of three digits besides `,` and `.`: a
/// space, a no-break space, a narrow no-break space.
const SPACES: [char; 3] = [' ', '\u{a0}', '\u{202f}'];

/// Looks like a number written with a decimal comma: `12,5`, `-0,25`.
pub(super) fn decimal_comma(raw: &str) -> bool {
    let body = raw.strip_prefix(['-', '+']).unwrap_or(raw);
    let mut parts = body.split(',');
    let (Some(a), Some(b), None) = (parts.next(), parts.next(), parts.next()) else {
        return false;
    };
    !a.is_empty()
        && !b.is_empty()
        && a.bytes().all(|c| c.is_ascii_digit())
        && b.bytes().all(|c| c.is_ascii_digit())
}

/// `raw` without its thousands separators and with a decimal point, when it is
/// a well-formed grouped number for the decimal mark `decimal` (`.` or `,`): an
/// optional sign, one to three digits, one or more groups of a separator and
/// three digits (the same separator every time, never the decimal mark), then
/// optionally the decimal mark and one or more digits. `None` otherwise.
pub(super) fn grouped(raw: &str, decimal: char) -> Option<String> {
    let (sign, body) = match raw.strip_prefix(['-', '+']) {
        Some(rest) => (&raw[..1], rest),
        None => ("", raw),
    };
    let (whole, fraction) = match body.split_once(decimal) {
        Some((whole, fraction)) => (whole, Some(fraction)),
        None => (body, None),
    };
    let separator = whole.chars().find(|c| !c.is_ascii_digit())?;
    let allowed = match decimal {
        '.' => separator == ',' || SPACES.contains(&separator),
        _ => separator == '.' || SPACES.contains(&separator),
    };
    if !allowed {
        return None;
    }
    let mut groups = whole.split(separator);
    let first = groups.next()?;
    let digits = |s: &str| s.bytes().all(|c| c.is_ascii_digit());
    if first.is_empty() || first.len() > 3 || !digits(first) {
        return None;
    }
    let mut number = format!("{sign}{first}");
    for group in groups {
        if group.len() != 3 || !digits(group) {
            return None;
        }
        number.push_str(group);
    }
    if let Some(fraction) = fraction {
        if fraction.is_empty() || !digits(fraction) {
            return None;
        }
        number.push('.');
        number.push_str(fraction);
    }
    Some(number)
}

/// Where a cell is, for messages: its file line, its 0-based column and the
/// column's header.
pub(super) struct At<'a> {
    pub line: usize,
    pub column: usize,
    pub name: &'a str,
}

impl std::fmt::Display for At<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "line {}, column {} (`{}`)",
            self.line,
            self.column + 1,
            self.name
        )
    }
}

/// Reads the cells of one file and counts what the notes report.
pub(super) struct CellReader<'a> {
    bad_values: &'a [f64],
    /// The file's decimal mark is a comma (`;`-separated, or `--decimal-comma`).
    comma_decimals: bool,
    decimal_cells: usize,
    /// With a decimal comma: the first cell read as a number with a point
    /// (`3.045`), and the first read with a comma, for [`Self::check_marks`].
    first_point: Option<String>,
    first_comma: Option<String>,
    grouped_cells: usize,
    grouped_example: Option<String>,
    text_cells: usize,
    text_examples: Vec<String>,
}

impl<'a> CellReader<'a> {
    pub(super) fn new(bad_values: &'a [f64], comma_decimals: bool) -> Self {
        Self {
            bad_values,
            comma_decimals,
            decimal_cells: 0,
            first_point: None,
            first_comma: None,
            grouped_cells: 0,
            grouped_example: None,
            text_cells: 0,
            text_examples: Vec::new(),
        }
    }

    /// The value of the cell `raw` (NaN when missing) and why it is missing.
    /// `quoted` tells whether the field was quoted in the file; it is asked
    /// only for text that could be a grouped number.
    pub(super) fn read(
        &mut self,
        raw: &str,
        quoted: impl FnOnce() -> bool,
        at: &At<'_>,
        shown: &str,
    ) -> Result<(f64, Option<quality::Kind>)> {
        let value = |text: &str, bad_values: &[f64]| match quality::classify(text, bad_values) {
            quality::Cell::Value(v) => (v, None),
            quality::Cell::Missing(kind) => (f64::NAN, Some(kind)),
        };
        match quality::classify(raw, self.bad_values) {
            quality::Cell::Value(v) => {
                if self.comma_decimals && self.first_point.is_none() && raw.contains('.') {
                    self.first_point = Some(format!("{at}: `{raw}`"));
                }
                return Ok((v, None));
            }
            quality::Cell::Missing(quality::Kind::Text) => {}
            quality::Cell::Missing(kind) => return Ok((f64::NAN, Some(kind))),
        }
        let decimal = if self.comma_decimals { ',' } else { '.' };
        if let Some(number) = grouped(raw, decimal).filter(|_| quoted()) {
            // `3,498` with a decimal point is the decimal-comma question below.
            let ambiguous = decimal == '.' && decimal_comma(raw);
            if !ambiguous {
                self.grouped_cells += 1;
                self.grouped_example
                    .get_or_insert_with(|| format!("{at}: `\"{raw}\"` = {number}"));
                return Ok(value(&number, self.bad_values));
            }
        }
        if decimal_comma(raw) {
            if self.comma_decimals {
                self.decimal_cells += 1;
                if self.first_comma.is_none() {
                    self.first_comma = Some(format!("{at}: `{raw}`"));
                }
                return Ok(value(&raw.replace(',', "."), self.bad_values));
            }
            return Err(IngestError::new(format!(
                "{shown}: {at}: `{raw}` looks like a number with a decimal comma (or, with \
                 three digits after the comma, a thousands separator); mpm reads a decimal \
                 point unless the file is `;`-separated or --decimal-comma is given, and a \
                 thousands separator only beside a decimal point (`\"3,498.0\"`)"
            )));
        }
        // Unknown text is shown as written: it may be a status string mpm does
        // not know, or a broken export.
        self.text_cells += 1;
        if self.text_examples.len() < 5 {
            self.text_examples.push(format!("{at}: `{raw}`"));
        }
        Ok((f64::NAN, Some(quality::Kind::Text)))
    }

    /// With a decimal comma, a number written with a point (`3.045`) is 3045
    /// where the point groups thousands, or 3.045 where the export mixed
    /// conventions: not a value to guess. It is an error, naming that cell and
    /// the reason the comma is the decimal mark (the flag, or a comma cell of the
    /// same file); a `;` file whose numbers all have points reads them as
    /// written. `flag`: `--decimal-comma` was given.
    pub(super) fn check_marks(&self, shown: &str, flag: bool) -> Result<()> {
        let Some(point) = &self.first_point else {
            return Ok(());
        };
        let why = match (&self.first_comma, flag) {
            (_, true) => "--decimal-comma was given".to_owned(),
            (Some(comma), false) => format!("{comma} has a decimal comma"),
            (None, false) => return Ok(()),
        };
        Err(IngestError::new(format!(
            "{shown}: {point} has a point where the file's decimal mark is a comma ({why}):              a thousands separator (`3.045` = 3045) or a decimal point is not a guess mpm              makes; export the column with one decimal mark (and no grouping), or write              grouped numbers quoted with their decimals (`\"3.045,0\"`)"
        )))
    }

    /// The notes on what was read: unknown text, decimal commas, thousands
    /// separators. `flag` says why the decimal comma was read.
    pub(super) fn notes(&self, shown: &str, flag: bool, notes: &mut Vec<String>) {
        if self.text_cells > 0 {
            notes.push(format!(
                "{shown}: {} cells are text that is not a number or a known status \
                 (they are missing): {}{}",
                self.text_cells,
                self.text_examples.join("; "),
                if self.text_cells > self.text_examples.len() {
                    "; …"
                } else {
                    ""
                }
            ));
        }
        if self.decimal_cells > 0 {
            notes.push(format!(
                "{shown}: {} cells read with a decimal comma (`12,5` = 12.5; {})",
                self.decimal_cells,
                if flag {
                    "--decimal-comma"
                } else {
                    "the file is `;`-separated"
                }
            ));
        }
        if let Some(example) = &self.grouped_example {
            notes.push(format!(
                "{shown}: {} quoted cells read with thousands separators (the first: {example})",
                self.grouped_cells
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{decimal_comma, grouped};

    #[test]
    fn well_formed_groupings_are_numbers_and_others_are_not() {
        let g = |raw, decimal| grouped(raw, decimal);
        assert_eq!(g("3,498.89", '.').as_deref(), Some("3498.89"));
        assert_eq!(g("-1,234,567", '.').as_deref(), Some("-1234567"));
        assert_eq!(g("+12,345.5", '.').as_deref(), Some("+12345.5"));
        assert_eq!(g("3.498,89", ',').as_deref(), Some("3498.89"));
        assert_eq!(g("1 234.5", '.').as_deref(), Some("1234.5"));
        assert_eq!(g("1\u{a0}234,5", ',').as_deref(), Some("1234.5"));
        assert_eq!(
            g("12\u{202f}345\u{202f}678", '.').as_deref(),
            Some("12345678")
        );
        // Malformed: a group of two, a first group of four, mixed separators,
        // a separator that is the decimal mark, nothing after the mark, no digits.
        for (raw, decimal) in [
            ("3,49,8.89", '.'),
            ("3,49", '.'),
            ("1234,567.0", '.'),
            ("1,2345.6", '.'),
            ("1.234.5678", ','),
            (",123", '.'),
            ("1,234 567", '.'),
            ("1.234.5", '.'),
            ("3,498.", '.'),
            ("3,498.8x", '.'),
            ("3.498,89", '.'),
            ("3,498.89", ','),
            ("1'234.5", '.'),
            ("1234.5", '.'),
            ("abc", '.'),
            ("", '.'),
        ] {
            assert_eq!(g(raw, decimal), None, "{raw}");
        }
    }

    #[test]
    fn a_decimal_comma_is_one_comma_between_digits() {
        assert!(decimal_comma("12,5"));
        assert!(decimal_comma("-0,25"));
        assert!(!decimal_comma("1,2,3"));
        assert!(!decimal_comma(",5"));
        assert!(!decimal_comma("1,a"));
    }
}
