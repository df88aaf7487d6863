"""The side-by-side comparison: every controller on the same machine, plant, saturations and paths
(Seethaler 1993, chapter 2 and Table 4.7).

A compare scenario is a contour scenario (``docs/scenario.md``: ``[machine]``, ``[axis_defaults]``,
``[[axis]]``, ``[[path]]``) whose ``[[controller]]`` tables may also name the reference controllers:

- the state-line strategies by their preset names (``simple_servo``, ``velocity_spline``, ...);
- ``p``, ``pid``, ``pid_ff`` (section 2.4) and ``ccc`` (section 2.6), gains from :mod:`reference`;
- ``zpetc`` and ``ikf`` (section 2.5) as reference prefilters of the simple servo, optionally designed
  on a model ``model_inertia_scale`` off;
- ``planned_feed``: the path's feed planned ahead of time, then run by the simple servo.

:func:`compare_report` runs them all (``axislab compare``): a :class:`~axislab.contour.run.Run` per
path and controller, or a :class:`FailedRun` where a controller's design fails, while the others still
run.
"""

from __future__ import annotations

import copy
import dataclasses
import os

import numpy as np

from axislab.contour import reference as rf
from axislab.contour.scenario import parse
from axislab.contour.controllers import PRESETS, Controller, preset
from axislab.exceptions import InputError, ScenarioError
from axislab.results import Result
from axislab.scenario import Table, load
from axislab.tables import fixed

REFERENCE_KINDS = ("p", "pid", "pid_ff", "ccc", "zpetc", "ikf", "planned_feed")
KINDS = tuple(PRESETS) + REFERENCE_KINDS


@dataclasses.dataclass(frozen=True)
class ControllerSpec:
    """One ``[[controller]]``."""

    name: str
    kind: str
    options: dict


@dataclasses.dataclass(frozen=True)
class CompareScenario:
    """A parsed compare scenario."""

    title: str
    machine: object
    paths: tuple
    controllers: tuple
    tolerances: dict = dataclasses.field(default_factory=dict)


def _controllers(items):
    if not isinstance(items, list) or not items:
        raise ScenarioError("controller", items, "a list of [[controller]] tables")
    out, names = [], set()
    for i, raw in enumerate(items):
        t = Table(raw, f"controller[{i}]")
        kind = t.string("kind", choices=KINDS)
        default = PRESETS[kind].name if kind in PRESETS else {
            "p": "P", "pid": "PID", "pid_ff": "PID + feedforward", "ccc": "cross-coupled", "zpetc": "ZPETC",
            "ikf": "IKF", "planned_feed": "planned feed"}[kind]
        name = t.string("name", default)
        if name in names:
            raise ScenarioError(t.key("name"), name, "a name not used by an earlier [[controller]]")
        opts = {}
        for key in ("zeta", "scale", "model_inertia_scale", "velocity_scale", "acceleration_scale"):
            if t.has(key):
                opts[key] = t.number(key)
        if t.has("variable_gain"):
            opts["variable_gain"] = t.boolean("variable_gain")
        if t.has("order"):
            opts["order"] = t.integer("order")
        if t.has("jerk"):
            opts["jerk"] = t.quantity("jerk", "BLU/s^3", positive=True)
        if t.has("cutoff"):
            opts["cutoff"] = t.quantity("cutoff", "Hz", positive=True)
        t.done()
        names.add(name)
        out.append(ControllerSpec(name, kind, opts))
    return tuple(out)


def read(path):
    """Parse the compare scenario at ``path``."""
    data = load(path)
    if "strategy" in data:
        raise ScenarioError("strategy", "...", "[[controller]] tables in a compare scenario")
    controllers = _controllers(data.get("controller"))
    contour = {k: v for k, v in data.items() if k != "controller"}
    contour["controller"] = [{"kind": "simple_servo"}]
    scen = parse(copy.deepcopy(contour), str(path), os.path.dirname(os.path.abspath(str(path))))
    return CompareScenario(scen.title, scen.machine, scen.paths, controllers, scen.tolerances)


