"""What a sweep keeps of the rows it has seen: the Pareto front of the feasible designs,
counts per check and per spring type, each type's best design. Tallies merge (the front of
a union is the front of the fronts), so chunks and shards are tallied apart."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import polars as pl

from .. import _core
from ..io.columns import is_saving
from ..space.dimensions import SPRING_TYPES

__all__ = ["Tally", "pareto_mask", "eligible", "nondominated"]


def eligible(values: np.ndarray, objectives: Sequence[tuple[str, str]]) -> np.ndarray:
    """Which rows of objective values (n, k) may make a front: every value finite, and every
    maximised saving (``mpg_gain_pct``, ``fuel_saved_pct``, ...) above 0: a design that does
    worse than no RBLA at all is dominated by not fitting one."""
    ok = np.isfinite(values).all(axis=1)
    for k, (col, sense) in enumerate(objectives):
        if sense == "max" and is_saving(col):
            ok &= values[:, k] > 0
    return ok


def nondominated(f: np.ndarray) -> np.ndarray:
    """Which rows of minimised objective values (n, k) no other row dominates; identical
    rows all stay (distinct designs). The core's O(n log n) sort for up to three objectives
    (``rbla_core::pareto::fronts``)."""
    if len(f) == 0:
        return np.zeros(0, dtype=bool)
    return _core.fronts(np.ascontiguousarray(f, dtype=np.float64), 1) == 0


def pareto_mask(df: pl.DataFrame, objectives: Sequence[tuple[str, str]]) -> np.ndarray:
    """Non-dominated rows of ``df`` among the :func:`eligible` ones."""
    if df.height == 0:
        return np.zeros(0, dtype=bool)
    pts = np.column_stack([df[c].to_numpy().astype(np.float64) for c, _ in objectives])
    ok = eligible(pts, objectives)
    mask = np.zeros(df.height, dtype=bool)
    if ok.any():
        mask[ok] = nondominated(np.where([sense == "max" for _, sense in objectives], -pts[ok], pts[ok]))
    return mask


class Tally:
    """What a sweep keeps of the rows it has seen: the feasible front, counts per check and
    per spring type, each type's best design. Two tallies merge (the front of a union is
    the front of the fronts), so shards can be tallied apart."""

    def __init__(self, objs: Sequence[tuple[str, str]]) -> None:
        self.objs = list(objs)
        self.front: pl.DataFrame | None = None
        self.designs = 0
        self.feasible = 0
        self.fail_counts = np.zeros(len(_core.CHECKS), dtype=np.int64)
        self.by_type = {t: {"designs": 0, "feasible": 0} for t in SPRING_TYPES}
        self.best_by_type: dict[str, dict[str, Any]] = {}

    def add(self, df: pl.DataFrame) -> None:
        """Counts a chunk's rows and merges its feasible ones into the front. Only what the
        tally keeps is copied whole: the front's newcomers and each type's best row."""
        self.designs += df.height
        self.fail_counts += _check_counts(df["violation_bits"].to_numpy())
        feasible = df["feasible"].to_numpy()
        self.feasible += int(np.count_nonzero(feasible))
        for t, d, f in df.group_by("spring_type").agg(pl.len(), pl.col("feasible").sum()).iter_rows():
            self.by_type[t]["designs"] += d
            self.by_type[t]["feasible"] += f
        # each type's best in the first objective: the rows at the type's extreme (NaN and
        # null never are), the first of them (rows come in design_id order), no sort
        first, sense = self.objs[0]
        extreme = (pl.col(first).max() if sense == "max" else pl.col(first).min()).over("spring_type")
        at = pl.int_range(pl.len(), dtype=pl.UInt32).alias("_row")
        best = (df.select(at, "spring_type", first).filter(feasible).filter(pl.col(first) == extreme)
                .unique("spring_type", keep="first", maintain_order=True))
        for row in df[best["_row"].to_numpy()].iter_rows(named=True):
            self._best(row)
        self._front(df, np.flatnonzero(feasible))

    def _best(self, row: dict[str, Any]) -> None:
        first, sense = self.objs[0]
        kept = self.best_by_type.get(row["spring_type"])
        if kept is None or _better(row[first], kept[first], sense) or (
                row[first] == kept[first] and row["design_id"] < kept["design_id"]):
            self.best_by_type[row["spring_type"]] = row

    def _front(self, rows: pl.DataFrame, candidates: np.ndarray | None = None) -> None:
        """Merges ``rows`` (those at positions ``candidates``, all if None) into the front:
        the non-dominated among the front and them, found on the objective columns alone."""
        objectives = [c for c, _ in self.objs]
        new = rows.select(objectives) if candidates is None else rows.select(objectives)[candidates]
        old = self.front.select(objectives) if self.front is not None else new.clear()
        stays = pareto_mask(pl.concat([old, new]), self.objs)
        at = np.flatnonzero(stays[old.height:])
        joined = rows[at if candidates is None else candidates[at]]
        self.front = (joined if self.front is None else pl.concat([self.front.filter(stays[:old.height]), joined])
                      ).sort("design_id")

    def merge(self, other: Tally) -> None:
        self.designs += other.designs
        self.feasible += other.feasible
        self.fail_counts += other.fail_counts
        for t, c in other.by_type.items():
            self.by_type[t]["designs"] += c["designs"]
            self.by_type[t]["feasible"] += c["feasible"]
        for row in other.best_by_type.values():
            self._best(row)
        if other.front is not None:
            self._front(other.front)


def _check_counts(bits: np.ndarray) -> np.ndarray:
    """Rows failing each check, from the rows' violation bits (one bit per check of
    ``_core.CHECKS``): the distinct values counted once, then spread to their bits."""
    counts = np.bincount(bits, minlength=1)
    codes = np.flatnonzero(counts)
    return counts[codes] @ ((codes[:, None] >> np.arange(len(_core.CHECKS))) & 1)


def _better(x: Any, y: Any, sense: str) -> bool:
    if x is None or (isinstance(x, float) and np.isnan(x)):
        return False
    if y is None or (isinstance(y, float) and np.isnan(y)):
        return True
    return bool(x > y) if sense == "max" else bool(x < y)
