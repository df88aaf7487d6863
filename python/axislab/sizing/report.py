"""``size_report``: a motor catalogue ranked for an axis, as one report (Pasch 1984, ch. 2).

This is what ``axislab size`` runs; from Python::

    from axislab.sizing import size_report
    report = size_report("examples/mit-robot-axis.toml", top=5)
    print(report.table())
    report.results[0].to_dict()["acceleration_g"]

Statuses: a motor that fails a check is a ranking outcome, not a failed run. Each such motor has the
status ``infeasible`` (its ``reasons`` say which check and by how much); the report is ``ok`` when at
least one motor is feasible, and ``no_feasible_motor`` (exit code 3) when none is.
"""

from __future__ import annotations

import dataclasses
import numbers
import os

from axislab.exceptions import InputError
from axislab.results import Report
from axislab.sizing.motor_table import COLUMNS, COLUMNS_NOTE, motor_table
from axislab.sizing.rank import rank_motors
from axislab.sizing.spec import G

__all__ = ["SizingReport", "size_report", "motor_table", "spec_lines", "COLUMNS", "COLUMNS_NOTE"]

def spec_lines(scenario):
    """The lines above the ranking: load and move, the specified profile, the transmissions, the catalogue.

    Examples
    --------
    >>> from axislab.sizing import scenario as sc
    >>> s = sc.parse({"load": {"mass": "10 kg"}, "move": {"distance": "0.2 m", "time": "0.3 s", "dwell": "1 s"}})
    >>> spec_lines(s)[:2]
    ['M = 10 kg, d = 0.2 m, t = 0.3 s, dwell 1 s', 'transmissions: any ratio (continuous)']
    """
    sp = scenario.spec
    ld, mv = sp.load, sp.move
    parts = [f"M = {ld.mass:.4g} kg", f"d = {mv.distance:g} m"]
    notes = []
    if mv.mode == "acceleration":
        p = mv.profile()
        parts += [f"a = {mv.acceleration / G:.3g} g", f"v = {mv.speed:g} m/s"]
        notes.append(f"specified move: {p.move_time:.4g} s" + (" (triangular)" if p.triangular else ""))
        if p.triangular:
            notes.append(p.note(mv.speed))
    else:
        parts.append(f"t = {mv.time:g} s")
    if mv.duty_cycle is not None:
        parts.append(f"duty cycle {mv.duty_cycle:g}")
    elif mv.dwell:
        parts.append(f"dwell {mv.dwell:g} s")
    cat = scenario.catalogue
    src = f"{len(cat)} motors from {cat.path or 'memory'}"
    if cat.skipped:
        src += f" ({len(cat.skipped)} rows skipped for missing " + ", ".join(
            sorted({k for s in cat.skipped for k in s.missing})) + ")"
    trans = "any ratio (continuous)" if scenario.options is None else ", ".join(o.label for o in scenario.options)
    return [", ".join(parts), *notes, f"transmissions: {trans}", src]


@dataclasses.dataclass(eq=False)
class SizingReport(Report):
    """The ranked motors of a sizing scenario (:class:`~axislab.sizing.MotorResult`, best first).

    ``status`` is ``"ok"`` when at least one motor is feasible and ``"no_feasible_motor"`` when none
    is: an infeasible motor alone does not make ``axislab size`` exit 3. ``figures()`` draws Fig 3,
    Fig 12 and the ratio choice for the scenario (:func:`~axislab.sizing.charts.size_figures`).
    """

    parsed_scenario: object = None
    not_shown: int = 0

    @property
    def status(self):
        """``"ok"`` if some motor is feasible, else ``"no_feasible_motor"``."""
        return "ok" if any(r.ok for r in self.results) else "no_feasible_motor"

    def table(self):
        """The title, the load and move, the ranking, and why each infeasible motor shown fails."""
        lines = [self.title, *spec_lines(self.parsed_scenario), motor_table(self.results), COLUMNS_NOTE]
        if self.not_shown:
            lines.append(f"({self.not_shown} more motors not shown; --top 0 shows all)")
        for r in self.results:
            if not r.feasible:
                lines.append(f"  {r.rank}. {r.motor.name}: " + "; ".join(r.reasons))
        if not self.ok:
            lines.append("no motor of the catalogue passes every check (status no_feasible_motor)")
        return "\n".join(lines)

    def figures(self):
        """``fig3-catalogue``, ``fig12-velocity-limited`` and ``ratio-choice``, drawn now."""
        from axislab.sizing import charts

        return charts.size_figures(self.parsed_scenario, self.results)


def size_report(scenario, *, top=0):
    """Rank a sizing scenario's motor catalogue: each motor at its best ratio, checked (Pasch 1984, ch. 2).

    Each motor gets the transmission option (or the continuous ratio) that passes every check with the
    highest acceleration (eq 1, eq 10 with losses; eq 13 corrected for the continuous optimum) or the
    shortest move (eqs 21-27), as :func:`~axislab.sizing.rank_motors` documents.

    Parameters
    ----------
    scenario : str, path or SizingScenario
        A sizing scenario file (``docs/sizing.md``) or one read by :func:`axislab.sizing.scenario.read`.
    top : int, optional
        Keep only the first ``top`` motors of the ranking (0: all).

    Returns
    -------
    SizingReport
        One :class:`~axislab.sizing.MotorResult` per motor, best first; ``status`` ``"ok"`` if any
        motor is feasible, else ``"no_feasible_motor"``.

    Raises
    ------
    InputError
        A bad scenario (naming its key) or a negative ``top``.

    Examples
    --------
    >>> from axislab import examples
    >>> report = size_report(examples.path("mit-robot-axis.toml"), top=3)
    >>> [r.motor.name for r in report.results], report.status, report.not_shown
    (['Yaskawa SGM7A-70A', 'Yaskawa SGM7A-50A', 'Yaskawa SGM7A-40A'], 'ok', 19)
    >>> report.results[0].to_dict()["option"]
    'lead 40 mm'
    """
    from axislab.sizing import scenario as sc

    if isinstance(top, bool) or not isinstance(top, numbers.Integral):
        raise TypeError(f"top must be a whole number, not {type(top).__name__}")
    if top < 0:
        raise InputError("top", top, "a count >= 0 of motors to show (0: all)")
    path = None
    if not isinstance(scenario, sc.SizingScenario):
        if not isinstance(scenario, (str, os.PathLike)):
            raise TypeError(f"scenario must be a path or a SizingScenario, not {type(scenario).__name__}")
        path = str(scenario)
        scenario = sc.read(scenario)
    results = rank_motors(scenario.catalogue, scenario.spec, scenario.options)
    shown = results[:top] if top else results
    title = scenario.title or "Motors ranked for an axis (Pasch 1984, ch. 2)"
    return SizingReport("size", path if path is not None else scenario.path, title, shown,
                        parsed_scenario=scenario, not_shown=len(results) - len(shown))
