"""The sections of an actuator report (docs/actuator.md, Pasch 1984 ch. 3-6): the controller's gains and the
step table, each step's response (position and set point, speed, the motor's valve and air pressure, the
brake's coil current, the D/A command and the two torques, on linked time axes), the operating region
(Figs 24-25), and each study's family of responses with its table. Long series are thinned by
:func:`axislab.report.decimate.envelope` (every peak kept)."""

from __future__ import annotations

import numpy as np

from axislab.plot import style
from axislab.report.contour_page import TIME_COLUMNS
from axislab.report.decimate import envelope
from axislab.report.page import counter

#: The panels of a step's response: (title, [(trace name, series attribute, at the samples?)]).
PANELS = (
    ("position [counts]", (("position", "position", False), ("set point", "reference", True))),
    ("speed [rad/s]", (("speed", "speed", False),)),
    ("motor: valve, air pressure, hold (0-1)", (("valve command", "valve", True), ("air pressure (relative)", "pressure", False),
                                                ("hold mode", "holding", True))),
    ("brake: coil current [A]", (("coil current", "coil_current", False),)),
    ("D/A command (0-255)", (("D/A output", "dac", True),)),
    ("torque [N·m]", (("motor torque", "motor_torque", False), ("brake torque", "brake_torque", False))),
)
#: Each panel's share of the figure's height: the position, the one to read first, gets most.
ROW_HEIGHTS = (0.3, 0.14, 0.14, 0.14, 0.14, 0.14)



def sections(page, report, progress=None):
    """Add the actuator report's sections to ``page``: the gains, the steps, the operating region, the
    studies.

    Parameters
    ----------
    page : axislab.report.page.Page
    report : axislab.actuators.report.ActuatorReport
        From :func:`run`.
    progress : callable, optional
        ``progress(i, n, label)``, called after each figure.
    """
    from axislab.actuators.report import gains_line

    scen = report.parsed_scenario
    steps, studies = report.steps, report.studies
    total = len(steps) + 1 + len(studies)

    drawn = counter(progress, total)

    page.heading("The controller")
    page.text(gains_line(scen.actuator, scen.controller))
    if steps:
        page.heading("Steps")
        _step_table(page, steps)
        for r in steps:
            page.heading(f"{r.name}: {r.status}", level=3)
            _step(page, r)
            drawn(r.name)
    page.heading("The operating region (Figs 24-25)")
    _region(page, scen.actuator)
    drawn("the operating region")
    for s in studies:
        page.heading(f"Study: {s.title}" + ("" if s.status == "ok" else f" [{s.status}]"))
        if s.headline:
            page.text(s.headline)
        page.table([h for h, _, _ in s.columns], study_rows(s))
        if s.references:
            page.text("lin settle: unstable where the linear loop's error grows (its largest over the run's last "
                      "third exceeds its largest over the middle third), not_settled where it decays but ends "
                      "outside the settling band.", cls="note")
        _study(page, s)
        drawn(s.name)


