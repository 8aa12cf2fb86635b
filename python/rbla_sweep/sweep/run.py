"""Sweeps: evaluate a design grid chunk by chunk in Rust, merge the Pareto front as chunks
arrive, stream the rows to Parquet (written to a temporary name, renamed on success)."""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import polars as pl

from .. import _core, defaults, faults
from .._core import ArgumentError
from ..space.bounds import Edge, best_designs, bounds_report, edges_of_levels, edges_of_spaces
from .cluster import Job, run_shards
from ..io.columns import describe, empty, figure_of_merit, is_saving, required_columns
from ..design.fatigue import ANNUAL_KM, check_annual_km, fatigue_columns
from ..problem.problem import MODELS, Problem, ProblemKeywords, problem_of
from ..space.dimensions import Dimension, build_grid, check_levels, core_levels, core_ranges, resolve_spaces
from .chunks import kept_chunks
from .tally import Tally
from ..inputs import count_text, out_folder, progress_callback
from ..inputs import seed as check_seed
from .writer import RunWriter

if TYPE_CHECKING:
    from typing_extensions import Unpack

__all__ = ["grid", "sample", "plan", "METHODS", "MODELS", "SweepResult", "SweepKeywords", "DEFAULT_OBJECTIVES", "KEEP",
           "resolve_objectives"]

DEFAULT_OBJECTIVES: tuple[tuple[str, str], ...] = (
    ("mpg_gain_pct", "max"),
    ("rbla_mass_kg", "min"),
    ("spring_length_m", "min"),
)
KEEP = ("all", "feasible", "pareto")
CHUNK = defaults.CHUNK
SHARD = 1 << 20  # designs per Dask task: its overhead is then well under 1% (benches/dask_shards.py)


class SweepKeywords(ProblemKeywords, total=False):
    """The keywords of a grid or a sample besides its size and parameters: the problem's
    (:class:`rbla_sweep.problem.problem.ProblemKeywords`), then the run's.

    objectives: (column, "min" | "max") pairs (default the model's figure of merit, the
    RBLA mass and the spring length); keep: "all", "feasible" or "pareto"; chunk_size:
    designs a call into the core evaluates; progress: a callable (done, total); fatigue:
    the second pass on the front (default True); annual_km: the distance a year its life
    is counted in; out: the output folder (the kept rows stream to ``out/designs/``, the
    front to ``out/pareto.parquet``, each renamed into place on success); overwrite: take
    a folder that holds another kind of run's results; client, shard_size, resume: a run
    on a Dask cluster, in shards, resumable."""

    objectives: Sequence[tuple[str, str]] | None
    keep: str
    chunk_size: int
    progress: Callable[[int, int], None] | None
    fatigue: bool
    annual_km: float
    out: str | Path | None
    overwrite: bool
    client: Any
    shard_size: int
    resume: bool


# the run's own keywords of a grid or a sample (the rest are the problem's)
RUN_KEYS = tuple(k for k in SweepKeywords.__annotations__ if k not in ProblemKeywords.__annotations__)


def _problem_and_run(given: Problem | None, options: Mapping[str, Any]) -> tuple[Problem, dict[str, Any]]:
    """A grid's or a sample's problem and its run's own keywords, an unknown one refused."""
    p = problem_of(given, options, RUN_KEYS)
    return p, {k: v for k, v in options.items() if k in RUN_KEYS}


@dataclass
class SweepResult:
    """What a sweep produced: the Pareto front, the kept designs (in memory when no
    output folder was given), and the run's summary."""

    pareto: pl.DataFrame
    designs: pl.DataFrame | None
    summary: dict[str, Any]
    metadata: dict[str, Any] = field(repr=False, default_factory=dict)


