//! Date-times of a time column as seconds since 1970-01-01T00:00:00Z, read with
//! jiff (its time-zone database bundled: no file of the machine is read, so
//! every machine reads a file alike).
//!
//! Without a `[data] time_format` a cell is ISO 8601 / RFC 3339 when it starts
//! `YYYY-`: the date, then optionally `T` or a space and `HH:MM`, `:SS`, a
//! fraction `.fff…` or `,fff…` (to the nanosecond), and an offset `Z`,
//! `±HH:MM`, `±HHMM` or `±HH`; else one of the historian forms of `forms.rs`.
//! `time_format = "excel"`, `"unix"` or a strftime pattern reads every cell so.
//! A stamp with an offset (or Unix seconds) is that instant; one without is
//! local time in `[data] time_zone`, UTC without one (`zone.rs`: the repeated
//! autumn hour by file order).

use jiff::Timestamp;
use jiff::civil::DateTime;
use jiff::fmt::strtime;
use jiff::fmt::temporal::Pieces;
use jiff::tz::{Offset, TimeZone};
use scenarios::TimeFormat;

mod forms;
mod zone;

pub(crate) use forms::excel_millis;

/// A stamp as written: an instant, or local time that a zone places.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Stamp {
    /// Seconds since 1970 (the stamp had an offset).
    Instant(f64),
    /// A civil date-time without an offset.
    Local(DateTime),
}

/// Seconds since 1970 of an instant (the fraction divided, not multiplied, so
/// `.25` stays exact).
fn seconds(instant: Timestamp) -> f64 {
    instant.as_second() as f64 + f64::from(instant.subsec_nanosecond()) / 1e9
}

/// A cell that starts like an ISO date (`YYYY-…`).
pub fn looks_like_iso(raw: &str) -> bool {
    raw.len() >= 10 && raw.as_bytes()[4] == b'-'
}

/// An ISO 8601 / RFC 3339 stamp.
fn parse_iso(raw: &str) -> Result<Stamp, String> {
    let bad =
        || format!("`{raw}` is not an ISO 8601 date-time (expected e.g. 2024-03-01T12:00:00Z)");
    if !looks_like_iso(raw) {
        return Err(bad());
    }
    let pieces = Pieces::parse(raw).map_err(|_| bad())?;
    if pieces.time_zone_annotation().is_some() {
        return Err(format!(
            "`{raw}`: a time-zone annotation `[…]` is not read; set `time_zone` in the \
             model file's [data] table"
        ));
    }
    let civil = pieces.date().to_datetime(pieces.time().unwrap_or_default());
    match pieces.offset() {
        Some(offset) => offset
            .to_numeric_offset()
            .to_timestamp(civil)
            .map(|t| Stamp::Instant(seconds(t)))
            .map_err(|_| format!("`{raw}`: outside the dates read")),
        None => Ok(Stamp::Local(civil)),
    }
}

/// Seconds since 1970 of an ISO 8601 date-time (no offset = UTC), or what is
/// wrong with it.
pub fn parse_date_time(raw: &str) -> Result<f64, String> {
    match parse_iso(raw)? {
        Stamp::Instant(t) => Ok(t),
        Stamp::Local(civil) => zone::Local::new(None).place(civil, None),
    }
}

/// The cell is a date-time mpm reads without a `time_format` (ISO 8601 or a
/// historian form): how a time column is found by its content.
pub fn is_date_time(raw: &str) -> bool {
    parse_date_time(raw).is_ok()
        || forms::shape(raw).is_some_and(|shape| {
            [false, true].into_iter().any(|day_first| {
                let patterns = forms::Patterns::new(shape, day_first);
                strtime::parse(patterns.pattern(raw), raw).is_ok()
            })
        })
}

/// How the date-times of one column are read: the format, the zone, and what
/// the column itself decided (its historian form, the day order of `a/b/year`).
#[derive(Debug, Clone)]
pub struct DateTimes {
    format: Option<TimeFormat>,
    local: zone::Local,
    /// The historian form of the column's first such stamp.
    form: Option<forms::Patterns>,
    /// `a/b/year` is day first; `None` until the column decides.
    day_first: Option<bool>,
    /// The first stamp of the column's form, for messages.
    first: Option<String>,
}

impl DateTimes {
    pub fn new(format: Option<TimeFormat>, zone: Option<TimeZone>) -> Self {
        Self {
            format,
            local: zone::Local::new(zone),
            form: None,
            day_first: None,
            first: None,
        }
    }

    /// The cell is read as a date-time rather than a number in model time
    /// units: always with a `time_format`, else when it is ISO-like or has a
    /// historian form's shape.
    pub fn is_date_time(&self, raw: &str) -> bool {
        self.format.is_some() || looks_like_iso(raw) || forms::shape(raw).is_some()
    }

