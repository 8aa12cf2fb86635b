"""Files a run writes and reads: one atomic-write helper (a temporary name beside the
target, renamed into place only when complete), the one Parquet writer, and the run
metadata stored in Parquet."""

from __future__ import annotations

import errno
import json
import os
import re
import shutil
from collections.abc import Collection, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Final

import polars as pl

from .. import _core, faults
from .columns import file_columns

__all__ = ["temporary", "atomic", "read_metadata", "front_file", "remove_stale", "RunLock", "mark_complete",
           "publish", "RESULT_FILES", "take_folder", "clear_parts", "provenance", "set_command", "PROVENANCE",
           "check_complete", "LOCK", "COMPLETE", "file_metadata", "write_parquet", "rows_files"]

LOCK = ".rbla-lock"  # holds the pid of the run that owns the folder
COMPLETE = "complete.json"  # written last: the folder holds one finished run

def temporary(path: Path) -> Path:
    """The temporary name ``path`` is written under: hidden, beside it (so the rename stays
    on one file system), owned by this process, with the target's suffix last (writers
    such as matplotlib pick the format from it)."""
    return path.with_name(f".{path.name}.tmp-{os.getpid()}{path.suffix}")


_TEMPORARY = re.compile(r"^\..+\.tmp-(\d+)(\.[^.]*)?$")


def remove_stale(folder: Path) -> list[Path]:
    """Removes the temporaries in ``folder`` that processes no longer alive left behind (a
    run killed with kill -9 cannot clean up after itself); returns what it removed."""
    removed: list[Path] = []
    try:
        names = list(folder.iterdir())
    except OSError:
        return removed
    for p in names:
        m = _TEMPORARY.match(p.name)
        if m and not _alive(int(m.group(1))):
            try:
                if p.is_dir() and not p.is_symlink():  # a folder of parts being written
                    shutil.rmtree(p)
                else:
                    p.unlink()
                removed.append(p)
            except OSError:
                pass
    return removed


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except (ProcessLookupError, OverflowError):  # gone, or not a pid at all
        return False
    except PermissionError:  # another user's live process
        return True
    return True


@contextmanager
def atomic(path: Path) -> Iterator[Path]:
    """Yields the temporary name to write ``path`` under; renames it into place when the
    block ends normally, removes it when the block raises: no partial file is ever seen
    under the final name.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from rbla_sweep.io.files import atomic
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "a.txt"
    >>> with atomic(target) as tmp:
    ...     _ = tmp.write_text("done")
    >>> target.read_text(), sorted(p.name for p in target.parent.iterdir())
    ('done', ['a.txt'])
    """
    tmp = temporary(path)
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


class RunLock:
    """A folder belongs to one run at a time: ``LOCK`` holds the owner's pid, created
    exclusively; a second run is refused naming the folder and the holder, a lock whose
    process is dead is taken over. Taking the folder also removes its completion mark, so
    an interrupted run never leaves a folder that looks finished."""

    def __init__(self, folder: Path) -> None:
        self.path = folder / LOCK
        for _ in range(3):
            try:
                self._create()
            except FileExistsError:
                holder = _holder(self.path)
                if holder is not None and _alive(holder) and holder != os.getpid():
                    raise _core.ArgumentError(f"out: {str(folder)!r} is in use by another run (pid {holder}); "
                                              "wait for it to end or choose another folder") from None
                if holder is None and self.path.exists():
                    # never empty once made (see _create): unreadable, so not ours to take
                    raise _core.ArgumentError(f"out: {str(folder)!r} has a lock file {LOCK} that names no run; "
                                              "remove it if no run is writing there") from None
                self.path.unlink(missing_ok=True)  # a dead run's lock (or our own, left by a failed run)
                continue
            except OSError as e:
                raise _core.ArgumentError(f"out: cannot write to {str(folder)!r} ({e.strerror or e})") from None
            try:
                faults.point("lock")
                (folder / COMPLETE).unlink(missing_ok=True)
            except BaseException:  # a Ctrl-C as the folder is taken: no lock at all
                self.path.unlink(missing_ok=True)
                raise
            return
        raise _core.ArgumentError(f"out: cannot take {str(folder)!r} (its lock keeps changing hands)")

    def _create(self) -> None:
        """The lock made whole or not at all: the pid written to a temporary, then linked to
        the lock's name (which fails if it exists), so no other run ever reads it empty."""
        tmp = temporary(self.path)
        try:
            tmp.write_text(str(os.getpid()))
            os.link(tmp, self.path)
        finally:
            tmp.unlink(missing_ok=True)

    def release(self) -> None:
        if _holder(self.path) == os.getpid():
            self.path.unlink(missing_ok=True)


