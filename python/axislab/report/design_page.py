"""The sections of a design report (docs/design.md, ``[[loop]]`` designs of Oei 1996 ch. 3): the designs'
table, then for each design its Bode plot with the crossover and the margins marked, its closed-loop step
response over a horizon fitted to its settling time, and its closed-loop roots in the s-plane, the view
zoomed where the roots are; then the ``[discretize]`` and ``[card]`` sections of the scenario, where it has
them."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from axislab.results import Report


@dataclasses.dataclass(eq=False)
class DesignParts(Report):
    """A design scenario's reports, one per table it has: ``parts`` maps ``"loop"``, ``"discretize"`` and
    ``"card"`` to the :func:`~axislab.design.reports.loop_report`, ``discretize_report`` and ``card_report`` of
    the scenario; ``results`` are theirs, in that order."""

    parts: dict = dataclasses.field(default_factory=dict)


def run(path, kind, progress=None):
    """The design scenario's reports: its ``[[loop]]`` designs, ``[discretize]`` and ``[card]``, each that it
    has (:class:`DesignParts`); the scenario is read once."""
    from axislab.design import reports
    from axislab.design.scenario import read

    scen = read(path)
    parts = {}
    if scen.loops:
        parts["loop"] = reports.loop_report(scen)
    if "discretize" in scen.data:
        parts["discretize"] = reports.discretize_report(scen)
    if "card" in scen.data:
        parts["card"] = reports.card_report(scen)
    results = [r for rep in parts.values() for r in rep.results]
    return DesignParts("report design", str(path), scen.title, results, parts=parts)


def sections(page, report, progress=None):
    """Add the sections of each part of the design report (:class:`DesignParts`) to ``page``: the loop
    designs (below), the discretisation (:mod:`axislab.report.discretisation_page`) and the servo card
    (:mod:`axislab.report.card_page`); ``progress(i, n, label)`` as each is drawn."""
    from axislab.report import card_page, discretisation_page

    draw = {"loop": loop_sections, "discretize": discretisation_page.sections, "card": card_page.sections}
    for name, rep in report.parts.items():
        draw[name](page, rep, progress=progress)


def loop_sections(page, report, progress=None):
    """Add the loop report's sections to ``page``; ``progress(i, n, label)`` after each design."""
    from axislab.design.loop_shape import loop_table

    page.heading("Designs")
    page.pre(loop_table(report.results))
    for k, d in enumerate(report.results):
        page.heading(f"{d.name} ({d.kind}, {d.status})")
        _bode(page, d)
        _step(page, d)
        _roots(page, d)
        if progress:
            progress(k + 1, len(report.results), f"drawing {d.name}")


def _bode(page, d):
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    from axislab.design._loop_input import grid

    w = grid(d.loop, d.crossover, decades=1)
    fig = make_subplots(rows=2, cols=1, shared_xaxes=True, subplot_titles=("magnitude [dB]", "phase [deg]"),
                        vertical_spacing=0.08)
    for sys, label, dash in ((d.plant, "plant P", "dot"), (d.loop, "loop L = C P", "solid")):
        r = sys(1j * w)
        for row, y in ((1, 20 * np.log10(np.abs(r))), (2, np.degrees(np.unwrap(np.angle(r))))):
            fig.add_trace(go.Scatter(x=w, y=y, mode="lines", name=label, legendgroup=label, showlegend=row == 1,
                                     line=dict(dash=dash, color="#2E91E5" if dash == "solid" else "#555")),
                          row=row, col=1)
    fig.add_hline(y=0, line=dict(color="#999", width=1), row=1, col=1)
    notes = []
    wc, pm = d.crossover, d.phase_margin_deg
    if math.isfinite(wc) and math.isfinite(pm):
        phase = np.degrees(np.unwrap(np.angle(d.loop(1j * w))))
        phc = float(np.interp(np.log(wc), np.log(w), phase))
        fig.add_vline(x=wc, line=dict(color="#c00", dash="dash", width=1))
        fig.add_trace(go.Scatter(x=[wc, wc], y=[phc - pm, phc], mode="lines+markers", name=f"PM = {pm:.1f}°",
                                 line=dict(color="#c00", width=3)), row=2, col=1)
        fig.add_hline(y=phc - pm, line=dict(color="#999", width=1), row=2, col=1)
        notes.append(f"ωc = {wc:.4g} rad/s, PM = {pm:.1f}°")
    if math.isfinite(d.gain_margin) and math.isfinite(d.phase_crossover):
        gm = 20 * math.log10(d.gain_margin)
        fig.add_trace(go.Scatter(x=[d.phase_crossover, d.phase_crossover], y=[-gm, 0], mode="lines+markers",
                                 name=f"GM = {gm:.1f} dB", line=dict(color="#1CA71C", width=3)), row=1, col=1)
        notes.append(f"GM = {gm:.1f} dB at {d.phase_crossover:.4g} rad/s")
    fig.update_xaxes(type="log", title_text="ω [rad/s]", row=2, col=1)
    fig.update_xaxes(type="log", row=1, col=1)
    fig.update_layout(title=f"{d.name}: Bode" + (f" ({'; '.join(notes)})" if notes else ""))
    page.figure(fig, height=560)


