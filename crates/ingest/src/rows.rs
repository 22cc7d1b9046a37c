//! The rows of a data set as they are kept, whatever they were read from (a
//! CSV file's text, a table in memory): the `--from`/`--to` window, a row the
//! logger repeated dropped, stamps that must increase, every cell's flag.

use scenarios::RecordedData;

use crate::{IngestError, Result};

/// Collects the rows of one data set in order.
pub(crate) struct Rows<'a> {
    shown: &'a str,
    n_u: usize,
    pub(crate) data: RecordedData,
    pub(crate) flags: Vec<Vec<Option<quality::Kind>>>,
    /// The last row kept with a stamp: its time, the stamp as written, its line.
    previous: Option<(f64, String, usize)>,
    repeated: usize,
    /// The window's bounds (seconds since 1970 or model time units, as the stamps).
    pub(crate) window: (Option<f64>, Option<f64>),
}

/// What became of a row.
#[derive(Debug, PartialEq, Eq)]
pub(crate) enum Kept {
    /// Kept.
    Yes,
    /// Outside the window, or a repeat of the row before it.
    No,
}

impl<'a> Rows<'a> {
    /// Rows of `n_u` inputs and `n_y` outputs; `timed`: there is a time column.
    pub(crate) fn new(shown: &'a str, n_u: usize, n_y: usize, timed: bool) -> Self {
        Self {
            shown,
            n_u,
            data: RecordedData {
                time: timed.then(Vec::new),
                inputs: vec![Vec::new(); n_u],
                outputs: vec![Vec::new(); n_y],
                lines: Vec::new(),
                time_text: timed.then(Vec::new),
            },
            flags: vec![Vec::new(); n_u + n_y],
            previous: None,
            repeated: 0,
            window: (None, None),
        }
    }

    /// One row: its line (or row number), its stamp (the value and the text as
    /// written), its values (inputs then outputs, NaN where missing) and why a
    /// cell is missing.
    pub(crate) fn push(
        &mut self,
        line: usize,
        stamp: Option<(f64, &str)>,
        values: &[f64],
        kinds: &[Option<quality::Kind>],
    ) -> Result<Kept> {
        let shown = self.shown;
        if let Some((t, raw)) = stamp {
            let (from, to) = self.window;
            if from.is_some_and(|f| t < f) || to.is_some_and(|x| t > x) {
                return Ok(Kept::No);
            }
            if let Some((before, before_raw, before_line)) = &self.previous {
                if t.total_cmp(before).is_eq() {
                    // A row repeated by the logger: same stamp, same values.
                    // Dropped, so the samples keep their places.
                    if same_values(values, &self.data) {
                        self.repeated += 1;
                        return Ok(Kept::No);
                    }
                    return Err(IngestError::new(format!(
                        "{shown}: lines {before_line} and {line} have the same time stamp \
                         (`{before_raw}`, `{raw}`) but different values; one row per stamp \
                         is needed (remove one of them)"
                    )));
                }
                if t < *before {
                    return Err(IngestError::new(format!(
                        "{shown}: line {line}: time stamp `{raw}` is before `{before_raw}` on \
                         line {before_line}; stamps must increase (export oldest first; local \
                         time across a daylight-saving change needs its UTC offset in the \
                         stamps)"
                    )));
                }
            }
            self.previous = Some((t, raw.to_owned(), line));
            self.data.time.as_mut().expect("a time column").push(t);
            self.data
                .time_text
                .as_mut()
                .expect("a time column")
                .push(raw.to_owned());
        }
        for (column, kind) in self.flags.iter_mut().zip(kinds) {
            column.push(*kind);
        }
        for (k, v) in values.iter().enumerate() {
            if k < self.n_u {
                self.data.inputs[k].push(*v);
            } else {
                self.data.outputs[k - self.n_u].push(*v);
            }
        }
        self.data.lines.push(line);
        Ok(Kept::Yes)
    }

    /// The note on repeated rows, if any.
    pub(crate) fn note(&self) -> Option<String> {
        (self.repeated > 0).then(|| {
            format!(
                "{}: {} rows repeat the row before them (same stamp, same values) and were dropped",
                self.shown, self.repeated
            )
        })
    }
}

/// The row's values equal the last row kept, bit for bit (NaN cells alike).
fn same_values(values: &[f64], data: &RecordedData) -> bool {
    let mut last = data.inputs.iter().chain(&data.outputs).map(|s| s.last());
    values.iter().all(|v| {
        last.next()
            .flatten()
            .is_some_and(|l| l.to_bits() == v.to_bits())
    })
}
