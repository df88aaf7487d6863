"""Figures for the results' ``figures()``: made without pyplot unless the caller uses pyplot, with
one style per series however many there are, and long or chattering series drawn as what a pixel
column can show.

A command line run never imports pyplot (it is slow to import and keeps every figure alive); a
script or notebook that has imported ``matplotlib.pyplot`` gets figures managed by pyplot, so that
``plt.show()`` shows them.

The series styles (:func:`style`) are those of the HTML report too (``axislab.report``), so a run has
the same colour and dash on a page and in a PNG.
"""

import contextlib
import io
import os
import sys
import tempfile
import warnings

import numpy as np

_managed = True

#: Twelve colours far apart: every two differ by a CIELAB ΔE of 49 or more, each by 40 or more from
#: white and from plotly's grey-blue background (chosen greedily for the largest least difference from
#: tab10, Dark24, Kelly's colours and a few others; tests/test_figures_style.py checks it). A longer
#: palette's neighbours (Dark24's three magentas) cannot be told apart; past twelve series the dash changes.
COLOURS = ("#0067A5", "#FF0000", "#00B3B3", "#FFA15A", "#620042", "#BCBD22", "#0000FF", "#FB00D1", "#2B3D26",
           "#FF6692", "#636EFA", "#800000")
#: The dashes, by plotly's names; :data:`LINESTYLES` gives matplotlib's: 12 × 6 styles.
DASHES = ("solid", "dash", "dot", "dashdot", "longdash", "longdashdot")
LINESTYLES = {"solid": "-", "dash": "--", "dot": ":", "dashdot": "-.", "longdash": (0, (8, 3)),
              "longdashdot": (0, (8, 3, 1, 3))}

#: Columns of a time panel's envelope band: a 9-inch panel at 120 dpi is about 960 pixels, 4 per column.
BAND_COLUMNS = 240
#: The fewest samples the mean line of a band averages: the mean of fewer jumps as the chatter does.
MEAN_SAMPLES = 8
#: Columns a long series' line keeps the extremes of (about one per pixel).
LINE_COLUMNS = 1000


def style(i):
    """``(colour, dash)`` of series ``i`` (dash by plotly's name): the first 12 solid in 12 colours, then
    each colour again with each other dash in turn, so that no two of the first 72 are alike and, past
    the 12th, neighbours differ in both.

    Examples
    --------
    >>> style(0), style(12)
    (('#0067A5', 'solid'), ('#0067A5', 'dash'))
    >>> len({style(i) for i in range(72)})
    72
    """
    k, c = divmod(i, len(COLOURS))
    return COLOURS[c], DASHES[0 if k == 0 else 1 + (k - 1 + c) % (len(DASHES) - 1)]


def line_style(i):
    """:func:`style` ``i`` as matplotlib's keywords ``color`` and ``linestyle``.

    Examples
    --------
    >>> line_style(13)
    {'color': '#FF0000', 'linestyle': ':'}
    """
    colour, dash = style(i)
    return {"color": colour, "linestyle": LINESTYLES[dash]}


@contextlib.contextmanager
def unmanaged():
    """Within this block figures are bare, even with pyplot imported (the CLI renders and drops them)."""
    global _managed
    before, _managed = _managed, False
    try:
        yield
    finally:
        _managed = before


def figure(width=7.0, height=4.5, **kw):
    """A matplotlib ``Figure``: registered with pyplot when pyplot is imported, else a bare one."""
    plt = sys.modules.get("matplotlib.pyplot") if _managed else None
    if plt is not None:
        # A report's figures() may hold a hundred figures on purpose: matplotlib's advice to close
        # them after twenty is not for this.
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", "More than 20 figures", RuntimeWarning)
            return plt.figure(figsize=(width, height), layout="constrained", **kw)
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained", **kw)


def png_bytes(fig, dpi=120):
    """``fig`` rendered as PNG, in memory."""
    buf = io.BytesIO()
    fig.savefig(buf, dpi=dpi, format="png")
    return buf.getvalue()


def save(fig, path, dpi=120):
    """Write ``fig`` as PNG to ``path`` through a temporary file and a rename."""
    data = png_bytes(fig, dpi)
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(suffix=".png", dir=directory)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path



def draw_series(ax, x, y, *, label, step=False, mean_label=None, **line):
    """Draw ``y`` against ``x`` on ``ax`` as a reader can see it, and say how.

    A chattering series (:func:`axislab.report.decimate.chatters` at :data:`BAND_COLUMNS`) becomes a band from the smallest to the largest sample of
    each of :data:`BAND_COLUMNS` runs of consecutive samples (of two samples or more: fewer runs for a
    short series) with, as a line, the means of as many runs of :data:`MEAN_SAMPLES` samples or more:
    the bounds and the trend, where the line would be a solid block. A long series (over twice :data:`LINE_COLUMNS` samples) is thinned
    to the extremes of pixel columns (:func:`axislab.report.decimate.envelope`: every peak kept).
    Any other is drawn whole (as steps with ``step``).

    Parameters
    ----------
    ax : matplotlib Axes
    x, y : array_like
        Equal-length 1-D samples, ``x`` increasing.
    label : str
        The legend's name of the series; a band's entries are ``"LABEL: range"`` and ``mean_label``
        (default ``"LABEL: mean"``).
    step : bool
        Draw a series that is neither chattering nor long as steps (``where="post"``).
    **line
        Keywords of the line (``color``, ``linestyle``, ``lw``, ...); the band takes its colour.

    Returns
    -------
    str
        ``"band"``, ``"thinned"`` or ``"line"``.

    Examples
    --------
    >>> from axislab.plot import figure
    >>> ax = figure().subplots()
    >>> t = np.linspace(0, 1, 3000)
    >>> draw_series(ax, t, (-1.0) ** np.arange(3000), label="i"), draw_series(ax, t, t, label="t")
    ('band', 'thinned')
    """
    from axislab.report.decimate import chatters, column_bounds, envelope

    x, y = np.asarray(x, float), np.asarray(y, float)
    if chatters(y, BAND_COLUMNS):
        edges, lo, hi, _ = column_bounds(y, min(BAND_COLUMNS, max(1, len(y) // 2)))
        ax.fill_between(np.r_[x[edges[:-1]], x[-1]], np.r_[lo, lo[-1]], np.r_[hi, hi[-1]], step="post",
                        color=line.get("color"), alpha=0.25, lw=0, label=f"{label}: range")
        edges, _, _, mean = column_bounds(y, min(BAND_COLUMNS, max(1, len(y) // MEAN_SAMPLES)))
        ax.plot((x[edges[:-1]] + x[edges[1:] - 1]) / 2, mean, label=mean_label or f"{label}: mean", **line)
        return "band"
    if len(y) > 2 * LINE_COLUMNS + 2:
        k = envelope(y, LINE_COLUMNS)
        (ax.step if step else ax.plot)(x[k], y[k], label=label, **({"where": "post"} if step else {}), **line)
        return "thinned"
    (ax.step if step else ax.plot)(x, y, label=label, **({"where": "post"} if step else {}), **line)
    return "line"
