#!/usr/bin/env python3
"""Writes historian-style CSV data for the unit-7 model (examples/historian/model.toml).

Open-loop, 3 inputs and 2 outputs in engineering units, one row a minute with
ISO 8601 stamps, the plant settled at its operating point before the first row.
Plain Python (no numpy), seeded, so the file is the same on every machine.

    python3 make-data.py ROWS OUT.csv [--g11 1.6] [--damage]
        [--start 2024-01-01T00:00] [--step-minutes 1]
        [--time-zone Europe/Berlin --local] [--time-format FORMAT]

--damage adds what historians do: a dropped row, a repeated row, a 30-minute
outage, a few empty or bad cells, a -9999 sentinel in FIC-101, the AI-2
analyzer's daily 10-minute calibration (it reads 0.0) and AI-2 as a
sample-and-hold analyzer that updates every 5 minutes.

The stamps (the values do not depend on them): --start is the first one, in
UTC; --step-minutes the interval. --local writes local time in --time-zone
without an offset (as historians set to local time do: an hour repeated in
autumn, one skipped in spring); without --local the stamps are UTC with `Z`.
--time-format writes them with a strftime pattern (e.g. "%d.%m.%Y %H:%M"), as
Excel serial days ("excel", the 1900 system: days since 1899-12-30) or as Unix
seconds ("unix"). The defaults give the committed files byte for byte.
"""
import math
import random
import sys
from datetime import datetime, timedelta, timezone
from zoneinfo import ZoneInfo

GAIN = [[0.8, -0.5, 1.5], [0.3, 0.9, -1.1]]
TAU = [[6.0, 9.0, 4.0], [8.0, 5.0, 7.0]]
DELAY = [[2, 1, 3], [4, 2, 1]]  # whole minutes, sample time 1 min
U0 = [45.0, 85.0, 3.2]
Y0 = [151.0, 7.5]
INPUTS = ["FIC-101", "TIC-202", "PIC-303"]
OUTPUTS = ["TI-1", "AI-2"]


def option(name, default):
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default


def writer():
    """The stamp of a UTC instant, as the options ask."""
    zone = option("--time-zone", None)
    local = "--local" in sys.argv
    if local and zone is None:
        sys.exit("--local needs --time-zone")
    form = option("--time-format", None)

    def stamp(instant):
        if form == "unix":
            return str(int(instant.timestamp()))
        shown = instant.astimezone(ZoneInfo(zone)) if local else instant
        if form == "excel":
            naive = shown.replace(tzinfo=None)
            days = (naive - datetime(1899, 12, 30)) / timedelta(days=1)
            return repr(round(days, 10))
        if form is not None:
            return shown.strftime(form)
        return shown.strftime("%Y-%m-%dT%H:%M:%S" if local else "%Y-%m-%dT%H:%M:%SZ")

    return stamp


def main():
    rows = int(sys.argv[1])
    out = sys.argv[2]
    g11 = float(sys.argv[sys.argv.index("--g11") + 1]) if "--g11" in sys.argv else 1.0
    damage = "--damage" in sys.argv
    gain = [row[:] for row in GAIN]
    gain[0][0] *= g11
    rng = random.Random(7)
    a = [[math.exp(-1.0 / t) for t in row] for row in TAU]
    # Steady state of the operating point; delay lines full of U0.
    x = [[gain[i][j] * U0[j] for j in range(3)] for i in range(2)]
    depth = max(max(r) for r in DELAY) + 1
    history = [[U0[j]] * depth for j in range(3)]
    w = [0.0, 0.0, 0.0]
    v = [0.0, 0.0]
    offset = [sum(gain[i][j] * U0[j] for j in range(3)) for i in range(2)]
    start = datetime.fromisoformat(option("--start", "2024-01-01T00:00")).replace(tzinfo=timezone.utc)
    step = timedelta(minutes=float(option("--step-minutes", "1")))
    stamp_of = writer()
    lines = ["t," + ",".join(INPUTS + OUTPUTS)]
    held = None
    for k in range(rows):
        y = [sum(x[i]) - offset[i] + Y0[i] for i in range(2)]
        v = [0.8 * v[0] + rng.gauss(0, 0.1), 0.6 * v[1] + rng.gauss(0, 0.02)]
        w = [0.7 * w[0] + rng.gauss(0, 1.0), 0.7 * w[1] + rng.gauss(0, 0.7),
             0.7 * w[2] + rng.gauss(0, 0.14)]
        u = [U0[j] + w[j] for j in range(3)]
        stamp = stamp_of(start + k * step)
        analyzer = y[1] + v[1]
        if damage:
            # The analyzer reports a new value every 5 minutes.
            if k % 5 == 0:
                held = analyzer
            analyzer = held
        cells = [f"{c:.6g}" for c in u] + [f"{y[0] + v[0]:.6g}", f"{analyzer:.6g}"]
        lines.append(stamp + "," + ",".join(cells))
        for j in range(3):
            history[j] = [u[j]] + history[j][:-1]
        for i in range(2):
            for j in range(3):
                x[i][j] = a[i][j] * x[i][j] + gain[i][j] * (1 - a[i][j]) * history[j][DELAY[i][j]]
    if damage:
        # From the end, so earlier indices stay put. Line n is data row n - 1.
        for day in range(rows // 1440 + 1):
            for k in range(day * 1440 + 600, day * 1440 + 610):
                if k + 1 < len(lines):
                    cal = lines[k + 1].split(",")
                    cal[5] = "0"
                    lines[k + 1] = ",".join(cal)
        sentinel = lines[2700].split(",")
        sentinel[1] = "-9999"
        lines[2700] = ",".join(sentinel)
        bad = lines[2400].split(",")
        bad[5] = "Bad Input"
        lines[2400] = ",".join(bad)
        empty = lines[1800].split(",")
        empty[2] = ""
        lines[1800] = ",".join(empty)
        del lines[1200:1230]          # a 30-minute outage
        lines.insert(801, lines[800])  # the logger wrote one row twice
        del lines[400]                 # and dropped another
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
