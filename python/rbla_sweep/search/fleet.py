"""Fleets: vehicles as a dimension. For each vehicle of a fleet, the
problem built for it (its cycles given, or its duty cycles; the space sized to it under the
physical model), an :func:`rbla_sweep.optimize` of N evaluations with the same seed, and one
row of what it gains: who it is, its baseline, the braking energy its cycles offer, the best
design of each objective and the knee of its front (the most fuel saved per kg of RBLA).

The fronts are one file per vehicle, ``fronts/vehicle-NNNNNN.parquet`` (NNNNNN: its index in
the fleet), each with a ``vehicle`` column: each is written when its vehicle finishes, which
is what ``resume`` keys on (a front whose settings match is read, not searched again). Each
has the columns of its own vehicle's cycles: read them as one table with
``pl.concat([pl.read_parquet(p) for p in paths], how="diagonal_relaxed")`` (DuckDB:
``read_parquet('DIR/fronts/*.parquet', union_by_name = true)``). ``fleet.parquet`` is
written last, then ``complete.json``.
"""

from __future__ import annotations

import hashlib
import json
from concurrent.futures import ThreadPoolExecutor
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import polars as pl

from .. import _core
from .._core import ArgumentError
from ..problem.car_list import MEASURED, test_car_row, test_car_vehicle, test_cars
from ..io.columns import empty, figure_of_merit
from ..io.files import atomic, clear_parts, file_metadata, provenance, publish, read_metadata, take_folder, write_parquet
from .optimize import _evals, optimize, plan
from ..problem.problem import ModelKeywords, Problem, problem
from ..space.dimensions import Dimension
from ..sweep.run import resolve_objectives
from ..inputs import out_folder, progress_callback, user_file
from ..inputs import seed as check_seed
from ..problem.vehicles import DUTY_CYCLES, baseline, resolve_vehicle, vehicles

if TYPE_CHECKING:
    from typing_extensions import Unpack

# the problem's keywords a fleet takes: all but the vehicle
MODEL_KEYS: tuple[str, ...] = tuple(ModelKeywords.__annotations__)

__all__ = ["fleet", "FleetResult", "Member", "members", "ranked_by", "saving_of", "search_front", "FLEETS"]

# the fleets named by a word: every preset, every buildable car of the shipped Test Car List
FLEETS = ("presets", "testcars")
FRONTS = "fronts"
# vehicles searched at once in one process (measured: see docs/fleet.md, throughput)
SEARCHES_AT_ONCE = 4


@dataclass(frozen=True)
class Member:
    """One vehicle of a fleet: its index in the fleet, the vehicle, and who it is."""

    index: int
    vehicle: dict[str, Any]
    make: str | None = None
    model: str | None = None
    vehicle_class: str | None = None
    measured_udds_mpg: float | None = None


@dataclass
class FleetResult:
    """A fleet run: one row per vehicle (``table``), every vehicle's front with a ``vehicle``
    column (``fronts``), the rows that could not be built (``skipped``: row, name, reason)
    and the summary."""

    table: pl.DataFrame
    fronts: pl.DataFrame
    skipped: list[dict[str, Any]]
    summary: dict[str, Any]


def _number(x: Any) -> float | None:
    return float(x) if isinstance(x, (int, float)) and not isinstance(x, bool) and x == x and x > 0 else None


def _from_list(cars: pl.DataFrame, source: str) -> tuple[list[Member], list[dict[str, Any]]]:
    """Each buildable row of a Test Car List as a member; the others skipped, with why."""
    kept: list[Member] = []
    skipped: list[dict[str, Any]] = []
    for i, row in enumerate(cars.iter_rows(named=True)):
        try:
            v = test_car_vehicle(row)
        except ArgumentError as e:
            skipped.append({"row": i, "name": f"{row.get('make')} {row.get('model')}", "reason": str(e)})
            continue
        kept.append(Member(len(kept), v, row.get("make"), row.get("model"), row.get("vehicle_type"),
                           _number(row.get(MEASURED["udds"]))))
    if not kept:
        raise ArgumentError(f"vehicles: no row of {source} can be built as a vehicle ({len(skipped)} skipped; "
                            f"the first: {skipped[0]['reason'] if skipped else 'the file has no rows'})")
    return kept, skipped


