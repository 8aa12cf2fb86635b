"""The `rbla-sweep` command line: a thin layer over the Python API."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..faults import point

point("import")  # before the heavy imports: where a signal at a command's first instant lands
from .. import __version__, _core, defaults  # noqa: E402
from .._core import ArgumentError, RblaError  # noqa: E402
from ..calibration.calibrate import MAX_PRIOR, PRIOR  # noqa: E402
from .commands import (cmd_calibrate, cmd_fleet, cmd_import_vehicle, cmd_inspect, cmd_optimize, cmd_plot,  # noqa: E402
                       cmd_report, cmd_sweep)
from .console import printable  # noqa: E402
from ..io.files import set_command  # noqa: E402
from .signals import Terminated, catch_sigterm, stopped  # noqa: E402
from ..design.designs import THESIS_DESIGN, evaluate_design  # noqa: E402
from ..problem.problem import MODELS, STRESS_MODELS  # noqa: E402
from ..space.dimensions import SPRING_TYPES  # noqa: E402


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args: object, **kwargs: object) -> None:
        # no prefixes of options: "--vehicle" must not be taken for fleet's "--vehicles"
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)  # type: ignore[arg-type]

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"rbla-sweep: error: {message}\n")


def _cmd_cycles(args: argparse.Namespace) -> int:
    from ..problem.cycles import cycle_table

    print(f"{'cycle':24s} {'kind':10s} {'samples':>7s} {'step':>6s} {'duration':>9s} {'distance':>9s} "
          f"{'stops':>5s} {'braking KE':>13s}")
    for r in cycle_table().iter_rows(named=True):
        cold = "  cold start" if r["cold_start"] else ""
        print(f"{r['name']:24s} {r['kind']:10s} {r['samples']:7d} {r['step_s']:5.1f}s {r['duration_s']:7.0f} s "
              f"{r['distance_km']:6.2f} km {r['stops']:5d} {r['braking_j_per_kg_km']:5.0f} J/kg/km{cold}")
    return 0


def _cmd_vehicles(args: argparse.Namespace) -> int:
    from ..problem.vehicles import baseline, vehicle, vehicles

    for name in vehicles():
        v = vehicle(name)
        city, highway = baseline(v, "udds"), baseline(v, "hwfet")
        print(
            f"{name:14s} {v['mass_kg']:8.1f} kg  r_w {v['wheel_radius_m']:.3f} m  C_d A "
            f"{v['drag_coefficient'] * v['frontal_area_m2']:.2f} m2  C_rr {v['rolling_resistance']:.3f}  "
            f"physical model {city['mpg']:.1f} mpg UDDS, {highway['mpg']:.1f} mpg HWFET  "
            f"(thesis metric base {v['base_mpg']:.1f} mpg)"
        )
    print(f"default vehicle: {defaults.VEHICLE} (a measured car; --test-cars lists them all, "
          "--vehicle testcar:MAKE MODEL picks one)")
    if args.test_cars:
        from ..problem.car_list import error_table, test_car_errors

        errors = test_car_errors()
        print("\nEPA Test Car List (MY2022, unadjusted, shipped): physical model against measured mpg")
        for r in errors.iter_rows(named=True):
            car = f"  {r['make'] + ' ' + r['model']:40s} {r['test_vehicle_id']:10s} {r['cycle']:6s} measured {r['measured_mpg']:5.1f}"
            if r["skipped"] is not None:
                print(f"{car} skipped: {r['skipped'].split(': ', 1)[-1]}")
            else:
                print(f"{car} predicted {r['predicted_mpg']:5.1f} ({r['error_pct']:+5.1f}%)")
        for r in error_table(errors).iter_rows(named=True):
            print(f"{r['cycle']:6s} {r['cars']:4d} cars: median error {r['median_error_pct']:+5.1f}%, median |error| "
                  f"{r['median_abs_error_pct']:4.1f}%, 90th percentile |error| {r['p90_abs_error_pct']:4.1f}%")
    if args.keys:
        from ..problem.vehicles import COMPONENTS, RECORDS

        print("keys of a vehicle file (preset = NAME to start from, then any; a component's keys in its")
        print("table or flat):")
        print("  the vehicle: name, preset, duty_cycles")
        for component, keys in COMPONENTS.items():
            print(f"  [{component}]: " + ", ".join(keys))
        print("  records kept, not used: " + ", ".join(f"[{r}]" for r in RECORDS))
    return 0


def _cmd_materials(args: argparse.Namespace) -> int:
    from ..space.dimensions import SIZED_ONLY, materials_for

    for m in _core.material_table():
        size = f"{m['size_min_m'] * 1e3:g}-{m['size_max_m'] * 1e3:g} mm"
        if m["kind"] == "wire":
            strength = " ".join(f"S_ut={a:g}/d^{k:g} MPa (d<={hi:g} mm)" for hi, a, k in m["strength_pieces"])
        else:
            strength = (f"strain {m['static_strain']:g} static, {m['fatigue_strain']:g} fatigue, "
                        f"hysteresis {m['hysteresis_loss']:.0%}")
        types = ", ".join(t for t in SPRING_TYPES if m["name"] in materials_for(t, sized=True))
        if m["name"] in SIZED_ONLY:
            types += "; --space sized only"
        print(f"{m['name']:22s} E {m['youngs_modulus_pa'] / 1e9:7.4g} GPa  rho {m['density_kgm3']:5.0f} kg/m3  "
              f"{size:12s} cost {m['relative_cost']:4.1f}  {strength}  [{types}]")
    return 0


def _cmd_columns(args: argparse.Namespace) -> int:
    from ..io.columns import FILE_COLUMNS, KINDS, dictionary, markdown

    if args.markdown:
        print(markdown(), end="")
        return 0
    for kind, title in KINDS.items():
        print(f"{title}:")
        for c in dictionary():
            if c["kind"] == kind:
                note = "  [physical model]" if c["physical_only"] else ""
                print(f"  {c['name']:28s} {c['unit'] or '-':9s} {c['meaning']}{note}")
    for file, cols in FILE_COLUMNS.items():  # a search's and a fleet's own
        print(f"{file}:")
        for name, unit, meaning in cols:
            print(f"  {name:28s} {unit:9s} {meaning}")
    return 0


def _cmd_simulate(args: argparse.Namespace) -> int:
    if args.design == "thesis" and args.spring_type is not None:
        raise ArgumentError("--spring-type: the thesis' design is an extension spring (give one of --design thesis "
                            "and --spring-type)")
    design = THESIS_DESIGN if args.design == "thesis" else {"spring_type": args.spring_type or "extension"}
    r = evaluate_design(design, cycle=args.cycle, vehicle=args.vehicle, policy=args.policy, model=args.model,
                        stress_model=args.stress_model)
    keys = ["spring_type", "cycle", "vehicle", "kappa", "theta_max", "theta_limit", "rbla_mass_kg", "spring_mass_kg",
            "peak_stress_pa", "allowable_stress_pa", "energy_density_j_per_kg", "e_rb_j", "e_la_j", "gain", "mpg",
            "mpg_gain_pct", "feasible", "violations"]
    if args.model == "physical":
        keys[-2:-2] = ["e_la_net_j", "clutch_loss_j", "phys_mpg", "fuel_l_per_100km", "fuel_saved_pct"]
    for k in keys:
        v = r[k]
        print(f"{k:16s} {v:.6g}" if isinstance(v, float) else f"{k:16s} {v}")
    return 0


def _run_options(g: argparse.ArgumentParser, vehicle: bool = True, out: str = "rbla-out") -> None:
    """The options every run takes: the problem (cycle, vehicle unless a fleet's, model,
    space, objectives), the output folder, --spec (not a fleet's), and how much it says."""
    if vehicle:
        g.add_argument("--spec", default=None, metavar="SWEEP.toml", help="settings and params from a TOML file; flags override it")
    g.add_argument("--out", default=out, help=f"output folder (default ./{out})")
    g.add_argument("--overwrite", action="store_true",
                   help="replace another kind of run's finished results in --out (refused without it)")
    g.add_argument("--cycle", default=None, help=f"built-in name or PATH.csv, or several separated by commas (default: the vehicle's duty cycles, else {defaults.CYCLE})")
    if vehicle:
        g.add_argument("--vehicle", default=None,
                       help=f"preset name, PATH.toml or testcar:MAKE MODEL|ROW (default {defaults.VEHICLE!r})")
    g.add_argument("--model", default=None, choices=list(MODELS),
                   help="physical (road load, losses, fuel model; default) or thesis (no road load, lossless, thesis mpg)")
    g.add_argument("--policy", default=None, choices=["lockup", "ideal"],
                   help="the clutches: lockup (the thesis', locked or open; default) or ideal (lossless modulation, an upper bound)")
    g.add_argument("--stress-model", default=None, choices=list(STRESS_MODELS),
                   help="allowable stress: thesis (500 MPa), static, material (static and fatigue; default)")
    g.add_argument("--safety-factor", default=None, help="design factor on every stress limit (default 1)")
    g.add_argument("--space", default=None, choices=["thesis", "sized"],
                   help="the design space: sized to the vehicle and its cycles (its package, mass and axle limits, "
                        "the gears' and rope's strength; default under the physical model) or thesis (the thesis' "
                        "ranges and bounds; default under the thesis model)")
    g.add_argument("--param", action="append", default=[], metavar="NAME=SPEC",
                   help="narrow, widen or fix a dimension: NAME=LO:HI[:N], NAME=VALUE or NAME=A,B,C")
    g.add_argument("--objectives", default=None,
                   help="COL:max|min,... (default: the model's saving, fuel_saved_pct:max under the physical model "
                        "(fuel_saved_pct_combined:max over udds and hwfet) or mpg_gain_pct:max under the thesis "
                        "model, then rbla_mass_kg:min,spring_length_m:min)")
    g.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    g.add_argument("--json", action="store_true", help="print the summary as one JSON line")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="rbla-sweep", description="Design sweeps of spring regenerative brake / launch assist mechanisms.")
    p.add_argument("--version", action="version", version=f"rbla-sweep {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    _listings(sub)
    _runs(sub)
    _readers(sub)
    _vehicle_tools(sub)
    return p


def _listings(sub: Any) -> None:
    """The commands that list what the package ships: cycles, vehicles, materials, columns."""
    c = sub.add_parser("cycles", help="list the built-in drive cycles")
    c.set_defaults(func=_cmd_cycles)
    v = sub.add_parser("vehicles", help="list the vehicle presets")
    v.add_argument("--keys", action="store_true", help="also list the keys a vehicle TOML file may set")
    v.add_argument("--test-cars", action="store_true",
                   help="also each car of the shipped EPA Test Car List: predicted against measured mpg")
    v.set_defaults(func=_cmd_vehicles)
    m = sub.add_parser("materials", help="list the spring materials and the types they suit")
    m.set_defaults(func=_cmd_materials)
    co = sub.add_parser("columns", help="every output column with its unit and meaning")
    co.add_argument("--markdown", action="store_true", help="as Markdown (the text of docs/COLUMNS.md)")
    co.set_defaults(func=_cmd_columns)


def _runs(sub: Any) -> None:
    """The commands that run: grid, sample, optimize, fleet."""
    for name, help_text in (
        ("grid", "evaluate a full-factorial grid of about N designs"),
        ("sample", "evaluate a space-filling sample of N designs (sobol, lhs or random)"),
    ):
        g = sub.add_parser(name, help=help_text)
        g.add_argument("--n", default=None, help="how many designs (default 1e6; a grid comes within 10%%)")
        if name == "sample":
            g.add_argument("--method", default=None, choices=["sobol", "lhs", "random"],
                           help="Owen-scrambled Sobol (default), Latin hypercube or uniform random")
            g.add_argument("--seed", default=None, help="the sample's seed: the same seed, the same designs (default 0)")
        else:
            g.set_defaults(method=None, seed=None)
        _run_options(g)
        g.add_argument("--keep", default=None, choices=["all", "feasible", "pareto"],
                       help="which rows go to DIR/designs/ (default all)")
        g.add_argument("--workers", default=None,
                       help="run on a local Dask cluster of N worker processes (one thread each)")
        g.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                       help="run on an existing Dask cluster (--out must be storage the workers share)")
        g.add_argument("--shard-size", default=None,
                       help="designs per Dask task (default 1048576); rows go to DIR/designs/part-*.parquet")
        g.add_argument("--resume", action="store_true",
                       help="Dask runs: skip the shards whose parts exist and belong to this run")
        g.set_defaults(func=cmd_sweep)
    o = sub.add_parser("optimize", help="search beyond a sweep's grid: a constrained multi-objective search")
    o.add_argument("--from", dest="start", default=None, metavar="DIR", help="start from a sweep's front (default: a Sobol sample)")
    o.add_argument("--evals", default=None, help="evaluations in all, the start sample included (default 1e5)")
    o.add_argument("--seed", default=None, help="the search's seed: the same seed, the same answer (default 0)")
    o.add_argument("--algorithm", default="nsga2", choices=["nsga2", "pymoo-nsga2", "pymoo-nsga3"],
                   help="nsga2 (on arrays; default), or pymoo's NSGA2 or NSGA3 through ask/tell")
    _run_options(o, out="rbla-optimize")
    o.set_defaults(func=cmd_optimize, n=None, method=None, keep=None)
    f = sub.add_parser("fleet", help="which vehicles gain most: an optimize of each vehicle of a fleet")
    f.add_argument("--vehicles", default="presets", metavar="presets|testcars|FILE.csv|NAME,NAME,...",
                   help="the fleet: every preset (default), every buildable car of the shipped Test Car List, "
                        "a file in its format, or vehicle names (presets, testcar:..., PATH.toml)")
    f.add_argument("--evals", default=None, help="evaluations per vehicle (default 1e5)")
    f.add_argument("--seed", default=None, help="the same for every vehicle (default 0)")
    f.add_argument("--resume", action="store_true", help="read the fronts already written for the same settings")
    f.add_argument("--workers", default=None, help="run on a local Dask cluster of N worker processes, a vehicle a task")
    f.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                   help="run on an existing Dask cluster (--out must be storage the driver can write)")
    f.add_argument("--vehicle", dest="one_vehicle", default=None, help=argparse.SUPPRESS)  # refused: cmd_fleet
    _run_options(f, vehicle=False, out="rbla-fleet")
    f.set_defaults(func=cmd_fleet, n=None, method=None, keep=None, spec=None, vehicle=None)


