"""A self-contained HTML report of a sweep: the run's metadata and summary, an interactive
Pareto front (Plotly, its JavaScript inlined: nothing is fetched when the file is opened;
hover shows a design's parameters, a click selects it into the detail view), the front as
a table sortable by any column, and the pictures of the best design per objective.

Plotly is the choice because it can write its whole library into the page (one ~4.8 MB
file that works offline, in an e-mail or an archive) and has click and hover events on
scatter points without a server; Vega-Altair inlines too but needs three scripts and a
vega-embed wrapper for the same."""

from __future__ import annotations

import base64
import html
import io
import json
import math
import re
from pathlib import Path
from typing import Any

import polars as pl

from .._core import ArgumentError
from ..search.fleet import ranked_by
from ..design.inspection import inspect
from ..io.files import atomic, check_complete, front_file, read_metadata
from .plots import convergence_figure, inspect_figure, trace_figure
from ..space.dimensions import SPRING_TYPES

__all__ = ["report_html", "fleet_report_html", "write_report"]

_TABLE_COLUMNS = ["design_id", "spring_type", "material", "n_springs", "mpg_gain_pct", "fuel_saved_pct", "rbla_mass_kg",
                  "spring_mass_kg", "spring_length_m", "kappa", "theta_max", "ratio_rb", "ratio_la", "e_la_j",
                  "safety_factor", "fatigue_life_km"]


def _png(fig: Any) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=80)
    return base64.b64encode(buf.getvalue()).decode()


def _name(row: dict) -> str:
    """How the report names a design: its sweep index, or where an optimize run found it."""
    if row.get("design_id") is not None:
        return f"design {row['design_id']}"
    return f"{row.get('origin', 'searched')} design, generation {row.get('generation')}"


def report_html(folder: str | Path) -> str:
    """The report of the sweep in ``folder`` as one HTML string."""
    import matplotlib.pyplot as plt
    from plotly.offline import get_plotlyjs

    folder = Path(folder)
    pareto = front_file(folder)  # a sweep's front or an optimize run's refined front
    front = pl.read_parquet(pareto)
    meta, summary = read_metadata(pareto), read_metadata(pareto, "summary")
    objs = [tuple(o) for o in meta.get("objectives", [])]
    x_col = "rbla_mass_kg"
    y_col = objs[0][0] if objs else "mpg_gain_pct"
    # the table's columns: those of the run (the physical ones are all null in the thesis model)
    cols = [c for c in _TABLE_COLUMNS if c in front.columns and (front.height == 0 or front[c].null_count() < front.height)]
    if y_col not in cols:
        cols.insert(4, y_col)
    if "origin" in front.columns:  # an optimize run's front: where each design came from
        cols[1:1] = ["origin", "generation"]
    rows = [{"key": i, **_finite(r)} for i, r in enumerate(front.select(cols).to_dicts())]  # an infinite life: null
    traces = []
    for t in SPRING_TYPES:
        mine = [r for r in rows if r["spring_type"] == t]
        if mine:
            traces.append({"type": "scatter", "mode": "markers", "name": t,
                           "x": [r[x_col] for r in mine], "y": [r[y_col] for r in mine],
                           "customdata": [r["key"] for r in mine],
                           "text": [f"{html.escape(_name(r))}<br>{t}, {html.escape(str(r['material']))}" for r in mine],
                           "hovertemplate": "%{text}<br>" + html.escape(x_col) + " %{x:.4g}<br>" + html.escape(y_col)
                                            + " %{y:.4g}<extra></extra>",
                           "marker": {"size": 8, "line": {"width": 0.5, "color": "#333"}}})
    layout = {"xaxis": {"title": {"text": html.escape(x_col)}}, "yaxis": {"title": {"text": html.escape(y_col)}},
              "hovermode": "closest",
              "margin": {"t": 30}, "height": 480}
    pictures = []
    for objective, row in summary.get("best", {}).items():
        if not isinstance(row, dict) or row.get("design_id") is None:  # none on an empty front
            continue
        x = inspect(folder, design_id=int(row["design_id"]))
        # its behaviour, and where the physical model burns fuel, its fuel with and without it
        for fig in (inspect_figure(x), *((trace_figure(x),) if x.fuel is not None else ())):
            pictures.append((f"best in {objective}: design {row['design_id']}", _png(fig)))
            plt.close(fig)
    if (folder / "history.parquet").exists():  # a search: how it converged
        fig = convergence_figure(folder)
        pictures.append(("the search's convergence", _png(fig)))
        plt.close(fig)
    replacements = {
        "@TITLE@": html.escape(f"rbla-sweep report: {folder.name}"),
        "@PLOTLY@": get_plotlyjs(),
        "@META@": html.escape(json.dumps(meta, indent=1, default=str)),
        "@SUMMARY@": _summary_table(summary, meta),
        "@DATA@": _json({"traces": traces, "layout": layout, "rows": rows, "columns": cols, "id": "design_id"}),
        "@PICTURES@": "<h2>The best design per objective</h2>" + "\n".join(
            f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{png}"><figcaption>'
            f"{html.escape(caption)}</figcaption></figure>" for caption, png in pictures),
        "@H_PLOT@": "Pareto front", "@H_DETAIL@": "Selected design", "@H_TABLE@": "The front, sortable",
    }
    return _fill(replacements)


