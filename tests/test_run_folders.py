"""Run folders holding one run, readers that refuse what is not a finished run, user traces
read again on the trace a run recorded, search starts and writes, files a user gives, JSON
lines."""

from __future__ import annotations

import numpy as np
import pytest

import rbla_sweep as rs

from command import cli, refused


THESIS = dict(model="thesis", vehicle="thesis-sedan", fatigue=False)


def test_a_run_into_a_folder_of_another_kind_leaves_only_its_own_files(tmp_path):
    """Optimize into a finished sweep's folder (and back), asked to
    (``overwrite``: refused otherwise), leaves no file of the earlier run for
    report, plot, inspect or --from to present as this one."""
    out = tmp_path / "o"
    rs.grid(2000, out=out, keep="pareto", **THESIS)
    rs.optimize(500, out=out, overwrite=True, **THESIS)
    assert sorted(p.name for p in out.iterdir()) == ["complete.json", "history.parquet", "optimized.parquet"]
    assert rs.io.files.front_file(out).name == "optimized.parquet"
    rs.grid(2000, out=out, keep="pareto", overwrite=True, **THESIS)
    assert sorted(p.name for p in out.iterdir()) == ["complete.json", "designs", "pareto.parquet"]


def test_a_run_over_a_user_trace_is_read_again_on_that_trace(tmp_path):
    """A run over a user's file named like a built-in cycle (udds.csv) is
    inspected on the trace it ran, not the built-in, and still after the file is gone."""
    udds = rs.Cycle.builtin("udds")
    path = tmp_path / "udds.csv"
    speeds = udds.speed_mps * 1.2
    path.write_text("time_s,speed_mps\n" + "".join(f"{t:g},{float(v)!r}\n" for t, v in zip(udds.time_s, speeds)))
    out = tmp_path / "run"
    rs.grid(2000, cycle=str(path), out=out, keep="feasible", model="thesis", vehicle="thesis-sedan", fatigue=False)
    import polars as pl

    design_id = int(pl.read_parquet(out / "designs")["design_id"][0])
    x = rs.inspect(out, design_id=design_id)
    assert np.array_equal(x.trace["speed_mps"].to_numpy(), speeds[1:])
    path.unlink()
    again = rs.inspect(out, design_id=design_id)
    assert again.trace.equals(x.trace)
    meta = rs.read_metadata(out / "designs")
    assert meta["cycle_records"][0]["fingerprint"] == rs.Cycle.from_arrays("udds", udds.time_s, speeds).fingerprint
    # a built-in cycle is recorded by its fingerprint alone
    rs.grid(2000, out=tmp_path / "b", keep="pareto", **THESIS)
    rec = rs.read_metadata(tmp_path / "b" / "pareto.parquet")["cycle_records"][0]
    assert rec["fingerprint"] == udds.fingerprint and "time_s" not in rec


@pytest.mark.slow
def test_a_cycle_name_that_makes_a_column_twice_is_refused(tmp_path):
    """Udds and a file gain_pct.csv would both make mpg_gain_pct."""
    path = tmp_path / "gain_pct.csv"
    path.write_text("time_s,speed_mps\n0,0\n1,5\n2,10\n3,5\n4,0\n")
    r = cli("grid", "--n", "300", "--cycle", f"udds,{path}", "--out", str(tmp_path / "o"))
    refused(r, "gain_pct")
    with pytest.raises(rs.CycleError, match="gain_pct"):
        rs.optimize(300, cycle=["udds", str(path)])


def test_a_search_with_only_discrete_parameters_free_or_a_zero_width_range_runs(tmp_path):
    """One objective and nothing continuous to polish; a range of
    zero width fixes its parameter, as grid and sample take it."""
    fixed = {"spring_type": rs.Dimension(values=("torsion",)), **{
        k: rs.Dimension(values=(v,)) for k, v in [("wire_d_m", 0.005), ("spring_index", 8.0), ("active_coils", 20.0),
                                                 ("axle_gear_rb_m", 0.1), ("axle_gear_la_m", 0.1)]},
        "ratio_rb": rs.Dimension(values=(1.0, 2.0)), "ratio_la": rs.Dimension(values=(1.0, 2.0))}
    r = rs.optimize(300, params=fixed, objectives=[("mpg_gain_pct", "max")], **THESIS)
    assert r.summary["polish"] == []
    r = rs.optimize(300, params={"ratio_la": rs.Dimension(0.5, 0.5)}, **THESIS)
    assert (r.pareto["ratio_la"] == 0.5).all()


