"""A constrained multi-objective search beyond a sweep's grid: NSGA-II (Deb et al. 2002) on
arrays (``nsga2.py``: its generation in the Rust core, pymoo's operators), or pymoo's own NSGA-II or NSGA-III through their
ask/tell interface, one instance per spring type (the material a categorical variable of
it), every generation of every type evaluated in one batch by the Rust core with each
check's signed margin as a constraint G ≤ 0.

The continuous parameters are searched in the unit cube (log-scaled where the space is
log-spaced); ``n_springs`` and explicit level lists are repaired to their levels when
decoded. The search starts from a sweep's front (``start=DIR``) or from a Sobol sample of
the same space (a tenth of the budget); the multi-objective generations split their budget
between the types by their share of that front (80%) and evenly (20%). Then the first
objective gets a search of its own (``headline.py``: islands per type, the budget following
progress; four tenths of the whole), and its best designs a local polish (a twentieth)."""

from __future__ import annotations

import errno
import os
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import polars as pl

from .. import _core, faults
from .._core import ArgumentError
from ..io.columns import empty, frame
from ..design.fatigue import ANNUAL_KM, check_annual_km, fatigue_columns
from .algorithms import ALGORITHMS
from .algorithms import algorithm as algorithm_for
from .running_front import RunningFront, hypervolume
from ..space.bounds import best_designs, bounds_report, edges_of_spaces
from ..io.files import RunLock, file_metadata, publish, take_folder, temporary, write_parquet
from .headline import ISLANDS, Elites, convergence, finalists, headline, population
from .polish import polish
from ..problem.problem import Problem, ProblemKeywords, problem_of
from ..space.dimensions import Dimension, check_levels, materials_for, resolve_spaces
from .start import kept_feasible, start_front
from .subspace import Evaluate, Subspace, minimise
from ..sweep.run import resolve_objectives, sample
from ..sweep.tally import pareto_mask
from ..inputs import out_folder, progress_callback, whole
from ..inputs import seed as check_seed

if TYPE_CHECKING:
    from typing_extensions import Unpack

__all__ = ["optimize", "OptimizeResult", "ALGORITHMS"]

_EVEN_SHARE = 0.2  # of the budget split evenly between sub-spaces; the rest by front share
HEADLINE_SHARE = 0.4  # of the budget for the first objective's own search
POLISH_SHARE = 0.05  # of the budget for the polish of its best designs


@dataclass
class OptimizeResult:
    """The refined front (the sweep's columns plus ``origin`` and ``generation``), the
    search's history per generation, and the run's summary."""

    pareto: pl.DataFrame
    history: pl.DataFrame
    summary: dict[str, Any]
    metadata: dict[str, Any] = field(repr=False, default_factory=dict)