def resolve_objectives(objectives: Sequence[tuple[str, str]] | None, empty: pl.DataFrame,
                       model: str) -> list[tuple[str, str]]:
    """The objectives of a run (default: the model's figure of merit, combined over UDDS and
    HWFET when both run, then mass and length), checked against the run's table ``empty``.
    One objective is allowed: its front is the best design (and its ties)."""
    if objectives:
        if isinstance(objectives, (str, bytes, Mapping)) or not isinstance(objectives, Sequence) or not all(
                isinstance(o, (tuple, list)) and len(o) == 2 and all(isinstance(x, str) for x in o) for o in objectives):
            raise ArgumentError(f"objectives: a list of (column, 'min' | 'max') pairs (got {objectives!r:.60})")
        objs = [(c, s) for c, s in objectives]
    else:  # the model's own figure of merit, combined over UDDS and HWFET when both run
        objs = [(figure_of_merit(empty.columns, model), "max"), *DEFAULT_OBJECTIVES[1:]]
    known = {c for c, t in empty.schema.items() if t.is_numeric() and c not in ("design_id", "violation_bits")}
    for col, sense in objs:
        if col not in known:
            raise ArgumentError(f"objectives: unknown or non-numeric column {col!r}; known: {', '.join(sorted(known))}")
        if sense not in ("min", "max"):
            raise ArgumentError(f"objectives: sense of {col} must be 'min' or 'max' (got {sense!r})")
        entry = describe(col)
        if model == "thesis" and entry is not None and entry["physical_only"]:
            raise ArgumentError(f"objectives: {col} is computed by the physical model only (null under model thesis)")
    if len({c for c, _ in objs}) < len(objs):
        raise ArgumentError(f"objectives: a column given twice ({', '.join(c for c, _ in objs)})")
    return objs


def grid(
    n: int | float = 1e6,
    *,
    params: dict[str, Dimension] | None = None,
    problem: Problem | None = None,
    **options: Unpack[SweepKeywords],
) -> SweepResult:
    """A full-factorial sweep of about ``n`` designs over the design space (within 10%:
    the engine chooses the levels of each dimension; see :func:`plan`).

    ``params`` overrides dimensions of the spring types' spaces
    (:data:`rbla_sweep.TYPE_SPACES`; ``spring_type`` selects types). ``options``
    (:class:`SweepKeywords`): the problem's keywords (vehicle, cycle, model, policy,
    stress_model, safety_factor, space; default as :func:`rbla_sweep.problem`'s: no cycle,
    the vehicle's duty cycles, else UDDS), or instead of them a ``problem``; then the run's
    (objectives, keep, chunk_size, progress, fatigue, annual_km, out, overwrite and on a
    Dask cluster client, shard_size, resume). With ``out`` the kept rows stream to
    ``out/designs/`` (a Parquet part per chunk: read it whole with
    ``pl.read_parquet("out/designs/")``) and the front to ``out/pareto.parquet`` (each written
    under a temporary name and renamed on success); without it, the kept designs come back in
    memory. A folder that holds another kind of run's finished results (an optimize's, a
    fleet's) is refused unless ``overwrite=True``: a run never removes them unasked.

    Parameters
    ----------
    n
        About how many designs (the grid is within 10 % of it).
    params
        Dimensions that replace the space's, by parameter name.
    problem
        The run's problem (:func:`rbla_sweep.problem`), instead of its keywords.
    **options
        :class:`SweepKeywords`: the problem's keywords, then the run's.

    Returns
    -------
    SweepResult
        The front, the kept designs (in memory when no ``out``), the summary and the
        metadata.

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> r = rs.grid(20_000, space="thesis")  # the default space, sized to the car, wants 1e6
    >>> r.summary["designs"] > 18_000, r.pareto.height > 0
    (True, True)
    """
    n_target = _count(n)
    p, run = _problem_and_run(problem, options)
    spaces = resolve_spaces(params, p.type_spaces())
    check_levels(spaces, p.context)
    levels = build_grid(n_target, spaces)
    parts = core_levels(levels)
    evaluate = Evaluator("grid", parts)
    sizes = dict(zip(levels, evaluate.space.sizes))
    total = sum(sizes.values())
    # the smallest grid has a level of everything (a few hundred designs); explicit level
    # counts can make many more than asked: refuse that before running it
    if total > max(10 * n_target, 10_000):
        raise ArgumentError(f"params: the levels given make a grid of {total:,} designs, more than n = {n_target:,}; "
                            "raise n or give fewer levels")

    spec = {"kind": "grid", "requested": n_target, "designs": total, "designs_by_type": sizes,
            "parameters": {t: list(lv) for t, lv in levels.items()}, "levels": levels}
    result = _sweep(evaluate, total, spec, edges_of_levels(levels, spaces), p, **run)
    result.summary["levels"] = {t: {k: len(v) for k, v in lv.items()} for t, lv in levels.items()}
    return result


