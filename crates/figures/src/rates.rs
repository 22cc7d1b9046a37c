//! Monte-Carlo rates of `mpm sweep`: one rate against the mismatch magnitude, a
//! line per method, its Wilson 95 % interval as a band, a panel per data length.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::FigureError;
use crate::layout::{
    self, BLUE, Entry, GREEN, GREY, INK, ORANGE, PURPLE, SKY, Swatch, VERMILION, axis_font,
    caption_font, tick_font,
};
use crate::render::{Chart, Figure, render};
use crate::variance::letter;

/// The colour of the `k`-th method of a chart (cycling): in the order of
/// `scenarios::sweep::METHODS` the F-test is ink, the band rule grey, the paper
/// rule orange, the Wald rule blue, …
fn colour(k: usize) -> RGBColor {
    const COLOURS: [RGBColor; 8] = [INK, GREY, ORANGE, BLUE, SKY, GREEN, VERMILION, PURPLE];
    COLOURS[k % COLOURS.len()]
}

/// A method of a sweep chart: its key (as in the points) and its legend label.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RateMethod<'a> {
    /// The method's key, e.g. `granger_wald`.
    pub key: &'a str,
    /// The legend label, e.g. `Granger+Wald`.
    pub label: &'a str,
}

/// One method's rate in one cell of a sweep: a row of `rates.json` for one rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RatePoint<'a> {
    /// The method's key ([`RateMethod::key`]).
    pub method: &'a str,
    /// The mismatch magnitude of the cell.
    pub magnitude: f64,
    /// Analysed samples of the cell.
    pub samples: usize,
    /// Runs of the cell.
    pub runs: u64,
    /// `[rate, lo, hi]`; `None` where the method did not run in the cell.
    pub rate: [Option<f64>; 3],
}

/// The rate a sweep chart draws: its key (`exact`, for the axis) and label (for
/// the title).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RateName<'a> {
    /// e.g. `false_channel`.
    pub key: &'a str,
    /// e.g. `false channel (a healthy channel located)`.
    pub label: &'a str,
}

/// One method's points in one panel: `(magnitude, rate, lo, hi)`.
type Points = Vec<(f64, f64, f64, f64)>;

struct RatesFigure<'a> {
    title: String,
    rate: RateName<'a>,
    methods: &'a [RateMethod<'a>],
    /// Per data length (ascending): the length and each method's (index, points).
    panels: Vec<(usize, Vec<(usize, Points)>)>,
    rows: &'a [RatePoint<'a>],
}

fn columns(panels: usize) -> usize {
    if panels <= 3 { panels.max(1) } else { 2 }
}

impl Figure for RatesFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let cols = columns(self.panels.len());
        let rows = self.panels.len().div_ceil(cols).max(1);
        let width = (480 * cols as u32).max(820);
        (width, 40 + 400 * rows as u32 + 3 * layout::LEGEND_ROW + 10)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        let (panels, legend) = layout::frame(root, &self.title, 3)?;
        let cols = columns(self.panels.len());
        let areas = panels.split_evenly((self.panels.len().div_ceil(cols).max(1), cols));
        let magnitudes: Vec<f64> = self.rows.iter().map(|r| r.magnitude).collect();
        let (lo, hi) = magnitudes
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &m| {
                (lo.min(m), hi.max(m))
            });
        let single = hi - lo <= 0.0;
        let pad = if single { 0.1 } else { 0.04 * (hi - lo) };
        let x_range = (lo - pad)..(hi + pad);
        for (k, ((samples, methods), area)) in self.panels.iter().zip(&areas).enumerate() {
            let runs = self
                .rows
                .iter()
                .filter(|r| r.samples == *samples)
                .map(|r| r.runs)
                .max()
                .unwrap_or(0);
            let caption = format!(
                "{} N = {samples} samples, {runs} runs",
                if self.panels.len() > 1 {
                    letter(k)
                } else {
                    String::new()
                }
            );
            panel(
                area,
                caption.trim(),
                x_range.clone(),
                self.rate,
                self.methods.len(),
                methods,
                single.then_some(lo),
            )?;
        }
        let mut entries: Vec<Entry> = self
            .methods
            .iter()
            .enumerate()
            .map(|(k, m)| Entry::new(Swatch::Line(colour(k), 3), m.label))
            .collect();
        entries.push(Entry::new(
            Swatch::Text,
            "bands and bars: Wilson 95 % intervals",
        ));
        layout::legend(&legend, &entries)
    }
}

fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    x_range: std::ops::Range<f64>,
    rate: RateName<'_>,
    method_count: usize,
    methods: &[(usize, Points)],
    single: Option<f64>,
) -> Result<(), FigureError> {
    // One magnitude: the methods side by side around it, so their bars do not
    // hide each other.
    let dodge = |k: usize| {
        single.map_or(0.0, |_| {
            0.022 * (k as f64 - (method_count as f64 - 1.0) / 2.0)
        })
    };
    let x_desc = match single {
        Some(m) => format!("methods side by side at magnitude {m}"),
        None => "mismatch magnitude (1 = healthy plant)".to_owned(),
    };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, caption_font())
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(64)
        .build_cartesian_2d(x_range, -0.02..1.02)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .x_labels(if single.is_some() { 3 } else { 10 })
        .y_desc(format!("{} rate", rate.key.replace('_', " ")))
        .axis_desc_style(axis_font())
        .label_style(tick_font())
        .x_label_formatter(&|x| format!("{x:.2}"))
        .y_label_formatter(&|y| format!("{y:.1}"))
        .max_light_lines(0)
        .bold_line_style(RGBColor(225, 225, 225))
        .draw()?;
    for &(k, ref points) in methods {
        let c = colour(k);
        let shift = dodge(k);
        let points: Points = points
            .iter()
            .map(|&(x, v, lo, hi)| (x + shift, v, lo, hi))
            .collect();
        if points.len() > 1 {
            let mut band: Vec<(f64, f64)> = points.iter().map(|p| (p.0, p.3)).collect();
            band.extend(points.iter().rev().map(|p| (p.0, p.2)));
            chart.draw_series(std::iter::once(Polygon::new(band, c.mix(0.12).filled())))?;
            chart.draw_series(LineSeries::new(
                points.iter().map(|p| (p.0, p.1)),
                c.stroke_width(2),
            ))?;
        } else {
            // One magnitude: the interval as a bar.
            chart.draw_series(
                points
                    .iter()
                    .map(|p| PathElement::new(vec![(p.0, p.2), (p.0, p.3)], c.stroke_width(2))),
            )?;
        }
        chart.draw_series(
            points
                .iter()
                .map(|p| Circle::new((p.0, p.1), 3, c.filled())),
        )?;
    }
    Ok(())
}

/// One rate of a sweep of `scenario` against the magnitude: a line per method
/// with its Wilson 95 % interval as a band (a bar where there is one magnitude),
/// one panel per data length. `rows` are the scenario's rows of `rates.json` for
/// `rate`; `methods` are drawn in their order (colour and legend); methods
/// without runs in a cell are left out of it.
pub fn sweep_rates(
    scenario: &str,
    methods: &[RateMethod<'_>],
    rows: &[RatePoint<'_>],
    rate: RateName<'_>,
) -> Result<Chart, FigureError> {
    if rows.is_empty() {
        return Err(FigureError::Data {
            chart: "sweep rates",
            reason: format!("no rows for {scenario}"),
        });
    }
    let mut lengths: Vec<usize> = rows.iter().map(|r| r.samples).collect();
    lengths.sort_unstable();
    lengths.dedup();
    let panels = lengths
        .iter()
        .map(|&n| {
            let methods = methods
                .iter()
                .enumerate()
                .map(|(k, m)| {
                    let mut points: Points = rows
                        .iter()
                        .filter(|r| r.samples == n && r.method == m.key)
                        .filter_map(|r| match r.rate {
                            [Some(v), Some(lo), Some(hi)] => Some((r.magnitude, v, lo, hi)),
                            _ => None,
                        })
                        .collect();
                    points.sort_by(|a, b| a.0.total_cmp(&b.0));
                    (k, points)
                })
                .filter(|(_, p)| !p.is_empty())
                .collect();
            (n, methods)
        })
        .collect();
    render(&RatesFigure {
        title: format!("{scenario}: {}", rate.label),
        rate,
        methods,
        panels,
        rows,
    })
}
