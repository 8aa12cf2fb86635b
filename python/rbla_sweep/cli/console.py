"""What a run shows on the terminal: a progress bar on stderr and the run's summary."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ..inputs import count_text

if TYPE_CHECKING:
    from rich.console import Console

__all__ = ["progress", "print_summary", "print_optimize_summary"]


def rate_text(speed: float | None) -> str:
    """A progress bar's rate: whole designs per second, or a dash before there is one."""
    return "– designs/s" if speed is None else f"{speed:,.0f} designs/s"


class progress:
    """A rich progress bar (designs/s, ETA) on stderr, or nothing when quiet."""

    def __init__(self, console: Console, quiet: bool) -> None:
        self.console, self.quiet = console, quiet

    def __enter__(self) -> Callable[[int, int], None] | None:
        if self.quiet:
            return None
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, ProgressColumn, TextColumn, TimeRemainingColumn
        from rich.text import Text

        class Rate(ProgressColumn):
            def render(self, task: Any) -> Text:
                return Text(rate_text(task.speed))

        self.bar = Progress(
            TextColumn("evaluating"), BarColumn(), MofNCompleteColumn(), Rate(), TimeRemainingColumn(),
            console=self.console, transient=True,
        )
        self.bar.__enter__()
        self.task = None

        def update(done: int, total: int) -> None:
            if self.task is None:
                self.task = self.bar.add_task("sweep", total=total)
            self.bar.update(self.task, completed=done)

        return update

    def __exit__(self, *exc: object) -> None:
        if not self.quiet:
            self.bar.__exit__(*exc)  # type: ignore[arg-type]