def sample(
    n: int | float = 1e6,
    *,
    method: str = "sobol",
    seed: int = 0,
    params: dict[str, Dimension] | None = None,
    problem: Problem | None = None,
    **options: Unpack[SweepKeywords],
) -> SweepResult:
    """A space-filling sample of exactly ``n`` designs: ``method`` "sobol" (Owen-scrambled
    Sobol), "lhs" (Latin hypercube) or "random", reproducible from ``seed``. Design i is
    computed in Rust from (i, seed) alone, so ``design_id`` is stable for a given spec.
    Ranges come from the space's dimensions; a dimension with explicit values or a level
    count is sampled among those levels.

    Parameters
    ----------
    n
        How many designs.
    method
        "sobol", "lhs" or "random".
    seed
        The sample's seed (a whole number).
    params, problem, **options
        As for :func:`grid`.

    Returns
    -------
    SweepResult

    Examples
    --------
    >>> import rbla_sweep as rs
    >>> r = rs.sample(5_000, method="lhs", seed=1)
    >>> r.summary["designs"]
    5000
    """
    n_target = _count(n)
    if method not in METHODS:
        raise ArgumentError(f"method: must be one of {', '.join(METHODS)} (got {method!r})")
    check_seed(seed)
    if method != "random" and n_target > 2**32:
        raise ArgumentError(f"n: {method} takes at most 2^32 designs (got {n_target})")
    p, run = _problem_and_run(problem, options)
    spaces = resolve_spaces(params, p.type_spaces())
    check_levels(spaces, p.context)
    parts = core_ranges(spaces, n_target)

    evaluate = Evaluator("sample", parts, method, seed)

    spec = {"kind": "sample", "method": method, "seed": seed, "designs": n_target,
            "designs_by_type": {t: k for t, k, _ in parts},
            "parameters": {t: list(_core.spring_parameters(t)) for t, _, _ in parts},
            "ranges": {t: r for t, _, r in parts}}
    return _sweep(evaluate, n_target, spec, edges_of_spaces(spaces), p, **run)


METHODS = ("sobol", "lhs", "random")


class Evaluator:
    """A grid's or a sample's designs start..end evaluated in Rust under a run's
    :class:`_core.SweepContext`. It holds the space's description alone (plain lists: it
    pickles to a Dask worker as a few kB) and builds the core's :class:`_core.DesignSpace`
    from it once in each process."""

    def __init__(self, kind: str, parts: list[Any], method: str | None = None, seed: int | None = None) -> None:
        self.kind, self.parts, self.method, self.seed = kind, parts, method, seed
        self._space: _core.DesignSpace | None = None

    def __getstate__(self) -> dict[str, Any]:
        return {**self.__dict__, "_space": None}

    @property
    def space(self) -> _core.DesignSpace:
        if self._space is None:
            self._space = (_core.DesignSpace.grid(self.parts) if self.kind == "grid" else
                           _core.DesignSpace.sample(self.parts, self.method or "sobol", self.seed or 0))
        return self._space

    def __call__(self, start: int, end: int, context: _core.SweepContext, columns: Sequence[str] | None = None,
                 ids: Sequence[int] | None = None, feasible_only: bool = False) -> _core.Table:
        """Designs start..end (or the design ``ids``) as the run's table, every column or only
        ``columns``; with ``feasible_only`` the drive cycles run for the feasible
        designs only (the others' outcomes NaN: for a run that keeps none of their rows)."""
        return self.space.chunk(context, start, end, columns=None if columns is None else list(columns),
                                ids=None if ids is None else [int(i) for i in ids], feasible_only=feasible_only)


