"""A long time series added to a plotly figure as it should be seen: thinned by its min/max envelope
(:func:`axislab.report.decimate.envelope`, every peak kept), or, where it chatters, as a band from each
pixel column's minimum to its maximum with the column's mean through it (:func:`~axislab.report.decimate.column_bounds`)."""

from __future__ import annotations

import numpy as np

from axislab.report.decimate import chatters, column_bounds, envelope


def add_series(fig, t, y, *, name, colour, dash="solid", columns=1000, showlegend=True, row=None, col=None,
               shape=None, width=1.0):
    """Add ``y`` against ``t`` to ``fig`` (a plotly figure or a :class:`axislab.report.spec.Spec`; at
    ``row``, ``col`` of a grid of panels): the envelope's line, or
    for a chattering series (:func:`~axislab.report.decimate.chatters`) the band and mean line, every trace
    in the legend group ``name`` so that its legend entry hides them all. Numbers are written as float32.
    Returns ``"line"`` or ``"band"``."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    at = {} if row is None else dict(row=row, col=col or 1)
    common = dict(legendgroup=name, name=name)
    if not chatters(y, columns):
        k = envelope(y, columns)
        line = dict(color=colour, dash=dash, width=width, **({"shape": shape} if shape else {}))
        fig.add_trace(dict(type="scatter", x=t[k].astype(np.float32), y=y[k].astype(np.float32), mode="lines",
                           showlegend=showlegend, line=line, **common), **at)
        return "line"
    # At least 4 samples a column, so that a short chattering run (fewer samples than pixels) is a band,
    # not its own zigzag again.
    edges, low, high, mean = column_bounds(y, min(columns, max(1, len(y) // 4)))
    first = edges[:-1]
    # The column's span of time drawn from its first sample to the next column's: a step of the band per
    # column (shape hv) is what the samples did, to within a pixel.
    x = t[first].astype(np.float32)
    edge = dict(color=colour, width=0.5, shape="hv")
    fig.add_trace(dict(type="scatter", x=x, y=high.astype(np.float32), mode="lines", showlegend=False, line=edge,
                       hoverinfo="skip", **common), **at)
    fig.add_trace(dict(type="scatter", x=x, y=low.astype(np.float32), mode="lines", showlegend=False, line=edge,
                       fill="tonexty", fillcolor=_translucent(colour), hoverinfo="skip", **common), **at)
    fig.add_trace(dict(type="scatter", x=x, y=mean.astype(np.float32), mode="lines", showlegend=showlegend,
                       line=dict(color=colour, dash=dash, width=width), **common), **at)
    return "band"


def _translucent(colour, alpha=0.3):
    """``#RRGGBB`` as ``rgba(r, g, b, alpha)``."""
    c = colour.lstrip("#")
    r, g, b = (int(c[i:i + 2], 16) for i in (0, 2, 4))
    return f"rgba({r},{g},{b},{alpha})"
