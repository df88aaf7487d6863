"""Optimal ratio for speed-limited incremental moves (eqs 21-27, Figs 9-12).

Source: ``Pasch (1984)`` ch. 2, "Determining Optimal Lead For Velocity Limited Systems".
A constant-torque motor (``T``, ``J``), speed-limited to ``w_max``, drives ``M`` through ratio ``r``
over a distance ``d`` in a symmetric bang-coast-bang move: acceleration ``a = T/(J/r + M r)`` (eq 1) up
to the top speed ``v = r w_max``, coast, and the mirror-image stop.

Eq 21 is exact for that move whenever it reaches top speed (``d >= v²/a``): the two ramps take
``v/a`` each and cover ``v²/a``, the coast covers ``d - v²/a`` at ``v``, so
``t = 2v/a + (d - v²/a)/v = v/a + d/v = w_max (J + M r²)/T + d/(r w_max)``. Below that distance
the move is triangular, ``t = 2 sqrt(d/a)``; :func:`move_time` gives whichever applies.

- eq 22: ``dt/dr = 0`` gives ``r_opt = (T d / (2 M w_max²))^{1/3}``, valid only if the move at
  ``r_opt`` reaches top speed;
- eq 23: ``d_m = 2 w_max² J^{3/2} / (T sqrt(M))``, the distance of the accelerate-to-``w_max``-and-stop
  move at ``r = r'``; eq 24: ``d* = d/d_m``;
- eq 25: ``r_opt/r' = (d*)^{1/3}`` if ``d* >= 1``, else ``r_opt = r'`` (the move never reaches top
  speed, and at ``r'`` its triangular time ``2 sqrt(d/a_max)`` is a lower bound for every ratio). At
  ``r_opt`` the reach condition reads ``d* >= (d*)^{1/3}``, i.e. ``d* >= 1``: eqs 22 and 25 agree;
- eq 26: ``t* = t / (J w_max / T)``; in these units the move time at ``r*`` is
  ``t* = r*² + 1 + 2 d*/r*`` if ``d* >= r*(1 + r*²)/2`` (top speed reached) else
  ``t* = 2 sqrt(2 d* (r* + 1/r*))`` (derived here; Fig 11);
- eq 27: at ``r_opt``, ``t = J w_max/T + 3 (M d² / (4 T w_max))^{1/3}`` (``t* = 1 + 3 (d*)^{2/3}``),
  Fig 12's straight lines ``J w_max/T = t - 3 (M d²/4)^{1/3} (T w_max)^{-1/3}``.

Fig 12's ``d* < 1`` region: ``d* < 1`` is ``J w_max/T > (M d²/4)^{1/3} / (T w_max)^{1/3}``, the side of
the line of slope ``(M d²/4)^{1/3}`` through the origin towards the ordinate (large ``J``). The thesis
says "below" the line; with ``J w_max/T`` as the ordinate the algebra puts it above (see
``docs/sizing.md``).
"""

from dataclasses import dataclass

import numpy as np

from axislab.sizing import _arrays as c

__all__ = ["travel_time", "move_time", "reaches_top_speed", "velocity_limited_ratio", "full_speed_distance",
           "optimal_ratio_star_for_distance", "optimal_move_time", "time_scale", "dimensionless_move_time",
           "VelocityLimitedMove", "velocity_limited_move"]


def _args(T, J, M, d, w_max):
    return (c.positive("T", T), c.positive("J", J), c.positive("M", M), c.positive("d", d),
            c.positive("w_max", w_max))


def travel_time(T, J, M, r, d, w_max):
    """``t_t = w_max (J + M r²)/T + d/(r w_max)`` (eq 21): exact if the move reaches ``r w_max``.

    Examples
    --------
    >>> round(travel_time(14.7, 2.0e-4, 27.2, 3.2e-3, 0.5, 628.3), 4)
    0.2691
    """
    T, J, M, d, w = _args(T, J, M, d, w_max)
    r = c.positive("r", r)
    return c.out(w * (J + M * r * r) / T + d / (r * w))