def _sweep(
    evaluate: Evaluator,
    total: int,
    spec: dict[str, Any],
    edges: dict[str, dict[str, Edge]],
    p: Problem,
    *,
    objectives: Sequence[tuple[str, str]] | None = None,
    out: str | Path | None = None,
    keep: str = "all",
    chunk_size: int = CHUNK,
    progress: Callable[[int, int], None] | None = None,
    fatigue: bool = True,
    annual_km: float = ANNUAL_KM,
    client: Any = None,
    shard_size: int = SHARD,
    resume: bool = False,
    overwrite: bool = False,
) -> SweepResult:
    """Evaluates designs 0..total of problem ``p`` chunk by chunk (in-process, or in shards
    on the Dask ``client``), merges the front, streams the rows; ``edges``: the space's
    extent, for the summary's report of the best designs on its bounds."""
    if keep not in KEEP:
        raise ArgumentError(f"keep: must be one of {', '.join(KEEP)} (got {keep!r})")
    if isinstance(chunk_size, bool) or not (isinstance(chunk_size, int) and 1 <= chunk_size <= MAX_CHUNK):
        raise ArgumentError(f"chunk_size: must be a whole number in 1..{MAX_CHUNK} (got {chunk_size!r})")
    check_annual_km(annual_km)
    out, progress = out_folder(out), progress_callback(progress)
    names, model = p.names, p.model

    table = empty(names, model)
    objs = resolve_objectives(objectives, table, model)
    metadata = p.run_metadata(**{spec["kind"]: spec}, objectives=objs, keep=keep,
                              fatigue={"annual_km": annual_km} if fatigue else None)
    ctx = p.context_args()  # a Dask shard prepares its own context from these
    context = p.context  # prepared once per run, and validated
    if client is not None:
        if out is None:
            raise ArgumentError("out: a Dask run writes its rows as parts under out/designs/ (give an output folder)")
        if not (isinstance(shard_size, int) and shard_size >= 1):
            raise ArgumentError(f"shard_size: must be a whole number >= 1 (got {shard_size!r})")
        metadata["shards"] = {"size": shard_size, "count": -(-total // shard_size)}
    kept: list[pl.DataFrame] = []
    tally = Tally(objs)
    writer: RunWriter | None = None
    try:
        # taken inside the try: a Ctrl-C right after the folder's lock is taken still frees it
        writer = (RunWriter(Path(out), metadata, required_columns(names, model), rows=client is None,
                            overwrite=overwrite) if out is not None else None)
        t0 = time.perf_counter()
        if progress is not None:
            progress(0, total)  # everything is validated: the run starts
        if client is not None:
            job = Job(evaluate, ctx, names, model, objs, keep, chunk_size, metadata)
            tally = run_shards(client, job, total, shard_size, Path(out), resume, progress)
        else:  # the run's path (chunks.py), as each Dask shard takes it
            start = 0
            for end, rows in kept_chunks(evaluate, context, 0, total, chunk_size, keep, objs, tally):
                if rows is not None and rows.height:
                    if writer is not None:
                        writer.write(start, rows)
                    else:
                        kept.append(rows)
                faults.point("chunk")
                if progress is not None:
                    progress(end, total)
                start = end
        front = (tally.front if tally.front is not None else table).sort("design_id")
        if fatigue:  # the second pass, for the designs on the front, over the first cycle
            front = fatigue_columns(front, p, annual_km=annual_km)
        summary = _summary(p, spec, total, tally, front, objs, edges, time.perf_counter() - t0)
        metadata["bounds"] = summary["bounds"]  # known once the front is: the pareto file's metadata has it
        designs = None
        if writer is not None:
            if keep == "pareto" and client is None:
                writer.write(0, front)
            writer.finish(front, summary, metadata)
        else:
            designs = front if keep == "pareto" else pl.concat(kept) if kept else front.clear()
        return SweepResult(pareto=front, designs=designs, summary=summary, metadata=metadata)
    except BaseException:
        if writer is not None:
            writer.abort()
        raise


def _summary(p: Problem, spec: Mapping[str, Any], total: int, tally: Tally, front: pl.DataFrame,
             objs: Sequence[tuple[str, str]], edges: dict[str, dict[str, Edge]], wall: float) -> dict[str, Any]:
    """A sweep's summary: its problem, its counts, time, best designs, the types' share and
    the best designs on the space's bounds (and why the front is empty, when it is)."""
    summary = {
        **p.summary(),
        "designs": total,
        "requested": spec.get("requested", total),
        "feasible": tally.feasible,
        "front": front.height,
        "failing_checks": {name: int(c) for name, c in zip(_core.CHECKS, tally.fail_counts)},
        "wall_s": wall,
        "designs_per_s": total / wall if wall > 0 else float("inf"),
        "best": best_designs(front, objs),
        "by_type": _by_type(tally.by_type, tally.best_by_type, front, objs),
        "bounds": bounds_report(front, objs, edges, p.context),
    }
    if front.height == 0:
        summary["empty"] = empty_front(tally, objs, int(spec.get("requested", total)))
    return summary


def _by_type(counts: dict[str, dict[str, int]], best: dict[str, dict[str, Any]], front: pl.DataFrame,
             objs: Sequence[tuple[str, str]]) -> dict[str, Any]:
    """Per spring type swept: designs, feasible, designs on the front, and its feasible
    design best in the first objective."""
    col = objs[0][0]
    keys = ("design_id", "mpg_gain_pct", "rbla_mass_kg", "spring_length_m", col)
    return {
        t: {**c, "front": front.filter(pl.col("spring_type") == t).height,
            "best": {k: best[t][k] for k in keys} if t in best else None}
        for t, c in counts.items() if c["designs"] > 0
    }


def empty_front(tally: Tally, objs: Sequence[tuple[str, str]], designs: int) -> dict[str, Any]:
    """Why a sweep's front is empty, its best feasible design (which makes no front: it
    saves nothing), and what is likely to find one: ten times the ``designs`` asked for, or
    a search."""
    first, sense = objs[0]
    rows = [r for r in tally.best_by_type.values() if r[first] is not None and np.isfinite(r[first])]
    best = (max if sense == "max" else min)(rows, key=lambda r: r[first]) if rows else None
    if tally.feasible == 0:
        why = "no design passes every check"
    elif is_saving(first) and sense == "max":
        why = f"none of the {tally.feasible:,} feasible designs saves anything ({first} > 0)"
    else:
        why = f"none of the {tally.feasible:,} feasible designs has a value in every objective"
    tries = [f"--n {count_text(10 * designs)}", "rbla-sweep optimize --evals 1e5"]
    said = (f"; the best feasible design (design_id {best['design_id']}, {best['spring_type']}) gives {first} "
            f"{best[first]:.4g}" if best else "")
    return {"why": why, "best_feasible": ({k: best[k] for k in ("design_id", "spring_type", first, "rbla_mass_kg")}
                                          if best else None),
            "try": tries, "message": f"the front is empty: {why}{said}; try {tries[0]} or {tries[1]}"}


def plan(n: int | float, params: dict[str, Dimension] | None = None, *, problem: Problem | None = None,
         **keywords: Unpack[ProblemKeywords]) -> dict[str, dict[str, list[Any]]]:
    """The levels of each dimension, per spring type, that a grid of about ``n`` designs
    will use (the problem's keywords, or a ``problem``: its vehicle, cycles, model and
    space size it)."""
    return build_grid(_count(n), resolve_spaces(params, problem_of(problem, keywords).type_spaces()))


# The largest run planned: 1e12 designs are about a week at 1.5 M designs/s here.
MAX_DESIGNS = 10**12
# The largest chunk: its columns take about 0.5 kB a design.
MAX_CHUNK = 1 << 20


def _count(n: int | float | str) -> int:
    if isinstance(n, bool):
        raise ArgumentError(f"n: must be a whole number, not {n!r}")
    try:
        x = float(n)
    except (TypeError, ValueError, OverflowError):
        raise ArgumentError(f"n: not a number ({str(n)[:40]!r})") from None
    if not np.isfinite(x) or x < 1 or x != int(x):
        raise ArgumentError(f"n: must be a whole number >= 1 (got {str(n)[:40]!r})")
    if x > MAX_DESIGNS:
        raise ArgumentError(f"n: at most {MAX_DESIGNS:.0e} designs (got {str(n)[:40]!r})")
    return int(x)
