"""The design space sized to the vehicle (rbla_sweep.problem.sizing): the thesis' space stays the
default and unchanged, the sized one grows with the vehicle, keeps the vehicle's own limits
and the load path's strength, and a run's designs are judged under its own space again."""

from __future__ import annotations

import numpy as np
import polars as pl
import pytest

import rbla_sweep as rs
from rbla_sweep.problem import sizing
from rbla_sweep.space.dimensions import TYPE_SPACES, Dimension
from rbla_sweep.sweep.run import plan

BUS = dict(vehicle="city-bus", cycle="manhattan", model="physical")


def test_the_thesis_space_is_the_default_and_its_rows_do_not_change():
    opts = dict(vehicle="thesis-sedan", model="thesis", keep="all", fatigue=False)
    default, thesis = rs.grid(2_000, **opts), rs.grid(2_000, space="thesis", **opts)
    assert default.summary["space"] == "thesis"
    assert default.designs.equals(thesis.designs)
    sized = rs.grid(2_000, space="sized", **opts)
    assert sized.summary["space"] == "sized" and not sized.designs.equals(default.designs)


def test_the_sized_space_grows_with_the_vehicle():
    car = rs.vehicle("thesis-sedan")
    bus = rs.vehicle("city-bus")
    s_car = sizing.sized_spaces(car, sizing.demand(car, ["udds"]))
    s_bus = sizing.sized_spaces(bus, sizing.demand(bus, ["orange_county_bus"]))
    assert sizing.demand(bus, ["orange_county_bus"]).largest_stop_j > 5 * sizing.demand(car, ["udds"]).largest_stop_j
    for t in rs.SPRING_TYPES:
        assert list(s_bus[t]) == list(TYPE_SPACES[t])  # the type's parameters, in order
        assert s_bus[t]["n_springs"].hi > s_car[t]["n_springs"].hi >= TYPE_SPACES[t]["n_springs"].hi
    assert s_bus["elastomer"]["cord_length_m"].hi == bus["package_length_m"]
    assert s_car["elastomer"]["cord_length_m"].hi == sizing.PACKAGE_LENGTH_M
    assert "hot_coiled_51crv4" in s_car["torsion"]["material"].values
    assert "hot_coiled_51crv4" not in TYPE_SPACES["torsion"]["material"].values
    assert s_car["torsion"]["wire_d_m"].hi == 0.06
    lim = dict(sizing.limits(bus))
    assert lim["max_spring_length_m"] == [bus["package_length_m"]]
    assert lim["max_rbla_mass_kg"] == [pytest.approx(0.1 * bus["mass_kg"])]
    # gears up to the wheel's radius on both shafts, the axle's down to the smallest its axle
    # takes; the ratios from the largest countershaft gear on the thesis' 2 in axle gear to
    # the largest axle gear on a ½ in pinion
    lo, hi = lim["axle_gear_m"]
    assert hi == bus["wheel_radius_m"] and lo == sizing.min_axle_gear_m(bus)
    assert lim["ratio"] == [pytest.approx(0.0508 / hi), pytest.approx(hi / 0.0127)]
    # a grid gives a cord's or a strip's size one level (the pair's section is what counts)
    levels = plan(1e5, space="sized", vehicle="city-bus")
    assert len(levels["elastomer"]["cord_d_m"]) == 1 and len(levels["spiral"]["strip_width_m"]) == 1
    assert levels["elastomer"]["cord_d_m"][0] == pytest.approx(np.sqrt(0.003 * 0.05))


def test_the_axle_gears_range_grows_with_the_wheel_torque_unless_the_vehicle_gives_its_own(tmp_path):
    car, bus = rs.vehicle("thesis-sedan"), rs.vehicle("city-bus")
    assert sizing.min_axle_gear_m(car) == 0.0508  # the thesis' 2 in on the thesis sedan
    t = bus["mass_kg"] * bus["wheel_radius_m"] / (car["mass_kg"] * car["wheel_radius_m"])
    assert sizing.min_axle_gear_m(bus) == pytest.approx(0.0508 * t ** (1 / 3))  # a shaft: d ∝ T^(1/3)
    p = tmp_path / "bus.toml"
    p.write_text('preset = "city-bus"\nmin_axle_gear_m = 0.2\n')
    own = rs.load_vehicle(p)
    assert dict(sizing.limits(own))["axle_gear_m"][0] == 0.2
    # then a best design on it is stopped by the vehicle; on the range grown from 2 in, by
    # the space (the shaft beneath each design's gear is checked for its own torque)
    gear = sizing.type_spaces("sized", own, ["manhattan"])["elastomer"]["axle_gear_rb_m"]
    assert gear.limits[0] == "min_axle_gear_m"
    mine = sizing.type_spaces("sized", rs.vehicle("city-bus"), ["manhattan"])["elastomer"]["axle_gear_rb_m"]
    assert mine.limits[0] is None


