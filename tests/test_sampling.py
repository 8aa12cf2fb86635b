"""The fuel does not depend on how finely a trace is sampled (docs/physical-model.md, the
engine's rotation and the vehicle's motion): the engine's rotation is a store whose falls
are credited where their energy goes, and a trace finer than 1 s is averaged to the
vehicle's motion (docs/model.md section 3)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import rbla_sweep as rs
from rbla_sweep.problem.vehicles import resolve_vehicle

from reference_fuel import reference_motion

# a 1 Hz step takes the acceleration as constant over the second and the engine's speed
# as one value, where a finer trace follows both through the second: over accelerations
# that build over 10 s or more the fuel differs by 3.5 % at most on every preset
TOLERANCE = 0.05


def _finer(cycle: rs.Cycle, hz: int) -> rs.Cycle:
    t = np.arange(cycle.time_s[0], cycle.time_s[-1] + 1e-9, 1.0 / hz)
    return rs.Cycle.from_arrays(f"{cycle.name}-{hz}hz", t, np.interp(t, cycle.time_s, cycle.speed_mps))


def _smooth(bumps: list[tuple[float, float, float]], hz: int = 10) -> rs.Cycle:
    """Runs of sin² speed (duration s, top speed m/s, stop after it s) from rest, at ``hz``."""
    total = 5.0 + sum(d + gap for d, _, gap in bumps)
    t = np.arange(0.0, total + 1e-9, 1.0 / hz)
    v, start = np.zeros_like(t), 5.0
    for duration, top, gap in bumps:
        x = np.clip((t - start) / duration, 0.0, 1.0)
        v += top * np.sin(np.pi * x) ** 2
        start += duration + gap
    return rs.Cycle.from_arrays("smooth", t, v)


@settings(max_examples=12, deadline=None, derandomize=True, database=None)
@given(vehicle=st.sampled_from(rs.vehicles()), cycle=st.sampled_from(["udds", "us06", "nycc"]),
       hz=st.integers(2, 10))
def test_a_trace_interpolated_finer_burns_the_same_fuel(vehicle, cycle, hz):
    coarse = rs.Cycle.builtin(cycle)
    b1, bk = rs.baseline(vehicle, coarse), rs.baseline(vehicle, _finer(coarse, hz))
    assert bk["fuel_j"] == pytest.approx(b1["fuel_j"], rel=TOLERANCE)
    assert bk["distance_m"] == pytest.approx(b1["distance_m"], rel=1e-3)


@settings(max_examples=12, deadline=None, derandomize=True, database=None)
@given(vehicle=st.sampled_from(rs.vehicles()),
       bumps=st.lists(st.tuples(st.floats(20, 80), st.floats(5, 25), st.floats(5, 20)), min_size=2, max_size=6))
def test_a_smooth_trace_decimated_to_1_hz_burns_the_same_fuel(vehicle, bumps):
    fine = _smooth(bumps)
    coarse = rs.Cycle.from_arrays("smooth-1hz", fine.time_s[::10], fine.speed_mps[::10])
    b10, b1 = rs.baseline(vehicle, fine), rs.baseline(vehicle, coarse)
    assert b10["fuel_j"] == pytest.approx(b1["fuel_j"], rel=TOLERANCE)
    # energy never created: the engine's rotation gives back no more than it was given
    # (here it starts at idle and every rise under traction is charged)
    for b in (b10, b1):
        assert 0 <= b["inertia_returned_j"] <= b["inertia_j"] + 1e-9
        assert b["engine_work_j"] > b["wheel_work_j"]


# the three shipped traces sampled at 10 Hz, each on the preset that drives it
TEN_HZ = [("refuse-truck", "orange_county_refuse"), ("refuse-truck", "william_h_martin_refuse"),
          ("box-truck", "hhddt_cruise")]


@pytest.mark.parametrize(("vehicle", "cycle"), TEN_HZ)
def test_a_10_hz_trace_and_its_1_hz_decimation_agree(vehicle, cycle):
    """Baselines within 10 % and the fuel cost of 105 kg within a factor 1.5: a 10 Hz logger's
    speed quantum and the engine's run-ups to each shift are what a 1 Hz step steps over
    (charging every rise without either mend gives 7-78 % and up to 11x)."""
    c = rs.Cycle.builtin(cycle)
    d = rs.Cycle.from_arrays(f"{cycle}-1hz", c.time_s[::10], c.speed_mps[::10])
    m = rs.vehicle(vehicle)["mass_kg"]
    cost = {}
    for name, cyc in (("10", c), ("1", d)):
        b, heavy = rs.baseline(vehicle, cyc), rs.baseline(vehicle, cyc, mass_kg=m + 105)
        cost[name] = (b["mpg"], heavy["fuel_j"] / b["fuel_j"] - 1)
    assert cost["10"][0] == pytest.approx(cost["1"][0], rel=0.10)
    assert 1 / 1.5 < cost["10"][1] / cost["1"][1] < 1.5


def test_the_motion_averages_a_fine_trace_and_leaves_a_1_hz_one():
    udds = rs.Cycle.builtin("udds")
    # a 1 Hz trace is its own motion, so its steps (and every 1 Hz row) are unchanged
    assert np.array_equal(reference_motion(udds.time_s, udds.speed_mps), udds.speed_mps)
    # a 10 Hz staircase of 0.1 mph quanta: the motion is a ramp, its distance kept
    t = np.arange(0.0, 60.0 + 1e-9, 0.1)
    stairs = np.floor(t / 0.5) * 0.0447
    motion = reference_motion(t, stairs)
    slope = np.diff(motion[10:-10]) / 0.1
    assert np.max(np.diff(stairs)) / 0.1 == pytest.approx(0.447)  # the raw trace's bursts
    assert 0.6 * 0.0894 < slope.min() and slope.max() < 1.2 * 0.0894  # the motion's ramp
    c = rs.Cycle.from_arrays("stairs", t, stairs)
    assert rs.baseline("midsize-sedan", c)["distance_m"] == pytest.approx(c.distance_m, rel=1e-3)

