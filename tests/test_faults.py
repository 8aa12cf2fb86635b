"""Faults during a run: SIGTERM and kill -9 at fixed points of the run (the
``rbla_sweep.faults`` hook: the run waits at the point until the test signals it, no
sleep), a full disk, and the folder each leaves: one complete run, or nothing a reader
takes for one."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from rbla_sweep.io.files import COMPLETE, LOCK

from command import cli


@pytest.fixture
def runs():
    """The CLI runs a test starts; any still alive when it ends (a failed test) is killed,
    so that none outlives the test session."""
    started: list[subprocess.Popen[str]] = []
    yield started
    for p in started:
        if p.poll() is None:
            p.kill()
            p.communicate(timeout=60)


def stopped_at(runs: list, point: str, tmp_path: Path, *args: str, module: str = "rbla_sweep.cli.parser") -> subprocess.Popen[str]:
    """A CLI run waiting at the fixed point ``point`` (NAME:K), started as ``python -m module``."""
    mark = tmp_path / f"stopped-{point.replace(':', '-')}"
    env = {**os.environ, "RBLA_TEST_STOP": point, "RBLA_TEST_STOP_FILE": str(mark)}
    p = subprocess.Popen([sys.executable, "-m", module, *args], env=env, stderr=subprocess.PIPE, text=True)
    runs.append(p)
    deadline = time.monotonic() + 300
    while not mark.exists():  # the event, not a duration: the run tells us it is there
        if p.poll() is not None or time.monotonic() > deadline:
            p.kill()
            raise AssertionError(f"the run never reached {point}: {p.communicate()[1]}")
        time.sleep(0.02)
    assert int(mark.read_text()) == p.pid
    return p


def readers_refuse(out: Path, tmp_path: Path) -> None:
    for args in (["report", str(out), "-o", str(tmp_path / "r.html")], ["plot", "pareto", str(out), "-o", str(tmp_path / "f.png")],
                 ["inspect", str(out), "--design-id", "0"]):
        r = cli(*args)
        assert r.returncode == 2 and "not a " in r.stderr and str(out) in r.stderr and "Traceback" not in r.stderr, (args, r.stderr)
    assert not (tmp_path / "r.html").exists() and not (tmp_path / "f.png").exists()


RUN = ("grid", "--n", "1e6", "--keep", "all", "--quiet")


@pytest.mark.parametrize("sig, code, word", [(signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")])
def test_a_signal_while_the_command_line_imports_ends_it_in_one_line(tmp_path, runs, sig, code, word):
    """Ctrl-C or SIGTERM at a command's first instant (its modules importing,
    as the ``rbla-sweep`` script starts it) ends it as it ends a run, and writes nothing."""
    out = tmp_path / "o"
    p = stopped_at(runs, "import", tmp_path, "grid", "--n", "2000", "--out", str(out), module="rbla_sweep")
    p.send_signal(sig)
    _, err = p.communicate(timeout=120)
    assert p.returncode == code and err.strip() == f"rbla-sweep: {word}", err
    assert not out.exists()


@pytest.mark.parametrize("sig, code, word", [(signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")])
@pytest.mark.slow
def test_ctrl_c_or_sigterm_at_a_chunk_leaves_nothing(tmp_path, runs, sig, code, word):
    """Ctrl-C or SIGTERM while a run is writing (the next chunk under way on its thread)."""
    out = tmp_path / "o"
    p = stopped_at(runs, "chunk:2", tmp_path, *RUN, "--out", str(out))
    assert any(x.name.startswith(".designs.tmp-") and any(x.iterdir()) for x in out.iterdir())  # parts written
    p.send_signal(sig)
    _, err = p.communicate(timeout=120)
    assert p.returncode == code and word in err and "Traceback" not in err
    assert list(out.iterdir()) == []


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
@pytest.mark.slow
def test_a_signal_as_the_folder_is_taken_leaves_no_lock(tmp_path, runs, sig, code):
    """Stopped as the folder is taken (where a Ctrl-C once left an empty lock behind): the
    lock is whole, and a signal leaves no lock, no file."""
    out = tmp_path / "o"
    p = stopped_at(runs, "lock", tmp_path, *RUN, "--out", str(out))
    assert [x.name for x in out.iterdir()] == [LOCK] and (out / LOCK).read_text() == str(p.pid)
    p.send_signal(sig)
    _, err = p.communicate(timeout=120)
    assert p.returncode == code and "Traceback" not in err
    assert list(out.iterdir()) == []


@pytest.mark.slow
def test_a_second_run_is_refused_while_the_first_takes_the_folder(tmp_path, runs):
    """The lock of a run taking the folder is never empty, so a second run
    never takes it over as stale."""
    out = tmp_path / "o"
    p = stopped_at(runs, "lock", tmp_path, *RUN, "--out", str(out))
    r = cli("grid", "--n", "300", "--out", str(out), "--quiet")
    assert r.returncode == 2 and "in use by another run" in r.stderr and str(p.pid) in r.stderr
    p.kill()
    p.communicate(timeout=60)


@pytest.mark.slow
def test_kill_9_at_a_chunk_leaves_nothing_read_as_a_run_and_the_next_run_cleans_up(tmp_path, runs):
    out = tmp_path / "o"
    p = stopped_at(runs, "chunk:2", tmp_path, *RUN, "--out", str(out))
    p.kill()
    p.communicate(timeout=60)
    left = sorted(x.name for x in out.iterdir())
    assert LOCK in left and COMPLETE not in left and "designs" not in left
    readers_refuse(out, tmp_path)
    r = cli("grid", "--n", "300", "--out", str(out), "--quiet")  # the dead run's lock and temporaries go
    assert r.returncode == 0, r.stderr
    assert sorted(x.name for x in out.iterdir()) == [COMPLETE, "designs", "pareto.parquet"]


@pytest.mark.slow
def test_kill_9_while_a_reused_folder_is_published_is_not_read_as_finished(tmp_path, runs):
    out = tmp_path / "o"
    assert cli("grid", "--n", "300", "--out", str(out), "--quiet").returncode == 0
    p = stopped_at(runs, "publish:1", tmp_path, "grid", "--n", "3000", "--out", str(out), "--quiet")
    p.kill()
    p.communicate(timeout=60)
    # the new designs are in place, the old front still beside them: no reader takes that
    assert (out / "designs").is_dir() and (out / "pareto.parquet").exists() and not (out / COMPLETE).exists()
    readers_refuse(out, tmp_path)
    assert cli("grid", "--n", "300", "--out", str(out), "--quiet").returncode == 0
    assert cli("inspect", str(out), "--design-id", "0").returncode == 0


@pytest.fixture
def small_disk(tmp_path):
    """A 4 MB tmpfs where the test may mount one (root with the capability), else skipped."""
    mnt = tmp_path / "disk"
    mnt.mkdir()
    if shutil.which("mount") is None or os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root")
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=4m", "tmpfs", str(mnt)], capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here ({r.stderr.strip()})")
    try:
        yield mnt
    finally:
        subprocess.run(["umount", str(mnt)], capture_output=True)


@pytest.mark.slow
def test_a_full_disk_is_one_line_and_leaves_no_files(small_disk):
    out = small_disk / "o"
    r = cli(*RUN, "--out", str(out))
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "space" in lines[0].lower(), lines
    assert not out.exists() or list(out.iterdir()) == []


@pytest.mark.parametrize("sig, code, word", [(signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")])
@pytest.mark.slow
def test_a_search_stopped_mid_generation_leaves_nothing(tmp_path, runs, sig, code, word):
    # the third generation bred, its running front updating on the worker thread
    out = tmp_path / "o"
    p = stopped_at(runs, "generation:3", tmp_path, "optimize", "--evals", "20000", "--out", str(out), "--quiet")
    p.send_signal(sig)
    _, err = p.communicate(timeout=120)
    assert p.returncode == code and word in err and "Traceback" not in err, err
    assert list(out.iterdir()) == []
