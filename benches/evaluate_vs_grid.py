"""``rs.evaluate`` on a grid's own designs against the grid that made them, in one process,
pair by pair (the machine is noisy: each round times both, the ratio is the round's):

    python benches/evaluate_vs_grid.py [N] [ROUNDS]    # default 1e6 designs, 3 rounds

The grid keeps every row in memory (``keep="all"``, no fatigue pass: the same columns
``rs.evaluate`` gives); ``rs.evaluate`` gets the designs' parameters only, shuffled so that
it must group them by type and put them back in the order given. Prints each round's wall
times and the ratio evaluate / grid (the issue's bar: at most 2).
"""

from __future__ import annotations

import sys
import time

import polars as pl

import rbla_sweep as rs


def main() -> None:
    n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 1_000_000
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    ratios = []
    for r in range(rounds):
        t0 = time.perf_counter()
        g = rs.grid(n, keep="all", fatigue=False)
        t_grid = time.perf_counter() - t0
        params = [c for c in g.designs.columns if c in rs.DEFAULT_SPACE]
        designs = g.designs.select(params).sample(fraction=1.0, shuffle=True, seed=r)
        t0 = time.perf_counter()
        out = rs.evaluate(designs)
        t_eval = time.perf_counter() - t0
        assert out.height == g.designs.height
        ratios.append(t_eval / t_grid)
        print(f"round {r + 1}: grid {g.designs.height:,} designs {t_grid:.2f} s, evaluate {t_eval:.2f} s, "
              f"ratio {ratios[-1]:.2f}")
    print(f"evaluate / grid: median {sorted(ratios)[len(ratios) // 2]:.2f} over {rounds} rounds "
          f"({pl.Series(ratios).min():.2f}-{pl.Series(ratios).max():.2f})")


if __name__ == "__main__":
    main()
