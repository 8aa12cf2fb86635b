"""One design or a table of them evaluated as a sweep row; its fatigue; one design in detail
(inspect); the mechanism and the launch alone on a cycle."""

from .. import _submodules

__getattr__ = _submodules(__name__)
