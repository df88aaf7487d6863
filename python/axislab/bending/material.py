"""The strip's moment-curvature law and its springback (Oei 1996, section 5.2, 5.5).

In units of the yield moment ``M_y`` and the yield curvature ``κ_y`` (``m = M/M_y``, ``k = κ/κ_y``):

- elastic up to yield, ``m = k`` for ``k ≤ 1`` (segment OA of Fig 5.1);
- plastic beyond, ``m = (1 - h)·3/2 (1 - 1/(3k²)) + h k``: with ``h = 0`` the rectangular section's
  approach to the fully plastic moment ``3/2 M_y`` (Fig 5.1, "the curvature increases to infinity as the
  moment increases to an asymptotic value of 3/2 M_y"); ``h`` in [0, 1) blends in linear hardening, so
  that the slope leaves yield equal to the elastic one and tends to ``h`` (the hardening modulus as a
  fraction of the elastic bending stiffness ``EI``) at large curvature;
- unloading along a line parallel to the elastic slope (BC in Fig 5.1): the unloaded curvature is
  ``k_u = k - m(k)``;
- reloading stays elastic, along that line, until the previous largest moment is passed, so bending
  less than before changes nothing and only bending further does.

Angles map to curvature by eq 5.10, ``κ = tan(Θ/2)/r``; with ``s = 1/(r κ_y)``, ``k = s tan(Θ/2)`` and
the angle at which yield begins is ``Θ_y = 2 atan(1/s)``.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy.optimize import brentq

from axislab.bending._checks import angle as _checked_angle, finite, non_negative
from axislab.exceptions import InputError

#: Largest relative part-to-part spread :meth:`Material.sample` takes (a standard deviation of 100 %).
MAX_SPREAD = 1.0


def _angle(key, value):
    return _checked_angle(key, value, closed_low=True)


@dataclasses.dataclass(frozen=True)
class Material:
    """A strip's bending behaviour: the angle at which it yields and its hardening.

    Parameters
    ----------
    name : str
    yield_angle : float
        ``Θ_y`` [deg]: the bend angle (eq 5.10) at which the strip first yields; below it every bend
        springs back fully.
    hardening : float
        ``h`` in [0, 1): the plastic hardening slope over the elastic bending stiffness (dimensionless).

    Examples
    --------
    >>> m = MATERIALS["phosphor-bronze"]
    >>> round(m.unloaded_angle(45.0), 2)            # section 5.4.2: the first 45° bend springs back to ~14°
    13.97
    """

    name: str
    yield_angle: float
    hardening: float = 0.0

    def __post_init__(self):
        if not isinstance(self.name, str):
            raise InputError("name", self.name, "a string")
        object.__setattr__(self, "yield_angle", _checked_angle("yield_angle", self.yield_angle))
        h = finite("hardening", self.hardening)
        if not 0 <= h < 1:
            raise InputError("hardening", self.hardening, "h in [0, 1): the plastic slope over the elastic one")
        object.__setattr__(self, "hardening", h)

    @property
    def scale(self):
        """``s = 1/(r κ_y)``: yield curvature per ``tan(Θ/2)``."""
        return 1.0 / math.tan(math.radians(self.yield_angle) / 2)

    def moment(self, k):
        """``m(k)``: moment over ``M_y`` at curvature ``k`` (over ``κ_y``) on the first loading."""
        k = np.asarray(k, float)
        h = self.hardening
        plastic = (1 - h) * 1.5 * (1 - 1 / (3 * np.maximum(k, 1.0) ** 2)) + h * k
        return np.where(k <= 1, k, plastic)

    def curvature(self, angle):
        """``k`` for a bend angle [deg] (eq 5.10)."""
        return self.scale * np.tan(np.radians(angle) / 2)

    def angle(self, k):
        """The bend angle [deg] of curvature ``k`` (eq 5.10 inverted)."""
        return np.degrees(2 * np.arctan(np.asarray(k, float) / self.scale))

    def unloaded_angle(self, commanded):
        """The angle after releasing a first bend held at ``commanded`` degrees (no earlier bend)."""
        k = self.curvature(_angle("commanded", commanded))
        return float(self.angle(np.maximum(k - self.moment(k), 0.0)))

    def springback_slope(self, commanded, step=1e-4):
        """``dΘ_unloaded/dΘ_commanded`` on first loading at ``commanded`` degrees.

        The proportional algorithm's next error is about ``(1 − b · slope)`` times the last one, so it
        overshoots where ``b · slope > 1`` (section 5.4's "b must not be too large").
        """
        c = _angle("commanded", commanded)
        step = finite("step", step)
        if not 1e-9 <= step <= 1:
            raise InputError("step", step, "a step in [1e-9, 1] degrees")
        lo, hi = max(c - step, 0.0), min(c + step, 179.9999)
        return (self.unloaded_angle(hi) - self.unloaded_angle(lo)) / (hi - lo)

    def with_hardening(self, hardening):
        """The same strip with another hardening."""
        return dataclasses.replace(self, hardening=hardening)

    @classmethod
    def calibrated(cls, name, first_bend=45.0, springs_back_to=14.0, hardening=0.0):
        """The yield angle that makes a first bend to ``first_bend`` spring back to ``springs_back_to``."""
        first_bend = _checked_angle("first_bend", first_bend)
        springs_back_to = finite("springs_back_to", springs_back_to)
        if not 0 < springs_back_to < first_bend:
            raise InputError("springs_back_to", springs_back_to, f"an angle in (0, {first_bend})")

        def miss(theta_y):
            return cls(name, theta_y, hardening).unloaded_angle(first_bend) - springs_back_to

        lo, hi = 1e-3, first_bend - 1e-6
        if miss(lo) * miss(hi) > 0:
            raise InputError("springs_back_to", springs_back_to, "a springback this material model can make")
        return cls(name, brentq(miss, lo, hi, xtol=1e-12), hardening)

    def sample(self, rng, spread=0.03):
        """A part drawn from this material: yield angle and hardening each scaled by ``1 + spread·N(0,1)``.

        ``spread`` is in ``[0, 1]`` (:data:`MAX_SPREAD`); a draw's yield angle is kept within ``[0.2 Θ_y,
        179°]`` and its hardening within ``[0, 0.95]``, so that every part is a valid material.

        Examples
        --------
        >>> part = MATERIALS["phosphor-bronze"].sample(np.random.default_rng(0), 0.03)
        >>> 20 < part.yield_angle < 26
        True
        """
        if not isinstance(rng, np.random.Generator):
            raise InputError("rng", rng, "a numpy.random.Generator (numpy.random.default_rng(seed))")
        spread = non_negative("spread", spread)
        if spread > MAX_SPREAD:
            raise InputError("spread", spread, f"a relative spread in [0, {MAX_SPREAD:g}]")
        f1, f2 = 1 + spread * rng.standard_normal(2)
        return dataclasses.replace(self, yield_angle=min(self.yield_angle * max(f1, 0.2), 179.0),
                                   hardening=min(max(self.hardening * f2, 0.0), 0.95))


#: Named parameter sets. ``phosphor-bronze`` is fitted by least squares to Table 5.5's four bends
#: (13.91°, 40.71°, 44.35°, 44.93° after 45°, 69.84°, 73.26°, 73.89°): yield at 22.96°, h = 0.0856,
#: residuals within 0.34°. ``phosphor-bronze-perfectly-plastic`` is calibrated to 45° → 14° with h = 0.
#: The others are illustrative tempers, named for what they do: a soft strip (little springback) and a
#: spring temper (much).
MATERIALS = {
    "phosphor-bronze": Material("phosphor-bronze", 22.96, 0.0856),
    "phosphor-bronze-perfectly-plastic": Material("phosphor-bronze-perfectly-plastic", 24.06, 0.0),
    "soft-copper": Material("soft-copper", 8.0, 0.02),
    "spring-temper": Material("spring-temper", 35.0, 0.15),
}


@dataclasses.dataclass
class Strip:
    """One part's bend state: its unloaded curvature and the largest curvature it has been held at.

    Examples
    --------
    >>> s = Strip(MATERIALS["phosphor-bronze"])
    >>> round(s.bend(45.0), 2), round(s.bend(30.0), 2), round(s.bend(60.0), 2)   # less than before: no change
    (13.97, 13.97, 29.24)
    """

    material: Material
    unloaded_curvature: float = 0.0
    largest_curvature: float = 0.0

    @property
    def angle(self):
        """The strip's unloaded bend angle [deg]."""
        return float(self.material.angle(self.unloaded_curvature))

    def bend(self, held):
        """Hold the strip at ``held`` degrees, release it, and return its unloaded angle [deg].

        Below the largest curvature so far the reloading is elastic (the line from the unloaded
        curvature with the elastic slope), so nothing changes; beyond it the strip yields further.
        """
        k = float(self.material.curvature(_angle("held", held)))
        if k > self.largest_curvature:
            self.largest_curvature = k
            self.unloaded_curvature = max(k - float(self.material.moment(k)), self.unloaded_curvature)
        return self.angle
