"""How a search sees the design space: one spring type's sub-space as the unit cube
(continuous parameters scaled, log where the space is; levels, integers and the material
repaired when decoded), and a batch of sub-space points evaluated in the Rust core as
minimised objectives and constraints G ≤ 0 (each check's signed margin)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import polars as pl

from .. import _core
from ..space.dimensions import NAMED, Dimension, code, codes
from ..sweep.tally import eligible

__all__ = ["Subspace", "Evaluate", "minimise", "STEPPED"]

STEPPED = 16  # most values of a whole-number dimension a polish steps through
REACH = 2  # most steps a polish takes at once in such a dimension


class Subspace:
    """One sub-space: a spring type and its materials (one, or several as a categorical
    variable), its other parameters free in [0, 1] (or fixed where the space gives one
    level). A free dimension with levels (a list, a count, the materials) snaps to them."""

    def __init__(self, spring_type: str, materials: Sequence[str], space: dict[str, Dimension]) -> None:
        self.spring_type, self.materials = spring_type, tuple(materials)
        self.names = list(_core.spring_parameters(spring_type))
        self.free: list[tuple[int, Dimension]] = []
        self.levels: list[np.ndarray | None] = []  # per free dimension: its levels as the core's values
        self.fixed = np.zeros(len(self.names))
        for i, name in enumerate(self.names):
            d = space[name]
            if name == "material":
                levels: np.ndarray | None = np.array([code(name, m) for m in self.materials])
            elif name in NAMED:
                levels = np.array([code(name, x) for x in d.levels()])
            elif d.values is not None or d.count is not None or d.hi == d.lo:
                levels = np.asarray(d.levels(), dtype=np.float64)  # a zero-width range: one level
            else:
                levels = None
            if levels is not None and len(levels) == 1:
                self.fixed[i] = levels[0]
            else:
                self.free.append((i, d))
                self.levels.append(levels)
        self._index()

    @property
    def label(self) -> str:
        return f"{self.spring_type}/{'|'.join(self.materials)}"

    def continuous(self) -> list[int]:
        """The free dimensions without levels (a local method may move them smoothly)."""
        return [j for j, lv in enumerate(self.levels) if lv is None and not self.free[j][1].integer]

    def neighbours(self, u: np.ndarray) -> list[tuple[dict[str, int], np.ndarray]]:
        """The points up to :data:`REACH` steps from ``u`` in one or two whole-number
        dimensions of at most :data:`STEPPED` values (a design's reeving, its ropes: a few
        levels each, where a local method cannot move), nearest first: one step in one,
        then one in each of two (one rope fewer over one part more carries the same pull,
        and neither step alone may polish better), then two steps. As (the parameters' new
        values, the unit-cube point)."""
        dims = []
        for j, ((i, d), lv) in enumerate(zip(self.free, self.levels)):
            if lv is None and d.integer and d.hi - d.lo + 1 <= STEPPED:
                dims.append((j, i, d, int(self.decode(u[None, :])[0, i])))

        def unit(d: Dimension, v: int) -> float:
            x = (np.log(v / d.lo) / np.log(d.hi / d.lo)) if d.log else (v - d.lo) / (d.hi - d.lo)
            return float(np.clip(x, 0.0, 1.0))

        offsets = [o for o in range(-REACH, REACH + 1) if o]
        moves = [((a, o),) for a in range(len(dims)) for o in offsets]
        moves += [((a, o), (b, p)) for a in range(len(dims)) for b in range(a + 1, len(dims))
                  for o in offsets for p in offsets]
        moves.sort(key=lambda m: (max(abs(o) for _, o in m), sum(abs(o) for _, o in m)))  # stable: singles first
        out = []
        for move in moves:
            w, step = u.copy(), {}
            for a, o in move:
                j, i, d, now = dims[a]
                if not d.lo <= now + o <= d.hi:
                    break
                w[j], step[self.names[i]] = unit(d, now + o), now + o
            else:
                out.append((step, w))
        return out

    def decode(self, u: np.ndarray) -> np.ndarray:
        """Unit-cube points (n, free) to the core's rows (n, parameters)."""
        rows = np.tile(self.fixed, (len(u), 1))
        x = np.clip(u, 0.0, 1.0)
        j, i, lo, hi = self._linear
        rows[:, i] = lo + x[:, j] * (hi - lo)
        j, i, lo, hi = self._log
        rows[:, i] = lo * np.exp(x[:, j] * np.log(hi / lo))  # lo (hi / lo)^x; exp is vectorised, ** is not
        for k, at, levels in self._levelled:
            rows[:, at] = levels[np.minimum((x[:, k] * len(levels)).astype(int), len(levels) - 1)]
        rows[:, self._integers] = np.round(rows[:, self._integers])
        return rows

    def _index(self) -> None:
        """The free dimensions grouped as :meth:`decode` scales them, each group at once:
        (free index, parameter index, lo, hi) of the linear and the log-spaced ones, (free
        index, parameter index, levels) of those with levels, and the integer parameters."""
        def group(log: bool) -> tuple[np.ndarray, ...]:
            dims = [(j, i, d) for j, ((i, d), lv) in enumerate(zip(self.free, self.levels)) if lv is None and d.log == log]
            return (np.array([j for j, _, _ in dims], dtype=int), np.array([i for _, i, _ in dims], dtype=int),
                    np.array([d.lo for _, _, d in dims], dtype=float), np.array([d.hi for _, _, d in dims], dtype=float))

        self._linear, self._log = group(False), group(True)
        self._levelled = [(j, i, lv) for j, ((i, _), lv) in enumerate(zip(self.free, self.levels)) if lv is not None]
        self._integers = np.array([i for i, d in self.free if d.integer], dtype=int)

    def encode(self, df: pl.DataFrame) -> np.ndarray:
        """A table's designs of this sub-space as unit-cube points."""
        u = np.zeros((df.height, len(self.free)))
        for j, ((i, d), levels) in enumerate(zip(self.free, self.levels)):
            x = codes(self.names[i], df[self.names[i]])
            if levels is not None:
                u[:, j] = (np.abs(x[:, None] - levels[None, :]).argmin(axis=1) + 0.5) / len(levels)
            elif d.log:
                u[:, j] = np.log(x / d.lo) / np.log(d.hi / d.lo)
            else:
                u[:, j] = (x - d.lo) / (d.hi - d.lo)
        return np.clip(u, 0.0, 1.0)

    def rows_of(self, df: pl.DataFrame) -> pl.DataFrame:
        return df.filter(pl.col("spring_type") == self.spring_type, pl.col("material").is_in(list(self.materials)))


