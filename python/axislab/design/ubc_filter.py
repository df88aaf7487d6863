"""The UBC slave's lead-lag filter: design from the motor data and its ramp following error.

Seethaler (1993): the filter ``F(s) = K (s + a)/(s + b)`` (eq 3.1) made discrete by forward
differences (eqs 3.2-3.4) or Tustin's rule (``param.m``); ``a`` cancels the velocity loop (eq 3.20) and
``K, b`` give a chosen damping ratio and steady-state ramp phase lag (eqs 3.24-3.27). The ramp error is
eq 3.8 in the s-domain and eqs A1.1-A1.5 in the z-domain.
"""

import math
from dataclasses import dataclass

import numpy as np

from axislab import _validate as v
from axislab.exceptions import InputError

METHODS = ("forward_difference", "tustin")


@dataclass(frozen=True)
class UbcFilter:
    """A designed or given slave filter, continuous and discrete.

    Attributes
    ----------
    K, a, b : float
        Continuous filter ``K (s + a)/(s + b)`` (eq 3.1); ``K`` in counts/BLU, ``a, b`` in 1/s.
    Kp, A, B : float
        Discrete filter ``Kp (z - A)/(z + B)`` (eq 3.3).
    omega_n : float
        Natural frequency of the reduced position loop [rad/s] (eq 3.22).
    zeta : float
        Its damping ratio (eq 3.23).
    slave_period : float
        ΔT [s].
    method : str
        ``"forward_difference"`` (eq 3.4) or ``"tustin"``.
    """

    K: float
    a: float
    b: float
    Kp: float
    A: float
    B: float
    omega_n: float
    zeta: float
    slave_period: float
    method: str

    @classmethod
    def from_discrete(cls, axis, Kp, A, B, slave_period, method="forward_difference"):
        """The filter with the given discrete coefficients, with ``K, a, b`` recovered from them.

        Examples
        --------
        >>> from axislab.contour import ServoAxis
        >>> ax = ServoAxis(0.2967, 0.9636e-3, 13.6136, 0.047, 636.6198, 10.0, 0.0049)
        >>> f = UbcFilter.from_discrete(ax, 34.1333, 0.9, -0.333, 0.5e-3)
        >>> round(f.a), round(f.b)
        (200, 1334)
        """
        T = v.positive("slave_period", slave_period)
        Kp, A, B = (v.finite(k, x) for k, x in (("Kp", Kp), ("A", A), ("B", B)))
        if method == "forward_difference":
            K, a, b = Kp, (1.0 - A) / T, (1.0 + B) / T
        elif method == "tustin":
            if A == -1 or B == 1:
                raise InputError("A, B", (A, B), "A != -1 and B != 1 for a Tustin filter")
            a, b = 2 * (1 - A) / (T * (1 + A)), 2 * (1 + B) / (T * (1 - B))
            K = Kp * (2 + b * T) / (2 + a * T)
        else:
            raise InputError("method", method, "one of " + ", ".join(METHODS))
        wn2 = K * axis.dac_gain * axis.amplifier_gain * axis.torque_constant * axis.encoder_gain / axis.inertia
        wn = math.sqrt(wn2) if wn2 > 0 else math.nan
        return cls(K, a, b, Kp, A, B, wn, b / (2 * wn) if wn2 > 0 else math.nan, T, method)

    def ramp_lag(self, axis):
        """Steady-state ramp phase lag ``φss = b Ktsa / (a K Kd Ke)`` [s] (eq 3.8).

        The following error to a ramp of ``v`` BLU/s is ``v φss``.
        """
        return self.b * axis.tach_gain / (self.a * self.K * axis.dac_gain * axis.encoder_gain)

    def ramp_lag_z(self, axis):
        """The same lag from the z-domain loop with a zero-order-hold D/A (eqs A1.1-A1.5).

        A1.3 as printed carries a stray factor ``K1`` in front of the error transfer function; the
        coefficients ``b_i`` already include it (they are those of A1.1), and it is left out here.
        """
        T, tau = self.slave_period, axis.velocity_loop_time_constant
        e = math.exp(-T / tau)
        beta1, beta2 = tau * (T / tau - 1 + e), tau * (1 - e * (1 + T / tau))
        alpha1, alpha2 = -(1 + e), e
        K1 = self.Kp * axis.dac_gain * axis.velocity_loop_gain * axis.encoder_gain
        A, B = self.A, self.B
        b1, b2 = K1 * beta1, K1 * (beta2 - A * beta1)   # A1.1 numerator (its b3 = -K1 A beta2 is not in A1.5)
        a1 = B + alpha1 + K1 * beta1                                                # A1.1 denominator
        a2 = B * alpha1 + alpha2 + K1 * beta2 - K1 * A * beta1
        a3 = B * alpha2 - K1 * A * beta2
        # A1.5, per unit ramp velocity.
        return T * (3 + 2 * (a1 - b1) + (a2 - b2)) / (1 + a1 + a2 + a3)

    def transfer_function(self):
        """The discrete filter ``Kp (z - A)/(z + B)`` as a python-control ``TransferFunction``."""
        import control  # only here: the contour command must start without python-control

        return control.tf([self.Kp, -self.Kp * self.A], [1.0, self.B], self.slave_period)

    def loop_transfer_function(self, axis):
        """Open position loop ``F(z) P(z)`` with the plant ``Kd Kss Ke / (s (τ1 s + 1))`` held by a ZOH."""
        import control

        tau = axis.velocity_loop_time_constant
        plant = control.tf([axis.dac_gain * axis.velocity_loop_gain * axis.encoder_gain], [tau, 1.0, 0.0])
        return self.transfer_function() * control.c2d(plant, self.slave_period, "zoh")


