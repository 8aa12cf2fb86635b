"""One design in detail: its figures and checks, its history over the cycle and its
fatigue life, for a design given directly or by its id in a sweep's output folder.

(Named ``inspection`` for the :class:`Inspection` it holds; a module ``inspect`` would be
shadowed by the ``rbla_sweep.inspect`` function.)"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import polars as pl

from . import _core, defaults
from ._core import ArgumentError
from .cycles import Cycle, resolve
from .design import ExtensionDesign, design_parameters, evaluate_design, row_design
from .fatigue import ANNUAL_KM, check_annual_km, life
from .inputs import whole
from .io import check_complete, read_metadata, rows_files
from .problem import problem_of

__all__ = ["Inspection", "inspect"]


@dataclass
class Inspection:
    """A design's figures (``design``: what :func:`rbla_sweep.evaluate_design` returns),
    its fatigue (damage per run of the cycle, life in runs, km and years) and its history
    (``trace``: one row per step with the spring's body stress)."""

    design: dict[str, Any]
    fatigue: dict[str, Any]
    trace: pl.DataFrame = field(repr=False)
    cycles: pl.DataFrame = field(repr=False)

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
    cycle: Cycle | str | None = None,
    vehicle: str | dict[str, Any] | None = None,
    model: str | None = None,
    policy: str | None = None,
    stress_model: str | None = None,
    safety_factor: float | None = None,
    annual_km: float = ANNUAL_KM,
    space: str | None = None,
) -> Inspection:
    """Evaluates one design in detail on one cycle. ``design`` is a design (an
    ExtensionDesign or a dict of parameters with ``spring_type``, or a run's row read back
    from its files) or a run's output folder with ``design_id`` (a fleet's: and the
    ``vehicle_index`` whose front holds it); from a folder the cycle (its first), vehicle,
    model options and space default to the run's own, else as
    :func:`rbla_sweep.problem`'s (the cycle: UDDS).

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> x = rs.inspect({"spring_type": "torsion"}, stress_model="static")
    >>> x.fatigue["damage_per_run"] >= 0, x.trace.height
    (True, 1369)
    """
    run: dict[str, Any] = {}
    if isinstance(design, (str, Path)):
        if design_id is None:
            raise ArgumentError("design_id: needed to pick a design from a sweep folder")
        design, run = _from_folder(Path(design), design_id, vehicle_index)
    elif design_id is not None or vehicle_index is not None:
        raise ArgumentError(f"{'design_id' if design_id is not None else 'vehicle_index'}: only with a run's folder")
    params = design_parameters(design)
    given = {"cycle": cycle, "vehicle": vehicle, "policy": policy, "model": model, "stress_model": stress_model,
             "safety_factor": safety_factor, "space": space}
    opts = {k: v if v is not None else run.get(k) for k, v in given.items()}
    opts["cycle"] = resolve(opts["cycle"] if opts["cycle"] is not None else defaults.CYCLE)  # one cycle
    p = problem_of(opts)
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
                      fatigue=fatigue, trace=trace, cycles=cycles)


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
