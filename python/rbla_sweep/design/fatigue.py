"""Fatigue of the designs on a sweep's front (the second pass): damage per run of the
cycle and life in km and years, from rainflow counting, Goodman and Miner in the core
(rust/core/src/fatigue.rs)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import polars as pl

from .. import _core
from .._core import ArgumentError
from ..io.columns import COLUMN_TABLE
from ..space.dimensions import codes

if TYPE_CHECKING:
    from ..problem.problem import Problem

__all__ = ["ANNUAL_KM", "FATIGUE_COLUMNS", "check_annual_km", "fatigue_columns", "life"]

# A stated annual mileage for fatigue life in years: 20,000 km, near the US average of
# about 13,500 miles (FHWA); change it with `annual_km`.
ANNUAL_KM = 20_000.0
# the columns the second pass adds to a front (documented in the core's column table)
FATIGUE_COLUMNS = tuple(c["name"] for c in COLUMN_TABLE if c["kind"] == "fatigue")


def life(damage: float, distance_m: float, annual_km: float) -> dict[str, float]:
    """Life at ``damage`` per run of a cycle ``distance_m`` long: runs, km and years."""
    runs = math.inf if damage <= 0 else 1.0 / damage
    km = runs * distance_m / 1e3
    return {"damage_per_run": damage, "life_runs": runs, "life_km": km, "life_years": km / annual_km}


def check_annual_km(annual_km: float) -> float:
    if isinstance(annual_km, bool) or not isinstance(annual_km, (int, float)) or not (annual_km > 0 and math.isfinite(annual_km)):
        raise ArgumentError(f"annual_km: must be a number > 0 (got {annual_km!r})")
    return float(annual_km)


def fatigue_columns(front: pl.DataFrame, problem: Problem, *, annual_km: float = ANNUAL_KM) -> pl.DataFrame:
    """The second pass of a sweep: fatigue damage per run and life in km and years of each
    row of ``front`` (columns fatigue_damage_per_run, fatigue_life_km, fatigue_life_years)
    over the ``problem``'s first cycle."""
    annual = check_annual_km(annual_km)
    if front.height == 0:
        return front.with_columns(pl.lit(None, pl.Float64).alias(c) for c in FATIGUE_COLUMNS)
    types = np.array([_core.SPRING_TYPES.index(t) for t in front["spring_type"]], dtype=np.uint8)
    cols = [codes(name, front[name]) for name in _core.PARAMETERS]
    cycle = problem.cycles[0]
    # the core's fatigue runs over its context's first cycle: the run's own context serves
    out = _core.fatigue_batch(types, np.ascontiguousarray(np.column_stack(cols)), problem.context)
    damage = out["damage_per_run"]
    with np.errstate(divide="ignore"):
        km = np.where(damage > 0, 1.0 / damage, np.inf) * cycle.distance_m / 1e3
    return front.with_columns(
        pl.Series("fatigue_damage_per_run", damage),
        pl.Series("fatigue_life_km", km),
        pl.Series("fatigue_life_years", km / annual),
    )
