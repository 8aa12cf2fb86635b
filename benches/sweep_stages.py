"""Where a sweep's time goes (profile first): `grid --n N` rebuilt stage by stage
with the sweep's own pieces, each stage timed, printed as shares of the wall time, for the
thesis model and the physical model (midsize-sedan, udds,hwfet).

    python benches/sweep_stages.py [N]        # default 1e6; writes to a temporary folder

Stages: rust (the core's DesignSpace.chunk: design evaluation, kernel, objectives, columns),
table (the chunk as the output table), tally (feasible rows, front merge, counts), write
(Parquet, synchronous here; a real run overlaps it with the next chunk). Each model twice:
keeping every row (`--keep all`), and keeping only the front (`--keep pareto`: the core
fills the tally's columns only and runs the cycles for the feasible designs only, and
"write" is then the front's designs evaluated again whole, as `rs.grid(keep="pareto")`
does). The stages run one after the other here; a real run evaluates the next chunk while
it tallies and writes this one, so its wall time is less than their sum.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import rbla_sweep as rs
from rbla_sweep import _core
from rbla_sweep.sweep.chunks import _whole_front, tally_columns
from rbla_sweep.io.columns import empty, frame, required_columns
from rbla_sweep.problem.cycles import resolve_cycles
from rbla_sweep.io.files import write_parquet
from rbla_sweep.space.dimensions import core_levels
from rbla_sweep.sweep.run import CHUNK, Evaluator, plan, resolve_objectives
from rbla_sweep.sweep.tally import Tally
from rbla_sweep.problem.vehicles import resolve_vehicle
from rbla_sweep.sweep.writer import part_name


def stages(n: int, model: str, vehicle: str, cycle: str, folder: Path, keep: str) -> None:
    cycles = resolve_cycles(cycle)
    names = [c.name for c in cycles]
    veh = resolve_vehicle(vehicle)
    parts = core_levels(plan(n))
    evaluate = Evaluator("grid", parts)
    total = sum(evaluate.space.sizes)
    t = {"context": 0.0, "rust": 0.0, "table": 0.0, "tally": 0.0, "write": 0.0}
    t0 = time.perf_counter()
    context = _core.SweepContext(veh, [c.arrays() for c in cycles], model=model)
    t["context"] = time.perf_counter() - t0
    objs = resolve_objectives(None, empty(names, model), model)
    tally, required = Tally(objs), required_columns(names, model)
    narrow = sorted(tally_columns(objs)) if keep == "pareto" else None
    for start in range(0, total, CHUNK):
        end = min(total, start + CHUNK)
        a = time.perf_counter()
        raw = evaluate(start, end, context, columns=narrow, feasible_only=keep != "all")
        b = time.perf_counter()
        df = frame(raw)
        c = time.perf_counter()
        tally.add(df)
        d = time.perf_counter()
        if narrow is None:  # the part a run writes (writer.Parts, here in this thread)
            write_parquet(folder / part_name(start), df, {}, required)
        e = time.perf_counter()
        t["rust"] += b - a
        t["table"] += c - b
        t["tally"] += d - c
        t["write"] += e - d
    if narrow is not None:  # the final front's designs evaluated again whole
        e = time.perf_counter()
        _whole_front(tally.front, lambda ids: frame(evaluate(0, 0, context, ids=ids)), CHUNK)
        t["write"] += time.perf_counter() - e
    wall = time.perf_counter() - t0
    shares = ", ".join(f"{k} {v:.2f} s ({100 * v / wall:.0f}%)" for k, v in t.items())
    print(f"{model:8s} {keep:6s} {total:,} designs in {wall:.2f} s ({total / wall / 1e6:.2f} M/s; the core alone "
          f"{total / t['rust'] / 1e6:.2f} M/s): {shares}")


def main() -> None:
    n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 1_000_000
    with tempfile.TemporaryDirectory() as d:
        for keep in ("all", "pareto"):
            stages(n, "thesis", "thesis-sedan", "udds", Path(d), keep)
            stages(n, "physical", "midsize-sedan", "udds,hwfet", Path(d), keep)


if __name__ == "__main__":
    rs.grid(2000, fatigue=False)  # warm up (imports, first allocation)
    main()
