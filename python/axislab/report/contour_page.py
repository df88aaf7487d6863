"""The sections of a contour or compare report: for each path, the X-Y paths of every run over the
programmed path, the path error drawn as a colour along the part with its largest errors listed, and
each run's following error, current and state line against time on linked axes; then the results table.
Long series are thinned by :func:`axislab.report.decimate.envelope` (every peak kept)."""

from __future__ import annotations

import numpy as np

# The series styles are the PNG figures' (one definition: a run looks the same on a page and in a PNG).
from axislab.plot import style
from axislab.report.decimate import envelope
from axislab.report.page import counter
from axislab.report.spec import Spec
from axislab.report.traces import add_series

#: Columns of samples a path's trace keeps the extremes of (a wide screen's pixels, twice over for zoom).
COLUMNS = 2000

#: Columns of a time series (its panels are a screen wide; a zoom to a tenth still shows every sample
#: of a corner run).
TIME_COLUMNS = 1000


def _runs(report):
    """The report's runs that ran (a compare row whose controller could not be built has no series)."""
    return [r for r in report.results if hasattr(r, "position")]


def run(path, kind, progress=None):
    """The scenario's report: :func:`axislab.contour.compare.compare_report` for a compare scenario, else
    :func:`axislab.contour.report.contour_report`."""
    if kind == "compare":
        from axislab.contour.compare import compare_report

        return compare_report(path, progress=progress)
    from axislab.contour.report import contour_report

    return contour_report(path, progress=progress)


def sections(page, report, worst=5, progress=None):
    """Add the report's sections to ``page``; ``progress(i, n, label)`` after each figure."""
    runs = _runs(report)
    _results_table(page, report)
    _beside_the_seed(page, report)
    paths = list(dict.fromkeys(r.path.name for r in runs))
    total = 2 * len(paths) + len(runs)

    drawn = counter(progress, total)
    # A controller keeps its colour and dash on every path (and in the PNGs, which number the runs of a
    # path in the scenario's order of controllers).
    order = {name: i for i, name in enumerate(dict.fromkeys(r.controller.name for r in runs))}
    for path_name in paths:
        mine = [(order[r.controller.name], r) for r in runs if r.path.name == path_name]
        page.heading(f"Path: {path_name}")
        _xy(page, mine)
        drawn(f"{path_name}: paths")
        for i, r in mine:
            _error_along(page, i, r, worst)
            drawn(f"{path_name}: {r.controller.name}")
        _time_series(page, mine)
        drawn(f"{path_name}: time series")


def _beside_the_seed(page, report):
    """Where the scenario names a seed table (``seed = "Seethaler 1993, Table 4.1"``), the table's numbers
    beside axislab's, each row with the reason for the difference (:mod:`axislab.contour.seed_tables`)."""
    from axislab.contour.run import RUN_COLUMNS
    from axislab.contour.seed_tables import seed_table
    from axislab.scenario import load

    data = load(report.scenario) if report.scenario else {}
    table = seed_table(data.get("seed"))
    if table is None:
        return
    # The i-th [[controller]] is the i-th controller the runs name, in order: the table's rows are matched
    # by the controller's kind, which a run does not keep.
    names = list(dict.fromkeys(r.controller.name for r in report.results))
    raw = data.get("controller") or data.get("strategy") or []
    kinds = dict(zip(names, (c.get("kind") for c in raw))) if len(raw) == len(names) else {}
    heads = {key: head for head, key, _ in RUN_COLUMNS}
    rows = []
    for r in report.results:
        d = r.to_dict()
        for row in table.matches(kinds.get(r.controller.name), r.path.name):
            mine = d.get(row.quantity)
            ratio = mine / row.value if isinstance(mine, (int, float)) and row.value else None
            rows.append([r.controller.name, r.path.name, heads.get(row.quantity, row.quantity), row.value, mine,
                         ratio, row.why])
    page.heading(f"Beside the seed: {table.title}")
    page.table(["controller", "path", "quantity", "seed", "axislab", "axislab / seed", "why they differ"], rows)
    page.text(f"The reasons are worked out in {table.docs}.", cls="note")


def _results_table(page, report):
    from axislab.contour.run import RUN_COLUMNS, RUN_NOTE

    page.heading("Results")
    rows = [dict(r.to_dict(), status_text=r.status_text()) for r in report.results]
    cols = [(head, key) for head, key, _ in RUN_COLUMNS if any(d.get(key) is not None for d in rows)]
    page.table([h for h, _ in cols], [[d.get(k) for _, k in cols] for d in rows])
    page.text(RUN_NOTE.replace("\n", " "), cls="note")


