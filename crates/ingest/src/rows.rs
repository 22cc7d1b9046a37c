//! The rows of a data set as they are kept, whatever they were read from (a
//! CSV file's text, a table in memory): the `--from`/`--to` window; rows out
//! of time order sorted (a newest-first export reversed), with a note; a row
//! the logger repeated dropped; rows with one stamp and different values (an
//! overlapping re-export) refused naming both lines, or one of them kept as
//! `[data] duplicates` says; every cell's flag kept with its row.

use scenarios::{Duplicates, RecordedData};

use crate::{IngestError, Result};

/// Collects the rows of one data set in order.
pub(crate) struct Rows<'a> {
    shown: &'a str,
    n_u: usize,
    pub(crate) data: RecordedData,
    pub(crate) flags: Vec<Vec<Option<quality::Kind>>>,
    /// The last row kept with a stamp: its time, the stamp as written, its line.
    previous: Option<(f64, String, usize)>,
    /// Rows whose stamp is before the row above them, and the first such.
    backwards: usize,
    first_backwards: Option<String>,
    /// The window's bounds (seconds since 1970 or model time units, as the stamps).
    pub(crate) window: (Option<f64>, Option<f64>),
}

/// What became of a row.
#[derive(Debug, PartialEq, Eq)]
pub(crate) enum Kept {
    /// Kept.
    Yes,
    /// Outside the window.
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
            backwards: 0,
            first_backwards: None,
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
        if let Some((t, raw)) = stamp {
            let (from, to) = self.window;
            if from.is_some_and(|f| t < f) || to.is_some_and(|x| t > x) {
                return Ok(Kept::No);
            }
            if let Some((before, before_raw, before_line)) = &self.previous
                && t < *before
            {
                self.backwards += 1;
                self.first_backwards.get_or_insert_with(|| {
                    format!("line {line}, `{raw}`, is before `{before_raw}` on line {before_line}")
                });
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

    /// The rows in time order, one per stamp (see the module documentation),
    /// with the notes on what was sorted or dropped.
    pub(crate) fn finish(
        mut self,
        duplicates: Duplicates,
        notes: &mut Vec<String>,
    ) -> Result<(RecordedData, Vec<Vec<Option<quality::Kind>>>)> {
        let shown = self.shown;
        let n = self.data.lines.len();
        if self.backwards > 0 {
            let time = self.data.time.as_ref().expect("stamps");
            let mut order: Vec<usize> = (0..n).collect();
            // Stable: rows of one stamp keep their file order.
            order.sort_by(|&a, &b| time[a].total_cmp(&time[b]));
            self.permute(&order);
            if self.backwards + 1 == n {
                notes.push(format!(
                    "{shown}: the rows are newest first; they were read oldest first"
                ));
            } else {
                notes.push(format!(
                    "{shown}: {} rows have a stamp before the row above them (first: {}); the \
                     rows were sorted by time",
                    self.backwards,
                    self.first_backwards.as_deref().unwrap_or("")
                ));
            }
        }
        let (keep, repeated, replaced) = self.one_per_stamp(duplicates)?;
        if let Some(keep) = keep {
            self.retain(&keep);
        }
        if repeated > 0 {
            notes.push(format!(
                "{shown}: {repeated} rows repeat a row of the same stamp (same values) and were \
                 dropped"
            ));
        }
        if replaced > 0 {
            let which = if duplicates == Duplicates::Last {
                "last"
            } else {
                "first"
            };
            notes.push(format!(
                "{shown}: {replaced} rows share a stamp with another row but have other values \
                 (an overlapping re-export); the {which} in the file was kept ([data] \
                 duplicates = \"{which}\")"
            ));
        }
        Ok((self.data, self.flags))
    }

    /// Which rows to keep of each run of one stamp (`None`: all), and how many
    /// were dropped as repeats and as other values.
    fn one_per_stamp(&self, duplicates: Duplicates) -> Result<(Option<Vec<bool>>, usize, usize)> {
        let Some(time) = self.data.time.as_ref() else {
            return Ok((None, 0, 0));
        };
        let n = time.len();
        let mut keep: Option<Vec<bool>> = None;
        let (mut repeated, mut replaced) = (0, 0);
        let mut start = 0;
        while start < n {
            let mut end = start + 1;
            while end < n && time[end].total_cmp(&time[start]).is_eq() {
                end += 1;
            }
            if end - start > 1 {
                let mask = keep.get_or_insert_with(|| vec![true; n]);
                let differing = (start + 1..end).find(|&r| !self.same_values(start, r));
                let kept = match (differing, duplicates) {
                    (None, _) => start,
                    (Some(r), Duplicates::Refuse) => {
                        let texts = self.data.time_text.as_ref().expect("stamps");
                        return Err(IngestError::new(format!(
                            "{}: lines {} and {} have the same time stamp (`{}`, `{}`) but \
                             different values; one row per stamp is needed (remove one of \
                             them; an overlapping re-export: [data] duplicates = \"first\" or \
                             \"last\" keeps one; local time across a daylight-saving change: \
                             set time_zone)",
                            self.shown,
                            self.data.lines[start],
                            self.data.lines[r],
                            texts[start],
                            texts[r]
                        )));
                    }
                    (Some(_), Duplicates::First) => start,
                    (Some(_), Duplicates::Last) => end - 1,
                };
                for (r, keep_row) in mask.iter_mut().enumerate().take(end).skip(start) {
                    if r != kept {
                        *keep_row = false;
                        if self.same_values(kept, r) {
                            repeated += 1;
                        } else {
                            replaced += 1;
                        }
                    }
                }
            }
            start = end;
        }
        Ok((keep, repeated, replaced))
    }

    /// Rows `a` and `b` have the same values, bit for bit (NaN cells alike).
    fn same_values(&self, a: usize, b: usize) -> bool {
        self.data
            .inputs
            .iter()
            .chain(&self.data.outputs)
            .all(|s| s[a].to_bits() == s[b].to_bits())
    }

    /// Every per-row vector in the order `order` (a permutation of the rows).
    fn permute(&mut self, order: &[usize]) {
        fn apply<T: Clone>(v: &mut Vec<T>, order: &[usize]) {
            *v = order.iter().map(|&k| v[k].clone()).collect();
        }
        let d = &mut self.data;
        d.inputs
            .iter_mut()
            .chain(d.outputs.iter_mut())
            .for_each(|s| apply(s, order));
        apply(&mut d.lines, order);
        if let Some(t) = d.time.as_mut() {
            apply(t, order);
        }
        if let Some(t) = d.time_text.as_mut() {
            apply(t, order);
        }
        self.flags.iter_mut().for_each(|f| apply(f, order));
    }

    /// Only the rows `keep` marks.
    fn retain(&mut self, keep: &[bool]) {
        fn apply<T>(v: &mut Vec<T>, keep: &[bool]) {
            let mut k = keep.iter();
            v.retain(|_| *k.next().unwrap_or(&true));
        }
        let d = &mut self.data;
        d.inputs
            .iter_mut()
            .chain(d.outputs.iter_mut())
            .for_each(|s| apply(s, keep));
        apply(&mut d.lines, keep);
        if let Some(t) = d.time.as_mut() {
            apply(t, keep);
        }
        if let Some(t) = d.time_text.as_mut() {
            apply(t, keep);
        }
        self.flags.iter_mut().for_each(|f| apply(f, keep));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rows `(line, stamp, value)` of one input, through `finish`.
    fn kept(
        rows: &[(usize, f64, f64)],
        duplicates: Duplicates,
    ) -> Result<(Vec<usize>, Vec<f64>, Vec<String>)> {
        let mut keeper = Rows::new("f.csv", 1, 0, true);
        for &(line, t, v) in rows {
            keeper.push(line, Some((t, &t.to_string())), &[v], &[None])?;
        }
        let mut notes = Vec::new();
        let (data, flags) = keeper.finish(duplicates, &mut notes)?;
        assert_eq!(flags[0].len(), data.lines.len());
        Ok((data.lines, data.inputs[0].clone(), notes))
    }

    #[test]
    fn overlapping_exports_keep_the_row_asked_for() {
        // Lines 4–5 re-export stamps 1 and 2; stamp 2 was revised.
        let rows = [
            (2, 0.0, 1.0),
            (3, 1.0, 2.0),
            (4, 2.0, 3.0),
            (5, 1.0, 2.0),
            (6, 2.0, 3.5),
        ];
        let err = kept(&rows, Duplicates::Refuse).unwrap_err();
        assert!(
            err.message()
                .contains("lines 4 and 6 have the same time stamp (`2`, `2`)"),
            "{err}"
        );
        let (lines, values, notes) = kept(&rows, Duplicates::Last).unwrap();
        assert_eq!(lines, vec![2, 3, 6]);
        assert_eq!(values, vec![1.0, 2.0, 3.5]);
        assert!(
            notes.iter().any(|n| n.contains("1 rows repeat a row")),
            "{notes:?}"
        );
        assert!(
            notes.iter().any(|n| n.contains("1 rows share a stamp")),
            "{notes:?}"
        );
        assert!(
            notes.iter().any(|n| n.contains("sorted by time")),
            "{notes:?}"
        );
        let (lines, values, _) = kept(&rows, Duplicates::First).unwrap();
        assert_eq!(lines, vec![2, 3, 4]);
        assert_eq!(values, vec![1.0, 2.0, 3.0]);
    }

    #[test]
    fn newest_first_is_read_oldest_first_and_a_clean_file_is_untouched() {
        let rows = [(2, 2.0, 3.0), (3, 1.0, 2.0), (4, 0.0, 1.0)];
        let (lines, values, notes) = kept(&rows, Duplicates::Refuse).unwrap();
        assert_eq!((lines, values), (vec![4, 3, 2], vec![1.0, 2.0, 3.0]));
        assert_eq!(
            notes,
            vec!["f.csv: the rows are newest first; they were read oldest first"]
        );
        let clean = [(2, 0.0, 1.0), (3, 1.0, 2.0), (4, 2.0, 3.0)];
        let (lines, _, notes) = kept(&clean, Duplicates::Refuse).unwrap();
        assert_eq!(lines, vec![2, 3, 4]);
        assert!(notes.is_empty());
        // NaN cells of one stamp are the same values (a repeated row).
        let nan = [(2, 0.0, f64::NAN), (3, 0.0, f64::NAN)];
        let (lines, _, notes) = kept(&nan, Duplicates::Refuse).unwrap();
        assert_eq!(lines, vec![2]);
        assert_eq!(notes.len(), 1);
    }
}
