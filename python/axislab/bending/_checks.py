"""Argument checks the bending cell's public functions share (each names the parameter)."""

from __future__ import annotations

import math
import numbers

from axislab.exceptions import InputError


def whole(key, value, minimum=1, maximum=None):
    """``value`` as an ``int`` if it is a whole number in ``[minimum, maximum]``.

    Integral floats (``3.0``) are taken; ``True``, ``2.5``, NaN, infinity and strings are not.

    Examples
    --------
    >>> whole("parts", 3.0)
    3
    >>> whole("parts", 0)
    Traceback (most recent call last):
    ...
    axislab.exceptions.InputError: parts = 0: expected a whole number >= 1
    """
    expected = f"a whole number >= {minimum}" if maximum is None else f"a whole number in {minimum}..{maximum}"
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputError(key, value, expected)
    if not isinstance(value, numbers.Integral):
        if not math.isfinite(value) or not float(value).is_integer():
            raise InputError(key, value, expected)
    value = int(value)
    if value < minimum or (maximum is not None and value > maximum):
        raise InputError(key, shown(value), expected)
    return value


def shown(value):
    """An integer as it can be printed: a huge one by its size (``10**400`` → ``'a 401-digit number'``)."""
    if isinstance(value, int) and abs(value) >= 10**30:
        digits = len(str(abs(value))) if abs(value) < 10**4000 else int(math.log10(abs(value))) + 1
        return f"a {digits}-digit number"
    return value


def angle(key, value, low=0.0, high=180.0, *, closed_low=False):
    """``value`` as a float angle [deg] in ``(low, high)`` (``[low, high)`` with ``closed_low``)."""
    text = f"an angle in {'[' if closed_low else '('}{low:g}, {high:g}) degrees"
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputError(key, value, text)
    value = float(value)
    if not math.isfinite(value) or not (low <= value if closed_low else low < value) or not value < high:
        raise InputError(key, value, text)
    return value
