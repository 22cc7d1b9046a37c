#!/usr/bin/env python3
"""Writes random-8x8-g34-gain.toml: a seeded random stable 8 x 8 FOPDT plant.

Run once from this folder (`python3 make-random-8x8.py`); the TOML is committed,
so the built-in never depends on this script. Python's `random` with a fixed
seed: the same file on every machine.

The plant: diagonal gains 1-2 in size with a random sign, off-diagonal gains
within +-0.6 (diagonally dominant, so the paper's MPC holds the loop stable
without tuning), time constants 5-20 samples, whole dead times 1-6 samples,
each output's disturbance AR(1) with phi in 0.7-0.9. The mismatch: G34's gain
doubled in the plant (issue 23: "one gain x 2"); `mpm sweep` scales it.
"""
import random

N = 8
rng = random.Random(8)


def matrix(f):
    return [[f(i, j) for j in range(N)] for i in range(N)]


gain = matrix(lambda i, j: round(rng.choice([-1, 1]) * rng.uniform(1.0, 2.0), 2)
              if i == j else round(rng.uniform(-0.6, 0.6), 2))
tau = matrix(lambda i, j: round(rng.uniform(5.0, 20.0), 1))
delay = matrix(lambda i, j: float(rng.randint(1, 6)))
phi = [round(rng.uniform(0.7, 0.9), 2) for _ in range(N)]


def rows(m):
    return "[" + ",\n         ".join("[" + ", ".join(repr(x) for x in r) + "]" for r in m) + "]"


names = lambda p: "[" + ", ".join(f'"{p}{k + 1}"' for k in range(N)) + "]"
ones = "[" + ", ".join(["1.0"] * N) + "]"
zeros = "[" + ", ".join(["0.0"] * N) + "]"
text = f'''# Written by make-random-8x8.py (seeded); edit the script, not this file.
name = "random-8x8-g34-gain"
description = "A seeded random stable 8 x 8 FOPDT plant under the paper's MPC, G34 gain doubled"
sample_time = 1.0

[model]
inputs  = {names("u")}
outputs = {names("y")}
gain  = {rows(gain)}
tau   = {rows(tau)}
delay = {rows(delay)}

[[mismatch]]
output = 3
input = 4
gain = 2.0

[noise]
ar = [{", ".join(f"[{p}]" for p in phi)}]
ma = [{", ".join("[]" for _ in phi)}]
variance = {ones}

[mpc]
prediction_horizon = 100
control_horizon = 10
output_weight = {ones}
move_weight = {ones}
setpoint = {zeros}

[simulation]
samples = 5000
burn_in = 500
seed = 1
'''
with open("random-8x8-g34-gain.toml", "w") as f:
    f.write(text)
