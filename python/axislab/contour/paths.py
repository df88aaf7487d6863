"""Reference paths for the master: the samples it sends every master period Δt.

Seethaler (1993): the corner of ``sample.m`` (one axis at constant speed, the other reversing),
circles (eq 4.4 and Tables 4.5-4.6), linear moves (sections 4.2.3-4.2.4) and explicit sample lists.
Positions are in BLU, feeds in BLU/s.
"""

import math
from dataclasses import dataclass

import numpy as np

from axislab import _validate as v
from axislab.exceptions import InputError


#: The most master samples a path may have: 10 million, 44 hours at the thesis's 16 ms. A feed, a
#: frequency or a leg count that would need more is refused before anything is allocated.
MAX_MASTER_SAMPLES = 10_000_000


def _periods(key, value, n):
    """``n`` (a number of master periods, not yet rounded) if it is within :data:`MAX_MASTER_SAMPLES`."""
    if not math.isfinite(n) or n > MAX_MASTER_SAMPLES:
        raise InputError(key, value, f"a path of at most {MAX_MASTER_SAMPLES:,} master samples (this one needs "
                         f"{n:.3g})")
    return n


def _point(key, p):
    try:
        arr = np.asarray(p, dtype=float)
    except (TypeError, ValueError):
        raise InputError(key, p, "a list of numbers, one per axis") from None
    if arr.ndim != 1 or arr.size == 0 or not np.all(np.isfinite(arr)):
        raise InputError(key, p, "a list of finite numbers, one per axis")
    return arr


@dataclass(frozen=True)
class ExplicitPath:
    """Master samples given one row per master period and one column per axis.

    Examples
    --------
    >>> ExplicitPath([[0, 0], [10, 5]]).master_samples(0.016).shape
    (2, 2)
    """

    samples: object
    name: str = "explicit"

    def __post_init__(self):
        arr = np.asarray(self.samples, dtype=float)
        if arr.ndim == 1:
            arr = arr[:, None]
        if arr.ndim != 2 or arr.shape[0] < 1 or not np.all(np.isfinite(arr)):
            raise InputError("path.samples", self.samples, "rows of finite numbers, one column per axis")
        object.__setattr__(self, "samples", arr)

    @property
    def n_axes(self):
        """Number of axes the path moves."""
        return self.samples.shape[1]

    def master_samples(self, master_period):
        """The samples as a ``(q, n_axes)`` array."""
        return self.samples.copy()

    def nominal_speed(self, master_period):
        """Mean programmed path speed [BLU/s]: path length over programmed time."""
        s = self.samples
        if len(s) < 2:
            return 0.0
        return float(np.sum(np.linalg.norm(np.diff(s, axis=0), axis=1)) / ((len(s) - 1) * master_period))


@dataclass(frozen=True)
class LinePath:
    """A straight move from ``start`` to ``end`` at a feed [BLU/s], in equal master increments.

    The number of periods is the smallest that keeps the speed at or below ``feed``.

    Examples
    --------
    >>> s = LinePath([0, 0], [4000, 4000], 4333.0 * math.sqrt(2)).master_samples(0.016)
    >>> len(s), s[-1].tolist()
    (59, [4000.0, 4000.0])
    """

    start: object
    end: object
    feed: float
    name: str = "line"

    def __post_init__(self):
        a, b = _point("path.start", self.start), _point("path.end", self.end)
        if a.shape != b.shape:
            raise InputError("path.end", self.end, f"{a.size} coordinates, as path.start")
        object.__setattr__(self, "start", a)
        object.__setattr__(self, "end", b)
        object.__setattr__(self, "feed", v.positive("path.feed", self.feed))

    @property
    def n_axes(self):
        """Number of axes the path moves."""
        return self.start.size

    def master_samples(self, master_period):
        """Samples from start to end, ``(q, n_axes)``."""
        length = float(np.linalg.norm(self.end - self.start))
        n = max(1, math.ceil(_periods("path.feed", self.feed, length / (self.feed * master_period)) - 1e-9))
        return self.start + np.linspace(0.0, 1.0, n + 1)[:, None] * (self.end - self.start)

    def nominal_speed(self, master_period):
        """Programmed speed after rounding to whole periods [BLU/s]."""
        return ExplicitPath(self.master_samples(master_period)).nominal_speed(master_period)

    def axis_velocity(self, master_period):
        """Programmed velocity of each axis [BLU/s]."""
        s = self.master_samples(master_period)
        return (s[-1] - s[0]) / ((len(s) - 1) * master_period)


