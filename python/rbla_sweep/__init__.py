"""rbla_sweep: design-space sweeps of spring regenerative brake and launch assist (RBLA)
mechanisms, after J. E. Nieman's 2014 MS thesis (University of Dayton).

Examples
--------
>>> import rbla_sweep as rs
>>> rs.Cycle.builtin("udds").duration_s
1369.0
"""

import importlib
import importlib.util
import sys
import types
from collections.abc import Callable

from ._core import CHECKS, ArgumentError, CycleError, RblaError, __version__

# Each public name and the module that holds it, imported when first asked for: importing
# the package costs only the extension (a few ms, not half a second of polars, numpy and
# scipy), so the command line installs its signal handlers before the heavy imports
# (rbla_sweep/__main__.py) and a script that needs one function loads its modules alone.
_HOME: dict[str, str] = {
    **dict.fromkeys(("Calibration", "calibrate"), "calibration.calibrate"),
    **dict.fromkeys(("read_trace",), "calibration.measurements"),
    **dict.fromkeys(("Cycle", "cycle_table", "cycles"), "problem.cycles"),
    **dict.fromkeys(("FleetResult", "fleet"), "search.fleet"),
    **dict.fromkeys(("DEFAULT_DESIGN", "DEFAULT_DESIGNS", "THESIS_DESIGN", "ExtensionDesign", "evaluate_design"), "design.designs"),
    **dict.fromkeys(("Inspection", "inspect"), "design.inspection"),
    **dict.fromkeys(("evaluate",), "design.evaluation"),
    **dict.fromkeys(("read_metadata",), "io.files"),
    **dict.fromkeys(("integrate_launch", "pure_launch"), "design.launch"),
    **dict.fromkeys(("OptimizeResult", "optimize"), "search.optimize"),
    **dict.fromkeys(("POLICIES", "Problem", "problem", "ProblemKeywords", "ModelKeywords"), "problem.problem"),
    **dict.fromkeys(("simulate_mechanism", "trace_mechanism"), "design.simulate"),
    **dict.fromkeys(("DEFAULT_SPACE", "SPRING_TYPES", "TYPE_SPACES", "Dimension"), "space.dimensions"),
    **dict.fromkeys(("load_spec",), "problem.spec"),
    **dict.fromkeys(("SweepResult", "SweepKeywords", "grid", "sample"), "sweep.run"),
    **dict.fromkeys(("test_car_vehicle", "test_cars"), "problem.car_list"),
    **dict.fromkeys(("baseline", "load_vehicle", "vehicle", "vehicles"), "problem.vehicles"),
    **dict.fromkeys(("pareto_figure", "inspect_figure", "fleet_figure", "trace_figure", "sensitivity_figure",
                     "convergence_figure", "calibration_figure"), "report.plots"),
}


__all__ = [
    "calibrate",
    "Calibration",
    "read_trace",
    "fleet",
    "FleetResult",
    "test_car_vehicle",
    "test_cars",
    "optimize",
    "OptimizeResult",
    "Problem",
    "problem",
    "ProblemKeywords",
    "ModelKeywords",
    "SweepKeywords",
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
    "evaluate",
    "grid",
    "inspect",
    "inspect_figure",
    "integrate_launch",
    "load_spec",
    "load_vehicle",
    "pareto_figure",
    "fleet_figure",
    "trace_figure",
    "sensitivity_figure",
    "convergence_figure",
    "calibration_figure",
    "pure_launch",
    "read_metadata",
    "sample",
    "simulate_mechanism",
    "trace_mechanism",
    "vehicle",
    "vehicles",
]


class _Package(types.ModuleType):
    """The package's module: importing a submodule sets it as the package's attribute, and
    where a public name is also a folder's or a module's (problem, the folder of
    rs.problem), the name stays the public one."""

    def __setattr__(self, name: str, value: object) -> None:
        if isinstance(value, types.ModuleType) and name in _HOME:
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package


def _submodules(package: str) -> Callable[[str], object]:
    """A folder's ``__getattr__``: its modules imported when first asked for
    (``rs.sweep.run``), as the package's names are."""

    def __getattr__(name: str) -> object:
        if importlib.util.find_spec(f"{package}.{name}") is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        return importlib.import_module(f"{package}.{name}")

    return __getattr__


def __getattr__(name: str) -> object:
    if name in _HOME:
        value = getattr(importlib.import_module(f".{_HOME[name]}", __name__), name)
        globals()[name] = value
        return value
    if not name.startswith("__") and importlib.util.find_spec(f"{__name__}.{name}") is not None:
        return importlib.import_module(f".{name}", __name__)  # a submodule: rs.io, rs.measurements
    raise AttributeError(f"module 'rbla_sweep' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
