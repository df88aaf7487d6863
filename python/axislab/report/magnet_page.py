"""The sections of a magnet report (docs/magnet.md; Oei 1996, ch. 6): the force and the coil's duty at each
current, the force against current by eq 6.24, the thesis's method and the non-linear circuit (with
Tables 6.3 and 6.4 where the magnet is the chapter's), the B-H curve used with the circuit's operating
points marked, the design search (the current each gap needs, each candidate's power, every candidate
in a sortable table), and the thesis's permeabilities and forces beside axislab's with why they differ."""

from __future__ import annotations

import math

import numpy as np

from axislab.plot import COLOURS, DASHES, style
from axislab.report.page import counter

#: Oei 1996 Table 6.4, the clamping force measured on the Instron machine: ``current [A]: force [lbf]``
#: (section 6.5). Tables 6.1-6.3 are :func:`axislab.magnet.thesis_tables.thesis_tables`.
TABLE_6_4 = {0.5: 37.34, 0.75: 52.7, 1.0: 87.9, 1.25: 101.0, 1.5: 157.4, 1.75: 228.4, 2.0: 243.8, 3.0: 507.4}

#: Why axislab's numbers differ from Tables 6.1-6.3, per B-H curve (docs/magnet.md gives the evidence).
CURVE_NOTES = {
    "1018 steel": "The thesis's curve came from Bozorth's Fig 6.7 (its Fig 6.10), which the text does not give in "
                  "numbers; axislab uses FEMM's 1018 for its \"mild steel (0.2 % carbon)\". 1018 is another curve: "
                  "its slope never exceeds about 1200 μ0, while Table 6.1's ring permeability peaks at 3869.8 μ0 "
                  "at 1.75 A, so the permeabilities agree only near 1 A. The forces agree better than the "
                  "permeabilities, a coincidence of two curves, not a reproduction: above 1.5 A the circuit gives "
                  "more than the thesis's method (its mean permeability for the discs understates the flux they "
                  "carry), and at 3 A less than Table 6.3 (1018 saturates earlier than the thesis's curve) "
                  "(docs/magnet.md, 'Force against current' and 'The permeabilities beside Tables 6.1-6.2').",
    "Oei 1996 Table 6.1": "This curve is the one Table 6.1 implies (its slope is Table 6.1's permeability where eqs "
                          "6.25-6.28 put the core and the ring), so the thesis's method gives back Tables 6.1-6.2. "
                          "Its force still misses Table 6.3 near 1.75 A: Table 6.3 was not computed from Tables "
                          "6.1-6.2 as printed, by eq 6.33 in any reading of its discs' reluctance; the ring's "
                          "permeability peak at 1.75 A makes the force bulge there, and Table 6.3 has no bulge "
                          "(docs/magnet.md, 'The thesis's method from its own permeabilities' and 'The curve Table "
                          "6.1 implies'). It is not a physical curve: its slope has two maxima.",
}
OTHER_CURVE_NOTE = ("The thesis's curve came from Bozorth's Fig 6.7 (its Fig 6.10), which the text does not give in "
                    "numbers; on another steel the permeabilities and forces differ by the curve (docs/magnet.md).")
ERRATA_NOTE = ("The Table 6.1-6.2 columns are the printed permeabilities in H/m over μ0 (oei-1996-tables-6.csv): "
               "the thesis prints μ4/μ0 = 741.9 at 1 A and μ2/μ0 = 1137.8 at 0.5 A, misprints of 740.9 and 1136.8 "
               "(docs/magnet.md, 'Errata in chapter 6').")
MEASURED_NOTE = ("Table 6.4 is the force measured at failure on an Instron machine. Every model over-predicts it "
                 "between 1.25 and 2 A; the thesis names the likely causes: the B-H curve of the actual steel was "
                 "not verified, and flux leaks outside the iron (section 6.5).")



