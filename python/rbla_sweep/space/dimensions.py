"""The design space of a sweep: one space per spring type (its parameters, their default
ranges), and how many levels each dimension gets so that a full-factorial grid over all
types has about N designs."""

from __future__ import annotations

import itertools
import math
import re
from dataclasses import dataclass
from typing import Any

import numpy as np
import polars as pl

from .. import _core
from .._core import ArgumentError

__all__ = ["Dimension", "DEFAULT_SPACE", "TYPE_SPACES", "SPRING_TYPES", "parse_param", "resolve_spaces", "check_levels", "build_grid"]

SPRING_TYPES: tuple[str, ...] = tuple(_core.SPRING_TYPES)


@dataclass(frozen=True)
class Dimension:
    """A swept quantity: a range (lo, hi) with a spacing, a fixed level count, or a list."""

    lo: float = 0.0
    hi: float = 0.0
    log: bool = False
    integer: bool = False
    count: int | None = None  # None: the engine chooses
    values: tuple[Any, ...] | None = None  # explicit levels (categorical or fixed)
    weight: float = 1.0  # share of the level budget when the engine chooses (0: one level)
    # the vehicle's own limit each end of the range is, if any (a space sized to the
    # vehicle: rbla_sweep.problem.sizing), e.g. ("min_axle_gear_m", None): a best design there is
    # stopped by the vehicle, not by the space
    limits: tuple[str | None, str | None] = (None, None)

    def levels(self, count: int | None = None) -> list[Any]:
        if self.values is not None:
            return list(self.values)
        n = count if count is not None else (self.count or 1)
        if n == 1:  # the middle of the range
            pts = np.array([math.sqrt(self.lo) * math.sqrt(self.hi) if self.log else 0.5 * (self.lo + self.hi)])  # no underflow
        elif self.log:
            pts = np.geomspace(self.lo, self.hi, n)
        else:
            pts = np.linspace(self.lo, self.hi, n)
        if self.integer:
            return sorted({int(round(p)) for p in pts})
        return list(dict.fromkeys(float(p) for p in pts))  # each once: lo == hi gives one level

    @property
    def max_count(self) -> int:
        if self.values is not None:
            return len(self.values)
        if self.count is not None:
            return self.count
        if self.integer:
            return int(self.hi) - int(self.lo) + 1
        return 10**9


_MATERIALS = {m["name"]: m["kind"] for m in _core.material_table()}
# the materials only a space sized to the vehicle offers (rbla_sweep.problem.sizing): bar for
# hot-coiled springs, thicker than any wire the thesis' space reaches
SIZED_ONLY = ("hot_coiled_51crv4",)
WIRES = tuple(n for n, kind in _MATERIALS.items() if kind == "wire" and n not in SIZED_ONLY)
ELASTOMERS = tuple(n for n, kind in _MATERIALS.items() if kind == "elastomer")


# a drum's rope (rust/core/src/load_path.rs): steel wire rope is the default, in the
# thesis' space the only one
ROPES = tuple(m["name"] for m in _core.rope_materials())
# the parameters whose levels are names, each with its names in code order
NAMED: dict[str, tuple[str, ...]] = {"material": tuple(_MATERIALS), "rope_material": ROPES}


def code(name: str, x: Any) -> float:
    """A level as the Rust core takes it: a name as its code, a number as itself."""
    return float(NAMED[name].index(x)) if name in NAMED else float(x)


def codes(name: str, column: Any) -> np.ndarray:
    """A table's column of a parameter as the core's values (names as codes, null as NaN)."""
    if name in NAMED:
        index = {n: float(i) for i, n in enumerate(NAMED[name])}
        named = pl.Series(column).cast(pl.String).replace_strict(index, default=None, return_dtype=pl.Float64)
        return np.asarray(named.fill_null(np.nan).to_numpy(), dtype=np.float64)
    return np.asarray(column.cast(pl.Float64).fill_null(np.nan).to_numpy(), dtype=np.float64)


def materials_for(spring_type: str, sized: bool = False) -> tuple[str, ...]:
    """The materials a spring type is made of: rubber cords, else spring wire or strip
    (and bar in a space sized to the vehicle)."""
    if spring_type == "elastomer":
        return ELASTOMERS
    return WIRES + SIZED_ONLY if sized else WIRES


