"""The constrained multi-objective search (rbla_sweep.optimize): deterministic, never worse
than its start, feasible rows only, its files, its errors."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import polars as pl
import pyarrow.parquet as pq
import pytest

import rbla_sweep as rs

SMALL = dict(params={"spring_type": rs.Dimension(values=("extension", "torsion"))}, model="thesis", vehicle="thesis-sedan")


@pytest.mark.parametrize("algorithm", ["nsga2", "pymoo-nsga2"])
@pytest.mark.slow
def test_the_same_seed_gives_the_same_front(algorithm):
    a = rs.optimize(3000, seed=3, fatigue=False, algorithm=algorithm, **SMALL)
    b = rs.optimize(3000, seed=3, fatigue=False, algorithm=algorithm, **SMALL)
    assert a.pareto.equals(b.pareto) and a.history.equals(b.history)
    assert a.pareto["feasible"].all() and a.summary["hypervolume"] >= a.summary["hypervolume_start"]


def test_the_breeding_threads_do_not_change_the_front():
    """Each sub-space breeds from its own random stream: one thread or several, the same
    search (the fleet breeds on one); a count that is not a whole number >= 1 is refused."""
    a = rs.optimize(3000, seed=3, fatigue=False, breeding_threads=1, **SMALL)
    b = rs.optimize(3000, seed=3, fatigue=False, breeding_threads=2, **SMALL)
    assert a.pareto.equals(b.pareto) and a.history.equals(b.history)
    for bad in (0, 1.5, True):
        with pytest.raises(rs.ArgumentError, match="breeding_threads"):
            rs.optimize(3000, breeding_threads=bad, **SMALL)


@pytest.mark.slow
def test_the_thread_count_does_not_change_the_rows(tmp_path):
    # 2,547 extension springs a generation, so that breeding spans several blocks of its streams
    fronts = []
    for threads in ("1", "2"):
        out = tmp_path / threads
        subprocess.run([sys.executable, "-m", "rbla_sweep.cli.parser", "optimize", "--evals", "150000", "--param",
                        "spring_type=extension,torsion", "--model", "thesis", "--vehicle", "thesis-sedan",
                        "--out", str(out), "--quiet"], check=True, env={**os.environ, "RAYON_NUM_THREADS": threads})
        fronts.append(pl.read_parquet(out / "optimized.parquet"))
        # (the first objective's own search may stop before the budget ends: its stopping rule)
        assert pl.read_parquet(out / "history.parquet")["evaluations"].max() > 100_000
    assert fronts[0].equals(fronts[1])


@pytest.mark.slow
def test_nsga3_runs_as_the_alternative():
    r = rs.optimize(2000, seed=0, fatigue=False, algorithm="pymoo-nsga3", **SMALL)
    assert r.pareto["feasible"].all() and r.summary["hypervolume"] >= r.summary["hypervolume_start"]


def test_a_search_and_a_sweep_summarise_their_best_designs_alike():
    """summary["best"] is one layout for every run kind: per "objective (sense)", the
    front's best row in it."""
    runs = (rs.sample(300, seed=0, **SMALL), rs.optimize(1000, seed=0, fatigue=False, **SMALL))
    for r in runs:
        for s in (r.summary["best"], r.summary.get("best_start", r.summary["best"])):
            assert list(s) == list(runs[0].summary["best"]) == ["mpg_gain_pct (max)", "rbla_mass_kg (min)", "spring_length_m (min)"]
        best = r.summary["best"]["mpg_gain_pct (max)"]
        row = r.pareto.filter(pl.col("design_id") == best["design_id"]).row(0, named=True)
        assert best == {k: row[k] for k in best} and best["mpg_gain_pct"] == r.pareto["mpg_gain_pct"].max()
        assert set(best) >= {"design_id", "spring_type", "rbla_mass_kg", "spring_length_m"}


