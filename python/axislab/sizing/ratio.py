"""Transmission ratio for maximum acceleration of an inertial load (eqs 1-9, Figs 2, 4 and 5).

Source: K. A. Pasch, *On Drive Systems for High Performance Machines...*, MIT M.S. thesis, 1984
(``Pasch (1984)``), ch. 2, "Max Acceleration for a Given Amplitude of Actuator Effort" to
"Effects Of Changes In Driven Mass".

A torque source (torque ``T`` [N·m], rotor inertia ``J`` [kg·m²]) drives a mass ``M`` [kg] (or a
rotary inertia) through a transmission of ratio ``r`` = output velocity / input angular velocity
[m/rad; for a ball screw ``lead / 2π``, for a belt or a pinion the pitch radius]. Then

- eq 1: ``T = (J/r + M r) a``, so ``a = T / (J/r + M r)`` (:func:`peak_acceleration`);
- eq 2: ``r' = sqrt(J/M)`` maximises ``a`` ("impedance matched": ``J/r' = M r'``);
- eqs 3-5: ``r* = r/r'``, ``a* = a/a_max`` with ``a_max = T / (2 sqrt(J M))``; substituting,
  ``a* = 2 / (r* + 1/r*)`` (Fig 2), flat near ``r* = 1`` and symmetric in ``log r*``;
- eq 6: ``T / sqrt(J_m) = 2 a_max sqrt(M)``, the figure of merit of Fig 3;
- eq 7: ``V_max sqrt(M) = w_max sqrt(J)`` at ``r = r'``;
- eqs 8-9: a transmission inertia ``J_s`` adds to ``J_m``: ``r* = r sqrt(M) / sqrt(J_m + J_s)`` and
  ``2 a_max sqrt(M J_m) / T = 1 / sqrt(1 + J_s/J_m)`` (Fig 4);
- Fig 5: ``M = M_c + M_p``; with ``r*`` taken against the unloaded optimum ``sqrt(J/M_c)`` and ``a``
  against the unloaded ``a_max``, ``a/a_max,c = 2 / (1/r* + (1 + M_p/M_c) r*)``, whose peak is at
  ``r* = 1/sqrt(1 + M_p/M_c)`` with height ``1/sqrt(1 + M_p/M_c)`` (derived here; the thesis plots it).
"""

import numpy as np

from axislab.sizing import _arrays as c

__all__ = ["optimal_ratio", "peak_acceleration", "max_acceleration", "dimensionless_ratio",
           "dimensionless_acceleration", "ratio_band", "figure_of_merit", "optimal_top_speed",
           "transmission_inertia_factor", "payload_acceleration", "payload_peak"]


def optimal_ratio(J, M):
    """The ratio ``r' = sqrt(J/M)`` that maximises acceleration for a given torque (eq 2).

    Parameters
    ----------
    J : float or array_like
        Rotary inertia at the motor (rotor plus transmission) [kg·m²].
    M : float or array_like
        Moving mass [kg] (or load inertia [kg·m²] for a rotary output, then ``r`` is dimensionless).

    Returns
    -------
    float or ndarray
        ``r'`` [m/rad].

    Examples
    --------
    >>> round(optimal_ratio(2.0e-4, 27.2) * 2 * 3.141592653589793 * 1000, 2)  # as a lead in mm
    17.04
    """
    return c.out(np.sqrt(c.positive("J", J) / c.positive("M", M)))


def peak_acceleration(T, J, M, r):
    """The load's acceleration ``a = T / (J/r + M r)`` (eq 1).

    Parameters
    ----------
    T : float or array_like
        Motor torque [N·m].
    J : float or array_like
        Rotary inertia at the motor [kg·m²].
    M : float or array_like
        Moving mass [kg].
    r : float or array_like
        Transmission ratio [m/rad].

    Returns
    -------
    float or ndarray
        Acceleration [m/s²].

    Examples
    --------
    >>> round(peak_acceleration(14.7, 2.0e-4, 27.2, (2.0e-4 / 27.2) ** 0.5), 2)  # at r', eq 5
    99.65
    """
    T = c.positive("T", T)
    J, M, r = c.positive("J", J), c.positive("M", M), c.positive("r", r)
    return c.out(T / (J / r + M * r))


def max_acceleration(T, J, M):
    """``a_max = T / (2 sqrt(J M))``, the acceleration at ``r = r'`` (eq 5).

    Examples
    --------
    >>> round(max_acceleration(14.7, 2.0e-4, 27.2) / 9.80665, 2)  # in g
    10.16
    """
    T, J, M = c.positive("T", T), c.positive("J", J), c.positive("M", M)
    return c.out(T / (2 * np.sqrt(J * M)))


