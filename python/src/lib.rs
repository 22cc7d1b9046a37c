//! `mpm._mpm`: the native half of the Python package `mpm` (python/mpm wraps
//! it into DataFrames). A front like the `mpm` binary: it reads the files it
//! is given by path, and hands everything else to the library crates —
//! [`ingest`] for the data (a file's text, or the NumPy buffers of a table
//! without a copy), [`scenarios`] for models, simulations and diagnoses — so a
//! diagnosis from Python is the CLI's, number for number.
//!
//! Every computation runs with the GIL released; a library error becomes
//! `mpm.ModelError` or `mpm.DataError` with the CLI's message, and a panic
//! becomes `mpm.InternalError` instead of crossing into Python.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use ingest::{Frame, FrameColumn, Prepared, ReadOptions};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use scenarios::{ModelSpec, Report};

create_exception!(
    _mpm,
    ModelError,
    PyValueError,
    "The model (a file, TOML text or a dict) is not a valid mpm model; the message names the key and its line."
);
create_exception!(
    _mpm,
    DataError,
    PyValueError,
    "The data cannot be read or diagnosed; the message names the table or file, the row or line and the column."
);
create_exception!(
    _mpm,
    InternalError,
    PyRuntimeError,
    "A defect of mpm (a panic in its Rust code); please report it with the message."
);

/// Why a call failed, before it becomes a Python exception.
enum Failure {
    Model(String),
    Data(String),
    Internal(String),
}

impl From<Failure> for PyErr {
    fn from(failure: Failure) -> Self {
        match failure {
            Failure::Model(m) => ModelError::new_err(m),
            Failure::Data(m) => DataError::new_err(m),
            Failure::Internal(m) => InternalError::new_err(m),
        }
    }
}

fn model_error(err: impl std::fmt::Display) -> Failure {
    Failure::Model(err.to_string())
}

fn data_error(err: impl std::fmt::Display) -> Failure {
    Failure::Data(err.to_string())
}

/// Runs `work` with the GIL released; a panic inside becomes `InternalError`.
fn compute<T: Send>(
    py: Python<'_>,
    work: impl FnOnce() -> Result<T, Failure> + Send,
) -> PyResult<T> {
    py.detach(|| {
        catch_unwind(AssertUnwindSafe(work)).unwrap_or_else(|panic| {
            let why = panic
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic without a message".to_owned());
            Err(Failure::Internal(format!("mpm internal error: {why}")))
        })
    })
    .map_err(PyErr::from)
}

/// A model from its TOML text; `path` (when it came from a file) is where the
/// files it names (`step_response_file`) are read.
fn load_model(text: &str, name: &str, path: Option<&Path>) -> Result<ModelSpec, Failure> {
    let read = |file: &str| -> Result<String, String> {
        let named = Path::new(file);
        let full = match path {
            Some(p) if !named.is_absolute() => p.parent().unwrap_or(Path::new("")).join(named),
            _ => named.to_path_buf(),
        };
        std::fs::read_to_string(&full)
            .map_err(|err| format!("{}: cannot read: {err}", full.display()))
    };
    ModelSpec::from_toml_with_files(text, name, &read).map_err(model_error)
}

/// The model's TOML with `settings` set in its `[analysis]` and `[data]`
/// tables (`(table, key, JSON value)`); the text as written when there are none.
fn with_settings(text: &str, settings: &[(String, String, String)]) -> Result<String, Failure> {
    if settings.is_empty() {
        return Ok(text.to_owned());
    }
    let mut table: toml::Table = text.parse().map_err(model_error)?;
    for (section, key, json) in settings {
        let value: serde_json::Value = serde_json::from_str(json).map_err(model_error)?;
        let value = toml::Value::try_from(value)
            .map_err(|err| Failure::Model(format!("setting `{key}`: {err}")))?;
        let entry = table
            .entry(section.clone())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        let toml::Value::Table(section_table) = entry else {
            return Err(Failure::Model(format!(
                "`{section}` in the model is not a table"
            )));
        };
        section_table.insert(key.clone(), value);
    }
    toml::to_string(&table).map_err(model_error)
}

