"""A design search for the clamp: turns, wire and gap that reach a target force (Oei 1996, ch. 6).

The force depends on the ampere-turns ``N i`` and the gap only (:func:`circuit.circuit_force`), so for
each gap the needed ampere-turns are found once (from the flux the force needs). Then every (turns, wire) pair is checked: the winding
must fit the window, and the current density and the continuous-duty temperature rise must stay within
their limits. The lightest feasible design is the one with the least power.
"""

from __future__ import annotations

import dataclasses

import math

from axislab.motion._checks import positive
from axislab.exceptions import InputError
from axislab.magnet.bh import MU0
from axislab.magnet.circuit import INCH, LBF, mmf
from axislab.magnet.coil import Coil, continuous_duty


@dataclasses.dataclass(frozen=True)
class Candidate:
    """One design: its coil, gap, the current for the target force, and its thermal figures."""

    turns: int
    wire_gauge: int
    gap: float
    current: float
    power: float
    current_density: float
    temperature_rise: float
    fits: bool
    feasible: bool
    reason: str


def ampere_turns_for(force, core, curve, gap):
    """The ampere-turns ``N i`` that give ``force`` [N] at ``gap``.

    The force fixes the flux (``f = Φ²/(2μ0) (1/A1 + 1/A2)``), and Ampère's law then gives the
    ampere-turns directly: no root finding.
    """
    positive("force", force)
    phi = math.sqrt(2 * MU0 * force / (1 / core.core_area + 1 / core.ring_area))
    return mmf(phi, core, curve, positive("gap", gap))


def search(core, curve, target_force=100 * LBF, *, margin=1.5, gaps=None, turns=None, gauges=(18, 20, 22, 24, 26),
           max_current=3.0, max_current_density=3e6, max_temperature_rise=40.0):
    """Search turns, wire gauge and gap for ``target_force × margin``; returns ``(best, candidates)``.

    Examples
    --------
    >>> from axislab.magnet.bh import load_curves
    >>> from axislab.magnet.circuit import PotCore
    >>> best, _ = search(PotCore(), load_curves()["1018 steel"], gaps=[0.010 * INCH], turns=[100, 200, 400])
    >>> best.feasible, best.turns
    (True, 400)
    """
    positive("margin", margin)
    # The gap must exceed what the coupling's halves can be machined to; the thesis chose 0.010 in.
    gaps = list(gaps) if gaps is not None else [g * INCH for g in (0.010, 0.015, 0.020, 0.030)]
    turns = list(turns) if turns is not None else [50, 100, 150, 200, 300, 400, 600, 800, 1000]
    out = []
    for x in gaps:
        ni = ampere_turns_for(target_force * margin, core, curve, x)
        for n in turns:
            for g in gauges:
                coil = Coil(int(n), int(g))
                i = ni / n
                t = continuous_duty(coil, core, i)
                reasons = []
                if not coil.fits(core):
                    reasons.append("winding does not fit the window")
                if i > max_current:
                    reasons.append(f"current {i:.3g} A > {max_current:g} A")
                if t.current_density > max_current_density:
                    reasons.append(f"current density {t.current_density / 1e6:.3g} A/mm² > "
                                   f"{max_current_density / 1e6:g}")
                if t.temperature_rise > max_temperature_rise:
                    reasons.append(f"temperature rise {t.temperature_rise:.3g} K > {max_temperature_rise:g} K")
                out.append(Candidate(int(n), int(g), x, i, t.power, t.current_density, t.temperature_rise,
                                     coil.fits(core), not reasons, "; ".join(reasons) or "ok"))
    good = [c for c in out if c.feasible]
    if not good:
        raise InputError("target_force", target_force, "a force some design in the search can reach "
                                                       "(none is feasible; widen the search)")
    return min(good, key=lambda c: (c.power, -c.gap)), out
