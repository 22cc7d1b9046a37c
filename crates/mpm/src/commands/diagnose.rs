//! `mpm diagnose`: recorded data (and a baseline) against the controller's model.

use std::path::{Path, PathBuf};

use anyhow::Result;
use scenarios::ModelSpec;

use ingest::Prepared;

use crate::csv_io::{ReadOptions, read_recorded, read_source, shown, write_ds};
use crate::error::BadInput;
use crate::out_dir::OutDir;
use crate::output::{to_stdout, write_json};
use crate::{charts, text};

/// The flags of `mpm diagnose`.
#[derive(clap::Args)]
pub struct DiagnoseArgs {
    /// Model file (TOML): sample_time, the model table, optional noise and analysis tables.
    #[arg(long, value_name = "FILE")]
    pub model: PathBuf,
    /// Closed-loop data CSV with the model's input and output columns (`-` for
    /// standard input).
    #[arg(long, value_name = "FILE")]
    pub data: PathBuf,
    /// Data from a period when the model was known to be good.
    #[arg(long, value_name = "FILE")]
    pub baseline: Option<PathBuf>,
    /// Rows to drop at the start of the data (after --from) once ds is computed.
    #[arg(long, default_value_t = 0)]
    pub skip: usize,
    /// Rows to drop at the start of the baseline (default: --skip).
    #[arg(long, value_name = "ROWS")]
    pub baseline_skip: Option<usize>,
    /// First time stamp of the data to analyse (a number, or a date-time in
    /// the time column's form or ISO 8601, in the file's zone); the baseline
    /// has its own --baseline-from.
    #[arg(long, value_name = "TIME")]
    pub from: Option<String>,
    /// Last time stamp of the data to analyse.
    #[arg(long, value_name = "TIME")]
    pub to: Option<String>,
    /// First time stamp of the baseline to analyse (default: all of it).
    #[arg(long, value_name = "TIME")]
    pub baseline_from: Option<String>,
    /// Last time stamp of the baseline to analyse.
    #[arg(long, value_name = "TIME")]
    pub baseline_to: Option<String>,
    /// The data's time column (default: the one header named `t`, `time`,
    /// `timestamp`, `time stamp`, `date` or `datetime` in any case, else the first
    /// non-model column of date-times). The baseline's is found on its own.
    #[arg(long, value_name = "NAME")]
    pub time_column: Option<String>,
    /// The data's field delimiter: `,`, `;`, `tab` or any single character
    /// (default: `,`, or `;`/tab when the header shows it). The baseline's is
    /// found on its own.
    #[arg(long, value_name = "CHAR")]
    pub delimiter: Option<String>,
    /// The data's numbers have a decimal comma (`12,5`); in a `;`-separated
    /// file it is read without this flag.
    #[arg(long)]
    pub decimal_comma: bool,
    /// Rows after the header row that are no data (a units row, a description
    /// row), skipped. Default: such rows at the top (no number in any model
    /// column) are found and skipped, with a note quoting them; 0 reads every
    /// row as data. The baseline's are found on their own.
    #[arg(long, value_name = "ROWS")]
    pub header_rows: Option<usize>,
    /// How the data's time column is written: `excel` (serial days), `unix`
    /// (seconds since 1970) or a strftime pattern (`%d.%m.%Y %H:%M`); overrides
    /// the model file's `[data] time_format` for the data file. Default: ISO
    /// 8601 and the common historian forms, detected.
    #[arg(long, value_name = "FORMAT")]
    pub time_format: Option<String>,
    /// The zone of the data's stamps without an offset (`Europe/Berlin`);
    /// overrides `[data] time_zone` for the data file. Default: UTC.
    #[arg(long, value_name = "ZONE")]
    pub time_zone: Option<String>,
    /// The baseline's time format (default: the model file's `[data]
    /// time_format`, else detected).
    #[arg(long, value_name = "FORMAT")]
    pub baseline_time_format: Option<String>,
    /// The baseline's time zone (default: the model file's `[data] time_zone`,
    /// else UTC).
    #[arg(long, value_name = "ZONE")]
    pub baseline_time_zone: Option<String>,
    /// The worksheet of a workbook data file (`.xlsx`, `.xlsm`, `.xlsb`,
    /// `.xls`, `.ods`) to read, by its name (default: the first worksheet).
    #[arg(long, value_name = "NAME")]
    pub sheet: Option<String>,
    /// The worksheet of a workbook baseline file (default: the first).
    #[arg(long, value_name = "NAME")]
    pub baseline_sheet: Option<String>,
    /// Print the JSON report instead of text.
    #[arg(long)]
    pub json: bool,
    /// Also write report.json, report.txt, the ds series (ds.csv,
    /// baseline-ds.csv) and the charts of every pair (variance against order,
    /// coefficients against the noise reference; SVG and PNG, named
    /// `G21-y2-u1-variance.svg`, …) and of the Wald statistics here; and, when
    /// a located channel was estimated, model-corrected.toml (the model file with
    /// those channels replaced by the estimates, comments and other keys kept).
    /// The files are listed in DIR/mpm-manifest.txt and in the report; an
    /// earlier run's files of that list not written again are removed, no other
    /// file.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Also write every order's coefficients of every model (AR, ARX full,
    /// paper-1, paper-2) into the JSON report (`granger[].coefficients`); without
    /// it a pair keeps the test order's AR part (`ar_coefficients_test`).
    #[arg(long)]
    pub coefficients: bool,
    /// A value the historian writes for "no value" (a sentinel such as -9999):
    /// cells equal to it are missing. Repeat for several; adds to the model
    /// file's `[data] bad_values`.
    #[arg(
        long = "bad-value",
        value_name = "NUMBER",
        allow_negative_numbers = true
    )]
    pub bad_values: Vec<f64>,
}

