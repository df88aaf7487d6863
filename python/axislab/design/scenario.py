"""Design scenarios: a TOML file with a plant and the designs to run on it.

``axislab design loop`` reads ``[plant]`` and the ``[[loop]]`` list; ``axislab design discretize``
reads ``[plant]``, the loops it refers to and ``[discretize]``; ``axislab design card`` reads
``[plant]`` and ``[card]``. Every key is listed in ``docs/design.md``; unknown keys are errors.
"""

from __future__ import annotations

import dataclasses
import math

import control
import numpy as np

from axislab.exceptions import InputError, ScenarioError
from axislab.scenario import Table, build, check_top_keys, load
from axislab.units import angular_frequency

PLANT_KINDS = ("zpk", "tf", "dc_servo", "rigid_servo", "compliant_arm", "velocity_servo")
LOOP_KINDS = ("proportional", "lead", "lag", "pi", "lead-lag", "given")
TOP_KEYS = {"title", "plant", "loop", "discretize", "card"}
#: Most roots (or polynomial degree) of a plant or compensator in a scenario: the designs solve
#: eigenvalue problems of this size many times over, and beyond it a polynomial's coefficients no longer
#: determine its roots in double precision.
MAX_ORDER = 40
#: Most ``[[loop]]`` designs in one scenario (each takes up to a second).
MAX_LOOPS = 100
#: Most controller samples of a ``[card.move]``.
MAX_MOVE_SAMPLES = 10_000_000
#: Most ``[card] gains`` pairs run one by one.
MAX_CARD_RUNS = 100

_ARM_KEYS = {
    "motor_inertia": "kg*m^2", "motor_damping": "N*m*s/rad", "load_inertia": "kg*m^2",
    "load_damping": "N*m*s/rad", "coupling_stiffness": "N*m/rad", "load_stiffness": "N*m/rad",
    "amplifier_gain": "A/V", "motor_constant": "N*m/A", "tachometer_gain": "V*s/rad",
}


def _root(key, value):
    """A root written as a number, ``[re, im]`` or a string like ``"-55+260j"``; finite."""
    root = None
    try:
        if isinstance(value, list) and len(value) == 2 and not any(isinstance(x, bool) for x in value):
            root = complex(float(value[0]), float(value[1]))
        elif isinstance(value, str) and len(value) <= 100:
            root = complex(value.replace(" ", ""))
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            root = complex(value)
    except (TypeError, ValueError, OverflowError):
        root = None
    if root is None:
        raise ScenarioError(key, value, "a root: a number, [re, im] or a string such as '-55+260j'")
    if not (math.isfinite(root.real) and math.isfinite(root.imag)):
        raise ScenarioError(key, value, "a finite root")
    return root


def _finite_number(t, name, default=...):
    """``t.number(name)``, finite."""
    x = t.number(name, default)
    if not math.isfinite(x):
        raise ScenarioError(t.key(name), t.raw(name, default), "a finite number")
    return x


def _roots(t, name):
    values = t.raw(name, [])
    if not isinstance(values, list):
        raise ScenarioError(t.key(name), values, "a list of roots")
    if len(values) > MAX_ORDER:
        raise ScenarioError(t.key(name), f"{len(values)} roots", f"at most {MAX_ORDER} roots")
    roots = np.array([_root(f"{t.key(name)}[{i}]", v) for i, v in enumerate(values)], dtype=complex)
    # Complex roots must come in conjugate pairs for the transfer function to be real.
    for i, r in enumerate(roots):
        if abs(r.imag) > 0 and not np.any(np.isclose(roots, r.conjugate(), rtol=1e-9, atol=0)):
            raise ScenarioError(f"{t.key(name)}[{i}]", values[i], "a complex root listed with its conjugate")
    return roots


