"""Argument checks the bending cell's public functions share (each names the parameter)."""

from __future__ import annotations

import math
import numbers

from axislab.exceptions import InputError
from axislab._validate import finite, non_negative, positive, shown, whole

__all__ = ["angle", "finite", "non_negative", "positive", "shown", "whole"]


def angle(key, value, low=0.0, high=180.0, *, closed_low=False):
    """``value`` as a float angle [deg] in ``(low, high)`` (``[low, high)`` with ``closed_low``).

    Examples
    --------
    >>> angle("angle", 45)
    45.0
    """
    text = f"an angle in {'[' if closed_low else '('}{low:g}, {high:g}) degrees"
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputError(key, value, text)
    try:
        value = float(value)
    except OverflowError:
        raise InputError(key, shown(value), text) from None
    if not math.isfinite(value) or not (low <= value if closed_low else low < value) or not value < high:
        raise InputError(key, value, text)
    return value
