"""Fatigue: rainflow counting against an independent implementation, Miner's rule by hand,
and the material model's promise of infinite life; the second pass and `inspect`."""

from __future__ import annotations

import json
import math

import numpy as np
import polars as pl
import pytest
import rainflow
from hypothesis import given, settings
from hypothesis import strategies as st

import rbla_sweep as rs
from rbla_sweep import _core

from command import cli


def counted(series):
    c = _core.rainflow(np.asarray(series, dtype=np.float64))
    return sorted(zip(c["range"].round(9), c["mean"].round(9), c["count"]))


def test_astm_e1049_example():
    # ASTM E1049-85 figure 6: ranges 3: ½, 4: 1½, 6: ½, 8: 1, 9: ½
    by_range: dict[float, float] = {}
    for r, _, n in counted([-2, 1, -3, 5, -1, 3, -4, 4, -2]):
        by_range[r] = by_range.get(r, 0) + n
    assert by_range == {3: 0.5, 4: 1.5, 6: 0.5, 8: 1.0, 9: 0.5}


@settings(max_examples=300, deadline=None)
@given(st.lists(st.integers(-50, 50), min_size=3, max_size=60))
def test_rainflow_matches_the_rainflow_package(series):
    """The `rainflow` package (ASTM E1049-85 as well) counts the same cycles. (It counts
    nothing in a two-point history; here 0 → 1 is half a cycle, see below.)"""
    theirs = sorted((round(r, 9), round(m, 9), n) for r, m, n, _, _ in rainflow.extract_cycles([float(x) for x in series])
                    if r > 0)  # it reports a flat history as a zero-range half cycle
    assert counted(series) == theirs


def test_short_histories():
    assert counted([]) == [] and counted([3.0]) == [] and counted([2.0, 2.0]) == []
    assert counted([0.0, 1.0]) == [(1.0, 0.5, 0.5)]


def sn(material, size_m, loading):
    """Shigley's S-N line of the module docs, written out: (S at 10³, S_e, S_u)."""
    m = {x["name"]: x for x in _core.material_table()}[material]
    d_mm = size_m * 1e3
    _, a, k = next(p for p in m["strength_pieces"] if d_mm <= p[0])
    sut = a / d_mm**k * 1e6
    su, f = (0.67 * sut, 1.0) if loading == "shear" else (sut, 1 / 0.577)
    return 0.9 * su, 241e6 * f / (1 - 379e6 * f / su), su


def test_miner_damage_by_hand():
    # a torsion spring sized to the static limit cycles above its endurance limit
    d = {"spring_type": "torsion", "material": "oil_tempered_a229", "n_springs": 2, "wire_d_m": 0.009,
         "spring_index": 10.6, "active_coils": 160.0, "axle_gear_rb_m": 0.088, "axle_gear_la_m": 0.108,
         "ratio_rb": 0.414, "ratio_la": 0.51}
    x = rs.inspect(d, stress_model="static")
    s1000, se, su = sn(d["material"], d["wire_d_m"], "bending")
    b = math.log10(se / s1000) / 3
    damage = 0.0
    for r, m, n in x.cycles.iter_rows():
        s_ar = 0.5 * r / (1 - m / su)  # Goodman
        if s_ar > se * (1 + 1e-9):
            damage += n / (1e3 * (s_ar / s1000) ** (1 / b))  # Basquin through (10³, S_1000), (10⁶, S_e)
    assert damage > 0
    assert x.fatigue["damage_per_run"] == pytest.approx(damage, rel=1e-9)
    cyc = rs.Cycle.builtin("udds")
    assert x.fatigue["life_km"] == pytest.approx(cyc.distance_m / 1e3 / damage, rel=1e-9)
    assert x.fatigue["life_years"] == pytest.approx(x.fatigue["life_km"] / 20_000, rel=1e-12)
    # the stress history follows the wind-up: σ = (peak / θmax) θ for a spring without preload
    tr = x.trace
    np.testing.assert_allclose(tr["stress_pa"], x.design["peak_stress_pa"] / x.design["theta_max"] * tr["theta_rad"],
                               rtol=1e-12, atol=1e-3)


def test_material_model_designs_of_steel_never_tire():
    """Sized to the lower of the static and the zero-to-peak Goodman limit, every cycle of
    a steel spring that never unloads below zero sits at or under its endurance limit."""
    r = rs.sample(4000, method="sobol", seed=5, keep="feasible", space="thesis")
    assert r.designs is not None
    steel = r.designs.filter(pl.col("spring_type") != "elastomer")
    on = dict(vehicle="thesis-sedan", model="thesis", cycle="udds", policy="lockup")
    out = rs.design.fatigue.fatigue_columns(steel, rs.problem(**on, stress_model="material"))
    assert steel.height > 100 and (out["fatigue_damage_per_run"] == 0).all()
    static = rs.design.fatigue.fatigue_columns(steel, rs.problem(**on, stress_model="static"))
    assert (static["fatigue_damage_per_run"] > 0).any()


def test_front_gets_fatigue_columns_that_match_inspect(tmp_path):
    r = rs.grid(20_000, stress_model="static", space="thesis", out=tmp_path)
    front = pl.read_parquet(tmp_path / "pareto.parquet")
    assert {"fatigue_damage_per_run", "fatigue_life_km", "fatigue_life_years"} <= set(front.columns)
    row = front.sort("fatigue_damage_per_run", descending=True).row(0, named=True)
    x = rs.inspect(tmp_path, design_id=row["design_id"])  # the run's own model options
    assert x.fatigue["damage_per_run"] == pytest.approx(row["fatigue_damage_per_run"], rel=1e-12)
    assert x.design["e_la_j"] == pytest.approx(row["e_la_j"], rel=1e-12)
    assert r.metadata["fatigue"] == {"annual_km": 20_000.0}




@pytest.mark.slow
def test_inspect_cli(tmp_path):
    assert cli("grid", "--n", "5000", "--space", "thesis", "--out", str(tmp_path), "--quiet").returncode == 0
    front = pl.read_parquet(tmp_path / "pareto.parquet")
    ok = cli("inspect", str(tmp_path), "--design-id", str(front["design_id"][0]), "--json")
    assert ok.returncode == 0, ok.stderr
    out = json.loads(ok.stdout)
    assert out["fatigue"]["annual_km"] == 20_000 and out["design"]["spring_type"] == front["spring_type"][0]
    for args, fragment in [(("--design-id", "-5"), "design_id: -5"), (("--design-id", "1", "--annual-km", "0"), "annual_km")]:
        bad = cli("inspect", str(tmp_path), *args)
        assert bad.returncode == 2 and fragment in bad.stderr and "Traceback" not in bad.stderr
    missing = cli("inspect", str(tmp_path / "nope"), "--design-id", "1")
    assert missing.returncode == 2 and "not a sweep's, a search's or a fleet's output folder" in missing.stderr
