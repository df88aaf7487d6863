"""Contour scenarios: a TOML file describing the machine, its paths and the controllers to compare.

See ``docs/scenario.md`` for every key and ``examples/`` for the thesis's experiments.
"""

import math
import os
from dataclasses import dataclass, field

from axislab.contour.axis import ServoAxis
from axislab.contour.machine import Disturbance, Machine, MachineAxis, slave_steps
from axislab.contour.paths import CirclePath, CornerPath, ExplicitPath, LinePath
from axislab.contour.controllers import PRESETS, preset
from axislab.design.ubc_filter import METHODS, UbcFilter, design_filter
from axislab.exceptions import InputError, ScenarioError
from axislab.scenario import Table, build, load
from axislab.units import to_si

AXIS_KEYS = {
    # key: (unit, required)
    "torque_constant": ("N*m/A", True),
    "inertia": ("kg*m^2", True),
    "amplifier_gain": ("A/V", True),
    "tach_gain": ("V*s/rad", True),
    "encoder_gain": ("BLU/rad", True),
    "current_limit": ("A", True),
    "dac_gain": ("V", True),
    "encoder_resolution": ("BLU", False),
    "amplifier_time_constant": ("s", False),
    "max_speed": ("rad/s", False),
}


@dataclass(frozen=True)
class ContourScenario:
    """A parsed scenario: the machine, the named paths and the controllers."""

    title: str
    machine: Machine
    paths: tuple
    controllers: tuple
    tolerances: dict = field(default_factory=dict)

    def tolerance(self, path):
        """The path tolerance [BLU] of ``path`` (its own, else the scenario's), or None."""
        return self.tolerances.get(path.name)

    def runs(self):
        """Every ``(path, controller)`` pair, paths outermost."""
        return [(p, s) for p in self.paths for s in self.controllers]


def _merged(defaults, table, key):
    data = dict(defaults)
    for k, v in table.items():
        if isinstance(v, dict) and isinstance(data.get(k), dict):
            data[k] = {**data[k], **v}
        else:
            data[k] = v
    return Table(data, key)


def _servo(t, name):
    kw = {}
    for key, (unit, required) in AXIS_KEYS.items():
        if required:
            kw[key] = t.quantity(key, unit, positive=True)
        elif t.has(key):
            kw[key] = t.quantity(key, unit, non_negative=key != "max_speed", positive=key == "max_speed")
    if t.has("dac_max_counts"):
        kw["dac_max_counts"] = t.number("dac_max_counts")
    if t.has("dac_quantize"):
        kw["dac_quantize"] = t.boolean("dac_quantize")
    try:
        return ServoAxis(name=name, **kw)
    except InputError as e:
        raise ScenarioError(f"{t.where}.{e.key.split('.', 1)[-1]}", e.value, e.expected) from None


def _filter(t, servo, slave_period):
    method = t.string("method", "forward_difference", choices=METHODS)
    scale = t.number("gain_scale", 1.0)
    if not scale > 0:
        raise ScenarioError(t.key("gain_scale"), scale, "a number > 0")
    explicit = [k for k in ("Kp", "A", "B") if t.has(k)]
    designed = [k for k in ("zeta", "phase_lag") if t.has(k)]
    if explicit and designed:
        raise ScenarioError(t.key(explicit[0]), t.raw(explicit[0]), "either Kp, A, B or zeta, phase_lag, not both")
    # The keys are read (and checked, naming themselves) before the design, whose own errors name a
    # parameter of design_filter that is then placed in this table.
    if explicit:
        values = [t.number(k) for k in ("Kp", "A", "B")]
    else:
        zeta, lag = t.number("zeta"), t.quantity("phase_lag", "s", positive=True)
    try:
        if explicit:
            f = UbcFilter.from_discrete(servo, *values, slave_period, method)
        else:
            f = design_filter(servo, zeta=zeta, phase_lag=lag, slave_period=slave_period, method=method)
    except InputError as e:
        raise ScenarioError(t.key(e.key), e.value, e.expected) from None
    t.done()
    if scale != 1.0:
        f = UbcFilter.from_discrete(servo, f.Kp * scale, f.A, f.B, slave_period, method)
    return f


def _disturbance(t):
    by = t.string("by", choices=("time", "position"))
    unit = "s" if by == "time" else "BLU"
    pts = t.raw("points")
    if not isinstance(pts, list) or not pts or not all(isinstance(p, list) and len(p) == 2 for p in pts):
        raise ScenarioError(t.key("points"), pts, f"a list of [{unit}, torque] pairs")
    x = [to_si(f"{t.key('points')}[{i}][0]", p[0], unit) for i, p in enumerate(pts)]
    y = [to_si(f"{t.key('points')}[{i}][1]", p[1], "N*m") for i, p in enumerate(pts)]
    t.done()
    try:
        return Disturbance(by, x, y)
    except InputError as e:
        raise ScenarioError(t.key("points"), pts, e.expected) from None