def test_an_axle_gear_too_small_for_the_shaft_its_torque_needs_fails_axle_shaft():
    """rust/core/src/load_path.rs: the bore d_a − 7.9 m (roots 1.25 m in, a rim of 1.2 tooth
    heights) passes the DE-Goodman shaft of the train's R τ (4140 at 951 MPa, K_fs 3)."""
    cords = {"spring_type": "elastomer", "n_springs": 200, "cord_d_m": 0.012, "cord_length_m": 2.0,
             "drum_radius_m": 0.08, "axle_gear_rb_m": 0.0508, "axle_gear_la_m": 0.2, "ratio_rb": 3.0,
             "ratio_la": 0.5, "rope_parts": 4}
    e = rs.evaluate_design(cords, space="sized", model="physical", vehicle="midsize-sedan")
    bore, shaft, margin = e["checks"]["axle_shaft"]
    # the RB train's 2 in gear, meshing a pinion of a third of it (module: the pinion's / 18)
    assert bore == pytest.approx(0.0508 - 7.9 * 0.0508 / 3 / 18, rel=1e-12) and margin > 0
    assert "axle_shaft" in e["violations"].split(",")
    # by hand, the RB train's torque R τ: k_a 0.7334, k_e 0.814, k_b of the answer
    torque = 3.0 * (e["preload_nm"] + e["kappa"] * e["theta_max"])
    k_a = 4.51 * 951 ** -0.265
    d = shaft
    k_b = 1.24 * (d * 1e3) ** -0.107 if d <= 0.051 else 1.51 * (d * 1e3) ** -0.157
    s_e = k_a * k_b * 0.814 * 0.5 * 951e6
    want = (16 * np.sqrt(3) * 3.0 * 0.5 * torque * (1 / s_e + 1 / 951e6) / np.pi) ** (1 / 3)
    assert shaft == pytest.approx(want, rel=1e-9)
    # a larger gear on the same train carries it; the thesis space checks no shaft
    big = rs.evaluate_design({**cords, "axle_gear_rb_m": 0.06}, space="sized", model="physical", vehicle="midsize-sedan")
    assert "axle_shaft" not in big["violations"].split(",") and big["checks"]["axle_shaft"][2] <= 0
    thesis = rs.evaluate_design(cords, space="thesis", model="physical", vehicle="midsize-sedan")
    assert "axle_shaft" not in thesis["violations"].split(",")


def test_every_kept_design_of_a_sized_run_keeps_the_vehicles_limits():
    r = rs.sample(3_000, space="sized", keep="feasible", fatigue=False, **BUS)
    lim = dict(sizing.limits(rs.vehicle("city-bus")))
    d = r.designs
    assert d.height > 0 and r.summary["space"] == "sized"
    assert (d["rbla_mass_kg"] <= lim["max_rbla_mass_kg"][0]).all()
    assert (d["spring_length_m"] <= lim["max_spring_length_m"][0] * (1 + 1e-12)).all()
    drum = d["drum_radius_m"].drop_nulls().to_numpy()
    assert ((drum >= lim["drum_radius_m"][0]) & (drum <= lim["drum_radius_m"][1])).all()
    # returned at most what the cycle offers
    share = d["recovered_share"].to_numpy()
    assert ((share >= 0) & (share <= 1)).all()
    # and the new checks do refuse designs
    failing = r.summary["failing_checks"]
    assert failing["rbla_mass"] > 0 and failing["gear_teeth"] > 0 and failing["drum_rope"] > 0