@pytest.mark.slow
def test_a_failed_search_write_leaves_no_file_and_names_the_one_it_could_not_write(tmp_path):
    """A directory where optimized.parquet goes."""
    out = tmp_path / "o"
    (out / "optimized.parquet").mkdir(parents=True)
    r = cli("optimize", "--evals", "300", "--model", "thesis", "--vehicle", "thesis-sedan", "--out", str(out))
    refused(r, "optimized.parquet")
    assert sorted(p.name for p in out.iterdir()) == ["optimized.parquet"]


@pytest.mark.parametrize("make", ["deep", "dev_zero", "bom"])
@pytest.mark.slow
def test_files_a_user_gives_are_read_safely(tmp_path, make):
    """A deeply nested TOML, a link to /dev/zero, and a spec
    with a UTF-8 byte-order mark (which cycles already accept)."""
    spec = tmp_path / "s.toml"
    if make == "deep":
        spec.write_text("n = 300\nx = " + "[" * 5000 + "]" * 5000 + "\n")
    elif make == "dev_zero":
        spec.symlink_to("/dev/zero")
    else:
        spec.write_bytes(b"\xef\xbb\xbfn = 300\n")
    r = cli("grid", "--spec", str(spec), "--out", str(tmp_path / "o"), "--quiet")
    if make == "bom":
        assert r.returncode == 0, r.stderr
    else:
        refused(r, str(spec))
    for what in ("--cycle", "--vehicle"):
        if make == "dev_zero":
            link = tmp_path / ("z.csv" if what == "--cycle" else "z.toml")
            link.symlink_to("/dev/zero")
            r = cli("grid", "--n", "300", what, str(link), "--out", str(tmp_path / "p"))
            assert r.returncode == 2 and "not a regular file" in r.stderr, r.stderr


@pytest.mark.parametrize("key", ["²", "٣"])
def test_a_test_car_row_number_is_ascii_digits(key):
    """Unicode digits are names, not row numbers ('²' raised, '٣' was
    silently row 3)."""
    from rbla_sweep.problem.vehicles import resolve_vehicle

    with pytest.raises(rs.ArgumentError, match="no car"):
        resolve_vehicle(f"testcar:{key}")


@pytest.mark.parametrize("csv, message", [("a,b\n1,2\n", "no column 'make'"), ("make,model\n1,2\n", "no car")])
def test_a_test_car_file_without_names_is_refused(tmp_path, csv, message):
    """A file without make and model, or with numbers for names."""
    from rbla_sweep.problem.vehicles import resolve_vehicle

    path = tmp_path / "cars.csv"
    path.write_text(csv)
    with pytest.raises(rs.ArgumentError, match=message):
        resolve_vehicle(f"testcar:{path}:NOPE CAR")


def test_a_misspelt_car_in_a_huge_list_skips_the_similarity_search(tmp_path, monkeypatch):
    """Difflib over a million names took 51 s; beyond 20,000 names only
    the substring hint is tried (the similarity search must not run)."""
    import difflib

    from rbla_sweep.problem import car_list
    from rbla_sweep.problem.vehicles import resolve_vehicle

    path = tmp_path / "cars.csv"
    path.write_text("make,model\n" + "".join(f"MAKE{i},M{i}\n" for i in range(car_list._CLOSE_MATCH_NAMES + 1)))

    def refuse(*_, **__):
        raise AssertionError("a similarity search over every name")

    monkeypatch.setattr(difflib, "get_close_matches", refuse)
    with pytest.raises(rs.ArgumentError, match="no car"):
        resolve_vehicle(f"testcar:{path}:NOPE CAR")


