"""The output table of a sweep: the core's table of a chunk (its columns in order under
their names, codes as names, null where a row's spring type or the model lacks a value;
rust/python/src/table.rs) as a polars DataFrame, and the column dictionary."""

from __future__ import annotations

from typing import Any

import polars as pl

from . import _core
from ._core import CycleError

__all__ = ["DESIGN_COLUMNS", "OUTCOME_COLUMNS", "COMBINED_WEIGHTS", "COLUMN_TABLE", "frame", "empty", "outcome_names",
           "describe", "dictionary", "is_saving", "markdown", "KINDS", "required_columns"]

DESIGN_COLUMNS = tuple(_core.DESIGN_COLUMNS)  # the Rust chunk's design columns, in order
OUTCOME_COLUMNS = (*_core.CYCLE_COLUMNS, "n_rb_engagements", "n_la_engagements")  # per cycle
COMBINED_WEIGHTS = dict(_core.COMBINED_WEIGHTS)  # EPA combined: the core computes it (rust/core/src/columns/)
# every column the core defines: name, unit, meaning, kind, physical_only (rust/core/src/columns/)
COLUMN_TABLE = tuple(_core.column_table())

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
             "column table (`rust/core/src/columns/`) by `rbla-sweep columns --markdown`. Each Parquet",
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


def frame(table: _core.Table) -> pl.DataFrame:
    """The core's table of a chunk (``_core.DesignSpace.chunk``) as a DataFrame: its
    Arrow columns taken over without a copy, each name column's codes replaced by the
    names the core gives (``table.names``; in polars' own memory, so a row kept, such as
    the front's, does not hold the chunk's buffers)."""
    df = pl.DataFrame(table)
    return df.with_columns(pl.Series(k, v, dtype=pl.String).gather(df[k]) for k, v in table.names.items())


def empty(cycles: list[str], model: str) -> pl.DataFrame:
    """The table of a run of ``model`` over ``cycles`` with no rows (an empty front's
    columns)."""
    return frame(_core.empty_table(cycles, model))


def required_columns(cycles: list[str], model: str) -> list[str]:
    """The columns of a run's table over ``cycles`` that are never null (the core's table
    leaves a column null only where a spring type or the model lacks its value): its
    Parquet files declare them required, so a reader need not look for nulls in them and
    the writer stores no definition levels for them."""
    return _core.required_columns(cycles, model)
