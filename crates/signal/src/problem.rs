//! One validated problem for the method crates: the data, the segments that may be
//! read, the names of the series and the nominal lags, checked once.

use crate::error::SignalError;
use crate::lag::LagMatrix;
use crate::panel::{Data, Panel};
use crate::segments::Segments;

/// The names of the series, as a user reads them in every error and note: the
/// user's tags (or `ds_1 …`, `u_1 …` when there are none).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SeriesNames {
    /// One per output, e.g. `ds_1` or `ds_TI-1`.
    pub ds: Vec<String>,
    /// One per input, e.g. `u_1` or `FIC-101`.
    pub inputs: Vec<String>,
}

impl SeriesNames {
    /// `ds_1 … ds_ny` and `u_1 … u_nu` for the series of `data`.
    pub fn numbered(data: &Data<'_>) -> Self {
        Self {
            ds: (1..=data.outputs()).map(|i| format!("ds_{i}")).collect(),
            inputs: (1..=data.inputs()).map(|j| format!("u_{j}")).collect(),
        }
    }
}

/// What every method of mpm analyses, checked once: the closed-loop [`Data`]
/// (borrowed), the [`Segments`] that may be read, the [`SeriesNames`] and the
/// nominal lags ([`LagMatrix`]). Built by [`Problem::new`] (one segment over every
/// sample, numbered names) or [`Problem::builder`].
///
/// A problem holds, once built: at least one output and one input; every series
/// of one length `N`; one name per series; a lag per (output, input); segments
/// inside `0 … N`; every sample inside a segment finite (samples outside the
/// segments, e.g. the missing values that end a segment, are never read).
/// Whether a series varies is left to each method, which names it when it does
/// not ([`crate::check_varying_in`]).
///
/// ```
/// use signal::{Data, LagMatrix, Problem, Segments, SeriesNames, SignalError};
/// let ds = vec![vec![0.1, 0.4, f64::NAN, 0.3, 0.2]];
/// let u = vec![vec![1.0, 0.0, 1.0, 1.0, 0.0]];
/// let lags = LagMatrix::new(vec![vec![2]])?;
/// // The NaN lies between the two segments, so it is never read.
/// let problem = Problem::builder(Data::new(&ds, &u), lags.clone())
///     .segments(Segments::new(vec![0..2, 3..5], 5)?)
///     .names(SeriesNames { ds: vec!["ds_TI-1".into()], inputs: vec!["FIC-101".into()] })
///     .build()?;
/// assert_eq!(problem.names().inputs[0], "FIC-101");
/// // Over every sample, the NaN is refused by name.
/// let err = Problem::new(Data::new(&ds, &u), lags).unwrap_err();
/// assert!(err.to_string().starts_with("ds_1: value at index 2"), "{err}");
/// # Ok::<(), SignalError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Problem<'a> {
    data: Data<'a>,
    segments: Segments,
    names: SeriesNames,
    lags: LagMatrix,
}

/// The optional parts of a [`Problem`]; [`ProblemBuilder::build`] checks it.
#[derive(Clone, Debug)]
#[must_use = "a builder does nothing until `build` checks it"]
pub struct ProblemBuilder<'a> {
    data: Data<'a>,
    lags: LagMatrix,
    segments: Option<Segments>,
    names: Option<SeriesNames>,
}

impl<'a> ProblemBuilder<'a> {
    /// Read only the samples inside `segments` (default: one segment over every
    /// sample).
    pub fn segments(mut self, segments: Segments) -> Self {
        self.segments = Some(segments);
        self
    }

    /// Name the series in errors (default [`SeriesNames::numbered`]).
    pub fn names(mut self, names: SeriesNames) -> Self {
        self.names = Some(names);
        self
    }