@pytest.mark.parametrize("call, field", [
    (lambda: rs.optimize(300, start=123), "start"),
    (lambda: rs.optimize(300, out=5), "out"),
    (lambda: rs.grid(300, out=5), "out"),
    (lambda: rs.optimize(300, cycle=5), "cycle"),
    (lambda: rs.optimize(300, progress=5), "progress"),
    (lambda: rs.optimize(300, objectives="fuel_saved_pct:max"), "objectives"),
    (lambda: rs.optimize(300, objectives={"a": "max"}), "objectives"),
    (lambda: rs.optimize(300, params={"ratio_la": rs.Dimension(0.1, 1, count=-3)}), "ratio_la"),
    (lambda: rs.optimize(300, params={"ratio_la": rs.Dimension(values=("a", "b"))}), "ratio_la"),
    (lambda: rs.grid(300, params={"material": rs.Dimension(values=("music_wire_a228", "music_wire_a228"))}), "twice"),
    (lambda: rs.evaluate_design({"spring_type": ["torsion"]}), "spring_type"),
    (lambda: rs.test_car_vehicle(rs.test_cars().row(0, named=True), [1, 2]), "calibration"),
    (lambda: rs.test_car_vehicle({**rs.test_cars().row(0, named=True), "test_weight_lb": 10**400}), "test_weight_lb"),
    (lambda: rs.grid(300, cycle=rs.Cycle("x", np.array([0.0, 2.0, 1.0]), np.zeros(3), np.zeros(3))), "time"),
])
def test_api_mistakes_of_the_newer_surfaces_are_the_packages_errors(call, field):
    """TypeError, ValueError and OverflowError no more."""
    with pytest.raises(rs.RblaError, match=field):
        call()


def test_a_zero_width_range_with_a_count_is_one_level():
    """``ratio_la=0.5:0.5:3`` made the same level three times."""
    _, d = rs.space.dimensions.parse_param("ratio_la=0.5:0.5:3", rs.DEFAULT_SPACE)
    assert d.levels() == [0.5]


