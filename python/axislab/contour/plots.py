"""Plots of contouring runs: the X-Y path with an enlargement of its worst point (like Figs 4.6-4.7 of
Seethaler (1993)), errors and the state line against time, and the currents."""

import os

import numpy as np

from axislab.plot import figure, save


def _slug(text):
    return "".join(c if c.isalnum() else "-" for c in text.lower()).strip("-")


def _sharpest_corner(master):
    """The first master sample where the path turns most sharply, or None for a straight path."""
    d = np.diff(master[:, :2], axis=0)
    keep = np.linalg.norm(d, axis=1) > 0
    pts, d = master[:-1][keep], d[keep]
    if len(d) < 2:
        return None
    u = d / np.linalg.norm(d, axis=1)[:, None]
    turn = np.arccos(np.clip(np.sum(u[1:] * u[:-1], axis=1), -1, 1))
    k = int(np.argmax(turn))
    return pts[k + 1] if turn[k] > 1e-3 else None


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


def corner_figures(runs, title=None):
    """One enlargement per corner of the path with every run overlaid (``axislab compare --out``)."""
    r0 = runs[0]
    typical = float(np.median([r.max_path_error for r in runs]))
    span = np.ptp(r0.master[:, :2], axis=0).max() if len(r0.master) > 1 else 1.0
    half = max(4 * typical, 0.02 * span, 20.0)
    figs = []
    for n, c in enumerate(corners(r0.master), start=1):
        fig = figure(6, 6)
        ax = fig.add_subplot()
        ax.plot(r0.master[:, 0], r0.master[:, 1], "k-", lw=1.0, label="master polyline")
        for r in runs:
            ax.plot(r.position[:, 0], r.position[:, 1], lw=1.2, label=r.controller.name)
        ax.set_xlim(c[0] - half, c[0] + half)
        ax.set_ylim(c[1] - half, c[1] + half)
        ax.set_aspect("equal", adjustable="box")
        ax.set_title(f"{title or r0.path.name}: corner {n}")
        ax.legend(fontsize=7)
        ax.grid(True, alpha=0.3)
        figs.append(fig)
    return figs


def _zoom_window(runs):
    """A square window: for one run around its worst point; for several (like Figs 4.6-4.7) around the
    path's first sharpest corner, sized by the median run's error so the better controllers stay visible."""
    r0 = runs[0]
    span = np.ptp(r0.master[:, :2], axis=0).max() if len(r0.master) > 1 else 1.0
    corner = _sharpest_corner(r0.master) if len(runs) > 1 else None
    if corner is None:
        worst = max(runs, key=lambda r: r.max_path_error)
        i = int(np.argmax(worst.path_error)) if len(worst.path_error) else 0
        centre = worst.position[i, :2] if len(worst.position) else np.zeros(2)
        return centre, max(3 * worst.max_path_error, 0.04 * span, 20.0)
    typical = float(np.median([r.max_path_error for r in runs]))
    return corner[:2], max(4 * typical, 0.02 * span, 20.0)


def xy_figure(runs, title=None):
    """X-Y paths of one or more runs on the same path, with an enlargement of the worst point."""
    fig = figure(11, 5)
    ax, zoom = fig.subplots(1, 2)
    r0 = runs[0]
    for a in (ax, zoom):
        a.plot(r0.master[:, 0], r0.master[:, 1], "k-", lw=1.0, label="master polyline")
        a.plot(r0.slave_reference[:, 0], r0.slave_reference[:, 1], "k--", lw=0.8, label="slave reference")
        for r in runs:
            a.plot(r.position[:, 0], r.position[:, 1], lw=1.2, label=r.controller.name)
        a.set_xlabel(f"{r0.axis_names[0]} [BLU]")
        a.set_ylabel(f"{r0.axis_names[1]} [BLU]")
        a.grid(True, alpha=0.3)
    centre, half = _zoom_window(runs)
    zoom.set_xlim(centre[0] - half, centre[0] + half)
    zoom.set_ylim(centre[1] - half, centre[1] + half)
    zoom.set_aspect("equal", adjustable="box")
    zoom.set_title("enlargement at the largest path error" if len(runs) == 1 else "enlargement at the corner")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(title or r0.path.name)
    ax.legend(fontsize=8)
    return fig


