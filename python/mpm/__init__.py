"""mpm: where is the model of an MPC wrong?

Takes the controller's model (a TOML file, TOML text or a dict) and routine
closed-loop data (a pandas DataFrame, a dict of NumPy arrays or a historian
export's path) and says which input -> output channel of the model is wrong,
with the statistics to back it: Granger causality of the disturbance the
controller sees on the inputs, the assistant noise model that pins the
mismatch to one input, and beside them partial correlation and the MQI x CAID
decussation method. The computation is mpm's Rust library, the same as the
``mpm`` command line: ``Diagnosis.to_dict()`` is ``mpm diagnose --json``.

>>> import mpm
>>> data = mpm.simulate("wood-berry-g21-gain", samples=2000)
>>> base = mpm.simulate("wood-berry-g21-gain", samples=2000, baseline=True)
>>> model = mpm.scenario_toml("wood-berry-g21-gain")
>>> d = mpm.diagnose(model, data, base, skip=data.attrs["skip"])
>>> d.located["granger_wald"]
['G21 (u1 -> y2)']
"""

from __future__ import annotations

import copy
import html
import json
import os
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import pandas as pd

from . import _mpm
from ._mpm import DataError, InternalError, ModelError

__all__ = [
    "DataError",
    "Diagnosis",
    "InternalError",
    "ModelError",
    "diagnose",
    "granger_test",
    "run",
    "scenario_toml",
    "scenarios",
    "simulate",
    "sweep",
]

__version__: str = _mpm.__version__

#: A model: a file's path, TOML text, or the TOML's tables as a dict.
ModelLike = Union[str, "os.PathLike[str]", Mapping[str, Any]]
#: Data: a DataFrame, a dict of arrays (or lists), or a data file's path.
DataLike = Union[pd.DataFrame, Mapping[str, Any], str, "os.PathLike[str]"]

_TIME_NAMES = {"t", "time", "timestamp", "time stamp", "time_stamp", "date", "datetime",
               "date time", "date_time"}


def _model_source(model: ModelLike) -> Tuple[str, str, Optional[str]]:
    """(TOML text, name in messages, path) of a model."""
    if isinstance(model, Mapping):
        return _mpm.toml_of_json(json.dumps(model)), "model dict", None
    if isinstance(model, os.PathLike) or ("\n" not in model and "=" not in model):
        path = os.fspath(model)
        try:
            text = Path(path).read_text(encoding="utf-8")
        except OSError as err:
            raise ModelError(f"{path}: cannot read: {err.strerror or err}") from err
        return text, path, path
    return model, "model text", None


def _nanos(values: Any) -> Tuple[str, np.ndarray]:
    """A date-time column or index as ("ns" | "ns_utc", int64 nanoseconds)."""
    series = pd.Series(values) if not isinstance(values, pd.Series) else values
    kind = "ns"
    if isinstance(series.dtype, pd.DatetimeTZDtype):
        series = series.dt.tz_convert("UTC").dt.tz_localize(None)
        kind = "ns_utc"
    nanos = series.to_numpy(dtype="datetime64[ns]").view("i8")
    return kind, np.ascontiguousarray(nanos)


def _column(values: Any) -> Tuple[str, Any]:
    """(kind, values) of one column for the native reader: float64 arrays are
    handed over as they are (no copy), other numbers converted once."""
    if isinstance(values, (pd.Series, pd.Index)):
        dtype = values.dtype
        if pd.api.types.is_datetime64_any_dtype(dtype):
            return _nanos(values)
        if dtype == np.float64:
            # The column's own buffer (a view, read-only under copy-on-write).
            return "f8", np.ascontiguousarray(values.to_numpy())
        if pd.api.types.is_bool_dtype(dtype) or pd.api.types.is_numeric_dtype(dtype):
            # Integers, booleans, nullable dtypes: the one conversion to float64.
            array = values.to_numpy(dtype=np.float64, na_value=np.nan)
            return "f8", np.ascontiguousarray(array)
        return "text", ["" if v is None else str(v) for v in values]
    array = np.asarray(values)
    if np.issubdtype(array.dtype, np.datetime64):
        return _nanos(array)
    if np.issubdtype(array.dtype, np.number) or array.dtype == np.bool_:
        return "f8", np.ascontiguousarray(array, dtype=np.float64)
    return "text", ["" if v is None else str(v) for v in array.tolist()]


