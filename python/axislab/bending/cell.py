"""One bend of the cell: grip, rotate to the commanded angle, release, measure (Oei 1996, ch. 5).

The budgets of a call that bends (:func:`check_budget`): at most :data:`MAX_BENDS` bends, at most
:data:`MAX_ARM_SAMPLES` arm samples simulated (bends times the samples of the arm's longest move) and at
most :data:`MAX_KEPT_SAMPLES` kept as time series; anything larger is refused before the first bend,
with the size it would need.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from axislab.bending._checks import non_negative, whole
from axislab.bending.arm import ArmMove, BenderArm
from axislab.bending.material import Material, Strip, _angle
from axislab.bending.measure import ContinuityGauge, ContinuityReading
from axislab.exceptions import InputError

#: Most bends one call may make (a sequence, or a batch: parts × angles × max_iterations); about a
#: minute at 0.5 ms a bend.
MAX_BENDS = 100_000
#: Most arm samples one call may simulate, bends × the samples of the arm's longest (179°) move.
MAX_ARM_SAMPLES = 1_000_000_000
#: Most arm samples one call may keep as time series (3 arrays of 8 bytes each: 480 MB).
MAX_KEPT_SAMPLES = 20_000_000


def check_budget(arm, bends, *, keep_moves=False, key="max_iterations"):
    """Refuse, before any bend, a call of more than :data:`MAX_BENDS` bends or more arm samples than
    :data:`MAX_ARM_SAMPLES` (or :data:`MAX_KEPT_SAMPLES` with ``keep_moves``); ``key`` names the
    parameter in the message.

    Examples
    --------
    >>> check_budget(BenderArm(), 10)
    >>> check_budget(BenderArm(), 10**6, key="parts × angles × max_iterations")
    Traceback (most recent call last):
    ...
    axislab.exceptions.InputError: parts × angles × max_iterations = 1000000: expected at most 100000 bends ...
    """
    if bends > MAX_BENDS:
        raise InputError(key, bends, f"at most {MAX_BENDS} bends in one call (this one would make {bends})")
    per_move = arm.samples_for(179.0)
    if bends * per_move > MAX_ARM_SAMPLES:
        raise InputError(key, bends, f"at most {MAX_ARM_SAMPLES} arm samples in one call ({bends} bends of up to "
                                     f"{per_move:.0f} samples would need {bends * per_move:.4g})")
    if keep_moves and bends * per_move > MAX_KEPT_SAMPLES:
        raise InputError(key, bends, f"at most {MAX_KEPT_SAMPLES} arm samples kept as time series ({bends} bends "
                                     f"of up to {per_move:.0f} samples would keep {bends * per_move:.4g}; a batch, "
                                     "parts >= 2, keeps none)")


@dataclasses.dataclass(frozen=True)
class Bend:
    """What one bend did: the arm's move, the angle the part was held at, its true unloaded angle,
    the measurement and the time the whole bend took (grip, move, release and measurement, like
    Tables 5.2-5.5); the move began ``move_start`` seconds into the bend (after the grip).

    If the arm's loop diverged (``move.status``), the part is released where it was, unmeasured: the
    measurement's angles are NaN.
    """

    commanded: float
    move: ArmMove
    held: float
    unloaded: float
    measurement: ContinuityReading
    elapsed: float
    move_start: float = 0.0


@dataclasses.dataclass
class BendingCell:
    """The bender with one part in it.

    Parameters
    ----------
    material : Material
        The part (draw variability with :meth:`Material.sample`).
    arm : BenderArm
    gauge : ContinuityGauge
    grip_time, release_time : float
        The pneumatic grippers' closing and opening times [s] (not given in the thesis; 0.25 s each
        makes a first 45° bend take about the 2.1-2.4 s of Tables 5.2-5.3).
    seed : int
        Seeds the measurement's scatter.

    Examples
    --------
    >>> from axislab.bending.material import MATERIALS
    >>> cell = BendingCell(MATERIALS["phosphor-bronze"], seed=1)
    >>> b = cell.bend(45.0)
    >>> round(b.unloaded, 1), round(b.elapsed, 1)
    (14.0, 2.3)
    """

    material: Material
    arm: BenderArm = dataclasses.field(default_factory=BenderArm)
    gauge: ContinuityGauge = dataclasses.field(default_factory=ContinuityGauge)
    grip_time: float = 0.25
    release_time: float = 0.25
    seed: int = 0

    def __post_init__(self):
        for key, kind in (("material", Material), ("arm", BenderArm), ("gauge", ContinuityGauge)):
            if not isinstance(getattr(self, key), kind):
                raise InputError(key, getattr(self, key), f"an axislab.bending {kind.__name__}")
        self.grip_time = non_negative("grip_time", self.grip_time)
        self.release_time = non_negative("release_time", self.release_time)
        self.seed = whole("seed", self.seed, 0)
        self.strip = Strip(self.material)
        self.rng = np.random.default_rng(self.seed)

    def bend(self, commanded):
        """Grip the part where it lies, move to ``commanded`` degrees, release, and measure."""
        commanded = _angle("commanded", commanded)
        start = self.strip.angle
        move = self.arm.move(start, commanded)
        if move.status != "ok":
            nan = float("nan")
            return Bend(commanded, move, nan, start, ContinuityReading(nan, nan, nan, 0.0),
                        self.grip_time + move.duration + self.release_time, self.grip_time)
        # The gripped part follows the arm; it is bent to the farthest angle the arm reached.
        held = min(move.peak, 179.9)
        unloaded = self.strip.bend(held)
        m = self.gauge.measure(unloaded, self.rng, start=move.final)
        elapsed = self.grip_time + move.duration + self.release_time + m.duration
        return Bend(commanded, move, held, unloaded, m, elapsed, self.grip_time)