def place(r):
    """``(scale, unit)`` the run's positions are drawn in: mm on a machine whose axes say what a BLU is
    (``scale`` the mm per BLU of each axis: axes of different BLU per mm are then drawn true to shape),
    else BLU (``scale`` ones)."""
    if r.blu_per_mm:
        return 1.0 / np.asarray(r.blu_per_mm, float), "mm"
    return np.ones(r.n_axes), "BLU"


def _xy(page, mine):
    fig = Spec()
    r0 = mine[0][1]
    scale, unit = place(r0)
    m = np.asarray(r0.master, float) * scale
    fig.add_trace(dict(x=m[:, 0], y=m[:, 1], mode="lines", name="programmed (master samples)",
                       line=dict(color="#999", width=3)))
    for i, r in mine:
        pos = np.asarray(r.position, float) * scale
        e = np.asarray(r.path_error, float)
        k = np.unique(np.concatenate([envelope(pos[:, 0], COLUMNS), envelope(pos[:, 1], COLUMNS), envelope(e, COLUMNS)]))
        colour, dash = style(i)
        fig.add_trace(dict(x=pos[k, 0].astype(np.float32), y=pos[k, 1].astype(np.float32), mode="lines",
                           name=r.controller.name, line=dict(color=colour, dash=dash, width=1.5)))
    a = r0.axis_names
    fig.update_layout(title=dict(text=f"{r0.path.name}: the path of every run (drag to zoom, click a legend entry "
                                      "to hide it)"),
                      xaxis=dict(title=dict(text=f"{a[0]} [{unit}]")),
                      yaxis=dict(title=dict(text=f"{a[1]} [{unit}]" if len(a) > 1 else ""), scaleanchor="x",
                                 scaleratio=1), legend=dict(font=dict(size=10)))
    page.figure(fig, height=620)


