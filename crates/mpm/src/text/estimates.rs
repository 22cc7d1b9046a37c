//! The estimates of the located channels in the readable reports (`analysis.rs`
//! calls [`write_estimates`] once, after the verdicts).

use std::io::{self, Write};

use scenarios::{BiasCorrection, EstimateRow, Report};

/// `9.65` / `-28.4` / `0.123`: three significant digits, at least one decimal.
pub(super) fn significant(x: f64) -> String {
    let magnitude = if x == 0.0 {
        0
    } else {
        x.abs().log10().floor() as i32
    };
    let decimals = (2 - magnitude).clamp(1, 6) as usize;
    format!("{x:.decimals$}")
}

/// `G21: gain 9.65 [8.91, 10.4] (model 6.6, × 1.46), τ 10.8 [9.8, 11.8] (model
/// 10.9), dead time 7 (model 7)`, then `, fitted jointly with G22` for a joint
/// fit and `; not bias-corrected: …` when the split-half correction was not
/// applied.
pub(super) fn estimate_line(row: &EstimateRow) -> String {
    let e = &row.estimate;
    let mut line = format!(
        "{}: gain {} [{}, {}] (model {}, × {:.2}), τ {} [{}, {}] (model {}, × {:.2}), dead time {} (model {})",
        row.name,
        significant(e.gain.value),
        significant(e.gain.low),
        significant(e.gain.high),
        e.model.gain,
        row.gain_ratio,
        significant(e.time_constant.value),
        significant(e.time_constant.low),
        significant(e.time_constant.high),
        e.model.time_constant,
        row.time_constant_ratio,
        e.dead_time,
        e.model.dead_time
    );
    if !row.jointly_with.is_empty() {
        line.push_str(&format!(
            ", fitted jointly with {}",
            row.jointly_with.join(", ")
        ));
    }
    if let BiasCorrection::NotApplied { reason } = &e.bias_correction {
        line.push_str(&format!("; not bias-corrected: {reason}"));
    }
    line
}

/// The estimates block: one line per estimated channel, one per channel not
/// estimated with its reason, and the corrected model's changes (before → after).
pub(super) fn write_estimates(out: &mut dyn Write, report: &Report) -> io::Result<()> {
    let Some(estimates) = &report.estimates else {
        return Ok(());
    };
    if estimates.rows.is_empty() && estimates.not_estimated.is_empty() {
        return Ok(());
    }
    let corrected = estimates
        .rows
        .iter()
        .any(|r| !matches!(r.estimate.bias_correction, BiasCorrection::Off));
    writeln!(
        out,
        "Estimates of the located channels ({} verdicts; closed-loop prediction error through the noise model, 95 % intervals{}):",
        estimates.rule,
        if corrected {
            "; gain and τ split-half bias-corrected"
        } else {
            ""
        }
    )?;
    for row in &estimates.rows {
        writeln!(out, "  {}", estimate_line(row))?;
    }
    for n in &estimates.not_estimated {
        writeln!(
            out,
            "  {}: not estimated ({}): {}",
            n.name, n.kind, n.reason
        )?;
    }
    if !estimates.rows.is_empty() {
        let changes: Vec<String> = estimates
            .rows
            .iter()
            .map(|row| {
                let e = &row.estimate;
                format!(
                    "{} gain {} → {}, τ {} → {}, dead time {} → {}",
                    row.name,
                    e.model.gain,
                    significant(e.gain.value),
                    e.model.time_constant,
                    significant(e.time_constant.value),
                    e.model.dead_time,
                    e.dead_time
                )
            })
            .collect();
        writeln!(out, "Corrected model: {}", changes.join("; "))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::significant;

    #[test]
    fn three_significant_digits_and_at_least_one_decimal() {
        assert_eq!(significant(9.6512), "9.65");
        assert_eq!(significant(10.412), "10.4");
        assert_eq!(significant(-28.35), "-28.4");
        assert_eq!(significant(0.12345), "0.123");
        assert_eq!(significant(1234.5), "1234.5");
        assert_eq!(significant(0.0), "0.00");
    }
}
