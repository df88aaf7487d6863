"""``bend_report`` and ``moves_report``: what ``axislab bend`` and ``axislab bend --moves`` run.

From Python::

    from axislab.bending import bend_report, moves_report
    report = bend_report(angles=[30, 60, 90], parts=10)      # Table 5.4
    print(report.table())
    [r.status for r in report.results]
    moves_report().figures()["moves"]                        # Figs 4.4, 4.7, 4.9 together

Statuses: a bend run is ``ok`` when its last measured angle is within the tolerance of the target,
``overshoot`` when a bend went past the target by more than the tolerance (never corrected: bending
back would harden the part), ``not_converged`` when the iterations ran out short of it; a batch's
statistics take the first status of their parts that is not ``ok``. Anything but ``ok`` makes the
command exit 3. A move of the arm is ``ok`` unless its loop ``diverged``.
"""

from __future__ import annotations

import dataclasses
import os

from axislab.bending._checks import finite
from axislab.bending import algorithms, studies
from axislab.bending.arm import MOVE_COLUMNS, ArmMove
from axislab.bending.batch import BatchStatistics, run_batch, statistics_table
from axislab.bending.cell import BendingCell, check_budget
from axislab.bending.comparison import DEFAULT_OPTIONS, AlgorithmComparison, compare_algorithms
from axislab.bending.scenario import BendScenario, default_scenario, overridden, read
from axislab.bending.studies import SinusoidResponse, moves_figure
from axislab.exceptions import InputError
from axislab.results import Report, Result
from axislab.tables import fixed, general, text_table

RUN_COLUMNS = [
    ("target [deg]", "target_deg", general(4)),
    ("part", "part", str),
    ("status", "status", str),
    ("bends", "bends", str),
    ("measured [deg]", "final_measured_deg", fixed(2)),
    ("true [deg]", "final_true_deg", fixed(2)),
    ("time [s]", "elapsed_s", fixed(2)),
]


def _scenario(scenario):
    """``(path or None, BendScenario)``."""
    if scenario is None:
        return None, default_scenario()
    if isinstance(scenario, BendScenario):
        return None, scenario
    if isinstance(scenario, (str, os.PathLike)):
        return str(scenario), read(scenario)
    raise InputError("scenario", scenario, "a bend scenario file, a BendScenario or None (the default)")


def describe(s):
    """One line: the algorithm, the material and the arm of a scenario."""
    arm = s.arm
    what = (", ".join(s.compare) + " compared") if s.compare else f"{s.algorithm} algorithm"
    return (f"{what}, material {s.material.name} (yield {s.material.yield_angle:.2f}°, "
            f"hardening {s.material.hardening:g}), arm {arm.mode} {arm.move_kind}"
            + (f" + {arm.shaper}" if arm.shaper else ""))


@dataclasses.dataclass(eq=False)
class BendReport(Report):
    """The bend runs of a scenario and, for a batch, each angle's statistics.

    ``setup`` is the :class:`~axislab.bending.scenario.BendScenario` that ran.
    """

    setup: BendScenario | None = None

    @property
    def runs(self):
        """The :class:`~axislab.bending.algorithms.BendRun` results."""
        return [r for r in self.results if isinstance(r, algorithms.BendRun)]

    @property
    def statistics(self):
        """The :class:`~axislab.bending.batch.BatchStatistics` results (a batch only)."""
        return [r for r in self.results if isinstance(r, BatchStatistics)]

    @property
    def comparisons(self):
        """The :class:`~axislab.bending.comparison.AlgorithmComparison` results (``compare`` only)."""
        return [r for r in self.results if isinstance(r, AlgorithmComparison)]

    def table(self):
        """The scenario's line; each run's bends (one part per angle), or one row per part and Table 5.4's
        statistics (a batch), or the comparison's rows (``compare``)."""
        lines = [f"{self.title}: {describe(self.setup)}" if self.setup else self.title]
        if self.comparisons:
            return "\n".join(lines + ["", *(c.table() for c in self.comparisons)])
        stats = self.statistics
        if not stats:
            lines += ["", *("\n\n".join(r.table() for r in self.runs)).splitlines()]
        else:
            rows = [r.to_dict() for r in self.runs]
            lines += ["", f"{len(rows)} parts:", text_table(rows, RUN_COLUMNS, left=0),
                      "", f"batch of {stats[0].parts} parts per angle (Table 5.4), spread "
                          f"{self.setup.spread if self.setup else float('nan'):g}; protractor to 5 arc minutes:",
                      statistics_table(stats)]
        return "\n".join(lines)

    def figures(self):
        """One part per angle: ``bends-NAME`` (Figs 5.7, 5.8, 5.13) and ``arm-NAME`` (the arm's moves) per
        run. A batch: ``readings-NAME`` per angle (each part's bender and protractor readings). A
        comparison: ``comparison`` (bends per part against the target, per algorithm)."""
        figs = {}
        if self.comparisons:
            return {"comparison": self.comparisons[0].figures()["bends"]}
        stats = self.statistics
        if stats:
            for s in stats:
                figs[f"readings-{s.target:g}deg"] = s.figures()["readings"]
            return figs
        for r in self.runs:
            for key, fig in r.figures().items():
                figs[f"{key}-{r.name}"] = fig
        return figs


