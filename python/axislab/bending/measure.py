"""Measuring the unloaded angle by electrical continuity (Oei 1996, section 5.3).

With the grippers opened by a gap ``g`` the part and the grippers form a switch (Fig 5.2). Turning the
arm back through the part, continuity is lost at ``Θ − ε`` and regained at ``Θ + ε`` with
``ε = asin(g / (2 l))`` (eq 5.1), ``l`` the length of the part inside the grippers; their average is
``Θ`` (eq 5.2) whatever ``l`` is. What is left: the encoder's resolution on each reading, the scatter of
the switching point, and the misalignment of the arm's reference plane against the part's (Table 5.1:
the bender reads 0.95° low against a protractor, with 0.064° standard deviation).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from axislab.bending._checks import finite, non_negative, positive, whole
from axislab.exceptions import InputError


@dataclasses.dataclass(frozen=True)
class ContinuityReading:
    """One continuity measurement: the two switching angles, their average (eq 5.2) [deg] and how long
    it took [s]."""

    lost: float
    regained: float
    angle: float
    duration: float


@dataclasses.dataclass(frozen=True)
class ContinuityGauge:
    """The grippers as a switch.

    Parameters
    ----------
    gap : float
        Gripper opening ``g`` [m].
    segment_length : float
        Length ``l`` of the part inside the grippers [m] (unknown to the measurement, eq 5.1).
    bias : float
        Reference-plane misalignment [deg]: the bender reads this much low (Table 5.1: 0.95°).
    scatter : float
        Standard deviation of each switching angle [deg] (Table 5.1's 0.064° on the average).
    counts_per_revolution : int
        The encoder's resolution; each reading is quantised to it.
    scan_speed : float
        Arm speed while scanning [deg/s].
    margin : float
        How far beyond the switching angles the scan runs [deg].

    Examples
    --------
    >>> g = ContinuityGauge(bias=0.0, scatter=0.0)
    >>> m = g.measure(30.0, np.random.default_rng(0))
    >>> round(m.lost, 3) < 30 < round(m.regained, 3), round(m.angle, 2)
    (True, 30.0)
    """

    gap: float = 0.5e-3
    segment_length: float = 6e-3
    bias: float = 0.95
    scatter: float = 0.09
    counts_per_revolution: int = 8000
    scan_speed: float = 30.0
    margin: float = 1.0

    def __post_init__(self):
        for key, check in (("gap", positive), ("segment_length", positive), ("bias", finite),
                           ("scatter", non_negative), ("scan_speed", positive), ("margin", non_negative)):
            object.__setattr__(self, key, check(key, getattr(self, key)))
        if self.gap >= 2 * self.segment_length:
            raise InputError("gap", self.gap, f"less than twice the segment length ({2 * self.segment_length} m)")
        if self.scatter > 10 or abs(self.bias) > 10 or self.margin > 90:
            key = "scatter" if self.scatter > 10 else "bias" if abs(self.bias) > 10 else "margin"
            raise InputError(key, getattr(self, key), "at most 10 degrees (90 for margin): a gauge, not a guess")
        object.__setattr__(self, "counts_per_revolution",
                           whole("counts_per_revolution", self.counts_per_revolution, 1, 2**31 - 1))

    @property
    def gap_error(self):
        """``ε = asin(0.5 g / l)`` [deg] (eq 5.1)."""
        return math.degrees(math.asin(0.5 * self.gap / self.segment_length))

    def _read(self, angle):
        count = 360.0 / self.counts_per_revolution
        return round(angle / count) * count

    def measure(self, unloaded, rng, *, start=None):
        """Measure a part whose unloaded angle is ``unloaded`` [deg], the arm starting at ``start``.

        The scan runs from ``start`` (the angle the part was held at) back past both switching angles
        and ``margin`` beyond, then returns to the part to grip it again; its duration is that path's
        length over ``scan_speed``. Returns a :class:`ContinuityReading`.
        """
        unloaded = finite("unloaded", unloaded)
        if not isinstance(rng, np.random.Generator):
            raise InputError("rng", rng, "a numpy.random.Generator (numpy.random.default_rng(seed))")
        if start is not None:
            start = finite("start", start)
        eps = self.gap_error
        noise = rng.standard_normal(2) * self.scatter if self.scatter else np.zeros(2)
        true_lost, true_regained = unloaded - eps, unloaded + eps
        lost = self._read(true_lost + noise[0]) - self.bias
        regained = self._read(true_regained + noise[1]) - self.bias
        start = unloaded + eps if start is None else max(start, unloaded + eps)
        lowest = true_lost - self.margin
        length = (start - lowest) + (unloaded - lowest)
        return ContinuityReading(lost, regained, 0.5 * (lost + regained), length / self.scan_speed)
