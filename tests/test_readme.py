"""The README's commands are the ones CI and users run; the README's and the docs' examples
run as written, and the docs build as a site with no broken link."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parent.parent
README = (ROOT / "README.md").read_text()
DOCS = {p.name: p.read_text() for p in sorted((ROOT / "docs").glob("*.md"))}


def shell_blocks() -> list[str]:
    return re.findall(r"```sh\n(.*?)```", README, flags=re.S)


def test_readme_starts_with_the_two_setup_commands():
    blocks = shell_blocks()
    assert "rbla-sweep grid --n 1e6" in blocks[0] and "pip install ." in blocks[0]
    assert "pytest" in blocks[1] and "cargo test" in blocks[1]


def test_ci_runs_the_readme_test_command():
    test_cmd = shell_blocks()[1].strip().splitlines()[-1]
    assert test_cmd in (ROOT / ".ci" / "run").read_text().splitlines()


@pytest.mark.slow
@pytest.mark.parametrize("page", ["README.md", *DOCS])
def test_python_examples_run(tmp_path, page):
    text = README if page == "README.md" else DOCS[page]
    for code in re.findall(r"```python\n(.*?)```", text, flags=re.S):
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path)
        assert r.returncode == 0, code + r.stderr


def test_toml_examples_read(tmp_path):
    """Every TOML block of the README and the docs parses; a vehicle file (one with a
    preset) loads as a vehicle."""
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib

    import rbla_sweep as rs

    blocks = [b for text in (README, *DOCS.values()) for b in re.findall(r"```toml\n(.*?)```", text, flags=re.S)]
    assert blocks
    for i, block in enumerate(blocks):
        raw = tomllib.loads(block)
        if "preset" in raw:
            (tmp_path / f"v{i}.toml").write_text(block)
            assert rs.load_vehicle(tmp_path / f"v{i}.toml")["name"] == f"v{i}"


def test_the_readme_is_a_short_guide_linking_every_page():
    assert len(README.splitlines()) <= 250
    for name in DOCS:
        if name != "index.md":
            assert f"(docs/{name})" in README, name
    assert "](#" not in README  # its sections moved to docs/: no link to a heading it no longer has


@pytest.mark.slow
def test_the_docs_build_strict(tmp_path):
    r = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-q", "-f", str(ROOT / "mkdocs.yml"),
                        "-d", str(tmp_path / "site")], capture_output=True, text=True, timeout=300,
                       env={**__import__("os").environ, "NO_MKDOCS_2_WARNING": "1"})
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "site" / "calibration" / "index.html").exists()
    api = (tmp_path / "site" / "api" / "index.html").read_text()
    assert "rbla_sweep.calibration.calibrate.calibrate" in api and "Fits" in api  # the pages from the docstrings


@pytest.mark.slow
def test_energy_density_table_is_the_scripts_output():
    sys.path.insert(0, str(ROOT / "examples"))
    from energy_density import table

    for row in table(20_000):
        assert row in DOCS["springs.md"], row


def test_the_code_cites_only_documents_the_repository_holds():
    cited = set()
    for path in [*ROOT.glob("rust/**/*.rs"), *ROOT.glob("python/rbla_sweep/**/*.py"), *ROOT.glob("examples/*.py"),
                 *ROOT.glob("benches/*.py"), *ROOT.glob("tests/*.py")]:
        text = path.read_text(encoding="utf-8")
        assert "MODEL" + ".md" not in text, f"{path}: cites the specification the repository does not hold"
        cited |= set(re.findall(r"docs/([\w-]+\.md)", text))
    assert "model.md" in cited
    assert not {c for c in cited if c not in DOCS}, cited - set(DOCS)
    sections = set(re.findall(r"^## (\d+)\. ", DOCS["model.md"], flags=re.M))
    assert sections == {str(i) for i in range(1, 11)}


def test_the_api_page_covers_every_public_name():
    """Docs/api.md names every name of rs.__all__ (a docstring section, or the
    table of the core's errors and constants), and nothing that is not exported."""
    import rbla_sweep as rs

    page = DOCS["api.md"]
    documented = set(re.findall(r"^::: rbla_sweep\.[\w.]+\.(\w+)$", page, flags=re.M))
    for name in rs.__all__:
        assert name in documented or f"`rs.{name}`" in page, name
    assert documented <= set(rs.__all__) | {"pymoo_problem", "optuna_objective"}, documented - set(rs.__all__)
