"""The commands of `rbla-sweep` that run a sweep or a search (grid, sample, optimize) and
those that read a finished run's folder (inspect, plot, report); the parser (parser.py)
reads the command line and calls them."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from .. import _core, defaults
from .._core import ArgumentError
from .console import print_optimize_summary, print_summary, progress
from ..inputs import out_file
from ..problem.problem import Problem, problem_of

__all__ = ["cmd_sweep", "cmd_optimize", "cmd_fleet", "cmd_inspect", "cmd_plot", "cmd_report", "cmd_calibrate"]

def _objectives(text: str | None) -> list[tuple[str, str]] | None:
    """``mpg_gain_pct:max,rbla_mass_kg:min`` -> [(col, sense), ...]."""
    if text is None:
        return None
    out = []
    for item in text.split(","):
        col, _, sense = item.strip().partition(":")
        out.append((col, sense or "min"))
    return out


# Settings of a sweep: CLI flag (dest) → default when neither the flag nor --spec gives it.
_SWEEP_DEFAULTS = {
    "n": "1e6", "cycle": None, "vehicle": defaults.VEHICLE, "model": defaults.MODEL, "policy": defaults.POLICY,
    "stress_model": defaults.STRESS_MODEL, "safety_factor": 1.0, "keep": "all", "objectives": None, "seed": 0,
    "space": None,
}


def _settings(args: argparse.Namespace) -> tuple[dict[str, Any], dict[str, Any], dict[str, Any]]:
    """A run's --spec, its settings (flags over the spec over the defaults) and its params."""
    from ..space.dimensions import DEFAULT_SPACE, parse_param
    from ..problem.spec import load_spec

    spec = load_spec(args.spec) if args.spec else {}
    settings = {k: spec.get(k, default) for k, default in _SWEEP_DEFAULTS.items()}
    settings.update({k: getattr(args, k) for k in _SWEEP_DEFAULTS if getattr(args, k, None) is not None})
    if isinstance(settings["objectives"], str):
        settings["objectives"] = _objectives(settings["objectives"])
    params = {**spec.get("params", {}), **dict(parse_param(p, DEFAULT_SPACE) for p in args.param)}
    return spec, settings, params


def _keywords(settings: dict[str, Any]) -> dict[str, Any]:
    """The problem's keywords (rbla_sweep.problem.problem.ProblemKeywords) from a run's settings."""
    return dict(cycle=settings["cycle"], vehicle=settings["vehicle"], model=settings["model"],
                policy=settings["policy"], stress_model=settings["stress_model"],
                safety_factor=_number("safety-factor", settings["safety_factor"]), space=settings["space"])


def _problem(settings: dict[str, Any]) -> Problem:
    """The run's one problem: its vehicle and cycles resolved and checked once."""
    return problem_of(None, _keywords(settings))


def cmd_optimize(args: argparse.Namespace) -> int:
    from rich.console import Console

    from ..search.optimize import optimize

    spec, settings, params = _settings(args)
    ignored = sorted(k for k in ("n", "method", "keep") if k in spec)
    if ignored:  # said, not silently dropped
        raise ArgumentError(f"--spec {args.spec}: {', '.join(ignored)} set a sweep, not a search "
                            "(optimize takes --evals and keeps its front)")
    console = Console(stderr=True)
    quiet = args.quiet or args.json
    with progress(console, quiet=quiet) as bar:
        r = optimize(args.evals if args.evals is not None else 1e5, start=args.start, seed=_seed(settings["seed"]),
                     out=args.out, algorithm=args.algorithm, progress=bar, overwrite=args.overwrite,
                     params=params, objectives=settings["objectives"], problem=_problem(settings))
    return _said(args, console, r.summary, print_optimize_summary)


def cmd_fleet(args: argparse.Namespace) -> int:
    """``rbla-sweep fleet``: an optimize of each vehicle of a fleet, one row each."""
    from rich.console import Console

    from .console import print_fleet_summary
    from ..search.fleet import fleet

    if args.one_vehicle is not None:
        raise ArgumentError(f"--vehicle: a fleet's vehicles are --vehicles (got --vehicle {args.one_vehicle!r:.60})")
    _, settings, params = _settings(args)
    keywords = {k: v for k, v in _keywords(settings).items() if k != "vehicle"}
    console = Console(stderr=True)
    with _client(args) as client, progress(console, quiet=args.quiet or args.json) as bar:
        r = fleet(args.vehicles, evals=args.evals if args.evals is not None else 1e5, seed=_seed(settings["seed"]),
                  out=args.out, resume=args.resume, client=client, progress=bar, overwrite=args.overwrite,
                  params=params, objectives=settings["objectives"], **keywords)
    return _said(args, console, {**r.summary, "skipped_rows": r.skipped}, print_fleet_summary)


