"""Plots of contouring runs: the X-Y paths with an enlargement at the corner or around the largest path
error (like Figs 4.6-4.7 of Seethaler (1993)), errors and the state line against time, and the currents.

Every run of a figure has a colour and dash of its own (:func:`axislab.plot.style`, however many runs);
the enlargement is a window a few times the largest path error of the runs drawn (:func:`zoom_window`),
marked on the whole view beside it; a chattering series is drawn as its range over each pixel column
and its mean (:func:`axislab.plot.draw_series`).
"""

import dataclasses

import numpy as np

from axislab.plot import draw_series, figure, line_style

#: The enlargement's side as a multiple of the largest path error of the runs drawn: the error and the
#: path it is measured to fill a fifth of the window.
ZOOM_MULTIPLE = 5.0
#: ... but no more than this share of the whole view's extent (a larger window would enlarge nothing) ...
ZOOM_MAX_SHARE = 0.5
#: ... nor a smaller multiple than this: a window centred between the worst point and the path holds both.
ZOOM_MIN_MULTIPLE = 2.5
#: The smallest window [BLU]: below it, the 1 BLU encoder steps are all a reader would see.
ZOOM_MIN_SIDE = 20.0
#: Columns a run's X-Y trace keeps the extremes of (x, y and the path error), as the HTML report's.
PATH_COLUMNS = 2000


def corners(master, min_turn_deg=30.0):
    """Every master sample where the path turns by more than ``min_turn_deg`` (the corners to enlarge)."""
    d = np.diff(master[:, :2], axis=0)
    keep = np.linalg.norm(d, axis=1) > 0
    pts, d = master[:-1][keep], d[keep]
    if len(d) < 2:
        return []
    u = d / np.linalg.norm(d, axis=1)[:, None]
    turn = np.degrees(np.arccos(np.clip(np.sum(u[1:] * u[:-1], axis=1), -1, 1)))
    return [pts[k + 1][:2] for k in np.flatnonzero(turn > min_turn_deg)]


def _is_corner_path(path):
    """Whether ``path`` is the thesis's corner (in BLU or scaled from mm): where its error matters is a corner."""
    from axislab.contour.paths import CornerPath, ScaledPath

    while isinstance(path, ScaledPath):
        path = path.path
    return isinstance(path, CornerPath)


def _nearest_on(poly, p):
    """The point of the polyline ``poly`` (rows of x, y) nearest to ``p``."""
    if len(poly) < 2:
        return poly[0]
    a, ab = poly[:-1], np.diff(poly, axis=0)
    length2 = np.sum(ab * ab, axis=1)
    t = np.clip(np.sum((p - a) * ab, axis=1) / np.where(length2 > 0, length2, 1.0), 0.0, 1.0)
    q = a + t[:, None] * ab
    return q[int(np.argmin(np.sum((q - p) ** 2, axis=1)))]


@dataclasses.dataclass(frozen=True)
class Window:
    """A square enlargement of an X-Y view.

    Attributes
    ----------
    centre : ndarray
        Its centre (x, y) [BLU].
    side : float
        Its side [BLU].
    where : str
        What it is centred on: ``"at the corner nearest the largest error"``, ``"at corner 2 of 3"`` or
        ``"around the largest error"``.
    largest : float
        The largest path error of the runs drawn (:attr:`Run.max_path_error`) [BLU].
    run : str
        The controller of the run with that error.
    point : ndarray
        Where that run was at that error (x, y) [BLU].
    multiple : float or None
        ``side / largest`` (two significant digits), or None when the window is :data:`ZOOM_MIN_SIDE`.
    capped : bool
        Whether :data:`ZOOM_MULTIPLE` times the error would have exceeded :data:`ZOOM_MAX_SHARE` of the
        whole view, so the multiple is smaller.
    view : float
        The whole view's extent: the larger side of the box of the path and the runs [BLU].
    """

    centre: np.ndarray
    side: float
    where: str
    largest: float
    run: str
    point: np.ndarray
    multiple: float = None
    capped: bool = False
    view: float = 0.0

    @property
    def limits(self):
        """``((x0, x1), (y0, y1))`` of the window [BLU]."""
        h = self.side / 2
        return (self.centre[0] - h, self.centre[0] + h), (self.centre[1] - h, self.centre[1] + h)

    def title(self):
        """What the window is centred on, and its size against the largest error (two or three lines)."""
        err = f"the largest error ({_blu(self.largest)} BLU, {self.run})"
        if self.multiple is None:
            size = f"window {_blu(self.side)} BLU, the smallest drawn;\n{err}"
        else:
            size = f"window {_blu(self.side)} BLU = {self.multiple:g} × {err}"
            if self.capped:
                size += f"\n({ZOOM_MULTIPLE:g} × would be more than {ZOOM_MAX_SHARE:.0%} of the whole view)"
        return f"enlarged {self.where}\n{size}"


def _blu(v):
    """A length in BLU as a title gives it: whole counts from 100 on, three digits below."""
    return f"{v:.0f}" if abs(v) >= 100 else f"{v:.3g}"


