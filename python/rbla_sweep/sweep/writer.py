"""The files a sweep writes as it runs: its rows as the parts of ``designs/``, one part per
chunk named by the chunk's first design (the parts in name order are the rows in design
order; the same layout in this process and on Dask), and its front to ``pareto.parquet``.
An in-process run writes its parts in a hidden folder beside ``designs/`` and its front
under a temporary name, both renamed into place only when the run finishes, with the
folder's lock held meanwhile; a Dask shard writes its parts straight into ``designs/``,
each under a temporary name (cluster.py: a part whole or absent is what resume reads)."""

from __future__ import annotations

import os
import shutil
from collections.abc import Collection, Mapping
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Any

import polars as pl

from .. import faults
from .._core import ArgumentError
from ..io.files import PARTS, atomic, clear_parts, file_metadata, publish, remove_stale, take_folder, temporary, write_parquet

__all__ = ["RunWriter", "Parts", "part_name", "part_start", "ROWS"]

ROWS = "designs/"  # a sweep's rows: a folder of parts (io.PARTS)


def part_name(start: int) -> str:
    """The part holding the rows of the designs from ``start`` (13 digits: the largest run,
    sweep.MAX_DESIGNS, has 10^12 designs)."""
    return f"part-{start:013d}.parquet"


def part_start(name: str) -> int | None:
    """The first design of the part named ``name`` (:func:`part_name`); None for another name."""
    digits = name[len("part-"):-len(".parquet")]
    return int(digits) if name.startswith("part-") and name.endswith(".parquet") and digits.isdigit() else None


class Parts:
    """Writes tables as parts of ``folder`` (:func:`part_name`), each through a temporary
    name, with the run's file ``metadata``, their ``required`` columns not nullable. Each
    write runs on a background thread (polars releases the GIL) while the core evaluates the
    next chunk; at most one is pending, so memory stays bounded."""

    def __init__(self, folder: Path, metadata: dict[str, str], required: Collection[str]) -> None:
        self.folder, self.metadata, self.required = folder, metadata, required
        self.count = 0  # parts asked for
        self.pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="rbla-parquet")
        self.pending: Future[None] | None = None

    def write(self, start: int, df: pl.DataFrame, own: Mapping[str, str] | None = None) -> None:
        """``df`` as the part of the designs from ``start``, with ``own`` entries of metadata
        besides the run's."""
        self._wait()
        self.count += 1
        self.pending = self.pool.submit(self._write, start, df, {**self.metadata, **(own or {})})

    def _write(self, start: int, df: pl.DataFrame, meta: dict[str, str]) -> None:
        path = self.folder / part_name(start)
        with atomic(path) as tmp:
            write_parquet(tmp, df, meta, self.required)

    def _wait(self) -> None:
        if self.pending is not None:
            self.pending.result()  # re-raises a failed write here
            self.pending = None

    def close(self) -> None:
        """Waits for the last write (re-raising its error)."""
        try:
            self._wait()
        finally:
            self.pool.shutdown()

    def abort(self) -> None:
        """Waits for a write under way, whatever its outcome (a Ctrl-C while waiting for
        it leaves it running: its files must not appear after the cleanup)."""
        self.pool.shutdown(wait=True, cancel_futures=True)


class RunWriter:
    """An in-process run's files: its rows (:meth:`write`, a chunk at a time) as parts in a
    hidden folder, renamed to ``designs/`` when the run finishes, and its front to
    ``pareto.parquet`` through a temporary name; nothing appears under the final names
    unless the run finishes. With ``rows=False`` (a Dask run) the shards write the parts."""

    def __init__(self, out: Path, metadata: dict[str, Any], required: list[str], rows: bool = True,
                 overwrite: bool = False) -> None:
        self.out, self.required, self.rows = out, required, rows
        self.lock = take_folder(out, "sweep", overwrite=overwrite)  # the folder is this run's until it finishes or fails
        try:
            remove_stale(out / ROWS)  # what runs killed with kill -9 left among the parts
            designs = out / ROWS
            # this run's parts replace the folder's: nothing else may be in it (a run's hidden
            # temporaries aside: a Dask worker's, which the next Dask run clears)
            if rows and designs.is_dir() and any(not p.match(PARTS[ROWS]) and not p.name.startswith(".")
                                                 for p in designs.iterdir()):
                raise ArgumentError(f"out: {str(designs)!r} holds files that are not a run's parts; "
                                    "move them or choose another folder")
            self.staging = temporary(out / ROWS.rstrip("/"))  # .designs.tmp-PID
            if rows:
                self.staging.mkdir()
            self.parts = Parts(self.staging, file_metadata(metadata), required)
            self.tmp_pareto = temporary(out / "pareto.parquet")
        except BaseException:  # interrupted while setting up: the folder is free again
            self.lock.release()
            raise

    def write(self, start: int, df: pl.DataFrame) -> None:
        """The kept rows of the designs from ``start``."""
        self.parts.write(start, df)

    def finish(self, front: pl.DataFrame, summary: dict[str, Any], metadata: dict[str, Any]) -> None:
        """Closes the rows and writes the front with the run's ``metadata`` as it stands at
        the end (the bounds report added) and its ``summary``; then both renamed into place."""
        if self.rows and not self.parts.count:
            self.parts.write(0, front.clear())  # nothing kept: still a valid, empty table
        self.parts.close()
        write_parquet(self.tmp_pareto, front, file_metadata(metadata, summary), self.required)
        if self.rows:
            designs = self.out / ROWS
            if designs.is_dir():  # an earlier run's parts: this run's replace them
                clear_parts(self.out, ROWS)
                for p in designs.iterdir():  # and what its workers left
                    if p.is_dir() and not p.is_symlink():
                        shutil.rmtree(p)
                    else:
                        p.unlink()
            os.replace(self.staging, designs)
        faults.point("publish")
        os.replace(self.tmp_pareto, self.out / "pareto.parquet")
        publish(self.out, [ROWS, "pareto.parquet"])  # a folder holds one run: an earlier one's files go
        self.lock.release()

    def abort(self) -> None:
        self.parts.abort()
        shutil.rmtree(self.staging, ignore_errors=True)
        self.tmp_pareto.unlink(missing_ok=True)
        self.lock.release()