def is_thesis_magnet(s):
    """Whether a magnet scenario is the chapter's magnet, the one Tables 6.1-6.4 are of.

    Parameters
    ----------
    s : MagnetScenario

    Returns
    -------
    bool
        True for the default pot core (Fig 6.6), 200 turns and a 0.010 in gap, whatever the wire (it
        does not enter the force) and the steel (the thesis's numbers stand beside any).

    Examples
    --------
    >>> import dataclasses
    >>> from axislab import examples
    >>> from axislab.magnet.scenario import read
    >>> s = read(examples.path("clamp-magnet.toml"))
    >>> is_thesis_magnet(s), is_thesis_magnet(dataclasses.replace(s, gap=2 * s.gap))
    (True, False)
    """
    from axislab.magnet.circuit import INCH, PotCore

    return s.core == PotCore() and s.coil.turns == 200 and math.isclose(s.gap, 0.010 * INCH, rel_tol=1e-9)


def thesis_rows(report):
    """The report's currents that Tables 6.1-6.3 list, each with its row of the tables.

    Parameters
    ----------
    report : MagnetReport

    Returns
    -------
    list of (ForceAtCurrent, ThesisRow)
        Empty unless the scenario :func:`is_thesis_magnet`.
    """
    from axislab.magnet.thesis_tables import thesis_tables

    if not is_thesis_magnet(report.setup):
        return []
    table = {t.current: t for t in thesis_tables()}
    return [(r, table[c]) for r in report.rows for c in table if math.isclose(r.current, c, abs_tol=1e-9)]


def describe(s):
    """One line saying what magnet a scenario is.

    Parameters
    ----------
    s : MagnetScenario

    Returns
    -------
    str
        The core's dimensions and areas, the steel, the coil and whether it fits its window, the gap.
    """
    from axislab.magnet.circuit import INCH

    c = s.core
    return (f"Pot core r1 {c.core_radius / INCH:g} in, winding {c.winding_width / INCH:g} in, ring "
            f"{c.ring_width / INCH:g} in (A1 {c.core_area / INCH**2:.2f} in², A2 {c.ring_area / INCH**2:.2f} in²), "
            f"depth {c.depth / INCH:g} in; {s.curve.name}; {s.coil.turns} turns of AWG {s.coil.wire_gauge} "
            f"({'fits' if s.coil.fits(c) else 'does NOT fit'} the window); gap {s.gap / INCH:.4g} in.")


def sections(page, report, progress=None):
    """Add the magnet report's sections to ``page``.

    Parameters
    ----------
    page : axislab.report.page.Page
    report : MagnetReport
        From :func:`run`: a row per current and, with ``[design]``, the design search.
    progress : callable, optional
        ``progress(i, n, label)`` after each figure.
    """
    from axislab.magnet.report import ROW_COLUMNS

    s, rows, design = report.setup, report.rows, report.design
    beside = thesis_rows(report)
    total = 2 + (2 if design is not None else 0) + (1 if beside else 0)
    drawn = counter(progress, total)

    page.heading("Results")
    page.text(describe(s))
    page.table([h for h, _, _ in ROW_COLUMNS], [[r.to_dict()[k] for _, k, _ in ROW_COLUMNS] for r in rows])
    page.text("ideal: eq 6.24, infinitely permeable iron; thesis method: eqs 6.25-6.37, μ read as the curve's "
              "slope (Tables 6.1-6.2's columns μ6, μ4, μ2 = μ5); circuit: the non-linear magnetic circuit solved "
              "for the flux; B core from the circuit; power, J and ΔT: the coil in continuous duty.", cls="note")
    page.heading("Force against current")
    _force(page, report, beside)
    drawn("force")
    page.heading("B-H curve")
    _bh(page, report)
    drawn("B-H curve")
    if design is not None:
        page.heading("Design search")
        page.pre(design.table())
        _gaps(page, design)
        drawn("design: gaps")
        _search(page, design)
        drawn("design: candidates")
        _candidates(page, design)
    if beside:
        page.heading("Beside Oei 1996 Tables 6.1-6.4")
        _beside(page, report, beside)
        drawn("permeabilities")