def _source(data: DataLike, name: str) -> Any:
    """A path, or (name, column names, columns, index) for the native reader."""
    if isinstance(data, (str, os.PathLike)):
        return os.fspath(data)
    if isinstance(data, pd.DataFrame):
        names = [str(label) for label in data.columns]
        columns = [_column(data.iloc[:, k]) for k in range(data.shape[1])]
        index = data.index
        index_name = "" if index.name is None else str(index.name)
        timed = isinstance(index, pd.DatetimeIndex) or (
            index_name.strip().lower() in _TIME_NAMES
            and pd.api.types.is_numeric_dtype(index.dtype)
        )
        if timed:
            kind, values = _column(index)
            return name, names, columns, (index_name, kind, values)
        return name, names, columns, None
    if isinstance(data, Mapping):
        names = [str(key) for key in data]
        columns = [_column(values) for values in data.values()]
        return name, names, columns, None
    raise TypeError(
        f"{name}: expected a pandas DataFrame, a dict of arrays or a file path, "
        f"not {type(data).__name__}"
    )


def _reading(
    skip: int,
    from_: Optional[str],
    to: Optional[str],
    time_column: Optional[str],
    time_zone: Optional[str],
    time_format: Optional[str],
    delimiter: Optional[str],
    decimal_comma: bool,
    header_rows: Optional[int],
    sheet: Optional[str] = None,
) -> Dict[str, Any]:
    return {
        "sheet": sheet,
        "skip": int(skip),
        "from_": None if from_ is None else str(from_),
        "to": None if to is None else str(to),
        "time_column": time_column,
        "time_zone": time_zone,
        "time_format": time_format,
        "delimiter": delimiter,
        "decimal_comma": bool(decimal_comma),
        "header_rows": header_rows,
    }


def _tagged(row: Mapping[str, Any]) -> str:
    """`G21 (u1 -> y2)`: a channel's name with its tags."""
    return f"{row['channel']} ({row['input_tag']} -> {row['output_tag']})"


class Diagnosis:
    """The result of :func:`diagnose` or :func:`run`.

    ``located`` (method -> located channels with tags), ``verdicts``,
    ``granger``, ``quality``, ``estimates`` and ``segments`` as DataFrames,
    ``notes``, ``to_dict()`` (the JSON report of ``mpm diagnose --json``),
    ``figures()`` (chart name -> SVG text) and ``corrected_model()``.
    """

    def __init__(self, native: Any) -> None:
        self._native = native
        self._report: Dict[str, Any] = json.loads(native.json())

    def to_dict(self) -> Dict[str, Any]:
        """The JSON report, key for key and number for number as the CLI's."""
        return copy.deepcopy(self._report)

    @property
    def located(self) -> Dict[str, List[str]]:
        """Per method computed, the located channels as ``G21 (u1 -> y2)``."""
        methods = self._report.get("located_channels") or {}
        return {
            method: [_tagged(row) for row in rows]
            for method, rows in methods.items()
            if rows is not None
        }

    @property
    def notes(self) -> List[str]:
        """What a user should know about the data and the methods."""
        return list(self._report.get("notes", []))

    @property
    def verdicts(self) -> pd.DataFrame:
        """One row per method and output: ``located``, ``ambiguous``, ``none``
        or ``not tested``, the inputs it names and the margin."""
        inputs = self._report["inputs"]
        rows = []
        for method, verdicts in (self._report.get("verdicts") or {}).items():
            for v in verdicts or []:
                rows.append({
                    "method": method,
                    "output": v.get("output_tag"),
                    "verdict": v.get("verdict"),
                    "inputs": [inputs[i - 1] for i in v.get("inputs") or []],  # 1-based
                    "margin": v.get("margin"),
                })
        return pd.DataFrame(rows, columns=["method", "output", "verdict", "inputs", "margin"])

    @property
    def granger(self) -> pd.DataFrame:
        """One row per (output, input) pair at the test order: the Granger
        index, F statistic, p-value and its degrees of freedom, causal (F
        test) and the band rule."""
        order = self._report.get("settings", {}).get("test_order")
        rows = []
        for pair in self._report.get("granger", []):
            orders = pair.get("orders", [])
            k = orders.index(order) if order in orders else len(orders) - 1

            def at(key: str, pair: Dict[str, Any] = pair, k: int = k) -> Any:
                return pair[key][k] if pair.get(key) else None

            rows.append({
                "channel": pair.get("channel"),
                "output": pair.get("output_tag"),
                "input": pair.get("input_tag"),
                "order": orders[k] if orders else None,
                "var_ar": at("var_ar"),
                "var_arx": at("var_arx"),
                "index": at("index"),
                "f_stat": at("f_stat"),
                "p_value": at("p_value"),
                "df_num": at("df_num"),
                "df_denom": at("df_denom"),
                "causal": pair.get("causal"),
                "band_causal": pair.get("band_causal"),
            })
        return pd.DataFrame(rows, columns=["channel", "output", "input", "order", "var_ar",
                                           "var_arx", "index", "f_stat", "p_value", "df_num",
                                           "df_denom", "causal", "band_causal"])

    @property
    def quality(self) -> pd.DataFrame:
        """One row per screened stretch of cells: column, kind (``bad_value``,
        ``spike``, ``flatline``, ``hold``, ...), first and last line, count."""
        rows = self._report.get("quality") or []
        return pd.DataFrame(rows, columns=["column", "kind", "first_line", "last_line", "count"])

    @property
    def segments(self) -> pd.DataFrame:
        """One row per segment of the data (and the baseline): lines, times,
        stamps, rows and rows used; ``dropped`` segments were too short."""
        rows = []
        for which, record in (self._report.get("segments") or {}).items():
            if record is None:
                continue
            for status in ("used", "dropped"):
                for seg in record.get(status, []):
                    rows.append({"data": which, "status": status, **seg})
        return pd.DataFrame(rows)

    @property
    def estimates(self) -> pd.DataFrame:
        """One row per estimated channel: gain, time constant and dead time
        with their 95 % intervals beside the model's values, the channels it
        was fitted jointly with, and whether the split-half bias correction
        was applied (``bias_correction``: ``split-half``, ``not-applied`` or
        ``off``)."""
        block = self._report.get("estimates") or {}
        rows = []
        for e in block.get("rows", []):
            model = e.get("model", {})
            rows.append({
                "channel": e.get("name"),
                "gain": e["gain"]["value"],
                "gain_low": e["gain"]["low"],
                "gain_high": e["gain"]["high"],
                "model_gain": model.get("gain"),
                "gain_ratio": e.get("gain_ratio"),
                "time_constant": e["time_constant"]["value"],
                "time_constant_low": e["time_constant"]["low"],
                "time_constant_high": e["time_constant"]["high"],
                "model_time_constant": model.get("time_constant"),
                "dead_time": e.get("dead_time"),
                "model_dead_time": model.get("dead_time"),
                "jointly_with": ", ".join(e.get("jointly_with", [])),
                "bias_correction": (e.get("bias_correction") or {}).get("kind"),
            })
        return pd.DataFrame(rows)

    def figures(self) -> Dict[str, str]:
        """Every chart of the diagnosis, chart name -> SVG text (the names of
        ``mpm diagnose --out``: ``G21-y2-u1-variance``, ``wald``, ...)."""
        return dict(self._native.figures())

    def corrected_model(self) -> Optional[str]:
        """The model TOML with the estimated channels replaced (what
        ``--out`` writes as ``model-corrected.toml``), or None."""
        corrected: Optional[str] = self._native.corrected_model()
        return corrected

    def _summary(self) -> pd.DataFrame:
        located = self.located
        return pd.DataFrame(
            [{"method": m, "located": ", ".join(c) or "none"} for m, c in located.items()],
            columns=["method", "located"],
        )

    def __repr__(self) -> str:
        located = self.located.get("granger_wald")
        return f"<mpm.Diagnosis located (Wald rule): {', '.join(located or []) or 'none'}>"

    def _repr_html_(self) -> str:
        wald = self.figures().get("wald", "")
        return (
            "<div><b>mpm diagnosis</b>"
            + self._summary().to_html(index=False)
            + self.verdicts.to_html(index=False)
            + wald
            + "".join(f"<p>{html.escape(n)}</p>" for n in self.notes[:10])
            + "</div>"
        )


