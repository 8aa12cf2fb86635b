"""Sweeps on a Dask cluster: the design space cut into shards of index ranges, one task per
shard. A task ships the space's description and two integers, evaluates its range in Rust
chunk by chunk, writes a Parquet part per chunk (``designs/part-0000001048576.parquet``, each
to a temporary name, renamed when complete) and returns its tally (front, counts); the driver merges the
tallies as they arrive. A shard's last part carries the run's fingerprint and the shard's parts, so
``resume`` skips the shards whose parts all exist and validate."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import polars as pl

from .. import _core
from .._core import ArgumentError
from .chunks import kept_chunks
from ..io.columns import empty, required_columns
from ..io.files import PARTS, PROVENANCE, clear_parts, file_metadata
from .tally import Tally
from .writer import Parts, part_name, part_start

__all__ = ["Job", "run_shards", "local_cluster", "connect"]

PART_KEY = "rbla_sweep_part"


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
        text = json.dumps({k: v for k, v in self.metadata.items() if k not in PROVENANCE}, sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def run_shard(job: Job, index: int, start: int, end: int, out: str) -> Any:
    """One task: designs start..end to parts of ``out/designs/``, a part per chunk (writer.py),
    each atomically; the last part written carries the shard's record (which shard of which
    run, its parts and its tally: what resume reads). Returns the tally."""
    tally = Tally(job.objectives)
    parts = Parts(Path(out) / "designs", file_metadata(job.metadata), required_columns(job.cycles, job.model))
    context = _core.SweepContext(**job.ctx)  # prepared once per shard
    held: tuple[int, pl.DataFrame] | None = None  # the last part, written last, with the record
    starts: list[int] = []
    try:
        s = start
        # the run's path (chunks.py), as the in-process run takes it
        for e, rows in kept_chunks(job.evaluate, context, start, end, job.chunk_size, job.keep, job.objectives,
                                   tally):
            if rows is not None and rows.height:
                if held is not None:
                    parts.write(*held)
                held = (s, rows)
                starts.append(s)
            s = e
        if held is None:  # keep pareto: the shard's front; nothing kept: an empty part marks the shard done
            front = tally.front if tally.front is not None else empty(job.cycles, job.model)
            held = (start, front)
            starts.append(start)
        done = {"fingerprint": job.fingerprint(), "index": index, "start": start, "end": end,
                "parts": [part_name(x) for x in starts], "tally": _summary(tally)}
        parts.write(*held, own={PART_KEY: json.dumps(done, default=str)})
        parts.close()
    except BaseException:
        parts.abort()
        raise
    return tally


def _shard_parts(out: Path, start: int, end: int) -> list[Path]:
    """The parts under ``out/designs/`` of the designs start..end, in order."""
    return [p for p in sorted((out / "designs").glob(PARTS["designs/"]))
            if (first := part_start(p.name)) is not None and start <= first < end]


def _summary(t: Any) -> dict[str, Any]:
    return {"designs": t.designs, "feasible": t.feasible, "fail_counts": t.fail_counts.tolist(),
            "by_type": t.by_type, "best_by_type": t.best_by_type}


def _resumed(job: Job, paths: list[Path], index: int, start: int, end: int) -> Any | None:
    """The tally of this shard from its parts ``paths``, when this run wrote them all, or
    None (missing, cut short, from another run or layout, or unreadable)."""
    try:
        done = json.loads(pl.read_parquet_metadata(paths[-1])[PART_KEY])
        if (done["fingerprint"], done["index"], done["start"], done["end"], done["parts"]) != (
                job.fingerprint(), index, start, end, [p.name for p in paths]):
            return None
        rows = pl.read_parquet(paths)
    except (OSError, KeyError, ValueError, IndexError, pl.exceptions.PolarsError):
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
        mine = _shard_parts(out, s, e) if resume else []
        prior = _resumed(job, mine, i, s, e) if mine else None
        if prior is not None:
            tally.merge(prior)
            done += e - s
        else:
            for p in mine:  # a shard cut short, or another run's: written again whole
                p.unlink()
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