def test_a_strap_too_strong_for_its_drum_fails_the_rope_check_only_in_the_sized_space():
    design = {"spring_type": "elastomer", "n_springs": 32, "cord_d_m": 0.04, "cord_length_m": 1.5,
              "drum_radius_m": 0.0254, "axle_gear_rb_m": 0.1, "axle_gear_la_m": 0.1, "ratio_rb": 0.5, "ratio_la": 0.5,
              "rope_material": "steel_6x36_iwrc"}
    sized = rs.evaluate_design(design, space="sized", model="physical", vehicle="midsize-sedan")
    thesis = rs.evaluate_design(design, space="thesis", model="physical", vehicle="midsize-sedan")
    assert "drum_rope" in sized["violations"].split(",")
    assert "drum_rope" not in thesis["violations"].split(",")
    # the rope check's limit by hand: the pull at the drum, its rope, 18 rope diameters
    pull = sized["capacity_j"] * 2 / sized["travel_m"]  # a linear cord from rest: E = F x / 2
    rope = np.sqrt(5 * pull / (460e3 / 0.0254**2))
    value, limit, margin = sized["checks"]["drum_rope"]
    assert (value, limit) == (0.0254, pytest.approx(9 * rope, rel=1e-9)) and margin > 0
    # reeved over 8 parts on a 0.1 m drum the same cords pull a rope the drum carries
    reeved = rs.evaluate_design({**design, "drum_radius_m": 0.1, "rope_parts": 8}, space="sized", model="physical",
                                vehicle="midsize-sedan")
    value, limit, margin = reeved["checks"]["drum_rope"]
    assert "drum_rope" not in reeved["violations"].split(",") and value == 0.1 and limit < value and margin <= 0
    assert reeved["rope_tension_n"] == pytest.approx(reeved["capacity_j"] * 2 / reeved["travel_m"] / 8, rel=1e-9)


def test_a_fibre_rope_bends_over_a_drum_less_than_half_the_steel_ropes_and_weighs_less():
    """rust/core/src/load_path.rs: HMPE 12-strand at 9.27e8 Pa d², factor 7, D/d 8, 609 kg/m
    per m² against steel 6x36 IWRC at 7.13e8 Pa d², factor 5, D/d 18, 4267 kg/m per m²."""
    design = {"spring_type": "elastomer", "n_springs": 32, "cord_d_m": 0.04, "cord_length_m": 1.5,
              "drum_radius_m": 0.1, "axle_gear_rb_m": 0.1, "axle_gear_la_m": 0.1, "ratio_rb": 0.5, "ratio_la": 0.5}
    steel, fibre = (rs.evaluate_design({**design, "rope_material": m}, space="sized", model="physical",
                                       vehicle="midsize-sedan") for m in ("steel_6x36_iwrc", "hmpe_12_strand"))
    assert (steel["rope_material"], fibre["rope_material"]) == ("steel_6x36_iwrc", "hmpe_12_strand")
    assert fibre["rope_tension_n"] == pytest.approx(steel["rope_tension_n"], rel=1e-12)
    pull = fibre["rope_tension_n"]
    d = np.sqrt(7 * pull / (33_600 * 4.448221615 / 0.0127**2))
    assert fibre["rope_d_m"] == pytest.approx(d, rel=1e-12)
    (_, steel_least, _), (_, fibre_least, _) = steel["checks"]["drum_rope"], fibre["checks"]["drum_rope"]
    assert fibre_least == pytest.approx(4 * d, rel=1e-12)
    assert fibre_least / steel_least == pytest.approx(8 / 18 * np.sqrt(7 / 5 * (460e3 / 0.0254**2) / (33_600 * 4.448221615 / 0.0127**2)))
    # on this 0.1 m drum the steel rope bends too tightly, the fibre one does not
    assert "drum_rope" in steel["violations"].split(",") and "drum_rope" not in fibre["violations"].split(",")
    assert fibre["rbla_mass_kg"] < steel["rbla_mass_kg"]
    # the thesis space models no rope but its steel one; an unknown rope is named
    thesis = rs.evaluate_design({**design, "rope_material": "hmpe_12_strand"}, space="thesis", model="physical",
                                vehicle="midsize-sedan")
    assert "bounds" in thesis["violations"].split(",")
    with pytest.raises(rs.ArgumentError, match="rope_material: unknown; known: steel_6x36_iwrc, hmpe_12_strand"):
        rs.evaluate_design({**design, "rope_material": "hemp"}, space="sized")


