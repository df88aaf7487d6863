"""``magnet_report``: the clamp's force against current, the coil's duty and a design search.

This is what ``axislab magnet`` runs; from Python::

    from axislab.magnet import magnet_report
    report = magnet_report("examples/clamp-magnet.toml")
    print(report.table())
    [r.to_dict()["circuit_force_lbf"] for r in report.results[:-1]]
    report.figures()["force-vs-current"]

Statuses: a current's row is ``ok``; ``not_converged`` when the thesis's permeability iteration did
not converge, ``thermal_runaway`` when the coil has no steady temperature at that current; the design
search is ``infeasible`` when no candidate meets the limits. Anything but ``ok`` exits 3.
"""

from __future__ import annotations

import dataclasses
import os

import numpy as np

from axislab.exceptions import InputError, ScenarioError
from axislab.magnet import scenario as sc
from axislab.magnet.bh import MU0
from axislab.magnet.circuit import INCH, LBF, circuit_force, ideal_force, thesis_force
from axislab.magnet.coil import continuous_duty
from axislab.magnet.design import DesignSearch, check_search, search
from axislab.results import Report, Result
from axislab.tables import fixed, general, text_table

ROW_COLUMNS = [
    ("I [A]", "current_a", general(4)),
    ("ideal (6.24) [lbf]", "ideal_force_lbf", fixed(1)),
    ("thesis method [lbf]", "thesis_force_lbf", fixed(1)),
    ("circuit [lbf]", "circuit_force_lbf", fixed(1)),
    ("μ6/μ0", "mu6_relative", fixed(1)),
    ("μ4/μ0", "mu4_relative", fixed(1)),
    ("μ2/μ0", "mu2_relative", fixed(1)),
    ("B core [T]", "core_flux_density_t", fixed(3)),
    ("power [W]", "power_w", fixed(2)),
    ("J [A/mm²]", "current_density_a_mm2", fixed(2)),
    ("ΔT [K]", "temperature_rise_k", fixed(1)),
    ("status", "status", str),
]


@dataclasses.dataclass(frozen=True, eq=False)
class ForceAtCurrent(Result):
    """One current: the force by eq 6.24, by the thesis's method and by the circuit, and the coil's duty.

    Attributes
    ----------
    current : float
        [A].
    ideal : float
        Eq 6.24's force [N].
    thesis, circuit : CircuitSolution
        :func:`~axislab.magnet.circuit.thesis_force` and :func:`~axislab.magnet.circuit.circuit_force`.
    duty : Thermal
        :func:`~axislab.magnet.coil.continuous_duty`.
    """

    current: float
    ideal: float
    thesis: object
    circuit: object
    duty: object

    @property
    def name(self):
        """``"1.5A"``."""
        return f"{self.current:g}A"

    @property
    def status(self):
        """``"ok"``, ``"not_converged"`` (the thesis's iteration) or ``"thermal_runaway"`` (the coil)."""
        if not self.thesis.converged:
            return "not_converged"
        if self.duty.runaway:
            return "thermal_runaway"
        return "ok"

    def to_dict(self):
        """``name``, ``status``, ``current_a``; the forces ``ideal_force_n``/``_lbf`` (eq 6.24),
        ``thesis_force_n``/``_lbf`` (eqs 6.25-6.37, slope μ), ``circuit_force_n``/``_lbf`` (the
        non-linear circuit); the thesis's method's relative permeabilities ``mu6_relative``,
        ``mu4_relative`` and ``mu2_relative`` (``μ/μ0``, as Tables 6.1-6.2 print them); the circuit's
        ``core_flux_density_t`` and ``ring_flux_density_t``; the coil's ``resistance_ohm``, ``voltage_v``, ``power_w``, ``current_density_a_mm2`` and
        ``temperature_rise_k`` (``None`` for a thermal runaway); ``thesis_iterations``."""
        d = self.duty
        return {"name": self.name, "status": self.status, "current_a": self.current,
                "ideal_force_n": self.ideal, "ideal_force_lbf": self.ideal / LBF,
                "thesis_force_n": self.thesis.force, "thesis_force_lbf": self.thesis.force / LBF,
                "circuit_force_n": self.circuit.force, "circuit_force_lbf": self.circuit.force / LBF,
                **{f"{k}_relative": self.thesis.permeabilities[k] / MU0 for k in ("mu6", "mu4", "mu2")},
                "core_flux_density_t": self.circuit.core_flux_density,
                "ring_flux_density_t": self.circuit.ring_flux_density, "resistance_ohm": d.resistance,
                "voltage_v": d.voltage, "power_w": d.power, "current_density_a_mm2": d.current_density / 1e6,
                "temperature_rise_k": d.temperature_rise, "thesis_iterations": self.thesis.iterations}

    def table(self):
        """The row as a one-row table."""
        return text_table([self.to_dict()], ROW_COLUMNS, left=0)