_TRAINS = {
    "axle_gear_rb_m": Dimension(0.0508, 0.1524, weight=0.4),
    "axle_gear_la_m": Dimension(0.0508, 0.1524, weight=0.4),
    "ratio_rb": Dimension(0.1, 10.0, log=True, weight=1.3),
    "ratio_la": Dimension(0.1, 10.0, log=True, weight=1.3),
}
_DRUM = Dimension(0.0254, 0.1524, log=True)


# the thesis' one rope runs straight from drum to spring, of steel; a space sized to the
# vehicle reeves it and may lay ropes side by side (rust/core/src/load_path.rs)
_STRAIGHT_ROPE = Dimension(1, 1, integer=True, weight=0)
STEEL_ROPE = Dimension(values=ROPES[:1])
# that rope's parameters, for a drum design (or a table of them) given without them
STRAIGHT_ROPE: dict[str, Any] = {"rope_parts": 1, "rope_material": ROPES[0], "ropes": 1}
# where the load path is checked, a design given without its rope runs one straight of HMPE
# fibre: a steel rope as thin as its pull allows fails in bending fatigue on any drum near
# its smallest (load_path.rs; docs/load-path.md), a fibre one at its maker's 8:1 does not
FIBRE_ROPE: dict[str, Any] = {**STRAIGHT_ROPE, "rope_material": ROPES[1]}


def default_rope(space: str) -> dict[str, Any]:
    """The rope of a drum design given without one, in the space called ``space``."""
    return STRAIGHT_ROPE if space == "thesis" else FIBRE_ROPE


def _space(spring_type: str, **own: Dimension) -> dict[str, Dimension]:
    rope = {"rope_parts": _STRAIGHT_ROPE, "rope_material": STEEL_ROPE, "ropes": _STRAIGHT_ROPE} if "drum_radius_m" in own else {}
    dims = {"material": Dimension(values=materials_for(spring_type)), **own, **_TRAINS, **rope}
    assert list(dims) == list(_core.spring_parameters(spring_type)), spring_type
    return dims


def _helical(spring_type: str, active_coils: Dimension, **drum: Dimension) -> dict[str, Dimension]:
    """A helical type's space: its wire and index ranges are the same, its coils its own."""
    return _space(spring_type, n_springs=Dimension(1, 8, integer=True, weight=0.6),
                  wire_d_m=Dimension(0.0008, 0.0127, log=True), spring_index=Dimension(4.0, 12.0),
                  active_coils=active_coils, **drum)


# Default ranges: the thesis bounds of docs/model.md section 9 (SI) where the thesis has them
# (wire capped at 12.7 mm, the largest any wire of the material table is made in); for the
# other types ranges that span their practical sizes.
TYPE_SPACES: dict[str, dict[str, Dimension]] = {
    "extension": _helical("extension", Dimension(10.0, 400.0, log=True), drum_radius_m=_DRUM),
    "compression": _helical("compression", Dimension(3.0, 100.0, log=True), drum_radius_m=_DRUM),
    "torsion": _helical("torsion", Dimension(3.0, 200.0, log=True)),
    "spiral": _space(
        "spiral",
        n_springs=Dimension(1, 8, integer=True, weight=0.6),
        strip_thickness_m=Dimension(0.0002, 0.003, log=True),
        strip_width_m=Dimension(0.01, 0.1, log=True),
        strip_length_m=Dimension(0.5, 30.0, log=True),
    ),
    "elastomer": _space(
        "elastomer",
        n_springs=Dimension(1, 32, integer=True, weight=0.6),
        cord_d_m=Dimension(0.003, 0.04, log=True),
        cord_length_m=Dimension(0.1, 2.0, log=True),
        drum_radius_m=_DRUM,
    ),
}

# Every parameter with its attributes (spacing, integer, weight) for parsing --param, and
# spring_type; the default ranges of each type are in TYPE_SPACES.
DEFAULT_SPACE: dict[str, Dimension] = {
    "spring_type": Dimension(values=SPRING_TYPES),
    **{name: d for t in reversed(SPRING_TYPES) for name, d in TYPE_SPACES[t].items()},
}
DEFAULT_SPACE["material"] = Dimension(values=tuple(_MATERIALS))
DEFAULT_SPACE["rope_material"] = Dimension(values=ROPES)
DEFAULT_SPACE = {k: DEFAULT_SPACE[k] for k in ["spring_type", *_core.PARAMETERS]}


# most levels of one dimension: more would not be swept in a run a machine can finish
MAX_LEVELS = 100_000


