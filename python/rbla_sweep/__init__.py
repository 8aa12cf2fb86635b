"""rbla_sweep: design-space sweeps of spring regenerative brake and launch assist (RBLA)
mechanisms, after J. E. Nieman's 2014 MS thesis (University of Dayton).

Examples
--------
>>> import rbla_sweep as rs
>>> rs.Cycle.builtin("udds").duration_s
1369.0
"""

from ._core import CHECKS, ArgumentError, CycleError, RblaError, __version__
from .calibration import Calibration, calibrate
from .cycles import Cycle, cycle_table, cycles
from .fleet import FleetResult, fleet
from .design import DEFAULT_DESIGN, DEFAULT_DESIGNS, THESIS_DESIGN, ExtensionDesign, evaluate_design
from .inspection import Inspection, inspect
from .io import read_metadata
from .launch import integrate_launch, pure_launch
from .optimize import OptimizeResult, optimize
from .problem import Problem, problem
from .simulate import POLICIES, simulate_mechanism, trace_mechanism
from .space import DEFAULT_SPACE, SPRING_TYPES, TYPE_SPACES, Dimension
from .spec import load_spec
from .sweep import SweepResult, grid, sample
from .car_list import test_car_vehicle, test_cars
from .vehicles import baseline, load_vehicle, vehicle, vehicles

__all__ = [
    "calibrate",
    "Calibration",
    "fleet",
    "FleetResult",
    "test_car_vehicle",
    "test_cars",
    "optimize",
    "OptimizeResult",
    "Problem",
    "problem",
    "__version__",
    "ArgumentError",
    "CHECKS",
    "Cycle",
    "CycleError",
    "DEFAULT_DESIGN",
    "DEFAULT_DESIGNS",
    "THESIS_DESIGN",
    "DEFAULT_SPACE",
    "Dimension",
    "ExtensionDesign",
    "Inspection",
    "POLICIES",
    "RblaError",
    "SPRING_TYPES",
    "SweepResult",
    "TYPE_SPACES",
    "baseline",
    "cycles",
    "cycle_table",
    "evaluate_design",
    "grid",
    "inspect",
    "inspect_figure",
    "integrate_launch",
    "load_spec",
    "load_vehicle",
    "pareto_figure",
    "fleet_figure",
    "pure_launch",
    "read_metadata",
    "sample",
    "simulate_mechanism",
    "trace_mechanism",
    "vehicle",
    "vehicles",
]


def __getattr__(name: str) -> object:
    # the plots import matplotlib: only when a picture is asked for (keeps the CLI quick)
    if name in ("pareto_figure", "inspect_figure", "fleet_figure"):
        from . import plots

        return getattr(plots, name)
    raise AttributeError(f"module 'rbla_sweep' has no attribute {name!r}")