def members(vehicles_: str | Sequence[str | Mapping[str, Any]]) -> tuple[list[Member], list[dict[str, Any]]]:
    """The vehicles of a fleet and the rows skipped: "presets" (every preset), "testcars"
    (every buildable car of the shipped Test Car List), a FILE.csv in that list's format,
    or names (a comma-separated string or a list: presets, ``testcar:...``, vehicle TOMLs,
    or vehicle dicts), each of which must build."""
    if isinstance(vehicles_, str) and vehicles_ == "presets":
        return [_named(i, n) for i, n in enumerate(vehicles())], []
    if isinstance(vehicles_, str) and vehicles_ == "testcars":
        return _from_list(test_cars(), "the shipped Test Car List")
    if isinstance(vehicles_, str) and vehicles_.lower().endswith(".csv"):
        path = user_file(vehicles_, "vehicles: a Test Car List file")
        try:
            cars = pl.read_csv(path, infer_schema_length=None)
        except (OSError, pl.exceptions.PolarsError) as e:
            raise ArgumentError(f"vehicles: cannot read {vehicles_!r} as CSV ({e})") from None
        missing = [c for c in ("make", "model") if c not in cars.columns]
        if missing:
            raise ArgumentError(f"vehicles: {vehicles_!r} has no column {missing[0]!r} (not a Test Car List)")
        return _from_list(cars, repr(vehicles_))
    if not isinstance(vehicles_, (str, Sequence)):
        raise ArgumentError(f"vehicles: {', '.join(FLEETS)}, a FILE.csv or vehicle names (got {vehicles_!r:.60})")
    names = [n.strip() for n in vehicles_.split(",")] if isinstance(vehicles_, str) else list(vehicles_)
    if not names or any(isinstance(n, str) and not n for n in names) or \
            not all(isinstance(n, (str, Mapping)) for n in names):
        raise ArgumentError(f"vehicles: {', '.join(FLEETS)}, a FILE.csv or vehicle names (got {vehicles_!r:.60})")
    return [_named(i, n) for i, n in enumerate(names)], []


def _named(i: int, name: str | Mapping[str, Any]) -> Member:
    """Member ``i`` of a fleet given by name, who it is as the list's own members say it: a
    preset's class, a measured car's make, model, class and measured mpg (a TOML or a dict:
    its vehicle alone)."""
    v = resolve_vehicle(name)
    if isinstance(name, str) and name in vehicles():
        return Member(i, v, vehicle_class="heavy-duty" if name in DUTY_CYCLES else "light-duty")
    if isinstance(name, str) and name.startswith("testcar:"):
        row = test_car_row(name)
        return Member(i, v, row.get("make"), row.get("model"), row.get("vehicle_type"), _number(row.get(MEASURED["udds"])))
    return Member(i, v)


