"""The part's springback law learned from its own bends: what the ``learning`` algorithm assumes and fits.

In tan-half-angle units (eq 5.10, ``K = tan(Θ/2)``, proportional to curvature), a strip held at ``K``
and released unloads to (Fig 5.1: elastic to yield, the rectangular section's approach to the fully
plastic ``3/2 M_y``, linear hardening ``h``; unloading parallel to OA)::

    K_u = q K_y g(K/K_y),   g(x) = x − 3/2 + 1/(2x²) for x > 1, 0 below,   q = 1 − h in (0, 1]

two unknowns per part: the yield curvature ``K_y`` and ``q``. Everything a part's bends tell about it
is a set of points ``(K_held, u ± δ)``, ``u`` the measured unloaded angle corrected by the gauge's
calibrated offset (Table 5.1's 0.95°) and ``δ`` the gauge's noise band. :func:`next_command` picks the
next command as the smallest, over the laws consistent with those points, of the commands that bring
the law to the aim: so no consistent law (the part's included) is bent past it.

- Through one point, the law that springs back least beyond it is the ``h = 0`` law through the
  point's upper bound (``K_u`` falls as ``K_y`` grows at fixed ``K``, and ``h = 0`` allows the largest
  ``K_y``): the worst case, used for the second bend.
- Through two points with real springback the law is fixed (the ratio ``K_u2/K_u1`` gives ``K_y``, then
  ``q``): a secant through the last two points within the law, taken at the four corners of their
  noise bands; the smallest command wins.
"""

from __future__ import annotations

import math

from scipy.optimize import brentq

#: The law's ``K_y`` is searched in ``(YIELD_FLOOR · K, K)`` of the held curvature ``K``.
YIELD_FLOOR = 1e-9

#: The secant may step at most this many times as far past the last bend as the least-springback law
#: through the last reading asks. With the gauge's true band its step is at most 1.08 times that (280
#: phosphor-bronze parts, 10-90°); with a band set narrower than the gauge's scatter a reading of a
#: still-straight strip looks plastic, and the secant through it asked for 142° at a 10° target.
TRUST = 1.5


def tan_half(angle):
    """``tan(Θ/2)`` of an angle [deg] (eq 5.10 without its scale ``r⁻¹``)."""
    return math.tan(math.radians(angle) / 2)


def angle_of(k):
    """The angle [deg] whose ``tan(Θ/2)`` is ``k``."""
    return math.degrees(2 * math.atan(k))


def g(x):
    """``g(x) = x − 3/2 + 1/(2x²)`` beyond yield (``x > 1``), 0 below: the unloaded curvature over
    ``K_y`` of an ``h = 0`` strip held at ``x`` times its yield curvature (Fig 5.1, ``k − m(k)``).

    Examples
    --------
    >>> g(0.5), round(g(2.0), 6)
    (0.0, 0.625)
    """
    # (x − 1)²(2x + 1)/(2x²) is x − 3/2 + 1/(2x²) without its cancellation just past yield.
    return (x - 1) ** 2 * (2 * x + 1) / (2 * x * x) if x > 1 else 0.0


def g_inverse(y):
    """The ``x >= 1`` with ``g(x) = y`` (``y >= 0``; ``g`` rises from 0 at ``x = 1``)."""
    if y <= 0:
        return 1.0
    return brentq(lambda x: g(x) - y, 1.0, y + 2.0, xtol=1e-14)


def command(k_yield, q, k_aim):
    """The held curvature at which the law ``(k_yield, q)`` unloads to ``k_aim``."""
    return k_yield * g_inverse(k_aim / (q * k_yield))


def yield_without_hardening(k, k_unloaded):
    """``K_y`` of the ``h = 0`` law through ``(k, k_unloaded)`` (``K_y g(K/K_y)`` falls from ``K`` to 0
    as ``K_y`` rises from 0 to ``K``, so there is one)."""
    # At most just below k: a law yielding at YIELD_FLOOR·k unloads to k(1 − 1.5·YIELD_FLOOR).
    k_unloaded = min(max(k_unloaded, 0.0), k * (1 - 1e-6))
    if k_unloaded <= 0:
        return k
    return brentq(lambda ky: ky * g(k / ky) - k_unloaded, YIELD_FLOOR * k, k, xtol=1e-15 * k)


def through_two(k1, u1, k2, u2):
    """``(K_y, q)`` of the law through ``(k1, u1)`` and ``(k2, u2)`` (``k1 < k2``, ``0 < u1 < u2``), or
    ``None`` when none of the family passes through both with ``q`` in (0, 1]."""
    if not (0 < k1 < k2 and 0 < u1 < u2):
        return None
    ratio = u2 / u1

    def miss(ky):
        return g(k2 / ky) / g(k1 / ky) - ratio

    lo, hi = YIELD_FLOOR * k1, k1 * (1 - 1e-9)
    # The ratio runs from k2/k1 (K_y → 0, a straight line through the origin) to infinity (K_y → k1).
    if miss(lo) >= 0 or miss(hi) <= 0:
        return None
    ky = brentq(miss, lo, hi, xtol=1e-15 * k1)
    q = u1 / (ky * g(k1 / ky))
    return (ky, q) if 0 < q <= 1 else None


def next_command(points, aim, noise):
    """The next command [deg]: the smallest that brings any law consistent with ``points`` to ``aim``.

    Parameters
    ----------
    points : sequence of (float, float)
        The bends so far, each ``(held angle, unloaded angle)`` [deg], the unloaded angle as measured
        plus the gauge's offset; held angles increasing.
    aim : float
        The unloaded angle [deg] no consistent law may pass.
    noise : float
        The gauge's band [deg]: each unloaded angle is within ``± noise`` of the truth.

    Returns
    -------
    float
        [deg]; it may be no larger than the last held angle when nothing more can be bent safely. A
        secant's step past the last bend is capped at :data:`TRUST` times the least-springback law's.

    Examples
    --------
    A straight strip after a 45° bend: the worst case yields right there, without hardening.

    >>> round(next_command([(45.0, 0.0)], 45.0, 0.2), 2)
    88.27
    """
    k_aim = tan_half(aim)
    k2, u2 = tan_half(points[-1][0]), points[-1][1]
    if k2 <= 0:       # not bent at all: nothing learned, and no strip passes the aim when held there
        return aim
    worst = command(yield_without_hardening(k2, tan_half(max(u2 + noise, 0.0))), 1.0, k_aim)
    plastic = [(tan_half(c), u) for c, u in points if u - noise > 0]
    if len(plastic) < 2 or plastic[-1][0] != k2:
        return angle_of(worst)
    k1, u1 = plastic[-2]
    if not k1 < k2:
        return angle_of(worst)
    found = []
    for d1 in (-noise, noise):
        for d2 in (-noise, noise):
            fit = through_two(k1, tan_half(u1 + d1), k2, tan_half(u2 + d2))
            if fit is None:   # no law through both: take the worst one through the last point
                fit = (yield_without_hardening(k2, tan_half(u2 + d2)), 1.0)
            found.append(command(*fit, k_aim))
    last, least = points[-1][0], angle_of(worst)
    secant = angle_of(min(found))
    return min(secant, last + TRUST * (least - last)) if least > last else secant
