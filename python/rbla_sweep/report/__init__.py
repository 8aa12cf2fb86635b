"""Pictures and the self-contained HTML report."""

from .. import _submodules

__getattr__ = _submodules(__name__)
