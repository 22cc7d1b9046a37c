//! Borrowed views of the caller's series: no sample is copied to analyse a window
//! or to drop a burn-in.

use std::ops::{Index, Range};

use crate::error::SignalError;

/// Series-major data borrowed from the caller: one slice per series (a series of
/// an output's estimated disturbance, or of an input). The series should have one
/// length; the analyses that read a panel check that and name the series that
/// differs.
///
/// Build one from anything that holds slices (`Vec<Vec<f64>>`, `[&[f64]; 2]`,
/// `Vec<&[f64]>`); [`Panel::skip`] and [`Panel::window`] cut every series without
/// copying a sample.
///
/// ```
/// use signal::Panel;
/// let u = vec![vec![0.0, 1.0, 2.0, 3.0], vec![5.0, 6.0, 7.0, 8.0]];
/// let panel = Panel::new(&u);
/// let late = panel.skip(1);
/// assert_eq!(late.count(), 2);
/// assert_eq!(late.samples(), 3);
/// assert_eq!(&late[1], &[6.0, 7.0, 8.0]);
/// assert_eq!(panel.window(1..3)?.series()[0], &[1.0, 2.0]);
/// # Ok::<(), signal::SignalError>(())
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Panel<'a> {
    series: Vec<&'a [f64]>,
}

impl<'a> Panel<'a> {
    /// A view of `series`, one slice per series.
    pub fn new<S: AsRef<[f64]>>(series: &'a [S]) -> Self {
        Self {
            series: series.iter().map(AsRef::as_ref).collect(),
        }
    }

    /// A view of the given slices.
    pub fn from_slices(series: Vec<&'a [f64]>) -> Self {
        Self { series }
    }

    /// Number of series.
    pub fn count(&self) -> usize {
        self.series.len()
    }

    /// `true` without any series.
    pub fn is_empty(&self) -> bool {
        self.series.is_empty()
    }

    /// Samples of the first series (0 without a series).
    pub fn samples(&self) -> usize {
        self.series.first().map_or(0, |s| s.len())
    }

    /// The series, in order.
    pub fn series(&self) -> &[&'a [f64]] {
        &self.series
    }

    /// Every series without its first `burn_in` samples (empty where a series is
    /// shorter).
    pub fn skip(&self, burn_in: usize) -> Panel<'a> {
        Panel {
            series: self
                .series
                .iter()
                .map(|s| &s[burn_in.min(s.len())..])
                .collect(),
        }
    }

    /// Samples `range` of every series. An error when the range is reversed or
    /// a series is shorter than its end (naming the series, 0-based).
    pub fn window(&self, range: Range<usize>) -> Result<Panel<'a>, SignalError> {
        let mut series = Vec::with_capacity(self.series.len());
        for (k, s) in self.series.iter().enumerate() {
            if range.start > range.end || range.end > s.len() {
                return Err(SignalError::Window {
                    series: k,
                    start: range.start,
                    end: range.end,
                    len: s.len(),
                });
            }
            series.push(&s[range.clone()]);
        }
        Ok(Panel { series })
    }
}

impl Index<usize> for Panel<'_> {
    type Output = [f64];

    fn index(&self, index: usize) -> &[f64] {
        self.series[index]
    }
}

/// The closed-loop data of a diagnosis, borrowed: the estimated disturbance
/// `ds_i` of every output and every input `u_j`, over one window. Named fields,
/// so the two cannot be swapped unnoticed.
///
/// ```
/// use signal::Data;
/// let ds = vec![vec![0.1; 100], vec![0.2; 100]];
/// let u = vec![vec![1.0; 100]];
/// let data = Data::new(&ds, &u).skip(20); // drop a burn-in, no copy
/// assert_eq!((data.outputs(), data.inputs(), data.samples()), (2, 1, 80));
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Data<'a> {
    /// `ds_i`, one series per output.
    pub disturbance: Panel<'a>,
    /// `u_j`, one series per input.
    pub inputs: Panel<'a>,
}

impl<'a> Data<'a> {
    /// `disturbance[i]` the estimated disturbance of output `i`, `inputs[j]` input `j`.
    pub fn new<D: AsRef<[f64]>, U: AsRef<[f64]>>(disturbance: &'a [D], inputs: &'a [U]) -> Self {
        Self {
            disturbance: Panel::new(disturbance),
            inputs: Panel::new(inputs),
        }
    }

    /// Number of outputs `n_y`.
    pub fn outputs(&self) -> usize {
        self.disturbance.count()
    }

    /// Number of inputs `n_u`.
    pub fn inputs(&self) -> usize {
        self.inputs.count()
    }

    /// Samples of the first disturbance series.
    pub fn samples(&self) -> usize {
        self.disturbance.samples()
    }

    /// Both panels without their first `burn_in` samples.
    pub fn skip(&self, burn_in: usize) -> Data<'a> {
        Data {
            disturbance: self.disturbance.skip(burn_in),
            inputs: self.inputs.skip(burn_in),
        }
    }

    /// Samples `range` of both panels ([`Panel::window`]).
    pub fn window(&self, range: Range<usize>) -> Result<Data<'a>, SignalError> {
        Ok(Data {
            disturbance: self.disturbance.window(range.clone())?,
            inputs: self.inputs.window(range)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_borrow_the_callers_samples() {
        let ds = [vec![1.0, 2.0, 3.0]];
        let data = Data::new(&ds, &[[4.0, 5.0, 6.0]]);
        let w = data.window(1..3).unwrap();
        assert!(std::ptr::eq(w.disturbance[0].as_ptr(), &ds[0][1]));
        assert_eq!(&w.inputs[0], &[5.0, 6.0]);
    }

    #[test]
    fn a_window_past_a_series_is_an_error_naming_it() {
        let series: [&[f64]; 2] = [&[1.0, 2.0, 3.0], &[1.0]];
        let panel = Panel::new(&series);
        let err = panel.window(0..2).unwrap_err();
        assert_eq!(
            err,
            SignalError::Window {
                series: 1,
                start: 0,
                end: 2,
                len: 1
            }
        );
        assert!(err.to_string().contains("series 2"), "{err}");
        #[allow(clippy::reversed_empty_ranges)]
        let reversed = panel.window(2..1);
        assert!(reversed.is_err());
    }

    #[test]
    fn skip_past_the_end_leaves_empty_series() {
        let series = [vec![1.0, 2.0]];
        let panel = Panel::new(&series).skip(5);
        assert_eq!((panel.count(), panel.samples()), (1, 0));
    }
}
