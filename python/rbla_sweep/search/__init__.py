"""The constrained search beyond the grid (optimize): NSGA-II and pymoo behind one ask/tell,
the headline's own search, the polish, a search's start; fleets of vehicles; adapters for
other tools' loops."""

from .. import _submodules

__getattr__ = _submodules(__name__)
