//! The AR part of the ARX fits: its convergence with the order (the paper's
//! Figures 5 and 9) and, at the test order, against the noise reference with the
//! paper's ±0.05 limits (Figures 6 and 7).

use causality::GrangerPair;
use plant::Channel;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::FigureError;
use crate::layout::{
    self, BAND, BLUE, Entry, GREY, INK, Swatch, VERMILION, axis_font, caption_font, tick_font,
};
use crate::names::Names;
use crate::render::{Chart, Figure, render};
use crate::variance::{grid, letter};

/// One panel of the convergence figure: a pair's sweep and, when known, the noise
/// reference `α^ref_1 … α^ref_P` of its output.
#[derive(Debug, Clone, Copy)]
pub struct ConvergencePanel<'a> {
    /// The pair (its `full` window's coefficients are drawn).
    pub pair: &'a GrangerPair,
    /// The reference of the pair's output, if any.
    pub reference: Option<&'a [f64]>,
}

struct ConvergenceFigure<'a> {
    title: String,
    names: Names<'a>,
    panels: &'a [ConvergencePanel<'a>],
}

impl Figure for ConvergenceFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let (rows, cols) = grid(self.panels.len());
        let width = if cols == 1 { 820 } else { 1100 };
        (width, 40 + 360 * rows as u32 + layout::LEGEND_ROW * 2 + 10)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        let (panels, legend) = layout::frame(root, &self.title, 2)?;
        let areas = panels.split_evenly(grid(self.panels.len()));
        for (k, (panel, area)) in self.panels.iter().zip(&areas).enumerate() {
            let pair = panel.pair;
            let caption = format!(
                "{} {}, {}",
                if self.panels.len() > 1 {
                    letter(k)
                } else {
                    String::new()
                },
                self.names.regression(Channel::new(pair.output, pair.input)),
                self.names.channel(Channel::new(pair.output, pair.input)),
            );
            convergence_panel(area, caption.trim(), panel)?;
        }
        layout::legend(
            &legend,
            &[
                Entry::new(Swatch::Line(VERMILION, 3), "α_1 of ARX(n)"),
                Entry::new(Swatch::Line(BLUE, 3), "α_2 of ARX(n)"),
                Entry::new(Swatch::Line(GREY, 1), "α_3 … α_n of ARX(n)"),
                Entry::new(Swatch::Dashed(VERMILION, 2), "reference α_1 (noise model)"),
                Entry::new(Swatch::Dashed(BLUE, 2), "reference α_2"),
                Entry::new(Swatch::Dashed(GREY, 2), "reference α_k, k ≥ 3"),
            ],
        )
    }
}

fn dashed<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    from: (f64, f64),
    to: (f64, f64),
    color: RGBColor,
) -> Result<(), FigureError> {
    chart.draw_series(DashedLineSeries::new(
        [from, to],
        8,
        6,
        color.stroke_width(2),
    ))?;
    Ok(())
}

fn convergence_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    panel: &ConvergencePanel<'_>,
) -> Result<(), FigureError> {
    let sweep = &panel.pair.sweep;
    let coefficients = &sweep.full.ar_coefficients;
    let max_order = coefficients.len();
    let reference_values = panel.reference.unwrap_or(&[]);
    let values = coefficients.iter().flatten().chain(reference_values.iter());
    let Some((lo, hi)) = layout::padded_range(values, 0.06) else {
        return layout::note(area, &format!("{caption}: no coefficient to draw"));
    };
    let last = max_order as f64;
    let mut chart = ChartBuilder::on(area)
        .caption(caption, caption_font())
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(70)
        .build_cartesian_2d(0.5..last + 0.5, lo..hi)?;
    chart
        .configure_mesh()
        .x_desc("model order n (lags, samples)")
        .y_desc("AR coefficient α_k (dimensionless)")
        .axis_desc_style(axis_font())
        .label_style(tick_font())
        .x_labels(max_order.min(10))
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| format!("{y:.2}"))
        .max_light_lines(0)
        .bold_line_style(RGBColor(225, 225, 225))
        .draw()?;
    // References first, so the estimates are drawn over them.
    let mut rest_drawn = false;
    for (k, &r) in reference_values.iter().enumerate().take(max_order) {
        let color = match k {
            0 => VERMILION,
            1 => BLUE,
            _ => GREY,
        };
        if k >= 2 {
            if rest_drawn && r == 0.0 {
                continue;
            }
            rest_drawn |= r == 0.0;
        }
        dashed(&mut chart, (0.5, r), (last + 0.5, r), color)?;
    }
    // Thin lines for α_3 …, then α_2 and α_1 on top.
    for k in (0..max_order).rev() {
        let (color, width) = match k {
            0 => (VERMILION, 3),
            1 => (BLUE, 3),
            _ => (GREY, 1),
        };
        let points: Vec<(f64, f64)> = coefficients
            .iter()
            .enumerate()
            .skip(k)
            .map(|(n, c)| ((n + 1) as f64, c[k]))
            .collect();
        chart.draw_series(LineSeries::new(points, color.stroke_width(width)))?;
    }
    Ok(())
}

