"""Type stub of the Rust extension module (rust/python/src/lib.rs)."""

from typing import Any, final

import numpy as np
import numpy.typing as npt

__all__ = ['ArgumentError', 'CHECKS', 'COMBINED_WEIGHTS', 'CYCLE_COLUMNS', 'CycleError', 'DESIGN_COLUMNS', 'GASOLINE_CALIBRATION', 'LIMIT_NAMES', 'PARAMETERS', 'RblaError', 'SPRING_TYPES', 'SweepContext', 'THETA_LIMITS', 'Table', 'UNITS', 'VEHICLE_COMPONENTS', 'VEHICLE_FIELDS', '__version__', 'baseline', 'column_table', 'crowding', 'designs_chunk', 'empty_table', 'evaluate_design', 'fatigue_batch', 'fatigue_detail', 'fronts', 'grid_chunk', 'grid_size', 'launch', 'material_table', 'materials', 'nsga2_offspring', 'nsga2_survive', 'parse_cycle_csv', 'rainflow', 'required_columns', 'run_columns', 'sample_chunk', 'search_batch', 'simd', 'simulate', 'spring_parameters', 'table_columns', 'test_car', 'thesis_mpg', 'trace', 'validate_cycle', 'vehicle_preset', 'vehicle_presets']

__version__: str
CHECKS: list[str]
DESIGN_COLUMNS: list[str]
CYCLE_COLUMNS: list[str]
COMBINED_WEIGHTS: list[tuple[str, float]]
VEHICLE_COMPONENTS: list[tuple[str, str]]
VEHICLE_FIELDS: list[str]
UNITS: dict[str, float]
GASOLINE_CALIBRATION: dict[str, float]
PARAMETERS: list[str]
LIMIT_NAMES: list[str]
SPRING_TYPES: list[str]
THETA_LIMITS: list[str]

class RblaError(ValueError): ...
class ArgumentError(RblaError): ...
class CycleError(RblaError): ...

@final
class Table:
    """A run's rows as Arrow columns (the PyCapsule interface): ``pl.DataFrame(table)``."""
    @property
    def column_names(self) -> list[str]: ...
    def __len__(self) -> int: ...
    def __arrow_c_array__(self, requested_schema: object | None = None) -> tuple[object, object]: ...

@final
class SweepContext:
    def __new__(
        cls,
        vehicle: dict[str, Any],
        cycles: list[tuple[str, npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]],
        *,
        model: str = "thesis",
        policy: str = "lockup",
        stress_model: str = "material",
        safety_factor: float = 1.0,
        travel_m: float | None = None,
        limits: list[tuple[str, list[float]]] | None = None,
    ) -> SweepContext: ...
    @property
    def cycles(self) -> list[str]: ...
    @property
    def model(self) -> str: ...

_F64 = npt.NDArray[np.float64]

