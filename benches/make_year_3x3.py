"""A year of one-minute rows of an open-loop 3 x 3 unit (the FOPDT matrix of
crates/mpm/tests/it/screen.rs), stamped in Europe/Berlin local time without an
offset (both DST changes of 2026), for the issue-22 performance row in
docs/performance.md: G23 gain x 2 in the plant, 10 % of the rows dropped at
random with --drop; --healthy for the baseline (plant = model). Needs numpy and
scipy (target/peers/venv). Usage: python benches/make_year_3x3.py OUT.csv [--drop] [--healthy]
"""
import sys

import numpy as np
from scipy.signal import lfilter
from datetime import datetime, timedelta, timezone
from zoneinfo import ZoneInfo
N = 525600
healthy = "--healthy" in sys.argv
drop = "--drop" in sys.argv
seed = 11 if healthy else 12
rng = np.random.default_rng(seed)
GAIN = np.array([[0.8, -0.5, 1.5], [0.3, 0.9, -1.1], [-0.6, 0.4, 2.0]])
if not healthy: GAIN[1, 2] *= 2.0
TAU = [[6.0, 9.0, 4.0], [8.0, 5.0, 7.0], [5.0, 10.0, 6.0]]
DELAY = [[2, 1, 3], [4, 2, 1], [1, 3, 2]]
U0 = [45.0, 85.0, 3.2]; Y0 = [151.0, 7.5, 42.0]
u = np.stack([lfilter([1], [1, -0.7], rng.normal(0, np.sqrt(v), N)) for v in (1.0, 0.5, 0.02)])
y = np.zeros((3, N))
for i in range(3):
    for j in range(3):
        a = np.exp(-1 / TAU[i][j]); d = DELAY[i][j]
        x = np.concatenate([np.zeros(d + 1), u[j, :N - d - 1]])
        y[i] += lfilter([GAIN[i][j] * (1 - a)], [1, -a], x)
for i, (phi, var) in enumerate([(0.8, 0.01), (0.6, 0.0004), (0.7, 0.0025)]):
    y[i] += lfilter([1], [1, -phi], rng.normal(0, np.sqrt(var), N))
tz = ZoneInfo("Europe/Berlin")
t0 = datetime(2026, 1, 1, tzinfo=timezone.utc)
keep = np.ones(N, bool)
if drop: keep[1:] = rng.random(N - 1) >= 0.1
with open(sys.argv[1], "w") as f:
    f.write("Timestamp,FIC-101,TIC-202,PIC-303,TI-101,AI-201,PI-301\n")
    for k in range(N):
        if not keep[k]: continue
        stamp = (t0 + timedelta(minutes=k)).astimezone(tz).strftime("%Y-%m-%d %H:%M:%S")
        f.write(stamp + "," + ",".join(f"{U0[j] + u[j, k]:.6f}" for j in range(3)) + "," + ",".join(f"{Y0[i] + y[i, k]:.6f}" for i in range(3)) + "\n")
