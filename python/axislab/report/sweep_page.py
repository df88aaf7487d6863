"""The sections of a sweep report (docs/sweep.md): for each path, the Pareto front of the sweep's two
front objectives among every ok row, each point's parameters in its hover, Table 4.1's presets marked;
and, with two ``heatmap`` parameters, a heat map of each objective per controller (none for an objective
that is the same in every cell: a note gives its value), its colours clipped at the far outliers."""

from __future__ import annotations

import numpy as np

from axislab.contour.sweep_plots import heatmap_grids, objective_label
from axislab.contour.sweep_spec import OBJECTIVES
from axislab.plot import style
from axislab.report.page import counter

#: The objectives' names as a reader says them (their units from the column suffixes).
OBJECTIVE_NAMES = {"traverse_time": "traverse time", "hold_time": "feed-hold time", "settle_time": "settling time",
                   "max_path_error": "max path error", "rms_path_error": "RMS path error", "stop_error": "stop error",
                   "max_path_error_master": "max path error from the master polyline",
                   "rms_path_error_master": "RMS path error from the master polyline", "peak_current": "peak current",
                   "saturated_time": "time at the current limit", "status_time": "time of the status",
                   "eta": "η (eq 4.9)"}
#: The swept keys' last part as a reader says it (docs/sweep.md's table of keys).
PARAMETER_NAMES = {"delta_static": "δ_static", "allowance": "allowance on the ramp lag",
                   "velocity_average": "velocity averaging", "feedforward": "velocity feedforward",
                   "master_period": "master period Δt", "slave_period": "slave period ΔT", "zeta": "filter ζ",
                   "phase_lag": "filter phase lag", "Kp": "filter Kp", "A": "filter A", "B": "filter B",
                   "increment": "path increment", "radius": "path radius", "frequency": "path frequency",
                   "turns": "path turns", "ramp": "path ramp", "feed": "path feed"}
#: Units of the column suffixes.
UNITS = {"_s": "s", "_blu": "BLU", "_a": "A", "_per_s": "1/s"}
#: A cell further than this many interquartile ranges beyond the quartiles is a far outlier (Tukey's
#: far-out fence): the colour scale stops there, so that one cell does not take the whole scale.
FENCE = 3.0


def objective_title(name):
    """An objective as an axis title: its name and unit.

    Examples
    --------
    >>> objective_title("traverse_time"), objective_title("max_path_error")
    ('traverse time [s]', 'max path error [BLU]')
    """
    unit = UNITS.get(OBJECTIVES.get(name, ""))
    return OBJECTIVE_NAMES.get(name, name.replace("_", " ")) + (f" [{unit}]" if unit else "")


def parameter_title(p):
    """A swept parameter as an axis title: its name, where it applies (an axis, every axis) and unit.

    Parameters
    ----------
    p : axislab.contour.sweep_spec.Parameter

    Examples
    --------
    >>> from axislab.contour.sweep_spec import Parameter
    >>> parameter_title(Parameter("controller.delta_static", ("delta_static",), "BLU", "real", ()))
    'δ_static [BLU]'
    >>> parameter_title(Parameter("axis[1].filter.zeta", ("y.zeta",), "", "real", ()))
    'filter ζ, axis 1'
    >>> parameter_title(Parameter("controller.velocity_average", ("velocity_average",), "", "even", ()))
    'velocity averaging [master periods]'
    """
    head, _, last = p.key.rpartition(".")
    name = PARAMETER_NAMES.get(last, last.replace("_", " "))
    where = head.split(".")[0]
    if where.startswith("axis[") or (where == "axis" and head.count(".") >= 1):
        name += ", axis " + (where[5:-1] if where.startswith("axis[") else head.split(".")[1])
    elif where == "axis_defaults":
        name += ", every axis"
    unit = "master periods" if last == "velocity_average" else p.unit
    return name + (f" [{unit}]" if unit else "")


def colour_range(values, fence=FENCE):
    """The colour scale's range of a heat map: the values' range, stopped at Tukey's far-out fences
    (``fence`` interquartile ranges beyond the quartiles) where a far outlier lies beyond them.

    Parameters
    ----------
    values : array_like
        The cells' values (NaN ignored).
    fence : float

    Returns
    -------
    (lo, hi, clipped)
        The range and how many values lie outside it (drawn in its end colours; the hover gives their
        values).

    Examples
    --------
    >>> colour_range([1.0, 1.1, 1.2, 1.3, 1.4, 9.0])     # one far outlier: the scale stops at the fence
    (1.0, 2.125, 1)
    >>> colour_range([1.0, 2.0, 3.0, 4.0])
    (1.0, 4.0, 0)
    """
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    lo, hi = float(v.min()), float(v.max())
    q1, q3 = np.percentile(v, [25, 75])
    a, b = max(lo, q1 - fence * (q3 - q1)), min(hi, q3 + fence * (q3 - q1))
    if not b > a:                       # nearly every cell alike: the fences say nothing
        return lo, hi, 0
    return float(a), float(b), int(np.sum((v < a) | (v > b)))