def bend_report(scenario=None, *, material=None, angles=None, algorithm=None, gain=None, bound=None,
                tolerance=None, hardening=None, max_iterations=None, parts=None, spread=None, seed=None,
                mode=None, move=None, shaper=None):
    """Bend parts to each angle with the proportional, the curvature (Oei 1996, ch. 5) or the learning
    algorithm.

    One part per angle (``parts = 1``) bends the scenario's material to each angle, the measurement
    seeded ``seed + i`` for the i-th angle, and keeps the arm's moves as time series. ``parts = N >= 2``
    bends N parts per angle drawn from the material with ``spread`` (Table 5.4) and adds each angle's
    statistics. The size, ``parts × angles × max_iterations`` bends, is checked against
    :data:`~axislab.bending.cell.MAX_BENDS` (and the arm samples against
    :data:`~axislab.bending.cell.MAX_ARM_SAMPLES`) before the first bend.

    Parameters
    ----------
    scenario : str, path, BendScenario or None
        A bend scenario file (``docs/bending.md``), a parsed one, or ``None`` for
        :func:`~axislab.bending.scenario.default_scenario` (phosphor bronze, 45°, curvature).
    material, angles, algorithm, gain, bound, tolerance, hardening : optional
        Override the scenario (``axislab bend``'s options; ``None`` keeps the scenario's value).
    max_iterations, parts, spread, seed, mode, move, shaper : optional
        As above; each is checked and described in :func:`~axislab.bending.scenario.overridden`.

    Returns
    -------
    BendReport
        A :class:`~axislab.bending.algorithms.BendRun` per angle; or, for a batch, per angle its parts'
        runs followed by its :class:`~axislab.bending.batch.BatchStatistics`; or, with the scenario's
        ``compare``, one :class:`~axislab.bending.comparison.AlgorithmComparison` (not ok when some part
        of some algorithm ends out of tolerance). Status ``ok``: within
        the tolerance; ``overshoot`` or ``not_converged`` otherwise (exit 3).

    Examples
    --------
    >>> r = bend_report(angles=[45], seed=1)
    >>> [(x.name, x.status, x.bends <= 5) for x in r.results], r.exit_code
    ([('45deg', 'ok', True)], 0)
    >>> bend_report(parts=0)
    Traceback (most recent call last):
    ...
    axislab.exceptions.InputError: parts = 0: expected a whole number in 1..100000
    """
    path, s = _scenario(scenario)
    s = overridden(s, material=material, angles=angles, algorithm=algorithm, gain=gain, bound=bound,
                   tolerance=tolerance, hardening=hardening, max_iterations=max_iterations, parts=parts,
                   spread=spread, seed=seed, mode=mode, move=move, shaper=shaper)
    run = algorithms.ALGORITHMS[s.algorithm]
    if s.compare:
        check_budget(s.arm, s.bends, key="parts × angles × max_iterations × algorithms")
        shared = {"tolerance": s.options["tolerance"], "max_iterations": s.options["max_iterations"]}
        options = {name: (dict(s.options) if name == s.algorithm else {**DEFAULT_OPTIONS[name], **shared})
                   for name in s.compare}
        results = [compare_algorithms(s.material, s.angles, s.parts, names=s.compare, seed=s.seed, spread=s.spread,
                                      options=options, arm=s.arm, gauge=s.gauge)]
    elif s.parts == 1:
        check_budget(s.arm, s.bends, keep_moves=True, key="angles × max_iterations")
        names = {}
        results = []
        for i, a in enumerate(s.angles):
            base = f"{a:g}deg"
            names[base] = names.get(base, 0) + 1
            name = base if names[base] == 1 else f"{base}-{names[base]}"
            cell = BendingCell(s.material, arm=s.arm, gauge=s.gauge, seed=s.seed + i)
            results.append(run(cell, a, keep_moves=True, name=name, **s.options))
    else:
        check_budget(s.arm, s.bends, key="parts × angles × max_iterations")
        results = []
        for stats in run_batch(s.material, s.angles, s.parts, algorithm=s.algorithm, seed=s.seed, spread=s.spread,
                               arm=s.arm, gauge=s.gauge, **s.options):
            results += [*stats.runs, stats]
    return BendReport("bend", path, s.title, results, setup=s)