def cmd_sweep(args: argparse.Namespace) -> int:
    """`grid` and `sample`: merge --spec, flags and defaults (flags win), run, report."""
    from rich.console import Console

    from ..sweep.run import METHODS, grid, plan, sample

    spec, settings, params = _settings(args)
    method = args.method or spec.get("method") or ("grid" if args.command == "grid" else "sobol")
    if args.command == "grid" and method != "grid":
        raise ArgumentError(f"--spec: method {method!r} is a sample; run `rbla-sweep sample --spec ...`")
    if args.command == "sample" and method not in METHODS:
        raise ArgumentError(f"method: must be one of {', '.join(METHODS)} (got {method!r})")
    console = Console(stderr=True)
    quiet = args.quiet or args.json
    p = _problem(settings)

    def announce(done: int, total: int) -> None:
        if done == 0 and not quiet:  # called once validation passed, before the first chunk
            cycles = ",".join(p.names) + (" (its duty cycles)" if p.cycles_from == "the vehicle's duty cycles" else "")
            console.print(f"{p.model} model, vehicle {settings['vehicle']}, cycle {cycles}, "
                          f"{p.policy} policy, {p.stress_model} stress model")
            if method == "grid":
                console.print(f"grid: {total:,} designs (asked {float(settings['n']):,.0f})")
                for t, levels in plan(settings["n"], params, problem=p).items():
                    lv = " × ".join(f"{k} {len(v)}" for k, v in levels.items() if len(v) > 1)
                    console.print(f"  {t}: {lv}")
            else:
                console.print(f"sample: {total:,} designs, {method}, seed {settings['seed']}")
        if bar is not None:
            bar(done, total)

    options = dict(params=params, objectives=settings["objectives"], problem=p, out=args.out, keep=settings["keep"],
                   progress=announce, resume=args.resume, overwrite=args.overwrite)
    if args.shard_size is not None:
        options["shard_size"] = _count_arg("shard-size", args.shard_size)
    if (args.workers is None and args.scheduler is None) and (args.resume or args.shard_size is not None):
        raise ArgumentError("--resume and --shard-size: for Dask runs (--workers N or --scheduler ADDR)")
    with _client(args) as client, progress(console, quiet=quiet) as bar:
        if method == "grid":
            result = grid(settings["n"], client=client, **options)
        else:
            result = sample(settings["n"], method=method, seed=_seed(settings["seed"]), client=client, **options)
    return _said(args, console, result.summary, print_summary)


@contextmanager
def _client(args: argparse.Namespace) -> Iterator[Any]:
    """The Dask client --workers N (a local cluster, closed after) or --scheduler ADDR asks
    for, else None."""
    if args.workers is not None and args.scheduler is not None:
        raise ArgumentError("--workers and --scheduler: give one (a local cluster, or an existing one)")
    if args.workers is None and args.scheduler is None:
        yield None
        return
    from ..sweep.cluster import connect, local_cluster

    client = local_cluster(_count_arg("workers", args.workers)) if args.workers is not None else connect(args.scheduler)
    try:
        yield client
    finally:
        cluster = client.cluster if args.workers is not None else None
        client.close()
        if cluster is not None:
            cluster.close()


def _said(args: argparse.Namespace, console: Any, summary: dict[str, Any], show: Any) -> int:
    """A run's summary as one JSON line (--json), or shown (unless --quiet); exit 0."""
    from .console import json_line

    if args.json:
        print(json_line({**summary, "out": str(args.out)}))
    elif not args.quiet:
        show(console, summary, args.out)
    return 0


def _count_arg(flag: str, x: object) -> int:
    try:
        n = int(float(str(x)))
    except (ValueError, OverflowError):
        raise ArgumentError(f"--{flag}: must be a whole number (got {str(x)[:40]!r})") from None
    if n < 1 or n != float(str(x)):
        raise ArgumentError(f"--{flag}: must be a whole number >= 1 (got {x!r})")
    return n


def _number(flag: str, x: object) -> float:
    try:
        return float(str(x))
    except ValueError:
        raise ArgumentError(f"--{flag}: must be a number (got {x!r})") from None


def _seed(x: object) -> int:
    try:
        return int(str(x), 10)
    except ValueError:
        raise ArgumentError(f"seed: must be a whole number (got {x!r})") from None


