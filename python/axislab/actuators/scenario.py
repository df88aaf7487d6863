"""Actuator scenarios: the hybrid actuator, its controller, the steps to run and the studies to make.

Every key is listed in ``docs/actuator.md``; unknown keys are errors. Anything left out takes the value
of :meth:`HybridActuator.pasch` and :class:`DigitalController`.
"""

from __future__ import annotations

import dataclasses

from axislab.actuators import _checks as ck
from axislab.actuators.controller import DigitalController
from axislab.actuators.hybrid import COIL_MODELS, HP, AirMotor, HybridActuator, ParticleBrake
from axislab.exceptions import ScenarioError
from axislab.scenario import Table, build, check_top_keys, load
from axislab.units import angular_frequency

TOP_KEYS = {"title", "actuator", "controller", "step", "studies"}
STUDIES = ("no_reversal_border", "three_real_border", "sample_periods", "step_sizes", "disturbance", "gain_sign",
           "dwell")
#: The values of ``[controller] gain_sign``: section 6.1's rule (the default) and the direction to the set point.
SCENARIO_GAIN_SIGNS = ("motion", "set_point")
#: Plant steps per controller sample of a ``[[step]]`` run.
STEP_SUBSTEPS = 20


@dataclasses.dataclass(frozen=True)
class StepSpec:
    """One ``[[step]]``: a set-point step [counts] of ``duration`` [s] on the ``model`` (``nonlinear`` or
    ``linear``), with a constant ``disturbance`` torque [N·m], a relative brake ``offset_error`` and
    optionally starting from the hold state."""

    name: str
    size: float
    duration: float
    model: str
    disturbance: float
    offset_error: float
    start_holding: bool


@dataclasses.dataclass(frozen=True)
class ActuatorScenario:
    """A parsed actuator scenario: the actuator, its controller, the steps to run, the studies to make."""

    title: str
    actuator: HybridActuator
    controller: DigitalController
    steps: tuple
    studies: tuple
    path: str | None = None


def _motor(t):
    kind = t.string("kind", "pasch", choices=("pasch", "linear", "table"))
    if kind == "pasch":
        m = AirMotor.pasch(power=t.quantity("power", "W", 1.5 * HP, positive=True))
    elif kind == "linear":
        m = AirMotor.linear(t.quantity("stall_torque", "N*m", positive=True),
                            angular_frequency(t.key("no_load_speed"), t.raw("no_load_speed")))
    else:
        speeds = t.quantities("speeds", "rad/s")
        torques = t.quantities("torques", "N*m")
        try:
            m = AirMotor(tuple(speeds), tuple(torques))
        except ValueError as e:
            raise ScenarioError(t.key("speeds"), t.raw("speeds"), str(e).split(": expected ")[-1]) from None
    t.done()
    return m


def _brake(t, motor):
    peak = max(motor.torques)
    kw = dict(max_torque=t.quantity("max_torque", "N*m", 3.0 * peak, positive=True),
              hysteresis=t.quantity("hysteresis", "A", 0.0, non_negative=True),
              max_current=t.quantity("max_current", "A", 2.0, positive=True),
              coil_time_constant=t.quantity("coil_time_constant", "s", ParticleBrake.coil_time_constant,
                                            non_negative=True))
    if t.has("saturation_current"):
        kw["saturation_current"] = t.quantity("saturation_current", "A", positive=True)
    # The plant's coil, particle lag and amplifier (Pasch 1984, Figs 15-17, ch. 5 constants, section 6.2).
    if t.has("coil_model"):
        kw["coil_model"] = t.string("coil_model", choices=COIL_MODELS)
    for key, unit in (("particle_time_constant", "s"), ("amplifier_voltage", "V"), ("rated_voltage", "V")):
        if t.has(key):
            kw[key] = t.quantity(key, unit, positive=key != "particle_time_constant",
                                 non_negative=key == "particle_time_constant")
    t.done()
    if "rated_voltage" in kw and "amplifier_voltage" not in kw and kw["rated_voltage"] > ParticleBrake.amplifier_voltage:
        # Only rated_voltage was set: name it, not the default amplifier_voltage it exceeds.
        raise ScenarioError(t.key("rated_voltage"), t.raw("rated_voltage"),
                            f"at most the amplifier's {ParticleBrake.amplifier_voltage:g} V (amplifier_voltage; "
                            "the amplifier must reach full braking)")
    return ParticleBrake(**kw)


def _actuator(t):
    motor = _motor(t.table("motor", {}))
    brake = _brake(t.table("brake", {}), motor)
    kw = {}
    for key, unit in (("inertia", "kg*m^2"), ("damping", "N*m*s/rad"), ("valve_delay", "s"),
                      ("pressure_time_constant", "s")):
        if t.has(key):
            kw[key] = t.quantity(key, unit, non_negative=True)
    if t.has("natural_frequency"):
        kw["natural_frequency"] = angular_frequency(t.key("natural_frequency"), t.raw("natural_frequency"))
    for key in ("damping_ratio", "velocity_per_count", "counts_per_radian"):
        if t.has(key):
            kw[key] = t.number(key)
    t.done()
    return HybridActuator.pasch(motor=motor, brake=brake, **kw)


