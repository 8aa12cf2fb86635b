"""Makes the docs' pictures from real runs: docs/front.png (the Pareto front of
`rbla-sweep grid --n 2e5 --model thesis --vehicle thesis-sedan`, the thesis' own problem)
and docs/inspect.png (its best design by the thesis metric under 100 kg of RBLA); then, on
the default car, an `optimize --evals 1e5` run's best design over UDDS (docs/trace.png), the
saving around it (docs/sensitivity.png), the search's convergence (docs/convergence.png),
and the Camry's calibration to its test figures (docs/calibration.png).

    python docs/figures.py
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import polars as pl

import rbla_sweep as rs
from rbla_sweep.design.inspection import design_and_problem, sensitivity

HERE = Path(__file__).parent


def main() -> None:
    out = Path(tempfile.mkdtemp())
    r = rs.grid(2e5, model="thesis", vehicle="thesis-sedan", out=out)
    rs.pareto_figure(out).savefig(HERE / "front.png", dpi=100)
    light = r.pareto.filter(pl.col("rbla_mass_kg") < 100).sort("mpg_gain_pct", descending=True)
    x = rs.inspect(out, design_id=int(light["design_id"][0]))
    rs.inspect_figure(x).savefig(HERE / "inspect.png", dpi=80)
    print(f"wrote {HERE / 'front.png'} and {HERE / 'inspect.png'} (design {light['design_id'][0]})")
    search = Path(tempfile.mkdtemp()) / "o"
    o = rs.optimize(1e5, out=search)
    best = int(o.pareto.sort("fuel_saved_pct", descending=True)["design_id"][0])
    rs.trace_figure(rs.inspect(search, design_id=best)).savefig(HERE / "trace.png", dpi=80)
    params, p, _ = design_and_problem(search, best, None, {})
    rs.sensitivity_figure(sensitivity(params, p)).savefig(HERE / "sensitivity.png", dpi=80)
    rs.convergence_figure(search).savefig(HERE / "convergence.png", dpi=80)
    car = Path(tempfile.mkdtemp()) / "camry.toml"
    rs.calibrate("testcar:520", figures=True).write(car)
    rs.calibration_figure(car).savefig(HERE / "calibration.png", dpi=80)
    print(f"wrote trace.png, sensitivity.png, convergence.png (design {best}) and calibration.png")


if __name__ == "__main__":
    main()
