"""Number checks shared by the motion, bending, magnet and locate packages; each names the parameter.

:mod:`axislab._validate`'s checks, with one difference: an integer beyond the float range (``10**400``)
is refused as :class:`~axislab.InputError` ("a finite number") instead of escaping as ``OverflowError``.
"""

from __future__ import annotations

import math
import numbers

from axislab import _validate
from axislab.exceptions import InputError


def shown(value):
    """A value as a message can print it: a huge integer by its size (``10**400`` → ``'a 401-digit number'``).

    Examples
    --------
    >>> shown(10**400), shown(12)
    ('a 401-digit number', 12)
    """
    if isinstance(value, numbers.Integral) and not isinstance(value, bool) and abs(int(value)) >= 10**30:
        v = abs(int(value))
        digits = len(str(v)) if v < 10**4000 else int(math.log10(v)) + 1
        return f"a {digits}-digit number"
    return value


def _fits(key, value):
    if isinstance(value, numbers.Integral) and not isinstance(value, bool):
        try:
            float(value)
        except OverflowError:
            raise InputError(key, shown(value), "a finite number") from None
    return value


def finite(key, value):
    """``value`` as a finite float."""
    return _validate.finite(key, _fits(key, value))


def positive(key, value):
    """``value`` as a finite float > 0."""
    return _validate.positive(key, _fits(key, value))


def non_negative(key, value):
    """``value`` as a finite float >= 0."""
    return _validate.non_negative(key, _fits(key, value))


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
