//! The time column's cells: numbers in model time units, or date-times
//! (`crate::time`: ISO 8601, the historian forms, `[data] time_format` and
//! `time_zone`).

use scenarios::TimeFormat;

use crate::time::DateTimes;

/// Parses a time column: all numbers (model time units) or all date-times.
/// Date-times are kept as seconds since 1970 until [`TimeColumn::finish`].
pub(super) struct TimeColumn {
    unit_seconds: Option<f64>,
    kind: Option<bool>,
    date_times: DateTimes,
}

impl TimeColumn {
    pub(super) fn new(
        unit_seconds: Option<f64>,
        format: Option<TimeFormat>,
        zone: Option<jiff::tz::TimeZone>,
    ) -> Self {
        Self {
            unit_seconds,
            kind: None,
            date_times: DateTimes::new(format, zone),
        }
    }

    /// The date-times of the column, to decide what the column decides.
    pub(super) fn date_times(&mut self) -> &mut DateTimes {
        &mut self.date_times
    }

    /// One stamp in file order: a number, or seconds since 1970 for a date-time.
    pub(super) fn parse(&mut self, raw: &str) -> Result<f64, String> {
        self.read(raw, false)
    }

    /// A `--from`/`--to` bound (in the column's form or ISO 8601).
    pub(super) fn parse_bound(&mut self, raw: &str) -> Result<f64, String> {
        self.read(raw, true)
    }

    /// A `--from`/`--to` (`--baseline-from`, …) as typed, named `flag` in its
    /// error; `None` when not given.
    pub(super) fn window_bound(
        &mut self,
        raw: &Option<String>,
        flag: &str,
    ) -> Result<Option<f64>, crate::IngestError> {
        raw.as_ref()
            .map(|text| {
                self.parse_bound(text.trim())
                    .map_err(|why| crate::IngestError::new(format!("{flag} {text}: {why}")))
            })
            .transpose()
    }

    /// One stamp of a table in memory in order ([`DateTimes::parse_nanos`]):
    /// seconds since 1970 and the stamp's text.
    pub(super) fn parse_nanos(&mut self, nanos: i64, zoned: bool) -> Result<(f64, String), String> {
        self.need_unit()?;
        let read = self.date_times.parse_nanos(nanos, zoned)?;
        self.kind_is(true)?;
        Ok(read)
    }

    /// One stamp of a table in memory that is a number (model time units).
    pub(super) fn number(&mut self, value: f64) -> Result<f64, String> {
        if !value.is_finite() {
            return Err("not a time: expected a finite number (model time units)".to_owned());
        }
        self.kind_is(false)?;
        Ok(value)
    }

    fn need_unit(&self) -> Result<(), String> {
        if self.unit_seconds.is_none() {
            return Err("a date-time stamp needs the model's time unit: add \
                        `time_unit = \"min\"` (or \"s\", \"h\", \"d\") to the model file's \
                        [analysis] table"
                .to_owned());
        }
        Ok(())
    }

    /// The column is all date-times (`date`) or all numbers.
    fn kind_is(&mut self, date: bool) -> Result<(), String> {
        match self.kind {
            None => self.kind = Some(date),
            Some(k) if k != date => {
                return Err("the time column mixes numbers and date-times".to_owned());
            }
            Some(_) => {}
        }
        Ok(())
    }

    fn read(&mut self, raw: &str, bound: bool) -> Result<f64, String> {
        let date = self.date_times.is_date_time(raw);
        let value = if date {
            self.need_unit()?;
            if bound {
                self.date_times.parse_bound(raw)?
            } else {
                self.date_times.parse(raw)?
            }
        } else {
            match raw.parse::<f64>() {
                Ok(v) if v.is_finite() => v,
                _ => {
                    return Err(
                        "not a time: expected a number (model time units) or a date-time such as 2024-03-01T12:00:00Z (other forms: [data] time_format)"
                            .to_owned(),
                    );
                }
            }
        };
        self.kind_is(date)?;
        Ok(value)
    }

    /// Date-times: seconds since 1970 → model time units since the first stamp.
    /// Differences of stamps are what matters; the subtraction keeps them exact.
    pub(super) fn finish(&self, time: &mut [f64]) {
        if self.kind == Some(true) {
            let unit = self.unit_seconds.unwrap_or(1.0);
            let first = time.first().copied().unwrap_or(0.0);
            time.iter_mut().for_each(|t| *t = (*t - first) / unit);
        }
    }
}
