//! The detection rules on one column: spikes (median/MAD of first differences),
//! sample-and-hold (period, phase), flatlines, constant columns.

use super::types::{Column, Hold};
use crate::cell::Kind;

/// `1.4826 · MAD` estimates σ of a normal sample.
const MAD_TO_SIGMA: f64 = 1.4826;

/// The median of `values` (reordered); `None` when empty.
fn median(values: &mut [f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mid = values.len() / 2;
    let (_, m, _) = values.select_nth_unstable_by(mid, f64::total_cmp);
    Some(*m)
}

/// The spike test (crate doc, rule 3). Returns the robust σ it used.
pub(super) fn flag_spikes(column: &mut Column, threshold: f64, max_samples: usize) -> Option<f64> {
    let finite: Vec<usize> = (0..column.values.len())
        .filter(|&r| column.values[r].is_finite())
        .collect();
    if finite.len() < 3 {
        return None;
    }
    let value = |m: usize| column.values[finite[m]];
    let diffs: Vec<f64> = (1..finite.len()).map(|m| value(m) - value(m - 1)).collect();
    let mut changes: Vec<f64> = diffs.iter().copied().filter(|d| *d != 0.0).collect();
    if changes.len() < MIN_CHANGES {
        return None;
    }
    let centre = median(&mut changes)?;
    changes.iter_mut().for_each(|d| *d = (*d - centre).abs());
    let sigma = MAD_TO_SIGMA * median(&mut changes)?;
    if sigma.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let limit = threshold * sigma;
    // diffs[m] is the step from finite cell m to m + 1.
    let jump = |m: usize| {
        let d = diffs[m] - centre;
        (d.abs() > limit).then_some(d > 0.0)
    };
    let mut spikes: Vec<usize> = Vec::new();
    let mut m = 0;
    while m < diffs.len() {
        let Some(sign) = jump(m) else {
            m += 1;
            continue;
        };
        let before = value(m);
        let size = diffs[m].abs();
        let last = (m + max_samples).min(diffs.len() - 1);
        let back = (m + 1..=last).find(|&e| {
            jump(e).is_some_and(|s| s != sign)
                && (value(e + 1) - before).abs() < 0.5 * size.min(diffs[e].abs())
        });
        match back {
            Some(e) => {
                spikes.extend((m + 1..=e).map(|c| finite[c]));
                m = e + 1;
            }
            None => m += 1,
        }
    }
    for r in spikes {
        column.values[r] = f64::NAN;
        column.flags[r] = Some(Kind::Spike);
    }
    Some(sigma)
}

/// Fewer changes than this: too little to estimate a scale or a period.
const MIN_CHANGES: usize = 10;

/// Constant over the finite cells by the shared rule of `signal` (also when
/// fewer than two cells are left).
pub(super) fn is_constant(values: &[f64]) -> bool {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    finite.len() < 2 || signal::check_varying(&finite, "column").is_err()
}

/// Row indices `r` where the value differs from row `r − 1` (both finite).
fn change_rows(values: &[f64]) -> Vec<usize> {
    (1..values.len())
        .filter(|&r| {
            let (a, b) = (values[r - 1], values[r]);
            a.is_finite() && b.is_finite() && a.to_bits() != b.to_bits()
        })
        .collect()
}

/// The most common residue of the change rows modulo `period`.
fn update_phase(values: &[f64], period: usize) -> usize {
    let mut counts = vec![0usize; period];
    for r in change_rows(values) {
        counts[r % period] += 1;
    }
    (0..period)
        .max_by_key(|&p| (counts[p], usize::MAX - p))
        .unwrap_or(0)
}

/// Share of the steps between changes that must be multiples of the period.
const HOLD_SHARE: f64 = 0.9;

/// The hold detection (crate doc, rule 4).
pub(super) fn detect_hold(values: &[f64], max_period: usize) -> Option<Hold> {
    let changes = change_rows(values);
    let pairs = (1..values.len())
        .filter(|&r| values[r - 1].is_finite() && values[r].is_finite())
        .count();
    if changes.len() < MIN_CHANGES || 2 * changes.len() > pairs {
        return None;
    }
    let gaps: Vec<usize> = changes.windows(2).map(|w| w[1] - w[0]).collect();
    let mut histogram = vec![0usize; max_period + 1];
    for &g in &gaps {
        if g <= max_period {
            histogram[g] += 1;
        }
    }
    let period = (2..=max_period).max_by_key(|&p| (histogram[p], usize::MAX - p))?;
    if histogram[period] == 0 {
        return None;
    }
    let multiples = gaps.iter().filter(|&&g| g % period == 0).count();
    if (multiples as f64) < HOLD_SHARE * gaps.len() as f64 {
        return None;
    }
    Some(hold_at(values, period, false))
}

/// The hold of period `period`: the phase and the first change at it.
pub(super) fn hold_at(values: &[f64], period: usize, declared: bool) -> Hold {
    let phase = update_phase(values, period);
    Hold {
        period,
        phase,
        declared,
        first_update: change_rows(values)
            .into_iter()
            .find(|r| r % period == phase),
    }
}

/// Flags runs of identical consecutive finite values longer than `limit` rows.
pub(super) fn flag_flatlines(column: &mut Column, limit: usize) {
    let n = column.values.len();
    let mut r = 0;
    while r < n {
        let v = column.values[r];
        if !v.is_finite() {
            r += 1;
            continue;
        }
        let start = r;
        while r < n && column.values[r].to_bits() == v.to_bits() {
            r += 1;
        }
        if r - start > limit {
            for c in start..r {
                column.values[c] = f64::NAN;
                column.flags[c] = Some(Kind::Flatline);
            }
        }
    }
}
