//! The one error type of the crate.

use plotters::drawing::DrawingAreaErrorKind;

/// What can go wrong while drawing a chart.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FigureError {
    /// The embedded font could not be parsed (a broken build, never user input).
    #[error("the embedded font cannot be loaded")]
    Font,
    /// The drawing backend refused an element.
    #[error("cannot draw the chart: {0}")]
    Drawing(String),
    /// The PNG encoder failed.
    #[error("cannot encode the PNG: {0}")]
    Png(String),
    /// The data handed to a chart do not fit together (lengths, empty series).
    #[error("cannot draw {chart}: {reason}")]
    Data {
        /// Which chart.
        chart: &'static str,
        /// What is wrong with its data.
        reason: String,
    },
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for FigureError {
    fn from(err: DrawingAreaErrorKind<E>) -> Self {
        Self::Drawing(err.to_string())
    }
}

impl From<png::EncodingError> for FigureError {
    fn from(err: png::EncodingError) -> Self {
        Self::Png(err.to_string())
    }
}