def _readers(sub: Any) -> None:
    """The commands that read a finished run: inspect, plot, report."""
    i = sub.add_parser("inspect", help="one design of a sweep, a search or a fleet in detail, with its fatigue life")
    i.add_argument("dir", help="a sweep's, a search's or a fleet's output folder")
    i.add_argument("--design-id", type=int, required=True, help="the design_id of the row")
    i.add_argument("--vehicle-index", type=int, default=None,
                   help="in a fleet's folder: the vehicle whose front holds the design (fleet.parquet's vehicle_index)")
    i.add_argument("--cycle", default=None, help="built-in name or PATH.csv (default: the run's cycle)")
    i.add_argument("--annual-km", default="20000", help="annual mileage for the life in years (default 20000)")
    i.add_argument("--json", action="store_true", help="print the figures and fatigue as one JSON line")
    i.add_argument("--plot", default=None, metavar="FILE.png",
                   help="also draw its speed, wind-up and modes, energies and a two-minute zoom")
    i.set_defaults(func=cmd_inspect)
    pl_ = sub.add_parser("plot", help="draw a run's results: its front, one design, a search's convergence, a fleet, a fit")
    what = pl_.add_subparsers(dest="what", required=True, parser_class=_Parser)
    pp = what.add_parser("pareto", help="the Pareto front over the feasible designs, by spring type")
    pp.add_argument("dir", help="a sweep's output folder")
    pp.add_argument("-o", "--output", default="front.png", help="PNG, SVG or PDF file (default front.png)")
    pp.add_argument("--x", default="rbla_mass_kg", help="x column (default rbla_mass_kg)")
    pp.add_argument("--y", default=None, help="y column (default: the run's first objective)")
    pp.add_argument("--color", default=None,
                    help="colour by this column (default: the run's third objective as a scale, else spring_type)")
    pp.set_defaults(func=cmd_plot)
    pt = what.add_parser("trace", help="one design over its cycle: speed, spring energy, fuel power with and without it")
    ps = what.add_parser("sensitivity", help="the saving against each parameter around one design, one at a time")
    for q, name in ((pt, "trace"), (ps, "sensitivity")):
        q.add_argument("dir", help="a sweep's, a search's or a fleet's output folder")
        q.add_argument("--design-id", type=int, required=True, help="the design_id of the row")
        q.add_argument("--vehicle-index", type=int, default=None, help="in a fleet's folder: the vehicle whose front holds it")
        q.add_argument("--cycle", default=None, help="built-in name or PATH.csv (default: the run's first cycle)")
        q.add_argument("-o", "--output", default=f"{name}.png", help=f"PNG, SVG or PDF file (default {name}.png)")
        q.set_defaults(func=cmd_plot)
    ps.add_argument("--points", default="15", help="designs along each parameter's range (default 15)")
    pc = what.add_parser("convergence", help="a search's best of each objective and hypervolume against evaluations")
    pc.add_argument("dir", help="an optimize run's output folder")
    pc.add_argument("-o", "--output", default="convergence.png", help="PNG, SVG or PDF file (default convergence.png)")
    pc.set_defaults(func=cmd_plot)
    pk = what.add_parser("calibration", help="a calibrated vehicle's errors before and after its fit")
    pk.add_argument("dir", metavar="car.toml", help="a vehicle TOML rbla-sweep calibrate wrote")
    pk.add_argument("-o", "--output", default="calibration.png", help="PNG, SVG or PDF file (default calibration.png)")
    pk.set_defaults(func=cmd_plot)
    pf = what.add_parser("fleet", help="each vehicle's best saving against its weight and its cycles' braking energy")
    pf.add_argument("dir", help="a fleet's output folder")
    pf.add_argument("-o", "--output", default="fleet.png", help="PNG, SVG or PDF file (default fleet.png)")
    pf.add_argument("--color", default="vehicle_class", help="colour by this column (default vehicle_class)")
    pf.set_defaults(func=cmd_plot)
    rp = sub.add_parser("report", help="one self-contained HTML report of a sweep (works offline)")
    rp.add_argument("dir", help="a sweep's output folder")
    rp.add_argument("-o", "--output", default="report.html", help="HTML file (default report.html)")
    rp.set_defaults(func=cmd_report)


