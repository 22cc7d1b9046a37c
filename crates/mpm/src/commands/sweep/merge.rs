//! `mpm sweep --merge DIR...`: the shards' counts added into the files of one
//! whole sweep, with the checks that they are shards of one sweep.

use std::path::{Path, PathBuf};

use anyhow::Result;
use scenarios::sweep::{self, CellCounts, Tally};

use super::counts::read_counts;
use super::emit::emit_results;
use crate::csv_io::create_dir;
use crate::error::BadInput;

/// `--merge DIR...`: the shards' counts added into the files of one whole sweep.
/// The shards' folders `dirs` (at least one) merged; the files go to `out`, the
/// table (or with `json` the rows) to standard output.
pub(super) fn merge(dirs: &[PathBuf], out: Option<&Path>, json: bool) -> Result<()> {
    let files = dirs
        .iter()
        .map(|d| read_counts(d).map(|f| (d, f)))
        .collect::<Result<Vec<_>>>()?;
    let (first_dir, first) = &files[0];
    let mut covered = vec![false; first.runs];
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
    for (dir, file) in &files {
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
        for (run, seen) in covered.iter_mut().enumerate().take(end).skip(start) {
            if std::mem::replace(seen, true) {
                return Err(BadInput::new(format!(
                    "{name}: run {run} is also in another shard: each run must be merged once"
                ))
                .into());
            }
        }
        for (total, cell) in merged.cells.iter_mut().zip(&file.cells) {
            total.merge(cell);
        }
    }
    if let Some(missing) = covered.iter().position(|c| !c) {
        return Err(BadInput::new(format!(
            "run {missing} of 0..{} is in none of the shards given: merge every shard",
            first.runs
        ))
        .into());
    }
    merged.shard = None;
    merged.run_range = [0, first.runs];
    if let Some(dir) = out {
        create_dir(dir)?;
    }
    let wanted = merged.scenarios.len() * merged.runs;
    let tally = Tally {
        cells: merged.cells.clone(),
        finished_runs: wanted,
        partial: false,
    };
    emit_results(&merged, &tally, wanted, out, json)
}