def parse_param(text: str, space: dict[str, Dimension]) -> tuple[str, Dimension]:
    """``name=lo:hi:n``, ``name=lo:hi``, ``name=value`` or ``name=a,b,c``."""
    if "=" not in text:
        raise ArgumentError(f"--param {text!r}: expected NAME=LO:HI[:N], NAME=VALUE or NAME=A,B,C")
    name, _, spec = (s.strip() for s in text.partition("="))
    if name not in space:
        raise ArgumentError(f"--param {name}: unknown parameter; known: {', '.join(space)}")
    base = space[name]
    if base.values is not None and (name == "spring_type" or name in NAMED):
        allowed = DEFAULT_SPACE[name].values or ()
        chosen = tuple(v.strip() for v in spec.split(","))
        bad = [v for v in chosen if v not in allowed]
        if bad or not spec:
            what = {"spring_type": "spring type", "material": "material", "rope_material": "rope"}[name]
            raise ArgumentError(f"--param {name}: unknown {what} {', '.join(bad) or repr(spec)}; known: {', '.join(allowed)}")
        return name, Dimension(values=chosen)
    try:
        parts = [float(x) for x in spec.split(":")] if ":" in spec else None
        values = tuple(float(v) for v in spec.split(",")) if parts is None else ()
    except ValueError:
        raise ArgumentError(f"--param {name}: cannot parse {spec!r}; expected LO:HI[:N], VALUE or A,B,C") from None
    if parts is not None:
        if len(parts) not in (2, 3):
            raise ArgumentError(f"--param {name}: cannot parse {spec!r}; expected LO:HI[:N]")
        lo, hi = parts[0], parts[1]
        count = None
        if len(parts) == 3:
            if not (math.isfinite(parts[2]) and parts[2] == int(parts[2]) and 1 <= parts[2] <= MAX_LEVELS):
                raise ArgumentError(f"--param {name}: level count must be a whole number in 1..{MAX_LEVELS:,} "
                                    f"(got {spec.split(':')[2]!r})")
            count = int(parts[2])
        if not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
            raise ArgumentError(f"--param {name}: range {spec!r} is empty or reversed, or not finite")
        if lo <= 0:
            raise ArgumentError(f"--param {name}: values must be > 0 (got {lo:g})")
        if base.integer and math.floor(hi) < math.ceil(lo):
            raise ArgumentError(f"--param {name}: range {spec!r} holds no whole number")
        return name, Dimension(lo, hi, log=base.log, integer=base.integer, count=count, weight=base.weight)
    outside = [v for v in values if not (math.isfinite(v) and v > 0) or (base.integer and v != int(v))]
    if outside:
        raise ArgumentError(f"--param {name}: value {outside[0]} outside the dimension's domain")
    if len(set(values)) < len(values):
        raise ArgumentError(f"--param {name}: a value given twice in {spec!r}")
    if len(values) > MAX_LEVELS:
        raise ArgumentError(f"--param {name}: at most {MAX_LEVELS:,} values (got {len(values):,})")
    return name, Dimension(values=tuple(int(v) if base.integer else v for v in values))


def _check_dimension(name: str, d: Dimension) -> None:
    """A Dimension of the Python API as parse_param would make it: its
    level count a whole number, its values names for spring_type and material and positive
    numbers (each once) for the rest, its range positive and not reversed."""
    if d.count is not None and (isinstance(d.count, bool) or not isinstance(d.count, int) or not 1 <= d.count <= MAX_LEVELS):
        raise ArgumentError(f"params: {name} level count must be a whole number in 1..{MAX_LEVELS:,} (got {d.count!r})")
    if d.values is not None:
        if name == "spring_type" or name in NAMED:
            if not all(isinstance(v, str) for v in d.values):
                raise ArgumentError(f"params: {name} values must be names (got {d.values!r:.60})")
        else:
            bad = [v for v in d.values if isinstance(v, bool) or not isinstance(v, (int, float))
                   or not (math.isfinite(v) and v > 0)]
            if bad:
                raise ArgumentError(f"params: {name} value {bad[0]!r:.40} is not a number > 0")
        if len(set(d.values)) < len(d.values):
            raise ArgumentError(f"params: {name} has a value twice ({d.values!r:.60})")
        return
    if name == "spring_type" or name in NAMED:
        raise ArgumentError(f"params: {name} takes values (names), not a range")
    if not all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in (d.lo, d.hi)) \
            or not 0 < d.lo <= d.hi:
        raise ArgumentError(f"params: {name} range {d.lo!r}..{d.hi!r} must be positive and not reversed")


