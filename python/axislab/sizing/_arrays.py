"""Input checks for the sizing formulas: scalars stay floats, arrays are checked element by element.

Every formula of :mod:`axislab.sizing` takes floats or numpy arrays (so that a catalogue can be
evaluated at once) and returns a float when every input was a scalar.

The domain: every figure (in SI units, or a dimensionless ratio) has a magnitude of at most
:data:`LARGEST`, and a figure that must be > 0 is at least :data:`SMALLEST`. The formulas multiply up to
about ten such figures together (``w_max² r (J + M r²) / T``, the squares of torques in the RMS); with
figures inside ``[1e-15, 1e15]`` every intermediate stays within double precision (about ``1e±308``),
so no result is a silent infinity, zero or NaN. Any physical machine axis is many decades inside.

Examples
--------
>>> positive("mass", 2), positive("mass", np.array([1.0, 2.0]))
(2.0, array([1., 2.]))
>>> positive("mass", 10**400)
Traceback (most recent call last):
...
axislab.exceptions.InputError: mass = 1000...: expected a number of magnitude <= 1e+15 (the sizing functions' domain)
"""

import numbers

import numpy as np

from axislab._validate import PHYSICAL, bounded, short
from axislab.exceptions import InputError

#: The largest magnitude of any figure the sizing functions accept, and the smallest accepted where a
#: figure must be > 0 (SI units; axislab._validate.PHYSICAL).
SMALLEST, LARGEST = PHYSICAL


def _scalar(key, value):
    """``value`` (a real number, not a bool or a string) as a finite float within ±LARGEST, else InputError."""
    return bounded(key, value, f"a number of magnitude <= {LARGEST:g} (the sizing functions' domain)",
                   largest=LARGEST, not_finite="a finite number")


def _check(key, value, low, expected):
    """``value`` checked against ``[low, LARGEST]`` (``low`` None: ``[-LARGEST, LARGEST]``)."""
    if type(value) is float or (np.ndim(value) == 0 and not isinstance(value, np.ndarray)):
        x = _scalar(key, value)
        if low is not None and x < low:
            raise InputError(key, x, expected)
        return x
    try:
        arr = np.asarray(value, dtype=float)
    except OverflowError:
        raise InputError(key, short(value), f"numbers of magnitude <= {LARGEST:g}") from None
    except (TypeError, ValueError):
        raise InputError(key, value, "a number or an array of numbers") from None
    with np.errstate(invalid="ignore"):
        ok = np.isfinite(arr) & (np.abs(arr) <= LARGEST)
        if low is not None:
            ok &= arr >= low
    if not ok.all():
        raise InputError(key, float(arr[~ok].flat[0]), expected)
    return arr


def positive(key, value):
    """``value`` as a float (or float array) whose elements are in ``[SMALLEST, LARGEST]``, else InputError."""
    return _check(key, value, SMALLEST, f"finite numbers > 0 (between {SMALLEST:g} and {LARGEST:g})")


def non_negative(key, value):
    """``value`` as a float (or float array) whose elements are in ``[0, LARGEST]``, else InputError."""
    return _check(key, value, 0.0, f"finite numbers >= 0 (at most {LARGEST:g})")


def finite(key, value):
    """``value`` as a float (or float array) whose elements are in ``[-LARGEST, LARGEST]``, else InputError."""
    return _check(key, value, None, f"finite numbers of magnitude <= {LARGEST:g}")


def _one(key, value):
    if np.ndim(value) != 0:
        raise InputError(key, value, "one number (not a list or an array)")
    return value.item() if isinstance(value, np.ndarray) else value


def positive_number(key, value):
    """One number in ``[SMALLEST, LARGEST]`` as a float (the model objects' fields), else InputError."""
    return positive(key, _one(key, value))


def non_negative_number(key, value):
    """One number in ``[0, LARGEST]`` as a float, else InputError."""
    return non_negative(key, _one(key, value))


def optional_positive(key, value):
    """``None``, or one number checked by :func:`positive_number`."""
    return None if value is None else positive_number(key, value)


def count(key, value, largest, what):
    """``value`` as an int ``1 <= value <= largest``: a wrong type is a TypeError, a count out of range
    an InputError saying what it would need."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{key} must be a whole number, not {type(value).__name__}")
    n = int(value)
    if n < 1:
        raise InputError(key, n, f"a count >= 1 of {what}")
    if n > largest:
        raise InputError(key, short(n), f"at most {largest:,} {what}")
    return n


def out(x):
    """A 0-d result as a Python float, anything else unchanged."""
    if np.ndim(x) == 0:
        return float(x)
    return x
