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


def band(y, columns=1000):
    """Per column of ``columns`` runs of consecutive samples of ``y`` (1-D, finite; at least ``2 columns +
    3`` samples): ``(first, low, high, mean)``, the index of the column's first sample, its smallest,
    largest and mean value. Drawn as a band from ``low`` to ``high`` with ``mean`` through it, a series
    that chatters (a limit cycle, a quantised derivative) shows its bounds and its trend instead of a
    solid block of zigzag; ``high`` is :func:`envelope`'s column maximum, so no peak is lost.

    Examples
    --------
    >>> y = np.array([0.0, 4, 0, 4, 0, 4, 1, 3, 1, 3, 1, 3])
    >>> first, low, high, mean = band(y, columns=2)
    >>> first.tolist(), low.tolist(), high.tolist(), mean.tolist()
    ([0, 6], [0.0, 1.0], [4.0, 3.0], [2.0, 2.0])
    """
    y = np.asarray(y, float)
    edges = _edges(len(y), columns)
    if edges is None:
        raise ValueError(f"band needs more than {2 * columns + 2} samples (got {len(y)}): draw them all")
    starts = edges[:-1]
    return (starts, np.minimum.reduceat(y, starts), np.maximum.reduceat(y, starts),
            np.add.reduceat(y, starts) / np.diff(edges))


def chatters(y, columns=1000, share=0.05, depth=0.1):
    """True when the series swings across more than ``depth`` of its whole range within a single column
    in more than ``share`` of the columns: drawn as a line it would be a solid block, so :func:`band`
    should draw it. False for a series short enough to draw whole.

    Examples
    --------
    >>> t = np.linspace(0, 1, 10_000)
    >>> chatters(np.sin(6 * t)), chatters(np.sin(6 * t) + 0.5 * (-1.0) ** np.arange(10_000))
    (False, True)
    """
    y = np.asarray(y, float)
    if _edges(len(y), columns) is None:
        return False
    _, low, high, _ = band(y, columns)
    span = float(y.max() - y.min())
    return span > 0 and float(np.mean((high - low) > depth * span)) > share
