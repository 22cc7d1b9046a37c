//! The closed-loop run against time: outputs, inputs and estimated disturbances.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::FigureError;
use crate::layout::{
    self, BAND, BLUE, Entry, GREEN, ORANGE, PURPLE, SKY, Swatch, VERMILION, axis_font,
    caption_font, tick_font,
};
use crate::names::Names;
use crate::render::{Chart, Figure, render};

/// Colours of signal 1, 2, … (cycling).
const SIGNALS: [RGBColor; 6] = [BLUE, VERMILION, GREEN, ORANGE, PURPLE, SKY];

/// The series of a closed-loop run, each indexed `[signal][k]`, all of one length.
#[derive(Debug, Clone, Copy)]
pub struct RunSeries<'a> {
    /// `y_i(k)`.
    pub outputs: &'a [Vec<f64>],
    /// `u_j(k)`.
    pub inputs: &'a [Vec<f64>],
    /// `ds_i(k)`.
    pub disturbance: &'a [Vec<f64>],
    /// The sample time, in the model's time unit.
    pub sample_time: f64,
}

impl RunSeries<'_> {
    /// Samples of the run (the shortest series).
    pub fn len(&self) -> usize {
        self.outputs
            .iter()
            .chain(self.inputs)
            .chain(self.disturbance)
            .map(Vec::len)
            .min()
            .unwrap_or(0)
    }

    /// Whether the run has no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// What part of a run to draw.
#[derive(Debug, Clone)]
pub struct TrajectoryView<'a> {
    /// The run.
    pub data: RunSeries<'a>,
    /// Samples before the analysis window (shaded).
    pub burn_in: usize,
    /// Samples `k` to draw.
    pub shown: Range<usize>,
    /// The model's time unit for the axis (`min` for Wood-Berry).
    pub time_unit: &'a str,
}

struct TrajectoryFigure<'a> {
    title: String,
    names: Names<'a>,
    view: TrajectoryView<'a>,
}

impl Figure for TrajectoryFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1100, 40 + 3 * 250 + 2 * layout::LEGEND_ROW + 10)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        let (panels, legend) = layout::frame(root, &self.title, 2)?;
        let areas = panels.split_evenly((3, 1));
        let data = &self.view.data;
        let outputs: Vec<String> = (0..data.outputs.len())
            .map(|i| self.names.output(i))
            .collect();
        let inputs: Vec<String> = (0..data.inputs.len())
            .map(|j| self.names.input(j))
            .collect();
        let ds: Vec<String> = outputs.iter().map(|y| format!("ds_{y}")).collect();
        let unit = self.view.time_unit;
        let rows = [
            (
                "(a) measured outputs y",
                "y (deviation, model units)",
                data.outputs,
                &outputs,
            ),
            (
                "(b) controller inputs u",
                "u (deviation, model units)",
                data.inputs,
                &inputs,
            ),
            (
                "(c) estimated disturbances ds = y − Ĝu",
                "ds (output units)",
                data.disturbance,
                &ds,
            ),
        ];
        for (area, (caption, y_desc, series, _)) in areas.iter().zip(&rows) {
            self.panel(area, caption, y_desc, series, &format!("time t ({unit})"))?;
        }
        // One colour per signal index: output 1, input 1 and ds of output 1 share it.
        let count = outputs.len().max(inputs.len());
        let mut entries: Vec<Entry> = (0..count)
            .map(|k| {
                let label = rows
                    .iter()
                    .filter_map(|(_, _, _, labels)| labels.get(k).cloned())
                    .collect::<Vec<_>>()
                    .join(", ");
                Entry::new(Swatch::Line(SIGNALS[k % SIGNALS.len()], 2), label)
            })
            .collect();
        entries.push(Entry::new(Swatch::Fill(BAND), "burn-in (not analysed)"));
        layout::legend(&legend, &entries)
    }
}

impl TrajectoryFigure<'_> {
    fn panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        caption: &str,
        y_desc: &str,
        series: &[Vec<f64>],
        x_desc: &str,
    ) -> Result<(), FigureError> {
        let ts = self.view.data.sample_time;
        let shown = self.view.shown.clone();
        let values = series.iter().flat_map(|s| s[shown.clone()].iter());
        let Some((lo, hi)) = layout::padded_range(values, 0.05) else {
            return layout::note(area, &format!("{caption}: nothing to draw"));
        };
        let (t0, t1) = (shown.start as f64 * ts, (shown.end - 1) as f64 * ts);
        let mut chart = ChartBuilder::on(area)
            .caption(caption, caption_font())
            .margin(10)
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1.max(t0 + ts), lo..hi)?;
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .y_desc(y_desc)
            .axis_desc_style(axis_font())
            .label_style(tick_font())
            .x_label_formatter(&|t| format!("{t:.0}"))
            .y_label_formatter(&|y| format!("{y:.1}"))
            .max_light_lines(0)
            .bold_line_style(RGBColor(225, 225, 225))
            .draw()?;
        let burn_end = self.view.burn_in as f64 * ts;
        if burn_end > t0 {
            chart.draw_series(std::iter::once(Rectangle::new(
                [(t0, lo), (burn_end.min(t1), hi)],
                BAND.mix(0.6).filled(),
            )))?;
        }
        for (k, s) in series.iter().enumerate() {
            chart.draw_series(LineSeries::new(
                shown.clone().map(|i| (i as f64 * ts, s[i])),
                SIGNALS[k % SIGNALS.len()].stroke_width(1),
            ))?;
        }
        Ok(())
    }
}

/// A run's outputs, inputs and `ds` against time, three panels, burn-in shaded.
pub fn trajectories(
    title: &str,
    names: Names<'_>,
    view: TrajectoryView<'_>,
) -> Result<Chart, FigureError> {
    let len = view.data.len();
    if view.shown.is_empty() || view.shown.end > len {
        return Err(FigureError::Data {
            chart: "trajectories",
            reason: format!(
                "samples {}..{} asked, the run has {len}",
                view.shown.start, view.shown.end
            ),
        });
    }
    render(&TrajectoryFigure {
        title: title.to_owned(),
        names,
        view,
    })
}