def test_a_mesh_that_carries_its_bending_but_not_its_contact_is_refused():
    """AGMA's two ratings of the same mesh (rust/core/src/load_path.rs): on equal gears the
    flanks need 1.44 times the face width the teeth need in bending, whatever the torque."""
    design = {"spring_type": "elastomer", "n_springs": 200, "cord_d_m": 0.01, "cord_length_m": 1.5,
              "drum_radius_m": 0.08, "axle_gear_rb_m": 0.1, "axle_gear_la_m": 0.1, "ratio_rb": 1.0, "ratio_la": 1.0}
    sized = rs.evaluate_design(design, space="sized", model="physical", vehicle="midsize-sedan")
    failing = sized["violations"].split(",")
    assert "gear_contact" in failing and "gear_teeth" not in failing
    (bending, most, _), (contact, most_c, _) = sized["checks"]["gear_teeth"], sized["checks"]["gear_contact"]
    assert bending <= most == most_c < contact
    # contact / bending = (Z_E / S_c)^2 Y S_t / (18 Z_I), carburised steel, Z_I at m_G = 1
    psi = 6894.757
    z_e = 1 / np.sqrt(np.pi * 2 * (1 - 0.3**2) / 207e9)
    z_i = 0.5 * np.cos(np.radians(20)) * np.sin(np.radians(20)) * 0.5
    assert contact / bending == pytest.approx((z_e / (225e3 * psi)) ** 2 * 0.309 * 65e3 * psi / (18 * z_i), rel=1e-9)
    thesis = rs.evaluate_design(design, space="thesis", model="physical", vehicle="midsize-sedan")
    assert "gear_contact" not in thesis["violations"].split(",")


def test_a_two_part_reeving_carries_the_same_energy_at_half_the_tension_and_twice_the_rope():
    """rust/core/src/load_path.rs: over n parts of line the spring moves 1/n of the rope the
    drum winds and pulls n times its tension; one sheave, 0.98 each way."""
    cords = {"spring_type": "elastomer", "n_springs": 100, "cord_d_m": 0.01, "cord_length_m": 1.5,
             "drum_radius_m": 0.08, "axle_gear_rb_m": 0.1, "axle_gear_la_m": 0.1, "ratio_rb": 1.0, "ratio_la": 1.0}
    one, two = (rs.evaluate_design({**cords, "rope_parts": n}, space="sized", model="physical", vehicle="midsize-sedan")
                for n in (1, 2))
    assert two["capacity_j"] == pytest.approx(one["capacity_j"], rel=1e-12) and two["travel_m"] == one["travel_m"]
    assert two["rope_tension_n"] == pytest.approx(one["rope_tension_n"] / 2, rel=1e-12)
    assert two["rope_d_m"] == pytest.approx(one["rope_d_m"] / np.sqrt(2), rel=1e-12)
    assert two["theta_max"] == pytest.approx(2 * one["theta_max"]) and two["kappa"] == pytest.approx(one["kappa"] / 4)
    # twice the rope spools: wraps = n x / (2 pi r) + 2 dead wraps, at 1.1 d, and two flanges of d
    wraps = [(e["drum_width_m"] - 2 * e["rope_d_m"]) / (1.1 * e["rope_d_m"]) - 2 for e in (one, two)]
    assert wraps[0] == pytest.approx(1.5 / (2 * np.pi * 0.08)) and wraps[1] == pytest.approx(2 * wraps[0])
    assert (one["sheave_count"], two["sheave_count"]) == (0, 1) and two["rbla_mass_kg"] > one["rbla_mass_kg"]
    assert two["rb_efficiency"] == pytest.approx(0.98 * (1 + 0.98) / 2)
    assert two["release_efficiency"] == pytest.approx(one["release_efficiency"] * 2 / (1 + 1 / 0.98))
    # the thesis space has no tackle: its rope runs straight, and a reeved one is off its bounds
    thesis = rs.evaluate_design({**cords, "rope_parts": 2}, space="thesis", model="physical", vehicle="midsize-sedan")
    assert "bounds" in thesis["violations"].split(",")
    with pytest.raises(rs.ArgumentError, match="rope_parts"):
        rs.evaluate_design({**cords, "rope_parts": 1.5}, space="sized", model="physical", vehicle="midsize-sedan")