def grows(run):
    """Whether a run's error from its set point grows: its largest ``|set point - position|`` over the
    run's last third is at least its largest over the middle third. A stable loop's error decays (or
    stays in its band); an unstable one's grows until the D/A's range bounds it. (A border study's linear
    loops at A = 0.15-0.6 on the no-reversal border do: their D/A swings over its whole 0-255.)

    Parameters
    ----------
    run : axislab.actuators.run.ActuatorRun

    Returns
    -------
    bool

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> t = np.linspace(0, 1, 301)
    >>> grows(SimpleNamespace(position=1 - np.exp(2 * t) * np.cos(40 * t), reference=np.ones(301)))
    True
    >>> grows(SimpleNamespace(position=1 - np.exp(-2 * t) * np.cos(40 * t), reference=np.ones(301)))
    False
    """
    x = np.asarray(run.position, float)
    r = np.asarray(run.reference, float)
    e = np.abs((r[-1] if len(r) else 0.0) - x)
    n = len(e)
    if n < 3:
        return False
    return bool(e[2 * n // 3:].max() >= e[n // 3:2 * n // 3].max() > 0)


def study_rows(s):
    """A study's table as the page shows it: the library's rows, with a border study's blank linear
    settling time (its linear loop never settled) said in words: ``unstable`` where the linear loop
    :func:`grows`, else its status.

    Parameters
    ----------
    s : axislab.actuators.studies.ActuatorStudy

    Returns
    -------
    list of list
        One list of cells per row, in ``s.columns``' order.
    """
    rows = []
    for i, row in enumerate(s.rows):
        cells = []
        for _, k, _ in s.columns:
            v = row.get(k)
            if k == "linear_settling_time_s" and v is None and i < len(s.references):
                ref = s.references[i]
                v = "unstable" if grows(ref) else ref.status
            cells.append(v)
        rows.append(cells)
    return rows


def _step_table(page, steps):
    from axislab.actuators.step_table import STEP_COLUMNS

    page.table([h for h, _, _ in STEP_COLUMNS], [[r.to_dict()[k] for _, k, _ in STEP_COLUMNS] for r in steps])
    page.text("ok: ends inside the settling band (the widest of 2 % of the step, the hold band and one count) "
              "over the run's last 5 %; not_settled: does not; diverged: the core stopped the run.", cls="note")


def thinned(t, y):
    """A series thinned for drawing: :func:`envelope` to :data:`TIME_COLUMNS` columns, every column's
    extremes kept.

    Parameters
    ----------
    t, y : array_like
        Times and values, equally long.

    Returns
    -------
    t, y : numpy.ndarray
        The kept samples, as float32 (plotly's binary arrays).

    Examples
    --------
    >>> t = np.arange(10_000) * 1e-4
    >>> x, y = thinned(t, np.sin(40 * t))
    >>> len(y) <= 2002, float(y.max()) == float(np.float32(np.sin(40 * t).max()))
    (True, True)
    """
    y = np.asarray(y, float)
    k = envelope(y, TIME_COLUMNS)
    return np.asarray(t, float)[k].astype(np.float32), y[k].astype(np.float32)


def _step(page, r):
    """One step run against time: :data:`PANELS` on linked time axes (zoom one and all follow); the
    controller's outputs (set point, valve, hold, D/A) held over each sample."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    fig = make_subplots(rows=len(PANELS), cols=1, shared_xaxes=True, row_heights=list(ROW_HEIGHTS),
                        subplot_titles=[p[0] for p in PANELS], vertical_spacing=0.035)
    k = 0
    for row, (_, traces) in enumerate(PANELS, start=1):
        for name, attr, sampled in traces:
            t = r.sample_time if sampled else r.time
            x, y = thinned(t, getattr(r, attr))
            colour, dash = style(k)
            fig.add_trace(go.Scatter(x=x, y=y, mode="lines", name=name,
                                     line=dict(color=colour, dash="dot" if attr == "reference" else dash, width=1.5,
                                               shape="hv" if sampled else "linear")), row=row, col=1)
            k += 1
    band = r.settling_band()
    for sgn in (1, -1):
        fig.add_hline(y=r.set_point + sgn * band, line=dict(color="#999", dash="dash", width=1), row=1, col=1)
    fig.update_xaxes(title_text="time [s]", row=len(PANELS), col=1)
    label = r.name if r.model in r.name else f"{r.name} ({r.model} model)"
    fig.update_layout(title=f"{label}: {r.status} (the settling band ±{band:.3g} counts dashed; zoom one panel, "
                            "all follow)", legend=dict(font=dict(size=10)))
    page.figure(fig, height=1000)


def _region(page, actuator):
    """Fig 24, the net torque range against speed with the air on in the + direction, beside Fig 25's
    voltage-controlled DC motor of the same stall torque and no-load speed (and its current limit)."""
    import plotly.graph_objects as go

    w0 = actuator.motor.no_load_speed()
    # The PNG's speeds, with the motor curve's own points (its knee is its peak) and both sides of
    # standstill, where the region jumps (backdriven, the brake adds to the motor's torque).
    lo, hi = -0.3 * w0, 1.05 * w0
    knots = [s for s in actuator.motor.speeds if lo < s < hi]
    w = np.unique(np.r_[np.linspace(lo, hi, 600), knots, 0.0, -1e-9 * w0])
    low, high = actuator.operating_region(w)
    dlow, dhigh = actuator.dc_motor_region(w)
    clow, chigh = actuator.dc_motor_region(w, current_limited=True)
    fig = go.Figure()
    fig.add_trace(go.Scatter(x=np.r_[w, w[::-1]], y=np.r_[low, high[::-1]], fill="toself", mode="lines",
                             name="hybrid, air on (+) (Fig 24)", line=dict(color="#2E91E5", width=1),
                             fillcolor="rgba(46,145,229,0.25)"))
    fig.add_trace(go.Scatter(x=w, y=actuator.motor.torque(np.maximum(w, 0)), mode="lines", name="air motor",
                             line=dict(color="#1CA71C", width=2)))
    fig.add_trace(go.Scatter(x=np.r_[w, [None], w], y=np.r_[dhigh, [None], dlow], mode="lines",
                             name="DC motor at ±V1 (Fig 25)", line=dict(color="#FB0D0D", dash="dash", width=1)))
    fig.add_trace(go.Scatter(x=np.r_[w, w[::-1]], y=np.r_[clow, chigh[::-1]], fill="toself", mode="lines",
                             name="DC motor, current-limited", line=dict(color="#FB0D0D", dash="dot", width=1),
                             fillcolor="rgba(251,13,13,0.08)"))
    fig.add_vline(x=0, line=dict(color="#555", width=1))
    fig.add_hline(y=0, line=dict(color="#555", width=1))
    fig.update_layout(title="The hybrid actuator's torque range against a DC motor's (Pasch 1984, Figs 24-25)",
                      xaxis_title="speed [rad/s]", yaxis_title="net torque [N·m]", legend=dict(font=dict(size=10)))
    page.figure(fig, height=480)


def member_scale(row):
    """What a member's position is divided by on the study's plot: its step (``size_counts``), else the
    studies' default 50 counts (as the PNG does).

    Parameters
    ----------
    row : dict
        The member's row of its study.

    Returns
    -------
    float
        [counts].

    Examples
    --------
    >>> member_scale({"member": "800 counts", "size_counts": 800.0}), member_scale({"member": "T=2 ms"})
    (800.0, 50.0)
    """
    return row.get("size_counts") or 50.0


def member_style(i):
    """``(colour, dash)`` of a study's member ``i``: :func:`axislab.plot.style`'s in turn, its dotted ones
    left out, so that a dotted line is always a border study's linear loop (past the 12th member the
    styles' dashes change, and the 14th's own line would be its colour's first member's linear loop).

    Examples
    --------
    >>> [member_style(i)[1] for i in (0, 12, 13)]
    ['solid', 'dash', 'dashdot']
    >>> len({member_style(i) for i in range(40)}), any(member_style(i)[1] == "dot" for i in range(40))
    (40, False)
    """
    k = -1
    for _ in range(i + 1):
        k += 1
        while style(k)[1] == "dot":
            k += 1
    return style(k)


def _study(page, s):
    """Every member's position over its step against time, one colour per member; a border study's
    linear reference dotted in its member's colour (one legend entry hides both; "linear loop unstable"
    in it where that loop :func:`grows`), its y range set by the members' own responses and the set
    point; the set point (one line where every member's is the same) dash-dotted."""
    import plotly.graph_objects as go

    fig = go.Figure()
    own = []                              # the members' own (drawn) positions and set points, for the y range
    points = []
    for i, (row, r) in enumerate(zip(s.rows, s.runs)):
        colour, dash = member_style(i)
        name = str(row["member"])
        if s.references and grows(s.references[i]):
            name += " (linear loop unstable)"
        size = member_scale(row)
        x, y = thinned(r.time, np.asarray(r.position, float) / size)
        own.append(y)
        fig.add_trace(go.Scatter(x=x, y=y, mode="lines", name=name, legendgroup=name,
                                 line=dict(color=colour, dash=dash, width=1.5)))
        if s.references:
            ref = s.references[i]
            x, y = thinned(ref.time, np.asarray(ref.position, float) / size)
            fig.add_trace(go.Scatter(x=x, y=y, mode="lines", name=name, legendgroup=name, showlegend=False,
                                     line=dict(color=colour, dash="dot", width=1)))
        points.append((name, colour, np.asarray(r.sample_time, float), np.asarray(r.reference, float) / size,
                       float(r.time[-1]) if len(r.time) else 0.0))
    levels = {float(v) for _, _, _, sp, _ in points for v in sp}
    if len(levels) == 1:                  # one step for all (normalised): one line
        v = levels.pop()
        end = max(p[4] for p in points)
        fig.add_trace(go.Scatter(x=[0.0, end], y=[v, v], mode="lines", name="set point",
                                 line=dict(color="#222", dash="dashdot", width=1)))
        own.append(np.array([v]))
    else:                                 # each member's own, in its group
        for name, colour, t, sp, _ in points:
            fig.add_trace(go.Scatter(x=t, y=sp, mode="lines", name=name, legendgroup=name, showlegend=False,
                                     hovertemplate="set point %{y:.3g}<extra></extra>",
                                     line=dict(color=colour, dash="dashdot", width=1, shape="hv")))
            own.append(sp)
    yaxis = dict(title="position / step")
    if s.references:
        # The linear loops that grow would set the range (to ±3 steps) and squash the responses the study
        # is about: the range is the actuator's own, with a margin; they run off it.
        v = np.concatenate(own)
        v = v[np.isfinite(v)]
        if len(v):
            lo, hi = float(v.min()), float(v.max())
            pad = 0.1 * max(hi - lo, 1e-9)
            yaxis["range"] = [lo - pad, hi + pad]
    note = " (dash-dotted: the set point" + ("; dotted: the linear loop)" if s.references else ")")
    fig.update_layout(title=f"{s.title}: every member's response{note}; click a legend entry to hide it, "
                            "double-click to show it alone", xaxis_title="time [s]",
                      yaxis=yaxis, legend=dict(font=dict(size=10)), title_font=dict(size=14))
    page.figure(fig, height=520)