@pytest.mark.slow
def test_the_refined_front_is_feasible_and_no_worse_than_its_start():
    r = rs.optimize(4000, seed=0, fatigue=False, **SMALL)
    s = r.summary
    assert s["evaluations"] <= 4000 and s["front"] == r.pareto.height > 0
    assert r.pareto["feasible"].all() and set(r.pareto["origin"]) <= {"sweep", "search", "polish"}
    assert s["hypervolume"] >= s["hypervolume_start"]
    assert s["best"]["mpg_gain_pct (max)"]["mpg_gain_pct"] >= s["best_start"]["mpg_gain_pct (max)"]["mpg_gain_pct"]
    assert set(r.pareto["spring_type"]) <= {"extension", "torsion"}
    # the history counts up to the evaluations and its hypervolume never falls
    hv = r.history["hypervolume"].to_list()
    assert all(b >= a - 1e-12 for a, b in zip(hv, hv[1:]))
    assert r.history["evaluations"][-1] + sum(p["evaluations"] for p in s["polish"]) == s["evaluations"]
    # a searched row is what evaluate_design says of that design
    row = r.pareto.filter(pl.col("origin") == "search").row(0, named=True)
    design = {k: row[k] for k in rs._core.spring_parameters(row["spring_type"])}
    again = rs.evaluate_design({"spring_type": row["spring_type"], **design}, model="thesis", vehicle="thesis-sedan")
    assert again["mpg_gain_pct"] == row["mpg_gain_pct"] and again["feasible"]


@pytest.mark.slow
def test_a_sweep_front_seeds_the_search_and_its_rows_stay(tmp_path):
    out = tmp_path / "sweep"
    rs.grid(3000, out=out, fatigue=False, **SMALL)
    front = pl.read_parquet(out / "pareto.parquet")
    r = rs.optimize(2000, start=out, seed=1, out=tmp_path / "opt", fatigue=False, **SMALL)
    assert r.summary["start_evaluations"] == 0 and r.summary["front_start"] == front.height
    ids = set(r.pareto.filter(pl.col("origin") == "sweep")["design_id"])
    assert ids <= set(front["design_id"])
    meta = rs.read_metadata(tmp_path / "opt" / "optimized.parquet")
    assert meta["optimize"]["algorithm"] == "nsga2" and meta["optimize"]["start"] == str(out)
    assert pq.read_schema(tmp_path / "opt" / "optimized.parquet").field("kappa").metadata[b"unit"] == "N·m/rad".encode()
    assert pl.read_parquet(tmp_path / "opt" / "history.parquet").height == r.history.height
    with pytest.raises(rs.ArgumentError, match=r"start: no design .* searched \(spring types spiral"):
        rs.optimize(2000, start=out, params={"spring_type": rs.Dimension(values=("spiral",))}, model="thesis",
                    vehicle="thesis-sedan")


@pytest.fixture(scope="module")
def sweep_front(tmp_path_factory):
    """A finished sweep whose front holds several materials and ratios (a start to alter)."""
    out = tmp_path_factory.mktemp("start") / "sweep"
    rs.grid(20_000, out=out, fatigue=False, keep="pareto", **SMALL)
    assert pl.read_parquet(out / "pareto.parquet").height > 5
    return out


def _copy(src, dst):
    import shutil

    shutil.copytree(src, dst)
    return dst


def _best_start_under(out, col, **problem):
    """The best ``col`` among the designs of a sweep's front, each evaluated by
    evaluate_design under ``problem``, the infeasible left out."""
    best = -np.inf
    for row in pl.read_parquet(out / "pareto.parquet").iter_rows(named=True):
        design = {k: row[k] for k in rs._core.spring_parameters(row["spring_type"])}
        again = rs.evaluate_design({"spring_type": row["spring_type"], **design}, **problem)
        if again["feasible"]:
            best = max(best, again[col])
    return best


@pytest.mark.parametrize("changed", [{"safety_factor": 1.5}, {"stress_model": "static"},
                                     {"model": "physical", "vehicle": "midsize-sedan", "space": "thesis"}])
