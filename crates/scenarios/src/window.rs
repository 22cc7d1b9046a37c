//! The analysis window of one data set: the series every method reads and the
//! segments of consecutive samples that are analysed.

use causality::Segments;
use signal::Data;

/// The analysis window of one data set: inputs and estimated disturbances, indexed
/// `[signal][t]`, all of the same length, and the segments of consecutive samples
/// that are analysed (samples outside them are never read).
#[derive(Debug, Clone)]
pub struct Window {
    /// `u_j(t)` over the window.
    pub inputs: Vec<Vec<f64>>,
    /// `ds_i(t)` over the window.
    pub disturbance: Vec<Vec<f64>>,
    /// The analysed segments; one covering everything for a simulation.
    pub segments: Segments,
}

impl Window {
    /// The window's series as the borrowed [`Data`] of the method crates (the
    /// whole series; the segments say which samples are read).
    pub fn data(&self) -> Data<'_> {
        Data::new(&self.disturbance, &self.inputs)
    }

    /// Samples in the window's segments.
    pub fn len(&self) -> usize {
        self.segments.samples()
    }

    /// Whether the window is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The window `[skip, N)` of whole-record series.
    pub fn from_record(inputs: &[Vec<f64>], disturbance: &[Vec<f64>], skip: usize) -> Self {
        let cut = |series: &[Vec<f64>]| -> Vec<Vec<f64>> {
            series
                .iter()
                .map(|s| s[skip.min(s.len())..].to_vec())
                .collect()
        };
        let inputs = cut(inputs);
        let segments = Segments::whole(inputs.first().map_or(0, Vec::len));
        Self {
            inputs,
            disturbance: cut(disturbance),
            segments,
        }
    }

    /// The window restricted to its longest segment, as one whole segment: for
    /// methods that filter recursively across samples (decussation).
    pub(crate) fn longest_segment(&self) -> Window {
        let longest = self
            .segments
            .ranges()
            .iter()
            .max_by_key(|r| r.len())
            .cloned()
            .unwrap_or(0..0);
        let cut = |series: &[Vec<f64>]| -> Vec<Vec<f64>> {
            series.iter().map(|s| s[longest.clone()].to_vec()).collect()
        };
        Window {
            inputs: cut(&self.inputs),
            disturbance: cut(&self.disturbance),
            segments: Segments::whole(longest.len()),
        }
    }

    /// Whether the window is one segment over all its samples.
    pub(crate) fn is_whole(&self) -> bool {
        self.segments.ranges().len() == 1
            && self.segments.ranges()[0] == (0..self.segments.series_len())
    }

    /// Only the inputs `keep`, in that order.
    pub(crate) fn with_inputs(&self, keep: &[usize]) -> Window {
        Window {
            inputs: keep.iter().map(|&j| self.inputs[j].clone()).collect(),
            disturbance: self.disturbance.clone(),
            segments: self.segments.clone(),
        }
    }

    /// Only the outputs `keep`, in that order.
    pub(crate) fn with_outputs(&self, keep: &[usize]) -> Window {
        Window {
            inputs: self.inputs.clone(),
            disturbance: keep.iter().map(|&i| self.disturbance[i].clone()).collect(),
            segments: self.segments.clone(),
        }
    }
}
