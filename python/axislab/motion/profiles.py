"""Sampled move profiles, computed in the compiled core (``axislab-core``'s ``profile`` module).

Every profile starts at rest at 0 at ``t = 0``, is sampled every ``period`` and evaluated in closed
form at each sample, so that it ends exactly on its distance: the step, the half-sine and the
trapezoidal velocity profile of Oei (1996, sections 4.3-4.4) and the jerk-limited
S-curve. :func:`shape` convolves a profile with an input shaper (:mod:`axislab.motion.shapers`).
"""

from __future__ import annotations

import dataclasses
import math
import types

import numpy as np

from axislab import _core, plot
from axislab.exceptions import InputError
from axislab._validate import finite, non_negative, positive

#: Most samples a profile (or a shaped profile) may have: 80 MB per array. Longer ones are refused
#: before anything is computed, with the number they would need.
MAX_SAMPLES = 10_000_000


def _core_call(function, *args):
    """Call the core, turning its ``ValueError`` (``name = value: expected ...``) into InputError."""
    try:
        return function(*args)
    except ValueError as e:
        raise InputError.from_core(e) from None


def _budget(duration, period, key="period"):
    """Refuse a record of ``duration`` at ``period`` longer than :data:`MAX_SAMPLES` samples."""
    q = duration / period
    if not q < MAX_SAMPLES:
        raise InputError(key, period if key == "period" else duration,
                         f"a move of at most {MAX_SAMPLES} samples (this one needs {q:.4g}: "
                         f"{duration:.4g} s at {period:.4g} s)")
    return q


def _samples(duration, period, key="period"):
    """Samples from 0 up to the first at or after ``duration`` (on the grid within 1e-9 of a period)."""
    q = _budget(duration, period, key)
    n = round(q) if abs(q - round(q)) <= 1e-9 * max(1.0, q) else math.ceil(q)
    return int(n) + 1


@dataclasses.dataclass(frozen=True)
class Profile:
    """A sampled reference move.

    Attributes
    ----------
    time : ndarray
        Sample instants ``k * period`` [s], from 0.
    position : ndarray
        Position at each sample (the move's unit: rad, m, ...).
    velocity : ndarray
        Velocity at each sample (unit per second).
    period : float
        Sample period [s].
    kind : str
        ``"step"``, ``"half_sine"``, ``"trapezoid"``, ``"s_curve"``, or ``"<kind>+<shaper>"`` after
        :func:`shape`.
    parameters : mapping
        The arguments that made it (read-only).

    Examples
    --------
    >>> p = trapezoid(1.0, acceleration=2.0, speed=1.0, period=0.01)
    >>> p.duration, p.final, p.kind
    (1.5, 1.0, 'trapezoid')
    """

    time: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    period: float
    kind: str
    parameters: types.MappingProxyType

    @property
    def duration(self):
        """Time of the last sample [s] (the move's end, rounded up to the sample grid).

        Examples
        --------
        >>> step(1.0, period=0.1, duration=0.5).duration
        0.5
        """
        return float(self.time[-1])

    @property
    def final(self):
        """Position at the last sample: the distance of the move.

        Examples
        --------
        >>> s_curve(-2.0, acceleration=1.0, speed=1.0, jerk=5.0, period=0.01).final
        -2.0
        """
        return float(self.position[-1])

    def draw(self, ax, label=None):
        """Draw the position against time on the axes ``ax``."""
        ax.plot(self.time, self.position, label=label or self.kind)

    def figures(self):
        """``{"profile": Figure}``: position and velocity against time.

        Examples
        --------
        >>> fig = half_sine(1.0, 1e-3, frequency=1.375).figures()["profile"]
        >>> [a.get_ylabel() for a in fig.axes]
        ['position', 'velocity']
        """
        fig = plot.figure()
        top, bottom = fig.subplots(2, 1, sharex=True)
        top.plot(self.time, self.position, label=self.kind)
        bottom.plot(self.time, self.velocity, label=self.kind)
        top.set_ylabel("position")
        bottom.set_ylabel("velocity")
        bottom.set_xlabel("time [s]")
        for a in (top, bottom):
            a.grid(True, alpha=0.3)
        top.legend()
        return {"profile": fig}

    def plot(self):
        """The figures of :meth:`figures` as a list."""
        return list(self.figures().values())