def _holder(path: Path) -> int | None:
    try:
        return int(path.read_text().strip())
    except (OSError, ValueError):
        return None


# each kind of run's result files (a sweep's rows as parts, or as the one file older
# versions wrote), and every result file of any kind; a name ending in "/" stands for a
# folder of parts (a Dask run's rows, a fleet's fronts), each matched by its pattern in PARTS
RUN_FILES = {"sweep": ("designs/", "designs.parquet", "pareto.parquet"),
             "optimize": ("optimized.parquet", "history.parquet"), "fleet": ("fleet.parquet", "fronts/")}
RESULT_FILES = tuple(f for files in RUN_FILES.values() for f in files)
PARTS = {"designs/": "part-*.parquet", "fronts/": "vehicle-*.parquet"}


def publish(folder: Path, files: list[str]) -> None:
    """A run's last step: the result files of any other run removed (a folder holds one
    run, and no reader may take an earlier run's file for this one's),
    then the completion mark naming this run's ``files``."""
    for name in RESULT_FILES:
        if name in files:
            continue
        if name in PARTS:
            clear_parts(folder, name)
            try:
                (folder / name).rmdir()  # the folder too, when nothing else is in it
            except OSError:
                pass
        else:
            (folder / name).unlink(missing_ok=True)
    mark_complete(folder, files)


def rows_files(folder: Path) -> list[Path]:
    """The files of a finished sweep's rows in design order: the parts of ``designs/``, or
    the one ``designs.parquet`` of a run by a version before 2026-12-21 (none: [])."""
    if (folder / "designs.parquet").exists():
        return [folder / "designs.parquet"]
    return sorted((folder / "designs").glob(PARTS["designs/"]))


def clear_parts(folder: Path, name: str) -> None:
    """Removes the parts of the folder of parts ``name`` (a key of :data:`PARTS`)."""
    for part in (folder / name).glob(PARTS[name]):
        part.unlink()


def _kind(files: list[str]) -> str:
    return next((k for k, own in RUN_FILES.items() if set(files) & set(own)), "unknown")


def check_replaceable(out: Path, kind: str, overwrite: bool) -> None:
    """Refuses, unless ``overwrite``, to write a ``kind`` run into a folder that holds a
    finished run of another kind: a folder holds one run, so this one's last step would
    remove the other's results, which a user never asked to lose."""
    try:
        mark = json.loads((out / COMPLETE).read_text())
    except (OSError, ValueError):
        return  # no finished run there (none, or interrupted: nothing whole to lose)
    held = [f for f in (mark.get("files") or []) if isinstance(f, str)] if isinstance(mark, dict) else []
    if overwrite or not held or _kind(held) == kind:
        return
    raise _core.ArgumentError(
        f"out: {str(out)!r} holds a finished {_kind(held)} run ({', '.join(held)}), which this {kind} run would "
        f"remove; give another --out, or --overwrite to replace it")


def take_folder(out: Path, kind: str, parts: str | None = None, overwrite: bool = False) -> RunLock:
    """The output folder ``out`` (and its folder of ``parts``) for a run of ``kind`` (a key
    of :data:`RUN_FILES`): refused if it holds another kind's finished run (unless
    ``overwrite``), made if need be, locked for this run, cleared of dead runs'
    temporaries."""
    check_replaceable(out, kind, overwrite)
    try:
        (out / parts if parts else out).mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise _core.ArgumentError(f"out: cannot write to {str(out)!r} ({e.strerror or e})") from None
    lock = RunLock(out)
    try:
        remove_stale(out)
        if parts:
            remove_stale(out / parts)
    except BaseException:
        lock.release()
        raise
    return lock


