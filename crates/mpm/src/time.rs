//! ISO 8601 / RFC 3339 date-times as seconds since 1970-01-01T00:00:00Z.
//!
//! Accepted: `YYYY-MM-DD`, then optionally `T` or a space and `HH:MM`, `:SS`,
//! a fraction `.fff…`, and a zone `Z`, `±HH:MM` or `±HHMM`. Without a zone the
//! stamp is read as UTC: a historian exporting local time without an offset
//! shows a daylight-saving change as a repeated hour (an error) or a missing
//! hour (a gap).

/// Seconds since 1970 of a date-time, or what is wrong with it.
pub fn parse_date_time(raw: &str) -> Result<f64, String> {
    let bad =
        || format!("`{raw}` is not an ISO 8601 date-time (expected e.g. 2024-03-01T12:00:00Z)");
    let b = raw.as_bytes();
    let digits = |range: std::ops::Range<usize>| -> Result<i64, String> {
        let part = raw.get(range).ok_or_else(bad)?;
        if part.is_empty() || !part.bytes().all(|c| c.is_ascii_digit()) {
            return Err(bad());
        }
        part.parse::<i64>().map_err(|_| bad())
    };
    if b.len() < 10 || b[4] != b'-' || b[7] != b'-' {
        return Err(bad());
    }
    let year = digits(0..4)?;
    let month = digits(5..7)?;
    let day = digits(8..10)?;
    if !(1..=12).contains(&month) || day < 1 || day > days_in_month(year, month) {
        return Err(format!("`{raw}`: no such date"));
    }
    let mut seconds = 0.0;
    let mut rest = &raw[10..];
    if let Some(time) = rest.strip_prefix(['T', 't', ' ']) {
        let tb = time.as_bytes();
        if tb.len() < 5 || tb[2] != b':' {
            return Err(bad());
        }
        let offset = raw.len() - time.len();
        let hour = digits(offset..offset + 2)?;
        let minute = digits(offset + 3..offset + 5)?;
        let mut at = 5;
        let mut second = 0.0;
        if tb.get(5) == Some(&b':') {
            let whole = digits(offset + 6..offset + 8)? as f64;
            at = 8;
            let mut fraction = String::new();
            if matches!(tb.get(8), Some(b'.' | b',')) {
                at = 9;
                while tb.get(at).is_some_and(u8::is_ascii_digit) {
                    fraction.push(tb[at] as char);
                    at += 1;
                }
                if fraction.is_empty() {
                    return Err(bad());
                }
            }
            second = whole
                + if fraction.is_empty() {
                    0.0
                } else {
                    format!("0.{fraction}").parse::<f64>().map_err(|_| bad())?
                };
        }
        if hour > 23 || minute > 59 || second >= 61.0 {
            return Err(format!("`{raw}`: no such time of day"));
        }
        seconds = (hour * 3600 + minute * 60) as f64 + second;
        rest = &time[at..];
    }
    let zone = match rest {
        "" | "Z" | "z" => 0,
        // Byte positions below are character positions only in ASCII text.
        _ if !rest.is_ascii() => return Err(bad()),
        _ => {
            let sign = match rest.as_bytes()[0] {
                b'+' => 1,
                b'-' => -1,
                _ => return Err(bad()),
            };
            let body = &rest[1..];
            let (h, m) = match body.len() {
                5 if body.as_bytes()[2] == b':' => (&body[..2], &body[3..]),
                4 => (&body[..2], &body[2..]),
                2 => (&body[..2], "00"),
                _ => return Err(bad()),
            };
            let parse = |s: &str| {
                if s.bytes().all(|c| c.is_ascii_digit()) {
                    s.parse::<i64>().map_err(|_| bad())
                } else {
                    Err(bad())
                }
            };
            sign * (parse(h)? * 3600 + parse(m)? * 60)
        }
    };
    let days = days_from_civil(year, month, day);
    Ok((days * 86_400 - zone) as f64 + seconds)
}

fn leap(year: i64) -> bool {
    (year % 4 == 0 && year % 100 != 0) || year % 400 == 0
}

fn days_in_month(year: i64, month: i64) -> i64 {
    match month {
        2 if leap(year) => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

/// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's algorithm).
fn days_from_civil(year: i64, month: i64, day: i64) -> i64 {
    let y = if month <= 2 { year - 1 } else { year };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (month + 9) % 12;
    let doy = (153 * mp + 2) / 5 + day - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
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
    }
}
