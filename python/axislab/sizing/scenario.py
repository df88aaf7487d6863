"""Sizing scenarios: the TOML file of ``axislab size``.

Keys (every quantity a string with units, read by pint; unknown keys are errors)::

    title = "..."                          # optional
    [load]
    mass = "60 lb"                         # M (required)
    motor_side_inertia = "0 kg*m^2"        # J at the motor besides rotor and transmission
    static_torque = "0 N*m"                # tau at the motor (eq 10)
    viscous_torque = "0 N*m*s/rad"         # b at the motor
    force = "0 N"                          # F at the load (friction)
    damping = "0 N*s/m"                    # B at the load
    [move]
    distance = "0.5 m"                     # required, > 0
    acceleration = "2.5 g"                 # with speed ...
    speed = "2 m/s"
    # time = "0.3 s"                       # ... or a move time
    dwell = "0.2 s"                        # or duty_cycle = 0.5
    [transmission]                         # optional; default continuous
    kind = "ball_screw"                    # ball_screw | belt | ratio | continuous
    leads = ["10 mm", "20 mm"]             # ball_screw: per revolution
    # radii = ["12.5 mm"]                  # belt: pitch radius
    # ratios = ["3 mm/rad"]                # ratio: r directly
    # inertias = ["1e-5 kg*m^2", ...]      # J_s per option, optional
    [limits]                               # optional
    inertia_ratio = 10
    dissipation = "50 W"                   # default: reported, not checked
    [catalogue]                            # optional
    file = "my-motors.csv"                 # relative to the TOML file; default: the shipped one
    skip_incomplete = false
    families = ["..."]                     # rank only the motors of these families (default: all)

``"2.5 g"`` is read as 2.5 standard gravities: pint's ``g`` is the gram, which cannot be an
acceleration, so no meaning is lost (``g0`` and ``g_n`` work too). Source of the method:
``Pasch (1984)`` ch. 2.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass

from axislab.exceptions import ScenarioError
from axislab.scenario import Table, build, check_top_keys, load
from axislab.sizing import transmission as tr
from axislab.sizing._arrays import LARGEST
from axislab.sizing.catalogue import Catalogue, load_catalogue
from axislab.sizing.spec import G, Limits, Load, Move, SizingSpec
from axislab.units import to_si

__all__ = ["SizingScenario", "read", "parse", "refuse_huge_integers"]

TOP_KEYS = ("title", "load", "move", "transmission", "limits", "catalogue")
KINDS = ("ball_screw", "belt", "ratio", "continuous")
_IN_G = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(?:g|gee|gees)\s*$")


@dataclass(frozen=True)
class SizingScenario:
    """A read scenario: what to rank, against what, with which transmissions.

    Attributes
    ----------
    title : str
    spec : SizingSpec
    options : list of TransmissionOption or None
        ``None`` for a continuous ratio.
    kind : str
        The transmission kind.
    catalogue : Catalogue
    path : str or None

    Examples
    --------
    >>> s = parse({"load": {"mass": "10 kg"}, "move": {"distance": "0.2 m", "time": "0.3 s"}})
    >>> s.kind, s.options is None, s.spec.move.mode
    ('continuous', True, 'time')
    """

    title: str
    spec: SizingSpec
    options: list | None
    kind: str
    catalogue: Catalogue
    path: str | None = None


def _acceleration(t, name):
    value = t.raw(name, None)
    if value is None:
        return None
    if isinstance(value, str):
        m = _IN_G.match(value)
        if m:
            return float(m.group(1)) * G
    return to_si(t.key(name), value, "m/s^2")


def _options(t, kind):
    keys = {"ball_screw": ("leads", "m"), "belt": ("radii", "m"), "ratio": ("ratios", "m/rad")}
    if kind == "continuous":
        return None
    name, unit = keys[kind]
    values = t.quantities(name, unit)
    for i, x in enumerate(values):
        if not x > 0:
            raise ScenarioError(f"{t.key(name)}[{i}]", t.data[name][i], f"a quantity > 0 {unit}")
    inertias = t.quantities("inertias", "kg*m^2") if t.has("inertias") else None
    if inertias is not None:
        if len(inertias) != len(values):
            raise ScenarioError(t.key("inertias"), t.data["inertias"], f"{len(values)} inertias, one per {name[:-1]}")
        for i, x in enumerate(inertias):
            if x < 0:
                raise ScenarioError(f"{t.key('inertias')}[{i}]", t.data["inertias"][i], "a quantity >= 0 kg*m^2")
    make = {"ball_screw": tr.ball_screw_options, "belt": tr.belt_options, "ratio": tr.ratio_options}[kind]
    return build(t.where, lambda: make(values, inertias))


def refuse_huge_integers(data, where=""):
    """Raise ScenarioError for an integer in ``data`` beyond the sizing domain (Python's TOML reader
    gives integers of any size, which no float can hold).

    Examples
    --------
    >>> refuse_huge_integers({"load": {"mass": 10**400}})
    Traceback (most recent call last):
    ...
    axislab.exceptions.ScenarioError: load.mass = '1000...': expected a number of magnitude <= 1e+15
    """
    if isinstance(data, dict):
        for k, v in data.items():
            refuse_huge_integers(v, f"{where}.{k}" if where else str(k))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            refuse_huge_integers(v, f"{where}[{i}]")
    elif isinstance(data, int) and not isinstance(data, bool) and abs(data) > LARGEST:
        raise ScenarioError(where, repr(data)[:4] + "..." if len(repr(data)) > 40 else data,
                            f"a number of magnitude <= {LARGEST:g}")


def parse(data, path=None):
    """Build a :class:`SizingScenario` from parsed TOML ``data`` (``path`` locates relative files).

    Examples
    --------
    >>> s = parse({"load": {"mass": "60 lb"},
    ...            "move": {"distance": "0.5 m", "acceleration": "2.5 g", "speed": "2 m/s"},
    ...            "transmission": {"kind": "ball_screw", "leads": ["10 mm", "20 mm"]}})
    >>> round(s.spec.load.mass, 3), round(s.spec.move.acceleration, 3), [o.label for o in s.options]
    (27.216, 24.517, ['lead 10 mm', 'lead 20 mm'])
    """
    if not isinstance(data, dict):
        raise ScenarioError("scenario", data, "a TOML table")
    check_top_keys(data, TOP_KEYS)
    refuse_huge_integers(data)
    top = Table(data, "")
    title = top.string("title", "") if top.has("title") else ""
    lt = top.table("load")
    load_args = (lt.quantity("mass", "kg", positive=True),
                 lt.quantity("motor_side_inertia", "kg*m^2", 0.0, non_negative=True),
                 lt.quantity("static_torque", "N*m", 0.0, non_negative=True),
                 lt.quantity("viscous_torque", "N*m*s/rad", 0.0, non_negative=True),
                 lt.quantity("force", "N", 0.0, non_negative=True),
                 lt.quantity("damping", "N*s/m", 0.0, non_negative=True))
    lt.done()      # a misspelt key first: it is usually why a required one looks missing
    load_ = build("", lambda: Load(*load_args))
    mt = top.table("move")
    distance = mt.quantity("distance", "m", positive=True)
    acc = _acceleration(mt, "acceleration")
    if acc is not None and not acc > 0:
        raise ScenarioError(mt.key("acceleration"), mt.data["acceleration"], "an acceleration > 0")
    speed = mt.quantity("speed", "m/s", None, positive=True)
    time = mt.quantity("time", "s", None, positive=True)
    dwell = mt.quantity("dwell", "s", 0.0, non_negative=True)
    duty = mt.number("duty_cycle") if mt.has("duty_cycle") else None
    mt.done()
    move = build("", lambda: Move(distance, acc, speed, time, dwell, duty))
    if top.has("transmission"):
        tt = top.table("transmission")
        kind = tt.string("kind", choices=KINDS)
        options = _options(tt, kind)
        tt.done()
    else:
        kind, options = "continuous", None
    if top.has("limits"):
        lim = top.table("limits")
        limits = build("", lambda: Limits(lim.number("inertia_ratio", 10.0),
                                      lim.quantity("dissipation", "W", None, positive=True)))
        lim.done()
    else:
        limits = Limits()
    file, skip, families = None, None, None
    if top.has("catalogue"):
        ct = top.table("catalogue")
        file = ct.string("file") if ct.has("file") else None
        skip = ct.boolean("skip_incomplete") if ct.has("skip_incomplete") else None
        families = ct.raw("families") if ct.has("families") else None
        if families is not None and (not isinstance(families, list) or not families
                                     or not all(isinstance(f, str) for f in families)):
            raise ScenarioError("catalogue.families", families, "a non-empty list of family names (strings)")
        ct.done()
        if file is not None and path is not None and not os.path.isabs(file):
            file = os.path.join(os.path.dirname(os.path.abspath(path)), file)
    top.done()
    if file is not None and not os.path.exists(file):
        raise ScenarioError("catalogue.file", file, "an existing CSV file")
    catalogue = load_catalogue(file, skip_incomplete=skip)
    if families is not None:
        catalogue = _only_families(catalogue, families)
    return SizingScenario(title, SizingSpec(load_, move, limits), options, kind, catalogue,
                          None if path is None else str(path))


def _only_families(catalogue, families):
    """The motors of ``catalogue`` whose family is one of ``families`` (each must name one)."""
    known = sorted({m.family for m in catalogue})
    for i, f in enumerate(families):
        if f not in known:
            raise ScenarioError(f"catalogue.families[{i}]", f, "a family of the catalogue: " + "; ".join(known))
        if f in families[:i]:
            # As bend's compare: a family named twice is most likely a slip for another one.
            raise ScenarioError(f"catalogue.families[{i}]", f, "each family at most once")
    # The skipped rows carry no family, so they are not reported for a selection.
    return Catalogue([m for m in catalogue if m.family in families], (),
                     f"{catalogue.path} (families: {'; '.join(families)})")


def read(path):
    """Read the sizing scenario at ``path`` (TOML), or raise ScenarioError naming the key.

    Relative catalogue paths are taken from the TOML file's folder.

    Examples
    --------
    >>> read("no-such-file.toml")
    Traceback (most recent call last):
    ...
    axislab.exceptions.ScenarioError: scenario = 'no-such-file.toml': expected an existing TOML file
    """
    return parse(load(path), path)
