"""The core driven by other tools' optimisers: a pymoo ``Problem`` over one spring type's
space (vectorised: a population a call, at the core's speed) and an Optuna objective (a
trial a design). Both take the problem's keywords as :func:`rbla_sweep.problem`, the
objectives as :func:`rbla_sweep.optimize`, and ``params`` to narrow the space; both refuse
what the package's own search refuses, before anything runs.

pymoo is a dependency (the package's own search uses it); Optuna is optional:
``pip install 'rbla-sweep[optuna]'``."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import polars as pl

from .. import _core
from .._core import ArgumentError
from ..io.columns import empty
from ..design.evaluation import evaluate
from .optimize import plan
from ..problem.problem import Problem, ProblemKeywords, problem_of
from ..space.dimensions import SPRING_TYPES, Dimension
from .subspace import Evaluate, Subspace
from ..sweep.run import resolve_objectives

if TYPE_CHECKING:
    from typing_extensions import Unpack

__all__ = ["pymoo_problem", "optuna_objective"]


def _one_type(spring_type: str, params: dict[str, Dimension] | None, p: Problem) -> Subspace:
    """The sub-space of ``spring_type`` (its materials one categorical variable) in
    problem ``p``'s space narrowed by ``params``, checked as a search checks it."""
    if spring_type not in SPRING_TYPES:
        raise ArgumentError(f"spring_type: one of {', '.join(SPRING_TYPES)} (got {spring_type!r:.40})")
    _, subs = plan(p, {**(params or {}), "spring_type": Dimension(values=(spring_type,))})
    return subs[0]


def pymoo_problem(spring_type: str = "elastomer", *, objectives: Sequence[tuple[str, str]] | None = None,
                  params: dict[str, Dimension] | None = None, problem: Problem | None = None, **keywords: Unpack[ProblemKeywords]) -> Any:
    """A pymoo ``Problem`` over ``spring_type``'s space as the unit cube (``xl`` 0, ``xu``
    1; materials and counts snap to their levels): ``F`` the objectives to minimise (a
    ``max`` objective negated), ``G`` every check's margin (≤ 0 passes). Its ``table(X)``
    gives the designs of points ``X`` as :func:`rbla_sweep.evaluate` rows.

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> from pymoo.algorithms.soo.nonconvex.ga import GA
    >>> from pymoo.optimize import minimize
    >>> prob = rs.search.adapters.pymoo_problem("elastomer", objectives=[("fuel_saved_pct", "max")])
    >>> res = minimize(prob, GA(pop_size=40), ("n_gen", 5), seed=1)
    >>> bool(prob.table(np.atleast_2d(res.X))["fuel_saved_pct"][0] == -res.F[0])
    True
    """
    from pymoo.core.problem import Problem as PymooProblem

    p = problem_of(problem, keywords)
    objs = resolve_objectives(objectives, empty(p.names, p.model), p.model)
    sub = _one_type(spring_type, params, p)
    batch = Evaluate(p.context, objs)

    class RblaProblem(PymooProblem):  # type: ignore[misc]
        """rbla-sweep's problem for pymoo (see :func:`rbla_sweep.search.adapters.pymoo_problem`)."""

        def __init__(self) -> None:
            super().__init__(n_var=len(sub.free), n_obj=len(objs), n_ieq_constr=len(_core.CHECKS), xl=0.0, xu=1.0)
            self.subspace, self.objectives, self.problem = sub, objs, p

        def _evaluate(self, x: np.ndarray, out: dict[str, Any], *args: Any, **kwargs: Any) -> None:
            ((f, g, _),) = batch([(sub, sub.decode(np.atleast_2d(x)))])
            out["F"], out["G"] = f, g

        def table(self, x: np.ndarray) -> pl.DataFrame:
            """The designs of unit-cube points ``x`` as :func:`rbla_sweep.evaluate` rows."""
            rows = sub.decode(np.atleast_2d(np.asarray(x, dtype=np.float64)))
            return evaluate(_designs(sub, rows), problem=p)

    return RblaProblem()


