"""Motor torque, speed, power and dissipation for a given performance (eqs 15-20, Figs 7 and 8).

Source: ``Pasch (1984)`` ch. 2, "Torque, Angular Velocity, Power Consumed, and Power
Dissipated" and "Motor Selection For A Given System".

For a load that must accelerate at ``a_spec`` while moving at ``V_spec``, the scales are
``w_m = V_spec / r'`` (the text prints "``V_spec / r*``", meaning the optimal ratio ``r'``) and
``T_m = 2 a_spec sqrt(J M)`` (the torque at ``r = r'``, eq 5 solved for ``T``). Then ``w* = w/w_m``,
``T* = T/T_m`` (eq 17), ``Hp* = T* w*`` (eq 18) and ``P* = (T*)²`` (eq 19, ohmic loss ``I²R`` with
``I = T/k``).

The scanned text lacks the equations numbered 15-16 and the closed forms behind Fig 7; derived here for
the pure-inertia load of eq 1 at ratio ``r = r* r'``:

- ``T = a (J/r + M r) = a sqrt(JM) (1/r* + r*)``, so ``T* = (r* + 1/r*) / 2``;
- ``w = V/r = V / (r* r')``, so ``w* = 1/r*``;
- ``Hp* = T* w* = (1 + 1/r*²) / 2``: 1 at ``r* = 1`` (power ``2 M a V``), 1/2 as ``r* → ∞`` (``M a V``),
  the two limits the thesis states;
- ``P* = (T*)² = (r* + 1/r*)² / 4``, minimal at ``r* = 1`` like ``T*``.

Eq 20, for an existing system with a fixed ratio ``r``, transmission inertia ``J_s`` and mass ``M``:
``T = a c1 J_m + a c2`` with ``c1 = 1/r`` and ``c2 = J_s/r + M r``: the torque a motor needs is a
straight line in its rotor inertia (Fig 8).
"""

from dataclasses import dataclass

import numpy as np

from axislab.sizing import _arrays as c

__all__ = ["MotorRequirements", "motor_requirements", "torque_scale", "speed_scale", "required_torque",
           "fixed_ratio_coefficients", "torque_for_fixed_ratio", "acceleration_for_fixed_ratio"]


@dataclass(frozen=True)
class MotorRequirements:
    """Dimensionless motor requirements against ``r*`` for a pure-inertia load (Fig 7).

    Attributes
    ----------
    r_star : float or ndarray
        ``r / r'``.
    T_star : float or ndarray
        Torque over ``T_m = 2 a sqrt(JM)``: ``(r* + 1/r*)/2`` (eq 17 with eq 1).
    w_star : float or ndarray
        Motor speed over ``w_m = V/r'``: ``1/r*``.
    Hp_star : float or ndarray
        Power over ``T_m w_m``: ``T* w*`` (eq 18).
    P_star : float or ndarray
        Ohmic dissipation over ``R (T_m/k)²``: ``(T*)²`` (eq 19).

    Examples
    --------
    >>> motor_requirements(0.5).P_star
    1.5625
    """

    r_star: object
    T_star: object
    w_star: object
    Hp_star: object
    P_star: object


def motor_requirements(r_star):
    """``T*``, ``w*``, ``Hp*`` and ``P*`` at ``r*`` (eqs 17-19, Fig 7; closed forms derived in the module).

    Examples
    --------
    >>> m = motor_requirements(1.0)
    >>> m.T_star, m.w_star, m.Hp_star, m.P_star
    (1.0, 1.0, 1.0, 1.0)
    >>> round(motor_requirements(2.0).T_star, 4), motor_requirements(2.0).Hp_star
    (1.25, 0.625)
    """
    x = c.positive("r_star", r_star)
    T = (x + 1 / x) / 2
    w = 1 / x
    return MotorRequirements(c.out(x), c.out(T), c.out(w), c.out(T * w), c.out(T * T))


def torque_scale(a, J, M):
    """``T_m = 2 a sqrt(J M)``: the torque that gives acceleration ``a`` at ``r = r'`` (eq 5).

    Examples
    --------
    >>> round(torque_scale(24.5, 2.0e-4, 27.2), 3)
    3.614
    """
    return c.out(2 * c.positive("a", a) * np.sqrt(c.positive("J", J) * c.positive("M", M)))


def speed_scale(V, J, M):
    """``w_m = V / r' = V sqrt(M/J)``: the motor speed for load speed ``V`` at ``r = r'``.

    Examples
    --------
    >>> round(speed_scale(2.0, 2.0e-4, 27.2), 1)  # rad/s
    737.6
    """
    return c.out(c.positive("V", V) * np.sqrt(c.positive("M", M) / c.positive("J", J)))


def required_torque(a, V, J, M, r, *, tau=0.0, b=0.0, F=0.0, B=0.0):
    """Motor torque for acceleration ``a`` at velocity ``V``: eq 10 solved for ``T``.

    ``T = tau + (b/r + B r) V + F r + a (J/r + M r)``; with no losses this is eq 1.

    Examples
    --------
    >>> round(required_torque(24.5, 2.0, 2.0e-4, 27.2, 3.18e-3), 4)
    3.66
    """
    a, V = c.finite("a", a), c.non_negative("V", V)
    J, M, r = c.positive("J", J), c.positive("M", M), c.positive("r", r)
    tau, b, F, B = (c.non_negative(k, x) for k, x in (("tau", tau), ("b", b), ("F", F), ("B", B)))
    return c.out(tau + (b / r + B * r) * V + F * r + a * (J / r + M * r))


def fixed_ratio_coefficients(r, M, J_s=0.0):
    """``(c1, c2) = (1/r, J_s/r + M r)`` of eq 20.

    Examples
    --------
    >>> c1, c2 = fixed_ratio_coefficients(0.01, 10.0, 1e-5)
    >>> round(c1, 6), round(c2, 6)
    (100.0, 0.101)
    """
    r, M, J_s = c.positive("r", r), c.positive("M", M), c.non_negative("J_s", J_s)
    return c.out(1 / r), c.out(J_s / r + M * r)


def torque_for_fixed_ratio(a, J_m, r, M, J_s=0.0):
    """``T = a c1 J_m + a c2``: the torque a motor of inertia ``J_m`` needs at ratio ``r`` (eq 20, Fig 8).

    Examples
    --------
    >>> round(torque_for_fixed_ratio(20.0, 1e-4, 0.01, 10.0, 1e-5), 4)
    2.22
    """
    c1, c2 = fixed_ratio_coefficients(r, M, J_s)
    a, J_m = c.finite("a", a), c.non_negative("J_m", J_m)
    return c.out(a * c1 * J_m + a * c2)


def acceleration_for_fixed_ratio(T, J_m, r, M, J_s=0.0):
    """``a = T / (c1 J_m + c2)``: eq 20 solved for the acceleration a motor gives at ratio ``r``.

    Examples
    --------
    >>> round(acceleration_for_fixed_ratio(2.22, 1e-4, 0.01, 10.0, 1e-5), 6)
    20.0
    """
    c1, c2 = fixed_ratio_coefficients(r, M, J_s)
    return c.out(c.positive("T", T) / (c1 * c.non_negative("J_m", J_m) + c2))
