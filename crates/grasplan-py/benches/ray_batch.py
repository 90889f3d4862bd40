"""Ray batch throughput on the batch example's 21 items with 1 and 2 workers (run from the
repository root with `pip install './crates/grasplan-py[ray]'` in release), to compare with
`hyperfine -N -i --warmup 1 --runs 10 --prepare "rm -rf /tmp/bb" "target/release/grasplan batch
examples/batch/batch.toml --out /tmp/bb --threads N"`."""
import shutil
import statistics
import time

import ray
from grasplan import batch
items = batch.load("examples/batch/batch.toml")
for workers in (1, 2):
    t0 = time.perf_counter()
    ray.init(num_cpus=workers, include_dashboard=False, logging_level="warning")
    start = time.perf_counter() - t0
    times = []
    for r in range(6):
        shutil.rmtree("/tmp/raybench", ignore_errors=True)
        t0 = time.perf_counter()
        res = batch.run(items, "/tmp/raybench", workers=workers)
        times.append(time.perf_counter() - t0)
        assert res.planned == 21
    ray.shutdown()
    t = times[1:]  # the first run warms the workers (their import of grasplan)
    print(f"workers={workers}: ray.init {start:.2f} s; first run {times[0]*1e3:.0f} ms; next 5: "
          f"{statistics.mean(t)*1e3:.0f} ± {statistics.stdev(t)*1e3:.0f} ms = {21/statistics.mean(t):.1f} items/s")