@dataclass(frozen=True)
class CirclePath:
    """Circle of ``radius`` about ``center`` in the first two axes: ``x = r sin(2πft)``, ``y = r cos(2πft)``
    (eq 4.4), from the top of the circle, ``turns`` times round.

    With ``ramp`` > 0 [s] the frequency rises linearly from zero over that time (and falls the same way
    at the end) instead of starting at full feed, as a machine enters a circle it repeats; the thesis
    records its circles from the third of ten.

    Examples
    --------
    >>> s = CirclePath([0, 0], 5000, 3.0).master_samples(0.016)
    >>> s.shape, round(float(np.hypot(*s[7])), 6)
    ((22, 2), 5000.0)
    """

    center: object
    radius: float
    frequency: float
    turns: float = 1.0
    name: str = "circle"
    ramp: float = 0.0

    def __post_init__(self):
        c = _point("path.center", self.center)
        if c.size < 2:
            raise InputError("path.center", self.center, "at least two coordinates")
        object.__setattr__(self, "center", c)
        object.__setattr__(self, "radius", v.positive("path.radius", self.radius))
        object.__setattr__(self, "frequency", v.positive("path.frequency", self.frequency))
        object.__setattr__(self, "turns", v.positive("path.turns", self.turns))
        object.__setattr__(self, "ramp", v.non_negative("path.ramp", self.ramp))

    @property
    def n_axes(self):
        """Number of axes the path moves."""
        return self.center.size

    def master_samples(self, master_period):
        """Samples every Δt round the circle, ``(q, n_axes)``."""
        # Time at full frequency so that the ramps (each covering half its time's worth of turns) and the
        # steady part add up to `turns`.
        steady = self.turns / self.frequency - self.ramp
        if steady < 0:
            raise InputError("path.ramp", self.ramp, f"at most turns/frequency = {self.turns / self.frequency} s")
        total = steady + 2 * self.ramp
        n = max(1, math.ceil(_periods("path.frequency", self.frequency, total / master_period) - 1e-9))
        t = np.minimum(np.arange(n + 1) * master_period, total)
        w = 2 * math.pi * self.frequency
        if self.ramp > 0:
            tr = self.ramp
            u = t - (total - tr)
            phase = np.where(t < tr, w * t**2 / (2 * tr), w * (t - tr / 2))
            phase = np.where(u > 0, w * (total - 1.5 * tr) + w * u - w * u**2 / (2 * tr), phase)
        else:
            phase = w * t
        s = np.tile(self.center, (n + 1, 1))
        s[:, 0] += self.radius * np.sin(phase)
        s[:, 1] += self.radius * np.cos(phase)
        return s

    def nominal_speed(self, master_period):
        """Feed ``2π f r`` [BLU/s]."""
        return 2 * math.pi * self.frequency * self.radius


@dataclass(frozen=True)
class CornerPath:
    """The thesis's corner (``sample.m``): axis 0 moves ``increment`` BLU every period while axis 1 moves
    ``+increment`` for ``legs[0]`` periods, ``-increment`` for ``legs[1]``, ``+increment`` for ``legs[2]``, ...

    ``sample.m``'s 500 RPM corner is ``increment = 533``, ``legs = [4, 6, 4]``, ``start = [1066, 1066]``;
    its 1000 RPM corner is ``1067``, ``[5, 13, 7]``, ``[8536, 8536]``.

    Examples
    --------
    >>> s = CornerPath(533, [4, 6, 4], [1066, 1066]).master_samples(0.016)
    >>> (s[:, 1] / 533).astype(int).tolist()
    [2, 3, 4, 5, 6, 5, 4, 3, 2, 1, 0, 1, 2, 3, 4]
    """

    increment: float
    legs: tuple
    start: object = (0.0, 0.0)
    name: str = "corner"

    def __post_init__(self):
        object.__setattr__(self, "increment", v.positive("path.increment", self.increment))
        legs = self.legs
        if not isinstance(legs, (list, tuple)) or not legs or any(
            isinstance(n, bool) or not isinstance(n, int) or n < 1 for n in legs
        ):
            raise InputError("path.legs", legs, "a list of whole numbers of master periods, each >= 1")
        _periods("path.legs", legs, sum(legs))
        object.__setattr__(self, "legs", tuple(legs))
        s = _point("path.start", self.start)
        if s.size != 2:
            raise InputError("path.start", self.start, "two coordinates")
        object.__setattr__(self, "start", s)

    n_axes = 2

    def master_samples(self, master_period):
        """Samples of the zig-zag, ``(q, 2)``."""
        steps = [(1.0, 1.0 if k % 2 == 0 else -1.0) for k, n in enumerate(self.legs) for _ in range(n)]
        inc = np.vstack([[0.0, 0.0], np.array(steps) * self.increment])
        return self.start + np.cumsum(inc, axis=0)

    def nominal_speed(self, master_period):
        """Programmed path speed ``√2 · increment/Δt`` [BLU/s]."""
        return math.sqrt(2.0) * self.increment / master_period


@dataclass(frozen=True)
class ScaledPath:
    """A path given in mm, on a machine whose axes differ in BLU per mm: the samples of ``path`` [mm]
    times each axis's factor [BLU/mm].

    A circle or a corner in mm is a circle or a corner on the part; in BLU it is an ellipse or a skewed
    zig-zag when the axes' encoders or screws differ, which the BLU paths cannot express.

    Examples
    --------
    >>> p = ScaledPath(CirclePath([0, 0], 10.0, 1.0), (1000.0, 800.0), name="circle")
    >>> s = p.master_samples(0.016)
    >>> float(s[0, 1]), float(np.hypot(s[:, 0] / 1000, s[:, 1] / 800).round(9).max())   # 10 mm on both axes
    (8000.0, 10.0)
    """

    path: object
    blu_per_mm: tuple
    name: str = "path"

    def __post_init__(self):
        k = tuple(v.positive("path.blu_per_mm", x) for x in self.blu_per_mm)
        if len(k) != self.path.n_axes:
            raise InputError("path.blu_per_mm", self.blu_per_mm, f"{self.path.n_axes} factors, one per axis")
        object.__setattr__(self, "blu_per_mm", k)

    @property
    def n_axes(self):
        """Number of axes the path moves."""
        return self.path.n_axes

    def master_samples(self, master_period):
        """The samples of the path in mm, converted to BLU axis by axis, ``(q, n_axes)``."""
        return np.asarray(self.path.master_samples(master_period), float) * np.asarray(self.blu_per_mm)

    def nominal_speed(self, master_period):
        """Mean programmed path speed [BLU/s] of the scaled samples."""
        return ExplicitPath(self.master_samples(master_period)).nominal_speed(master_period)
