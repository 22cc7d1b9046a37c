//! The Wald statistics of the assistant noise model as bars, on a log scale, with
//! the χ² critical value.

use causality::{AssistantPair, chi_square_survival};
use plant::Channel;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::FigureError;
use crate::layout::{
    self, Entry, GREEN, GREY, INK, Swatch, VERMILION, axis_font, caption_font, tick_font,
};
use crate::names::Names;
use crate::render::{Chart, FAMILY, Figure, render};

/// The `1 − alpha` quantile of `χ²_dof`: the `W` above which `H0: α = α^ref` is
/// rejected at level `alpha`. Bisection on the survival function (monotone), to
/// 1e-10 relative.
pub fn chi_square_critical(dof: usize, alpha: f64) -> f64 {
    let k = dof as f64;
    let (mut lo, mut hi) = (0.0, k.max(1.0));
    while chi_square_survival(hi, k) > alpha {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if chi_square_survival(mid, k) > alpha {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-10 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// A log-axis tick label, written only for 1, 2 and 5 times a power of ten so
/// the labels do not crowd.
fn one_two_five(y: f64) -> String {
    let decade = 10f64.powf(y.log10().floor());
    let lead = (y / decade).round();
    if [1.0, 2.0, 5.0].iter().any(|&d| (lead - d).abs() < 1e-9)
        && ((y / decade) - lead).abs() < 1e-6
    {
        format!("{y}")
    } else {
        String::new()
    }
}

struct WaldFigure<'a> {
    title: String,
    names: Names<'a>,
    pairs: &'a [AssistantPair],
    alpha: f64,
}

impl Figure for WaldFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let width = (300 + 150 * self.pairs.len() as u32).clamp(820, 1400);
        (width, 40 + 480 + layout::LEGEND_ROW * 2 + 10)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        let (panel, legend) = layout::frame(root, &self.title, 2)?;
        if self.pairs.is_empty() {
            return layout::note(
                &panel,
                "no causal pair: the assistant noise model was not fitted, so there is no Wald statistic",
            );
        }
        let order = self.pairs[0].ar_coefficients.len();
        let critical = chi_square_critical(order, self.alpha);
        let values: Vec<f64> = self
            .pairs
            .iter()
            .map(|p| p.wald)
            .chain([critical])
            .filter(|w| w.is_finite() && *w > 0.0)
            .collect();
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min) / 3.0;
        let hi = values.iter().copied().fold(0.0, f64::max) * 4.0;
        let n = self.pairs.len();
        let labels: Vec<String> = self
            .pairs
            .iter()
            .map(|p| self.names.channel(Channel::new(p.output, p.input)))
            .collect();
        let mut chart = ChartBuilder::on(&panel)
            .caption(
                format!("Wald test of H0: AR part of ARX({order}, full) = noise reference"),
                caption_font(),
            )
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(80)
            .build_cartesian_2d(-0.5..n as f64 - 0.5, (lo..hi).log_scale())?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_desc("causal pair (channel: input → output)")
            .y_desc("Wald statistic W (dimensionless, log scale)")
            .axis_desc_style(axis_font())
            .label_style(tick_font())
            .x_labels(n)
            .x_label_formatter(&|x| {
                let k = x.round();
                if (x - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < labels.len() {
                    labels[k as usize].clone()
                } else {
                    String::new()
                }
            })
            .y_labels(20)
            .y_label_formatter(&|y| one_two_five(*y))
            .max_light_lines(0)
            .bold_line_style(RGBColor(225, 225, 225))
            .draw()?;
        for (k, pair) in self.pairs.iter().enumerate() {
            let x = k as f64;
            let color = if pair.located_wald { GREEN } else { GREY };
            let top = pair.wald.max(lo);
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x - 0.3, lo), (x + 0.3, top)],
                color.filled(),
            )))?;
            // Two lines above the bar; inside its top instead when the critical
            // line runs just above it, so text and line never cross.
            let inside = critical >= top && critical <= top * 2.5;
            let (at, first, second) = if inside {
                (top / 1.08, VPos::Top, VPos::Top)
            } else {
                (top * 1.08, VPos::Bottom, VPos::Bottom)
            };
            let lines = [
                format!("W = {:.1}", pair.wald),
                format!("p = {}", crate::format_p(pair.wald_p)),
            ];
            let (upper, lower) = if inside { (0, 1) } else { (1, 0) };
            let line_factor = (hi / lo).powf(0.045);
            for (k, v, y) in [
                (upper, first, at),
                (
                    lower,
                    second,
                    if inside {
                        at / line_factor
                    } else {
                        at * line_factor
                    },
                ),
            ] {
                let style = TextStyle::from((FAMILY, layout::TICK_SIZE).into_font())
                    .color(&INK)
                    .pos(Pos::new(HPos::Center, v));
                chart.draw_series(std::iter::once(Text::new(lines[k].clone(), (x, y), style)))?;
            }
        }
        chart.draw_series(DashedLineSeries::new(
            [(-0.5, critical), (n as f64 - 0.5, critical)],
            10,
            6,
            VERMILION.stroke_width(2),
        ))?;
        layout::legend(
            &legend,
            &[
                Entry::new(
                    Swatch::Fill(GREEN),
                    "located by the Wald rule (smallest W of its output)",
                ),
                Entry::new(Swatch::Fill(GREY), "not located"),
                Entry::new(
                    Swatch::Dashed(VERMILION, 2),
                    format!(
                        "χ²_{order} critical value {critical:.2} (α = {})",
                        self.alpha
                    ),
                ),
            ],
        )
    }
}

/// The Wald statistic `W` of every assistant-model pair as a bar (log scale), the
/// located ones in their own colour, with the `χ²_{n_t}` critical value at level
/// `alpha`. With no pair the chart says so.
pub fn wald_statistics(
    title: &str,
    names: Names<'_>,
    pairs: &[AssistantPair],
    alpha: f64,
) -> Result<Chart, FigureError> {
    if !(alpha > 0.0 && alpha < 1.0) {
        return Err(FigureError::Data {
            chart: "Wald statistics",
            reason: format!("alpha = {alpha}, expected 0 < alpha < 1"),
        });
    }
    render(&WaldFigure {
        title: title.to_owned(),
        names,
        pairs,
        alpha,
    })
}

#[cfg(test)]
mod tests {
    use super::one_two_five;

    #[test]
    fn log_ticks_are_labelled_at_one_two_five_only() {
        assert_eq!(one_two_five(10.0), "10");
        assert_eq!(one_two_five(200.0), "200");
        assert_eq!(one_two_five(0.5), "0.5");
        assert_eq!(one_two_five(30.0), "");
        assert_eq!(one_two_five(90.0), "");
    }
}
