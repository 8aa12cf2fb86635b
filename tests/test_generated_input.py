"""Generated input against the bad-input contract (test_bad_input.py): an input is accepted, or refused with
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
from rbla_sweep.cli import parser as cli
from rbla_sweep.problem.spec import SPEC_KEYS, load_spec
from rbla_sweep.problem.vehicles import resolve_vehicle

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


def _ended_cleanly(code: int, err: str) -> bool:
    """Accepted (0), or refused (2) in one printable line; True when refused."""
    assert code in (0, 2), err
    if code == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("rbla-sweep: error:") and lines[0].isprintable(), err
    return code == 2


def _refused(argv: list[str]) -> bool:
    """Runs the CLI on ``argv``: True when it refused them (argparse's exit 2 with its usage
    line, or the command's own one-line refusal), False when it ran."""
    try:
        code, err = _run_cli(argv)
    except SystemExit as e:  # argparse refusing a choice: exit 2 with its usage line
        assert e.code == 2
        return True
    return _ended_cleanly(code, err)


FLAGS = ["--n", "--cycle", "--vehicle", "--model", "--policy", "--stress-model", "--safety-factor", "--param",
         "--keep", "--objectives", "--seed", "--method"]


@FUZZ
@given(command=st.sampled_from(["grid", "sample"]),
       pairs=st.lists(st.tuples(st.sampled_from(FLAGS), WORDS), max_size=4))
@pytest.mark.slow
def test_cli_arguments(tmp_path_factory, command, pairs):
    out = tmp_path_factory.mktemp("o")
    argv = [command, "--n", "200", "--out", str(out), "--quiet"]
    for flag, value in pairs:
        if flag in ("--seed", "--method") and command == "grid":
            continue
        argv += [flag, value]
    if _refused(argv):
        assert not (out / "pareto.parquet").exists() and not (out / "designs").exists()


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
@pytest.mark.slow
def test_vehicles(values):
    try:
        v = resolve_vehicle(values)
        r = rs.evaluate_design(vehicle=v)
    except rs.RblaError:
        return
    assert isinstance(r["feasible"], bool)


SPEC_LINES = st.tuples(st.sampled_from(sorted(SPEC_KEYS - {"params"}) + ["bogus"]),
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


# --- optimize, test-car files, altered folders, the lock ---

SOME = settings(FUZZ, max_examples=max(20, EXAMPLES // 5))  # each example a small search
OPT_FLAGS = ["--evals", "--from", "--algorithm", "--space", "--seed", "--param", "--objectives", "--safety-factor",
             "--stress-model", "--cycle", "--spec"]


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """A finished small sweep (thesis model): a start, a folder to read and to alter."""
    out = tmp_path_factory.mktemp("finished") / "run"
    assert cli.main(["grid", "--n", "20000", "--model", "thesis", "--vehicle", "thesis-sedan", "--keep", "pareto",
                     "--out", str(out), "--quiet"]) == 0
    return out


@SOME
@given(pairs=st.lists(st.tuples(st.sampled_from(OPT_FLAGS), st.one_of(WORDS, st.sampled_from(
    ["FINISHED", "/nonexistent", "nsga2", "pymoo-nsga2", "sized", "1e15", "300", "OUT"]))), max_size=3))
def test_optimize_arguments(tmp_path_factory, finished, pairs):
    out = tmp_path_factory.mktemp("o")
    argv = ["optimize", "--evals", "300", "--model", "thesis", "--vehicle", "thesis-sedan", "--out", str(out), "--quiet"]
    for flag, value in pairs:
        argv += [flag, {"FINISHED": str(finished), "OUT": str(out)}.get(value, value)]
    if _refused(argv):
        assert not (out / "optimized.parquet").exists() and not (out / "history.parquet").exists()
    assert (finished / "complete.json").exists()  # a start is never harmed


CAR_COLUMNS = ["make", "model", "test_vehicle_id", "test_weight_lb", "target_a_lbf", "target_b_lbf_per_mph",
               "target_c_lbf_per_mph2", "displacement_l", "rated_hp", "gears", "n_v_ratio", "transmission", "hot_udds_mpg"]


@FUZZ
@given(cells=st.lists(st.one_of(CELLS, st.sampled_from(["A", "CVT", "M", "AV-S", "ACURA", "ILX"])),
                      min_size=len(CAR_COLUMNS), max_size=len(CAR_COLUMNS)),
       drop=st.sets(st.sampled_from(CAR_COLUMNS), max_size=2), key=st.sampled_from(["0", "1", "ACURA ILX", "²", "x"]))
@pytest.mark.slow
def test_test_car_files(tmp_path_factory, cells, drop, key):
    from rbla_sweep.problem.car_list import test_cars

    row = test_cars().row(0, named=True)
    values = {c: (cells[i] if i % 3 == 0 else str(row[c])) for i, c in enumerate(CAR_COLUMNS) if c not in drop}
    path = tmp_path_factory.mktemp("t") / "cars.csv"
    path.write_text(",".join(values) + "\n" + ",".join(str(v).replace(",", " ") for v in values.values()) + "\n")
    try:
        v = resolve_vehicle(f"testcar:{path}:{key}")
        r = rs.evaluate_design(vehicle=v, model="physical")
    except rs.RblaError as e:
        assert str(e).isprintable()
        return
    assert math.isfinite(r["fuel_j"]) and r["fuel_j"] > 0


@SOME
@given(target=st.sampled_from(["pareto.parquet", "designs/part-0000000000000.parquet", "complete.json"]),
       how=st.sampled_from(["truncate", "garbage", "empty", "remove", "json_list", "json_text"]),
       at=st.floats(0.0, 1.0), reader=st.sampled_from(["report", "plot", "inspect", "optimize"]))
@pytest.mark.slow
def test_altered_folders(tmp_path_factory, finished, target, how, at, reader):
    import shutil

    folder = tmp_path_factory.mktemp("a") / "run"
    shutil.copytree(finished, folder)
    path = folder / target
    data = path.read_bytes()
    if how == "truncate":
        path.write_bytes(data[: int(len(data) * at)])
    elif how == "garbage":
        path.write_bytes(b"PAR1" + bytes(range(256)) * 4)
    elif how == "empty":
        path.write_bytes(b"")
    elif how == "remove":
        path.unlink()
    else:
        path.write_text("[1, 2]" if how == "json_list" else '"text"')
    elsewhere = tmp_path_factory.mktemp("w")
    argv = {"report": ["report", str(folder), "-o", str(elsewhere / "r.html")],
            "plot": ["plot", "pareto", str(folder), "-o", str(elsewhere / "p.png")],
            "inspect": ["inspect", str(folder), "--design-id", "0"],
            "optimize": ["optimize", "--evals", "300", "--from", str(folder), "--model", "thesis", "--vehicle",
                         "thesis-sedan", "--out", str(elsewhere / "o"), "--quiet"]}[reader]
    code, err = _run_cli(argv)
    _ended_cleanly(code, err)


@FUZZ
@given(content=st.one_of(st.sampled_from(["", "x", "-1", "0", "1", "99999999999999999999", str(os.getpid()), " 1 \n"]),
                         st.text(max_size=8)))
@pytest.mark.slow
def test_lock_files(tmp_path_factory, content):
    from rbla_sweep.io.files import LOCK

    out = tmp_path_factory.mktemp("l")
    (out / LOCK).write_text(content)
    code, err = _run_cli(["grid", "--n", "200", "--out", str(out), "--quiet"])
    assert code in (0, 2), err
    if code == 2:
        assert "lock" in err or "in use" in err, err
        assert not (out / "pareto.parquet").exists()
    else:
        assert (out / "complete.json").exists() and not (out / LOCK).exists()


# the fleet's and calibration's surfaces: each argument accepted or refused in one line, and
# a refused run leaves a finished folder of another kind as it was

FLEET_FLAGS = ["--vehicles", "--evals", "--seed", "--param", "--objectives", "--cycle", "--space", "--vehicle",
               "--safety-factor"]
FLEET_WORDS = st.one_of(WORDS, st.sampled_from([
    "midsize-sedan", "city-bus,midsize-sedan", "testcar:520", "testcar:NOPE", "presets,", "x.csv", "100", "300",
    "rbla_mass_kg:min,fuel_saved_pct:max", "ratio_la=1e-300:1e300", "material=hot_coiled_51crv4", "thesis"]))


def _files(folder: Path) -> dict[str, int]:
    return {str(p.relative_to(folder)): p.stat().st_mtime_ns for p in sorted(folder.rglob("*"))}


@SOME
@given(pairs=st.lists(st.tuples(st.sampled_from(FLEET_FLAGS), FLEET_WORDS), max_size=3))
@pytest.mark.slow
def test_fleet_arguments(finished, pairs):
    """Every fleet argument accepted or refused in one line; refused, the finished sweep in
    --out is as it was."""
    argv = ["fleet", "--vehicles", "midsize-sedan", "--evals", "100", "--out", str(finished), "--quiet"]
    for flag, value in pairs:
        argv += [flag, value]
    before = _files(finished)
    _refused(argv)
    assert _files(finished) == before  # a sweep's folder is refused to a fleet unless --overwrite


CAL_FLAGS = ["--vehicle", "--trace", "--columns", "--figures", "--prior", "--from-test-car", "--out"]
CAL_WORDS = st.one_of(WORDS, st.sampled_from([
    "testcar:520", "TRACE", "t=time_s,v=speed_kmh,f=fuel_ccps", "t=time_s,v=speed_mps,f=fuel_ccps", "t=time_s,t=speed_mps",
    "bag1,hwfet", "bag9", "1e200", "0", "OUT", "missing/car.toml", "car.json"]))


@SOME
@given(pairs=st.lists(st.tuples(st.sampled_from(CAL_FLAGS), CAL_WORDS), max_size=3))
@pytest.mark.slow
def test_calibrate_arguments(tmp_path_factory, pairs):
    """Every calibrate argument accepted or refused in one line; refused, no file written."""
    folder = tmp_path_factory.mktemp("c")
    trace = folder / "trace.csv"
    trace.write_text("t,v,f\n" + "".join(f"{t},{min(t, 60 - t) * 0.5 if t < 60 else 0},{0.3 + 0.01 * t}\n"
                                           for t in range(0, 80)))
    out = folder / "car.toml"
    argv = ["calibrate", "--vehicle", "testcar:520", "--from-test-car", "--out", str(out), "--quiet"]
    for flag, value in pairs:
        value = {"TRACE": str(trace), "OUT": str(out)}.get(value, value)
        argv += [flag] if flag == "--from-test-car" else [flag, value]
    if _refused(argv):
        assert not out.exists() and not any(p.name.startswith(".") for p in folder.iterdir())
