//! The estimation sample of a regression on data in segments ([`Segments`], from
//! `signal`), and how the mean of each segment is handled.
//!
//! With the largest lag `L` the estimation rows of segment `[a, b)` are
//! `t = a + L … b − 1`, and the design of every model stacks these rows over the
//! segments, so no lag window crosses a border.

use std::ops::Range;

use serde::Serialize;

use crate::error::CausalityError;
pub use signal::Segments;

/// How the mean of the series enters the regressions (the `mean` setting).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MeanHandling {
    /// Every series is demeaned over each segment; no intercept is fitted (SPEC §4
    /// as written, and the numpy reference implementation).
    Demean,
    /// Every series is demeaned over each segment and every regression also has
    /// one intercept column per segment, so the offsets are fitted on exactly the
    /// estimation rows. The default: a `ds` with a step (a load change, or a
    /// mismatch seen through a set-point step) otherwise leaves a constant in the
    /// lagged columns that a regressor with a step of its own can pick up.
    #[default]
    Intercept,
}

impl MeanHandling {
    /// The setting's name as written in model files and reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::Demean => "demean",
            Self::Intercept => "intercept",
        }
    }
}

/// The rows of one estimation sample and the intercept columns of its designs.
#[derive(Clone, Debug)]
pub(crate) struct Design {
    /// Estimation rows, stacked in this order.
    pub(crate) rows: Vec<Range<usize>>,
    /// Number of intercept columns leading every design: one per row range with
    /// [`MeanHandling::Intercept`], none with [`MeanHandling::Demean`].
    pub(crate) intercepts: usize,
    /// `N_eff`, the stacked row count.
    pub(crate) effective_samples: usize,
}

impl Design {
    pub(crate) fn new(segments: &Segments, start: usize, mean: MeanHandling) -> Self {
        let rows = segments.estimation_rows(start);
        let effective_samples = rows.iter().map(|r| r.end - r.start).sum();
        let intercepts = match mean {
            MeanHandling::Demean => 0,
            MeanHandling::Intercept => rows.len(),
        };
        Self {
            rows,
            intercepts,
            effective_samples,
        }
    }
}

/// The name of intercept column `segment` (0-based) in every error: the one label
/// of an intercept, whatever model it is in.
pub(crate) fn intercept_label(segment: usize) -> String {
    format!("the intercept of segment {}", segment + 1)
}

/// One column of a design: `series(t − lag)` over the estimation rows, or the
/// indicator of one row range (an intercept).
#[derive(Clone, Copy, Debug)]
pub(crate) enum Column<'a> {
    Lag { series: &'a [f64], lag: usize },
    Intercept(usize),
}

impl Column<'_> {
    /// Writes the column over `rows` (stacked) into `out` (length `N_eff`).
    /// Every `series(t − lag)` lies inside the segment of `t` because rows start
    /// `start ≥ lag` samples after the segment's first.
    #[cfg(test)]
    pub(crate) fn fill(&self, rows: &[Range<usize>], out: &mut [f64]) {
        let parts: Vec<(usize, Range<usize>)> = rows.iter().cloned().enumerate().collect();
        self.fill_parts(&parts, out);
    }

    /// [`Column::fill`] over pieces of rows, each with the number of the row range
    /// (segment) it belongs to, stacked in order.
    pub(crate) fn fill_parts(&self, parts: &[(usize, Range<usize>)], out: &mut [f64]) {
        let mut at = 0;
        for (segment, range) in parts {
            let len = range.end - range.start;
            let dest = &mut out[at..at + len];
            match *self {
                Column::Lag { series, lag } => {
                    dest.copy_from_slice(&series[range.start - lag..range.end - lag]);
                }
                Column::Intercept(which) => dest.fill(if which == *segment { 1.0 } else { 0.0 }),
            }
            at += len;
        }
    }
}

