"""Python overhead on the bulb plan: plan_scene on one thread, timed in-process (run from the
repository root with the package installed in release: `pip install ./crates/grasplan-py`),
to compare with `hyperfine -N --warmup 10 --runs 150 "target/release/grasplan plan
examples/bulb.toml --threads 1"` and the CLI report's `timing.total_s`."""
import statistics
import sys
import time

import grasplan

runs = int(sys.argv[1]) if len(sys.argv) > 1 else 100
for _ in range(10):
    grasplan.plan_scene("examples/bulb.toml", threads=1)
walls, totals, walls_json = [], [], []
for _ in range(runs):
    t0 = time.perf_counter()
    p = grasplan.plan_scene("examples/bulb.toml", threads=1)
    t1 = time.perf_counter()
    p.report_json()
    t2 = time.perf_counter()
    walls.append(t1 - t0); walls_json.append(t2 - t0); totals.append(p.timing["total"])
f = lambda v: f"{statistics.mean(v)*1e3:.2f} ± {statistics.stdev(v)*1e3:.2f} ms (median {statistics.median(v)*1e3:.2f})"
print("plan_scene wall      ", f(walls))
print("with report_json     ", f(walls_json))
print("plan's own total_s   ", f(totals))