def _coefficients(t, name):
    v = t.raw(name)
    if not isinstance(v, list) or not v or not all(isinstance(x, (int, float)) and not isinstance(x, bool)
                                                   for x in v):
        raise ScenarioError(t.key(name), v, "a non-empty list of numbers (highest power first)")
    if len(v) > MAX_ORDER + 1:
        raise ScenarioError(t.key(name), f"{len(v)} coefficients", f"at most {MAX_ORDER + 1} (degree {MAX_ORDER})")
    for i, x in enumerate(v):
        try:
            ok = math.isfinite(float(x))
        except OverflowError:
            ok = False
        if not ok:
            raise ScenarioError(f"{t.key(name)}[{i}]", x, "a finite number")
    if not np.any(np.asarray(v, float)):
        raise ScenarioError(t.key(name), v, "coefficients that are not all zero")
    return [float(x) for x in v]


def read_plant(t: Table):
    """The python-control transfer function of a ``[plant]`` table."""
    from axislab.design import plants

    kind = t.string("kind", choices=PLANT_KINDS)
    if kind == "zpk":
        gain = _finite_number(t, "gain")
        if not 1e-15 <= abs(gain) <= 1e15:
            # A plant's gain in SI units lies far inside; beyond, the loop's coefficients under- or
            # overflow (python-control's step response of a 1e-300 plant is empty).
            raise ScenarioError(t.key("gain"), t.raw("gain"), "a gain with 1e-15 <= |gain| <= 1e15")
        zeros, poles = _roots(t, "zeros"), _roots(t, "poles")
        if len(zeros) > len(poles):
            raise ScenarioError(t.key("zeros"), t.raw("zeros"), f"at most as many zeros as poles ({len(poles)}): "
                                "a proper plant")
        sys = control.zpk(zeros, poles, gain)
    elif kind == "tf":
        num, den = _coefficients(t, "numerator"), _coefficients(t, "denominator")
        if not any(den):
            raise ScenarioError(t.key("denominator"), den, "coefficients that are not all zero")
        sys = control.tf(num, den)
    elif kind == "dc_servo":
        sys = build(t.where, plants.DcServo, t.quantity("inertia", "kg*m^2"),
                            t.quantity("damping", "N*m*s/rad")).tf()
    elif kind == "rigid_servo":
        sys = build(t.where, plants.RigidServo, t.quantity("inertia", "kg*m^2"), t.quantity("damping", "N*m*s/rad"),
                            t.quantity("stiffness", "N*m/rad", 0.0)).tf()
    elif kind == "compliant_arm":
        kw = {k: t.quantity(k, u, None) for k, u in _ARM_KEYS.items()}
        arm = build(t.where, plants.CompliantArm, **{k: v for k, v in kw.items() if v is not None})
        output = t.string("output", "position", choices=("position", "velocity", "tachometer"))
        sys = {"position": arm.tf, "velocity": arm.velocity_tf, "tachometer": arm.tachometer_tf}[output]()
    else:
        wn = angular_frequency(t.key("natural_frequency"), t.raw("natural_frequency", "3 Hz"))
        servo = build(t.where, plants.VelocityServo, wn, _finite_number(t, "damping_ratio", 0.2),
                              _finite_number(t, "gain", 1.0))
        output = t.string("output", "position", choices=("position", "velocity"))
        sys = servo.position_tf() if output == "position" else servo.tf()
    t.done()
    return sys


@dataclasses.dataclass(frozen=True)
class LoopSpec:
    """One ``[[loop]]`` entry: which design, with what spec, on top of which earlier design."""

    name: str
    kind: str
    options: dict
    base: str | None