def diagnose(
    model: ModelLike,
    data: DataLike,
    baseline: Optional[DataLike] = None,
    *,
    skip: int = 0,
    baseline_skip: Optional[int] = None,
    from_: Optional[str] = None,
    to: Optional[str] = None,
    baseline_from: Optional[str] = None,
    baseline_to: Optional[str] = None,
    time_column: Optional[str] = None,
    time_zone: Optional[str] = None,
    time_format: Optional[str] = None,
    baseline_time_zone: Optional[str] = None,
    baseline_time_format: Optional[str] = None,
    delimiter: Optional[str] = None,
    decimal_comma: bool = False,
    header_rows: Optional[int] = None,
    sheet: Optional[str] = None,
    baseline_sheet: Optional[str] = None,
    bad_values: Sequence[float] = (),
    coefficients: bool = False,
    **settings: Any,
) -> Diagnosis:
    """Diagnoses closed-loop ``data`` against the controller's ``model``.

    ``model``: a model file's path, TOML text, or the TOML tables as a dict.
    ``data`` and ``baseline`` (data from a period when the model was good):
    a pandas DataFrame (the time is its DatetimeIndex, or a column named
    ``t``, ``time``, ``timestamp``, ``date`` or ``datetime``, or the one
    date-time column; columns are found by the model's tags, ``[tags]``
    mapping them), a dict of arrays, or a data file's path (read like
    ``mpm diagnose --data``). The stamps go through the CLI's checks: gaps
    split segments, repeated rows are dropped, stamps must increase.

    ``skip``: rows to drop at the start once ds is computed (``mpm simulate``
    data: the burn-in :func:`simulate` returns); ``from_``/``to`` the window
    (numbers or date-times); ``time_zone`` the zone of stamps without one;
    the ``baseline_*`` options are the baseline's own; ``sheet`` the worksheet
    of a workbook file (``.xlsx``, ``.ods``, ...; default the first). ``bad_values``:
    sentinels that mean "no value". Any other keyword is a key of the model's
    ``[analysis]`` table (``test_order=20``, ``alpha=0.01``, ``solver="qr"``)
    or of its ``[data]`` table (``resample="linear"``, ``spike_threshold=6``).

    Raises :class:`ModelError` for a bad model (naming the key and its line),
    :class:`DataError` for data that cannot be read or diagnosed (naming the
    row or line and the column).
    """
    text, name, path = _model_source(model)
    data_keys = set(_mpm.data_keys())
    pairs = [
        ("data" if key in data_keys else "analysis", key, json.dumps(value))
        for key, value in settings.items()
    ]
    reading = _reading(skip, from_, to, time_column, time_zone, time_format, delimiter,
                       decimal_comma, header_rows, sheet)
    baseline_reading = _reading(skip if baseline_skip is None else baseline_skip,
                                baseline_from, baseline_to, None, baseline_time_zone,
                                baseline_time_format, None, False, None, baseline_sheet)
    if baseline is None and any(v is not None for v in (baseline_from, baseline_to,
                                                        baseline_time_zone,
                                                        baseline_time_format)):
        raise DataError("baseline_from/baseline_to/baseline_time_zone/baseline_time_format "
                        "need a baseline")
    native = _mpm.diagnose(
        text,
        name,
        path,
        _source(data, "data"),
        None if baseline is None else _source(baseline, "baseline"),
        reading,
        baseline_reading,
        pairs,
        [float(v) for v in bad_values],
        bool(coefficients),
    )
    return Diagnosis(native)


