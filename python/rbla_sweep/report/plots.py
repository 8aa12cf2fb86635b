"""Pictures of a sweep (matplotlib, no display needed): the Pareto front in two objectives
over the faint cloud of feasible designs, by spring type; one design's behaviour over the
cycle. Functions return the Figure, so notebooks show it and scripts save it."""

from __future__ import annotations

import textwrap

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")  # files and notebooks; never a window

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import polars as pl  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from .._core import ArgumentError  # noqa: E402
from ..search.fleet import FleetResult, ranked_by  # noqa: E402
from ..io.files import check_complete, front_file, read_metadata, rows_files  # noqa: E402
from ..space.dimensions import SPRING_TYPES  # noqa: E402
from ..sweep.run import SweepResult  # noqa: E402

__all__ = ["pareto_figure", "inspect_figure", "fleet_figure", "trace_figure", "sensitivity_figure", "convergence_figure",
           "calibration_figure", "LABELS"]

# Axis labels with units for the columns one plots most.
LABELS = {
    "mpg_gain_pct": "thesis metric: mpg gain (%)",
    "fuel_saved_pct": "fuel saved (%)",
    "fuel_saved_pct_combined": "fuel saved, EPA combined (%)",
    "rbla_mass_kg": "RBLA mass (kg)",
    "spring_mass_kg": "spring mass (kg)",
    "spring_length_m": "spring package length (m)",
    "e_la_j": "launch-assist energy at the wheel (J)",
    "energy_density_j_per_kg": "stored energy per kg of spring (J/kg)",
    "phys_mpg": "fuel economy (mpg)",
}
COLORS = dict(zip(SPRING_TYPES, ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd")))
MARKERS = ("o", "s", "^", "D", "v")  # the spring types' where colour is a scale
THESIS_GAIN_PCT = 100 * (29.7 / 27.4 - 1)  # Nieman (2014): 27.4 -> 29.7 mpg
CLOUD_ROWS = 50_000


def _label(col: str) -> str:
    return LABELS.get(col, col)


def _load(source: Any) -> tuple[pl.DataFrame, pl.DataFrame | None, dict[str, Any]]:
    """(front, feasible cloud or None, metadata) from a SweepResult or an output folder (a
    sweep's, or an optimize run's: its refined front, no cloud)."""

    if isinstance(source, SweepResult):
        cloud = source.designs.filter(pl.col("feasible")) if source.designs is not None else None
        return source.pareto, cloud, {**source.metadata, "summary": source.summary}
    folder = Path(source)
    pareto = front_file(folder)
    files = [str(p) for p in rows_files(folder)]
    cloud = None
    if files:
        cloud = pl.scan_parquet(files).filter(pl.col("feasible")).collect()
    return pl.read_parquet(pareto), cloud, {**read_metadata(pareto), "summary": read_metadata(pareto, "summary")}


def pareto_figure(source: Any, *, x: str = "rbla_mass_kg", y: str | None = None, color: str | None = None) -> Figure:
    """The front of a sweep (an output folder, or a SweepResult: its cloud needs the rows in
    memory, i.e. a run without ``out``) in ``x`` and ``y`` (default:
    the run's first objective), coloured by ``color`` (default: the run's third objective
    where it has three or more, a colour scale with its bar, the spring types by marker;
    else the spring type), over a faint sample of the feasible designs; the thesis' +8.4%
    marked when the y axis is the thesis metric and it is in range.

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> fig = rs.pareto_figure(rs.grid(5_000))
    >>> fig.axes[0].get_xlabel()
    'RBLA mass (kg)'
    """
    front, cloud, meta = _load(source)
    objectives = [o[0] for o in meta.get("objectives", [["mpg_gain_pct"]])]
    y = y or objectives[0]
    if color is None:  # a third objective is not flattened away: it is the colour
        color = next((o for o in objectives[2:] if o not in (x, y)), "spring_type")
    for col in (x, y, color):
        if col not in front.columns:
            raise ArgumentError(f"plot: no column {col!r} in the front; columns: {', '.join(front.columns)}")
    fig, ax = plt.subplots(figsize=(7.5, 5.0), layout="constrained")
    if cloud is not None and cloud.height and {x, y} <= set(cloud.columns):  # fatigue columns: the front's only
        c = cloud.sample(min(cloud.height, CLOUD_ROWS), seed=0) if cloud.height > CLOUD_ROWS else cloud
        ax.scatter(c[x], c[y], s=3, color="0.8", alpha=0.35, lw=0, label="feasible designs", rasterized=True)
    if front.schema[color].is_numeric() and front.height:  # a scale, the types by marker
        scale = matplotlib.colors.Normalize(float(front[color].min()), float(front[color].max()))
        for (name,), group in sorted(front.group_by("spring_type"), key=lambda kv: str(kv[0][0])):
            marker = MARKERS[SPRING_TYPES.index(name)] if name in SPRING_TYPES else "o"
            points = ax.scatter(group[x], group[y], c=group[color], cmap="viridis", norm=scale, s=22, marker=marker,
                                edgecolor="k", lw=0.3, label=f"front: {name}", zorder=3)
        fig.colorbar(points, ax=ax, label=_label(color))
    else:
        for key, group in sorted(front.group_by(color), key=lambda kv: str(kv[0][0])):
            name = str(key[0])
            ax.scatter(group[x], group[y], s=18, color=COLORS.get(name), edgecolor="k", lw=0.3, label=f"front: {name}",
                       zorder=3)
    if y == "mpg_gain_pct":
        lo, hi = ax.get_ylim()
        if lo <= THESIS_GAIN_PCT <= hi:
            ax.axhline(THESIS_GAIN_PCT, color="k", ls="--", lw=0.8, zorder=2)
            ax.annotate("thesis design, +8.4% (Nieman 2014)", (ax.get_xlim()[1], THESIS_GAIN_PCT), ha="right",
                        va="bottom", fontsize=8)
    ax.set_xlabel(_label(x))
    ax.set_ylabel(_label(y))
    veh = meta.get("vehicle", {}).get("name", "?") if isinstance(meta.get("vehicle"), dict) else meta.get("vehicle")
    model = meta.get("model", {}).get("model", "thesis")
    ax.set_title(f"Pareto front: {veh}, {', '.join(meta.get('cycles', [meta.get('cycle', '?')]))}, {model} model",
                 fontsize=10)
    ax.grid(True, lw=0.3, alpha=0.5)
    if ax.get_legend_handles_labels()[1]:  # an empty front has nothing to name (no warning)
        ax.legend(fontsize=8, frameon=False)
    if front.height == 0:  # said on the picture, not left blank
        why = (meta.get("summary") or {}).get("empty", {}).get("message", "the front is empty")
        ax.text(0.5, 0.5, textwrap.fill(why, 60), transform=ax.transAxes, ha="center", va="center", fontsize=9)
    return fig


def inspect_figure(x: Any, *, zoom_s: float = 120.0) -> Figure:
    """One design's behaviour (an :class:`rbla_sweep.Inspection`): vehicle speed, spring
    wind-up with the mode of each step, spring energy with the cumulative energy recovered,
    and a ``zoom_s`` window around the fullest charge.

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> len(rs.inspect_figure(rs.inspect({"spring_type": "spiral"})).axes)  # 4 panels, one with a twin axis
    5
    """
    tr = x.trace
    t = tr["time_s"].to_numpy()
    energy = tr["spring_energy_j"].to_numpy()
    mode = tr["mode"].to_numpy()
    released = np.where(mode == "la", np.maximum(0.0, -np.diff(energy, prepend=0.0)), 0.0)
    recovered = np.cumsum(released * x.design.get("release_efficiency", 1.0))
    fig, axes = plt.subplots(4, 1, figsize=(8.0, 9.0), layout="constrained")
    ax_v, ax_th, ax_e, ax_z = axes
    ax_v.plot(t, tr["speed_mps"] * 3.6, color="k", lw=0.8, label="vehicle speed")
    ax_v.set_ylabel("speed (km/h)")
    ax_th.plot(t, tr["theta_rad"], color="0.3", lw=0.8, label="wind-up θ")
    for m, c in (("rb", "#1f77b4"), ("la", "#d62728")):
        sel = mode == m
        ax_th.scatter(t[sel], tr["theta_rad"].to_numpy()[sel], s=4, color=c, label=f"{m.upper()} steps", zorder=3)
    ax_th.set_ylabel("countershaft wind-up θ (rad)")
    ax_e.plot(t, energy / 1e3, color="#2ca02c", lw=0.8, label="spring energy")
    ax_e.plot(t, recovered / 1e3, color="#d62728", lw=1.0, label="cumulative energy returned")
    ax_e.set_ylabel("energy (kJ)")
    peak = int(np.argmax(energy)) if len(energy) else 0
    lo = max(0.0, t[peak] - zoom_s / 2) if len(t) else 0.0
    window = (t >= lo) & (t <= lo + zoom_s)
    ax_z.plot(t[window], tr["speed_mps"].to_numpy()[window] * 3.6, color="k", lw=0.8, label="speed")
    ax_z2 = ax_z.twinx()
    ax_z2.plot(t[window], energy[window] / 1e3, color="#2ca02c", lw=1.0, label="spring energy")
    ax_z.set_ylabel("speed (km/h)")
    ax_z2.set_ylabel("spring energy (kJ)")
    ax_z.set_title(f"{zoom_s:.0f} s around the fullest charge", fontsize=9)
    for ax in axes:
        ax.set_xlabel("time (s)")
        ax.grid(True, lw=0.3, alpha=0.5)
        ax.legend(fontsize=7, frameon=False, loc="upper left")
    d = x.design
    fig.suptitle(f"{d['spring_type']} spring, {d['material']}: {d['rbla_mass_kg']:.1f} kg RBLA, "
                 f"E_LA {d['e_la_j'] / 1e3:.1f} kJ on {d['cycle']}", fontsize=10)
    return fig


def fleet_figure(source: Any, *, color: str = "vehicle_class") -> Figure:
    """Which vehicles gain (a :class:`rbla_sweep.FleetResult` or a fleet's output folder):
    each vehicle's best saving in the first objective against its test weight and against
    the braking energy per km its cycles offer, coloured by ``color`` (``vehicle_class`` or
    ``spring_type``, or any column of ``fleet.parquet``).

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> fig = rs.fleet_figure(rs.fleet("city-bus", evals=3_000))
    >>> [ax.get_xlabel() for ax in fig.axes]
    ['test weight (kg)', 'braking energy its cycles offer (kJ/km)']
    """
    if isinstance(source, FleetResult):
        table = source.table
    else:
        folder = Path(source)
        if not (folder / "fleet.parquet").exists():
            raise ArgumentError(f"plot fleet: {str(folder)!r} has no fleet.parquet (not a fleet's output folder)")
        check_complete(folder)
        table = pl.read_parquet(folder / "fleet.parquet")
    if color not in table.columns:
        raise ArgumentError(f"plot fleet: no column {color!r} in fleet.parquet; columns: {', '.join(table.columns)}")
    y = ranked_by(table)
    fig, axes = plt.subplots(1, 2, figsize=(11.0, 4.5), layout="constrained", sharey=True)
    shown = table.filter(pl.col(y).is_not_null()) if y in table.columns else table.clear()
    for key, group in sorted(shown.group_by(color), key=lambda kv: str(kv[0][0])):
        name = str(key[0])
        for ax, x, scale in ((axes[0], "test_weight_kg", 1.0), (axes[1], "braking_j_per_km", 1e-3)):
            ax.scatter(group[x] * scale, group[y], s=16, color=COLORS.get(name), edgecolor="k", lw=0.3, label=name)
    axes[0].set_xlabel("test weight (kg)")
    axes[1].set_xlabel("braking energy its cycles offer (kJ/km)")
    axes[0].set_ylabel(_label(y))
    for ax in axes:
        ax.set_xscale("log")
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())  # the decades only: no crowded labels
        ax.axhline(0, color="0.5", lw=0.5)
        ax.grid(True, lw=0.3, alpha=0.5)
    if axes[0].get_legend_handles_labels()[1]:
        axes[0].legend(fontsize=8, frameon=False, title=color, title_fontsize=8)
    fig.suptitle(f"Best {y} of each vehicle ({table.height} vehicles, {shown.height} that gain)", fontsize=10)
    return fig


def trace_figure(x: Any) -> Figure:
    """One design over its cycle (an :class:`rbla_sweep.Inspection` under the physical
    model): the vehicle's speed, the spring's energy, and the fuel power without and with
    the RBLA with the fuel saved so far (:func:`rbla_sweep.design.inspection.fuel_steps`).

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> [ax.get_ylabel() for ax in rs.trace_figure(rs.inspect({"spring_type": "elastomer"})).axes][:3]
    ['speed (km/h)', 'spring energy (kJ)', 'fuel power (kW)']
    """
    if x.fuel is None:
        raise ArgumentError("plot trace: the thesis model burns no fuel (run it under --model physical)")
    tr, f = x.trace, x.fuel
    t = tr["time_s"].to_numpy()
    fig, (ax_v, ax_e, ax_f) = plt.subplots(3, 1, figsize=(8.0, 7.5), layout="constrained", sharex=True)
    ax_v.plot(t, tr["speed_mps"] * 3.6, color="k", lw=0.8)
    ax_v.set_ylabel("speed (km/h)")
    ax_e.plot(t, tr["spring_energy_j"] / 1e3, color="#2ca02c", lw=0.8)
    ax_e.set_ylabel("spring energy (kJ)")
    ax_f.plot(t, f["base_fuel_w"] / 1e3, color="0.5", lw=0.8, label="without the RBLA")
    ax_f.plot(t, f["rbla_fuel_w"] / 1e3, color="#d62728", lw=0.8, label="with it")
    ax_f.set_ylabel("fuel power (kW)")
    ax_s = ax_f.twinx()
    saved = np.cumsum(((f["base_fuel_w"] - f["rbla_fuel_w"]) * f["step_s"]).to_numpy()) / 1e6
    ax_s.plot(t, saved, color="#1f77b4", lw=1.0, label="fuel saved so far")
    ax_s.set_ylabel("fuel saved so far (MJ)")
    lines = ax_f.get_legend_handles_labels()[0] + ax_s.get_legend_handles_labels()[0]
    ax_f.legend(lines, [ln.get_label() for ln in lines], fontsize=7, frameon=False, loc="upper left")
    ax_f.set_xlabel("time (s)")
    for ax in (ax_v, ax_e, ax_f):
        ax.grid(True, lw=0.3, alpha=0.5)
    d = x.design
    fig.suptitle(f"{d['spring_type']} spring, {d['material']}: {d['fuel_saved_pct']:.2f} % fuel saved on {d['cycle']}, "
                 f"{d['rbla_mass_kg']:.1f} kg", fontsize=10)
    return fig


def sensitivity_figure(table: pl.DataFrame) -> Figure:
    """How the objective responds to each parameter around a design, one at a time (the
    table :func:`rbla_sweep.design.inspection.sensitivity` gives): a panel per parameter, the
    design marked, the designs that fail a check hollow.

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> from rbla_sweep.design.inspection import design_and_problem, sensitivity
    >>> params, p, _ = design_and_problem({"spring_type": "elastomer"}, None, None, {})
    >>> len(rs.sensitivity_figure(sensitivity(params, p, points=5)).axes) >= 6
    True
    """
    objective = next(c for c in table.columns if c not in ("spring_type", "parameter", "value", "design_value", "log",
                                                              "feasible"))
    params = list(dict.fromkeys(table["parameter"].to_list()))
    cols = min(4, len(params))
    rows = -(-len(params) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.0 * cols, 2.4 * rows), layout="constrained", squeeze=False)
    for ax, name in zip(axes.flat, params):
        part = table.filter(pl.col("parameter") == name).sort("value")
        ok, bad = part.filter(pl.col("feasible")), part.filter(~pl.col("feasible"))
        ax.plot(part["value"], part[objective], color="0.6", lw=0.6)
        ax.scatter(ok["value"], ok[objective], s=10, color="#1f77b4", zorder=3)
        ax.scatter(bad["value"], bad[objective], s=10, facecolor="none", edgecolor="#d62728", zorder=3)
        ax.axvline(part["design_value"][0], color="k", lw=0.6, ls="--")
        if part["log"][0]:
            ax.set_xscale("log")
            ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())  # the decades only
        ax.set_xlabel(name, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, lw=0.3, alpha=0.5)
    for ax in list(axes.flat)[len(params):]:
        ax.set_visible(False)
    fig.supylabel(_label(objective), fontsize=9)
    fig.suptitle(f"{objective} around the {table['spring_type'][0]} design (dashed), one parameter at a time; "
                 "hollow: fails a check", fontsize=9)
    return fig


