//! Segments of consecutive samples of recorded data.
//!
//! Recorded data come in segments of consecutive samples (a gap in the time stamps
//! or a row with a missing value ends one). A lag window must not reach across a
//! border, so with the largest lag `L` the estimation rows of segment `[a, b)` are
//! `t = a + L … b − 1`. A single segment `[0, N)` gives the usual `t = L … N − 1`.

use std::ops::Range;

use crate::error::SignalError;

/// Segments of consecutive samples, `[start, end)` index ranges into series of
/// length `len`: sorted, disjoint and non-empty.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Segments {
    ranges: Vec<Range<usize>>,
    len: usize,
}

impl Segments {
    /// One segment holding every sample.
    pub fn whole(len: usize) -> Self {
        Self {
            ranges: std::iter::once(0..len).filter(|r| !r.is_empty()).collect(),
            len,
        }
    }

    /// Segments of series of length `len`; refused unless sorted, disjoint,
    /// non-empty and inside `0 … len`.
    pub fn new(ranges: Vec<Range<usize>>, len: usize) -> Result<Self, SignalError> {
        let mut previous_end = 0;
        for (index, range) in ranges.iter().enumerate() {
            if range.start >= range.end || range.start < previous_end || range.end > len {
                return Err(SignalError::InvalidSegment {
                    index: index + 1,
                    start: range.start,
                    end: range.end,
                    len,
                });
            }
            previous_end = range.end;
        }
        Ok(Self { ranges, len })
    }

    /// The segments.
    pub fn ranges(&self) -> &[Range<usize>] {
        &self.ranges
    }

    /// Length of the series the segments index.
    pub fn series_len(&self) -> usize {
        self.len
    }

    /// Samples inside the segments.
    pub fn samples(&self) -> usize {
        self.ranges.iter().map(|r| r.end - r.start).sum()
    }

    /// The estimation rows with largest lag `L`: `a + L … b − 1` of every
    /// segment `[a, b)` longer than `L`; shorter segments contribute nothing.
    pub fn estimation_rows(&self, largest_lag: usize) -> Vec<Range<usize>> {
        self.ranges
            .iter()
            .filter(|r| r.end - r.start > largest_lag)
            .map(|r| r.start + largest_lag..r.end)
            .collect()
    }

    /// Whether the segments are one segment over every sample.
    pub fn is_whole(&self) -> bool {
        self.ranges.len() == 1 && self.ranges[0] == (0..self.len)
    }

    /// The longest segment (the last of equally long ones); `0..0` without a segment.
    pub fn longest(&self) -> Range<usize> {
        self.ranges
            .iter()
            .max_by_key(|r| r.len())
            .cloned()
            .unwrap_or(0..0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_must_be_sorted_disjoint_and_inside() {
        assert!(Segments::new(vec![0..5, 4..8], 10).is_err());
        assert!(Segments::new(std::iter::once(3..3).collect(), 10).is_err());
        assert!(Segments::new(std::iter::once(0..11).collect(), 10).is_err());
        assert!(Segments::new(vec![5..8, 0..2], 10).is_err());
        assert!(Segments::new(vec![0..2, 2..10], 10).is_ok());
    }

    #[test]
    fn estimation_rows_start_a_lag_window_after_each_border() {
        let segments = Segments::new(vec![0..10, 12..15, 20..30], 30).unwrap();
        // L = 4: [0,10) gives 4..10; [12,15) is too short; [20,30) gives 24..30.
        assert_eq!(segments.estimation_rows(4), vec![4..10, 24..30]);
        assert_eq!(segments.samples(), 23);
        // Two of ten samples: the later one on a tie.
        assert_eq!(segments.longest(), 20..30);
        assert!(!segments.is_whole());
        assert!(Segments::whole(5).is_whole());
    }
}
