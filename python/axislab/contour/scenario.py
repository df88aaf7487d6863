"""Contour scenarios: a TOML file describing the machine, its paths and the controllers to compare.

See ``docs/scenario.md`` for every key and ``examples/`` for the thesis's experiments.
"""

import math
import os
import dataclasses
from dataclasses import dataclass, field

from axislab.contour.axis import ServoAxis
from axislab.contour.machine import Disturbance, Machine, MachineAxis, slave_steps
from axislab.contour.paths import CirclePath, CornerPath, ExplicitPath, LinePath
from axislab.contour.controllers import PRESETS, preset
from axislab.design.ubc_filter import METHODS, UbcFilter, design_filter
from axislab.exceptions import InputError, ScenarioError
from axislab.scenario import Table, build, load
from axislab.units import quantity, to_si

AXIS_KEYS = {
    # key: (unit, required)
    "torque_constant": ("N*m/A", True),
    "inertia": ("kg*m^2", True),
    "amplifier_gain": ("A/V", True),
    "tach_gain": ("V*s/rad", True),
    "encoder_gain": ("BLU/rad", True),          # or encoder_counts (_encoder)
    "current_limit": ("A", True),
    "dac_gain": ("V", True),
    "encoder_resolution": ("BLU", False),
    "amplifier_time_constant": ("s", False),
    "max_speed": ("rad/s", False),
}
#: Two descriptions of one axis (encoder_gain and encoder_counts, blu_per_mm and screw_lead) must agree
#: to this fraction: 636.6198 BLU/rad, the thesis's 4000 counts per revolution written to 7 digits, does.
AGREE = 1e-4
PROGRAM_AXES = ("x", "y", "z")


@dataclass(frozen=True)
class ContourScenario:
    """A parsed scenario: the machine, the named paths and the controllers."""

    title: str
    machine: Machine
    paths: tuple
    controllers: tuple
    tolerances: dict = field(default_factory=dict)
    program_axes: tuple = ()
    program_delta: frozenset = frozenset()

    def tolerance(self, path):
        """The path tolerance [BLU] of ``path`` (its own, else the scenario's), or None."""
        return self.tolerances.get(path.name)

    def runs(self):
        """Every ``(path, controller)`` pair, paths outermost. A controller given ``delta_static =
        "program"`` (its name in ``program_delta``) takes its δ from each program's G64 P."""
        out = []
        for p in self.paths:
            for s in self.controllers:
                if s.name in self.program_delta:
                    s = dataclasses.replace(s, delta_static=_program_tolerance("delta_static", p))
                out.append((p, s))
        return out


def _merged(defaults, table, key):
    data = dict(defaults)
    for k, v in table.items():
        if isinstance(v, dict) and isinstance(data.get(k), dict):
            data[k] = {**data[k], **v}
        else:
            data[k] = v
    return Table(data, key)


def _agree(a, b):
    return abs(a - b) <= AGREE * max(abs(a), abs(b))


def _encoder(t):
    """``(encoder_gain [BLU/rad], blu_per_mm or None)`` of an [[axis]]: the gain as written or from the
    encoder's counts per revolution, and BLU per mm as written or from the screw lead."""
    gain = t.quantity("encoder_gain", "BLU/rad", positive=True) if t.has("encoder_gain") else None
    if t.has("encoder_counts"):
        counts = t.quantity("encoder_counts", "BLU", positive=True)
        if gain is not None and not _agree(gain, counts / (2 * math.pi)):
            raise ScenarioError(t.key("encoder_counts"), t.raw("encoder_counts"),
                                f"counts per revolution that agree with {t.key('encoder_gain')} = "
                                f"{t.raw('encoder_gain')!r} ({gain:.7g} BLU/rad = {gain * 2 * math.pi:.7g} "
                                "counts per revolution) within 0.01 %: give one of encoder_gain and encoder_counts")
        gain = counts / (2 * math.pi) if gain is None else gain
    elif gain is None:
        t.quantity("encoder_gain", "BLU/rad", positive=True)     # missing: the message names it
    bpm = t.quantity("blu_per_mm", "BLU/mm", positive=True) if t.has("blu_per_mm") else None
    if t.has("screw_lead"):
        raw = t.raw("screw_lead")
        # pint counts a turn as 2π (dimensionless): "5 mm/turn" converted to mm would read as 0.8 mm.
        per_turn = "turn" in str(quantity(t.key("screw_lead"), raw).units)
        lead = t.quantity("screw_lead", "mm/turn" if per_turn else "mm", positive=True)
        from_lead = gain * 2 * math.pi / lead
        if bpm is not None and not _agree(bpm, from_lead):
            raise ScenarioError(t.key("screw_lead"), raw,
                                f"a lead that agrees with {t.key('blu_per_mm')} = {t.raw('blu_per_mm')!r}: "
                                f"{gain * 2 * math.pi:.7g} counts per revolution over {lead:.7g} mm is "
                                f"{from_lead:.7g} BLU/mm; give one of blu_per_mm and screw_lead")
        bpm = from_lead if bpm is None else bpm
    return gain, bpm


