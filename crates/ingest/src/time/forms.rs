//! The historian forms read without a `time_format`, and Excel serial days.
//!
//! A cell's date part (up to the first space) is recognised by its shape, by
//! hand; the cell is then read with jiff's `strtime` in the pattern of that
//! shape and of its time part (`HH:MM`, `HH:MM:SS[.fff]`, either with `AM`/`PM`,
//! or none):
//!
//! | shape | example | pattern of the date |
//! |---|---|---|
//! | day, month name, year | `01-Mar-2026 14:03:00` | `%d-%b-%Y` |
//! | year / month / day | `2026/03/01 14:03` | `%Y/%m/%d` |
//! | day . month . year | `01.03.2026 14:03` | `%d.%m.%Y` |
//! | a / b / year | `03/01/2026 14:03:00` | `%m/%d/%Y` or `%d/%m/%Y`, from the column |
//!
//! `a/b/year` is month first (US) or day first: the column decides — a first
//! field above 12 makes it day first, a second field above 12 month first —
//! and a column where every stamp reads both ways is an error asking for
//! `time_format`.

/// The shape of a date part.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Shape {
    /// `01-Mar-2026`.
    MonthName,
    /// `2026/03/01`.
    YearSlash,
    /// `01.03.2026`, day first.
    Dots,
    /// `03/01/2026`: the first two fields as numbers.
    Slash { first: u32, second: u32 },
}

/// Days from Excel's day 0 (1899-12-30 in the serial numbers from 61 on) to
/// 1970-01-01.
const EXCEL_UNIX_DAYS: f64 = 25_569.0;

/// Excel serial days as seconds since 1970 of local time, rounded to the
/// millisecond Excel keeps. From 61 (1900-03-01) to 2 958 465 (9999-12-31).
pub(super) fn excel_seconds(raw: &str) -> Result<f64, String> {
    let serial: f64 = raw
        .parse()
        .map_err(|_| "not an Excel serial date (time_format = \"excel\": days since 1899-12-30, e.g. 45352.5)".to_owned())?;
    Ok(excel_millis(serial)? / 1000.0)
}

/// Excel serial days (the 1900 system) as milliseconds since 1970 of local
/// time, rounded to the millisecond Excel keeps: the one rule for serial days,
/// in a `time_format = "excel"` column and in a workbook's date cells. From 61
/// (1900-03-01) to 2 958 465 (9999-12-31).
pub(crate) fn excel_millis(serial: f64) -> Result<f64, String> {
    if !(61.0..2_958_466.0).contains(&serial) {
        return Err(format!(
            "{serial} is outside the Excel serial dates read (61 = 1900-03-01 to 2958465 = \
             9999-12-31)"
        ));
    }
    Ok(((serial - EXCEL_UNIX_DAYS) * 86_400_000.0).round())
}

fn digits(part: &str, widths: std::ops::RangeInclusive<usize>) -> Option<u32> {
    (widths.contains(&part.len()) && part.bytes().all(|b| b.is_ascii_digit()))
        .then(|| part.parse().ok())
        .flatten()
}

/// The shape of a cell's date part, `None` for anything else (ISO 8601 stamps
/// included: they are read apart).
pub(super) fn shape(raw: &str) -> Option<Shape> {
    let date = raw.split(' ').next().unwrap_or("");
    let fields = |sep: char| {
        let mut parts = date.split(sep);
        let three = (parts.next()?, parts.next()?, parts.next()?);
        parts.next().is_none().then_some(three)
    };
    if let Some((a, b, c)) = fields('/') {
        if digits(a, 4..=4).is_some() && digits(b, 1..=2).is_some() && digits(c, 1..=2).is_some() {
            return Some(Shape::YearSlash);
        }
        let (first, second) = (digits(a, 1..=2)?, digits(b, 1..=2)?);
        digits(c, 4..=4)?;
        return Some(Shape::Slash { first, second });
    }
    if let Some((a, b, c)) = fields('.') {
        digits(a, 1..=2)?;
        digits(b, 1..=2)?;
        digits(c, 4..=4)?;
        return Some(Shape::Dots);
    }
    let (a, b, c) = fields('-')?;
    digits(a, 1..=2)?;
    digits(c, 4..=4)?;
    english_month(b).map(|_| Shape::MonthName)
}

