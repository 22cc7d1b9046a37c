//! Local time → instant, in `[data] time_zone` (UTC without one).
//!
//! A historian that writes local time without an offset repeats an hour in
//! autumn and skips one in spring. The repeated hour is resolved by file order:
//! a stamp in it is the earlier of its two instants unless that instant lies
//! before the previous stamp of the file, i.e. unless the clock has stepped back
//! into the hour — then it is the later one. So the first pass of 02:30 is
//! summer time, the stamps after the step back are winter time, and a logger's
//! repeated row in the hour stays a repeated stamp. The skipped hour needs
//! nothing: local 01:59 → 03:00 is one minute. A stamp inside it names no
//! instant and is an error.

use jiff::civil::DateTime;
use jiff::tz::{AmbiguousOffset, Offset, TimeZone};

/// Places local stamps in a zone, remembering the previous stamp of the file.
#[derive(Debug, Clone)]
pub(super) struct Local {
    zone: Option<TimeZone>,
    previous: Option<f64>,
}

impl Local {
    pub(super) fn new(zone: Option<TimeZone>) -> Self {
        Self {
            zone,
            previous: None,
        }
    }

    /// The next stamp of the file is this instant (its own offset or placed).
    pub(super) fn record(&mut self, instant: f64) {
        self.previous = Some(instant);
    }

    /// The instant of a local date-time read in file order (it becomes the
    /// previous stamp).
    pub(super) fn next(&mut self, civil: DateTime) -> Result<f64, String> {
        let instant = self.place(civil, self.previous)?;
        self.previous = Some(instant);
        Ok(instant)
    }

    /// The instant of a local date-time given the previous stamp of the file
    /// (`None`: none yet, or a `--from`/`--to` bound: the earlier instant).
    pub(super) fn place(&self, civil: DateTime, previous: Option<f64>) -> Result<f64, String> {
        let Some(zone) = &self.zone else {
            return instant(Offset::UTC, civil);
        };
        match zone.to_ambiguous_timestamp(civil).offset() {
            AmbiguousOffset::Unambiguous { offset } => instant(offset, civil),
            AmbiguousOffset::Fold { before, after } => {
                let first = instant(before, civil)?;
                if previous.is_none_or(|p| first >= p) {
                    Ok(first)
                } else {
                    instant(after, civil)
                }
            }
            AmbiguousOffset::Gap { before, after } => Err(format!(
                "{civil} is no time in {}: the clocks change from UTC{before} to \
                 UTC{after} there and skip it",
                zone.iana_name().unwrap_or("the time zone")
            )),
        }
    }
}

/// Seconds since 1970 of a civil date-time at an offset.
fn instant(offset: Offset, civil: DateTime) -> Result<f64, String> {
    offset
        .to_timestamp(civil)
        .map(super::seconds)
        .map_err(|err| format!("{civil}: {err}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use jiff::civil::date;

    /// Milliseconds, compared as integers (every value here is whole).
    fn ms(seconds: f64) -> i64 {
        (seconds * 1e3).round() as i64
    }

    fn berlin() -> Local {
        Local::new(Some(TimeZone::get("Europe/Berlin").unwrap()))
    }

    // 2026-10-25 01:00 UTC: Berlin's clocks go from 03:00 CEST back to 02:00
    // CET, so 02:30 local is 00:30 UTC (CEST, +02) and then 01:30 UTC (CET).
    const OCT_25_0030_UTC: i64 = 1_792_888_200_000;

    #[test]
    fn the_repeated_hour_is_resolved_by_file_order() {
        let mut local = berlin();
        let at = |h, m| date(2026, 10, 25).at(h, m, 0, 0);
        let first = local.next(at(2, 30)).unwrap();
        assert_eq!(ms(first), OCT_25_0030_UTC);
        // A repeated row of the first pass is the same instant (a duplicate).
        assert_eq!(ms(local.next(at(2, 30)).unwrap()), OCT_25_0030_UTC);
        assert_eq!(
            ms(local.next(at(2, 59)).unwrap()),
            OCT_25_0030_UTC + 1_740_000
        );
        // The clock steps back: 02:00 again is the later offset, one minute on.
        assert_eq!(
            ms(local.next(at(2, 0)).unwrap()),
            OCT_25_0030_UTC + 1_800_000
        );
        let second = local.next(at(2, 30)).unwrap();
        assert_eq!(ms(second - first), 3_600_000);
        assert_eq!(
            ms(local.next(at(3, 0)).unwrap()),
            OCT_25_0030_UTC + 5_400_000
        );
    }

    #[test]
    fn a_bound_in_the_repeated_hour_is_its_first_pass() {
        let local = berlin();
        let civil = date(2026, 10, 25).at(2, 30, 0, 0);
        assert_eq!(ms(local.place(civil, None).unwrap()), OCT_25_0030_UTC);
        let just_after = (OCT_25_0030_UTC + 1000) as f64 / 1e3;
        assert_eq!(
            ms(local.place(civil, Some(just_after)).unwrap()),
            OCT_25_0030_UTC + 3_600_000
        );
    }

    #[test]
    fn the_skipped_hour_is_one_step_and_a_stamp_in_it_an_error() {
        let mut local = berlin();
        // 2026-03-29: 02:00 CET becomes 03:00 CEST (01:00 UTC).
        let before = local.next(date(2026, 3, 29).at(1, 59, 0, 0)).unwrap();
        let after = local.next(date(2026, 3, 29).at(3, 0, 0, 0)).unwrap();
        assert_eq!(ms(after - before), 60_000);
        assert_eq!(ms(after), 1_774_746_000_000);
        let err = local.next(date(2026, 3, 29).at(2, 30, 0, 0)).unwrap_err();
        assert!(
            err.contains("2026-03-29T02:30:00") && err.contains("Europe/Berlin"),
            "{err}"
        );
    }

    #[test]
    fn without_a_zone_local_time_is_utc() {
        let mut local = Local::new(None);
        assert_eq!(
            ms(local.next(date(2026, 10, 25).at(2, 30, 0, 0)).unwrap()),
            OCT_25_0030_UTC + 7_200_000
        );
    }
}