/// The model of a diagnosis: its text (a file's, TOML text, or a dict as
/// TOML), its name in messages, its file, and the keyword settings.
fn model_of(
    text: &str,
    name: &str,
    path: Option<&str>,
    settings: &[(String, String, String)],
) -> Result<(String, ModelSpec), Failure> {
    let path = path.map(PathBuf::from);
    // The text as written first, so that errors give the user's lines.
    let model = load_model(text, name, path.as_deref())?;
    if settings.is_empty() {
        return Ok((text.to_owned(), model));
    }
    let merged = with_settings(text, settings)?;
    let model = load_model(
        &merged,
        &format!("{name} with the keyword settings"),
        path.as_deref(),
    )?;
    Ok((merged, model))
}

/// A data set as Python gives it: a file path, or a table's columns.
enum Source<'py> {
    Path(String),
    Table {
        name: String,
        names: Vec<String>,
        columns: Vec<Held<'py>>,
        index: Option<(String, Held<'py>)>,
    },
}

/// A column held while the GIL is released: NumPy buffers are borrowed.
enum Held<'py> {
    Numbers(PyReadonlyArray1<'py, f64>),
    Nanos(PyReadonlyArray1<'py, i64>, bool),
    Text(Vec<String>),
}

impl<'py> Held<'py> {
    /// `(kind, values)`: `"f8"` a float64 array, `"ns"`/`"ns_utc"` an int64
    /// array of nanoseconds (wall clock / UTC instants), `"text"` a list of str.
    fn extract(kind: &str, values: &Bound<'py, PyAny>) -> PyResult<Self> {
        Ok(match kind {
            "f8" => Self::Numbers(values.extract()?),
            "ns" => Self::Nanos(values.extract()?, false),
            "ns_utc" => Self::Nanos(values.extract()?, true),
            "text" => Self::Text(values.extract()?),
            other => return Err(PyValueError::new_err(format!("column kind `{other}`"))),
        })
    }

    fn column(&self) -> PyResult<FrameColumn<'_>> {
        let contiguous = |err: numpy::AsSliceError| DataError::new_err(err.to_string());
        Ok(match self {
            Self::Numbers(a) => FrameColumn::Numbers(a.as_slice().map_err(contiguous)?),
            Self::Nanos(a, zoned) => FrameColumn::Nanos {
                values: a.as_slice().map_err(contiguous)?,
                zoned: *zoned,
            },
            Self::Text(cells) => FrameColumn::Text(cells),
        })
    }
}

impl<'py> Source<'py> {
    /// `str` (a path) or `(name, names, [(kind, values)], index | None)`.
    fn extract(value: &Bound<'py, PyAny>) -> PyResult<Self> {
        if let Ok(path) = value.extract::<String>() {
            return Ok(Self::Path(path));
        }
        type Columns<'py> = Vec<(String, Bound<'py, PyAny>)>;
        type Index<'py> = Option<(String, String, Bound<'py, PyAny>)>;
        let (name, names, columns, index): (String, Vec<String>, Columns<'py>, Index<'py>) =
            value.extract()?;
        let columns = columns
            .iter()
            .map(|(kind, values)| Held::extract(kind, values))
            .collect::<PyResult<Vec<_>>>()?;
        let index = index
            .map(|(name, kind, values)| Ok::<_, PyErr>((name, Held::extract(&kind, &values)?)))
            .transpose()?;
        Ok(Self::Table {
            name,
            names,
            columns,
            index,
        })
    }
}

/// A source's data as [`ingest`] reads it: a file's bytes, or a borrowed table.
enum Input<'a> {
    File(String),
    Frame(String, Frame<'a>),
}

