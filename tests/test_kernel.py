"""The Rust kernel against the numpy reference, and the invariants of docs/model.md section 4."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from reference import random_mechanisms, reference_kernel

import rbla_sweep as rs

RW = 0.3048
ROAD = {"crr": 0.009, "cda_m2": 0.65, "air_density_kgm3": 1.2}
COLUMNS = ["e_rb_j", "e_la_j", "theta_end_rad", "n_rb_engagements", "n_la_engagements"]


def run(cycle, mech, policy, road_load, base_mass_kg=907.2):
    return rs.simulate_mechanism(
        cycle, base_mass_kg=base_mass_kg, wheel_radius_m=RW, policy=policy, road_load=road_load, **mech
    )


@pytest.mark.parametrize("cycle_name", ["udds", "hwfet"])
@pytest.mark.parametrize("policy", ["lockup", "ideal"])
@pytest.mark.parametrize("road_load", [None, ROAD], ids=["thesis", "road"])
@pytest.mark.slow
def test_matches_numpy_reference(cycle_name, policy, road_load):
    cyc = rs.Cycle.builtin(cycle_name)
    mech = random_mechanisms(np.random.default_rng(7), 3000)
    got = run(cyc, mech, policy, road_load)
    want = reference_kernel(cyc.time_s, cyc.speed_mps, cyc.grade_rad, wheel_radius_m=RW,
                            policy=policy, road_load=road_load, **mech)
    for col in ("e_rb_j", "e_la_j", "theta_end_rad", "engage_v2_rb", "engage_v2_la"):
        np.testing.assert_allclose(got[col].to_numpy(), want[col], rtol=1e-9, atol=1e-9, err_msg=col)
    for col in ("n_rb_engagements", "n_la_engagements"):
        np.testing.assert_array_equal(got[col].to_numpy(), want[col], err_msg=col)
    # the sample recovers something: the comparison is not between two zero arrays
    assert (got["e_la_j"] > 0).mean() > 0.5


# random valid cycles: positive time steps, non-negative speeds, optional grade
cycles_st = st.integers(min_value=2, max_value=60).flatmap(
    lambda n: st.tuples(
        st.lists(st.floats(0.2, 3.0), min_size=n - 1, max_size=n - 1),
        st.lists(st.floats(0.0, 35.0), min_size=n, max_size=n),
        st.lists(st.floats(-0.08, 0.08), min_size=n, max_size=n),
    )
)


def make_cycle(spec, with_grade):
    dts, speeds, grades = spec
    t = np.concatenate([[0.0], np.cumsum(dts)])
    return rs.Cycle.from_arrays("random", t, speeds, grades if with_grade else None)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    spec=cycles_st,
    seed=st.integers(0, 2**32 - 1),
    policy=st.sampled_from(["lockup", "ideal"]),
    road=st.booleans(),
)
@pytest.mark.slow
def test_invariants_on_random_cycles(spec, seed, policy, road):
    cyc = make_cycle(spec, with_grade=road)
    mech = random_mechanisms(np.random.default_rng(seed), 64)
    df = run(cyc, mech, policy, ROAD if road else None)
    e_rb, e_la, th = (df[c].to_numpy() for c in ("e_rb_j", "e_la_j", "theta_end_rad"))
    scale = 1e-9 * np.maximum(1.0, e_rb)
    eta, tau0, k = mech["release_efficiency"], mech["preload_nm"], mech["kappa"]
    # 0 ≤ θ ≤ θmax (to the rounding of the kernel's shifted angle θ + τ0/κ)
    slack = 1e-12 * (mech["theta_max"] + tau0 / k)
    assert np.all(th >= -slack) and np.all(th <= mech["theta_max"] + slack)
    # 0 ≤ E_LA ≤ η E_RB; what was taken in and not released is in the spring:
    # E_RB − E_LA / η = τ0 θ_end + ½ κ θ_end²
    assert np.all(e_la >= -scale) and np.all(e_la <= eta * e_rb + scale)
    np.testing.assert_allclose(e_rb - e_la / eta, tau0 * th + 0.5 * k * th**2, rtol=1e-9, atol=1e-6)
    if not road:
        # energy never created: E_RB ≤ ½ m_RB Σ max(0, v_{i−1}² − v_i²)
        m_rb = mech["mass_kg"] + mech["inertia_rb"] / RW**2
        assert np.all(e_rb <= m_rb * cyc.braking_ke_per_kg * (1 + 1e-9) + 1e-9)


@settings(max_examples=25, deadline=None)
@given(spec=cycles_st, policy=st.sampled_from(["lockup", "ideal"]))
def test_trace_agrees_with_batch_and_bounds(spec, policy):
    cyc = make_cycle(spec, with_grade=False)
    mech = {k: float(v[0]) for k, v in random_mechanisms(np.random.default_rng(3), 1).items()}
    tr = rs.trace_mechanism(cyc, wheel_radius_m=RW, policy=policy, **mech)
    df = run(cyc, mech, policy, None)
    assert tr.height == len(cyc) - 1
    slack = 1e-12 * (mech["theta_max"] + mech["preload_nm"] / mech["kappa"])
    assert tr["theta_rad"].min() >= -slack and tr["theta_rad"].max() <= mech["theta_max"] + slack
    assert tr["theta_rad"][-1] == df["theta_end_rad"][0]
    assert set(tr["mode"].unique()) <= {"idle", "rb", "la"}


def test_nothing_recovered_without_spring(udds):
    mech = random_mechanisms(np.random.default_rng(1), 200)
    zero_travel = run(udds, {**mech, "theta_max": 0.0}, "lockup", None)
    assert (zero_travel["e_rb_j"] == 0).all() and (zero_travel["e_la_j"] == 0).all()
    soft = run(udds, {**mech, "kappa": 1e-12, "preload_nm": 0.0}, "ideal", ROAD)  # no force at all
    assert soft["e_rb_j"].max() < 1e-6


def test_independent_of_batch_order_and_threads(udds):
    mech = random_mechanisms(np.random.default_rng(11), 5000)
    full = run(udds, mech, "lockup", ROAD)
    perm = np.random.default_rng(2).permutation(5000)
    shuffled = run(udds, {k: v[perm] for k, v in mech.items()}, "lockup", ROAD)
    for c in COLUMNS:
        assert np.array_equal(full[c].to_numpy()[perm], shuffled[c].to_numpy())
    # batch sizes that do not divide the lane or task width
    parts = [run(udds, {k: v[a:b] for k, v in mech.items()}, "lockup", ROAD) for a, b in ((0, 7), (7, 1500), (1500, 5000))]
    for c in COLUMNS:
        assert np.array_equal(full[c].to_numpy(), np.concatenate([p[c].to_numpy() for p in parts]))


@pytest.mark.slow
def test_thread_count_does_not_change_results(tmp_path):
    """Runs the kernel in fresh interpreters with RAYON_NUM_THREADS=1 and 2."""
    import subprocess
    import sys

    script = (
        "import numpy as np, sys; sys.path.insert(0, %r)\n"
        "from reference import random_mechanisms\n"
        "import rbla_sweep as rs\n"
        "m = random_mechanisms(np.random.default_rng(5), 20000)\n"
        "df = rs.simulate_mechanism('udds', base_mass_kg=907.2, wheel_radius_m=0.3048, **m)\n"
        "df.write_parquet(sys.argv[1])\n" % str(__import__("pathlib").Path(__file__).parent)
    )
    import os

    import polars as pl

    outs = []
    for threads in ("1", "2"):
        out = tmp_path / f"t{threads}.parquet"
        env = {**os.environ, "RAYON_NUM_THREADS": threads}
        subprocess.run([sys.executable, "-c", script, str(out)], check=True, env=env)
        outs.append(pl.read_parquet(out))
    assert outs[0].equals(outs[1])


def test_broadcasting_and_gain(udds):
    df = rs.simulate_mechanism(udds, mass_kg=1000.0, base_mass_kg=907.2, wheel_radius_m=RW,
                               kappa=[5.0, 10.0, 20.0], theta_max=40.0, ratio_rb=0.8, ratio_la=0.5,
                               inertia_rb=2.0, inertia_la=2.0)
    assert df.height == 3
    e_r = 907.2 * udds.positive_ke_per_kg
    np.testing.assert_allclose(df["gain"].to_numpy(), df["e_la_j"].to_numpy() / e_r)


@pytest.mark.parametrize("policy", ["lockup", "ideal"])
@pytest.mark.slow
def test_every_lane_implementation_gives_the_same_bits(tmp_path, policy):
    """RBLA_SIMD=scalar|avx2|avx512 (where the CPU has it) must agree to the last bit."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    import polars as pl

    script = (
        "import numpy as np, sys; sys.path.insert(0, %r)\n"
        "from reference import random_mechanisms\n"
        "import polars as pl, rbla_sweep as rs\n"
        "m = random_mechanisms(np.random.default_rng(9), 3001)\n"
        "a = rs.simulate_mechanism('udds', base_mass_kg=907.2, wheel_radius_m=0.3048, policy=%r, **m)\n"
        "b = rs.simulate_mechanism('udds', base_mass_kg=907.2, wheel_radius_m=0.3048, policy=%r,\n"
        "    road_load={'crr': 0.009, 'cda_m2': 0.65}, **m)\n"
        "pl.concat([a, b]).write_parquet(sys.argv[1])\n"
        "print(rs._core.simd())\n" % (str(Path(__file__).parent), policy, policy)
    )
    outs = {}
    for simd in ("scalar", "avx2", "avx512"):
        out = tmp_path / f"{simd}.parquet"
        r = subprocess.run([sys.executable, "-c", script, str(out)], check=True, capture_output=True, text=True,
                           env={**os.environ, "RBLA_SIMD": simd})
        used = r.stdout.strip()
        outs[used] = pl.read_parquet(out)
    assert "scalar" in outs  # always available
    if rs._core.simd() != "scalar":
        assert len(outs) >= 2  # and at least one SIMD implementation was compared with it
    first = next(iter(outs.values()))
    assert all(first.equals(o) for o in outs.values()), sorted(outs)
