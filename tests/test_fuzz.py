"""Generated input against the contract of issue 14: an input is accepted, or refused with
an ``rs.RblaError`` (one printable line and exit 2 on the command line) — never a
traceback, a panic or a crash, and no file left behind by a refused run.

A few hundred examples per test by default (bounded time in CI); set RBLA_FUZZ_EXAMPLES for
more. Deterministic: hypothesis derandomised."""

from __future__ import annotations

import contextlib
import io
import math
import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import rbla_sweep as rs
from rbla_sweep import cli
from rbla_sweep.spec import load_spec
from rbla_sweep.vehicles import resolve_vehicle

EXAMPLES = int(os.environ.get("RBLA_FUZZ_EXAMPLES", "150"))
FUZZ = settings(max_examples=EXAMPLES, derandomize=True, deadline=None, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

# values a careless or hostile user types
WORDS = st.sampled_from(["", "0", "-1", "1", "1.5", "1e308", "1e-300", "nan", "inf", "-inf", "9" * 400, "true", "x",
                         "udds", "hwfet", "thesis", "physical", "lockup", "ideal", "material", "static", "all", "pareto",
                         "extension", "torsion", "\x1b[31m", "<img src=x>", "a,b", "1:2", "1:2:3", "0.01:0.02:1e6",
                         "mpg_gain_pct:max", "rbla_mass_kg:min", "fuel_saved_pct:max", "gain_worst:max",
                         "wire_d_m=0.001:0.002:nan", "wire_d_m=0.001:0.002:inf", "n_springs=1.5:1.6", "ratio_rb=1,1,1",
                         "cord_d_m=0.01:0.02:1e6", "wire_d_m=1e-300:1e-299", "material=natural_rubber", "spring_type=spiral",
                         "ratio_la=0.1:10:3", "udds,hwfet", "udds,udds", "mpg_gain_pct:max,mpg_gain_pct:max"])
NUMBERS = st.one_of(st.integers(-10**30, 10**30), st.floats(allow_nan=True, allow_infinity=True), st.booleans(),
                    st.text(max_size=5), st.none())


def _run_cli(argv: list[str]) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = cli.main(argv)
    return code, err.getvalue()


FLAGS = ["--n", "--cycle", "--vehicle", "--model", "--policy", "--stress-model", "--safety-factor", "--param",
         "--keep", "--objectives", "--seed", "--method"]


@FUZZ
@given(command=st.sampled_from(["grid", "sample"]),
       pairs=st.lists(st.tuples(st.sampled_from(FLAGS), WORDS), max_size=4))
def test_cli_arguments(tmp_path_factory, command, pairs):
    out = tmp_path_factory.mktemp("o")
    argv = [command, "--n", "200", "--out", str(out), "--quiet"]
    for flag, value in pairs:
        if flag in ("--seed", "--method") and command == "grid":
            continue
        argv += [flag, value]
    try:
        code, err = _run_cli(argv)
    except SystemExit as e:  # argparse refusing a choice: exit 2 with its usage line
        assert e.code == 2
        return
    assert code in (0, 2), err
    if code == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("rbla-sweep: error:") and lines[0].isprintable(), err
        assert not (out / "pareto.parquet").exists() and not (out / "designs.parquet").exists()


CELLS = st.one_of(st.floats(allow_nan=True, allow_infinity=True).map(repr), st.sampled_from(["", "x", "1e400", "-0"]),
                  st.integers(-10, 200).map(str))
COLUMNS = st.sampled_from(["time_s", "speed_mps", "speed_kmh", "speed_mph", "grade_rad", "grade_deg", ""])


@FUZZ
@given(header=st.lists(COLUMNS, min_size=1, max_size=4), rows=st.lists(st.lists(CELLS, max_size=5), max_size=8))
def test_cycle_files(tmp_path_factory, header, rows):
    path = tmp_path_factory.mktemp("c") / "c.csv"
    path.write_text("\n".join([",".join(header), *(",".join(r) for r in rows)]) + "\n")
    try:
        c = rs.Cycle.from_csv(path)
    except rs.RblaError as e:
        assert str(e)
        return
    assert len(c) >= 2 and all(math.isfinite(v) and 0 <= v <= 150 for v in c.speed_mps)


VEHICLE_KEYS = st.sampled_from([*rs._core.VEHICLE_FIELDS, "name", "preset", "nope"])


@FUZZ
@given(values=st.dictionaries(VEHICLE_KEYS, NUMBERS, max_size=3))
def test_vehicles(values):
    try:
        v = resolve_vehicle(values)
        r = rs.evaluate_design(vehicle=v)
    except rs.RblaError:
        return
    assert isinstance(r["feasible"], bool)


SPEC_LINES = st.tuples(st.sampled_from(sorted(rs.spec.SPEC_KEYS - {"params"}) + ["bogus"]),
                       st.sampled_from(['5', 'true', '"udds"', '""', '[]', '["a"]', '1e400', 'nan', '"x:max"',
                                        '["mpg_gain_pct:max"]', '-1', '2.5']))


@FUZZ
@given(lines=st.lists(SPEC_LINES, max_size=4, unique_by=lambda x: x[0]),
       param=st.tuples(st.sampled_from(["wire_d_m", "n_springs", "ratio_rb", "nope", "material"]),
                       st.sampled_from(['"0.001:0.002"', '"1:nan"', '5', 'true', '["a"]', '"1,1"', '[1, 2]'])))
def test_spec_files(tmp_path_factory, lines, param):
    path: Path = tmp_path_factory.mktemp("s") / "s.toml"
    path.write_text("\n".join(f"{k} = {v}" for k, v in lines) + f"\n[params]\n{param[0]} = {param[1]}\n")
    try:
        load_spec(path)
    except rs.RblaError as e:
        assert str(e)


@FUZZ
@given(n=NUMBERS, chunk=NUMBERS, seed=NUMBERS)
def test_sweep_api_numbers(n, chunk, seed):
    # a valid large n would only take time: the bounds are what is tested
    assume(not (isinstance(n, (int, float)) and not isinstance(n, bool) and math.isfinite(n) and 3000 <= n <= 1e12))
    try:
        r = rs.sample(n, seed=seed, chunk_size=chunk, fatigue=False, keep="pareto")
    except rs.RblaError:
        return
    except MemoryError:  # pragma: no cover - a bound is missing
        pytest.fail(f"n={n!r} chunk={chunk!r} allocated without bound")
    assert r.summary["designs"] >= 1
