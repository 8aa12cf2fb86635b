"""The writer of an in-process run's files: its rows streamed to ``designs.parquet`` (or,
for a Dask run, left to the shards' parts under ``designs/``) and its front to
``pareto.parquet``, both under temporary names until the run finishes, with the folder's
lock held meanwhile."""

from __future__ import annotations

import json
import os
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Any

import polars as pl
import pyarrow.parquet as pq

from . import faults
from ._core import ArgumentError
from .io import RunLock, as_written, documented_table, publish, remove_stale, rows_writer, temporary

__all__ = ["RunWriter"]


class RunWriter:
    """Streams tables to DIR/designs.parquet and DIR/pareto.parquet through temporary
    files; nothing appears under the final names unless the run finishes. Writes run on a
    background thread (pyarrow releases the GIL) while Rust evaluates the next chunk; at
    most one write is pending, so memory stays bounded."""

    def __init__(self, out: Path, metadata: dict[str, Any], kind: str, required: list[str],
                 designs_file: bool = True) -> None:
        try:
            out.mkdir(parents=True, exist_ok=True)
            probe = out / f".rbla-write-test-{os.getpid()}"
            probe.touch()
            probe.unlink()
        except OSError as e:
            raise ArgumentError(f"out: cannot write to {str(out)!r} ({e.strerror or e})") from None
        self.out = out
        self.lock = RunLock(out)  # the folder is this run's until it finishes or fails
        try:
            remove_stale(out)  # what runs killed with kill -9 left
            remove_stale(out / "designs")
            self.meta = {b"rbla_sweep": json.dumps(metadata, default=str).encode()}
            self.tmp_designs = temporary(out / "designs.parquet")
            self.tmp_pareto = temporary(out / "pareto.parquet")
            self.writer: pq.ParquetWriter | None = None
            self.designs_file = designs_file  # False: the rows are parts under out/designs/ (Dask)
            self.kind = kind
            self.required = required  # the table's columns never null (columns.required_columns)
            self.pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="rbla-parquet")
            self.pending: Future[None] | None = None
        except BaseException:  # interrupted while setting up: the folder is free again
            self.lock.release()
            raise

    def write(self, df: pl.DataFrame) -> None:
        table = df.to_arrow()
        if self.writer is None:
            self.writer = rows_writer(self.tmp_designs, table.schema, self.meta, self.kind, self.required)
        self._wait()
        self.pending = self.pool.submit(self.writer.write_table, as_written(table, self.writer))

    def _wait(self) -> None:
        if self.pending is not None:
            pending, self.pending = self.pending, None
            pending.result()  # re-raises a failed write here

    def finish(self, front: pl.DataFrame, summary: dict[str, Any], metadata: dict[str, Any]) -> None:
        """Closes the rows and writes the front with the run's ``metadata`` as it stands at
        the end (the bounds report added) and its ``summary``."""
        if self.designs_file:
            if self.writer is None:  # nothing kept: still a valid, empty designs file
                self.write(front.clear())
            assert self.writer is not None
            self._wait()
            self.writer.close()
        self.pool.shutdown()
        meta = {b"rbla_sweep": json.dumps(metadata, default=str).encode(),
                b"rbla_sweep_summary": json.dumps(summary, default=str).encode()}
        table = front.to_arrow()
        pq.write_table(documented_table(table, meta, self.required), self.tmp_pareto)
        if self.designs_file:
            os.replace(self.tmp_designs, self.out / "designs.parquet")
        faults.point("publish")
        os.replace(self.tmp_pareto, self.out / "pareto.parquet")
        rows = ["designs.parquet"] if self.designs_file else ["designs/"]
        publish(self.out, [*rows, "pareto.parquet"])  # a folder holds one run: an earlier one's files go
        self.lock.release()

    def abort(self) -> None:
        try:
            self._wait()
        except Exception:  # noqa: BLE001 - cleanup of a failed run must not mask its error
            pass
        self.pool.shutdown()
        if self.writer is not None:
            try:
                self.writer.close()
            except Exception:  # noqa: BLE001 - cleanup of a failed run must not mask its error
                pass
        for p in (self.tmp_designs, self.tmp_pareto):
            p.unlink(missing_ok=True)
        self.lock.release()