/// Month abbreviations of the exports mpm meets, lower case without a final
/// `.`, and the English one jiff's `%b` reads: English, German (`Mär`, `Mrz`,
/// `Mai`, `Okt`, `Dez`, Austrian `Jän`), French (`janv.`, `févr.`, `mars`,
/// `avr.`, `juin`, `juil.`, `août`, `sept.`, `déc.`, with or without accents),
/// Spanish (`ene`, `abr`, `ago`, `dic`), Italian (`gen`, `mag`, `giu`, `lug`,
/// `set`, `ott`), Dutch (`mrt`, `mei`) and Portuguese (`fev`, `out`, `dez`).
/// No abbreviation means two months in two languages, so no column is
/// ambiguous.
#[rustfmt::skip]
const MONTHS: [(&str, &str); 47] = [
    ("jan", "Jan"), ("feb", "Feb"), ("mar", "Mar"), ("apr", "Apr"), ("may", "May"),
    ("jun", "Jun"), ("jul", "Jul"), ("aug", "Aug"), ("sep", "Sep"), ("sept", "Sep"),
    ("oct", "Oct"), ("nov", "Nov"), ("dec", "Dec"),
    ("jän", "Jan"), ("jaen", "Jan"), ("mär", "Mar"), ("mrz", "Mar"), ("mai", "May"),
    ("okt", "Oct"), ("dez", "Dec"),
    ("janv", "Jan"), ("févr", "Feb"), ("fevr", "Feb"), ("fév", "Feb"), ("mars", "Mar"),
    ("avr", "Apr"), ("juin", "Jun"), ("juil", "Jul"), ("août", "Aug"), ("aout", "Aug"),
    ("déc", "Dec"),
    ("ene", "Jan"), ("abr", "Apr"), ("ago", "Aug"), ("dic", "Dec"),
    ("gen", "Jan"), ("mag", "May"), ("giu", "Jun"), ("lug", "Jul"), ("set", "Sep"),
    ("ott", "Oct"),
    ("mrt", "Mar"), ("mei", "May"),
    ("fev", "Feb"), ("out", "Oct"),
    ("juni", "Jun"), ("juli", "Jul"),
];

/// The English abbreviation of a month name of [`MONTHS`] (any case, a final
/// `.` dropped).
pub(super) fn english_month(name: &str) -> Option<&'static str> {
    let key = name.strip_suffix('.').unwrap_or(name).to_lowercase();
    MONTHS
        .iter()
        .find(|(n, _)| *n == key)
        .map(|(_, english)| *english)
}

/// `01-Mär-2026 14:03` as `01-Mar-2026 14:03`, for jiff's English `%b`; other
/// cells as they are.
pub(super) fn with_english_month(raw: &str) -> std::borrow::Cow<'_, str> {
    let date = raw.split(' ').next().unwrap_or("");
    let mut parts = date.splitn(3, '-');
    if let (Some(day), Some(month), Some(_)) = (parts.next(), parts.next(), parts.next())
        && let Some(english) = english_month(month)
        && english != month
    {
        let start = day.len() + 1;
        return format!("{}{english}{}", &raw[..start], &raw[start + month.len()..]).into();
    }
    raw.into()
}

/// The time parts read after a date, in the order of [`time_part`].
const TIME_PARTS: [&str; 5] = ["", " %H:%M", " %H:%M:%S%.f", " %I:%M %p", " %I:%M:%S%.f %p"];

/// Which of [`TIME_PARTS`] a cell has: by its colons and an `AM`/`PM` suffix.
fn time_part(raw: &str) -> usize {
    let Some((_, time)) = raw.split_once(' ') else {
        return 0;
    };
    let twelve = time
        .get(time.len().saturating_sub(2)..)
        .is_some_and(|s| s.eq_ignore_ascii_case("am") || s.eq_ignore_ascii_case("pm"));
    let colons = time.bytes().filter(|&b| b == b':').count();
    match (twelve, colons) {
        (false, 1) => 1,
        (false, _) => 2,
        (true, 1) => 3,
        (true, _) => 4,
    }
}

/// The patterns of one date shape, one per time part.
#[derive(Debug, Clone)]
pub(super) struct Patterns {
    shape: Shape,
    date: &'static str,
    full: [String; 5],
}

impl Patterns {
    /// The patterns of a shape; `day_first` decides `a/b/year`.
    pub(super) fn new(shape: Shape, day_first: bool) -> Self {
        let date = match shape {
            Shape::MonthName => "%d-%b-%Y",
            Shape::YearSlash => "%Y/%m/%d",
            Shape::Dots => "%d.%m.%Y",
            Shape::Slash { .. } if day_first => "%d/%m/%Y",
            Shape::Slash { .. } => "%m/%d/%Y",
        };
        Self {
            shape,
            date,
            full: TIME_PARTS.map(|time| format!("{date}{time}")),
        }
    }

    /// The cell's shape is this one (`a/b/year` with any fields).
    pub(super) fn fits(&self, shape: Shape) -> bool {
        matches!(
            (self.shape, shape),
            (Shape::Slash { .. }, Shape::Slash { .. })
        ) || self.shape == shape
    }

    /// The pattern that reads a cell of this shape.
    pub(super) fn pattern(&self, raw: &str) -> &str {
        &self.full[time_part(raw)]
    }

