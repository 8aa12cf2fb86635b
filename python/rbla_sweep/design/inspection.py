"""One design in detail: its figures and checks, its history over the cycle and its
fatigue life, for a design given directly or by its id in a sweep's output folder.

(Named ``inspection`` for the :class:`Inspection` it holds; a module ``inspect`` would be
shadowed by the ``rbla_sweep.inspect`` function.)"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import polars as pl

from .. import _core
from .._core import ArgumentError
from ..problem.cycles import Cycle
from .designs import ExtensionDesign, design_parameters, evaluate_design, row_design
from .fatigue import ANNUAL_KM, check_annual_km, life
from ..inputs import whole
from ..io.files import check_complete, read_metadata, rows_files
from ..io.columns import empty, figure_of_merit
from ..problem.problem import PROBLEM_KEYS, Problem, ProblemKeywords, problem_of
from ..problem.vehicles import baseline

if TYPE_CHECKING:
    from typing_extensions import Unpack

__all__ = ["Inspection", "inspect", "fuel_steps", "sensitivity", "design_and_problem"]


@dataclass
class Inspection:
    """A design's figures (``design``: what :func:`rbla_sweep.evaluate_design` returns),
    its fatigue (damage per run of the cycle, life in runs, km and years) and its history
    (``trace``: one row per step with the spring's body stress)."""

    design: dict[str, Any]
    fatigue: dict[str, Any]
    trace: pl.DataFrame = field(repr=False)
    cycles: pl.DataFrame = field(repr=False)
    # under the physical model, each step's fuel power without and with the RBLA
    # (:func:`fuel_steps`); None under the thesis model, which burns no fuel
    fuel: pl.DataFrame | None = field(repr=False, default=None)

    @property
    def checks(self) -> pl.DataFrame:
        """Each feasibility check that applies to the design, as the core judges it: the
        value and limit of its worst condition and its signed margin (value − limit over the
        limit's size, sign set by the direction; clearances in units of the 5 mm gap):
        ≤ 0 passes, 0.2 is 20% over the limit."""
        rows = [(name, *figures) for name, figures in self.design["checks"].items()]
        return pl.DataFrame(rows, schema=["check", "value", "limit", "margin"], orient="row")


def inspect(
    design: ExtensionDesign | Mapping[str, Any] | str | Path,
    *,
    design_id: int | None = None,
    vehicle_index: int | None = None,
    annual_km: float = ANNUAL_KM,
    problem: Problem | None = None,
    **keywords: Unpack[ProblemKeywords],
) -> Inspection:
    """Evaluates one design in detail on one cycle, its problem's first. ``design`` is a
    design (an ExtensionDesign or a dict of parameters with ``spring_type``, or a run's row
    read back from its files) or a run's output folder with ``design_id`` (a fleet's: and
    the ``vehicle_index`` whose front holds it). The problem: a ``problem``, or its
    keywords, each not given the run's own (from a folder), else as
    :func:`rbla_sweep.problem`'s (no cycle: the vehicle's first duty cycle, else UDDS).

    Parameters
    ----------
    design
        A design, a run's row, or a run's output folder.
    design_id, vehicle_index
        From a folder: the design, and a fleet's vehicle whose front holds it.
    annual_km
        The distance a year the spring's life is counted in.
    problem
        The problem (:func:`rbla_sweep.problem`), instead of its keywords.
    **keywords
        :class:`rbla_sweep.problem.problem.ProblemKeywords`: the problem's keywords.

    Returns
    -------
    Inspection
        The design's figures, its fatigue, its trace step by step, its stress cycles and
        (physical model) its fuel with and without it.

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> x = rs.inspect({"spring_type": "torsion"}, stress_model="static")
    >>> x.fatigue["damage_per_run"] >= 0, x.trace.height
    (True, 1369)
    """
    params, p, run = design_and_problem(design, design_id, vehicle_index, keywords, problem)
    annual = check_annual_km(annual_km)
    cyc = p.cycles[0]
    figures = evaluate_design(params, problem=p)
    t = params["spring_type"]
    own = {k: v for k, v in params.items() if k != "spring_type"}
    f = _core.Design(t, own, p.context).fatigue()
    damage = f["damage"]
    fatigue = {
        **life(max(damage), cyc.distance_m, annual),
        "body_damage_per_run": damage[0],
        "hook_damage_per_run": damage[1] if len(damage) > 1 else None,
        "annual_km": annual,
        "cycle_distance_m": cyc.distance_m,
        "counted_cycles": float(np.sum(f["cycles"]["count"])),
        "max_stress_pa": float(np.max(f["stress_pa"], initial=0.0)),
    }
    # the same steps as the run's kernel (its road load, if the physical model)
    trace = pl.DataFrame({
        "time_s": cyc.time_s[1:], "speed_mps": cyc.speed_mps[1:], "theta_rad": f["theta_rad"],
        "mode": np.array(["idle", "rb", "la"])[f["mode"]], "spring_energy_j": f["spring_energy_j"],
        "stress_pa": f["stress_pa"],
    })
    cycles = pl.DataFrame({"range_pa": f["cycles"]["range"], "mean_pa": f["cycles"]["mean"], "count": f["cycles"]["count"]})
    return Inspection(design={**figures, "spring_type": t, "design_id": run.get("design_id")},
                      fatigue=fatigue, trace=trace, cycles=cycles, fuel=fuel_steps(p, figures))


def design_and_problem(design: Any, design_id: int | None, vehicle_index: int | None, given: Mapping[str, Any],
                       problem: Problem | None = None) -> tuple[dict[str, Any], Problem, dict[str, Any]]:
    """A design (or a run folder's ``design_id``, a fleet's of ``vehicle_index``) with its
    full parameters, the problem it is looked at in on one cycle, its first (``problem``,
    or the ``given`` keywords, else the run's own, else :func:`rbla_sweep.problem`'s), and
    what the run recorded."""
    run: dict[str, Any] = {}
    if isinstance(design, (str, Path)):
        if design_id is None:
            raise ArgumentError("design_id: needed to pick a design from a run's folder")
        design, run = _from_folder(Path(design), design_id, vehicle_index)
    elif design_id is not None or vehicle_index is not None:
        raise ArgumentError(f"{'design_id' if design_id is not None else 'vehicle_index'}: only with a run's folder")
    params = design_parameters(design)
    if problem is not None:
        p = problem_of(problem, given)
    else:
        p = problem_of(None, {**{k: run.get(k) for k in PROBLEM_KEYS}, **{k: v for k, v in given.items() if v is not None}})
    # its first cycle; a problem of one cycle is kept whole, its core context with it
    return params, p if len(p.cycles) == 1 else replace(p, cycles=p.cycles[:1]), run


def sensitivity(params: Mapping[str, Any], p: Problem, objective: str | None = None, points: int = 15) -> pl.DataFrame:
    """How ``objective`` (default the model's figure of merit) responds to each of the
    design's numeric parameters, one at a time over its range in the problem's space (log
    where the space is; counts whole), the others held: a row per design evaluated through
    the core (:func:`rbla_sweep.evaluate`), with the parameter, its value and the
    design's, whether its axis is log, the objective and feasibility."""
    from .evaluation import evaluate
    from ..space.dimensions import NAMED, default_rope

    points = whole("points", points, 2, 1000)
    t = params["spring_type"]
    space = p.type_spaces()[t]
    params = {**{k: x for k, x in default_rope(p.space).items() if k in space}, **params}  # a drum's rope, if not given
    objective = objective or figure_of_merit(empty(p.names, p.model).columns, p.model)
    rows, tags = [], []
    for name, d in space.items():
        if name in NAMED or d.values is not None:
            continue
        lo, hi = min(d.lo, float(params[name])), max(d.hi, float(params[name]))
        values = np.geomspace(lo, hi, points) if d.log and lo > 0 else np.linspace(lo, hi, points)
        values = np.append(values, float(params[name]))  # the design's own, on every panel
        values = np.unique(np.round(values) if d.integer else values)
        for v in values:
            rows.append({**{k: params[k] for k in space}, name: int(v) if d.integer else float(v)})
            tags.append((name, float(v), bool(d.log)))
    if not rows:
        raise ArgumentError("sensitivity: the design has no numeric parameter to vary")
    table = evaluate(pl.DataFrame([{"spring_type": t, **r} for r in rows], infer_schema_length=None), problem=p,
                     columns=[objective, "feasible"])
    return pl.DataFrame({"spring_type": t, "parameter": [n for n, _, _ in tags], "value": [v for _, v, _ in tags],
                         "design_value": [float(params[n]) for n, _, _ in tags], "log": [g for _, _, g in tags],
                         objective: table[objective], "feasible": table["feasible"]})


def fuel_steps(p: Problem, figures: Mapping[str, Any]) -> pl.DataFrame | None:
    """Each step of the problem's first cycle (its end's time and its length): the base
    vehicle's fuel power and the vehicle's with the RBLA, W, as the model totals them (docs/model.md section 7): the
    heavier vehicle's fuel, less the launch-assist work at the wheel times each step's
    marginal fuel, spread over the first joules of each run of traction as
    ``fuel::LaunchMargin`` spreads them (each engagement's share of the net LA work).
    Their sums are the base's and the design's fuel, the second within the mass table's
    interpolation (rust/core/src/vehicle/fuel.rs). None under the thesis model."""
    if p.model != "physical":
        return None
    cyc = p.cycles[0]
    base = baseline(p.vehicle, cyc, per_step=True)
    heavy = baseline(p.vehicle, cyc, mass_kg=float(p.vehicle["mass_kg"]) + figures["rbla_mass_kg"], per_step=True)
    work, marginal = base["step_wheel_work_j"], base["step_marginal"]
    net = max(0.0, float(figures["e_la_net_j"]))
    per_engagement = net / max(1, int(figures["n_la_engagements"]))
    first = np.zeros_like(work)  # each step's joules among its run's first per_engagement
    left = 0.0
    for i, w in enumerate(work):
        if w > 0 and (i == 0 or work[i - 1] <= 0):
            left = per_engagement  # a run of traction starts
        if w > 0:
            first[i] = min(w, left)
            left -= first[i]
    weight = marginal * first
    saved = net * weight / first.sum() if first.sum() > 0 else np.zeros_like(work)
    dt = np.diff(cyc.time_s)
    return pl.DataFrame({"time_s": cyc.time_s[1:], "step_s": dt, "base_fuel_w": base["step_fuel_j"] / dt,
                         "rbla_fuel_w": (heavy["step_fuel_j"] - saved) / dt})


def _from_folder(folder: Path, design_id: int, vehicle_index: int | None = None) -> tuple[dict[str, Any], dict[str, Any]]:
    """A design of a finished sweep, search or fleet and the run's problem: its rows in
    designs/, else its front (a search's refined front; a fleet's vehicle's front, by
    ``vehicle_index``); the cycle as the run recorded it."""
    fleet = (folder / "fleet.parquet").exists()
    if fleet != (vehicle_index is not None):
        raise ArgumentError(f"vehicle_index: {'needed to pick a vehicle of the fleet' if fleet else 'only with a fleet'}"
                            f" in {str(folder)!r}")
    if fleet:
        check_complete(folder)
        files = [folder / "fronts" / f"vehicle-{whole('vehicle_index', vehicle_index, 0, 10**9):06d}.parquet"]
        if not files[0].exists():
            raise ArgumentError(f"vehicle_index: {vehicle_index} is not a vehicle of the fleet in {str(folder)!r}")
    else:
        files = [*rows_files(folder), folder / "pareto.parquet", folder / "optimized.parquet"]
    if not any(p.exists() for p in files):
        raise ArgumentError(f"{str(folder)!r}: no designs/, pareto.parquet, optimized.parquet or fleet.parquet "
                            "(not a sweep's, a search's or a fleet's output folder)")
    check_complete(folder)
    for p in files:
        if not p.exists():
            continue
        rows = pl.scan_parquet(p).filter(pl.col("design_id") == design_id).collect()
        if rows.height:
            meta = read_metadata(p)
            params = row_design(rows.row(0, named=True))
            model = meta.get("model", {})
            records = meta.get("cycle_records")
            cycle = Cycle.from_record(records[0]) if isinstance(records, list) and records else meta.get("cycle")
            run = {"cycle": cycle, "vehicle": meta.get("vehicle"), "policy": model.get("policy"),
                   "model": model.get("model"),
                   "stress_model": model.get("stress_model"), "safety_factor": model.get("safety_factor"),
                   "space": meta.get("space"), "design_id": design_id}
            return params, {k: v for k, v in run.items() if v is not None}
    if fleet:
        ids = pl.read_parquet(files[0], columns=["design_id"])["design_id"].head(5).to_list()
        raise ArgumentError(f"design_id: {design_id} is not on vehicle {vehicle_index}'s front in {str(folder)!r} "
                            f"(its design_ids: {', '.join(map(str, ids))}, ...)")
    raise ArgumentError(f"design_id: {design_id} is not in {str(folder)!r} (a run kept with --keep pareto or feasible "
                        "holds only those designs)")
