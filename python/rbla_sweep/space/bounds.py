"""Whether a run's best designs sit on the edges of the space it searched: the optimum may
then lie beyond the space, and the answer is the corner of a box rather than an optimum.

For the best design of each objective: every swept parameter of its spring type at the
edge of its range (on a grid, the first or last level of a dimension with three or more
levels, while a two-level dimension is too coarse to tell unless it holds every whole
number of its range; in a sample or a search, within
1 % of the range, measured in log where the dimension is log-spaced; a cord count or
diameter that the other of the pair can stand in for is not on a bound: SECTION_PAIRS),
and every check that binds (margin within 1 % of its limit, ≤ 0 passing: a limit of the design or of the
vehicle, not of the space)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import polars as pl

from .. import _core
from .dimensions import NAMED, Dimension

__all__ = ["Edge", "edges_of_levels", "edges_of_spaces", "bounds_report", "best_designs", "NEAR"]

# within this share of a range (or of a check's limit) a value is on it
NEAR = 0.01


@dataclass(frozen=True)
class Edge:
    """The extent of one swept dimension: its range, whether it is log-spaced, and its
    level count on a grid (None: sampled or searched, continuous)."""

    lo: float
    hi: float
    log: bool = False
    integer: bool = False
    levels: int | None = None
    limits: tuple[str | None, str | None] = (None, None)  # Dimension.limits

    @property
    def too_coarse(self) -> bool:
        """A grid dimension of two levels that leaves values between them untried: its best
        level says nothing about where the optimum lies (an integer range of two values,
        ``n_springs=1:2``, is whole, and its edges are real bounds)."""
        whole = self.integer and self.levels == int(self.hi) - int(self.lo) + 1
        return self.levels == 2 and not whole

    def side(self, x: float) -> str | None:
        """"lower" or "upper" when ``x`` is on that edge, else None."""
        if not (self.hi > self.lo) or not math.isfinite(x):
            return None
        if self.integer and x <= 1:  # a count's own floor (one spring, one part), not the space's
            return "upper" if x >= self.hi else None
        if self.levels is not None:  # a grid's level is exactly one of its levels
            return "lower" if x <= self.lo else "upper" if x >= self.hi else None
        if self.log and self.lo > 0 and x > 0:
            u = math.log(x / self.lo) / math.log(self.hi / self.lo)
        else:
            u = (x - self.lo) / (self.hi - self.lo)
        return "lower" if u <= NEAR else "upper" if u >= 1 - NEAR else None

    def widened(self, side: str) -> tuple[float, float]:
        """A range twice as wide on ``side`` (in log where log-spaced): what to try next."""
        if self.integer:  # whole numbers, and at least one
            return (self.lo, math.ceil(self.hi * 2)) if side == "upper" else (max(1, math.floor(self.lo / 2)), self.hi)
        if self.log:
            return (self.lo, self.hi * 2) if side == "upper" else (self.lo / 2, self.hi)
        span = self.hi - self.lo
        return (self.lo, self.hi + span) if side == "upper" else (max(self.lo - span, self.lo / 2), self.hi)


# Pairs of parameters a store depends on only through one product: rubber cords through
# their section n d², a stack of spiral springs through its width n b (force, mass and
# inertia all go as it: docs/springs.md). One of a pair on an edge, while the other is swept
# and not on the same edge, is the same design as one inside the range with the other moved:
# not a bound.
SECTION_PAIRS: dict[str, tuple[str, str]] = {"elastomer": ("n_springs", "cord_d_m"),
                                             "spiral": ("n_springs", "strip_width_m")}


def _traded(spring_type: str, name: str, side: str, row: Mapping[str, Any], edges: Mapping[str, Edge]) -> bool:
    """Whether ``name`` on its ``side`` edge can be traded for its pair's other parameter
    (:data:`SECTION_PAIRS`): that one swept and not on the same side."""
    pair = SECTION_PAIRS.get(spring_type, ())
    if name not in pair:
        return False
    other = pair[1 - pair.index(name)]
    edge, x = edges.get(other), row.get(other)
    return edge is not None and x is not None and edge.side(float(x)) != side


def _numeric(name: str) -> bool:
    return name not in NAMED


def edges_of_levels(levels: Mapping[str, Mapping[str, Sequence[Any]]],
                    spaces: Mapping[str, Mapping[str, Dimension]]) -> dict[str, dict[str, Edge]]:
    """A grid's edges per spring type: each numeric dimension of more than one level."""
    out: dict[str, dict[str, Edge]] = {}
    for t, lv in levels.items():
        out[t] = {}
        for name, values in lv.items():
            if _numeric(name) and len(values) > 1:
                d = spaces[t][name]
                out[t][name] = Edge(float(min(values)), float(max(values)), d.log, d.integer, len(values), d.limits)
    return out


def edges_of_spaces(spaces: Mapping[str, Mapping[str, Dimension]]) -> dict[str, dict[str, Edge]]:
    """A sample's or a search's edges per spring type: each numeric range (explicit level
    lists and level counts are sampled among their levels, like a grid's)."""
    out: dict[str, dict[str, Edge]] = {}
    for t, space in spaces.items():
        out[t] = {}
        for name, d in space.items():
            if not _numeric(name):
                continue
            if d.values is not None or d.count is not None:
                values = [float(v) for v in d.levels()]
                if len(values) > 1:
                    out[t][name] = Edge(min(values), max(values), d.log, d.integer, len(values), d.limits)
            elif d.hi > d.lo:
                out[t][name] = Edge(float(d.lo), float(d.hi), d.log, d.integer, limits=d.limits)
    return out


