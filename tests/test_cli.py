"""The command line: exit codes and messages."""

from __future__ import annotations

import re

import pytest

from command import cli, refused


@pytest.mark.slow
def test_cycles_lists_udds():
    r = cli("cycles")
    assert r.returncode == 0 and "udds" in r.stdout
    cold = [line.split()[0] for line in r.stdout.splitlines() if line.endswith("cold start")]
    assert cold == ["ftp75"]


@pytest.mark.slow
def test_simulate_default_design():
    r = cli("simulate")
    assert r.returncode == 0, r.stderr
    assert "e_la_j" in r.stdout
    r = cli("simulate", "--spring-type", "spiral", "--model", "physical", "--vehicle", "midsize-sedan")
    assert r.returncode == 0, r.stderr
    assert "spiral" in r.stdout and "fuel_saved_pct" in r.stdout


@pytest.mark.slow
def test_simulate_the_thesis_design_as_printed():
    r = cli("simulate", "--design", "thesis", "--stress-model", "thesis", "--model", "thesis", "--vehicle", "thesis-sedan")
    assert r.returncode == 0, r.stderr
    rows = dict(line.split(None, 1) for line in r.stdout.splitlines())
    assert rows["theta_limit"] == "given" and rows["feasible"] == "False" and rows["violations"].startswith("stress")
    assert abs(float(rows["mpg_gain_pct"]) - 8.39) < 0.5
    r = cli("simulate", "--design", "thesis", "--spring-type", "torsion")
    refused(r, "--spring-type")


@pytest.mark.slow
def test_bad_cycle_exits_2_without_traceback(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_text("time_s,speed_mps\n0,0\n1,-3\n")
    r = cli("simulate", "--cycle", str(p))
    assert r.returncode == 2
    assert "Traceback" not in r.stderr and "-3" in r.stderr
    r = cli("simulate", "--cycle", "nowhere")
    assert r.returncode == 2 and "unknown built-in" in r.stderr


@pytest.mark.slow
def test_unknown_option_exits_2():
    r = cli("simulate", "--bogus")
    assert r.returncode == 2 and "Traceback" not in r.stderr


@pytest.mark.slow
def test_vehicles_lists_the_thesis_sedan():
    r = cli("vehicles")
    assert r.returncode == 0 and "thesis-sedan" in r.stdout and "907.2 kg" in r.stdout


@pytest.mark.slow
def test_materials_lists_each_with_its_types():
    r = cli("materials")
    assert r.returncode == 0
    lines = r.stdout.splitlines()
    assert len(lines) == 8
    assert any("hot_coiled_51crv4" in line and "--space sized only" in line for line in lines)
    assert any("stainless_302" in line and "[extension, compression, torsion, spiral]" in line for line in lines)
    assert any("natural_rubber" in line and "[elastomer]" in line for line in lines)


@pytest.mark.slow
def test_every_column_a_run_writes_is_in_the_dictionary(tmp_path):
    import pyarrow.parquet as pq

    from rbla_sweep.io.columns import describe

    out = tmp_path / "o"
    r = cli("grid", "--n", "300", "--model", "physical", "--vehicle", "midsize-sedan", "--cycle", "udds,hwfet",
            "--out", str(out), "--quiet")
    assert r.returncode == 0, r.stderr
    for path in (*(out / "designs").glob("part-*.parquet"), out / "pareto.parquet"):
        schema = pq.read_schema(path)
        for field in schema:
            entry = describe(field.name)
            assert entry is not None, field.name
            assert field.metadata == {b"unit": entry["unit"].encode(), b"meaning": entry["meaning"].encode()}
    listed = cli("columns")
    assert listed.returncode == 0
    assert all(f" {c} " in listed.stdout for c in ("fuel_saved_pct_combined", "fatigue_life_years", "kappa"))


def test_the_column_document_is_generated_from_the_table():
    from pathlib import Path

    from rbla_sweep.io.columns import markdown

    doc = Path(__file__).parents[1] / "docs" / "COLUMNS.md"
    assert doc.read_text() == markdown(), "regenerate: rbla-sweep columns --markdown > docs/COLUMNS.md"


def test_the_progress_bar_shows_whole_designs_per_second_and_never_none():
    """The bar printed `None designs/s`, then `134875.67268667064 designs/s`."""
    import io

    from rich.console import Console

    from rbla_sweep.cli.console import progress, rate_text

    assert rate_text(None) == "– designs/s" and rate_text(134875.67268667064) == "134,876 designs/s"
    out = io.StringIO()
    with progress(Console(file=out, force_terminal=True, width=100), quiet=False) as update:
        for done in range(0, 1001, 100):
            update(done, 1000)
    text = out.getvalue()
    assert "designs/s" in text and "None" not in text and not re.search(r"\d\.\d{4,} designs/s", text)


def test_every_column_of_a_search_and_a_fleet_is_documented(tmp_path):
    """Each column of optimized.parquet, history.parquet and fleet.parquet
    carries a meaning in its field metadata, from the column dictionary."""
    import pyarrow.parquet as pq

    import rbla_sweep as rs

    rs.optimize(1000, out=tmp_path / "o")
    rs.fleet("midsize-sedan", evals=300, out=tmp_path / "f", objectives=[("rbla_mass_kg", "min"), ("fuel_saved_pct", "max")])
    for path in (tmp_path / "o" / "optimized.parquet", tmp_path / "o" / "history.parquet", tmp_path / "f" / "fleet.parquet"):
        schema = pq.read_schema(path)
        bare = [n for n in schema.names if not (schema.field(n).metadata or {}).get(b"meaning")]
        assert not bare, (path.name, bare)


def test_the_command_line_document_is_the_parsers():
    """Docs/cli.md's reference is generated from the parser: every
    command and option, with its help."""
    from pathlib import Path

    from rbla_sweep.cli.parser import reference

    doc = (Path(__file__).parents[1] / "docs" / "cli.md").read_text()
    assert doc.endswith(reference()), "regenerate docs/cli.md's last section from rbla_sweep.cli.parser.reference()"
    for command in ("plot fleet", "calibrate", "fleet", "inspect"):
        assert f"### `rbla-sweep {command}`" in doc
    assert "`--test-cars`" in doc and "`--vehicle-index`" in doc
