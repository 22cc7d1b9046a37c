"""mpm in a notebook, cell by cell: a historian-style DataFrame with a
DatetimeIndex, a sentinel, a status string and an outage, diagnosed against
the controller's model; then the located channel's estimate and the corrected
model. Run it as a script (CI does: it checks its own result and exits
non-zero when it is wrong) or paste the cells into Jupyter.

    python examples/python/notebook.py
"""

from __future__ import annotations

import sys

import numpy as np
import pandas as pd

import mpm

# %% The plant's closed loop. Here simulated: the Wood-Berry column under MPC
# with the G21 gain 1.5 x the model's; on a real unit, your historian export.
SCENARIO = "wood-berry-g21-gain"
data = mpm.simulate(SCENARIO, samples=4000)
healthy = mpm.simulate(SCENARIO, samples=4000, baseline=True)
burn_in = data.attrs["skip"]  # rows before the loop settled

# %% Make it look like a historian's: one-minute stamps, tag columns only, a
# -9999 sentinel, a status string, and a 45-minute outage (rows missing).
def as_export(frame: pd.DataFrame, start: str) -> pd.DataFrame:
    tags = frame[["u1", "u2", "y1", "y2"]].astype(object)
    tags.index = pd.DatetimeIndex(
        pd.date_range(start, periods=len(frame), freq="min"), name="Timestamp"
    )
    return tags


export = as_export(data, "2026-11-02 06:00")
export.iloc[2200, 0] = -9999.0
export.iloc[2600, 3] = "Bad Input"
export = export.drop(export.index[3000:3045])
baseline = as_export(healthy, "2026-09-07 06:00")

# %% The controller's model: the scenario file here; usually your own TOML.
model = mpm.scenario_toml(SCENARIO)

# %% Diagnose: the sentinel is declared, the analysis keys are keywords.
d = mpm.diagnose(
    model,
    export,
    baseline,
    skip=burn_in,
    bad_values=[-9999.0],
    time_unit="min",
)
print(d)
print(d.verdicts.query("method == 'granger_wald'").to_string(index=False))
print(d.segments[["data", "status", "first_stamp", "last_stamp", "rows_used"]].to_string())
print(d.quality.to_string(index=False))

# %% By how much, and what to put in the controller.
print(d.estimates[["channel", "gain", "gain_low", "gain_high", "model_gain"]].to_string())
corrected = d.corrected_model()

# %% The charts (in Jupyter `d` alone shows the summary and the Wald chart).
svg = d.figures()["wald"]

# %% The checks of this example.
located = d.located["granger_wald"]
segments = d.segments.query("data == 'data' and status == 'used'")
kinds = set(d.quality["kind"])
ratio = float(d.estimates["gain_ratio"].iloc[0]) if len(d.estimates) else float("nan")
problems = [
    f"located {located}, expected G21" * (located != ["G21 (u1 -> y2)"]),
    # The sentinel, the status string and the outage each end a segment.
    f"{len(segments)} segments, expected 4" * (len(segments) != 4),
    f"screened kinds {kinds}" * (not {"bad_value", "status"} <= kinds),
    f"gain ratio {ratio:.2f}, expected about 1.5" * (not np.isfinite(ratio) or abs(ratio - 1.5) > 0.15),
    "no corrected model" * (corrected is None),
    "no SVG" * (not svg.startswith("<svg")),
]
failed = [p for p in problems if p]
if failed:
    print("example failed: " + "; ".join(failed), file=sys.stderr)
    sys.exit(1)
print("ok: G21 located, estimated and corrected")
