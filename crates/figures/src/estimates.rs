//! Estimates against the truth over Monte-Carlo runs (issue 24): for each case
//! and channel (a series), every run's estimated ratio (estimate over model) as
//! a dot with its interval as a thin bar, the plant's ratio as a black bar
//! across the series; one panel for the gain, one for the time constant.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::FigureError;
use crate::layout::{
    self, BLUE, Entry, GREEN, INK, ORANGE, PURPLE, Swatch, VERMILION, axis_font, caption_font,
    tick_font,
};
use crate::render::{Chart, Figure, render};

/// One run's estimate of one channel, as ratios to the model's value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatePoint {
    /// Which series (a case and a channel): an index into [`estimate_accuracy`]'s
    /// labels; points of an unknown series are not drawn.
    pub series: usize,
    /// `K / K̂` of the plant.
    pub true_gain: f64,
    /// The estimate's `K / K̂` and its interval `[low, high]`.
    pub gain: [f64; 3],
    /// `τ / τ̂` of the plant.
    pub true_time_constant: f64,
    /// The estimate's `τ / τ̂` and its interval.
    pub time_constant: [f64; 3],
}

const COLOURS: [RGBColor; 5] = [BLUE, ORANGE, GREEN, VERMILION, PURPLE];

struct AccuracyFigure<'a> {
    title: &'a str,
    labels: &'a [&'a str],
    points: &'a [EstimatePoint],
}

/// The chart: `labels[s]` names series `s` (e.g. "G21 × 1.5: G21").
pub fn estimate_accuracy(
    title: &str,
    labels: &[&str],
    points: &[EstimatePoint],
) -> Result<Chart, FigureError> {
    render(&AccuracyFigure {
        title,
        labels,
        points,
    })
}

impl Figure for AccuracyFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 40 + 460 + 2 * layout::LEGEND_ROW + 10)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        let (panels, legend) = layout::frame(root, self.title, 2)?;
        let areas = panels.split_evenly((1, 2));
        let gain = |p: &EstimatePoint| (p.true_gain, p.gain);
        let tau = |p: &EstimatePoint| (p.true_time_constant, p.time_constant);
        panel(&areas[0], "(a) gain K / K̂", self, &gain)?;
        panel(&areas[1], "(b) time constant τ / τ̂", self, &tau)?;
        let mut entries: Vec<Entry> = self
            .labels
            .iter()
            .enumerate()
            .map(|(s, label)| {
                Entry::new(
                    Swatch::Dot(COLOURS[s % COLOURS.len()]),
                    format!("{} {label}", s + 1),
                )
            })
            .collect();
        entries.push(Entry::new(Swatch::Line(INK, 3), "the plant (truth)"));
        entries.push(Entry::new(Swatch::Text, "bars: 95 % intervals"));
        layout::legend(&legend, &entries)
    }
}

fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    figure: &AccuracyFigure<'_>,
    read: &dyn Fn(&EstimatePoint) -> (f64, [f64; 3]),
) -> Result<(), FigureError> {
    let series = figure.labels.len().max(1);
    // Series `s` is the strip around x = s; its runs spread across the strip
    // in their order, its truth a black bar across it.
    let count = |s: usize| {
        figure
            .points
            .iter()
            .filter(|p| p.series == s)
            .count()
            .max(1)
    };
    let mut rank = vec![0usize; series];
    let mut truth: Vec<Option<f64>> = vec![None; series];
    let placed: Vec<(usize, f64, [f64; 3])> = figure
        .points
        .iter()
        .filter(|p| p.series < series)
        .map(|p| {
            let (true_ratio, value) = read(p);
            truth[p.series] = Some(true_ratio);
            let r = rank[p.series];
            rank[p.series] += 1;
            let spread = 0.7 * (r as f64 / count(p.series) as f64 - 0.5);
            (p.series, p.series as f64 + spread, value)
        })
        .collect();
    let ys: Vec<f64> = placed
        .iter()
        .flat_map(|(_, _, v)| *v)
        .chain(truth.iter().flatten().copied())
        .collect();
    let Some((y_lo, y_hi)) = layout::padded_range(&ys, 0.05) else {
        return layout::note(area, "no estimates");
    };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, caption_font())
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(64)
        .build_cartesian_2d(-0.6..(series as f64 - 0.4), y_lo..y_hi)?;
    chart
        .configure_mesh()
        .x_desc("series (legend), one dot per run")
        .y_desc("estimate / model")
        .axis_desc_style(axis_font())
        .label_style(tick_font())
        .x_labels(series)
        .x_label_formatter(&|x| {
            let s = x.round();
            if (x - s).abs() < 0.05 && s >= 0.0 {
                format!("{}", s as usize + 1)
            } else {
                String::new()
            }
        })
        .y_label_formatter(&|y| format!("{y:.2}"))
        .max_light_lines(0)
        .bold_line_style(RGBColor(225, 225, 225))
        .draw()?;
    for &(s, x, [value, low, high]) in &placed {
        let c = COLOURS[s % COLOURS.len()];
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(x, low), (x, high)],
            c.mix(0.25).stroke_width(1),
        )))?;
        chart.draw_series(std::iter::once(Circle::new((x, value), 2, c.filled())))?;
    }
    for (s, t) in truth.iter().enumerate() {
        if let Some(t) = *t {
            let x = s as f64;
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(x - 0.42, t), (x + 0.42, t)],
                INK.stroke_width(3),
            )))?;
        }
    }
    Ok(())
}