def reaches_top_speed(T, J, M, r, d, w_max):
    """Whether the move of ``d`` reaches ``r w_max``: ``d >= (r w_max)²/a = w_max² r (J + M r²)/T``.

    Examples
    --------
    >>> reaches_top_speed(14.7, 2.0e-4, 27.2, 3.2e-3, 0.5, 628.3)
    True
    """
    T, J, M, d, w = _args(T, J, M, d, w_max)
    r = c.positive("r", r)
    out = d >= w * w * r * (J + M * r * r) / T
    return bool(out) if np.ndim(out) == 0 else out


def move_time(T, J, M, r, d, w_max):
    """The bang-coast-bang move time: eq 21 if top speed is reached, else ``2 sqrt(d/a)``.

    Parameters
    ----------
    T, J, M : float or array_like
        Torque [N·m], motor-side inertia [kg·m²], mass [kg].
    r : float or array_like
        Ratio [m/rad].
    d : float or array_like
        Move distance [m].
    w_max : float or array_like
        Motor speed limit [rad/s].

    Examples
    --------
    >>> round(move_time(14.7, 2.0e-4, 27.2, 3.2e-3, 0.5, 628.3), 4)
    0.2691
    >>> round(move_time(14.7, 2.0e-4, 27.2, 3.2e-3, 0.01, 628.3), 4)  # triangular
    0.0202
    """
    T, J, M, d, w = _args(T, J, M, d, w_max)
    r = c.positive("r", r)
    a = T / (J / r + M * r)
    v = r * w
    with np.errstate(invalid="ignore"):
        t = np.where(d >= v * v / a, v / a + d / v, 2 * np.sqrt(d / a))
    return c.out(t)


def velocity_limited_ratio(T, d, M, w_max):
    """``r_opt = (T d / (2 M w_max²))^{1/3}`` (eq 22), the ratio minimising eq 21.

    Valid only if the move at ``r_opt`` reaches top speed (``d* >= 1``); with the rotor inertia known,
    :func:`velocity_limited_move` decides.

    Examples
    --------
    >>> round(velocity_limited_ratio(14.7, 0.5, 27.2, 628.3) * 1e3, 4)  # mm/rad
    6.995
    """
    T, M, d, w = c.positive("T", T), c.positive("M", M), c.positive("d", d), c.positive("w_max", w_max)
    return c.out(np.cbrt(T * d / (2 * M * w * w)))


def full_speed_distance(T, J, M, w_max):
    """``d_m = 2 w_max² J^{3/2} / (T sqrt(M))`` (eq 23): accelerate to ``w_max`` at ``r'`` and stop.

    Examples
    --------
    >>> round(full_speed_distance(14.7, 2.0e-4, 27.2, 628.3), 4)
    0.0291
    """
    T, J, M, w = c.positive("T", T), c.positive("J", J), c.positive("M", M), c.positive("w_max", w_max)
    return c.out(2 * w * w * J ** 1.5 / (T * np.sqrt(M)))


def optimal_ratio_star_for_distance(d_star):
    """``r_opt / r' = (d*)^{1/3}`` if ``d* >= 1``, else 1 (eq 25, Fig 10).

    Examples
    --------
    >>> optimal_ratio_star_for_distance(8.0), optimal_ratio_star_for_distance(0.5)
    (2.0, 1.0)
    """
    x = c.positive("d_star", d_star)
    return c.out(np.where(x >= 1, np.cbrt(x), 1.0))


def time_scale(T, J, w_max):
    """``J w_max / T``: the time to reach ``w_max`` with no load; eq 26 divides times by it.

    Examples
    --------
    >>> round(time_scale(14.7, 2.0e-4, 628.3), 6)
    0.008548
    """
    return c.out(c.positive("J", J) * c.positive("w_max", w_max) / c.positive("T", T))


def optimal_move_time(T, J, M, d, w_max):
    """``t = J w_max/T + 3 (M d² / (4 T w_max))^{1/3}`` (eq 27): eq 21 at ``r_opt``, valid for ``d* >= 1``.

    Examples
    --------
    >>> round(optimal_move_time(14.7, 2.0e-4, 27.2, 0.5, 628.3), 4)
    0.1792
    """
    T, J, M, d, w = _args(T, J, M, d, w_max)
    return c.out(J * w / T + 3 * np.cbrt(M * d * d / (4 * T * w)))


