"""The Pareto front of a set of points, every objective minimised: the points no other point beats on
every objective at once (a multi-objective sweep's "best points")."""

import numpy as np


def pareto_front(values):
    """Indices of the non-dominated rows of ``values`` (``(n, k)``, every column to be minimised),
    sorted by the first column, then the others.

    A row is dominated when another row is no worse in every column and better in at least one. Rows
    with a NaN are never on the front. Equal rows are all kept (none dominates another).

    Parameters
    ----------
    values : array_like, shape (n, k)

    Returns
    -------
    numpy.ndarray of int

    Examples
    --------
    >>> pareto_front([[1.0, 5.0], [2.0, 3.0], [2.0, 4.0], [3.0, 3.0], [4.0, 1.0]]).tolist()
    [0, 1, 4]
    """
    v = np.asarray(values, float)
    if v.ndim != 2:
        raise ValueError(f"values: expected a 2-D array (points x objectives), got shape {v.shape}")
    rows = np.flatnonzero(np.all(np.isfinite(v), axis=1))
    if not len(rows):
        return np.zeros(0, int)
    # Sorted lexicographically, a row can only be dominated by one before it; sweeping in that order
    # against the front found so far costs O(n·front) instead of O(n²).
    order = rows[np.lexsort(v[rows].T[::-1])]
    front = []
    for i in order:
        x = v[i]
        if front:
            f = v[front]
            if np.any(np.all(f <= x, axis=1) & np.any(f < x, axis=1)):
                continue
        front.append(i)
    return np.asarray(front, int)
