"""The design space of a sweep: dimensions, their default ranges, and how many levels
each gets so that a full-factorial grid has about N designs."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _core
from ._core import ArgumentError

__all__ = ["Dimension", "DEFAULT_SPACE", "SPRING_TYPES", "parse_param", "build_grid"]

SPRING_TYPES = ("extension",)


@dataclass(frozen=True)
class Dimension:
    """A swept quantity: a range (lo, hi) with a spacing, a fixed level count, or a list."""

    lo: float = 0.0
    hi: float = 0.0
    log: bool = False
    integer: bool = False
    count: int | None = None  # None: the engine chooses
    values: tuple[Any, ...] | None = None  # explicit levels (categorical or fixed)
    weight: float = 1.0  # share of the level budget when the engine chooses

    def levels(self, count: int | None = None) -> list[Any]:
        if self.values is not None:
            return list(self.values)
        n = count if count is not None else (self.count or 1)
        if n == 1:  # the middle of the range
            pts = np.array([math.sqrt(self.lo * self.hi) if self.log else 0.5 * (self.lo + self.hi)])
        elif self.log:
            pts = np.geomspace(self.lo, self.hi, n)
        else:
            pts = np.linspace(self.lo, self.hi, n)
        if self.integer:
            return sorted({int(round(p)) for p in pts})
        return [float(p) for p in pts]

    @property
    def max_count(self) -> int:
        if self.values is not None:
            return len(self.values)
        if self.count is not None:
            return self.count
        if self.integer:
            return int(self.hi) - int(self.lo) + 1
        return 10**9


# Defaults cover the thesis bounds of MODEL.md section 9 (SI).
DEFAULT_SPACE: dict[str, Dimension] = {
    "spring_type": Dimension(values=SPRING_TYPES),
    "material": Dimension(values=tuple(_core.materials())),
    "n_springs": Dimension(1, 8, integer=True, weight=0.6),
    "wire_d_m": Dimension(0.0008, 0.0203, log=True),
    "spring_index": Dimension(4.0, 12.0),
    "active_coils": Dimension(10.0, 400.0, log=True),
    "drum_radius_m": Dimension(0.0254, 0.1524, log=True),
    "axle_gear_rb_m": Dimension(0.0508, 0.1524, weight=0.4),
    "axle_gear_la_m": Dimension(0.0508, 0.1524, weight=0.4),
    "ratio_rb": Dimension(0.1, 10.0, log=True, weight=1.3),
    "ratio_la": Dimension(0.1, 10.0, log=True, weight=1.3),
}


def parse_param(text: str, space: dict[str, Dimension]) -> tuple[str, Dimension]:
    """``name=lo:hi:n``, ``name=lo:hi``, ``name=value`` or ``name=a,b,c``."""
    if "=" not in text:
        raise ArgumentError(f"--param {text!r}: expected NAME=LO:HI[:N], NAME=VALUE or NAME=A,B,C")
    name, _, spec = (s.strip() for s in text.partition("="))
    if name not in space:
        raise ArgumentError(f"--param {name}: unknown parameter; known: {', '.join(space)}")
    base = space[name]
    if base.values is not None and name in ("spring_type", "material"):
        allowed = DEFAULT_SPACE[name].values or ()
        chosen = tuple(v.strip() for v in spec.split(","))
        bad = [v for v in chosen if v not in allowed]
        if bad or not spec:
            what = "spring type" if name == "spring_type" else "material"
            raise ArgumentError(f"--param {name}: unknown {what} {', '.join(bad) or repr(spec)}; known: {', '.join(allowed)}")
        return name, Dimension(values=chosen)
    try:
        parts = [float(x) for x in spec.split(":")] if ":" in spec else None
        values = tuple(float(v) for v in spec.split(",")) if parts is None else ()
    except ValueError:
        raise ArgumentError(f"--param {name}: cannot parse {spec!r}; expected LO:HI[:N], VALUE or A,B,C") from None
    if parts is not None:
        if len(parts) not in (2, 3) or (len(parts) == 3 and parts[2] != int(parts[2])):
            raise ArgumentError(f"--param {name}: cannot parse {spec!r}; expected LO:HI[:N]")
        lo, hi = parts[0], parts[1]
        count = int(parts[2]) if len(parts) == 3 else None
        if count is not None and count < 1:
            raise ArgumentError(f"--param {name}: level count must be >= 1 (got {count})")
        if not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
            raise ArgumentError(f"--param {name}: range {lo:g}:{hi:g} is empty or reversed")
        if lo <= 0:
            raise ArgumentError(f"--param {name}: values must be > 0 (got {lo:g})")
        return name, Dimension(lo, hi, log=base.log, integer=base.integer, count=count, weight=base.weight)
    bad = [v for v in values if not (math.isfinite(v) and v > 0) or (base.integer and v != int(v))]
    if bad:
        raise ArgumentError(f"--param {name}: value {bad[0]} outside the dimension's domain")
    return name, Dimension(values=tuple(int(v) if base.integer else v for v in values))


def allocate(space: dict[str, Dimension], n: int) -> dict[str, int]:
    """Level counts per dimension whose product is as close to ``n`` as the grid allows."""
    fixed = {k: len(d.levels()) for k, d in space.items() if d.values is not None or d.count is not None}
    free = [k for k in space if k not in fixed]
    budget = n / math.prod(fixed.values())
    if not free or budget <= 1:
        return {**fixed, **{k: 1 for k in free}}
    weights = np.array([space[k].weight for k in free])
    # real-valued counts with Π c_i = budget and log c_i ∝ weight
    logs = math.log(budget) * weights / weights.sum()
    ideal = np.exp(logs)
    best: tuple[float, dict[str, int]] | None = None
    options = [sorted({max(1, min(space[k].max_count, v)) for v in (math.floor(c), math.ceil(c))}) for k, c in zip(free, ideal)]
    for combo in itertools.product(*options):
        prod = math.prod(combo)
        err = abs(math.log(prod / budget))
        if best is None or err < best[0]:
            best = (err, dict(zip(free, combo)))
    assert best is not None
    counts = best[1]
    # integer dimensions that hit their cap hand the rest of the budget to the others
    for _ in range(40):
        prod = math.prod(counts.values())
        if prod >= 0.95 * budget:
            break
        k = min((k for k in free if counts[k] < space[k].max_count), key=lambda k: counts[k] / space[k].weight, default=None)
        if k is None:
            break
        counts[k] += 1
    return {**fixed, **counts}


def build_grid(n: int, space: dict[str, Dimension]) -> dict[str, list[Any]]:
    """The levels of every dimension for a grid of about ``n`` designs."""
    counts = allocate(space, n)
    return {k: d.levels(counts[k]) for k, d in space.items()}


def core_levels(levels: dict[str, list[Any]]) -> list[list[float]]:
    """Levels in the Rust grid's dimension order, materials as indices."""
    materials = _core.materials()
    out = []
    for name in _core.DIMENSIONS:
        lv = levels[name]
        out.append([float(materials.index(m)) for m in lv] if name == "material" else [float(x) for x in lv])
    return out


def core_ranges(space: dict[str, Dimension]) -> list[tuple[Any, ...]]:
    """Sample ranges in the Rust dimension order: ("range", lo, hi, log),
    ("integer", lo, hi) or ("choice", values); materials as indices."""
    materials = _core.materials()
    out: list[tuple[Any, ...]] = []
    for name in _core.DIMENSIONS:
        d = space[name]
        if d.values is not None or d.count is not None:
            lv = d.levels()
            out.append(("choice", [float(materials.index(x)) if name == "material" else float(x) for x in lv]))
        elif d.integer:
            out.append(("integer", float(d.lo), float(d.hi)))
        else:
            out.append(("range", float(d.lo), float(d.hi), d.log))
    return out