    /// The problem, or the first check that fails, in this order: an output and
    /// an input ([`SignalError::NoSeries`]); one name per series and one lag per
    /// channel ([`SignalError::Dimension`]); every series as long as the first
    /// output's ([`SignalError::LengthMismatch`]); segments of series of that
    /// length ([`SignalError::Dimension`]); finite samples inside the segments
    /// ([`SignalError::NonFinite`], with the series' name and the sample's index).
    pub fn build(self) -> Result<Problem<'a>, SignalError> {
        let Self {
            data,
            lags,
            segments,
            names,
        } = self;
        if data.outputs() == 0 {
            return Err(SignalError::NoSeries {
                what: "ds (at least one output)",
            });
        }
        if data.inputs() == 0 {
            return Err(SignalError::NoSeries {
                what: "inputs (at least one)",
            });
        }
        let names = names.unwrap_or_else(|| SeriesNames::numbered(&data));
        dimension("series names (outputs)", names.ds.len(), data.outputs())?;
        dimension("series names (inputs)", names.inputs.len(), data.inputs())?;
        dimension("nominal lags (outputs)", lags.outputs(), data.outputs())?;
        dimension("nominal lags (inputs)", lags.inputs(), data.inputs())?;
        let named = || {
            data.disturbance
                .series()
                .iter()
                .zip(&names.ds)
                .chain(data.inputs.series().iter().zip(&names.inputs))
        };
        let first = data.disturbance[0].len();
        for (series, name) in named() {
            crate::check_same_length(&data.disturbance[0], &names.ds[0], series, name)?;
        }
        let segments = segments.unwrap_or_else(|| Segments::whole(first));
        dimension(
            "samples of the series (against the segments)",
            first,
            segments.series_len(),
        )?;
        for (series, name) in named() {
            for range in segments.ranges() {
                let part = &series[range.clone()];
                if let Some(k) = part.iter().position(|x| !x.is_finite()) {
                    return Err(SignalError::NonFinite {
                        what: name.clone(),
                        index: range.start + k,
                        value: part[k],
                    });
                }
            }
        }
        Ok(Problem {
            data,
            segments,
            names,
            lags,
        })
    }
}

fn dimension(what: &str, got: usize, expected: usize) -> Result<(), SignalError> {
    if got == expected {
        Ok(())
    } else {
        Err(SignalError::Dimension {
            what: what.to_owned(),
            got,
            expected,
        })
    }
}

impl<'a> Problem<'a> {
    /// `data` over every sample, series named [`SeriesNames::numbered`], checked.
    pub fn new(data: Data<'a>, lags: LagMatrix) -> Result<Self, SignalError> {
        Self::builder(data, lags).build()
    }

    /// A builder for segments and names; [`ProblemBuilder::build`] checks it.
    pub fn builder(data: Data<'a>, lags: LagMatrix) -> ProblemBuilder<'a> {
        ProblemBuilder {
            data,
            lags,
            segments: None,
            names: None,
        }
    }

    /// The data, borrowed from the caller.
    pub fn data(&self) -> &Data<'a> {
        &self.data
    }

    /// The segments whose samples may be read.
    pub fn segments(&self) -> &Segments {
        &self.segments
    }

    /// The names of the series.
    pub fn names(&self) -> &SeriesNames {
        &self.names
    }

    /// The nominal lags `s_ij`, `[output][input]`.
    pub fn lags(&self) -> &LagMatrix {
        &self.lags
    }

    /// Number of outputs `n_y`.
    pub fn outputs(&self) -> usize {
        self.data.outputs()
    }

    /// Number of inputs `n_u`.
    pub fn inputs(&self) -> usize {
        self.data.inputs()
    }

    /// Number of channels `n_y · n_u`, the tests a Bonferroni correction splits
    /// `α` over.
    pub fn channels(&self) -> usize {
        self.outputs() * self.inputs()
    }