@dataclasses.dataclass(frozen=True, eq=False)
class ArmLoop(Result):
    """The arm's closed loop: its controller and its least damped mode (the one a shaper cancels)."""

    arm_mode: str
    kp: int
    kd: int
    period: float
    mode_frequency: float
    mode_damping_ratio: float

    name = "arm-loop"
    status = "ok"

    def to_dict(self):
        """``name``, ``status``, ``arm_mode`` (``linear`` or ``card``), ``kp``, ``kd``, ``period_s``,
        ``mode_frequency_hz``, ``mode_damping_ratio``."""
        return {"name": self.name, "status": self.status, "arm_mode": self.arm_mode, "kp": self.kp, "kd": self.kd,
                "period_s": self.period, "mode_frequency_hz": self.mode_frequency,
                "mode_damping_ratio": self.mode_damping_ratio}

    def table(self):
        """One line."""
        return (f"bender arm, {self.arm_mode} mode, Kp = {self.kp}, Kd = {self.kd}, T = {self.period:g} s; "
                f"closed-loop mode {self.mode_frequency:.2f} Hz, ζ = {self.mode_damping_ratio:.3f}")


@dataclasses.dataclass(eq=False)
class MovesReport(Report):
    """The arm's loop, its response to each move shape, the low-gain step and the sinusoids."""

    def _of(self, kind):
        return [r for r in self.results if isinstance(r, kind)]

    def table(self):
        """The loop's line, one row per move shape, and the lines of Figs 4.3 and 4.6."""
        loop, moves = self._of(ArmLoop), self._of(ArmMove)
        shapes, low = moves[:-1], moves[-1]
        lines = [self.title, *(r.table() for r in loop),
                 text_table([m.to_dict() for m in shapes], MOVE_COLUMNS, left=1),
                 f"Fig 4.3, Kp = 6, Kd = 25000, {low.target:g}° step: {low.final:.2f}° after "
                 f"{low.duration:.1f} s (steady-state error {low.target - low.final:.2f}°, no integrator)"]
        lines += [r.table() for r in self._of(SinusoidResponse)]
        return "\n".join(lines)

    def figures(self):
        """``moves`` (every shape's arm angle overlaid), ``low-gain-step`` (Fig 4.3) and
        ``sinusoid-FREQhz`` (Fig 4.6)."""
        moves = self._of(ArmMove)
        figs = {"moves": moves_figure(moves[:-1]), "low-gain-step": moves[-1].figures()["angle"]}
        for r in self._of(SinusoidResponse):
            figs[r.name] = r.figures()["response"]
        return figs


def moves_report(scenario=None, *, mode=None, distance=90.0, sinusoids=(0.5, 7.95)):
    """The arm's response to each move shape under the card's PD filter (Oei 1996, Figs 4.3-4.9).

    What ``axislab bend --moves`` runs: the closed loop's mode, every shape of
    :data:`~axislab.bending.studies.MOVE_SHAPES` over ``distance``, the low-gain step of Fig 4.3 and
    the sinusoids of Fig 4.6, all on the scenario's arm (its gains, period and ``mode``).

    Parameters
    ----------
    scenario : str, path, BendScenario or None
        Where the arm comes from; ``None``: the default arm.
    mode : {"linear", "card"}, optional
        Overrides the arm's mode.
    distance : float
        The moves [deg].
    sinusoids : sequence of float
        Fig 4.6's frequencies [Hz], 20 cycles each.

    Returns
    -------
    MovesReport
        An :class:`ArmLoop`, an :class:`~axislab.bending.arm.ArmMove` per shape (with time series), the
        low-gain step (an ArmMove) and a :class:`~axislab.bending.studies.SinusoidResponse` per
        frequency; an ArmMove is ``ok`` unless its loop diverged.

    Examples
    --------
    >>> r = moves_report(sinusoids=())
    >>> shaped = next(m for m in r.results if m.name == "trapezoid + ZV")
    >>> shaped.to_dict()["overshoot_percent"], r.exit_code
    (0.0, 0)
    """
    path, s = _scenario(scenario)
    arm = s.arm if mode is None else dataclasses.replace(s.arm, mode=mode)
    distance = finite("distance", distance)
    if isinstance(sinusoids, (int, float)):
        sinusoids = [sinusoids]
    sinusoids = list(sinusoids)
    if len(sinusoids) > 20:
        raise InputError("sinusoids", sinusoids, "at most 20 frequencies")
    f, z = arm.closed_loop_mode()
    results = [ArmLoop(arm.mode, arm.kp, arm.kd, arm.period, f, z)]
    results += studies.move_study(arm, distance)
    results.append(studies.low_gain_step(arm, distance))
    results += [studies.sinusoid_response(fr, arm, cycles=20) for fr in sinusoids]
    return MovesReport("bend", path, f"{s.title}: the arm's moves ({distance:g}°)", results)
