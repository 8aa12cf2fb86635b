"""The problem a run answers, in one place: the vehicle, its cycles, the model and
its options, and the design space; the defaults of ``defaults.py`` applied once, the
arguments checked once, the core's context built once (lazily), the run metadata that
describes it written by one function.

Every entry point that evaluates designs (``grid``, ``sample``, ``optimize``,
``evaluate_design``, ``inspect``, the fatigue pass) builds its :class:`Problem` from its
keywords with :func:`problem`, or takes one (``problem=``)."""

from __future__ import annotations

import functools
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypedDict

from .. import _core, defaults
from .._core import ArgumentError
from ..io.columns import check_cycle_names
from .cycles import Cycle, resolve_cycles
from .sizing import check_space, space_limits, type_spaces
from ..space.dimensions import Dimension
from ..inputs import safety_factor as check_safety
from ..io.files import provenance
from .vehicles import baseline, resolve_vehicle, run_cycles, shortfall

__all__ = ["Problem", "problem", "problem_of", "ModelKeywords", "ProblemKeywords", "MODELS", "STRESS_MODELS", "POLICIES",
           "PROBLEM_KEYS"]

MODELS = ("thesis", "physical")
STRESS_MODELS = ("material", "static", "thesis")
POLICIES = ("lockup", "ideal")  # when the clutches engage (docs/model.md section 4)


class ModelKeywords(TypedDict, total=False):
    """The keywords of a run's problem besides its vehicle (a fleet's vehicles are its own),
    as :func:`problem` takes them; one left out or None takes its default there.

    cycle: a name, a path, a comma-separated list or a sequence (every design runs each);
    model: "thesis" or "physical"; policy: the clutch policy; stress_model: "material",
    "static" or "thesis"; safety_factor: the design factor on every stress limit; space:
    "thesis" or "sized"."""

    cycle: Cycle | str | Path | Sequence[Cycle | str | Path] | None
    model: str | None
    policy: str | None
    stress_model: str | None
    safety_factor: float | None
    space: str | None


class ProblemKeywords(ModelKeywords, total=False):
    """Every keyword of a run's problem (:func:`problem`): :class:`ModelKeywords` and the
    vehicle (a preset, ``testcar:...``, ``fastsim:...``, a TOML path or a dict)."""

    vehicle: str | Path | Mapping[str, Any] | None


# the keywords of problem(), written once: an entry point takes them as
# ``**keywords: Unpack[ProblemKeywords]`` and passes them on
PROBLEM_KEYS: tuple[str, ...] = tuple(ProblemKeywords.__annotations__)


class ReadOnly(dict):  # type: ignore[type-arg]
    """A problem's vehicle: a dict that refuses to change (a run's context and metadata are
    built from it once; a changed copy is another problem). Copied or pickled, a plain
    dict."""

    def _refuse(self, *_: Any, **__: Any) -> None:
        raise ArgumentError("problem.vehicle: read-only (build another problem: "
                            "rs.problem(vehicle={**p.vehicle, 'mass_kg': ...}))")

    __setitem__ = __delitem__ = __ior__ = update = pop = popitem = clear = setdefault = _refuse  # type: ignore[assignment]

    def __reduce__(self) -> tuple[Any, ...]:
        return dict, (_thawed(self),)

    def __copy__(self) -> dict[str, Any]:
        return dict(self)

    def __deepcopy__(self, memo: dict[int, Any]) -> dict[str, Any]:
        return _thawed(self)


def _frozen(x: Any) -> Any:
    """``x`` with every dict in it read-only and every list a tuple."""
    if isinstance(x, Mapping):
        return ReadOnly({k: _frozen(v) for k, v in x.items()})
    if isinstance(x, (list, tuple)):
        return tuple(_frozen(v) for v in x)
    return x


def _thawed(x: Any) -> Any:
    if isinstance(x, Mapping):
        return {k: _thawed(v) for k, v in x.items()}
    if isinstance(x, tuple):
        return [_thawed(v) for v in x]
    return x