def minimise(values: np.ndarray, objs: Sequence[tuple[str, str]]) -> np.ndarray:
    """Objective columns (n, k) as pymoo minimises them; NaN (not computed) as +inf-like."""
    f = np.where([s == "max" for _, s in objs], -values, values)
    return np.where(np.isfinite(f), f, 1e30)


def constraints(margins: np.ndarray) -> np.ndarray:
    """The core's margins as G ≤ 0: a check that does not apply passes, a NaN fails."""
    g = np.nan_to_num(margins, nan=1e3, posinf=1e6, neginf=-1.0)
    return np.clip(g, -1e6, 1e6, out=g)


class Evaluate:
    """One batch of designs of several sub-spaces through the core: objectives, margins."""

    def __init__(self, context: _core.SweepContext, objs: list[tuple[str, str]]) -> None:
        self.context, self.objs = context, objs
        self.feasible = 0  # feasible designs evaluated so far

    def __call__(self, batches: list[tuple[Subspace, np.ndarray]]) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
        by_type: dict[str, list[np.ndarray]] = {}
        for sub, rows in batches:
            by_type.setdefault(sub.spring_type, []).append(rows)
        parts = [(t, np.ascontiguousarray(np.vstack(r))) for t, r in by_type.items()]
        # the objectives, checks and margins only (the front's rows are evaluated whole later)
        raw = _core.search_batch(parts, self.context, [c for c, _ in self.objs])
        values = raw["values"]
        feasible = raw["violations"] == 0
        self.feasible += int(feasible.sum())
        feasible &= eligible(values, self.objs)  # what may make a front
        f, g = minimise(values, self.objs), constraints(raw["margins"])
        # back to the batches, in the order the parts were given
        start = {t: 0 for t in by_type}
        offsets = {}
        at = 0
        for t, r in by_type.items():
            offsets[t] = at
            at += sum(len(x) for x in r)
        out = []
        for sub, rows in batches:
            i = offsets[sub.spring_type] + start[sub.spring_type]
            start[sub.spring_type] += len(rows)
            out.append((f[i:i + len(rows)], g[i:i + len(rows)], feasible[i:i + len(rows)]))
        return out
