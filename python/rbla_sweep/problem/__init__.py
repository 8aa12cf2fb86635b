"""The problem a run answers: its vehicle (presets, vehicle files, the EPA Test Car List,
FASTSim), its drive cycles, the space sized to them, run spec files, and the Problem that
holds them."""

from .. import _submodules

__getattr__ = _submodules(__name__)