@dataclass(frozen=True, eq=False)
class Problem:
    """What a run asks: the resolved vehicle, its cycles (and where they came from: "given",
    "the vehicle's duty cycles" or "default"), the model, policy, stress model and design
    factor, and the space ("thesis" or "sized")."""

    vehicle: dict[str, Any]
    cycles: tuple[Cycle, ...]
    cycles_from: str
    model: str
    policy: str
    stress_model: str
    safety_factor: float
    space: str

    @property
    def names(self) -> list[str]:
        """The cycles' names, in order."""
        return [c.name for c in self.cycles]

    def context_args(self, travel_m: float | None = None) -> dict[str, Any]:
        """The core context's arguments (plain values: they pickle to a Dask worker)."""
        return dict(vehicle=self.vehicle, cycles=[c.arrays() for c in self.cycles], model=self.model,
                    policy=self.policy, stress_model=self.stress_model, safety_factor=self.safety_factor,
                    travel_m=travel_m, limits=space_limits(self.space, self.vehicle))

    @functools.cached_property
    def context(self) -> _core.SweepContext:
        """The core's context of the problem, prepared once (the base vehicle's fuel on each
        cycle under the physical model) and checked there."""
        return _core.SweepContext(**self.context_args())

    def type_spaces(self) -> dict[str, dict[str, Dimension]]:
        """Each spring type's ranges in the problem's space (sized to its vehicle and
        cycles unless the thesis')."""
        return type_spaces(self.space, self.vehicle, self.cycles)

    def summary(self) -> dict[str, Any]:
        """What every run's summary opens with: its cycles and where they came from, the
        space, the cycles the vehicle cannot follow, the vehicle's name."""
        return {"cycles": self.names, "cycles_from": self.cycles_from, "space": self.space,
                "cannot_follow": self.cannot_follow, "vehicle": self.vehicle["name"]}

    def metadata(self) -> dict[str, Any]:
        """What a run's metadata says of its problem: each cycle exactly (to read the run
        again on the trace it ran), the vehicle, the model's options, the space."""
        names = self.names
        cold = [c.name for c in self.cycles if c.cold_start]
        return {
            "cycle": names[0],
            "cycles": names,
            "cycles_from": self.cycles_from,
            "cycle_records": [c.record() for c in self.cycles],
            **({"cold_start": cold} if cold else {}),
            "vehicle": self.vehicle,
            "model": {"model": self.model, "policy": self.policy, "stress_model": self.stress_model,
                      "safety_factor": self.safety_factor},
            "space": self.space,
        }

    @functools.cached_property
    def cannot_follow(self) -> dict[str, dict[str, float]]:
        """Each cycle the vehicle cannot follow throughout, with where
        (:func:`rbla_sweep.problem.vehicles.shortfall`); none under the thesis model, which has no
        engine."""
        if self.model != "physical":
            return {}
        found = {c.name: shortfall(self.vehicle, c) for c in self.cycles}
        return {n: s for n, s in found.items() if s is not None}

    def run_metadata(self, **run: Any) -> dict[str, Any]:
        """The metadata every run writes, built here once: the tool and its version, the
        problem (:meth:`metadata`) and, under the physical model, the base vehicle's own
        figures on each cycle (``baseline``), then what the run adds (``run``)."""
        base = dict(zip(self.names, (baseline(self.vehicle, c) for c in self.cycles))) if self.model == "physical" else None
        return {"tool": "rbla-sweep", **provenance(), **self.metadata(), "baseline": base, **run}


def _choice(name: str, x: Any, allowed: tuple[str, ...]) -> str:
    if x not in allowed:
        raise ArgumentError(f"{name}: must be one of {', '.join(allowed)} (got {x!r:.40})")
    return x


def problem(
    *,
    vehicle: str | Mapping[str, Any] = defaults.VEHICLE,
    cycle: Cycle | str | Sequence[Cycle | str] | None = None,
    model: str = defaults.MODEL,
    policy: str = defaults.POLICY,
    stress_model: str = defaults.STRESS_MODEL,
    safety_factor: float = 1.0,
    space: str | None = None,
) -> Problem:
    """The problem of a run from its keywords, the defaults applied (``defaults.py``: the
    measured Altima, the physical model; with no cycle the vehicle's duty cycles, else UDDS)
    and every argument checked.

    Parameters
    ----------
    vehicle
        A preset name (``rs.vehicles()``), ``testcar:ROW`` or ``testcar:MAKE MODEL`` (a car
        of the shipped EPA Test Car List), ``fastsim:FILE.yaml``, a vehicle TOML path, or a
        dict of a preset's keys.
    cycle
        A built-in cycle's name (``rs.cycles()``), a CSV path, a comma-separated list or a
        sequence of them (every design runs each); None: the vehicle's duty cycles, else
        UDDS.
    model
        "physical" (road load, the drivetrain's losses, an engine by speed and load: fuel)
        or "thesis" (the thesis' own metric).
    policy
        When the clutches engage (``rs.POLICIES``).
    stress_model
        "material" (each spring material's own limits), "static" or "thesis".
    safety_factor
        The design factor on every stress limit, at least 1.
    space
        "sized" (sized to the vehicle and its cycles; the physical model's default) or
        "thesis" (the thesis' ranges; the thesis model's).

    Returns
    -------
    Problem
        Read-only; its core context is built on first use.

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> p = rs.problem(vehicle="city-bus")
    >>> p.names, p.cycles_from, p.model
    (['manhattan', 'orange_county_bus'], "the vehicle's duty cycles", 'physical')
    """
    veh = _frozen(resolve_vehicle(vehicle))  # a run's problem cannot change under it
    given, cycles_from = run_cycles(veh, cycle)
    cycles = tuple(resolve_cycles(given))
    check_cycle_names([c.name for c in cycles])
    model = _choice("model", model, MODELS)
    return Problem(veh, cycles, cycles_from, model, _choice("policy", policy, POLICIES),
                   _choice("stress_model", stress_model, STRESS_MODELS), check_safety(safety_factor),
                   check_space(space, model))


def problem_of(given: Problem | None, keywords: Mapping[str, Any], others: Iterable[str] = ()) -> Problem:
    """The problem an entry point's keywords ask for: ``given`` (and then no problem keyword
    with it), else one built from the problem keywords in ``keywords`` (one given as None
    is not given). A key that is neither a problem keyword nor one of the entry point's
    ``others`` is refused by name."""
    allowed = set(PROBLEM_KEYS) | set(others)
    unknown = [k for k in keywords if k not in allowed]
    if unknown:
        raise ArgumentError(f"{unknown[0]}: not a keyword here; the problem's are {', '.join(PROBLEM_KEYS)}"
                            + (f", the run's {', '.join(sorted(others))}" if others else ""))
    own = {k: v for k, v in keywords.items() if k in PROBLEM_KEYS and v is not None}
    if given is None:
        return problem(**own)
    if not isinstance(given, Problem):
        raise ArgumentError(f"problem: a rs.problem(...) (got {given!r:.60})")
    if own:
        raise ArgumentError(f"problem: given, so {', '.join(own)} cannot be given too (they are the problem's)")
    return given
