//! The time stamps of a record: increasing, at the model's interval, and where
//! the gaps are.

use super::{GAP_FACTOR, INTERVAL_TOLERANCE, IRREGULAR_FACTOR, data_error};
use crate::error::ScenarioError;

/// Checks the time stamps: increasing, at `sample_time` within 1 % (median step).
/// Returns the breaks: row indices `r` where a gap lies between rows `r − 1` and
/// `r`, with the samples missing there.
/// `time_text`, the cells as written, is what the messages quote (else the
/// numbers of `time`).
pub(super) fn check_time(
    time: &[f64],
    time_text: Option<&[String]>,
    lines: &[usize],
    sample_time: f64,
    time_unit_seconds: Option<f64>,
) -> Result<Vec<(usize, usize)>, ScenarioError> {
    let stamp = |r: usize| match time_text {
        Some(text) => format!("`{}`", text[r]),
        None => format!("`{}`", time[r]),
    };
    let mut steps = Vec::with_capacity(time.len().saturating_sub(1));
    for r in 1..time.len() {
        let step = time[r] - time[r - 1];
        if step <= 0.0 || step.is_nan() {
            return Err(data_error(format!(
                "line {}: time stamp {} {} {} on line {}; stamps must increase",
                lines[r],
                stamp(r),
                if step == 0.0 { "repeats" } else { "is before" },
                stamp(r - 1),
                lines[r - 1],
            )));
        }
        steps.push(step);
    }
    if steps.is_empty() {
        return Ok(Vec::new());
    }
    let mut sorted = steps.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    if (median - sample_time).abs() > INTERVAL_TOLERANCE * sample_time {
        return Err(data_error(interval_message(
            median,
            sample_time,
            time_unit_seconds,
        )));
    }
    let mut breaks = Vec::new();
    for (index, &step) in steps.iter().enumerate() {
        let r = index + 1;
        if step < IRREGULAR_FACTOR * sample_time {
            return Err(data_error(format!(
                "line {}: time stamp {} is only {step} time units after {} on line {} \
                 (sample_time {sample_time}); the sampling is irregular there (compressed or \
                 jittered stamps: set [data] resample = \"linear\" to put the rows on the \
                 model's grid)",
                lines[r],
                stamp(r),
                stamp(r - 1),
                lines[r - 1]
            )));
        }
        if step > GAP_FACTOR * sample_time {
            let missing = ((step / sample_time).round() as usize)
                .saturating_sub(1)
                .max(1);
            breaks.push((r, missing));
        }
    }
    Ok(breaks)
}

/// The factors between the time units a model may use (s, min, h, d).
const UNIT_FACTORS: [f64; 5] = [24.0, 60.0, 1440.0, 3600.0, 86_400.0];

/// `time_unit` values and their seconds.
const UNITS: [(&str, f64); 4] = [("s", 1.0), ("min", 60.0), ("h", 3600.0), ("d", 86_400.0)];

/// The interval error. When the stamps' step is a unit factor (60, 3 600,
/// 1 440, 86 400, 24) times `sample_time` or its inverse, the stamps are in
/// another unit than the model: the message says which `time_unit` fits and
/// does not suggest a `sample_time` (analysing minute data as if the model's
/// seconds were minutes would be a diagnosis of the wrong plant).
pub(super) fn interval_message(
    median: f64,
    sample_time: f64,
    time_unit_seconds: Option<f64>,
) -> String {
    let ratio = median / sample_time;
    let head = format!(
        "the data are sampled every {median} time units (the median step of the time column), \
         but the model's sample_time is {sample_time}; they must agree within 1 %"
    );
    let near = |a: f64, b: f64| (a / b - 1.0).abs() <= INTERVAL_TOLERANCE;
    let Some(factor) = UNIT_FACTORS
        .iter()
        .copied()
        .find(|&f| near(ratio, f) || near(ratio, 1.0 / f))
    else {
        return format!(
            "{head}. The channels are continuous FOPDT, so setting sample_time = {median} in \
             the model file analyses the data at their own interval (a [noise] table is per \
             sample and would have to be re-identified at that interval); or resample the data \
             to {sample_time}"
        );
    };
    let shown = if ratio > 1.0 {
        format!("{factor} ×")
    } else {
        format!("1/{factor} of")
    };
    let unit = time_unit_seconds.and_then(|current| {
        UNITS
            .iter()
            .find(|(_, seconds)| near(current * ratio, *seconds))
            .map(|(name, _)| *name)
    });
    let advice = match unit {
        Some(name) => format!(
            "with date-time stamps, `time_unit = \"{name}\"` in [analysis] is the unit in which \
             the stamps are sample_time apart; check it is the unit of the model's sample_time, \
             time constants and dead times"
        ),
        None => "date-time stamps are read in [analysis] time_unit (\"s\", \"min\", \"h\", \
                 \"d\"): set it to the unit of the model's sample_time, time constants and dead \
                 times"
            .to_owned(),
    };
    format!(
        "{head}. The step is {shown} sample_time: the stamps are in another time unit than the \
         model ({advice}; numeric stamps are read in the model's own unit: convert them, e.g. \
         Excel serial days × 1440 for minutes). Changing sample_time instead would analyse the \
         wrong plant"
    )
}

#[cfg(test)]
mod tests {
    use super::interval_message;

    #[test]
    fn a_unit_factor_names_the_unit_and_never_a_sample_time() {
        // Minute data read with time_unit = "s": stamps 60 s apart, model 1 s.
        let m = interval_message(60.0, 1.0, Some(1.0));
        assert!(
            m.contains("60 × sample_time") && m.contains("time_unit = \"min\""),
            "{m}"
        );
        assert!(!m.contains("setting sample_time"), "{m}");
        // Excel serial days against a minute model: 1/1440, no unit known.
        let m = interval_message(1.0 / 1440.0, 1.0, None);
        assert!(
            m.contains("1/1440 of sample_time") && m.contains("× 1440"),
            "{m}"
        );
        assert!(!m.contains("setting sample_time"), "{m}");
        // Hours read as days: 1/24 of a day, with time_unit = "d" → "h".
        let m = interval_message(1.0 / 24.0, 1.0, Some(86_400.0));
        assert!(m.contains("time_unit = \"h\""), "{m}");
        // An interval that is no unit factor: sampled at twice the model's.
        let m = interval_message(2.0, 1.0, Some(60.0));
        assert!(m.contains("setting sample_time = 2"), "{m}");
    }
}