/// The AR coefficients `α_k` of ARX(n, full) against the order `n`, one line per
/// `k`, for each panel's pair, with the reference values dashed.
pub fn coefficient_convergence(
    title: &str,
    names: Names<'_>,
    panels: &[ConvergencePanel<'_>],
) -> Result<Chart, FigureError> {
    if panels.is_empty() {
        return Err(FigureError::Data {
            chart: "coefficient convergence",
            reason: "no pair to draw".to_owned(),
        });
    }
    if let Some(p) = panels
        .iter()
        .find(|p| p.pair.sweep.full.ar_coefficients.is_empty())
    {
        return Err(FigureError::Data {
            chart: "coefficient convergence",
            reason: format!(
                "the diagnosis of pair ({}, {}) kept no coefficients of the orders below the \
                 test order (set `GrangerSettings::coefficients`)",
                p.pair.output + 1,
                p.pair.input + 1
            ),
        });
    }
    render(&ConvergenceFigure {
        title: title.to_owned(),
        names,
        panels,
    })
}

/// The coefficients of one pair at the test order against the reference.
#[derive(Debug, Clone, Copy)]
pub struct CoefficientCheck<'a> {
    /// Output `i`, 0-based.
    pub output: usize,
    /// Input `j`, 0-based.
    pub input: usize,
    /// `α̂_1 … α̂_{n_t}` of ARX(n_t, full).
    pub estimate: &'a [f64],
    /// `α^ref_1 … α^ref_{n_t}`, when the output has a reference.
    pub reference: Option<&'a [f64]>,
    /// Standard errors of the estimate, drawn as ±2 SE bars when given.
    pub standard_errors: Option<&'a [f64]>,
    /// The paper's limit around the reference (0.05).
    pub tolerance: f64,
    /// The assistant model's `over_limit` count, when it was computed.
    pub over_limit: Option<usize>,
    /// The Wald statistic and its p-value, when computed.
    pub wald: Option<(f64, f64)>,
}

impl<'a> CoefficientCheck<'a> {
    /// The check of an assistant-model pair (a causal pair with a reference).
    pub fn from_assistant(pair: &'a causality::AssistantPair, tolerance: f64) -> Self {
        Self {
            output: pair.output,
            input: pair.input,
            estimate: &pair.ar_coefficients,
            reference: Some(&pair.reference),
            standard_errors: Some(&pair.standard_errors),
            tolerance,
            over_limit: Some(pair.over_limit),
            wald: Some((pair.wald, pair.wald_p)),
        }
    }
}

struct CheckFigure<'a> {
    title: String,
    names: Names<'a>,
    check: CoefficientCheck<'a>,
}

