"""Designs a user gives, evaluated at the core's speed: :func:`evaluate` over a table of
designs (polars, pandas, Arrow, or a mapping of columns), one row out per design, in the
order given, with the sweep's columns. The way in for other tools' loops (a notebook, the
pymoo and Optuna adapters of :mod:`rbla_sweep.search.adapters`) and for a search's start."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import polars as pl

from .. import _core
from ..defaults import CHUNK
from .._core import ArgumentError
from ..io.columns import frame
from ..problem.problem import Problem, ProblemKeywords, problem_of
from ..space.dimensions import NAMED, SPRING_TYPES, STRAIGHT_ROPE, codes

if TYPE_CHECKING:
    from typing_extensions import Unpack

__all__ = ["evaluate", "as_table", "evaluated"]

def as_table(designs: Any, what: str = "designs") -> pl.DataFrame:
    """``designs`` as a polars DataFrame: a polars, pandas or Arrow table, or a mapping of
    columns (a dict of lists or arrays)."""
    if isinstance(designs, pl.DataFrame):
        return designs
    if isinstance(designs, Mapping):
        try:
            return pl.DataFrame(dict(designs))
        except (TypeError, ValueError, pl.exceptions.PolarsError) as e:
            raise ArgumentError(f"{what}: a mapping of columns of equal length ({str(e)[:120]})") from None
    if hasattr(designs, "__arrow_c_stream__") or type(designs).__module__.startswith(("pyarrow", "pandas")):
        try:
            out = pl.from_pandas(designs) if type(designs).__module__.startswith("pandas") else pl.from_arrow(designs)
        except (TypeError, ValueError, ImportError, pl.exceptions.PolarsError) as e:
            raise ArgumentError(f"{what}: cannot be read as a table ({str(e)[:120]})") from None
        if isinstance(out, pl.DataFrame):
            return out
    raise ArgumentError(f"{what}: a polars, pandas or Arrow table, or a mapping of columns (got {type(designs).__name__})")


def _column(df: pl.DataFrame, name: str, t: str, what: str, rows: np.ndarray) -> np.ndarray:
    """Parameter ``name`` of the type-``t`` rows of ``df`` (the table's ``rows``) as the core's
    values (a name as its code), every value given."""
    s = df[name]
    if name in NAMED:
        known = NAMED[name]
        wrong = [x for x in s.cast(pl.String, strict=False).unique().to_list() if x not in known]
        if wrong:
            raise ArgumentError(f"{what}: {name} {wrong[0]!r:.40} of the {t} spring is not one of {', '.join(known)}")
        return codes(name, s)
    if not s.dtype.is_numeric():
        raise ArgumentError(f"{what}: column {name!r} is {s.dtype}, not a number")
    x = s.cast(pl.Float64).fill_null(math.nan).to_numpy()
    if not np.all(np.isfinite(x)):
        i = int(np.argmax(~np.isfinite(x)))
        raise ArgumentError(f"{what}: {name} of the {t} spring must be a finite number on every row "
                            f"(row {rows[i]} is {x[i]!r})")
    return x


def evaluated(df: pl.DataFrame, context: _core.SweepContext, what: str = "designs",
              columns: Sequence[str] | None = None) -> pl.DataFrame:
    """The designs of table ``df`` (a ``spring_type`` column and each type's parameters; a
    drum design's rope as the straight steel rope where its columns are absent) evaluated
    under ``context``, a row each in ``df``'s order (``columns``: only those)."""
    if "spring_type" not in df.columns:
        raise ArgumentError(f"{what}: no column 'spring_type' (one of {', '.join(SPRING_TYPES)})")
    types = df["spring_type"].cast(pl.String, strict=False)
    unknown = [t for t in types.unique().to_list() if t not in SPRING_TYPES]
    if unknown:
        raise ArgumentError(f"{what}: spring_type {unknown[0]!r:.40} is not one of {', '.join(SPRING_TYPES)}")
    df = df.with_columns(pl.lit(x).alias(k) for k, x in STRAIGHT_ROPE.items() if k not in df.columns)
    order, parts = [], []
    for t in SPRING_TYPES:
        at = np.flatnonzero((types == t).to_numpy())
        if at.size == 0:
            continue
        rows = df[at]
        missing = [n for n in _core.spring_parameters(t) if n not in rows.columns]
        if missing:
            raise ArgumentError(f"{what}: no column {missing[0]!r} (a parameter of the {t} spring)")
        parts.append((t, np.ascontiguousarray(np.column_stack([_column(rows, n, t, what, at)
                                                                for n in _core.spring_parameters(t)]))))
        order.append(at)
    if not parts:
        raise ArgumentError(f"{what}: no rows to evaluate")
    space = _core.DesignSpace.designs(parts)
    total = sum(space.sizes)
    wanted = None if columns is None else list(columns)
    # each row's design in the space (its type's rows one after another): the core evaluates
    # them in the order given, in batches of a sweep's chunk
    where = np.empty(total, dtype=np.int64)
    where[np.concatenate(order)] = np.arange(total)
    table = pl.concat([frame(space.chunk(context, columns=wanted, ids=where[s:s + CHUNK].tolist()))
                       for s in range(0, total, CHUNK)], how="vertical_relaxed")
    if "design_id" in table.columns:
        table = table.with_columns(pl.int_range(table.height, dtype=pl.Int64).alias("design_id"))
    return table


def evaluate(designs: Any, *, problem: Problem | None = None, columns: Sequence[str] | None = None,
             **keywords: Unpack[ProblemKeywords]) -> pl.DataFrame:
    """Each design of the table ``designs`` (a polars, pandas or Arrow table, or a mapping
    of columns: ``spring_type`` and each type's parameters, as a sweep's rows have them)
    evaluated as a sweep evaluates it: one row per design in the order given, the sweep's
    columns (``columns``: only those), ``design_id`` its row number. The problem as
    :func:`rbla_sweep.problem`'s keywords (``vehicle``, ``cycle``, ``model``, ...) or a
    ``problem``. The way to drive the core from another tool's loop.

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> best = rs.grid(20_000, space="thesis").pareto.head(3)
    >>> again = rs.evaluate(best, space="thesis")
    >>> again["mpg_gain_pct"].to_list() == best["mpg_gain_pct"].to_list()
    True
    """
    if columns is not None and (isinstance(columns, str) or not all(isinstance(c, str) for c in columns)):
        raise ArgumentError(f"columns: a list of column names (got {columns!r:.60})")
    p = problem_of(problem, keywords)
    return evaluated(as_table(designs), p.context, columns=columns)
