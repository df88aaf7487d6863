"""One bend of the cell: grip, rotate to the commanded angle, release, measure (Oei 1996, ch. 5)."""

from __future__ import annotations

import dataclasses

import numpy as np

from axislab._validate import non_negative
from axislab.bending.arm import ArmMove, BenderArm
from axislab.bending.material import Material, Strip, _angle
from axislab.bending.measure import ContinuityGauge, Measurement


@dataclasses.dataclass(frozen=True)
class Bend:
    """What one bend did: the arm's move, the angle the part was held at, its true unloaded angle,
    the measurement and the time the whole bend took (move plus measurement, like Tables 5.2-5.5)."""

    commanded: float
    move: ArmMove
    held: float
    unloaded: float
    measurement: Measurement
    elapsed: float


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
        non_negative("grip_time", self.grip_time)
        non_negative("release_time", self.release_time)
        self.strip = Strip(self.material)
        self.rng = np.random.default_rng(self.seed)

    def bend(self, commanded):
        """Grip the part where it lies, move to ``commanded`` degrees, release, and measure."""
        commanded = _angle("commanded", commanded)
        start = self.strip.angle
        move = self.arm.move(start, commanded)
        # The gripped part follows the arm; it is bent to the farthest angle the arm reached.
        held = min(move.peak, 179.9)
        unloaded = self.strip.bend(held)
        m = self.gauge.measure(unloaded, self.rng, start=move.final)
        elapsed = self.grip_time + move.duration + self.release_time + m.duration
        return Bend(commanded, move, held, unloaded, m, elapsed)
