"""A run's path from the core to the rows it keeps, the same in this process and in each
Dask shard: designs ``start..end`` chunk by chunk, each evaluated in Rust (the next one on a
thread while this one is tallied), made the output table, tallied, and the rows ``keep``
keeps handed on. Keeping only the front, a chunk holds only the columns the tally reads and
the front's designs are evaluated again whole at the end (no column computed that is
not written); keeping no infeasible row, only the feasible designs run the cycles."""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np
import polars as pl

from ..io.columns import frame
from .tally import Tally

__all__ = ["kept_chunks", "tally_columns"]


def kept_chunks(evaluate: Any, context: Any, start: int, end: int, chunk_size: int, keep: str,
                objectives: Sequence[tuple[str, str]], tally: Tally) -> Iterator[tuple[int, pl.DataFrame | None]]:
    """Each chunk's end and the rows of it ``keep`` keeps (None when only the front is
    kept), ``tally`` holding the counts and the front so far; once the chunks are done, the
    tally's front whole (every column)."""
    narrow = tally_columns(objectives) if keep == "pareto" else None

    def chunk(s: int) -> Any:
        return evaluate(s, min(end, s + chunk_size), context, columns=None if narrow is None else sorted(narrow),
                        feasible_only=keep != "all")

    for s, table in _ahead(chunk, range(start, end, chunk_size)):
        df = frame(table)
        tally.add(df)
        yield min(end, s + chunk_size), df if keep == "all" else df.filter(pl.col("feasible")) if keep == "feasible" else None
    if narrow is not None:
        tally.front = _whole_front(tally.front, lambda ids: frame(evaluate(0, 0, context, ids=ids)),
                                   chunk_size)


def tally_columns(objs: Sequence[tuple[str, str]]) -> set[str]:
    """The columns a :class:`Tally` reads: counts, checks, the front's objectives and each
    type's best design as the summary shows it."""
    return {"design_id", "spring_type", "feasible", "violation_bits", "mpg_gain_pct", "rbla_mass_kg",
            "spring_length_m", *(c for c, _ in objs)}


def _ahead(evaluate: Callable[[int], Any], starts: Sequence[int]) -> Iterator[tuple[int, Any]]:
    """Each start with its chunk, in order, the next chunk evaluated on a thread while the
    caller tallies and writes this one (the core releases the GIL: its evaluation overlaps
    the Python work instead of waiting for it). A consumer that stops early waits for the
    chunk under way, if any (the core cannot be stopped from another thread)."""
    with ThreadPoolExecutor(max_workers=1, thread_name_prefix="rbla-evaluate") as pool:
        pending = pool.submit(evaluate, starts[0]) if len(starts) else None
        for i, start in enumerate(starts):
            assert pending is not None
            raw = pending.result()
            pending = pool.submit(evaluate, starts[i + 1]) if i + 1 < len(starts) else None
            yield start, raw


def _whole_front(front: pl.DataFrame | None, rows: Callable[[np.ndarray], pl.DataFrame],
                 chunk_size: int) -> pl.DataFrame | None:
    """The rows of ``front`` (the tally's, narrow) with every column: its designs evaluated
    again whole by ``rows``, a chunk at a time (each design's values do not depend on the
    chunk it is evaluated in)."""
    if front is None:
        return None
    ids = np.sort(front["design_id"].to_numpy())
    return pl.concat([rows(ids[i:i + chunk_size]) for i in range(0, max(len(ids), 1), chunk_size)])