def _axes(doc, slave_period):
    defaults = doc.raw("axis_defaults", {})
    if not isinstance(defaults, dict):
        raise ScenarioError("axis_defaults", defaults, "a table")
    entries = doc.raw("axis", required=True)
    if not isinstance(entries, list) or not entries:
        raise ScenarioError("axis", entries, "one or more [[axis]] tables")
    axes = []
    for i, entry in enumerate(entries):
        if not isinstance(entry, dict):
            raise ScenarioError(f"axis[{i}]", entry, "a table")
        t = _merged(defaults, entry, f"axis[{i}]")
        name = t.string("name", f"axis{i}")
        servo = _servo(t, name)
        f = _filter(t.table("filter"), servo, slave_period)
        d = _disturbance(t.table("disturbance")) if t.has("disturbance") else None
        clamp = t.quantity("clamp", "BLU") if t.has("clamp") else None
        t.done()
        axes.append(MachineAxis(servo, f, d, clamp))
    return axes


def _speed_to_blu(t, key, axes):
    """A speed in BLU/s, or an angular speed converted with the first axis's encoder gain."""
    value = t.raw(key)
    for unit, scale in (("BLU/s", 1.0), ("rad/s", axes[0].servo.encoder_gain)):
        try:
            x = to_si(t.key(key), value, unit) * scale
        except ScenarioError:
            continue
        if not x > 0:
            raise ScenarioError(t.key(key), value, "a speed > 0")
        return x
    raise ScenarioError(t.key(key), value, "a speed in BLU/s or an angular speed such as '500 rpm'")


def _gcode_path(t, axes, name, base):
    """A ``kind = "gcode"`` path: an RS-274 program read relative to the scenario (docs/gcode.md)."""
    from axislab.contour.gcode_sample import GcodePath

    file = t.string("file")
    path = file if os.path.isabs(file) else os.path.join(base, file)
    kw = {"feed_override": t.number("feed_override", 1.0)}
    if t.has("axes"):
        kw["axes"] = tuple(t.raw("axes"))
    elif all(a.servo.name in ("x", "y", "z") for a in axes):
        kw["axes"] = tuple(a.servo.name for a in axes)
    if t.has("chord_tolerance"):
        kw["chord_tolerance"] = t.quantity("chord_tolerance", "mm", positive=True)
    if t.has("rapid_feed"):
        kw["rapid_feed"] = t.quantity("rapid_feed", "mm/min", positive=True)
    for key, choices in (("chord_policy", ("slow", "keep", "raise")), ("steps", ("feed", "even")),
                         ("leading_rapids", ("position", "sample"))):
        if t.has(key):
            kw[key] = t.string(key, choices=choices)
    # A program's own errors keep their file:line:column message.
    return GcodePath.from_file(path, t.number("blu_per_mm"), name=name, **kw)


def _path(t, axes, master_period, base="."):
    kind = t.string("kind", choices=("corner", "line", "circle", "samples", "gcode"))
    name = t.string("name", kind if kind != "gcode" else os.path.splitext(os.path.basename(str(t.raw("file", "gcode"))))[0])
    if kind == "gcode":
        p = _gcode_path(t, axes, name, base)
        t.done()
        if p.n_axes != len(axes):
            raise ScenarioError(t.key("axes"), p.n_axes, f"a program in {len(axes)} axes, as many as [[axis]] tables")
        return p
    try:
        if kind == "corner":
            if t.has("speed") == t.has("increment"):
                raise ScenarioError(t.key("increment"), t.raw("increment", None), "either increment or speed")
            inc = (t.quantity("increment", "BLU", positive=True) if t.has("increment")
                   else _speed_to_blu(t, "speed", axes) * master_period)
            legs = t.raw("legs")
            start = t.quantities("start", "BLU", ["0 BLU", "0 BLU"])
            p = CornerPath(inc, legs, start, name=name)
        elif kind == "line":
            start, end = t.quantities("start", "BLU"), t.quantities("end", "BLU")
            if t.has("feed") == t.has("axis_speed"):
                raise ScenarioError(t.key("feed"), t.raw("feed", None), "either feed (path speed) or axis_speed")
            if t.has("feed"):
                feed = _speed_to_blu(t, "feed", axes)
            else:
                delta = [abs(b - a) for a, b in zip(start, end)]
                feed = _speed_to_blu(t, "axis_speed", axes) * math.hypot(*delta) / max(max(delta), 1e-300)
            p = LinePath(start, end, feed, name=name)
        elif kind == "circle":
            center = t.quantities("center", "BLU", ["0 BLU", "0 BLU"])
            radius = t.quantity("radius", "BLU", positive=True)
            if t.has("frequency") == t.has("feed"):
                raise ScenarioError(t.key("frequency"), t.raw("frequency", None), "either frequency or feed")
            freq = (t.quantity("frequency", "Hz", positive=True) if t.has("frequency")
                    else _speed_to_blu(t, "feed", axes) / (2 * math.pi * radius))
            ramp = t.quantity("ramp", "s", non_negative=True) if t.has("ramp") else 0.0
            p = CirclePath(center, radius, freq, t.number("turns", 1.0), name=name, ramp=ramp)
        else:
            rows = t.raw("samples")
            if not isinstance(rows, list) or not rows:
                raise ScenarioError(t.key("samples"), rows, "a list of rows, one number per axis, in BLU")
            p = ExplicitPath(rows, name=name)
    except InputError as e:
        if isinstance(e, ScenarioError):
            raise
        raise ScenarioError(t.key(e.key.split(".", 1)[-1]), e.value, e.expected) from None
    t.done()
    if p.n_axes != len(axes):
        raise ScenarioError(t.key("kind"), kind, f"a path in {len(axes)} axes, as many as [[axis]] tables")
    return p


