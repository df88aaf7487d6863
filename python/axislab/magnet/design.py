"""A design search for the clamp: turns, wire and gap that reach a target force (Oei 1996, ch. 6).

The force depends on the ampere-turns ``N i`` and the gap only (:func:`circuit.circuit_force`), so for
each gap the needed ampere-turns are found once (from the flux the force needs). Then every (turns, wire)
pair is checked: the winding must fit the window, and the current, the current density and the
continuous-duty temperature rise must stay within their limits. The best feasible design is the one with
the least power. A search without a feasible candidate is a :class:`DesignSearch` of status
``infeasible``.
"""

from __future__ import annotations

import dataclasses
import math
import re

from axislab.exceptions import InputError
from axislab.magnet.bh import MU0
from axislab.magnet.circuit import (GAP_RANGE, INCH, LBF, MAX_CURRENT, MAX_TURNS, _mmf, _within, check_core,
                                    check_curve)
from axislab.magnet.coil import Coil, continuous_duty
from axislab._validate import positive, whole
from axislab.results import Result
from axislab.tables import fixed, text_table

#: Most candidates (gaps × turns × gauges) one search may check, and most gaps (each solves the circuit).
MAX_CANDIDATES = 100_000
MAX_GAPS = 1_000

CANDIDATE_COLUMNS = [
    ("turns", "turns", str),
    ("AWG", "wire_gauge", str),
    ("gap [in]", "gap_in", fixed(3)),
    ("I [A]", "current_a", fixed(3)),
    ("power [W]", "power_w", fixed(2)),
    ("J [A/mm²]", "current_density_a_mm2", fixed(2)),
    ("ΔT [K]", "temperature_rise_k", fixed(1)),
]


@dataclasses.dataclass(frozen=True)
class Candidate:
    """One design: its coil, gap [m], the current for the target force [A], and its thermal figures
    (power [W], current density [A/m²], temperature rise [K]); ``reason`` says why it is not feasible."""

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

    def to_dict(self):
        """``turns``, ``wire_gauge``, ``gap_m``, ``gap_in``, ``current_a``, ``power_w``,
        ``current_density_a_mm2``, ``temperature_rise_k`` (``None`` for a thermal runaway), ``fits``,
        ``feasible``, ``reason``."""
        return {"turns": self.turns, "wire_gauge": self.wire_gauge, "gap_m": self.gap, "gap_in": self.gap / INCH,
                "current_a": self.current, "power_w": self.power,
                "current_density_a_mm2": self.current_density / 1e6, "temperature_rise_k": self.temperature_rise,
                "fits": self.fits, "feasible": self.feasible, "reason": self.reason}