def error_figure(run):
    """Path error, following errors and the state line against time."""
    fig = figure(9, 6)
    a1, a2, a3 = fig.subplots(3, 1, sharex=True, height_ratios=[2, 2, 1])
    a1.plot(run.time, run.path_error, label="to slave reference path")
    a1.plot(run.time, run.path_error_master, lw=0.8, label="to master polyline")
    a1.set_ylabel("path error [BLU]")
    a1.legend(fontsize=8)
    for k, name in enumerate(run.axis_names):
        a2.plot(run.time, run.error[:, k], label=name)
    a2.set_ylabel("following error [BLU]")
    a2.legend(fontsize=8)
    a3.step(run.time, run.state_line, where="post")
    a3.set_ylim(-0.2, 1.2)
    a3.set_yticks([0, 1], ["low", "high"])
    a3.set_ylabel("state line")
    a3.set_xlabel("time [s]")
    for a in (a1, a2, a3):
        a.grid(True, alpha=0.3)
    a1.set_title(f"{run.path.name}: {run.controller.name} ({run.status})")
    return fig


def current_figure(run):
    """Motor currents against time with the current limits."""
    fig = figure(9, 3.5)
    a = fig.subplots()
    for k, name in enumerate(run.axis_names):
        a.plot(run.time, run.current[:, k], label=name)
    for lim in set(run.current_limits):
        a.axhline(lim, color="k", lw=0.6, ls=":")
        a.axhline(-lim, color="k", lw=0.6, ls=":")
    a.set_xlabel("time [s]")
    a.set_ylabel("current [A]")
    a.grid(True, alpha=0.3)
    a.legend(fontsize=8)
    a.set_title(f"{run.path.name}: {run.controller.name}")
    return fig


def run_figures(run):
    """The figures of one run: ``xy`` (two or more axes), ``errors`` and ``currents``."""
    figs = {}
    if run.n_axes >= 2:
        figs["xy"] = xy_figure([run], f"{run.path.name}: {run.controller.name}")
    figs["errors"] = error_figure(run)
    figs["currents"] = current_figure(run)
    return figs


def path_figures(runs):
    """Every figure of a set of runs: an overlay of all runs per path (``PATH-xy-all``), then each
    run's figures as ``PATH-CONTROLLER-KIND``."""
    figs, by_path = {}, {}
    for r in runs:
        by_path.setdefault(r.path.name, []).append(r)
    for name, rs in by_path.items():
        if rs[0].n_axes >= 2:
            figs[f"{name}-xy-all"] = xy_figure(rs, name)
        for r in rs:
            for kind, fig in run_figures(r).items():
                figs[f"{name}-{r.controller.name}-{kind}"] = fig
    return figs


def write_all(runs, out_dir):
    """All plots of a scenario: one overlay per path, three figures per run. Returns the file names."""
    os.makedirs(out_dir, exist_ok=True)
    written = []
    by_path = {}
    for r in runs:
        by_path.setdefault(r.path.name, []).append(r)
    for name, rs in by_path.items():
        if rs[0].n_axes >= 2:
            written.append(save(xy_figure(rs, name), os.path.join(out_dir, f"{_slug(name)}-xy-all.png")))
        for r in rs:
            prefix = f"{_slug(name)}-{_slug(r.controller.name)}"
            if r.n_axes >= 2:
                written.append(save(xy_figure([r], f"{name}: {r.controller.name}"),
                                    os.path.join(out_dir, f"{prefix}-xy.png")))
            written.append(save(error_figure(r), os.path.join(out_dir, f"{prefix}-errors.png")))
            written.append(save(current_figure(r), os.path.join(out_dir, f"{prefix}-currents.png")))
    return written
