"""The hybrid actuator's digital controller (Pasch 1984, section 6.1, appendix iii).

Full state feedback ``1 + Kv s + Ka s²`` realised by backward differences (eq ii3) at 500 Hz, gains from
the root choice ``s³ + Aωs² + Bω²s + ω³`` through eqs 50-52 (A = B = 3 by default, the thesis's
choice for robustness), a proportional gain whose sign follows the direction of motion (section 6.1; or,
as an option, the direction to the set point), a position-hold
mode inside an error band (air off, holding current on the brake) and an 8-bit D/A with bias 128.
"""

from __future__ import annotations

import dataclasses

from axislab.actuators._checks import flag, non_negative, positive
from axislab.design import sample_rate
from axislab.exceptions import InputError


#: How the controller chooses its direction (``DigitalController.gain_sign``).
GAIN_SIGNS = ("motion", "set_point", "fixed")


@dataclasses.dataclass(frozen=True)
class DigitalController:
    """The controller of appendix iii with gains from the root choice.

    Parameters
    ----------
    A, B : float
        eq 28's coefficients.
    omega : float
        eq 28's ω [rad/s]: 64 rad/s is the thesis's 10 Hz cutoff.
    period : float
        Sample period [s] (2 ms: 500 Hz).
    hold_band : float
        Half-width of the position-hold band [counts]; 0 disables it.
    hold_current : float, optional
        Brake current while holding [A]; full braking by default.
    bias : float
        The D/A bias (128 in the listing).
    quantize : bool
        Whole encoder counts and whole D/A steps (the machine); ``False`` for the linearised model,
        which keeps only the D/A's 0..255 range.
    gain_sign : {"motion", "set_point", "fixed"}
        The direction that sets the proportional gain's sign, the valve and the analog loop's sense.
        ``"motion"`` (section 6.1: "the sign of the proportional gain changes depending upon the
        direction of motion of the device"): the sign of the encoder's last difference, and the
        direction to the set point while the encoder does not move. ``"set_point"``: the direction to
        the set point every sample (it reverses valve, gain and brake as soon as the shaft overshoots).
        ``"fixed"``: the first sample's direction, never changed (the linearised loop of Fig 26).

    Examples
    --------
    >>> from axislab.actuators.hybrid import HybridActuator
    >>> K, Kv, Ka = DigitalController().gains(HybridActuator.pasch())
    >>> round(K, 3), round(Kv, 4), round(Ka, 6)
    (0.744, 0.0455, 0.000704)
    """

    A: float = 3.0
    B: float = 3.0
    omega: float = 64.0
    period: float = 2e-3
    hold_band: float = 0.0
    hold_current: float | None = None
    bias: float = 128.0
    quantize: bool = True
    gain_sign: str = "motion"

    def __post_init__(self):
        for key in ("A", "B", "omega", "period"):
            object.__setattr__(self, key, positive(key, getattr(self, key)))
        object.__setattr__(self, "hold_band", non_negative("hold_band", self.hold_band))
        if self.hold_current is not None:
            object.__setattr__(self, "hold_current", non_negative("hold_current", self.hold_current))
        bias = non_negative("bias", self.bias)
        if bias > 255:
            raise InputError("bias", bias, "a D/A bias within the 8-bit range 0..255")
        object.__setattr__(self, "bias", bias)
        object.__setattr__(self, "quantize", flag("quantize", self.quantize))
        if self.gain_sign not in GAIN_SIGNS:
            raise InputError("gain_sign", self.gain_sign, "one of " + ", ".join(repr(g) for g in GAIN_SIGNS))

    def linearised(self):
        """The controller as the linearised loop of Fig 26 runs it: exact encoder and D/A (only the D/A's
        0..255 range is left), no hold mode and a direction that never changes (``gain_sign="fixed"``),
        so that neither the valve nor the brake reverses as the set point is crossed.

        Examples
        --------
        >>> c = DigitalController(hold_band=3).linearised()
        >>> c.quantize, c.hold_band, c.gain_sign
        (False, 0.0, 'fixed')
        """
        return dataclasses.replace(self, quantize=False, hold_band=0.0, gain_sign="fixed")

    def gains(self, actuator):
        """``(K, Kv, Ka)``: eq 50 (corrected: ω³ = K Kc Ke ωn²) and eqs 51-52 for ``actuator``'s
        linearised loop (Kc counts/rad, Ke rad/s per D/A count, the velocity servo's ωn and ζ)."""
        kc, ke = actuator.counts_per_radian, actuator.velocity_per_count
        wn, z = actuator.natural_frequency, actuator.damping_ratio
        K = sample_rate.loop_gain_for_bandwidth(self.omega, kc, ke, wn)
        g = sample_rate.state_feedback_gains(K, kc, ke, wn, z, A=self.A, B=self.B)
        return K, g.Kv, g.Ka

    def core_spec(self, actuator, *, substeps=20, speed_limit=1e4, start_holding=False):
        """The dict the core's ``hybrid_actuator`` takes: YG, the listing's G0, G1, G2 (it computes
        ``G0 X0 - G1 X1 + G2 X2``, so G1 is eq ii3's middle coefficient negated), bias, hold mode."""
        K, kv, ka = self.gains(actuator)
        c0, c1, c2 = sample_rate.difference_coefficients(kv, ka, self.period)
        hold = actuator.brake.max_current if self.hold_current is None else self.hold_current
        return {"gain": K, "g0": c0, "g1": -c1, "g2": c2, "bias": self.bias, "hold_band": self.hold_band,
                "hold_current": hold, "counts_per_radian": actuator.counts_per_radian,
                "quantize": bool(self.quantize), "start_holding": bool(start_holding), "gain_sign": self.gain_sign,
                "period": self.period,
                "substeps": int(substeps), "speed_limit": float(speed_limit)}