fn parse_time_format(flag: &str, text: Option<&str>) -> Result<Option<scenarios::TimeFormat>> {
    text.map(|t| {
        scenarios::TimeFormat::parse(t)
            .map_err(|why| BadInput::new(format!("{flag}: {why}")).into())
    })
    .transpose()
}

fn parse_time_zone(flag: &str, text: Option<&str>) -> Result<Option<jiff::tz::TimeZone>> {
    text.map(|t| {
        scenarios::time_zone(t).map_err(|why| BadInput::new(format!("{flag}: {why}")).into())
    })
    .transpose()
}

fn parse_delimiter(text: &str) -> Result<u8> {
    match text {
        "tab" | "\\t" | "\t" => Ok(b'\t'),
        other if other.len() == 1 && other.is_ascii() => Ok(other.as_bytes()[0]),
        other => Err(BadInput::new(format!(
            "--delimiter {other}: expected one character (`,`, `;`, `|`) or `tab`"
        ))
        .into()),
    }
}

/// A data file read and made ready for the methods ([`ingest::prepare`]).
fn prepare(
    path: &Path,
    model: &ModelSpec,
    options: &ReadOptions,
    skip: usize,
    sheet: Option<&str>,
) -> Result<Prepared> {
    let recorded = read_recorded(path, model, options, sheet)?;
    Ok(ingest::prepare(recorded, &shown(path), model, skip)?)
}

