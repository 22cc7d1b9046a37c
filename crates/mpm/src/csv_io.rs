//! The closed-loop data CSV (SPEC §6): writing simulations, reading users' data.

use std::fs;
use std::io::{self, Write};
use std::path::Path;

use anyhow::Result;
use scenarios::{ClosedLoopData, ModelSpec, Sample};

use crate::error::BadInput;

pub use ingest::{ReadOptions, Recorded};

/// Reads the model's columns and the time column from a data file (`-` for
/// standard input; UTF-8 or UTF-16 with a byte-order mark, [`ingest::decode`];
/// a workbook by its name, `.xlsx`, `.xlsm`, `.xlsb`, `.xls` or `.ods`, its first
/// worksheet or `sheet`, [`ingest::workbook_text`]), through
/// [`ingest::parse_recorded`]. Every error names the file, and where it applies
/// the line (a workbook's row), column and name.
pub fn read_recorded(
    path: &Path,
    model: &ModelSpec,
    options: &ReadOptions,
    sheet: Option<&str>,
) -> Result<Recorded> {
    let name = shown(path);
    Ok(ingest::read_recorded(
        read_bytes(path)?,
        &name,
        sheet,
        model,
        options,
    )?)
}

/// The header of a simulated run's CSV: `t`, `r_<output>`, `<input>`, `<output>`,
/// `v_<output>`, `ds_<output>`, `dither_<input>`, `load_<output>` (the dither and
/// load columns are zero without those tables).
pub fn write_run_header(out: &mut dyn Write, model: &ModelSpec) -> io::Result<()> {
    let outputs = &model.output_names;
    let mut header: Vec<String> = vec!["t".to_owned()];
    header.extend(outputs.iter().map(|y| format!("r_{y}")));
    header.extend(model.input_names.iter().cloned());
    header.extend(outputs.iter().cloned());
    header.extend(outputs.iter().map(|y| format!("v_{y}")));
    header.extend(outputs.iter().map(|y| format!("ds_{y}")));
    header.extend(model.input_names.iter().map(|u| format!("dither_{u}")));
    header.extend(outputs.iter().map(|y| format!("load_{y}")));
    writeln!(out, "{}", header.join(","))
}

/// One row of a simulated run's CSV: the time `t` and the values in the order of
/// [`write_run_header`]. Numbers are written in Rust's shortest round-trip form,
/// so reading them back gives the same bits.
pub fn write_run_row(
    out: &mut dyn Write,
    t: f64,
    values: impl IntoIterator<Item = f64>,
) -> io::Result<()> {
    write!(out, "{t}")?;
    for value in values {
        write!(out, ",{value}")?;
    }
    writeln!(out)
}

/// The values of one streamed sample in the order of [`write_run_header`].
pub fn sample_values<'a>(sample: &Sample<'a>) -> impl Iterator<Item = f64> + 'a {
    let groups = [
        sample.setpoints,
        sample.inputs,
        sample.outputs,
        sample.noise,
        sample.disturbance,
        sample.dither,
        sample.load,
    ];
    groups.into_iter().flatten().copied()
}

/// The CSV of a simulated run kept in memory: the header, then one row per sample
/// from k = 0 (see [`write_run_header`], [`write_run_row`]).
pub fn write_run(out: &mut dyn Write, model: &ModelSpec, run: &ClosedLoopData) -> io::Result<()> {
    write_run_header(out, model)?;
    let groups = [
        &run.setpoints,
        &run.inputs,
        &run.outputs,
        &run.noise,
        &run.disturbance,
        &run.dither,
        &run.load,
    ];
    for k in 0..run.len() {
        let values = groups.iter().flat_map(|group| group.iter().map(|s| s[k]));
        write_run_row(out, k as f64 * run.sample_time, values)?;
    }
    Ok(())
}

/// The analysed `ds` series as CSV: the file line, the time column (when the data
/// have one), the segment number and `ds_<output>`, one row per analysed sample.
pub fn write_ds(
    out: &mut dyn Write,
    model: &ModelSpec,
    recorded: &Recorded,
    window: &scenarios::Window,
) -> io::Result<()> {
    let mut header = vec!["line".to_owned()];
    if let Some(name) = &recorded.time_name {
        header.push(name.clone());
    }
    header.push("segment".to_owned());
    header.extend(model.output_names.iter().map(|y| format!("ds_{y}")));
    writeln!(out, "{}", header.join(","))?;
    for (number, range) in window.segments.ranges().iter().enumerate() {
        for row in range.clone() {
            write!(out, "{}", recorded.data.lines[row])?;
            // The stamp as written; a resampled record's grid time as a number.
            match (&recorded.data.time_text, &recorded.data.time) {
                (Some(texts), _) => write!(out, ",{}", texts[row])?,
                (None, Some(times)) if recorded.time_name.is_some() => {
                    write!(out, ",{}", times[row])?
                }
                _ => {}
            }
            write!(out, ",{}", number + 1)?;
            for series in &window.disturbance {
                write!(out, ",{}", series[row])?;
            }
            writeln!(out)?;
        }
    }
    Ok(())
}

/// The text of a file, or of standard input for `-`.
pub fn read_source(path: &Path) -> Result<String> {
    use std::io::Read;
    if path.as_os_str() == "-" {
        let mut text = String::new();
        std::io::stdin()
            .read_to_string(&mut text)
            .map_err(|err| BadInput::new(format!("standard input: cannot read: {err}")))?;
        return Ok(text);
    }
    fs::read_to_string(path)
        .map_err(|err| BadInput::new(format!("{}: cannot read: {err}", path.display())).into())
}

/// The bytes of a data file, or of standard input for `-`.
fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    use std::io::Read;
    let name = shown(path);
    let bytes = if path.as_os_str() == "-" {
        let mut bytes = Vec::new();
        std::io::stdin()
            .read_to_end(&mut bytes)
            .map_err(|err| BadInput::new(format!("{name}: cannot read: {err}")))?;
        bytes
    } else {
        fs::read(path).map_err(|err| BadInput::new(format!("{name}: cannot read: {err}")))?
    };
    Ok(bytes)
}

/// A file a model file names (`model.step_response_file`), read beside the model
/// file (relative to its folder; to the working directory for standard input).
pub fn read_beside(model: &Path, name: &str) -> std::result::Result<String, String> {
    let named = Path::new(name);
    let path = if named.is_absolute() || model.as_os_str() == "-" {
        named.to_path_buf()
    } else {
        model.parent().unwrap_or(Path::new("")).join(named)
    };
    fs::read_to_string(&path).map_err(|err| format!("{}: cannot read: {err}", path.display()))
}

/// The name of a path in messages: `standard input` for `-`.
pub fn shown(path: &Path) -> String {
    if path.as_os_str() == "-" {
        "standard input".to_owned()
    } else {
        path.display().to_string()
    }
}

/// Context for the IO of a `--out` directory.
pub fn create_dir(dir: &Path) -> Result<()> {
    fs::create_dir_all(dir).map_err(|err| {
        BadInput::new(format!("{}: cannot create directory: {err}", dir.display()))
    })?;
    Ok(())
}
