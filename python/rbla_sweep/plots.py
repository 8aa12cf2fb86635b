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

from ._core import ArgumentError  # noqa: E402
from .fleet import FleetResult, ranked_by  # noqa: E402
from .io import check_complete, front_file, read_metadata, rows_files  # noqa: E402
from .space import SPRING_TYPES  # noqa: E402
from .sweep import SweepResult  # noqa: E402

__all__ = ["pareto_figure", "inspect_figure", "fleet_figure", "LABELS"]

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


def pareto_figure(source: Any, *, x: str = "rbla_mass_kg", y: str | None = None, color: str = "spring_type") -> Figure:
    """The front of a sweep (an output folder, or a SweepResult: its cloud needs the rows in
    memory, i.e. a run without ``out``) in ``x`` and ``y`` (default:
    the run's first objective), coloured by ``color``, over a faint sample of the feasible
    designs; the thesis' +8.4% marked when the y axis is the thesis metric and it is in range.

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> fig = rs.pareto_figure(rs.grid(5_000))
    >>> fig.axes[0].get_xlabel()
    'RBLA mass (kg)'
    """
    front, cloud, meta = _load(source)
    y = y or meta.get("objectives", [["mpg_gain_pct"]])[0][0]
    for col in (x, y, color):
        if col not in front.columns:
            raise ArgumentError(f"plot: no column {col!r} in the front; columns: {', '.join(front.columns)}")
    fig, ax = plt.subplots(figsize=(7.5, 5.0), layout="constrained")
    if cloud is not None and cloud.height and {x, y} <= set(cloud.columns):  # fatigue columns: the front's only
        c = cloud.sample(min(cloud.height, CLOUD_ROWS), seed=0) if cloud.height > CLOUD_ROWS else cloud
        ax.scatter(c[x], c[y], s=3, color="0.8", alpha=0.35, lw=0, label="feasible designs", rasterized=True)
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