def test_two_ropes_side_by_side_share_the_pull_on_a_drum_as_wide_as_both():
    """rust/core/src/load_path.rs: k ropes, each over n parts, at τ / (k r_d) each; the
    spring sees the same drum (κ, θ unchanged), the drum holds each rope's own grooves."""
    cords = {"spring_type": "elastomer", "n_springs": 100, "cord_d_m": 0.01, "cord_length_m": 1.5,
             "drum_radius_m": 0.08, "axle_gear_rb_m": 0.1, "axle_gear_la_m": 0.1, "ratio_rb": 1.0,
             "ratio_la": 1.0, "rope_parts": 3}
    one, two = (rs.evaluate_design({**cords, "ropes": k}, space="sized", model="physical", vehicle="midsize-sedan")
                for k in (1, 2))
    assert (one["ropes"], two["ropes"]) == (1, 2)
    assert (two["kappa"], two["theta_max"], two["capacity_j"]) == (one["kappa"], one["theta_max"], one["capacity_j"])
    assert two["rope_tension_n"] == pytest.approx(one["rope_tension_n"] / 2, rel=1e-12)
    assert two["rope_d_m"] == pytest.approx(one["rope_d_m"] / np.sqrt(2), rel=1e-12)
    (_, least_one, _), (_, least_two, _) = one["checks"]["drum_rope"], two["checks"]["drum_rope"]
    assert least_two == pytest.approx(least_one / np.sqrt(2), rel=1e-12)
    assert (one["sheave_count"], two["sheave_count"]) == (2, 4)
    wraps = 3 * 1.5 / (2 * np.pi * 0.08) + 2  # each rope: n x of it spooled, 2 dead wraps
    assert two["drum_width_m"] == pytest.approx(2 * 1.1 * two["rope_d_m"] * wraps + 2 * two["rope_d_m"], rel=1e-9)
    # the same reeving's friction; a design given without ropes has one
    assert (two["rb_efficiency"], two["release_efficiency"]) == (one["rb_efficiency"], one["release_efficiency"])
    assert rs.evaluate_design(cords, space="sized", model="physical", vehicle="midsize-sedan")["ropes"] == 1
    thesis = rs.evaluate_design({**cords, "rope_parts": 1, "ropes": 2}, space="thesis", model="physical",
                                vehicle="midsize-sedan")
    assert "bounds" in thesis["violations"].split(",")
    with pytest.raises(rs.ArgumentError, match="ropes"):
        rs.evaluate_design({**cords, "ropes": 0}, space="sized")


def test_a_vehicles_own_limits_come_from_its_toml(tmp_path):
    p = tmp_path / "van.toml"
    p.write_text('preset = "midsize-sedan"\npackage_length_m = 2.0\nmax_rbla_mass_kg = 50.0\n')
    v = rs.load_vehicle(p)
    lim = dict(sizing.limits(v))
    assert lim["max_spring_length_m"] == [2.0] and lim["max_rbla_mass_kg"] == [50.0]
    r = rs.sample(2_000, space="sized", vehicle=v, keep="feasible", fatigue=False)
    assert (r.designs["rbla_mass_kg"] <= 50.0).all() and (r.designs["spring_length_m"] <= 2.0 * (1 + 1e-12)).all()
    p.write_text('preset = "midsize-sedan"\nmax_rbla_mass_kg = -1\n')
    with pytest.raises(rs.ArgumentError, match="max_rbla_mass_kg"):
        rs.load_vehicle(p)


def test_a_design_from_a_sized_run_is_inspected_in_that_space(tmp_path):
    import polars as pl

    out = tmp_path / "run"
    rs.sample(5_000, space="sized", keep="feasible", fatigue=False, out=out, **BUS)
    rows = pl.read_parquet(out / "designs")
    # a design beyond the thesis' bounds: a gear or a drum larger than 152.4 mm
    beyond = rows.filter((pl.col("axle_gear_rb_m") > 0.1524) | (pl.col("axle_gear_la_m") > 0.1524)
                         | (pl.col("drum_radius_m") > 0.1524))
    assert beyond.height > 0
    design_id = int(beyond["design_id"][0])
    assert (rs.inspect(out, design_id=design_id).checks["margin"] <= 0).all()
    # the same design held to the thesis' bounds is not feasible: the run's space was used
    assert (rs.inspect(out, design_id=design_id, space="thesis").checks["margin"] > 0).any()


@pytest.mark.slow
def test_the_cli_takes_the_space_and_refuses_an_unknown_one(tmp_path):
    from command import cli

    ok = cli("grid", "--n", "2000", "--space", "sized", "--keep", "pareto", "--json", "--out", str(tmp_path / "g"))
    assert ok.returncode == 0, ok.stderr
    assert '"space": "sized"' in ok.stdout
    bad = cli("grid", "--n", "2000", "--space", "huge", "--out", str(tmp_path / "h"))
    assert bad.returncode == 2 and "--space" in bad.stderr and "Traceback" not in bad.stderr