@pytest.mark.slow
def test_a_start_under_other_settings_is_evaluated_again_under_the_searchs(sweep_front, changed):
    """A start front computed at another safety factor, stress model, model or vehicle
    seeds the search with its designs, and its rows on the refined front are the search's
    own figures, never the start's. The physical model in the thesis' space: in the sized one no design of this front fits (its
    torsion stacks are 2.75 m long, the countershaft_length check's room along a car's axle
    1 m)."""
    out = sweep_front
    problem = {**SMALL, **changed}
    r = rs.optimize(1000, start=out, seed=1, fatigue=False, **problem)
    s = r.summary["start"]
    assert s["on_its_front"] >= s["in_space"] >= s["feasible"] > 0
    own = {k: v for k, v in problem.items() if k != "params"}
    key = next(iter(r.summary["best_start"]))  # the first objective, maximised
    col = key.removesuffix(" (max)")
    assert r.summary["best_start"][key][col] == _best_start_under(out, col, **own)
    # and its start rows on the refined front, if any, are the search's own figures
    for row in r.pareto.filter(pl.col("origin") == "sweep").head(3).iter_rows(named=True):
        design = {k: row[k] for k in rs._core.spring_parameters(row["spring_type"])}
        assert rs.evaluate_design({"spring_type": row["spring_type"], **design}, **own)[col] == row[col]


def test_a_start_is_filtered_by_the_searched_space(sweep_front):
    """Start designs of other materials or outside a range are not kept."""
    params = {**SMALL["params"], "material": rs.Dimension(values=("music_wire_a228",)),
              "ratio_la": rs.Dimension(0.4, 2.0, log=True)}
    problem = {k: v for k, v in SMALL.items() if k != "params"}
    r = rs.optimize(1000, start=sweep_front, seed=1, fatigue=False, params=params, **problem)
    rows = r.pareto
    assert rows.height > 0 and set(rows["material"]) == {"music_wire_a228"}
    assert ((rows["ratio_la"] >= 0.4) & (rows["ratio_la"] <= 2.0)).all()
    assert r.summary["start"]["in_space"] < r.summary["start"]["on_its_front"]


@pytest.mark.parametrize("how, message", [
    (lambda f: f.with_columns(pl.col("ratio_la").cast(pl.String)), "column 'ratio_la' of type String"),
    (lambda f: f.drop("material"), "no column 'material'"),
    (lambda f: f.with_columns(pl.lit("unobtainium").alias("material")), "unknown material 'unobtainium'"),
])
def test_a_start_front_with_altered_columns_is_refused_by_name(sweep_front, tmp_path, how, message):
    """A front with a text parameter column, a missing column or an
    unknown material is refused naming it, not a traceback."""
    out = _copy(sweep_front, tmp_path / "sweep")
    front = pl.read_parquet(out / "pareto.parquet")
    how(front).write_parquet(out / "pareto.parquet")
    with pytest.raises(rs.ArgumentError, match="not the run that finished there"):  # the mark says so first
        rs.optimize(500, start=out, fatigue=False, **SMALL)
    import json

    files = json.loads((out / "complete.json").read_text())["files"]
    rs.io.files.mark_complete(out, files)  # marked as it now is (as a folder of a version before sizes)
    with pytest.raises(rs.ArgumentError, match=message):
        rs.optimize(500, start=out, fatigue=False, **SMALL)


def test_a_failed_search_leaves_a_finished_run_in_out_as_it_was(sweep_front, tmp_path):
    """Arguments, and the start, are checked before the folder is taken."""
    done = _copy(sweep_front, tmp_path / "done")
    before = sorted(p.name for p in done.iterdir())
    for kw in ({"start": tmp_path / "nonexistent"}, {"start": done}, {"evals": 1e15}):
        evals = kw.pop("evals", 500)
        with pytest.raises(rs.ArgumentError, match="start|evals"):
            rs.optimize(evals, out=done, fatigue=False, **kw, **SMALL)
        assert sorted(p.name for p in done.iterdir()) == before and (done / "complete.json").exists()


