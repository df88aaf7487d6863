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

from axislab.bending._checks import finite, positive, whole
from axislab.design import sampled
from axislab.design.plants import oei_bender_plant
from axislab.design.servo_card import MAX_GAIN, ServoCardFilter
from axislab.exceptions import InputError
from axislab.motion import profiles, shapers
from axislab.results import Result
from axislab.tables import fixed, general, text_table

MOVES = ("trapezoid", "half_sine", "step", "s_curve")
SHAPERS = {"zv": shapers.zv, "zvd": shapers.zvd, "ei": shapers.ei}
#: The longest card period taken [s] (the thesis's card runs at 0.1 ms).
MAX_PERIOD = 0.01
#: Most samples one move may take (100 s at the card's 10 kHz): a longer one is refused before it runs.
MAX_MOVE_SAMPLES = 1_000_000

MOVE_COLUMNS = [
    ("move", "name", str),
    ("reaches target [s]", "reach_time_s", general(4)),
    ("reaches 99 % [s]", "reach_99_time_s", general(4)),
    ("overshoot [%]", "overshoot_percent", general(3)),
    ("settling [s]", "settling_time_s", general(4)),
    ("peak [deg]", "peak_deg", fixed(2)),
    ("final [deg]", "final_deg", fixed(2)),
    ("status", "status", str),
]


def _step_metric(info, name):
    """``name`` of :func:`axislab.design.sampled.step_info`'s dict, with or without a unit suffix."""
    for key, value in info.items():
        if key == name or key.startswith(name + "_"):
            return value
    return None


@dataclasses.dataclass(frozen=True, eq=False)
class ArmMove(Result):
    """One simulated move: the arm's angle against time, and what the gripped part saw.

    Attributes
    ----------
    time : ndarray
        [s], one sample per card period.
    angle, reference : ndarray
        The arm's angle and the move it was given [deg].
    start, target : float
        [deg].
    duration : float
        The move and its settling [s].
    status : str
        ``"ok"``, or ``"diverged"`` if the loop left its bound (then the arrays stop there).
    label : str
        The move's name in tables and file names.
    """

    time: np.ndarray
    angle: np.ndarray
    reference: np.ndarray
    start: float
    target: float
    duration: float
    status: str
    label: str = "move"

    @property
    def name(self):
        """The label."""
        return self.label

    @property
    def peak(self):
        """The farthest angle the arm reached in the move's direction [deg] (the part is bent to this
        while gripped)."""
        return float(np.max(self.angle)) if self.target >= self.start else float(np.min(self.angle))

    @property
    def final(self):
        """The arm's angle at the end of the move [deg]."""
        return float(self.angle[-1])

    def step_info(self):
        """Rise time [s], overshoot [%] of the move's size, settling time [s] (2 % band) and
        steady-state error [deg], from :func:`axislab.design.sampled.step_info`."""
        info = sampled.step_info(self.time, self.angle - self.start, self.target - self.start)
        return {"rise_time_s": _step_metric(info, "rise_time"),
                "overshoot_percent": _step_metric(info, "overshoot_percent"),
                "settling_time_s": _step_metric(info, "settling_time"),
                "steady_state_error_deg": _step_metric(info, "steady_state_error")}

    def reach_time(self, fraction=1.0):
        """The first time the arm reaches ``fraction`` of the move [s], or ``None``."""
        fraction = finite("fraction", fraction)
        size = self.target - self.start
        i = np.flatnonzero((self.angle - self.start) * np.sign(size) >= fraction * abs(size) - 1e-12)
        return float(self.time[i[0]]) if len(i) else None

    def to_dict(self):
        """``name`` (the label), ``status``, ``start_deg``, ``target_deg``, ``duration_s``, ``reach_time_s`` (first
        at the target; ``None`` if never), ``reach_99_time_s``, ``peak_deg``, ``final_deg``,
        ``rise_time_s`` (10-90 %), ``overshoot_percent``, ``settling_time_s`` (2 % band; ``None`` if
        still outside it at the end), ``steady_state_error_deg``, ``samples``."""
        return {"name": self.label, "status": self.status, "start_deg": self.start, "target_deg": self.target,
                "duration_s": self.duration, "reach_time_s": self.reach_time(),
                "reach_99_time_s": self.reach_time(0.99), "peak_deg": self.peak, "final_deg": self.final,
                **self.step_info(), "samples": int(len(self.time))}

    def table(self):
        """The move as a one-row table."""
        return text_table([self.to_dict()], MOVE_COLUMNS, left=1)

    def draw(self, ax, label=None):
        """Draw the arm's angle and the move against time on the axes ``ax``."""
        ax.plot(self.time, self.angle, label=label or "arm")
        ax.plot(self.time, self.reference, ":", color="0.4", lw=0.8, label=None if label else "move")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("angle [deg]")
        ax.grid(True, alpha=0.3)

    def figures(self):
        """``{"angle": Figure}``: the arm's angle and its move against time."""
        from axislab import plot

        fig = plot.figure()
        ax = fig.add_subplot()
        self.draw(ax)
        ax.axhline(self.target, ls=":", color="0.3", lw=0.8)
        reach = self.reach_time()
        ax.set_title(f"{self.label}: {self.start:.4g}° to {self.target:.4g}°"
                     + (f", at the target after {reach:.3f} s" if reach is not None else ""))
        ax.legend(fontsize=8)
        return {"angle": fig}

    def timeseries(self):
        """``time_s``, ``angle_deg`` (the arm) and ``reference_deg`` (the move), one row per period."""
        return {"time_s": self.time, "angle_deg": self.angle, "reference_deg": self.reference}