def simulate(
    scenario: str,
    seed: Optional[int] = None,
    samples: Optional[int] = None,
    baseline: bool = False,
) -> pd.DataFrame:
    """Simulates a scenario's closed loop (a built-in name or a scenario file)
    as a DataFrame with the columns of ``mpm simulate`` (``t``, ``r_<y>``,
    inputs, outputs, ``v_<y>``, ``ds_<y>``, ``dither_<u>``, ``load_<y>``).
    ``frame.attrs["skip"]`` is the rows to skip (the burn-in, or the
    mismatch's onset) when diagnosing it: ``diagnose(..., skip=...)``.
    ``baseline=True``: the healthy plant with seed + 1."""
    columns, skip = _mpm.simulate(scenario, seed, samples, baseline)
    frame = pd.DataFrame({name: values for name, values in columns})
    frame.attrs["skip"] = int(skip)
    return frame


def run(scenario: str, seed: Optional[int] = None, samples: Optional[int] = None) -> Diagnosis:
    """Simulates a scenario (data and healthy baseline) and diagnoses it by
    every method, as ``mpm run`` does."""
    return Diagnosis(_mpm.run(scenario, seed, samples))


def sweep(
    scenarios: Sequence[str] = (),
    magnitudes: Optional[Sequence[float]] = None,
    samples: Optional[Sequence[int]] = None,
    runs: Optional[int] = None,
    seed: Optional[int] = None,
) -> pd.DataFrame:
    """A Monte-Carlo sweep (``mpm sweep``): one row per method, scenario,
    magnitude and data length, with the detection, exact-location and false
    rates and their Wilson intervals."""
    rows = json.loads(_mpm.sweep(
        list(scenarios),
        None if magnitudes is None else [float(m) for m in magnitudes],
        None if samples is None else [int(n) for n in samples],
        runs,
        seed,
    ))
    return pd.DataFrame(rows)


def scenarios() -> List[str]:
    """The built-in scenarios' names (``mpm scenarios``)."""
    return list(_mpm.scenario_names())


def scenario_toml(name: str) -> str:
    """A built-in scenario's TOML (``mpm scenarios --show``); it is a model
    file for :func:`diagnose`."""
    text: str = _mpm.scenario_toml(name)
    return text


def granger_test(x: Any, y: Any, order: int,
                 samples_per_regressor: Optional[int] = None) -> Dict[str, Any]:
    """Does ``y`` Granger-cause ``x`` at ``order``? (statsmodels' column
    order: the second series causes the first; R's ``grangertest(y, x)``.)
    A dict of ``order``, ``f_stat``, ``p_value``, ``df_num``, ``df_denom``,
    ``rss_restricted``, ``rss_full``. ``samples_per_regressor``: rows needed
    per regressor (default 10; 1 gives R's and statsmodels' sample)."""
    target = np.ascontiguousarray(x, dtype=np.float64)
    cause = np.ascontiguousarray(y, dtype=np.float64)
    result: Dict[str, Any] = _mpm.granger_test(target, cause, int(order), samples_per_regressor)
    return result