def _controller(spec, machine):
    servo = machine.axes[0].servo
    o = spec.options
    if spec.kind in PRESETS:
        return preset(spec.kind).with_options(name=spec.name), None
    if spec.kind in ("p", "pid", "pid_ff", "ccc"):
        extra = {k: o[k] for k in ("zeta", "scale", "variable_gain") if k in o}
        return rf.controller(spec.kind, servo, spec.name, **extra), None
    if spec.kind in ("zpetc", "ikf"):
        from axislab.contour import feedforward as ff

        scale = o.get("model_inertia_scale", 1.0)
        pre = ff.ZpetcPrefilter(inertia_scale=scale) if spec.kind == "zpetc" else \
            ff.IkfPrefilter(order=o.get("order"), cutoff=o.get("cutoff"), inertia_scale=scale)
        return Controller(spec.name, prefilter=pre), None
    from axislab.contour import planned_feed as pf

    def plan(path):
        # The same move: never faster than the path as programmed.
        programmed = (len(path.master_samples(machine.master_period)) - 1) * machine.master_period
        return pf.planned_path(path, machine, velocity_scale=o.get("velocity_scale", 1.0), jerk=o.get("jerk"),
                               acceleration_scale=o.get("acceleration_scale", 1.0), min_duration=programmed,
                               name=path.name)
    return Controller(spec.name), plan


@dataclasses.dataclass(eq=False)
class FailedRun(Result):
    """A controller that could not be run on a path (its design or plan failed); the others still run."""

    controller: str
    path_name: str
    status: str
    message: str

    @property
    def name(self):
        """``path: controller``."""
        return f"{self.path_name}: {self.controller}"

    def status_text(self):
        """The status and why."""
        return f"{self.status}: {self.message}"

    def to_dict(self):
        """``controller``, ``path``, ``status`` and ``message``; the measures of a run are absent."""
        return {"controller": self.controller, "path": self.path_name, "status": self.status,
                "message": self.message}

    def table(self):
        """One line."""
        return f"{self.name}: {self.status_text()}"


def compare(machine, paths, controllers, *, progress=None, tolerances=None):
    """Run every controller on every path, paths outermost.

    Returns a list with a :class:`~axislab.contour.run.Run` per pair, or a :class:`FailedRun` where the
    controller's design or plan failed. A planned path's run is judged against the slave reference of
    the path it was planned from, the same measure as every other row. ``tolerances`` maps path names to
    their path tolerance [BLU].
    """
    tolerances = tolerances or {}
    results = []
    pairs = [(p, c) for p in paths for c in controllers]
    for n, (path, spec) in enumerate(pairs):
        if progress:
            progress(n, len(pairs), f"{path.name}: {spec.name}")
        try:
            controller, plan = _controller(spec, machine)
            run_path = path
            if plan is not None:
                planned = plan(path)
                if getattr(planned, "status", "ok") != "ok":
                    results.append(FailedRun(spec.name, path.name, "plan_failed", planned.status))
                    continue
                run_path = getattr(planned, "path", planned)
            run = machine.run(run_path, controller, tolerance=tolerances.get(path.name))
        except (InputError, ValueError, ArithmeticError, ImportError) as e:
            results.append(FailedRun(spec.name, path.name, "design_failed", str(e)))
            continue
        if run_path is not path:
            master = np.asarray(path.master_samples(machine.master_period), float)
            nominal = machine.reference(master, controller)[0]
            run = dataclasses.replace(run, path=path, master=master, slave_reference=nominal)
        results.append(run)
    if progress:
        progress(len(pairs), len(pairs), "done")
    return results


COMPARE_NOTE = "eta = path velocity / path error (eq 4.9); errors against the programmed slave reference path."


def compare_report(scenario, *, progress=None):
    """Every ``[[controller]]`` of a compare scenario on every ``[[path]]`` (Seethaler 1993, Table 4.7).

    Parameters
    ----------
    scenario : str, path or CompareScenario
    progress : callable, optional
        ``progress(i, n, label)`` before each run.

    Returns
    -------
    ContourReport
        A :class:`~axislab.contour.run.Run` or :class:`FailedRun` per path × controller.
    """
    from axislab.contour.report import ContourReport, RUN_COLUMNS

    path = None
    if not isinstance(scenario, CompareScenario):
        path = str(scenario)
        scenario = read(scenario)
    results = compare(scenario.machine, scenario.paths, scenario.controllers, progress=progress,
                      tolerances=scenario.tolerances)
    columns = [c for c in RUN_COLUMNS if c[1] not in ("max_path_error_master_blu", "hold_time_s", "stop_error_blu")]
    columns.append(("saturated [s]", "saturated_time_s", fixed(3)))
    return ContourReport("compare", path, scenario.title, results, note=COMPARE_NOTE, columns=columns,
                         corner_overlays=True)
