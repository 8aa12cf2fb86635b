"""Design spaces: each spring type's dimensions, grids and samples of them, and whether a run's
best designs sit on their bounds."""

from .. import _submodules

__getattr__ = _submodules(__name__)