def optimize(
    evals: int | float = 1e5,
    *,
    start: str | Path | None = None,
    seed: int = 0,
    params: dict[str, Dimension] | None = None,
    objectives: Sequence[tuple[str, str]] | None = None,
    problem: Problem | None = None,
    out: str | Path | None = None,
    fatigue: bool = True,
    annual_km: float = ANNUAL_KM,
    algorithm: str = "nsga2",
    progress: Callable[[int, int], None] | None = None,
    breeding_threads: int | None = None,
    overwrite: bool = False,
    **keywords: Unpack[ProblemKeywords],
) -> OptimizeResult:
    """Searches the design space for a better front than a sweep's, with at most ``evals``
    evaluations in all (a start sample included). ``start``: a sweep's output folder whose
    front seeds the search (without it, a Sobol sample of a tenth of the budget does).
    ``algorithm``: one of :data:`ALGORITHMS`. Options as for :func:`rbla_sweep.grid` (the
    problem's keywords default as :func:`rbla_sweep.problem`'s, or a ``problem``); with
    ``out`` the refined front goes to ``out/optimized.parquet`` and the history to
    ``out/history.parquet`` (a folder holding another kind of run refused unless
    ``overwrite``, as :func:`rbla_sweep.grid`). ``breeding_threads``: how many sub-spaces breed their next
    generation at once (default one a core); 1 where several searches share the machine
    (:func:`rbla_sweep.fleet` runs several at once: more breeding threads only contend).

    Parameters
    ----------
    evals
        The evaluations in all, at least 1,000.
    start
        A grid's or a sample's output folder whose front seeds the search.
    seed
        The search's seed.
    params
        Dimensions that replace the space's, by parameter name.
    objectives
        (column, "min" | "max") pairs; the first is the headline's (default the model's
        figure of merit, the RBLA mass, the spring length).
    problem
        The run's problem (:func:`rbla_sweep.problem`), instead of its keywords.
    out, overwrite
        The output folder, and whether it may hold another kind of run's results.
    fatigue, annual_km
        The fatigue pass on the refined front, and the distance a year its life counts.
    algorithm
        One of :data:`ALGORITHMS`.
    progress
        A callable (done, total) of evaluations.
    breeding_threads
        Sub-spaces bred at once.
    **keywords
        :class:`rbla_sweep.problem.problem.ProblemKeywords`: the problem's keywords.

    Returns
    -------
    OptimizeResult
        The refined front, the history per generation, the summary (its ``headline``: how
        converged the answer is) and the metadata.

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> r = rs.optimize(6_000, seed=1)
    >>> r.summary["evaluations"] <= 6_000, r.summary["hypervolume"] >= r.summary["hypervolume_start"]
    (True, True)
    """
    total = _evals(evals)
    check_seed(seed)
    if algorithm not in ALGORITHMS:
        raise ArgumentError(f"algorithm: must be one of {', '.join(ALGORITHMS)} (got {algorithm!r})")
    annual = check_annual_km(annual_km)
    threads = (os.cpu_count() or 1) if breeding_threads is None else whole("breeding_threads", breeding_threads, 1, 1024)
    out, progress = out_folder(out), progress_callback(progress)
    p = problem_of(problem, keywords)
    objs = resolve_objectives(objectives, empty(p.names, p.model), p.model)
    if algorithm == "pymoo-nsga3" and len(objs) < 2:
        raise ArgumentError("objectives: pymoo-nsga3 needs at least two (its reference directions span them)")
    spaces, subs = plan(p, params)
    t0 = time.perf_counter()
    # a sweep's front to start from, read and evaluated again before the folder is taken: a
    # start that cannot be used leaves a finished run in --out as it was
    start_counts, used, kept0 = None, 0, None
    if start is not None:
        start_dir = _start_folder(start, out)
        front0, start_counts = start_front(start_dir, spaces, p.context, p.names, p.model)
        kept0 = kept_feasible(start_dir, spaces)
    lock: RunLock | None = None
    try:
        # inside the try: a Ctrl-C right after the folder is taken still frees it
        lock = take_folder(Path(out), "optimize", overwrite=overwrite) if out is not None else None  # this run's until it ends
        if start is None:  # the start: a Sobol sample's front
            used = max(1, total // 10)
            front0 = sample(used, seed=seed, params=params, keep="pareto", fatigue=False, problem=p,
                            objectives=objs).pareto
        run = _search(p, subs, objs, front0, kept0, algorithm, seed, used, total, progress, threads)
        # the refined front: the start front and the searched designs on the running front, as rows
        t_front = time.perf_counter()
        pareto = _refined(front0, run.found, run.subs, p.context, p.names, p.model, objs, run.generations)
        if fatigue:
            pareto = fatigue_columns(pareto, p, annual_km=annual)  # over its first cycle
        wall = time.perf_counter() - t0
        phases = {"start": run.started - t0, "search": run.polishing - run.started, "polish": t_front - run.polishing,
                  "front": wall - (t_front - t0)}
        summary = _summary(p, objs, spaces, run, front0, pareto, used, start_counts, wall, phases)
        metadata = p.run_metadata(
            objectives=objs,
            optimize={"algorithm": algorithm, "about": ALGORITHMS[algorithm], "evals": total, "seed": seed,
                      "start": str(start) if start else "sobol", "population_per_generation": int(run.pops.sum()),
                      "generations": run.generations, "even_share": _EVEN_SHARE,
                      "parameters": {t: list(_core.spring_parameters(t)) for t in spaces}},
            fatigue={"annual_km": annual} if fatigue else None,
            bounds=summary["bounds"],
        )
        hist = pl.DataFrame(run.history) if run.history else pl.DataFrame({"generation": [], "evaluations": []})
        if out is not None:
            _write(Path(out), pareto, hist, metadata, summary)
        return OptimizeResult(pareto=pareto, history=hist, summary=summary, metadata=metadata)
    finally:
        if lock is not None:
            lock.release()


@dataclass
class _Run:
    """What a search found: its sub-spaces and their populations, the generations run, the
    history (a row per generation, with the running front's figures), the designs on the
    running front (by sub-space), the start front's objectives and the scale the figures
    use, the polish's results, the evaluations done (the start's included) and when the
    generations started and ended (``time.perf_counter``)."""

    subs: list[Subspace]
    pops: np.ndarray
    generations: int
    history: list[dict[str, Any]]
    found: list[tuple[int, np.ndarray, np.ndarray]]
    f0: np.ndarray
    lo: np.ndarray | None
    hi: np.ndarray | None
    polished: list[dict[str, Any]]
    headline: dict[str, Any]
    done: int
    in_generations: int
    started: float
    polishing: float


def plan(p: Problem, params: dict[str, Dimension] | None) -> tuple[dict[str, Any], list[Subspace]]:
    """The spaces of a search of problem ``p`` with the overrides ``params``, checked inside
    what the core computes, and the sub-spaces it breeds in (one per spring type and
    material, those with a dimension left to search): all a search refuses, before it
    takes a folder."""
    spaces = resolve_spaces(params, p.type_spaces())
    check_levels(spaces, p.context)
    subs = [Subspace(t, [m for m in sp["material"].levels() if m in materials_for(t, sized=True)], sp)
            for t, sp in spaces.items()]
    subs = [s for s in subs if s.free]
    if not subs:
        raise ArgumentError("params: every dimension is fixed; there is nothing to search")
    return spaces, subs


def _search(p: Problem, subs: list[Subspace], objs: list[tuple[str, str]], front0: pl.DataFrame,
            kept0: pl.DataFrame | None, algorithm: str, seed: int, used: int, total: int,
            progress: Callable[[int, int], None] | None, threads: int) -> _Run:
    """The search from the start front ``front0`` (``used`` evaluations spent on it), one
    ``algorithm`` instance per sub-space (``threads`` of them breeding at once), then the
    polish of one objective's best designs."""
    pops, generations, head, reserve = _plan(subs, front0, total, used)
    evaluate = Evaluate(p.context, objs)
    elites = Elites(len(subs), ISLANDS * population(head, len(subs)))
    algos = [algorithm_for(algorithm, s, pops[i], _starts(s, front0, kept0, pops[i]), len(objs), seed + 7919 * i)
             for i, s in enumerate(subs)]
    f0 = (minimise(np.column_stack([front0[c].cast(pl.Float64).to_numpy() for c, _ in objs]), objs)
          if front0.height else np.zeros((0, len(objs))))
    running = RunningFront(f0, objs, max(len(s.names) for s in subs))
    pool = ThreadPoolExecutor(max_workers=min(len(subs), threads), thread_name_prefix="rbla-breed")
    try:
        if progress is not None:
            progress(used, total)
        started = time.perf_counter()
        history, done = _generations(subs, algos, evaluate, running, pool, generations, elites, used, total, progress)
        h = headline(subs, evaluate, running, elites, head, seed, generations, done, total, progress)
        history += h.history
        done += h.evaluations
        generations += h.generations
        polishing, in_generations = time.perf_counter(), done - used
        polished: list[dict[str, Any]] = []
        ends: dict[int, float | None] = {}
        if reserve:
            chosen = finalists(h, subs)
            polished, spent, parts = _polish_islands(chosen, subs, evaluate, reserve)
            running.add(generations + 1, parts)
            done += spent
            ends = {h.islands.index(isl): r["end"] for isl, r in zip(chosen, polished) if r["end"] is not None}
        for row, figures in zip(history, running.figures()):  # (the polish's figures are not a generation's)
            row.update(figures)
        conv = convergence(h, subs, objs[0][1], objs[0][0], total, ends)
        return _Run(subs, pops, generations, history, running.found(), f0, running.lo, running.hi, polished, conv,
                    done, in_generations, started, polishing)
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
        running.close()


def _summary(p: Problem, objs: list[tuple[str, str]], spaces: dict[str, Any], run: _Run, front0: pl.DataFrame,
             pareto: pl.DataFrame, used: int, start_counts: dict[str, Any] | None, wall: float,
             phases: dict[str, float]) -> dict[str, Any]:
    """A search's summary: what it spent, where the time went, how far it moved the front."""
    hv0 = hypervolume(run.f0, run.lo, run.hi) if run.lo is not None and run.hi is not None else 0.0
    search_s = phases["search"]
    return {
        **p.summary(), "evaluations": run.done, "start_evaluations": used, "generations": run.generations,
        "population": int(run.pops.sum()),
        "wall_s": wall, "evaluations_per_s": run.done / wall if wall > 0 else float("inf"),
        # where the time goes: the start sample (or reading --from), the generations, the
        # polish (small sequential batches), the refined front's rows (and their fatigue)
        "phases_s": phases,
        "search_evaluations_per_s": run.in_generations / search_s if search_s > 0 else float("inf"),
        "hypervolume_start": hv0, "hypervolume": run.history[-1]["hypervolume"] if run.history else hv0,
        "hypervolume_reference": "objectives minimised, scaled so the start front spans [0, 1]; reference point 1.1",
        "front_start": front0.height, "front": pareto.height, "searched": run.done - used,
        # a sweep's front: its designs in the space, evaluated again under this run's problem
        **({"start": start_counts} if start_counts is not None else {}),
        "best_start": best_designs(front0, objs),
        "best": best_designs(pareto, objs),
        "subspaces": {s.label: int(n) for s, n in zip(run.subs, run.pops)},
        "polish": run.polished,
        "headline": run.headline,
        "bounds": bounds_report(pareto, objs, edges_of_spaces(spaces), p.context),
    }


def _plan(subs: list[Subspace], front0: pl.DataFrame, total: int, used: int) -> tuple[np.ndarray, int, int, int]:
    """Each sub-space's population in the multi-objective generations (a share of each
    generation, part even and part by its rows on the start front), their generations, and
    the evaluations kept for the first objective's own search and for the polish."""
    counts = np.array([s.rows_of(front0).height for s in subs], dtype=float)
    by_front = counts / counts.sum() if counts.sum() else np.full(len(subs), 1 / len(subs))
    share = _EVEN_SHARE / len(subs) + (1 - _EVEN_SHARE) * by_front
    head, reserve = int(HEADLINE_SHARE * total), int(POLISH_SHARE * total)
    budget = total - used - head - reserve
    per_gen = int(np.clip(budget // 40, 50, 20_000))
    pops = np.maximum(8, np.round(share * per_gen)).astype(int)
    return pops, max(1, budget // int(pops.sum())), head, reserve


def _generations(subs: list[Subspace], algos: list[Any], evaluate: Evaluate, running: RunningFront,
                 pool: ThreadPoolExecutor, generations: int, elites: Elites, done: int, total: int,
                 progress: Callable[[int, int], None] | None) -> tuple[list[dict[str, Any]], int]:
    """The search's multi-objective generations: each sub-space's offspring evaluated, the
    running front updated, the first objective's ``elites`` kept, the next offspring bred.
    Returns the history (a row per generation) and the evaluations done."""
    history = []
    asked = [(u, s.decode(u)) for s, u in ((s, a.ask()) for s, a in zip(subs, algos))]
    for gen in range(1, generations + 1):
        results = evaluate([(s, rows) for s, (_, rows) in zip(subs, asked)])
        parts = []
        for i, ((f, _, ok), (u, rows)) in enumerate(zip(results, asked)):
            if ok.any():
                parts.append((i, f[ok], rows[ok]))
                elites.add(i, f[ok, 0], u[ok])
        running.add(gen, parts)
        # each sub-space's survival and next offspring, the sub-spaces side by side (the
        # core releases the GIL; each population has its own random stream)
        more, evaluated = gen < generations, asked
        asked = list(pool.map(lambda i: _breed(algos[i], subs[i], evaluated[i][0], *results[i][:2], more),
                              range(len(subs))))
        faults.point("generation")
        n_gen = sum(len(f) for f, _, _ in results)
        n_feasible, evaluate.feasible = evaluate.feasible, 0
        done += n_gen
        history.append({"generation": gen, "evaluations": done, "feasible_share": n_feasible / n_gen})
        if progress is not None:
            progress(done, total)
    return history, done


def _breed(a: Any, sub: Subspace, u: np.ndarray, f: np.ndarray, g: np.ndarray, more: bool) -> tuple[np.ndarray, np.ndarray]:
    """Tells a sub-space's search its evaluated designs and, if ``more``, asks it for the
    next generation's: their unit-cube points and core rows."""
    a.tell(u, f, g)
    if not more:
        return u[:0], sub.decode(u[:0])
    nxt = a.ask()
    return nxt, sub.decode(nxt)


def _polish_islands(islands: list[Any], subs: list[Subspace], evaluate: Evaluate,
                    budget: int) -> tuple[list[dict[str, Any]], int, list[tuple[int, np.ndarray, np.ndarray]]]:
    """Polishes each island's best design (``headline.finalists``), the budget shared
    equally. Returns what each polish reports (in the islands' order), the evaluations spent
    and the feasible results (per sub-space: index, minimised objectives, core row)."""
    sense = evaluate.objs[0][1]

    def value(v: float) -> float:
        return -v if sense == "max" else v

    reports, spent, found = [], 0, []
    for n, isl in enumerate(islands):
        sub = subs[isl.sub]
        material = _core.materials()[int(sub.decode(isl.best_u[None, :])[0, sub.names.index("material")])]
        if not sub.continuous():  # nothing a local method can move
            reports.append({"subspace": f"{sub.spring_type}/{material}", "start": value(isl.best), "end": None,
                            "active_checks": [], "binding_bounds": [], "steps": [], "evaluations": 0})
            continue
        p, steps, used = _stepped(sub, isl.best_u, evaluate, (budget - spent) // (len(islands) - n))
        if p.feasible:
            # its every objective, for the running front (the polish saw the first only)
            ((f, _, ok),) = evaluate([(sub, p.row[None, :])])
            used += 1
            if ok[0]:
                found.append((isl.sub, f, p.row[None, :]))
        spent += used
        reports.append({"subspace": f"{sub.spring_type}/{material}", "start": value(isl.best),
                        "end": value(p.f) if p.feasible else None, "active_checks": p.active,
                        "binding_bounds": p.binding, "steps": steps, "evaluations": used})
    return reports, spent, found


def _stepped(sub: Subspace, u0: np.ndarray, evaluate: Evaluate, budget: int) -> tuple[Any, list[dict[str, int]], int]:
    """The polish from ``u0``, then from each point up to two steps away in one or two
    stepped dimensions, nearest first (``Subspace.neighbours``: the reeving, the ropes),
    moving to the first that polishes to a better design, until none does or ``budget``
    ends: a local method cannot move a whole number, and the best design of a few levels
    may lie a step or two away. Returns the best polish, the steps taken and the
    evaluations spent."""
    one = 60 * (len(sub.continuous()) + 1)  # what one polish may spend (its iterates' batches)
    p = polish(sub, u0, evaluate, min(one, budget))
    spent, steps, moved = p.evaluations, [], p.feasible
    while moved:
        moved = False
        for step, u in sub.neighbours(p.u):
            if spent + one > budget:
                break
            q = polish(sub, u, evaluate, one)
            spent += q.evaluations
            if q.feasible and q.f < p.f:
                p, moved = q, True
                steps.append(step)
                break
    return p, steps, spent


# most evaluations of one search: its Sobol start (a tenth) stays within a sample's 2^32
MAX_EVALS = 10 * 2**32


def _evals(n: Any) -> int:
    try:
        x = float(n)
    except (TypeError, ValueError):
        raise ArgumentError(f"evals: not a number ({n!r})") from None
    if not np.isfinite(x) or x < 100 or x != int(x) or x > MAX_EVALS:
        raise ArgumentError(f"evals: must be a whole number from 100 to {MAX_EVALS:.3g} (got {n!r})")
    return int(x)


def _start_folder(start: Any, out: Any) -> Path:
    """The start folder: an existing folder, not the one this run writes."""
    if not isinstance(start, (str, Path)):
        raise ArgumentError(f"start: must be a sweep's output folder (got {start!r:.60})")
    path = Path(start)
    if not path.is_dir():
        raise ArgumentError(f"start: {str(path)!r} is not a folder (give a sweep's output folder)")
    if out is not None and Path(out).resolve() == path.resolve():
        raise ArgumentError(f"start: {str(path)!r} is also --out: a search writes to another folder than it starts from")
    return path


def _starts(sub: Subspace, front: pl.DataFrame, kept: pl.DataFrame | None, pop: int) -> np.ndarray:
    """A sub-space's start designs: its front rows, then (if the sweep kept them) its other
    feasible designs, evenly spaced by design_id, up to the population."""
    mine = sub.rows_of(front)
    u = sub.encode(mine)
    if kept is not None and len(u) < pop:
        others = sub.rows_of(kept).filter(~pl.col("design_id").is_in(mine["design_id"].to_list())).sort("design_id")
        if others.height:
            pick = np.linspace(0, others.height - 1, min(others.height, pop - len(u))).astype(int)
            u = np.vstack([u, sub.encode(others[pick])])
    return u


def _refined(front0: pl.DataFrame, found: list[tuple[int, np.ndarray, np.ndarray]], subs: list[Subspace],
             context: _core.SweepContext, cycles: list[str], model: str, objs: list[tuple[str, str]],
             last: int) -> pl.DataFrame:
    """The front of the start front and the searched or polished designs (after generation
    ``last``) ``found`` on the running front, as full rows."""
    start = front0.with_columns(pl.lit("sweep").alias("origin"), pl.lit(0, pl.Int64).alias("generation"))
    by_type: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {}
    for i, gens, rows in found:
        by_type.setdefault(subs[i].spring_type, []).append((gens, rows[:, :len(subs[i].names)]))
    if by_type:
        parts = [(t, np.ascontiguousarray(np.vstack([r for _, r in v]))) for t, v in by_type.items()]
        gens = np.concatenate([g for v in by_type.values() for g, _ in v])
        # a searched design has no index in a sweep: its design_id counts on from the start's
        # largest, so every row of the run has its own (rbla-sweep inspect reads it); origin
        # says where it came from (the polish's generation is the one after the search's last)
        first_id = int(start["design_id"].max() or -1) + 1 if start.height else 0
        searched = frame(_core.DesignSpace.designs(parts).chunk(context)).with_columns(
            pl.int_range(first_id, first_id + pl.len(), dtype=pl.Int64).alias("design_id"),
            pl.Series("generation", gens.astype(np.int64)))
        searched = searched.with_columns(origin=pl.when(pl.col("generation") > last).then(pl.lit("polish"))
                                         .otherwise(pl.lit("search")))
        start = pl.concat([start, searched.select(start.columns)])
    both = start.filter(pl.col("feasible"))
    front = both.filter(pl.Series(pareto_mask(both, objs)))
    return front.unique(subset=[c for c in front.columns if c not in ("design_id", "origin", "generation")],
                        keep="first", maintain_order=True)


def _write(out: Path, pareto: pl.DataFrame, history: pl.DataFrame, metadata: dict[str, Any], summary: dict[str, Any]) -> None:
    """Both files under temporary names, then both renamed into place, or neither: a
    write that fails leaves no file of this run and names the one it could not write."""
    meta = file_metadata(metadata, summary)
    tables = {"optimized.parquet": pareto, "history.parquet": history}
    tmps = {name: temporary(out / name) for name in tables}
    try:
        for name, table in tables.items():
            if (out / name).is_dir():
                raise IsADirectoryError(errno.EISDIR, "a directory is in the way", str(out / name))
            try:
                write_parquet(tmps[name], table, meta, file=name)
            except OSError as e:
                raise OSError(e.errno, e.strerror, str(out / name)) from None
        for name in tables:
            os.replace(tmps[name], out / name)
    finally:
        for tmp in tmps.values():
            tmp.unlink(missing_ok=True)
    publish(out, list(tables))  # a folder holds one run: an earlier one's files go