_FLEET_COLUMNS = ["vehicle_index", "vehicle", "make", "model", "vehicle_class", "test_weight_kg", "measured_udds_mpg",
                  "baseline_mpg", "braking_j_per_km", "cycles", "spring_type", "material", "rbla_mass_kg",
                  "recovered_share", "knee_saved_per_kg", "front"]


def _finite(row: dict[str, Any]) -> dict[str, Any]:
    # JSON has no NaN or infinity: a non-finite figure shows as null
    return {k: (v if not isinstance(v, float) or math.isfinite(v) else None) for k, v in row.items()}


def fleet_report_html(folder: str | Path) -> str:
    """The report of the fleet in ``folder`` as one HTML string: each vehicle's best saving
    against its test weight and against the braking energy per km its cycles offer, by
    class; the table of vehicles, sortable; a click on a vehicle draws its front."""
    from plotly.offline import get_plotlyjs

    folder = Path(folder)
    check_complete(folder)
    path = folder / "fleet.parquet"
    table, meta, summary = pl.read_parquet(path), read_metadata(path), read_metadata(path, "summary")
    first = ranked_by(table)
    cols = [c for c in _FLEET_COLUMNS if c in table.columns]
    if first not in cols:
        cols.insert(cols.index("rbla_mass_kg") if "rbla_mass_kg" in cols else len(cols), first)
    rows = [{"key": i, **_finite(r)} for i, r in enumerate(table.select(cols).to_dicts())]
    traces = []
    for cls in sorted({str(r["vehicle_class"]) for r in rows}):
        mine = [r for r in rows if str(r["vehicle_class"]) == cls and r[first] is not None]
        for n, (x_col, axis) in enumerate((("test_weight_kg", "x"), ("braking_j_per_km", "x2"))):
            traces.append({"type": "scatter", "mode": "markers", "name": html.escape(cls), "legendgroup": html.escape(cls),
                           "showlegend": n == 0, "xaxis": axis, "x": [r[x_col] for r in mine], "y": [r[first] for r in mine],
                           "customdata": [r["key"] for r in mine], "text": [html.escape(str(r["vehicle"])) for r in mine],
                           "hovertemplate": "%{text}<br>%{x:.4g}<br>" + html.escape(first) + " %{y:.4g}<extra></extra>",
                           "marker": {"size": 8, "line": {"width": 0.5, "color": "#333"}}})
    layout = {"xaxis": {"type": "log", "domain": [0, 0.46], "title": {"text": "test weight (kg)"}},
              "xaxis2": {"type": "log", "domain": [0.54, 1], "title": {"text": "braking energy its cycles offer (J/km)"}},
              "yaxis": {"title": {"text": html.escape(first)}}, "hovermode": "closest", "margin": {"t": 30}, "height": 480}
    extra = {}
    for r in rows:  # each vehicle's own front, drawn when it is chosen
        front = folder / "fronts" / f"vehicle-{int(r['vehicle_index']):06d}.parquet"
        f = pl.read_parquet(front, columns=["rbla_mass_kg", first]) if front.exists() else pl.DataFrame()
        extra[r["key"]] = {
            "traces": [{"type": "scatter", "mode": "markers", "x": f["rbla_mass_kg"].to_list() if f.height else [],
                        "y": f[first].to_list() if f.height else [], "marker": {"size": 6}}],
            "layout": {"title": {"text": "front of " + html.escape(str(r["vehicle"]))}, "height": 360,
                       "xaxis": {"title": {"text": "rbla_mass_kg"}}, "yaxis": {"title": {"text": html.escape(first)}}}}
    said = "".join(f"<tr><th>{html.escape(str(k))}</th><td>{html.escape(str(summary[k]))}</td></tr>"
                   for k in ("vehicles", "skipped", "evaluations_per_vehicle", "seed") if k in summary)
    return _fill({
        "@TITLE@": html.escape(f"rbla-sweep fleet report: {folder.name}"),
        "@PLOTLY@": get_plotlyjs(),
        "@META@": html.escape(json.dumps(meta, indent=1, default=str)),
        "@SUMMARY@": f"<table class=summary>{said}</table>",
        "@DATA@": _json({"traces": traces, "layout": layout, "rows": rows, "columns": cols, "id": "vehicle_index",
                         "extra": extra}),
        "@PICTURES@": "",
        "@H_PLOT@": "Which vehicles gain", "@H_DETAIL@": "Selected vehicle", "@H_TABLE@": "The vehicles, sortable",
    })


