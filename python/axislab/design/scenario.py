"""Design scenarios: a TOML file with a plant and the designs to run on it.

``axislab design loop`` reads ``[plant]`` and the ``[[loop]]`` list; ``axislab design discretize``
reads ``[plant]``, the loops it refers to and ``[discretize]``; ``axislab design card`` reads
``[plant]`` and ``[card]``. Every key is listed in ``docs/design.md``; unknown keys are errors.
"""

from __future__ import annotations

import dataclasses

import control
import numpy as np

from axislab.exceptions import ScenarioError
from axislab.scenario import Table, check_top_keys, load
from axislab.units import angular_frequency

PLANT_KINDS = ("zpk", "tf", "dc_servo", "rigid_servo", "compliant_arm", "velocity_servo")
LOOP_KINDS = ("proportional", "lead", "lag", "pi", "lead-lag", "given")
TOP_KEYS = {"title", "plant", "loop", "discretize", "card"}

_ARM_KEYS = {
    "motor_inertia": "kg*m^2", "motor_damping": "N*m*s/rad", "load_inertia": "kg*m^2",
    "load_damping": "N*m*s/rad", "coupling_stiffness": "N*m/rad", "load_stiffness": "N*m/rad",
    "amplifier_gain": "A/V", "motor_constant": "N*m/A", "tachometer_gain": "V*s/rad",
}


def _root(key, value):
    """A root written as a number, ``[re, im]`` or a string like ``"-55+260j"``."""
    try:
        if isinstance(value, list) and len(value) == 2:
            return complex(float(value[0]), float(value[1]))
        if isinstance(value, str):
            return complex(value.replace(" ", ""))
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            return complex(value)
    except (TypeError, ValueError):
        pass
    raise ScenarioError(key, value, "a root: a number, [re, im] or a string such as '-55+260j'")


def _roots(t, name):
    values = t.raw(name, [])
    if not isinstance(values, list):
        raise ScenarioError(t.key(name), values, "a list of roots")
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
    if not np.any(np.asarray(v, float)):
        raise ScenarioError(t.key(name), v, "coefficients that are not all zero")
    return [float(x) for x in v]


def read_plant(t: Table):
    """The python-control transfer function of a ``[plant]`` table."""
    from axislab.design import plants

    kind = t.string("kind", choices=PLANT_KINDS)
    if kind == "zpk":
        gain = t.number("gain")
        sys = control.zpk(_roots(t, "zeros"), _roots(t, "poles"), gain)
    elif kind == "tf":
        sys = control.tf(_coefficients(t, "numerator"), _coefficients(t, "denominator"))
    elif kind == "dc_servo":
        sys = plants.DcServo(t.quantity("inertia", "kg*m^2"), t.quantity("damping", "N*m*s/rad")).tf()
    elif kind == "rigid_servo":
        sys = plants.RigidServo(t.quantity("inertia", "kg*m^2"), t.quantity("damping", "N*m*s/rad"),
                                t.quantity("stiffness", "N*m/rad", 0.0)).tf()
    elif kind == "compliant_arm":
        kw = {k: t.quantity(k, u, None) for k, u in _ARM_KEYS.items()}
        arm = plants.CompliantArm(**{k: v for k, v in kw.items() if v is not None})
        output = t.string("output", "position", choices=("position", "velocity", "tachometer"))
        sys = {"position": arm.tf, "velocity": arm.velocity_tf, "tachometer": arm.tachometer_tf}[output]()
    else:
        wn = angular_frequency(t.key("natural_frequency"), t.raw("natural_frequency", "3 Hz"))
        servo = plants.VelocityServo(wn, t.number("damping_ratio", 0.2), t.number("gain", 1.0))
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
                opts["max_alpha"] = t.number("max_alpha")
        if kind in ("lag", "pi", "lead-lag") and t.has("zero_fraction"):
            opts["zero_fraction"] = t.number("zero_fraction")
        if kind == "lag" and t.has("ratio"):
            opts["ratio"] = t.number("ratio")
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


def run_loops(plant, specs):
    """Run every design in order; returns ``{name: LoopDesign}``."""
    from axislab.design import loop_shape as ls

    out = {}
    for s in specs:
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
            d = stage(plant, out[s.base], **s.options)
        out[s.name] = d
    return out


@dataclasses.dataclass(frozen=True)
class DesignScenario:
    """A parsed design scenario."""

    title: str
    plant: object
    loops: tuple
    data: dict
    path: str


def read(path):
    """Parse the scenario at ``path``; sections are checked when a subcommand asks for them."""
    data = load(path)
    check_top_keys(data, TOP_KEYS)
    top = Table(data, "")
    title = top.string("title", str(path))
    plant = read_plant(top.table("plant"))
    loops = tuple(read_loops(data["loop"])) if "loop" in data else ()
    return DesignScenario(title, plant, loops, data, str(path))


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
        if m not in METHODS:
            raise ScenarioError(f"{t.key('methods')}[{i}]", m, "one of " + ", ".join(METHODS))
    prewarp = angular_frequency(t.key("prewarp"), t.raw("prewarp")) if t.has("prewarp") else None
    systems = t.raw("systems", ["plant"])
    names = {"plant"} | {s.name for s in scen.loops}
    if not isinstance(systems, list) or not systems:
        raise ScenarioError(t.key("systems"), systems, "a non-empty list of 'plant' or loop names")
    for i, s in enumerate(systems):
        if s not in names:
            raise ScenarioError(f"{t.key('systems')}[{i}]", s, "one of " + ", ".join(sorted(names)))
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
    """Oei (1996) section 4.3's shaped step: half a period of a sinusoid with a DC offset, then held."""
    t = np.arange(int(round(duration / period))) * period
    return distance * np.where(t < rise, 0.5 - 0.5 * np.cos(np.pi * t / rise), 1.0)


def read_card(scen: DesignScenario):
    """The ``[card]`` table of ``scen``."""
    if "card" not in scen.data:
        raise ScenarioError("card", "missing", "a [card] table")
    t = Table(scen.data["card"], "card")
    period = t.quantity("period", "s", positive=True)
    cpu = t.quantity("counts_per_unit", "BLU/rad", positive=True)
    scale = t.quantity("output_scale", "V/BLU", positive=True)
    gains = t.raw("gains", [])
    if not isinstance(gains, list) or not all(isinstance(g, list) and len(g) == 2 for g in gains):
        raise ScenarioError(t.key("gains"), gains, "a list of [Kp, Kd] pairs")
    search = t.boolean("search", False)
    if not gains and not search:
        raise ScenarioError(t.key("gains"), gains, "at least one [Kp, Kd] pair, or search = true")
    move = t.table("move")
    kind = move.string("kind", "half_sine", choices=("half_sine", "step"))
    distance = move.quantity("distance", "rad")
    duration = move.quantity("duration", "s", positive=True)
    rise = move.quantity("rise", "s", positive=True) if kind == "half_sine" else 0.0
    if rise >= duration:
        raise ScenarioError(move.key("duration"), move.raw("duration"), f"longer than the rise ({rise} s)")
    move.done()
    ref = half_sine(distance, rise, duration, period) if kind == "half_sine" else \
        np.full(int(round(duration / period)), distance)
    overshoot = t.number("max_overshoot_percent", 1.0)
    sse = t.quantity("max_steady_state_error", "rad", None) if t.has("max_steady_state_error") else None
    t.done()
    return CardSpec(period, cpu, scale, tuple(tuple(g) for g in gains), search, ref, overshoot, sse)
