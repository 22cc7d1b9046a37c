"""The Python front against the CLI and on data shaped like a plant's."""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
from pathlib import Path
from typing import Any, Dict, List

import numpy as np
import pandas as pd
import pytest

import mpm

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = "wood-berry-g21-gain"


def mpm_binary() -> List[str]:
    """The CLI: $MPM_BIN, else the workspace's build, else `cargo run`."""
    if os.environ.get("MPM_BIN"):
        return [os.environ["MPM_BIN"]]
    for profile in ("debug", "release"):
        built = ROOT / "target" / profile / "mpm"
        if built.is_file():
            return [str(built)]
    cargo = shutil.which("cargo")
    assert cargo, "the mpm binary is needed: set MPM_BIN or build it (cargo build -p mpm)"
    return [cargo, "run", "--quiet", "-p", "mpm", "--"]


def cli_json(*args: str) -> Dict[str, Any]:
    done = subprocess.run(mpm_binary() + list(args), cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    parsed: Dict[str, Any] = json.loads(done.stdout)
    return parsed


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> Dict[str, Any]:
    data = mpm.simulate(SCENARIO, samples=3000)
    base = mpm.simulate(SCENARIO, samples=3000, baseline=True)
    skip, base_skip = data.attrs["skip"], base.attrs["skip"]
    folder = tmp_path_factory.mktemp("runs")
    model = folder / "model.toml"
    model.write_text(mpm.scenario_toml(SCENARIO), encoding="utf-8")
    data.to_csv(folder / "data.csv", index=False)
    base.to_csv(folder / "base.csv", index=False)
    return {"data": data, "base": base, "skip": skip, "base_skip": base_skip,
            "model": model, "folder": folder}


def same(a: Any, b: Any, where: str = "", rel: float = 0.0) -> None:
    """Key for key, number for number (NaN equals NaN; floats within `rel`)."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and list(a) == list(b), f"{where}: {list(a)} != {list(b)}"
        for key in a:
            same(a[key], b[key], f"{where}.{key}", rel)
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), where
        for k, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{where}[{k}]", rel)
    elif isinstance(a, float) and isinstance(b, float) and math.isnan(a):
        assert math.isnan(b), where
    elif isinstance(a, float) and isinstance(b, float) and rel > 0.0:
        assert a == pytest.approx(b, rel=rel, abs=1e-300), f"{where}: {a!r} != {b!r}"
    else:
        assert a == b, f"{where}: {a!r} != {b!r}"


def test_simulated_g21_is_located_by_the_wald_rule(runs: Dict[str, Any]) -> None:
    d = mpm.diagnose(runs["model"], runs["data"], runs["base"], skip=runs["skip"])
    assert d.located["granger_wald"] == ["G21 (u1 -> y2)"]
    assert runs["skip"] == 500
    wald = d.verdicts.query("method == 'granger_wald'")
    assert list(wald["verdict"]) == ["located"]
    assert list(wald["inputs"]) == [["u1"]]
    assert d.estimates["channel"].tolist() == ["G21"]
    assert d.estimates["gain_ratio"].iloc[0] == pytest.approx(1.5, rel=0.1)
    assert d.estimates["bias_correction"].tolist() == ["split-half"]
    assert d.estimates["jointly_with"].tolist() == [""]
    off = mpm.diagnose(
        runs["model"], runs["data"], runs["base"], skip=runs["skip"], bias_correction=False
    )
    assert off.estimates["bias_correction"].tolist() == ["off"]
    whole = d.to_dict()["estimates"]["rows"][0]["bias_correction"]["whole"]
    assert off.estimates["gain"].iloc[0] == pytest.approx(whole["gain"], rel=1e-12)


def test_to_dict_is_the_cli_json_for_the_same_files(runs: Dict[str, Any]) -> None:
    folder = runs["folder"]
    files = [str(runs["model"]), str(folder / "data.csv"), str(folder / "base.csv")]
    cli = cli_json("diagnose", "--model", files[0], "--data", files[1], "--baseline", files[2],
                   "--skip", "500", "--json")
    py = mpm.diagnose(files[0], files[1], files[2], skip=500).to_dict()
    same(py, cli)
    # Channel names and tags on every pair row, and the located channels by name.
    assert cli["granger"][2]["channel"] == "G21"
    assert cli["granger"][2]["input_tag"] == "u1"
    assert cli["located_channels"]["granger_wald"] == [
        {"channel": "G21", "output_tag": "y2", "input_tag": "u1"}]


def test_a_dataframe_gives_the_numbers_of_its_csv(runs: Dict[str, Any]) -> None:
    folder = runs["folder"]
    from_files = mpm.diagnose(runs["model"], str(folder / "data.csv"), str(folder / "base.csv"),
                              skip=500).to_dict()
    from_frames = mpm.diagnose(runs["model"], runs["data"], runs["base"], skip=500).to_dict()
    # A table's rows are numbered from 1, a file's lines count the header; a
    # stamp is text as written (pandas writes `0.0`).
    def without_lines(value: Any) -> Any:
        if isinstance(value, dict):
            return {k: without_lines(v) for k, v in value.items()
                    if k not in ("files", "first_line", "last_line", "first_stamp",
                                 "last_stamp")}
        if isinstance(value, list):
            return [without_lines(v) for v in value]
        return value
    same(without_lines(from_frames), without_lines(from_files))
    first = from_frames["segments"]["data"]["used"][0]["first_line"]
    assert first == from_files["segments"]["data"]["used"][0]["first_line"] - 1


def test_a_gap_in_a_datetime_index_gives_two_segments(runs: Dict[str, Any]) -> None:
    model = mpm.scenario_toml(SCENARIO)
    data = runs["data"].drop(columns=["t"])
    stamps = pd.date_range("2026-03-01", periods=len(data), freq="min")
    # Three hours missing in the middle.
    stamps = stamps.where(np.arange(len(data)) < 2000, stamps + pd.Timedelta(hours=3))
    data.index = pd.DatetimeIndex(stamps, name="Timestamp")
    d = mpm.diagnose(model, data, skip=500, time_unit="min")
    segments = d.segments.query("data == 'data' and status == 'used'")
    assert len(segments) == 2
    assert segments["first_stamp"].iloc[1] == "2026-03-02T12:20:00"
    assert d.to_dict()["segments"]["data"]["lost"]["gap_samples"] == 180


def test_a_time_zone_aware_index_is_read_in_utc(runs: Dict[str, Any]) -> None:
    model = mpm.scenario_toml(SCENARIO)
    data = runs["data"].drop(columns=["t"]).iloc[:2500]
    # Across the spring change: a local index has no 02:xx, a UTC one is regular.
    utc = pd.date_range("2026-03-28 20:00", periods=len(data), freq="min", tz="UTC")
    data.index = utc.tz_convert("Europe/Berlin")
    d = mpm.diagnose(model, data, skip=500, time_unit="min", time_zone="Europe/Berlin")
    assert len(d.segments.query("status == 'used'")) == 1
    assert d.segments["first_stamp"].iloc[0] == "2026-03-28T20:00:00Z"
    # The same wall-clock stamps without their zone, read in Berlin: no false gap.
    data.index = data.index.tz_localize(None)
    d = mpm.diagnose(model, data, skip=500, time_unit="min", time_zone="Europe/Berlin")
    assert len(d.segments.query("status == 'used'")) == 1


def test_a_missing_tag_is_a_data_error_naming_it(runs: Dict[str, Any]) -> None:
    data = runs["data"].drop(columns=["u2"])
    with pytest.raises(mpm.DataError, match=r"no column `u2`"):
        mpm.diagnose(runs["model"], data)
    assert issubclass(mpm.DataError, ValueError)


def test_a_bad_model_is_a_model_error_with_the_keys_line() -> None:
    text = mpm.scenario_toml(SCENARIO)
    lines = text.splitlines()
    at = next(k for k, line in enumerate(lines) if line.startswith("gain"))
    lines[at] = 'gain = "much"'
    with pytest.raises(mpm.ModelError, match=rf"line {at + 1}"):
        mpm.diagnose("\n".join(lines) + "\n", {"u1": [1.0]})
    assert issubclass(mpm.ModelError, ValueError)
    with pytest.raises(mpm.ModelError, match="test_orderr"):
        mpm.diagnose(text, {"u1": [1.0]}, test_orderr=20)


def test_keyword_settings_reach_the_tables(runs: Dict[str, Any]) -> None:
    d = mpm.diagnose(runs["model"], runs["data"], runs["base"], skip=500, test_order=10,
                     spike_threshold=8.0)
    assert d.to_dict()["settings"]["test_order"] == 10
    assert set(d.granger["order"]) == {10}


def test_a_model_dict_and_status_strings_in_object_columns(runs: Dict[str, Any]) -> None:
    model = {"sample_time": 1.0,
             "model": {"inputs": ["u1", "u2"], "outputs": ["y1", "y2"],
                       "gain": [[12.8, -18.9], [6.6, -19.4]],
                       "tau": [[16.7, 21.0], [10.9, 14.4]],
                       "delay": [[1.0, 3.0], [7.0, 3.0]]}}
    data = runs["data"].copy()
    data["y1"] = data["y1"].astype(object)
    data.loc[1200, "y1"] = "Bad Input"
    d = mpm.diagnose(model, data, runs["base"], skip=500)
    quality = d.quality
    assert ((quality["column"] == "y1") & (quality["kind"] == "status")).any()
    assert d.segments.query("data == 'data' and status == 'used'").shape[0] == 2


def test_a_dict_of_arrays_is_a_table(runs: Dict[str, Any]) -> None:
    columns = {name: runs["data"][name].to_numpy() for name in ("t", "u1", "u2", "y1", "y2")}
    d = mpm.diagnose(runs["model"], columns, skip=500)
    assert d.to_dict()["segments"]["data"]["rows"] == len(runs["data"])


def test_run_figures_and_html() -> None:
    d = mpm.run(SCENARIO, samples=2000)
    assert d.located["granger_wald"] == ["G21 (u1 -> y2)"]
    figures = d.figures()
    assert "wald" in figures and "G21-y2-u1-variance" in figures
    assert all(svg.startswith("<svg") for svg in figures.values())
    page = d._repr_html_()
    assert "<table" in page and "<svg" in page and "G21" in page
    assert "G21" in repr(d)
    corrected = d.corrected_model()
    assert corrected is not None and "gain" in corrected


def test_scenarios_and_sweep() -> None:
    assert SCENARIO in mpm.scenarios()
    rates = mpm.sweep(["g21-gain"], magnitudes=[1.5], samples=[1000], runs=2)
    assert {"method", "scenario", "magnitude", "samples", "runs"} <= set(rates.columns)
    assert (rates["runs"] <= 2).all() and (rates["runs"] == 2).any()
    with pytest.raises(mpm.ModelError):
        mpm.scenario_toml("no-such-scenario")


def test_granger_test_equals_two_least_squares_fits() -> None:
    rng = np.random.default_rng(7)
    z = rng.standard_normal(600)
    x = rng.standard_normal(600)
    x[1:] += 0.3 * z[:-1]
    order = 3
    test = mpm.granger_test(x, z, order)
    # The same F from two separate fits by numpy.
    rows = np.arange(order, len(x))
    own = np.column_stack([np.ones(len(rows))] + [x[rows - k] for k in range(1, order + 1)])
    full = np.column_stack([own] + [z[rows - k] for k in range(1, order + 1)])
    rss = [float(np.sum((x[rows] - m @ np.linalg.lstsq(m, x[rows], rcond=None)[0]) ** 2))
           for m in (own, full)]
    df_denom = len(rows) - 2 * order - 1
    f = ((rss[0] - rss[1]) / order) / (rss[1] / df_denom)
    assert test["df_denom"] == df_denom and test["df_num"] == order
    assert test["f_stat"] == pytest.approx(f, rel=1e-10)
    assert test["p_value"] < 1e-6
    with pytest.raises(mpm.DataError):
        mpm.granger_test(x[:5], z[:5], 3)


def test_help_shows_the_docstrings() -> None:
    assert "DatetimeIndex" in (mpm.diagnose.__doc__ or "")
    assert "burn-in" in (mpm.simulate.__doc__ or "")


def test_float_columns_are_handed_over_without_a_copy(runs: Dict[str, Any]) -> None:
    frame = runs["data"]
    _, _, columns, _ = mpm._source(frame, "data")
    names = list(frame.columns)
    kind, values = columns[names.index("y2")]
    assert kind == "f8"
    assert np.shares_memory(values, frame["y2"].to_numpy())
    # Integers are converted once.
    kind, values = mpm._column(pd.Series([1, 2, 3]))
    assert kind == "f8" and values.dtype == np.float64


def test_a_panic_in_rust_is_an_internal_error() -> None:
    with pytest.raises(mpm.InternalError, match="the guard's own check"):
        mpm._mpm._panic_inside_the_guard()
    assert issubclass(mpm.InternalError, RuntimeError)


def test_notes_name_the_data(runs: Dict[str, Any]) -> None:
    data = pd.concat([runs["data"].iloc[:1000], runs["data"].iloc[999:1000], runs["data"].iloc[1000:]])
    d = mpm.diagnose(runs["model"], data.reset_index(drop=True), skip=500)
    assert any("data: 1 rows repeat a row" in n for n in d.notes), d.notes


def test_the_gil_is_released_while_rust_computes() -> None:
    import threading
    count = 0
    running = True

    def spin() -> None:
        nonlocal count
        while running:
            count += 1

    thread = threading.Thread(target=spin)
    thread.start()
    try:
        before = count
        mpm._mpm.run(SCENARIO, None, 3000)
        during = count - before
    finally:
        running = False
        thread.join()
    # With the GIL held the whole native call, the other thread could not count.
    assert during > 10_000, during


def test_a_workbook_sheet_reads_like_its_csv(runs: Dict[str, Any]) -> None:
    folder = runs["folder"]
    workbook = folder / "export.xlsx"
    with pd.ExcelWriter(workbook) as writer:
        pd.DataFrame({"note": ["not this sheet"]}).to_excel(writer, sheet_name="cover")
        runs["data"].to_excel(writer, sheet_name="plant", index=False)
    from_csv = mpm.diagnose(runs["model"], str(folder / "data.csv"), skip=500).to_dict()
    from_sheet = mpm.diagnose(runs["model"], workbook, skip=500, sheet="plant").to_dict()
    for report in (from_csv, from_sheet):
        report.pop("files")
        for segment in report["segments"]["data"]["used"]:
            segment.pop("first_stamp")
            segment.pop("last_stamp")
    # openpyxl writes some floats an ulp off their shortest text (the CSV's):
    # the numbers agree to 1e-9, not bit for bit. The estimates are
    # Levenberg-Marquardt optima, whose stopping rule fixes them to about the
    # square root of the input's perturbation: 1e-6 (docs/method.md).
    same(from_sheet.pop("estimates"), from_csv.pop("estimates"), rel=1e-6)
    same(from_sheet, from_csv, rel=1e-9)
    with pytest.raises(mpm.DataError, match="cover"):
        mpm.diagnose(runs["model"], workbook, sheet="nope")