@dataclasses.dataclass(frozen=True)
class BenderArm:
    """The arm, its controller and its move shape.

    Every field is checked on construction; a move that would take more than
    :data:`MAX_MOVE_SAMPLES` samples is refused before it is simulated.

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
        def choice(key, value, allowed, none_ok=False):
            if (value is None and none_ok) or (isinstance(value, str) and value in allowed):
                return
            raise InputError(key, value, "one of " + ", ".join(allowed) + (" or None" if none_ok else ""))

        choice("mode", self.mode, ("linear", "card"))
        choice("move", self.move_kind, MOVES)
        choice("shaper", self.shaper, tuple(SHAPERS), none_ok=True)
        for key in ("kp", "kd"):
            object.__setattr__(self, key, whole(key, getattr(self, key), 0, MAX_GAIN))
        ServoCardFilter(kp=self.kp, kd=self.kd)  # validates the gains as the card would
        object.__setattr__(self, "counts_per_revolution",
                           whole("counts_per_revolution", self.counts_per_revolution, 1, 2**31 - 1))
        for key in ("period", "output_scale", "acceleration", "speed", "jerk", "half_sine_frequency",
                    "settle_time"):
            object.__setattr__(self, key, positive(key, getattr(self, key)))
        if self.period > MAX_PERIOD:
            raise InputError("period", self.period, f"a card period of at most {MAX_PERIOD:g} s")
        if self.shaper_frequency is not None:
            object.__setattr__(self, "shaper_frequency", positive("shaper_frequency", self.shaper_frequency))
        if self.shaper_damping is not None:
            z = finite("shaper_damping", self.shaper_damping)
            if not 0 <= z < 1:
                raise InputError("shaper_damping", z, "ζ in [0, 1)")
            object.__setattr__(self, "shaper_damping", z)

    def closed_loop_mode(self):
        """``(frequency [Hz], ζ)`` of the closed loop's least damped pole pair (eq 2.24 under eq 4.7,
        ZOH at the card's period, unity scaling): the mode a shaper should cancel."""
        mode = _closed_loop_mode(self.kp, self.kd, self.period)
        if mode is None:
            raise InputError("shaper", self.shaper, "a closed loop with an oscillating mode to shape")
        return mode

    def _shaper_mode(self):
        """The mode the shaper is designed for: the closed loop's, or the fields that override it."""
        if self.shaper_frequency is not None and self.shaper_damping is not None:
            return self.shaper_frequency, self.shaper_damping
        f, z = self.closed_loop_mode()
        if z < 0 and self.shaper_damping is None:
            raise InputError("shaper", self.shaper, f"a stable closed loop to shape (Kp = {self.kp}, Kd = {self.kd} "
                                                    f"at T = {self.period:g} s has a growing mode, ζ = {z:.3g}); "
                                                    "use shaper none")
        return (f if self.shaper_frequency is None else self.shaper_frequency,
                z if self.shaper_damping is None else self.shaper_damping)

    def _shaper(self):
        return _shaper_for(self.shaper, *self._shaper_mode())

    def _profile_duration(self, distance):
        """The unshaped move's duration [s] for ``distance`` radians (closed form, an upper bound for the
        S-curve)."""
        d, a, v = abs(distance), self.acceleration, self.speed
        if self.move_kind == "trapezoid":
            return 2 * math.sqrt(d / a) if v * v / a > d else v / a + d / v
        if self.move_kind == "s_curve":
            return d / v + v / a + a / self.jerk
        if self.move_kind == "half_sine":
            return 0.5 / self.half_sine_frequency
        return self.period

    def samples_for(self, distance_deg=180.0):
        """How many samples a move of ``distance_deg`` degrees takes: the move, the shaper's delay and the
        settling, each rounded up (a float, so that an absurd arm gives a large number, not an error)."""
        d = math.radians(finite("distance_deg", distance_deg))
        duration = self._profile_duration(d) + self.settle_time
        if self.shaper and duration / self.period <= MAX_MOVE_SAMPLES:
            duration += self._shaper().duration
        return duration / self.period + 3.0

    def _check_samples(self, distance_deg):
        n = self.samples_for(distance_deg)
        if not n <= MAX_MOVE_SAMPLES:
            raise InputError("period", self.period,
                             f"a move of at most {MAX_MOVE_SAMPLES} samples (this arm's {abs(distance_deg):.4g}° "
                             f"move would take {n:.4g}: check period, speed, acceleration, settle_time)")

    def profile(self, distance):
        """The move of ``distance`` radians as a :class:`axislab.motion.profiles.Profile`."""
        distance = finite("distance", distance)
        self._check_samples(math.degrees(distance))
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
            p = profiles.shape(p, self._shaper())
        return p

    def _controller(self):
        if self.mode == "linear":
            return dict(_linear_controller(self.kp, self.kd, self.period))
        cpu = self.counts_per_revolution / (2 * math.pi)
        return sampled.card_controller(self.kp, 0, self.kd, 0, cpu, self.output_scale)

    def _matrices(self):
        return _bender_zoh(self.period)

    def run(self, reference):
        """Run the loop on ``reference`` (radians, one sample per period): the core's loop response."""
        return sampled.run_discrete(self._matrices(), self._controller(), reference, self.period)

    def move(self, start, target, *, label="move"):
        """Simulate the move from ``start`` to ``target`` degrees; returns an :class:`ArmMove`."""
        start, target = finite("start", start), finite("target", target)
        distance = math.radians(target - start)
        p = self.profile(distance)
        extra = int(round(self.settle_time / self.period))
        ref = np.concatenate([np.asarray(p.position, float), np.full(extra, float(p.position[-1]))])
        r = self.run(ref)
        return ArmMove(time=r.time, angle=start + np.degrees(r.output),
                       reference=start + np.degrees(ref[:len(r.output)]), start=start, target=target,
                       duration=float(len(ref) * self.period), status=r.status, label=str(label))


@functools.lru_cache(maxsize=64)
def _shaper_for(kind, frequency, damping):
    """The shaper of ``kind`` for a mode (immutable, so shared by every move of every arm)."""
    return SHAPERS[kind](frequency, damping)


@functools.lru_cache(maxsize=16)
def _linear_controller(kp, kd, period):
    """Eq 4.7's filter as the core's controller spec (shared by every move; the core does not modify it)."""
    return sampled.filter_controller(ServoCardFilter(kp=kp, kd=kd).tf(period))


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
    z = cl.poles().astype(complex)
    z = z[np.abs(z) > 1e-300]  # a pole at the origin is a pure delay, no mode
    s = np.log(z) / period
    osc = [p for p in s if np.isfinite(p) and p.imag > 1e-6]
    if not osc:
        return None
    p = min(osc, key=lambda z: -z.real / abs(z))
    return float(abs(p)) / (2 * math.pi), float(-p.real / abs(p))