def _best_row(front: pl.DataFrame, col: str, sense: str) -> dict[str, Any] | None:
    rows = front.filter(pl.col(col).is_not_null() & pl.col(col).is_not_nan()) if col in front.columns else front.clear()
    if rows.height == 0:
        return None
    return rows.sort(col, descending=sense == "max").row(0, named=True)


def best_designs(front: pl.DataFrame, objectives: Sequence[tuple[str, str]]) -> dict[str, dict[str, Any] | None]:
    """A run summary's ``best``, the same for every run kind: for each objective (keyed
    ``"name (sense)"``, as :func:`bounds_report`), the front's best design in it, with its
    design_id, spring type, the headline columns and its value in every objective; None
    on an empty front."""
    keys = ("design_id", "spring_type", "mpg_gain_pct", "rbla_mass_kg", "spring_length_m", *(c for c, _ in objectives))
    out: dict[str, dict[str, Any] | None] = {}
    for col, sense in objectives:
        row = _best_row(front, col, sense)
        out[f"{col} ({sense})"] = None if row is None else {k: row[k] for k in dict.fromkeys(keys) if k in row}
    return out


def _binding_checks(row: dict[str, Any], context: _core.SweepContext | None) -> list[dict[str, Any]]:
    """The checks of the design ``row`` whose margin is within :data:`NEAR` of its limit."""
    if context is None:
        return []
    t = row["spring_type"]
    params = {k: row[k] for k in _core.spring_parameters(t)}
    checks = _core.Design(t, params, context).figures()["checks"]
    return [{"check": name, "value": value, "limit": limit, "margin": margin}
            for name, (value, limit, margin) in checks.items() if -NEAR <= margin <= 0]


def _fmt(x: float) -> str:
    return f"{x:g}" if abs(x) >= 1e-3 else f"{x:.3g}"


def bounds_report(front: pl.DataFrame, objectives: Sequence[tuple[str, str]], edges: Mapping[str, Mapping[str, Edge]],
                  context: _core.SweepContext | None = None) -> dict[str, Any]:
    """For the best design of each objective on ``front``: the swept parameters on an edge
    of their range (``at_bounds``), the grid dimensions too coarse to tell (``too_coarse``:
    two levels), those on an edge that is a limit of the vehicle's own
    (``at_vehicle_limits``, each with the vehicle field that sets it: the design is stopped
    by the vehicle, not by the space), the checks that bind (``binding_checks``, from
    ``context``), and a ``message`` (None when no parameter is on an edge of the space).

    Examples
    --------
    >>> import polars as pl
    >>> from rbla_sweep.space.bounds import Edge, bounds_report
    >>> front = pl.DataFrame({"design_id": [0], "spring_type": ["elastomer"], "n_springs": [8], "gain": [0.1]})
    >>> r = bounds_report(front, [("gain", "max")], {"elastomer": {"n_springs": Edge(1, 8, integer=True, levels=4)}})
    >>> r["gain (max)"]["message"]
    'the best gain design is at the upper bound of n_springs (8): the optimum may lie beyond; widen with --param n_springs=1:16'
    """
    report: dict[str, Any] = {}
    for col, sense in objectives:
        row = _best_row(front, col, sense)
        if row is None:
            report[f"{col} ({sense})"] = None
            continue
        t = row["spring_type"]
        on: list[dict[str, Any]] = []
        coarse: list[dict[str, Any]] = []
        own: list[dict[str, Any]] = []
        for name, edge in edges.get(t, {}).items():
            x = row.get(name)
            if x is None:
                continue
            side = edge.side(float(x))
            if side is None:
                continue
            entry = {"parameter": name, "side": side, "value": float(x), "lo": edge.lo, "hi": edge.hi,
                     "levels": edge.levels}
            limit = edge.limits[side == "upper"]
            if limit is not None:  # the vehicle's own limit: the design is stopped by the vehicle
                own.append({**entry, "limit": limit})
            elif not _traded(t, name, side, row, edges.get(t, {})):
                (coarse if edge.too_coarse else on).append(entry)
        message = None
        if on:
            parts = []
            for side in ("upper", "lower"):
                named = [f"{e['parameter']} ({_fmt(e['value'])})" for e in on if e["side"] == side]
                if named:
                    parts.append(f"the {side} bound of {' and '.join(named)}")
            first = on[0]
            lo, hi = edges[t][first["parameter"]].widened(first["side"])
            message = (f"the best {col} design is at {' and '.join(parts)}: the optimum may lie beyond; "
                       f"widen with --param {first['parameter']}={_fmt(lo)}:{_fmt(hi)}")
        report[f"{col} ({sense})"] = {
            "design_id": row["design_id"], "spring_type": t, "at_bounds": on, "too_coarse": coarse,
            "at_vehicle_limits": own, "binding_checks": _binding_checks(row, context), "message": message,
        }
    return report


def warnings(report: Mapping[str, Any]) -> list[str]:
    """The messages of a :func:`bounds_report`, one per objective whose best design is on
    a bound."""
    return [r["message"] for r in report.values() if r and r["message"]]
