"""The plots build from a small sweep and hold the expected series (checked from the
figure objects, not pixels)."""

from __future__ import annotations

import numpy as np
import polars as pl
import pytest

import rbla_sweep as rs

from command import cli

# the thesis metric's front (the axis labels below are its)
THESIS = dict(model="thesis", vehicle="thesis-sedan")


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    return rs.grid(20_000, out=out, **THESIS), out


def test_pareto_figure_from_a_folder_and_a_result(run):
    result, out = run
    in_memory = rs.grid(20_000, **THESIS)  # the same run, its rows kept in memory
    assert in_memory.pareto.equals(result.pareto)
    for source in (out, in_memory):
        fig = rs.pareto_figure(source)
        ax = fig.axes[0]
        assert ax.get_xlabel() == "RBLA mass (kg)" and ax.get_ylabel() == "thesis metric: mpg gain (%)"
        labels = [t.get_text() for t in ax.get_legend().get_texts()]
        types = sorted(result.pareto["spring_type"].unique())
        assert labels == ["feasible designs", *[f"front: {t}" for t in types]]
        # one point per front design, at its coordinates; the cloud holds feasible designs only
        fronts = ax.collections[1:]
        assert sum(len(c.get_offsets()) for c in fronts) == result.pareto.height
        pts = np.concatenate([c.get_offsets() for c in fronts])
        want = result.pareto.select("rbla_mass_kg", "mpg_gain_pct").to_numpy()
        assert sorted(map(tuple, pts.round(9))) == sorted(map(tuple, want.round(9)))
        assert len(ax.collections[0].get_offsets()) == result.summary["feasible"]
        # the thesis' +8.4 % is in range here and marked
        assert any(abs(line.get_ydata()[0] - 8.39) < 0.01 for line in ax.get_lines())


def test_pareto_figure_other_axes_and_errors(run):
    _, out = run
    fig = rs.pareto_figure(out, x="spring_length_m", y="rbla_mass_kg", color="material")
    assert fig.axes[0].get_xlabel() == "spring package length (m)"
    assert not fig.axes[0].get_lines()  # no thesis line off the thesis metric
    with pytest.raises(rs.ArgumentError, match="no column 'nope'"):
        rs.pareto_figure(out, y="nope")


def test_inspect_figure_holds_the_history(run):
    result, out = run
    x = rs.inspect(out, design_id=int(result.pareto.sort("mpg_gain_pct")["design_id"][-1]))
    fig = rs.inspect_figure(x)
    speed, theta, energy, zoom = fig.axes[:4]
    assert len(speed.get_lines()[0].get_xdata()) == x.trace.height == 1369
    np.testing.assert_allclose(theta.get_lines()[0].get_ydata(), x.trace["theta_rad"].to_numpy())
    rb, la = theta.collections
    assert len(rb.get_offsets()) == (x.trace["mode"] == "rb").sum() and len(la.get_offsets()) == (x.trace["mode"] == "la").sum()
    returned = energy.get_lines()[1].get_ydata()
    assert np.all(np.diff(returned) >= 0)  # cumulative
    # what the spring gave back over the run is the kernel's E_LA
    assert returned[-1] * 1e3 == pytest.approx(x.design["e_la_j"], rel=1e-6)
    assert len(zoom.get_lines()[0].get_xdata()) <= 121




@pytest.mark.slow
def test_plot_commands(run, tmp_path):
    result, out = run
    r = cli("plot", "pareto", str(out), "-o", str(tmp_path / "front.png"))
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "front.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    r = cli("inspect", str(out), "--design-id", str(result.pareto["design_id"][0]), "--plot", str(tmp_path / "d.png"))
    assert r.returncode == 0 and (tmp_path / "d.png").exists(), r.stderr
    for args, fragment in [(("-o", str(tmp_path / "f.txt")), "must end in"), (("--y", "nope"), "no column"),
                           (("-o", str(tmp_path / "missing" / "f.png")), "does not exist")]:
        bad = cli("plot", "pareto", str(out), *args)
        assert bad.returncode == 2 and fragment in bad.stderr and "Traceback" not in bad.stderr
    assert not list(tmp_path.glob(".*tmp*"))