@dataclasses.dataclass(frozen=True, eq=False)
class DesignSearch(Result):
    """Every candidate of a design search and the best feasible one.

    Attributes
    ----------
    target_force : float
        The force asked for [N], before the margin.
    margin : float
        The force is searched for ``target_force × margin``.
    candidates : tuple of Candidate
    limits : dict
        ``max_current`` [A], ``max_current_density`` [A/m²], ``max_temperature_rise`` [K].
    """

    target_force: float
    margin: float
    candidates: tuple
    limits: dict

    name = "design"

    @property
    def feasible(self):
        """The feasible candidates, least power first."""
        return sorted((c for c in self.candidates if c.feasible), key=lambda c: (c.power, -c.gap))

    @property
    def best(self):
        """The feasible candidate of least power (the wider gap on a tie), or ``None``."""
        good = self.feasible
        return good[0] if good else None

    @property
    def status(self):
        """``"ok"`` with a feasible candidate, ``"infeasible"`` without."""
        return "ok" if self.feasible else "infeasible"

    def to_dict(self):
        """``name``, ``status``, ``target_force_n``, ``target_force_lbf``, ``margin``, ``max_current_a``,
        ``max_current_density_a_mm2``, ``max_temperature_rise_k``, ``candidates`` and ``feasible`` (how
        many), ``best`` (a candidate's dict, ``None`` when infeasible) and ``best_five`` (the five
        feasible candidates of least power)."""
        best = self.best
        return {"name": self.name, "status": self.status, "target_force_n": self.target_force,
                "target_force_lbf": self.target_force / LBF, "margin": self.margin,
                "max_current_a": self.limits["max_current"],
                "max_current_density_a_mm2": self.limits["max_current_density"] / 1e6,
                "max_temperature_rise_k": self.limits["max_temperature_rise"],
                "candidates": len(self.candidates), "feasible": len(self.feasible),
                "best": None if best is None else best.to_dict(),
                "best_five": [c.to_dict() for c in self.feasible[:5]]}

    def table(self):
        """The search's line and its five feasible candidates of least power (or why none is feasible)."""
        head = (f"design search for {self.target_force / LBF:.0f} lbf × {self.margin:g}: {len(self.candidates)} "
                f"candidates, {len(self.feasible)} feasible")
        if not self.feasible:
            reasons = {}
            for c in self.candidates:
                for r in c.reason.split("; "):
                    kind = re.split(r" [0-9]", r)[0]
                    reasons[kind] = reasons.get(kind, 0) + 1
            why = ", ".join(f"{k}: {v}" for k, v in sorted(reasons.items(), key=lambda kv: -kv[1]))
            return head + f": infeasible (widen the search or the limits). Candidates failing on {why}"
        rows = [c.to_dict() for c in self.feasible[:5]]
        return head + "; the five of least power:\n" + text_table(rows, CANDIDATE_COLUMNS, left=0)

    def figures(self):
        """``{"search": Figure}``: each candidate's power against its turns, per wire size and gap,
        feasible ones filled."""
        from axislab import plot

        fig = plot.figure()
        ax = fig.add_subplot()
        groups = {}
        for c in self.candidates:
            groups.setdefault((c.wire_gauge, c.gap), []).append(c)
        for k, ((g, x), cs) in enumerate(sorted(groups.items())):
            colour = f"C{k % 10}"
            ax.plot([c.turns for c in cs], [c.power for c in cs], "-", color=colour, lw=0.7,
                    label=f"AWG {g}, gap {x / INCH:.3f} in")
            ok = [c for c in cs if c.feasible]
            ax.plot([c.turns for c in ok], [c.power for c in ok], "o", color=colour, ms=4)
        best = self.best
        if best is not None:
            ax.plot([best.turns], [best.power], "k*", ms=12, label="least power")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("turns")
        ax.set_ylabel("power for the target force [W]")
        ax.set_title(f"design search: {self.target_force * self.margin / LBF:.0f} lbf (filled: feasible)")
        ax.legend(fontsize=6, ncol=2)
        ax.grid(True, alpha=0.3, which="both")
        return {"search": fig}


def ampere_turns_for(force, core, curve, gap):
    """The ampere-turns ``N i`` that give ``force`` [N] at ``gap`` [m].

    The force fixes the flux (``f = Φ²/(2μ0) (1/A1 + 1/A2)``), and Ampère's law then gives the
    ampere-turns directly: no root finding.
    """
    force = positive("force", force)
    if force > 1e9:
        raise InputError("force", force, "a force of at most 1e9 N")
    check_core(core)
    check_curve(curve)
    gap = _within("gap", positive("gap", gap), *GAP_RANGE, "m")
    phi = math.sqrt(2 * MU0 * force / (1 / core.core_area + 1 / core.ring_area))
    return _mmf(phi, core, curve, gap)


def _values(key, values, check):
    try:
        if len(values) > MAX_CANDIDATES:
            raise InputError(key, f"{len(values)} values", f"at most {MAX_CANDIDATES} values")
    except TypeError:
        raise InputError(key, values, "a list") from None
    try:
        items = list(values)
    except TypeError:
        raise InputError(key, values, "a list") from None
    if not items:
        raise InputError(key, items, "a non-empty list")
    return [check(f"{key}[{i}]", x) for i, x in enumerate(items)]


def check_search(core, curve, target_force=100 * LBF, *, margin=1.5, gaps=None, turns=None,
                 gauges=(18, 20, 22, 24, 26), max_current=3.0, max_current_density=3e6, max_temperature_rise=40.0):
    """:func:`search`'s arguments checked (and the defaults filled in) without searching: a dict of them.

    Raises InputError naming the first bad argument, or a search beyond :data:`MAX_CANDIDATES`.
    """
    check_core(core)
    check_curve(curve)
    target_force = positive("target_force", target_force)
    if target_force > 1e7:
        raise InputError("target_force", target_force, "a force of at most 1e7 N")
    margin = positive("margin", margin)
    if not 1 <= margin <= 100:
        raise InputError("margin", margin, "a factor in [1, 100] on the target force")
    gaps = _values("gaps", [g * INCH for g in (0.010, 0.015, 0.020, 0.030)] if gaps is None else gaps,
                   lambda k, x: _within(k, positive(k, x), *GAP_RANGE, "m"))
    turns = _values("turns", [50, 100, 150, 200, 300, 400, 600, 800, 1000] if turns is None else turns,
                    lambda k, x: whole(k, x, 1, MAX_TURNS))
    gauges = _values("gauges", gauges, lambda k, x: whole(k, x, 0, 40))
    n = len(gaps) * len(turns) * len(gauges)
    if len(gaps) > MAX_GAPS:
        raise InputError("gaps", f"{len(gaps)} gaps", f"at most {MAX_GAPS} gaps")
    if n > MAX_CANDIDATES:
        raise InputError("gaps × turns × gauges", n, f"at most {MAX_CANDIDATES} candidates")
    max_current = _within("max_current", positive("max_current", max_current), 0, MAX_CURRENT, "A")
    max_current_density = positive("max_current_density", max_current_density)
    max_temperature_rise = positive("max_temperature_rise", max_temperature_rise)
    return {"target_force": target_force, "margin": margin, "gaps": gaps, "turns": turns, "gauges": gauges,
            "max_current": max_current, "max_current_density": max_current_density,
            "max_temperature_rise": max_temperature_rise}


