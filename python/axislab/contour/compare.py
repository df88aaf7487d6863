"""The side-by-side comparison: every controller on the same machine, plant, saturations and paths
(Seethaler 1993, chapter 2 and Table 4.7).

A compare scenario is a contour scenario (``docs/scenario.md``: ``[machine]``, ``[axis_defaults]``,
``[[axis]]``, ``[[path]]``) whose ``[[strategy]]`` list is replaced by ``[[controller]]``:

- the state-line strategies by their preset names (``simple_servo``, ``velocity_spline``, ...);
- ``p``, ``pid``, ``pid_ff`` (section 2.4) and ``ccc`` (section 2.6), gains from :mod:`reference`;
- ``zpetc`` and ``ikf`` (section 2.5) as reference prefilters of the simple servo, optionally designed
  on a model ``model_inertia_scale`` off;
- ``planned_feed``: the path's feed planned ahead of time, then run by the simple servo.

Each row of :func:`compare` has ``controller``, ``path``, ``status``, ``traverse_time_s``,
``max_path_error``, ``rms_path_error``, ``eta`` (eq 4.9), ``peak_current_a`` and
``saturated_time_s``. A controller whose design fails is reported in its row's status; the other rows
still run.
"""

from __future__ import annotations

import copy
import dataclasses
import os

import numpy as np

from axislab import _core
from axislab.contour import reference as rf
from axislab.contour.scenario import parse
from axislab.contour.strategies import PRESETS, Strategy, preset
from axislab.exceptions import InputError, ScenarioError
from axislab.scenario import Table, load

REFERENCE_KINDS = ("p", "pid", "pid_ff", "ccc", "zpetc", "ikf", "planned_feed")
KINDS = tuple(PRESETS) + REFERENCE_KINDS
ROW_KEYS = ("controller", "path", "status", "traverse_time_s", "max_path_error", "rms_path_error", "eta",
            "peak_current_a", "saturated_time_s")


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
    contour["strategy"] = [{"kind": "simple_servo"}]
    scen = parse(copy.deepcopy(contour), str(path), os.path.dirname(os.path.abspath(str(path))))
    return CompareScenario(scen.title, scen.machine, scen.paths, controllers)


def _strategy(spec, machine):
    servo = machine.axes[0].servo
    o = spec.options
    if spec.kind in PRESETS:
        return preset(spec.kind).with_options(name=spec.name), None
    if spec.kind in ("p", "pid", "pid_ff", "ccc"):
        extra = {k: o[k] for k in ("zeta", "scale", "variable_gain") if k in o}
        return rf.strategy(spec.kind, servo, spec.name, **extra), None
    if spec.kind in ("zpetc", "ikf"):
        from axislab.contour import feedforward as ff

        scale = o.get("model_inertia_scale", 1.0)
        pre = ff.ZpetcPrefilter(inertia_scale=scale) if spec.kind == "zpetc" else \
            ff.IkfPrefilter(order=o.get("order"), cutoff=o.get("cutoff"), inertia_scale=scale)
        return Strategy(spec.name, prefilter=pre), None
    from axislab.contour import planned_feed as pf

    def plan(path):
        # The same move: never faster than the path as programmed.
        programmed = (len(path.master_samples(machine.master_period)) - 1) * machine.master_period
        return pf.planned_path(path, machine, velocity_scale=o.get("velocity_scale", 1.0), jerk=o.get("jerk"),
                               acceleration_scale=o.get("acceleration_scale", 1.0), min_duration=programmed,
                               name=path.name)
    return Strategy(spec.name), plan


def _row(spec, path, summary=None, status=None):
    row = {"controller": spec.name, "kind": spec.kind, "path": path.name}
    if summary is None:
        row.update({k: None for k in ROW_KEYS if k not in row})
        row["status"] = status
        return row
    for k in ROW_KEYS[2:]:
        row[k] = summary.get(k)
    return row


def compare(machine, paths, controllers, *, progress=None):
    """Run every controller on every path; returns ``(rows, runs)`` (a run is None where it failed)."""
    rows, runs = [], []
    pairs = [(p, c) for p in paths for c in controllers]
    for n, (path, spec) in enumerate(pairs):
        if progress:
            progress(n, len(pairs), f"{path.name}: {spec.name}")
        try:
            strategy, plan = _strategy(spec, machine)
            run_path = path
            if plan is not None:
                planned = plan(path)
                if getattr(planned, "status", "ok") != "ok":
                    rows.append(_row(spec, path, status=planned.status))
                    runs.append(None)
                    continue
                run_path = getattr(planned, "path", planned)
            run = machine.run(run_path, strategy)
        except (InputError, ValueError, ArithmeticError, ImportError) as e:
            rows.append(_row(spec, path, status=f"design failed: {e}"))
            runs.append(None)
            continue
        summary = run.summary()
        if run_path is not path:
            # A planned path is judged against the slave reference of the path it was planned from (the
            # same measure as every other row), not against its own.
            nominal = machine.reference(np.asarray(path.master_samples(machine.master_period), float), strategy)[0]
            d = _core.distance_to_polyline(np.ascontiguousarray(run.position, float), np.ascontiguousarray(nominal))
            summary["max_path_error"] = float(np.max(d))
            summary["rms_path_error"] = float(np.sqrt(np.mean(d * d)))
            speed = summary.get("path_speed")
            summary["eta"] = speed / summary["max_path_error"] if speed and summary["max_path_error"] > 0 else None
        rows.append(_row(spec, path, summary))
        runs.append(run)
    if progress:
        progress(len(pairs), len(pairs), "done")
    return rows, runs
