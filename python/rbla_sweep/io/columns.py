"""The output table of a sweep: the core's table of a chunk (its columns in order under
their names, codes as names, null where a row's spring type or the model lacks a value;
rust/python/src/table.rs) as a polars DataFrame, and the column dictionary."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import polars as pl

from .. import _core
from .._core import CycleError

__all__ = ["DESIGN_COLUMNS", "OUTCOME_COLUMNS", "COMBINED_WEIGHTS", "COLUMN_TABLE", "frame", "empty", "outcome_names",
           "describe", "dictionary", "figure_of_merit", "is_saving", "markdown", "KINDS", "required_columns", "FILE_COLUMNS",
           "file_columns"]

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
    >>> from rbla_sweep.io.columns import describe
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


def figure_of_merit(columns: Sequence[str], model: str) -> str:
    """The model's own figure of merit in a run's table of ``columns``: the thesis metric's
    gain, else the fuel saved (EPA combined over UDDS and HWFET when both run)."""
    if model == "thesis":
        return "mpg_gain_pct"
    return "fuel_saved_pct_combined" if "fuel_saved_pct_combined" in columns else "fuel_saved_pct"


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
             "Every column `rbla-sweep grid`, `sample`, `rs.evaluate` and `rs.evaluate_design` write, generated from the core's",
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
    lines += ["## The files of a search and a fleet", "",
              "Beyond the table above: a search's front (`optimized.parquet`) has its rows and where each",
              "was found; its history and a fleet's table are their own. In a name, OBJECTIVE stands for",
              "each objective's column and NAME for each spring parameter (the unit then is that column's).", ""]
    for file, cols in FILE_COLUMNS.items():
        lines += [f"### `{file}`", "", "| column | unit | meaning |", "|---|---|---|"]
        lines += [f"| `{n}` | {u} | {m} |" for n, u, m in cols]
        lines.append("")
    return "\n".join(lines)


# The columns of the files a search and a fleet write beyond a sweep's table (made in
# Python: rbla_sweep.optimize, rbla_sweep.fleet), by file, as (name, unit, meaning); in a
# name, OBJECTIVE stands for each objective's column and NAME for each spring parameter
FILE_COLUMNS: dict[str, tuple[tuple[str, str, str], ...]] = {
    "optimized.parquet": (
        ("origin", "-", "where the search found the design: sweep (its start front), search (a generation) or polish"),
        ("generation", "-", "the generation that found it (0: the start; the polish's, the one after the last)"),
    ),
    "history.parquet": (
        ("generation", "-", "the search's generation (the first objective's own rounds follow the front's)"),
        ("evaluations", "-", "designs evaluated so far, the start's included"),
        ("feasible_share", "-", "share of the generation's designs that pass every check"),
        ("hypervolume", "-", "hypervolume of the running front, each objective scaled to the start front's range"),
        ("best_OBJECTIVE", "OBJECTIVE's", "the running front's best value of each objective"),
    ),
    "fleet.parquet": (
        ("vehicle_index", "-", "the vehicle's index in the fleet (its front: fronts/vehicle-NNNNNN.parquet)"),
        ("vehicle", "-", "the vehicle's name"),
        ("make", "-", "a measured car's make (the Test Car List's)"),
        ("model", "-", "a measured car's model"),
        ("vehicle_class", "-", "the list's vehicle type; light-duty or heavy-duty for a preset"),
        ("test_weight_kg", "kg", "the vehicle's mass as tested"),
        ("measured_udds_mpg", "mpg", "the list's measured hot UDDS, where it has one"),
        ("cycles", "-", "the cycles its search ran, comma-separated"),
        ("space", "-", "the design space: sized (to the vehicle) or thesis"),
        ("baseline_mpg", "mpg", "the base vehicle's predicted fuel economy over its cycles"),
        ("baseline_fuel_j_per_km", "J/km", "the base vehicle's predicted fuel energy per km over its cycles"),
        ("braking_j_per_km", "J/km", "the braking kinetic energy its cycles offer per km"),
        ("cannot_follow_share", "-", "the most of any of its cycles' time it asks more at the wheels than its engine gives"),
        ("front", "-", "designs on its front"),
        ("objective", "-", "the first objective"),
        ("sense", "-", "the first objective's sense: min or max"),
        ("saving", "-", "the column that says what a design gains (fuel_saved_pct or mpg_gain_pct, or a cycle's)"),
        ("spring_type", "-", "the best design's spring type: of the designs that save, the first objective's best"),
        ("material", "-", "the best design's material"),
        ("OBJECTIVE", "OBJECTIVE's", "the best design's value of the first objective, and of the saving"),
        ("rbla_mass_kg", "kg", "the best design's RBLA mass"),
        ("recovered_share", "-", "the best design's recovered share of the braking energy"),
        ("best_NAME", "NAME's", "the best design's spring parameters"),
        ("best_by_OBJECTIVE", "-", "each objective's best design: its type, material, parameters and figures (a struct)"),
        ("knee", "-", "the saving design with the most saved per kg of RBLA (a struct)"),
        ("knee_saved_per_kg", "%/kg", "the knee's saving per kg of RBLA"),
        ("converged", "-", "whether its search's headline answer converged: its independent searches end within 1 %"),
        ("spread_pct", "%", "how far apart its search's independent searches of the first objective end"),
    ),
}


def file_columns(file: str, df: pl.DataFrame) -> dict[str, tuple[str, str]]:
    """Each column of ``df``, the table written as ``file``, with its (unit, meaning): a
    sweep's column from the core's dictionary, the file's own from :data:`FILE_COLUMNS`
    (OBJECTIVE and NAME read as any column of that kind). What the Parquet writer puts in
    the file's field metadata."""
    own = FILE_COLUMNS.get(file, ())
    out: dict[str, tuple[str, str]] = {}
    for c in df.columns:
        exact = next(((u, m) for n, u, m in own if n == c), None)
        if exact is None:
            for n, u, m in own:
                head = n.split("OBJECTIVE")[0].split("NAME")[0]
                rest = c[len(head):]
                if ("OBJECTIVE" in n or "NAME" in n) and c.startswith(head) and rest and (d := describe(rest)):
                    exact = (d["unit"] if u.endswith("'s") else u, f"{m}: {rest}")
                    break
        if exact is None and (d := describe(c)):
            exact = (d["unit"], d["meaning"])
        if exact is not None:
            out[c] = exact
    return out


def outcome_names(cycles: list[str]) -> list[str]:
    """The outcome columns of a run over ``cycles``, as the core names them: the first
    cycle's under their own names; with several cycles each cycle's with a ``_<cycle>``
    suffix as well, then the run's (EPA combined when UDDS and HWFET both run, ``_worst``)."""
    names = _core.table_columns(cycles)
    return names[names.index("theta_limit") + 1:-1]


def check_cycle_names(cycles: list[str]) -> None:
    """Refuses cycle names that would name two columns alike: with udds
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
