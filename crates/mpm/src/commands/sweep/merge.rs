//! `mpm sweep --merge DIR...`: the shards' counts added into the files of one
//! whole sweep, with the checks that they are shards of one sweep.

use std::path::{Path, PathBuf};

use anyhow::Result;
use scenarios::sweep::{self, CellCounts, Tally};

use super::counts::{CountsFile, read_counts};
use super::emit::emit_results;
use crate::csv_io::create_dir;
use crate::error::BadInput;

/// `--merge DIR...`: the shards' counts added into the files of one whole sweep.
/// The shards' folders `dirs` merged; the files go to `out`, the table (or with
/// `json` the rows) to standard output.
pub(super) fn merge(dirs: &[PathBuf], out: Option<&Path>, json: bool) -> Result<()> {
    let files = dirs
        .iter()
        .map(|d| read_counts(d).map(|f| (d.as_path(), f)))
        .collect::<Result<Vec<_>>>()?;
    let merged = merge_counts(&files)?;
    if let Some(dir) = out {
        create_dir(dir)?;
    }
    let wanted = merged.scenarios.len().saturating_mul(merged.runs);
    let tally = Tally {
        cells: merged.cells.clone(),
        finished_runs: wanted,
        partial: false,
    };
    emit_results(&merged, &tally, wanted, out, json)
}

/// The shards' counts (with their folders, for messages) added into one whole
/// sweep's, after checking they are the shards of one sweep, each run once.
fn merge_counts(files: &[(&Path, CountsFile)]) -> Result<CountsFile> {
    let Some((first_dir, first)) = files.first() else {
        return Err(BadInput::new("--merge needs at least one folder".to_owned()).into());
    };
    // The shards' run ranges, not one flag per run: `runs` is what the file
    // says, and a file may say 10^15 (the allocation would abort).
    let mut covered: Vec<(usize, usize)> = Vec::with_capacity(files.len());
    let mut merged = first.clone();
    merged.cells.iter_mut().for_each(|c| {
        let methods = c.methods.len();
        *c = CellCounts {
            finished: 0,
            diverged: 0,
            methods: vec![sweep::Counts::default(); methods],
            ..c.clone()
        };
    });
    for (dir, file) in files {
        let name = dir.join("counts.json").display().to_string();
        let differs = |what: &str| {
            BadInput::new(format!(
                "{name}: {what} differs from {}'s: not shards of one sweep",
                first_dir.join("counts.json").display()
            ))
        };
        if file.partial {
            return Err(BadInput::new(format!(
                "{name}: a partial (interrupted) shard; run it again before merging"
            ))
            .into());
        }
        if file.seed != first.seed {
            return Err(differs("the seed").into());
        }
        if file.runs != first.runs {
            return Err(differs("the number of runs").into());
        }
        if file.scenarios != first.scenarios {
            return Err(differs("the scenario list").into());
        }
        if file.samples != first.samples {
            return Err(differs("the lengths (--samples)").into());
        }
        if file.methods != first.methods {
            return Err(differs("the method list").into());
        }
        if file.magnitudes.len() != first.magnitudes.len()
            || file
                .magnitudes
                .iter()
                .zip(&first.magnitudes)
                .any(|(a, b)| (a - b).abs() > 1e-12)
            || file.cells.len() != merged.cells.len()
            || file
                .cells
                .iter()
                .zip(&merged.cells)
                .any(|(a, b)| !a.same_cell(b))
        {
            return Err(differs("the magnitudes").into());
        }
        let [start, end] = file.run_range;
        if start > end || end > first.runs {
            return Err(BadInput::new(format!(
                "{name}: run range {start}..{end} outside 0..{}",
                first.runs
            ))
            .into());
        }
        if let Some(run) = covered
            .iter()
            .filter(|(a, b)| start < *b && *a < end)
            .map(|(a, _)| start.max(*a))
            .min()
        {
            return Err(BadInput::new(format!(
                "{name}: run {run} is also in another shard: each run must be merged once"
            ))
            .into());
        }
        // A whole shard finished every run of its range in every cell; counts
        // that say otherwise are not a shard's.
        let range_runs = (end - start) as u64;
        if let Some(cell) = file
            .cells
            .iter()
            .find(|c| c.finished != range_runs || c.diverged > c.finished)
        {
            return Err(BadInput::new(format!(
                "{name}: {} at magnitude {}, N = {}: {} runs finished ({} diverged), but the \
                 run range {start}..{end} has {range_runs}: not the counts of a whole shard",
                cell.scenario, cell.magnitude, cell.samples, cell.finished, cell.diverged
            ))
            .into());
        }
        covered.push((start, end));
        for (total, cell) in merged.cells.iter_mut().zip(&file.cells) {
            total.merge(cell);
        }
    }
    covered.sort_unstable();
    let mut next = 0;
    for (start, end) in &covered {
        if *start > next {
            break;
        }
        next = next.max(*end);
    }
    if next < first.runs {
        let missing = next;
        return Err(BadInput::new(format!(
            "run {missing} of 0..{} is in none of the shards given: merge every shard",
            first.runs
        ))
        .into());
    }
    merged.shard = None;
    merged.run_range = [0, first.runs];
    Ok(merged)
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::merge_counts;
    use crate::commands::sweep::counts::CountsFile;

    /// A counts file of one cell and no methods, with the numbers given.
    fn counts(runs: u64, range: [u64; 2], finished: u64, diverged: u64) -> String {
        format!(
            r#"{{"format": "mpm-sweep-counts-1", "seed": 1, "runs": {runs},
            "scenarios": ["s"], "magnitudes": [1.0], "samples": [1000], "methods": [],
            "shard": null, "run_range": [{}, {}], "partial": false,
            "cells": [{{"scenario": "s", "magnitude": 1.0, "samples": 1000,
            "finished": {finished}, "diverged": {diverged}, "methods": []}}]}}"#,
            range[0], range[1]
        )
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(1000))]
        /// Any numbers in two shards' counts merge or are refused, without a
        /// panic and without allocating by `runs`; a merge covers every run once.
        #[test]
        fn any_counts_merge_or_are_refused(
            runs in proptest::prop_oneof![0u64..8, proptest::num::u64::ANY],
            a in proptest::prop_oneof![0u64..8, proptest::num::u64::ANY],
            b in proptest::prop_oneof![0u64..8, proptest::num::u64::ANY],
            finished in proptest::prop_oneof![0u64..8, proptest::num::u64::ANY],
            diverged in 0u64..3,
        ) {
            let parse = |text: String| serde_json::from_str::<CountsFile>(&text);
            let (Ok(one), Ok(two)) = (
                parse(counts(runs, [0, a], a, 0)),
                parse(counts(runs, [a, b], finished, diverged)),
            ) else {
                return Ok(());
            };
            let dir = Path::new("d");
            if let Ok(merged) = merge_counts(&[(dir, one), (dir, two)]) {
                proptest::prop_assert_eq!(a.max(b), runs);
                proptest::prop_assert_eq!(merged.cells[0].finished, runs);
            }
        }
    }
}