def zoom_window(runs, centre=None, where=None):
    """The enlargement of the X-Y view of ``runs`` (on one path).

    Its side is :data:`ZOOM_MULTIPLE` times the largest path error of the runs (less, down to
    :data:`ZOOM_MIN_MULTIPLE`, where that would exceed :data:`ZOOM_MAX_SHARE` of the whole view; at
    least :data:`ZOOM_MIN_SIDE`). It is centred on ``centre`` when given; else, on the thesis's corner
    path, on the corner nearest the largest error (Figs 4.6-4.7 enlarge a corner), and on any other
    path (a circle, a line, a G-code part) midway between the point of the largest error and the path
    it is measured to.

    Parameters
    ----------
    runs : list of Run
        Runs of one path; the first gives the master polyline.
    centre : array_like, optional
        The window's centre (x, y) [BLU], with ``where`` saying what it is.
    where : str, optional
        What ``centre`` is, for the title (``"at corner 1 of 2"``).

    Returns
    -------
    Window
    """
    r0 = runs[0]
    worst = max(runs, key=lambda r: r.max_path_error)
    largest = float(worst.max_path_error)
    point = (worst.position[worst.worst_index, :2] if len(worst.position) else r0.master[0, :2]).astype(float)
    xy = np.vstack([r0.master[:, :2]] + [r.position[:, :2] for r in runs if len(r.position)])
    span = float(np.ptp(xy, axis=0).max()) if len(xy) > 1 else 0.0
    if centre is None:
        found = corners(r0.master) if _is_corner_path(r0.path) else []
        if found:
            centre = min(found, key=lambda c: float(np.hypot(*(c - point))))
            where = "at the corner nearest the largest error"
        else:
            ref = worst.slave_reference[:, :2] if len(worst.slave_reference) else r0.master[:, :2]
            centre = (point + _nearest_on(ref, point)) / 2
            where = "around the largest error"
    multiple, capped = ZOOM_MULTIPLE, False
    if largest > 0 and span > 0 and multiple * largest > ZOOM_MAX_SHARE * span:
        multiple, capped = max(ZOOM_MIN_MULTIPLE, ZOOM_MAX_SHARE * span / largest), True
    multiple = float(f"{multiple:.2g}")
    side = multiple * largest
    if side < ZOOM_MIN_SIDE:
        side, multiple, capped = ZOOM_MIN_SIDE, None, False
    return Window(np.asarray(centre, float)[:2], side, where or "", largest, worst.controller.name, point,
                  multiple, capped, span)


def _trace(r):
    """Rows of ``r.position`` for the whole view: each column's extremes of x, y and the path error."""
    from axislab.report.decimate import envelope

    pos = r.position
    if len(pos) <= 2 * PATH_COLUMNS + 2:
        return pos[:, :2]
    k = np.unique(np.concatenate([envelope(pos[:, 0], PATH_COLUMNS), envelope(pos[:, 1], PATH_COLUMNS),
                                  envelope(r.path_error, PATH_COLUMNS)]))
    return pos[k, :2]


def _in_window(pos, window):
    """Rows of ``pos`` inside ``window`` with their neighbours, NaN between runs of them (a long run's
    every sample where the enlargement shows it, and no line across the window between its visits)."""
    if len(pos) <= 2 * PATH_COLUMNS + 2:
        return pos[:, :2]
    inside = np.all(np.abs(pos[:, :2] - window.centre) <= window.side / 2, axis=1)
    keep = np.flatnonzero(inside | np.r_[inside[1:], False] | np.r_[False, inside[:-1]])
    out = pos[keep, :2].astype(float)
    return np.insert(out, np.flatnonzero(np.diff(keep) > 1) + 1, np.nan, axis=0)


