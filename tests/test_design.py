"""Extension spring, mechanism mass and inertia, feasibility and the thesis metric."""

from __future__ import annotations

import math

import pytest

import rbla_sweep as rs

RHO = 7850.0


def disc(d, w):
    return math.pi * RHO * w * d**4 / 32, math.pi * RHO * w * d**2 / 4


def test_default_design_by_hand():
    d = rs.DEFAULT_DESIGN
    r = rs.evaluate_design(d)
    veh = rs.vehicle()
    # spring: k = G d⁴ / (8 D³ N_a); κ = n k r_d²
    k = 79.3e9 * d.wire_d_m**4 / (8 * d.coil_d_m**3 * d.active_coils)
    assert r["spring_rate_n_per_m"] == pytest.approx(k, rel=1e-12)
    assert r["kappa"] == pytest.approx(d.n_springs * k * d.drum_radius_m**2, rel=1e-12)
    # stress-limited travel: τ = K_W 8 F D / (π d³) = 500 MPa
    c = d.coil_d_m / d.wire_d_m
    kw = (4 * c - 1) / (4 * c - 4) + 0.615 / c
    x_max = 500e6 * math.pi * d.wire_d_m**3 / (8 * kw * d.coil_d_m) / k
    assert r["theta_limit"] == "stress"
    assert r["theta_max"] == pytest.approx(x_max / d.drum_radius_m, rel=1e-12)
    assert r["peak_stress_pa"] == pytest.approx(500e6, rel=1e-9)
    # masses: springs (active coils + 2 for hooks), gears, drum, shaft, clutches, fixed
    m_spring = d.n_springs * RHO * math.pi * d.wire_d_m**2 / 4 * math.pi * d.coil_d_m * (d.active_coils + 2)
    assert r["spring_mass_kg"] == pytest.approx(m_spring, rel=1e-12)
    w = 0.0254
    parts = [disc(d.axle_gear_rb_m, w), disc(d.axle_gear_la_m, w),
             disc(d.axle_gear_rb_m / d.ratio_rb, w), disc(d.axle_gear_la_m / d.ratio_la, w),
             disc(2 * d.drum_radius_m, 0.0508), disc(0.025, 0.0508 + 2 * w)]
    hardware = sum(m for _, m in parts) + 2 * 3.0 + 5.0
    assert r["rbla_mass_kg"] == pytest.approx(hardware + m_spring, rel=1e-12)
    assert r["mass_kg"] == pytest.approx(veh["mass_kg"] + hardware + m_spring, rel=1e-12)
    # J_RB (MODEL.md section 5)
    (j_arb, _), (j_ala, _), (j_crb, _), (j_cla, _), (j_drum, _), (j_shaft, _) = parts
    j_spring = m_spring * d.drum_radius_m**2 / 3
    cs = j_crb + j_cla + j_drum + j_shaft + j_spring
    j_rb = 2 * 0.8 + 2 * 0.02 + j_arb + d.ratio_rb**2 * cs + (d.ratio_rb / d.ratio_la) ** 2 * j_ala
    assert r["inertia_rb"] == pytest.approx(j_rb, rel=1e-12)
    # thesis metric
    mpg = 27.4 * (1 + r["e_la_j"] / r["e_r_j"]) - 0.0029 * r["rbla_mass_kg"] / 0.45359237
    assert r["mpg"] == pytest.approx(mpg, rel=1e-12)
    assert r["feasible"] and r["violations"] == ""
    assert r["mpg_gain_pct"] > 0


def test_checks_are_named():
    bad = rs.DEFAULT_DESIGN.replace(coil_d_m=0.0087 * 14, ratio_rb=20.0, drum_radius_m=0.15)
    r = rs.evaluate_design(bad)
    assert not r["feasible"]
    names = set(r["violations"].split(","))
    assert {"spring_index", "bounds"} <= names
    assert names <= set(rs.CHECKS)


def test_travel_limit_binds_for_long_soft_springs():
    r = rs.evaluate_design(rs.DEFAULT_DESIGN.replace(active_coils=400.0))
    assert r["theta_limit"] in ("travel", "length")
    assert r["spring_length_m"] <= 4.318 + 1e-12


def test_static_stress_model_allows_more_than_thesis_for_thin_wire():
    thesis = rs.evaluate_design(stress_model="thesis")
    static = rs.evaluate_design(stress_model="static")
    # 0.45 · 2211 / 8.7^0.145 MPa = 727 MPa > 500 MPa
    assert static["allowable_stress_pa"] == pytest.approx(0.45 * 2211 / 8.7**0.145 * 1e6, rel=1e-12)
    assert static["theta_max"] > thesis["theta_max"]


@pytest.mark.parametrize(
    ("change", "name"),
    [(dict(wire_d_m=-1.0), "wire_d_m"), (dict(ratio_la=0.0), "ratio_la"), (dict(n_springs=0), "n_springs"),
     (dict(material="adamantium"), "material"), (dict(coil_d_m=0.005), "coil_d_m")],
)
def test_bad_design_arguments(change, name):
    with pytest.raises(rs.ArgumentError, match=name):
        rs.evaluate_design(rs.DEFAULT_DESIGN.replace(**change))


def test_vehicle_presets():
    assert "thesis-sedan" in rs.vehicles()
    v = rs.vehicle("thesis-sedan", mass_kg=1000.0)
    assert v["mass_kg"] == 1000.0 and v["wheel_radius_m"] == 0.3048
    with pytest.raises(rs.ArgumentError, match="unknown"):
        rs.vehicle("tank")