def design_filter(axis, *, zeta, phase_lag, slave_period, method="forward_difference"):
    """Design the slave filter for a damping ratio and a steady-state ramp phase lag (eqs 3.20-3.27).

    ``a = Ktsa Ka Kt / Je`` cancels the velocity loop (3.20), ``K = 4 Je/(Kd Ka Kt Ke) (ζ/φss)²`` (3.25),
    ``b = 2ζ √(K Kd Ka Kt Ke / Je)`` (3.26) and ``ωn = b/(2ζ)`` (3.27); then eq 3.4 (or Tustin's rule)
    gives ``Kp, A, B``.

    Parameters
    ----------
    axis : ServoAxis
        The plant.
    zeta : float
        Damping ratio of the reduced position loop.
    phase_lag : float
        Steady-state ramp phase lag ``φss`` [s].
    slave_period : float
        ΔT [s].
    method : {"forward_difference", "tustin"}
        Discretisation of ``F(s)``.

    Returns
    -------
    UbcFilter

    Examples
    --------
    Table 4.4 of the thesis (ζ = 1, φss = 3 ms, ΔT = 0.5 ms):

    >>> from axislab.contour import ServoAxis
    >>> ax = ServoAxis(0.2967, 0.9636e-3, 13.6136, 0.047, 636.6198, 10.0, 0.0049)
    >>> f = design_filter(ax, zeta=1.0, phase_lag=3e-3, slave_period=0.5e-3)
    >>> round(f.Kp, 2), round(f.A, 3), round(f.B, 4), round(f.omega_n, 2)
    (33.99, 0.901, -0.3333, 666.67)
    """
    zeta = v.positive("zeta", zeta)
    phase_lag = v.positive("phase_lag", phase_lag)
    T = v.positive("slave_period", slave_period)
    if method not in METHODS:
        raise InputError("method", method, "one of " + ", ".join(METHODS))
    plant = axis.dac_gain * axis.amplifier_gain * axis.torque_constant * axis.encoder_gain / axis.inertia
    a = axis.tach_gain * axis.amplifier_gain * axis.torque_constant / axis.inertia      # eq 3.20
    try:
        K = 4.0 / plant * (zeta / phase_lag) ** 2                                      # eq 3.25
        b = 2.0 * zeta * math.sqrt(K * plant)                                          # eq 3.26
        wn = b / (2.0 * zeta)                                                          # eq 3.27
    except (OverflowError, ZeroDivisionError):
        K = b = wn = math.nan
    if not all(math.isfinite(x) and x > 0 for x in (plant, a, K, b, wn)):
        # ζ/φss so large or small that the filter's gain is not a finite positive number.
        raise InputError("phase_lag", phase_lag, f"a ramp lag that gives a finite filter with zeta = {zeta:g} "
                         f"(eqs 3.25-3.27: K = 4 Je/(Kd Ka Kt Ke) (zeta/phase_lag)^2 = {K:.3g})")
    if method == "forward_difference":                                                 # eq 3.4
        Kp, A, B = K, 1.0 - a * T, b * T - 1.0
    else:                                                                              # param.m, Tustin
        A = (2.0 - a * T) / (2.0 + a * T)
        B = (b * T - 2.0) / (b * T + 2.0)
        Kp = K * (2.0 + a * T) / (2.0 + b * T)
    return UbcFilter(K, a, b, Kp, A, B, wn, zeta, T, method)


def ramp_lag_from_loop(filt, axis):
    """Ramp lag [s] from the open loop's velocity constant, ``1/Kv`` with ``Kv = lim (z-1) L(z)/T``.

    An independent check of :meth:`UbcFilter.ramp_lag_z` through python-control's ZOH transform.
    """
    L = filt.loop_transfer_function(axis)
    num, den = np.ravel(L.num[0][0]), np.ravel(L.den[0][0])
    q, r = np.polydiv(den, [1.0, -1.0])
    if abs(r[-1]) > 1e-9 * np.max(np.abs(den)):
        raise InputError("loop", L, "a type-1 loop with one pole at z = 1")
    return filt.slave_period * np.polyval(q, 1.0) / np.polyval(num, 1.0)