@pytest.mark.parametrize("alter", ["truncate", "rewrite", "remove_designs"])
@pytest.mark.slow
def test_readers_refuse_a_folder_whose_files_are_not_its_runs(tmp_path, alter):
    """A partial copy (a file cut short), a file rewritten with other
    columns or metadata, a file gone: report, plot and inspect refuse it in one line."""
    import polars as pl

    out = tmp_path / "o"
    rs.grid(2000, out=out, keep="feasible", **THESIS)
    pareto = out / "pareto.parquet"
    if alter == "truncate":
        pareto.write_bytes(pareto.read_bytes()[: pareto.stat().st_size // 2])
    elif alter == "rewrite":
        pl.read_parquet(pareto).drop("spring_type").write_parquet(pareto)
    else:
        next((out / "designs").glob("part-*.parquet")).unlink()
    for args in (["report", str(out), "-o", str(tmp_path / "r.html")], ["plot", "pareto", str(out), "-o", str(tmp_path / "f.png")],
                 ["inspect", str(out), "--design-id", "0"]):
        r = cli(*args)
        assert r.returncode == 2 and str(out) in r.stderr and "Traceback" not in r.stderr, (args, r.stderr)
    assert not (tmp_path / "r.html").exists() and not (tmp_path / "f.png").exists()


def test_a_file_without_run_metadata_is_named():
    import tempfile
    from pathlib import Path

    import polars as pl

    path = Path(tempfile.mkdtemp()) / "x.parquet"
    pl.DataFrame({"a": [1]}).write_parquet(path)
    with pytest.raises(rs.ArgumentError, match="not a run's file"):
        rs.read_metadata(path)
    path.write_bytes(b"PAR1 not really")
    with pytest.raises(rs.ArgumentError, match="not a run's file"):
        rs.read_metadata(path)


@pytest.mark.slow
def test_json_lines_are_valid_json_and_plots_warn_of_nothing(tmp_path):
    """NaN and Infinity are not JSON; an empty front's picture and a
    name the font lacks say nothing on stderr of a run that succeeded."""
    import json

    out = tmp_path / "o"
    r = cli("grid", "--n", "300", "--param", "spring_type=compression", "--out", str(out), "--json")
    assert r.returncode == 0, r.stderr
    json.loads(r.stdout, parse_constant=lambda c: pytest.fail(f"{c} in --json"))
    r = cli("inspect", str(out), "--design-id", "0", "--json")
    assert r.returncode == 0, r.stderr
    json.loads(r.stdout, parse_constant=lambda c: pytest.fail(f"{c} in --json"))
    r = cli("plot", "pareto", str(out), "-o", str(tmp_path / "p.png"))
    assert r.returncode == 0 and "Warning" not in r.stderr, r.stderr
    car = tmp_path / "car.toml"
    car.write_text('preset = "midsize-sedan"\nname = "\\u4e2d\\u6587 \\U0001F697"\n')
    named = tmp_path / "named"
    assert cli("grid", "--n", "3000", "--vehicle", str(car), "--out", str(named), "--quiet").returncode == 0
    r = cli("plot", "pareto", str(named), "-o", str(tmp_path / "q.png"))
    assert r.returncode == 0 and "Warning" not in r.stderr, r.stderr


def test_the_shipped_designs_are_read_only_and_sizes_are_not_bools():
    with pytest.raises(TypeError):
        rs.THESIS_DESIGN["wire_d_m"] = 0.01  # type: ignore[index]
    with pytest.raises(TypeError):
        rs.DEFAULT_DESIGNS["torsion"]["wire_d_m"] = 0.01  # type: ignore[index]
    with pytest.raises(rs.ArgumentError, match="wire_d_m"):
        rs.evaluate_design({"spring_type": "torsion", "wire_d_m": True})


@pytest.mark.slow
def test_optimize_refuses_the_sweep_settings_of_a_spec(tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_text('n = 5000\nmethod = "lhs"\n')
    r = cli("optimize", "--spec", str(spec), "--evals", "300", "--out", str(tmp_path / "o"))
    refused(r, "method, n")


def _user_udds(tmp_path, name="udds.csv", scale=1.2):
    udds = rs.Cycle.builtin("udds")
    path = tmp_path / name
    path.write_text("time_s,speed_mps\n" + "".join(f"{t:g},{float(v) * scale!r}\n" for t, v in zip(udds.time_s, udds.speed_mps)))
    return path


@pytest.mark.slow
def test_a_run_over_a_user_trace_can_be_reported(tmp_path):
    """A run over mytrace.csv was refused by report ("unknown built-in
    cycle")."""
    out = tmp_path / "run"
    rs.grid(20_000, cycle=str(_user_udds(tmp_path, "mytrace.csv")), out=out, keep="pareto", **THESIS)
    r = cli("report", str(out), "-o", str(tmp_path / "r.html"))
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "r.html").stat().st_size > 10_000


@pytest.mark.slow
def test_a_start_over_the_built_in_udds_is_evaluated_again_on_a_user_trace_of_that_name(tmp_path):
    """A user trace saved as udds.csv was taken for the built-in udds."""
    import polars as pl

    start = tmp_path / "start"
    rs.grid(20_000, out=start, keep="pareto", **THESIS)
    user = str(_user_udds(tmp_path))
    r = rs.optimize(500, start=start, cycle=user, seed=1, **THESIS)
    best = -np.inf
    for row in pl.read_parquet(start / "pareto.parquet").iter_rows(named=True):
        design = {k: row[k] for k in rs._core.spring_parameters(row["spring_type"])}
        again = rs.evaluate_design({"spring_type": row["spring_type"], **design}, cycle=user, model="thesis",
                                   vehicle="thesis-sedan")
        if again["feasible"]:
            best = max(best, again["mpg_gain_pct"])
    assert r.summary["best_start"]["mpg_gain_pct (max)"]["mpg_gain_pct"] == best
