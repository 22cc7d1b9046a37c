//! What the screen takes and returns: roles, settings, columns with their flags,
//! the per-column summary and the report rows.

use serde::Serialize;

use crate::cell::Kind;
use crate::error::QualityError;

/// Whether a column is a manipulated input or a measured output: a held or
/// constant *output* is untestable, a held *input* is what the plant received.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Role {
    /// A model input (manipulated variable).
    Input,
    /// A model output (controlled variable).
    Output,
}

/// Settings of the whole screen. `Default` gives the documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct ScreenSettings {
    /// Spike threshold `T` in robust standard deviations of the first
    /// differences; `None` turns the spike test off. Default 10.
    pub spike_threshold: Option<f64>,
    /// Longest excursion the spike test removes, in samples. Default 30.
    pub spike_max_samples: usize,
    /// Flatline limit of outputs, in samples; `None`: off. Default 5.
    pub output_flatline_samples: Option<usize>,
    /// Flatline limit of inputs, in samples; `None`: off (the default: a
    /// manipulated variable rests at a limit or between moves for real).
    pub input_flatline_samples: Option<usize>,
    /// Longest hold period the detection looks for, in samples. Default 120.
    pub max_hold_period: usize,
}

impl Default for ScreenSettings {
    fn default() -> Self {
        Self {
            spike_threshold: Some(10.0),
            spike_max_samples: 30,
            output_flatline_samples: Some(5),
            input_flatline_samples: None,
            max_hold_period: 120,
        }
    }
}

impl ScreenSettings {
    /// Checks every field; the error names it as `data.<field>`.
    pub fn validate(&self) -> Result<(), QualityError> {
        if let Some(t) = self.spike_threshold
            && !(t.is_finite() && t > 0.0)
        {
            return Err(QualityError::Setting {
                field: "data.spike_threshold".to_owned(),
                value: t.to_string(),
                expected: "a number > 0 (or no key for the default)",
            });
        }
        if self.spike_max_samples == 0 {
            return Err(QualityError::Setting {
                field: "data.spike_max_time".to_owned(),
                value: "0 samples".to_owned(),
                expected: "at least one sample",
            });
        }
        if self.max_hold_period < 2 {
            return Err(QualityError::Setting {
                field: "data.max_hold_period".to_owned(),
                value: self.max_hold_period.to_string(),
                expected: "at least 2 samples",
            });
        }
        Ok(())
    }
}

/// One column handed to the screen.
#[derive(Debug, Clone)]
pub struct Column {
    /// The tag.
    pub name: String,
    /// Input or output.
    pub role: Role,
    /// One value per row; NaN where `flags` has a kind.
    pub values: Vec<f64>,
    /// Per row: `None` for a usable value, else why it is not used. The reader
    /// fills the cell kinds ([`crate::classify`]); the screen adds its own and
    /// sets the value to NaN.
    pub flags: Vec<Option<Kind>>,
    /// The column's flatline limit in samples, overriding the role's default
    /// (`Some(None)`: off for this column).
    pub flatline_samples: Option<Option<usize>>,
    /// A declared hold period in samples (`[data.hold]`), overriding the
    /// detection; `Some(1)` declares the column not held.
    pub hold: Option<usize>,
}

impl Column {
    /// A column from values (NaN = missing of kind [`Kind::Nan`]) without
    /// per-column settings.
    pub fn from_values(name: &str, role: Role, values: Vec<f64>) -> Self {
        let flags = values
            .iter()
            .map(|v| (!v.is_finite()).then_some(Kind::Nan))
            .collect();
        Self {
            name: name.to_owned(),
            role,
            values,
            flags,
            flatline_samples: None,
            hold: None,
        }
    }
}

/// A sample-and-hold column: it changes only at rows `r` with
/// `r mod period = phase` (rows 0-based in the file's data rows).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Hold {
    /// Samples between updates, `k ≥ 2`.
    pub period: usize,
    /// Row residue of the updates, `0 ≤ phase < period`.
    pub phase: usize,
    /// Whether the period was declared (`[data.hold]`) rather than detected.
    pub declared: bool,
    /// The first row that changes at the phase (`None`: no change there).
    pub first_update: Option<usize>,
}

/// Why a whole column cannot be used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Untestable {
    /// Constant over the analysed window (after the bad cells are removed).
    Constant,
    /// A held output: the regressions need a measurement at every sample.
    Held(Hold),
}

/// What the screen found in one column.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnScreen {
    /// The tag.
    pub name: String,
    /// Input or output.
    pub role: Role,
    /// Rows of the column.
    pub rows: usize,
    /// Cells not used (every cell kind, from the reader and the screen).
    pub screened: usize,
    /// Cells per kind, in [`Kind`] order, only kinds that occur.
    pub counts: Vec<(Kind, usize)>,
    /// The detected or declared hold, if any.
    pub hold: Option<Hold>,
    /// Set when the whole column cannot be used.
    pub untestable: Option<Untestable>,
    /// The robust σ of the first differences the spike test used (`None` when
    /// the test did not run: off, or too few changes).
    pub spike_sigma: Option<f64>,
}

impl ColumnScreen {
    /// Share of the column's cells not used, `screened / rows`.
    pub fn screened_share(&self) -> f64 {
        if self.rows == 0 {
            0.0
        } else {
            self.screened as f64 / self.rows as f64
        }
    }
}

/// One screened stretch of one column, for the report.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct QualityRow {
    /// The column's tag.
    pub column: String,
    /// What was found.
    pub kind: Kind,
    /// File line of the first cell.
    pub first_line: usize,
    /// File line of the last cell.
    pub last_line: usize,
    /// Cells in the stretch (rows of the column for a column kind).
    pub count: usize,
}

/// The result of the screen.
#[derive(Debug, Clone, PartialEq)]
pub struct Screen {
    /// Per column, in the order given.
    pub columns: Vec<ColumnScreen>,
    /// Every screened stretch: by column, then by first line.
    pub rows: Vec<QualityRow>,
}