def _program_axis(t, name):
    """The program axis (x, y or z) an [[axis]] follows: ``program_axis``, else its name if x/y/z."""
    if t.has("program_axis"):
        axis = t.string("program_axis").lower()
        if axis not in PROGRAM_AXES:
            raise ScenarioError(t.key("program_axis"), t.raw("program_axis"), "one of x, y, z")
        return axis
    return name.lower() if name.lower() in PROGRAM_AXES else None


def _servo(t, name):
    kw = {}
    kw["encoder_gain"], kw["blu_per_mm"] = _encoder(t)
    for key, (unit, required) in AXIS_KEYS.items():
        if key == "encoder_gain":
            continue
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
    axes, program = [], []
    for i, entry in enumerate(entries):
        if not isinstance(entry, dict):
            raise ScenarioError(f"axis[{i}]", entry, "a table")
        t = _merged(defaults, entry, f"axis[{i}]")
        name = t.string("name", f"axis{i}")
        program.append(_program_axis(t, name))
        if program[-1] is not None and program[-1] in program[:-1]:
            raise ScenarioError(t.key("program_axis"), program[-1],
                                "a program axis no other [[axis]] follows (set program_axis on each)")
        servo = _servo(t, name)
        f = _filter(t.table("filter"), servo, slave_period)
        d = _disturbance(t.table("disturbance")) if t.has("disturbance") else None
        clamp = t.quantity("clamp", "BLU") if t.has("clamp") else None
        t.done()
        axes.append(MachineAxis(servo, f, d, clamp))
    return axes, tuple(program)