def _json(data: dict[str, Any]) -> str:
    """The page's data as JSON safe inside a script element."""
    return json.dumps(data, default=str, allow_nan=False).replace("</", "<\\/")


def _fill(replacements: dict[str, str]) -> str:
    """The page with each placeholder replaced, in one pass: a replacement's text (a vehicle
    named "@DATA@") is never scanned again."""
    return re.sub("|".join(map(re.escape, replacements)), lambda m: replacements[m.group(0)], _TEMPLATE)


def _summary_table(s: dict[str, Any], meta: dict[str, Any]) -> str:
    # what was asked first: the model, the car, the cycles
    options = meta.get("model", {})
    asked = [("model", options.get("model")), ("vehicle", meta.get("vehicle", {}).get("name")),
             ("cycles", ", ".join(meta.get("cycles", []))), ("policy", options.get("policy")),
             ("stress model", options.get("stress_model"))]
    problem = "".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(str(v))}</td></tr>" for k, v in asked if v)
    keep = [(k, s[k]) for k in ("designs", "feasible", "front", "wall_s", "designs_per_s") if k in s]
    body = "".join(f"<tr><th>{html.escape(k)}</th><td>{v:,.4g}</td></tr>" if isinstance(v, float) else
                   f"<tr><th>{html.escape(k)}</th><td>{v:,}</td></tr>" for k, v in keep)
    types = "".join(
        f"<tr><th>{html.escape(t)}</th><td>{r['designs']:,} designs, {r['feasible']:,} feasible, {r['front']:,} on the front</td></tr>"
        for t, r in s.get("by_type", {}).items())
    empty = (f"<tr><th>empty front</th><td>{html.escape(s['empty']['message'])}</td></tr>"
             if s.get("empty") else "")
    return f"<table class=summary>{problem}{body}{empty}{types}</table>"


def write_report(folder: str | Path, output: str | Path) -> Path:
    """Writes the report (to a temporary name, renamed when complete)."""
    out = Path(output)
    if out.suffix.lower() not in (".html", ".htm"):
        raise ArgumentError(f"-o: {str(output)!r} must end in .html")
    if not out.parent.is_dir():
        raise ArgumentError(f"-o: folder {str(out.parent)!r} does not exist")
    text = fleet_report_html(folder) if (Path(folder) / "fleet.parquet").exists() else report_html(folder)
    with atomic(out) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return out


