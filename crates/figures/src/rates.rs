//! Monte-Carlo rates of `mpm sweep`: one rate against the mismatch magnitude, a
//! line per method, its Wilson 95 % interval as a band, a panel per data length.

use plotters::coord::Shift;
use plotters::prelude::*;
use scenarios::sweep::{METHODS, Method, Rate, RateRow};

use crate::error::FigureError;
use crate::layout::{
    self, BLUE, Entry, GREEN, GREY, INK, ORANGE, PURPLE, SKY, Swatch, VERMILION, axis_font,
    caption_font, tick_font,
};
use crate::render::{Chart, Figure, render};
use crate::variance::letter;

/// The colour of each method, in [`METHODS`] order.
fn colour(method: Method) -> RGBColor {
    match method {
        Method::FTest => INK,
        Method::Band => GREY,
        Method::Granger => ORANGE,
        Method::GrangerWald => BLUE,
        Method::GrangerJoint => SKY,
        Method::PartialCorrelation => GREEN,
        Method::Decussation => VERMILION,
        Method::DecussationLoo => PURPLE,
    }
}

/// One method's points in one panel: `(magnitude, rate, lo, hi)`.
type Points = Vec<(f64, f64, f64, f64)>;

struct RatesFigure<'a> {
    title: String,
    rate: Rate,
    /// Per data length (ascending): the length and each method's points.
    panels: Vec<(usize, Vec<(Method, Points)>)>,
    rows: &'a [RateRow],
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
                methods,
                single.then_some(lo),
            )?;
        }
        let mut entries: Vec<Entry> = METHODS
            .iter()
            .map(|&m| Entry::new(Swatch::Line(colour(m), 3), m.label()))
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
    rate: Rate,
    methods: &[(Method, Points)],
    single: Option<f64>,
) -> Result<(), FigureError> {
    // One magnitude: the methods side by side around it, so their bars do not
    // hide each other.
    let dodge = |method: Method| {
        single.map_or(0.0, |_| {
            let k = METHODS.iter().position(|&m| m == method).unwrap_or(0) as f64;
            0.022 * (k - (METHODS.len() as f64 - 1.0) / 2.0)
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
        .y_desc(format!("{} rate", rate.key().replace('_', " ")))
        .axis_desc_style(axis_font())
        .label_style(tick_font())
        .x_label_formatter(&|x| format!("{x:.2}"))
        .y_label_formatter(&|y| format!("{y:.1}"))
        .max_light_lines(0)
        .bold_line_style(RGBColor(225, 225, 225))
        .draw()?;
    for (method, points) in methods {
        let c = colour(*method);
        let shift = dodge(*method);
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
/// one panel per data length. `rows` are the scenario's rows of `rates.json`;
/// methods without runs in a cell are left out of it.
pub fn sweep_rates(scenario: &str, rows: &[RateRow], rate: Rate) -> Result<Chart, FigureError> {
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
            let methods = METHODS
                .iter()
                .map(|&m| {
                    let mut points: Points = rows
                        .iter()
                        .filter(|r| r.samples == n && r.method == m.key())
                        .filter_map(|r| match rate.of(r) {
                            [Some(v), Some(lo), Some(hi)] => Some((r.magnitude, v, lo, hi)),
                            _ => None,
                        })
                        .collect();
                    points.sort_by(|a, b| a.0.total_cmp(&b.0));
                    (m, points)
                })
                .filter(|(_, p)| !p.is_empty())
                .collect();
            (n, methods)
        })
        .collect();
    render(&RatesFigure {
        title: format!("{scenario}: {}", rate.label()),
        rate,
        panels,
        rows,
    })
}
