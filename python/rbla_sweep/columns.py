"""The output table of a sweep: a Rust chunk (design columns, then each cycle's outcome
columns) as one polars DataFrame with names for codes, null for the parameters a row's
spring type lacks, and the outcomes of several cycles side by side."""

from __future__ import annotations

from collections.abc import Collection
from typing import Any

import numpy as np
import polars as pl

from . import _core
from ._core import CycleError
from .space import SPRING_TYPES

__all__ = ["DESIGN_COLUMNS", "OUTCOME_COLUMNS", "COMBINED_WEIGHTS", "COLUMN_TABLE", "frame", "empty_raw", "outcome_names",
           "describe", "dictionary", "is_saving", "markdown", "KINDS", "nullable_columns",
           "required_columns"]

DESIGN_COLUMNS = tuple(_core.DESIGN_COLUMNS)  # the Rust chunk's design columns, in order
OUTCOME_COLUMNS = (*_core.CYCLE_COLUMNS, "n_rb_engagements", "n_la_engagements")  # per cycle
COMBINED_WEIGHTS = dict(_core.COMBINED_WEIGHTS)  # EPA combined: the core computes it (columns.rs)
# every column the core defines: name, unit, meaning, kind, physical_only (columns.rs)
COLUMN_TABLE = tuple(_core.column_table())

_NAMES = {
    "spring_type": pl.Series(SPRING_TYPES, dtype=pl.String),
    "material": pl.Series(_core.materials(), dtype=pl.String),
    "theta_limit": pl.Series(_core.THETA_LIMITS, dtype=pl.String),
}
# parameters some spring types do not have: NaN from the core, null in the table
_OPTIONAL = [c for c in _core.PARAMETERS if c in DESIGN_COLUMNS] + ["coil_d_m", "spring_rate_n_per_m",
                                                                    "spring_rate_nm_per_rad", "travel_m"]
# what the thesis model does not compute: null in its table
_PHYSICAL_ONLY = tuple(c["name"] for c in COLUMN_TABLE if c["physical_only"])


_BY_NAME = {c["name"]: c for c in COLUMN_TABLE}


def describe(name: str) -> dict[str, Any] | None:
    """The dictionary entry of an output column (name, unit, meaning, kind, physical_only),
    a cycle's own columns (``<column>_<cycle>``) included; None for an unknown name.

    Examples
    --------
    >>> from rbla_sweep.columns import describe
    >>> describe("fuel_saved_pct_hwfet")["meaning"]
    'fuel saved against the base vehicle, on hwfet'
    """
    if name in _BY_NAME:
        return dict(_BY_NAME[name])
    for base in OUTCOME_COLUMNS:
        if name.startswith(base + "_") and base in _BY_NAME:
            cycle = name[len(base) + 1:]
            return {**_BY_NAME[base], "name": name, "meaning": f"{_BY_NAME[base]['meaning']}, on {cycle}"}
    return None


def is_saving(name: str) -> bool:
    """Whether a column measures a saving against the base vehicle (≤ 0: worse than none)."""
    d = describe(name)
    return bool(d and d.get("saving"))


def dictionary() -> list[dict[str, Any]]:
    """Every output column the tool writes, in table order, with its unit and meaning
    (a cycle's own columns are these with a ``_<cycle>`` suffix)."""
    return [dict(c) for c in COLUMN_TABLE]


KINDS = {
    "code": "Identity, codes and flags",
    "design": "The design (parameters, mechanism, figures)",
    "cycle": "Each cycle (with several cycles also as <column>_<cycle>)",
    "run": "Over all the cycles of a run (with several cycles)",
    "fatigue": "The second pass, on the Pareto front",
}


def markdown() -> str:
    """The column dictionary as Markdown (docs/COLUMNS.md is this text)."""
    lines = ["# Output columns", "",
             "Every column `rbla-sweep grid`, `sample` and `rs.evaluate_design` write, generated from the core's",
             "column table (`rust/core/src/columns.rs`) by `rbla-sweep columns --markdown`. Each Parquet",
             "file carries the same unit and meaning as field metadata. Columns marked *physical* are null",
             "under `--model thesis`, and a spring type's parameters in the rows of the types without them;",
             "a sweep's files declare every other column of its table required (never null).", ""]
    table = dictionary()
    for kind, title in KINDS.items():
        lines += [f"## {title}", "", "| column | unit | meaning |", "|---|---|---|"]
        for c in table:
            if c["kind"] == kind:
                note = " *(physical)*" if c["physical_only"] else ""
                lines.append(f"| `{c['name']}` | {c['unit'] or '-'} | {c['meaning']}{note} |")
        lines.append("")
    return "\n".join(lines)


