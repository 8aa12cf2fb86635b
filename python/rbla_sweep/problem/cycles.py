"""Drive cycles: the built-in regulatory traces and user CSV files (docs/model.md section 3)."""

from __future__ import annotations

import functools
import hashlib
import io
from dataclasses import dataclass, field
from importlib import resources
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import polars as pl

from .. import _core
from .._core import CycleError
from ..inputs import read_user_text

__all__ = ["Cycle", "cycles", "cycle_table", "KINDS"]

_DATA = "data/cycles"
# where each kind of built-in cycle lives, under the package's data (each folder with its
# PROVENANCE.md): the light-duty regulatory traces, and heavy_duty/ for buses and trucks
KINDS = {"light-duty": _DATA, "heavy-duty": f"{_DATA}/heavy_duty"}
# The shipped cycles that are run from a cold start: FTP-75, whose first bag is the
# "cold transient" by definition (the car soaked 12 to 36 hours at 20-30 C, 40 CFR 86.132).
# The others start warm, as the Test Car List's hot UDDS and HWFET do.
COLD_START = frozenset({"ftp75"})
# FASTSim's cycle files, read without a column map: (time s, speed m/s, grade rise/run) in
# FASTSim 2's names and FASTSim 3's
FASTSIM_CYCLES = (("cycSecs", "cycMps", "cycGrade"), ("time_seconds", "speed_meters_per_second", "grade"))


@functools.cache
def _folders() -> dict[str, str]:
    """Each built-in cycle's name and the data folder it is in (the package's data does
    not change while it runs: read once)."""
    found = {}
    for folder in KINDS.values():
        root = resources.files("rbla_sweep").joinpath(folder)
        found.update({p.name[:-4]: folder for p in root.iterdir() if p.name.endswith(".csv")})
    return found


def cycles() -> list[str]:
    """Names of the built-in drive cycles, light- and heavy-duty (:func:`cycle_table` has
    their kind, length and braking energy).

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> "udds" in rs.cycles() and "manhattan" in rs.cycles()
    True
    """
    return sorted(_folders())


def kind(name: str) -> str:
    """"light-duty" or "heavy-duty" for a built-in cycle."""
    folder = _folders()[name]
    return next(k for k, f in KINDS.items() if f == folder)


def cycle_table() -> pl.DataFrame:
    """Every built-in cycle: its kind (light-duty, heavy-duty), samples, step, duration,
    distance, top speed, stops (a step from moving to standing still) and the braking
    kinetic energy per kg of vehicle and per km, Σ ½ max(0, v_{i−1}² − v_i²) / distance
    (thesis eq. 5.4 per kg, before road load takes its share).

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> t = rs.cycle_table()
    >>> t.filter(t["name"] == "manhattan").row(0, named=True)["braking_j_per_kg_km"] > 250
    True
    """
    rows = []
    for name in cycles():
        c = Cycle.builtin(name)
        v = c.speed_mps
        rows.append({
            "name": name, "kind": kind(name), "samples": len(c), "step_s": round(float(np.median(np.diff(c.time_s))), 6),
            "duration_s": c.duration_s, "distance_km": c.distance_m / 1000, "top_speed_kmh": float(v.max() * 3.6),
            "stops": int(np.sum((v[:-1] > 0) & (v[1:] == 0))),
            "braking_j_per_kg_km": c.braking_ke_per_kg / (c.distance_m / 1000), "cold_start": c.cold_start,
        })
    return pl.DataFrame(rows)


