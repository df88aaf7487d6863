"""The page of a frequency-response fit (``axislab report DATA.csv --real-poles N ...``; docs/identify.md,
Oei 1996, section 2.5.1): the fit's table, the measured points over the fitted model's Bode plot (like Oei's
Fig 2.7), the residuals at each point (model minus data, in dB and degrees) with their rms, and the
fitted roots in the s-plane."""

from __future__ import annotations

import math

import numpy as np

from axislab.plot import style

#: The decibels of a neper: the residuals of the fit are in nepers (ln |H_fit / H_data|).
DB_PER_NEPER = 20.0 / math.log(10.0)


def run(path, kind, progress=None, **orders):
    """The fit of the CSV ``path`` (:func:`axislab.identify.identify_report`) with the structure ``orders``
    (``real_poles``, ``complex_poles``, ``real_zeros``, ``complex_zeros``, ``integrators``, ``delay``)."""
    from axislab.identify import identify_report

    return identify_report(path, **orders)


def sections(page, report, progress=None):
    """Add the fit's sections to ``page``; ``progress(i, n, label)`` after each figure."""
    fit = report.results[0]
    page.heading("The fit")
    page.pre(report.table())
    for w in fit.warnings:
        page.text(f"warning: {w}", cls="note")
    for k, draw in enumerate((_bode, _residuals, _roots)):
        draw(page, fit)
        if progress:
            progress(k + 1, 3, "drawing the fit")


def data_phase(fit, model_phase):
    """The measured phase [deg] moved by whole turns onto the model's branch (``model_phase`` at the data's
    frequencies), as the fit compared them: data taken modulo 360° is drawn where the model is."""
    return fit.phase + 360.0 * np.round((np.asarray(model_phase) - fit.phase) / 360.0)


def _bode(page, fit):
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    w = np.geomspace(fit.frequency[0], fit.frequency[-1], 400)
    h = fit.response(w)
    phase = np.degrees(np.unwrap(np.angle(h)))
    at_data = np.interp(np.log(fit.frequency), np.log(w), phase)
    fig = make_subplots(rows=2, cols=1, shared_xaxes=True, subplot_titles=("magnitude [dB]", "phase [deg]"),
                        vertical_spacing=0.08)
    for row, y, yd in ((1, 20 * np.log10(np.abs(h)), 20 * np.log10(fit.magnitude)),
                       (2, phase, data_phase(fit, at_data))):
        fig.add_trace(go.Scatter(x=fit.frequency, y=yd, mode="markers", name="measured", legendgroup="measured",
                                 showlegend=row == 1, marker=dict(color="#222", size=6)), row=row, col=1)
        fig.add_trace(go.Scatter(x=w, y=y, mode="lines", name="fit", legendgroup="fit", showlegend=row == 1,
                                 line=dict(color="#2E91E5", width=2)), row=row, col=1)
    fig.update_xaxes(type="log", row=1, col=1)
    fig.update_xaxes(type="log", title_text="ω [rad/s]", row=2, col=1)
    fig.update_layout(title=f"{len(fit.frequency)} measured points and the fit (rms {fit.rms_magnitude_db:.3g} dB, "
                            f"{fit.rms_phase_deg:.3g}°)")
    page.figure(fig, height=560)


def _residuals(page, fit):
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    mag = np.asarray(fit.residuals["log_magnitude"]) * DB_PER_NEPER
    ph = np.asarray(fit.residuals["phase_deg"])
    fig = make_subplots(rows=2, cols=1, shared_xaxes=True, vertical_spacing=0.1,
                        subplot_titles=(f"magnitude, model − data [dB] (rms {fit.rms_magnitude_db:.3g})",
                                        f"phase, model − data [deg] (rms {fit.rms_phase_deg:.3g})"))
    for row, y, name in ((1, mag, "magnitude residual [dB]"), (2, ph, "phase residual [deg]")):
        # A colour and dash each: two legend entries that look alike would read as one series twice.
        colour, dash, symbol = style(row - 1)[0], ("solid", "dash")[row - 1], ("circle", "diamond")[row - 1]
        fig.add_trace(go.Scatter(x=fit.frequency, y=y, mode="markers+lines", name=name,
                                 line=dict(color=colour, dash=dash, width=1), marker=dict(size=6, color=colour,
                                                                                          symbol=symbol)),
                      row=row, col=1)
        fig.add_hline(y=0, line=dict(color="#999", width=1), row=row, col=1)
    fig.update_xaxes(type="log", row=1, col=1)
    fig.update_xaxes(type="log", title_text="ω [rad/s]", row=2, col=1)
    fig.update_layout(title="Residuals at each measured point (a pattern, not noise, says the structure misses "
                            "something)")
    page.figure(fig, height=480)


def _roots(page, fit):
    import plotly.graph_objects as go

    from axislab.report.design_page import root_view

    fig = go.Figure()
    for vals, name, symbol in ((fit.poles, "poles", "x"), (fit.zeros, "zeros", "circle-open")):
        vals = np.asarray(vals, complex)
        if len(vals):
            fig.add_trace(go.Scatter(x=vals.real, y=vals.imag, mode="markers", name=f"fitted {name}",
                                     marker=dict(symbol=symbol, size=11, line=dict(width=2))))
    xr, yr = root_view(np.concatenate([np.asarray(fit.poles, complex), np.asarray(fit.zeros, complex)]))
    fig.add_vline(x=0, line=dict(color="#999", width=1))
    fig.update_layout(title="The fitted roots in the s-plane", xaxis=dict(title="Re s [1/s]", range=xr),
                      yaxis=dict(title="Im s [rad/s]", range=yr))
    page.figure(fig, height=420)