def test_a_steel_rope_bearing_too_hard_on_its_drum_fails_in_fatigue_and_one_on_a_larger_drum_passes():
    """Shigley section 17-6: a long life in bending while p = 2 T / (d D) <= 0.001 S_u, S_u
    240 kpsi; the rope as thick as that asks (d >= T / (p r)), the drum at least 18 of it.
    Fibre has no such rule: HMPE's designs are not held by it."""
    p = 0.001 * 240e3 * 6894.757  # Pa per psi as the core takes it
    cords = {"spring_type": "elastomer", "n_springs": 8, "cord_d_m": 0.01, "cord_length_m": 1.5,
             "axle_gear_rb_m": 0.1, "axle_gear_la_m": 0.1, "ratio_rb": 1.0, "ratio_la": 1.0,
             "rope_material": "steel_6x36_iwrc", "rope_parts": 1, "ropes": 1}
    kw = dict(space="sized", model="physical", vehicle="midsize-sedan")
    small = rs.evaluate_design({**cords, "drum_radius_m": 0.03}, **kw)
    tension = small["rope_tension_n"]
    need = tension / (p * 0.03)  # the rope's diameter its bearing pressure asks
    assert small["rope_d_m"] == pytest.approx(max(need, np.sqrt(5 * tension / (460e3 / 0.0254**2))), rel=1e-12)
    value, limit, margin = small["checks"]["rope_fatigue"]
    assert value == 0.03 and limit == pytest.approx(9 * need, rel=1e-12) and margin > 0
    assert "rope_fatigue" in small["violations"].split(",")
    # the drum where it just holds: the cords' pull, so the tension, the same on any drum,
    # r >= 9 T / (p r), r² = 9 T / p
    edge = (9 * tension / p) ** 0.5
    for r, fails in [(1.02 * edge, False), (0.98 * edge, True)]:
        row = rs.evaluate_design({**cords, "drum_radius_m": r}, **kw)
        assert row["rope_tension_n"] == pytest.approx(tension, rel=1e-9)
        assert ("rope_fatigue" in row["violations"].split(",")) == fails, (r, row["checks"]["rope_fatigue"])
    fibre = rs.evaluate_design({**cords, "drum_radius_m": 0.03, "rope_material": "hmpe_12_strand"}, **kw)
    assert "rope_fatigue" not in fibre["checks"] and fibre["feasible"], fibre["violations"]


@pytest.mark.slow
def test_a_sweep_takes_the_rope_material_as_a_named_parameter(tmp_path):
    """``--param rope_material=...``: either in a sized space by default, one when asked,
    steel in the thesis space; the column holds the drum types' rope by name and is null
    for springs without a drum."""
    from command import cli, refused

    r = rs.sample(2000, method="sobol", seed=2, space="sized", fatigue=False, keep="all")
    d = r.designs
    on_drum = d["spring_type"].is_in(["extension", "compression", "elastomer"])
    assert set(d.filter(on_drum)["rope_material"]) == {"steel_6x36_iwrc", "hmpe_12_strand"}
    assert d.filter(~on_drum)["rope_material"].null_count() == d.filter(~on_drum).height
    steel = rs.sample(500, method="sobol", seed=2, space="sized", fatigue=False, keep="all",
                      params={"rope_material": Dimension(values=("steel_6x36_iwrc",))}).designs
    assert set(steel.filter(pl.col("spring_type") == "elastomer")["rope_material"]) == {"steel_6x36_iwrc"}
    thesis = rs.sample(500, method="sobol", seed=2, space="thesis", fatigue=False, keep="all").designs
    assert set(thesis.filter(pl.col("spring_type") == "elastomer")["rope_material"]) == {"steel_6x36_iwrc"}
    refused(cli("grid", "--n", "1e3", "--param", "rope_material=hemp", "--out", str(tmp_path / "g")),
            "--param rope_material: unknown rope hemp; known: steel_6x36_iwrc, hmpe_12_strand")
    refused(cli("grid", "--n", "1e3", "--param", "rope_material=0:1", "--out", str(tmp_path / "g")),
            "--param rope_material: unknown rope")