def resolve_spaces(params: dict[str, Dimension] | None,
                   base: dict[str, dict[str, Dimension]] | None = None) -> dict[str, dict[str, Dimension]]:
    """The space of each selected spring type (from ``base``, default :data:`TYPE_SPACES`)
    after the overrides in ``params``:
    ``spring_type`` selects types, ``material`` applies to the types it suits (a type left
    without a material is dropped unless it was selected by name), every other parameter
    to each type that has it."""
    params = dict(params or {})
    for name, dim in params.items():  # the Python API's params: each a Dimension that can be swept
        if not isinstance(dim, Dimension):
            raise ArgumentError(f"params: {name} must be a Dimension (got {dim!r:.60})")
        if dim.values is not None and len(dim.values) == 0:
            raise ArgumentError(f"params: {name} has no values")
        _check_dimension(name, dim)
    if "spring_type" in params:
        bad = [v for v in params["spring_type"].values or ("(a range)",) if v not in SPRING_TYPES]
        if bad:
            raise ArgumentError(f"params: spring_type {bad[0]!r} unknown; known: {', '.join(SPRING_TYPES)}")
    unknown = set(params) - set(DEFAULT_SPACE)
    if unknown:
        raise ArgumentError(f"params: unknown parameter(s) {', '.join(sorted(unknown))}; known: {', '.join(DEFAULT_SPACE)}")
    chosen_types = params.pop("spring_type", None)
    types = list(chosen_types.values or ()) if chosen_types is not None else list(SPRING_TYPES)
    base = base or TYPE_SPACES
    if "material" in params:  # each material one this space offers (bar: the sized space only)
        offered = {m for sp in base.values() for m in sp["material"].values or ()}
        for m in params["material"].values or ():
            if m not in offered:
                where = " (the space sized to the vehicle offers it: --space sized)" if m in SIZED_ONLY else ""
                raise ArgumentError(f"--param material: {m} is not a material of this space{where}")
    spaces: dict[str, dict[str, Dimension]] = {}
    for t in types:
        space = dict(base[t])
        if "material" in params:
            takes = space["material"].values or ()
            fits = tuple(m for m in params["material"].values or () if m in takes)
            if not fits:
                if chosen_types is not None:
                    chosen = ", ".join(params["material"].values or ())
                    raise ArgumentError(f"--param material: {chosen} does not suit {t} springs; they take {', '.join(takes)}")
                continue
            space["material"] = Dimension(values=fits)
        for name, dim in params.items():
            if name != "material" and name in space:
                space[name] = dim
        spaces[t] = space
    for name in params:
        if name != "material" and not any(name in sp for sp in spaces.values()):
            raise ArgumentError(f"--param {name}: no selected spring type has it (types: {', '.join(spaces) or 'none'})")
    if not spaces:
        raise ArgumentError("params: no spring type is left to sweep")
    return spaces


def _ends(dim: Dimension) -> list[Any]:
    """The levels of ``dim`` a run reaches furthest: its range's two ends, a list's smallest
    and largest number, or every name."""
    if dim.values is None:
        return dim.levels(2)
    if all(isinstance(v, (int, float)) for v in dim.values):
        return [min(dim.values), max(dim.values)]
    return list(dim.values)


def check_levels(spaces: dict[str, dict[str, Dimension]], context: Any) -> None:
    """Every dimension's ends inside what the core computes, before a run takes its folder:
    each type's middle design, and the same with one dimension at each of its ends. Where
    one fails, each level is tried alone in the type's default design, so that the
    refusal names the parameter and its value, not the first design of a chunk that
    reaches it."""
    def centre(space: dict[str, Dimension]) -> list[float]:  # a type's middle design, as the core takes it
        return [code(k, d.levels(1)[0]) for k, d in space.items()]

    for t, space in spaces.items():
        middle = centre(space)
        tried = [(k, x) for k, d in space.items() for x in [d.levels(1)[0], *_ends(d)]]
        rows = [[*middle[:i], code(k, x), *middle[i + 1:]] for i, (k, d) in enumerate(space.items()) for x in _ends(d)]
        if _computes(t, [middle, *rows], context) is None:
            continue
        default = centre(TYPE_SPACES[t])
        names = list(space)
        for k, x in tried:
            i = names.index(k)
            why = _computes(t, [[*default[:i], code(k, x), *default[i + 1:]]], context)
            if why is not None:
                value = f"{x:g}" if isinstance(x, float) else str(x)
                raise ArgumentError(f"--param {k}: {value} puts the {t} spring outside what the model computes ({why})")
        # no level alone: their combination (the failing design named by the core)
        for row in [middle, *rows]:
            why = _computes(t, [row], context, whole=True)
            if why is not None:
                raise ArgumentError(why)


