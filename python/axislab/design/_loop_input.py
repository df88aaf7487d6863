"""Input checks and frequency helpers of :mod:`axislab.design.loop_shape` (Oei 1996, ch. 3).

Every check raises :class:`~axislab.InputError` naming the argument.
"""

import math

import control
import numpy as np

from axislab import _validate as v
from axislab.exceptions import InputError

#: Most points of a design's frequency grid (400 per decade over 500 decades).
MAX_GRID = 200_000


def wrap(deg):
    """Angle(s) in degrees into (-180, 180].

    Examples
    --------
    >>> float(wrap(270.0)), float(wrap(-180.0))
    (-90.0, 180.0)
    """
    return 180.0 - np.mod(180.0 - np.asarray(deg, float), 360.0)


def phase(sys, w):
    """Phase of ``sys(jw)`` in degrees, in (-180, 180].

    Examples
    --------
    >>> import control
    >>> round(phase(control.tf([1], [1, 1]), 1.0), 6)
    -45.0
    """
    return float(np.degrees(np.angle(sys(1j * w))))


def siso_plant(plant):
    """The plant as a proper SISO continuous TransferFunction, and a list of warnings about it.

    Examples
    --------
    >>> import control
    >>> siso_plant(control.tf([1], [1, -1]))[1][0][:40]
    'the plant has 1 right-half-plane pole(s)'
    >>> siso_plant(control.tf([1, 0, 0], [1, 1]))
    Traceback (most recent call last):
    ...
    axislab.exceptions.InputError: plant = '2 zeros, 1 poles': expected a proper plant (no more zeros than poles)
    """
    if isinstance(plant, control.StateSpace):
        plant = control.tf(plant)
    if not isinstance(plant, control.TransferFunction):
        raise InputError("plant", type(plant).__name__, "a control.TransferFunction or StateSpace")
    if plant.ninputs != 1 or plant.noutputs != 1:
        raise InputError("plant", f"{plant.noutputs}x{plant.ninputs} system", "a SISO system (1 input, 1 output)")
    if plant.isdtime(strict=True):
        raise InputError("plant", f"dt = {plant.dt}", "a continuous-time system")
    num, den = (np.asarray(a[0][0], float) for a in (plant.num, plant.den))
    if not (np.all(np.isfinite(num)) and np.all(np.isfinite(den))):
        raise InputError("plant", f"num {num.tolist()}, den {den.tolist()}", "finite coefficients")
    num, den = np.trim_zeros(num, "f"), np.trim_zeros(den, "f")
    if not num.size or not den.size:
        raise InputError("plant", "zero numerator or denominator", "a non-zero transfer function")
    if num.size > den.size:
        raise InputError("plant", f"{num.size - 1} zeros, {den.size - 1} poles",
                         "a proper plant (no more zeros than poles)")
    warns = []
    rhp = int(np.sum(plant.poles().real > 0))
    if rhp:
        warns.append(f"the plant has {rhp} right-half-plane pole(s): the margins from control.margin mean "
                     "something only if the Nyquist encirclements are right; closed-loop stability is "
                     "checked from the closed-loop poles")
    return control.tf(num, den), warns


def crossover(P, value):
    """``crossover`` as a float > 0 at which the plant's gain ``|P(jω)|`` is finite and nonzero.

    Examples
    --------
    >>> import control
    >>> crossover(control.tf([1], [1, 1]), 3)
    3.0
    """
    import warnings

    wc = v.positive("crossover", value)
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore", RuntimeWarning)
        g = abs(complex(P(1j * wc)))
    if not (math.isfinite(g) and g > 0 and math.isfinite(1.0 / g)):
        raise InputError("crossover", value, f"a frequency at which the plant's gain is finite and nonzero "
                         f"(|P(jω)| = {g:.3g} there)")
    return wc


def phase_margin(value):
    """``phase_margin_deg`` as a float in (0, 180).

    Examples
    --------
    >>> phase_margin(60)
    60.0
    """
    pm = v.finite("phase_margin_deg", value)
    if not 0.0 < pm < 180.0:
        raise InputError("phase_margin_deg", value, "a number in (0, 180) degrees")
    return pm


def above_one(key, value):
    """``value`` as a float > 1.

    Examples
    --------
    >>> above_one("ratio", 10)
    10.0
    """
    x = v.finite(key, value)
    if not x > 1.0:
        raise InputError(key, value, "a number > 1")
    return x


def fraction(key, value):
    """``value`` as a float in (0, 1).

    Examples
    --------
    >>> fraction("zero_fraction", 0.1)
    0.1
    """
    x = v.finite(key, value)
    if not 0.0 < x < 1.0:
        raise InputError(key, value, "a number in (0, 1)")
    return x


def grid(sys, wc=math.nan, decades=2, per_decade=400):
    """Log frequency grid reaching ``decades`` beyond the corner frequencies of ``sys`` (and ``wc``).

    Examples
    --------
    >>> import control
    >>> w = grid(control.tf([1], [1, 1]))
    >>> float(w[0]), float(w[-1])
    (0.01, 100.0)
    """
    roots = np.abs(np.concatenate([sys.poles(), sys.zeros()]))
    roots = roots[(roots > 0) & np.isfinite(roots)]
    lo, hi = (roots.min(), roots.max()) if roots.size else (1.0, 1.0)
    if math.isfinite(wc) and wc > 0:
        lo, hi = min(lo, wc), max(hi, wc)
    # In decades, so that roots near the ends of the float range cannot overflow; at most MAX_GRID points.
    lo, hi = max(math.log10(lo) - decades, -300.0), min(math.log10(hi) + decades, 300.0)
    return np.logspace(lo, hi, min(int((hi - lo) * per_decade) + 2, MAX_GRID))
