"""Exports statsmodels' grangercausalitytests (ssr F test) on macrodata at orders
1..9 for the two pairs of causality/tests/it/granger_test.rs.

Run once (statsmodels 0.15.0, numpy 2.4.6, in a venv: python3 -m venv v && v/bin/pip install statsmodels):
    python3 export-statsmodels.py > statsmodels-granger.csv
"""
import csv
import io
import numpy as np
from statsmodels.tsa.stattools import grangercausalitytests

with open("macrodata.csv") as f:
    rows = list(csv.DictReader(f))
col = lambda name: np.array([float(r[name]) for r in rows])
growth = lambda x, s: s * np.diff(np.log(x))
pairs = {
    "realcons~realgdp": (growth(col("realcons"), 1.0), growth(col("realgdp"), 1.0)),
    "realgdp~realinv": (growth(col("realgdp"), 400.0), growth(col("realinv"), 400.0)),
}
out = io.StringIO()
out.write("pair,order,f,p,df_num,df_denom\n")
for name, (target, cause) in pairs.items():
    result = grangercausalitytests(np.column_stack([target, cause]), maxlag=9)
    for order in range(1, 10):
        f, p, df_denom, df_num = result[order][0]["ssr_ftest"]
        out.write(f"{name},{order},{float(f)!r},{float(p)!r},{int(df_num)},{int(df_denom)}\n")
print(out.getvalue(), end="")