def _computes(t: str, rows: list[list[float]], context: Any, whole: bool = False) -> str | None:
    """None when the core computes every design of ``rows`` (of spring type ``t``), else why
    not (the core's reason, or ``whole``: its whole message)."""
    try:
        _core.search_batch([(t, np.array(rows, dtype=np.float64))], context, [])
    except ArgumentError as e:
        why = re.search(r"cannot be evaluated \((.*?)\):", str(e))
        return str(e) if whole or why is None else why.group(1)
    return None


def allocate(space: dict[str, Dimension], n: int) -> dict[str, int]:
    """Level counts per dimension whose product is as close to ``n`` as the grid allows."""
    fixed = {k: len(d.levels()) for k, d in space.items() if d.values is not None or d.count is not None}
    fixed.update({k: 1 for k, d in space.items() if k not in fixed and d.weight == 0})  # the middle of its range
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
    # integer dimensions that hit their cap hand the rest of the budget to the others, a
    # level at a time while that brings the grid closer to the budget
    for _ in range(40):
        prod = math.prod(counts.values())
        if prod >= 0.95 * budget:
            break
        open_ = [k for k in free if counts[k] < space[k].max_count]

        def err(k: str) -> float:  # the grid's distance from the budget with one level more of k
            return abs(math.log(prod * (counts[k] + 1) / counts[k] / budget))

        k = min(open_, key=lambda k: counts[k] / space[k].weight, default=None)
        if k is not None and err(k) >= abs(math.log(prod / budget)):
            # the fewest levels' next would overshoot (from 1 level, twice the grid): the
            # level that brings the grid closest, if any does
            k = min(open_, key=err)
        if k is None or err(k) >= abs(math.log(prod / budget)):
            break
        counts[k] += 1
    return {**fixed, **counts}


def build_grid(n: int, spaces: dict[str, dict[str, Dimension]]) -> dict[str, dict[str, list[Any]]]:
    """The levels of every dimension of each type, the budget of about ``n`` designs shared
    equally between the types."""
    share = max(1, round(n / len(spaces)))
    out = {}
    for t, space in spaces.items():
        counts = allocate(space, share)
        out[t] = {k: d.levels(counts[k]) for k, d in space.items()}
    return out


def sample_sizes(n: int, types: list[str]) -> dict[str, int]:
    """``n`` designs shared as equally as whole numbers allow, earlier types first."""
    q, r = divmod(n, len(types))
    return {t: q + (i < r) for i, t in enumerate(types)}


def core_levels(levels: dict[str, dict[str, list[Any]]]) -> list[tuple[str, list[list[float]]]]:
    """Grid parts for the Rust core: per type its levels in parameter order, materials as codes."""
    return [(t, [[code(name, x) for x in lv[name]] for name in _core.spring_parameters(t)]) for t, lv in levels.items()]


def core_design(spring_type: str, params: dict[str, Any]) -> list[float]:
    """One design for the Rust core: its type's parameters in order, names as codes (a drum
    design given without its rope runs it straight, one part of steel)."""
    return [code(name, params.get(name, STRAIGHT_ROPE[name]) if name in STRAIGHT_ROPE else params[name])
            for name in _core.spring_parameters(spring_type)]


def core_ranges(spaces: dict[str, dict[str, Dimension]], n: int) -> list[tuple[str, int, list[tuple[Any, ...]]]]:
    """Sample parts for the Rust core: per type its design count and one range per
    parameter, ("range", lo, hi, log), ("integer", lo, hi) or ("choice", values)."""
    sizes = sample_sizes(n, list(spaces))
    parts = []
    for t, space in spaces.items():
        if sizes[t] == 0:
            continue
        out: list[tuple[Any, ...]] = []
        for name in _core.spring_parameters(t):
            d = space[name]
            if d.values is not None or d.count is not None:
                out.append(("choice", [code(name, x) for x in d.levels()]))
            elif d.integer:
                out.append(("integer", float(d.lo), float(d.hi)))
            else:
                out.append(("range", float(d.lo), float(d.hi), d.log))
        parts.append((t, sizes[t], out))
    return parts
