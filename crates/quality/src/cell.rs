//! One cell as a historian exports it: a number, or text that means "no value".

use serde::Serialize;

/// Why a cell or a stretch of a column is not used. The first five come from the
/// cell's text ([`classify`]); the others from the screen of the numbers
/// ([`crate::screen`]). Serialized in `snake_case` (`bad_value`, …).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// An empty cell.
    Empty,
    /// `NaN`, `#N/A`, `N/A`, `inf` and the like: a spreadsheet's or a program's
    /// "no number".
    Nan,
    /// A historian status string ([`STATUS_STRINGS`]): `Bad Input`, `Shutdown`, …
    Status,
    /// Any other text that is not a number.
    Text,
    /// A number declared bad (`[data] bad_values`, `--bad-value`): a sentinel
    /// such as `-9999`.
    BadValue,
    /// A gross error: the value leaves its neighbours by a jump and comes back.
    Spike,
    /// A value repeated unchanged for longer than the column's flatline limit.
    Flatline,
    /// The column changes only every `period` samples (sample-and-hold); a row of
    /// this kind covers the whole column.
    Hold,
    /// The column is constant over the analysed window; a row of this kind covers
    /// the whole column.
    Constant,
}

impl Kind {
    /// The name in reports: `empty`, `nan`, `status`, `text`, `bad_value`,
    /// `spike`, `flatline`, `hold`, `constant`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Empty => "empty",
            Self::Nan => "nan",
            Self::Status => "status",
            Self::Text => "text",
            Self::BadValue => "bad_value",
            Self::Spike => "spike",
            Self::Flatline => "flatline",
            Self::Hold => "hold",
            Self::Constant => "constant",
        }
    }

    /// Kinds that describe a whole column rather than some of its cells.
    pub fn is_column_kind(self) -> bool {
        matches!(self, Self::Hold | Self::Constant)
    }
}

/// What a cell holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell {
    /// A finite number that is not a declared bad value.
    Value(f64),
    /// No usable value, and why.
    Missing(Kind),
}

/// The status strings historians write instead of a value, compared without
/// regard to case, surrounding space or repeated inner spaces.
///
/// - OSIsoft PI (digital state set `SYSTEM`): `Bad`, `Bad Input`, `Bad Output`,
///   `Bad Data`, `Bad Quality`, `I/O Timeout`, `Shutdown`, `Calc Failed`,
///   `Calc Off`, `No Data`, `No Sample`, `No Result`, `Pt Created`, `Scan Off`,
///   `Scan Timeout`, `Comm Fail`, `Configure`, `Over Range`, `Under Range`,
///   `Out of Serv`, `Intf Shut`, `Not Connect`, `Arc Off-line`, `Invalid Data`,
///   `Equip Fail`, `Unit Down`, `Error`, `Failed`, `Doubtful`, `Substituted`,
///   `Manual Input`, `Trace`.
/// - Aspen IP.21 (quality status) and Honeywell PHD (confidence): `Bad`,
///   `Suspect`, `Questionable`, `Uncertain`, `Initial`, `No Status`, `Off-Scan`,
///   `Unavailable`, `Not Available`.
pub const STATUS_STRINGS: &[&str] = &[
    "bad",
    "bad input",
    "bad output",
    "bad data",
    "bad quality",
    "i/o timeout",
    "shutdown",
    "calc failed",
    "calc off",
    "no data",
    "no sample",
    "no result",
    "pt created",
    "scan off",
    "scan timeout",
    "comm fail",
    "configure",
    "over range",
    "under range",
    "out of serv",
    "intf shut",
    "not connect",
    "arc off-line",
    "invalid data",
    "equip fail",
    "unit down",
    "error",
    "failed",
    "doubtful",
    "substituted",
    "manual input",
    "trace",
    "suspect",
    "questionable",
    "uncertain",
    "initial",
    "no status",
    "off-scan",
    "unavailable",
    "not available",
];

/// Text a spreadsheet or a program writes for "no number".
const NAN_STRINGS: &[&str] = &[
    "nan",
    "-nan",
    "+nan",
    "#n/a",
    "n/a",
    "na",
    "#value!",
    "#div/0!",
    "#ref!",
    "#num!",
    "null",
    "none",
    "inf",
    "-inf",
    "+inf",
    "infinity",
    "-infinity",
    "+infinity",
];

