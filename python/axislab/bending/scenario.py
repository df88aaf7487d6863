"""Bend scenarios: the material, the arm, the gauge, the algorithm and the targets, from TOML.

Every key is listed in ``docs/bending.md``; the command line's options override the file's values
(:func:`overridden`), and without a file ``axislab bend`` runs :func:`default_scenario`.
"""

from __future__ import annotations

import dataclasses
import os

from axislab.bending._checks import finite, non_negative, positive, whole
from axislab.bending.arm import MOVES, SHAPERS, BenderArm
from axislab.bending.batch import _angles
from axislab.bending.cell import MAX_BENDS
from axislab.bending.material import MATERIALS, MAX_SPREAD, Material
from axislab.bending.measure import ContinuityGauge
from axislab.exceptions import InputError, ScenarioError
from axislab.scenario import Table, build, check_top_keys, load

TOP_KEYS = {"title", "material", "arm", "gauge", "algorithm", "angles", "parts", "seed", "spread", "compare"}
ALGORITHM_NAMES = ("curvature", "proportional", "learning")
OPTION_KEYS = {"curvature": ("tolerance", "max_iterations"),
               "proportional": ("tolerance", "max_iterations", "gain", "bound"),
               "learning": ("tolerance", "max_iterations", "noise")}


@dataclasses.dataclass(frozen=True)
class BendScenario:
    """Everything a bend run needs, checked on construction.

    Attributes
    ----------
    title : str
    material : Material
    arm : BenderArm
    gauge : ContinuityGauge
    algorithm : {"curvature", "proportional", "learning"}
    options : dict
        The algorithm's keywords: ``tolerance`` [deg] and ``max_iterations``; for ``proportional`` also
        ``gain`` and optionally ``bound`` [deg]; for ``learning`` optionally ``noise`` [deg] (the gauge's
        band; by default computed from the gauge).
    angles : tuple of float
        The targets [deg], each in (0, 180).
    parts : int
        1: bend the material itself to each angle; N >= 2: a batch of N parts per angle drawn with
        ``spread`` (Table 5.4).
    seed : int
        Seeds the measurement's scatter (and a batch's draws), >= 0.
    spread : float
        Relative part-to-part variation of a batch's parts, in [0, 1].
    compare : tuple of str
        Empty, or algorithm names: then every one of them bends the same batches and the run is their
        :class:`~axislab.bending.comparison.AlgorithmComparison` (``algorithm``'s options apply to it,
        the tolerance and iteration limit to all).
    """

    title: str
    material: Material
    arm: BenderArm
    gauge: ContinuityGauge
    algorithm: str
    options: dict
    angles: tuple
    parts: int
    seed: int
    spread: float
    compare: tuple = ()

    def __post_init__(self):
        if not isinstance(self.title, str):
            raise InputError("title", self.title, "a string")
        for key, kind in (("material", Material), ("arm", BenderArm), ("gauge", ContinuityGauge)):
            if not isinstance(getattr(self, key), kind):
                raise InputError(key, getattr(self, key), f"an axislab.bending {kind.__name__}")
        if self.algorithm not in ALGORITHM_NAMES:
            raise InputError("algorithm", self.algorithm, "one of " + ", ".join(ALGORITHM_NAMES))
        object.__setattr__(self, "options", _options(self.algorithm, self.options))
        object.__setattr__(self, "angles", _angles(self.angles))
        object.__setattr__(self, "parts", whole("parts", self.parts, 1, MAX_BENDS))
        object.__setattr__(self, "seed", whole("seed", self.seed, 0))
        spread = non_negative("spread", self.spread)
        if spread > MAX_SPREAD:
            raise InputError("spread", spread, f"a relative spread in [0, {MAX_SPREAD:g}]")
        object.__setattr__(self, "spread", spread)
        object.__setattr__(self, "compare", _compare(self.compare))

    @property
    def bends(self):
        """The most bends the scenario can make: parts × angles × max_iterations (× the algorithms
        compared)."""
        return self.parts * len(self.angles) * self.options["max_iterations"] * max(1, len(self.compare))


