"""Grids and samples: chunks through the core, the running front and counts, the rows' writer,
Dask shards."""

from .. import _submodules

__getattr__ = _submodules(__name__)
