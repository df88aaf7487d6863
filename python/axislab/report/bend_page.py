"""The sections of a bend report (docs/bending.md; Oei 1996, ch. 5): the runs' table, then for each part
its bends converging on the target (the commanded, held, measured and true angle of every bend, the
tolerance band, the error and the springback), the arm's moves through the sequence, and, where the
scenario repeats one of the thesis's experiments (Tables 5.2, 5.3, 5.5), the thesis's numbers beside
axislab's; for a batch each angle's parts and Table 5.4's statistics; for a comparison the algorithms side
by side (bends, time and the largest excess past the target per part)."""

from __future__ import annotations

import numpy as np

from axislab.plot import style
from axislab.report.contour_page import TIME_COLUMNS
from axislab.report.decimate import envelope
from axislab.report.page import counter

#: Oei 1996's single-part experiments at 45° as printed: ``(step, overbend, actual, error, time)`` per
#: bend [deg, s]. Table 5.5's first time is printed 4.31 s, an erratum for 2.31 s (docs/bending.md).
THESIS_BENDS = {
    "Table 5.2": ((1, 45.00, 13.93, 31.07, 2.42), (2, 68.36, 37.58, 7.42, 5.00), (3, 73.97, 49.43, -4.43, 7.30),
                  (4, 70.68, 48.06, -3.06, 9.45), (5, 68.46, 48.60, -3.60, 11.53), (6, 65.84, 48.22, -3.22, 13.57),
                  (7, 63.50, 48.94, -3.94, 15.60), (8, 60.63, 48.33, -3.33, 17.47), (9, 58.20, 49.19, -4.19, 19.22),
                  (10, 55.13, 48.87, -3.87, 20.87)),
    "Table 5.3": ((1, 45.00, 14.02, 30.98, 2.12), (2, 52.50, 23.54, 21.46, 4.39), (3, 60.00, 33.19, 11.81, 7.25),
                  (4, 67.50, 41.11, 3.89, 9.56), (5, 70.45, 41.94, 3.06, 11.92), (6, 73.82, 45.05, -0.05, 14.28)),
    "Table 5.5": ((1, 45.00, 13.91, 31.09, 4.31), (2, 69.84, 40.71, 4.29, 4.67), (3, 73.26, 44.35, 0.65, 6.97),
                  (4, 73.89, 44.93, 0.07, 9.23)),
}

#: Oei 1996 Table 5.4: ``desired: (bender mean, bender std, protractor mean, protractor std)`` [deg] over
#: ten parts.
TABLE_5_4 = {30.0: (29.69, 0.0484, 30.10, 0.2104), 60.0: (59.60, 0.1289, 59.98, 0.1784),
             90.0: (89.81, 0.0805, 91.00, 0.1621)}

#: Why axislab's bends differ from each table (docs/bending.md gives the evidence).
THESIS_NOTES = {
    "Table 5.2": "Table 5.2 is the same algorithm without the bound. Its parts do not fit any elastic-plastic "
                 "strip: their unloaded angle rose 11.85° for 5.61° more command between the second and third "
                 "bends, a local slope of 2.1 where no strip with hardening ≥ 0 exceeds 1.6 below 90°, so at "
                 "b = 0.75 they overshot (a gain above 1/slope = 0.48 does); axislab's strip, fitted to "
                 "Table 5.5, has a gentler slope and does not overshoot at 0.75 (docs/bending.md, 'The strip "
                 "and its springback' and 'Without the bound').",
    "Table 5.3": "The commands agree while the bound rules them (45, 52.5, 60, 67.5°: 0.75 × 10° more each "
                 "bend). After that they part, because the parts do: axislab's strip is fitted to Table 5.5's "
                 "bends, and Table 5.3's part scatters by ±2° about any fit (67.5° gave 41.11°, then 70.45° only "
                 "41.94°). The thesis's own sixth command, 73.82°, is not its eq 5.3's 70.45 + 0.75 × 3.06 = "
                 "72.75°: its program differed from the printed equations by about half a degree a step "
                 "(docs/bending.md, 'The thesis's tables against its own equations').",
    "Table 5.5": "axislab's phosphor bronze is fitted by least squares to these four bends (residuals ≤ 0.34°), "
                 "so the readings agree to about the fit and the gauge's scatter. The commands differ by up to "
                 "half a degree: the thesis's second and third overbends (69.84°, 73.26°) are not its eq 5.13's "
                 "(69.40°, 72.68°), while axislab follows eq 5.13. The first time is printed 4.31 s, an erratum "
                 "for 2.31 s (docs/bending.md, 'Errata in chapter 5').",
}
TIMES_NOTE = ("Times: axislab's cell takes {lo:.2f}-{hi:.2f} s a bend (the grippers' 0.25 s each way are assumed: the "
              "thesis does not give them) against the thesis's 1.65-2.86 s (Tables 5.2-5.3).")
