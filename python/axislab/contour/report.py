"""``contour_report``: every controller of a contour scenario on every path, as one report.

This is what ``axislab contour`` runs; from Python::

    from axislab.contour import contour_report
    report = contour_report("examples/ubc-corner-500rpm.toml")
    print(report.table())
    report.results[0].timeseries()["time_s"]
"""

from __future__ import annotations

import dataclasses

from axislab.exceptions import InputError
from axislab.results import Report
from axislab.contour.run import (RUN_COLUMNS, RUN_NOTE, measure_path_errors, program_lines, run_table,
                                 warning_lines)

@dataclasses.dataclass(eq=False)
class ContourReport(Report):
    """The runs of a contour (or compare) scenario, paths outermost.

    ``figures()`` gives an overlay of every run per path and each run's own figures.
    """

    note: str = RUN_NOTE
    columns: list = dataclasses.field(default_factory=lambda: list(RUN_COLUMNS))
    corner_overlays: bool = False

    def table(self):
        """The title, one row per run and the note on what the errors are measured against."""
        if not self.results:
            return self.title
        failed = [r for r in self.results if not hasattr(r, "path_error")]
        lines = [self.title, run_table(self.results, self.columns)]
        lines += [r.table() for r in failed]
        runs = [r for r in self.results if hasattr(r, "path_error")]
        lines += warning_lines(runs) + program_lines(runs)
        lines.append(self.note)
        return "\n".join(lines)

    def figures(self):
        """``PATH-xy-all`` overlays and ``PATH-CONTROLLER-{xy,errors,currents}`` per run; with
        ``corner_overlays`` also ``PATH-corner-N``, every run overlaid at each corner."""
        from axislab.contour import plots

        runs = [r for r in self.results if hasattr(r, "path_error")]
        figs = plots.path_figures(runs)
        if self.corner_overlays:
            by_path = {}
            for r in runs:
                by_path.setdefault(r.path.name, []).append(r)
            for name, rs in by_path.items():
                if rs[0].n_axes >= 2:
                    for n, fig in enumerate(plots.corner_figures(rs, name), start=1):
                        figs[f"{name}-corner-{n}"] = fig
        return figs


def contour_report(scenario, *, controllers=None, progress=None):
    """Run every path × controller of a contour scenario (Seethaler 1993, Table 4.1).

    Parameters
    ----------
    scenario : str, path or ContourScenario
        A scenario file (``docs/scenario.md``) or one read by :func:`axislab.contour.scenario.read`.
    controllers : list of str, optional
        Run only the controllers of these names.
    progress : callable, optional
        ``progress(i, n, label)`` before each run and once at the end.

    Returns
    -------
    ContourReport
        One :class:`~axislab.contour.run.Run` per path × controller, paths outermost.
    """
    from axislab.contour import scenario as sc

    path = None
    if not isinstance(scenario, sc.ContourScenario):
        path = str(scenario)
        scenario = sc.read(scenario)
    pairs = scenario.runs()
    if controllers:
        known = {s.name for s in scenario.controllers}
        for name in controllers:
            if name not in known:
                raise InputError("--controller", name, "one of " + ", ".join(sorted(known)))
        pairs = [(p, s) for p, s in pairs if s.name in controllers]
    runs = []
    for i, (p, s) in enumerate(pairs):
        if progress:
            progress(i, len(pairs), f"{p.name}: {s.name}")
        run = scenario.machine.run(p, s, tolerance=scenario.tolerance(p))
        # Measure the path errors now (they are cached), so that the progress shown is the work done.
        measure_path_errors(run)
        runs.append(run)
    if progress:
        progress(len(pairs), len(pairs), "done")
    return ContourReport("contour", path, scenario.title, runs)
