"""Motion planning: sampled move profiles and input shapers.

:mod:`~axislab.motion.profiles` samples rest-to-rest moves in the compiled core — the step, Oei's
half-sine and trapezoidal velocity profile (Oei 1996, sections 4.3-4.4) and the
jerk-limited S-curve — and convolves them with a shaper; :mod:`~axislab.motion.shapers` designs the
ZV, ZVD (Singer & Seering 1990) and EI (Singhose et al. 1994, 1997) shapers and their residual
vibration.

Examples
--------
>>> from axislab.motion import trapezoid, shape, zvd
>>> p = shape(trapezoid(0.1, acceleration=5.0, speed=0.5, period=1e-3), zvd(10.0))
>>> round(p.duration, 3), p.final
(0.4, 0.1)
"""

from axislab.motion.profiles import Profile, half_sine, s_curve, shape, step, trapezoid
from axislab.motion.shapers import (SHAPERS, SensitivityCurve, Shaper, ShaperSpec, ei, sensitivity_curve, zv,
                                    zvd)

__all__ = [
    "Profile", "step", "half_sine", "trapezoid", "s_curve", "shape",
    "Shaper", "ShaperSpec", "SensitivityCurve", "SHAPERS", "zv", "zvd", "ei", "sensitivity_curve",
]