class _Lengths:
    """The lengths and speeds of one [[path]] table, in BLU on each machine axis or in mm.

    A length is in BLU (a bare number, as before) or in any length unit ("20 mm", "0.5 in"), which the
    axis's ``blu_per_mm`` converts; a speed is in BLU/s, an angular speed (the first axis's encoder
    gain converts it) or a travel speed ("600 mm/min", "10 in/min", "5 mm/s"). A circle or a corner
    whose size is in mm on two axes of different BLU/mm is built in mm (every length and speed then in
    length units) and scaled axis by axis (:class:`~axislab.contour.paths.ScaledPath`).
    """

    def __init__(self, t, axes):
        self.t, self.axes = t, axes
        self.k = [a.servo.blu_per_mm for a in axes]
        self.mm_space = False

    def _no_factor(self, key, value, i):
        return ScenarioError(key, value, f"a length in BLU: axis {self.axes[i].name} has no BLU definition (add "
                             "blu_per_mm, or screw_lead with encoder_counts, to its [[axis]] to give lengths in mm)")

    @staticmethod
    def _first(key, value, units, expected):
        """``(kind, x)`` in the first of ``units`` (``(kind, unit, scale)``) that ``value`` converts to."""
        for kind, unit, scale in units:
            try:
                return kind, to_si(key, value, unit) * scale
            except ScenarioError:
                continue
        raise ScenarioError(key, value, expected)

    def _read(self, key, value):
        """``("blu", x)`` or ``("mm", x)``."""
        return self._first(key, value, (("blu", "BLU", 1.0), ("mm", "mm", 1.0)),
                           "a length in BLU, mm or in (e.g. '5000 BLU' or '20 mm')")

    def _speed(self, key, value):
        """``("blu", BLU/s)`` or ``("mm", mm/s)``."""
        units = (("blu", "BLU/s", 1.0), ("blu", "rad/s", self.axes[0].servo.encoder_gain), ("mm", "mm/s", 1.0))
        return self._first(key, value, units, "a speed in BLU/s, mm/min, in/min, mm/s or an angular speed such as "
                           "'500 rpm'")

    def plan(self, scalars, n=2):
        """Decide whether the path is built in mm: some of ``scalars`` (keys of one length or speed for
        the first ``n`` axes together) are in mm and those axes differ in BLU/mm."""
        k = self.k[:n]
        if None in k or all(x == k[0] for x in k):
            return
        for key in scalars:
            if self.t.has(key):
                read = self._speed if key in ("feed", "speed") else self._read
                if read(self.t.key(key), self.t.raw(key))[0] == "mm":
                    self.mm_space = True

    def _common(self, key, value, n=2):
        """The one BLU/mm of the first ``n`` axes, for a length or speed given in mm."""
        k = self.k[:n]
        for i, x in enumerate(k):
            if x is None:
                raise self._no_factor(key, value, i)
        return k[0]   # equal: plan() builds the path in mm otherwise

    def _blu_in_mm(self, key, value):
        names = ", ".join(a.name for a in self.axes[:2])
        return ScenarioError(key, value, f"a length or speed in mm or in, as the path's size: the axes {names} differ "
                             f"in blu_per_mm ({', '.join(f'{x:g}' for x in self.k[:2])}), so one value in BLU "
                             "means two lengths")

    def scalar(self, name, positive=True):
        """A length that applies to the first two axes together (an increment, a radius)."""
        key, value = self.t.key(name), self.t.raw(name)
        kind, x = self._read(key, value)
        if self.mm_space:
            if kind == "blu":
                raise self._blu_in_mm(key, value)
        elif kind == "mm":
            x *= self._common(key, value)
        if positive and not x > 0:
            raise ScenarioError(key, value, "a length > 0")
        return x

    def speed(self, name, n=2):
        """A path or axis speed [BLU/s, or mm/s when the path is built in mm]."""
        key, value = self.t.key(name), self.t.raw(name)
        kind, x = self._speed(key, value)
        if not x > 0:
            raise ScenarioError(key, value, "a speed > 0")
        if self.mm_space:
            if kind == "blu":
                raise self._blu_in_mm(key, value)
            return x
        return x * self._common(key, value, n) if kind == "mm" else x

    def travel_speed(self, name):
        """``("blu", BLU/s)`` or ``("mm", mm/s)`` of a speed along a line, for :meth:`line_feed`."""
        key, value = self.t.key(name), self.t.raw(name)
        kind, x = self._speed(key, value)
        if not x > 0:
            raise ScenarioError(key, value, "a speed > 0")
        return kind, x

    def point(self, name, default=...):
        """One coordinate per axis, each in BLU or in a length unit [BLU, or mm when built in mm]."""
        value = self.t.raw(name, default)
        key = self.t.key(name)
        if not isinstance(value, list) or not value:
            raise ScenarioError(key, value, "a non-empty list of lengths, one per axis (BLU, mm or in)")
        out = []
        for i, x in enumerate(value):
            kind, q = self._read(f"{key}[{i}]", x)
            if i < len(self.k) and kind != ("mm" if self.mm_space else "blu"):
                if self.k[i] is None:
                    raise self._no_factor(f"{key}[{i}]", x, i)
                q = q / self.k[i] if self.mm_space else q * self.k[i]
            out.append(q)
        return out

    def line_feed(self, name, start, end, fastest_axis=False):
        """The path speed [BLU/s] of a line from ``start`` to ``end`` [BLU] whose feed (path speed, or the
        speed of its fastest axis) is ``name``: a feed in mm/min sets the time of the move in mm, axis by
        axis, so that axes of different BLU/mm keep the line straight."""
        kind, x = self.travel_speed(name)
        delta = [abs(b - a) for a, b in zip(start, end)]
        length = math.hypot(*delta)
        if kind == "blu":
            return x * length / max(max(delta), 1e-300) if fastest_axis else x
        key, value = self.t.key(name), self.t.raw(name)
        mm = []
        for i, d in enumerate(delta):
            if i < len(self.k) and self.k[i] is None:
                raise self._no_factor(key, value, i)
            mm.append(d / self.k[i] if i < len(self.k) else d)
        travel = max(mm) if fastest_axis else math.hypot(*mm)
        # The time of the move is the travel over the speed; its BLU path speed is its BLU length over that.
        return x * length / travel if travel > 0 else x * self._common(key, value, len(self.k))

    def factors(self):
        """Each axis's BLU/mm, for the :class:`~axislab.contour.paths.ScaledPath` of a path built in mm."""
        return tuple(self.k)


