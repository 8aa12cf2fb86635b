"""Extension spring, mechanism mass and inertia, feasibility and the thesis metric."""

from __future__ import annotations

import copy
import math

import pytest

import rbla_sweep as rs

RHO = 7850.0

# the thesis' car and metric (the defaults are the physical model on a measured car)
THESIS = dict(model="thesis", vehicle="thesis-sedan")
# the design these figures were worked by hand for: eight hard-drawn springs of 7.1 mm (the
# default design before the default space was sized to the vehicle)
BY_HAND = rs.ExtensionDesign(wire_d_m=0.0071, coil_d_m=0.0767, active_coils=94.0, material="hard_drawn_a227",
                             n_springs=8, drum_radius_m=0.0292, ratio_rb=0.582, ratio_la=0.402, axle_gear_rb_m=0.143,
                             axle_gear_la_m=0.051)


def disc(d, w):
    return math.pi * RHO * w * d**4 / 32, math.pi * RHO * w * d**2 / 4


def test_default_design_by_hand():
    d = BY_HAND
    r = rs.evaluate_design(d, stress_model="thesis", **THESIS)
    veh = rs.vehicle("thesis-sedan")
    # spring: k = G d⁴ / (8 D³ N_a); κ = n k r_d²
    k = 79.3e9 * d.wire_d_m**4 / (8 * d.coil_d_m**3 * d.active_coils)
    assert r["spring_rate_n_per_m"] == pytest.approx(k, rel=1e-12)
    assert r["kappa"] == pytest.approx(d.n_springs * k * d.drum_radius_m**2, rel=1e-12)
    # the thesis' checks: no initial tension, no hook; the body K_W 8 F D / (π d³) ≤ 500 MPa
    c = d.coil_d_m / d.wire_d_m
    per_n = 8 * d.coil_d_m / (math.pi * d.wire_d_m**3)
    kw = (4 * c - 1) / (4 * c - 4) + 0.615 / c
    x_body = 500e6 / (kw * per_n) / k
    assert r["preload_nm"] == 0.0 and r["theta_limit"] == "stress"
    assert r["theta_max"] == pytest.approx(x_body / d.drum_radius_m, rel=1e-12)
    assert r["peak_stress_pa"] == pytest.approx(500e6, rel=1e-12)
    assert r["safety_factor"] == pytest.approx(1.0, rel=1e-12)
    # today's spring: initial tension τ_i = 33 500 psi · e^(−0.105 C) as 8 F_i D / (π d³);
    # τ0 = n F_i r_d
    f_i = 33_500 * 6894.757 * math.exp(-0.105 * c) / per_n
    assert rs.evaluate_design(d)["preload_nm"] == pytest.approx(d.n_springs * f_i * d.drum_radius_m, rel=1e-12)
    # energy at θmax: τ0 θ + ½ κ θ²
    th = r["theta_max"]
    assert r["capacity_j"] == pytest.approx(r["preload_nm"] * th + 0.5 * r["kappa"] * th**2, rel=1e-12)
    # masses: springs (active coils + 2 for hooks), gears, drum, shaft, clutches, fixed
    m_spring = d.n_springs * RHO * math.pi * d.wire_d_m**2 / 4 * math.pi * d.coil_d_m * (d.active_coils + 2)
    assert r["spring_mass_kg"] == pytest.approx(m_spring, rel=1e-12)
    assert r["spring_cost_index"] == pytest.approx(1.0 * m_spring, rel=1e-12)  # A227 = 1
    w = 0.0254
    parts = [disc(d.axle_gear_rb_m, w), disc(d.axle_gear_la_m, w),
             disc(d.axle_gear_rb_m / d.ratio_rb, w), disc(d.axle_gear_la_m / d.ratio_la, w),
             disc(2 * d.drum_radius_m, 0.0508), disc(0.025, 0.0508 + 2 * w)]
    hardware = sum(m for _, m in parts) + 2 * 3.0 + 5.0
    assert r["rbla_mass_kg"] == pytest.approx(hardware + m_spring, rel=1e-12)
    assert r["mass_kg"] == pytest.approx(veh["mass_kg"] + hardware + m_spring, rel=1e-12)
    # J_RB (docs/model.md section 5)
    (j_arb, _), (j_ala, _), (j_crb, _), (j_cla, _), (j_drum, _), (j_shaft, _) = parts
    j_spring = m_spring * d.drum_radius_m**2 / 3
    cs = j_crb + j_cla + j_drum + j_shaft + j_spring
    j_rb = 2 * 0.8 + 2 * 0.02 + j_arb + d.ratio_rb**2 * cs + (d.ratio_rb / d.ratio_la) ** 2 * j_ala
    assert r["inertia_rb"] == pytest.approx(j_rb, rel=1e-12)
    # thesis metric
    mpg = 27.4 * (1 + r["e_la_j"] / r["e_r_j"]) - 0.0029 * r["rbla_mass_kg"] / 0.45359237
    assert r["mpg"] == pytest.approx(mpg, rel=1e-12)
    assert r["mpg_gain_pct"] > 0


