"""Optimal ratio with a generalised impedance at the motor and at the load (eqs 10-14, Fig 6).

Source: ``Pasch (1984)`` ch. 2, "Effects of Generalized Impedance at Load and Source".
With a static torque ``tau`` [N·m], a viscous coefficient ``b`` [N·m·s/rad] and the inertia ``J`` at
the motor, and a static force ``F`` [N], a viscous coefficient ``B`` [N·s/m] and the mass ``M`` at the
load, moving at ``V`` [m/s]:

- eq 10: ``a = [(T - tau) - (b/r + B r) V - F r] / (J/r + M r)``;
- eq 11: ``da/dr = 0`` gives ``(r*)² + 2 r* Δ - 1 = 0`` with ``r* = r / sqrt(J/M)``;
- eq 12: ``Δ = [(B V + F) sqrt(J/M) - b V sqrt(M/J)] / (T - tau)``;
- eq 13 **(corrected)**: the positive root is ``Γ = sqrt(1 + Δ²) - Δ``. The thesis prints
  ``sqrt(1 - Δ²) - Δ``, which does not solve eq 11 for ``Δ ≠ 0`` (and is undefined for ``|Δ| > 1``);
  ``tests/test_sizing.py`` checks the corrected root against a numerical maximisation of eq 10;
- eq 14: ``a* = 2 (1 - Ā - B̄ r* - C̄/r*) / (r* + 1/r*)`` with ``Ā = tau/T``,
  ``B̄ = (F + B V) sqrt(J/M) / T``, ``C̄ = b V / (T sqrt(J/M))``; in these terms
  ``Δ = (B̄ - C̄) / (1 - Ā)``. Fig 6 plots the four cases of :data:`FIG6_CASES`.

Multiplying eq 10 through by ``r`` gives a ratio of two quadratics in ``r`` whose only stationary point
for ``r > 0`` is ``Γ r'``, so eq 10 is unimodal in ``r`` and ``Γ r'`` is its maximum.
"""

import numpy as np

from axislab.exceptions import InputError
from axislab.sizing import _arrays as c

__all__ = ["acceleration_with_losses", "loss_parameter", "optimal_ratio_star_with_losses",
           "optimal_ratio_with_losses", "impedance_parameters", "generalised_acceleration", "FIG6_CASES"]

#: Fig 6's four cases: (Ā, B̄, C̄).
FIG6_CASES = {1: (0.0, 0.0, 0.0), 2: (0.15, 0.0, 0.0), 3: (0.0, 0.15, 0.0), 4: (0.0, 0.0, 0.15)}


def _losses(tau, b, F, B, V):
    return (c.non_negative("tau", tau), c.non_negative("b", b), c.non_negative("F", F),
            c.non_negative("B", B), c.non_negative("V", V))


def acceleration_with_losses(T, J, M, r, *, tau=0.0, b=0.0, F=0.0, B=0.0, V=0.0):
    """The load's acceleration at velocity ``V`` with static and viscous loads (eq 10).

    Parameters
    ----------
    T, J, M, r : float or array_like
        Torque [N·m], motor-side inertia [kg·m²], mass [kg], ratio [m/rad].
    tau, b : float or array_like, optional
        Static torque [N·m] and viscous coefficient [N·m·s/rad] at the motor.
    F, B : float or array_like, optional
        Static force [N] and viscous coefficient [N·s/m] at the load.
    V : float or array_like, optional
        Load velocity at which the acceleration is wanted [m/s].

    Returns
    -------
    float or ndarray
        Acceleration [m/s²] (negative if the loads exceed the torque).

    Examples
    --------
    >>> round(acceleration_with_losses(10.0, 1e-4, 10.0, 3.2e-3, F=50.0), 3)
    155.573
    """
    T, J, M, r = c.positive("T", T), c.positive("J", J), c.positive("M", M), c.positive("r", r)
    tau, b, F, B, V = _losses(tau, b, F, B, V)
    return c.out(((T - tau) - (b / r + B * r) * V - F * r) / (J / r + M * r))


def loss_parameter(T, J, M, *, tau=0.0, b=0.0, F=0.0, B=0.0, V=0.0):
    """``Δ = [(B V + F) sqrt(J/M) - b V sqrt(M/J)] / (T - tau)`` (eq 12).

    Raises
    ------
    InputError
        If ``tau >= T``: the static torque leaves nothing to accelerate with.

    Examples
    --------
    >>> round(loss_parameter(10.0, 1e-4, 10.0, F=50.0), 4)
    0.0158
    """
    T, J, M = c.positive("T", T), c.positive("J", J), c.positive("M", M)
    tau, b, F, B, V = _losses(tau, b, F, B, V)
    net = np.asarray(T - tau, dtype=float)
    if np.any(net <= 0):
        raise InputError("tau", c.out(tau), f"a static torque below T = {c.out(T)!r}")
    return c.out(((B * V + F) * np.sqrt(J / M) - b * V * np.sqrt(M / J)) / net)


