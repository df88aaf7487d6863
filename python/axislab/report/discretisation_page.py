"""The ``[discretize]`` sections of a design report (docs/design.md; Oei 1996, eqs 3.7-3.9 and 4.1-4.2,
Pasch 1984, appendix ii): the table of ``axislab design discretize``, then for each system one Bode plot of
the continuous response and every method's discrete one up to Nyquist, and one map of every method's
roots: in the z-plane with its unit circle, or, where the poles crowd z = 1 (a fast sample rate), in the
w-plane (:mod:`axislab.design.w_plane`) beside the continuous poles."""

from __future__ import annotations

import numpy as np

from axislab.plot import style


def sections(page, report, progress=None):
    """Add the discretisation report's sections to ``page``; ``progress(i, n, label)`` after each system."""
    from axislab.design.discretisation import discretisation_table

    page.heading(f"Discretisation at T = {report.period:g} s")
    page.text("Errors are the largest differences from the continuous response up to a tenth of Nyquist. "
              "Status unstable: a stable continuous pole mapped onto or outside the unit circle.", cls="note")
    page.pre(discretisation_table(report.results))
    systems = {}
    for d in report.results:
        if d.discrete.issiso():
            systems.setdefault(d.label, []).append(d)
    for k, (label, ds) in enumerate(systems.items()):
        page.heading(f"{label}: {len(ds)} method{'' if len(ds) == 1 else 's'} at T = {report.period:g} s", level=3)
        _bode(page, label, ds)
        _roots(page, label, ds)
        if progress:
            progress(k + 1, len(systems), f"drawing {label}")


def _bode(page, label, ds):
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    fig = make_subplots(rows=2, cols=1, shared_xaxes=True, subplot_titles=("magnitude [dB]", "phase [deg]"),
                        vertical_spacing=0.08)
    bodes = [d.bode() for d in ds]          # each method's comparison, computed once
    c = bodes[0]
    with np.errstate(divide="ignore"):
        curves = [("continuous", c.frequencies, c.continuous_magnitude, c.continuous_phase, "#555", "solid")]
        for i, (d, cd) in enumerate(zip(ds, bodes)):
            colour, dash = style(i)
            curves.append((f"{d.method} ({d.status})", cd.frequencies, cd.discrete_magnitude, cd.discrete_phase,
                           colour, dash if dash != "solid" else "dash"))
        for name, w, mag, ph, colour, dash in curves:
            for row, y in ((1, 20 * np.log10(mag)), (2, ph)):
                fig.add_trace(go.Scatter(x=w, y=y, mode="lines", name=name, legendgroup=name, showlegend=row == 1,
                                         line=dict(color=colour, dash=dash, width=2 if name == "continuous" else 1.5)),
                              row=row, col=1)
    fig.add_vline(x=ds[0].nyquist, line=dict(color="#999", dash="dot", width=1))
    fig.update_xaxes(type="log", row=1, col=1)
    fig.update_xaxes(type="log", title_text=f"ω [rad/s] (dotted: Nyquist π/T = {ds[0].nyquist:.4g} rad/s)", row=2, col=1)
    fig.update_layout(title=f"{label}: continuous and discrete responses (click a method to hide it)")
    page.figure(fig, height=560)


def root_plane(ds):
    """``"w"`` when every method's poles crowd z = 1 (:func:`axislab.design.w_plane.crowded_at_one`), so the
    map is drawn in the w-plane, else ``"z"``."""
    from axislab.design.w_plane import crowded_at_one

    return "w" if all(crowded_at_one(d.poles) for d in ds) else "z"


def _roots(page, label, ds):
    import plotly.graph_objects as go

    from axislab.design.w_plane import CROWDED, near_one, root_list, to_w

    plane = root_plane(ds)
    fig = go.Figure()
    hidden = []
    if plane == "z":
        t = np.linspace(0, 2 * np.pi, 361)
        fig.add_trace(go.Scatter(x=np.cos(t), y=np.sin(t), mode="lines", name="unit circle",
                                 line=dict(color="#999", width=1), hoverinfo="skip"))
    elif ds[0].continuous_poles is not None:
        s = np.asarray(ds[0].continuous_poles, complex)
        fig.add_trace(go.Scatter(x=s.real, y=s.imag, mode="markers", name="continuous poles (s)",
                                 marker=dict(symbol="cross-thin", size=16, line=dict(width=2, color="#555"))))
    for i, d in enumerate(ds):
        colour, _ = style(i)
        zeros = d.zeros if d.zeros is not None else np.zeros(0, complex)
        poles = d.poles
        if plane == "w":
            far = zeros[~near_one(zeros)]
            if len(far):
                hidden.append(f"{d.method}: z = {root_list(far)}")
            poles, zeros = to_w(poles, d.period), to_w(zeros[near_one(zeros)], d.period)
        for vals, kind, symbol in ((poles, "poles", "x"), (zeros, "zeros", "circle-open")):
            if len(vals):
                fig.add_trace(go.Scatter(x=vals.real, y=vals.imag, mode="markers", name=f"{d.method} {kind}",
                                         legendgroup=d.method, marker=dict(symbol=symbol, size=10, color=colour,
                                                                           line=dict(width=2, color=colour))))
    if plane == "w":
        fig.add_vline(x=0, line=dict(color="#999", width=1))
        title = (f"{label}: roots in the w-plane, w = (2/T)(z − 1)/(z + 1) (the poles all lie within {CROWDED:g} "
                 "of z = 1; stable: Re w < 0)")
        axes = dict(xaxis=dict(title="Re w [1/s]"), yaxis=dict(title="Im w [rad/s]"))
    else:
        title = f"{label}: roots in the z-plane (stable: inside the unit circle)"
        axes = dict(xaxis=dict(title="Re z"), yaxis=dict(title="Im z", scaleanchor="x"))
    fig.update_layout(title=title, **axes)
    page.figure(fig, height=460)
    if hidden:
        page.text("Zeros far from z = 1 (not in the w-plane view: they map a few 1/T away, or to w = ∞ at z = −1): "
                  + "; ".join(hidden) + ".", cls="note")