    /// The column's `a/b/year` stamps need the day order decided from the
    /// whole column ([`DateTimes::decide_day_order`]) before they are read.
    pub fn needs_day_order(&self, raw: &str) -> bool {
        self.format.is_none()
            && self.day_first.is_none()
            && matches!(forms::shape(raw), Some(forms::Shape::Slash { .. }))
    }

    /// Decides the day order of `a/b/year` from the column's cells (file line,
    /// text); an error when every cell reads both ways.
    pub fn decide_day_order<S: AsRef<str>>(
        &mut self,
        cells: impl IntoIterator<Item = (usize, S)>,
    ) -> Result<(), String> {
        self.day_first = Some(forms::day_first(cells)?);
        Ok(())
    }

    /// The next stamp of the file, in file order, as seconds since 1970.
    pub fn parse(&mut self, raw: &str) -> Result<f64, String> {
        match self.stamp(raw)? {
            Stamp::Instant(t) => {
                self.local.record(t);
                Ok(t)
            }
            Stamp::Local(civil) => self.local.next(civil),
        }
    }

    /// The next stamp of a table in memory, given as nanoseconds since
    /// 1970-01-01T00:00:00: an instant when `zoned` (a pandas time stamp with a
    /// zone), else a wall-clock time (the digits of a stamp without a zone),
    /// placed in the zone like a file's local stamp. Seconds since 1970, and
    /// the stamp as ISO 8601 text for messages and reports.
    pub fn parse_nanos(&mut self, nanos: i64, zoned: bool) -> Result<(f64, String), String> {
        let stamp = Timestamp::from_nanosecond(i128::from(nanos)).map_err(|err| err.to_string())?;
        if zoned {
            let t = seconds(stamp);
            self.local.record(t);
            Ok((t, stamp.to_string()))
        } else {
            let civil = Offset::UTC.to_datetime(stamp);
            Ok((self.local.next(civil)?, civil.to_string()))
        }
    }

    /// A `--from`/`--to` bound: in the column's form, or ISO 8601; a bound in
    /// the repeated autumn hour is its first pass.
    pub fn parse_bound(&mut self, raw: &str) -> Result<f64, String> {
        let stamp = match self.stamp(raw) {
            Ok(stamp) => stamp,
            Err(why) => parse_iso(raw).map_err(|_| why)?,
        };
        match stamp {
            Stamp::Instant(t) => Ok(t),
            Stamp::Local(civil) => self.local.place(civil, None),
        }
    }

    fn stamp(&mut self, raw: &str) -> Result<Stamp, String> {
        match &self.format {
            Some(TimeFormat::Unix) => match raw.parse::<f64>() {
                // jiff's range of instants, years −9999 … 9999.
                Ok(t) if t.abs() <= 253_402_207_200.0 => Ok(Stamp::Instant(t)),
                _ => Err(
                    "not Unix seconds (time_format = \"unix\": seconds since 1970-01-01 UTC, \
                     e.g. 1709294400)"
                        .to_owned(),
                ),
            },
            Some(TimeFormat::Excel) => {
                let civil = forms::excel_seconds(raw)?;
                Ok(Stamp::Local(utc_civil(civil)?))
            }
            Some(TimeFormat::Pattern(pattern)) => read_pattern(pattern, raw)
                .map_err(|err| format!("not a date-time in time_format \"{pattern}\": {err}")),
            // Not part of the public enum's contract: refuse what is not known.
            Some(_) => Err("a time_format this mpm does not read".to_owned()),
            None if looks_like_iso(raw) => parse_iso(raw),
            None => self.historian(raw),
        }
    }

    /// A historian form: the column keeps the form of its first such stamp.
    fn historian(&mut self, raw: &str) -> Result<Stamp, String> {
        let shape = forms::shape(raw).ok_or_else(|| self.unknown_form(raw))?;
        if self.form.is_none() {
            if matches!(shape, forms::Shape::Slash { .. }) && self.day_first.is_none() {
                return Err(format!(
                    "`{raw}` reads as month/day/year and as day/month/year; set `time_format` \
                     in the model file's [data] table (or --time-format)"
                ));
            }
            self.form = Some(forms::Patterns::new(shape, self.day_first.unwrap_or(false)));
            self.first = Some(raw.to_owned());
        }
        let form = self.form.as_ref().expect("set above");
        if !form.fits(shape) {
            return Err(self.unknown_form(raw));
        }
        let pattern = form.pattern(raw);
        read_pattern(pattern, &forms::with_english_month(raw)).map_err(|err| {
            format!(
                "not a date-time in the column's form `{}` (read as \"{pattern}\"): {err}; \
                 set `time_format` in [data] if that is not the form",
                self.first.as_deref().unwrap_or(raw)
            )
        })
    }