def printable(text: str) -> str:
    """Text as one line a terminal shows as it is: control characters (escape sequences
    from a hostile file name or header) escaped, newlines too."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def json_line(obj: Any) -> str:
    """``obj`` as one line of valid JSON: NaN and infinities (a design that saves nothing,
    a fatigue life without damage) as null, which JSON has, where Python's json would
    write NaN and Infinity, which it has not."""
    import json
    import math

    def clean(x: Any) -> Any:
        if isinstance(x, float):
            return x if math.isfinite(x) else None
        if isinstance(x, dict):
            return {str(k): clean(v) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [clean(v) for v in x]
        if hasattr(x, "item") and callable(x.item):  # a numpy scalar
            return clean(x.item())
        return x

    return json.dumps(clean(obj), default=str, allow_nan=False)


def _print_problem(console: Console, s: dict[str, Any]) -> None:
    """What a run's summary says of its problem: the cycles it ran, the space, and each
    cycle the vehicle cannot follow throughout."""
    from ..problem.vehicles import shortfall_text

    if s.get("cycles_from") == "the vehicle's duty cycles":
        console.print(f"cycles: {', '.join(s['cycles'])} (the vehicle's duty cycles)")
    if s.get("space") == "sized":
        console.print("space: sized to the vehicle (its package and mass limits, the gears' and rope's strength)")
    for cycle, short in s.get("cannot_follow", {}).items():
        console.print(f"[yellow]warning:[/] {printable(shortfall_text(s.get('vehicle', 'the vehicle'), cycle, short))}")


def print_summary(console: Console, s: dict[str, Any], out: str | None) -> None:
    from rich.table import Table

    _print_problem(console, s)
    console.print(
        f"[bold]{s['designs']:,}[/] designs, [bold]{s['feasible']:,}[/] feasible, "
        f"front [bold]{s['front']:,}[/]; {s['wall_s']:.2f} s, {s['designs_per_s']:,.0f} designs/s"
    )
    failing = {k: v for k, v in s["failing_checks"].items() if v}
    if failing:
        console.print("failing checks: " + ", ".join(f"{k} {v:,}" for k, v in failing.items()))
    first = next(iter(s["best"]), "first objective").rsplit(" (", 1)[0]
    # each objective's best on the front, and what that design gives in every objective
    objectives = [obj.rsplit(" (", 1)[0] for obj in s["best"]]
    t = Table(title="the front's best design in each objective")
    for col in ("best in", "design_id", *objectives):
        t.add_column(col)
    for obj, row in s["best"].items():
        if row:
            t.add_row(obj, str(row["design_id"]), *(f"{row[c]:.4g}" for c in objectives))
    console.print(t)
    types = Table(title=f"by spring type (on front: of the Pareto front; best: in {first})")
    for col in ("spring type", "designs", "feasible", "on front", f"best {first}", "its rbla_mass_kg"):
        types.add_column(col)
    for name, row in s.get("by_type", {}).items():
        best = row["best"] or {}
        value = f"{best[first]:.4g}" if best else "–"
        mass = f"{best['rbla_mass_kg']:.1f}" if best else "–"
        types.add_row(name, f"{row['designs']:,}", f"{row['feasible']:,}", f"{row['front']:,}", value, mass)
    console.print(types)
    if s.get("empty"):
        console.print(f"[yellow]warning:[/] {s['empty']['message']}")
    _print_bounds(console, s)
    if out is not None:
        console.print(f"wrote {out}/designs/ and {out}/pareto.parquet")


def print_optimize_summary(console: Console, s: dict[str, Any], out: str | None) -> None:
    _print_problem(console, s)
    console.print(f"[bold]{s['evaluations']:,}[/] evaluations in {s['wall_s']:.1f} s "
                  f"({s['evaluations_per_s']:,.0f}/s), {s['generations']} generations of {s['population']:,}")
    ph = s["phases_s"]
    console.print(f"time: start {ph['start']:.2f} s, search {ph['search']:.2f} s ({s['search_evaluations_per_s']:,.0f} "
                  f"evaluations/s), polish {ph['polish']:.2f} s, front {ph['front']:.2f} s")
    console.print(f"hypervolume {s['hypervolume_start']:.4g} (start front) -> {s['hypervolume']:.4g} "
                  f"({s['hypervolume_reference']})")
    def value(x: float | None) -> str:
        return "–" if x is None else f"{x:.6g}"

    for c in s["best"]:
        name = c.rsplit(" (", 1)[0]
        start, end = (None if s[k][c] is None else s[k][c][name] for k in ("best_start", "best"))
        console.print(f"best {c}: {value(start)} -> {value(end)}")
    for p in s.get("polish", []):
        end = f"{p['end']:.6g}" if p["end"] is not None else "no feasible iterate"
        steps = "".join(f"; stepped to {k} = {v}" for step in p.get("steps", []) for k, v in step.items())
        console.print(f"polish {p['subspace']}: {p['start']:.6g} -> {end}{steps}; active checks: "
                      f"{', '.join(p['active_checks']) or 'none'}; binding bounds: {', '.join(p['binding_bounds']) or 'none'}")
    h = s.get("headline")
    if h:
        islands = ", ".join(value(i["polished"]) for i in h["islands"])
        spread = "–" if h["spread_pct"] is None else f"{h['spread_pct']:.2g} %"
        since = ", ".join(f"{i['since_improvement']:,}" for i in h["islands"])
        console.print(f"best {h['objective']} of {len(h['islands'])} independent searches of {h['subspace']}, each polished: "
                      f"{islands} (spread {spread}; evaluations since each last improved: {since})")
        if h["converged"]:
            console.print(f"converged: within {h['tolerance_pct']:g} %")
        else:
            console.print(f"[yellow]warning:[/] {h['message']}")
    _print_bounds(console, s)
    wrote = f"; wrote {out}/optimized.parquet and {out}/history.parquet" if out is not None else ""
    console.print(f"front {s['front_start']} -> {s['front']} designs{wrote}")


def print_fleet_summary(console: Console, s: dict[str, Any], out: str | None) -> None:
    """A fleet run: how many vehicles, those that gain most, the rows skipped and why."""
    from rich.table import Table

    console.print(f"{s['vehicles']:,} vehicles, {s['evaluations_per_vehicle']:,} evaluations each (seed {s['seed']}); "
                  f"{s['skipped']:,} rows skipped")
    if s["gain_most"]:
        first = s["saving"]
        objective, sense = s["objective"]
        whose = "" if objective == first else f" (by their best {objective} ({sense}) design)"
        t = Table(title=f"the vehicles that gain most{whose}")
        for col in ("vehicle", first, "rbla_mass_kg"):
            t.add_column(col)
        for b in s["gain_most"]:
            t.add_row(printable(b["vehicle"]), f"{b[first]:.4g}", f"{b['rbla_mass_kg']:.1f}")
        console.print(t)
    if s.get("judged"):  # each vehicle's headline answer: within the tolerance across its independent searches
        left = s["judged"] - s["converged"]
        more = f"; the other {left:,}: --evals {count_text(2 * s['evaluations_per_vehicle'])}" if left else ""
        console.print(f"{s['converged']:,} of {s['judged']:,} vehicles' answers converged (fleet.parquet: converged, "
                      f"spread_pct){more}")
    for row in s.get("skipped_rows", [])[:5]:
        console.print(f"skipped row {row['row']} ({printable(row['name'])}): {printable(row['reason'])}")
    if s["skipped"] > 5:
        console.print(f"... and {s['skipped'] - 5:,} more (fleet.parquet's metadata lists them)")
    if out:
        console.print(f"wrote {printable(str(out))}/fleet.parquet and {printable(str(out))}/fronts/")


def _print_bounds(console: Console, s: dict[str, Any]) -> None:
    """The best designs on a bound of the space (``summary["bounds"]``), and the checks
    that stop them."""
    from ..space.bounds import warnings

    for message in warnings(s.get("bounds", {})):
        console.print(f"[yellow]warning:[/] {message}")
    for objective, r in s.get("bounds", {}).items():
        if r and r["too_coarse"]:
            names = ", ".join(e["parameter"] for e in r["too_coarse"])
            console.print(f"the best {objective} design sits on a dimension of two levels ({names}): too coarse to tell "
                          "whether it is on a bound")
        if r and r["binding_checks"]:
            checks = ", ".join(f"{c['check']} ({c['value']:.4g} of {c['limit']:.4g})" for c in r["binding_checks"])
            console.print(f"the best {objective} design is held by: {checks}")
        if r and r.get("at_vehicle_limits"):
            own = ", ".join(f"{e['limit']} ({e['parameter']} {e['value']:.4g})" for e in r["at_vehicle_limits"])
            console.print(f"the best {objective} design is stopped by the vehicle's own limits: {own}")
