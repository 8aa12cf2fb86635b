"""Non-dominated filtering on the project's own data: moocore vs paretoset vs pymoo.

    pip install paretoset pymoo    # for this comparison only; not project dependencies
    python benches/pareto_libraries.py [N]

Takes the feasible rows of an N-design sample (default 1e6) and of the whole sample, with
the default objectives, and times each library's non-dominated filter; checks that all
agree on the front (duplicates in objective space kept).
"""

from __future__ import annotations

import sys
import time

import numpy as np

import rbla_sweep as rs
from rbla_sweep.sweep.run import DEFAULT_OBJECTIVES


def timed(f, *a, **kw):
    t0 = time.perf_counter()
    out = f(*a, **kw)
    return time.perf_counter() - t0, out


def main() -> None:
    n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 1_000_000
    r = rs.sample(n, method="sobol", seed=0, model="thesis", vehicle="thesis-sedan")  # the figures of docs/benchmarks.md
    assert r.designs is not None
    sets = {
        "feasible rows": r.designs.filter(r.designs["feasible"]),
        "all rows": r.designs,
    }
    cols = [c for c, _ in DEFAULT_OBJECTIVES]
    maximise = [s == "max" for _, s in DEFAULT_OBJECTIVES]
    for name, df in sets.items():
        pts = np.column_stack([df[c].to_numpy() for c in cols])
        pts = pts[np.isfinite(pts).all(axis=1)]
        minimised = np.where(maximise, -pts, pts)
        print(f"{name}: {len(pts):,} points")
        import moocore

        t, m = timed(moocore.is_nondominated, pts, maximise=maximise, keep_weakly=True)
        print(f"  moocore.is_nondominated      {t:7.3f} s  front {m.sum():,}")
        try:
            import paretoset

            if name == "feasible rows":
                t, _ = timed(paretoset.paretoset, pts[:1000], sense=["max" if x else "min" for x in maximise])
                print(f"  paretoset first call (numba) {t:7.3f} s")
            t, p = timed(paretoset.paretoset, pts, sense=["max" if x else "min" for x in maximise], distinct=False)
            print(f"  paretoset (after compile)    {t:7.3f} s  front {p.sum():,}  same: {np.array_equal(p, m)}")
        except ImportError:
            print("  paretoset not installed")
        try:
            from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

            if len(pts) <= 200_000:
                t, front = timed(NonDominatedSorting().do, minimised, only_non_dominated_front=True)
                q = np.zeros(len(pts), bool)
                q[front] = True
                print(f"  pymoo NonDominatedSorting    {t:7.3f} s  front {q.sum():,}  same: {np.array_equal(q, m)}")
            else:
                print("  pymoo skipped above 200,000 points (minutes)")
        except ImportError:
            print("  pymoo not installed")


if __name__ == "__main__":
    main()