def _violation_names(bits: int) -> str:
    return ",".join(name for i, name in enumerate(_core.CHECKS) if bits >> i & 1)


def outcome_names(cycles: list[str]) -> list[str]:
    """The outcome columns of a run over ``cycles``, as the core names them: the first
    cycle's under their own names; with several cycles each cycle's with a ``_<cycle>``
    suffix as well, then the run's (EPA combined when UDDS and HWFET both run, ``_worst``)."""
    names = _core.table_columns(cycles)
    return names[names.index("theta_limit") + 1:-1]


def check_cycle_names(cycles: list[str]) -> None:
    """Refuses cycle names that would name two columns alike (issue 31, case 15): with udds
    and a file gain_pct.csv, the second cycle's ``mpg`` column would be ``mpg_gain_pct``."""
    names = _core.table_columns(cycles)
    seen: set[str] = set()
    for n in names:
        if n in seen:
            bad = next((c for c in cycles if n.endswith(f"_{c}")), n)
            raise CycleError(f"cycle {bad!r}: its name makes the column {n!r} twice; rename the cycle (its file)")
        seen.add(n)


def frame(raw: dict[str, Any], cycles: list[str], model: str, columns: Collection[str] | None = None) -> pl.DataFrame:
    """A chunk's arrays as the output table of a run of ``model`` over ``cycles``; with
    ``columns``, only those of its columns (in the table's order), each exactly as in the
    whole table."""
    raw = dict(raw)
    outcomes, run, viol = raw.pop("outcomes"), raw.pop("run"), raw.pop("violations")
    arrays = {**raw, **outcomes, **run}
    order = _core.table_columns(cycles)  # the table's columns in order, named by the core
    if columns is not None:
        order = [c for c in order if c in columns]
    derived = {"feasible": lambda: pl.Series("feasible", viol == 0),
               "violations": lambda: _violation_series(viol),
               "violation_bits": lambda: pl.Series("violation_bits", viol)}
    df = pl.DataFrame({k: arrays[k] for k in order if k not in derived})
    return df.with_columns(
        *(v.gather(raw[k]).alias(k) for k, v in _NAMES.items() if k in order),  # codes to names, in polars
        *(pl.col(c).fill_nan(None) for c in nullable_columns(order, model)),
        *(make() for k, make in derived.items() if k in order),
    ).select(order)


def nullable_columns(names: Collection[str], model: str) -> list[str]:
    """Those of a run's columns ``names`` that may hold nulls: the parameters a spring type
    lacks and, under the thesis model, the physical model's columns. :func:`frame` leaves
    none of its other columns null."""
    return [c for c in names if c in _OPTIONAL or (model == "thesis" and c.startswith(_PHYSICAL_ONLY))]


def required_columns(cycles: list[str], model: str) -> list[str]:
    """The columns of a run's table over ``cycles`` that are never null: its Parquet files
    declare them required, so a reader need not look for nulls in them and the writer
    stores no definition levels for them (a seventh of the write of a grid's rows)."""
    names = frame(empty_raw(cycles), cycles, model).columns
    nullable = set(nullable_columns(names, model))
    return [c for c in names if c not in nullable]


def _violation_series(viol: np.ndarray) -> pl.Series:
    """The failing checks' names of each row, from its violation bits (one bit per check:
    the distinct values found by counting, not by sorting)."""
    if len(viol) == 0:
        return pl.Series("violations", [], dtype=pl.String)
    codes = np.flatnonzero(np.bincount(viol))
    index = np.zeros(int(codes[-1]) + 1, dtype=np.uint32)
    index[codes] = np.arange(len(codes), dtype=np.uint32)
    names = pl.Series([_violation_names(int(c)) for c in codes], dtype=pl.String)
    return names.gather(index[viol]).alias("violations")


def empty_raw(cycles: list[str]) -> dict[str, Any]:
    """A chunk of no designs over ``cycles`` (for an empty front's schema)."""
    raw: dict[str, Any] = {k: np.zeros(0) for k in DESIGN_COLUMNS}
    raw.update(design_id=np.zeros(0, np.int64), spring_type=np.zeros(0, np.uint8), material=np.zeros(0, np.uint8),
               n_springs=np.zeros(0, np.uint32), theta_limit=np.zeros(0, np.uint8), violations=np.zeros(0, np.uint32))
    run = set(_core.run_columns(cycles))
    raw["outcomes"] = {k: np.zeros(0, np.uint32) if k.startswith(("n_rb_engagements", "n_la_engagements")) else np.zeros(0)
                       for k in outcome_names(cycles) if k not in run}
    raw["run"] = {k: np.zeros(0) for k in run}
    return raw
