"""``axislab locate`` scenarios: the casing, the probe, the circuit, the scan lines, the lamp intensities
and the methods, from TOML (Oei 1996, ``Oei (1996)`` ch. 7).

Lengths may carry any unit pint knows (``"0.020 in"``, ``"0.5 mm"``); a bare number is metres. Every key
is listed in ``docs/locate.md``; unknown keys are errors.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

from axislab.exceptions import ScenarioError
from axislab.locate.geometry import Casing, Hole
from axislab.locate.optics import Phototransistor, Sensor, _check_line, _intensity, samples
from axislab.locate.study import STUDY_METHODS, TABLE_7_1_INTENSITIES, ScanLine, default_lines
from axislab.scenario import Table, build, check_top_keys, load

__all__ = ["LocateScenario", "read", "from_dict"]

TOP_KEYS = {"title", "casing", "sensor", "circuit", "scan", "intensities", "methods", "seed"}


@dataclass(frozen=True)
class LocateScenario:
    """Everything ``axislab locate`` runs.

    Examples
    --------
    >>> s = from_dict({"intensities": [1.0, 1.4], "sensor": {"aperture": "0.020 in"}})
    >>> s.intensities, s.methods, len(s.casing.holes), [l.axis for l in s.lines]
    ((1.0, 1.4), ('half_range', 'local_swing'), 6, ['x', 'z'])
    """

    title: str
    casing: Casing
    sensor: Sensor
    circuit: Phototransistor
    lines: tuple
    intensities: tuple
    methods: tuple
    seed: int
    autorange_target: float


def _pair(t, name, positive=False):
    value = t.raw(name)
    if not isinstance(value, list) or len(value) != 2:
        raise ScenarioError(t.key(name), value, "two lengths [along x, along z]")
    xs = t.quantities(name, "m")
    if positive:
        for i, x in enumerate(xs):
            if not x > 0:
                raise ScenarioError(f"{t.key(name)}[{i}]", value[i], "a length > 0")
    return tuple(xs)


def casing_from(t: Table):
    """The casing: ``holes`` (a list of ``{centre, size}``), or a ``grid`` table, or Fig 7.5's default."""
    if t.has("holes") and t.has("grid"):
        raise ScenarioError(t.key("grid"), t.raw("grid"), "either holes or grid, not both")
    if t.has("holes"):
        holes = t.raw("holes")
        if not isinstance(holes, list) or not holes:
            raise ScenarioError(t.key("holes"), holes, "a non-empty list of {centre, size} tables")
        made = []
        for i, h in enumerate(holes):
            ht = Table(h, f"{t.key('holes')}[{i}]")
            made.append(build(ht.where, Hole, centre=_pair(ht, "centre"), size=_pair(ht, "size", positive=True)))
            ht.done()
        casing = build(t.where, Casing, holes=made)
    elif t.has("grid"):
        g = t.table("grid")
        kw = dict(rows=g.integer("rows"), columns=g.integer("columns"),
                  width=g.quantity("width", "m", positive=True), height=g.quantity("height", "m", positive=True),
                  gap_x=g.quantity("gap_x", "m", non_negative=True), gap_z=g.quantity("gap_z", "m", non_negative=True))
        if g.has("origin"):
            kw["origin"] = _pair(g, "origin")
        g.done()
        casing = build(g.where, Casing.grid, **kw)
    else:
        casing = Casing.thesis()
    t.done()
    return casing


def sensor_from(t: Table):
    """The probe: ``aperture``, ``standoff``, ``half_angle``, ``profile``."""
    kw = {}
    if t.has("aperture"):
        kw["aperture"] = t.quantity("aperture", "m", positive=True)
    if t.has("standoff"):
        kw["standoff"] = t.quantity("standoff", "m", non_negative=True)
    if t.has("half_angle"):
        kw["half_angle"] = math.radians(t.quantity("half_angle", "deg", non_negative=True))
    if t.has("profile"):
        kw["profile"] = t.string("profile", choices=("disc", "gaussian"))
    t.done()
    return build(t.where, Sensor, **kw)