    /// The date pattern, for messages.
    pub(super) fn date(&self) -> &'static str {
        self.date
    }
}

/// Whether `a/b/year` stamps are day first, from the column's cells in file
/// order (file line, text): the first cell with a field above 12 decides.
/// Every cell reading both ways is an error naming the first one and the key.
pub(super) fn day_first<S: AsRef<str>>(
    cells: impl IntoIterator<Item = (usize, S)>,
) -> Result<bool, String> {
    let mut first_seen: Option<(usize, S)> = None;
    for (line, raw) in cells {
        if let Some(Shape::Slash { first, second }) = shape(raw.as_ref()) {
            if first > 12 {
                return Ok(true);
            }
            if second > 12 {
                return Ok(false);
            }
            if first_seen.is_none() {
                first_seen = Some((line, raw));
            }
        }
    }
    let (line, raw) = first_seen.map_or((0, String::new()), |(l, r)| (l, r.as_ref().to_owned()));
    Err(format!(
        "`{raw}` (line {line}) and every other stamp of the column read both as \
         month/day/year and as day/month/year; set `time_format` in the model file's \
         [data] table (or --time-format), e.g. \"%m/%d/%Y %H:%M:%S\" for month first, \
         \"%d/%m/%Y %H:%M:%S\" for day first"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_of_the_common_exports() {
        assert_eq!(shape("01-Mar-2026 14:03:00"), Some(Shape::MonthName));
        // Month names of other languages; a word that is no month is no form.
        assert_eq!(shape("01-Mär-2026 14:03:00"), Some(Shape::MonthName));
        assert_eq!(shape("01-févr.-2026 14:03"), Some(Shape::MonthName));
        assert_eq!(shape("01-Foo-2026 14:03"), None);
        assert_eq!(with_english_month("01-Okt-2026 14:03"), "01-Oct-2026 14:03");
        assert_eq!(with_english_month("05-déc.-2026"), "05-Dec-2026");
        assert_eq!(with_english_month("05-Dec-2026 01:02"), "05-Dec-2026 01:02");
        for (name, english) in MONTHS {
            assert_eq!(english_month(&name.to_uppercase()), Some(english), "{name}");
        }
        assert_eq!(shape("2026/03/01 14:03"), Some(Shape::YearSlash));
        assert_eq!(shape("1.3.2026 14:03"), Some(Shape::Dots));
        assert_eq!(
            shape("03/21/2026 2:03:00 PM"),
            Some(Shape::Slash {
                first: 3,
                second: 21
            })
        );
        for other in [
            "2026-03-01 14:03",
            "12.5",
            "1e3",
            "03/01/26",
            "03/01/2026/1",
            "0€/01/2026",
            "",
        ] {
            assert_eq!(shape(other), None, "{other}");
        }
    }

    #[test]
    fn time_parts_by_colons_and_suffix() {
        assert_eq!(time_part("01.03.2026"), 0);
        assert_eq!(time_part("01.03.2026 14:03"), 1);
        assert_eq!(time_part("01.03.2026 14:03:00.5"), 2);
        assert_eq!(time_part("3/1/2026 2:03 pm"), 3);
        assert_eq!(time_part("3/1/2026 2:03:00 AM"), 4);
    }

    #[test]
    fn the_column_decides_the_day_order() {
        let cells = [(2, "03/01/2026 00:00"), (3, "03/13/2026 00:00")];
        assert_eq!(day_first(cells), Ok(false));
        let cells = [(2, "03/01/2026 00:00"), (3, "13/03/2026 00:00")];
        assert_eq!(day_first(cells), Ok(true));
        let err = day_first([(2, "03/01/2026 00:00"), (3, "04/01/2026 00:00")]).unwrap_err();
        assert!(
            err.contains("`03/01/2026 00:00` (line 2)") && err.contains("time_format"),
            "{err}"
        );
    }

    #[test]
    fn excel_serial_days() {
        // 45352.5 = 2024-03-01 12:00 (1 709 294 400 s, `date -u -d 2024-03-01T12:00Z +%s`).
        assert_eq!(excel_seconds("45352.5"), Ok(1_709_294_400.0));
        // 25569 = 1970-01-01; one minute is 1/1440 of a day, to the millisecond.
        assert_eq!(excel_seconds("25569"), Ok(0.0));
        assert_eq!(
            excel_seconds(&(25_569.0 + 1.0 / 1440.0).to_string()),
            Ok(60.0)
        );
        assert_eq!(excel_seconds("61"), Ok(-2_203_891_200.0));
        for bad in ["60", "2958466", "1e300", "NaN", "inf", "x", "45352,5"] {
            assert!(excel_seconds(bad).is_err(), "{bad}");
        }
    }
}