def _ignore_axes(t, default):
    """The [[path]]'s ``ignore_axes`` (else the machine's), checked: program axes from X Y Z."""
    if not t.has("ignore_axes"):
        return default
    raw = t.raw("ignore_axes")
    if not isinstance(raw, list) or not all(isinstance(a, str) for a in raw):
        raise ScenarioError(t.key("ignore_axes"), raw, "a list of program axes from X Y Z, e.g. [\"Z\"]")
    return tuple(raw)


def _gcode_factors(t, axes, program_axes):
    """BLU per mm of a G-code path: the path's own ``blu_per_mm`` (older scenarios), else each
    [[axis]]'s; one number when the axes agree, a tuple of one per axis when they differ."""
    k = [a.servo.blu_per_mm for a in axes]
    if t.has("blu_per_mm"):
        own = t.number("blu_per_mm")
        for a, x in zip(axes, k):
            if x is not None and not _agree(own, x):
                raise ScenarioError(t.key("blu_per_mm"), own,
                                    f"the axes' own BLU per mm ({a.name}: {x:.7g}), or no blu_per_mm on the path "
                                    "(the [[axis]] tables define it)")
        return own
    missing = [a.name for a, x in zip(axes, k) if x is None]
    if missing:
        raise ScenarioError(t.key("blu_per_mm"), "missing",
                            f"this key, or blu_per_mm (or screw_lead with encoder_counts) in the [[axis]] of "
                            f"{', '.join(missing)}")
    return k[0] if all(x == k[0] for x in k) else tuple(k)


def _gcode_path(t, axes, name, base, program_axes=(), ignore_axes=()):
    """A ``kind = "gcode"`` path: an RS-274 program read relative to the scenario (docs/gcode.md)."""
    from axislab.contour.gcode import read as read_program
    from axislab.contour.gcode_sample import GcodePath, _ignored

    file = t.string("file")
    path = file if os.path.isabs(file) else os.path.join(base, file)
    kw = {"feed_override": t.number("feed_override", 1.0)}
    if t.has("axes"):
        kw["axes"] = tuple(t.raw("axes"))
    elif program_axes and all(p is not None for p in program_axes):
        kw["axes"] = tuple(program_axes)
    ignore = _ignore_axes(t, ignore_axes)
    if ignore:
        try:
            kw["ignore_axes"] = _ignored(ignore, tuple(str(a).lower() for a in kw.get("axes", ("x", "y"))))
        except InputError as e:
            raise ScenarioError(t.key("ignore_axes") if t.has("ignore_axes") else "machine.ignore_axes",
                                list(ignore), e.expected) from None
    if t.has("chord_tolerance"):
        kw["chord_tolerance"] = t.quantity("chord_tolerance", "mm", positive=True)
    if t.has("rapid_feed"):
        kw["rapid_feed"] = t.quantity("rapid_feed", "mm/min", positive=True)
    if t.has("max_feed"):
        kw["max_feed"] = t.quantity("max_feed", "mm/min", positive=True)
    for key, choices in (("chord_policy", ("slow", "keep", "raise")), ("steps", ("feed", "even")),
                         ("leading_rapids", ("position", "sample"))):
        if t.has(key):
            kw[key] = t.string(key, choices=choices)
    k = _gcode_factors(t, axes, program_axes)
    tools = _tool_table(t, base)
    # A program's own errors keep their file:line:column message.
    program = read_program(path, tools=tools, block_delete=t.boolean("block_delete", False))
    return GcodePath(program, k, name=name, **kw)