def _vehicle_tools(sub: Any) -> None:
    """The commands of one vehicle: calibrate, import-vehicle, simulate."""
    ca = sub.add_parser("calibrate", help="fit a vehicle's fuel model to its own measured traces or test figures")
    ca.add_argument("--vehicle", default=None,
                    help=f"preset name, PATH.toml or testcar:MAKE MODEL|ROW|FILE.csv:ROW (default {defaults.VEHICLE!r})")
    ca.add_argument("--trace", action="append", default=[], metavar="FILE.csv",
                    help="a measured trace: time, speed and fuel flow per sample (give it again for more)")
    ca.add_argument("--columns", default=None, metavar="MAP",
                    help="the traces' column names to time_s, speed_mps|speed_kmh|speed_mph and fuel_ccps|fuel_gps: "
                         "'Time[s]=time_s,Dyno_Spd[mph]=speed_mph,Eng_FuelFlow_Direct_DI[ccps]=fuel_ccps' "
                         "(ANL D3's names are recognised without it)")
    ca.add_argument("--from-test-car", action="store_true",
                    help="fit to the test car's own measured figures (--vehicle testcar:...) instead of traces")
    ca.add_argument("--figures", default=None, metavar="LIST",
                    help="with --from-test-car: some of bag1,bag2,bag3,hwfet,us06 (default every one its row has)")
    ca.add_argument("--prior", default=None,
                    help=f"weight of the pull towards the starting values, 0 to {MAX_PRIOR:g} (default {PRIOR['trace']:g} for traces, "
                         f"{PRIOR['figure']:g} for figures)")
    ca.add_argument("--out", default="calibrated.toml", help="the vehicle TOML to write (default ./calibrated.toml)")
    ca.add_argument("--compare", action="store_true",
                    help="also the default grid's best design under the fleet's calibration and under its own")
    ca.add_argument("--n", default="1e6", help="designs in each --compare grid (default 1e6)")
    ca.add_argument("--quiet", action="store_true", help="print nothing but errors")
    ca.add_argument("--json", action="store_true", help="print the fit as one JSON line")
    ca.set_defaults(func=cmd_calibrate)
    iv = sub.add_parser("import-vehicle", help="a FASTSim 3 vehicle file as a vehicle TOML every command takes")
    iv.add_argument("file", help="a FASTSim 3 vehicle file (YAML); --vehicle fastsim:FILE takes it directly")
    iv.add_argument("-o", "--out", required=True, help="the vehicle TOML to write")
    iv.add_argument("--quiet", action="store_true", help="print nothing but errors")
    iv.set_defaults(func=cmd_import_vehicle)
    s = sub.add_parser("simulate", help="simulate a type's default design, or the thesis' printed one, over a cycle")
    s.add_argument("--cycle", default=defaults.CYCLE, help=f"built-in name or PATH.csv (default {defaults.CYCLE})")
    s.add_argument("--vehicle", default=defaults.VEHICLE, help=f"as for grid (default {defaults.VEHICLE!r})")
    s.add_argument("--policy", default=defaults.POLICY, choices=["lockup", "ideal"],
                   help=f"lockup (the thesis' clutches, locked or open) or ideal (lossless modulation, an upper "
                        f"bound; default {defaults.POLICY})")
    s.add_argument("--model", default=defaults.MODEL, choices=list(MODELS),
                   help=f"physical or thesis, as for grid (default {defaults.MODEL})")
    s.add_argument("--spring-type", default=None, choices=list(SPRING_TYPES),
                   help="the type's default design (rbla_sweep.DEFAULT_DESIGNS); default extension")
    s.add_argument("--design", default="default", choices=["default", "thesis"],
                   help="thesis: the thesis' optimum as printed (rbla_sweep.THESIS_DESIGN, Table 5.1)")
    s.add_argument("--stress-model", default=defaults.STRESS_MODEL, choices=list(STRESS_MODELS),
                   help="allowable stress: thesis (the thesis' checks exactly), static, material (default)")
    s.set_defaults(func=_cmd_simulate)