def read_loops(items, where="loop"):
    """The ``[[loop]]`` list as :class:`LoopSpec` objects, names unique, bases defined earlier."""
    if not isinstance(items, list) or not items:
        raise ScenarioError(where, items, "a list of [[loop]] tables")
    if len(items) > MAX_LOOPS:
        raise ScenarioError(where, f"{len(items)} tables", f"at most {MAX_LOOPS} [[loop]] designs")
    specs, names = [], set()
    for i, raw in enumerate(items):
        t = Table(raw, f"{where}[{i}]")
        kind = t.string("kind", choices=LOOP_KINDS)
        name = t.string("name", kind)
        if name in names:
            raise ScenarioError(t.key("name"), name, "a name not used by an earlier [[loop]]")
        opts, base = {}, None
        if kind in ("proportional", "lead", "lead-lag"):
            opts["phase_margin_deg"] = t.quantity("phase_margin", "deg", positive=True)
        if kind in ("lead", "lead-lag"):
            opts["crossover"] = angular_frequency(t.key("crossover"), t.raw("crossover"))
            if t.has("max_alpha"):
                opts["max_alpha"] = _finite_number(t, "max_alpha")
        if kind in ("lag", "pi", "lead-lag") and t.has("zero_fraction"):
            opts["zero_fraction"] = _finite_number(t, "zero_fraction")
        if kind == "lag" and t.has("ratio"):
            opts["ratio"] = _finite_number(t, "ratio")
        if kind == "given":
            # A compensator written out, e.g. the thesis's eq 3.3 or 3.6, to be measured as designed.
            opts["numerator"] = _coefficients(t, "numerator")
            opts["denominator"] = _coefficients(t, "denominator")
            if t.has("crossover"):
                opts["crossover"] = angular_frequency(t.key("crossover"), t.raw("crossover"))
            if t.has("phase_margin"):
                opts["phase_margin_deg"] = t.quantity("phase_margin", "deg", positive=True)
        if kind in ("lag", "pi"):
            base = t.string("base")
            if base not in names:
                raise ScenarioError(t.key("base"), base, "the name of an earlier [[loop]]")
        t.done()
        names.add(name)
        specs.append(LoopSpec(name, kind, opts, base))
    return specs


#: The loop functions' argument names as the scenario keys they come from.
_LOOP_KEYS = {"phase_margin_deg": "phase_margin", "spec.phase_margin_deg": "phase_margin",
              "spec.crossover": "crossover"}


def run_loops(plant, specs, names=None):
    """Run the designs in order; returns ``{name: LoopDesign}``.

    Parameters
    ----------
    plant : control.TransferFunction
    specs : sequence of LoopSpec
        From :func:`read_loops`.
    names : collection of str, optional
        Run only these designs and the earlier ones they are built on.

    An argument a design refuses is reported as the scenario key it came from (``loop[1].crossover``).
    """
    if names is not None:
        needed = set(names)
        for s in reversed(specs):
            if s.name in needed and s.base:
                needed.add(s.base)
        specs = [s for s in specs if s.name in needed]
    out = {}
    for i, s in enumerate(specs):
        try:
            out[s.name] = _run_loop(plant, s, out)
        except ScenarioError:
            raise
        except InputError as e:
            key = e.key if e.key == "plant" else f"loop[{i}].{_LOOP_KEYS.get(e.key, e.key)}"
            raise ScenarioError(key, e.value, e.expected) from None
    return out


def _run_loop(plant, s, done):
    """One :class:`LoopSpec` as a :class:`~axislab.design.loop_shape.LoopDesign` named after it."""
    from axislab.design import loop_shape as ls

    if s.kind == "given":
        C = control.tf(s.options["numerator"], s.options["denominator"])
        spec = {k: s.options[k] for k in ("crossover", "phase_margin_deg") if k in s.options}
        d = ls.evaluate(plant, C, kind="given", spec=spec)
    elif s.kind == "proportional":
        d = ls.proportional_for_phase_margin(plant, s.options["phase_margin_deg"])
    elif s.kind == "lead":
        d = ls.lead(plant, s.options["crossover"], s.options["phase_margin_deg"],
                    **{k: v for k, v in s.options.items() if k == "max_alpha"})
    elif s.kind == "lead-lag":
        d = ls.lead_lag(plant, s.options["crossover"], s.options["phase_margin_deg"],
                        **{k: v for k, v in s.options.items() if k in ("max_alpha", "zero_fraction")})
    else:
        stage = ls.lag if s.kind == "lag" else ls.pi
        d = stage(plant, done[s.base], **s.options)
    return dataclasses.replace(d, name=s.name)