def optimal_ratio_star_with_losses(delta):
    """``Γ = sqrt(1 + Δ²) - Δ``, the positive root of ``(r*)² + 2 r* Δ - 1 = 0`` (eqs 11, 13 corrected).

    Written as ``1 / (sqrt(1 + Δ²) + Δ)`` for ``Δ > 0`` so that large ``Δ`` keeps its digits.

    Examples
    --------
    >>> optimal_ratio_star_with_losses(0.0), round(optimal_ratio_star_with_losses(0.75), 4)
    (1.0, 0.5)
    """
    d = c.finite("delta", delta)
    s = np.sqrt(1 + np.square(d))
    # sqrt(1+Δ²) - Δ loses every digit when Δ is large and positive; the product of the roots is -1.
    with np.errstate(divide="ignore"):
        g = np.where(d > 0, 1 / (s + d), s - d)
    return c.out(g)


def optimal_ratio_with_losses(T, J, M, *, tau=0.0, b=0.0, F=0.0, B=0.0, V=0.0):
    """The ratio ``r = Γ r'`` that maximises eq 10's acceleration at velocity ``V`` (eqs 2, 12, 13).

    With no losses this is ``r' = sqrt(J/M)``. Static force ``F`` and load damping ``B`` lower the
    optimum (``Δ > 0``), motor damping ``b`` raises it (``Δ < 0``), a static torque ``tau`` only scales
    ``Δ``.

    Parameters
    ----------
    T, J, M : float or array_like
        Torque [N·m], motor-side inertia [kg·m²], mass [kg].
    tau, b, F, B, V : float or array_like, optional
        As in :func:`acceleration_with_losses`.

    Returns
    -------
    float or ndarray
        The optimal ratio ``r`` [m/rad] (not ``r*``).

    Examples
    --------
    >>> round(optimal_ratio_with_losses(10.0, 1e-4, 10.0) * 1e3, 4)  # = sqrt(J/M), mm/rad
    3.1623
    >>> round(optimal_ratio_with_losses(10.0, 1e-4, 10.0, F=50.0) * 1e3, 4)
    3.1127
    """
    delta = loss_parameter(T, J, M, tau=tau, b=b, F=F, B=B, V=V)
    return c.out(optimal_ratio_star_with_losses(delta) * np.sqrt(np.asarray(J, float) / np.asarray(M, float)))


def impedance_parameters(T, J, M, *, tau=0.0, b=0.0, F=0.0, B=0.0, V=0.0):
    """``(Ā, B̄, C̄) = (tau/T, (F + B V) sqrt(J/M)/T, b V / (T sqrt(J/M)))`` (under eq 14).

    Examples
    --------
    >>> tuple(round(x, 4) for x in impedance_parameters(10.0, 1e-4, 10.0, tau=1.0, F=50.0))
    (0.1, 0.0158, 0.0)
    """
    T, J, M = c.positive("T", T), c.positive("J", J), c.positive("M", M)
    tau, b, F, B, V = _losses(tau, b, F, B, V)
    rp = np.sqrt(J / M)
    return c.out(tau / T), c.out((F + B * V) * rp / T), c.out(b * V / (T * rp))


def generalised_acceleration(r_star, A=0.0, B=0.0, C=0.0):
    """``a* = 2 (1 - Ā - B̄ r* - C̄/r*) / (r* + 1/r*)`` (eq 14, Fig 6), ``a*`` relative to ``T/(2 sqrt(JM))``.

    Parameters
    ----------
    r_star : float or array_like
        ``r / sqrt(J/M)``.
    A, B, C : float, optional
        ``Ā``, ``B̄``, ``C̄`` of :func:`impedance_parameters` (the four cases of Fig 6 are
        :data:`FIG6_CASES`).

    Examples
    --------
    >>> [round(generalised_acceleration(1.0, *FIG6_CASES[k]), 3) for k in (1, 2, 3, 4)]
    [1.0, 0.85, 0.85, 0.85]
    """
    x = c.positive("r_star", r_star)
    A, B, C = c.finite("A", A), c.finite("B", B), c.finite("C", C)
    return c.out(2 * (1 - A - B * x - C / x) / (x + 1 / x))