def _force(page, report, beside):
    """Force against current by the three methods, Tables 6.3 and 6.4 beside on the chapter's magnet."""
    import plotly.graph_objects as go

    from axislab.magnet.circuit import INCH, LBF

    s, rows = report.setup, report.rows
    i = np.array([r.current for r in rows])
    fig = go.Figure()
    for k, (name, f, dash, symbol) in enumerate((
            ("ideal iron (eq 6.24)", [r.ideal for r in rows], "dot", "circle-open"),
            ("thesis's method (eqs 6.25-6.37)", [r.thesis.force for r in rows], "dash", "square"),
            ("non-linear circuit", [r.circuit.force for r in rows], "solid", "circle"))):
        colour, _ = style(k)
        f = np.asarray(f, float)
        fig.add_trace(go.Scatter(x=i, y=f / LBF, mode="lines+markers", name=name, customdata=f,
                                 line=dict(color=colour, dash=dash), marker=dict(color=colour, symbol=symbol, size=7),
                                 hovertemplate="%{x:g} A: %{y:.1f} lbf (%{customdata:.0f} N)"))
    if beside:
        fig.add_trace(go.Scatter(x=[t.current for _, t in beside], y=[t.force_lbf for _, t in beside], mode="markers",
                                 name="Oei 1996 Table 6.3 (theory)", hovertemplate="%{x:g} A: %{y} lbf",
                                 marker=dict(symbol="diamond-open", size=11, color="#555", line=dict(width=2))))
        fig.add_trace(go.Scatter(x=list(TABLE_6_4), y=list(TABLE_6_4.values()), mode="markers",
                                 name="Oei 1996 Table 6.4 (measured)", hovertemplate="%{x:g} A: %{y} lbf",
                                 marker=dict(symbol="star", size=12, color="gold", line=dict(color="black", width=1))))
    fig.update_layout(title=f"Clamp force against current, {s.coil.turns} turns, gap {s.gap / INCH:.4g} in, "
                            f"{s.curve.name} (Fig 6.13)", xaxis_title="current [A]", yaxis_title="force [lbf]")
    page.figure(fig, height=480)


def _bh(page, report):
    """The B-H curve (H on a log axis), its tabulated points, and where the circuit puts the core and the
    ring at each current; on the curve Table 6.1 implies, the 22 points it is built through."""
    import plotly.graph_objects as go

    from axislab.magnet.bh import MU0
    from axislab.magnet.thesis_tables import CURVE_NAME, implied_points

    c = report.setup.curve
    fig = go.Figure()
    b = np.linspace(0.0, max(c.B), 400)[1:]        # H > 0: the log axis has no 0
    fig.add_trace(go.Scatter(x=c.field(b), y=b, mode="lines", name=f"{c.name} (PCHIP through the points)",
                             line=dict(color=style(0)[0])))
    if len(c.B) <= 60:
        fig.add_trace(go.Scatter(x=c.H[1:], y=c.B[1:], mode="markers", name=f"tabulated ({len(c.B)} points)",
                                 marker=dict(color="black", size=5)))
    for k, (name, key, symbol) in enumerate((("core (non-linear circuit)", "core_flux_density", "circle"),
                                             ("ring (non-linear circuit)", "ring_flux_density", "square"))):
        rows = [r for r in report.rows if getattr(r.circuit, key) > 0]
        bb = np.array([getattr(r.circuit, key) for r in rows])
        fig.add_trace(go.Scatter(x=c.field(bb), y=bb, mode="markers", name=f"{name} at each current",
                                 text=[f"{r.current:g} A" for r in rows], hovertemplate="%{text}: B = %{y:.3f} T, "
                                 "H = %{x:.4g} A/m", marker=dict(symbol=symbol, size=9, color=style(k + 1)[0],
                                                                 line=dict(color="black", width=1))))
    if c.name == CURVE_NAME:
        p = implied_points()
        bb = np.array([q[0] for q in p])
        fig.add_trace(go.Scatter(x=c.field(bb), y=bb, mode="markers", name="Table 6.1's points (eqs 6.25-6.28)",
                                 text=[f"{q[2]} at {q[3]:g} A, μ = {q[1] / MU0:.1f} μ0" for q in p],
                                 hovertemplate="%{text}: B = %{y:.3f} T", marker=dict(symbol="x", size=9, color="#c00")))
    fig.update_layout(title=f"B-H curve ({c.name}) with the circuit's operating points (Fig 6.10)",
                      xaxis=dict(title="H [A/m]", type="log"), yaxis_title="B [T]")
    page.figure(fig, height=480)