@dataclasses.dataclass(frozen=True)
class DesignScenario:
    """A parsed design scenario."""

    title: str
    plant: object
    loops: tuple
    data: dict
    path: str


def read(path):
    """Parse the scenario at ``path``, every section of it: a mistake in ``[card]`` is reported by
    ``design loop`` too, not only by the subcommand that uses the section."""
    data = load(path)
    check_top_keys(data, TOP_KEYS)
    top = Table(data, "")
    title = top.string("title", str(path))
    plant = read_plant(top.table("plant"))
    loops = tuple(read_loops(data["loop"])) if "loop" in data else ()
    scen = DesignScenario(title, plant, loops, data, str(path))
    if "discretize" in data:
        read_discretize(scen)
    if "card" in data:
        read_card(scen)
    return scen


@dataclasses.dataclass(frozen=True)
class DiscretizeSpec:
    """The ``[discretize]`` table."""

    period: float
    methods: tuple
    prewarp: float | None
    systems: tuple


def read_discretize(scen: DesignScenario):
    """The ``[discretize]`` table of ``scen``; ``systems`` names ``plant`` or earlier loops."""
    from axislab.design.discretisation import METHODS

    if "discretize" not in scen.data:
        raise ScenarioError("discretize", "missing", "a [discretize] table")
    t = Table(scen.data["discretize"], "discretize")
    period = t.quantity("period", "s", positive=True)
    methods = t.raw("methods", ["zoh", "tustin", "matched"])
    if not isinstance(methods, list) or not methods:
        raise ScenarioError(t.key("methods"), methods, "a non-empty list of methods")
    for i, m in enumerate(methods):
        if not isinstance(m, str) or m not in METHODS:
            raise ScenarioError(f"{t.key('methods')}[{i}]", m, "one of " + ", ".join(METHODS))
        if m in methods[:i]:
            raise ScenarioError(f"{t.key('methods')}[{i}]", m, "a method not listed before")
    prewarp = angular_frequency(t.key("prewarp"), t.raw("prewarp")) if t.has("prewarp") else None
    if prewarp is not None:
        if "tustin" not in methods:
            raise ScenarioError(t.key("prewarp"), t.raw("prewarp"), "no prewarp unless methods has 'tustin'")
        if not 0 < prewarp < math.pi / period:
            raise ScenarioError(t.key("prewarp"), t.raw("prewarp"),
                                f"a frequency in (0, π/period) = (0, {math.pi / period:.6g}) rad/s")
    systems = t.raw("systems", ["plant"])
    names = {"plant"} | {s.name for s in scen.loops}
    if not isinstance(systems, list) or not systems:
        raise ScenarioError(t.key("systems"), systems, "a non-empty list of 'plant' or loop names")
    for i, s in enumerate(systems):
        if not isinstance(s, str) or s not in names:
            raise ScenarioError(f"{t.key('systems')}[{i}]", s, "one of " + ", ".join(sorted(names)))
        if s in systems[:i]:
            raise ScenarioError(f"{t.key('systems')}[{i}]", s, "a system not listed before")
    t.done()
    return DiscretizeSpec(period, tuple(methods), prewarp, tuple(systems))


@dataclasses.dataclass(frozen=True)
class CardSpec:
    """The ``[card]`` table: the card's scaling, the gains to run and the move."""

    period: float
    counts_per_unit: float
    output_scale: float
    gains: tuple
    search: bool
    reference: np.ndarray
    max_overshoot_percent: float
    max_steady_state_error: float | None


