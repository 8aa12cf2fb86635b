"""The output table of a sweep: a Rust chunk (design columns, then each cycle's outcome
columns) as one polars DataFrame with names for codes, null for the parameters a row's
spring type lacks, and the outcomes of several cycles side by side."""

from __future__ import annotations

from typing import Any

import numpy as np
import polars as pl

from . import _core
from .space import SPRING_TYPES

__all__ = ["FLOAT_COLUMNS", "OUTCOME_COLUMNS", "COMBINED_WEIGHTS", "frame", "empty_raw", "outcome_names"]

FLOAT_COLUMNS = tuple(_core.FLOAT_COLUMNS)  # the Rust chunk's design columns, in order
OUTCOME_COLUMNS = (*_core.OUTCOME_COLUMNS, "n_rb_engagements", "n_la_engagements")  # per cycle
# EPA combined fuel economy: 55% city (UDDS), 45% highway (HWFET), weighted by fuel per mile
# (a harmonic mean of mpg; the EPA label rule of 40 CFR part 600, as issue 5 prescribes)
COMBINED_WEIGHTS = {"udds": 0.55, "hwfet": 0.45}

_NAMES = {
    "spring_type": pl.Series(SPRING_TYPES, dtype=pl.String),
    "material": pl.Series(_core.materials(), dtype=pl.String),
    "theta_limit": pl.Series(_core.THETA_LIMITS, dtype=pl.String),
}
# parameters some spring types do not have: NaN from the core, null in the table
_OPTIONAL = [c for c in _core.PARAMETERS if c in FLOAT_COLUMNS] + ["coil_d_m", "spring_rate_n_per_m",
                                                                    "spring_rate_nm_per_rad", "travel_m"]
_MODEL_COLUMNS = ("clutch_loss_j", "e_la_net_j", "fuel_j", "fuel_l_per_100km", "phys_mpg", "fuel_saved_pct")


def _violation_names(bits: int) -> str:
    return ",".join(name for i, name in enumerate(_core.CHECKS) if bits >> i & 1)


def outcome_names(cycles: list[str]) -> list[str]:
    """The outcome columns of a run over ``cycles``: the first cycle's under their own
    names; with several cycles each cycle's with a ``_<cycle>`` suffix as well, then the
    EPA combined figures (``_combined``, UDDS and HWFET both present) and the worst cycle's
    (``_worst``)."""
    names = list(OUTCOME_COLUMNS)
    if len(cycles) > 1:
        names += [f"{c}_{cyc}" for cyc in cycles for c in OUTCOME_COLUMNS]
        if set(COMBINED_WEIGHTS) <= set(cycles):
            names += ["phys_mpg_combined", "fuel_saved_pct_combined"]
        names += ["gain_worst", "fuel_saved_pct_worst"]
    return names


def frame(raw: dict[str, Any], cycles: list[str], base_fuel_per_m: list[float] | None) -> pl.DataFrame:
    """A chunk's arrays as the output table. ``base_fuel_per_m`` is the base vehicle's fuel
    per metre on each cycle (physical model; None in the thesis model)."""
    raw = dict(raw)
    per_cycle = raw.pop("cycles")
    viol = raw.pop("violations")
    codes, inverse = np.unique(viol, return_inverse=True)
    names = pl.Series([_violation_names(int(c)) for c in codes], dtype=pl.String)
    outcomes: dict[str, np.ndarray] = dict(per_cycle[0])
    if len(cycles) > 1:
        for cyc, cols in zip(cycles, per_cycle):
            outcomes.update({f"{k}_{cyc}": v for k, v in cols.items()})
        if base_fuel_per_m is not None and set(COMBINED_WEIGHTS) <= set(cycles):
            # fuel per metre, weighted; saved against the weighted base
            w = {c: COMBINED_WEIGHTS.get(c, 0.0) for c in cycles}
            per_m = sum(w[c] * (1 - per_cycle[i]["fuel_saved_pct"] / 100) * base_fuel_per_m[i] for i, c in enumerate(cycles))
            base = sum(w[c] * base_fuel_per_m[i] for i, c in enumerate(cycles))
            mpg_weighted = 1 / sum(w[c] / per_cycle[i]["phys_mpg"] for i, c in enumerate(cycles))
            outcomes["phys_mpg_combined"] = mpg_weighted
            outcomes["fuel_saved_pct_combined"] = 100 * (1 - per_m / base)
        elif set(COMBINED_WEIGHTS) <= set(cycles):
            outcomes["phys_mpg_combined"] = outcomes["fuel_saved_pct_combined"] = np.full(len(viol), np.nan)
        outcomes["gain_worst"] = np.min([c["gain"] for c in per_cycle], axis=0)
        outcomes["fuel_saved_pct_worst"] = np.min([c["fuel_saved_pct"] for c in per_cycle], axis=0)
    df = pl.DataFrame({**raw, **outcomes})
    thesis = base_fuel_per_m is None
    model_cols = [c for c in df.columns if c.startswith(_MODEL_COLUMNS) or c == "phys_mpg_combined"]
    return df.with_columns(
        *(v.gather(raw[k]).alias(k) for k, v in _NAMES.items()),  # codes to names, in polars
        *(pl.col(c).fill_nan(None) for c in (_OPTIONAL + (model_cols if thesis else []))),
        pl.Series("feasible", viol == 0),
        names.gather(inverse).alias("violations"),
        pl.Series("violation_bits", viol),
    ).select(
        "design_id", "spring_type", "feasible", "violations", "material", "n_springs",
        *FLOAT_COLUMNS, "theta_limit", *outcome_names(cycles), "violation_bits",
    )


def empty_raw(n_cycles: int) -> dict[str, Any]:
    """A chunk of no designs (for an empty front's schema)."""
    raw: dict[str, Any] = {k: np.zeros(0) for k in FLOAT_COLUMNS}
    raw.update(design_id=np.zeros(0, np.int64), spring_type=np.zeros(0, np.uint8), material=np.zeros(0, np.uint8),
               n_springs=np.zeros(0, np.uint32), theta_limit=np.zeros(0, np.uint8), violations=np.zeros(0, np.uint32))
    one = {k: np.zeros(0) for k in _core.OUTCOME_COLUMNS}
    one.update(n_rb_engagements=np.zeros(0, np.uint32), n_la_engagements=np.zeros(0, np.uint32))
    raw["cycles"] = [dict(one) for _ in range(n_cycles)]
    return raw