def label_sides(points, names, ranges, char=0.0065, height=0.045, offset=0.02):
    """Where each preset's name goes beside its star: above right, else below right, above left or below
    left, the first place inside the plot where it meets no name placed before it (the highest star's
    first). Two names at nearby points (constant jerk position spline and velocity feedforward) would
    otherwise print over each other.

    Parameters
    ----------
    points : sequence of (x, y)
        In the axes' own units (log10 of the value on a log axis).
    names : sequence of str
    ranges : ((x0, x1), (y0, y1))
        The axes' spans, in the same units.
    char, height, offset : float
        A character's width, a line's height and the name's distance from its star, fractions of the
        plot's width and height.

    Returns
    -------
    list of str
        plotly ``textposition`` values.

    Examples
    --------
    >>> label_sides([(0.295, 2.27), (0.30, 2.20), (0.69, 0.7)], ["constant jerk", "velocity ff", "static"],
    ...             ((0.2, 1.9), (0.4, 2.7)))
    ['top right', 'bottom right', 'top right']
    """
    (x0, x1), (y0, y1) = ranges
    placed, sides = [], ["top right"] * len(points)
    for i in sorted(range(len(points)), key=lambda i: -points[i][1]):
        (x, y), w = points[i], char * len(names[i])
        u, v = (x - x0) / ((x1 - x0) or 1.0), (y - y0) / ((y1 - y0) or 1.0)
        up, down = (v + offset, v + offset + height), (v - offset - height, v - offset)
        boxes = {"top right": (u, u + w, *up), "bottom right": (u, u + w, *down), "top left": (u - w, u, *up),
                 "bottom left": (u - w, u, *down)}
        free = [k for k, (a, b, c, d) in boxes.items()
                if all(b <= p or a >= q or d <= r or c >= t for p, q, r, t in placed)]
        inside = [k for k in free if boxes[k][0] >= 0 and boxes[k][1] <= 1]
        sides[i] = (inside or free or ["top right"])[0]
        placed.append(boxes[sides[i]])
    return sides


def run(path, kind, progress=None):
    """The sweep's report (:func:`axislab.contour.sweep.sweep_report`), counting its runs on ``progress``."""
    from axislab.contour.sweep import sweep_report

    return sweep_report(path, progress=None if progress is None else (lambda i, n: progress(i, n, "runs")))


def sections(page, report, progress=None):
    """Add the sweep report's sections to ``page``; ``progress(i, n, label)`` after each figure (or the note
    that stands for a heat map not drawn)."""
    results = report.results
    heat = [r for r in results if len(r.spec.heatmap) == 2]
    drawn = counter(progress, len(results) + sum(len(r.spec.objectives) for r in heat))
    page.heading("Sweep")
    page.pre(report.table())
    for r in results:
        page.heading(f"Path: {r.path.name}")
        _front(page, r)
        drawn(f"{r.path.name}: front")
        if len(r.spec.heatmap) == 2:
            for o in r.spec.objectives:
                _heatmap(page, r, o)
                drawn(f"{r.path.name}: {o}")