/// `series` demeaned over each segment; samples outside every segment are set to 0
/// (they are never read). Fails on a non-finite sample inside a segment, and when
/// the series is constant inside every segment ([`signal::check_varying_in`]:
/// demeaned per segment, a series that only steps between segments is zero).
pub(crate) fn demeaned_by_segment(
    series: &[f64],
    segments: &Segments,
    name: &str,
) -> Result<Vec<f64>, CausalityError> {
    let mut out = vec![0.0; series.len()];
    signal::check_varying_in(series, segments, name).map_err(|error| match error {
        signal::SignalError::Constant { what } => CausalityError::ConstantSeries { series: what },
        other => CausalityError::Signal(other),
    })?;
    for range in segments.ranges() {
        let part = &series[range.clone()];
        let mean = signal::mean(part)?;
        for (o, v) in out[range.clone()].iter_mut().zip(part) {
            *o = v - mean;
        }
    }
    // Regressions square the data; an overflow there would surface as a misleading
    // rank deficiency or a NaN statistic, so refuse it by name here.
    if !out.iter().map(|v| v * v).sum::<f64>().is_finite() {
        return Err(CausalityError::Overflow {
            series: name.to_owned(),
            largest: segments
                .ranges()
                .iter()
                .flat_map(|r| &series[r.clone()])
                .fold(0.0, |m: f64, v| m.max(v.abs())),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimation_rows_start_a_lag_window_after_each_border() {
        let segments = Segments::new(vec![0..10, 12..15, 20..30], 30).unwrap();
        // L = 4: [0,10) gives 4..10; [12,15) is too short; [20,30) gives 24..30.
        assert_eq!(segments.estimation_rows(4), vec![4..10, 24..30]);
        assert_eq!(segments.samples(), 23);
        let design = Design::new(&segments, 4, MeanHandling::Intercept);
        assert_eq!(design.effective_samples, 12);
        assert_eq!(design.intercepts, 2);
        assert_eq!(
            Design::new(&segments, 4, MeanHandling::Demean).intercepts,
            0
        );
    }

    #[test]
    fn lagged_columns_never_cross_a_border() {
        // The series value is its index; segment borders at 10 and 20.
        let series: Vec<f64> = (0..30).map(|t| t as f64).collect();
        let segments = Segments::new(vec![0..10, 20..30], 30).unwrap();
        let start = 3;
        let design = Design::new(&segments, start, MeanHandling::Intercept);
        for lag in 0..=start {
            let mut out = vec![f64::NAN; design.effective_samples];
            Column::Lag {
                series: &series,
                lag,
            }
            .fill(&design.rows, &mut out);
            let expected: Vec<f64> = (3..10).chain(23..30).map(|t| (t - lag) as f64).collect();
            assert_eq!(out.len(), expected.len());
            for (got, want) in out.iter().zip(&expected) {
                assert!((got - want).abs() < 1e-12, "lag {lag}: {out:?}");
            }
            // Every value comes from the row's own segment.
            for (row, value) in out.iter().enumerate() {
                let own = if row < 7 { 0.0..10.0 } else { 20.0..30.0 };
                assert!(own.contains(value), "lag {lag} row {row}: {value}");
            }
        }
        let mut second = vec![f64::NAN; design.effective_samples];
        Column::Intercept(1).fill(&design.rows, &mut second);
        let ones: Vec<f64> = (0..14).map(|r| if r < 7 { 0.0 } else { 1.0 }).collect();
        assert_eq!(second.len(), ones.len());
        assert!(second.iter().zip(&ones).all(|(a, b)| (a - b).abs() < 1e-15));
    }

    #[test]
    fn each_segment_is_demeaned_on_its_own() {
        let series = [1.0, 2.0, 3.0, f64::NAN, 10.0, 14.0];
        let segments = Segments::new(vec![0..3, 4..6], 6).unwrap();
        let d = demeaned_by_segment(&series, &segments, "x").unwrap();
        let want = [-1.0, 0.0, 1.0, 0.0, -2.0, 2.0];
        assert!(d.iter().zip(&want).all(|(a, b)| (a - b).abs() < 1e-12));
    }
}
