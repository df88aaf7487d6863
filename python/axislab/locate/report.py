"""``locate_report``: the optical hole locator against the lamp's intensity (what ``axislab locate`` runs).

From Python::

    from axislab.locate import locate_report
    report = locate_report("examples/locate-casing.toml")
    print(report.table())
    [r.name for r in report.results if not r.ok]       # the scans whose method lost a hole
    report.study.like_table_7_1("half_range")

Statuses: a scan measured by one method at one intensity is ``ok`` when every hole on its line was
found, ``lost`` when one was missed (the signal never crossed the threshold over it) or merged with its
neighbour (the web between them never showed); ``lost`` exits 3.
"""

from __future__ import annotations

import dataclasses
import os

from axislab.exceptions import InputError
from axislab.locate import scenario as sc
from axislab.locate.study import IntensityStudy, intensity_study
from axislab.results import Report


@dataclasses.dataclass(eq=False)
class LocateReport(Report):
    """The results of a locate scenario; ``study`` is the :class:`~axislab.locate.IntensityStudy`.

    Its table and figures span the results: per line every hole by every method and intensity, and the
    signals and errors of :meth:`IntensityStudy.figures`.
    """

    study: IntensityStudy | None = None

    def table(self):
        """The title and the study's table."""
        return self.title + "\n" + self.study.table()

    def figures(self):
        """``signal-LINE-AXIS-IINTENSITY`` and ``errors-LINE-AXIS`` (:meth:`IntensityStudy.figures`)."""
        return self.study.figures()


def locate_report(scenario):
    """Scan a backlit casing at each lamp intensity and measure its holes with each method (Oei 1996, ch. 7).

    The thesis's fixed half-range threshold (section 7.2, Table 7.1) beside a threshold at half each
    hole's own swing, with and without the gain kept in range (section 7.3).

    Parameters
    ----------
    scenario : str, path or LocateScenario
        A locate scenario file (``docs/locate.md``) or one made by :func:`axislab.locate.scenario.read`
        or :func:`~axislab.locate.scenario.from_dict`.

    Returns
    -------
    LocateReport
        Its results: a :class:`~axislab.locate.study.LocatorSetup`, a
        :class:`~axislab.locate.ScanMeasurement` per line, method and intensity (``ok``, or ``lost`` when
        a hole was missed or merged: exit 3), the :class:`~axislab.locate.study.Table71Comparison` and the
        :class:`~axislab.locate.study.IntensitySpread`.

    Examples
    --------
    >>> from axislab.locate.scenario import from_dict
    >>> r = locate_report(from_dict({"intensities": [1.0, 2.0], "methods": ["half_range"]}))
    >>> [(m.name, m.status) for m in r.results[1:5]]   # doctest: +NORMALIZE_WHITESPACE
    [('line-0-x-I1-half_range', 'ok'), ('line-0-x-I2-half_range', 'lost'),
     ('line-1-z-I1-half_range', 'ok'), ('line-1-z-I2-half_range', 'ok')]
    >>> r.exit_code
    3
    """
    path = None
    if isinstance(scenario, (str, os.PathLike)):
        path, scenario = str(scenario), sc.read(scenario)
    if not isinstance(scenario, sc.LocateScenario):
        raise InputError("scenario", scenario, "a locate scenario file or a LocateScenario")
    s = scenario
    st = intensity_study(s.casing, s.intensities, sensor=s.sensor, circuit=s.circuit, lines=s.lines,
                         methods=s.methods, seed=s.seed, autorange_target=s.autorange_target)
    return LocateReport("locate", path, s.title, st.results(), study=st)