TABLE_5_4_NOTE = ("Table 5.4 is ten parts per angle. axislab's protractor reads the gauge's 0.95° bias above the "
                  "bender everywhere (Table 5.1's mean error, the bias the gauge is given); the thesis's difference "
                  "varies from 0.38° to 1.19°, and its protractor's larger scatter is its 5 arc-minute resolution "
                  "on hand readings (docs/bending.md, 'Batches').")

RUN_COLUMNS = [("run", "name"), ("algorithm", "algorithm"), ("target [deg]", "target_deg"), ("part", "part"),
               ("status", "status"), ("bends", "bends"), ("measured [deg]", "final_measured_deg"),
               ("error [deg]", "final_error_deg"), ("true [deg]", "final_true_deg"),
               ("springback [deg]", "springback_deg"), ("time [s]", "elapsed_s")]
ITERATION_HEADS = ["bend", "commanded [deg]", "held [deg]", "measured [deg]", "error [deg]", "true [deg]",
                   "springback [deg]", "time [s]"]



def thesis_experiment(r):
    """The table of Oei 1996 that a bend run repeats.

    Parameters
    ----------
    r : BendRun

    Returns
    -------
    str or None
        ``"Table 5.3"`` for the proportional algorithm at b = 0.75 to 45° with the 10° bound,
        ``"Table 5.2"`` for it without the bound, ``"Table 5.5"`` for curvature compensation to 45°, all
        on phosphor bronze with the ±0.5° tolerance; None for any other run.

    Examples
    --------
    >>> from axislab.bending import algorithms
    >>> from axislab.bending.cell import BendingCell
    >>> from axislab.bending.material import MATERIALS
    >>> r = algorithms.curvature(BendingCell(MATERIALS["phosphor-bronze"], seed=0), 45.0)
    >>> thesis_experiment(r), len(THESIS_BENDS[thesis_experiment(r)]), r.bends
    ('Table 5.5', 4, 4)
    """
    p = r.parameters
    if r.target != 45.0 or not r.material.startswith("phosphor-bronze") or p.get("tolerance_deg") != 0.5:
        return None
    if r.algorithm == "curvature":
        return "Table 5.5"
    if r.algorithm == "proportional" and p.get("gain") == 0.75:
        return {10.0: "Table 5.3", None: "Table 5.2"}.get(p.get("bound_deg"))
    return None


def springback(it):
    """How far the part sprang back after a bend.

    Parameters
    ----------
    it : Iteration
        One bend of a :class:`~axislab.bending.algorithms.BendRun`.

    Returns
    -------
    float
        The angle the arm held the part at less its true unloaded angle [deg].

    Examples
    --------
    >>> from axislab.bending.algorithms import Iteration
    >>> springback(Iteration(1, 45.0, 13.07, 31.93, 2.26, 13.96, 44.99))
    31.03
    """
    return it.held_deg - it.true_deg


