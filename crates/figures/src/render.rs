//! One drawing routine, two backends: SVG text and an RGB bitmap encoded as PNG.

use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::error::FigureError;

/// DejaVu Sans (Bitstream Vera licence, `fonts/LICENSE-DejaVu.txt`): text layout and
/// the bitmap's glyphs come from it, so no system font library is needed.
const FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// The family name every chart asks for; the SVG text says `sans-serif`, which any
/// viewer has.
pub(crate) const FAMILY: &str = "sans-serif";

/// Registers the embedded font as plotters' `sans-serif` (once; later calls are
/// free). Every chart function calls it; a program that draws with plotters
/// itself in the same build (criterion's plots, for one) calls it first, since
/// with the `ab_glyph` feature plotters has no other font.
pub fn register_font() -> Result<(), FigureError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED
        .get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    if ok { Ok(()) } else { Err(FigureError::Font) }
}

/// A chart rendered both ways.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Chart {
    /// The SVG document.
    pub svg: String,
    /// The same chart as a PNG file's bytes.
    pub png: Vec<u8>,
}

/// A chart that can draw itself on any plotters backend.
pub(crate) trait Figure {
    /// Width and height in pixels.
    fn size(&self) -> (u32, u32);
    /// Draws the whole chart on `root` (already filled white).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError>;
}

/// Draws `figure` as SVG and as PNG.
pub(crate) fn render(figure: &impl Figure) -> Result<Chart, FigureError> {
    register_font()?;
    let (width, height) = figure.size();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE)?;
        figure.draw(&root)?;
        root.present()?;
    }
    let mut rgb = vec![0u8; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area();
        root.fill(&WHITE)?;
        figure.draw(&root)?;
        root.present()?;
    }
    Ok(Chart {
        svg,
        png: encode_png(&rgb, width, height)?,
    })
}

fn encode_png(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>, FigureError> {
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(rgb)?;
        writer.finish()?;
    }
    Ok(bytes)
}