def convergence_figure(folder: str | Path) -> Figure:
    """A search's convergence (an optimize run's folder): the running front's best of each
    objective and its hypervolume against the evaluations spent."""
    folder = Path(folder)
    path = folder / "history.parquet"
    if not path.exists():
        raise ArgumentError(f"plot convergence: {str(folder)!r} has no history.parquet (not a search's output folder)")
    check_complete(folder)
    h = pl.read_parquet(path)
    bests = [c for c in h.columns if c.startswith("best_")]
    fig, axes = plt.subplots(len(bests) + 1, 1, figsize=(7.0, 2.2 * (len(bests) + 1)), layout="constrained", sharex=True)
    for ax, col in zip(axes, [*bests, "hypervolume"]):
        ax.plot(h["evaluations"], h[col], color="#1f77b4", lw=1.0, marker=".", ms=3)
        ax.set_ylabel(_label(col.removeprefix("best_")) if col != "hypervolume" else "hypervolume", fontsize=8)
        ax.grid(True, lw=0.3, alpha=0.5)
    axes[-1].set_xlabel("evaluations")
    fig.suptitle("the running front's best of each objective, and its hypervolume", fontsize=9)
    return fig


def calibration_figure(vehicle: str | Path) -> Figure:
    """A calibrated vehicle's fit (its TOML's ``[calibration]`` record): each measurement's
    error (predicted over measured − 1) with the fleet's calibration and with its own, and
    where two or more were fitted, each predicted by a fit on the others."""
    from ..problem.vehicles import load_vehicle

    calibrated = load_vehicle(Path(vehicle))
    record = calibrated.get("calibration")
    if not isinstance(record, dict) or not isinstance(record.get("data"), list) or not record["data"]:
        raise ArgumentError(f"plot calibration: {str(vehicle)!r} has no [calibration] record (not a file rbla-sweep "
                            "calibrate wrote)")
    ms = [m for m in record["data"] if isinstance(m, dict)]
    names = [str(m.get("name")) for m in ms]
    at = np.arange(len(ms))
    fig, ax = plt.subplots(figsize=(max(5.0, 1.2 * len(ms) + 2), 4.0), layout="constrained")
    series = [("start_error_pct", "fleet's calibration", "0.6"), ("error_pct", "its own", "#1f77b4"),
              ("left_out_error_pct", "fitted on the others", "#ff7f0e")]
    shown = [s for s in series if any(isinstance(m.get(s[0]), (int, float)) for m in ms)]
    width = 0.8 / len(shown)
    for k, (key, label, color) in enumerate(shown):
        values = [float(m[key]) if isinstance(m.get(key), (int, float)) else np.nan for m in ms]
        ax.bar(at + (k - (len(shown) - 1) / 2) * width, values, width, color=color, label=label)
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xticks(at, names, fontsize=8)
    ax.set_ylabel("predicted / measured − 1 (%)")
    ax.legend(fontsize=8, frameon=False)
    ax.grid(True, axis="y", lw=0.3, alpha=0.5)
    ax.set_title(f"calibration of {calibrated['name']}", fontsize=10)
    return fig
