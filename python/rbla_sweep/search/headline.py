"""The first objective's own search: the headline answer a run reports (the most fuel
saved), searched for on its own after the multi-objective generations, which spread their
population along the front and leave its end the least converged part of it.

Each sub-space (a spring type) gets :data:`ISLANDS` independent islands of a one-objective
genetic search (NSGA-II on the first objective alone: a (μ + λ) search under Deb's
constraint rules), started from the best designs the generations found there, dealt
between the islands in turn. The budget follows progress, not the start front, by successive
halving (Karnin, Koren and Somekh, "Almost optimal exploration in multi-armed bandits",
ICML 2013): rounds of :data:`ROUND_GENERATIONS` generations, after each of which the
sub-spaces whose best is in the worse half stop and the others share what is left. The
last sub-space's islands run until the budget ends or no island has improved its best by
more than :data:`TOLERANCE` (relative) for :data:`WINDOW` generations.

The islands' bests are the convergence a summary reports: their spread, and the
evaluations since each last improved. Independent searches of the same sub-space that end
apart have not found the optimum; ones that agree are evidence (not proof) that it has."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import faults
from ..inputs import count_text
from .nsga2 import NSGA2
from .running_front import RunningFront
from .subspace import Evaluate, Subspace

__all__ = ["Elites", "Headline", "headline", "population", "finalists", "convergence", "ISLANDS", "CONVERGED_PCT"]

ISLANDS = 2  # independent searches per sub-space
ROUND_GENERATIONS = 10  # a halving round's generations
WINDOW = 20  # generations without an improvement that end the last round
TOLERANCE = 1e-4  # an improvement counts when it moves the best by more than this share
CONVERGED_PCT = 1.0  # the islands' bests within this many percent: converged
FINAL_GENERATIONS = 100  # the last round's generations the population is sized for
MIN_POPULATION, MAX_POPULATION = 16, 1000


class Elites:
    """Per sub-space, the feasible designs of the smallest first objective seen (at most
    ``size`` each): the islands' starts."""

    def __init__(self, n_subspaces: int, size: int) -> None:
        self.size = size
        self.f: list[np.ndarray] = [np.zeros(0) for _ in range(n_subspaces)]
        self.u: list[np.ndarray | None] = [None] * n_subspaces

    def add(self, i: int, f0: np.ndarray, u: np.ndarray) -> None:
        old = self.u[i]
        f = np.concatenate([self.f[i], f0])
        us = u if old is None else np.vstack([old, u])
        keep = np.argsort(f, kind="stable")[: self.size]
        self.f[i], self.u[i] = f[keep], us[keep]

    def starts(self, i: int, island: int) -> np.ndarray:
        """Island ``island``'s share of sub-space ``i``'s elites (every ISLANDS-th, best first)."""
        u = self.u[i]
        return np.zeros((0, 0)) if u is None else u[island::ISLANDS]


@dataclass
class _Island:
    sub: int
    algo: NSGA2
    best: float = math.inf  # the smallest feasible first objective (minimised)
    best_u: np.ndarray | None = None
    evaluations: int = 0
    improved_at: int = 0  # its evaluations when its best last moved
    stale: int = 0  # generations since its best last moved by more than TOLERANCE

    def told(self, f0: np.ndarray, ok: np.ndarray, u: np.ndarray) -> None:
        self.evaluations += len(f0)
        if not ok.any():
            self.stale += 1
            return
        j = np.flatnonzero(ok)[int(np.argmin(f0[ok]))]
        if f0[j] < self.best:
            moved = not math.isfinite(self.best) or self.best - f0[j] > TOLERANCE * abs(self.best)
            self.best, self.best_u, self.improved_at = float(f0[j]), u[j].copy(), self.evaluations
            self.stale = 0 if moved else self.stale + 1
        else:
            self.stale += 1


@dataclass
class Headline:
    """What the headline search found: each island's best (its sub-space, minimised first
    objective, unit-cube point), the rounds (which sub-spaces ran, which went on), the
    evaluations it spent and the generations it ran."""

    islands: list[_Island]
    rounds: list[dict[str, Any]] = field(default_factory=list)
    evaluations: int = 0
    generations: int = 0
    history: list[dict[str, Any]] = field(default_factory=list)


