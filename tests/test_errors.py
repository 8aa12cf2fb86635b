"""Bad arguments raise ArgumentError (a ValueError) naming the argument; no panic."""

from __future__ import annotations

import numpy as np
import polars as pl
import pytest

import rbla_sweep as rs

GOOD = dict(mass_kg=1000.0, base_mass_kg=907.2, wheel_radius_m=0.3048, kappa=10.0, theta_max=30.0,
            ratio_rb=1.0, ratio_la=1.0, inertia_rb=2.0, inertia_la=2.0)


@pytest.mark.parametrize(
    ("change", "fragment"),
    [
        (dict(kappa=-1.0), "kappa"),
        (dict(kappa=0.0), "kappa"),
        (dict(ratio_rb=0.0), "ratio_rb"),
        (dict(ratio_la=[1.0, float("nan")]), r"ratio_la\[1\]"),
        (dict(theta_max=float("inf")), "theta_max"),
        (dict(inertia_la=-0.1), "inertia_la"),
        (dict(mass_kg="heavy"), "mass_kg"),
        (dict(kappa=[1.0, 2.0], theta_max=[1.0, 2.0, 3.0]), "mismatched lengths"),
        (dict(kappa=np.ones((2, 2))), "1-D"),
        (dict(wheel_radius_m=0.0), "wheel_radius_m"),
        (dict(base_mass_kg=-5.0), "base_mass_kg"),
        (dict(policy="greedy"), "policy"),
        (dict(road_load={"crr": 0.01, "drag": 1.0}), "road_load"),
        (dict(road_load={"crr": -0.01}), "crr"),
    ],
)
def test_bad_arguments(change, fragment):
    with pytest.raises(rs.ArgumentError, match=fragment) as e:
        rs.simulate_mechanism("udds", **{**GOOD, **change})
    assert isinstance(e.value, ValueError)


def test_error_hierarchy():
    assert issubclass(rs.ArgumentError, rs.RblaError)
    assert issubclass(rs.CycleError, rs.RblaError)
    assert issubclass(rs.RblaError, ValueError)


def test_non_contiguous_arrays_are_accepted():
    k = np.linspace(1, 20, 20)[::2]
    df = rs.simulate_mechanism("udds", **{**GOOD, "kappa": k})
    assert df.height == 10


def _fatigue_args(material_code: float) -> tuple[np.ndarray, np.ndarray]:
    design = {**rs.DEFAULT_DESIGNS["torsion"], "material": material_code}
    row = [float(design.get(p, np.nan)) for p in rs._core.PARAMETERS]
    return np.array([rs.SPRING_TYPES.index("torsion")], dtype=np.uint8), np.array([row])


def _context(**kw):
    return rs._core.SweepContext(rs.vehicle("thesis-sedan"), [rs.Cycle.builtin("udds").arrays()], **kw)


def test_private_batch_functions_refuse_bad_codes_without_a_panic():
    ctx = _context()
    codes, params = _fatigue_args(1.0)
    assert rs._core.fatigue_batch(codes, params, ctx)["damage_per_run"].shape == (1,)
    for bad in (8.0, -1.0, 0.5, float("nan")):  # a material code outside the table
        codes, params = _fatigue_args(bad)
        with pytest.raises(rs.ArgumentError, match=r"params\[0\]\.material"):
            rs._core.fatigue_batch(codes, params, ctx)
    with pytest.raises(rs.ArgumentError, match=r"spring_type\[0\]"):
        rs._core.fatigue_batch(np.array([9], dtype=np.uint8), params, ctx)


def test_given_designs_are_checked_and_named():
    ctx = _context()
    t = "torsion"
    good = rs.space.dimensions.core_design(t, {k: v for k, v in rs.DEFAULT_DESIGNS[t].items() if k != "spring_type"})
    assert pl.DataFrame(rs._core.DesignSpace.designs([(t, np.array([good, good]))]).chunk(ctx))["design_id"].to_list() == [0, 1]
    with pytest.raises(rs.ArgumentError, match=r"designs\[0\]: .*parameters"):
        rs._core.DesignSpace.designs([(t, np.array([good[:-1]]))])
    with pytest.raises(rs.ArgumentError, match=r"designs\[0\]\.material"):
        rs._core.DesignSpace.designs([(t, np.array([[99.0, *good[1:]]]))])
    n = rs._core.spring_parameters(t).index("n_springs")
    with pytest.raises(rs.ArgumentError, match=r"designs\[1\]\.n_springs: must be a whole number"):
        rs._core.DesignSpace.designs([(t, np.array([good, [*good[:n], 1.5, *good[n + 1:]]]))])


@pytest.mark.parametrize("kw, field", [({"model": "nope"}, "model"), ({"policy": "x"}, "policy"),
                                       ({"stress_model": "x"}, "stress_model"), ({"safety_factor": 0.5}, "safety_factor")])
def test_a_bad_context_argument_is_named(kw, field):
    with pytest.raises(rs.ArgumentError, match=field):
        _context(**kw)
    with pytest.raises(rs.ArgumentError, match="cycle"):
        rs._core.SweepContext(rs.vehicle("thesis-sedan"), [])


@pytest.mark.parametrize("spec", [("range", 0.01), ("range", "a", 0.02, False), (), ("choice",), (1, 2)])
def test_a_malformed_sample_range_is_an_argument_error(spec):
    parts = rs.sweep.run.core_ranges(rs.space.dimensions.resolve_spaces(None), 10)
    t, n, ranges = parts[0]
    ranges = [spec, *ranges[1:]]
    with pytest.raises(rs.ArgumentError, match="material"):
        rs._core.DesignSpace.sample([(t, n, ranges)], "sobol", 0)
