"""Pure launch: closed form (docs/model.md section 8) against the RK4 integration."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import rbla_sweep as rs

BASE = dict(mass_kg=907.2, wheel_radius_m=0.3048, inertia_kgm2=2.0, stiffness_n_per_m=5000.0,
            drum_radius_m=0.05, ratio=2.0, deflection_m=1.0)
KEYS = ("top_speed_mps", "peak_accel_mps2", "peak_force_n", "distance_m", "duration_s")


def test_closed_form_by_hand():
    r = rs.pure_launch(**BASE)
    ia = 0.3048**2 * 907.2 + 2.0  # r_w² m + J = 86.2812 kg·m²
    assert r["top_speed_mps"] == pytest.approx(0.3048 * 1.0 * math.sqrt(5000 / ia))
    assert r["peak_accel_mps2"] == pytest.approx(2.0 * 0.05 * 0.3048 * 5000 * 1.0 / ia)
    assert r["peak_force_n"] == 5000.0
    assert r["distance_m"] == pytest.approx(1.0 * 0.3048 / (2.0 * 0.05))
    assert r["duration_s"] == pytest.approx(math.pi / 2 * math.sqrt(ia / (4 * 0.0025 * 5000)))
    # energy: ½ k x² ends as ½ (m + J/r_w²) v²
    assert 0.5 * 5000 * 1.0 == pytest.approx(0.5 * ia / 0.3048**2 * r["top_speed_mps"] ** 2)


@settings(max_examples=50, deadline=None)
@given(
    mass=st.floats(500, 30000),
    inertia=st.floats(0, 50),
    k=st.floats(500, 30000),
    rd=st.floats(0.02, 0.16),
    ratio=st.floats(0.1, 10),
    x0=st.floats(0.05, 3.5),
)
def test_rk4_agrees_with_closed_form(mass, inertia, k, rd, ratio, x0):
    args = dict(BASE, mass_kg=mass, inertia_kgm2=inertia, stiffness_n_per_m=k, drum_radius_m=rd,
                ratio=ratio, deflection_m=x0)
    cf, rk = rs.pure_launch(**args), rs.integrate_launch(**args)
    for key in KEYS:
        assert rk[key] == pytest.approx(cf[key], rel=5e-3), key


def test_drag_and_grade_change_the_launch():
    free = rs.integrate_launch(**BASE)
    drag = rs.integrate_launch(**BASE, crr=0.009, cda_m2=0.65)
    uphill = rs.integrate_launch(**BASE, grade_rad=0.02)
    assert drag["top_speed_mps"] < free["top_speed_mps"]
    assert drag["duration_s"] > free["duration_s"]
    assert uphill["top_speed_mps"] < drag["top_speed_mps"]


@pytest.mark.parametrize("bad", [dict(stiffness_n_per_m=-1.0), dict(ratio=0.0), dict(mass_kg=float("nan"))])
def test_bad_launch_arguments(bad):
    name = next(iter(bad))
    with pytest.raises(rs.ArgumentError, match=name):
        rs.pure_launch(**{**BASE, **bad})