@pytest.mark.slow
def test_inspect_checks_agree_with_the_violations(run):
    result, out = run
    d = pl.read_parquet(out / "designs")
    for row in d.sample(40, seed=1).iter_rows(named=True):
        x = rs.inspect(out, design_id=row["design_id"])
        failing = {c for c, m in zip(x.checks["check"], x.checks["margin"]) if not m <= 0}
        named = set(filter(None, row["violations"].split(",")))
        assert failing == named, (row["design_id"], failing, named)


# one design's fuel and sensitivity, a search's convergence, a fit, a front of three objectives

@pytest.fixture(scope="module")
def search(tmp_path_factory):
    out = tmp_path_factory.mktemp("search") / "o"
    r = rs.optimize(6000, out=out)
    assert r.pareto.height
    return r, out


def test_a_designs_trace_is_its_fuel_with_and_without_it(search):
    """The curves' sums are the base's fuel and the design's (within the mass table's
    interpolation), and the picture draws them."""
    r, out = search
    best = int(r.pareto.sort("fuel_saved_pct", descending=True)["design_id"][0])
    x = rs.inspect(out, design_id=best)
    dt = np.diff(rs.Cycle.builtin("udds").time_s)
    assert (x.fuel["rbla_fuel_w"].to_numpy() * dt).sum() == pytest.approx(x.design["fuel_j"], rel=1e-3)
    base = rs.baseline(rs.read_metadata(out)["vehicle"], "udds")["fuel_j"]
    assert (x.fuel["base_fuel_w"].to_numpy() * dt).sum() == pytest.approx(base, rel=1e-12)
    fig = rs.trace_figure(x)
    labels = [ln.get_label() for ax in fig.axes for ln in ax.get_lines()]
    assert {"without the RBLA", "with it", "fuel saved so far"} <= set(labels)
    with pytest.raises(rs.ArgumentError, match="thesis model burns no fuel"):
        rs.trace_figure(rs.inspect({"spring_type": "torsion"}, model="thesis", vehicle="thesis-sedan"))


def test_the_sensitivity_varies_one_parameter_at_a_time_through_the_core(search):
    from rbla_sweep.design.inspection import design_and_problem, sensitivity

    r, out = search
    best = int(r.pareto.sort("fuel_saved_pct", descending=True)["design_id"][0])
    params, p, _ = design_and_problem(out, best, None, {})
    t = sensitivity(params, p, points=7)
    at_design = t.filter(pl.col("value") == pl.col("design_value"))
    row = r.pareto.filter(pl.col("design_id") == best)
    assert np.allclose(at_design["fuel_saved_pct"].to_numpy(), row["fuel_saved_pct"][0])  # every panel meets at the design
    assert len(rs.sensitivity_figure(t).axes) >= t["parameter"].n_unique()


@pytest.mark.slow
def test_convergence_calibration_and_a_three_objective_front(search, tmp_path):
    r, out = search
    fig = rs.convergence_figure(out)
    assert [ax.get_ylabel() for ax in fig.axes][-1] == "hypervolume"
    car = rs.calibrate("testcar:520", figures=["bag2", "hwfet"]).write(tmp_path / "car.toml")
    bars = [p for p in rs.calibration_figure(car).axes[0].patches]
    assert len(bars) == 2 * 3  # two measurements: the fleet's, its own, fitted on the other
    front = rs.pareto_figure(out)
    assert any(ax.get_ylabel() == "spring package length (m)" for ax in front.axes)  # the third objective's bar
    for what, args in (("trace", ["--design-id", str(int(r.pareto["design_id"][0]))]),
                       ("sensitivity", ["--design-id", str(int(r.pareto["design_id"][0])), "--points", "3"]),
                       ("convergence", []), ("calibration", [])):
        target = str(car) if what == "calibration" else str(out)
        done = cli("plot", what, target, *args, "-o", str(tmp_path / f"{what}.png"))
        assert done.returncode == 0 and (tmp_path / f"{what}.png").stat().st_size > 0, done.stderr


@pytest.mark.slow
def test_an_optimize_report_shows_its_convergence_and_traces(search, tmp_path):
    r, out = search
    done = cli("report", str(out), "-o", str(tmp_path / "r.html"))
    assert done.returncode == 0, done.stderr
    text = (tmp_path / "r.html").read_text()
    assert "the search&#x27;s convergence" in text and text.count("<figure>") >= 2 * len(r.summary["best"]) + 1