pub fn run(args: DiagnoseArgs) -> Result<()> {
    let options = ReadOptions {
        time_column: args.time_column,
        delimiter: args.delimiter.as_deref().map(parse_delimiter).transpose()?,
        from: args.from,
        to: args.to,
        baseline: false,
        decimal_comma: args.decimal_comma,
        header_rows: args.header_rows,
        time_format: parse_time_format("--time-format", args.time_format.as_deref())?,
        time_zone: parse_time_zone("--time-zone", args.time_zone.as_deref())?,
    };
    // The baseline is another export, often of another month: its window, time
    // column and delimiter are its own.
    let baseline_options = ReadOptions {
        time_column: None,
        delimiter: None,
        from: args.baseline_from.clone(),
        to: args.baseline_to.clone(),
        baseline: true,
        decimal_comma: false,
        header_rows: None,
        time_format: parse_time_format(
            "--baseline-time-format",
            args.baseline_time_format.as_deref(),
        )?,
        time_zone: parse_time_zone("--baseline-time-zone", args.baseline_time_zone.as_deref())?,
    };
    let baseline_skip = args.baseline_skip.unwrap_or(args.skip);
    if args.baseline.is_none()
        && (args.baseline_from.is_some()
            || args.baseline_to.is_some()
            || args.baseline_time_format.is_some()
            || args.baseline_time_zone.is_some()
            || args.baseline_sheet.is_some())
    {
        return Err(BadInput::new(
            "--baseline-from/--baseline-to/--baseline-time-format/--baseline-time-zone/\
             --baseline-sheet need --baseline FILE"
                .to_owned(),
        )
        .into());
    }
    let model_name = shown(&args.model);
    if args.baseline.as_ref().is_some_and(|b| b.as_os_str() == "-") && args.data.as_os_str() == "-"
    {
        return Err(BadInput::new(
            "--data - and --baseline - cannot both read standard input".to_owned(),
        )
        .into());
    }
    let text = read_source(&args.model)?;
    let mut model = ModelSpec::from_toml_with_files(&text, &model_name, &|name| {
        crate::csv_io::read_beside(&args.model, name)
    })?;
    model.analysis.granger.coefficients |= args.coefficients;
    model.data.bad_values.extend(&args.bad_values);
    // The two files are read side by side (each is one pass over its text);
    // the data's error is reported first, as when they were read in turn.
    let (data, base) = std::thread::scope(|scope| {
        let base = args.baseline.as_deref().map(|path| {
            let (model, options) = (&model, &baseline_options);
            let sheet = args.baseline_sheet.as_deref();
            scope.spawn(move || prepare(path, model, options, baseline_skip, sheet))
        });
        let data = prepare(
            &args.data,
            &model,
            &options,
            args.skip,
            args.sheet.as_deref(),
        );
        let base = base.map(|reader| {
            reader
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
        });
        (data, base)
    });
    let data = data?;
    let base = base.transpose()?;
    let mut report = ingest::diagnose(&model, &data, base.as_ref())?;
    report.settings.skip = Some(args.skip);
    report.settings.baseline_skip = args.baseline.as_ref().map(|_| baseline_skip);
    report.settings.from = options.from.clone();
    report.settings.to = options.to.clone();
    report.files = Some(scenarios::FilesReport {
        model: model_name,
        data: shown(&args.data),
        baseline: args.baseline.as_deref().map(shown),
        written: None,
    });
    if let Some(dir) = &args.out {
        write_out(
            dir,
            &text,
            &args.model,
            &model,
            &data,
            base.as_ref(),
            &mut report,
        )?;
    }
    to_stdout(|out| {
        if args.json {
            write_json(out, &scenarios::report_json(&report))
        } else {
            Ok(text::diagnosis_report(out, &model, &report)?)
        }
    })
}

/// `--out DIR`: the charts, the corrected model, the `ds` series, then the
/// reports, which list every file written ([`OutDir`]: the files an earlier run
/// wrote there and this one does not are removed first, and listed too).
fn write_out(
    dir: &Path,
    model_text: &str,
    model_path: &Path,
    model: &ModelSpec,
    data: &Prepared,
    base: Option<&Prepared>,
    report: &mut scenarios::Report,
) -> Result<()> {
    let mut out = OutDir::open(dir)?;
    charts::write_charts(&mut out, None, model, report)?;
    crate::corrected::write_corrected(
        &mut out,
        "model-corrected.toml",
        model_text,
        &shown(model_path),
        report,
    )?;
    out.write("ds.csv", |o| {
        Ok(write_ds(o, model, &data.recorded, &data.window)?)
    })?;
    if let Some(b) = base {
        out.write("baseline-ds.csv", |o| {
            Ok(write_ds(o, model, &b.recorded, &b.window)?)
        })?;
    }
    let reports = ["report.json", "report.txt"];
    let removed = out.remove_earlier(&reports)?;
    if let Some(files) = report.files.as_mut() {
        files.written = Some(scenarios::WrittenReport {
            dir: shown(out.dir()),
            files: out.files(&reports),
            removed,
        });
    }
    out.write("report.json", |o| {
        write_json(o, &scenarios::report_json(report))
    })?;
    out.write("report.txt", |o| {
        Ok(text::diagnosis_report(o, model, report)?)
    })?;
    out.finish()
}
