//! The errors of the screen: settings a user wrote that cannot work.

/// A bad setting or bad input of the screen.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum QualityError {
    /// A setting outside its range; `field` names it as a user writes it.
    #[error("{field}: {value} is not allowed; expected {expected}")]
    Setting {
        /// The key, e.g. `data.spike_threshold` or `data.hold.AI-2`.
        field: String,
        /// The value as given.
        value: String,
        /// What is allowed.
        expected: &'static str,
    },
    /// The columns handed to the screen differ in length.
    #[error("column `{column}` has {len} cells, but the file has {rows} rows")]
    Length {
        /// The column's tag.
        column: String,
        /// Its length.
        len: usize,
        /// Rows of the file.
        rows: usize,
    },
}