impl Source<'_> {
    fn input(&self) -> PyResult<Input<'_>> {
        Ok(match self {
            Self::Path(path) => Input::File(path.clone()),
            Self::Table {
                name,
                names,
                columns,
                index,
            } => Input::Frame(
                name.clone(),
                Frame {
                    names: names.clone(),
                    columns: columns.iter().map(Held::column).collect::<PyResult<_>>()?,
                    index: index
                        .as_ref()
                        .map(|(n, c)| Ok::<_, PyErr>((n.clone(), c.column()?)))
                        .transpose()?,
                },
            ),
        })
    }
}

/// Reads and prepares one data set (the CLI's `prepare`).
fn prepare(
    input: &Input<'_>,
    model: &ModelSpec,
    options: &ReadOptions,
    reading: &Reading,
) -> Result<Prepared, Failure> {
    let (recorded, name) = match input {
        Input::File(path) => {
            let bytes = std::fs::read(path)
                .map_err(|err| Failure::Data(format!("{path}: cannot read: {err}")))?;
            (
                ingest::read_recorded(bytes, path, reading.sheet.as_deref(), model, options)
                    .map_err(data_error)?,
                path,
            )
        }
        Input::Frame(name, frame) => (
            ingest::read_frame(frame, name, model, options).map_err(data_error)?,
            name,
        ),
    };
    ingest::prepare(recorded, name, model, reading.skip).map_err(data_error)
}

/// The options of one data set's reading (a dict with every key).
#[derive(Default, FromPyObject)]
#[pyo3(from_item_all)]
struct Reading {
    time_column: Option<String>,
    delimiter: Option<String>,
    decimal_comma: bool,
    header_rows: Option<usize>,
    time_format: Option<String>,
    time_zone: Option<String>,
    from_: Option<String>,
    to: Option<String>,
    skip: usize,
    /// A workbook's worksheet (default: the first).
    sheet: Option<String>,
}

impl Reading {
    fn options(&self, baseline: bool) -> Result<ReadOptions, Failure> {
        let delimiter = match self.delimiter.as_deref() {
            None => None,
            Some("tab" | "\t") => Some(b'\t'),
            Some(d) if d.len() == 1 && d.is_ascii() => Some(d.as_bytes()[0]),
            Some(d) => {
                return Err(Failure::Data(format!(
                    "delimiter `{d}`: expected one character (`,`, `;`, `|`) or `tab`"
                )));
            }
        };
        Ok(ReadOptions {
            time_column: self.time_column.clone(),
            delimiter,
            from: self.from_.clone(),
            to: self.to.clone(),
            baseline,
            decimal_comma: self.decimal_comma,
            header_rows: self.header_rows,
            time_format: self
                .time_format
                .as_deref()
                .map(scenarios::TimeFormat::parse)
                .transpose()
                .map_err(|why| Failure::Data(format!("time_format: {why}")))?,
            time_zone: self
                .time_zone
                .as_deref()
                .map(scenarios::time_zone)
                .transpose()
                .map_err(|why| Failure::Data(format!("time_zone: {why}")))?,
        })
    }
}

/// A diagnosis: the model it was made with and its report.
#[pyclass(module = "mpm._mpm", frozen)]
struct NativeDiagnosis {
    model: ModelSpec,
    report: Report,
    /// The model's TOML as diagnosed (with the keyword settings).
    model_text: String,
}

#[pymethods]
impl NativeDiagnosis {
    /// The JSON report, exactly as `mpm diagnose --json` writes it.
    fn json(&self, py: Python<'_>) -> PyResult<String> {
        compute(py, || {
            serde_json::to_string_pretty(&scenarios::report_json(&self.report))
                .map_err(|err| Failure::Internal(err.to_string()))
        })
    }

    /// Every chart of the diagnosis as `(file stem, SVG text)`.
    fn figures(&self, py: Python<'_>) -> PyResult<Vec<(String, String)>> {
        compute(py, || {
            let charts = figures::report_charts(None, &self.model, &self.report)
                .map_err(|err| Failure::Internal(err.to_string()))?;
            Ok(charts
                .into_iter()
                .map(|(stem, chart)| (stem, chart.svg))
                .collect())
        })
    }