@dataclasses.dataclass(eq=False)
class MagnetReport(Report):
    """The rows of a magnet scenario (one per current) and, if asked, its design search.

    ``setup`` is the :class:`~axislab.magnet.scenario.MagnetScenario` that ran.
    """

    setup: sc.MagnetScenario | None = None

    @property
    def rows(self):
        """The :class:`ForceAtCurrent` results."""
        return [r for r in self.results if isinstance(r, ForceAtCurrent)]

    @property
    def design(self):
        """The :class:`~axislab.magnet.design.DesignSearch`, or ``None``."""
        return next((r for r in self.results if isinstance(r, DesignSearch)), None)

    def table(self):
        """The title, the magnet's line, one row per current and the design search."""
        s = self.setup
        core = s.core
        lines = [self.title,
                 f"core r1 {core.core_radius / INCH:g} in, winding {core.winding_width / INCH:g} in, ring "
                 f"{core.ring_width / INCH:g} in (A1 {core.core_area / INCH**2:.2f} in², A2 "
                 f"{core.ring_area / INCH**2:.2f} in²), depth {core.depth / INCH:g} in; {s.curve.name}; "
                 f"{s.coil.turns} turns AWG {s.coil.wire_gauge} "
                 f"({'fits' if s.coil.fits(core) else 'does NOT fit'} the window); gap {s.gap / INCH:.4g} in",
                 text_table([r.to_dict() for r in self.rows], ROW_COLUMNS, left=0)]
        if self.design is not None:
            lines += ["", self.design.table()]
        return "\n".join(lines)

    def figures(self):
        """``force-vs-current`` (like Fig 6.13), ``bh-curve`` (the curve with the core's operating
        points, like Fig 6.10) and, with a design search, ``design-search``."""
        from axislab import plot

        s, rows = self.setup, self.rows
        fig = plot.figure()
        ax = fig.add_subplot()
        i = np.array([r.current for r in rows])
        ax.plot(i, [r.ideal / LBF for r in rows], ":", label="infinitely permeable iron (eq 6.24)")
        ax.plot(i, [r.thesis.force / LBF for r in rows], "s-", label="thesis's method (6.25-6.37)")
        ax.plot(i, [r.circuit.force / LBF for r in rows], "o-", label="non-linear circuit")
        ax.set_xlabel("current [A]")
        ax.set_ylabel("force [lbf]")
        ax.set_title(f"Clamp force, {s.coil.turns} turns, gap {s.gap / INCH:.4g} in (Fig 6.13)")
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
        fig2 = plot.figure()
        ax2 = fig2.add_subplot()
        b = np.linspace(0, max(s.curve.B), 400)
        ax2.plot(s.curve.field(b), b, label=s.curve.name)
        # A densely tabulated curve (the one Table 6.1 implies) would hide its line under the dots.
        ax2.plot(s.curve.H, s.curve.B, "k.", ms=6 if len(s.curve.H) <= 60 else 1.5,
                 label=f"tabulated ({len(s.curve.H)} points)")
        for k, r in enumerate(rows):
            ax2.axhline(r.circuit.core_flux_density, color="0.6", lw=0.7,
                        label="core's B at each current (non-linear circuit)" if k == 0 else None)
        ax2.set_xscale("symlog", linthresh=100)
        ax2.set_xlim(left=0)            # H >= 0: no empty negative half on the symlog axis
        ax2.set_xlabel("H [A/m]")
        ax2.set_ylabel("B [T]")
        ax2.set_title("B-H curve with the core's operating points (Fig 6.10)")
        ax2.legend(fontsize=8)
        ax2.grid(True, alpha=0.3)
        figs = {"force-vs-current": fig, "bh-curve": fig2}
        if self.design is not None:
            figs["design-search"] = self.design.figures()["search"]
        return figs


def magnet_report(scenario):
    """Force against current of a pot-core electromagnet, the coil's duty and a design search (Oei 1996, ch. 6).

    For each current of the scenario: the force by eq 6.24, by the thesis's permeability iteration
    (eqs 6.25-6.37) and by the non-linear magnetic circuit, and the coil's continuous duty; then, if the
    scenario has a ``[design]`` table, :func:`~axislab.magnet.design.search`. The design's settings are
    checked before any force is computed.

    Parameters
    ----------
    scenario : str, path or MagnetScenario
        A magnet scenario file (``docs/magnet.md``) or one read by :func:`axislab.magnet.scenario.read`.

    Returns
    -------
    MagnetReport
        A :class:`ForceAtCurrent` per current, then the :class:`~axislab.magnet.design.DesignSearch`.
        Status ``ok``; a row ``not_converged`` or ``thermal_runaway``, a search ``infeasible`` (exit 3).

    Examples
    --------
    >>> from axislab import examples
    >>> r = magnet_report(examples.path("clamp-magnet.toml"))
    >>> round(r.rows[2].ideal / LBF, 1), r.design.status, r.exit_code
    (147.9, 'ok', 0)
    """
    path = None
    if isinstance(scenario, (str, os.PathLike)):
        path, scenario = str(scenario), sc.read(scenario)
    if not isinstance(scenario, sc.MagnetScenario):
        raise InputError("scenario", scenario, "a magnet scenario file or a MagnetScenario")
    s = scenario
    if s.design is not None:
        try:
            check_search(s.core, s.curve, **s.design)
        except InputError as e:
            raise ScenarioError(f"design.{e.key}", e.value, e.expected) from None
    n, core, x = s.coil.turns, s.core, s.gap
    rows = []
    for i in s.currents:
        rows.append(ForceAtCurrent(i, ideal_force(i, n, core.core_area, core.ring_area, x),
                                   thesis_force(core, s.curve, n, i, x), circuit_force(core, s.curve, n, i, x),
                                   continuous_duty(s.coil, core, i)))
    results = list(rows)
    if s.design is not None:
        results.append(search(core, s.curve, **s.design))
    return MagnetReport("magnet", path, s.title, results, setup=s)
