"""The command line as a user runs it, for the tests: ``rbla-sweep`` in a subprocess of
this interpreter, and what a refused user mistake looks like."""

from __future__ import annotations

import subprocess
import sys

__all__ = ["cli", "refused"]


def cli(*args: str, timeout: float = 600) -> subprocess.CompletedProcess[str]:
    """``rbla-sweep ARGS``; a run that hangs fails the test after ``timeout`` seconds."""
    return subprocess.run([sys.executable, "-m", "rbla_sweep.cli.parser", *args], capture_output=True, text=True,
                          timeout=timeout)


def refused(r: subprocess.CompletedProcess[str], fragment: str) -> None:
    """A user mistake, refused: exit status 2, ``fragment`` in the message, no traceback."""
    assert r.returncode == 2 and fragment in r.stderr and "Traceback" not in r.stderr, r.stderr
