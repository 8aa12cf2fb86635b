"""NSGA-II (Deb, Pratap, Agarwal and Meyarivan, IEEE TEVC 6(2), 2002) on whole arrays: the
population is a matrix, not a list of objects, and a generation's survival (fronts,
crowding distance, Deb's constraint rules) and variation (binary tournament, pymoo's
simulated binary crossover and polynomial mutation with pymoo's NSGA-II defaults) run in
the Rust core (``rbla_core::nsga2``), so that a generation of thousands of designs costs
less than their evaluation."""

from __future__ import annotations

import numpy as np

from .. import _core

__all__ = ["NSGA2", "violation"]


def violation(g: np.ndarray) -> np.ndarray:
    """Total constraint violation of each row of G (G ≤ 0 passes)."""
    return np.maximum(g, 0.0).sum(axis=1)


class NSGA2:
    """One NSGA-II population over the unit cube [0, 1]^d, by ask (the designs to evaluate)
    and tell (their minimised objectives F and constraints G)."""

    def __init__(self, n_var: int, pop_size: int, initial: np.ndarray, seed: int) -> None:
        self.n_var, self.pop_size = n_var, pop_size
        self.rng = np.random.default_rng(seed)  # one seed for the core per generation
        self.first: np.ndarray | None = initial
        # the population (unit-cube points, minimised objectives, violations) and its fronts
        # and crowding distances; None until the first tell
        self.x = np.zeros((0, n_var))
        self.f: np.ndarray | None = None
        self.cv: np.ndarray | None = None
        self.rank: np.ndarray | None = None
        self.crowd: np.ndarray | None = None

    def ask(self) -> np.ndarray:
        if self.first is not None:
            return self.first
        assert self.rank is not None and self.crowd is not None, "tell before the second ask"
        seed = int(self.rng.integers(2**63))
        return _core.nsga2_offspring(self.x, self.rank, self.crowd, self.pop_size, seed)

    def tell(self, x: np.ndarray, f: np.ndarray, g: np.ndarray) -> None:
        """Survival of the best ``pop_size`` of the population and the offspring told."""
        self.first = None
        cv = violation(g)
        if self.f is not None and self.cv is not None:
            x, f, cv = np.vstack([self.x, x]), np.vstack([self.f, f]), np.concatenate([self.cv, cv])
        keep, self.rank, self.crowd = _core.nsga2_survive(np.ascontiguousarray(f, dtype=np.float64), cv, self.pop_size)
        self.x, self.f, self.cv = x[keep], f[keep], cv[keep]
