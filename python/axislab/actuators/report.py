"""``actuator_report``: an actuator scenario's step runs and studies, as one report (Pasch 1984, ch. 5-6).

This is what ``axislab actuator`` runs; from Python::

    from axislab.actuators import actuator_report
    report = actuator_report("examples/hybrid-actuator.toml")
    print(report.table())
    report.results[0].timeseries()["position_counts"]

Statuses: a step run is ``ok`` when it ends settled on its set point, ``not_settled`` when it does
not (inside the widest of 2 % of the step, the hold band and one count, over the run's last 5 %), and
``diverged`` when the core stopped it; either of the last two makes the command exit 3. A study is a
measurement: it is ``ok`` unless one of its member runs diverged (members that overshoot or do not
settle are what Figs 39-40 show; each row carries its run's status).
"""

from __future__ import annotations

import dataclasses
import os

from axislab.actuators import _checks as ck
from axislab.actuators import studies as st
from axislab.actuators.controller import DigitalController
from axislab.actuators.hybrid import HybridActuator
from axislab.actuators.run import simulate
from axislab.actuators.step_table import STEP_COLUMNS, step_table
from axislab.exceptions import InputError
from axislab.results import Report

__all__ = ["ActuatorReport", "actuator_report", "run_step", "run_study", "gains_line", "step_table",
           "STEP_COLUMNS"]

def gains_line(actuator, controller):
    """The controller's gains (Pasch 1984, eqs 50-52) and the analog loop's, as one line of text.

    Examples
    --------
    >>> from axislab.actuators import HybridActuator, DigitalController
    >>> gains_line(HybridActuator.pasch(), DigitalController()).split(": ")[1][:10]
    'K = 0.7436'
    """
    K, kv, ka = controller.gains(actuator)
    ks, kacc, _ = actuator.analog_loop()
    return (f"gains (eqs 50-52, A = {controller.A:g}, B = {controller.B:g}, ω = {controller.omega:g} rad/s): "
            f"K = {K:.4g}, Kv = {kv:.4g} s, Ka = {ka:.4g} s²; analog loop: K_s = {ks:.4g} A·s/rad, "
            f"K_a = {kacc:.4g} A·s²/rad, i_off = {actuator.offset_current():.4g} A")


def run_step(step, actuator, controller):
    """Run one ``[[step]]`` (a :class:`~axislab.actuators.scenario.StepSpec`) of an actuator scenario.

    On the ``linear`` model the actuator is :meth:`HybridActuator.linear` and the controller is
    :meth:`DigitalController.linearised`: no hold mode (the linear brake is a torque source), exact
    counts and a fixed direction (Fig 26's loop reverses neither valve nor brake).

    Returns
    -------
    ActuatorRun
        Named after the step.

    Examples
    --------
    >>> from axislab.actuators import HybridActuator, DigitalController
    >>> from axislab.actuators.scenario import StepSpec
    >>> step = StepSpec("up", 50.0, 0.3, "linear", 0.0, 0.0, False)
    >>> run = run_step(step, HybridActuator.pasch(), DigitalController(hold_band=3))
    >>> run.name, run.model, run.status
    ('up', 'linear', 'ok')
    """
    from axislab.actuators.scenario import STEP_SUBSTEPS, StepSpec

    if not isinstance(step, StepSpec):
        raise TypeError(f"step must be a StepSpec, not {type(step).__name__}")
    if not isinstance(actuator, HybridActuator) or not isinstance(controller, DigitalController):
        raise TypeError("run_step takes a HybridActuator and a DigitalController")
    linear = step.model == "linear"
    act = actuator.linear() if linear else actuator
    ctrl = controller.linearised() if linear else controller
    duration = ck.positive("duration", step.duration)
    ck.plant_steps(f"{step.name}: duration", max(2.0, duration / ctrl.period), STEP_SUBSTEPS, what=f"{duration:g} s")
    n = max(2, int(round(duration / ctrl.period)))
    run = simulate(act, ctrl, [step.size] * n, disturbance=step.disturbance, offset_error=step.offset_error,
                   start_holding=step.start_holding, substeps=STEP_SUBSTEPS)
    return dataclasses.replace(run, name=step.name, model=step.model)


