"""The backlit casing: an opaque plate with rectangular holes, and the exact overlap of a spot with them.

Oei (1996), ``Oei (1996)`` ch. 7: the product casing is moulded plastic with regularly
spaced rectangular openings; backlit, "the light which passes comes only through the holes". Fig 7.5's
dimensions, as far as the text gives them: holes 0.036" × 0.106", gaps 0.015" between adjacent holes along
x and 0.050" along z. The number of holes and their arrangement are not given; :meth:`Casing.thesis`
assumes two rows of three (see ``docs/locate.md``).

Coordinates are on the plate: ``x`` horizontal, ``z`` vertical (up), in metres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from axislab import _validate as v
from axislab.exceptions import InputError
from axislab.units import INCH

__all__ = ["INCH", "Hole", "Casing", "disc_rectangle_overlap", "gaussian_rectangle_overlap"]

#: Most holes a casing may have (every pair is checked for overlap, and every scan sums over them).
MAX_HOLES = 1000
#: Lengths (hole sizes, centres) are taken within this magnitude [m].
MAX_LENGTH = 10.0


def check_casing(casing):
    """``casing`` if it is a :class:`Casing`, else InputError naming ``casing``."""
    if not isinstance(casing, Casing):
        raise InputError("casing", casing, "an axislab.locate Casing (e.g. Casing.thesis())")
    return casing


def _length(key, value, check):
    x = check(key, value)
    if abs(x) > MAX_LENGTH:
        raise InputError(key, x, f"a length within ±{MAX_LENGTH:g} m")
    return x


@dataclass(frozen=True)
class Hole:
    """A rectangular opening of the casing, its sides parallel to x and z.

    Attributes
    ----------
    centre : tuple of float
        ``(x, z)`` of its centre [m].
    size : tuple of float
        ``(width, height)``: its extent along x and along z [m].

    Examples
    --------
    >>> h = Hole((0.0, 0.0), (0.036 * INCH, 0.106 * INCH))
    >>> round(h.extent("x")[1] / INCH, 4), round(h.extent("z")[0] / INCH, 4)
    (0.018, -0.053)
    """

    centre: tuple
    size: tuple

    def __post_init__(self):
        c, s = _pair(self.centre), _pair(self.size)
        if c is None:
            raise InputError("centre", self.centre, "two coordinates (x, z)")
        if s is None:
            raise InputError("size", self.size, "two lengths (width along x, height along z)")
        object.__setattr__(self, "centre", (_length("centre[0]", c[0], v.finite), _length("centre[1]", c[1], v.finite)))
        object.__setattr__(self, "size", (_length("size[0]", s[0], v.positive), _length("size[1]", s[1], v.positive)))

    def extent(self, axis):
        """``(low, high)`` of the hole along ``axis`` (``"x"`` or ``"z"``)."""
        i = _axis_index(axis)
        return self.centre[i] - self.size[i] / 2, self.centre[i] + self.size[i] / 2


def _pair(value):
    """``value`` as a 2-tuple, or None."""
    if isinstance(value, (str, bytes)):
        return None
    try:
        t = tuple(value)
    except TypeError:
        return None
    return t if len(t) == 2 else None


def _axis_index(axis):
    if axis not in ("x", "z"):
        raise InputError("axis", axis, '"x" or "z"')
    return 0 if axis == "x" else 1


@dataclass(frozen=True)
class Casing:
    """An opaque plate with non-overlapping rectangular holes, backlit uniformly.

    Attributes
    ----------
    holes : tuple of Hole
        In the order they are numbered in the results (hole 0 first).

    Examples
    --------
    >>> c = Casing.thesis()
    >>> len(c.holes), [round(h.centre[0] / INCH, 3) for h in c.holes[:3]]
    (6, [0.0, 0.051, 0.102])
    >>> Casing([Hole((0, 0), (1e-3, 1e-3)), Hole((0.5e-3, 0), (1e-3, 1e-3))])
    Traceback (most recent call last):
    ...
    axislab.exceptions.InputError: holes[1] = ...: expected a hole that does not overlap holes[0]
    """

    holes: tuple

    def __post_init__(self):
        try:
            holes = tuple(self.holes)
        except TypeError:
            raise InputError("holes", self.holes, "a list of Hole") from None
        if not holes:
            raise InputError("holes", list(holes), "at least one hole")
        if len(holes) > MAX_HOLES:
            raise InputError("holes", f"{len(holes)} holes", f"at most {MAX_HOLES} holes")
        for i, h in enumerate(holes):
            if not isinstance(h, Hole):
                raise InputError(f"holes[{i}]", h, "a Hole")
        # The collected light is the sum of the spot's overlap with each hole: exact only if no two
        # holes share area. Touching sides are allowed (a zero-width web).
        for i, a in enumerate(holes):
            for j in range(i):
                b = holes[j]
                if all(_overlap_1d(a.extent(ax), b.extent(ax)) > 1e-12 for ax in ("x", "z")):
                    raise InputError(f"holes[{i}]", a, f"a hole that does not overlap holes[{j}]")
        object.__setattr__(self, "holes", holes)

    @classmethod
    def grid(cls, rows, columns, width, height, gap_x, gap_z, origin=(0.0, 0.0)):
        """``rows`` × ``columns`` equal holes; hole 0 is the upper left one, centred at ``origin``.

        Holes are numbered row by row, left to right; rows go down (towards -z).

        Examples
        --------
        >>> c = Casing.grid(2, 2, 1e-3, 2e-3, 0.5e-3, 1e-3)
        >>> [tuple(round(x * 1e3, 3) for x in h.centre) for h in c.holes]
        [(0.0, 0.0), (1.5, 0.0), (0.0, -3.0), (1.5, -3.0)]
        """
        rows, columns = v.whole("rows", rows, 1, MAX_HOLES), v.whole("columns", columns, 1, MAX_HOLES)
        if rows * columns > MAX_HOLES:
            raise InputError("rows × columns", rows * columns, f"at most {MAX_HOLES} holes")
        width, height = _length("width", width, v.positive), _length("height", height, v.positive)
        gap_x, gap_z = _length("gap_x", gap_x, v.non_negative), _length("gap_z", gap_z, v.non_negative)
        o = _pair(origin)
        if o is None:
            raise InputError("origin", origin, "two coordinates (x, z)")
        x0, z0 = _length("origin[0]", o[0], v.finite), _length("origin[1]", o[1], v.finite)
        return cls(tuple(Hole((x0 + c * (width + gap_x), z0 - r * (height + gap_z)), (width, height))
                         for r in range(rows) for c in range(columns)))

    @classmethod
    def thesis(cls):
        """Fig 7.5 as the text gives it: 0.036" × 0.106" holes, gaps 0.015" (x) and 0.050" (z).

        Two rows of three holes is an assumption (the text does not say how many); hole 0, the "upper
        left hole" of section 7.2, is centred at the origin.

        Examples
        --------
        >>> h = Casing.thesis().holes[3]
        >>> round(h.centre[1] / INCH, 3), round(h.size[1] / INCH, 3)
        (-0.156, 0.106)
        """
        return cls.grid(2, 3, 0.036 * INCH, 0.106 * INCH, 0.015 * INCH, 0.050 * INCH)

    def on_line(self, axis, at):
        """Indices of the holes a line along ``axis`` at the other coordinate ``at`` passes through,
        sorted along the axis.

        Examples
        --------
        >>> c = Casing.thesis()
        >>> c.on_line("x", 0.0), c.on_line("z", 0.0), c.on_line("x", 0.08 * INCH)
        ([0, 1, 2], [3, 0], [])
        """
        other = "z" if _axis_index(axis) == 0 else "x"
        at = v.finite("at", at)
        idx = [i for i, h in enumerate(self.holes) if h.extent(other)[0] < at < h.extent(other)[1]]
        return sorted(idx, key=lambda i: self.holes[i].centre[_axis_index(axis)])

    def fraction(self, x, z, radius, profile="disc"):
        """Fraction of a spot's light that comes through the holes, the spot centred at ``(x, z)``.

        ``profile`` is ``"disc"`` (uniform over a disc of ``radius``) or ``"gaussian"`` (an isotropic
        Gaussian with ``sigma = radius / 2``, the disc's own RMS radius). Arrays broadcast.

        Examples
        --------
        >>> c = Casing([Hole((0.0, 0.0), (1.0, 1.0))])
        >>> float(c.fraction(0.5, 0.0, 0.1))             # centred on an edge: half the disc
        0.5
        >>> float(c.fraction(0.0, 0.0, 0.1, "gaussian"))  # well inside: all of it
        1.0
        """
        try:
            x, z = np.asarray(x, float), np.asarray(z, float)
        except (TypeError, ValueError, OverflowError):
            raise InputError("x", (x, z), "positions [m] (numbers)") from None
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(z))):
            raise InputError("x", "non-finite", "finite positions [m]")
        radius = v.positive("radius", radius)
        if not 1e-9 <= radius <= MAX_LENGTH:
            raise InputError("radius", radius, f"a spot radius in [1e-9, {MAX_LENGTH:g}] m")
        total = np.zeros(np.broadcast(x, z).shape)
        for h in self.holes:
            (x0, x1), (z0, z1) = h.extent("x"), h.extent("z")
            if profile == "disc":
                total = total + disc_rectangle_overlap(x, z, radius, x0, x1, z0, z1) / (math.pi * radius ** 2)
            elif profile == "gaussian":
                total = total + gaussian_rectangle_overlap(x, z, radius / 2, x0, x1, z0, z1)
            else:
                raise InputError("profile", profile, '"disc" or "gaussian"')
        # Non-overlapping holes cannot pass more than the whole spot; clip the last ulp of rounding.
        return np.clip(total, 0.0, 1.0)


def _overlap_1d(a, b):
    return min(a[1], b[1]) - max(a[0], b[0])


def _half_chord_integral(u, r):
    """S(u) = ∫_{-r}^{u} sqrt(r² - t²) dt for -r <= u <= r."""
    return 0.5 * (u * np.sqrt(np.maximum(r * r - u * u, 0.0)) + r * r * np.arcsin(np.clip(u / r, -1, 1))) \
        + math.pi * r * r / 4


def _quadrant(X, Z, r):
    """Area of the disc of radius ``r`` at the origin with x <= X and z <= Z (closed form)."""
    X = np.clip(X, -r, r)
    Zc = np.clip(Z, -r, r)
    c = np.sqrt(np.maximum(r * r - Zc * Zc, 0.0))  # half-width of the disc at height Z
    m = np.clip(X, -c, c)
    # Over the strip |x| < c the line z = Z cuts the chord, leaving Z + s(x) of it below Z; outside the
    # strip the whole chord 2 s(x) lies below Z if Z > 0, and none of it if Z < 0.
    strip = _half_chord_integral(m, r) - _half_chord_integral(-c, r)
    cut = strip + Zc * (m + c)
    whole_outside = 2 * _half_chord_integral(X, r) - strip + Zc * (m + c)
    return np.where(Zc >= 0, whole_outside, cut)


def disc_rectangle_overlap(cx, cz, radius, x0, x1, z0, z1):
    """Area of a disc of ``radius`` centred at ``(cx, cz)`` inside the rectangle [x0, x1] × [z0, z1].

    Exact: inclusion-exclusion over four quadrant areas, each a sum of circular-segment integrals
    ``S(u) = (u sqrt(r² - u²) + r² asin(u/r)) / 2``. Arrays broadcast.

    Examples
    --------
    >>> r = 1.0
    >>> round(float(disc_rectangle_overlap(0, 0, r, -2, 2, -2, 2)) / math.pi, 12)   # inside
    1.0
    >>> d = 0.5  # a straight edge d from the centre cuts off a circular segment
    >>> seg = r * r * math.acos(d / r) - d * math.sqrt(r * r - d * d)
    >>> round(float(disc_rectangle_overlap(0, 0, r, d, 5, -5, 5)) - seg, 12)
    0.0
    """
    r = v.positive("radius", radius) if np.ndim(radius) == 0 else np.asarray(radius, float)
    X0, X1 = np.asarray(x0, float) - cx, np.asarray(x1, float) - cx
    Z0, Z1 = np.asarray(z0, float) - cz, np.asarray(z1, float) - cz
    area = _quadrant(X1, Z1, r) - _quadrant(X0, Z1, r) - _quadrant(X1, Z0, r) + _quadrant(X0, Z0, r)
    return np.maximum(area, 0.0)


def gaussian_rectangle_overlap(cx, cz, sigma, x0, x1, z0, z1):
    """Weight of an isotropic 2-D Gaussian (``sigma``, centred at ``(cx, cz)``) inside a rectangle.

    The Gaussian separates in x and z, so the weight is a product of two error-function differences.

    Examples
    --------
    >>> round(float(gaussian_rectangle_overlap(0, 0, 1.0, 0, 50, -50, 50)), 12)   # half-plane
    0.5
    """
    from scipy.special import erf

    s = v.positive("sigma", sigma) * math.sqrt(2)
    wx = 0.5 * (erf((np.asarray(x1, float) - cx) / s) - erf((np.asarray(x0, float) - cx) / s))
    wz = 0.5 * (erf((np.asarray(z1, float) - cz) / s) - erf((np.asarray(z0, float) - cz) / s))
    return wx * wz