/// A declared bad value matches a number within this fraction of its magnitude
/// (at least this much absolutely), so `-9999` and `-9999.0000001` match.
pub const BAD_VALUE_TOLERANCE: f64 = 1e-9;

/// Whether `value` is one of `bad_values` (within [`BAD_VALUE_TOLERANCE`]).
pub fn is_bad_value(value: f64, bad_values: &[f64]) -> bool {
    bad_values
        .iter()
        .any(|&b| (value - b).abs() <= BAD_VALUE_TOLERANCE * b.abs().max(1.0))
}

/// Classifies a number (a cell that arrived as a number, e.g. from a binary
/// format): non-finite → [`Kind::Nan`], a declared bad value →
/// [`Kind::BadValue`], else the value.
pub fn classify_number(value: f64, bad_values: &[f64]) -> Cell {
    if !value.is_finite() {
        Cell::Missing(Kind::Nan)
    } else if is_bad_value(value, bad_values) {
        Cell::Missing(Kind::BadValue)
    } else {
        Cell::Value(value)
    }
}

/// Classifies a cell's text (surrounding space ignored): a number goes through
/// [`classify_number`]; empty → [`Kind::Empty`]; `NaN`, `#N/A`, … →
/// [`Kind::Nan`]; a [`STATUS_STRINGS`] entry → [`Kind::Status`]; anything else →
/// [`Kind::Text`]. Never fails: what to do with odd text (e.g. a decimal comma)
/// is the reader's decision.
pub fn classify(raw: &str, bad_values: &[f64]) -> Cell {
    let text = raw.trim();
    if text.is_empty() {
        return Cell::Missing(Kind::Empty);
    }
    if let Ok(value) = text.parse::<f64>() {
        return classify_number(value, bad_values);
    }
    let folded: String = text
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .to_lowercase();
    if NAN_STRINGS.contains(&folded.as_str()) {
        Cell::Missing(Kind::Nan)
    } else if STATUS_STRINGS.contains(&folded.as_str()) {
        Cell::Missing(Kind::Status)
    } else {
        Cell::Missing(Kind::Text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_are_classified_by_their_text() {
        let bad = [-9999.0];
        assert_eq!(classify(" 12.5 ", &bad), Cell::Value(12.5));
        assert_eq!(classify("", &bad), Cell::Missing(Kind::Empty));
        assert_eq!(classify("   ", &bad), Cell::Missing(Kind::Empty));
        assert_eq!(classify("-9999", &bad), Cell::Missing(Kind::BadValue));
        assert_eq!(classify("-9999.0", &bad), Cell::Missing(Kind::BadValue));
        assert_eq!(classify("-9998", &bad), Cell::Value(-9998.0));
        assert_eq!(classify("NaN", &bad), Cell::Missing(Kind::Nan));
        assert_eq!(classify("#N/A", &bad), Cell::Missing(Kind::Nan));
        assert_eq!(classify("inf", &bad), Cell::Missing(Kind::Nan));
        assert_eq!(classify("Bad Input", &bad), Cell::Missing(Kind::Status));
        assert_eq!(classify("bad   input", &bad), Cell::Missing(Kind::Status));
        assert_eq!(classify("SHUTDOWN", &bad), Cell::Missing(Kind::Status));
        assert_eq!(classify("I/O Timeout", &bad), Cell::Missing(Kind::Status));
        assert_eq!(classify("Pt Created", &bad), Cell::Missing(Kind::Status));
        assert_eq!(classify("Suspect", &bad), Cell::Missing(Kind::Status));
        assert_eq!(classify("hello", &bad), Cell::Missing(Kind::Text));
        assert_eq!(classify("12,5", &bad), Cell::Missing(Kind::Text));
        // Without declared bad values a sentinel is a number.
        assert_eq!(classify("-9999", &[]), Cell::Value(-9999.0));
    }

    #[test]
    fn every_status_string_is_stored_folded() {
        for s in STATUS_STRINGS.iter().chain(NAN_STRINGS) {
            assert_eq!(*s, s.to_lowercase(), "{s}");
            assert!(!s.contains("  "), "{s}");
        }
    }
}