def half_sine(distance, rise, duration, period):
    """Oei (1996) section 4.3's shaped step: half a period of a sinusoid with a DC offset, then held.

    Parameters
    ----------
    distance : float
        The move, in plant output units.
    rise, duration, period : float
        Rise time, length of the move and sample period [s], > 0; at most :data:`MAX_MOVE_SAMPLES` samples.

    Returns
    -------
    numpy.ndarray
        The move at each sample, ``round(duration / period)`` of them.

    Examples
    --------
    >>> half_sine(2.0, 0.5, 1.0, 0.25).tolist()
    [0.0, 1.0, 2.0, 2.0]
    """
    from axislab import _validate as v

    distance = v.finite("distance", distance)
    rise, duration, period = (v.positive(k, x) for k, x in (("rise", rise), ("duration", duration),
                                                            ("period", period)))
    n = _move_samples("duration", duration, period)
    t = np.arange(n) * period
    return distance * np.where(t < rise, 0.5 - 0.5 * np.cos(np.pi * t / rise), 1.0)


def _move_samples(key, duration, period):
    n = duration / period
    if not n < MAX_MOVE_SAMPLES + 0.5:
        raise InputError(key, duration, f"at most {MAX_MOVE_SAMPLES} samples of {period:g} s "
                         f"({n:.3g} asked)")
    n = int(round(n))
    if n < 2:
        raise InputError(key, duration, f"at least two samples of {period:g} s")
    return n


def read_card(scen: DesignScenario):
    """The ``[card]`` table of ``scen``."""
    if "card" not in scen.data:
        raise ScenarioError("card", "missing", "a [card] table")
    t = Table(scen.data["card"], "card")
    from axislab.design.servo_card import MAX_GAIN

    period = t.quantity("period", "s", positive=True)
    cpu = t.quantity("counts_per_unit", "BLU/rad", positive=True)
    scale = t.quantity("output_scale", "V/BLU", positive=True)
    gains = t.raw("gains", [])
    if not isinstance(gains, list) or not all(isinstance(g, list) and len(g) == 2 for g in gains):
        raise ScenarioError(t.key("gains"), gains, "a list of [Kp, Kd] pairs")
    if len(gains) > MAX_CARD_RUNS:
        raise ScenarioError(t.key("gains"), f"{len(gains)} pairs", f"at most {MAX_CARD_RUNS} [Kp, Kd] pairs")
    for i, pair in enumerate(gains):
        for j, (name, g) in enumerate(zip(("Kp", "Kd"), pair)):
            if isinstance(g, bool) or not isinstance(g, int) or not 0 <= g <= MAX_GAIN:
                raise ScenarioError(f"{t.key('gains')}[{i}][{j}]", g,
                                    f"an integer {name} in 0..{MAX_GAIN} (the card's gains are integers)")
    search = t.boolean("search", False)
    if not gains and not search:
        raise ScenarioError(t.key("gains"), gains, "at least one [Kp, Kd] pair, or search = true")
    move = t.table("move")
    kind = move.string("kind", "half_sine", choices=("half_sine", "step"))
    distance = move.quantity("distance", "rad")
    if distance == 0:
        raise ScenarioError(move.key("distance"), move.raw("distance"), "a non-zero distance (a move)")
    duration = move.quantity("duration", "s", positive=True)
    rise = move.quantity("rise", "s", positive=True) if kind == "half_sine" else 0.0
    if rise >= duration:
        raise ScenarioError(move.key("duration"), move.raw("duration"), f"longer than the rise ({rise} s)")
    try:
        n = _move_samples(move.key("duration"), duration, period)
    except InputError as e:
        raise ScenarioError(e.key, move.raw("duration"), e.expected) from None
    move.done()
    ref = half_sine(distance, rise, duration, period) if kind == "half_sine" else np.full(n, distance)
    overshoot = _finite_number(t, "max_overshoot_percent", 1.0)
    if overshoot < 0:
        raise ScenarioError(t.key("max_overshoot_percent"), overshoot, "a percentage >= 0")
    sse = t.quantity("max_steady_state_error", "rad", None, positive=True) if t.has("max_steady_state_error") \
        else None
    t.done()
    return CardSpec(period, cpu, scale, tuple(tuple(g) for g in gains), search, ref, overshoot, sse)
