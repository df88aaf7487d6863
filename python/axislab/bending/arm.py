"""The bender arm under the servo card's PD filter (Oei 1996, sections 4.3-4.4).

The plant is eq 2.24 (the identified model of motor and arm), the controller eq 4.7 with the thesis's
``Kp = 2000, Kd = 25000`` at ``T = 1e-4 s``, both run in the core. Two scalings of the filter's output
into the plant's input are offered:

- ``"linear"`` (default): the thesis's own analysis, eq 4.7 applied to P(s) in rad/V directly: the
  error in radians, the output in volts, no quantisation and no saturation. This is the model behind
  Figs 4.3-4.9, so its numbers can be set beside the thesis's.
- ``"card"``: the card as built: whole encoder counts (``counts_per_revolution``), integer gains,
  16-bit saturation of the output, the output times ``output_scale`` volts per count. The default
  ``output_scale = 2π/8000`` keeps the thesis's loop gain (counts per radian × volts per count = 1), so
  that the only differences from ``"linear"`` are the card's quantisation and saturation (±25.7 V).

The move from the part's angle to the commanded one is a step, the half-sine of section 4.3, the
trapezoid of section 4.4 (41.95 rad/s², 7.34 rad/s), or an S-curve, optionally convolved with an input
shaper. The default is the trapezoid convolved with a ZV shaper tuned to the closed loop's dominant
mode (6.84 Hz, ζ = 0.146 for the thesis's gains, computed by :meth:`BenderArm.closed_loop_mode`). The
plain trapezoid overshoots by 1.3 % in this model, and a gripped part is bent to the farthest angle the
arm reaches: up to 1.2° past the command on the last bends of a 45° sequence, enough to overshoot the
±0.5° tolerance. With the shaper the arm stops within 0.03° of the command, never past it.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from axislab.design import sampled
from axislab.design.plants import oei_bender_plant
from axislab.design.servo_card import ServoCardFilter
from axislab.exceptions import InputError
from axislab.motion import profiles, shapers

MOVES = ("trapezoid", "half_sine", "step", "s_curve")
SHAPERS = {"zv": shapers.zv, "zvd": shapers.zvd, "ei": shapers.ei}


@dataclasses.dataclass(frozen=True)
class ArmMove:
    """One simulated move: the arm's angle against time, and what the gripped part saw."""

    time: np.ndarray
    angle: np.ndarray
    reference: np.ndarray
    start: float
    target: float
    duration: float
    status: str

    @property
    def peak(self):
        """The largest angle the arm reached [deg] (the part is bent to this while gripped)."""
        return float(np.max(self.angle)) if self.target >= self.start else float(np.min(self.angle))

    @property
    def final(self):
        """The arm's angle at the end of the move [deg]."""
        return float(self.angle[-1])

    def step_info(self):
        """Rise, overshoot [%] of the move's size, settling and steady-state error [deg]."""
        return sampled.step_info(self.time, self.angle - self.start, self.target - self.start)

    def reach_time(self, fraction=1.0):
        """The first time the arm reaches ``fraction`` of the move [s], or ``None``."""
        size = self.target - self.start
        i = np.flatnonzero((self.angle - self.start) * np.sign(size) >= fraction * abs(size) - 1e-12)
        return float(self.time[i[0]]) if len(i) else None