def _controller(t):
    kind = t.string("kind", choices=tuple(PRESETS))
    opts = {}
    if t.has("name"):
        opts["name"] = t.string("name")
    if t.has("delta_static"):
        opts["delta_static"] = t.quantity("delta_static", "BLU", non_negative=True)
    if t.has("allowance"):
        opts["allowance"] = t.number("allowance")
    if t.has("velocity_average"):
        opts["velocity_average"] = t.integer("velocity_average")
    if t.has("compensate_mismatch"):
        opts["compensate_mismatch"] = t.boolean("compensate_mismatch")
    if t.has("feedforward"):
        opts["feedforward"] = t.boolean("feedforward")
    if t.has("spline"):
        opts["spline"] = t.string("spline")
    t.done()
    try:
        return preset(kind, **opts)
    except InputError as e:
        raise ScenarioError(t.key(e.key.split()[-1]), e.value, e.expected) from None


def _list_of_tables(doc, key):
    raw = doc.raw(key, required=True)
    if isinstance(raw, dict):
        raw = [raw]
    if not isinstance(raw, list) or not raw or not all(isinstance(x, dict) for x in raw):
        raise ScenarioError(key, raw, f"one or more [[{key}]] tables")
    return [Table(x, f"{key}[{i}]") for i, x in enumerate(raw)]


def parse(data, where="scenario", base="."):
    """Build a :class:`ContourScenario` from a parsed TOML dict; every error names its key."""
    doc = Table(data, "")
    title = doc.string("title", where)
    m = doc.table("machine")
    master_period = m.quantity("master_period", "s", positive=True)
    slave_period = m.quantity("slave_period", "s", positive=True)
    build("machine", slave_steps, master_period, slave_period)   # checked before the filters use ΔT
    kw = {}
    if m.has("integration"):
        kw["integration"] = m.string("integration", choices=("rk2", "rk4"))
    if m.has("substeps"):
        kw["substeps"] = m.integer("substeps")
        if kw["substeps"] < 1:
            raise ScenarioError("machine.substeps", kw["substeps"], "a whole number >= 1")
    if m.has("hold_timeout"):
        kw["hold_timeout"] = m.quantity("hold_timeout", "s", positive=True)
    if m.has("settle_time"):
        kw["settle_time"] = m.quantity("settle_time", "s", non_negative=True)
    if m.has("settle_band"):
        kw["settle_band"] = m.quantity("settle_band", "BLU", positive=True)
    if m.has("max_time"):
        kw["max_time"] = m.quantity("max_time", "s", positive=True)
    if m.has("divergence_limit"):
        kw["divergence_limit"] = m.quantity("divergence_limit", "BLU", positive=True)
    m.done()
    axes = _axes(doc, slave_period)
    machine = build("machine", Machine, axes, master_period=master_period, slave_period=slave_period, **kw)
    default_tol = doc.quantity("path_tolerance", "BLU", None, positive=True)
    paths, tolerances = [], {}
    for t in _list_of_tables(doc, "path"):
        tol = t.quantity("tolerance", "BLU", None, positive=True)
        p = _path(t, axes, master_period, base)
        paths.append(p)
        if tol is not None or default_tol is not None:
            tolerances[p.name] = tol if tol is not None else default_tol
    paths = tuple(paths)
    names = [p.name for p in paths]
    if len(set(names)) != len(names):
        raise ScenarioError("path", names, "distinct path names")
    # [[strategy]] is the older spelling of [[controller]] (the thesis's "state line strategies").
    if doc.has("strategy") and doc.has("controller"):
        raise ScenarioError("strategy", "...", "[[controller]] tables only (strategy is its older name)")
    key = "strategy" if doc.has("strategy") else "controller"
    controllers = tuple(_controller(t) for t in _list_of_tables(doc, key))
    snames = [s.name for s in controllers]
    if len(set(snames)) != len(snames):
        raise ScenarioError(key, snames, "distinct controller names (set name = ...)")
    doc.done()
    return ContourScenario(title, machine, paths, controllers, tolerances)


def read(path):
    """Read and check the contour scenario at ``path``."""
    return parse(load(path), str(path), os.path.dirname(os.path.abspath(str(path))))
