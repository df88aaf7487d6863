"""Checks shared by the model objects and the readers: each raises :class:`~axislab.InputError` naming the field."""

import math
import numbers
import re

from axislab.exceptions import InputError

#: A number as the readers accept it in text (CSV cells): optional sign, digits with an optional
#: point, optional exponent; ASCII only, no underscores, no ``nan``/``inf``, no arithmetic.
NUMBER = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_NOT_FINITE = re.compile(r"[+-]?(?:nan|inf|infinity)", re.IGNORECASE)


def too_big(key, value, error=InputError):
    """The error (an ``error``) for an int beyond the float range, shown without its hundreds of digits.

    Examples
    --------
    >>> print(too_big("n", -10**400))
    n = -1000000000...000000000 (401 digits): expected a finite number (|x| < 1.8e308)
    """
    if value.bit_length() > 14_000:  # str() refuses ints above 4300 digits
        shown = f"an integer of {value.bit_length()} bits"
    else:
        digits = str(abs(value))
        shown = f"{'-' if value < 0 else ''}{digits[:10]}...{digits[-9:]} ({len(digits)} digits)"
    expected = "a finite number (|x| < 1.8e308)"
    return error(key, value, expected, message=f"{key} = {shown}: expected {expected}")


def _number(key, value):
    if isinstance(value, bool):
        raise InputError(key, value, "a number, not true/false")
    try:
        x = float(value)
    except OverflowError:
        raise too_big(key, value) from None
    except (TypeError, ValueError):
        raise InputError(key, value, "a number") from None
    if not math.isfinite(x):
        raise InputError(key, value, "a finite number")
    return x


def number_text(key, text):
    """The number written in ``text`` (a CSV cell, say), read by :data:`NUMBER` alone.

    Surrounding white space is ignored. Raises :class:`~axislab.InputError` naming ``key`` for
    anything else: an empty cell, words, ``nan``/``inf``, a number beyond the float range.

    Examples
    --------
    >>> number_text("x", " -1.5e3 ")
    -1500.0
    >>> number_text("row 3", "nan")
    Traceback (most recent call last):
    ...
    axislab.exceptions.InputError: row 3 = 'nan': expected a finite number
    """
    cell = text.strip()
    if not NUMBER.fullmatch(cell):
        raise InputError(key, cell, "a finite number" if _NOT_FINITE.fullmatch(cell) else "a number")
    x = float(cell)
    if not math.isfinite(x):
        raise InputError(key, cell, "a finite number (|x| < 1.8e308)")
    return x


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


#: The range of a physical parameter of a model in SI units (an inertia, a gain, a period): any real
#: machine's lies far inside, and products of a handful of them stay far from overflow and underflow.
PHYSICAL = (1e-15, 1e15)


def short(value):
    """A short repr of a bad value for a message (a 400-digit integer is shown by its first digits)."""
    text = repr(value)
    return text if len(text) <= 40 else text[:4] + "..."


def bounded(key, value, expected, *, largest=PHYSICAL[1], not_finite=None):
    """``value`` (a real number, not a bool or a string) as a float of magnitude <= ``largest``.

    ``expected`` is the message for a value out of range (or beyond the float range);
    ``not_finite``, if given, the one for NaN and infinity.

    Examples
    --------
    >>> bounded("mass", 2, "a number of magnitude <= 1e15")
    2.0
    """
    if isinstance(value, bool) or type(value).__name__ == "bool_" or not isinstance(value, numbers.Real):
        raise InputError(key, value, "a number")
    try:
        x = float(value)
    except OverflowError:
        raise InputError(key, value, expected, message=f"{key} = {short(value)}: expected {expected}") from None
    except (TypeError, ValueError):
        raise InputError(key, value, "a number") from None
    if not math.isfinite(x) and not_finite is not None:
        raise InputError(key, x, not_finite)
    if not math.isfinite(x) or abs(x) > largest:
        raise InputError(key, x, expected)
    return x


def physical(key, value, *, zero=False):
    """Return ``value`` as a float if ``1e-15 <= value <= 1e15`` (or 0 with ``zero``).

    Examples
    --------
    >>> physical("inertia", 0.9636e-3), physical("lag", 0, zero=True)
    (0.0009636, 0.0)
    >>> physical("inertia", 1e300)
    Traceback (most recent call last):
    ...
    axislab.exceptions.InputError: inertia = 1e+300: expected a number from 1e-15 to 1e+15 (SI units)
    """
    value = _number(key, value)
    low, high = PHYSICAL
    if not (low <= value <= high or (zero and value == 0)):
        raise InputError(key, value, f"a number from {low:g} to {high:g} (SI units)" + (" or 0" if zero else ""))
    return value


def finite(key, value):
    """Return ``value`` as a float if it is finite."""
    return _number(key, value)


def whole_multiple(key, value, unit, unit_name):
    """Return ``value / unit`` as an int if ``value`` is a whole multiple of ``unit``."""
    ratio = value / unit
    n = round(ratio)
    if n < 1 or abs(ratio - n) > 1e-9 * max(1.0, ratio):
        raise InputError(key, value, f"a whole multiple of {unit_name}")
    return int(n)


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