def _compare(names):
    """``names`` as a tuple of distinct algorithm names (empty: no comparison)."""
    if isinstance(names, str) or not isinstance(names, (list, tuple)):
        raise InputError("compare", names, "a list of algorithm names (" + ", ".join(ALGORITHM_NAMES) + ")")
    for name in names:
        if name not in ALGORITHM_NAMES:
            raise InputError("compare", name, "one of " + ", ".join(ALGORITHM_NAMES))
    if len(set(names)) != len(names):
        raise InputError("compare", list(names), "each algorithm at most once")
    return tuple(names)


def _options(algorithm, options):
    """The algorithm's options checked: unknown keys refused, each value in its range."""
    if not isinstance(options, dict):
        raise InputError("options", options, "a dict of the algorithm's settings")
    allowed = OPTION_KEYS[algorithm]
    for key in options:
        if key not in allowed:
            raise InputError(key, options[key], f"no value: the {algorithm} algorithm takes only "
                                                + ", ".join(allowed))
    out = {"tolerance": positive("tolerance", options.get("tolerance", 0.5)),
           "max_iterations": whole("max_iterations", options.get("max_iterations", 10), 1, MAX_BENDS)}
    if algorithm == "proportional":
        gain = finite("gain", options.get("gain", 0.75))
        if not 0 < gain < 2:
            raise InputError("gain", gain, "b in (0, 2)")
        out["gain"] = gain
        if options.get("bound") is not None:
            out["bound"] = positive("bound", options["bound"])
    if algorithm == "learning" and options.get("noise") is not None:
        noise = non_negative("noise", options["noise"])
        if not noise < out["tolerance"] / 1.5:
            raise InputError("noise", noise, f"a band in [0, {out['tolerance'] / 1.5:g}) degrees (tolerance/1.5: "
                                             "the aim must stay above the target)")
        out["noise"] = noise
    return out


def default_scenario():
    """What ``axislab bend`` runs without a scenario file.

    Phosphor bronze (fitted to Table 5.5), the default :class:`BenderArm` (the thesis's trapezoid with a
    ZV shaper, linear mode) and :class:`ContinuityGauge` (Table 5.1), the curvature algorithm with a
    0.5° tolerance and at most 10 bends, one part bent to 45°, seed 0, a 3 % spread for batches.

    Examples
    --------
    >>> s = default_scenario()
    >>> s.algorithm, s.angles, s.options, s.material.name
    ('curvature', (45.0,), {'tolerance': 0.5, 'max_iterations': 10}, 'phosphor-bronze')
    """
    return BendScenario("bend", MATERIALS["phosphor-bronze"], BenderArm(), ContinuityGauge(), "curvature",
                        {"tolerance": 0.5, "max_iterations": 10}, (45.0,), 1, 0, 0.03)