def sections(page, report, progress=None):
    """Add the bend report's sections to ``page``.

    Parameters
    ----------
    page : axislab.report.page.Page
    report : BendReport
        From :func:`run`: runs of one part per angle, a batch's runs and statistics, or a comparison.
    progress : callable, optional
        ``progress(i, n, label)`` after each figure.
    """
    from axislab.bending.report import describe

    s = report.setup
    page.heading("Results")
    page.text(describe(s))
    if report.comparisons:
        _comparison(page, report.comparisons[0], s, progress)
        return
    rows = []
    for r in report.runs:
        d = r.to_dict()
        d["springback_deg"] = springback(r.iterations[-1])
        rows.append([d[k] for _, k in RUN_COLUMNS])
    page.table([h for h, _ in RUN_COLUMNS], rows)
    page.text("measured: the bender's last reading (eq 5.2); error: the target less it; true: what a protractor "
              "would read; springback: the angle the arm held the part at on its last bend less its true "
              "unloaded angle. A run is ok when its last reading is within the tolerance.", cls="note")
    if report.statistics:
        _batches(page, report, progress)
        return
    drawn = counter(progress, sum(2 if r.moves else 1 for r in report.runs))
    for r in report.runs:
        page.heading(r.headline() if r.name == f"{r.target:g}deg" else f"{r.name}: {r.headline()}")
        table = thesis_experiment(r)
        _iterations(page, r, table)
        drawn(f"{r.name}: bends")
        _iteration_table(page, r)
        if table:
            _beside_thesis(page, r, table)
        if r.moves:
            _arm(page, r)
            drawn(f"{r.name}: arm")


def _band(fig, x0, x1, lo, hi, name, row=None):
    """The tolerance band from bend ``x0`` to ``x1`` as a filled trace (a legend entry, unlike a shape),
    in subplot ``row`` if given."""
    import plotly.graph_objects as go

    band = go.Scatter(x=[x0, x1, x1, x0, x0], y=[lo, lo, hi, hi, lo], mode="lines", fill="toself",
                      fillcolor="rgba(28,167,28,0.15)", line=dict(width=0), name=name, hoverinfo="skip")
    if row:
        fig.add_trace(band, row=row, col=1)
    else:
        fig.add_trace(band)


