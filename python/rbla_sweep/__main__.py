"""The command line's first instant (``rbla-sweep``, ``python -m rbla_sweep``): its signal
handlers installed before the package's heavy imports (half a second of polars, numpy and
scipy), so that a Ctrl-C or SIGTERM then ends the command as it ends a run: one line, exit
130 or 143, no traceback."""

from __future__ import annotations

import sys

from .cli.signals import Terminated, catch_sigterm, stopped

__all__ = ["main"]


def main(argv: list[str] | None = None) -> int:
    """``rbla-sweep ARGS``: the handlers, then the command line (:func:`rbla_sweep.cli.parser.main`)."""
    catch_sigterm()
    try:
        from .cli.parser import main as run
    except (KeyboardInterrupt, Terminated) as e:
        return stopped(e)
    return run(argv)


if __name__ == "__main__":
    sys.exit(main())
