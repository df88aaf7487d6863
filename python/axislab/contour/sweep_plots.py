"""Plots of a sweep: the Pareto front of traverse time against path error with Table 4.1's presets
marked, and heat maps of each objective over two swept parameters."""

import numpy as np

from axislab.contour.sweep_spec import OBJECTIVES
from axislab.plot import DASHES, figure, style

#: A parameter with at most this many distinct values is a heat map's axis as it is; one with more is
#: binned into this many equal bins (random and Sobol sweeps).
MAX_CELLS = 16

#: The Pareto plot's marker for each of :data:`axislab.plot.DASHES`: a controller's colour and marker
#: are its style's colour and dash.
MARKERS = ("o", "s", "^", "D")


def objective_label(name):
    """An objective's name with its unit suffix (``traverse_time`` -> ``traverse_time_s``)."""
    return name + OBJECTIVES.get(name, "")


def pareto_figure(result):
    """Every ok row (a colour and marker per controller), the front as a staircase, the presets as stars."""
    a, b = result.spec.pareto[:2]
    fig = figure(7.5, 5.0)
    ax = fig.add_subplot()
    status = result.row_status()
    xa, xb = result.row_objective(a), result.row_objective(b)
    n = result.n_points
    for k, c in enumerate(result.controllers):
        rows = np.arange(k * n, (k + 1) * n)
        ok = rows[status[rows] == "ok"]
        colour, dash = style(k)           # past 24 controllers the colours repeat with another marker
        ax.scatter(xa[ok], xb[ok], s=10, alpha=0.5, color=colour, marker=MARKERS[DASHES.index(dash)],
                   label=f"{c} ({len(ok)} ok points)")
    front = result.pareto()
    if len(front):
        ax.step(xa[front], xb[front], where="post", color="k", lw=1.2, label=f"Pareto front ({len(front)} points)")
        ax.plot(xa[front], xb[front], "ko", ms=3)
    at = {}
    for p in result.presets:          # presets on one point (absolute error and velocity spline) share a label
        pa, pb = p.get(objective_label(a)), p.get(objective_label(b))
        if pa is not None and pb is not None and np.isfinite(pa) and np.isfinite(pb):
            at.setdefault((pa, pb), []).append(p["controller"])
    for (pa, pb), names in at.items():
        ax.plot(pa, pb, "*", ms=12, mec="k", mfc="gold")
        ax.annotate(" = ".join(names), (pa, pb), textcoords="offset points", xytext=(6, 4), fontsize=7)
    ax.plot([], [], "*", ms=12, mec="k", mfc="gold", label="Table 4.1 presets (nominal settings)")
    ax.set_xlabel(objective_label(a))
    ax.set_ylabel(objective_label(b))
    if len(front) and np.nanmin(xb[front]) > 0:
        ax.set_yscale("log")            # the front spans decades of path error
    ax.set_title(f"{result.path.name}: {a} against {b}")
    ax.legend(fontsize=7)
    ax.grid(True, alpha=0.3)
    return fig


def heatmap_cells(x):
    """``(cells, index of each value)`` for one heat-map axis: the distinct values when there are at most
    :data:`MAX_CELLS` of them, else the centres of that many equal bins."""
    u = np.unique(x)
    if len(u) <= MAX_CELLS:
        return u, np.searchsorted(u, x)
    edges = np.linspace(u[0], u[-1], MAX_CELLS + 1)
    centres = (edges[:-1] + edges[1:]) / 2
    return centres, np.clip(np.searchsorted(edges, x, side="right") - 1, 0, MAX_CELLS - 1)


def heatmap_grids(result, objective):
    """``(x cells, y cells, grids, (lo, hi), x parameter, y parameter)``: for each controller, the grid of
    ``objective`` over the two ``spec.heatmap`` parameters, each cell the best (smallest) value over the
    other parameters among its ok points (NaN where none is ok), and the range over all grids."""
    kx, ky = result.spec.heatmap
    cx, ix = heatmap_cells(result.values[kx])
    cy, iy = heatmap_cells(result.values[ky])
    grids = []
    for c in result.controllers:
        v = np.where(result.status_by[c] == "ok", result.figures_by[c][objective], np.nan)
        g = np.full((len(cy), len(cx)), np.inf)
        np.minimum.at(g, (iy, ix), np.where(np.isnan(v), np.inf, v))
        grids.append(np.where(np.isinf(g), np.nan, g))
    finite = np.concatenate([g[np.isfinite(g)] for g in grids]) if grids else np.zeros(0)
    lo, hi = (float(finite.min()), float(finite.max())) if len(finite) else (0.0, 1.0)
    px = [p for p in result.spec.parameters if p.key == kx][0]
    py = [p for p in result.spec.parameters if p.key == ky][0]
    return cx, cy, grids, (lo, hi), px, py


def heatmap_figure(result, objective):
    """``objective`` over the two ``spec.heatmap`` parameters, one panel per controller: each cell the
    best (smallest) value over the other parameters among its ok points; blank where none is ok."""
    cx, cy, grids, (lo, hi), px, py = heatmap_grids(result, objective)
    m = len(result.controllers)
    fig = figure(4.2 * m + 1.0, 4.0)
    axes = fig.subplots(1, m, squeeze=False)[0]
    for ax, c, g in zip(axes, result.controllers, grids):
        im = ax.imshow(g, origin="lower", aspect="auto", vmin=lo, vmax=hi, cmap="viridis")
        ax.set_xticks(range(len(cx)), [f"{x:.3g}" for x in cx], fontsize=7, rotation=45)
        ax.set_yticks(range(len(cy)), [f"{y:.3g}" for y in cy], fontsize=7)
        ax.set_xlabel(px.column)
        ax.set_ylabel(py.column)
        ax.set_title(c, fontsize=9)
    fig.colorbar(im, ax=list(axes), label=objective_label(objective) + " (best over the other parameters)")
    fig.suptitle(f"{result.path.name}: {objective_label(objective)}", fontsize=10)
    return fig


def figures(result):
    """``PATH-pareto`` and, with two heat-map parameters, ``PATH-heatmap-OBJECTIVE`` per objective."""
    out = {f"{result.path.name}-pareto": pareto_figure(result)}
    if len(result.spec.heatmap) == 2:
        for o in result.spec.objectives:
            out[f"{result.path.name}-heatmap-{o}"] = heatmap_figure(result, o)
    return out
