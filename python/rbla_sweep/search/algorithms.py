"""The search algorithms behind one ask/tell interface (``ask() -> X``, ``tell(X, F, G)``, X
in the unit cube, F minimised, G ≤ 0 feasible): NSGA-II on arrays (``nsga2.py``, its
generation in the Rust core), and
pymoo's NSGA2 and NSGA3 through their own ask/tell."""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _core
from .nsga2 import NSGA2
from .subspace import Subspace

__all__ = ["ALGORITHMS", "algorithm"]

ALGORITHMS = {
    "nsga2": "NSGA-II on arrays, each generation's survival and variation in the Rust core (pymoo's SBX and PM)",
    "pymoo-nsga2": "pymoo's NSGA2 through ask/tell",
    # not reproducible from the seed: pymoo 0.6.2's NSGA3 tournament breaks ties in violation
    # with a generator it does not seed (pymoo.operators.selection.tournament.compare)
    "pymoo-nsga3": "pymoo's NSGA3 through ask/tell (Riesz s-energy reference directions)",
}


def algorithm(name: str, sub: Subspace, pop: int, start: np.ndarray, n_obj: int, seed: int) -> Any:
    """A search of one sub-space: its start designs (a subset if more than the population,
    else filled with uniform random points) and the algorithm's state."""
    rng = np.random.default_rng(seed)
    if len(start) > pop:
        start = start[np.linspace(0, len(start) - 1, pop).astype(int)]
    init = np.vstack([start, rng.random((pop - len(start), len(sub.free)))])
    if name == "nsga2":
        return NSGA2(len(sub.free), pop, init, seed)
    return Pymoo(name, len(sub.free), n_obj, pop, init, seed)


class Pymoo:
    """A pymoo algorithm behind the same ask/tell as :class:`NSGA2`."""

    def __init__(self, name: str, n_var: int, n_obj: int, pop: int, init: np.ndarray, seed: int) -> None:
        from pymoo.core.problem import Problem
        from pymoo.termination.max_gen import MaximumGenerationTermination

        problem = Problem(n_var=n_var, n_obj=n_obj, n_ieq_constr=len(_core.CHECKS), xl=0.0, xu=1.0)
        if name == "pymoo-nsga2":
            from pymoo.algorithms.moo.nsga2 import NSGA2 as Algorithm

            self.algorithm = Algorithm(pop_size=pop, sampling=init, eliminate_duplicates=True)
        else:
            from pymoo.algorithms.moo.nsga3 import NSGA3
            from pymoo.util.ref_dirs import get_reference_directions

            dirs = get_reference_directions("energy", n_obj, max(pop, n_obj + 1), seed=1)
            self.algorithm = NSGA3(ref_dirs=dirs, pop_size=pop, sampling=init, eliminate_duplicates=True)
        self.algorithm.setup(problem, termination=MaximumGenerationTermination(10**9), seed=seed, verbose=False)
        self.pop: Any = None
    def ask(self) -> np.ndarray:
        self.pop = self.algorithm.ask()
        return np.asarray(self.pop.get("X"))

    def tell(self, x: np.ndarray, f: np.ndarray, g: np.ndarray) -> None:
        from pymoo.core.evaluator import Evaluator
        from pymoo.problems.static import StaticProblem

        Evaluator().eval(StaticProblem(self.algorithm.problem, F=f, G=g), self.pop)
        self.algorithm.tell(infills=self.pop)
