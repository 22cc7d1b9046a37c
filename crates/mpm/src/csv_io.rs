//! The closed-loop data CSV (SPEC §6): writing simulations, reading users' data.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Result, anyhow};
use scenarios::{ClosedLoopData, ModelSpec};

use crate::error::BadInput;

/// The CSV text of a simulated run: `t`, `r_<output>`, `<input>`, `<output>`,
/// `v_<output>`, `ds_<output>`, `dither_<input>`, `load_<output>`, one row per
/// sample from k = 0 (the dither and load columns are zero without those tables). Numbers are written
/// in Rust's shortest round-trip form, so reading them back gives the same bits.
pub fn format_run(model: &ModelSpec, run: &ClosedLoopData) -> String {
    let outputs = &model.output_names;
    let mut header: Vec<String> = vec!["t".to_owned()];
    header.extend(outputs.iter().map(|y| format!("r_{y}")));
    header.extend(model.input_names.iter().cloned());
    header.extend(outputs.iter().cloned());
    header.extend(outputs.iter().map(|y| format!("v_{y}")));
    header.extend(outputs.iter().map(|y| format!("ds_{y}")));
    header.extend(model.input_names.iter().map(|u| format!("dither_{u}")));
    header.extend(outputs.iter().map(|y| format!("load_{y}")));
    let mut text = header.join(",");
    text.push('\n');
    let groups = [
        &run.setpoints,
        &run.inputs,
        &run.outputs,
        &run.noise,
        &run.disturbance,
        &run.dither,
        &run.load,
    ];
    let mut line = String::new();
    for k in 0..run.len() {
        line.clear();
        line.push_str(&(k as f64 * run.sample_time).to_string());
        for group in groups {
            for series in group.iter() {
                line.push(',');
                line.push_str(&series[k].to_string());
            }
        }
        text.push_str(&line);
        text.push('\n');
    }
    text
}

/// Writes `contents` to `path` so that a failure leaves no partial file: the text
/// goes to a temporary file beside it, which is renamed into place at the end.
pub fn write_atomically(path: &Path, contents: &str) -> Result<()> {
    let file_name = path
        .file_name()
        .ok_or_else(|| BadInput::new(format!("{}: not a file path", path.display())))?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let temp = dir.join(format!(
        ".{}.{}.tmp",
        file_name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| -> std::io::Result<()> {
        let mut file = fs::File::create(&temp)?;
        file.write_all(contents.as_bytes())?;
        file.sync_all()?;
        fs::rename(&temp, path)
    })();
    if let Err(err) = result {
        let _ = fs::remove_file(&temp);
        return Err(BadInput::new(format!("{}: cannot write: {err}", path.display())).into());
    }
    Ok(())
}

/// Inputs and outputs read from a data CSV, `[signal][row]`.
#[derive(Debug)]
pub struct Recorded {
    pub inputs: Vec<Vec<f64>>,
    pub outputs: Vec<Vec<f64>>,
}

/// Reads the model's input and output columns (found by name) from a CSV file.
/// Every error names the file, and where it applies the line, column and name.
pub fn read_recorded(path: &Path, model: &ModelSpec) -> Result<Recorded> {
    let shown = path.display().to_string();
    let text = fs::read_to_string(path)
        .map_err(|err| BadInput::new(format!("{shown}: cannot read: {err}")))?;
    parse_recorded(&text, &shown, model)
}

/// [`read_recorded`] on text already in memory; `shown` names it in messages.
pub fn parse_recorded(text: &str, shown: &str, model: &ModelSpec) -> Result<Recorded> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header = reader
        .headers()
        .map_err(|err| BadInput::new(format!("{shown}: cannot read the header row: {err}")))?
        .clone();
    let names: Vec<&str> = header.iter().collect();
    for (index, name) in names.iter().enumerate() {
        if let Some(first) = names[..index].iter().position(|n| n == name) {
            return Err(BadInput::new(format!(
                "{shown}: line 1: column `{name}` appears twice (columns {} and {}); \
                 every column needs its own name",
                first + 1,
                index + 1
            ))
            .into());
        }
    }
    let find = |name: &str, role: String| -> Result<usize> {
        names.iter().position(|h| *h == name).ok_or_else(|| {
            BadInput::new(format!(
                "{shown}: no column `{name}` ({role}); the header has: {}",
                names.join(", ")
            ))
            .into()
        })
    };
    let input_cols = model
        .input_names
        .iter()
        .enumerate()
        .map(|(j, n)| find(n, format!("the model's input {}", j + 1)))
        .collect::<Result<Vec<_>>>()?;
    let output_cols = model
        .output_names
        .iter()
        .enumerate()
        .map(|(i, n)| find(n, format!("the model's output {}", i + 1)))
        .collect::<Result<Vec<_>>>()?;
    let mut recorded = Recorded {
        inputs: vec![Vec::new(); input_cols.len()],
        outputs: vec![Vec::new(); output_cols.len()],
    };
    for record in reader.records() {
        let record = record.map_err(|err| {
            let line = err.position().map_or(0, |p| p.line());
            BadInput::new(format!("{shown}: line {line}: {}", csv_error_text(&err)))
        })?;
        let line = record.position().map_or(0, |p| p.line());
        let cell = |col: usize| -> Result<f64> {
            let raw = record.get(col).unwrap_or("");
            let place = format!(
                "{shown}: line {line}, column {} (`{}`)",
                col + 1,
                names[col]
            );
            let value: f64 = raw
                .parse()
                .map_err(|_| BadInput::new(format!("{place}: `{raw}` is not a number")))?;
            if !value.is_finite() {
                return Err(BadInput::new(format!(
                    "{place}: {raw} — every value must be a finite number"
                ))
                .into());
            }
            Ok(value)
        };
        for (series, &col) in recorded.inputs.iter_mut().zip(&input_cols) {
            series.push(cell(col)?);
        }
        for (series, &col) in recorded.outputs.iter_mut().zip(&output_cols) {
            series.push(cell(col)?);
        }
    }
    if recorded.inputs.first().is_none_or(Vec::is_empty) {
        return Err(anyhow!(BadInput::new(format!(
            "{shown}: no data rows after the header"
        ))));
    }
    Ok(recorded)
}

fn csv_error_text(err: &csv::Error) -> String {
    match err.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!("{len} fields, but the header has {expected_len}"),
        csv::ErrorKind::Utf8 { .. } => "not valid UTF-8 text".to_owned(),
        _ => err.to_string(),
    }
}

/// Context for the IO of a `--out` directory.
pub fn create_dir(dir: &Path) -> Result<()> {
    fs::create_dir_all(dir).map_err(|err| {
        BadInput::new(format!("{}: cannot create directory: {err}", dir.display()))
    })?;
    Ok(())
}
