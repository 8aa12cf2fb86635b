"""NSGA-II (Deb, Pratap, Agarwal and Meyarivan, IEEE TEVC 6(2), 2002) on whole arrays: the
population is a matrix, not a list of objects, so a generation of thousands of designs
costs milliseconds of Python. The variation operators are pymoo's own functions (simulated
binary crossover ``cross_sbx``, polynomial mutation ``mut_pm``) with pymoo's NSGA-II
defaults; moocore ranks the fronts; the crowding distance of every front is computed at once, in
Rust (``rbla_core::pareto``).

Constraints follow Deb's rules, as pymoo's NSGA-II does: a feasible design beats an
infeasible one, two infeasible ones compare by their total violation CV = Σ max(0, G), two
feasible ones by front rank, then by crowding distance."""

from __future__ import annotations

import numpy as np

from . import _core

__all__ = ["NSGA2", "violation"]

# pymoo's NSGA-II defaults: SBX with eta 15, crossover probability 0.9 per mating and 0.5 per
# variable, exchange 0.5; PM with eta 20, applied to 90% of the offspring, min(0.5, 1/n) per variable
_SBX_ETA, _SBX_PROB, _SBX_PROB_VAR, _SBX_PROB_BIN = 15.0, 0.9, 0.5, 0.5
_PM_ETA, _PM_PROB = 20.0, 0.9


def violation(g: np.ndarray) -> np.ndarray:
    """Total constraint violation of each row of G (G ≤ 0 passes)."""
    return np.maximum(g, 0.0).sum(axis=1)


def _rank_and_crowding(f: np.ndarray, cv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Front rank (feasible designs by non-domination, after them the infeasible ones by
    violation) and crowding distance within each feasible front (0 for infeasible ones)."""
    import moocore

    n = len(f)
    rank = np.empty(n, dtype=np.int64)
    crowd = np.zeros(n)
    ok = cv <= 0
    if ok.any():
        rank[ok] = moocore.pareto_rank(f[ok])
        crowd[ok] = _core.crowding(np.ascontiguousarray(f[ok], dtype=np.float64), rank[ok].astype(np.int64))
    top = rank[ok].max() + 1 if ok.any() else 0
    bad = np.flatnonzero(~ok)
    # infeasible: each its own front, in order of violation
    rank[bad[np.argsort(cv[bad], kind="stable")]] = top + np.arange(len(bad))
    return rank, crowd


class NSGA2:
    """One NSGA-II population over the unit cube [0, 1]^d, by ask (the designs to evaluate)
    and tell (their minimised objectives F and constraints G)."""

    def __init__(self, n_var: int, pop_size: int, initial: np.ndarray, seed: int) -> None:
        self.n_var, self.pop_size = n_var, pop_size
        self.rng = np.random.default_rng(seed)
        self.first = initial
        self.x = np.zeros((0, n_var))
        self.f = self.g = None
        self.rank = self.crowd = self.cv = None

    def ask(self) -> np.ndarray:
        if self.first is not None:
            return self.first
        return self._offspring(self.pop_size)

    def tell(self, x: np.ndarray, f: np.ndarray, g: np.ndarray) -> None:
        """Survival of the best ``pop_size`` of the population and the offspring told."""
        self.first = None
        if self.f is not None:
            x, f, g = np.vstack([self.x, x]), np.vstack([self.f, f]), np.vstack([self.g, g])
        cv = violation(g)
        rank, crowd = _rank_and_crowding(f, cv)
        keep = np.lexsort((-crowd, rank))[: self.pop_size]
        self.x, self.f, self.g, self.cv = x[keep], f[keep], g[keep], cv[keep]
        self.rank, self.crowd = rank[keep], crowd[keep]

    def _tournament(self, n: int) -> np.ndarray:
        """n parents, each the winner of a binary tournament (Deb's constrained comparison)."""
        a, b = self.rng.integers(0, len(self.x), size=(2, n))
        better_a = np.where(
            self.rank[a] != self.rank[b], self.rank[a] < self.rank[b],
            np.where(self.crowd[a] != self.crowd[b], self.crowd[a] > self.crowd[b], self.rng.random(n) < 0.5))
        return np.where(better_a, a, b)

    def _offspring(self, n: int) -> np.ndarray:
        from pymoo.operators.crossover.sbx import cross_sbx
        from pymoo.operators.mutation.pm import mut_pm

        matings = (n + 1) // 2
        parents = self._tournament(2 * matings).reshape(2, matings)
        pairs = self.x[parents]  # (2, matings, n_var)
        lo, hi = np.zeros(self.n_var), np.ones(self.n_var)
        prob_bin = np.full((matings, 1), _SBX_PROB_BIN)
        prob_bin[self.rng.random((matings, 1)) > 0.5] = 0.0  # pymoo's exchange probability
        children = cross_sbx(pairs.astype(float), lo, hi, np.full((matings, 1), _SBX_ETA),
                             np.full((matings, 1), _SBX_PROB_VAR), prob_bin, random_state=self.rng)
        crossed = self.rng.random(matings) < _SBX_PROB
        children[:, ~crossed] = pairs[:, ~crossed]
        q = children.reshape(2 * matings, self.n_var)[:n]
        mutate = self.rng.random(n) < _PM_PROB
        if mutate.any():
            prob_var = np.full(int(mutate.sum()), min(0.5, 1.0 / self.n_var))
            q[mutate] = mut_pm(q[mutate], lo, hi, np.full(int(mutate.sum()), _PM_ETA), prob_var,
                               at_least_once=False, random_state=self.rng)
        return np.clip(q, 0.0, 1.0)