def overridden(scenario, *, material=None, angles=None, algorithm=None, gain=None, bound=None, tolerance=None,
               hardening=None, max_iterations=None, parts=None, spread=None, seed=None, mode=None, move=None,
               shaper=None):
    """``scenario`` with the command line's settings in place of its own (``None``: keep the scenario's).

    Parameters
    ----------
    scenario : BendScenario
    material : str or Material, optional
        A name of :data:`~axislab.bending.material.MATERIALS` (``--material``) or a material.
    angles : float or sequence of float, optional
        The targets [deg] (``--angle``, repeatable).
    algorithm : {"curvature", "proportional", "learning"}, optional
        Switching to ``proportional`` starts from the gain 0.75 and no bound, to ``learning`` from the
        gauge's band; switching away drops the settings the new algorithm does not take.
    gain, bound : float, optional
        ``b`` and the error bound [deg] of eq 5.3: the proportional algorithm only.
    tolerance : float, optional
        [deg].
    hardening : float, optional
        The material's ``h`` in [0, 1).
    max_iterations, parts, seed : int, optional
    spread : float, optional
    mode : {"linear", "card"}, optional
    move : {"trapezoid", "half_sine", "step", "s_curve"}, optional
    shaper : {"zv", "zvd", "ei", "none"}, optional
        ``"none"`` turns the shaper off.

    Returns
    -------
    BendScenario

    Examples
    --------
    >>> s = overridden(default_scenario(), algorithm="proportional", bound=10, angles=[30, 60])
    >>> s.options, s.angles
    ({'tolerance': 0.5, 'max_iterations': 10, 'gain': 0.75, 'bound': 10.0}, (30.0, 60.0))
    """
    if not isinstance(scenario, BendScenario):
        raise InputError("scenario", scenario, "a BendScenario")
    changes = {}
    if material is not None:
        if isinstance(material, str):
            if material not in MATERIALS:
                raise InputError("material", material, "one of " + ", ".join(MATERIALS))
            material = MATERIALS[material]
        changes["material"] = material
    if hardening is not None:
        m = changes.get("material", scenario.material)
        if not isinstance(m, Material):
            raise InputError("material", m, "an axislab.bending Material")
        changes["material"] = m.with_hardening(hardening)
    if angles is not None:
        changes["angles"] = angles
    algo = scenario.algorithm if algorithm is None else algorithm
    if algo not in ALGORITHM_NAMES:
        raise InputError("algorithm", algorithm, "one of " + ", ".join(ALGORITHM_NAMES))
    if algorithm is not None and scenario.compare and algorithm not in scenario.compare:
        # A comparison runs its compare list; an algorithm outside it would change nothing, silently.
        raise InputError("algorithm", algorithm, "one of the compared algorithms (" + ", ".join(scenario.compare)
                         + "): with compare, it says which of them the options' settings apply to")
    opts = {k: v for k, v in scenario.options.items() if k in OPTION_KEYS[algo]}
    for key, value in (("tolerance", tolerance), ("max_iterations", max_iterations)):
        if value is not None:
            opts[key] = value
    for key, value in (("gain", gain), ("bound", bound)):
        if value is not None:
            if algo != "proportional":
                raise InputError(key, value, "no value: it applies to the proportional algorithm only")
            opts[key] = value
    changes["algorithm"], changes["options"] = algo, opts
    for key, value in (("parts", parts), ("seed", seed), ("spread", spread)):
        if value is not None:
            changes[key] = value
    arm = {}
    if mode is not None:
        arm["mode"] = mode
    if move is not None:
        arm["move_kind"] = move
    if shaper is not None:
        arm["shaper"] = None if shaper == "none" else shaper
    if arm:
        changes["arm"] = dataclasses.replace(scenario.arm, **arm)
    return dataclasses.replace(scenario, **changes)


def material_from(t: Table):
    """A material from a table: ``name`` of a named set, or ``yield_angle`` (+ ``hardening``), or a
    calibration ``first_bend`` / ``springs_back_to`` (+ ``hardening``)."""
    if t.has("name") and not (t.has("yield_angle") or t.has("springs_back_to")):
        name = t.string("name", choices=tuple(MATERIALS))
        m = MATERIALS[name]
        if t.has("hardening"):
            m = m.with_hardening(t.number("hardening"))
    elif t.has("springs_back_to"):
        m = Material.calibrated(t.string("name", "calibrated"), t.quantity("first_bend", "deg", 45.0),
                                t.quantity("springs_back_to", "deg"), t.number("hardening", 0.0))
    else:
        m = Material(t.string("name", "custom"), t.quantity("yield_angle", "deg"), t.number("hardening", 0.0))
    t.done()
    return m


def arm_from(t: Table):
    """A :class:`BenderArm` from a table (keys as its fields; ``move`` for ``move_kind``)."""
    kw = {}
    if t.has("mode"):
        kw["mode"] = t.string("mode", choices=("linear", "card"))
    if t.has("move"):
        kw["move_kind"] = t.string("move", choices=MOVES)
    if t.has("shaper"):
        s = t.string("shaper", choices=tuple(SHAPERS) + ("none",))
        kw["shaper"] = None if s == "none" else s
    for key in ("kp", "kd", "counts_per_revolution"):
        if t.has(key):
            kw[key] = t.integer(key)
    for key, unit in (("period", "s"), ("acceleration", "rad/s^2"), ("speed", "rad/s"), ("jerk", "rad/s^3"),
                      ("settle_time", "s"), ("output_scale", "V/BLU")):
        if t.has(key):
            kw[key] = t.quantity(key, unit, positive=True)
    for key in ("half_sine_frequency", "shaper_frequency"):
        if t.has(key):
            kw[key] = t.quantity(key, "Hz", positive=True)
    if t.has("shaper_damping"):
        kw["shaper_damping"] = t.number("shaper_damping")
    t.done()
    return BenderArm(**kw)