_TEMPLATE = """<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>@TITLE@</title>
<style>
body { font-family: system-ui, sans-serif; margin: 1.5em; max-width: 1200px; }
table { border-collapse: collapse; font-size: 13px; }
th, td { padding: 2px 8px; border-bottom: 1px solid #ddd; text-align: right; }
#front-table th { cursor: pointer; background: #f4f4f4; position: sticky; top: 0; }
#front-table tr.selected td { background: #ffe9a8; }
#table-box { max-height: 420px; overflow: auto; }
#detail { background: #f8f8f8; padding: 0.5em 1em; min-height: 3em; }
pre { font-size: 11px; max-height: 240px; overflow: auto; background: #f8f8f8; }
figure { display: inline-block; margin: 0.5em; } img { max-width: 560px; }
</style>
<script>@PLOTLY@</script>
</head><body>
<h1>@TITLE@</h1>
<h2>Summary</h2>@SUMMARY@
<h2>@H_PLOT@</h2>
<div id="front"></div>
<h3>@H_DETAIL@</h3><div id="detail">Click a point or a row of the table.</div><div id="extra"></div>
<h2>@H_TABLE@</h2><div id="table-box"><table id="front-table"></table></div>
@PICTURES@
<h2>Run metadata</h2><pre>@META@</pre>
<script id="data" type="application/json">@DATA@</script>
<script>
"use strict";
const data = JSON.parse(document.getElementById("data").textContent);
const byKey = new Map(data.rows.map(r => [r.key, r]));
// every string from the data (column names, values, names a user chose) goes in as text
const esc = s => String(s).replace(/[&<>"']/g, ch => ({"&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;"})[ch]);
const fmt = v => esc(v === null ? "–" : (typeof v === "number" && !Number.isInteger(v)) ? v.toPrecision(5) : String(v));
function select(key) {
  const r = byKey.get(key);
  if (!r) return;
  document.getElementById("detail").innerHTML = "<table>" + data.columns.map(
    c => "<tr><th>" + esc(c) + "</th><td>" + fmt(r[c]) + "</td></tr>").join("") + "</table>";
  document.getElementById("detail").dataset.designId = String(r[data.id]);
  if (data.extra && data.extra[key]) Plotly.react("extra", data.extra[key].traces, data.extra[key].layout);
  for (const tr of document.querySelectorAll("#front-table tbody tr"))
    tr.classList.toggle("selected", tr.dataset.key === String(key));
}
let sortKey = data.columns[0], ascending = true;
function renderTable() {
  const rows = [...data.rows].sort((a, b) => {
    const x = a[sortKey], y = b[sortKey];
    const c = (x === null) - (y === null) || (x < y ? -1 : x > y ? 1 : 0);
    return ascending ? c : -c;
  });
  const head = "<thead><tr>" + data.columns.map((c, i) => "<th data-i='" + i + "' data-col='" + esc(c) + "'>" + esc(c) +
    (c === sortKey ? (ascending ? " ▲" : " ▼") : "") + "</th>").join("") + "</tr></thead>";
  const body = "<tbody>" + rows.map(r => "<tr data-key='" + Number(r.key) + "' data-id='" + esc(r[data.id]) + "'>" +
    data.columns.map(c => "<td>" + fmt(r[c]) + "</td>").join("") + "</tr>").join("") + "</tbody>";
  const t = document.getElementById("front-table");
  t.innerHTML = head + body;
  for (const th of t.querySelectorAll("th")) th.onclick = () => {
    const col = data.columns[Number(th.dataset.i)];
    ascending = col === sortKey ? !ascending : true; sortKey = col; renderTable();
  };
  for (const tr of t.querySelectorAll("tbody tr")) tr.onclick = () => select(Number(tr.dataset.key));
}
renderTable();
const plot = document.getElementById("front");
Plotly.newPlot(plot, data.traces, data.layout, {responsive: true, displaylogo: false}).then(() => {
  plot.on("plotly_click", ev => select(ev.points[0].customdata));
  document.body.dataset.ready = "1";
});
</script>
</body></html>
"""