def search(core, curve, target_force=100 * LBF, *, margin=1.5, gaps=None, turns=None, gauges=(18, 20, 22, 24, 26),
           max_current=3.0, max_current_density=3e6, max_temperature_rise=40.0):
    """Search turns, wire gauge and gap for ``target_force × margin`` [N].

    Parameters
    ----------
    core : PotCore
    curve : BHCurve
    target_force : float
        [N] (the chapter's 100 lbf by default).
    margin : float
        >= 1 (the chapter's 50 %: 1.5).
    gaps : sequence of float, optional
        [m]; default 0.010, 0.015, 0.020 and 0.030 in (the gap must exceed what the coupling's halves
        can be machined to; the thesis chose 0.010 in). At most :data:`MAX_GAPS`.
    turns : sequence of int, optional
        Default 50 to 1000.
    gauges : sequence of int
        AWG sizes.
    max_current, max_current_density, max_temperature_rise : float
        [A], [A/m²], [K]: the limits of continuous duty.

    At most :data:`MAX_CANDIDATES` candidates (``gaps × turns × gauges``), refused up front.

    Returns
    -------
    DesignSearch
        Status ``ok`` with a feasible candidate, ``infeasible`` without.

    Examples
    --------
    >>> from axislab.magnet.bh import load_curves
    >>> from axislab.magnet.circuit import PotCore
    >>> s = search(PotCore(), load_curves()["1018 steel"], gaps=[0.010 * INCH], turns=[100, 200, 400])
    >>> s.status, s.best.turns
    ('ok', 400)
    >>> search(PotCore(), load_curves()["1018 steel"], max_current=0.01).status
    'infeasible'
    """
    a = check_search(core, curve, target_force, margin=margin, gaps=gaps, turns=turns, gauges=gauges,
                     max_current=max_current, max_current_density=max_current_density,
                     max_temperature_rise=max_temperature_rise)
    target_force, margin, gaps, turns, gauges = (a[k] for k in ("target_force", "margin", "gaps", "turns", "gauges"))
    max_current, max_current_density, max_temperature_rise = (
        a[k] for k in ("max_current", "max_current_density", "max_temperature_rise"))
    out = []
    for x in gaps:
        ni = ampere_turns_for(target_force * margin, core, curve, x)
        for nt in turns:
            for g in gauges:
                coil = Coil(nt, g)
                i = ni / nt
                reasons = []
                if i > MAX_CURRENT:
                    t = None
                    reasons.append(f"current {i:.3g} A > {MAX_CURRENT:g} A (the model's range)")
                else:
                    t = continuous_duty(coil, core, i)
                fits = coil.fits(core)
                if not fits:
                    reasons.append("winding does not fit the window")
                if i > max_current:
                    reasons.append(f"current {i:.3g} A > {max_current:g} A")
                if t is not None and t.current_density > max_current_density:
                    reasons.append(f"current density {t.current_density / 1e6:.3g} A/mm² > "
                                   f"{max_current_density / 1e6:g} A/mm²")
                if t is not None and t.temperature_rise > max_temperature_rise:
                    reasons.append(f"temperature rise {t.temperature_rise:.3g} K > {max_temperature_rise:g} K")
                nan = math.nan
                out.append(Candidate(nt, g, x, i, nan if t is None else t.power,
                                     i / coil.wire_area if t is None else t.current_density,
                                     nan if t is None else t.temperature_rise, fits, not reasons,
                                     "; ".join(reasons) or "ok"))
    limits = {"max_current": max_current, "max_current_density": max_current_density,
              "max_temperature_rise": max_temperature_rise}
    return DesignSearch(target_force, margin, tuple(out), limits)