def dimensionless_ratio(r, M, J_m, J_s=0.0):
    """``r* = r sqrt(M) / sqrt(J_m + J_s)`` (eqs 3 and 8).

    Examples
    --------
    >>> round(dimensionless_ratio(0.02 / (2 * 3.141592653589793), 27.2, 2.0e-4), 4)
    1.1738
    """
    r, M, J_m = c.positive("r", r), c.positive("M", M), c.positive("J_m", J_m)
    J_s = c.non_negative("J_s", J_s)
    return c.out(r * np.sqrt(M / (J_m + J_s)))


def dimensionless_acceleration(r_star):
    """``a* = a / a_max = 2 / (r* + 1/r*)`` (eqs 1, 3-5; Fig 2).

    ``a*(r*) = a*(1/r*)``: a ratio too small by a factor loses as much as one too large by it.

    Examples
    --------
    >>> dimensionless_acceleration(1.0), round(dimensionless_acceleration(2.0), 3)
    (1.0, 0.8)
    """
    x = c.positive("r_star", r_star)
    return c.out(2 / (x + 1 / x))


def ratio_band(a_star):
    """The ``r*`` interval in which ``a* >= a_star``: the flatness of Fig 2's optimum.

    From ``2/(x + 1/x) = a``: ``a x² - 2x + a = 0``, ``x = (1 ± sqrt(1 - a²)) / a``; the two ends are
    reciprocal.

    Parameters
    ----------
    a_star : float
        A fraction of the peak acceleration, ``0 < a_star <= 1``.

    Returns
    -------
    tuple of float
        ``(low, high)`` with ``low * high = 1``.

    Examples
    --------
    >>> tuple(round(x, 4) for x in ratio_band(0.95))
    (0.7239, 1.3813)
    """
    a = c.positive("a_star", a_star)
    if a > 1:
        from axislab.exceptions import InputError
        raise InputError("a_star", a, "a fraction 0 < a_star <= 1")
    s = np.sqrt(1 - a * a)
    return float((1 - s) / a), float((1 + s) / a)


def figure_of_merit(T, J_m):
    """``T / sqrt(J_m)`` [N·m/sqrt(kg·m²)]: twice ``a_max sqrt(M)`` at the optimal ratio (eq 6, Fig 3).

    Examples
    --------
    >>> round(figure_of_merit(14.7, 2.0e-4), 1)
    1039.4
    """
    return c.out(c.positive("T", T) / np.sqrt(c.positive("J_m", J_m)))


def optimal_top_speed(w_max, J, M):
    """``V_max = r' w_max = w_max sqrt(J/M)``: the load's top speed at the optimal ratio (eq 7).

    Examples
    --------
    >>> round(optimal_top_speed(628.3, 2.0e-4, 27.2), 3)  # m/s at 6000 rpm
    1.704
    """
    return c.out(c.positive("w_max", w_max) * np.sqrt(c.positive("J", J) / c.positive("M", M)))


def transmission_inertia_factor(js_over_jm):
    """``2 a_max sqrt(M J_m) / T = 1 / sqrt(1 + J_s/J_m)`` (eq 9, Fig 4).

    The acceleration left, as a fraction of the zero-``J_s`` case, once the transmission's inertia
    ``J_s`` is added to the rotor's ``J_m`` and the ratio re-optimised.

    Examples
    --------
    >>> transmission_inertia_factor(0.0), round(transmission_inertia_factor(1.0), 4)
    (1.0, 0.7071)
    """
    x = c.non_negative("J_s/J_m", js_over_jm)
    return c.out(1 / np.sqrt(1 + x))


def payload_acceleration(r_star, mass_ratio):
    """``a / a_max,c = 2 / (1/r* + (1 + M_p/M_c) r*)`` for a payload ``M_p`` on a carriage ``M_c`` (Fig 5).

    ``r*`` and the acceleration are both relative to the unloaded optimum (``r' = sqrt(J/M_c)``,
    ``a_max,c = T / (2 sqrt(J M_c))``), which is how the ratio is fixed in a machine before the
    payload is known.

    Parameters
    ----------
    r_star : float or array_like
        ``r / sqrt(J/M_c)``.
    mass_ratio : float or array_like
        ``M_p / M_c`` (>= 0).

    Examples
    --------
    >>> payload_acceleration(1.0, 0.0), round(payload_acceleration(1.0, 1.0), 4)
    (1.0, 0.6667)
    """
    x = c.positive("r_star", r_star)
    mu = c.non_negative("mass_ratio", mass_ratio)
    return c.out(2 / (1 / x + (1 + mu) * x))


def payload_peak(mass_ratio):
    """The locus of Fig 5's peaks: ``(r*, a/a_max,c) = (1/sqrt(1 + μ), 1/sqrt(1 + μ))``, ``μ = M_p/M_c``.

    Setting the derivative of :func:`payload_acceleration` to zero gives ``(1 + μ) r*² = 1``.

    Examples
    --------
    >>> tuple(round(x, 4) for x in payload_peak(1.0))
    (0.7071, 0.7071)
    """
    mu = c.non_negative("mass_ratio", mass_ratio)
    p = 1 / np.sqrt(1 + mu)
    return c.out(p), c.out(p)