def circuit_from(t: Table):
    """The circuit: ``gain``, ``saturation``, ``dark``, ``noise``, ``response``, ``inverted``, and the
    ``autorange_target``."""
    kw = {}
    for key, positive in (("gain", True), ("saturation", True), ("dark", False), ("noise", False)):
        if t.has(key):
            kw[key] = t.quantity(key, "V", positive=positive, non_negative=not positive)
    if t.has("response"):
        kw["response"] = t.string("response", choices=("hard", "smooth"))
    if t.has("inverted"):
        kw["inverted"] = t.boolean("inverted")
    target = t.number("autorange_target", 0.8)
    if not 0 < target < 1:
        raise ScenarioError(t.key("autorange_target"), target, "a fraction of the output range, 0 < x < 1")
    t.done()
    return build(t.where, Phototransistor, **kw), target


def lines_from(data, casing, sensor):
    """``[scan]`` (one line) or ``[[scan]]`` (several); default an x and a z line through hole 0."""
    if data is None:
        return tuple(default_lines(casing, sensor))
    if isinstance(data, dict):
        tables = [Table(data, "scan")]
    elif isinstance(data, list) and data:
        tables = [Table(d, f"scan[{i}]") for i, d in enumerate(data)]
    else:
        raise ScenarioError("scan", data, "a [scan] table or a non-empty [[scan]] list")
    lines = []
    for t in tables:
        axis = t.string("axis", choices=("x", "z"))
        start, stop = t.quantity("start", "m"), t.quantity("stop", "m")
        step = t.quantity("step", "m", 0.0005 * 0.0254, positive=True)
        at = t.quantity("at", "m", None)
        t.done()
        line = build(t.where, ScanLine, axis=axis, start=start, stop=stop, step=step, at=at)
        build(t.where, samples, start=line.start, stop=line.stop, step=line.step)
        i = 0 if axis == "x" else 1
        at = casing.holes[0].centre[1 - i] if line.at is None else line.at
        build(t.where, _check_line, casing=casing, sensor=sensor, axis=axis, start=line.start, stop=line.stop,
               at=at)
        lines.append(line)
    return tuple(lines)


def from_dict(data, where="scenario"):
    """A :class:`LocateScenario` from parsed TOML."""
    check_top_keys(data, TOP_KEYS)
    top = Table(data, "")
    title = top.string("title", where)
    casing = casing_from(top.table("casing", {}))
    sensor = sensor_from(top.table("sensor", {}))
    circuit, target = circuit_from(top.table("circuit", {}))
    lines = lines_from(top.raw("scan", None), casing, sensor)
    raw = top.raw("intensities", list(TABLE_7_1_INTENSITIES.values()))
    if not isinstance(raw, list) or not raw:
        raise ScenarioError("intensities", raw, "a non-empty list of relative intensities > 0")
    intensities = []
    for i, x in enumerate(raw):
        if isinstance(x, bool) or not isinstance(x, (int, float)):
            raise ScenarioError(f"intensities[{i}]", x, "a relative intensity > 0")
        intensities.append(build("", _intensity, x, f"intensities[{i}]"))
    raw = top.raw("methods", ["half_range", "local_swing"])
    if not isinstance(raw, list) or not raw:
        raise ScenarioError("methods", raw, "a non-empty list of " + ", ".join(STUDY_METHODS))
    for i, m in enumerate(raw):
        if m not in STUDY_METHODS:
            raise ScenarioError(f"methods[{i}]", m, "one of " + ", ".join(STUDY_METHODS))
    methods = tuple(dict.fromkeys(raw))
    seed = top.integer("seed", 0)
    if seed < 0:
        raise ScenarioError("seed", seed, "a whole number >= 0")
    top.done()
    return LocateScenario(title, casing, sensor, circuit, lines, tuple(intensities), methods, seed, target)


def read(path):
    """Parse the locate scenario at ``path``."""
    if os.path.isdir(path):
        raise ScenarioError("scenario", str(path), "a TOML file (this is a folder)")
    return from_dict(load(path), str(path))
