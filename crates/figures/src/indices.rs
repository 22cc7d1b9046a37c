//! The decussation method's indices: MQI per output as bars, and the CAID matrices
//! of the data and the baseline (and their shift) as heat maps.

use decussation::DecussationResult;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::FigureError;
use crate::layout::{
    self, BLUE, Entry, GREY, INK, PURPLE, Swatch, VERMILION, axis_font, caption_font, tick_font,
};
use crate::names::Names;
use crate::render::{Chart, FAMILY, Figure, render};

/// The thresholds of the cross rule, as drawn.
#[derive(Debug, Clone, Copy)]
pub struct DecussationThresholds {
    /// A row is abnormal when `MQI_i` is below this (0.95).
    pub mqi: f64,
    /// A column is abnormal when some `|CAID_ij − CAID^base_ij|` exceeds this (0.1).
    pub caid: f64,
}

impl From<&decussation::DecussationSettings> for DecussationThresholds {
    fn from(settings: &decussation::DecussationSettings) -> Self {
        Self {
            mqi: settings.mqi_threshold,
            caid: settings.caid_threshold,
        }
    }
}

struct IndicesFigure<'a> {
    title: String,
    names: Names<'a>,
    result: &'a DecussationResult,
    thresholds: DecussationThresholds,
}

/// Diverging colour for a value in `[-scale, scale]`: blue below 0, white at 0,
/// vermilion above.
fn diverging(value: f64, scale: f64) -> RGBColor {
    let t = (value / scale).clamp(-1.0, 1.0);
    let (end, t) = if t < 0.0 { (BLUE, -t) } else { (VERMILION, t) };
    let mix = |c: u8| (255.0 + (f64::from(c) - 255.0) * t).round() as u8;
    RGBColor(mix(end.0), mix(end.1), mix(end.2))
}

fn index_label(labels: &[String], x: f64) -> String {
    let k = x.round();
    if (x - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < labels.len() {
        labels[k as usize].clone()
    } else {
        String::new()
    }
}

impl Figure for IndicesFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1100, 40 + 2 * 380 + layout::LEGEND_ROW * 2 + 10)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        let (panels, legend) = layout::frame(root, &self.title, 2)?;
        let areas = panels.split_evenly((2, 2));
        let r = self.result;
        self.mqi_panel(&areas[0])?;
        let shift: Vec<Vec<f64>> = r
            .caid
            .iter()
            .zip(&r.caid_baseline)
            .map(|(now, base)| now.iter().zip(base).map(|(a, b)| a - b).collect())
            .collect();
        self.heat_map(
            &areas[1],
            "(b) CAID = corr(u_j, ds_i) on the data",
            &r.caid,
            1.0,
            false,
        )?;
        self.heat_map(
            &areas[2],
            "(c) CAID on the baseline",
            &r.caid_baseline,
            1.0,
            false,
        )?;
        self.heat_map(
            &areas[3],
            &format!(
                "(d) CAID shift, data − baseline (column abnormal above {})",
                self.thresholds.caid
            ),
            &shift,
            (2.0 * self.thresholds.caid).max(1e-3),
            true,
        )?;
        let located = if r.located.is_empty() {
            "none".to_owned()
        } else {
            r.located
                .iter()
                .map(plant::Channel::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        };
        layout::legend(
            &legend,
            &[
                Entry::new(Swatch::Fill(PURPLE), "abnormal row (MQI below threshold)"),
                Entry::new(Swatch::Fill(GREY), "normal row"),
                Entry::new(
                    Swatch::Dashed(INK, 2),
                    format!("MQI threshold {}", self.thresholds.mqi),
                ),
                Entry::new(Swatch::Fill(BLUE), "CAID below 0"),
                Entry::new(Swatch::Fill(VERMILION), "CAID above 0 (shade ∝ size)"),
                Entry::new(Swatch::Line(INK, 3), "abnormal column, framed in (d)"),
                Entry::new(Swatch::Text, format!("located by the crossing: {located}")),
            ],
        )
    }
}