    /// The model's TOML as diagnosed (with the keyword settings set).
    fn model_toml(&self) -> String {
        self.model_text.clone()
    }

    /// `model-corrected.toml`: the model with the estimated channels replaced,
    /// or `None` when no channel was estimated.
    fn corrected_model(&self, py: Python<'_>) -> PyResult<Option<String>> {
        compute(py, || {
            let Some(estimates) = self
                .report
                .estimates
                .as_ref()
                .filter(|e| !e.rows.is_empty())
            else {
                return Ok(None);
            };
            scenarios::corrected_model(&self.model_text, estimates, "model")
                .map(Some)
                .map_err(model_error)
        })
    }
}

/// Diagnoses `data` (and `baseline`) against the model; see `mpm.diagnose`.
#[pyfunction]
#[pyo3(signature = (model_text, model_name, model_path, data, baseline, reading, baseline_reading, settings, bad_values, coefficients))]
#[allow(clippy::too_many_arguments)]
fn diagnose(
    py: Python<'_>,
    model_text: String,
    model_name: String,
    model_path: Option<String>,
    data: &Bound<'_, PyAny>,
    baseline: Option<&Bound<'_, PyAny>>,
    reading: Reading,
    baseline_reading: Reading,
    settings: Vec<(String, String, String)>,
    bad_values: Vec<f64>,
    coefficients: bool,
) -> PyResult<NativeDiagnosis> {
    let data = Source::extract(data)?;
    let baseline = baseline.map(Source::extract).transpose()?;
    let data_input = data.input()?;
    let baseline_input = baseline.as_ref().map(Source::input).transpose()?;
    compute(py, || {
        let (model_text, mut model) =
            model_of(&model_text, &model_name, model_path.as_deref(), &settings)?;
        model.analysis.granger.coefficients |= coefficients;
        model.data.bad_values.extend(&bad_values);
        let options = reading.options(false)?;
        let prepared = prepare(&data_input, &model, &options, &reading)?;
        let base = baseline_input
            .as_ref()
            .map(|input| {
                let options = baseline_reading.options(true)?;
                prepare(input, &model, &options, &baseline_reading)
            })
            .transpose()?;
        let mut report = ingest::diagnose(&model, &prepared, base.as_ref()).map_err(data_error)?;
        report.settings.skip = Some(reading.skip);
        report.settings.baseline_skip = base.as_ref().map(|_| baseline_reading.skip);
        report.settings.from = reading.from_.clone();
        report.settings.to = reading.to.clone();
        report.files = Some(scenarios::FilesReport {
            model: model_name.clone(),
            data: prepared.name.clone(),
            baseline: base.as_ref().map(|b| b.name.clone()),
            written: None,
        });
        Ok(NativeDiagnosis {
            model,
            report,
            model_text,
        })
    })
}

/// A built-in scenario by name, or a scenario file, with a seed and a length.
fn scenario(
    spec: &str,
    seed: Option<u64>,
    samples: Option<usize>,
) -> Result<scenarios::Scenario, Failure> {
    let mut scenario = if spec.ends_with(".toml") || Path::new(spec).is_file() {
        let text = std::fs::read_to_string(spec)
            .map_err(|err| Failure::Model(format!("{spec}: cannot read: {err}")))?;
        let read = |file: &str| -> Result<String, String> {
            let full = Path::new(spec).parent().unwrap_or(Path::new("")).join(file);
            std::fs::read_to_string(&full)
                .map_err(|err| format!("{}: cannot read: {err}", full.display()))
        };
        scenarios::Scenario::from_toml_with_files(&text, spec, &read).map_err(model_error)?
    } else {
        scenarios::builtin(spec).map_err(model_error)?
    };
    scenario.set_run(seed, samples).map_err(Failure::Model)?;
    Ok(scenario)
}