def _iterations(page, r, table):
    """The bends converging on the target: commanded, held, measured and true angle per bend over the
    tolerance band, and below them the error and the springback; the thesis's bends beside, if any."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    its = r.iterations
    steps = [it.step for it in its]
    tol = r.parameters["tolerance_deg"]
    n = max(steps + ([len(THESIS_BENDS[table])] if table else []))
    fig = make_subplots(rows=2, cols=1, shared_xaxes=True, row_heights=[0.62, 0.38], vertical_spacing=0.08,
                        subplot_titles=("angles [deg]", "error (target − measured) and springback [deg]"))
    _band(fig, 0.5, n + 0.5, r.target - tol, r.target + tol, f"target {r.target:g}° ± {tol:g}°", 1)
    series = (("commanded (overbend)", [it.commanded_deg for it in its], "x", "markers"),
              ("held (the arm's farthest)", [it.held_deg for it in its], "triangle-up-open", "markers"),
              ("measured (bender, eq 5.2)", [it.measured_deg for it in its], "circle", "lines+markers"),
              ("true (protractor)", [it.true_deg for it in its], "square-open", "markers"))
    for k, (name, y, symbol, mode) in enumerate(series):
        colour, _ = style(k)
        fig.add_trace(go.Scatter(x=steps, y=y, mode=mode, name=name, marker=dict(symbol=symbol, size=10, color=colour),
                                 line=dict(color=colour, width=1.5), hovertemplate="bend %{x}: %{y:.3f}°"), row=1, col=1)
    if table:
        t = THESIS_BENDS[table]
        for name, j, symbol in ((f"{table}: overbend", 1, "x-thin-open"), (f"{table}: actual", 2, "diamond-open")):
            fig.add_trace(go.Scatter(x=[b[0] for b in t], y=[b[j] for b in t], mode="markers", name=name,
                                     marker=dict(symbol=symbol, size=11, color="#555", line=dict(width=2)),
                                     hovertemplate=f"{table}, bend %{{x}}: %{{y:.2f}}°"), row=1, col=1)
    _band(fig, 0.5, n + 0.5, -tol, tol, f"± {tol:g}° (tolerance)", 2)
    colour, _ = style(4)
    fig.add_trace(go.Scatter(x=steps, y=[it.error_deg for it in its], mode="lines+markers", name="error",
                             line=dict(color=colour), marker=dict(color=colour),
                             hovertemplate="bend %{x}: error %{y:.3f}°"), row=2, col=1)
    colour, _ = style(5)
    fig.add_trace(go.Scatter(x=steps, y=[springback(it) for it in its], mode="lines+markers",
                             name="springback (held − true)", line=dict(color=colour, dash="dash"),
                             marker=dict(color=colour, symbol="diamond"),
                             hovertemplate="bend %{x}: springback %{y:.3f}°"), row=2, col=1)
    if table:
        t = THESIS_BENDS[table]
        fig.add_trace(go.Scatter(x=[b[0] for b in t], y=[b[3] for b in t], mode="markers", name=f"{table}: error",
                                 marker=dict(symbol="diamond-open", size=9, color="#555"),
                                 hovertemplate=f"{table}, bend %{{x}}: error %{{y:.2f}}°"), row=2, col=1)
    fig.update_xaxes(dtick=1)      # (the bands span bends 0.5 to n + 0.5: the autorange shows every bend whole)
    fig.update_xaxes(title_text="bend", row=2, col=1)
    fig.update_yaxes(title_text="angle [deg]", row=1, col=1)
    fig.update_yaxes(title_text="[deg]", row=2, col=1)
    fig.update_layout(title=f"{r.algorithm} algorithm to {r.target:g}°: {r.status} after {r.bends} bends "
                            f"(Figs 5.7, 5.8, 5.13; drag to zoom)", legend=dict(font=dict(size=10)))
    page.figure(fig, height=640)


def _iteration_table(page, r):
    page.table(ITERATION_HEADS, [[it.step, it.commanded_deg, it.held_deg, it.measured_deg, it.error_deg,
                                  it.true_deg, springback(it), it.elapsed_s] for it in r.iterations])


def _beside_thesis(page, r, table):
    """The thesis's bends beside axislab's, bend by bend, with why they differ."""
    t = THESIS_BENDS[table]
    its = r.iterations
    rows = []
    for k in range(max(len(t), len(its))):
        a = its[k] if k < len(its) else None
        b = t[k] if k < len(t) else None
        rows.append([k + 1, b and b[1], a and a.commanded_deg, b and b[2], a and a.measured_deg, b and b[3],
                     a and a.error_deg, b and b[4], a and a.elapsed_s])
    page.heading(f"Beside Oei 1996 {table}", level=3)
    page.table(["bend", f"overbend [deg] ({table})", "commanded [deg] (axislab)", f"actual [deg] ({table})",
                "measured [deg] (axislab)", f"error [deg] ({table})", "error [deg] (axislab)",
                f"time [s] ({table})", "time [s] (axislab)"], rows)
    per = np.diff([0.0] + [it.elapsed_s for it in its])
    page.text(THESIS_NOTES[table] + " " + TIMES_NOTE.format(lo=per.min(), hi=per.max()), cls="note")


def _arm(page, r):
    """The arm's angle through the sequence, move by move (thinned by the envelope), with each move's
    reference; the gaps are the grippers and the measurement."""
    import plotly.graph_objects as go

    fig = go.Figure()
    cols = max(50, TIME_COLUMNS // len(r.moves))
    for k, (t0, m) in enumerate(zip(r.move_starts, r.moves)):
        t, a, ref = np.asarray(m.time, float) + t0, np.asarray(m.angle, float), np.asarray(m.reference, float)
        i = np.unique(np.concatenate([envelope(a, cols), envelope(ref, cols)]))
        for name, y, colour, dash in (("arm angle", a, style(0)[0], "solid"), ("move (reference)", ref, "#777", "dot")):
            fig.add_trace(go.Scatter(x=t[i].astype(np.float32), y=y[i].astype(np.float32), mode="lines", name=name,
                                     legendgroup=name, showlegend=k == 0, line=dict(color=colour, dash=dash, width=1.5),
                                     hovertemplate=f"bend {k + 1}: %{{x:.3f}} s, %{{y:.3f}}°<extra>{name}</extra>"))
    fig.add_hline(y=r.target, line=dict(color="#1CA71C", dash="dash", width=1),
                  annotation_text=f"target {r.target:g}°")
    fig.update_layout(title=f"{r.name}: the arm's moves through the sequence (measuring between them)",
                      xaxis_title="time since the sequence began [s]", yaxis_title="arm angle [deg]")
    page.figure(fig, height=420)


def _batches(page, report, progress):
    """Per angle of a batch: every part's measured angle per bend over the tolerance band, each part's
    last bender and protractor readings, and Table 5.4's statistics (with the thesis's, at its angles)."""
    import plotly.graph_objects as go

    from axislab.bending.batch import STATISTICS_COLUMNS

    stats = report.statistics
    page.heading("Statistics (Table 5.4)")
    keys = [k for _, k, _ in STATISTICS_COLUMNS if k != "outcomes"]
    page.table([h for h, k, _ in STATISTICS_COLUMNS if k != "outcomes"] + ["outcomes"],
               [[s.to_dict()[k] for k in keys] + [", ".join(f"{a} {b}" for a, b in s.outcomes.items())] for s in stats])
    beside = [s for s in stats if s.target in TABLE_5_4]
    if beside:
        page.heading("Beside Oei 1996 Table 5.4", level=3)
        page.table(["desired [deg]", "bender mean (Table 5.4)", "bender mean (axislab)", "bender std (Table 5.4)",
                    "bender std (axislab)", "protractor mean (Table 5.4)", "protractor mean (axislab)",
                    "protractor std (Table 5.4)", "protractor std (axislab)"],
                   [[s.target, TABLE_5_4[s.target][0], s.mean_bender, TABLE_5_4[s.target][1], s.std_bender,
                     TABLE_5_4[s.target][2], s.mean_protractor, TABLE_5_4[s.target][3], s.std_protractor]
                    for s in beside])
        page.text(TABLE_5_4_NOTE, cls="note")
    for j, st in enumerate(stats):
        page.heading(f"{st.target:g}°: {st.parts} parts ({', '.join(f'{a} {b}' for a, b in st.outcomes.items())})")
        tol = st.runs[0].parameters["tolerance_deg"]
        n = max(r.bends for r in st.runs)
        fig = go.Figure()
        _band(fig, 0.5, n + 0.5, st.target - tol, st.target + tol, f"target {st.target:g}° ± {tol:g}°")
        for k, r in enumerate(st.runs):
            colour, dash = style(k)
            fig.add_trace(go.Scatter(x=[it.step for it in r.iterations], y=[it.measured_deg for it in r.iterations],
                                     mode="lines+markers", name=f"part {r.part} ({r.status}, {r.bends} bends)",
                                     line=dict(color=colour, dash=dash, width=1.2), marker=dict(size=6, color=colour)))
        fig.update_layout(title=f"{st.target:g}°: every part's measured angle per bend", xaxis=dict(title="bend", dtick=1),
                          yaxis_title="measured angle [deg]")
        page.figure(fig, height=460)
        fig = go.Figure()
        k = np.arange(1, st.parts + 1)
        fig.add_trace(go.Scatter(x=k, y=st.bender, mode="markers", name="bender (last reading)",
                                 marker=dict(color=style(0)[0], size=8)))
        fig.add_trace(go.Scatter(x=k, y=st.protractor, mode="markers", name="protractor (5 arc minutes)",
                                 marker=dict(color=style(1)[0], size=8, symbol="square-open")))
        fig.add_hline(y=st.target, line=dict(color="#1CA71C", dash="dash", width=1))
        fig.update_layout(title=f"{st.target:g}°: each part's last readings (Table 5.4's columns)",
                          xaxis=dict(title="part", dtick=1), yaxis_title="angle [deg]")
        page.figure(fig, height=380)
        if progress:
            progress(j + 1, len(stats), f"drawing {st.target:g}°")


def _comparison(page, c, s, progress):
    """The algorithms side by side over the same batches: bends per part, time per part and the largest
    measured excess past the target (against the tolerance), per target; the thesis's one part at 45°
    (Tables 5.3 and 5.5) marked."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    from axislab.bending.comparison import COMPARISON_COLUMNS

    page.table([h for h, _, _ in COMPARISON_COLUMNS], [[r.to_dict()[k] for _, k, _ in COMPARISON_COLUMNS] for r in c.rows])
    page.text("Every algorithm bends the same parts (one seed draws them). bends and time: per part, mean and "
              "largest; past target: the largest measured angle beyond the target on any bend of any part "
              "(0 if none), which must stay inside the tolerance.", cls="note")
    tol = s.options["tolerance"]
    fig = make_subplots(rows=3, cols=1, shared_xaxes=True, vertical_spacing=0.06,
                        subplot_titles=("bends per part (mean; bars: fewest to most)", "time per part [s] (mean; bars: "
                                        "shortest to longest)", "largest measured excess past the target [deg]"))
    names = list(dict.fromkeys(r.algorithm for r in c.rows))
    for k, name in enumerate(names):
        rows = [r for r in c.rows if r.algorithm == name]
        colour, dash = style(k)
        x = [r.target for r in rows]
        for row, vals in ((1, [r.bends for r in rows]), (2, [r.times for r in rows])):
            mean = np.array([np.mean(v) for v in vals])
            lo, hi = np.array([min(v) for v in vals]), np.array([max(v) for v in vals])
            fig.add_trace(go.Scatter(x=x, y=mean, mode="lines+markers", name=name, legendgroup=name,
                                     showlegend=row == 1, line=dict(color=colour, dash=dash),
                                     error_y=dict(type="data", symmetric=False, array=hi - mean, arrayminus=mean - lo),
                                     customdata=np.column_stack([lo, hi]),
                                     hovertemplate=f"{name}, %{{x:g}}°: mean %{{y:.3g}} (%{{customdata[0]:.3g}}-"
                                                   "%{customdata[1]:.3g})<extra></extra>"), row=row, col=1)
        fig.add_trace(go.Scatter(x=x, y=[r.largest_excess for r in rows], mode="lines+markers", name=name,
                                 legendgroup=name, showlegend=False, line=dict(color=colour, dash=dash)), row=3, col=1)
    fig.add_hline(y=tol, line=dict(color="#c00", dash="dot", width=1), annotation_text=f"tolerance {tol:g}°",
                  row=3, col=1)
    thesis = [(a, t) for a, t in (("proportional", "Table 5.3"), ("curvature", "Table 5.5")) if a in names
              and any(r.algorithm == a and r.target == 45.0 for r in c.rows)]
    if thesis:
        fig.add_trace(go.Scatter(x=[45.0] * len(thesis), y=[len(THESIS_BENDS[t]) for _, t in thesis], mode="markers+text",
                                 name="Oei 1996, one part at 45°", text=[f"{t} ({a})" for a, t in thesis],
                                 textposition="middle right", legendgroup="thesis",
                                 marker=dict(symbol="star", size=14, color="gold", line=dict(color="black", width=1))),
                      row=1, col=1)
        fig.add_trace(go.Scatter(x=[45.0] * len(thesis), y=[THESIS_BENDS[t][-1][4] for _, t in thesis], mode="markers",
                                 name="Oei 1996, one part at 45°", legendgroup="thesis", showlegend=False,
                                 text=[f"{t} ({a})" for a, t in thesis], hovertemplate="%{text}: %{y} s<extra></extra>",
                                 marker=dict(symbol="star", size=14, color="gold", line=dict(color="black", width=1))),
                      row=2, col=1)
    fig.update_xaxes(title_text="desired angle [deg]", row=3, col=1)
    fig.update_yaxes(title_text="bends", row=1, col=1)
    fig.update_yaxes(title_text="time [s]", row=2, col=1)
    fig.update_yaxes(title_text="excess [deg]", row=3, col=1)
    fig.update_layout(title=f"The algorithms side by side: {c.material}, {c.rows[0].parts} parts per angle, spread "
                            f"{c.spread:g} (click a legend entry to hide an algorithm)")
    page.figure(fig, height=820)
    if thesis:
        what = {"Table 5.3": "proportional, b = 0.75 with the 10° bound", "Table 5.5": "curvature compensation"}
        page.text("The stars are the thesis's single 45° parts: " + " and ".join(
            f"{t} ({what[t]}, {len(THESIS_BENDS[t])} bends, {THESIS_BENDS[t][-1][4]:g} s)" for _, t in thesis)
            + ". The thesis ran no batch of either at 45°; its Table 5.4 batches give readings, not bends.", cls="note")
    if progress:
        progress(1, 1, "drawing the comparison")
