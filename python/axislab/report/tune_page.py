"""The page of a tuning (``[tune]``, docs/sweep.md "Tuning"): for each path and controller the table of
``axislab tune`` (the coarse sweep's best, the optimum within the tolerance and within half of it), and
every run the search made, traverse time against max path error, the tolerances as lines, the runs that
meet them in colour, the two optima starred, each point's settings in its hover."""

from __future__ import annotations

import numpy as np

from axislab.report.page import counter
from axislab.report.spec import Spec


def run(path, kind, progress=None):
    """The tuning's report (:func:`axislab.contour.tune.tune_report`). (Its searches stop when they
    converge, so there is no total to count runs against: no progress is shown while it runs.)"""
    from axislab.contour.tune import tune_report

    return tune_report(path)


def sections(page, report, progress=None):
    """Add each tuning's table and its runs' figure to ``page``; ``progress(i, n, label)`` after each."""
    drawn = counter(progress, len(report.results))
    page.heading("Tuning")
    page.text("Each search seeds scipy's differential evolution with a coarse Sobol sweep and runs every "
              "setting in the compiled core; the optimum is the least objective among the runs that meet the "
              "tolerance and the budgets, then the same for half the tolerance (docs/sweep.md, Tuning).",
              cls="note")
    for r in report.results:
        page.heading(f"{r.path.name}: {r.controller} ({r.status})", level=3)
        page.pre(r.table())
        _runs(page, r)
        drawn(f"{r.path.name}: {r.controller}")


def _runs(page, r):
    ev, s = r.record, r.spec
    u = "µm" if s.tolerance_unit == "um" else "BLU"
    per = s.blu_per_um if s.tolerance_unit == "um" else 1.0
    err = np.asarray(ev.figs["max_path_error"], float) / per
    t = np.asarray(ev.figs["traverse_time"], float)
    ok = np.array([x == "ok" for x in ev.status]) & np.isfinite(err) & np.isfinite(t)
    tol = s.tolerance / per
    params = [(p.key, p.unit, np.asarray(ev.values[p.key], float)) for p in s.parameters]
    hover = ["<br>".join(f"{k} = {v[i]:.4g} {unit}".rstrip() for k, unit, v in params) for i in range(len(t))]
    fig = Spec()
    inside = ok & (err <= tol)
    for mask, name, colour in ((ok & ~inside, "beyond the tolerance", "#999"),
                               (inside, f"within {tol:g} {u}", "#0067A5")):
        idx = np.flatnonzero(mask)
        if not len(idx):
            continue                        # (plotly.js draws no trace for an empty one)
        fig.add_trace(dict(x=err[idx], y=t[idx], mode="markers", name=f"{name} ({len(idx)} runs)",
                           marker=dict(size=5, color=colour, opacity=0.7), text=[hover[i] for i in idx],
                           hovertemplate="%{x:.4g} " + u + ", %{y:.4g} s<br>%{text}<extra></extra>"))
    for i, name, colour in ((r.best, f"optimum within {tol:g} {u}", "#FFA15A"),
                            (r.half_best, f"optimum within {tol / 2:g} {u}", "#00B3B3")):
        if i is not None:
            fig.add_trace(dict(x=[err[i]], y=[t[i]], mode="markers", name=name, text=[hover[i]],
                               hovertemplate="%{x:.4g} " + u + ", %{y:.4g} s<br>%{text}<extra></extra>",
                               marker=dict(symbol="star", size=16, color=colour, line=dict(width=1, color="#222"))))
    for x, dash in ((tol, "solid"), (tol / 2, "dash")):
        fig.layout.setdefault("shapes", []).append(
            {"type": "line", "xref": "x", "x0": x, "x1": x, "yref": "y domain", "y0": 0, "y1": 1,
             "line": {"color": "#c00", "dash": dash, "width": 1}})
    fig.update_layout(title=dict(text=f"{r.path.name}, {r.controller}: every run of the search ({ev.runs}); the "
                                      "tolerance and half of it as red lines (hover a point for its settings)"),
                      xaxis=dict(title=dict(text=f"max path error [{u}]"), type="log"),
                      yaxis=dict(title=dict(text="traverse time [s]")))
    page.figure(fig, height=480)
