"""Fixed points where the fault tests stop a run: with ``RBLA_TEST_STOP=NAME:K`` in the
environment, the K-th time a run passes the point NAME it writes its pid to the file
``RBLA_TEST_STOP_FILE`` names and waits there for a signal, so that a test kills it (kill -9,
SIGTERM) at exactly that point rather than after a sleep. Points: ``lock`` (an output
folder's lock file created, its owner's pid not yet in it), ``chunk`` (a chunk's rows
handed to the writer), ``publish`` (the designs file in place, the front not yet),
``generation`` (a search's generation evaluated and bred, its running front updating on
the worker thread), ``import`` (the command line's modules about to import, its signal
handlers installed). Without the variable a point costs one environment lookup."""

from __future__ import annotations

import os
import signal
from pathlib import Path

_passed: dict[str, int] = {}


def point(name: str) -> None:
    """Marks the fixed point ``name``; stops here if the environment asks for it."""
    stop = os.environ.get("RBLA_TEST_STOP")
    if not stop:
        return
    target, _, count = stop.partition(":")
    if target != name:
        return
    _passed[name] = _passed.get(name, 0) + 1
    if _passed[name] != int(count or 1):
        return
    report = os.environ.get("RBLA_TEST_STOP_FILE")
    if report:
        # whole or not at all: the test reads the pid as soon as the file exists
        partial = Path(f"{report}.{os.getpid()}.tmp")
        partial.write_text(str(os.getpid()))
        os.replace(partial, report)
    while True:  # a handled signal (SIGTERM, SIGINT) raises out of here; SIGKILL ends it
        signal.pause()