def _profile(arrays, period, kind, **parameters):
    position, velocity = arrays
    return Profile(np.arange(len(position)) * period, position, velocity, period, kind,
                   types.MappingProxyType(parameters))


def step(distance, period, duration):
    """The position step: ``distance`` at every sample from ``t = 0`` (rest at 0 before).

    Parameters
    ----------
    distance : float
        Height of the step.
    period : float
        Sample period [s].
    duration : float
        Length of the record [s] (>= 0); the last sample is the first at or after it.

    Returns
    -------
    Profile
        The velocity is the backward difference from the rest before ``t = 0``: ``distance/period``
        at the first sample, zero after.

    Examples
    --------
    >>> p = step(2.0, period=0.5, duration=1.0)
    >>> p.position.tolist(), p.velocity.tolist()
    ([2.0, 2.0, 2.0], [4.0, 0.0, 0.0])
    """
    distance, period = finite("distance", distance), positive("period", period)
    duration = non_negative("duration", duration)
    return _profile(_core_call(_core.profile_step, distance, period, _samples(duration, period, "duration")), period,
                    "step", distance=distance, duration=duration)


def half_sine(distance, period, *, rise_time=None, frequency=None, duration=None):
    """Half a period of a sinusoid with a DC offset (Oei 1996 section 4.3, Figure 4.7).

    ``x(t) = distance·(1 − cos(π t / rise_time))/2`` for ``t < rise_time``, then ``distance``.

    Parameters
    ----------
    distance : float
        Final position.
    period : float
        Sample period [s].
    rise_time : float, optional
        Time to reach ``distance`` [s]; give this or ``frequency``.
    frequency : float, optional
        Frequency [Hz] of the sinusoid: ``rise_time = 1/(2 frequency)`` (Oei's 1.375 Hz gives 0.3636 s).
    duration : float, optional
        Length of the record [s], at least ``rise_time``; by default the first sample at or after
        ``rise_time``.

    Returns
    -------
    Profile

    Examples
    --------
    Oei's 1.375 Hz input at 10⁻⁴ s: samples 1 to 3636 lie inside the rise (``n_rise = 3636``).

    >>> p = half_sine(1.0, 1e-4, frequency=1.375)
    >>> int(np.count_nonzero((p.position > 0) & (p.position < 1))), len(p.time), p.final
    (3636, 3638, 1.0)
    """
    distance, period = finite("distance", distance), positive("period", period)
    if (rise_time is None) == (frequency is None):
        raise InputError("rise_time", rise_time, "exactly one of rise_time or frequency")
    if frequency is not None:
        frequency = positive("frequency", frequency)
        rise_time = 1.0 / (2.0 * frequency)
    rise_time = positive("rise_time", rise_time)
    if duration is None:
        duration = rise_time
    else:
        duration = finite("duration", duration)
        if duration < rise_time:
            raise InputError("duration", duration, f"a duration >= rise_time = {rise_time!r}")
    arrays = _core_call(_core.profile_half_sine, distance, rise_time, period, _samples(duration, period, "duration"))
    return _profile(arrays, period, "half_sine", distance=distance, rise_time=rise_time, duration=duration)


def trapezoid(distance, acceleration, speed, period):
    """The trapezoidal velocity profile of Oei 1996 section 4.4 (Figure 4.8).

    Accelerate at ``acceleration`` to ``speed``, cruise, decelerate at ``acceleration``; a triangle
    with peak speed ``√(a |d|)`` when ``speed²/acceleration > |distance|``. The duration is
    ``v/a + |d|/v`` (``2√(|d|/a)`` for the triangle); the samples run to the first at or after it,
    which is exactly ``distance``. Negative distances move backwards.

    Parameters
    ----------
    distance : float
        Length of the move (signed).
    acceleration : float
        Acceleration and deceleration (> 0).
    speed : float
        Cruise speed (> 0).
    period : float
        Sample period [s].

    Returns
    -------
    Profile

    Examples
    --------
    Oei's profile: 90° at a = 41.95 rad/s², v = 7.34 rad/s, sampled at 10⁻⁴ s.

    >>> p = trapezoid(np.pi / 2, 41.95, 7.34, 1e-4)
    >>> round(7.34 / 41.95 + (np.pi / 2) / 7.34, 5), round(p.duration, 4), p.final == np.pi / 2
    (0.38898, 0.389, True)
    """
    distance = finite("distance", distance)
    acceleration, speed = positive("acceleration", acceleration), positive("speed", speed)
    period = positive("period", period)
    d = abs(distance)
    _budget(2 * math.sqrt(d / acceleration) if speed * speed / acceleration > d else speed / acceleration + d / speed,
            period)
    arrays = _core_call(_core.profile_trapezoid, distance, acceleration, speed, period)
    return _profile(arrays, period, "trapezoid", distance=distance, acceleration=acceleration, speed=speed)