/// The columns of a simulated run in the order of `mpm simulate`'s CSV.
fn run_columns(model: &ModelSpec, run: &scenarios::ClosedLoopData) -> Vec<(String, Vec<f64>)> {
    let mut columns = vec![(
        "t".to_owned(),
        (0..run.len()).map(|k| k as f64 * run.sample_time).collect(),
    )];
    // (column prefix, the series, their tags)
    type Group<'a> = (&'a str, &'a Vec<Vec<f64>>, &'a [String]);
    let groups: [Group<'_>; 7] = [
        ("r_", &run.setpoints, &model.output_names),
        ("", &run.inputs, &model.input_names),
        ("", &run.outputs, &model.output_names),
        ("v_", &run.noise, &model.output_names),
        ("ds_", &run.disturbance, &model.output_names),
        ("dither_", &run.dither, &model.input_names),
        ("load_", &run.load, &model.output_names),
    ];
    for (prefix, series, names) in groups {
        for (values, name) in series.iter().zip(names) {
            columns.push((format!("{prefix}{name}"), values.clone()));
        }
    }
    columns
}

/// Named NumPy columns.
type Columns<'py> = Vec<(String, Bound<'py, PyArray1<f64>>)>;

/// Simulates a scenario's closed loop: `(columns, samples to skip)`.
#[pyfunction]
#[pyo3(signature = (scenario, seed=None, samples=None, baseline=false))]
fn simulate<'py>(
    py: Python<'py>,
    scenario: String,
    seed: Option<u64>,
    samples: Option<usize>,
    baseline: bool,
) -> PyResult<(Columns<'py>, usize)> {
    let (columns, skip) = compute(py, || {
        let s = self::scenario(&scenario, seed, samples)?;
        let run = if baseline {
            s.simulate_baseline()
        } else {
            s.simulate_data()
        }
        .map_err(model_error)?;
        Ok((run_columns(&s.model, &run), s.window_start()))
    })?;
    let arrays = columns
        .into_iter()
        .map(|(name, values)| (name, PyArray1::from_vec(py, values)))
        .collect();
    Ok((arrays, skip))
}

/// Simulates a scenario and diagnoses it by every method (`mpm run`).
#[pyfunction]
#[pyo3(signature = (scenario, seed=None, samples=None))]
fn run(
    py: Python<'_>,
    scenario: String,
    seed: Option<u64>,
    samples: Option<usize>,
) -> PyResult<NativeDiagnosis> {
    compute(py, || {
        let s = self::scenario(&scenario, seed, samples)?;
        let outcome = s.run().map_err(model_error)?;
        let model_text = if scenario.ends_with(".toml") || Path::new(&scenario).is_file() {
            std::fs::read_to_string(&scenario).map_err(model_error)?
        } else {
            scenarios::find_builtin(&scenario)
                .map_err(model_error)?
                .text
                .to_owned()
        };
        Ok(NativeDiagnosis {
            model: s.model,
            report: outcome.report,
            model_text,
        })
    })
}

/// The built-in scenarios' names.
#[pyfunction]
fn scenario_names() -> Vec<&'static str> {
    scenarios::BUILTINS.iter().map(|b| b.name).collect()
}

/// A built-in scenario's TOML (a model file for `diagnose`).
#[pyfunction]
fn scenario_toml(name: &str) -> PyResult<String> {
    Ok(scenarios::find_builtin(name)
        .map_err(|err| ModelError::new_err(err.to_string()))?
        .text
        .to_owned())
}

