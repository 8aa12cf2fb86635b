"""The optimiser against space-filling samples, in one process:

1. the thesis problem (thesis sedan, UDDS, thesis model, one extension spring, lockup,
   --stress-model thesis, maximise mpg_gain_pct): the best of `optimize` at 1e6 evaluations
   against the best of a 1e7-design Sobol sample;
2. the default three-objective problem (the physical model on the default car:
   fuel_saved_pct max, rbla_mass_kg min, spring_length_m min): the hypervolume of the
   refined front at 1e6 evaluations against a 1e7-design Sobol sample's front (objectives
   normalised over the union of the fronts compared, reference point 1.1 in each);
3. the same on the thesis metric's three-objective problem (thesis sedan, thesis model:
   mpg_gain_pct max, rbla_mass_kg min, spring_length_m min; the default until 2026-12-15);
and in each, the search's evaluations/s against the sample's designs/s on the same
problem: the whole run's (start sample, generations, polish, refined front) and the search
loop's (the generations alone; the phases' seconds are printed). Each for the default
algorithm and the alternatives (pymoo's own algorithms are ~100x slower per evaluation,
so they get --alt-evals, a tenth of the budget by default). Each problem first runs a small
sample and a small search of each algorithm untimed, so that no timing holds a first
import (scipy.optimize, for the polish, alone takes 0.4 s).

    python benches/optimize_vs_sobol.py [--evals 1e6] [--alt-evals 1e5] [--sobol 1e7]
                                        [--alternatives pymoo-nsga2,pymoo-nsga3] [--only 1|2|3]
"""

from __future__ import annotations

import argparse
import time

import moocore
import numpy as np

import rbla_sweep as rs

THESIS = dict(params={"spring_type": rs.Dimension(values=("extension",)), "n_springs": rs.Dimension(values=(1,))},
              stress_model="thesis", objectives=[("mpg_gain_pct", "max")], model="thesis", vehicle="thesis-sedan")


def minimised(df, objs):
    return np.column_stack([(-1 if s == "max" else 1) * df[c].to_numpy() for c, s in objs])


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--evals", type=float, default=1e6)
    p.add_argument("--sobol", type=float, default=1e7)
    p.add_argument("--alt-evals", type=float, default=None)
    p.add_argument("--alternatives", default="pymoo-nsga2,pymoo-nsga3")
    p.add_argument("--only", choices=["1", "2", "3"], default=None)
    a = p.parse_args()
    evals, n_sobol = int(a.evals), int(a.sobol)
    budget = {"nsga2": evals, **{x: int(a.alt_evals or evals // 10) for x in a.alternatives.split(",") if x}}
    algorithms = list(budget)
    if a.only in (None, "1"):
        thesis(algorithms, budget, n_sobol)
    if a.only in (None, "2"):
        three_objectives("2. default problem", {}, algorithms, budget, n_sobol)
    if a.only in (None, "3"):
        three_objectives("3. the thesis metric's problem (thesis sedan, thesis model; mpg_gain_pct, mass, length)",
                         dict(model="thesis", vehicle="thesis-sedan"), algorithms, budget, n_sobol)


def thesis(algorithms: list[str], budget: dict[str, int], n_sobol: int) -> None:

    print(f"1. thesis problem, best mpg_gain_pct: Sobol {n_sobol:.0e} vs optimize")
    warm_up(algorithms, THESIS)
    t = time.perf_counter()
    s = rs.sample(n_sobol, seed=0, keep="pareto", fatigue=False, **THESIS)
    ts = time.perf_counter() - t
    sobol_best = s.pareto["mpg_gain_pct"].max()
    print(f"   sobol          {sobol_best:8.4f} %   {ts:7.1f} s   {n_sobol / ts:12,.0f} designs/s")
    for alg in algorithms:
        t = time.perf_counter()
        try:
            o = rs.optimize(budget[alg], seed=0, fatigue=False, algorithm=alg, **THESIS)
        except rs.ArgumentError as e:  # an algorithm that cannot take one objective
            print(f"   {alg:14s} {e}")
            continue
        to = time.perf_counter() - t
        best = o.summary["best"]["mpg_gain_pct (max)"]["mpg_gain_pct"]
        print(f"   {alg:14s} {budget[alg]:.0e} evals {best:8.4f} %   {to:7.1f} s   {o.summary['evaluations'] / to:12,.0f} evals/s"
              f"   ({'beats' if best > sobol_best else 'does not beat'} Sobol by {best - sobol_best:+.4f} points;"
              f" evals/s {o.summary['evaluations'] / to / (n_sobol / ts):.2f}x the sample's designs/s)")
        loop(o.summary, n_sobol / ts)



def three_objectives(title: str, problem: dict, algorithms: list[str], budget: dict[str, int], n_sobol: int) -> None:
    print(f"{title}, hypervolume: Sobol {n_sobol:.0e} vs optimize")
    warm_up(algorithms, problem)
    t = time.perf_counter()
    s = rs.sample(n_sobol, seed=0, keep="pareto", fatigue=False, **problem)
    ts = time.perf_counter() - t
    objs = s.metadata["objectives"]
    fronts = {"sobol": (minimised(s.pareto, objs), ts, n_sobol)}
    for alg in algorithms:
        t = time.perf_counter()
        o = rs.optimize(budget[alg], seed=0, fatigue=False, algorithm=alg, **problem)
        fronts[f"{alg} {budget[alg]:.0e}"] = (minimised(o.pareto, objs), time.perf_counter() - t, o.summary["evaluations"])
        print(f"   {alg}:", end="")
        loop(o.summary, n_sobol / ts)
    union = np.vstack([f for f, _, _ in fronts.values()])
    lo, hi = union.min(axis=0), union.max(axis=0)
    ref = np.full(len(objs), 1.1)
    for name, (f, w, n) in fronts.items():
        hv = moocore.hypervolume((f - lo) / (hi - lo), ref=ref)
        print(f"   {name:20s} hypervolume {hv:.4f}   front {len(f):6d}   {w:7.1f} s   {n / w:12,.0f} per s"
              f"   ({n / w / (n_sobol / ts):.2f}x the sample's rate)")
    print("   (normalised over the union of the fronts; reference point 1.1 in each objective)")


def warm_up(algorithms: list[str], problem: dict) -> None:
    rs.sample(10_000, seed=1, keep="pareto", fatigue=False, **problem)
    for alg in algorithms:
        try:
            rs.optimize(5_000, seed=1, fatigue=False, algorithm=alg, **problem)
        except rs.ArgumentError:
            pass


def loop(summary: dict, sample_rate: float) -> None:
    ph = summary["phases_s"]
    print(f"   search loop {summary['search_evaluations_per_s']:12,.0f} evals/s ="
          f" {summary['search_evaluations_per_s'] / sample_rate:.2f}x the sample's designs/s;"
          f" phases: start {ph['start']:.2f} s, search {ph['search']:.2f} s, polish {ph['polish']:.2f} s,"
          f" front {ph['front']:.2f} s")


if __name__ == "__main__":
    main()