def _front(page, r):
    import plotly.graph_objects as go

    a, b = r.spec.pareto[:2]
    status = r.row_status()
    xa, xb = r.row_objective(a), r.row_objective(b)
    n = r.n_points
    params = [p for p in r.spec.parameters]
    cols = np.column_stack([np.asarray(r.values[p.key], float) for p in params]) if params else np.zeros((n, 0))
    hover = "<br>".join(f"{parameter_title(p)} = %{{customdata[{j}]:.4g}}" for j, p in enumerate(params))
    ta, tb = objective_title(a), objective_title(b)
    fig = go.Figure()
    for k, c in enumerate(r.controllers):
        rows = np.arange(k * n, (k + 1) * n)
        ok = rows[status[rows] == "ok"]
        colour, _ = style(k)
        fig.add_trace(go.Scatter(
            x=xa[ok], y=xb[ok], mode="markers", name=f"{c} ({len(ok)} ok points)", customdata=cols[ok - k * n],
            marker=dict(size=6, color=colour, opacity=0.6),
            hovertemplate=f"<b>{c}</b><br>{ta} = %{{x:.4g}}<br>{tb} = %{{y:.4g}}<br>{hover}<extra></extra>"))
    front = r.pareto()
    if len(front):
        ctrl = [r.controllers[i // n] for i in front]
        fig.add_trace(go.Scatter(x=xa[front], y=xb[front], mode="lines+markers", name=f"Pareto front ({len(front)} points)",
                                 line=dict(color="black", shape="hv", width=1.5), marker=dict(size=5, color="black"),
                                 customdata=np.column_stack([cols[front % n], np.asarray(ctrl, object)]) if params else None,
                                 hovertemplate=f"<b>front: %{{customdata[{len(params)}]}}</b><br>{ta} = %{{x:.4g}}<br>"
                                               f"{tb} = %{{y:.4g}}<br>{hover}<extra></extra>" if params else None))
    at = {}                      # presets on one point (absolute error and velocity spline) share a label
    for p in r.presets:
        x, y = p.get(objective_label(a)), p.get(objective_label(b))
        if x is not None and y is not None and np.isfinite(x) and np.isfinite(y):
            at.setdefault((x, y), []).append(p["controller"])
    pts = [(x, y, " = ".join(names)) for (x, y), names in at.items()]
    log = len(front) and np.nanmin(xb[front]) > 0
    if pts:
        # The axes' spans (as autorange takes them, to a margin) for the labels' sides: two names at
        # nearby points (constant jerk position spline and velocity feedforward) would print over each other.
        def span(v, lg):
            v = np.asarray(v, float)
            v = np.log10(v[v > 0]) if lg else v[np.isfinite(v)]
            return (float(v.min()), float(v.max())) if len(v) else (0.0, 1.0)
        ok = status == "ok"
        xs, ys = np.r_[xa[ok], [p[0] for p in pts]], np.r_[xb[ok], [p[1] for p in pts]]
        sides = label_sides([(x, np.log10(y) if log and y > 0 else y) for x, y, _ in pts], [p[2] for p in pts],
                            (span(xs, False), span(ys, log)))
        fig.add_trace(go.Scatter(x=[p[0] for p in pts], y=[p[1] for p in pts], mode="markers+text",
                                 name="Table 4.1 presets (nominal settings)", text=[p[2] for p in pts],
                                 textposition=sides, marker=dict(symbol="star", size=14, color="gold",
                                                                 line=dict(color="black", width=1))))
    # The front is of the points run, not of the settings between them: the title says so.
    points = (f"the grid's {n} points" if r.spec.method == "grid" else f"the {n} {r.spec.method} points") + \
        (f" × {len(r.controllers)} controllers" if len(r.controllers) > 1 else "")
    fig.update_layout(title=f"{r.path.name}: {OBJECTIVE_NAMES.get(a, a)} against {OBJECTIVE_NAMES.get(b, b)}; the "
                            f"Pareto front of {points} only (hover a point for its settings)", title_font=dict(size=14),
                      xaxis_title=ta, yaxis_title=tb, yaxis_type="log" if log else "linear")
    page.figure(fig, height=560)


def _heatmap(page, r, objective):
    """``objective`` over the two heat-map parameters, a panel per controller: each cell the best value
    over the other parameters among its ok points (blank where none is ok), on one colour scale stopped
    at the far outliers (:func:`colour_range`). An objective the same in every cell gets a note, not a map."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    cx, cy, grids, _, px, py = heatmap_grids(r, objective)
    title = objective_title(objective)
    cells = np.concatenate([g.ravel() for g in grids]) if grids else np.zeros(0)
    cells = cells[np.isfinite(cells)]
    if not len(cells):
        page.text(f"{title}: no cell has an ok point, so no heat map.", cls="note")
        return
    if np.ptp(cells) <= 1e-9 * max(abs(cells).max(), 1e-300):
        unit = UNITS.get(OBJECTIVES.get(objective, ""), "")
        page.text(f"{OBJECTIVE_NAMES.get(objective, objective)} is {cells[0]:.4g} {unit} in every cell of every "
                  f"controller ({len(cells)} cells over {parameter_title(px)} and {parameter_title(py)}), so no "
                  "heat map is drawn for it.", cls="note")
        return
    lo, hi, clipped = colour_range(cells)
    bar = title + (f"<br>(scale clipped to {lo:.3g}–{hi:.3g})" if clipped else "")
    fig = make_subplots(rows=1, cols=len(grids), subplot_titles=list(r.controllers), shared_yaxes=True)
    for k, g in enumerate(grids):
        fig.add_trace(go.Heatmap(z=g, x=[f"{x:.4g}" for x in cx], y=[f"{y:.4g}" for y in cy], zmin=lo, zmax=hi,
                                 colorscale="Viridis", showscale=(k == 0), colorbar=dict(title=bar),
                                 hovertemplate=f"{parameter_title(px)} = %{{x}}<br>{parameter_title(py)} = %{{y}}<br>"
                                               f"{title} = %{{z:.4g}}<extra>{r.controllers[k]}</extra>"),
                      row=1, col=k + 1)
        fig.update_xaxes(title_text=parameter_title(px), type="category", row=1, col=k + 1)
    fig.update_yaxes(title_text=parameter_title(py), type="category", row=1, col=1)
    note = (f"; colours clipped at Tukey's far-out fences, {clipped} cell{'' if clipped == 1 else 's'} beyond them "
            "in the end colour (hover: the true value)" if clipped else "")
    fig.update_layout(title=f"{r.path.name}: {title}, best over the other parameters{note}", title_font=dict(size=14))
    page.figure(fig, height=460)