def parse_cycle_csv(name: str, text: str, columns: list[tuple[str, str]] | None = None) -> tuple[_F64, _F64, _F64]: ...
def validate_cycle(name: str, time_s: _F64, speed_mps: _F64, grade_rad: _F64 | None = None) -> None: ...
def simulate(
    name: str,
    time_s: _F64,
    speed_mps: _F64,
    grade_rad: _F64,
    *,
    wheel_radius_m: float,
    mass_kg: _F64,
    kappa: _F64,
    theta_max: _F64,
    ratio_rb: _F64,
    ratio_la: _F64,
    inertia_rb: _F64,
    inertia_la: _F64,
    preload_nm: _F64,
    release_efficiency: _F64,
    rb_efficiency: _F64,
    policy: str,
    road_load: tuple[float, float, float] | None = None,
) -> dict[str, npt.NDArray[Any]]: ...
def trace(
    name: str,
    time_s: _F64,
    speed_mps: _F64,
    grade_rad: _F64,
    *,
    wheel_radius_m: float,
    mass_kg: float,
    kappa: float,
    theta_max: float,
    ratio_rb: float,
    ratio_la: float,
    inertia_rb: float,
    inertia_la: float,
    preload_nm: float = 0.0,
    release_efficiency: float = 1.0,
    rb_efficiency: float = 1.0,
    policy: str = "lockup",
    road_load: tuple[float, float, float] | None = None,
) -> dict[str, npt.NDArray[Any]]: ...
def launch(
    *,
    mass_kg: float,
    wheel_radius_m: float,
    inertia_kgm2: float,
    stiffness_n_per_m: float,
    drum_radius_m: float,
    ratio: float,
    deflection_m: float,
    integrate: bool = False,
    crr: float = 0.0,
    cda_m2: float = 0.0,
    air_density_kgm3: float = 1.2,
    grade_rad: float = 0.0,
    steps: int = 2000,
) -> dict[str, float]: ...
def vehicle_preset(name: str) -> dict[str, Any]: ...
def vehicle_presets() -> list[str]: ...
def test_car(vehicle: dict[str, Any], engine: dict[str, float], calibration: dict[str, float] | None = None) -> dict[str, Any]: ...
def materials() -> list[str]: ...
def material_table() -> list[dict[str, Any]]: ...
def spring_parameters(spring_type: str) -> list[str]: ...
def evaluate_design(spring_type: str, params: dict[str, Any], context: SweepContext) -> dict[str, Any]: ...
def thesis_mpg(vehicle: dict[str, Any], e_la_j: float, e_r_j: float, rbla_mass_kg: float) -> float: ...
def grid_chunk(
    parts: list[tuple[str, list[list[float]]]], context: SweepContext, start: int, end: int, *,
    columns: list[str] | None = None, ids: list[int] | None = None, feasible_only: bool = False,
) -> Table: ...
def sample_chunk(
    parts: list[tuple[str, int, list[tuple[Any, ...]]]], method: str, seed: int, context: SweepContext, start: int, end: int,
    *, columns: list[str] | None = None, ids: list[int] | None = None, feasible_only: bool = False,
) -> Table: ...
def designs_chunk(parts: list[tuple[str, _F64]], context: SweepContext, *, columns: list[str] | None = None) -> Table: ...
def search_batch(parts: list[tuple[str, _F64]], context: SweepContext, objectives: list[str]) -> dict[str, Any]: ...
def empty_table(cycles: list[str], model: str) -> Table: ...
def required_columns(cycles: list[str], model: str) -> list[str]: ...
def grid_size(parts: list[tuple[str, list[list[float]]]]) -> list[int]: ...
def run_columns(cycles: list[str]) -> list[str]: ...
def table_columns(cycles: list[str]) -> list[str]: ...
def column_table() -> list[dict[str, Any]]: ...
def simd() -> str: ...
def crowding(f: npt.NDArray[np.float64], rank: npt.NDArray[np.int64]) -> _F64: ...
def fronts(f: npt.NDArray[np.float64], max_fronts: int | None = None) -> npt.NDArray[np.int64]: ...
def nsga2_survive(
    f: npt.NDArray[np.float64], cv: npt.NDArray[np.float64], size: int
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64], _F64]: ...
def nsga2_offspring(
    x: npt.NDArray[np.float64], rank: npt.NDArray[np.int64], crowding: npt.NDArray[np.float64], n: int, seed: int
) -> _F64: ...
def fatigue_batch(spring_type: npt.NDArray[np.uint8], params: _F64, context: SweepContext) -> dict[str, _F64]: ...
def fatigue_detail(spring_type: str, params: dict[str, Any], context: SweepContext) -> dict[str, Any]: ...
def rainflow(series: _F64) -> dict[str, _F64]: ...
def baseline(vehicle: dict[str, Any], cycle: tuple[str, _F64, _F64, _F64], mass_kg: float | None = None, per_step: bool = False) -> dict[str, Any]: ...
