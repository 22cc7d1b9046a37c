//! The time column's cells: numbers in model time units, or date-times.

/// Parses a time column: all numbers (model time units) or all date-times.
/// Date-times are kept as seconds since 1970 until [`TimeColumn::finish`].
pub(super) struct TimeColumn {
    unit_seconds: Option<f64>,
    kind: Option<bool>,
}

/// A cell that starts like a date (`YYYY-…`): read as a date-time, not a number.
pub(super) fn looks_like_date(raw: &str) -> bool {
    raw.len() >= 10 && raw.as_bytes()[4] == b'-'
}

impl TimeColumn {
    pub(super) fn new(unit_seconds: Option<f64>) -> Self {
        Self {
            unit_seconds,
            kind: None,
        }
    }

    /// One stamp: a number, or seconds since 1970 for a date-time.
    pub(super) fn parse(&mut self, raw: &str) -> Result<f64, String> {
        let date = looks_like_date(raw);
        let value = if date {
            if self.unit_seconds.is_none() {
                return Err("a date-time stamp needs the model's time unit: add \
                            `time_unit = \"min\"` (or \"s\", \"h\", \"d\") to the model file's \
                            [analysis] table"
                    .to_owned());
            }
            crate::time::parse_date_time(raw)?
        } else {
            match raw.parse::<f64>() {
                Ok(v) if v.is_finite() => v,
                _ => {
                    return Err(
                        "not a time: expected a number (model time units) or an ISO 8601 date-time such as 2024-03-01T12:00:00Z"
                            .to_owned(),
                    );
                }
            }
        };
        match self.kind {
            None => self.kind = Some(date),
            Some(k) if k != date => {
                return Err("the time column mixes numbers and date-times".to_owned());
            }
            Some(_) => {}
        }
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
