"""Argument checks of the actuator models: one number per field, inside the models' domain.

The domain: every constant (SI units, counts, or a pure number) has a magnitude of at most
:data:`LARGEST`, and one that must be > 0 is at least :data:`SMALLEST`. The controller's gains are
cubes and squares of these (eq 50: ``ω³ = K Kc Ke ωn²``; eq ii3 divides by the period squared), so
inside ``[1e-15, 1e15]`` nothing overflows double precision or divides by a zero; the prototype's
constants (Pasch 1984, ch. 5) are many decades inside.

A simulation is refused before it starts when it would record more than :data:`MAX_PLANT_STEPS`
plant steps (each keeps six float64 signals: 48 bytes).

Examples
--------
>>> positive("period", 2e-3)
0.002
>>> positive("period", 10**400)
Traceback (most recent call last):
...
axislab.exceptions.InputError: period = 1000...: expected a finite number of magnitude <= 1e+15
"""

import math
import numbers

from axislab._validate import PHYSICAL, bounded, short
from axislab.exceptions import InputError

#: The largest magnitude of any constant the actuator models accept, and the smallest accepted where
#: a constant must be > 0 (axislab._validate.PHYSICAL).
SMALLEST, LARGEST = PHYSICAL
#: The most plant steps one simulation records (about 96 MB of signals).
MAX_PLANT_STEPS = 2_000_000
#: Bytes recorded per plant step (six float64 signals).
BYTES_PER_STEP = 48


def count_text(n):
    """A count as text: ``1,000,000``, or ``about 1e400`` for one too long to print."""
    return f"{n:,}" if n < 10**15 else f"about 1e{len(str(int(n))) - 1}"


def number(key, value):
    """``value`` (a real number, not a bool or a string) as a float of magnitude <= LARGEST."""
    return bounded(key, value, f"a finite number of magnitude <= {LARGEST:g}", largest=LARGEST)


def positive(key, value):
    """A number in ``[SMALLEST, LARGEST]``."""
    x = number(key, value)
    if x < SMALLEST:
        raise InputError(key, x, f"a number > 0 (at least {SMALLEST:g})")
    return x


def non_negative(key, value):
    """A number in ``[0, LARGEST]``."""
    x = number(key, value)
    if x < 0:
        raise InputError(key, x, "a number >= 0")
    return x


def flag(key, value):
    """``True`` or ``False`` (numpy's bool too); anything else is a TypeError."""
    if type(value).__name__ not in ("bool", "bool_"):
        raise TypeError(f"{key} must be True or False, not {value!r}")
    return bool(value)


def whole(key, value, smallest=1):
    """A whole number >= ``smallest`` (a bool, a float or a string is a TypeError)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{key} must be a whole number, not {value!r}")
    n = int(value)
    if n < smallest:
        raise InputError(key, n, f"a whole number >= {smallest}")
    return n


def plant_steps(key, samples, substeps, *, what=""):
    """Refuse, before any allocation, a run of ``samples × substeps`` plant steps over the budget.

    ``samples`` may be a float (a duration over a period): it is compared before it is rounded, so a
    duration of 1e300 s is refused, not overflowed.
    """
    try:
        steps = float(samples) * float(substeps)
    except OverflowError:
        steps = math.inf
    if not steps <= MAX_PLANT_STEPS:
        need = f"{steps:.3g} plant steps ({steps * BYTES_PER_STEP / 1e9:.3g} GB of signals)"
        raise InputError(key, what or short(samples),
                         f"at most {MAX_PLANT_STEPS:,} plant steps (about {MAX_PLANT_STEPS * BYTES_PER_STEP / 1e6:.0f} MB);"
                         f" this run needs {need}")
    return int(steps)
