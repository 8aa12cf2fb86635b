"""The start of a search from a finished sweep (``optimize --from DIR``): the designs of its
front that lie in the space searched, evaluated again under the search's own problem.

A start computed under other settings (another safety factor, stress model, vehicle or
cycle, or a user trace named like a built-in one) seeds the search with its designs, never
with its figures: every start row the refined front keeps is this run's own evaluation.
The start's other feasible designs (its rows in ``designs/``) seed
the populations only, filtered by the space alike."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import polars as pl

from .. import _core
from .._core import ArgumentError
from ..design.evaluation import evaluated
from ..io.files import check_complete, rows_files
from ..space.dimensions import NAMED, STRAIGHT_ROPE, Dimension

__all__ = ["start_front", "kept_feasible", "in_space"]

_MATERIALS = list(_core.materials())
# a value given exactly as a bound holds up to this relative rounding (as the core's bounds)
_TOLERANCE = 1e-12


def _numeric(df: pl.DataFrame, name: str, where: str) -> pl.Series:
    """A parameter column as floats: a number type, else a refusal naming it."""
    s = df[name]
    if not s.dtype.is_numeric():
        raise ArgumentError(f"start: {where} has column {name!r} of type {s.dtype}, not a number")
    return s.cast(pl.Float64)


def in_space(df: pl.DataFrame, spaces: dict[str, dict[str, Dimension]], where: str) -> pl.DataFrame:
    """The rows of ``df`` that are designs of the space: a spring type searched, one of its
    materials, every parameter among its levels or within its range."""
    for name in ("spring_type", "material"):
        if name not in df.columns:
            raise ArgumentError(f"start: {where} has no column {name!r}")
        if df[name].dtype not in (pl.String, pl.Categorical, pl.Enum):
            raise ArgumentError(f"start: {where} has column {name!r} of type {df[name].dtype}, not text")
    df = df.with_columns(pl.col("spring_type").cast(pl.String), pl.col("material").cast(pl.String))
    # a front from before a drum's rope had these parameters ran the thesis' straight steel one
    df = df.with_columns(pl.lit(x).alias(k) for k, x in STRAIGHT_ROPE.items() if k not in df.columns)
    unknown = sorted(set(df["material"].drop_nulls()) - set(_MATERIALS))
    if unknown:
        raise ArgumentError(f"start: {where} names unknown material {unknown[0]!r}; known: {', '.join(_MATERIALS)}")
    parts = []
    for t, space in spaces.items():
        rows = df.filter(pl.col("spring_type") == t)
        if rows.height == 0:
            continue
        keep = rows["material"].is_in(list(space["material"].levels())).to_numpy()
        for name, d in space.items():
            if name == "material":
                continue
            if name not in rows.columns:
                raise ArgumentError(f"start: {where} has no column {name!r} (a {t} spring's parameter)")
            if name in NAMED:
                keep &= rows[name].cast(pl.String).is_in(list(d.levels())).fill_null(False).to_numpy()
                continue
            x = _numeric(rows, name, where).fill_null(math.nan).to_numpy()
            if d.values is not None or d.count is not None:
                levels = np.array(d.levels(), dtype=float)
                keep &= np.isclose(x[:, None], levels[None, :], rtol=_TOLERANCE, atol=0.0).any(axis=1)
            else:
                keep &= (x >= d.lo * (1 - _TOLERANCE)) & (x <= d.hi * (1 + _TOLERANCE))
        parts.append(rows.filter(pl.Series(keep)))
    return pl.concat(parts) if parts else df.clear()


def start_front(path: Path, spaces: dict[str, dict[str, Dimension]], context: _core.SweepContext,
                cycles: list[str], model: str) -> tuple[pl.DataFrame, dict[str, int]]:
    """The front of the finished sweep in ``path``: its designs in the space, evaluated
    again under ``context`` (this run's vehicle, cycles and options), the feasible ones; and
    the counts (on its front, in the space, feasible here)."""
    file = path / "pareto.parquet"
    if file.exists():
        check_complete(path)
    try:
        front = pl.read_parquet(file)
    except (OSError, pl.exceptions.PolarsError, ValueError):
        raise ArgumentError(f"start: {str(path)!r} is not a sweep's output folder (no readable pareto.parquet)") from None
    where = repr(str(file))
    mine = in_space(front, spaces, where)
    if mine.height == 0:
        raise ArgumentError(f"start: no design on the front of {str(path)!r} lies in the space searched "
                            f"(spring types {', '.join(spaces)} and their ranges)")
    ids = mine["design_id"].cast(pl.Int64) if "design_id" in mine.columns else pl.Series([None] * mine.height, dtype=pl.Int64)
    again = evaluated(mine, context, f"start: {where}").with_columns(ids.alias("design_id"))
    feasible = again.filter(pl.col("feasible"))
    counts = {"on_its_front": front.height, "in_space": mine.height, "feasible": feasible.height}
    if feasible.height == 0:
        raise ArgumentError(f"start: none of the {mine.height} designs of {str(path)!r}'s front in the space "
                            "searched is feasible under this run's settings")
    return feasible, counts


def kept_feasible(path: Path, spaces: dict[str, dict[str, Dimension]]) -> pl.DataFrame | None:
    """The feasible designs the sweep kept (its rows in designs/) that lie in the space, the
    columns a start needs only; None if it kept none."""
    files = rows_files(path)
    if not files:
        return None
    columns = ["design_id", "spring_type", *sorted({p for sp in spaces.values() for p in sp})]
    try:
        scan = pl.scan_parquet([str(f) for f in files])
        have = scan.collect_schema().names()
        rows = scan.filter(pl.col("feasible") & pl.col("spring_type").is_in(list(spaces))).select(
            [c for c in columns if c in have]).collect()
        rows = in_space(rows, spaces, repr(str(files[0])))
    except (OSError, pl.exceptions.PolarsError, ArgumentError):
        return None
    return rows if rows.height else None
