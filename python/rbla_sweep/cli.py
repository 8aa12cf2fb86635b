"""The `rbla-sweep` command line: a thin layer over the Python API."""

from __future__ import annotations

import argparse
import sys

from . import __version__
from ._core import RblaError
from .cycles import cycles
from .design import DEFAULT_DESIGN, evaluate_design


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"rbla-sweep: error: {message}\n")


def _cmd_cycles(args: argparse.Namespace) -> int:
    from .cycles import Cycle

    for name in cycles():
        c = Cycle.builtin(name)
        print(f"{name:14s} {len(c):5d} samples {c.duration_s:6.0f} s {c.distance_m / 1000:7.3f} km")
    return 0


def _cmd_simulate(args: argparse.Namespace) -> int:
    r = evaluate_design(DEFAULT_DESIGN, cycle=args.cycle, vehicle=args.vehicle, policy=args.policy)
    for k in ("cycle", "vehicle", "kappa", "theta_max", "rbla_mass_kg", "e_rb_j", "e_la_j", "gain", "mpg", "mpg_gain_pct", "feasible", "violations"):
        v = r[k]
        print(f"{k:14s} {v:.6g}" if isinstance(v, float) else f"{k:14s} {v}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="rbla-sweep", description="Design sweeps of spring regenerative brake / launch assist mechanisms.")
    p.add_argument("--version", action="version", version=f"rbla-sweep {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    c = sub.add_parser("cycles", help="list the built-in drive cycles")
    c.set_defaults(func=_cmd_cycles)
    s = sub.add_parser("simulate", help="simulate the default design over a cycle")
    s.add_argument("--cycle", default="udds", help="built-in name or PATH.csv (default udds)")
    s.add_argument("--vehicle", default="thesis-sedan")
    s.add_argument("--policy", default="lockup", choices=["lockup", "ideal"])
    s.set_defaults(func=_cmd_simulate)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except RblaError as e:
        print(f"rbla-sweep: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("rbla-sweep: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
