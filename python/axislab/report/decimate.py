"""Long series thinned for display without losing a peak: the min/max envelope of pixel columns.

A plot a few thousand pixels wide cannot show more than a few thousand columns; a run of 10^5 slave
periods drawn point by point is megabytes of page and a solid block of chatter. Dropping every k-th
sample instead would drop peaks. :func:`envelope` keeps, of each column of samples, its smallest and its
largest sample (in their order), so the line drawn through the kept samples spans, in every column,
exactly the range the samples span there.
"""

from __future__ import annotations

import numpy as np


def _edges(n, columns):
    """The bounds of ``columns`` runs of consecutive samples of ``range(n)`` (equal in count to within
    one), or None when ``n <= 2 columns + 2`` (nothing to thin). The columns are runs of samples, not of
    x: a run's samples are at equal times, a path's at successive places along it."""
    if columns < 1:
        raise ValueError("columns must be at least 1")
    return None if n <= 2 * columns + 2 else _runs(n, columns)


def _runs(n, columns):
    """The bounds of ``columns <= n`` runs of consecutive samples of ``range(n)``, each non-empty."""
    return np.linspace(0, n, columns + 1).astype(int)


def column_bounds(y, columns):
    """``(edges, low, high, mean)`` of ``y`` (1-D, finite, not empty) in ``min(columns, len(y))`` runs of
    consecutive samples, the columns of :func:`envelope`: run ``k`` is ``y[edges[k]:edges[k + 1]]``, and
    ``low[k]``, ``high[k]`` and ``mean[k]`` are its smallest, largest and mean sample (what a PNG's
    envelope band draws, :func:`axislab.plot.draw_series`).

    Examples
    --------
    >>> edges, low, high, mean = column_bounds(np.array([0.0, 5, 1, 2, 9, 3]), 2)
    >>> edges.tolist(), low.tolist(), high.tolist(), mean.tolist()
    ([0, 3, 6], [0.0, 2.0], [5.0, 9.0], [2.0, 4.666666666666667])
    """
    y = np.asarray(y, float)
    if columns < 1 or not len(y):
        raise ValueError("columns must be at least 1 and y not empty")
    edges = _runs(len(y), min(columns, len(y)))
    starts = edges[:-1]
    return edges, np.minimum.reduceat(y, starts), np.maximum.reduceat(y, starts), \
        np.add.reduceat(y, starts) / np.diff(edges)


def envelope(y, columns=2000):
    """Indices into ``y`` (1-D, finite) of the samples to draw: the first, the last, and in each of
    ``columns`` runs of consecutive samples its smallest and its largest (the first of equal ones), in
    order; every index when ``len(y) <= 2 columns + 2``.

    Guarantees (tests/test_report_decimate.py): at most ``2 columns + 2`` indices; every column's largest
    and smallest value is kept exactly, so the global extremes are, and every local maximum of ``y`` is
    either kept or below a kept sample of its own column (a run of about ``len(y) / columns`` samples,
    less than a pixel wide at ``columns`` pixels): the drawn upper edge is never below a peak.

    Examples
    --------
    >>> y = np.array([0.0, 5, 1, 2, 9, 3, 4, 0, 1, 7, 2, 0])
    >>> envelope(y, columns=2).tolist()
    [0, 4, 7, 9, 11]
    """
    y = np.asarray(y, float)
    edges = _edges(len(y), columns)
    if edges is None:
        return np.arange(len(y))
    starts = edges[:-1]
    # Column extremes by reduceat: argmax/argmin per column would be a Python loop over columns.
    order = np.arange(len(y))
    col = np.repeat(np.arange(columns), np.diff(edges))
    top = np.maximum.reduceat(y, starts)
    low = np.minimum.reduceat(y, starts)
    # The first sample of each column equal to its max (min).
    is_top = y == top[col]
    is_low = y == low[col]
    first_top = _first_true(is_top, col, columns, order)
    first_low = _first_true(is_low, col, columns, order)
    keep = np.concatenate(([0, len(y) - 1], first_top, first_low))
    return np.unique(keep)


def _first_true(mask, col, columns, order):
    """Per column, the first index where ``mask`` holds (every column has one)."""
    big = len(order)
    cand = np.where(mask, order, big)
    return np.minimum.reduceat(cand, np.searchsorted(col, np.arange(columns)))


#: A reversal (a rise then a fall, or the other way) counts towards chatter when both its swings exceed
#: this share of the series' range.
CHATTER_SWING = 0.02
#: A series chatters with at least this many such reversals, each within two columns of the next.
CHATTER_REVERSALS = 10


def chatters(y, columns=1000):
    """Whether ``y`` (1-D) chatters at ``columns`` pixel columns: drawn sample to sample, its line would
    fill the panel solid, and it is better drawn as the band of :func:`column_bounds`.

    It does when at least :data:`CHATTER_REVERSALS` of its reversals swing by more than
    :data:`CHATTER_SWING` of its range both ways and each lies within two columns of the next. A
    quantised but smooth signal (1 BLU steps on hundreds) swings too little; the scallops of a path error
    against a polyline reverse once a master period, too far apart; a current switching between its limits
    every slave period, or a difference term's one-sample spikes on each encoder count, do chatter.

    Examples
    --------
    >>> t = np.linspace(0, 1, 2000)
    >>> chatters(np.sin(6 * t)), chatters(np.sin(6 * t) + 0.2 * (-1) ** np.arange(2000))
    (False, True)
    """
    y = np.asarray(y, float)
    if len(y) < 3:
        return False
    d = np.diff(y)
    big = np.abs(d) > CHATTER_SWING * np.ptp(y)
    rev = np.flatnonzero((np.sign(d[1:]) * np.sign(d[:-1]) < 0) & big[1:] & big[:-1])
    near = 2 * max(1, len(y) // columns)
    return bool(len(rev)) and int(np.sum(np.diff(rev) <= near)) + 1 >= CHATTER_REVERSALS