def _error_along(page, i, r, worst):
    """The path error as a colour along the part (BLU, and µm where the machine says what a BLU is), the
    largest errors marked and listed with their time, place and G-code line. The final stop's overshoot
    past the end point is the stop error, not path error (as in the results table): it is not drawn."""
    scale, unit = place(r)
    pos = np.asarray(r.position, float) * scale
    on = np.asarray(r.path_rows, bool)
    e = np.asarray(r.path_error, float)
    if not on.any():
        return
    shown = np.where(on, e, 0.0)
    k = np.unique(np.concatenate([envelope(shown, COLUMNS // 2), envelope(pos[:, 0], COLUMNS // 4)]))
    k = k[on[k]]
    um = r.path_error_um if r.blu_per_mm else None
    bar, colour, extra = colour_scale(r, e, um, k)
    fig = Spec()
    fig.add_trace(dict(x=pos[k, 0].astype(np.float32), y=pos[k, 1].astype(np.float32), mode="markers",
                       name="path error", **extra,
                       marker=dict(size=4, color=colour, colorscale="Turbo", colorbar=bar, showscale=True)))
    top = largest(np.where(on, e, -np.inf), worst, pos)
    fig.add_trace(dict(x=pos[top, 0], y=pos[top, 1], mode="markers+text", name=f"{len(top)} largest",
                       text=[str(n + 1) for n in range(len(top))], textposition="top center",
                       marker=dict(size=11, symbol="circle-open", color="black", line=dict(width=2))))
    title = f"{r.controller.name} on {r.path.name}: path error along the part"
    if r.stop_error > 0:
        title += f"; the final stop's {r.stop_error:.1f} BLU past the end point is the stop error, not drawn"
    a = r.axis_names
    fig.update_layout(title=dict(text=title, font=dict(size=14)), showlegend=False,
                      xaxis=dict(title=dict(text=f"{a[0]} [{unit}]")),
                      yaxis=dict(title=dict(text=f"{a[1]} [{unit}]"), scaleanchor="x", scaleratio=1))
    page.heading(r.controller.name, level=3)
    page.figure(fig, height=480)
    rows = []
    line_at = getattr(r.path, "line_at", None)
    for n, j in enumerate(top):
        line = line_at(r.master_period, int(r.master_index[j])) if line_at is not None else None
        rows.append([n + 1, float(r.time[j]), float(pos[j, 0]), float(pos[j, 1]), float(e[j]),
                     float(um[j]) if um is not None else None, line])
    heads = ["#", "time [s]", f"{a[0]} [{unit}]", f"{a[1]} [{unit}]", "error [BLU]", "error [µm]", "G-code line"]
    keep = [c for c in range(len(heads)) if any(row[c] is not None for row in rows)]
    page.table([heads[c] for c in keep], [[row[c] for c in keep] for row in rows])


def colour_scale(r, e, um, k):
    """``(colour bar, colours, hover)`` of the path error along the part at rows ``k``: in BLU, the bar's
    ticks also in µm where every axis has one BLU per mm (the same distance in both); in µm where the
    axes' BLU per mm differ (a distance in BLU is then no distance on the part: the colours are the µm
    distance, the hover gives both)."""
    if um is None:
        return (dict(title=dict(text="BLU")), e[k].astype(np.float32),
                dict(hovertemplate="%{marker.color:.4g} BLU<extra></extra>"))
    both = dict(customdata=np.c_[e[k], um[k]].astype(np.float32),
                hovertemplate="%{customdata[0]:.4g} BLU, %{customdata[1]:.4g} µm<extra></extra>")
    per = set(float(b) for b in r.blu_per_mm)
    if len(per) > 1:
        return dict(title=dict(text="µm")), um[k].astype(np.float32), both
    um_per_blu = 1000.0 / per.pop()
    top = float(np.max(e[k])) if len(k) else 1.0
    ticks = _nice_ticks(top)
    text = [f"{b:g} BLU = {b * um_per_blu:.3g} µm" for b in ticks]
    return dict(title=dict(text="BLU = µm"), tickvals=ticks, ticktext=text), e[k].astype(np.float32), both


def _nice_ticks(top, n=5):
    """About ``n`` round values from 0 to ``top``."""
    if not top > 0:
        return [0.0]
    step = 10 ** np.floor(np.log10(top / n))
    for m in (1, 2, 5, 10):
        if top / (m * step) <= n:
            break
    return [float(x) for x in np.arange(0.0, top + 1e-9, m * step)]


def largest(e, most, pos=None, apart=0.02):
    """Rows of the ``most`` largest local maxima of ``e`` (largest first), each more than 20 samples from
    the others and, given the positions ``pos``, more than ``apart`` of the part's size (the diagonal of
    its bounding box) from them: five marks on one corner or one held plateau would say less than five
    places.

    Examples
    --------
    >>> e = np.array([0, 5, 0, 0, 0, 0, 4, 0, 0], float)
    >>> largest(e, 2).tolist()
    [1]
    >>> pos = np.c_[np.arange(30.0), np.zeros(30)]
    >>> largest(np.r_[e, np.zeros(12), e[:9]], 3, pos, apart=0.1).tolist()
    [1, 22]
    """
    e = np.asarray(e, float)
    peaks = np.flatnonzero((e >= np.r_[-np.inf, e[:-1]]) & (e >= np.r_[e[1:], -np.inf]) & np.isfinite(e))
    far = 0.0
    if pos is not None and len(pos):
        p = np.asarray(pos, float)
        far = apart * float(np.hypot(*(p.max(axis=0)[:2] - p.min(axis=0)[:2])))
    out = []
    for j in peaks[np.argsort(-e[peaks], kind="stable")]:
        j = int(j)
        if all(abs(j - o) > 20 and (pos is None or np.hypot(*(pos[j, :2] - pos[o, :2])) > far) for o in out):
            out.append(j)
        if len(out) == most:
            break
    return np.array(out, int)


def _time_series(page, mine):
    """Following error and current of each axis and the state line, against time, on linked x axes."""
    r0 = mine[0][1]
    names = r0.axis_names
    titles = ([f"{a}: following error [BLU]" for a in names] + [f"{a}: current [A]" for a in names]
              + ["state line (1: feed on; runs whose line never drops are not drawn)"])
    fig = Spec(rows=len(titles), titles=titles, vertical_spacing=0.03)
    for i, r in mine:
        colour, dash = style(i)
        name = r.controller.name
        for a in range(len(names)):
            for row, col in ((1 + a, r.error[:, a]), (1 + len(names) + a, r.current[:, a])):
                add_series(fig, r.time, col, name=name, colour=colour, dash=dash, columns=TIME_COLUMNS,
                           showlegend=row == 1, row=row)
        if np.min(r.state_line) < np.max(r.state_line):      # a line that never drops says nothing
            add_series(fig, r.time, r.state_line, name=name, colour=colour, dash=dash, columns=TIME_COLUMNS,
                       showlegend=False, row=len(titles), shape="hv")
    for a, limit in enumerate(r0.current_limits):
        if limit:
            for sgn in (1, -1):
                fig.add_hline(y=sgn * limit, line=dict(color="#c00", width=1, dash="dot"), row=1 + len(names) + a, col=1)
    fig.update_xaxes(title_text="time [s]", row=len(titles), col=1)
    fig.update_layout(title=dict(text=f"{r0.path.name}: every run against time (zoom one panel, all follow)"),
                      legend=dict(font=dict(size=10)))
    page.figure(fig, height=170 * len(titles) + 120)
