"""The command line: its parser, the commands, the console's progress and summaries, the first
instant's signal handlers."""

from .. import _submodules

__getattr__ = _submodules(__name__)
