"""Sweeps on a Dask cluster: the design space cut into shards of index ranges, one task per
shard. A task ships the space's description and two integers, evaluates its range in Rust
chunk by chunk, writes one Parquet part (``designs/part-000123.parquet``, to a temporary
name, renamed when complete) and returns its tally (front, counts); the driver merges the
tallies as they arrive. Parts carry the run's fingerprint, so ``resume`` skips the shards
whose parts already exist and validate."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import polars as pl
import pyarrow.parquet as pq

from . import _core
from ._core import ArgumentError
from .chunks import kept_chunks
from .columns import empty_raw, frame, required_columns
from .io import as_written, atomic, clear_parts, rows_writer
from .tally import Tally

__all__ = ["Job", "run_shards", "local_cluster", "connect"]

PART_KEY = b"rbla_sweep_part"


@dataclass
class Job:
    """Everything a shard task needs, in plain picklable form."""

    evaluate: Any  # sweep.Evaluator
    ctx: dict[str, Any]  # the arguments of the run's _core.SweepContext
    cycles: list[str]
    model: str
    objectives: list[tuple[str, str]]
    keep: str
    chunk_size: int
    metadata: dict[str, Any]

    def fingerprint(self) -> str:
        """What identifies the run's rows: the space, the model, the vehicle, the cycles,
        keep and the shard layout (not the wall clock)."""
        text = json.dumps({k: v for k, v in self.metadata.items() if k != "version"}, sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def part_path(out: Path, index: int) -> Path:
    return out / "designs" / f"part-{index:06d}.parquet"


def run_shard(job: Job, index: int, start: int, end: int, out: str) -> Any:
    """One task: designs start..end to one part, atomically; returns its tally."""
    tally = Tally(job.objectives)
    path = part_path(Path(out), index)
    meta = {b"rbla_sweep": json.dumps(job.metadata, default=str).encode()}
    writer: pq.ParquetWriter | None = None
    required = required_columns(job.cycles, job.model)
    context = _core.SweepContext(**job.ctx)  # prepared once per shard
    with atomic(path) as tmp:
        try:
            # the run's path (chunks.py), as the in-process run takes it
            for _, rows in kept_chunks(job.evaluate, context, start, end, job.chunk_size, job.cycles, job.model,
                                       job.keep, job.objectives, tally):
                if rows is not None and rows.height:
                    writer = _write(writer, tmp, rows, meta, job.evaluate.kind, required)
            if job.keep == "pareto" and tally.front is not None:
                writer = _write(writer, tmp, tally.front, meta, job.evaluate.kind, required)
            if writer is None:  # nothing kept: an empty part still marks the shard done
                empty = frame(empty_raw(job.cycles), job.cycles, job.model)
                writer = _write(writer, tmp, empty, meta, job.evaluate.kind, required)
            # the part's own record, for --resume: which shard, of which run, and its tally
            done = {"fingerprint": job.fingerprint(), "index": index, "start": start, "end": end, "tally": _summary(tally)}
            writer.add_key_value_metadata({PART_KEY: json.dumps(done, default=str).encode()})
        finally:
            if writer is not None:
                writer.close()
    return tally


def _write(writer: pq.ParquetWriter | None, tmp: Path, df: pl.DataFrame, meta: dict[bytes, bytes],
           kind: str, required: list[str]) -> pq.ParquetWriter:
    table = df.to_arrow()
    if writer is None:
        writer = rows_writer(tmp, table.schema, meta, kind, required)
    writer.write_table(as_written(table, writer))
    return writer


def _summary(t: Any) -> dict[str, Any]:
    return {"designs": t.designs, "feasible": t.feasible, "fail_counts": t.fail_counts.tolist(),
            "by_type": t.by_type, "best_by_type": t.best_by_type}


def _resumed(job: Job, path: Path, index: int, start: int, end: int) -> Any | None:
    """The tally of a part written by this run for this shard, or None (missing, from
    another run or layout, or unreadable)."""
    try:
        done = json.loads((pq.read_metadata(path).metadata or {})[PART_KEY])
        if (done["fingerprint"], done["index"], done["start"], done["end"]) != (job.fingerprint(), index, start, end):
            return None
        rows = pl.read_parquet(path)
    except (OSError, KeyError, ValueError):
        return None
    t = Tally(job.objectives)
    s = done["tally"]
    t.designs, t.feasible = s["designs"], s["feasible"]
    t.fail_counts += s["fail_counts"]
    t.by_type = s["by_type"]
    t.best_by_type = s["best_by_type"]
    t._front(rows.filter(pl.col("feasible")))
    return t


def run_shards(client: Any, job: Job, total: int, shard_size: int, out: Path, resume: bool,
               progress: Callable[[int, int], None] | None) -> Any:
    """Runs every shard on the cluster (retried if a worker dies), merging tallies as they
    arrive; with ``resume``, shards whose parts validate are read instead of run."""
    from distributed import as_completed

    parts_dir = out / "designs"
    parts_dir.mkdir(parents=True, exist_ok=True)
    shards = [(i, s, min(total, s + shard_size)) for i, s in enumerate(range(0, total, shard_size))]
    if not resume:  # parts of an earlier run must not mix with this one's
        clear_parts(out, "designs/")
    tally, done = Tally(job.objectives), 0
    pending = []
    for i, s, e in shards:
        prior = _resumed(job, part_path(out, i), i, s, e) if resume else None
        if prior is not None:
            tally.merge(prior)
            done += e - s
        else:
            pending.append((i, s, e))
    if progress is not None:
        progress(done, total)
    key = job.fingerprint()
    futures = {client.submit(run_shard, job, i, s, e, str(out), key=f"rbla-shard-{key}-{i}", retries=3, pure=False): (s, e)
               for i, s, e in pending}
    try:
        for fut in as_completed(futures):
            tally.merge(fut.result())
            s, e = futures[fut]
            done += e - s
            if progress is not None:
                progress(done, total)
    except BaseException:
        client.cancel(list(futures))
        raise
    for stale in parts_dir.glob(".part-*.tmp-*"):  # a worker killed mid-write leaves these
        stale.unlink(missing_ok=True)
    return tally


def local_cluster(workers: int) -> Any:
    """A LocalCluster of ``workers`` processes with one thread each on loopback, and its
    client; each worker's Rayon and Polars pools pinned to one thread (two workers on two
    cores run two busy threads, not four), and the nanny's MALLOC_TRIM_THRESHOLD_ left
    unset (it slows allocation-heavy tasks)."""
    try:
        import dask
        from distributed import Client, LocalCluster
    except ModuleNotFoundError:
        raise ArgumentError("--workers: needs Dask: pip install 'rbla-sweep[dask]'") from None

    if not (isinstance(workers, int) and workers >= 1):
        raise ArgumentError(f"workers: must be a whole number >= 1 (got {workers!r})")
    dask.config.set({"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None})
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address=None, env={"RAYON_NUM_THREADS": "1", "POLARS_MAX_THREADS": "1"},
                           # no dashboard; the scheduler's HTTP routes on a free port, not on 8787
                           scheduler_kwargs={"dashboard_address": "127.0.0.1:0"})
    return Client(cluster)


def connect(address: str) -> Any:
    """A client of an existing cluster (``tcp://HOST:PORT``); the message names the address."""
    try:
        from distributed import Client
    except ModuleNotFoundError:
        raise ArgumentError("--scheduler: needs Dask: pip install 'rbla-sweep[dask]'") from None
    try:
        return Client(address, timeout="10s")
    except (OSError, TimeoutError, ValueError) as e:
        raise ArgumentError(f"scheduler: cannot connect to {address!r} ({e})") from None