def _gaps(page, design):
    """The current each gap needs for the target force against the turns (the force fixes the ampere-turns
    at each gap; the wire does not enter), with the current limit."""
    import plotly.graph_objects as go

    from axislab.magnet.circuit import INCH, LBF

    fig = go.Figure()
    gaps = sorted({c.gap for c in design.candidates})
    for k, x in enumerate(gaps):
        by_turns = {c.turns: c.current for c in design.candidates if c.gap == x}
        colour, dash = style(k)
        n = sorted(by_turns)
        fig.add_trace(go.Scatter(x=n, y=[by_turns[t] for t in n], mode="lines+markers", name=f"gap {x / INCH:.3f} in",
                                 line=dict(color=colour, dash=dash), hovertemplate="%{x} turns: %{y:.3f} A"))
    lim = design.limits["max_current"]
    shown = [c.current for c in design.candidates if math.isfinite(c.current) and c.current > 0]
    if math.isfinite(lim) and lim > 0:
        # The label as an annotation of its own: add_hline's annotation_text is placed at y = lim in the
        # axis's log10 units on a log axis (3 A drawn at 10^3 A), and would stretch the range to it.
        fig.add_hline(y=lim, line=dict(color="#c00", dash="dot", width=1))
        fig.add_annotation(x=1, xref="paper", xanchor="right", y=math.log10(lim), yref="y", yanchor="bottom",
                           text=f"current limit {lim:g} A", showarrow=False, font=dict(color="#c00"))
        shown.append(lim)
    fig.update_layout(title=f"Current for {design.target_force * design.margin / LBF:.0f} lbf (target × margin) "
                            "against turns, per gap", xaxis=dict(title="turns", type="log"),
                      yaxis=dict(title="current [A]", type="log", range=log_range(shown)))
    page.figure(fig, height=440)


def log_range(values, pad=0.05):
    """A log axis's range [log10 units] holding ``values`` (> 0), padded by ``pad`` of its span (of at
    least half a decade) at each end.

    Parameters
    ----------
    values : sequence of float
    pad : float

    Returns
    -------
    list of float or None
        ``[low, high]`` in decades; None (autorange) when there is no value.

    Examples
    --------
    >>> [round(x, 3) for x in log_range([0.25, 3.0, 10.0])]
    [-0.682, 1.08]
    """
    if not len(values):
        return None
    lo, hi = math.log10(min(values)), math.log10(max(values))
    d = pad * max(hi - lo, 0.5)
    return [lo - d, hi + d]


def _search(page, design):
    """Each candidate's power against its turns, one line per wire and gap, feasible ones filled; the
    least-power design starred."""
    import plotly.graph_objects as go

    from axislab.magnet.circuit import INCH, LBF

    fig = go.Figure()
    groups = {}
    for c in design.candidates:
        groups.setdefault((c.wire_gauge, c.gap), []).append(c)
    gauges = sorted({g for g, _ in groups})
    gaps = sorted({x for _, x in groups})
    for (g, x), cs in sorted(groups.items()):
        cs = [c for c in cs if math.isfinite(c.power)]
        if not cs:
            continue
        # A colour per wire and a dash per gap: the eye follows a wire across the gaps.
        colour, dash = COLOURS[gauges.index(g) % len(COLOURS)], DASHES[gaps.index(x) % len(DASHES)]
        fig.add_trace(go.Scatter(x=[c.turns for c in cs], y=[c.power for c in cs], mode="lines+markers",
                                 name=f"AWG {g}, gap {x / INCH:.3f} in", text=[c.reason for c in cs],
                                 line=dict(color=colour, dash=dash, width=1),
                                 marker=dict(color=colour, size=7, symbol=["circle" if c.feasible else "circle-open"
                                                                           for c in cs]),
                                 hovertemplate="%{x} turns: %{y:.3g} W (%{text})"))
    best = design.best
    if best is not None:
        fig.add_trace(go.Scatter(x=[best.turns], y=[best.power], mode="markers", name=f"least power: {best.turns} turns "
                                 f"AWG {best.wire_gauge}, {best.gap / INCH:.3f} in, {best.power:.2f} W",
                                 marker=dict(symbol="star", size=16, color="gold", line=dict(color="black", width=1))))
    fig.update_layout(title=f"Design search for {design.target_force * design.margin / LBF:.0f} lbf: power against "
                            "turns (filled: feasible)", xaxis=dict(title="turns", type="log"),
                      yaxis=dict(title="power for the target force [W]", type="log"), legend=dict(font=dict(size=9)))
    page.figure(fig, height=520)


