"""SIGTERM as an exception: raised where a command is (as Ctrl-C raises KeyboardInterrupt)
so that it cleans up the same way. Light: imported at a command's first instant."""

from __future__ import annotations

import signal
import sys

__all__ = ["Terminated", "catch_sigterm", "stopped"]


class Terminated(BaseException):
    """SIGTERM, raised where the run is (as Ctrl-C is) so that it cleans up the same way."""


def _terminate(signum: int, frame: object) -> None:
    raise Terminated


def catch_sigterm() -> None:
    """From here on, SIGTERM raises :class:`Terminated`."""
    signal.signal(signal.SIGTERM, _terminate)


def stopped(e: BaseException) -> int:
    """A command stopped by Ctrl-C or SIGTERM: its one line, and its exit status (130 or 143)."""
    word, code = ("terminated", 143) if isinstance(e, Terminated) else ("interrupted", 130)
    print(f"rbla-sweep: {word}", file=sys.stderr)
    return code