def _tool_table(t, base):
    """The tool table of a G-code path: ``tool_table = "FILE"`` (LinuxCNC's .tbl format, in
    ``tool_table_units``, mm by default) or ``tools = [{number = 1, z = "12.5 mm"}, ...]``; None without."""
    from axislab.contour.gcode import read_tool_table

    if t.has("tool_table") and t.has("tools"):
        raise ScenarioError(t.key("tools"), t.raw("tools"), "either tool_table (a file) or tools, not both")
    if t.has("tool_table"):
        file = t.string("tool_table")
        units = t.string("tool_table_units", "mm", choices=("mm", "in"))
        return read_tool_table(file if os.path.isabs(file) else os.path.join(base, file), units=units)
    if not t.has("tools"):
        return None
    entries = t.raw("tools")
    if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries):
        raise ScenarioError(t.key("tools"), entries, 'a list of tables such as {number = 1, z = "12.5 mm"}')
    table = {}
    for i, entry in enumerate(entries):
        e = Table(entry, f"{t.key('tools')}[{i}]")
        number = e.integer("number")
        if number < 0 or number in table:
            raise ScenarioError(e.key("number"), number, "distinct tool numbers >= 0")
        table[number] = {axis: e.quantity(axis, "mm") for axis in ("x", "y", "z", "diameter") if e.has(axis)}
        e.done()
    return table


def _samples_scale(t, axes, n):
    """Factor per column of ``samples`` from their ``unit`` (BLU, else a length unit with blu_per_mm)."""
    unit = t.string("unit", "BLU")
    if unit in ("BLU", "blu"):
        return None
    mm = to_si(t.key("unit"), f"1 {unit}", "mm")
    scale = []
    for a in axes[:n]:
        if a.servo.blu_per_mm is None:
            raise ScenarioError(t.key("unit"), unit, f"BLU: axis {a.name} has no BLU definition (add blu_per_mm, or "
                                "screw_lead with encoder_counts, to its [[axis]] to give samples in mm)")
        scale.append(mm * a.servo.blu_per_mm)
    return scale


def _program_tolerance(key, path):
    """``tolerance = "program"``: the G64 P the part program asks for, in BLU, as the run's tolerance."""
    program = getattr(path, "program", None)
    if program is None:
        raise ScenarioError(key, "program", 'a quantity in BLU ("program" is for kind = "gcode" paths)')
    p_mm = program.path_tolerance
    if p_mm is None:
        raise ScenarioError(key, "program", f"a quantity in BLU: {program.source} sets no G64 P tolerance "
                            "during its feed moves")
    k = path.blu_per_mm
    factors = set(k) if isinstance(k, tuple) else {k}
    if len(factors) != 1:
        raise ScenarioError(key, "program", "a quantity in BLU: the axes differ in BLU per mm, so a G64 P in mm "
                            "is no one number of BLU")
    return p_mm * factors.pop()


