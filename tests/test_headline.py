"""The first objective's own search (rbla_sweep.search.headline): its islands, the budget that
follows progress, the convergence it reports."""

from __future__ import annotations

import io

import numpy as np
import pytest

import rbla_sweep as rs
from rbla_sweep.search import headline
from rbla_sweep.cli.console import print_optimize_summary


@pytest.fixture(scope="module")
def run():
    return rs.optimize(40_000, seed=1, fatigue=False)


def test_elites_keep_the_smallest_and_deal_them_to_the_islands_in_turn():
    e = headline.Elites(2, 4)
    e.add(0, np.array([3.0, 1.0, 2.0]), np.array([[0.3], [0.1], [0.2]]))
    e.add(0, np.array([0.5, 4.0]), np.array([[0.05], [0.4]]))
    assert e.f[0].tolist() == [0.5, 1.0, 2.0, 3.0] and e.u[1] is None
    assert e.starts(0, 0)[:, 0].tolist() == [0.05, 0.2] and e.starts(0, 1)[:, 0].tolist() == [0.1, 0.3]
    assert e.starts(1, 0).size == 0


def test_successive_halving_runs_half_the_types_each_round():
    assert headline._schedule(5) == [5, 3, 2, 1] and headline._schedule(1) == [1]
    # the population fits the rounds and a last round of about 100 generations
    pop = headline.population(400_000, 5)
    assert pop == 400_000 // (headline.ISLANDS * (10 * (5 + 3 + 2) + 100))


def test_the_convergence_figures_are_the_islands_own(run):
    h = run.summary["headline"]
    assert h["objective"] == "fuel_saved_pct" and len(h["islands"]) == headline.ISLANDS
    # each round runs fewer types, the last one the winner's, which is the best there
    counts = [len(r["subspaces"]) for r in h["rounds"]]
    assert counts == headline._schedule(5)[: len(counts)] and h["subspace"] == next(iter(h["rounds"][-1]["subspaces"]))
    # each island's polished best is the polish's end from that island's best
    ends = {(p["subspace"], p["start"]): p["end"] for p in run.summary["polish"]}
    for isl in h["islands"]:
        assert isl["polished"] == ends.get((isl["subspace"], isl["best"]), isl["best"])
        assert isl["polished"] >= isl["best"] and 0 <= isl["since_improvement"] <= isl["evaluations"]
    ends = [i["polished"] for i in h["islands"]]
    assert h["spread_pct"] == pytest.approx(100 * (max(ends) - min(ends)) / np.median(ends), rel=1e-12)
    assert h["converged"] == (h["spread_pct"] <= headline.CONVERGED_PCT)
    assert (h["message"] is None) == h["converged"]
    # the run's answer is at least the best island's, polished
    assert run.summary["best"]["fuel_saved_pct (max)"]["fuel_saved_pct"] >= max(ends) - 1e-12
    assert run.summary["evaluations"] <= 40_000


@pytest.mark.slow
def test_a_type_forced_to_win_is_the_one_the_search_over_every_type_finds(run):
    """On the default car only rubber cords save fuel worth the name: the search over every
    type ends in the elastomer's islands, and within a tenth of the elastomer's own search."""
    alone = rs.optimize(40_000, seed=1, fatigue=False, params={"spring_type": rs.Dimension(values=("elastomer",))})
    assert run.summary["headline"]["subspace"] == "elastomer"
    best = run.pareto.sort("fuel_saved_pct", descending=True).row(0, named=True)
    assert best["spring_type"] == "elastomer"
    assert run.summary["best"]["fuel_saved_pct (max)"]["fuel_saved_pct"] >= 0.9 * alone.summary["best"]["fuel_saved_pct (max)"]["fuel_saved_pct"]


def test_the_command_says_how_converged_the_answer_is(run):
    from rich.console import Console

    out = io.StringIO()
    print_optimize_summary(Console(file=out, width=400), run.summary, None)
    text = out.getvalue()
    assert f"independent searches of {run.summary['headline']['subspace']}, each polished" in text
    said = "converged: within 1 %" if run.summary["headline"]["converged"] else "is not converged"
    assert said in text
    s = {**run.summary, "headline": {**run.summary["headline"], "converged": False, "spread_pct": 4.2,
                                     "message": "the best fuel_saved_pct is not converged: ...; run with --evals 8e4"}}
    out = io.StringIO()
    print_optimize_summary(Console(file=out, width=400), s, None)
    assert "warning: the best fuel_saved_pct is not converged" in out.getvalue() and "--evals 8e4" in out.getvalue()


@pytest.mark.parametrize("n, text", [(2_000_000, "2e6"), (300_000, "3e5"), (123_457, "123457"), (80_000, "8e4")])
def test_the_budget_named_is_one_the_command_line_takes(n, text):
    from rbla_sweep.inputs import count_text

    assert count_text(n) == text
    assert float(text) == n


@pytest.mark.slow
def test_every_row_of_a_search_has_its_own_id_and_inspect_reads_it(tmp_path):
    """Searched and polished designs get ids counting on from the start's,
    unique within the run, and `inspect` reads an optimize folder as it reads a sweep's."""
    import polars as pl

    out = tmp_path / "o"
    r = rs.optimize(20_000, seed=2, fatigue=False, out=out)
    ids = r.pareto["design_id"]
    assert ids.null_count() == 0 and ids.n_unique() == r.pareto.height
    start = r.pareto.filter(pl.col("origin") == "sweep")["design_id"]
    searched = r.pareto.filter(pl.col("origin") != "sweep")["design_id"]
    assert searched.len() > 0 and (start.len() == 0 or searched.min() > start.max())
    best = r.pareto.sort("fuel_saved_pct", descending=True).row(0, named=True)
    x = rs.inspect(out, design_id=best["design_id"])
    assert x.design["fuel_saved_pct"] == pytest.approx(best["fuel_saved_pct"], rel=1e-9)
    # the report draws each objective's best design of the search, as it does a sweep's
    from rbla_sweep.report.html import write_report

    page = write_report(out, tmp_path / "r.html").read_text()
    assert f"design {best['design_id']}" in page
