"""The ``[card]`` sections of a design report (docs/design.md; Oei 1996, sections 4.2-4.3, eqs 4.3-4.8):
the table of ``axislab design card``; every run's position against the move with the card's output and
its 16-bit limit on a linked time axis; and, with the gain search, every (Kp, Kd) pair it ran, those that
met the spec apart from those that did not, the best one marked."""

from __future__ import annotations

import numpy as np

from axislab.plot import style
from axislab.report.decimate import envelope
from axislab.report.traces import add_series

#: Pixel columns a card run's trace is thinned to (the envelope keeps each column's extremes).
COLUMNS = 1000


def sections(page, report, progress=None):
    """Add the card report's sections to ``page``; ``progress(i, n, label)`` after each figure."""
    from axislab.design.servo_card import CardRun

    runs = [r for r in report.results if isinstance(r, CardRun)]
    searches = [r for r in report.results if not isinstance(r, CardRun)]
    page.heading(f"The servo card at T = {report.period:g} s")
    page.pre(report.table())
    if runs:
        _responses(page, runs, report)
    if progress:
        progress(1, 1 + len(searches), "drawing the card's runs")
    for k, s in enumerate(searches):
        _search(page, s)
        if progress:
            progress(2 + k, 1 + len(searches), "drawing the gain search")


def _responses(page, runs, report):
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    from axislab.design.servo_card import OUTPUT_LIMIT

    fig = make_subplots(rows=2, cols=1, shared_xaxes=True, row_heights=[0.65, 0.35], vertical_spacing=0.06,
                        subplot_titles=("position [counts]", "card output [counts] (dotted: the 16-bit limit; a band: the range it chatters over, the line its mean)"))
    ts0 = runs[0].timeseries()
    t, ref = envelope_of(ts0["time_s"], ts0["reference_counts"])
    fig.add_trace(go.Scatter(x=t, y=ref, mode="lines", name="move (reference)", line=dict(color="#555", dash="dot")),
                  row=1, col=1)
    for i, r in enumerate(runs):
        colour, dash = style(i)
        ts = r.timeseries()
        name = f"{r.name} ({r.status})"
        for row, key in ((1, "output_counts"), (2, "command_counts")):
            add_series(fig, ts["time_s"], ts[key], name=name, colour=colour, dash=dash, columns=COLUMNS,
                       showlegend=row == 1, row=row, width=1.5)
    for y in (OUTPUT_LIMIT, -OUTPUT_LIMIT):
        fig.add_hline(y=y, line=dict(color="#c00", dash="dot", width=1), row=2, col=1)
    fig.update_xaxes(title_text="t [s]", row=2, col=1)
    fig.update_layout(title="The card's runs against the move (zoom one panel and both follow)")
    page.figure(fig, height=620)


def envelope_of(t, y, columns=COLUMNS):
    """``(t, y)`` thinned to ``columns`` pixel columns by :func:`axislab.report.decimate.envelope`."""
    keep = envelope(np.asarray(y, float), columns)
    return np.asarray(t, float)[keep], np.asarray(y, float)[keep]


def _search(page, s):
    import plotly.graph_objects as go

    cand = np.array([(kp, kd) for kp, kd, _, _ in s.candidates], float).reshape(-1, 2)
    met = np.array([bool(ok) for _, _, ok, _ in s.candidates], bool)
    status = [st for _, _, _, st in s.candidates]
    fig = go.Figure()
    for mask, name, colour in ((met, "met the spec", "#1CA71C"), (~met, "missed the spec", "#c00")):
        if mask.any():
            fig.add_trace(go.Scatter(x=cand[mask, 0], y=cand[mask, 1], mode="markers", name=name,
                                     marker=dict(color=colour, size=7, opacity=0.8),
                                     text=[st for st, m in zip(status, mask) if m],
                                     hovertemplate="Kp %{x:.6g}<br>Kd %{y:.6g}<br>%{text}<extra></extra>"))
    fig.add_trace(go.Scatter(x=[s.best.kp], y=[s.best.kd], mode="markers", name=f"best: {s.best.label}",
                             marker=dict(symbol="star", size=16, color="#FECB52", line=dict(width=1, color="#222"))))
    spec = (f"overshoot ≤ {s.spec['max_overshoot_percent']:g} %, |ss error| ≤ "
            f"{s.spec['max_steady_state_error'] * s.counts_per_unit:.4g} counts")
    fig.update_layout(title=f"Gain search: {len(s.candidates)} (Kp, Kd) pairs run ({spec}; {s.status})",
                      xaxis=dict(title="Kp (eq 4.3)", type=_scale(cand[:, 0])),
                      yaxis=dict(title="Kd (eq 4.3)", type=_scale(cand[:, 1])))
    page.figure(fig, height=460)


def _scale(v):
    """A log axis for gains spread over decades, linear where a gain of 0 was run (log cannot show it)."""
    return "log" if len(v) and (v > 0).all() and v.max() > 10 * v.min() else "linear"
