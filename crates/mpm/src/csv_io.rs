//! The closed-loop data CSV (SPEC §6): writing simulations, reading users' data.

use std::fs;
use std::io::{self, Write};
use std::path::Path;

use anyhow::{Result, anyhow};
use scenarios::{ClosedLoopData, ModelSpec, RecordedData, Sample};

use crate::error::BadInput;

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
            if let Some(times) = &recorded.time_text {
                write!(out, ",{}", times[row])?;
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

/// How to read a data file.
#[derive(Debug, Clone, Default)]
pub struct ReadOptions {
    /// `--time-column`: that column must exist. `None`: `t` when present.
    pub time_column: Option<String>,
    /// `--delimiter`; `None`: `,`, or `;` / tab when the header is one column
    /// that contains them.
    pub delimiter: Option<u8>,
    /// `--from`, `--to` as typed (numbers or date-times).
    pub from: Option<String>,
    /// See `from`.
    pub to: Option<String>,
}

/// A data file as read: the rows, and what the reader noticed.
#[derive(Debug)]
pub struct Recorded {
    /// Rows for the segmentation (NaN for a missing or bad cell; the data screen
    /// adds its own NaN cells).
    pub data: RecordedData,
    /// The time column's text of each row, when there is one.
    pub time_text: Option<Vec<String>>,
    /// What a user should know: delimiter guessed, bad cells, repeated rows.
    pub notes: Vec<String>,
    /// `ds` CSV / report: the time column's name.
    pub time_name: Option<String>,
    /// Per used column (inputs, then outputs, in model order), per row: why the
    /// cell's text is not a value (`quality::classify`), `None` for a number.
    pub flags: Vec<Vec<Option<quality::Kind>>>,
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

/// Reads the model's input and output columns (found by name) and the time column
/// from a CSV file (`-` for standard input). Every error names the file, and where
/// it applies the line, column and name.
pub fn read_recorded(path: &Path, model: &ModelSpec, options: &ReadOptions) -> Result<Recorded> {
    let text = read_source(path)?;
    parse_recorded(&text, &shown(path), model, options)
}

/// `,`, or the delimiter the header line shows when it has no comma.
fn guess_delimiter(text: &str) -> (u8, Option<&'static str>) {
    let header = text.lines().next().unwrap_or("");
    if header.contains(',') {
        (b',', None)
    } else if header.contains(';') {
        (b';', Some("semicolon"))
    } else if header.contains('\t') {
        (b'\t', Some("tab"))
    } else {
        (b',', None)
    }
}

/// Looks like a number written with a decimal comma: `12,5`, `-0,25`.
fn decimal_comma(raw: &str) -> bool {
    let body = raw.strip_prefix(['-', '+']).unwrap_or(raw);
    let mut parts = body.split(',');
    let (Some(a), Some(b), None) = (parts.next(), parts.next(), parts.next()) else {
        return false;
    };
    !a.is_empty()
        && !b.is_empty()
        && a.bytes().all(|c| c.is_ascii_digit())
        && b.bytes().all(|c| c.is_ascii_digit())
}

/// [`read_recorded`] on text already in memory; `shown` names it in messages.
pub fn parse_recorded(
    text: &str,
    shown: &str,
    model: &ModelSpec,
    options: &ReadOptions,
) -> Result<Recorded> {
    let mut notes = Vec::new();
    let delimiter = match options.delimiter {
        Some(d) => d,
        None => {
            let (d, guessed) = guess_delimiter(text);
            if let Some(name) = guessed {
                notes.push(format!(
                    "{shown}: the header has no comma; read as {name}-separated (--delimiter to choose)"
                ));
            }
            d
        }
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .delimiter(delimiter)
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
            let one_column = if names.len() == 1 {
                " (one column only: is the delimiter right? --delimiter sets it)"
            } else {
                ""
            };
            BadInput::new(format!(
                "{shown}: no column `{name}` ({role}); the header has: {}{one_column}",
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
    let time_col = match &options.time_column {
        Some(name) => Some(find(name, "--time-column".to_owned())?),
        None => names.iter().position(|h| *h == "t"),
    };
    let time_name = time_col.map(|c| names[c].to_owned());
    let unit = model.analysis.time_unit_seconds;
    let mut stamps = time_col.map(|_| TimeColumn::new(unit));
    let bounds =
        |raw: &Option<String>, flag: &str, stamps: &mut TimeColumn| -> Result<Option<f64>> {
            raw.as_ref()
                .map(|text| {
                    stamps
                        .parse(text.trim())
                        .map_err(|why| BadInput::new(format!("{flag} {text}: {why}")).into())
                })
                .transpose()
        };
    if stamps.is_none() && (options.from.is_some() || options.to.is_some()) {
        return Err(BadInput::new(format!(
            "{shown}: --from/--to need a time column (`t`, or name it with --time-column)"
        ))
        .into());
    }
    let used: Vec<usize> = input_cols.iter().chain(&output_cols).copied().collect();
    let n_u = input_cols.len();
    let mut data = RecordedData {
        time: stamps.as_ref().map(|_| Vec::new()),
        inputs: vec![Vec::new(); n_u],
        outputs: vec![Vec::new(); output_cols.len()],
        lines: Vec::new(),
    };
    let mut time_text: Option<Vec<String>> = stamps.as_ref().map(|_| Vec::new());
    let mut repeated = 0usize;
    let mut text_cells = 0usize;
    let mut text_examples: Vec<String> = Vec::new();
    let mut values = vec![0.0; used.len()];
    let mut kinds: Vec<Option<quality::Kind>> = vec![None; used.len()];
    let mut flags: Vec<Vec<Option<quality::Kind>>> = vec![Vec::new(); used.len()];
    let mut from_to: Option<(Option<f64>, Option<f64>)> = None;
    let mut lines = LineCounter::new(text);
    for record in reader.records() {
        let record = record.map_err(|err| {
            let line = err.position().map_or(0, |p| p.line());
            BadInput::new(format!("{shown}: line {line}: {}", csv_error_text(&err)))
        })?;
        let line = lines.line_at(record.position().map_or(0, |p| p.byte() as usize));
        for ((value, kind), &col) in values.iter_mut().zip(kinds.iter_mut()).zip(&used) {
            let raw = record.get(col).unwrap_or("");
            (*value, *kind) = match quality::classify(raw, &model.data.bad_values) {
                quality::Cell::Value(v) => (v, None),
                quality::Cell::Missing(quality::Kind::Text) if decimal_comma(raw) => {
                    return Err(BadInput::new(format!(
                        "{shown}: line {line}, column {} (`{}`): `{raw}` looks like a \
                         number with a decimal comma; mpm reads a decimal point. Export \
                         with a decimal point (and a `;` or tab delimiter), or convert \
                         the file first",
                        col + 1,
                        names[col]
                    ))
                    .into());
                }
                quality::Cell::Missing(kind) => {
                    // Unknown text is shown as written: it may be a status
                    // string mpm does not know, or a broken export.
                    if kind == quality::Kind::Text {
                        text_cells += 1;
                        if text_examples.len() < 5 {
                            text_examples.push(format!(
                                "line {line}, column {} (`{}`): `{raw}`",
                                col + 1,
                                names[col]
                            ));
                        }
                    }
                    (f64::NAN, Some(kind))
                }
            };
        }
        let mut time_value = None;
        if let (Some(col), Some(stamps)) = (time_col, stamps.as_mut()) {
            let raw = record.get(col).unwrap_or("");
            let t = stamps.parse(raw).map_err(|why| {
                BadInput::new(format!(
                    "{shown}: line {line}, column {} (`{}`): `{raw}`: {why}",
                    col + 1,
                    names[col]
                ))
            })?;
            let (from, to) = match from_to {
                Some(b) => b,
                None => {
                    let b = (
                        bounds(&options.from, "--from", stamps)?,
                        bounds(&options.to, "--to", stamps)?,
                    );
                    from_to = Some(b);
                    b
                }
            };
            if from.is_some_and(|f| t < f) || to.is_some_and(|x| t > x) {
                continue;
            }
            // A row repeated by the logger: same stamp, same values. Dropped, so
            // the samples keep their places.
            let times = data.time.as_ref().expect("a time column");
            if times.last() == Some(&t)
                && values.iter().enumerate().all(|(k, v)| {
                    let series = if k < n_u {
                        &data.inputs[k]
                    } else {
                        &data.outputs[k - n_u]
                    };
                    series
                        .last()
                        .is_some_and(|last| last.to_bits() == v.to_bits())
                })
            {
                repeated += 1;
                continue;
            }
            time_value = Some((t, raw.to_owned()));
        }
        if let Some((t, raw)) = time_value {
            data.time.as_mut().expect("a time column").push(t);
            time_text.as_mut().expect("a time column").push(raw);
        }
        for (column, kind) in flags.iter_mut().zip(&kinds) {
            column.push(*kind);
        }
        for (k, v) in values.iter().enumerate() {
            if k < n_u {
                data.inputs[k].push(*v);
            } else {
                data.outputs[k - n_u].push(*v);
            }
        }
        data.lines.push(line);
    }
    if data.lines.is_empty() {
        let why = if options.from.is_some() || options.to.is_some() {
            " in the --from/--to window"
        } else {
            " after the header"
        };
        return Err(anyhow!(BadInput::new(format!(
            "{shown}: no data rows{why}"
        ))));
    }
    if text_cells > 0 {
        notes.push(format!(
            "{shown}: {text_cells} cells are text that is not a number or a known status \
             (they are missing): {}{}",
            text_examples.join("; "),
            if text_cells > text_examples.len() {
                "; …"
            } else {
                ""
            }
        ));
    }
    if repeated > 0 {
        notes.push(format!(
            "{shown}: {repeated} rows repeat the row before them (same stamp, same values) and were dropped"
        ));
    }
    // Date-times become model time units relative to the first stamp.
    if let (Some(stamps), Some(time)) = (&stamps, data.time.as_mut()) {
        stamps.finish(time);
    }
    Ok(Recorded {
        data,
        time_text,
        notes,
        time_name,
        flags,
    })
}

/// File lines of records from their byte offsets. The csv reader's own line
/// count is one short on CRLF files (a record's position is taken before the
/// `\n` of the previous line's `\r\n` is consumed), so the lines are counted
/// here: skip the line ends at the offset, count the `\n` before it, plus one.
struct LineCounter<'a> {
    bytes: &'a [u8],
    offset: usize,
    line: usize,
}

impl<'a> LineCounter<'a> {
    fn new(text: &'a str) -> Self {
        Self {
            bytes: text.as_bytes(),
            offset: 0,
            line: 1,
        }
    }

    /// The 1-based line of the record starting at byte `offset` (increasing).
    fn line_at(&mut self, mut offset: usize) -> usize {
        while offset < self.bytes.len() && matches!(self.bytes[offset], b'\r' | b'\n') {
            offset += 1;
        }
        let from = self.offset.min(offset);
        self.line += self.bytes[from..offset]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        self.offset = offset;
        self.line
    }
}

/// Parses a time column: all numbers (model time units) or all date-times.
/// Date-times are kept as seconds since 1970 until [`TimeColumn::finish`].
struct TimeColumn {
    unit_seconds: Option<f64>,
    kind: Option<bool>,
}

impl TimeColumn {
    fn new(unit_seconds: Option<f64>) -> Self {
        Self {
            unit_seconds,
            kind: None,
        }
    }

    /// One stamp: a number, or seconds since 1970 for a date-time.
    fn parse(&mut self, raw: &str) -> std::result::Result<f64, String> {
        let date = raw.len() >= 10 && raw.as_bytes()[4] == b'-';
        let value = if date {
            if self.unit_seconds.is_none() {
                return Err("a date-time stamp needs the model's time unit: add \
                            `time_unit = \"min\"` (or \"s\", \"h\", \"d\") to the model file's \
                            [analysis] table"
                    .to_owned());
            }
            crate::time::parse_date_time(raw)?
        } else {
            match raw.parse::<f64>() {
                Ok(v) if v.is_finite() => v,
                _ => {
                    return Err(
                        "not a time: expected a number (model time units) or an ISO 8601 date-time such as 2024-03-01T12:00:00Z"
                            .to_owned(),
                    );
                }
            }
        };
        match self.kind {
            None => self.kind = Some(date),
            Some(k) if k != date => {
                return Err("the time column mixes numbers and date-times".to_owned());
            }
            Some(_) => {}
        }
        Ok(value)
    }

    /// Date-times: seconds since 1970 → model time units since the first stamp.
    /// Differences of stamps are what matters; the subtraction keeps them exact.
    fn finish(&self, time: &mut [f64]) {
        if self.kind == Some(true) {
            let unit = self.unit_seconds.unwrap_or(1.0);
            let first = time.first().copied().unwrap_or(0.0);
            time.iter_mut().for_each(|t| *t = (*t - first) / unit);
        }
    }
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
