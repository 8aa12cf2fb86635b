"""The local polish of a one-objective search, what the thesis' ``fmincon`` did: SLSQP
(scipy.optimize, Kraft 1988) on a design's continuous parameters, its discrete ones fixed,
the core's check margins as the constraints. The objective, the margins and their forward
differences come from one batch of d + 1 designs in the core per iterate; the report says
which checks are active at the optimum (margin ≈ 0) and which bounds bind."""

from __future__ import annotations

from collections.abc import Callable
import threading
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import _core

__all__ = ["Polished", "polish", "ACTIVE"]

ACTIVE = 1e-3  # a check is active where its margin is within this of 0
# one polish at a time holds BLAS to one thread: the limit is the process's, and a search
# beside it (a fleet runs several) must not lift it mid-polish
_ONE_BLAS_THREAD = threading.Lock()
_STEP = 1e-6  # forward-difference step in the unit cube


@dataclass
class Polished:
    """Where the polish ended: the design (unit cube and the core's row), its minimised
    objective, whether it is feasible, the active checks and the binding bounds."""

    u: np.ndarray
    row: np.ndarray
    f: float
    feasible: bool
    active: list[str]
    binding: list[str]
    evaluations: int


class _Spent(Exception):
    """The polish's evaluation budget is used up."""


def polish(sub: Any, u0: np.ndarray, evaluate: Callable[[list[tuple[Any, np.ndarray]]], Any],
           budget: int, max_iter: int = 60) -> Polished:
    """Polishes one design of sub-space ``sub`` (an ``optimize._Sub``) from unit-cube point
    ``u0`` with at most ``budget`` evaluations; ``evaluate`` is the search's batch
    evaluation (minimised objectives, G, ok)."""
    from scipy.optimize import minimize
    from threadpoolctl import threadpool_limits

    # the continuous dimensions only: integers and level lists stay where the search left them
    free = sub.continuous()
    cache: dict[bytes, tuple[float, np.ndarray, np.ndarray, np.ndarray, bool]] = {}
    count = [0]

    def point(x: np.ndarray) -> np.ndarray:
        u = u0.copy()
        u[free] = np.clip(x, 0.0, 1.0)
        return u

    def at(x: np.ndarray) -> tuple[float, np.ndarray, np.ndarray, np.ndarray, bool]:
        key = np.asarray(x, dtype=np.float64).tobytes()
        if key not in cache:
            if count[0] + len(free) + 1 > budget:
                raise _Spent
            u = point(x)
            # forward differences, backward at the upper bound
            steps = np.where(u[free] + _STEP <= 1.0, _STEP, -_STEP)
            us = np.tile(u, (len(free) + 1, 1))
            us[np.arange(1, len(free) + 1), free] += steps
            ((f, g, ok),) = evaluate([(sub, sub.decode(us))])
            count[0] += len(us)
            f = f[:, 0]
            cache[key] = (f[0], (f[1:] - f[0]) / steps, g[0], (g[1:] - g[0]) / steps[:, None], bool(ok[0]))
        return cache[key]

    x0 = u0[free]
    try:
        at(x0)
    except _Spent:
        return Polished(u=u0, row=sub.decode(u0[None, :])[0], f=np.inf, feasible=False, active=[], binding=[],
                        evaluations=0)
    try:
        # SLSQP's linear algebra on one BLAS thread: its iterates, rounded the same way
        # whatever the machine or a Dask worker's thread settings, end where they end
        with _ONE_BLAS_THREAD, threadpool_limits(limits=1, user_api="blas"):
            minimize(lambda x: at(x)[0], x0, jac=lambda x: at(x)[1], method="SLSQP", bounds=[(0.0, 1.0)] * len(free),
                     constraints=[{"type": "ineq", "fun": lambda x: -at(x)[2], "jac": lambda x: -at(x)[3].T}],
                     options={"maxiter": max_iter, "ftol": 1e-9})
    except _Spent:
        pass
    # the best feasible iterate seen (SLSQP may end on an infeasible one), else the start
    best_key, best = None, None
    for key, (f, _, _, _, ok) in cache.items():
        if ok and (best is None or f < best):
            best_key, best = key, f
    x = np.frombuffer(best_key, dtype=np.float64) if best_key is not None else x0
    f, _, g, _, ok = at(x)
    u = point(x)
    active = [name for name, m in zip(_core.CHECKS, g) if abs(m) <= ACTIVE]
    binding = []
    for j, (i, d) in enumerate(sub.free):
        if j in free and (u[j] <= 1e-6 or u[j] >= 1 - 1e-6):
            side = "lower" if u[j] <= 1e-6 else "upper"
            binding.append(f"{sub.names[i]} at its {side} bound {d.lo if side == 'lower' else d.hi:g}")
    return Polished(u=u, row=sub.decode(u[None, :])[0], f=float(f), feasible=ok, active=active, binding=binding,
                    evaluations=count[0])
