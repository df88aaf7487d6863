"""The coil: resistance, power, current density and temperature rise (Oei 1996, ch. 6, requirements 3-4).

Requirements 3 and 4 of the chapter: the magnet must run continuously and need no special provisions
for heat removal. Here that means a copper current density and a steady temperature rise, by natural
convection from the magnet's outside, within limits (defaults 3 A/mm² and 40 K; both assumptions, stated
in docs/magnet.md).
"""

from __future__ import annotations

import dataclasses
import math

from axislab.exceptions import InputError
from axislab.magnet.circuit import MAX_CURRENT, MAX_TURNS, check_core
from axislab._validate import finite, non_negative, positive, whole

COPPER_RESISTIVITY = 1.72e-8     # Ω·m at 20 °C
COPPER_TEMPERATURE_COEFFICIENT = 0.00393  # 1/K


def awg_diameter(gauge):
    """Bare diameter [m] of an AWG wire size: ``0.127 mm · 92^((36 − n)/39)``."""
    gauge = whole("wire_gauge", gauge, 0, 40)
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
        object.__setattr__(self, "turns", whole("turns", self.turns, 1, MAX_TURNS))
        awg_diameter(self.wire_gauge)
        object.__setattr__(self, "wire_gauge", int(self.wire_gauge))
        insulation = positive("insulation", self.insulation)
        if not 1 <= insulation <= 3:
            raise InputError("insulation", insulation, "an insulated over bare diameter in [1, 3]")
        object.__setattr__(self, "insulation", insulation)
        fill = positive("fill_factor", self.fill_factor)
        if not fill <= 1:
            raise InputError("fill_factor", self.fill_factor, "a fraction in (0, 1]")
        object.__setattr__(self, "fill_factor", fill)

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
        return self.window_needed() <= check_core(core).winding_area

    def resistance(self, core, temperature_rise=0.0):
        """Coil resistance [Ω], turns on the window's mean radius, at 20 °C plus ``temperature_rise`` [K]
        (above -254 K, where copper's linear law would give no resistance, and at most 1000 K)."""
        check_core(core)
        temperature_rise = finite("temperature_rise", temperature_rise)
        if not -1 / COPPER_TEMPERATURE_COEFFICIENT < temperature_rise <= 1000:
            raise InputError("temperature_rise", temperature_rise, "a rise in (-254, 1000] K")
        mean_turn = 2 * math.pi * (core.core_radius + 0.5 * core.winding_width)
        r20 = COPPER_RESISTIVITY * self.turns * mean_turn / self.wire_area
        return r20 * (1 + COPPER_TEMPERATURE_COEFFICIENT * temperature_rise)


@dataclasses.dataclass(frozen=True)
class Thermal:
    """Continuous-duty figures of a coil at a current: current [A], resistance [Ω], voltage [V], power
    [W], current density [A/m²] and the steady temperature rise [K], all at that rise.

    Without a steady state (``runaway``: the copper's resistance grows with temperature faster than the
    surface sheds the heat) the rise, resistance, voltage and power are infinite.
    """

    current: float
    resistance: float
    voltage: float
    power: float
    current_density: float
    temperature_rise: float

    @property
    def runaway(self):
        """Whether the coil has no steady temperature at this current."""
        return math.isinf(self.temperature_rise)


def continuous_duty(coil, core, current, *, convection=10.0):
    """Resistance, voltage, power, current density and steady temperature rise at ``current``.

    The rise solves ``ΔT = i² R(ΔT) / (h S)`` with ``S`` the magnet's outer surface (side and top),
    ``h`` the natural-convection coefficient [W/m²K] and ``R(ΔT) = R20 (1 + α ΔT)``: in closed form
    ``ΔT = i² R20 / (h S − i² R20 α)``, which exists while ``i² R20 α < h S`` (else a runaway,
    :attr:`Thermal.runaway`). Returns a :class:`Thermal`.

    Examples
    --------
    >>> from axislab.magnet.circuit import PotCore
    >>> t = continuous_duty(Coil(200, 22), PotCore(), 1.0)
    >>> round(t.resistance, 2), round(t.power, 2), round(t.temperature_rise, 1)
    (2.58, 2.58, 4.7)
    >>> continuous_duty(Coil(200, 22), PotCore(), 8.0).runaway
    True
    """
    if not isinstance(coil, Coil):
        raise InputError("coil", coil, "an axislab.magnet Coil")
    check_core(core)
    convection = positive("convection", convection)
    if not 0.1 <= convection <= 1e6:
        raise InputError("convection", convection, "a heat transfer coefficient in [0.1, 1e6] W/m²K")
    i = non_negative("current", current)
    if i > MAX_CURRENT:
        raise InputError("current", current, f"a current of at most {MAX_CURRENT:g} A")
    r3 = core.outer_radius
    height = core.depth + core.bottom_thickness + core.top_thickness
    shed = convection * (2 * math.pi * r3 * height + math.pi * r3 * r3)   # W/K
    r20 = coil.resistance(core)
    heat = i * i * r20                                                     # W at 20 °C
    margin = shed - heat * COPPER_TEMPERATURE_COEFFICIENT
    if margin <= 0:
        inf = math.inf
        return Thermal(i, inf, inf, inf, i / coil.wire_area, inf)
    dT = heat / margin
    R = r20 * (1 + COPPER_TEMPERATURE_COEFFICIENT * dT)
    return Thermal(i, R, i * R, i * i * R, i / coil.wire_area, dT)
