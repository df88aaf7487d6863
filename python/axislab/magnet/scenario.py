"""Magnet scenarios: the pot core, the steel, the coil, the gap, the currents and a design search.

Every key is listed in ``docs/magnet.md``; unknown keys are errors.
"""

from __future__ import annotations

import dataclasses
import os

from axislab.exceptions import InputError, ScenarioError
from axislab.magnet.bh import BHCurve, load_curves
from axislab.magnet.circuit import GAP_RANGE, MAX_CURRENT, PotCore, _within
from axislab.magnet.coil import Coil
from axislab.magnet.thesis_tables import CURVE_NAME, implied_curve
from axislab._validate import non_negative, positive
from axislab.scenario import Table, build, check_top_keys, load

TOP_KEYS = {"title", "core", "material", "coil", "gap", "currents", "design"}
CORE_KEYS = ("core_radius", "winding_width", "ring_width", "depth", "bottom_thickness", "top_thickness",
             "envelope_diameter")
DESIGN_KEYS = ("target_force", "margin", "gaps", "turns", "gauges", "max_current", "max_current_density",
               "max_temperature_rise")
#: Most currents one magnet scenario may list (each solves the circuit twice, about 0.1 s).
MAX_CURRENTS = 500


@dataclasses.dataclass(frozen=True)
class MagnetScenario:
    """A parsed magnet scenario, checked on construction.

    Attributes
    ----------
    title : str
    core : PotCore
    curve : BHCurve
    coil : Coil
    gap : float
        [m].
    currents : tuple of float
        [A], each >= 0; at most :data:`MAX_CURRENTS`.
    design : dict or None
        The keywords of :func:`axislab.magnet.design.search` (``target_force`` [N], ``margin``, ``gaps``
        [m], ``turns``, ``gauges``, ``max_current`` [A], ``max_current_density`` [A/m²],
        ``max_temperature_rise`` [K]); ``None``: no search.
    """

    title: str
    core: PotCore
    curve: object
    coil: Coil
    gap: float
    currents: tuple
    design: dict | None

    def __post_init__(self):
        for key, kind in (("core", PotCore), ("curve", BHCurve), ("coil", Coil)):
            if not isinstance(getattr(self, key), kind):
                raise InputError(key, getattr(self, key), f"an axislab.magnet {kind.__name__}")
        object.__setattr__(self, "gap", _within("gap", positive("gap", self.gap), *GAP_RANGE, "m"))
        try:
            currents = list(self.currents)
        except TypeError:
            raise InputError("currents", self.currents, "a list of currents [A]") from None
        if not currents:
            raise InputError("currents", currents, "at least one current")
        if len(currents) > MAX_CURRENTS:
            raise InputError("currents", f"{len(currents)} currents", f"at most {MAX_CURRENTS} currents")
        object.__setattr__(self, "currents", tuple(
            _within(f"currents[{i}]", non_negative(f"currents[{i}]", c), 0.0, MAX_CURRENT, "A")
            for i, c in enumerate(currents)))
        if self.design is not None:
            if not isinstance(self.design, dict):
                raise InputError("design", self.design, "a dict of search settings or None")
            for key in self.design:
                if key not in DESIGN_KEYS:
                    raise InputError(f"design.{key}", self.design[key], "one of " + ", ".join(DESIGN_KEYS))


def read(path):
    """Parse the magnet scenario at ``path``."""
    if os.path.isdir(path):
        raise ScenarioError("scenario", str(path), "a TOML file (this is a folder)")
    data = load(path)
    check_top_keys(data, TOP_KEYS)
    top = Table(data, "")
    title = top.string("title", str(path))
    c = top.table("core", {})
    core = build("core", PotCore, **{k: c.quantity(k, "m", positive=True) for k in CORE_KEYS if c.has(k)})
    c.done()
    m = top.table("material", {})
    source = m.string("file", "") if m.has("file") else None
    if source:
        source = os.path.join(os.path.dirname(os.path.abspath(path)), source)
    curves = load_curves(source)
    if not source:     # the shipped curves and the one Table 6.1 implies
        curves[CURVE_NAME] = implied_curve()
    name = m.string("curve", "1018 steel" if "1018 steel" in curves else next(iter(curves)),
                    choices=tuple(curves))
    m.done()
    k = top.table("coil", {})
    coil = build("coil", Coil, k.integer("turns", 200), k.integer("wire_gauge", 22), k.number("insulation", 1.08),
                  k.number("fill_factor", 0.85))
    k.done()
    gap = top.quantity("gap", "m", 0.010 * 0.0254)
    currents = tuple(top.quantities("currents", "A", [0.5, 1.0, 1.5, 2.0, 2.5, 3.0]))
    design = None
    if "design" in data:
        d = top.table("design")
        design = {"target_force": d.quantity("target_force", "N", 444.822, positive=True),
                  "margin": d.number("margin", 1.5)}
        if d.has("gaps"):
            design["gaps"] = d.quantities("gaps", "m")
        for key in ("turns", "gauges"):
            if d.has(key):
                raw = d.raw(key)
                if not isinstance(raw, list) or not raw:
                    raise ScenarioError(d.key(key), raw, "a non-empty list of whole numbers")
                for i, x in enumerate(raw):
                    if isinstance(x, bool) or not isinstance(x, int):
                        raise ScenarioError(f"{d.key(key)}[{i}]", x, "a whole number")
                design[key] = list(raw)
        for key, unit in (("max_current", "A"), ("max_current_density", "A/m^2"), ("max_temperature_rise", "K")):
            if d.has(key):
                design[key] = d.quantity(key, unit, positive=True)
        d.done()
    top.done()
    return build("", MagnetScenario, title, core, curves[name], coil, gap, currents, design)
