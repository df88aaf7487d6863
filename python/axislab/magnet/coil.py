"""The coil: resistance, power, current density and temperature rise (Oei 1996, ch. 6, requirements 3-4).

Requirements 3 and 4 of the chapter: the magnet must run continuously and need no special provisions
for heat removal. Here that means a copper current density and a steady temperature rise, by natural
convection from the magnet's outside, within limits (defaults 3 A/mm² and 40 K; both assumptions, stated
in docs/magnet.md).
"""

from __future__ import annotations

import dataclasses
import math

from axislab.motion._checks import positive
from axislab.exceptions import InputError

COPPER_RESISTIVITY = 1.72e-8     # Ω·m at 20 °C
COPPER_TEMPERATURE_COEFFICIENT = 0.00393  # 1/K


def awg_diameter(gauge):
    """Bare diameter [m] of an AWG wire size: ``0.127 mm · 92^((36 − n)/39)``."""
    if int(gauge) != gauge or not 0 <= gauge <= 40:
        raise InputError("wire_gauge", gauge, "an AWG size 0-40")
    return 0.127e-3 * 92 ** ((36 - gauge) / 39)


@dataclasses.dataclass(frozen=True)
class Coil:
    """``turns`` of copper wire of ``wire_gauge`` wound on the core.

    Parameters
    ----------
    turns : int
    wire_gauge : int
        AWG size.
    insulation : float
        Insulated over bare diameter.
    fill_factor : float
        Fraction of the window the insulated wire's square cells may occupy.
    """

    turns: int
    wire_gauge: int = 22
    insulation: float = 1.08
    fill_factor: float = 0.85

    def __post_init__(self):
        if isinstance(self.turns, bool) or int(self.turns) != self.turns or self.turns < 1:
            raise InputError("turns", self.turns, "a whole number of turns >= 1")
        awg_diameter(self.wire_gauge)
        positive("insulation", self.insulation)
        if not 0 < self.fill_factor <= 1:
            raise InputError("fill_factor", self.fill_factor, "a fraction in (0, 1]")

    @property
    def wire_area(self):
        """Copper cross-section [m²]."""
        return math.pi / 4 * awg_diameter(self.wire_gauge) ** 2

    def window_needed(self):
        """Window area the winding needs [m²]."""
        d = awg_diameter(self.wire_gauge) * self.insulation
        return self.turns * d * d / self.fill_factor

    def fits(self, core):
        """Whether the winding fits the core's window."""
        return self.window_needed() <= core.winding_area

    def resistance(self, core, temperature_rise=0.0):
        """Coil resistance [Ω], turns on the window's mean radius, at 20 °C plus ``temperature_rise``."""
        mean_turn = 2 * math.pi * (core.core_radius + 0.5 * core.winding_width)
        r20 = COPPER_RESISTIVITY * self.turns * mean_turn / self.wire_area
        return r20 * (1 + COPPER_TEMPERATURE_COEFFICIENT * temperature_rise)


@dataclasses.dataclass(frozen=True)
class Thermal:
    """Continuous-duty figures of a coil at a current."""

    current: float
    resistance: float
    voltage: float
    power: float
    current_density: float
    temperature_rise: float


def continuous_duty(coil, core, current, *, convection=10.0):
    """Resistance, voltage, power, current density and steady temperature rise at ``current``.

    The rise solves ``ΔT = i² R(ΔT) / (h S)`` with ``S`` the magnet's outer surface (side and top) and
    ``h`` the natural-convection coefficient [W/m²K]. Returns a :class:`Thermal`.

    Examples
    --------
    >>> from axislab.magnet.circuit import PotCore
    >>> t = continuous_duty(Coil(200, 22), PotCore(), 1.0)
    >>> round(t.resistance, 2), round(t.power, 2), round(t.temperature_rise, 1)
    (2.58, 2.58, 4.7)
    """
    positive("convection", convection)
    i = float(current)
    if not i >= 0:
        raise InputError("current", current, "a current >= 0")
    r3 = core.outer_radius
    height = core.depth + core.bottom_thickness + core.top_thickness
    surface = 2 * math.pi * r3 * height + math.pi * r3 * r3
    dT = 0.0
    for _ in range(50):
        R = coil.resistance(core, dT)
        new = i * i * R / (convection * surface)
        if abs(new - dT) < 1e-9:
            break
        dT = new
        if dT > 1e4:
            break
    R = coil.resistance(core, dT)
    return Thermal(i, R, i * R, i * i * R, i / coil.wire_area, dT)
