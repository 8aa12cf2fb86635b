"""A grid refined around its best designs: a coarse lattice of the sized space, then rounds
of small lattices (three levels per dimension: x / f, x, x f, with f shrinking from 2 by a
square root each round; the categorical ones held) around the best feasible designs so far.

It prints, round by round, the distinct designs laid so far (a design two lattices share
counted once), the share that pass every check and the best fuel saved: how far a refined
grid reaches on a problem, against the coarse grid and against ``rbla-sweep optimize``
(docs/optimize.md, "A grid refined around its best designs"). ``rbla-sweep grid`` itself
lays one lattice.

    python examples/refine_grid.py                 # coarse 2e5, 20 centres, 6 rounds
    python examples/refine_grid.py --vehicle city-bus --cycle manhattan
"""

from __future__ import annotations

import argparse

import polars as pl

import rbla_sweep as rs

CATEGORICAL = {"material", "rope_material"}
WHOLE = {"n_springs", "rope_parts", "ropes"}


def around(row: dict, space: dict[str, rs.Dimension], f: float) -> dict[str, rs.Dimension]:
    """The lattice around one design: x / f, x, x f in each dimension, within its type's
    space (the problem's: ``Problem.type_spaces``)."""
    dims = {"spring_type": rs.Dimension(values=(row["spring_type"],))}
    for p, dim in space.items():
        x = row[p]
        if p in CATEGORICAL or dim.values is not None:
            dims[p] = rs.Dimension(values=(x,))
            continue
        lo, hi = dim.lo, dim.hi
        vals = {min(hi, max(lo, v)) for v in (x / f, x, x * f)}
        dims[p] = rs.Dimension(values=tuple(sorted({int(round(v)) for v in vals} if p in WHOLE else vals)))
    return dims


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--coarse", type=float, default=2e5, help="designs of the coarse grid (default 2e5)")
    ap.add_argument("--centres", type=int, default=20, help="best designs refined around each round (default 20)")
    ap.add_argument("--rounds", type=int, default=6, help="rounds of refinement (default 6)")
    ap.add_argument("--vehicle", default=None, help="as rbla-sweep grid's (default the Altima)")
    ap.add_argument("--cycle", default=None, help="as rbla-sweep grid's (default the vehicle's duty cycles, else UDDS)")
    args = ap.parse_args()
    problem = rs.problem(**{k: x for k, x in (("vehicle", args.vehicle), ("cycle", args.cycle)) if x is not None})
    coarse = rs.grid(n=args.coarse, fatigue=False, problem=problem)
    spaces = problem.type_spaces()
    key = ["spring_type", *sorted({p for space in spaces.values() for p in space})]
    seen = coarse.designs
    print(f"coarse grid: {seen.height:,} designs, {seen['feasible'].mean():.1%} feasible, "
          f"best {seen.filter('feasible')['fuel_saved_pct'].max():.3f} % fuel saved")
    f = 2.0
    for k in range(args.rounds):
        best = seen.filter("feasible").sort("fuel_saved_pct", descending=True).head(args.centres)
        lattices = [rs.grid(n=1e9, params=around(row, spaces[row["spring_type"]], f), fatigue=False,
                            problem=problem).designs for row in best.iter_rows(named=True)]
        seen = pl.concat([seen, *lattices], how="diagonal_relaxed").unique(subset=key, keep="first", maintain_order=True)
        feasible = seen.filter("feasible")
        print(f"round {k + 1} (f {f:.3g}): {seen.height:,} distinct designs, {feasible.height / seen.height:.1%} "
              f"feasible, best {feasible['fuel_saved_pct'].max():.3f} % fuel saved")
        f **= 0.5


if __name__ == "__main__":
    main()
