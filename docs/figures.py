"""Makes the README's pictures from a real run: docs/front.png (the Pareto front of
`rbla-sweep grid --n 2e5 --model thesis --vehicle thesis-sedan`, the thesis' own problem)
and docs/inspect.png (its best design by the thesis metric under 100 kg of RBLA).

    python docs/figures.py
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import polars as pl

import rbla_sweep as rs

HERE = Path(__file__).parent


def main() -> None:
    out = Path(tempfile.mkdtemp())
    r = rs.grid(2e5, model="thesis", vehicle="thesis-sedan", out=out)
    rs.pareto_figure(out).savefig(HERE / "front.png", dpi=100)
    light = r.pareto.filter(pl.col("rbla_mass_kg") < 100).sort("mpg_gain_pct", descending=True)
    x = rs.inspect(out, design_id=int(light["design_id"][0]))
    rs.inspect_figure(x).savefig(HERE / "inspect.png", dpi=80)
    print(f"wrote {HERE / 'front.png'} and {HERE / 'inspect.png'} (design {light['design_id'][0]})")


if __name__ == "__main__":
    main()