def _sizes(folder: Path, files: list[str]) -> dict[str, int]:
    """The size of each of a run's files (a folder of parts: each of its parts)."""
    out = {}
    for name in files:
        paths = sorted((folder / name).glob(PARTS[name])) if name in PARTS else [folder / name]
        out.update({str(p.relative_to(folder)): p.stat().st_size for p in paths})
    return out


def mark_complete(folder: Path, files: list[str]) -> None:
    """The last write of a run: which files make it up, and their sizes (so a reader can
    tell a partial copy or an altered file from the run's own)."""
    with atomic(folder / COMPLETE) as tmp:
        tmp.write_text(json.dumps({"files": files, "sizes": _sizes(folder, files), "pid": os.getpid()}))


def check_complete(folder: Path) -> None:
    """Refuses a folder that does not hold one finished run (interrupted, running, or
    written by a version before the mark), or whose files are not those its run wrote (a
    file missing, cut short or rewritten)."""
    if not (folder / COMPLETE).exists():
        why = "a run is writing it" if (folder / LOCK).exists() and _alive(_holder(folder / LOCK) or -1) else \
            "its run did not finish"
        raise _core.ArgumentError(f"{str(folder)!r}: not a finished run ({why}; no {COMPLETE})")
    try:
        mark = json.loads((folder / COMPLETE).read_text())
        sizes = mark.get("sizes") if isinstance(mark, dict) else None
    except (OSError, ValueError):
        raise _core.ArgumentError(f"{str(folder)!r}: not a finished run (its {COMPLETE} cannot be read)") from None
    for name, size in (sizes.items() if isinstance(sizes, dict) else ()):
        try:
            now = (folder / name).stat().st_size
        except OSError:
            now = None
        if now != size:
            what = "is missing" if now is None else f"has {now:,} bytes where its run wrote {size:,}"
            raise _core.ArgumentError(f"{str(folder)!r}: not the run that finished there ({name} {what}: "
                                      "a partial copy, or altered since)")


def front_file(folder: str | Path) -> Path:
    """The front a finished output folder holds: a sweep's pareto.parquet, else an optimize
    run's optimized.parquet; an ArgumentError names the folder when it has neither or its
    run did not finish."""
    folder = Path(folder)
    if any((folder / name.rstrip("/")).exists() for name in (*RESULT_FILES, LOCK)):  # a run's folder, finished or not
        check_complete(folder)
    for name in ("pareto.parquet", "optimized.parquet"):
        if (folder / name).exists():
            return folder / name
    raise _core.ArgumentError(f"{str(folder)!r}: no pareto.parquet or optimized.parquet "
                              "(not a finished sweep or optimize output folder)")


def read_metadata(path: str | Path, entry: str | None = None) -> dict[str, Any]:
    """The run metadata stored in a run's Parquet file, a run's folder (its front, or a
    fleet's table) or a folder of its parts (DIR/designs/: every part has it), from its
    key-value metadata (:func:`file_metadata`);
    ``entry``: another of its entries ("summary": a finished run's summary, {} when the file
    has none). An ArgumentError names a file that is not a run's (unreadable, without the
    metadata, or with other than a table of it)."""
    folder = Path(path)
    if folder.is_dir():  # a run's folder: its front (or fleet table), else its parts
        files = [folder / n for n in ("pareto.parquet", "optimized.parquet", "fleet.parquet")]
        parts = sorted(folder.glob("part-*.parquet")) or sorted((folder / "designs").glob("part-*.parquet"))
        path = next((f for f in [*files, *parts] if f.is_file()), path)
    key = "rbla_sweep" + (f"_{entry}" if entry else "")
    try:
        found = pl.read_parquet_metadata(path).get(key)
        meta = json.loads(found) if found is not None or entry is None else {}
    except (OSError, TypeError, ValueError, pl.exceptions.PolarsError):
        raise _core.ArgumentError(f"{str(path)!r}: not a run's file (no readable run metadata)") from None
    if not isinstance(meta, dict):
        raise _core.ArgumentError(f"{str(path)!r}: not a run's file (its run metadata is not a table)")
    return meta


