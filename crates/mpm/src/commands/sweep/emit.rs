//! What a sweep writes: `rates.json`, `rates.csv`, `counts.json`, the plots
//! (all listed in the folder's `mpm-manifest.txt`, like `diagnose --out`), and
//! the markdown table it prints.

use std::io::{self, Write};
use std::path::Path;

use anyhow::Result;
use scenarios::sweep::{self, RateRow, Tally};

use super::counts::CountsFile;
use crate::out_dir::OutDir;
use crate::output::{to_stdout, write_json};

/// Writes the files and prints the table (or the JSON rows).
pub(super) fn emit_results(
    file: &CountsFile,
    tally: &Tally,
    wanted: usize,
    out: Option<&Path>,
    json: bool,
) -> Result<()> {
    let rows = sweep::rows(&file.cells);
    if let Some(dir) = out {
        // Listed in the folder's manifest: an earlier sweep's plots of another
        // scenario are removed, no other file (`OutDir`).
        let mut dir = OutDir::open(dir)?;
        dir.write("rates.json", |out| write_json(out, &rows))?;
        dir.write("rates.csv", |out| write_rates_csv(out, &rows))?;
        dir.write("counts.json", |out| write_json(out, file))?;
        for (stem, chart) in plots(&file.scenarios, &rows)? {
            dir.write(&format!("{stem}.svg"), |out| {
                Ok(out.write_all(chart.svg.as_bytes())?)
            })?;
            dir.write(&format!("{stem}.png"), |out| Ok(out.write_all(&chart.png)?))?;
        }
        dir.remove_earlier(&[])?;
        dir.finish()?;
    }
    to_stdout(|out| {
        if json {
            write_json(out, &rows)
        } else {
            Ok(write_markdown(out, file, tally, wanted, &rows)?)
        }
    })
}

/// One chart per scenario and rate: `<scenario>-<rate>` (e.g.
/// `wood-berry-g21-gain-exact`).
fn plots(scenarios: &[String], rows: &[RateRow]) -> Result<Vec<(String, figures::Chart)>> {
    let mut charts = Vec::new();
    for name in scenarios {
        for chart in figures::sweep_charts(name, rows)? {
            charts.push((chart.stem, chart.chart));
        }
    }
    Ok(charts)
}

fn write_rates_csv(out: &mut dyn Write, rows: &[RateRow]) -> Result<()> {
    let mut writer = csv::Writer::from_writer(out);
    for row in rows {
        // An IO error inside the csv error becomes the io::Error it wraps.
        writer.serialize(row).map_err(io::Error::from)?;
    }
    writer.flush()?;
    Ok(())
}

/// `0.93 [0.86, 0.97]`, or `-` without runs.
fn cell(rate: [Option<f64>; 3]) -> String {
    match rate {
        [Some(r), Some(lo), Some(hi)] => format!("{r:.2} [{lo:.2}, {hi:.2}]"),
        _ => "-".to_owned(),
    }
}

/// The markdown table of every row.
fn write_markdown_table(out: &mut dyn Write, rows: &[RateRow]) -> io::Result<()> {
    out.write_all(
        b"| scenario | magnitude | N | method | runs | detected | exact | false channel | ambiguous \
          | confidently false |\n\
          |---|---:|---:|---|---:|---|---|---|---|---|\n",
    )?;
    for row in rows {
        let label = sweep::Method::from_key(&row.method).map_or(row.method.as_str(), |m| m.label());
        writeln!(
            out,
            "| {} | {} | {} | {label} | {} | {} | {} | {} | {} | {} |",
            row.scenario,
            row.magnitude,
            row.samples,
            row.runs,
            cell(sweep::Rate::Detected.of(row)),
            cell(sweep::Rate::Exact.of(row)),
            cell(sweep::Rate::FalseChannel.of(row)),
            cell(sweep::Rate::Ambiguous.of(row)),
            cell(sweep::Rate::ConfidentFalse.of(row)),
        )?;
    }
    Ok(())
}

/// What `mpm sweep` prints: the run range and seeds, notes, the table.
fn write_markdown(
    out: &mut dyn Write,
    file: &CountsFile,
    tally: &Tally,
    wanted: usize,
    rows: &[RateRow],
) -> io::Result<()> {
    let [first, end] = file.run_range;
    writeln!(
        out,
        "mpm sweep: runs {first}..{end} of {} per cell{}, seed {} (run r: data seed {} + 2r, \
         baseline + 1); rates with Wilson 95 % intervals",
        file.runs,
        file.shard
            .map_or_else(String::new, |[k, n]| format!(" (shard {k}/{n})")),
        file.seed,
        file.seed
    )?;
    if file.partial {
        writeln!(
            out,
            "PARTIAL: interrupted, {} of {wanted} runs finished",
            tally.finished_runs
        )?;
    }
    for c in &file.cells {
        if c.diverged > 0 {
            writeln!(
                out,
                "note: {} at magnitude {}: the closed loop diverged in {} of {} runs (not in \
                 the rates)",
                c.scenario, c.magnitude, c.diverged, c.finished
            )?;
        }
    }
    writeln!(out)?;
    write_markdown_table(out, rows)
}
