//! Shared layout: a title strip, a grid of panels, a legend strip under them (so a
//! legend never covers data), text sizes and colours.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::FigureError;
use crate::render::FAMILY;

/// Figure title.
pub(crate) const TITLE_SIZE: u32 = 22;
/// Panel captions.
pub(crate) const CAPTION_SIZE: u32 = 18;
/// Axis descriptions.
pub(crate) const AXIS_SIZE: u32 = 16;
/// Tick labels.
pub(crate) const TICK_SIZE: u32 = 14;
/// Legend entries.
pub(crate) const LEGEND_SIZE: u32 = 16;

/// Colour-blind-safe palette (Okabe–Ito).
pub(crate) const VERMILION: RGBColor = RGBColor(213, 94, 0);
pub(crate) const BLUE: RGBColor = RGBColor(0, 114, 178);
pub(crate) const GREEN: RGBColor = RGBColor(0, 158, 115);
pub(crate) const ORANGE: RGBColor = RGBColor(230, 159, 0);
pub(crate) const PURPLE: RGBColor = RGBColor(204, 121, 167);
pub(crate) const SKY: RGBColor = RGBColor(86, 180, 233);
pub(crate) const INK: RGBColor = RGBColor(20, 20, 20);
pub(crate) const GREY: RGBColor = RGBColor(150, 150, 150);
pub(crate) const BAND: RGBColor = RGBColor(215, 215, 215);

/// How a legend entry is drawn.
#[derive(Clone, Copy)]
pub(crate) enum Swatch {
    /// A line sample.
    Line(RGBColor, u32),
    /// A dashed line sample.
    Dashed(RGBColor, u32),
    /// A filled box (bands, bars).
    Fill(RGBColor),
    /// A dot.
    Dot(RGBColor),
    /// No swatch: the entry is a sentence.
    Text,
}

/// One legend entry.
pub(crate) struct Entry {
    pub(crate) swatch: Swatch,
    pub(crate) label: String,
}

impl Entry {
    pub(crate) fn new(swatch: Swatch, label: impl Into<String>) -> Self {
        Self {
            swatch,
            label: label.into(),
        }
    }
}

/// Height of one legend row.
pub(crate) const LEGEND_ROW: u32 = 28;

/// An area of a chart, in pixels relative to its parent.
pub(crate) type Area<DB> = DrawingArea<DB, Shift>;

/// Splits `root` into a title strip (with `title` drawn), the panel area and a
/// legend strip of `legend_rows` rows at the bottom.
pub(crate) fn frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    legend_rows: u32,
) -> Result<(Area<DB>, Area<DB>), FigureError> {
    let (width, height) = root.dim_in_pixel();
    let (top, rest) = root.split_vertically(40);
    let style = TextStyle::from((FAMILY, TITLE_SIZE).into_font())
        .color(&INK)
        .pos(Pos::new(HPos::Center, VPos::Center));
    top.draw(&Text::new(title.to_owned(), (width as i32 / 2, 22), style))?;
    let legend_height = if legend_rows == 0 {
        0
    } else {
        legend_rows * LEGEND_ROW + 10
    };
    let (panels, legend) = rest.split_vertically(height - 40 - legend_height);
    Ok((panels, legend))
}

/// Draws `entries` left to right in `area`, wrapping into rows, centred.
pub(crate) fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Result<(), FigureError> {
    let (width, _) = area.dim_in_pixel();
    let font = (FAMILY, LEGEND_SIZE).into_font();
    let sample = 34i32;
    let gap = 26i32;
    let measured: Vec<i32> = entries
        .iter()
        .map(|e| {
            area.estimate_text_size(&e.label, &TextStyle::from(font.clone()))
                .map(|(w, _)| match e.swatch {
                    Swatch::Text => w as i32,
                    _ => sample + 8 + w as i32,
                })
        })
        .collect::<Result<_, _>>()?;
    // Greedy rows that fit the width.
    let mut rows: Vec<Vec<usize>> = vec![Vec::new()];
    let mut used = 0;
    for (k, &w) in measured.iter().enumerate() {
        let row = rows.last_mut().expect("rows starts with one row");
        if !row.is_empty() && used + gap + w > width as i32 - 20 {
            rows.push(vec![k]);
            used = w;
        } else {
            used += if row.is_empty() { w } else { gap + w };
            row.push(k);
        }
    }
    let text_style = TextStyle::from(font.clone())
        .color(&INK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (r, row) in rows.iter().enumerate() {
        let total: i32 =
            row.iter().map(|&k| measured[k]).sum::<i32>() + gap * (row.len() as i32 - 1);
        let mut x = (width as i32 - total) / 2;
        let y = 5 + LEGEND_ROW as i32 * r as i32 + LEGEND_ROW as i32 / 2;
        for &k in row {
            let entry = &entries[k];
            match entry.swatch {
                Swatch::Line(color, w) => {
                    area.draw(&PathElement::new(
                        vec![(x, y), (x + sample, y)],
                        color.stroke_width(w),
                    ))?;
                }
                Swatch::Dashed(color, w) => {
                    for s in (0..sample).step_by(10) {
                        area.draw(&PathElement::new(
                            vec![(x + s, y), (x + (s + 6).min(sample), y)],
                            color.stroke_width(w),
                        ))?;
                    }
                }
                Swatch::Fill(color) => {
                    area.draw(&Rectangle::new(
                        [(x, y - 8), (x + sample, y + 8)],
                        color.filled(),
                    ))?;
                }
                Swatch::Dot(color) => {
                    area.draw(&Circle::new((x + sample / 2, y), 5, color.filled()))?;
                }
                Swatch::Text => {}
            }
            let text_x = match entry.swatch {
                Swatch::Text => x,
                _ => x + sample + 8,
            };
            area.draw(&Text::new(
                entry.label.clone(),
                (text_x, y),
                text_style.clone(),
            ))?;
            x += measured[k] + gap;
        }
    }
    Ok(())
}

/// `[lo, hi]` of every finite value, widened by `pad` of the span on both sides
/// (and to a unit span around a constant).
pub(crate) fn padded_range<'a>(
    values: impl IntoIterator<Item = &'a f64>,
    pad: f64,
) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return None;
    }
    let span = hi - lo;
    if span <= f64::EPSILON * hi.abs().max(1.0) {
        let half = (hi.abs() * 0.05).max(0.5);
        return Some((lo - half, hi + half));
    }
    Some((lo - pad * span, hi + pad * span))
}

/// Text style for axis descriptions.
pub(crate) fn axis_font() -> FontDesc<'static> {
    (FAMILY, AXIS_SIZE).into_font()
}

/// Text style for tick labels.
pub(crate) fn tick_font() -> FontDesc<'static> {
    (FAMILY, TICK_SIZE).into_font()
}

/// Text style for panel captions.
pub(crate) fn caption_font() -> FontDesc<'static> {
    (FAMILY, CAPTION_SIZE).into_font()
}

/// A note drawn in the middle of an area (a panel with nothing to show).
pub(crate) fn note<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
) -> Result<(), FigureError> {
    let (width, height) = area.dim_in_pixel();
    let style = TextStyle::from((FAMILY, AXIS_SIZE).into_font())
        .color(&INK)
        .pos(Pos::new(HPos::Center, VPos::Center));
    area.draw(&Text::new(
        text.to_owned(),
        (width as i32 / 2, height as i32 / 2),
        style,
    ))?;
    Ok(())
}