def run_study(name, actuator, controller):
    """Run the study ``name`` of an actuator scenario's ``studies`` list for its actuator.

    ``no_reversal_border`` and ``three_real_border`` (:func:`~axislab.actuators.studies.border_study`,
    Figs 34-38), ``sample_periods`` (Fig 39), ``step_sizes`` (Fig 40), ``disturbance`` (Figs 44-46,
    three studies), ``gain_sign`` (section 6.1's two rules side by side) and ``dwell`` (the start from
    hold and the reversal of section 7.1). The border, disturbance, gain-sign and dwell studies use the
    controller's hold band (3 counts if it has none).

    Returns
    -------
    list of ActuatorStudy

    Examples
    --------
    >>> from axislab.actuators import HybridActuator, DigitalController
    >>> run_study("fig99", HybridActuator.pasch(), DigitalController())
    Traceback (most recent call last):
    ...
    axislab.exceptions.InputError: study = 'fig99': expected one of no_reversal_border, three_real_border, sample_periods, step_sizes, disturbance, gain_sign, dwell
    """
    from axislab.actuators.scenario import STUDIES

    if name not in STUDIES:
        raise InputError("study", name, "one of " + ", ".join(STUDIES))
    band = controller.hold_band or 3.0
    if name in ("no_reversal_border", "three_real_border"):
        border = "no_reversal" if name == "no_reversal_border" else "three_real"
        return [st.border_study(border, actuator=actuator, hold_band=band)]
    if name == "sample_periods":
        return [st.sample_period_study(actuator=actuator)]
    if name == "step_sizes":
        return [st.step_size_study(actuator=actuator)]
    from axislab.actuators import direction

    if name == "gain_sign":
        return [direction.gain_sign_study(actuator=actuator, controller=dataclasses.replace(controller, hold_band=band))]
    if name == "dwell":
        return [direction.dwell_study(actuator=actuator, controller=dataclasses.replace(controller, hold_band=band))]
    return list(st.disturbance_study(actuator=actuator, hold_band=band).values())


@dataclasses.dataclass(eq=False)
class ActuatorReport(Report):
    """The step runs (:class:`~axislab.actuators.ActuatorRun`) and the studies
    (:class:`~axislab.actuators.studies.ActuatorStudy`) of an actuator scenario, in that order.

    ``table()`` prints the gains, one table of the steps and each study's table; ``figures()`` gives
    ``operating-region`` (Fig 24), ``step-NAME`` per step and ``study-NAME`` per study.
    """

    parsed_scenario: object = None

    @property
    def steps(self):
        """The step runs."""
        return [r for r in self.results if not isinstance(r, st.ActuatorStudy)]

    @property
    def studies(self):
        """The studies."""
        return [r for r in self.results if isinstance(r, st.ActuatorStudy)]

    def table(self):
        """The title, the gains, the steps' table and each study's table."""
        scen = self.parsed_scenario
        lines = [self.title, gains_line(scen.actuator, scen.controller)]
        if self.steps:
            lines.append(step_table(self.steps))
        text = "\n".join(lines)
        return "\n\n".join([text, *(s.table() for s in self.studies)])

    def figures(self):
        """``operating-region``, ``step-NAME`` for each step and ``study-NAME`` for each study, drawn now."""
        from axislab.actuators import plots

        figs = {"operating-region": plots.operating_region_figure(self.parsed_scenario.actuator)}
        for r in self.results:
            kind = "study" if isinstance(r, st.ActuatorStudy) else "step"
            for key, fig in r.figures().items():
                figs[f"{kind}-{r.name}" if key in ("response", "responses") else f"{kind}-{r.name}-{key}"] = fig
        return figs


def actuator_report(scenario):
    """Run every ``[[step]]`` of an actuator scenario and the studies it lists (Pasch 1984, ch. 5-6).

    Parameters
    ----------
    scenario : str, path or ActuatorScenario
        An actuator scenario file (``docs/actuator.md``) or one read by
        :func:`axislab.actuators.scenario.read`.

    Returns
    -------
    ActuatorReport
        One :class:`~axislab.actuators.ActuatorRun` per step (status ``ok``, ``not_settled`` or
        ``diverged``), then one :class:`~axislab.actuators.studies.ActuatorStudy` per study (three for
        ``disturbance``).

    Examples
    --------
    >>> from axislab.actuators.scenario import parse
    >>> report = actuator_report(parse({"controller": {"hold_band": 3}, "step": [{"size": 50}]}))
    >>> [(r.name, r.status) for r in report.results], report.exit_code
    ([('50 counts, nonlinear', 'ok')], 0)
    """
    from axislab.actuators import scenario as sc

    path = None
    if not isinstance(scenario, sc.ActuatorScenario):
        if not isinstance(scenario, (str, os.PathLike)):
            raise TypeError(f"scenario must be a path or an ActuatorScenario, not {type(scenario).__name__}")
        path = str(scenario)
        scenario = sc.read(scenario)
    results = [run_step(s, scenario.actuator, scenario.controller) for s in scenario.steps]
    for name in scenario.studies:
        results += run_study(name, scenario.actuator, scenario.controller)
    return ActuatorReport("actuator", path if path is not None else scenario.path, scenario.title, results,
                          parsed_scenario=scenario)