@dataclass(frozen=True, eq=False)
class Cycle:
    """A validated speed trace: time strictly increasing, speeds finite and >= 0.

    Build one with :meth:`builtin`, :meth:`from_csv` or :meth:`from_arrays`.

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> udds = rs.Cycle.builtin("udds")
    >>> round(udds.distance_m / 1000, 2), udds.duration_s
    (11.99, 1369.0)
    """

    name: str
    time_s: npt.NDArray[np.float64]
    speed_mps: npt.NDArray[np.float64]
    grade_rad: npt.NDArray[np.float64] = field(repr=False)
    # the engine starts the cycle cold: the physical model adds the warm-up (engine.rs)
    cold_start: bool = False

    @classmethod
    def from_arrays(
        cls,
        name: str,
        time_s: npt.ArrayLike,
        speed_mps: npt.ArrayLike,
        grade_rad: npt.ArrayLike | None = None,
        cold_start: bool = False,
    ) -> Cycle:
        """A cycle from arrays (grade in radians, default level road), started with a cold
        engine if ``cold_start``."""
        t = _as_f64("time_s", time_s)
        v = _as_f64("speed_mps", speed_mps)
        g = np.zeros_like(t) if grade_rad is None else _as_f64("grade_rad", grade_rad)
        _core.validate_cycle(name, t, v, g)
        for a in (t, v, g):
            a.setflags(write=False)
        return cls(name, t, v, g, _cold_start(name, cold_start))

    @classmethod
    def builtin(cls, name: str) -> Cycle:
        """One of the shipped cycles (see :func:`cycles` and each folder's PROVENANCE.md:
        ``data/cycles/`` light-duty, ``data/cycles/heavy_duty/`` heavy-duty, the three
        refuse and cruise traces at 10 Hz, run at their own step); FTP-75 starts cold
        (:data:`COLD_START`)."""
        folders = _folders()
        if name not in folders:
            raise CycleError(f"cycle {name!r}: unknown built-in cycle; known: {', '.join(sorted(folders))}")
        return _shipped(name)

    @classmethod
    def from_csv(cls, path: str | Path, columns: Mapping[str, str] | None = None, cold_start: bool = False) -> Cycle:
        """A user's trace: header ``time_s`` and one of ``speed_mps``, ``speed_kmh``,
        ``speed_mph``, optionally ``grade_rad``. ``columns`` maps a file's own names to
        these (a measured trace: ``{"Time[s]": "time_s", "Dyno_Spd[mph]": "speed_mph"}``);
        its other columns are then ignored. ``cold_start``: the engine starts it cold. Bad
        rows raise :class:`CycleError` naming the line and the value."""
        p = Path(path)
        text = read_user_text(p, "cycle file", CycleError)
        header = [c.strip() for c in text.split("\n", 1)[0].split(",")]
        if columns is None and (names := next((f for f in FASTSIM_CYCLES if f[0] in header and f[1] in header), None)):
            return cls._fastsim(p, text, names, cold_start)
        if columns is not None and not (isinstance(columns, Mapping)
                                        and all(isinstance(k, str) and isinstance(x, str) for k, x in columns.items())):
            raise CycleError(f"cycle file {str(p)!r}: columns must map file column names to names (got {columns!r:.60})")
        return cls._parse(p.stem, text, None if columns is None else list(columns.items()), cold_start)

    @classmethod
    def _fastsim(cls, p: Path, text: str, names: tuple[str, str, str], cold_start: bool) -> Cycle:
        """A FASTSim cycle file: time in s, speed in m/s and grade as rise over run (a
        radian's tangent: atan of it)."""
        time, speed, grade = names
        try:
            df = pl.read_csv(io.StringIO(text), infer_schema_length=None)
            g = np.arctan(df[grade].cast(pl.Float64).to_numpy()) if grade in df.columns else None
            return cls.from_arrays(p.stem, df[time].cast(pl.Float64).to_numpy(), df[speed].cast(pl.Float64).to_numpy(), g,
                                   cold_start)
        except (pl.exceptions.PolarsError, ValueError) as e:
            raise CycleError(f"cycle file {str(p)!r}: a FASTSim cycle ({time}, {speed}) that cannot be read ({str(e)[:120]})") from None

    @classmethod
    def _parse(cls, name: str, text: str, columns: list[tuple[str, str]] | None = None, cold_start: bool = False) -> Cycle:
        t, v, g = _core.parse_cycle_csv(name, text, columns)
        for a in (t, v, g):
            a.setflags(write=False)
        return cls(name, t, v, g, _cold_start(name, cold_start))

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1] - self.time_s[0])

    @property
    def distance_m(self) -> float:
        """Trapezoidal distance Σ ½ (v_i + v_{i−1}) dt_i."""
        return float(np.sum(0.5 * (self.speed_mps[1:] + self.speed_mps[:-1]) * np.diff(self.time_s)))

    @property
    def positive_ke_per_kg(self) -> float:
        """Σ ½ max(0, v_i² − v_{i−1}²), J/kg: E_r of thesis eq. 5.3 per kg."""
        return float(0.5 * np.sum(np.maximum(0.0, np.diff(self.speed_mps**2))))

    @property
    def braking_ke_per_kg(self) -> float:
        """Σ ½ max(0, v_{i−1}² − v_i²), J/kg: E_w of thesis eq. 5.4 per kg."""
        return float(0.5 * np.sum(np.maximum(0.0, -np.diff(self.speed_mps**2))))

    @functools.cached_property
    def fingerprint(self) -> str:
        """SHA-256 of the trace's arrays and its cold start: equal fingerprints, the same
        cycle whatever its name."""
        h = hashlib.sha256()
        for a in (self.time_s, self.speed_mps, self.grade_rad):
            h.update(np.ascontiguousarray(a, dtype="<f8").tobytes())
        h.update(b"cold" if self.cold_start else b"warm")
        return h.hexdigest()

    @property
    def is_builtin(self) -> bool:
        """Whether this is a shipped cycle as shipped (not a user's trace of the same name)."""
        return self.name in _folders() and Cycle.builtin(self.name).fingerprint == self.fingerprint

    def record(self) -> dict[str, Any]:
        """The cycle as a run's metadata keeps it: its name, fingerprint and cold start, and
        for any but a shipped cycle as shipped its arrays, so that the run can be read again
        (inspected, reported) on the cycle it ran, file or no file."""
        rec: dict[str, Any] = {"name": self.name, "fingerprint": self.fingerprint, "cold_start": self.cold_start}
        if not self.is_builtin:
            rec.update(time_s=self.time_s.tolist(), speed_mps=self.speed_mps.tolist(), grade_rad=self.grade_rad.tolist())
        return rec

    @classmethod
    def from_record(cls, rec: Mapping[str, Any]) -> Cycle:
        """The cycle a run recorded (:meth:`record`); a shipped cycle must still be the one
        the run ran."""
        if not (isinstance(rec, Mapping) and isinstance(rec.get("name"), str)):
            raise CycleError(f"cycle record: not a cycle's record ({rec!r:.60})")
        name = rec["name"]
        if "time_s" in rec:
            c = cls.from_arrays(name, rec["time_s"], rec.get("speed_mps", ()), rec.get("grade_rad"),
                                bool(rec.get("cold_start", False)))
        else:
            c = cls.builtin(name)
        if rec.get("fingerprint") not in (None, c.fingerprint):
            raise CycleError(f"cycle {name!r}: not the trace the run recorded (its fingerprint differs)")
        return c

    def arrays(self) -> tuple[str, npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64], bool]:
        """(name, time_s, speed_mps, grade_rad, cold_start), the form the Rust core takes."""
        return (self.name, self.time_s, self.speed_mps, self.grade_rad, self.cold_start)

    def __len__(self) -> int:
        return len(self.time_s)

    def __repr__(self) -> str:
        return (
            f"Cycle({self.name!r}, {len(self)} samples, {self.duration_s:.0f} s, "
            f"{self.distance_m / 1000:.3f} km{', cold start' if self.cold_start else ''})"
        )


