"""Limits of the UBC controller: circular interpolation (eqs 4.2-4.8) and reversal sample counts
(eqs 3.16-3.19) of Seethaler (1993)."""

import math
from dataclasses import dataclass

import numpy as np

from axislab import _validate as v


def spline_radial_error_coefficient(steps):
    """``c`` in ``e_radial = c r ψ⁴``: the radial error of the constant-acceleration spline (eq 3.9) on a
    circle of radius ``r`` sampled ``ψ`` radians apart, at the worst of ``steps`` slave samples.

    Pottier's constraint (eq 4.2), ``ψ = (42.6667/r)^(1/4)`` for 1 BLU, is ``1/c = 42.6667 = 128/3``: the
    radial error peaks mid-period. The leading term is found here from the spline itself, so the constant
    follows for any number of slave steps per master period.

    Examples
    --------
    >>> round(1 / spline_radial_error_coefficient(32), 3)
    42.667
    """
    psi = 1e-2
    k = np.arange(-1, 3)
    x, y = np.sin(psi * k), np.cos(psi * k)
    tau = np.arange(1, steps) / steps
    sx = x[1] + (x[2] - x[1]) * tau + (x[3] - x[2] - x[1] + x[0]) * (tau**2 - tau) / 4
    sy = y[1] + (y[2] - y[1]) * tau + (y[3] - y[2] - y[1] + y[0]) * (tau**2 - tau) / 4
    if len(tau) == 0:
        return 0.0
    return float(np.max(np.abs(np.hypot(sx, sy) - 1.0)) / psi**4)


@dataclass(frozen=True)
class CircleLimits:
    """Radius-frequency limits of circular interpolation for one axis (Fig 4.13).

    Attributes
    ----------
    r_crit, f_crit : float
        Where the position-spline constraint (eq 4.3) meets the current constraint (eq 4.8) [BLU, Hz].
    master_period : float
        Δt [s].
    spline_coefficient : float
        ``c`` of :func:`spline_radial_error_coefficient`.
    tolerance : float
        Allowed radial spline error [BLU] (1 BLU in the thesis).
    max_acceleration, max_velocity : float
        ``α_max`` [BLU/s²] (eq 3.6) and ``ω_max Ke`` [BLU/s].
    """

    r_crit: float
    f_crit: float
    master_period: float
    spline_coefficient: float
    tolerance: float
    max_acceleration: float
    max_velocity: float

    def spline_frequency(self, r):
        """Highest frequency [Hz] the position spline follows within the tolerance (eq 4.3)."""
        psi = (self.tolerance / (self.spline_coefficient * np.asarray(r, float))) ** 0.25
        return psi / (2 * math.pi * self.master_period)

    def speed_frequency(self, r):
        """Highest frequency [Hz] within the top speed, ``ω_max = 2π f r`` (eq 4.6)."""
        return self.max_velocity / (2 * math.pi * np.asarray(r, float))

    def current_frequency(self, r):
        """Highest frequency [Hz] within the current limit, ``α_max = (2π f)² r`` (eq 4.8)."""
        return np.sqrt(self.max_acceleration / np.asarray(r, float)) / (2 * math.pi)

    def max_frequency(self, r):
        """The lowest of the three constraints at radius ``r`` [Hz]."""
        return np.minimum(np.minimum(self.spline_frequency(r), self.speed_frequency(r)), self.current_frequency(r))

    def binding(self, r):
        """Name of the constraint that binds at radius ``r``: ``"spline"``, ``"speed"`` or ``"current"``."""
        f = [float(self.spline_frequency(r)), float(self.speed_frequency(r)), float(self.current_frequency(r))]
        return ("spline", "speed", "current")[int(np.argmin(f))]


def circle_limits(axis, *, master_period, slave_period, tolerance=1.0):
    """The circular-interpolation limits of one axis (eqs 4.2-4.8, Fig 4.13).

    Parameters
    ----------
    axis : ServoAxis
    master_period, slave_period : float
        Δt and ΔT [s]; Δt must be a whole multiple of ΔT.
    tolerance : float, optional
        Allowed radial error of the position spline [BLU].

    Returns
    -------
    CircleLimits

    Examples
    --------
    >>> from axislab.contour import ServoAxis
    >>> ax = ServoAxis(0.2967, 0.9636e-3, 13.6136, 0.047, 636.6198, 10.0, 0.0049, max_speed=209.44)
    >>> lim = circle_limits(ax, master_period=16e-3, slave_period=0.5e-3)
    >>> round(lim.r_crit), round(lim.f_crit, 2)
    (5902, 2.9)
    """
    dt = v.positive("master_period", master_period)
    T = v.positive("slave_period", slave_period)
    steps = v.whole_multiple("master_period", dt, T, "slave_period")
    tol = v.positive("tolerance", tolerance)
    c = spline_radial_error_coefficient(max(steps, 2))
    alpha = axis.max_acceleration
    # eq 4.3 = eq 4.8: (tol/(c r))^(1/4) / Δt = sqrt(α/r)  =>  r = c α² Δt⁴ / tol
    r = c * alpha**2 * dt**4 / tol
    f = math.sqrt(alpha / r) / (2 * math.pi)
    return CircleLimits(r, f, dt, c, tol, alpha, axis.max_velocity)


@dataclass(frozen=True)
class Reversal:
    """Time, distance and slave-sample counts to change speed at the current limit (eqs 3.16-3.19).

    Attributes
    ----------
    time : float
        ``t = |v1 - v0| / α_max`` [s] (3.16).
    distance : float
        ``s = |v1² - v0²| / (2 α_max)`` [BLU] (3.17).
    decel_samples : float
        ``N_d = s/(|v0| ΔT)``: slave samples before the discontinuity the line must start holding (3.18).
    accel_samples : float
        ``N_a = s/(|v1| ΔT)``: samples after it before the line may release (3.19).
    """

    time: float
    distance: float
    decel_samples: float
    accel_samples: float


def reversal_samples(axis, v0, v1, slave_period):
    """Eqs 3.16-3.19 for a change from ``v0`` to ``v1`` [BLU/s] at the current-limited acceleration.

    Examples
    --------
    From 1000 RPM to rest on the thesis's axis: 34 slave samples, more than the 32 in a master period.

    >>> from axislab.contour import ServoAxis
    >>> ax = ServoAxis(0.2967, 0.9636e-3, 13.6136, 0.047, 636.6198, 10.0, 0.0049)
    >>> v = 1000 * 2 * 3.141592653589793 / 60 * 636.6198
    >>> round(reversal_samples(ax, v, 0.0, 0.5e-3).decel_samples, 1)
    34.0
    """
    v0, v1 = v.finite("v0", v0), v.finite("v1", v1)
    T = v.positive("slave_period", slave_period)
    a = axis.max_acceleration
    s = abs(v1 * v1 - v0 * v0) / (2 * a)
    nd = s / (abs(v0) * T) if v0 else math.inf
    na = s / (abs(v1) * T) if v1 else math.inf
    return Reversal(abs(v1 - v0) / a, s, nd, na)
