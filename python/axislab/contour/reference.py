"""Reference contouring controllers on the UBC machine (Seethaler 1993, chapter 2).

Gains come from each axis's linear model: the slave's D/A (``dac_gain`` V/count), the tach-closed
velocity loop (``velocity_loop_gain`` rad/s per V, time constant ``τ1``) and the encoder
(``encoder_gain`` BLU/rad), so that the position loop under a proportional gain ``Kp`` is
``K/(s(τ1 s + 1))`` with ``K = Kp · dac · vel · enc`` [1/s].

- :func:`p_gains` (section 2.4.1): ``Kp`` for a closed-loop damping ratio ζ (0.707 by default):
  ``K = 1/(4 ζ² τ1)``.
- :func:`pid_gains` (section 2.4.2): the P gain with an integral of time constant ``integral_time``
  (default ``40/ωn``: slow enough not to wind up on the corner's saturated legs) and an optional derivative; with ``feedforward=True`` the velocity and acceleration
  feedforward that invert the velocity loop: ``FF1 = 1/(dac·vel·enc)``, ``FF2 = τ1 · FF1``.
- :func:`ccc_gains` (section 2.6, eq 2.5): the cross-coupled PID on the contour error.
"""

from __future__ import annotations

import math

from axislab._validate import non_negative, positive
from axislab.contour.controllers import Controller


def _plant_gain(servo):
    return servo.dac_gain * servo.velocity_loop_gain * servo.encoder_gain


def p_gains(servo, zeta=0.707):
    """``(Kp, 0, 0, 0, 0)`` for damping ratio ``zeta`` of ``K/(s(τ1 s + 1))``.

    Examples
    --------
    >>> from axislab.contour import ServoAxis
    >>> ax = ServoAxis(0.2967, 0.9636e-3, 13.6136, 0.047, 636.6198, 10.0, 0.0049)
    >>> kp = p_gains(ax)[0]
    >>> tau = ax.velocity_loop_time_constant
    >>> round(kp * 0.0049 * ax.velocity_loop_gain * 636.6198 * 4 * 0.707**2 * tau, 6)   # K = 1/(4ζ²τ1)
    1.0
    """
    zeta = positive("zeta", zeta)
    return (1.0 / (4 * zeta * zeta * servo.velocity_loop_time_constant * _plant_gain(servo)), 0.0, 0.0, 0.0, 0.0)


def pid_gains(servo, zeta=0.707, *, integral_time=None, derivative_time=0.0, feedforward=False):
    """``(Kp, Ki, Kd, FF1, FF2)`` of the PID law (with feedforward when asked)."""
    kp = p_gains(servo, zeta)[0]
    tau = servo.velocity_loop_time_constant
    wn = 1 / (2 * zeta * tau)
    ti = 40 / wn if integral_time is None else positive("integral_time", integral_time)
    td = non_negative("derivative_time", derivative_time)
    ff1 = 1 / _plant_gain(servo) if feedforward else 0.0
    return (kp, kp / ti, kp * td, ff1, tau * ff1)


def ccc_gains(servo, scale=1.0, *, integral_time=None):
    """The cross-coupled PID (eq 2.5) on the contour error: the P gain times ``scale``, an integral."""
    kp = p_gains(servo)[0] * positive("scale", scale)
    tau = servo.velocity_loop_time_constant
    wn = 1 / (2 * 0.707 * tau)
    ti = 40 / wn if integral_time is None else positive("integral_time", integral_time)
    return (kp, kp / ti, 0.0, 0.0, 0.0)


def controller(kind, servo, name=None, **options):
    """The :class:`Controller` of a reference controller ``kind`` for axes like ``servo``.

    ``kind`` is ``"p"``, ``"pid"``, ``"pid_ff"`` or ``"ccc"`` (PID with feedforward on each axis plus
    the cross-coupled PID); ZPETC, IKF and the planned feed are built in :mod:`axislab.contour.compare`.
    """
    if kind == "p":
        return Controller(name or "P", pid=p_gains(servo, options.get("zeta", 0.707)))
    if kind == "pid":
        return Controller(name or "PID", pid=pid_gains(servo, options.get("zeta", 0.707)))
    if kind == "pid_ff":
        return Controller(name or "PID + feedforward", pid=pid_gains(servo, options.get("zeta", 0.707), feedforward=True))
    if kind == "ccc":
        return Controller(name or "cross-coupled", pid=pid_gains(servo, feedforward=True),
                        cross_coupling=ccc_gains(servo, options.get("scale", 1.0)),
                        ccc_variable_gain=bool(options.get("variable_gain", False)))
    raise ValueError(kind)


def describe(gains):
    """Gains as a short text for tables."""
    names = ("Kp", "Ki", "Kd", "FF1", "FF2")
    return ", ".join(f"{n} {g:.4g}" for n, g in zip(names, gains) if g and math.isfinite(g))