CORDS_8_PARTS = {"spring_type": "elastomer", "n_springs": 400, "cord_d_m": 0.01, "cord_length_m": 1.5,
                 "drum_radius_m": 0.03, "axle_gear_rb_m": 0.1, "axle_gear_la_m": 0.1, "ratio_rb": 1.0,
                 "ratio_la": 1.0, "rope_parts": 8}


def test_a_rope_whose_grooves_run_wider_than_its_lead_allows_fails_the_fleet_angle():
    """rust/core/src/load_path.rs: a rope's grooves (8 x 1.5 m of rope and 2 dead wraps at 1.1 d)
    seen from its lead sheave at the package's length, 4.318 m on a car, at most 2 degrees off
    (the Wire Rope Users Manual's grooved drum); the same rope on a larger drum wraps fewer turns."""
    narrow, wide = (rs.evaluate_design({**CORDS_8_PARTS, "drum_radius_m": r}, space="sized", model="physical",
                                       vehicle="midsize-sedan") for r in (0.03, 0.06))
    for e, r in ((narrow, 0.03), (wide, 0.06)):
        grooves = 1.1 * e["rope_d_m"] * (8 * e["travel_m"] / (2 * np.pi * r) + 2)
        assert e["drum_width_m"] == pytest.approx(grooves + 2 * e["rope_d_m"], rel=1e-12)
        value, limit, margin = e["checks"]["fleet_angle"]
        assert value == pytest.approx(np.arctan(0.5 * grooves / 4.318), rel=1e-12)
        assert limit == pytest.approx(np.radians(2), rel=1e-12) and margin == pytest.approx((value - limit) / limit)
    assert "fleet_angle" in narrow["violations"].split(",") and narrow["checks"]["fleet_angle"][2] > 0
    assert "fleet_angle" not in wide["violations"].split(",") and wide["checks"]["fleet_angle"][2] <= 0
    # the thesis space's drum is 50.8 mm whatever it spools, and no fleet angle is checked
    thesis = rs.evaluate_design(CORDS_8_PARTS | {"rope_parts": 1}, space="thesis", model="physical",
                                vehicle="midsize-sedan")
    assert "fleet_angle" not in thesis["checks"]


def test_a_countershaft_longer_than_the_room_along_the_axle_is_refused():
    """The drum (or the stack of springs on the countershaft) and both trains' gear faces within the
    vehicle's axle_room_m: a car's 1.0 m unless it gives its own."""
    e = rs.evaluate_design({**CORDS_8_PARTS, "drum_radius_m": 0.06}, space="sized", model="physical",
                           vehicle="midsize-sedan")
    length, room, margin = e["checks"]["countershaft_length"]
    assert room == sizing.AXLE_ROOM_M == 1.0 and length < room and margin == pytest.approx(length - 1.0)
    assert length > e["drum_width_m"]  # and the gears' faces
    tight = rs.vehicle("midsize-sedan", axle_room_m=0.9 * e["drum_width_m"])
    short = rs.evaluate_design({**CORDS_8_PARTS, "drum_radius_m": 0.06}, space="sized", model="physical", vehicle=tight)
    assert "countershaft_length" in short["violations"].split(",")
    assert short["checks"]["countershaft_length"][:2] == (pytest.approx(length), pytest.approx(0.9 * e["drum_width_m"]))
    # a stack of torsion springs on the countershaft is held to the same room
    coils = {"spring_type": "torsion", "n_springs": 1, "material": "hard_drawn_a227", "wire_d_m": 0.00567,
             "spring_index": 11.4, "axle_gear_rb_m": 0.0922, "axle_gear_la_m": 0.0743, "ratio_rb": 2.56, "ratio_la": 1.44}
    fits, too_long = (rs.evaluate_design({**coils, "active_coils": n}) for n in (150.0, 179.0))
    assert "countershaft_length" not in fits["violations"].split(",")
    assert "countershaft_length" in too_long["violations"].split(",")
    # the heavy presets' own rooms; the thesis space checks none
    assert sizing.axle_room_m(rs.vehicle("city-bus")) == 1.5 and sizing.axle_room_m(rs.vehicle("box-truck")) == 1.2
    thesis = rs.evaluate_design({**coils, "active_coils": 179.0}, vehicle="thesis-sedan", model="thesis")
    assert "countershaft_length" not in thesis["checks"] and thesis["feasible"]