def _step(page, d):
    import control
    import plotly.graph_objects as go

    from axislab.design.step_metrics import display_horizon, is_stable

    if not is_stable(d.closed_loop):
        page.text(f"{d.name}: the closed loop is unstable; no step response is drawn.", cls="note")
        return
    t = np.linspace(0.0, display_horizon(d.closed_loop, d.step.settling_time, d.crossover), 2000)
    y = np.squeeze(control.step_response(d.closed_loop, timepts=t).outputs)
    fig = go.Figure(go.Scatter(x=t, y=y, mode="lines", name="y(t)", line=dict(color="#2E91E5")))
    final = 1.0 - d.step.steady_state_error
    if math.isfinite(final):
        fig.add_hrect(y0=0.98 * final, y1=1.02 * final, fillcolor="#ddd", opacity=0.5, line_width=0)
        if math.isfinite(d.step.settling_time):
            fig.add_vline(x=d.step.settling_time, line=dict(color="#c00", dash="dash", width=1),
                          annotation_text=f"settled (±2 %) at {d.step.settling_time:.3g} s")
    fig.update_layout(title=f"{d.name}: unit step of the closed loop (rise {d.step.rise_time:.3g} s, overshoot "
                            f"{d.step.overshoot_percent:.2f} %)", xaxis_title="t [s]", yaxis_title="output")
    page.figure(fig, height=380)


def root_view(roots):
    """``(x range, y range)`` of an s-plane view that holds every root with a margin, the imaginary axis
    in view."""
    r = np.asarray(roots, complex)
    if not len(r):
        return [-1.0, 1.0], [-1.0, 1.0]
    span = max(float(np.max(np.abs(r.real))), float(np.max(np.abs(r.imag))), 1e-12)
    lo, hi = min(float(r.real.min()), 0.0), max(float(r.real.max()), 0.0)
    pad = 0.1 * span
    top = max(float(np.max(np.abs(r.imag))), 0.1 * span) + pad
    return [lo - pad, hi + pad], [-top, top]


def _roots(page, d):
    import plotly.graph_objects as go

    poles, zeros = d.closed_loop.poles(), d.closed_loop.zeros()
    fig = go.Figure()
    for vals, name, symbol in ((poles, "closed-loop poles", "x"), (zeros, "closed-loop zeros", "circle-open")):
        if len(vals):
            fig.add_trace(go.Scatter(x=vals.real, y=vals.imag, mode="markers", name=name,
                                     marker=dict(symbol=symbol, size=11, line=dict(width=2))))
    roots = np.concatenate([poles, zeros])
    xr, yr = root_view(roots)
    fig.add_vline(x=0, line=dict(color="#999", width=1))
    fig.update_layout(title=f"{d.name}: closed-loop roots in the s-plane (drag to zoom on a cluster)",
                      xaxis=dict(title="Re s [1/s]", range=xr), yaxis=dict(title="Im s [rad/s]", range=yr))
    page.figure(fig, height=420)
    near = near_crossover(roots, d.crossover)
    if near is not None:
        # The roots that set the step response sit within a few crossovers of the origin, too close to it
        # to be told apart in a view that holds the resonance: a second view holds only them.
        xr, yr = root_view(near)
        fig.update_layout(title=f"{d.name}: the closed-loop roots within 5 crossovers ({5 * d.crossover:.3g} rad/s) "
                                "of the origin", xaxis=dict(range=xr), yaxis=dict(range=yr))
        page.figure(fig, height=420)


def near_crossover(roots, crossover, within=5.0):
    """The roots within ``within`` crossovers of the origin, when they are some but not all of the roots
    and the others reach more than 4 times as far (else None: one view shows them all)."""
    r = np.asarray(roots, complex)
    if not (math.isfinite(crossover) and crossover > 0) or not len(r):
        return None
    inside = np.abs(r) <= within * crossover
    if inside.all() or not inside.any() or np.abs(r[~inside]).min() <= 4 * within * crossover:
        return None
    return r[inside]