def _controller(t):
    kw = {}
    for key in ("A", "B", "hold_band", "bias"):
        if t.has(key):
            kw[key] = t.number(key)
    if t.has("omega"):
        kw["omega"] = angular_frequency(t.key("omega"), t.raw("omega"))
    if t.has("period"):
        kw["period"] = t.quantity("period", "s", positive=True)
    if t.has("hold_current"):
        kw["hold_current"] = t.quantity("hold_current", "A", non_negative=True)
    if t.has("quantize"):
        kw["quantize"] = t.boolean("quantize")
    if t.has("gain_sign"):
        # "fixed" is the linear model's (Fig 26 has no direction); a scenario chooses between the two rules.
        kw["gain_sign"] = t.string("gain_sign", choices=SCENARIO_GAIN_SIGNS)
    t.done()
    return DigitalController(**kw)


def refuse_huge_integers(data, where=""):
    """Raise ScenarioError for an integer in ``data`` too large to be a float (TOML integers have no
    bound in Python's reader; ``1e400`` as a float is already refused as infinite).

    Examples
    --------
    >>> refuse_huge_integers({"step": [{"size": 10**400}]})
    Traceback (most recent call last):
    ...
    axislab.exceptions.ScenarioError: step[0].size = '1000...': expected a number of magnitude <= 1e+15
    """
    if isinstance(data, dict):
        for k, v in data.items():
            refuse_huge_integers(v, f"{where}.{k}" if where else str(k))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            refuse_huge_integers(v, f"{where}[{i}]")
    elif isinstance(data, int) and not isinstance(data, bool) and abs(data) > ck.LARGEST:
        raise ScenarioError(where, repr(data)[:4] + "..." if len(repr(data)) > 40 else data,
                            f"a number of magnitude <= {ck.LARGEST:g}")


def _step(t, i, controller, names):
    size = build(t.where, lambda: ck.number("size", t.number("size")))
    if size == 0:
        raise ScenarioError(t.key("size"), size, "a step of non-zero size [counts]")
    model = t.string("model", "nonlinear", choices=("nonlinear", "linear"))
    default = f"{size:g} counts, {model}"
    if t.has("name"):
        name = t.string("name")
        if name in names:
            raise ScenarioError(t.key("name"), name, "a name not used by an earlier [[step]]")
    else:
        name, k = default, 2
        while name in names:
            name, k = f"{default} #{k}", k + 1
    duration = t.quantity("duration", "s", 0.3, positive=True)
    build("", lambda: ck.plant_steps(t.key("duration"), max(2.0, duration / controller.period), STEP_SUBSTEPS,
                                     what=f"{duration:g} s at a {controller.period:g} s period"))
    disturbance = build(t.where, lambda: ck.number("disturbance", t.quantity("disturbance", "N*m", 0.0)))
    offset = build(t.where, lambda: ck.number("offset_error", t.number("offset_error", 0.0)))
    if offset <= -1:
        raise ScenarioError(t.key("offset_error"), offset, "a relative error > -1 (the offset current stays > 0)")
    step = StepSpec(name=name, size=size, duration=duration, model=model, disturbance=disturbance,
                    offset_error=offset, start_holding=t.boolean("start_holding", False))
    t.done()
    return step


def parse(data, path=None):
    """Build an :class:`ActuatorScenario` from parsed TOML ``data`` (keys in ``docs/actuator.md``).

    Examples
    --------
    >>> s = parse({"controller": {"hold_band": 3}, "step": [{"size": 50}, {"size": 50, "model": "linear"}]})
    >>> [st.name for st in s.steps], s.controller.hold_band
    (['50 counts, nonlinear', '50 counts, linear'], 3.0)
    """
    if not isinstance(data, dict):
        raise ScenarioError("scenario", data, "a TOML table")
    check_top_keys(data, TOP_KEYS)
    refuse_huge_integers(data)
    top = Table(data, "")
    title = top.string("title", str(path) if path is not None else "hybrid actuator")
    actuator = build("actuator", lambda: _actuator(top.table("actuator", {})))
    controller = build("controller", lambda: _controller(top.table("controller", {})))
    steps, names = [], set()
    raw_steps = data.get("step", [{"size": 50}])
    if not isinstance(raw_steps, list):
        raise ScenarioError("step", raw_steps, "a list of [[step]] tables")
    for i, raw in enumerate(raw_steps):
        step = _step(Table(raw, f"step[{i}]"), i, controller, names)
        names.add(step.name)
        steps.append(step)
    studies = top.raw("studies", [])
    if not isinstance(studies, list):
        raise ScenarioError("studies", studies, "a list of study names")
    for i, s in enumerate(studies):
        if s not in STUDIES:
            raise ScenarioError(f"studies[{i}]", s, "one of " + ", ".join(STUDIES))
        if s in studies[:i]:
            raise ScenarioError(f"studies[{i}]", s, "a study not listed before")
    top.raw("step", None)
    top.done()
    return ActuatorScenario(title, actuator, controller, tuple(steps), tuple(studies),
                            None if path is None else str(path))


def read(path):
    """Parse the actuator scenario at ``path`` (TOML), or raise ScenarioError naming the key.

    Examples
    --------
    >>> read("no-such-file.toml")
    Traceback (most recent call last):
    ...
    axislab.exceptions.ScenarioError: scenario = 'no-such-file.toml': expected an existing TOML file
    """
    return parse(load(path), path)