impl Figure for CheckFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (900, 40 + 460 + layout::LEGEND_ROW * 2 + 10)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        let (panel, legend) = layout::frame(root, &self.title, 2)?;
        let c = &self.check;
        let n = c.estimate.len();
        let mut caption = format!(
            "{}, {}: AR part of ARX({n}, full)",
            self.names.regression(Channel::new(c.output, c.input)),
            self.names.channel(Channel::new(c.output, c.input))
        );
        if let Some(over) = c.over_limit {
            caption.push_str(&format!("; {over} of {n} over ±{}", c.tolerance));
        }
        if let Some((w, p)) = c.wald {
            caption.push_str(&format!("; W = {w:.1}, p = {}", crate::format_p(p)));
        }
        let reference = c.reference.unwrap_or(&[]);
        let se = c.standard_errors.unwrap_or(&[]);
        let bars = c
            .estimate
            .iter()
            .zip(se.iter().chain(std::iter::repeat(&0.0)))
            .flat_map(|(a, s)| [a - 2.0 * s, a + 2.0 * s]);
        let limits = reference
            .iter()
            .flat_map(|r| [r - c.tolerance, r + c.tolerance]);
        let values: Vec<f64> = c
            .estimate
            .iter()
            .copied()
            .chain(bars)
            .chain(limits)
            .collect();
        let Some((lo, hi)) = layout::padded_range(&values, 0.06) else {
            return layout::note(&panel, &format!("{caption}: no coefficient to draw"));
        };
        let mut chart = ChartBuilder::on(&panel)
            .caption(caption, caption_font())
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(70)
            .build_cartesian_2d(0.5..n as f64 + 0.5, lo..hi)?;
        chart
            .configure_mesh()
            .x_desc("coefficient index k (lag, samples)")
            .y_desc("AR coefficient α_k (dimensionless)")
            .axis_desc_style(axis_font())
            .label_style(tick_font())
            .x_labels(n.min(20))
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_label_formatter(&|y| format!("{y:.2}"))
            .max_light_lines(0)
            .bold_line_style(RGBColor(225, 225, 225))
            .draw()?;
        let at = |k: usize| (k + 1) as f64;
        chart.draw_series(reference.iter().enumerate().map(|(k, &r)| {
            Rectangle::new(
                [
                    (at(k) - 0.5, r - c.tolerance),
                    (at(k) + 0.5, r + c.tolerance),
                ],
                BAND.filled(),
            )
        }))?;
        for (k, &r) in reference.iter().enumerate() {
            chart.draw_series(LineSeries::new(
                [(at(k) - 0.4, r), (at(k) + 0.4, r)],
                INK.stroke_width(3),
            ))?;
        }
        for (k, (&a, &s)) in c.estimate.iter().zip(se).enumerate() {
            chart.draw_series(LineSeries::new(
                [(at(k), a - 2.0 * s), (at(k), a + 2.0 * s)],
                BLUE.mix(0.6).stroke_width(2),
            ))?;
        }
        let outside = |k: usize, a: f64| {
            reference
                .get(k)
                .is_some_and(|r| (a - r).abs() > c.tolerance)
        };
        chart.draw_series(c.estimate.iter().enumerate().map(|(k, &a)| {
            let color = if outside(k, a) { VERMILION } else { BLUE };
            Circle::new((at(k), a), 6, color.filled())
        }))?;
        let mut entries = vec![
            Entry::new(Swatch::Dot(BLUE), "estimate within the limit"),
            Entry::new(Swatch::Dot(VERMILION), "estimate over the limit"),
        ];
        if !se.is_empty() {
            entries.push(Entry::new(Swatch::Line(BLUE, 2), "±2 standard errors"));
        }
        if reference.is_empty() {
            entries.push(Entry::new(
                Swatch::Fill(BAND),
                "no noise reference: limits not drawn",
            ));
        } else {
            entries.push(Entry::new(
                Swatch::Line(INK, 3),
                "reference α_k (noise model)",
            ));
            entries.push(Entry::new(
                Swatch::Fill(BAND),
                format!("reference ± {}", c.tolerance),
            ));
        }
        layout::legend(&legend, &entries)
    }
}

/// One pair's AR coefficients at the test order against the reference, the
/// `±tolerance` limits shaded, over-limit estimates in a second colour, ±2
/// standard-error bars when given (the paper's Figures 6 and 7).
pub fn coefficients_vs_reference(
    title: &str,
    names: Names<'_>,
    check: CoefficientCheck<'_>,
) -> Result<Chart, FigureError> {
    if check.estimate.is_empty() {
        return Err(FigureError::Data {
            chart: "coefficients against the reference",
            reason: "no coefficient".to_owned(),
        });
    }
    if check
        .reference
        .is_some_and(|r| r.len() != check.estimate.len())
    {
        return Err(FigureError::Data {
            chart: "coefficients against the reference",
            reason: "the reference and the estimate differ in length".to_owned(),
        });
    }
    render(&CheckFigure {
        title: title.to_owned(),
        names,
        check,
    })
}