def dimensionless_move_time(d_star, r_star):
    """``t*`` of a move of ``d*`` at ratio ``r*`` (eq 26; the curves of Fig 11, derived in the module).

    ``t* = r*² + 1 + 2 d*/r*`` if ``d* >= r*(1 + r*²)/2`` (top speed reached), else
    ``2 sqrt(2 d* (r* + 1/r*))``.

    Examples
    --------
    >>> dimensionless_move_time(1.0, 1.0), round(dimensionless_move_time(8.0, 2.0), 4)
    (4.0, 13.0)
    """
    d, x = c.positive("d_star", d_star), c.positive("r_star", r_star)
    t = np.where(d >= x * (1 + x * x) / 2, x * x + 1 + 2 * d / x, 2 * np.sqrt(2 * d * (x + 1 / x)))
    return c.out(t)


@dataclass(frozen=True)
class VelocityLimitedMove:
    """The fastest move of ``d`` for a speed-limited constant-torque motor (eqs 21-27).

    Attributes
    ----------
    r : float
        Optimal ratio [m/rad]: eq 22 if ``d* >= 1``, else ``r'`` (eq 25).
    r_prime : float
        ``sqrt(J/M)`` (eq 2).
    r_star : float
        ``r / r'`` (eq 25: ``(d*)^{1/3}`` or 1).
    d_m : float
        Eq 23 [m].
    d_star : float
        ``d / d_m`` (eq 24).
    travel_time : float
        Move time at ``r`` [s]: eq 27 if top speed is reached, else ``2 sqrt(d/a_max)``.
    t_star : float
        ``travel_time / (J w_max/T)`` (eq 26).
    reaches_top_speed : bool
        Whether the move at ``r`` reaches ``r w_max`` (``d* >= 1``).
    peak_speed : float
        Top load speed of the move [m/s].
    acceleration : float
        ``T / (J/r + M r)`` [m/s²].

    Examples
    --------
    >>> velocity_limited_move(1.0, 1e-5, 1.0, 10.0, 300.0).reaches_top_speed
    True
    """

    r: float
    r_prime: float
    r_star: float
    d_m: float
    d_star: float
    travel_time: float
    t_star: float
    reaches_top_speed: bool
    peak_speed: float
    acceleration: float


def velocity_limited_move(T, J, M, d, w_max):
    """The optimal ratio and move time for a distance ``d`` (eqs 21-27), scalars only.

    Parameters
    ----------
    T, J, M : float
        Torque [N·m], motor-side inertia [kg·m²], mass [kg].
    d : float
        Move distance [m].
    w_max : float
        Motor speed limit [rad/s].

    Returns
    -------
    VelocityLimitedMove

    Examples
    --------
    >>> m = velocity_limited_move(14.7, 2.0e-4, 27.2, 0.5, 628.3)
    >>> round(m.d_star, 3), round(m.r_star, 4), round(m.travel_time, 4), m.reaches_top_speed
    (17.166, 2.5796, 0.1792, True)
    >>> velocity_limited_move(14.7, 2.0e-4, 27.2, 0.01, 628.3).r_star  # d* < 1: r = r'
    1.0
    """
    T, J, M, d, w = (float(x) for x in _args(T, J, M, d, w_max))
    rp = np.sqrt(J / M)
    dm = full_speed_distance(T, J, M, w)
    ds = d / dm
    if ds >= 1:
        r = velocity_limited_ratio(T, d, M, w)
        t = optimal_move_time(T, J, M, d, w)
        v = r * w
    else:
        r = rp
        a = T / (2 * np.sqrt(J * M))
        t = 2 * np.sqrt(d / a)
        v = np.sqrt(a * d)
    a = T / (J / r + M * r)
    return VelocityLimitedMove(float(r), float(rp), float(r / rp), float(dm), float(ds), float(t),
                               float(t / time_scale(T, J, w)), bool(ds >= 1), float(v), float(a))