def test_default_designs_are_feasible():
    for t in rs.SPRING_TYPES:
        r = rs.evaluate_design({"spring_type": t})  # the default problem
        assert r["feasible"], (t, r["violations"])
        assert r["spring_type"] == t
        thesis = rs.evaluate_design({"spring_type": t}, vehicle="thesis-sedan", model="thesis")
        assert thesis["feasible"], (t, thesis["violations"])
        # they gain by the thesis metric in both, but for compression (no compression spring
        # of the default problem's sample gains: design.DEFAULT_DESIGNS)
        assert (thesis["mpg_gain_pct"] > 0 and r["mpg_gain_pct"] > 0) or t == "compression"


def test_checks_are_named():
    bad = BY_HAND.replace(coil_d_m=BY_HAND.wire_d_m * 14, ratio_rb=20.0, drum_radius_m=0.2)
    r = rs.evaluate_design(bad)
    assert not r["feasible"]
    names = set(r["violations"].split(","))
    assert {"spring_index", "bounds"} <= names
    assert names <= set(rs.CHECKS)


def test_travel_limit_binds_for_long_soft_springs():
    r = rs.evaluate_design(BY_HAND.replace(active_coils=400.0))
    assert r["theta_limit"] in ("travel", "length")
    assert r["spring_length_m"] <= 4.318 + 1e-12


def test_stress_models_order():
    thesis = rs.evaluate_design(BY_HAND, stress_model="thesis")
    static = rs.evaluate_design(BY_HAND, stress_model="static")
    material = rs.evaluate_design(BY_HAND, stress_model="material")
    # static body limit 0.45 S_ut, S_ut = 1783 / 7.1^0.190 MPa for hard-drawn A227
    assert static["allowable_stress_pa"] == pytest.approx(0.45 * 1783 / 7.1**0.190 * 1e6, rel=1e-12)
    # the material model takes the lower of static and fatigue: here the static limit, since
    # Goodman through Zimmerli's point gives 2 · 446.7 · 823.2 / 1269.9 = 579.1 MPa > 552.9
    assert material["allowable_stress_pa"] == static["allowable_stress_pa"]
    thin = BY_HAND.replace(material="music_wire_a228", wire_d_m=0.002, coil_d_m=0.02)
    # 2 mm music wire: fatigue 537.4 MPa governs (static 899.8 MPa)
    assert rs.evaluate_design(thin, stress_model="material")["allowable_stress_pa"] == pytest.approx(537.4e6, rel=3e-4)
    assert 400e6 < material["allowable_stress_pa"] < 600e6
    assert thesis["allowable_stress_pa"] == 500e6


def test_safety_factor_scales_the_allowable():
    one = rs.evaluate_design(BY_HAND, stress_model="static")
    two = rs.evaluate_design(BY_HAND, stress_model="static", safety_factor=2.0)
    assert two["allowable_stress_pa"] == pytest.approx(one["allowable_stress_pa"] / 2, rel=1e-12)
    assert two["safety_factor"] == pytest.approx(2.0, rel=1e-12)  # stress-limited: exactly n
    with pytest.raises(rs.ArgumentError, match="safety_factor"):
        rs.evaluate_design(BY_HAND, safety_factor=0.5)


@pytest.mark.parametrize(
    ("change", "name"),
    [(dict(wire_d_m=-1.0), "wire_d_m"), (dict(ratio_la=0.0), "ratio_la"), (dict(n_springs=0), "n_springs"),
     (dict(material="adamantium"), "material")],
)
def test_bad_design_arguments(change, name):
    with pytest.raises(rs.ArgumentError, match=name):
        rs.evaluate_design(BY_HAND.replace(**change))