@dataclasses.dataclass(frozen=True)
class BenderArm:
    """The arm, its controller and its move shape.

    Examples
    --------
    >>> m = BenderArm(shaper=None).move(0.0, 90.0)          # the thesis's trapezoid alone
    >>> round(m.reach_time(), 2), round(m.step_info()["overshoot_percent"], 1)
    (0.37, 1.3)
    >>> m = BenderArm().move(0.0, 90.0)                     # with the ZV shaper on the 6.84 Hz mode
    >>> round(m.peak, 2), round(m.step_info()["overshoot_percent"], 1)
    (89.97, 0.0)
    """

    kp: int = 2000
    kd: int = 25000
    period: float = 1e-4
    mode: str = "linear"
    counts_per_revolution: int = 8000
    output_scale: float = 2 * math.pi / 8000
    move_kind: str = "trapezoid"
    acceleration: float = 41.95
    speed: float = 7.34
    jerk: float = 2000.0
    half_sine_frequency: float = 1.375
    shaper: str | None = "zv"
    shaper_frequency: float | None = None
    shaper_damping: float | None = None
    settle_time: float = 0.15

    def __post_init__(self):
        if self.mode not in ("linear", "card"):
            raise InputError("mode", self.mode, "'linear' or 'card'")
        if self.move_kind not in MOVES:
            raise InputError("move", self.move_kind, "one of " + ", ".join(MOVES))
        if self.shaper is not None and self.shaper not in SHAPERS:
            raise InputError("shaper", self.shaper, "one of " + ", ".join(SHAPERS) + " or none")
        ServoCardFilter(kp=self.kp, kd=self.kd)  # validates the gains as the card would
        for key in ("period", "acceleration", "speed", "jerk", "half_sine_frequency", "settle_time"):
            if not getattr(self, key) > 0:
                raise InputError(key, getattr(self, key), "a number > 0")
        for key in ("shaper_frequency", "shaper_damping"):
            v = getattr(self, key)
            if v is not None and not (v > 0 if key == "shaper_frequency" else 0 <= v < 1):
                raise InputError(key, v, "a frequency > 0 [Hz]" if key == "shaper_frequency" else "ζ in [0, 1)")

    def closed_loop_mode(self):
        """``(frequency [Hz], ζ)`` of the closed loop's least damped pole pair (eq 2.24 under eq 4.7,
        ZOH at the card's period, unity scaling): the mode a shaper should cancel."""
        mode = _closed_loop_mode(self.kp, self.kd, self.period)
        if mode is None:
            raise InputError("shaper", self.shaper, "a closed loop with an oscillating mode to shape")
        return mode

    def profile(self, distance):
        """The move of ``distance`` radians as a :class:`axislab.motion.profiles.Profile`."""
        T = self.period
        if self.move_kind == "trapezoid":
            p = profiles.trapezoid(distance, self.acceleration, self.speed, T)
        elif self.move_kind == "s_curve":
            p = profiles.s_curve(distance, self.acceleration, self.speed, self.jerk, T)
        elif self.move_kind == "half_sine":
            p = profiles.half_sine(distance, T, frequency=self.half_sine_frequency)
        else:
            p = profiles.step(distance, T, T)
        if self.shaper:
            f, z = self.closed_loop_mode()
            f = f if self.shaper_frequency is None else self.shaper_frequency
            z = z if self.shaper_damping is None else self.shaper_damping
            p = profiles.shape(p, SHAPERS[self.shaper](f, z))
        return p

    def _controller(self):
        if self.mode == "linear":
            return sampled.filter_controller(ServoCardFilter(kp=self.kp, kd=self.kd).tf(self.period))
        cpu = self.counts_per_revolution / (2 * math.pi)
        return sampled.card_controller(self.kp, 0, self.kd, 0, cpu, self.output_scale)

    def _matrices(self):
        return _bender_zoh(self.period)

    def move(self, start, target):
        """Simulate the move from ``start`` to ``target`` degrees; returns an :class:`ArmMove`."""
        distance = math.radians(target - start)
        p = self.profile(distance)
        extra = int(round(self.settle_time / self.period))
        ref = np.concatenate([np.asarray(p.position, float), np.full(extra, float(p.position[-1]))])
        r = sampled.run_discrete(self._matrices(), self._controller(), ref, self.period)
        return ArmMove(time=r.time, angle=start + np.degrees(r.output), reference=start + np.degrees(ref[:len(r.output)]),
                       start=float(start), target=float(target), duration=float(len(ref) * self.period),
                       status=r.status)


@functools.lru_cache(maxsize=16)
def _bender_zoh(period):
    """Eq 2.24 discretised by ZOH at ``period``: shared by every move of every arm."""
    return sampled.zoh_matrices(oei_bender_plant(), period)


@functools.lru_cache(maxsize=16)
def _closed_loop_mode(kp, kd, period):
    """``(Hz, ζ)`` of the least damped pair of eq 2.24 under eq 4.7, or None if nothing oscillates."""
    import control

    P = control.sample_system(oei_bender_plant(), period, "zoh")
    cl = control.feedback(ServoCardFilter(kp=kp, kd=kd).tf(period) * P, 1)
    s = np.log(cl.poles().astype(complex)) / period
    osc = [p for p in s if p.imag > 1e-6]
    if not osc:
        return None
    p = min(osc, key=lambda z: -z.real / abs(z))
    return float(abs(p)) / (2 * math.pi), float(-p.real / abs(p))