impl IndicesFigure<'_> {
    fn mqi_panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), FigureError> {
        let mqi = &self.result.mqi;
        let n = mqi.len();
        let labels: Vec<String> = (0..n).map(|i| self.names.output(i)).collect();
        let marks = [self.thresholds.mqi, 1.0];
        let values = mqi.iter().chain(marks.iter());
        let (lo, hi) = layout::padded_range(values, 0.15).unwrap_or((0.0, 1.2));
        let lo = lo.min(self.thresholds.mqi - 0.05);
        let mut chart = ChartBuilder::on(area)
            .caption("(a) MQI_i = σ²_ref / var(ê_i) per output", caption_font())
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d(-0.5..n as f64 - 0.5, lo..hi)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_desc("output")
            .y_desc("MQI (dimensionless)")
            .axis_desc_style(axis_font())
            .label_style(tick_font())
            .x_labels(n)
            .x_label_formatter(&|x| index_label(&labels, *x))
            .y_label_formatter(&|y| format!("{y:.2}"))
            .max_light_lines(0)
            .bold_line_style(RGBColor(225, 225, 225))
            .draw()?;
        let abnormal = &self.result.abnormal_rows;
        for (i, &value) in mqi.iter().enumerate() {
            let color = if abnormal.contains(&i) { PURPLE } else { GREY };
            let x = i as f64;
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x - 0.3, lo), (x + 0.3, value)],
                color.filled(),
            )))?;
            let style = TextStyle::from((FAMILY, layout::TICK_SIZE).into_font())
                .color(&INK)
                .pos(Pos::new(HPos::Center, VPos::Bottom));
            chart.draw_series(std::iter::once(Text::new(
                format!("{value:.4}"),
                (x, value + 0.01 * (hi - lo)),
                style,
            )))?;
        }
        chart.draw_series(DashedLineSeries::new(
            [
                (-0.5, self.thresholds.mqi),
                (n as f64 - 0.5, self.thresholds.mqi),
            ],
            10,
            6,
            INK.stroke_width(2),
        ))?;
        Ok(())
    }

    fn heat_map<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        caption: &str,
        matrix: &[Vec<f64>],
        scale: f64,
        frame_abnormal: bool,
    ) -> Result<(), FigureError> {
        let ny = matrix.len();
        let nu = matrix.first().map_or(0, Vec::len);
        let inputs: Vec<String> = (0..nu).map(|j| self.names.input(j)).collect();
        // Row 0 at the top: y runs from ny − 0.5 (bottom) to −0.5 (top) in reverse.
        let outputs: Vec<String> = (0..ny)
            .map(|i| format!("ds_{}", self.names.output(i)))
            .collect();
        let mut chart = ChartBuilder::on(area)
            .caption(caption, caption_font())
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(80)
            .build_cartesian_2d(-0.5..nu as f64 - 0.5, -(ny as f64) + 0.5..0.5)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("input u_j")
            .y_desc("disturbance ds_i")
            .axis_desc_style(axis_font())
            .label_style(tick_font())
            .x_labels(nu)
            .y_labels(ny)
            .x_label_formatter(&|x| index_label(&inputs, *x))
            .y_label_formatter(&|y| index_label(&outputs, -*y))
            .draw()?;
        let style = TextStyle::from((FAMILY, layout::CAPTION_SIZE).into_font())
            .color(&INK)
            .pos(Pos::new(HPos::Center, VPos::Center));
        for (i, row) in matrix.iter().enumerate() {
            for (j, &value) in row.iter().enumerate() {
                let (x, y) = (j as f64, -(i as f64));
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)],
                    diverging(value, scale).filled(),
                )))?;
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)],
                    WHITE.stroke_width(2),
                )))?;
                let located = self.result.located.contains(&plant::Channel::new(i, j));
                let text = if located {
                    format!("{value:+.4} (located)")
                } else {
                    format!("{value:+.4}")
                };
                chart.draw_series(std::iter::once(Text::new(text, (x, y), style.clone())))?;
            }
        }
        if frame_abnormal {
            for &j in &self.result.abnormal_columns {
                let x = j as f64;
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(x - 0.48, -(ny as f64) + 0.52), (x + 0.48, 0.48)],
                    INK.stroke_width(3),
                )))?;
            }
        }
        Ok(())
    }
}

/// MQI per output (bars, threshold dashed, abnormal rows coloured) and the CAID
/// matrices of the data, the baseline and their shift as heat maps (abnormal
/// columns framed, located cells marked).
pub fn decussation_indices(
    title: &str,
    names: Names<'_>,
    result: &DecussationResult,
    thresholds: DecussationThresholds,
) -> Result<Chart, FigureError> {
    if result.mqi.is_empty() || result.caid.is_empty() {
        return Err(FigureError::Data {
            chart: "decussation indices",
            reason: "no output".to_owned(),
        });
    }
    render(&IndicesFigure {
        title: title.to_owned(),
        names,
        result,
        thresholds,
    })
}