def reference() -> str:
    """Every command and option as the parser has them, as Markdown: docs/cli.md's
    reference section is this text (a test holds them equal)."""
    def options(parser: argparse.ArgumentParser) -> list[str]:
        rows = ["| option | what |", "|---|---|"]
        for a in parser._actions:
            if a.help == argparse.SUPPRESS or isinstance(a, (argparse._HelpAction, argparse._SubParsersAction)):
                continue
            name = ", ".join(a.option_strings) or a.dest.upper()
            text = (a.help or "").replace("%%", "%")
            if a.choices:
                text += f" (one of: {', '.join(map(str, a.choices))})"
            rows.append(f"| `{name}` | {text.replace('|', chr(92) + '|')} |")
        return rows if len(rows) > 2 else []

    def commands(parser: argparse.ArgumentParser, prefix: str) -> list[str]:
        out: list[str] = []
        for a in parser._actions:
            if isinstance(a, argparse._SubParsersAction):
                helps = {c.dest: c.help for c in a._choices_actions}
                for name, sub in a.choices.items():
                    table = options(sub)
                    out += [f"### `{prefix} {name}`", "", helps.get(name) or "", "", *table, *([""] if table else [])]
                    out += commands(sub, f"{prefix} {name}")
        return out

    return "\n".join(["## Every command and option", "",
                      "Generated from the parser (`rbla_sweep.cli.parser.reference()`); `rbla-sweep COMMAND --help` says the same.",
                      "", *commands(build_parser(), "rbla-sweep")]).rstrip() + "\n"


def main(argv: list[str] | None = None) -> int:
    catch_sigterm()  # (again: ``python -m rbla_sweep.cli.parser`` starts here)
    args = build_parser().parse_args(argv)
    set_command(sys.argv[1:] if argv is None else argv)  # what a run's metadata records
    for flag in ("out", "spec"):
        if getattr(args, flag, None) == "":
            print(f"rbla-sweep: error: --{flag}: empty", file=sys.stderr)
            return 2
    try:
        return int(args.func(args))
    except RblaError as e:
        print(f"rbla-sweep: error: {printable(str(e))}", file=sys.stderr)
        return 2
    except (KeyboardInterrupt, Terminated) as e:
        return stopped(e)
    except BrokenPipeError:  # the reader went away (`| head`): stop quietly, as cat does
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except OSError as e:  # a full disk, a read-only folder, a directory where a file goes
        where = f" {e.filename}" if getattr(e, "filename", None) else ""
        print(f"rbla-sweep: error: cannot write{printable(str(where))}: {e.strerror or e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