/// A Monte-Carlo sweep (`mpm sweep`): the rate rows as JSON.
#[pyfunction]
#[pyo3(signature = (scenarios, magnitudes=None, samples=None, runs=None, seed=None))]
fn sweep(
    py: Python<'_>,
    scenarios: Vec<String>,
    magnitudes: Option<Vec<f64>>,
    samples: Option<Vec<usize>>,
    runs: Option<usize>,
    seed: Option<u64>,
) -> PyResult<String> {
    use scenarios::sweep as sw;
    compute(py, || {
        let specs = if scenarios.is_empty() {
            vec![sw::FAMILIES[0].name.to_owned()]
        } else {
            scenarios
        };
        let loaded = specs
            .iter()
            .map(|spec| match sw::family(spec) {
                Some(family) => scenarios::builtin(family.scenario).map_err(model_error),
                None => self::scenario(spec, None, None),
            })
            .collect::<Result<Vec<_>, _>>()?;
        let magnitudes = magnitudes.unwrap_or_else(|| sw::DEFAULT_MAGNITUDES.to_vec());
        let samples = samples.unwrap_or_else(|| sw::DEFAULT_SAMPLES.to_vec());
        let plan = sw::Plan::new(
            loaded,
            &magnitudes,
            &samples,
            runs.unwrap_or(sw::DEFAULT_RUNS),
            seed.unwrap_or(sw::DEFAULT_SEED),
        )
        .map_err(model_error)?;
        let cancel = std::sync::atomic::AtomicBool::new(false);
        let tally = sw::sweep(
            &plan,
            0..plan.runs,
            &sw::Control {
                cancel: &cancel,
                progress: &|| {},
            },
        )
        .map_err(model_error)?;
        serde_json::to_string(&sw::rows(&tally.cells))
            .map_err(|err| Failure::Internal(err.to_string()))
    })
}

/// The plain Granger test of `cause` on `target` at one order: a dict of
/// `order`, `f_stat`, `p_value`, `df_num`, `df_denom`, `rss_restricted`,
/// `rss_full`.
#[pyfunction]
#[pyo3(signature = (target, cause, order, samples_per_regressor=None))]
fn granger_test<'py>(
    py: Python<'py>,
    target: PyReadonlyArray1<'py, f64>,
    cause: PyReadonlyArray1<'py, f64>,
    order: usize,
    samples_per_regressor: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let contiguous = |err: numpy::AsSliceError| DataError::new_err(err.to_string());
    let (x, z) = (
        target.as_slice().map_err(contiguous)?,
        cause.as_slice().map_err(contiguous)?,
    );
    let mut settings = causality::GrangerTestSettings::default();
    if let Some(n) = samples_per_regressor {
        settings.samples_per_regressor = n;
    }
    let test = compute(py, || {
        causality::granger_test(x, z, order, &settings).map_err(data_error)
    })?;
    let out = PyDict::new(py);
    out.set_item("order", test.order)?;
    out.set_item("f_stat", test.f_stat)?;
    out.set_item("p_value", test.p_value)?;
    out.set_item("df_num", test.df_num)?;
    out.set_item("df_denom", test.df_denom)?;
    out.set_item("rss_restricted", test.rss_restricted)?;
    out.set_item("rss_full", test.rss_full)?;
    Ok(out)
}

/// The data keys of the model file (`[data]`); other keyword settings go to
/// `[analysis]`.
#[pyfunction]
fn data_keys() -> Vec<&'static str> {
    scenarios::DATA_KEYS.to_vec()
}

/// Panics inside the guard every call runs in ([`compute`]): the test that no
/// panic crosses into Python (it is `mpm.InternalError`).
#[pyfunction]
fn _panic_inside_the_guard(py: Python<'_>) -> PyResult<()> {
    compute(py, || -> Result<(), Failure> {
        panic!("the guard's own check")
    })
}

/// A model given as a dict (its JSON) as TOML text.
#[pyfunction]
fn toml_of_json(json: &str) -> PyResult<String> {
    let value: serde_json::Value =
        serde_json::from_str(json).map_err(|err| ModelError::new_err(err.to_string()))?;
    let table = toml::Value::try_from(value).map_err(|err| ModelError::new_err(err.to_string()))?;
    toml::to_string(&table).map_err(|err| ModelError::new_err(err.to_string()))
}

/// The native module.
#[pymodule]
fn _mpm(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("DataError", py.get_type::<DataError>())?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    m.add_class::<NativeDiagnosis>()?;
    m.add_function(wrap_pyfunction!(diagnose, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_names, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_toml, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(granger_test, m)?)?;
    m.add_function(wrap_pyfunction!(data_keys, m)?)?;
    m.add_function(wrap_pyfunction!(toml_of_json, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_inside_the_guard, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
