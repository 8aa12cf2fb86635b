"""A vehicle's fuel model fitted to its own measured traces or test figures."""

from .. import _submodules

__getattr__ = _submodules(__name__)