def cmd_inspect(args: argparse.Namespace) -> int:
    """`inspect DIR --design-id N [--vehicle-index K]`: one design of a run in detail, with its fatigue life."""
    from rich.console import Console
    from rich.table import Table

    from .console import json_line
    from ..design.inspection import inspect

    x = inspect(args.dir, design_id=args.design_id, vehicle_index=args.vehicle_index, cycle=args.cycle,
                annual_km=_number("annual-km", args.annual_km))
    d, f = x.design, x.fatigue
    if args.plot is not None:
        from ..report.plots import inspect_figure

        out = _png(args.plot)
        _save(inspect_figure(x), out)
        print(f"wrote {out}", file=sys.stderr)
    if args.json:
        keep = {k: v for k, v in d.items() if isinstance(v, (int, float, str, bool)) or v is None}
        print(json_line({"design": keep, "fatigue": f}))
        return 0
    console = Console()
    console.print(f"design {args.design_id}: [bold]{d['spring_type']}[/], {d['material']}, "
                  f"{'feasible' if d['feasible'] else 'infeasible: ' + d['violations']}")
    t = Table(show_header=False)
    params = _core.spring_parameters(d["spring_type"])
    for k in [*params, "kappa", "theta_max", "theta_limit", "preload_nm", "spring_mass_kg", "rbla_mass_kg",
              "peak_stress_pa", "allowable_stress_pa", "safety_factor", "spring_length_m", "capacity_j",
              "energy_density_j_per_kg", "e_rb_j", "e_la_j", "mpg", "mpg_gain_pct"]:
        v = d[k]
        t.add_row(k, f"{v:.6g}" if isinstance(v, float) else str(v))
    console.print(t)
    c = Table(title="checks (margin: share of the limit over it, <= 0 passes)")
    for col in ("check", "value", "limit", "margin"):
        c.add_column(col)
    for name, value, limit, margin in x.checks.iter_rows():
        c.add_row(name, f"{value:.4g}", f"{limit:.4g}", f"[{'green' if margin <= 0 else 'red'}]{margin:+.3g}[/]")
    console.print(c)
    life = "infinite (below the endurance limit)" if f["damage_per_run"] == 0 else (
        f"{f['life_runs']:,.0f} runs = {f['life_km']:,.0f} km = {f['life_years']:.3g} years at {f['annual_km']:,.0f} km/yr")
    console.print(f"fatigue over {d['cycle']}: {f['counted_cycles']:g} rainflow cycles, peak {f['max_stress_pa'] / 1e6:.1f} MPa, "
                  f"damage {f['damage_per_run']:.3g} per run; life {life}")
    return 0


def cmd_plot(args: argparse.Namespace) -> int:
    """`plot pareto|trace|sensitivity|convergence|fleet|calibration ... -o FILE`: a run's
    pictures (report/plots.py)."""
    from ..report import plots

    out = _png(args.output)
    if args.what in ("trace", "sensitivity"):
        from ..design.inspection import design_and_problem, inspect, sensitivity

        if args.what == "trace":
            fig = plots.trace_figure(inspect(args.dir, design_id=args.design_id, vehicle_index=args.vehicle_index,
                                             cycle=args.cycle))
        else:
            params, p, _ = design_and_problem(args.dir, args.design_id, args.vehicle_index, {"cycle": args.cycle})
            fig = plots.sensitivity_figure(sensitivity(params, p, points=_count_arg("points", args.points)))
    elif args.what == "convergence":
        fig = plots.convergence_figure(args.dir)
    elif args.what == "calibration":
        fig = plots.calibration_figure(args.dir)
    elif args.what == "fleet":
        fig = plots.fleet_figure(args.dir, color=args.color)
    else:
        fig = plots.pareto_figure(args.dir, x=args.x, y=args.y, color=args.color)
    _save(fig, out)
    print(f"wrote {out}")
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    """`report DIR -o report.html`: one self-contained HTML file of the sweep."""
    from ..report.html import write_report

    print(f"wrote {write_report(args.dir, args.output)}")
    return 0


def _png(path: str) -> Path:
    return out_file(path, "-o", (".png", ".svg", ".pdf"))


def _save(fig: Any, out: Path) -> None:
    """Saves to a temporary name and renames: no partial picture is left behind. A name
    the font lacks a glyph for (a user's vehicle or cycle) draws as a box, without a
    warning on a run that succeeded."""
    import warnings

    from ..io.files import atomic

    with atomic(out) as tmp, warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=r"Glyph .* missing from", category=UserWarning)
        fig.savefig(tmp, dpi=120)


