"""A run's files: the column dictionary, the one Parquet writer, metadata, atomic writes, the
folder's lock and its finished mark."""

from .. import _submodules

__getattr__ = _submodules(__name__)
