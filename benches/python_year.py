"""The Python front on a year of one-minute data (issue 25): run from
examples/historian after `maturin develop --release` (python/), on the files
of `make-data.py 525600 /tmp/year.csv --g11 1.6 --damage` and
`make-data.py 525600 /tmp/year-healthy.csv`; compare with
`/usr/bin/time -v target/release/mpm diagnose --model model.toml --data
/tmp/year.csv --baseline /tmp/year-healthy.csv --json` (docs/performance.md)."""
import time, sys, resource, json
import pandas as pd, mpm
t0=time.time()
data = pd.read_csv("/tmp/year.csv", index_col="t", parse_dates=["t"])
base = pd.read_csv("/tmp/year-healthy.csv", index_col="t", parse_dates=["t"])
t1=time.time()
rss_before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
d = mpm.diagnose("model.toml", data, base)
t2=time.time()
rss_after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(f"read_csv {t1-t0:.2f} s; diagnose {t2-t1:.2f} s; peak RSS before {rss_before/1024:.0f} MB after {rss_after/1024:.0f} MB; dtypes {dict(data.dtypes.astype(str))}")
print(d.located.get("granger_wald"))
