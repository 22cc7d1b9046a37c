//! `--out DIR` charts of a diagnosis ([`figures::report_charts`]), each as SVG
//! and PNG. The `figures` crate draws; this module only writes.

use anyhow::Result;
use scenarios::{ModelSpec, Report};

use crate::out_dir::OutDir;

/// Writes every chart of `report` into `dir`; file names start with `prefix`
/// when given (`mpm run` writes several scenarios into one folder). `dir` lists
/// the files written.
pub fn write_charts(
    dir: &mut OutDir,
    prefix: Option<&str>,
    model: &ModelSpec,
    report: &Report,
) -> Result<()> {
    for (stem, chart) in figures::report_charts(prefix, model, report)? {
        for (ext, bytes) in [("svg", chart.svg.as_bytes()), ("png", chart.png.as_slice())] {
            dir.write(&format!("{stem}.{ext}"), |out| Ok(out.write_all(bytes)?))?;
        }
    }
    Ok(())
}