@functools.cache
def _shipped(name: str) -> Cycle:
    """The shipped cycle ``name``, read once a process (a Cycle cannot change: its arrays
    are read-only)."""
    text = resources.files("rbla_sweep").joinpath(f"{_folders()[name]}/{name}.csv").read_text()
    return Cycle._parse(name, text, cold_start=name in COLD_START)


def _cold_start(name: str, x: object) -> bool:
    if not isinstance(x, bool):
        raise CycleError(f"cycle {name!r}: cold_start must be True or False (got {x!r:.40})")
    return x


def _as_f64(name: str, x: npt.ArrayLike) -> npt.NDArray[np.float64]:
    try:
        a = np.ascontiguousarray(x, dtype=np.float64)
    except (TypeError, ValueError):
        raise CycleError(f"{name}: not an array of numbers") from None
    if a.ndim != 1:
        raise CycleError(f"{name}: must be one-dimensional (got shape {a.shape})")
    return a


def resolve_cycles(cycle: Cycle | str | Sequence[Cycle | str]) -> list[Cycle]:
    """Cycles from one cycle, a comma-separated list of names or paths, or a sequence;
    each name at most once."""
    if not isinstance(cycle, (str, Cycle, Path, Sequence)):
        raise CycleError(f"cycle: a name, a path, a Cycle or a list of them (got {cycle!r:.60})")
    items = cycle.split(",") if isinstance(cycle, str) else [cycle] if isinstance(cycle, (Cycle, Path)) else list(cycle)
    cycles = [resolve(c.strip() if isinstance(c, str) else c) for c in items]
    names = [c.name for c in cycles]
    if not cycles:
        raise CycleError("cycle: at least one")
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise CycleError(f"cycle: {', '.join(dup)} given twice")
    if len(cycles) > 1:  # a cycle's own columns are <column>_<cycle>: it must not be named like a run's
        clash = [n for n in names if n in ("worst", "combined")]
        if clash:
            raise CycleError(f"cycle: a cycle named {clash[0]!r} would clash with the run's {clash[0]} columns; rename its file")
    return cycles


def resolve(cycle: Cycle | str) -> Cycle:
    """A Cycle from a Cycle, a built-in name or a CSV path."""
    if isinstance(cycle, Cycle):
        # built by its class methods, it is valid; built directly, it is checked here
        return Cycle.from_arrays(cycle.name, cycle.time_s, cycle.speed_mps, cycle.grade_rad, cycle.cold_start)
    if isinstance(cycle, (str, Path)) and str(cycle).endswith(".csv"):
        return Cycle.from_csv(cycle)
    if isinstance(cycle, str):
        return Cycle.builtin(cycle)
    raise CycleError(f"cycle: expected a Cycle, a built-in name or a .csv path (got {cycle!r})")
