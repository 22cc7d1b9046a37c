//! Sweep charts from `mpm-scenarios`' own rows (feature `sweep`, off by default, so
//! the chart crate alone builds without the MPC and Clarabel): the one conversion
//! of `rates.json` rows into the plain [`RatePoint`]s of [`sweep_rates`], and the
//! charts' file stems, that `mpm sweep --out` and `cargo xtask reproduce-figures`
//! both draw.

use scenarios::sweep::{METHODS, RATES, Rate, RateRow};

use crate::error::FigureError;
use crate::rates::{RateMethod, RateName, RatePoint, sweep_rates};
use crate::render::Chart;

/// One chart of a sweep: one rate of one scenario.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SweepChart {
    /// The file stem `<scenario>-<rate>`, the rate's key with dashes (e.g.
    /// `wood-berry-g21-gain-false-channel`).
    pub stem: String,
    /// The rate drawn.
    pub rate: Rate,
    /// The chart.
    pub chart: Chart,
}

/// One chart per rate of [`RATES`], in that order, of the rows of `scenario` among
/// `rows` (the rows of `rates.json`, any scenarios); the methods in [`METHODS`]
/// order (their colours and legend).
pub fn sweep_charts(scenario: &str, rows: &[RateRow]) -> Result<Vec<SweepChart>, FigureError> {
    let mine: Vec<&RateRow> = rows.iter().filter(|r| r.scenario == scenario).collect();
    let methods: Vec<RateMethod<'static>> = METHODS
        .iter()
        .map(|m| RateMethod {
            key: m.key(),
            label: m.label(),
        })
        .collect();
    RATES
        .iter()
        .map(|&rate| {
            let points: Vec<RatePoint<'_>> = mine.iter().map(|r| point(r, rate)).collect();
            let name = RateName {
                key: rate.key(),
                label: rate.label(),
            };
            Ok(SweepChart {
                stem: sweep_stem(scenario, rate),
                rate,
                chart: sweep_rates(scenario, &methods, &points, name)?,
            })
        })
        .collect()
}

/// The file stem of the chart of `rate` of `scenario`: `<scenario>-<rate>`, the
/// rate's key with dashes (e.g. `wood-berry-g21-gain-false-channel`).
pub fn sweep_stem(scenario: &str, rate: Rate) -> String {
    format!("{scenario}-{}", rate.key().replace('_', "-"))
}

/// `rate` of `row`, as the chart reads it.
fn point(row: &RateRow, rate: Rate) -> RatePoint<'_> {
    RatePoint {
        method: &row.method,
        magnitude: row.magnitude,
        samples: row.samples,
        runs: row.runs,
        rate: rate.of(row),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row of `method` in `scenario` whose every rate is `value` (bounds ± 0.1).
    fn row(scenario: &str, method: &str, value: f64) -> RateRow {
        let (v, lo, hi) = (Some(value), Some(value - 0.1), Some(value + 0.1));
        RateRow {
            method: method.to_owned(),
            scenario: scenario.to_owned(),
            magnitude: 1.5,
            samples: 1000,
            runs: 10,
            detected: v,
            detected_lo: lo,
            detected_hi: hi,
            exact: v,
            exact_lo: lo,
            exact_hi: hi,
            false_channel: v,
            false_channel_lo: lo,
            false_channel_hi: hi,
            ambiguous: v,
            ambiguous_lo: lo,
            ambiguous_hi: hi,
            confident_false: v,
            confident_false_lo: lo,
            confident_false_hi: hi,
        }
    }

    /// Every rate of the scenario's rows only, each the chart of its points built
    /// by hand, under the stem of the file names.
    #[test]
    fn one_chart_per_rate_of_the_scenarios_rows_only() {
        let method = METHODS[0].key();
        let rows = [row("a", method, 0.5), row("b", method, 0.9)];
        let charts = sweep_charts("a", &rows).unwrap();
        assert_eq!(charts.len(), RATES.len());
        let methods: Vec<RateMethod<'_>> = METHODS
            .iter()
            .map(|m| RateMethod {
                key: m.key(),
                label: m.label(),
            })
            .collect();
        let stems: Vec<&str> = charts.iter().map(|c| c.stem.as_str()).collect();
        assert_eq!(
            stems,
            [
                "a-detected",
                "a-exact",
                "a-false-channel",
                "a-ambiguous",
                "a-confident-false"
            ]
        );
        for (chart, rate) in charts.iter().zip(RATES) {
            assert_eq!(chart.rate, rate);
            let by_hand = RatePoint {
                method,
                magnitude: 1.5,
                samples: 1000,
                runs: 10,
                rate: [Some(0.5), Some(0.5 - 0.1), Some(0.5 + 0.1)],
            };
            let name = RateName {
                key: rate.key(),
                label: rate.label(),
            };
            assert_eq!(
                chart.chart,
                sweep_rates("a", &methods, &[by_hand], name).unwrap()
            );
        }
    }
}