def test_coil_inside_its_wire_is_infeasible():
    r = rs.evaluate_design(BY_HAND.replace(coil_d_m=0.005))
    assert not r["feasible"] and "spring_index" in r["violations"]


def test_vehicle_presets():
    assert "thesis-sedan" in rs.vehicles()
    v = rs.vehicle("thesis-sedan", mass_kg=1000.0)
    assert v["mass_kg"] == 1000.0 and v["wheel_radius_m"] == 0.3048
    with pytest.raises(rs.ArgumentError, match="unknown"):
        rs.vehicle("tank")


def test_vehicle_takes_every_name_a_run_takes_and_defaults_to_the_runs_vehicle():
    """rs.vehicle() is the vehicle a run uses when given none; any --vehicle name resolves,
    with the same keys as a preset (a measured car names no limits of its own)."""
    assert rs.vehicle() == copy.deepcopy(rs.problem().vehicle)  # a plain copy of the read-only one
    car = rs.vehicle("testcar:TOYOTA COROLLA", package_length_m=2.0)
    assert car["package_length_m"] == 2.0 and set(car) == set(rs.vehicle("thesis-sedan"))
    with pytest.raises(rs.ArgumentError, match="vehicle.mass_kg: must be a number"):
        rs.vehicle("thesis-sedan", mass_kg="heavy")


def test_the_thesis_design_is_evaluated_as_printed():
    """Table 5.1's sedan: its printed rate, its printed travel, the thesis' checks."""
    d = rs.THESIS_DESIGN
    r = rs.evaluate_design(d, stress_model="thesis", **THESIS)
    k = 192.2 * 9.80665 / 0.01  # kgf/cm
    assert r["spring_rate_n_per_m"] == pytest.approx(k, rel=1e-9)
    assert r["travel_m"] == 1.274 and r["theta_limit"] == "given"
    assert r["theta_max"] == pytest.approx(1.274 / 0.0254, rel=1e-12)
    # Shigley's body shear by hand: C = 4.005, K_W = (4C − 1)/(4C − 4) + 0.615/C, F = k x
    c = 0.0813 / 0.0203
    wahl = (4 * c - 1) / (4 * c - 4) + 0.615 / c
    tau = wahl * 8 * k * 1.274 * 0.0813 / (math.pi * 0.0203**3)
    assert r["peak_stress_pa"] == pytest.approx(tau, rel=1e-9) and tau > 16 * 500e6
    # the thesis' checks only: no initial tension, no hook, no material size table
    assert r["preload_nm"] == 0.0
    assert "stress" in r["violations"] and "hook_stress" not in r["violations"] and "material" not in r["violations"]
    # as printed it gives the thesis' +8.4% (27.4 → 29.7 mpg) within a few tenths
    assert abs(r["mpg_gain_pct"] - 100 * (29.7 / 27.4 - 1)) < 0.5
    real = rs.evaluate_design(d)  # today's spring: initial tension and a hook too
    assert real["preload_nm"] > 0 and "hook_stress" in real["violations"]
    assert rs.evaluate_design(d, model="physical", vehicle="midsize-sedan")["theta_limit"] == "given"


def test_a_given_travel_only_for_drum_springs():
    with pytest.raises(rs.ArgumentError, match="travel_m"):
        rs.evaluate_design({"spring_type": "torsion", "travel_m": 1.0})
    with pytest.raises(rs.ArgumentError, match="travel_m"):
        rs.evaluate_design({**rs.THESIS_DESIGN, "travel_m": -1.0})
    with pytest.raises(rs.ArgumentError, match="travel_m"):
        rs.evaluate_design({**rs.THESIS_DESIGN, "travel_m": "far"})


def test_the_thesis_stress_model_has_no_hook_or_initial_tension_in_a_sweep():
    r = rs.sample(500, method="sobol", seed=1, stress_model="thesis", keep="all", fatigue=False,
                  params=dict([rs.space.dimensions.parse_param("spring_type=extension", rs.DEFAULT_SPACE)]))
    assert (r.designs["preload_nm"] == 0).all()
    assert not r.designs["violations"].str.contains("hook_stress").any()
