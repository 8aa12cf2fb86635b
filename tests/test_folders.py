"""Nothing lost between commands: a run never removes another kind of run's
finished results unless asked (--overwrite), and each command has its own default folder."""

from __future__ import annotations

import polars as pl
import pytest

import rbla_sweep as rs
from command import cli, refused

THESIS = dict(model="thesis", vehicle="thesis-sedan", space="thesis", fatigue=False)


def _run(kind: str, out, overwrite: bool = False):
    if kind == "sweep":
        return rs.grid(300, out=out, overwrite=overwrite, **THESIS)
    if kind == "optimize":
        return rs.optimize(300, out=out, overwrite=overwrite, **THESIS)
    return rs.fleet("thesis-sedan", evals=300, out=out, overwrite=overwrite, model="thesis", space="thesis")


FILES = {"sweep": ["designs", "pareto.parquet"], "optimize": ["optimized.parquet", "history.parquet"],
         "fleet": ["fleet.parquet", "fronts"]}


@pytest.mark.parametrize("first, then", [(a, b) for a in FILES for b in FILES if a != b])
def test_a_run_of_another_kind_is_refused_and_replaces_only_when_asked(tmp_path, first, then):
    out = tmp_path / "run"
    _run(first, out)
    kept = sorted(p.name for p in out.iterdir())
    with pytest.raises(rs.ArgumentError, match=rf"holds a finished {first} run .*this {then} run would remove; "
                                               r"give another --out, or --overwrite"):
        _run(then, out)
    assert sorted(p.name for p in out.iterdir()) == kept  # untouched
    _run(then, out, overwrite=True)
    names = {p.name for p in out.iterdir()}
    assert set(FILES[then]) <= names and not set(FILES[first]) & names


def test_a_run_of_the_same_kind_replaces_the_folders_earlier_one(tmp_path):
    out = tmp_path / "run"
    rs.grid(300, out=out, **THESIS)
    rs.grid(400, out=out, **THESIS)  # no refusal: the same kind
    assert rs.read_metadata(out / "pareto.parquet")["grid"]["designs"] > 300


def test_the_command_line_keeps_the_grid_when_a_search_follows(tmp_path):
    """The README's next step after the grid does not destroy it: optimize has its own
    default folder, and asked into the grid's folder it is refused with exit status 2."""
    grid = cli("grid", "--n", "300", "--model", "thesis", "--vehicle", "thesis-sedan", "--space", "thesis",
               "--out", str(tmp_path / "g"), "--quiet")
    assert grid.returncode == 0, grid.stderr
    r = cli("optimize", "--evals", "300", "--model", "thesis", "--vehicle", "thesis-sedan", "--space", "thesis",
            "--out", str(tmp_path / "g"), "--quiet")
    refused(r, "holds a finished sweep run")
    assert (tmp_path / "g" / "pareto.parquet").exists() and (tmp_path / "g" / "designs").is_dir()
    ok = cli("optimize", "--evals", "300", "--model", "thesis", "--vehicle", "thesis-sedan", "--space", "thesis",
             "--out", str(tmp_path / "g"), "--overwrite", "--quiet")
    assert ok.returncode == 0, ok.stderr
    assert (tmp_path / "g" / "optimized.parquet").exists() and not (tmp_path / "g" / "pareto.parquet").exists()
    from rbla_sweep.cli.parser import build_parser

    parser = build_parser()
    assert parser.parse_args(["optimize"]).out == "rbla-optimize" and parser.parse_args(["grid"]).out == "rbla-out"
    assert parser.parse_args(["fleet"]).out == "rbla-fleet"


@pytest.mark.slow
def test_an_empty_front_is_explained_in_the_summary_the_command_the_plot_and_the_report(tmp_path):
    """A small grid of the default car has feasible designs but none that
    saves fuel; every place that shows the front says why and what to try."""
    import json

    from rbla_sweep.report.html import write_report

    out = tmp_path / "g"
    r = cli("grid", "--n", "1e4", "--out", str(out), "--json")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["front"] == 0 and s["feasible"] > 0
    e = s["empty"]
    assert e["why"] == f"none of the {s['feasible']:,} feasible designs saves anything (fuel_saved_pct > 0)"
    best = e["best_feasible"]
    assert best["fuel_saved_pct"] <= 0 and best["design_id"] >= 0
    assert e["try"] == ["--n 1e5", "rbla-sweep optimize --evals 1e5"]
    said = cli("grid", "--n", "1e4", "--out", str(tmp_path / "h"))
    assert "warning: the front is empty: none of the" in " ".join(said.stderr.split())
    # the picture and the report say it too
    fig = rs.pareto_figure(out)
    assert any("the front is empty" in t.get_text() for t in fig.axes[0].texts)
    html = write_report(out, tmp_path / "r.html").read_text()
    assert "the front is empty: none of the" in html
    # a front with designs carries no such entry
    full = rs.grid(300, model="thesis", vehicle="thesis-sedan", space="thesis", fatigue=False)
    assert full.pareto.height > 0 and "empty" not in full.summary


def test_a_front_from_before_the_ropes_parameters_starts_a_search_as_the_straight_steel_rope():
    """A sweep front written before rope_parts, ropes and rope_material were columns is read
    as the rope those runs modelled: one straight steel rope."""
    from rbla_sweep.space.dimensions import TYPE_SPACES
    from rbla_sweep.search.start import in_space

    front = rs.grid(3000, fatigue=False, keep="pareto", **{k: v for k, v in THESIS.items() if k != "fatigue"}).pareto
    old = front.drop("rope_parts", "ropes", "rope_material")
    again = in_space(old, TYPE_SPACES, "an old front")
    assert again.height == in_space(front, TYPE_SPACES, "x").height > 0
    drums = again.filter(pl.col("spring_type").is_in(["extension", "compression", "elastomer"]))
    assert (drums["rope_parts"] == 1).all() and (drums["ropes"] == 1).all()
    assert (drums["rope_material"] == "steel_6x36_iwrc").all()
