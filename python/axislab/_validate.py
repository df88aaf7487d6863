"""Checks shared by the model objects: each raises :class:`~axislab.InputError` naming the field."""

import math

from axislab.exceptions import InputError


def _number(key, value):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise InputError(key, value, "a number") from None
    value = float(value)
    if not math.isfinite(value):
        raise InputError(key, value, "a finite number")
    return value


def positive(key, value):
    """Return ``value`` as a float if it is finite and > 0."""
    value = _number(key, value)
    if value <= 0:
        raise InputError(key, value, "a number > 0")
    return value


def non_negative(key, value):
    """Return ``value`` as a float if it is finite and >= 0."""
    value = _number(key, value)
    if value < 0:
        raise InputError(key, value, "a number >= 0")
    return value


def finite(key, value):
    """Return ``value`` as a float if it is finite."""
    return _number(key, value)


def whole_multiple(key, value, unit, unit_name):
    """Return ``value / unit`` as an int if ``value`` is a whole multiple of ``unit``."""
    ratio = value / unit
    n = round(ratio)
    if n < 1 or abs(ratio - n) > 1e-9 * max(1.0, ratio):
        raise InputError(key, value, f"a whole multiple of {unit_name} = {unit!r}")
    return int(n)
