"""The sections of a sweep report (docs/sweep.md): for each path, the Pareto front of the sweep's two
front objectives among every ok row, each point's parameters in its hover, Table 4.1's presets marked;
and, with two ``heatmap`` parameters, a heat map of each objective per controller."""

from __future__ import annotations

import numpy as np

from axislab.contour.sweep_plots import heatmap_grids, objective_label
from axislab.plot import style


def run(path, kind, progress=None):
    """The sweep's report (:func:`axislab.contour.sweep.sweep_report`), counting its runs on ``progress``."""
    from axislab.contour.sweep import sweep_report

    return sweep_report(path, progress=None if progress is None else (lambda i, n: progress(i, n, "runs")))


def sections(page, report, progress=None):
    """Add the sweep report's sections to ``page``; ``progress(i, n, label)`` after each figure."""
    results = report.results
    heat = [r for r in results if len(r.spec.heatmap) == 2]
    total = len(results) + sum(len(r.spec.objectives) for r in heat)
    done = 0
    page.heading("Sweep")
    page.pre(report.table())
    for r in results:
        page.heading(f"Path: {r.path.name}")
        _front(page, r)
        done += 1
        if progress:
            progress(done, total, f"drawing {r.path.name}: front")
        if len(r.spec.heatmap) == 2:
            for o in r.spec.objectives:
                _heatmap(page, r, o)
                done += 1
                if progress:
                    progress(done, total, f"drawing {r.path.name}: {o}")


def _front(page, r):
    import plotly.graph_objects as go

    a, b = r.spec.pareto[:2]
    status = r.row_status()
    xa, xb = r.row_objective(a), r.row_objective(b)
    n = r.n_points
    params = [p for p in r.spec.parameters]
    cols = np.column_stack([np.asarray(r.values[p.key], float) for p in params]) if params else np.zeros((n, 0))
    hover = "<br>".join(f"{p.column} = %{{customdata[{j}]:.4g}}" for j, p in enumerate(params))
    fig = go.Figure()
    for k, c in enumerate(r.controllers):
        rows = np.arange(k * n, (k + 1) * n)
        ok = rows[status[rows] == "ok"]
        colour, _ = style(k)
        fig.add_trace(go.Scatter(
            x=xa[ok], y=xb[ok], mode="markers", name=f"{c} ({len(ok)} ok points)", customdata=cols[ok - k * n],
            marker=dict(size=6, color=colour, opacity=0.6),
            hovertemplate=f"<b>{c}</b><br>{objective_label(a)} = %{{x:.4g}}<br>{objective_label(b)} = %{{y:.4g}}<br>{hover}<extra></extra>"))
    front = r.pareto()
    if len(front):
        ctrl = [r.controllers[i // n] for i in front]
        fig.add_trace(go.Scatter(x=xa[front], y=xb[front], mode="lines+markers", name=f"Pareto front ({len(front)} points)",
                                 line=dict(color="black", shape="hv", width=1.5), marker=dict(size=5, color="black"),
                                 customdata=np.column_stack([cols[front % n], np.asarray(ctrl, object)]) if params else None,
                                 hovertemplate=f"<b>front: %{{customdata[{len(params)}]}}</b><br>{objective_label(a)} = %{{x:.4g}}<br>"
                                               f"{objective_label(b)} = %{{y:.4g}}<br>{hover}<extra></extra>" if params else None))
    at = {}                      # presets on one point (absolute error and velocity spline) share a label
    for p in r.presets:
        x, y = p.get(objective_label(a)), p.get(objective_label(b))
        if x is not None and y is not None and np.isfinite(x) and np.isfinite(y):
            at.setdefault((x, y), []).append(p["controller"])
    pts = [(x, y, " = ".join(names)) for (x, y), names in at.items()]
    if pts:
        fig.add_trace(go.Scatter(x=[p[0] for p in pts], y=[p[1] for p in pts], mode="markers+text",
                                 name="Table 4.1 presets (nominal settings)", text=[p[2] for p in pts],
                                 textposition="top right", marker=dict(symbol="star", size=14, color="gold",
                                                                       line=dict(color="black", width=1))))
    log = len(front) and np.nanmin(xb[front]) > 0
    fig.update_layout(title=f"{r.path.name}: {a} against {b} (hover a point for its settings)",
                      xaxis_title=objective_label(a), yaxis_title=objective_label(b), yaxis_type="log" if log else "linear")
    page.figure(fig, height=560)


def _heatmap(page, r, objective):
    """``objective`` over the two heat-map parameters, a panel per controller: each cell the best value
    over the other parameters among its ok points (blank where none is ok), on one colour scale."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    cx, cy, grids, (lo, hi), px, py = heatmap_grids(r, objective)
    fig = make_subplots(rows=1, cols=len(grids), subplot_titles=list(r.controllers), shared_yaxes=True)
    for k, g in enumerate(grids):
        fig.add_trace(go.Heatmap(z=g, x=[f"{x:.4g}" for x in cx], y=[f"{y:.4g}" for y in cy], zmin=lo, zmax=hi,
                                 colorscale="Viridis", showscale=(k == 0),
                                 colorbar=dict(title=objective_label(objective)),
                                 hovertemplate=f"{px.column} = %{{x}}<br>{py.column} = %{{y}}<br>"
                                               f"{objective_label(objective)} = %{{z:.4g}}<extra></extra>"), row=1, col=k + 1)
        fig.update_xaxes(title_text=px.column, type="category", row=1, col=k + 1)
    fig.update_yaxes(title_text=py.column, type="category", row=1, col=1)
    fig.update_layout(title=f"{r.path.name}: {objective_label(objective)}, best over the other parameters")
    page.figure(fig, height=460)