def _path(t, axes, master_period, base=".", program_axes=(), ignore_axes=()):
    from axislab.contour.paths import ScaledPath

    kind = t.string("kind", choices=("corner", "line", "circle", "samples", "gcode"))
    name = t.string("name", kind if kind != "gcode" else os.path.splitext(os.path.basename(str(t.raw("file", "gcode"))))[0])
    if kind == "gcode":
        from axislab.contour.gcode import GcodeError

        try:
            p = _gcode_path(t, axes, name, base, program_axes, ignore_axes)
        except InputError as e:
            if isinstance(e, (GcodeError, ScenarioError)):
                raise                      # a program's file:line:column, or a key already named
            # The path's own checks name their argument (feed_override, path.chord_tolerance, program
            # file): name the scenario key instead, with the value as the file wrote it.
            key = {"program file": "file", "program": "file"}.get(e.key, e.key.split(".", 1)[-1])
            value = list(e.value) if isinstance(e.value, tuple) else e.value
            raise ScenarioError(t.key(key), value, e.expected) from None
        t.done()
        if p.n_axes != len(axes):
            raise ScenarioError(t.key("axes"), p.n_axes, f"a program in {len(axes)} axes, as many as [[axis]] tables")
        return p
    u = _Lengths(t, axes)
    try:
        if kind == "corner":
            if t.has("speed") == t.has("increment"):
                raise ScenarioError(t.key("increment"), t.raw("increment", None), "either increment or speed")
            u.plan(("increment", "speed"))
            inc = u.scalar("increment") if t.has("increment") else u.speed("speed") * master_period
            legs = t.raw("legs")
            start = u.point("start", ["0 BLU", "0 BLU"]) if t.has("start") else [0.0, 0.0]
            p = CornerPath(inc, legs, start, name=name)
        elif kind == "line":
            start, end = u.point("start"), u.point("end")
            if t.has("feed") == t.has("axis_speed"):
                raise ScenarioError(t.key("feed"), t.raw("feed", None), "either feed (path speed) or axis_speed")
            if t.has("feed"):
                feed = u.line_feed("feed", start, end)
            else:
                feed = u.line_feed("axis_speed", start, end, fastest_axis=True)
            p = LinePath(start, end, feed, name=name)
        elif kind == "circle":
            u.plan(("radius", "feed"))
            center = u.point("center") if t.has("center") else [0.0, 0.0]
            radius = u.scalar("radius")
            if t.has("frequency") == t.has("feed"):
                raise ScenarioError(t.key("frequency"), t.raw("frequency", None), "either frequency or feed")
            freq = (t.quantity("frequency", "Hz", positive=True) if t.has("frequency")
                    else u.speed("feed") / (2 * math.pi * radius))
            ramp = t.quantity("ramp", "s", non_negative=True) if t.has("ramp") else 0.0
            p = CirclePath(center, radius, freq, t.number("turns", 1.0), name=name, ramp=ramp)
        else:
            rows = t.raw("samples")
            if not isinstance(rows, list) or not rows:
                raise ScenarioError(t.key("samples"), rows, "a list of rows, one number per axis, in BLU")
            p = ExplicitPath(rows, name=name)
            scale = _samples_scale(t, axes, p.n_axes)
            if scale is not None and p.n_axes == len(axes):
                p = ExplicitPath(p.samples * scale, name=name)
        if u.mm_space:
            p = ScaledPath(p, u.factors(), name=name)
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
    from_program = t.raw("delta_static", None) == "program"
    if t.has("delta_static") and not from_program:
        try:
            opts["delta_static"] = t.quantity("delta_static", "BLU", non_negative=True)
        except ScenarioError as e:
            raise ScenarioError(e.key, e.value, 'a quantity in BLU >= 0 such as "10 BLU", or "program" (each G-code '
                                "path's G64 P)") from None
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
        # delta_static = "program": ContourScenario.runs() sets δ from each program's G64 P.
        return preset(kind, **opts), from_program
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
    machine_ignore = _ignore_axes(m, ())
    m.done()
    axes, program_axes = _axes(doc, slave_period)
    machine = build("machine", Machine, axes, master_period=master_period, slave_period=slave_period, **kw)
    default_tol = doc.quantity("path_tolerance", "BLU", None, positive=True)
    paths, tolerances = [], {}
    for t in _list_of_tables(doc, "path"):
        from_program = t.raw("tolerance", None) == "program"
        try:
            tol = None if from_program else t.quantity("tolerance", "BLU", None, positive=True)
        except ScenarioError as e:
            raise ScenarioError(e.key, e.value, 'a quantity in BLU such as "20 BLU", or "program" (the G64 P of a '
                                'G-code path)') from None
        key = t.key("tolerance")
        p = _path(t, axes, master_period, base, program_axes, machine_ignore)
        if from_program:
            tol = _program_tolerance(key, p)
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
    parsed = [(*_controller(t), t.key("delta_static")) for t in _list_of_tables(doc, key)]
    controllers = tuple(c for c, _, _ in parsed)
    program_delta = frozenset(c.name for c, from_program, _ in parsed if from_program)
    for c, from_program, k in parsed:
        for p in paths if from_program else ():
            _program_tolerance(k, p)       # every path must give one: refused now, not mid-run
    snames = [s.name for s in controllers]
    if len(set(snames)) != len(snames):
        raise ScenarioError(key, snames, "distinct controller names (set name = ...)")
    from axislab.contour.seed_tables import seed_table

    seed_table(doc.raw("seed", None))   # the seed table it reproduces: checked here, put beside by the report
    doc.raw("sweep", None)      # axislab sweep's table (docs/sweep.md): read there, not run here
    doc.raw("tune", None)       # axislab tune's table (docs/sweep.md, Tuning): read there
    doc.done()
    return ContourScenario(title, machine, paths, controllers, tolerances, program_axes, program_delta)


def read(path):
    """Read and check the contour scenario at ``path``."""
    return parse(load(path), str(path), os.path.dirname(os.path.abspath(str(path))))
