"""The points of a sweep: a full grid, uniform random draws, or a scrambled Sobol sequence
(scipy.stats.qmc), each parameter a range or a list of values.

A parameter is ``("range", lo, hi, steps, step)`` or ``("list", values)``: ``steps`` is the grid's count
of evenly spaced values (None for random and Sobol draws); ``step`` (None, or e.g. 2 for an even whole
number) makes a range discrete: a draw picks one of ``lo, lo + step, ..., hi`` with equal chance.
"""

import math
import warnings

import numpy as np

METHODS = ("grid", "random", "sobol")


def axis_values(param):
    """The values one parameter takes on a grid (a range with ``steps``, or the list)."""
    if param[0] == "list":
        return np.asarray(param[1], float)
    _, lo, hi, steps, _ = param
    return np.linspace(lo, hi, steps) if steps > 1 else np.array([lo], float)


def grid_size(params):
    """The number of points of the full grid (a Python int: no overflow before the budget check)."""
    return math.prod(len(axis_values(p)) if p[0] == "list" else (p[3]) for p in params)


def _scale(param, u):
    """Uniform ``u`` in [0, 1) mapped onto the parameter: a range linearly, a list or a discrete range
    by picking the ``floor(u · count)``-th value."""
    if param[0] == "list":
        values = np.asarray(param[1], float)
        return values[np.minimum((u * len(values)).astype(int), len(values) - 1)]
    _, lo, hi, _, step = param
    if step:
        values = np.arange(lo, hi + step / 2, step)
        return values[np.minimum((u * len(values)).astype(int), len(values) - 1)]
    return lo + u * (hi - lo)


def unit_samples(method, d, samples, seed):
    """``(samples, d)`` uniform numbers in [0, 1): numpy's default generator, or scipy's scrambled Sobol
    sequence (balanced when ``samples`` is a power of 2; other counts are taken as its first points)."""
    if method == "random":
        return np.random.default_rng(seed).random((samples, d))
    from scipy.stats import qmc

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)      # "balance properties ... power of 2": documented
        return qmc.Sobol(d, scramble=True, seed=seed).random(samples)


def points(params, method, *, samples=None, seed=0):
    """The sweep's points as ``[column per parameter]``, one value per point.

    Parameters
    ----------
    params : list
        One entry per parameter (see the module docstring).
    method : {"grid", "random", "sobol"}
        ``grid``: every combination, the first parameter varying slowest; ``random``: ``samples`` draws
        of numpy's ``default_rng(seed)``; ``sobol``: the first ``samples`` points of
        ``scipy.stats.qmc.Sobol(d, scramble=True, seed=seed)``.

    Examples
    --------
    >>> points([("list", [1.0, 2.0]), ("range", 0.0, 1.0, 3, None)], "grid")
    [array([1., 1., 1., 2., 2., 2.]), array([0. , 0.5, 1. , 0. , 0.5, 1. ])]
    """
    if method == "grid":
        mesh = np.meshgrid(*[axis_values(p) for p in params], indexing="ij")
        return [m.reshape(-1) for m in mesh]
    u = unit_samples(method, len(params), samples, seed)
    return [_scale(p, u[:, j]) for j, p in enumerate(params)]
