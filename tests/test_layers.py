"""The package's modules import each other one way only: no import cycle, counting the
imports inside functions too (a function-local import must not be a way round a cycle);
and the Rust crates' modules name each other one way only."""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest

import rbla_sweep

PACKAGE = Path(rbla_sweep.__file__).parent


def _module(path: Path) -> str:
    rel = path.relative_to(PACKAGE).with_suffix("")
    parts = [p for p in rel.parts if p != "__init__"]
    return ".".join(["rbla_sweep", *parts])


def import_graph() -> dict[str, set[str]]:
    """Each module of the package → the package modules it imports (anywhere in it)."""
    modules = {_module(p): p for p in PACKAGE.rglob("*.py")}
    known = set(modules) | {"rbla_sweep._core"}
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        edges: set[str] = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                edges |= {a.name for a in node.names if a.name in known}
            elif isinstance(node, ast.ImportFrom):
                base = package.rsplit(".", node.level - 1)[0] if node.level else ""
                target = ".".join(p for p in (base, node.module or "") if p)
                for a in node.names:  # `from . import x` imports the submodule x if there is one
                    sub = f"{target}.{a.name}"
                    edges.add(sub if sub in known else target)
        graph[name] = {e for e in edges if e in known and e != name}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Every import cycle found by a depth-first walk (each reported once per back edge)."""
    found, state, stack = [], {}, []

    def visit(m: str) -> None:
        state[m] = "open"
        stack.append(m)
        for n in sorted(graph.get(m, ())):
            if state.get(n) == "open":
                found.append(stack[stack.index(n):] + [n])
            elif n not in state:
                visit(n)
        stack.pop()
        state[m] = "done"

    for m in sorted(graph):
        if m not in state:
            visit(m)
    return found


def test_the_walk_finds_a_cycle():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == [["a", "b", "c", "a"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycle_in_the_package():
    graph = import_graph()
    assert "rbla_sweep.sweep.run" in graph and "rbla_sweep.sweep.tally" in graph["rbla_sweep.sweep.run"]
    assert cycles(graph) == []


# the package's folders by feature, each importing only those before it (the helpers at the
# top: defaults, inputs, faults, and the core, are beneath them all)
FOLDERS = ("io", "space", "problem", "design", "sweep", "search", "calibration", "report", "cli")
TOP = {"rbla_sweep", "rbla_sweep.__main__", "rbla_sweep.defaults", "rbla_sweep.inputs", "rbla_sweep.faults"}


def folder_graph(graph: dict[str, set[str]]) -> dict[str, set[str]]:
    """Each folder of the package → the folders its modules import (a module at the top
    stands for itself)."""
    def folder(m: str) -> str:
        parts = m.split(".")
        return parts[1] if len(parts) > 2 or parts[-1] in FOLDERS else m

    out: dict[str, set[str]] = {}
    for m, deps in graph.items():
        out.setdefault(folder(m), set()).update(folder(d) for d in deps if folder(d) != folder(m))
    return out


def test_the_package_is_laid_out_by_feature_and_its_folders_import_one_way():
    graph = import_graph()
    folders = {p.name for p in PACKAGE.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    assert folders == set(FOLDERS)
    top = {m for m in graph if m.count(".") <= 1 and m.rpartition(".")[2] not in FOLDERS}
    assert top == TOP, top - TOP  # no module at the top but the package's face and its helpers
    fg = folder_graph(graph)
    assert "sweep" in fg["search"] and cycles(fg) == []
    for a in FOLDERS:
        for b in fg.get(a, set()) & set(FOLDERS):
            assert FOLDERS.index(b) < FOLDERS.index(a), f"{a} imports {b}, a folder above it"


RUST = Path(__file__).resolve().parent.parent / "rust"


def rust_graph(crate: Path) -> dict[str, set[str]]:
    """Each top-level module of a Rust crate → the crate's modules its code names
    (``crate::x``, in ``use crate::{x, ...}`` too), comments and test modules left out: a
    module's own files (``x/``) count as the module."""
    graph: dict[str, set[str]] = {}
    for path in crate.rglob("*.rs"):
        top = path.relative_to(crate).parts[0].removesuffix(".rs")
        if top in ("lib", "main"):
            continue
        names = _named(_code(path), "crate")
        graph.setdefault(top, set()).update(n for n in names if n != top)
    return graph


def _code(path: Path) -> str:
    """A Rust file's code: its test module and comments left out."""
    code = path.read_text(encoding="utf-8").split("#[cfg(test)]")[0]
    return "\n".join(line.split("//")[0] for line in code.splitlines())


def _named(code: str, prefix: str) -> set[str]:
    """The names that follow ``prefix::`` in ``code``, those of ``use prefix::{a, b::c}`` too."""
    names = set(re.findall(rf"{prefix}::(\w+)", code))
    for group in re.findall(rf"use {prefix}::\{{([^}}]*)\}}", code):
        names |= {g.strip().split("::")[0] for g in group.split(",") if g.strip()}
    return names


def rust_sibling_graph(folder: Path, crate: Path) -> dict[str, set[str]]:
    """The files of one module's folder (its ``mod.rs`` aside, which declares them) → the
    sibling files their code names (``super::x`` or ``crate::path::x``)."""
    stems = {p.stem for p in folder.glob("*.rs") if p.name != "mod.rs"}
    path = "::".join(folder.relative_to(crate).parts)
    graph: dict[str, set[str]] = {}
    for stem in stems:
        code = _code(folder / f"{stem}.rs")
        names = _named(code, "super") | _named(code, f"crate::{path}")
        graph[stem] = {n for n in names if n in stems and n != stem}
    return graph


def test_rust_modules_name_each_other_one_way_only():
    for crate in (RUST / "core" / "src", RUST / "python" / "src"):
        graph = rust_graph(crate)
        assert len(graph) > 5 and graph["sweep"], crate  # the walk read the crate
        assert cycles(graph) == [], crate
    # and the files of each module's folder among themselves
    core = RUST / "core" / "src"
    kernel = rust_sibling_graph(core / "kernel", core)
    assert "block" in kernel["simd"], kernel  # the walk reads the kernel's files
    for folder in [p for p in core.rglob("*") if p.is_dir()]:
        assert cycles(rust_sibling_graph(folder, core)) == [], folder


@pytest.mark.slow
def test_a_run_writes_its_files_without_pyarrow(tmp_path):
    """pyarrow is 30 ms of an import: the writer's schema comes from the core, the run
    metadata is read back by polars."""
    code = ("import sys, rbla_sweep as rs; rs.grid(3000, space='thesis', out=sys.argv[1]); "
            "rs.read_metadata(sys.argv[1] + '/pareto.parquet'); print('pyarrow' in sys.modules)")
    r = subprocess.run([sys.executable, "-c", code, str(tmp_path / "o")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "False"