def _key(settings: Mapping[str, Any], p: Problem) -> str:
    """What a vehicle's front depends on: the run's settings, the traces its cycles hold
    (their arrays, not the names or paths they were given by) and the vehicle as resolved."""
    content = {"settings": {k: v for k, v in settings.items() if k != "cycle"},
               "cycles": [c.fingerprint for c in p.cycles], "vehicle": p.vehicle}
    text = json.dumps(content, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


# the columns that measure what a design gains (each cycle's, or combined over UDDS and HWFET)
_SAVINGS = ("fuel_saved_pct", "mpg_gain_pct")
# the kinds of the columns a row may leave null: who the vehicle is (a preset has no make),
# what its best design is (no design saves)
_KINDS = {"make": pl.String, "model": pl.String, "vehicle_class": pl.String, "measured_udds_mpg": pl.Float64,
          "spring_type": pl.String, "material": pl.String, "rbla_mass_kg": pl.Float64, "recovered_share": pl.Float64,
          "knee_saved_per_kg": pl.Float64, "converged": pl.Boolean, "spread_pct": pl.Float64}


def saving_of(objectives: Sequence[tuple[str, str]], p: Problem) -> str:
    """The column a fleet ranks its vehicles by, what a design gains: the first objective
    that maximises a saving, else the model's own figure of merit (a fleet whose first
    objective is the mass still says which vehicles gain, and by how much)."""
    for col, sense in objectives:
        if sense == "max" and col.startswith(_SAVINGS):
            return col
    return figure_of_merit(empty(p.names, p.model).columns, p.model)


def ranked_by(table: pl.DataFrame) -> str:
    """The column of ``fleet.parquet`` its vehicles are ranked by (a fleet written before
    rows named their ``saving``: its first objective)."""
    if not table.height:
        return "fuel_saved_pct"
    return table["saving"][0] if "saving" in table.columns else table["objective"][0]


def _pick(row: Mapping[str, Any], cols: Sequence[str]) -> dict[str, Any]:
    """What a fleet row says of one design: its type, material and parameters, and the
    columns ``cols`` (the first objective, the saving, RBLA mass and recovered share)."""
    t = row["spring_type"]
    return {"spring_type": t, "material": row.get("material"), **{k: row[k] for k in _core.spring_parameters(t)},
            **{c: row.get(c) for c in cols}}


def _row(m: Member, p: Problem, front: pl.DataFrame, objectives: list[tuple[str, str]]) -> dict[str, Any]:
    """One vehicle's row of ``fleet.parquet``: the best design of the first objective (in
    its sense) among those that save, each objective's best, and the knee."""
    base = [baseline(p.vehicle, c) for c in p.cycles]
    fuel_j, metres = sum(b["fuel_j"] for b in base), sum(b["distance_m"] for b in base)
    # the braking kinetic energy its cycles offer per kg, per km (as rbla-sweep cycles lists it)
    per_kg = sum(c.braking_ke_per_kg for c in p.cycles) / (metres / 1e3)
    mpg = metres / sum(b["distance_m"] / b["mpg"] for b in base)  # its cycles' distance over their fuel
    first, sense = objectives[0]
    saving = saving_of(objectives, p)
    cols = list(dict.fromkeys([first, saving, "rbla_mass_kg", "recovered_share"]))
    row: dict[str, Any] = {
        "vehicle_index": m.index, "vehicle": p.vehicle["name"], "make": m.make, "model": m.model,
        "vehicle_class": m.vehicle_class, "test_weight_kg": float(p.vehicle["mass_kg"]),
        "measured_udds_mpg": m.measured_udds_mpg, "cycles": ",".join(p.names), "space": p.space,
        "baseline_mpg": mpg, "baseline_fuel_j_per_km": fuel_j / metres * 1e3,
        "braking_j_per_km": per_kg * float(p.vehicle["mass_kg"]),
        # the most of any of its cycles' time it cannot follow (vehicles.shortfall)
        "cannot_follow_share": max((x["share"] for x in p.cannot_follow.values()), default=0.0),
        "front": front.height, "objective": first, "sense": sense, "saving": saving,
        **dict.fromkeys(["spring_type", "material", *cols]),
    }
    gains = front.filter(pl.col(saving).is_not_nan() & (pl.col(saving) > 0) & pl.col(first).is_not_nan()) \
        if front.height else front
    best = gains.sort(first, descending=sense == "max").row(0, named=True) if gains.height else None
    for key, value in (_pick(best, cols) if best else {}).items():
        row[key if key in row else f"best_{key}"] = value
    for col, s in objectives:
        rows = front.filter(pl.col(col).is_not_nan()) if front.height else front
        pick = rows.sort(col, descending=s == "max").row(0, named=True) if rows.height else None
        row[f"best_by_{col}"] = _pick(pick, cols) if pick else None
    knee = (gains.with_columns(per_kg=pl.col(saving) / pl.col("rbla_mass_kg")).sort("per_kg", descending=True)
            .row(0, named=True) if gains.height else None)
    row["knee"] = _pick(knee, cols) if knee else None
    row["knee_saved_per_kg"] = knee[saving] / knee["rbla_mass_kg"] if knee else None
    return row


def _table(rows: list[dict[str, Any]]) -> pl.DataFrame:
    """The fleet's rows as one table, the columns every row has typed even where every
    value is null (no vehicle saves)."""
    table = pl.DataFrame(rows, infer_schema_length=None)
    numbers = {c for r in rows for c in (r["objective"], r["saving"])}
    kinds = {**_KINDS, **dict.fromkeys(numbers, pl.Float64)}
    return table.with_columns(pl.col(c).cast(k) for c, k in kinds.items() if c in table.columns and table[c].dtype == pl.Null)


def fleet(
    vehicles: str | Sequence[str | Mapping[str, Any]] = "presets",
    *,
    evals: int | float = 1e5,
    seed: int = 0,
    objectives: Sequence[tuple[str, str]] | None = None,
    params: dict[str, Dimension] | None = None,
    out: str | Path | None = None,
    resume: bool = False,
    client: Any = None,
    progress: Callable[[int, int], None] | None = None,
    overwrite: bool = False,
    **keywords: Unpack[ModelKeywords],
) -> FleetResult:
    """Which vehicles gain most from an RBLA: for each vehicle of ``vehicles`` (see
    :func:`members`) an optimize of ``evals`` evaluations (the same ``seed`` for every one;
    the problem's other keywords, :class:`rbla_sweep.problem.problem.ModelKeywords`, as
    :func:`rbla_sweep.problem`'s: no cycle, each vehicle's duty cycles, else UDDS). With ``out``: ``out/fleet.parquet``, ``out/fronts/`` and
    ``out/complete.json`` (a folder holding another kind of run refused unless ``overwrite``,
    as :func:`rbla_sweep.grid`); ``resume`` reads the fronts already written for the same
    settings instead of searching again. ``client``: a Dask client, one task per vehicle
    (the same table). ``progress(done, total)`` counts vehicles.

    Parameters
    ----------
    vehicles
        "presets", "testcars", a Test Car List CSV path, a comma-separated list or a
        sequence of vehicles (names or dicts).
    evals, seed, objectives, params
        Each vehicle's search, as :func:`rbla_sweep.optimize`'s.
    out, resume, overwrite
        The output folder; resume its fronts; take a folder holding another kind of run.
    client
        A Dask client: one task per vehicle.
    progress
        A callable (done, total) of vehicles.
    **keywords
        :class:`rbla_sweep.problem.problem.ModelKeywords`: the problem's keywords but the vehicle.

    Returns
    -------
    FleetResult
        A row per vehicle (its best design, its saving, how converged), the rows skipped
        and why, the summary.

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> f = rs.fleet("midsize-sedan,city-bus", evals=6_000)
    >>> f.table["vehicle"].to_list(), f.table["front"].min() > 0
    (['midsize-sedan', 'city-bus'], True)
    """
    total = _evals(evals)
    check_seed(seed)
    if not isinstance(resume, bool):
        raise ArgumentError(f"resume: True or False (got {resume!r:.40})")
    out, progress = out_folder(out), progress_callback(progress)
    if resume and out is None:
        raise ArgumentError("resume: needs out (the folder whose fronts are resumed)")
    unknown = [k for k in keywords if k not in MODEL_KEYS]
    if unknown:
        raise ArgumentError(f"{unknown[0]}: not a keyword of a fleet (its vehicles are its first argument; the "
                            f"problem's other keywords: {', '.join(MODEL_KEYS)})")
    ms, skipped = members(vehicles)
    kw = {k: keywords[k] for k in MODEL_KEYS if keywords.get(k) is not None}  # type: ignore[literal-required]
    problems = [problem(vehicle=m.vehicle, **kw) for m in ms]  # every vehicle checked before any runs
    objs = [resolve_objectives(objectives, empty(p.names, p.model), p.model) for p in problems]
    for p in problems:  # and every search's space, before the folder is taken
        plan(p, params)
    settings = {"evals": total, "seed": seed, "objectives": objectives, "params": repr(params), **kw,
                "version": _core.__version__}
    lock = take_folder(out, "fleet", FRONTS, overwrite=overwrite) if out is not None else None
    search = (total, seed, params, objectives, kw)
    found: dict[int, pl.DataFrame] = {}
    converged: dict[int, dict[str, Any]] = {}
    try:
        if out is not None and not resume:  # an earlier run's fronts must not mix with this one's
            clear_parts(out, f"{FRONTS}/")
        pending = []
        for m, p in zip(ms, problems):
            key = _key(settings, p)
            prior = _resumed(_front_path(out, m), key, p) if resume and out is not None else None
            if prior is not None:
                found[m.index], converged[m.index] = prior
            else:
                pending.append((m, p, key))
        done = len(found)
        if progress is not None and done:
            progress(done, len(ms))
        for m, p, key, (front, conv) in _searched(pending, search, client):
            front = front.with_columns(pl.lit(m.index).alias("vehicle_index"), pl.lit(p.vehicle["name"]).alias("vehicle"))
            if out is not None:
                _write(_front_path(out, m), front, {"fleet_key": key, "vehicle_index": m.index, "vehicle": p.vehicle["name"],
                                                    "convergence": conv, **p.run_metadata(kind="fleet-front")})
            found[m.index] = front
            converged[m.index] = conv
            done += 1
            if progress is not None:
                progress(done, len(ms))
        fronts = [found[m.index] for m in ms]
        rows = [{**_row(m, p, f, o), **converged[m.index]} for m, p, f, o in zip(ms, problems, fronts, objs)]
        table = _table(rows)
        judged = [c["converged"] for c in converged.values() if c["converged"] is not None]
        summary = {"vehicles": len(ms), "skipped": len(skipped), "evaluations_per_vehicle": total, "seed": seed,
                   "converged": sum(judged), "judged": len(judged), **_best_vehicles(table)}
        if out is not None:
            meta = {"tool": "rbla-sweep", **provenance(), "kind": "fleet", "settings": settings,
                    "skipped": skipped}
            written = {_front_path(out, m).name for m in ms}
            for other in (out / FRONTS).glob("vehicle-*.parquet"):  # an earlier fleet's, beyond this one
                if other.name not in written:
                    other.unlink()
            _write(out / "fleet.parquet", table, meta, summary)
            publish(out, ["fleet.parquet", f"{FRONTS}/"])
    finally:
        if lock is not None:
            lock.release()
    return FleetResult(table, pl.concat(fronts, how="diagonal_relaxed") if fronts else pl.DataFrame(), skipped, summary)


def _front_path(out: Path, m: Member) -> Path:
    return out / FRONTS / f"vehicle-{m.index:06d}.parquet"


def search_front(vehicle: dict[str, Any], search: tuple[Any, ...]) -> tuple[pl.DataFrame, dict[str, Any]]:
    """One vehicle's front where a Dask task runs: its problem built again and searched."""
    return _front(problem(vehicle=vehicle, **search[-1]), search)


def _front(p: Problem, search: tuple[Any, ...]) -> tuple[pl.DataFrame, dict[str, Any]]:
    """The front of the search ``search`` (evaluations, seed, params, objectives, the
    problem's keywords) of problem ``p``, and how converged its headline answer is (the
    summary's ``headline``)."""
    total, seed, params, objectives, _ = search
    # one breeding thread: searches run side by side (SEARCHES_AT_ONCE here, a Dask
    # worker's tasks), and more only contend for the GIL (docs/fleet.md, throughput)
    r = optimize(total, problem=p, seed=seed, params=params, objectives=objectives, fatigue=False, breeding_threads=1)
    return r.pareto, _convergence(r.summary.get("headline"))


def _convergence(headline: Mapping[str, Any] | None) -> dict[str, Any]:
    """What a fleet row says of its search's convergence: the headline islands' spread and
    whether it is within the tolerance (None where the search had no headline phase)."""
    h = headline or {}
    return {"converged": h.get("converged"), "spread_pct": h.get("spread_pct")}


def _searched(pending: list[tuple[Member, Problem, str]], search: tuple[Any, ...],
              client: Any) -> Iterator[tuple[Member, Problem, str, pl.DataFrame]]:
    """Each pending vehicle with its front: in this process in fleet order, or one Dask task
    per vehicle in the order they finish (the same fronts: a search depends on its vehicle
    and settings alone)."""
    if client is None:
        # several searches at once: one's Python (breeding, its front) runs while another's
        # designs are in the core, which releases the GIL; each search is its own (its own
        # context and random streams), so the fronts do not depend on it
        try:
            with ThreadPoolExecutor(max_workers=SEARCHES_AT_ONCE, thread_name_prefix="rbla-fleet") as pool:
                futures = [pool.submit(_front, p, search) for _, p, _ in pending]
                try:
                    for (m, p, key), fut in zip(pending, futures):
                        yield m, p, key, fut.result()
                except BaseException:  # stopped: what has not started does not start, and
                    for fut in futures:  # what runs stops at its next call into the core (only
                        fut.cancel()     # this thread sees the signal)
                    _core.stop_all(True)
                    raise
        finally:
            _core.stop_all(False)
        return
    from distributed import as_completed

    tasks = {client.submit(search_front, p.vehicle, search, key=f"rbla-fleet-{key}-{m.index}", retries=3,
                           pure=False): (m, p, key) for m, p, key in pending}
    try:
        for task in as_completed(tasks):
            yield (*tasks[task], task.result())
    except BaseException:
        client.cancel(list(tasks))
        raise


def _best_vehicles(table: pl.DataFrame) -> dict[str, Any]:
    """The five vehicles whose best design (in the first objective, ``objective``) gains
    most (``gain_most``: each one's saving, in the column ``saving`` names, and the mass;
    not a run's ``best``, which holds the best design of each objective)."""
    if not table.height:
        return {"objective": None, "saving": None, "gain_most": []}
    first, saving = [table["objective"][0], table["sense"][0]], table["saving"][0]
    top = table.filter(pl.col(saving).is_not_null()).sort(saving, descending=True).head(5)
    return {"objective": first, "saving": saving,
            "gain_most": [{"vehicle": r["vehicle"], saving: r[saving], "rbla_mass_kg": r["rbla_mass_kg"]}
                     for r in top.iter_rows(named=True)]}


def _resumed(path: Path, key: str, p: Problem) -> tuple[pl.DataFrame, dict[str, Any]] | None:
    """A vehicle's front written for the same settings and holding every column of problem
    ``p``'s rows, with its search's convergence, else None (it is searched again)."""
    if not path.exists():
        return None
    try:
        meta = read_metadata(path)
        if meta.get("fleet_key") != key:
            return None
        front = pl.read_parquet(path)
    except (ArgumentError, OSError, pl.exceptions.PolarsError):
        return None
    schema = {**empty(p.names, p.model).schema, "vehicle_index": pl.Int32, "vehicle": pl.String}
    if any(c not in front.columns or front.schema[c] != kind for c, kind in schema.items()):
        return None  # altered since it was written
    return front, _convergence(meta.get("convergence"))


def _write(path: Path, table: pl.DataFrame, metadata: dict[str, Any], summary: dict[str, Any] | None = None) -> None:
    """``table`` to ``path`` through a temporary name, with the run ``metadata``."""
    with atomic(path) as tmp:
        write_parquet(tmp, table, file_metadata(metadata, summary), file=path.name)