@pytest.mark.slow
def test_the_command_line_writes_both_files_or_none(tmp_path):
    cli = [sys.executable, "-m", "rbla_sweep.cli.parser", "optimize"]
    bad = subprocess.run([*cli, "--evals", "0", "--out", str(tmp_path / "bad")], capture_output=True, text=True)
    assert bad.returncode == 2 and "evals" in bad.stderr and "Traceback" not in bad.stderr
    assert not (tmp_path / "bad").exists()
    ok = subprocess.run([*cli, "--evals", "1500", "--param", "spring_type=torsion", "--out", str(tmp_path / "o"), "--json"],
                        capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["complete.json", "history.parquet", "optimized.parquet"]


def test_crowding_matches_pymoo_front_by_front():
    from pymoo.operators.survival.rank_and_crowding.metrics import calc_crowding_distance

    import moocore

    rng = np.random.default_rng(5)
    f = rng.random((300, 3))
    rank = moocore.pareto_rank(f)
    ours = rs._core.crowding(f, rank.astype(np.int64))
    for r in np.unique(rank):
        members = np.flatnonzero(rank == r)
        want = np.full(len(members), np.inf) if len(members) <= 2 else calc_crowding_distance(f[members])
        np.testing.assert_allclose(ours[members], want, rtol=1e-12)


@pytest.mark.slow
def test_one_objective_is_polished_and_says_what_binds():
    thesis = dict(params={"spring_type": rs.Dimension(values=("extension",)), "n_springs": rs.Dimension(values=(1,))},
                  stress_model="thesis", objectives=[("mpg_gain_pct", "max")], fatigue=False)
    r = rs.optimize(6000, seed=2, **thesis)
    s = r.summary
    assert s["evaluations"] <= 6000 and s["polish"]
    for p in s["polish"]:
        assert p["end"] is None or p["end"] >= p["start"] - 1e-9  # never worse than where it started
        assert set(p["active_checks"]) <= set(rs.CHECKS)
    assert r.pareto.height >= 1 and r.pareto["feasible"].all()
    best = max(p["end"] for p in s["polish"] if p["end"] is not None)
    assert s["best"]["mpg_gain_pct (max)"]["mpg_gain_pct"] >= best - 1e-9


@pytest.mark.slow
def test_report_and_plot_read_an_optimize_output(tmp_path):
    out = tmp_path / "o"
    rs.optimize(1500, seed=0, out=out, fatigue=False, **SMALL)
    cli = [sys.executable, "-m", "rbla_sweep.cli.parser"]
    for args in (["report", str(out), "-o", str(tmp_path / "r.html")], ["plot", "pareto", str(out), "-o", str(tmp_path / "f.png")]):
        r = subprocess.run([*cli, *args], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
    assert "search" in (tmp_path / "r.html").read_text() or (tmp_path / "r.html").stat().st_size > 0
    assert (tmp_path / "f.png").stat().st_size > 0


@pytest.mark.slow
def test_a_sweeps_kept_feasible_designs_join_the_start(tmp_path):
    from rbla_sweep.search.optimize import _starts
    from rbla_sweep.search.start import kept_feasible as _kept_feasible
    from rbla_sweep.space.dimensions import resolve_spaces
    from rbla_sweep.search.subspace import Subspace

    out = tmp_path / "sweep"
    rs.grid(3000, out=out, fatigue=False, keep="feasible", **SMALL)
    spaces = resolve_spaces(SMALL["params"])
    kept = _kept_feasible(out, spaces)
    front = pl.read_parquet(out / "pareto.parquet")
    assert kept is not None and kept.height > front.height
    sub = Subspace("torsion", [m for m in spaces["torsion"]["material"].levels()], spaces["torsion"])
    u = _starts(sub, front, kept, 50)
    assert len(sub.rows_of(front)) < len(u) <= 50 and ((0 <= u) & (u <= 1)).all()
    r = rs.optimize(2000, start=out, seed=1, fatigue=False, **SMALL)
    assert r.pareto["feasible"].all()


def _crowding_reference(f: np.ndarray, rank: np.ndarray) -> np.ndarray:
    """Deb et al. (2002) section III-B in numpy, every front at once (the optimiser's own
    implementation before it moved to Rust)."""
    n, k = f.shape
    total = np.zeros(n)
    for m in range(k):
        order = np.lexsort((f[:, m], rank))
        v, r = f[order, m], rank[order]
        first = np.r_[True, r[1:] != r[:-1]]
        last = np.r_[r[1:] != r[:-1], True]
        front = np.cumsum(first) - 1
        span = (v[last] - v[first])[front]
        gap = np.full(n, np.nan)
        gap[1:-1] = v[2:] - v[:-2]
        with np.errstate(divide="ignore", invalid="ignore"):
            d = np.where(first | last, np.inf, np.where(span > 0, gap / span, 0.0))
        total[order] += d
    sizes = np.bincount(rank)[rank]
    return np.where(sizes <= 2, np.inf, total / k)


@pytest.mark.parametrize("seed", range(5))
def test_the_crowding_distance_is_the_numpy_reference_bit_for_bit(seed):
    rng = np.random.default_rng(seed)
    n, k = 2000, 1 + seed % 3
    f = rng.integers(-3, 4, size=(n, k)).astype(float) * rng.choice([1.0, 0.5, 1e-3], size=(n, k))
    f[rng.random((n, k)) < 0.05] = -0.0  # ties, and −0 beside 0
    rank = rng.integers(0, 40, size=n).astype(np.int64)
    np.testing.assert_array_equal(rs._core.crowding(f, rank), _crowding_reference(f, rank))
    with pytest.raises(rs.ArgumentError, match="rank"):
        rs._core.crowding(f, -rank - 1)


def test_a_batch_reads_a_column_under_either_of_its_names():
    """With several cycles the first cycle's columns have two names (plain and
    NAME_CYCLE): objectives naming both read the same values, not one and then zeros."""
    from rbla_sweep import _core
    from rbla_sweep.space.dimensions import core_design

    p = rs.problem(model="physical", vehicle="midsize-sedan", cycle="udds,hwfet", space="thesis")
    t = "torsion"
    design = core_design(t, {k: v for k, v in rs.DEFAULT_DESIGNS[t].items() if k != "spring_type"})
    r = _core.search_batch([(t, np.array([design, design]))], p.context, ["fuel_saved_pct", "fuel_saved_pct_udds"])
    assert r["values"].shape == (2, 2) and (r["values"][:, 0] == r["values"][:, 1]).all()
    assert (r["values"][:, 0] != 0).all()
    with pytest.raises(rs.ArgumentError, match="not a computed number column"):
        _core.search_batch([(t, np.array([design]))], p.context, ["spring_type"])


def test_a_polish_steps_the_reeving_and_the_ropes_alone_and_together():
    """``Subspace.neighbours``: one step in each stepped dimension (rope_parts, ropes), then
    one in both at once (one rope fewer over one part more), then two steps, every other
    coordinate kept."""
    from rbla_sweep.search.subspace import Subspace

    spaces = rs.problem().type_spaces()
    sub = Subspace("elastomer", ["natural_rubber"], spaces["elastomer"])
    names = [sub.names[i] for i, _ in sub.free]
    u = np.full(len(sub.free), 0.5)
    row = sub.decode(u[None, :])[0]
    now = {k: int(row[sub.names.index(k)]) for k in ("rope_parts", "ropes")}
    steps = [step for step, _ in sub.neighbours(u)]
    singles = [{k: now[k] + d} for k in now for d in (-1, 1)]
    pairs = [{"rope_parts": now["rope_parts"] + a, "ropes": now["ropes"] + b} for a in (-1, 1) for b in (-1, 1)]
    assert steps[:4] == singles and sorted(map(sorted, map(dict.items, steps[4:8]))) == sorted(map(sorted, map(dict.items, pairs)))
    # then every other point within two steps in each, the farther later: 5 × 5 − 1 in all
    assert len(steps) == 24 and len({tuple(sorted(x.items())) for x in steps}) == 24
    far = [max(abs(v - now[k]) for k, v in x.items()) for x in steps]
    assert far == sorted(far) and far[8] == 2
    for step, w in sub.neighbours(u):
        moved = sub.decode(w[None, :])[0]
        assert {k: int(moved[sub.names.index(k)]) for k in step} == step
        others = [j for j, n in enumerate(names) if n not in step]
        assert (w[others] == u[others]).all()
