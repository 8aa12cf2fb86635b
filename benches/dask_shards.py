"""Dask shard overhead and worker scaling on this machine.

    python benches/dask_shards.py [N]      # designs per run, default 2e6

Runs the same grid in-process and on a LocalCluster (one thread per worker) at several
shard sizes, and with 1 and 2 workers; prints wall times, the overhead per shard (against
the largest shard size, same cluster) and the shard size where that overhead falls under
5% of a shard's own time. Each figure is the best of two runs (the machine is noisy).
"""

from __future__ import annotations

import shutil
import sys
import tempfile
import time
from pathlib import Path

import rbla_sweep as rs
from rbla_sweep.sweep.cluster import local_cluster


def best_of(f, k: int = 2) -> float:
    times = []
    for _ in range(k):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 2_000_000
    tmp = Path(tempfile.mkdtemp())
    try:
        t_in = best_of(lambda: rs.grid(n, out=tmp / "in", fatigue=False))
        print(f"in-process (2 Rayon threads): {t_in:.2f} s")
        for workers in (1, 2):
            client = local_cluster(workers)
            try:
                times = {}
                for shard in (1 << 14, 1 << 16, 1 << 18, 1 << 20):
                    times[shard] = best_of(lambda: rs.grid(n, out=tmp / f"w{workers}", client=client,
                                                           shard_size=shard, fatigue=False))
                big = max(times)
                designs = rs.sweep.run.plan(n)
                total = sum(__import__("math").prod(len(v) for v in lv.values()) for lv in designs.values())
                per_design = times[big] / total
                for shard, t in times.items():
                    tasks = -(-total // shard)
                    over = max(0.0, (t - times[big]) / tasks) if shard != big else 0.0
                    share = over / (shard * per_design * workers) if shard != big else 0.0
                    print(f"{workers} worker(s), shard {shard:>8,}: {t:6.2f} s, {tasks:4d} tasks, "
                          f"overhead {over * 1e3:6.1f} ms/shard ({100 * share:4.1f}% of a shard)")
            finally:
                cluster = client.cluster
                client.close()
                cluster.close()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
