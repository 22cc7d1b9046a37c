//! `[data] time_format` and `[data] time_zone`: how a data file's time column is
//! read, checked once here (the key and `mpm diagnose --time-format` /
//! `--time-zone` share these checks; the reader in `mpm` applies them).

use jiff::civil::date;
use jiff::fmt::strtime;
use jiff::tz::{Offset, TimeZone};

/// How the cells of a time column are read (`[data] time_format`). Without one
/// the reader takes numbers as model time units and detects ISO 8601 and the
/// common historian forms.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum TimeFormat {
    /// `"excel"`: serial days of Excel's 1900 date system (45352.5 =
    /// 2024-03-01 12:00), local time; from 61 (1900-03-01) on, since Excel
    /// counts a 1900-02-29 that never was.
    Excel,
    /// `"unix"`: seconds since 1970-01-01T00:00:00Z (an instant: the time zone
    /// does not apply).
    Unix,
    /// A strftime pattern read with jiff's `strtime` (`"%d/%m/%Y %H:%M"`); a
    /// stamp with an offset (`%z`) is that instant, others are local time.
    Pattern(String),
}

impl TimeFormat {
    /// `"excel"`, `"unix"` or a strftime pattern that can read what it writes
    /// (checked on a sample date-time, so a directive jiff only formats, such
    /// as `%Z`, is refused here and not on the first row).
    pub fn parse(text: &str) -> Result<Self, String> {
        match text {
            "excel" => return Ok(Self::Excel),
            "unix" => return Ok(Self::Unix),
            _ => {}
        }
        let expected = "expected `excel`, `unix` or a strftime pattern such as \
                        \"%d.%m.%Y %H:%M\" or \"%m/%d/%Y %I:%M:%S %p\"";
        if !text.contains('%') {
            return Err(format!("`{text}`: {expected}"));
        }
        let sample = date(2024, 3, 1)
            .at(13, 4, 5, 0)
            .to_zoned_datetime(TimeZone::fixed(Offset::constant(1)))
            .map_err(|err| err.to_string())?;
        let written =
            strtime::format(text, &sample).map_err(|err| format!("`{text}`: {err}; {expected}"))?;
        let read = strtime::parse(text, &written)
            .map_err(|err| format!("`{text}` cannot read what it writes (`{written}`): {err}"))?;
        if read.timestamp().is_none() && read.to_datetime().is_err() {
            return Err(format!(
                "`{text}` has no full date (`{written}`): it needs a year, a month and a day \
                 (%Y, %m or %b, %d)"
            ));
        }
        Ok(Self::Pattern(text.to_owned()))
    }
}

/// A zone of the bundled IANA database (`"Europe/Berlin"`, `"UTC"`); the
/// machine's own files are never read, so every machine reads a file alike.
pub fn time_zone(name: &str) -> Result<TimeZone, String> {
    TimeZone::get(name).map_err(|_| {
        format!(
            "`{name}` is not a zone of the IANA time-zone database; expected a name such as \
             \"Europe/Berlin\", \"America/Chicago\" or \"UTC\""
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_are_checked_once() {
        assert_eq!(TimeFormat::parse("excel"), Ok(TimeFormat::Excel));
        assert_eq!(TimeFormat::parse("unix"), Ok(TimeFormat::Unix));
        assert_eq!(
            TimeFormat::parse("%d.%m.%Y %H:%M"),
            Ok(TimeFormat::Pattern("%d.%m.%Y %H:%M".to_owned()))
        );
        assert_eq!(
            TimeFormat::parse("%s"),
            Ok(TimeFormat::Pattern("%s".to_owned()))
        );
        for (bad, says) in [
            ("Excel", "expected `excel`"),
            ("dd.mm.yyyy", "expected `excel`"),
            // Written by jiff but never read back.
            ("%Y-%m-%d %H:%M %Z", "cannot read what it writes"),
            ("%Y %!", "expected `excel`"),
            ("%H:%M", "no full date"),
        ] {
            let err = TimeFormat::parse(bad).unwrap_err();
            assert!(err.contains(says) && err.contains(bad), "{bad}: {err}");
        }
    }

    #[test]
    fn zones_come_from_the_bundled_database() {
        let berlin = time_zone("Europe/Berlin").unwrap();
        assert_eq!(berlin.iana_name(), Some("Europe/Berlin"));
        let err = time_zone("Europe/Berlinn").unwrap_err();
        assert!(err.contains("`Europe/Berlinn`"), "{err}");
    }
}
