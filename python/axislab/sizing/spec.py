"""What an axis must do: its load, its move and the limits of the checks.

A move is a symmetric trapezoidal (bang-coast-bang) profile over ``distance``, given either by its
``acceleration`` and top ``speed`` (the thesis's design case: 2-3 g and 2 m/s,
``Pasch (1984)`` section 3.2) or by its ``time``. When the top speed cannot be reached
within the distance the move is triangular, peaking at ``sqrt(a d)``: that is reported, not an error.
The cycle is the move followed by ``dwell`` (or the move is ``duty_cycle`` of the cycle); a return move
is the mirror image and has the same RMS torque, so one move per cycle is representative.

Static loads (``static_torque``, ``force``) are friction: they oppose the motion while moving and vanish
at rest.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from axislab.exceptions import InputError
from axislab.sizing import _arrays as c
from axislab.units import STANDARD_GRAVITY

__all__ = ["Load", "Move", "Limits", "SizingSpec", "MoveProfile", "trapezoid"]

G = STANDARD_GRAVITY  # [m/s²], axislab.units


@dataclass(frozen=True)
class Load:
    """The driven load and its impedance (eq 10's terms).

    Attributes
    ----------
    mass : float
        ``M`` [kg].
    motor_side_inertia : float
        Inertia at the motor besides the rotor and the transmission option (coupling, brake) [kg·m²].
    static_torque : float
        ``tau`` at the motor [N·m].
    viscous_torque : float
        ``b`` at the motor [N·m·s/rad].
    force : float
        ``F`` at the load [N].
    damping : float
        ``B`` at the load [N·s/m].

    Examples
    --------
    >>> Load(27.2).mass
    27.2
    """

    mass: float
    motor_side_inertia: float = 0.0
    static_torque: float = 0.0
    viscous_torque: float = 0.0
    force: float = 0.0
    damping: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "mass", c.positive_number("load.mass", self.mass))
        for k in ("motor_side_inertia", "static_torque", "viscous_torque", "force", "damping"):
            object.__setattr__(self, k, c.non_negative_number(f"load.{k}", getattr(self, k)))


@dataclass(frozen=True)
class MoveProfile:
    """A symmetric trapezoidal move.

    Attributes
    ----------
    distance, acceleration, peak_speed : float
        [m], [m/s²], [m/s].
    accel_time, cruise_time : float
        Duration of each ramp and of the coast [s].
    triangular : bool
        True if the move never coasts (the requested speed is not reached).

    Examples
    --------
    >>> p = MoveProfile(0.5, 24.5, 2.0, 2.0 / 24.5, 0.5 / 2.0 - 2.0 / 24.5, False)
    >>> round(p.move_time, 4)
    0.3316
    """

    distance: float
    acceleration: float
    peak_speed: float
    accel_time: float
    cruise_time: float
    triangular: bool

    @property
    def move_time(self):
        """``2 accel_time + cruise_time`` [s]."""
        return 2 * self.accel_time + self.cruise_time

    def note(self, speed=None):
        """A sentence for the report when the move is triangular, else ``""``.

        Examples
        --------
        >>> trapezoid(0.1, 24.5, 2.0).note(2.0)
        'the speed of 2 m/s cannot be reached within 0.1 m at 24.5 m/s²: the move is triangular and peaks at 1.565 m/s'
        """
        if not self.triangular:
            return ""
        asked = f" of {speed:g} m/s" if speed else ""
        return (f"the speed{asked} cannot be reached within {self.distance:g} m at {self.acceleration:g} m/s²: "
                f"the move is triangular and peaks at {self.peak_speed:.4g} m/s")


def trapezoid(distance, acceleration, speed):
    """The move of ``distance`` at ``acceleration`` up to ``speed``, triangular if that is not reached.

    Examples
    --------
    >>> p = trapezoid(0.5, 24.5, 2.0)
    >>> round(p.move_time, 4), p.triangular
    (0.3316, False)
    >>> trapezoid(0.1, 24.5, 2.0).triangular
    True
    """
    d = c.positive_number("move.distance", distance)
    a = c.positive_number("move.acceleration", acceleration)
    s = c.positive_number("move.speed", speed)
    if s * s >= a * d:
        vp = math.sqrt(a * d)
        return MoveProfile(d, a, vp, vp / a, 0.0, s * s > a * d)
    return MoveProfile(d, a, s, s / a, (d - s * s / a) / s, False)


@dataclass(frozen=True)
class Move:
    """The move: ``distance`` with either ``acceleration`` and ``speed``, or ``time``.

    Attributes
    ----------
    distance : float
        [m] (> 0).
    acceleration, speed : float or None
        Required acceleration [m/s²] and top speed [m/s].
    time : float or None
        Required move time [s].
    dwell : float
        Rest after each move [s].
    duty_cycle : float or None
        Moving fraction of the cycle, ``0 < duty_cycle <= 1`` (instead of ``dwell``).

    Examples
    --------
    >>> Move(0.5, acceleration=2.5 * 9.80665, speed=2.0).mode
    'acceleration'
    >>> Move(0.5, time=0.3).mode
    'time'
    """

    distance: float
    acceleration: float | None = None
    speed: float | None = None
    time: float | None = None
    dwell: float = 0.0
    duty_cycle: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "distance", c.positive_number("move.distance", self.distance))
        given = (self.acceleration is not None, self.speed is not None)
        if self.time is not None:
            if any(given):
                raise InputError("move.time", self.time, "either time or acceleration and speed, not both")
            object.__setattr__(self, "time", c.positive_number("move.time", self.time))
        elif not all(given):
            missing = "move.acceleration" if not given[0] else "move.speed"
            raise InputError(missing, "missing", "acceleration and speed (or time) for the move")
        else:
            object.__setattr__(self, "acceleration", c.positive_number("move.acceleration", self.acceleration))
            object.__setattr__(self, "speed", c.positive_number("move.speed", self.speed))
        object.__setattr__(self, "dwell", c.non_negative_number("move.dwell", self.dwell))
        if self.duty_cycle is not None:
            if self.dwell:
                raise InputError("move.duty_cycle", self.duty_cycle, "either dwell or duty_cycle, not both")
            dc = c.positive_number("move.duty_cycle", self.duty_cycle)
            if dc > 1:
                raise InputError("move.duty_cycle", dc, "a fraction 0 < duty_cycle <= 1")
            object.__setattr__(self, "duty_cycle", dc)

    @property
    def mode(self):
        """``"acceleration"`` (acceleration and speed given) or ``"time"``."""
        return "time" if self.time is not None else "acceleration"

    def profile(self):
        """The specified profile (acceleration mode only).

        Examples
        --------
        >>> Move(0.1, acceleration=24.5, speed=2.0).profile().triangular
        True
        """
        if self.mode != "acceleration":
            raise InputError("move.acceleration", None, "an acceleration-and-speed move for a fixed profile")
        return trapezoid(self.distance, self.acceleration, self.speed)

    def cycle_time(self, move_time):
        """The cycle's duration for a move of ``move_time``.

        Examples
        --------
        >>> Move(0.5, time=0.3, dwell=0.2).cycle_time(0.3), Move(0.5, time=0.3, duty_cycle=0.5).cycle_time(0.3)
        (0.5, 0.6)
        """
        if self.duty_cycle is not None:
            return move_time / self.duty_cycle
        return move_time + self.dwell


@dataclass(frozen=True)
class Limits:
    """Limits of the checks besides the motor's own figures.

    Attributes
    ----------
    max_inertia_ratio : float
        Largest ``(M r² + J_s) / J_m`` accepted (default 10, a common servo-tuning rule; at ``r = r'``
        with no ``J_s`` the ratio is 1).
    max_dissipation : float or None
        Largest mean ohmic dissipation ``I²R`` [W]; ``None``: reported, not checked.

    Examples
    --------
    >>> Limits(max_dissipation=50.0).max_inertia_ratio
    10.0
    """

    max_inertia_ratio: float = 10.0
    max_dissipation: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "max_inertia_ratio", c.positive_number("limits.inertia_ratio", self.max_inertia_ratio))
        if self.max_dissipation is not None:
            object.__setattr__(self, "max_dissipation", c.positive_number("limits.dissipation", self.max_dissipation))


@dataclass(frozen=True)
class SizingSpec:
    """Load, move and limits together: what :func:`~axislab.sizing.rank_motors` ranks against.

    Examples
    --------
    >>> spec = SizingSpec(Load(27.2), Move(0.5, acceleration=24.5, speed=2.0))
    >>> spec.limits.max_inertia_ratio
    10.0
    """

    load: Load
    move: Move
    limits: Limits = Limits()

    def __post_init__(self):
        for name, kind in (("load", Load), ("move", Move), ("limits", Limits)):
            if not isinstance(getattr(self, name), kind):
                raise TypeError(f"SizingSpec.{name} must be a {kind.__name__}, not {type(getattr(self, name)).__name__}")
