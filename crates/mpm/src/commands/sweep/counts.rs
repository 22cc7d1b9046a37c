//! `counts.json`: what a sweep (or a shard of one) counted, enough to merge shards
//! into the result of one run, and its reading.

use std::path::Path;

use anyhow::Result;
use scenarios::sweep::CellCounts;
use serde::{Deserialize, Serialize};

use crate::error::BadInput;

/// Format tag of `counts.json`.
pub(super) const COUNTS_FORMAT: &str = "mpm-sweep-counts-1";

/// `counts.json`: everything needed to merge shards into the result of one run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct CountsFile {
    pub(super) format: String,
    pub(super) seed: u64,
    pub(super) runs: usize,
    pub(super) scenarios: Vec<String>,
    pub(super) magnitudes: Vec<f64>,
    pub(super) samples: Vec<usize>,
    /// Method keys, the order of every cell's `methods`.
    pub(super) methods: Vec<String>,
    /// `[K, N]` of `--shard K/N`; `null` for a whole sweep or a merge.
    pub(super) shard: Option<[usize; 2]>,
    /// The runs this file covers, `[first, end)`.
    pub(super) run_range: [usize; 2],
    /// Interrupted (Ctrl-C): some runs of the range are missing.
    pub(super) partial: bool,
    pub(super) cells: Vec<CellCounts>,
}

pub(super) fn read_counts(dir: &Path) -> Result<CountsFile> {
    let path = dir.join("counts.json");
    let text = std::fs::read_to_string(&path)
        .map_err(|err| BadInput::new(format!("{}: cannot read: {err}", path.display())))?;
    let file: CountsFile = serde_json::from_str(&text).map_err(|err| {
        BadInput::new(format!(
            "{}: line {}, column {}: not a sweep counts file: {err}",
            path.display(),
            err.line(),
            err.column()
        ))
    })?;
    if file.format != COUNTS_FORMAT {
        return Err(BadInput::new(format!(
            "{}: format `{}`, expected `{COUNTS_FORMAT}`",
            path.display(),
            file.format
        ))
        .into());
    }
    Ok(file)
}
