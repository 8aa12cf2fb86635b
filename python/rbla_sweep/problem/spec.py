"""Sweep specification files (TOML): everything `rbla-sweep grid|sample` takes, in a file.

    n = 1_000_000
    method = "grid"              # grid | sobol | lhs | random
    seed = 0                     # samples only
    cycle = "udds"
    vehicle = "testcar:NISSAN ALTIMA SR/PLATINUM"  # a preset, a vehicle TOML file or a test car
    model = "physical"           # physical | thesis
    policy = "lockup"            # lockup | ideal
    stress_model = "material"    # thesis | static | material
    safety_factor = 1.0          # design factor on every stress limit
    space = "sized"              # sized (to the vehicle) | thesis; default: the model's
    keep = "all"                 # all | feasible | pareto
    objectives = ["fuel_saved_pct:max", "rbla_mass_kg:min", "spring_length_m:min"]

    [params]                     # as --param NAME=SPEC
    ratio_la = "0.1:2:12"
    material = ["music_wire_a228", "chrome_silicon_a401"]
    n_springs = 4
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from .._core import ArgumentError
from ..space.dimensions import DEFAULT_SPACE, Dimension, parse_param
from ..inputs import read_user_text

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

__all__ = ["load_spec", "SPEC_KEYS"]

# the scalar settings: which TOML types each takes
_SCALARS = (
    ("n", (int, float, str), "a number"), ("seed", int, "a whole number"), ("method", str, "a method name"),
    ("cycle", str, "a cycle name, path or comma-separated list"), ("vehicle", str, "a preset name or a .toml path"),
    ("model", str, "'thesis' or 'physical'"), ("policy", str, "'lockup' or 'ideal'"),
    ("stress_model", str, "'thesis', 'static' or 'material'"), ("safety_factor", (int, float), "a number"),
    ("keep", str, "'all', 'feasible' or 'pareto'"), ("space", str, "'thesis' or 'sized'"),
)
SPEC_KEYS = {"n", "method", "seed", "cycle", "vehicle", "model", "policy", "stress_model", "safety_factor", "keep", "objectives", "params", "space"}


def read_toml(p: Path, what: str = "spec") -> dict[str, Any]:
    """A TOML file's table (a regular file of a sane size, a byte-order mark dropped); errors
    name the file."""
    text = read_user_text(p, what)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ArgumentError(f"{what} {str(p)!r}: not valid TOML ({e})") from None
    except RecursionError:  # tomllib recurses once per level of nesting
        raise ArgumentError(f"{what} {str(p)!r}: nested too deeply to be a {what}") from None


def load_spec(path: str | Path) -> dict[str, Any]:
    """Reads a sweep spec; returns its settings with ``params`` as Dimensions and
    ``objectives`` as (column, sense) pairs. Errors name the file and the key.

    Examples
    --------
    >>> import rbla_sweep as rs, tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "s.toml"
    >>> _ = p.write_text('n = 5000\\nmethod = "lhs"\\n[params]\\nratio_la = "0.2:2"\\n')
    >>> sorted(rs.load_spec(p))
    ['method', 'n', 'params']
    """
    p = Path(path)
    raw = read_toml(p, "spec")
    unknown = set(raw) - SPEC_KEYS
    if unknown:
        raise ArgumentError(f"spec {str(p)!r}: unknown key(s) {', '.join(sorted(unknown))}; known: {', '.join(sorted(SPEC_KEYS))}")
    for key, kinds, what in _SCALARS:
        if key in raw and (isinstance(raw[key], bool) or not isinstance(raw[key], kinds)):
            raise ArgumentError(f"spec {str(p)!r}: {key} must be {what} (got {raw[key]!r:.40})")
        if key in raw and isinstance(raw[key], str) and not raw[key].strip():
            raise ArgumentError(f"spec {str(p)!r}: {key} is empty")
    out = {k: v for k, v in raw.items() if k not in ("params", "objectives")}
    if "params" in raw:
        if not isinstance(raw["params"], dict):
            raise ArgumentError(f"spec {str(p)!r}: params must be a table")
        out["params"] = dict(_param(name, value) for name, value in raw["params"].items())
    if "objectives" in raw:
        objs = raw["objectives"]
        if not (isinstance(objs, list) and objs and all(isinstance(o, str) for o in objs)):
            raise ArgumentError(f"spec {str(p)!r}: objectives must be a non-empty list of 'COL:max|min' strings")
        out["objectives"] = [tuple(o.split(":", 1)) if ":" in o else (o, "min") for o in objs]
    return out


def _param(name: str, value: Any) -> tuple[str, Dimension]:
    if isinstance(value, list):
        text = ",".join(str(v) for v in value)
    elif isinstance(value, (str, int, float)) and not isinstance(value, bool):
        text = str(value)
    else:
        raise ArgumentError(f"params.{name}: expected 'LO:HI[:N]', a value or a list (got {value!r})")
    return parse_param(f"{name}={text}", DEFAULT_SPACE)