def _designs(sub: Subspace, rows: np.ndarray) -> pl.DataFrame:
    """The core's rows of sub-space ``sub`` as a table of designs (names for codes)."""
    from ..space.dimensions import NAMED

    cols: dict[str, Any] = {"spring_type": [sub.spring_type] * len(rows)}
    for i, name in enumerate(sub.names):
        cols[name] = [NAMED[name][int(c)] for c in rows[:, i]] if name in NAMED else rows[:, i]
    return pl.DataFrame(cols)


def _choices(sub: Subspace, i: int, levels: np.ndarray) -> list[Any]:
    """A levelled parameter's levels as a trial suggests them: names, or numbers."""
    from ..space.dimensions import NAMED

    name = sub.names[i]
    return [NAMED[name][int(c)] for c in levels] if name in NAMED else [float(x) for x in levels]


def optuna_objective(spring_type: str = "elastomer", *, objective: str | tuple[str, str] | None = None,
                     params: dict[str, Dimension] | None = None, problem: Problem | None = None,
                     **keywords: Unpack[ProblemKeywords]) -> Callable[[Any], float]:
    """An Optuna objective over ``spring_type``'s space: each trial suggests every free
    parameter (floats on their ranges, log where the space is, counts as integers, names
    as categories) and returns the design's ``objective`` (a column to maximise, or a
    (column, "min" | "max") pair; default the model's own figure of merit: study it with
    ``direction="maximize"``, a "min" one with "minimize"). A design failing a check returns
    the value still; each check's margin is the trial's constraint of that name
    (``trial.set_constraint``: ≤ 0 passes), which Optuna's samplers keep to.

    Examples
    --------
    >>> import optuna, rbla_sweep as rs
    >>> optuna.logging.set_verbosity(optuna.logging.WARNING)
    >>> objective = rs.search.adapters.optuna_objective("elastomer")
    >>> study = optuna.create_study(direction="maximize", sampler=optuna.samplers.TPESampler(seed=1))
    >>> study.optimize(objective, n_trials=30)
    >>> len(study.trials), sorted(study.trials[0].constraints) == sorted(rs.CHECKS)
    (30, True)
    """
    try:
        import optuna  # noqa: F401
    except ImportError:
        raise ArgumentError("optuna_objective: needs Optuna: pip install 'rbla-sweep[optuna]'") from None
    p = problem_of(problem, keywords)
    given = [(objective, "max")] if isinstance(objective, str) else [tuple(objective)] if objective is not None else None
    objs = resolve_objectives(given, empty(p.names, p.model), p.model)[:1]
    sub = _one_type(spring_type, params, p)
    batch = Evaluate(p.context, objs)
    names = [sub.names[i] for i, _ in sub.free]

    def suggest(trial: Any) -> np.ndarray:
        """The trial's design as a unit-cube point of ``sub`` (its values encoded as a
        search's start is)."""
        values: dict[str, list[Any]] = {}
        for j, ((i, d), levels) in enumerate(zip(sub.free, sub.levels)):
            if levels is not None:  # names and listed levels: a category
                values[names[j]] = [trial.suggest_categorical(names[j], _choices(sub, i, levels))]
            elif d.integer:
                values[names[j]] = [trial.suggest_int(names[j], int(d.lo), int(d.hi), log=d.log)]
            else:
                values[names[j]] = [trial.suggest_float(names[j], d.lo, d.hi, log=d.log)]
        return sub.encode(pl.DataFrame(values))[0]

    sense = objs[0][1]

    def run(trial: Any) -> float:
        ((f, g, _),) = batch([(sub, sub.decode(suggest(trial)[None, :]))])
        for check, margin in zip(_core.CHECKS, g[0]):
            trial.set_constraint(check, float(margin))
        return float(-f[0, 0] if sense == "max" else f[0, 0])  # the column's own value

    return run