def gauge_from(t: Table):
    """A :class:`ContinuityGauge` from a table."""
    kw = {}
    for key, unit in (("gap", "m"), ("segment_length", "m"), ("bias", "deg"), ("scatter", "deg"),
                      ("scan_speed", "deg/s"), ("margin", "deg")):
        if t.has(key):
            kw[key] = t.quantity(key, unit)
    if t.has("counts_per_revolution"):
        kw["counts_per_revolution"] = t.integer("counts_per_revolution")
    t.done()
    return ContinuityGauge(**kw)


def read(path):
    """Parse the bend scenario at ``path`` (keys in ``docs/bending.md``)."""
    if os.path.isdir(path):
        raise ScenarioError("scenario", str(path), "a TOML file (this is a folder)")
    data = load(path)
    check_top_keys(data, TOP_KEYS)
    top = Table(data, "")
    title = top.string("title", str(path))
    material = build("material", material_from, top.table("material", {"name": "phosphor-bronze"}))
    arm = build("arm", arm_from, top.table("arm", {}), rename={"move_kind": "move"})
    gauge = build("gauge", gauge_from, top.table("gauge", {}))
    a = top.table("algorithm", {})
    algorithm = a.string("kind", "curvature", choices=ALGORITHM_NAMES)
    options = {"tolerance": a.quantity("tolerance", "deg", 0.5), "max_iterations": a.integer("max_iterations", 10)}
    if algorithm == "proportional":
        options["gain"] = a.number("gain", 0.75)
        if a.has("bound"):
            options["bound"] = a.quantity("bound", "deg")
    if algorithm == "learning" and a.has("noise"):
        options["noise"] = a.quantity("noise", "deg")
    # A setting of another algorithm is a real key in the wrong place: say whose it is, not "check its
    # spelling" (the command line's --gain says the same).
    for key, owner in (("gain", "proportional"), ("bound", "proportional"), ("noise", "learning")):
        if a.has(key) and algorithm != owner:
            raise ScenarioError(a.key(key), a.raw(key), f"no value: it applies to the {owner} algorithm only "
                                                        f"(kind = \"{owner}\"; this one's kind is \"{algorithm}\")")
    a.done()
    angles = tuple(top.quantities("angles", "deg", [45.0]))
    parts = top.integer("parts", 1)
    seed = top.integer("seed", 0)
    spread = top.number("spread", 0.03)
    compare = top.raw("compare", ())
    if isinstance(compare, list) and not compare:
        raise ScenarioError("compare", compare, "a non-empty list of algorithm names (or no compare key)")
    if isinstance(compare, list):
        try:
            _compare(compare)           # its own errors first: names, duplicates
        except InputError as e:
            raise ScenarioError(e.key, e.value, e.expected) from None
    if isinstance(compare, list) and algorithm not in compare and any(a.has(k) for k in ("gain", "bound", "noise")):
        # The settings would apply to an algorithm that does not run: refuse rather than drop them.
        raise ScenarioError("algorithm.kind", algorithm, "one of the compared algorithms (" + ", ".join(compare)
                            + "): [algorithm]'s settings apply to its kind")
    top.done()
    try:
        return BendScenario(title, material, arm, gauge, algorithm, options, angles, parts, seed, spread,
                            compare)
    except ScenarioError:
        raise
    except InputError as e:
        key = e.key if e.key in TOP_KEYS or e.key.startswith("angles") else f"algorithm.{e.key}"
        raise ScenarioError(key, e.value, e.expected) from None