def cmd_calibrate(args: argparse.Namespace) -> int:
    """``rbla-sweep calibrate``: fit, print, write the vehicle TOML (and --compare)."""
    from ..calibration.calibrate import calibrate, compare
    from ..calibration.measurements import FIGURES
    from .console import json_line

    if args.figures is not None and not args.from_test_car:
        raise ArgumentError("--figures: picks a test car's figures; give --from-test-car with it")
    if args.from_test_car and args.trace:
        raise ArgumentError("--from-test-car: fits the test car's figures; give it or --trace, not both")
    figures: Any = None
    if args.from_test_car:
        figures = True if args.figures is None else [f.strip() for f in args.figures.split(",") if f.strip()]
        if figures == []:
            raise ArgumentError(f"--figures: empty; give some of {', '.join(FIGURES)}")
    prior = None if args.prior is None else _number("prior", args.prior)
    n = _count_arg("n", args.n)
    out = out_file(args.out, "--out", (".toml",))
    cal = calibrate(args.vehicle, traces=args.trace, columns=args.columns, figures=figures, prior=prior)
    compared = compare(cal, n) if args.compare else None
    cal.write(out)
    if args.json:
        print(json_line({**cal.summary(), "out": str(out), **({"compare": compared} if args.compare else {})}))
    elif not args.quiet:
        _print_calibration(cal, out, compared)
    return 0


def _print_calibration(cal: Any, out: Path, compared: dict[str, Any] | None) -> None:
    from .console import printable

    print(f"{printable(cal.start['name'])}: fitted to {len(cal.measurements)} measurement(s) in {cal.evaluations} evaluations "
          f"(prior {cal.prior:g})")
    print(f"  {'parameter':26s} {'start':>11s} {'fitted':>11s}   range")
    for p in cal.parameters:
        flag = f"  pinned at its {p['at_bound']} bound" if p["at_bound"] else ""
        print(f"  {p['name']:26s} {p['start']:11.5g} {p['fitted']:11.5g}   {p['lo']:g} .. {p['hi']:g}{flag}")
    left = any("left_out_error_pct" in m for m in cal.measurements)
    print(f"  {'measurement':26s} {'before':>8s} {'fitted':>8s}" + ("  fitted on the others" if left else "")
          + "   (predicted / measured - 1)")
    for m in cal.measurements:
        other = f"  {m['left_out_error_pct']:+8.2f}%" if "left_out_error_pct" in m else ""
        curve = (f"   its 10 s windows' rms error {m['start_curve_rms_pct']:.1f}% -> {m['curve_rms_pct']:.1f}%"
                 if "curve_rms_pct" in m else "")
        print(f"  {printable(m['name']) + ' (' + m['quantity'] + ')':26s} {m['start_error_pct']:+7.2f}% {m['error_pct']:+7.2f}%"
              f"{other}{curve}")
    if compared is not None:
        print("  the default grid's best fuel_saved_pct design, under the fleet's calibration and under its own:")
        for label, what in (("fleet", "the fleet's calibration"), ("own", "its own calibration")):
            r = compared[label]
            if r is None:
                print(f"    picked under {what}: no design saves fuel")
                continue
            d = r["design"]
            print(f"    picked under {what}: {d['spring_type']} ({', '.join(f'{k} {v:.4g}' if isinstance(v, float) else f'{k} {v}' for k, v in d.items() if k != 'spring_type')})")
            print(f"      fuel saved {r['fuel_saved_pct_fleet']:.2f} % under the fleet's, {r['fuel_saved_pct_own']:.2f} % under its own")
    print(f"wrote {printable(str(out))} (use it as --vehicle {printable(str(out))})")


def cmd_import_vehicle(args: argparse.Namespace) -> int:
    """``rbla-sweep import-vehicle FILE -o car.toml``: a FASTSim 3 vehicle as a vehicle TOML."""
    from ..problem.fastsim import read_fastsim
    from ..problem.vehicles import save_vehicle

    out = out_file(args.out, "--out", (".toml",))
    v, assumed = read_fastsim(args.file)
    save_vehicle(v, out, "a FASTSim 3 vehicle mapped onto this model by rbla-sweep import-vehicle (rbla_sweep.problem.fastsim);\n"
                         "what the file does not give is its preset's: [source] says what was assumed")
    if not args.quiet:
        from .console import printable

        print(f"wrote {printable(str(out))}; assumed:")
        for line in assumed:
            print(f"  {line}")
    return 0