# Parquet's compression: snappy (pyarrow's default, which wrote these files before); polars'
# default, zstd, makes a 1e6-row grid's rows a third smaller for three times the CPU (0.93
# against 0.31 CPU-s, measured 2026-12-21).
COMPRESSION: Final = "snappy"


# what a run's metadata says of who made it and when, not of what it computed: a resume's
# key leaves them out
PROVENANCE: Final = ("version", "created_utc", "command")
_COMMAND: list[str] = []


def set_command(argv: Sequence[str]) -> None:
    """The command line a run's metadata records (the CLI's; else where Python ran it)."""
    _COMMAND[:] = ["rbla-sweep", *argv]


def provenance() -> dict[str, Any]:
    """Who made a run and when: the package version, the time (UTC, to the second) and the
    command line (``rbla-sweep ...``, or the Python script or interpreter that called)."""
    import shlex
    import sys
    from datetime import datetime, timezone

    script = shlex.quote(sys.argv[0]) if sys.argv and sys.argv[0] else "(interactive)"
    command = shlex.join(_COMMAND) if _COMMAND else f"python {script}"
    return {"version": _core.__version__, "created_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
            "command": command}


def file_metadata(metadata: Mapping[str, Any], summary: Mapping[str, Any] | None = None) -> dict[str, str]:
    """A run file's key-value metadata: the run's ``metadata`` (``rbla_sweep``) and its
    ``summary`` when known (``rbla_sweep_summary``), each as JSON text."""
    out = {"rbla_sweep": json.dumps(metadata, default=str)}
    if summary is not None:
        out["rbla_sweep_summary"] = json.dumps(summary, default=str)
    return out


def write_parquet(path: Path, df: pl.DataFrame, metadata: Mapping[str, str], required: Collection[str] = (),
                  file: str = "") -> None:
    """The one writer of the package's Parquet files: ``df`` to ``path`` by polars' encoder
    (the columns encoded in parallel: a 1e6-row grid's rows in 0.19 s against pyarrow's
    0.44 s, one thread, measured 2026-12-21), under its documented schema (each column's
    unit and meaning as field metadata, read back by
    ``pq.read_schema(path).field(name).metadata``; the ``required`` columns not nullable: a
    null there is refused, not written) with the file ``metadata`` (:func:`file_metadata`)
    as its key-value metadata (:func:`read_metadata`; the Arrow schema carries it too, but polars drops it
    from a table with struct columns). The caller gives ``path`` a temporary name
    (:func:`atomic`), and ``file`` the name whose own columns it has
    (``columns.FILE_COLUMNS``: optimized, history, fleet); an OSError names ``path``."""
    # the schema as polars gives it, documented by the core (no pyarrow on a run's path)
    known = file_columns(file, df)
    schema = _core.documented_schema(df.head(0), known, list(required), dict(metadata))
    try:
        df.write_parquet(path, compression=COMPRESSION, metadata=dict(metadata), arrow_schema=schema)
    except (OSError, pl.exceptions.ComputeError) as e:
        # polars gives no errno: its message ends "... (os error N)[: path]", or, when the
        # file stops taking bytes mid-write (a full disk, a file size limit), tells only of
        # a broken transport: one byte more to the same file gives the system's reason
        code = re.search(r"\(os error (\d+)\)", str(e))
        errno_ = int(code.group(1)) if code else e.errno if isinstance(e, OSError) else _why_unwritable(path)
        if errno_ is None:
            raise  # the file takes bytes: not a failed write
        raise OSError(errno_, os.strerror(errno_) if errno_ else str(e), str(path)) from None


def _why_unwritable(path: Path) -> int | None:
    """The errno a write to ``path`` fails with now (None when it does not fail)."""
    try:
        with open(path, "ab") as f:
            f.write(b"\0")
            f.flush()
            os.fsync(f.fileno())
    except OSError as e:
        return e.errno or errno.EIO
    return None