def _candidates(page, design):
    from axislab.magnet.design import CANDIDATE_COLUMNS

    cols = CANDIDATE_COLUMNS + [("fits", "fits", str), ("feasible", "feasible", str), ("reason", "reason", str)]
    page.table([h for h, _, _ in cols], [[_cell(c.to_dict()[k]) for _, k, _ in cols] for c in design.candidates])
    page.text(f"Every candidate ({len(design.candidates)}, {len(design.feasible)} feasible): click a header to sort, "
              "e.g. by power.", cls="note")


def _cell(v):
    return ("yes" if v else "no") if isinstance(v, bool) else v


def _beside(page, report, beside):
    """axislab's forces and permeabilities beside Tables 6.1-6.4, a figure of the permeabilities, and
    why they differ."""
    import plotly.graph_objects as go

    from axislab.magnet.bh import MU0
    from axislab.magnet.circuit import LBF

    rows = []
    for r, t in beside:
        mu = r.thesis.permeabilities
        rows.append([r.current, r.thesis.force / LBF, r.circuit.force / LBF, t.force_lbf,
                     r.circuit.force / LBF / t.force_lbf, TABLE_6_4.get(t.current), mu["mu6"] / MU0, t.mu6 / MU0,
                     mu["mu4"] / MU0, t.mu4 / MU0, mu["mu2"] / MU0, t.mu2 / MU0])
    page.table(["I [A]", "thesis method [lbf] (axislab)", "circuit [lbf] (axislab)", "Table 6.3 [lbf]",
                "circuit / Table 6.3", "Table 6.4 measured [lbf]", "μ6/μ0 (axislab)", "μ6/μ0 (Table 6.1)",
                "μ4/μ0 (axislab)", "μ4/μ0 (Table 6.1)", "μ2/μ0 (axislab)", "μ2/μ0 (Table 6.2)"], rows)
    method = max(abs(row[1] / row[3] - 1) for row in rows)
    circuit = max(abs(row[4] - 1) for row in rows)
    page.text(f"Against Table 6.3, at these currents: the thesis's method within {100 * method:.1f} %, the circuit "
              f"within {100 * circuit:.1f} %. "
              + CURVE_NOTES.get(report.setup.curve.name, OTHER_CURVE_NOTE), cls="note")
    page.text(MEASURED_NOTE + " " + ERRATA_NOTE, cls="note")
    fig = go.Figure()
    i = [r.current for r, _ in beside]
    for k, (key, table) in enumerate((("mu6", "Table 6.1"), ("mu4", "Table 6.1"), ("mu2", "Table 6.2"))):
        colour, _ = style(k)
        label = f"μ{key[-1]}/μ0"
        fig.add_trace(go.Scatter(x=i, y=[r.thesis.permeabilities[key] / MU0 for r, _ in beside], mode="lines+markers",
                                 name=f"{label} (axislab)", line=dict(color=colour), marker=dict(color=colour)))
        fig.add_trace(go.Scatter(x=i, y=[getattr(t, key) / MU0 for _, t in beside], mode="lines+markers",
                                 name=f"{label} ({table})", line=dict(color=colour, dash="dot"),
                                 marker=dict(color=colour, symbol="diamond-open", size=9)))
    fig.update_layout(title="The thesis's method's permeabilities against current, beside Tables 6.1-6.2",
                      xaxis_title="current [A]", yaxis_title="relative permeability μ/μ0")
    page.figure(fig, height=440)
