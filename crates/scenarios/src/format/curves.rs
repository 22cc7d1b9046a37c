//! Step-response curves from the CSV a model names (`model.step_response_file`):
//! the file read through the caller's [`FileReader`] and parsed into columns by
//! name; `channels.rs` puts each curve in its channel.

use toml::Spanned;

use crate::error::ScenarioError;

use super::channels::FileReader;
use super::spans::Context;

/// Curves of a step-response CSV: a header of column names, then one row per
/// sample (`s_1` first); a shorter curve leaves its cells empty at the bottom.
pub(super) struct CurveTable {
    pub(super) names: Vec<String>,
    pub(super) columns: Vec<Vec<f64>>,
}

impl CurveTable {
    pub(super) fn parse(text: &str, file: &str) -> Result<Self, String> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let Some((_, header)) = lines.next() else {
            return Err(format!("{file}: empty; expected a header of channel names"));
        };
        let names: Vec<String> = header.split(',').map(|n| n.trim().to_owned()).collect();
        let mut columns = vec![Vec::new(); names.len()];
        let mut ended = vec![false; names.len()];
        for (number, line) in lines {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            if cells.len() > names.len() {
                return Err(format!(
                    "{file}, line {}: {} cells for {} columns",
                    number + 1,
                    cells.len(),
                    names.len()
                ));
            }
            for (c, name) in names.iter().enumerate() {
                let cell = cells.get(c).copied().unwrap_or("");
                if cell.is_empty() {
                    ended[c] = true;
                    continue;
                }
                if ended[c] {
                    return Err(format!(
                        "{file}, line {}, column {name}: a value after an empty cell (a curve \
                         ends with its last value; only trailing cells may be empty)",
                        number + 1
                    ));
                }
                let value: f64 = cell.parse().map_err(|_| {
                    format!(
                        "{file}, line {}, column {name}: `{cell}` is not a number",
                        number + 1
                    )
                })?;
                if !value.is_finite() {
                    return Err(format!(
                        "{file}, line {}, column {name}: {value} is not finite",
                        number + 1
                    ));
                }
                columns[c].push(value);
            }
        }
        Ok(Self { names, columns })
    }

    /// The column named `name`.
    pub(super) fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|c| self.columns[c].as_slice())
    }
}

impl Context<'_> {
    /// The curves of `model.step_response_file`, read by `read`.
    pub(super) fn curve_table(
        &self,
        file: &Spanned<String>,
        read: Option<FileReader<'_>>,
    ) -> Result<CurveTable, ScenarioError> {
        let invalid =
            |message: String| self.invalid("model.step_response_file", Some(file.span()), message);
        let Some(read) = read else {
            return Err(invalid(format!(
                "`{}`: this reader takes no files (load the model with mpm, or with \
                 from_toml_with_files)",
                file.get_ref()
            )));
        };
        let text = read(file.get_ref()).map_err(&invalid)?;
        CurveTable::parse(&text, file.get_ref()).map_err(invalid)
    }
}