def xy_figure(runs, title=None, *, window=None, styles=None):
    """X-Y paths of one or more runs on the same path: the whole view with the enlargement marked, and
    the enlargement (:func:`zoom_window`, or ``window``).

    Parameters
    ----------
    runs : list of Run
        Runs of one path.
    title : str, optional
        The whole view's title (default: the path's name).
    window : Window, optional
        The enlargement (default ``zoom_window(runs)``).
    styles : list of int, optional
        Each run's :func:`axislab.plot.style` index (default 0, 1, ...): a run keeps its style from the
        overlay of every run to its own figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.patches import Rectangle
    from matplotlib.ticker import MaxNLocator

    r0 = runs[0]
    styles = list(range(len(runs))) if styles is None else list(styles)
    w = window or zoom_window(runs)
    fig = figure(13, 5.6)
    whole, zoom = fig.subplots(1, 2)
    for a, show in ((whole, True), (zoom, False)):
        a.plot(r0.master[:, 0], r0.master[:, 1], color="0.6", lw=2.5, label="master polyline" if show else None)
        a.plot(r0.slave_reference[:, 0], r0.slave_reference[:, 1], "k:", lw=0.9,
               label="slave reference" if show else None)
        for r, s in zip(runs, styles):
            p = _trace(r) if show else _in_window(r.position, w)
            a.plot(p[:, 0], p[:, 1], lw=1.3, label=r.controller.name if show else None, **line_style(s))
        a.plot(*w.point, "o", mfc="none", mec="k", ms=9,
               label=f"largest error, {_blu(w.largest)} BLU ({w.run})" if show else None)
        a.set_xlabel(f"{r0.axis_names[0]} [BLU]")
        a.set_ylabel(f"{r0.axis_names[1]} [BLU]")
        a.grid(True, alpha=0.3)
    (x0, x1), (y0, y1) = w.limits
    whole.add_patch(Rectangle((x0, y0), w.side, w.side, fill=False, ec="k", lw=1.0, ls="--",
                              label="the window enlarged at right"))
    if w.side < 0.1 * w.view:         # a window of a few BLU on a part of thousands is a dot: point at it
        whole.annotate("enlarged at right", w.centre, xytext=(25, 25), textcoords="offset points", fontsize=8,
                       arrowprops=dict(arrowstyle="->", lw=0.8))
    whole.set_aspect("equal", adjustable="datalim")
    whole.set_title(title or r0.path.name)
    zoom.set_xlim(x0, x1)
    zoom.set_ylim(y0, y1)
    zoom.set_aspect("equal", adjustable="box")
    zoom.xaxis.set_major_locator(MaxNLocator(4))      # a small window far from 0 has long tick labels
    zoom.set_title(w.title(), fontsize=9)
    fig.legend(*whole.get_legend_handles_labels(), loc="outside right upper", fontsize=8)
    return fig


def corner_figures(runs, title=None):
    """One figure per corner of the path with every run overlaid (``axislab compare --out``): the whole
    view with the corner's window marked, and the window (:func:`zoom_window` centred on the corner)."""
    found = corners(runs[0].master)
    name = title or runs[0].path.name
    return [xy_figure(runs, f"{name}: corner {n} of {len(found)}",
                      window=zoom_window(runs, c, f"at corner {n} of {len(found)}"))
            for n, c in enumerate(found, start=1)]


def error_figure(run):
    """Path error, following errors and the state line against time (chatter as its range and mean)."""
    fig = figure(9, 6.5)
    a1, a2, a3 = fig.subplots(3, 1, sharex=True, height_ratios=[2, 2, 1])
    t = run.time
    draw_series(a1, t, run.path_error, label="to slave reference path", lw=1.2, **line_style(0))
    draw_series(a1, t, run.path_error_master, label="to master polyline", lw=0.8, **line_style(1))
    a1.set_ylabel("path error [BLU]")
    a1.legend(fontsize=8)
    for k, name in enumerate(run.axis_names):
        draw_series(a2, t, run.error[:, k], label=name, lw=1.0, **line_style(k))
    a2.set_ylabel("following error [BLU]")
    a2.legend(fontsize=8)
    how = draw_series(a3, t, np.asarray(run.state_line, float), label="state line", step=True,
                      mean_label="share of the time high", color="k", lw=1.0)
    if how == "band":
        a3.legend(fontsize=7, loc="center right")
    a3.set_ylim(-0.2, 1.2)
    a3.set_yticks([0, 1], ["low", "high"])
    a3.set_ylabel("state line")
    a3.set_xlabel("time [s]")
    for a in (a1, a2, a3):
        a.grid(True, alpha=0.3)
    a1.set_title(f"{run.path.name}: {run.controller.name} ({run.status})")
    return fig


def current_figure(run):
    """Motor currents against time with the current limits (chatter as its range and mean)."""
    fig = figure(9, 3.5)
    a = fig.subplots()
    for k, name in enumerate(run.axis_names):
        draw_series(a, run.time, run.current[:, k], label=name, lw=1.0, **line_style(k))
    for lim in set(run.current_limits):
        a.axhline(lim, color="k", lw=0.6, ls=":")
        a.axhline(-lim, color="k", lw=0.6, ls=":")
    a.set_xlabel("time [s]")
    a.set_ylabel("current [A]")
    a.grid(True, alpha=0.3)
    a.legend(fontsize=8)
    a.set_title(f"{run.path.name}: {run.controller.name}")
    return fig


def run_figures(run, index=0):
    """The figures of one run: ``xy`` (two or more axes), ``errors`` and ``currents``; ``index`` is the
    run's :func:`axislab.plot.style` in its X-Y view."""
    figs = {}
    if run.n_axes >= 2:
        figs["xy"] = xy_figure([run], f"{run.path.name}: {run.controller.name}", styles=[index])
    figs["errors"] = error_figure(run)
    figs["currents"] = current_figure(run)
    return figs


def path_figures(runs):
    """Every figure of a set of runs: an overlay of all runs per path (``PATH-xy-all``), then each
    run's figures as ``PATH-CONTROLLER-KIND`` (the run in the style it has in the overlay)."""
    figs, by_path = {}, {}
    for r in runs:
        by_path.setdefault(r.path.name, []).append(r)
    for name, rs in by_path.items():
        if rs[0].n_axes >= 2:
            figs[f"{name}-xy-all"] = xy_figure(rs, name)
        for i, r in enumerate(rs):
            for kind, fig in run_figures(r, i).items():
                figs[f"{name}-{r.controller.name}-{kind}"] = fig
    return figs