def s_curve(distance, acceleration, speed, jerk, period):
    """The jerk-limited seven-phase profile (jerk ±``jerk`` up to ``acceleration``, cruise at ``speed``).

    When ``speed·jerk < acceleration²`` the acceleration pulses are triangles that never reach
    ``acceleration``; when the distance is too short for ``speed`` the cruise vanishes and the peak
    speed is the one whose ramps cover ``|distance|``. Positions are exact per phase and the
    deceleration mirrors the acceleration, so the profile ends exactly on ``distance``.

    Parameters
    ----------
    distance : float
        Length of the move (signed).
    acceleration, speed, jerk : float
        Limits (> 0).
    period : float
        Sample period [s].

    Returns
    -------
    Profile

    Examples
    --------
    >>> p = s_curve(1.0, acceleration=2.0, speed=1.0, jerk=20.0, period=1e-3)
    >>> p.final, round(p.duration, 3), float(p.velocity.max())
    (1.0, 1.6, 1.0)
    """
    distance = finite("distance", distance)
    acceleration, speed = positive("acceleration", acceleration), positive("speed", speed)
    jerk, period = positive("jerk", jerk), positive("period", period)
    # An upper bound of the duration: the ramps take at most v/a + a/j, the cruise at most |d|/v.
    _budget(abs(distance) / speed + speed / acceleration + acceleration / jerk, period)
    arrays = _core_call(_core.profile_s_curve, distance, acceleration, speed, jerk, period)
    return _profile(arrays, period, "s_curve", distance=distance, acceleration=acceleration, speed=speed,
                    jerk=jerk)


def shape(profile, shaper):
    """Convolve ``profile`` with the impulse train of ``shaper`` (in the core's ``profile_shape``).

    The profile is taken as 0 before its first sample and as its last value after its end; the
    result is longer by the shaper's duration (rounded up to a sample) and ends on the same final
    value. Impulse times on the sample grid are exact delays; others are delays by linear
    interpolation between the two neighbouring samples. The velocity is shaped the same way.

    Parameters
    ----------
    profile : Profile
    shaper : Shaper
        From :func:`axislab.motion.zv`, :func:`~axislab.motion.zvd`, :func:`~axislab.motion.ei`.

    Returns
    -------
    Profile
        Of kind ``"<profile kind>+<shaper name>"``.

    Examples
    --------
    A step through a 5 Hz ZV shaper becomes a two-step staircase, 0.1 s (two samples) longer.

    >>> from axislab.motion import zv
    >>> s = shape(step(1.0, period=0.05, duration=0.1), zv(5.0))
    >>> s.position.tolist(), s.kind
    ([0.5, 0.5, 1.0, 1.0, 1.0], 'step+zv')
    """
    if not isinstance(profile, Profile):
        raise InputError("profile", profile, "an axislab.motion.Profile")
    from axislab.motion.shapers import Shaper

    if not isinstance(shaper, Shaper):
        raise InputError("shaper", shaper, "an axislab.motion.Shaper")
    a, t = shaper.amplitudes.tolist(), shaper.times.tolist()
    extra = shaper.duration / profile.period
    if not len(profile.position) + extra < MAX_SAMPLES:
        raise InputError("shaper", shaper.name, f"a shaped move of at most {MAX_SAMPLES} samples (this one needs "
                                                f"{len(profile.position) + extra:.4g}: the shaper lasts "
                                                f"{shaper.duration:.4g} s at {profile.period:.4g} s)")
    position = _core_call(_core.profile_shape, np.ascontiguousarray(profile.position, float), profile.period, a, t)
    velocity = _core_call(_core.profile_shape, np.ascontiguousarray(profile.velocity, float), profile.period, a, t)
    parameters = {**profile.parameters, "shaper": shaper.name, "shaper_frequency": shaper.frequency,
                  "shaper_damping_ratio": shaper.damping_ratio}
    return _profile((position, velocity), profile.period, f"{profile.kind}+{shaper.name}", **parameters)