    fn unknown_form(&self, raw: &str) -> String {
        match (&self.form, &self.first) {
            (Some(form), Some(first)) => format!(
                "`{raw}` is not in the column's form (`{first}`, {}); one form per column",
                form.date()
            ),
            _ => format!(
                "`{raw}` is no date-time form mpm detects (ISO 8601 2024-03-01T12:00:00Z, \
                 01-Mar-2026 14:03, 2026/03/01 14:03, 01.03.2026 14:03, 03/01/2026 14:03); \
                 set `time_format` in the model file's [data] table"
            ),
        }
    }
}

/// The civil date-time of seconds since 1970 read as UTC.
fn utc_civil(seconds: f64) -> Result<DateTime, String> {
    let whole = seconds.floor();
    let nanos = ((seconds - whole) * 1e9).round() as i32;
    Timestamp::new(whole as i64, 0)
        .and_then(|t| t.checked_add(jiff::SignedDuration::from_nanos(i64::from(nanos))))
        .map(|t| Offset::UTC.to_datetime(t))
        .map_err(|err| err.to_string())
}

/// A cell in a strftime pattern: an instant when it has an offset or Unix
/// seconds, else local time.
fn read_pattern(pattern: &str, raw: &str) -> Result<Stamp, String> {
    let parsed = strtime::parse(pattern, raw).map_err(|err| err.to_string())?;
    if parsed.offset().is_some()
        || parsed.timestamp().is_some()
        || parsed.iana_time_zone().is_some()
    {
        return parsed
            .to_timestamp()
            .map(|t| Stamp::Instant(seconds(t)))
            .map_err(|err| err.to_string());
    }
    parsed
        .to_datetime()
        .map(Stamp::Local)
        .map_err(|err| err.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_instants() {
        // `date -u -d 2024-03-01T12:00:00Z +%s` = 1709294400.
        assert_eq!(parse_date_time("2024-03-01T12:00:00Z"), Ok(1_709_294_400.0));
        assert_eq!(parse_date_time("1970-01-01"), Ok(0.0));
        assert_eq!(parse_date_time("2000-02-29 00:00"), Ok(951_782_400.0));
        // The same instant with an offset, and fractions.
        assert_eq!(
            parse_date_time("2024-03-01T13:30:00+01:30"),
            Ok(1_709_294_400.0)
        );
        assert_eq!(
            parse_date_time("2024-03-01T07:00:00-0500"),
            Ok(1_709_294_400.0)
        );
        assert_eq!(
            parse_date_time("2024-03-01T12:00:00.25Z"),
            Ok(1_709_294_400.25)
        );
    }

    #[test]
    fn malformed_stamps_say_so() {
        for raw in [
            "2024-13-01",
            "2023-02-29",
            "2024-03-01T25:00",
            "2024-03-01X",
            "2024-3-1",
            "2024-03-01T12:00:00.Z",
            // Multibyte text where the zone's digits go (once a panic).
            "2024-01-01T00:02:00+0€",
            "2024-01-01T00:02:00+€",
            "2024-01-01T00:02:00+01:€",
            "2024-01-01T00:02€",
            "2024-01-01€00:02",
            "2024-01-0€",
            "€€€€-01-01",
        ] {
            assert!(parse_date_time(raw).is_err(), "{raw}");
        }
    }

    #[test]
    fn a_zone_annotation_asks_for_time_zone() {
        let err = parse_date_time("2024-03-01T12:00[Europe/Berlin]").unwrap_err();
        assert!(
            err.contains("annotation") && err.contains("time_zone"),
            "{err}"
        );
    }

    fn berlin() -> Option<TimeZone> {
        Some(TimeZone::get("Europe/Berlin").unwrap())
    }

    #[test]
    fn an_offset_ignores_the_zone_and_local_time_follows_it() {
        // 2024-03-01 12:00 UTC = 13:00 in Berlin (CET, +01).
        let mut column = DateTimes::new(None, berlin());
        assert_eq!(column.parse("2024-03-01T12:00:00Z"), Ok(1_709_294_400.0));
        assert_eq!(column.parse("2024-03-01 13:00:01"), Ok(1_709_294_401.0));
        let mut column = DateTimes::new(TimeFormat::parse("%d.%m.%Y %H:%M %z").ok(), berlin());
        assert_eq!(column.parse("01.03.2024 12:00 +0000"), Ok(1_709_294_400.0));
        // Excel serial days are local time: 45352.5 is 12:00 in Berlin.
        let mut column = DateTimes::new(Some(TimeFormat::Excel), berlin());
        assert_eq!(column.parse("45352.5"), Ok(1_709_294_400.0 - 3600.0));
        // Unix seconds are instants.
        let mut column = DateTimes::new(Some(TimeFormat::Unix), berlin());
        assert_eq!(column.parse("1709294400"), Ok(1_709_294_400.0));
        assert!(column.parse("1e300").is_err());
    }

    #[test]
    fn a_column_keeps_its_first_form() {
        let mut column = DateTimes::new(None, None);
        assert_eq!(column.parse("01-Mar-2024 12:00:00"), Ok(1_709_294_400.0));
        assert_eq!(column.parse("1-mar-2024 12:01"), Ok(1_709_294_460.0));
        // ISO stays readable beside it; another historian form does not.
        assert_eq!(column.parse("2024-03-01T12:02:00Z"), Ok(1_709_294_520.0));
        let err = column.parse("01.03.2024 12:03").unwrap_err();
        assert!(
            err.contains("`01-Mar-2024 12:00:00`") && err.contains("one form per column"),
            "{err}"
        );
        // a/b/year waits for the column's decision.
        let mut column = DateTimes::new(None, None);
        assert!(column.needs_day_order("03/01/2024 12:00"));
        assert!(
            column
                .parse("03/01/2024 12:00")
                .unwrap_err()
                .contains("time_format")
        );
        column
            .decide_day_order([(2, "03/01/2024 12:00"), (3, "03/13/2024 12:00")])
            .unwrap();
        assert!(!column.needs_day_order("03/01/2024 12:00"));
        assert_eq!(column.parse("03/01/2024 12:00"), Ok(1_709_294_400.0));
        assert_eq!(column.parse("3/1/2024 12:01:00 PM"), Ok(1_709_294_460.0));
        let mut column = DateTimes::new(None, None);
        column.decide_day_order([(2, "13/01/2024 12:00")]).unwrap();
        assert_eq!(column.parse("01/03/2024 12:00"), Ok(1_709_294_400.0));
    }

    #[test]
    fn bounds_read_in_the_column_form_or_iso() {
        let mut column = DateTimes::new(TimeFormat::parse("%d.%m.%Y %H:%M").ok(), berlin());
        assert_eq!(column.parse_bound("01.03.2024 13:00"), Ok(1_709_294_400.0));
        assert_eq!(column.parse_bound("2024-03-01 13:00"), Ok(1_709_294_400.0));
        assert!(
            column
                .parse_bound("13:00")
                .unwrap_err()
                .contains("time_format")
        );
    }

    #[test]
    fn date_times_are_found_in_every_form() {
        for cell in [
            "2024-03-01T12:00:00Z",
            "01-Mar-2026 14:03:00",
            "2026/03/01 14:03",
            "01.03.2026 14:03",
            "03/01/2026 14:03:00",
            "13/01/2026 14:03",
        ] {
            assert!(is_date_time(cell), "{cell}");
        }
        for cell in [
            "12.5",
            "45352.5",
            "FIC-101",
            "13/13/2026 14:03",
            "01.13.2026 14:03",
        ] {
            assert!(!is_date_time(cell), "{cell}");
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(2000))]
        /// Any text, and any text after a valid date's prefix, gives a value
        /// or an error, never a panic; a value is finite.
        #[test]
        fn any_text_is_a_value_or_an_error(
            raw in "\\PC{0,30}",
            tail in "[0-9:+\\-.TZ €é]{0,12}",
        ) {
            for text in [raw.clone(), format!("2024-03-01{tail}"), format!("2024-03-01T12:00{tail}")] {
                if let Ok(v) = parse_date_time(&text) {
                    proptest::prop_assert!(v.is_finite(), "{text}: {v}");
                }
            }
        }

        /// Every format, in a zone or not, on any text and on stamps of each
        /// form with any tail: a finite value or an error.
        #[test]
        fn every_format_gives_a_value_or_an_error(
            raw in "\\PC{0,30}",
            tail in "[0-9:+\\-./ APM€é]{0,12}",
            berlin in proptest::bool::ANY,
        ) {
            let formats = [
                None,
                Some(TimeFormat::Excel),
                Some(TimeFormat::Unix),
                Some(TimeFormat::parse("%d.%m.%Y %H:%M").unwrap()),
            ];
            let zone = berlin.then(|| TimeZone::get("Europe/Berlin").unwrap());
            for format in formats {
                let mut column = DateTimes::new(format, zone.clone());
                for text in [
                    raw.clone(),
                    format!("01-Mar-2026{tail}"),
                    format!("2026/03/01 02{tail}"),
                    format!("25.10.2026 02:30{tail}"),
                    format!("03/13/2026{tail}"),
                    format!("4{tail}"),
                ] {
                    if column.needs_day_order(&text) {
                        let _ = column.decide_day_order([(2, text.as_str())]);
                    }
                    for v in [column.parse(&text), column.parse_bound(&text)].into_iter().flatten() {
                        proptest::prop_assert!(v.is_finite(), "{text}: {v}");
                    }
                    let _ = is_date_time(&text);
                }
            }
        }
    }
}