    /// The problem on its longest segment ([`Segments::longest`]) alone, as one
    /// segment over every sample of a window of the data (no sample copied): what
    /// a method that regresses or filters across one continuous window reads. The
    /// problem itself when it is one segment over every sample.
    pub fn longest_segment(&self) -> Problem<'a> {
        if self.segments.is_whole() {
            return self.clone();
        }
        let longest = self.segments.longest();
        let cut = |panel: &Panel<'a>| {
            Panel::from_slices(panel.series().iter().map(|s| &s[longest.clone()]).collect())
        };
        Problem {
            data: Data {
                disturbance: cut(&self.data.disturbance),
                inputs: cut(&self.data.inputs),
            },
            segments: Segments::whole(longest.len()),
            names: self.names.clone(),
            lags: self.lags.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lags() -> LagMatrix {
        LagMatrix::new(vec![vec![1, 2]]).unwrap()
    }

    #[test]
    fn every_check_names_what_failed() {
        let ds = [vec![1.0, 2.0, 3.0]];
        let u = [vec![1.0, 0.0, 1.0], vec![0.0, 1.0]];
        let err = Problem::new(Data::new(&ds, &u), lags()).unwrap_err();
        assert!(err.to_string().contains("u_2 has 2"), "{err}");
        let u = [vec![1.0, 0.0, 1.0], vec![0.0, 1.0, f64::INFINITY]];
        let names = SeriesNames {
            ds: vec!["ds_TI".into()],
            inputs: vec!["A".into(), "B".into()],
        };
        let err = Problem::builder(Data::new(&ds, &u), lags())
            .names(names.clone())
            .build()
            .unwrap_err();
        assert_eq!(
            err,
            SignalError::NonFinite {
                what: "B".into(),
                index: 2,
                value: f64::INFINITY
            }
        );
        // Outside the segments the infinity is not read.
        let ok = Problem::builder(Data::new(&ds, &u), lags())
            .names(names)
            .segments(Segments::new(std::iter::once(0..2).collect(), 3).unwrap())
            .build();
        assert!(ok.is_ok());
        let short = Segments::new(std::iter::once(0..2).collect(), 2).unwrap();
        let err = Problem::builder(
            Data::new(&ds, &u[..1]),
            LagMatrix::new(vec![vec![1]]).unwrap(),
        )
        .segments(short)
        .build()
        .unwrap_err();
        assert!(
            matches!(
                err,
                SignalError::Dimension {
                    got: 3,
                    expected: 2,
                    ..
                }
            ),
            "{err}"
        );
        let err = Problem::new(Data::new(&ds, &u[..1]), lags()).unwrap_err();
        assert!(err.to_string().contains("nominal lags (inputs)"), "{err}");
        let none: [Vec<f64>; 0] = [];
        assert!(matches!(
            Problem::new(Data::new(&ds, &none), lags()),
            Err(SignalError::NoSeries { .. })
        ));
        let wrong_names = SeriesNames {
            ds: vec![],
            inputs: vec!["A".into(), "B".into()],
        };
        let err = Problem::builder(Data::new(&ds, &u), lags())
            .names(wrong_names)
            .build()
            .unwrap_err();
        assert!(err.to_string().contains("series names (outputs)"), "{err}");
    }

    #[test]
    fn the_longest_segment_is_a_window_of_the_callers_samples() {
        let ds = [vec![1.0, 2.0, f64::NAN, 4.0, 5.0, 6.0]];
        let u = [vec![0.0, 1.0, f64::NAN, 1.0, 0.0, 1.0]];
        let problem = Problem::builder(Data::new(&ds, &u), LagMatrix::new(vec![vec![1]]).unwrap())
            .segments(Segments::new(vec![0..2, 3..6], 6).unwrap())
            .build()
            .unwrap();
        let longest = problem.longest_segment();
        assert!(longest.segments().is_whole());
        assert_eq!(&longest.data().disturbance[0], &[4.0, 5.0, 6.0]);
        assert!(std::ptr::eq(longest.data().inputs[0].as_ptr(), &u[0][3]));
        assert_eq!(longest.longest_segment(), longest);
    }
}
