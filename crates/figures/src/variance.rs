//! Residual variance against model order (the paper's Figures 3, 4 and 8): the AR
//! variance `σ²_R(n)`, the ARX variances of the `full`, `paper-1` and `paper-2`
//! windows, and the output's limit band, one panel per (output, input) pair.

use causality::GrangerPair;
use plant::Channel;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::FigureError;
use crate::layout::{
    self, BAND, BLUE, Entry, GREEN, INK, Swatch, VERMILION, axis_font, caption_font, tick_font,
};
use crate::names::Names;
use crate::render::{Chart, Figure, render};

struct VarianceFigure<'a> {
    title: String,
    names: Names<'a>,
    pairs: &'a [&'a GrangerPair],
}

/// Panel letters `(a)`, `(b)`, … as the paper labels sub-figures.
pub(crate) fn letter(k: usize) -> String {
    let c = char::from(b'a' + (k % 26) as u8);
    format!("({c})")
}

/// Rows and columns for `n` panels: one column for one panel, else two.
pub(crate) fn grid(n: usize) -> (usize, usize) {
    if n <= 1 { (1, 1) } else { (n.div_ceil(2), 2) }
}

impl Figure for VarianceFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let (rows, cols) = grid(self.pairs.len());
        let width = if cols == 1 { 820 } else { 1100 };
        (width, 40 + 360 * rows as u32 + 2 * layout::LEGEND_ROW + 10)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        let (panels, legend) = layout::frame(root, &self.title, 2)?;
        let areas = panels.split_evenly(grid(self.pairs.len()));
        for (k, (pair, area)) in self.pairs.iter().zip(&areas).enumerate() {
            let caption = format!(
                "{} {}, {}: {}",
                if self.pairs.len() > 1 {
                    letter(k)
                } else {
                    String::new()
                },
                self.names.regression(Channel::new(pair.output, pair.input)),
                self.names.channel(Channel::new(pair.output, pair.input)),
                if pair.causal { "causal" } else { "not causal" }
            );
            panel(area, caption.trim(), pair)?;
        }
        layout::legend(
            &legend,
            &[
                Entry::new(Swatch::Line(VERMILION, 3), "σ²_AR(n), AR only"),
                Entry::new(Swatch::Line(BLUE, 2), "σ²_ARX(n), paper-1: z(t−s)"),
                Entry::new(
                    Swatch::Line(GREEN, 5),
                    "σ²_ARX(n), paper-2: z(t−s), z(t−s−1)",
                ),
                Entry::new(
                    Swatch::Line(INK, 2),
                    "σ²_ARX(n), full: z(t−1)…z(t−n) (decides)",
                ),
                Entry::new(Swatch::Fill(BAND), "limit band of the output"),
            ],
        )
    }
}

fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    pair: &GrangerPair,
) -> Result<(), FigureError> {
    let sweep = &pair.sweep;
    let orders: Vec<f64> = sweep.orders.iter().map(|&n| n as f64).collect();
    let curves = [
        (&sweep.paper2.residual_variance, GREEN, 5),
        (&sweep.paper1.residual_variance, BLUE, 2),
        (&sweep.full.residual_variance, INK, 2),
        (&sweep.ar_variance, VERMILION, 3),
    ];
    let all = curves
        .iter()
        .flat_map(|(c, _, _)| c.iter())
        .chain(pair.band.iter());
    let Some((lo, hi)) = layout::padded_range(all, 0.08) else {
        return layout::note(area, &format!("{caption}: no finite variance to draw"));
    };
    let last = orders.last().copied().unwrap_or(1.0);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, caption_font())
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(78)
        .build_cartesian_2d(0.5..last + 0.5, lo..hi)?;
    chart
        .configure_mesh()
        .x_desc("model order n (lags, samples)")
        .y_desc("residual variance σ² (ds units²)")
        .axis_desc_style(axis_font())
        .label_style(tick_font())
        .x_labels(orders.len().min(10))
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| format!("{y:.3}"))
        .max_light_lines(0)
        .bold_line_style(RGBColor(225, 225, 225))
        .draw()?;
    chart.draw_series(std::iter::once(Rectangle::new(
        [(0.5, pair.band[0]), (last + 0.5, pair.band[1])],
        BAND.mix(0.8).filled(),
    )))?;
    for (curve, color, width) in curves {
        chart.draw_series(LineSeries::new(
            orders.iter().copied().zip(curve.iter().copied()),
            color.stroke_width(width),
        ))?;
        chart.draw_series(
            orders
                .iter()
                .copied()
                .zip(curve.iter().copied())
                .map(|p| Circle::new(p, 3, color.filled())),
        )?;
    }
    Ok(())
}

/// Residual variance against order for each pair in `pairs`, one panel each (two
/// columns when there is more than one): `σ²_R(n)` (AR), `σ²_F(n)` of the `full`,
/// `paper-1` and `paper-2` windows, and the output's limit band shaded. The legend
/// sits under the panels.
pub fn variance_orders(
    title: &str,
    names: Names<'_>,
    pairs: &[&GrangerPair],
) -> Result<Chart, FigureError> {
    if pairs.is_empty() {
        return Err(FigureError::Data {
            chart: "variance against order",
            reason: "no pair to draw".to_owned(),
        });
    }
    render(&VarianceFigure {
        title: title.to_owned(),
        names,
        pairs,
    })
}