def population(budget: int, n_subspaces: int) -> int:
    """Each island's population: the halving rounds and a last round of about
    FINAL_GENERATIONS generations within ``budget``."""
    rounds = _schedule(n_subspaces)
    gens = ROUND_GENERATIONS * sum(rounds[:-1]) + FINAL_GENERATIONS
    return int(np.clip(budget // (ISLANDS * gens), MIN_POPULATION, MAX_POPULATION))


def _schedule(n: int) -> list[int]:
    """The sub-spaces each round runs: all, then half (rounded up) until one."""
    out = [n]
    while out[-1] > 1:
        out.append(math.ceil(out[-1] / 2))
    return out


def headline(subs: list[Subspace], evaluate: Evaluate, running: RunningFront, elites: Elites, budget: int,
             seed: int, generation: int, done: int, total: int,
             progress: Callable[[int, int], None] | None) -> Headline:
    """The first objective's search over ``subs`` within ``budget`` evaluations, its
    feasible designs added to the ``running`` front as generations after ``generation``
    (``done`` evaluations spent before it, of ``total``)."""
    pop = population(budget, len(subs))
    islands = [_Island(i, NSGA2(len(s.free), pop, _start(s, elites.starts(i, k), pop, seed, i, k),
                               seed + 104_729 * (i + 1) + k))
               for i, s in enumerate(subs) for k in range(ISLANDS)]
    out = Headline(islands)
    alive = list(range(len(subs)))
    schedule = _schedule(len(subs))
    for r, count in enumerate(schedule):
        last = r == len(schedule) - 1
        running_now = [isl for isl in islands if isl.sub in alive]
        gens = 0
        while True:
            cost = sum(isl.algo.pop_size for isl in running_now)
            if out.evaluations + cost > budget or (not last and gens == ROUND_GENERATIONS):
                break
            if last and gens and all(isl.stale >= WINDOW for isl in running_now):
                break
            _generation(subs, running_now, evaluate, running, generation + out.generations + 1)
            out.evaluations += cost
            out.generations += 1
            gens += 1
            n_feasible, evaluate.feasible = evaluate.feasible, 0
            out.history.append({"generation": generation + out.generations, "evaluations": done + out.evaluations,
                                "feasible_share": n_feasible / cost})
            faults.point("generation")
            if progress is not None:
                progress(done + out.evaluations, total)
        ranked = sorted(alive, key=lambda i: _best_of(islands, i))
        out.rounds.append({"subspaces": {subs[i].spring_type: _best_of(islands, i) for i in ranked}, "generations": gens})
        if last or out.evaluations + sum(isl.algo.pop_size for isl in running_now) > budget:
            break
        alive = ranked[: schedule[r + 1]]
    return out


def _start(sub: Subspace, starts: np.ndarray, pop: int, seed: int, i: int, k: int) -> np.ndarray:
    """An island's first population: its elites, filled with uniform random points."""
    rng = np.random.default_rng([seed, i, k])
    starts = starts[:pop] if len(starts) else np.zeros((0, len(sub.free)))
    return np.vstack([starts, rng.random((pop - len(starts), len(sub.free)))])


def _generation(subs: list[Subspace], islands: list[_Island], evaluate: Evaluate, running: RunningFront,
                gen: int) -> None:
    """One generation of every island: evaluated in one batch, told, the feasible designs
    added to the running front."""
    asked = [isl.algo.ask() for isl in islands]
    rows = [subs[isl.sub].decode(u) for isl, u in zip(islands, asked)]
    results = evaluate([(subs[isl.sub], r) for isl, r in zip(islands, rows)])
    parts = []
    for isl, u, r, (f, g, ok) in zip(islands, asked, rows, results):
        isl.algo.tell(u, f[:, :1], g)
        isl.told(f[:, 0], ok, u)
        if ok.any():
            parts.append((isl.sub, f[ok], r[ok]))
    running.add(gen, parts)


def _best_of(islands: list[_Island], i: int) -> float:
    return min((isl.best for isl in islands if isl.sub == i), default=math.inf)


def finalists(h: Headline, subs: list[Subspace]) -> list[_Island]:
    """The islands whose bests a polish refines: those of the sub-space the search ended in
    (the convergence is judged on them). A polish costs a design about fifteen of a
    generation's (a small batch an iterate), so it polishes only what the answer is."""
    winner = next(iter(h.rounds[-1]["subspaces"]), None) if h.rounds else None
    return [isl for isl in h.islands if subs[isl.sub].spring_type == winner and isl.best_u is not None]


def convergence(h: Headline, subs: list[Subspace], sense: str, objective: str, evals: int,
                polished: dict[int, float | None]) -> dict[str, Any]:
    """The headline search's convergence as a summary reports it: each island of the
    sub-space it ended in (its best in the objective's own sign, that best ``polished``
    (by the island's index in ``h.islands``), its evaluations and those since its best last
    moved), the spread of their polished bests in percent of their median, whether that is
    within :data:`CONVERGED_PCT`, and if not the command that would go further. A polish
    may step a whole number (the reeving) where the islands did not: their polished ends
    are the restarts' answers."""
    def value(f: float) -> float | None:
        return None if not math.isfinite(f) else (-f if sense == "max" else f)

    winner = next(iter(h.rounds[-1]["subspaces"]), None) if h.rounds else None
    mine = [(k, isl) for k, isl in enumerate(h.islands) if subs[isl.sub].spring_type == winner]
    ends = [polished.get(k, value(isl.best)) for k, isl in mine]
    found = [b for b in ends if b is not None]
    spread = (100 * (max(found) - min(found)) / abs(float(np.median(found)))
              if len(found) == len(ends) and len(found) > 1 and np.median(found) != 0 else None)
    converged = spread is not None and spread <= CONVERGED_PCT
    message = None
    if not converged:
        why = (f"its {len(mine)} independent searches of {winner}, each polished, end {spread:.2g} % apart"
               if spread is not None else f"not every independent search of {winner} found a feasible design")
        message = (f"the best {objective} is not converged: {why} (more than {CONVERGED_PCT:g} %); "
                   f"run with --evals {count_text(2 * evals)} to search further")
    return {
        "objective": objective,
        "subspace": winner,
        "islands": [{"subspace": subs[isl.sub].label, "best": value(isl.best), "polished": end,
                     "evaluations": isl.evaluations, "since_improvement": isl.evaluations - isl.improved_at}
                    for (_, isl), end in zip(mine, ends)],
        "spread_pct": spread,
        "converged": converged,
        "tolerance_pct": CONVERGED_PCT,
        "rounds": [{"subspaces": {k: value(v) for k, v in rd["subspaces"].items()}, "generations": rd["generations"]}
                   for rd in h.rounds],
        "evaluations": h.evaluations,
        "message": message,
    }

