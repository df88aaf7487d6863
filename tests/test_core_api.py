"""The compiled core's Python API (axislab._core): the stub matches the module, and every refusal arrives as
the one typed exception, ``CoreInputError`` (an ``InputError`` and a ``ValueError``), naming the argument.

Every bad-input case here is refused before the core computes or allocates anything, so none of them may
panic, raise ``MemoryError``/``OverflowError``, or take time.
"""

import ast
import inspect
import math
from pathlib import Path

import numpy as np
import pytest

from axislab import _core
from axislab.exceptions import InputError

STUB = Path(_core.__file__).with_name("_core.pyi")
NAN = float("nan")


# ---------------------------------------------------------------------------------------------------------
# The stub against the compiled module


def _stub():
    """Functions ``{name: [(parameter, default or EMPTY)]}``, classes ``{name: [bases]}`` and annotated
    constants ``{name}`` of the stub, read with ``ast``."""
    tree = ast.parse(STUB.read_text())
    functions, classes, constants = {}, {}, set()
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            a = node.args
            assert not a.posonlyargs and not a.kwonlyargs and a.vararg is None and a.kwarg is None, node.name
            defaults = [inspect.Parameter.empty] * (len(a.args) - len(a.defaults))
            defaults += [ast.literal_eval(d) for d in a.defaults]
            functions[node.name] = [(arg.arg, d) for arg, d in zip(a.args, defaults)]
        elif isinstance(node, ast.ClassDef):
            classes[node.name] = [ast.unparse(b) for b in node.bases]
        elif isinstance(node, ast.AnnAssign):
            constants.add(node.target.id)
    return functions, classes, constants


def _public():
    names = [n for n in dir(_core) if not n.startswith("_")]
    functions = {n for n in names if inspect.isbuiltin(getattr(_core, n))}
    classes = {n for n in names if isinstance(getattr(_core, n), type)}
    constants = set(names) - functions - classes
    return functions, classes, constants


def test_every_compiled_function_has_a_stub_and_every_stub_a_function():
    stub_functions, _, _ = _stub()
    functions, _, _ = _public()
    assert functions == set(stub_functions)


@pytest.mark.parametrize("name", sorted(_stub()[0]))
def test_stub_parameters_are_the_compiled_ones_in_order_with_their_defaults(name):
    compiled = inspect.signature(getattr(_core, name))  # pyo3 sets __text_signature__
    got = [(p.name, p.default) for p in compiled.parameters.values()]
    assert got == _stub()[0][name]
    # pyo3 functions take every parameter by position or by keyword, as the stub declares them.
    assert all(p.kind is inspect.Parameter.POSITIONAL_OR_KEYWORD for p in compiled.parameters.values())


def test_stub_classes_and_constants_are_the_compiled_ones():
    _, stub_classes, stub_constants = _stub()
    _, classes, constants = _public()
    assert classes == set(stub_classes) == {"CoreInputError"}
    assert stub_classes["CoreInputError"] == ["InputError"]
    assert constants == stub_constants
    assert all(type(getattr(_core, c)) is int and getattr(_core, c) > 0 for c in constants)


def test_simulate_takes_coupling_and_hybrid_actuator_is_stubbed():
    # Issue 11: the stub lacked both.
    functions, _, _ = _stub()
    assert functions["simulate"][-1] == ("coupling", None)
    assert [p for p, _ in functions["hybrid_actuator"]] == ["plant", "controller_spec", "reference", "disturbance"]


# ---------------------------------------------------------------------------------------------------------
# The typed error


def test_a_core_error_is_the_typed_class_with_its_fields():
    with pytest.raises(_core.CoreInputError) as e:
        _core.profile_step(1.0, 0.0, 5)
    err = e.value
    assert type(err) is _core.CoreInputError
    assert isinstance(err, InputError) and isinstance(err, ValueError)
    assert (err.key, err.value, err.expected) == ("period", "0", "a finite number > 0")
    assert str(err) == "period = 0: expected a finite number > 0"
    assert InputError.from_core(err) is err  # no text parsing for the typed class
    assert _core.CoreInputError.__module__ == "axislab._core"


def test_from_core_still_parses_a_foreign_value_error():
    e = InputError.from_core(ValueError("speed = 0: expected a finite number > 0"))
    assert type(e) is InputError and (e.key, e.value, e.expected) == ("speed", "0", "a finite number > 0")


def test_the_bindings_own_refusals_are_typed_too():
    # A spline name is checked by the bindings, not the core: the same class and fields.
    with pytest.raises(_core.CoreInputError) as e:
        _core.interpolate(np.zeros(3), 4, 0.016, "cubic", 1e6, 2)
    assert e.value.key == "spline" and e.value.value == "cubic"


def test_a_nan_master_sample_names_its_index():
    # Issue 11: a NaN sample in Machine.reference raised a bare ValueError.
    with pytest.raises(_core.CoreInputError) as e:
        _core.interpolate(np.array([0.0, 1.0, NAN]), 4, 0.016, "constant_acceleration", 1e6, 2)
    assert (e.value.key, e.value.value) == ("master[2]", "NaN")


def test_machine_reference_raises_the_typed_error():
    from types import SimpleNamespace

    from axislab.contour import ServoAxis, design_filter
    from axislab.contour.machine import Machine, MachineAxis

    sx = ServoAxis(0.2967, 0.9636e-3, 13.6136, 0.047, 636.6198, 10.0, 0.0049, name="x")
    f = design_filter(sx, zeta=1.0, phase_lag=3e-3, slave_period=0.5e-3)
    m = Machine([MachineAxis(sx, f)], master_period=16e-3, slave_period=0.5e-3)
    # Machine.reference reads only the spline and the velocity average of its strategy or controller.
    law = SimpleNamespace(spline="constant_acceleration", velocity_average=2)
    with pytest.raises(InputError) as e:
        m.reference(np.array([[0.0], [NAN], [2.0]]), law)
    assert type(e.value) is _core.CoreInputError and e.value.key == "master[1]"


def test_non_contiguous_arrays_are_read_not_refused():
    x = np.arange(8.0)
    a, _ = _core.interpolate(x[::2], 2, 0.016, "constant_acceleration", 1e6, 2)
    b, _ = _core.interpolate(np.ascontiguousarray(x[::2]), 2, 0.016, "constant_acceleration", 1e6, 2)
    assert np.array_equal(a, b)
    pts = np.arange(12.0).reshape(3, 4)[:, ::2]
    assert np.array_equal(_core.distance_to_polyline(pts, pts.copy(order="F")), np.zeros(3))


# ---------------------------------------------------------------------------------------------------------
# Bad input to every binding: NaN, empty, mismatched, out of range, oversized


def _axis(name="x"):
    # The thesis's axis (Seethaler 1993, Tables 4.2-4.4) as the dict the bindings take.
    return {"name": name, "torque_constant": 0.2967, "inertia": 0.9636e-3, "amplifier_gain": 13.6136,
            "tach_gain": 0.047, "encoder_gain": 636.6198, "current_limit": 10.0, "amplifier_time_constant": 0.0,
            "dac_gain": 0.0049, "dac_max_counts": 2048.0, "dac_quantize": True, "encoder_resolution": 1.0,
            "kp": 34.0, "a": 0.9015, "b": -0.3333, "phase_lag": 3.75e-3, "delta_static": 0.0,
            "feedforward_lag": 0.0, "disturbance_variable": None, "disturbance_x": [], "disturbance_y": [],
            "clamp": None, "pid": None}


def _config(**kw):
    return {"slave_period": 0.5e-3, "substeps": 3, "method": "rk2", "criterion": "none", "hold_timeout": 1.0,
            "settle_time": 0.0, "max_time": 1.0, "divergence_limit": 1e9, **kw}


def _simulate(reference=None, velocity=None, axes=None, coupling=None, **config):
    axes = [_axis("x"), _axis("y")] if axes is None else axes
    ref = np.column_stack([np.linspace(0, 100, 50)] * 2) if reference is None else reference
    vel = np.zeros_like(ref) if velocity is None else velocity
    return _core.simulate(axes, ref, vel, _config(**config), coupling)


def _batch(n=3, kp=None, reference=None, criterion=None, refs=None, axes=None, threads=None):
    # A batch of n points of the ramp of _simulate, every array (points, axes) unless given.
    axes = [_axis("x"), _axis("y")] if axes is None else axes
    ref = np.column_stack([np.linspace(0, 100, 50)] * 2)
    refs = [(ref, np.zeros_like(ref), ref, 0.5e-3, 1.0, None)] if refs is None else refs
    rows = np.full((n, 2), 1.0)
    return _core.simulate_batch(axes, _config(), refs, np.zeros(n, np.uint32) if reference is None else reference,
                                np.zeros(n, np.uint8) if criterion is None else criterion,
                                rows * 34.0 if kp is None else kp, rows * 0.9015, rows * -0.3333, rows * 3.75e-3,
                                rows * 0.0, rows * 0.0, 2.0, None, threads)


def _normals(n=50):
    return np.tile([0.0, 1.0], (n, 1))


def _loop(a=None, b=(0.1,), c=(1.0,), reference=None, substeps=1, controller=None, **kw):
    spec = {"kind": "filter", "kp": 0, "ki": 0, "kd": 0, "lim": 0, "counts_per_unit": 1.0, "output_scale": 1.0,
            "gain": 0.0, "kv": 0.0, "ka": 0.0, "period": 1.0, "numerator": [2.0], "denominator": [1.0],
            **(controller or {})}
    a = np.array([[1.0]]) if a is None else a
    reference = np.ones(20) if reference is None else reference
    args = {"input_limit": None, "resolution": None, "divergence_limit": 1e9, **kw}
    return _core.sampled_loop(a, list(b), list(c), 0.0, spec, reference, substeps, args["input_limit"],
                              args["resolution"], args["divergence_limit"])


def _plant(**kw):
    return {"inertia": 2.44e-3, "damping": 0.0, "motor_curve_speed": [0.0, 30.0, 900.0],
            "motor_curve_torque": [4.0, 4.8, 0.0], "valve_delay": 0.0, "pressure_time_constant": 0.0,
            "brake_max_torque": 14.3, "brake_saturation_current": 1.0, "brake_hysteresis": 0.0,
            "brake_offset_current": 0.2877, "brake_max_current": 2.0, "brake_min_current": 0.0,
            "coil_time_constant": 0.1316, "velocity_per_count": 1.56, "velocity_loop_gain": 8.78e-3,
            "velocity_loop_damping": 0.0, "brake_coulomb": True, **kw}


def _pasch(**kw):
    return {"gain": 0.75, "g0": 1.0, "g1": 0.0, "g2": 0.0, "bias": 128.0, "hold_band": 2.0, "hold_current": 2.0,
            "counts_per_radian": 636.0, "quantize": True, "start_holding": True, "gain_sign": "motion",
            "period": 2e-3, "substeps": 20, "speed_limit": 1e4, **kw}


def _actuator(reference=None, disturbance=None, **kw):
    r = np.full(50, 50.0) if reference is None else reference
    d = np.zeros_like(r) if disturbance is None else disturbance
    return _core.hybrid_actuator(_plant(), _pasch(**kw), r, d)


def _interp(master=None, steps=4, period=0.016, spline="constant_acceleration", amax=1e6, average=2):
    master = np.linspace(0, 10, 5) if master is None else master
    return _core.interpolate(master, steps, period, spline, amax, average)


def _shape(samples=None, period=1e-3, amplitudes=(0.5, 0.5), times=(0.0, 0.01)):
    samples = np.linspace(0, 1, 20) if samples is None else samples
    return _core.profile_shape(samples, period, list(amplitudes), list(times))


_ramp = np.column_stack([np.linspace(0, 100, 50)] * 2)
_ramp_nan = _ramp.copy()
_ramp_nan[7, 1] = NAN

#: ("function: case", call, the key of the error). Each is refused before any computing or allocation.
BAD = [
    # interpolate
    ("interpolate: nan", lambda: _interp(np.array([0.0, np.inf])), "master[1]"),
    ("interpolate: empty", lambda: _interp(np.array([])), "master"),
    ("interpolate: steps 0", lambda: _interp(steps=0), "steps"),
    ("interpolate: steps negative", lambda: _interp(steps=-3), "steps"),
    ("interpolate: steps 10**400", lambda: _interp(steps=10**400), "steps"),
    ("interpolate: period nan", lambda: _interp(period=NAN), "master period"),
    ("interpolate: period 10**400", lambda: _interp(period=10**400), "master period"),
    ("interpolate: odd average", lambda: _interp(average=3), "velocity spline average"),
    ("interpolate: jerk clamp nan", lambda: _interp(spline="constant_jerk", amax=NAN), "max acceleration"),
    ("interpolate: oversized", lambda: _interp(np.zeros(1000), steps=10**9), "slave reference"),
    # simulate_batch
    ("simulate_batch: kp shape", lambda: _batch(kp=np.ones((2, 2))), "kp"),
    ("simulate_batch: criterion length", lambda: _batch(criterion=np.zeros(2, np.uint8)), "criterion"),
    ("simulate_batch: reference columns",
     lambda: _batch(refs=[(np.zeros((5, 3)), np.zeros((5, 3)), np.zeros((5, 3)), 0.5e-3, 1.0, None)]),
     "references[0] position"),
    ("simulate_batch: velocity shape",
     lambda: _batch(refs=[(np.zeros((5, 2)), np.zeros((4, 2)), np.zeros((5, 2)), 0.5e-3, 1.0, None)]),
     "references[0] velocity"),
    ("simulate_batch: empty path",
     lambda: _batch(refs=[(np.zeros((5, 2)), np.zeros((5, 2)), np.zeros((0, 2)), 0.5e-3, 1.0, None)]), "references[0]"),
    ("simulate_batch: master columns",
     lambda: _batch(refs=[(np.zeros((5, 2)), np.zeros((5, 2)), np.zeros((5, 2)), 0.5e-3, 1.0, np.zeros((3, 1)))]),
     "references[0] master"),
    ("simulate_batch: no axes", lambda: _batch(axes=[]), "axes"),
    ("simulate_batch: threads negative", lambda: _batch(threads=-1), "threads"),
    ("simulate_batch: threads 10**400", lambda: _batch(threads=10**400), "threads"),
    # simulate
    ("simulate: nan reference", lambda: _simulate(reference=_ramp_nan), "reference[7, 1]"),
    ("simulate: nan velocity", lambda: _simulate(velocity=_ramp_nan), "velocity[7, 1]"),
    ("simulate: empty reference", lambda: _simulate(reference=np.zeros((0, 2))), "reference"),
    ("simulate: reference columns", lambda: _simulate(reference=np.zeros((5, 3))), "reference"),
    ("simulate: velocity shape", lambda: _simulate(velocity=np.zeros((49, 2))), "velocity"),
    ("simulate: no axes", lambda: _simulate(reference=np.zeros((5, 0)), axes=[]), "axes"),
    ("simulate: axis nan", lambda: _simulate(axes=[_axis("x"), {**_axis("y"), "inertia": NAN}]), "y inertia"),
    ("simulate: axis 10**400", lambda: _simulate(axes=[_axis("x"), {**_axis("y"), "kp": -10**400}]),
     "y filter Kp"),
    ("simulate: pid length", lambda: _simulate(axes=[_axis("x"), {**_axis("y"), "pid": [1.0]}]), "y pid"),
    ("simulate: substeps 0", lambda: _simulate(substeps=0), "integration substeps"),
    ("simulate: substeps negative", lambda: _simulate(substeps=-1), "integration substeps"),
    ("simulate: substeps huge", lambda: _simulate(substeps=10**9), "integration substeps"),
    ("simulate: period 0", lambda: _simulate(slave_period=0.0), "slave period"),
    ("simulate: max time nan", lambda: _simulate(max_time=NAN), "max time"),
    ("simulate: method", lambda: _simulate(method="euler"), "integration"),
    ("simulate: oversized", lambda: _simulate(criterion="velocity_spline", max_time=1e6, slave_period=1e-6),
     "machine run"),
    ("simulate: oversized settle", lambda: _simulate(settle_time=1e300, max_time=1e300), "machine run"),
    ("simulate: coupling gains", lambda: _simulate(coupling=([1.0, 2.0], _normals(), None, None)), "coupling gains"),
    ("simulate: coupling shape", lambda: _simulate(coupling=([0.0] * 5, _normals(49), None, None)),
     "coupling normals"),
    ("simulate: coupling nan", lambda: _simulate(coupling=([0.0] * 5, _ramp_nan, None, None)),
     "coupling normals[7, 1]"),
    ("simulate: curvature alone", lambda: _simulate(coupling=([0.0] * 5, _normals(), None, [0.0] * 50)),
     "coupling curvature"),
    ("simulate: curvature length", lambda: _simulate(coupling=([0.0] * 5, _normals(), _normals(), [0.0] * 3)),
     "coupling curvature"),
    # distance_to_polyline
    ("distance_to_polyline: nan point", lambda: _core.distance_to_polyline(np.array([[0.0, NAN]]), np.zeros((2, 2))),
     "points[0, 1]"),
    ("distance_to_polyline: nan path", lambda: _core.distance_to_polyline(np.zeros((1, 2)), np.array([[0, 0], [np.inf, 0]])),
     "path[1, 0]"),
    ("distance_to_polyline: empty path", lambda: _core.distance_to_polyline(np.zeros((3, 2)), np.zeros((0, 2))), "path"),
    ("distance_to_polyline: dimensions", lambda: _core.distance_to_polyline(np.zeros((3, 2)), np.zeros((4, 3))), "path"),
    ("distance_to_polyline: no dimensions", lambda: _core.distance_to_polyline(np.zeros((3, 0)), np.zeros((4, 0))), "points"),
    # sampled_loop
    ("sampled_loop: nan reference", lambda: _loop(reference=np.array([1.0, NAN])), "reference[1]"),
    ("sampled_loop: empty reference", lambda: _loop(reference=np.array([])), "reference"),
    ("sampled_loop: nan a", lambda: _loop(a=np.array([[NAN]])), "a[0, 0]"),
    ("sampled_loop: a shape", lambda: _loop(a=np.eye(2)), "a"),
    ("sampled_loop: no states", lambda: _loop(a=np.zeros((0, 0)), b=(), c=()), "plant order"),
    ("sampled_loop: c length", lambda: _loop(c=(1.0, 2.0)), "plant matrices"),
    ("sampled_loop: nan b", lambda: _loop(b=(NAN,)), "b[0]"),
    ("sampled_loop: substeps 0", lambda: _loop(substeps=0), "substeps"),
    ("sampled_loop: substeps negative", lambda: _loop(substeps=-2), "substeps"),
    ("sampled_loop: oversized", lambda: _loop(reference=np.ones(10**4), substeps=10**5), "reference"),
    ("sampled_loop: nan numerator", lambda: _loop(controller={"numerator": [1.0, NAN]}), "numerator[1]"),
    ("sampled_loop: card lim negative", lambda: _loop(controller={"kind": "card", "lim": -1}), "lim"),
    ("sampled_loop: card gain 10**400", lambda: _loop(controller={"kind": "card", "kp": 10**400}), "Kp"),
    ("sampled_loop: kind", lambda: _loop(controller={"kind": "fuzzy"}), "controller kind"),
    ("sampled_loop: divergence nan", lambda: _loop(divergence_limit=NAN), "divergence limit"),
    # hybrid_actuator
    ("hybrid_actuator: nan reference", lambda: _actuator(reference=np.array([1.0, NAN])), "reference[1]"),
    ("hybrid_actuator: nan disturbance", lambda: _actuator(disturbance=np.array([0.0] * 49 + [NAN])), "disturbance[49]"),
    ("hybrid_actuator: empty", lambda: _actuator(reference=np.array([])), "reference"),
    ("hybrid_actuator: lengths", lambda: _actuator(disturbance=np.zeros(3)), "disturbance"),
    ("hybrid_actuator: substeps 0", lambda: _actuator(substeps=0), "substeps"),
    ("hybrid_actuator: substeps negative", lambda: _actuator(substeps=-1), "substeps"),
    ("hybrid_actuator: bias nan", lambda: _actuator(bias=NAN), "bias"),
    ("hybrid_actuator: gain sign", lambda: _actuator(gain_sign="velocity"), "gain sign"),
    ("hybrid_actuator: period 10**400", lambda: _actuator(period=10**400), "period"),
    ("hybrid_actuator: oversized", lambda: _actuator(reference=np.zeros(10**5), substeps=10**4), "reference"),
    # profiles
    ("profile_step: samples 0", lambda: _core.profile_step(1.0, 1e-3, 0), "samples"),
    ("profile_step: samples negative", lambda: _core.profile_step(1.0, 1e-3, -5), "samples"),
    ("profile_step: oversized", lambda: _core.profile_step(1.0, 1e-3, 10**12), "samples"),
    ("profile_step: distance nan", lambda: _core.profile_step(NAN, 1e-3, 5), "distance"),
    ("profile_half_sine: oversized", lambda: _core.profile_half_sine(1.0, 0.1, 1e-3, 10**400), "samples"),
    ("profile_trapezoid: oversized", lambda: _core.profile_trapezoid(1e300, 1.0, 1.0, 1e-3), "period"),
    ("profile_trapezoid: speed 10**400", lambda: _core.profile_trapezoid(1.0, 1.0, 10**400, 1e-3), "speed"),
    ("profile_s_curve: jerk nan", lambda: _core.profile_s_curve(1.0, 1.0, 1.0, NAN, 1e-3), "jerk"),
    ("profile_s_curve: oversized", lambda: _core.profile_s_curve(1.0, 1.0, 1.0, 1.0, 1e-12), "period"),
    ("profile_shape: nan", lambda: _shape(samples=np.array([0.0, NAN])), "samples[1]"),
    ("profile_shape: empty", lambda: _shape(samples=np.array([])), "samples"),
    ("profile_shape: nan amplitude", lambda: _shape(amplitudes=(NAN, 0.5)), "amplitudes[0]"),
    ("profile_shape: times length", lambda: _shape(times=(0.0,)), "times"),
    ("profile_shape: oversized", lambda: _shape(times=(0.0, 1e9)), "times"),
]


@pytest.mark.parametrize("call, key", [c[1:] for c in BAD], ids=[c[0] for c in BAD])
def test_bad_input_to_every_binding_is_the_typed_error_naming_it(call, key):
    with pytest.raises(_core.CoreInputError) as e:
        call()
    err = e.value
    assert err.key == key
    assert str(err) == f"{err.key} = {err.value}: expected {err.expected}"
    assert isinstance(err, InputError) and isinstance(err, ValueError)


def test_every_binding_has_bad_input_cases():
    assert {case.split(":")[0] for case, _, _ in BAD} == set(_stub()[0])


def test_oversized_runs_name_the_size_they_would_need():
    with pytest.raises(_core.CoreInputError) as e:
        _simulate(criterion="velocity_spline", max_time=1e6, slave_period=1e-6)
    # Rows: the smaller of max_time / slave_period + 1 (10^12 + 1) and what the 50 reference samples can
    # take, each held at most hold_timeout / slave_period rows plus 2 (50 * 1000002 + 1); 5 * 2 + 3 columns
    # (time, reference index, state line; position, error, filter output, voltage, current per axis).
    assert e.value.value == "50000101 rows x 13 columns = 650001313 values"
    assert str(_core.MAX_RUN_VALUES) in e.value.expected
    with pytest.raises(_core.CoreInputError) as e:
        _core.profile_step(1.0, 1e-3, _core.MAX_SAMPLES + 1)
    assert str(_core.MAX_SAMPLES) in e.value.expected


def test_a_run_within_the_budget_runs():
    # The simple servo never holds: its rows are bounded by the reference (50 samples), not by max_time,
    # so a generous max_time is no reason to refuse it.
    out = _simulate(max_time=1e9)
    assert out["status"] == "ok" and len(out["time"]) == 50
    assert _loop(reference=np.ones(5), substeps=3)["output"].shape == (15,)
    assert _actuator()["status"] in ("ok", "diverged")


def test_finite_input_gives_finite_output():
    # The checks above are on input; for finite input the arrays that come back are finite too.
    for arrays in (_interp(), _core.profile_trapezoid(1.0, 2.0, 1.0, 1e-3), (_shape(),)):
        assert all(np.all(np.isfinite(a)) for a in arrays)
    out = _simulate(axes=[_axis("x"), {**_axis("y"), "b": -1.5}])  # an unstable filter: diverges
    assert out["status"] == "diverged"
    assert all(np.all(np.isfinite(out[k])) for k in ("position", "error", "filter_output", "current"))
    assert math.isfinite(out["hold_time"])


# ---------------------------------------------------------------------------------------------------------
# A bad-input campaign: every scalar argument and every field of every spec dict, replaced in turn by each
# extreme. The call must refuse with CoreInputError (or TypeError for a wrong type), or return finite
# arrays; never panic, overflow, run out of memory or hang (the budgets bound every run it accepts).

REALS = [0.0, -1.0, NAN, math.inf, -math.inf, 1e300, -1e300, 1e-300, 10**400, -10**400]
INTS = [0, -1, 10**12, 10**400, -10**400]
WRONG_TYPES = ["x", [1.0]]


def _campaign_calls():
    """(name, make(value) -> call, values) for every scalar argument and spec field of every binding."""
    small = np.linspace(0, 10, 5)
    ref2 = np.column_stack([np.linspace(0, 100, 20)] * 2)
    cases = []

    def spec_fields(label, spec, make, ints=()):
        for field, value in spec.items():
            if isinstance(value, bool) or isinstance(value, str) or isinstance(value, list) or value is None:
                continue
            values = INTS if field in ints else REALS
            cases.append((f"{label}.{field}", lambda v, f=field: make({**spec, f: v}), values))

    # interpolate
    for i, name in enumerate(["steps", "master_period", "max_acceleration", "velocity_average"]):
        def make(v, i=i):
            args = [4, 0.016, 1e6, 2]
            args[i] = v
            return lambda: _core.interpolate(small, args[0], args[1], "constant_jerk", args[2], args[3])
        cases.append((f"interpolate.{name}", make, INTS if name in ("steps", "velocity_average") else REALS))
    # simulate: every axis field and every config field
    spec_fields("simulate.axis", _axis("y"), lambda a: lambda: _core.simulate(
        [_axis("x"), a], ref2, np.zeros_like(ref2), _config(), None))
    spec_fields("simulate.config", _config(), lambda c: lambda: _core.simulate(
        [_axis("x"), _axis("y")], ref2, np.zeros_like(ref2), c, None), ints=("substeps",))
    cases.append(("simulate.coupling gain", lambda v: lambda: _core.simulate(
        [_axis("x"), _axis("y")], ref2, np.zeros_like(ref2), _config(),
        ([v, 0.0, 0.0, 0.0, 0.0], np.tile([0.0, 1.0], (20, 1)), None, None)), REALS))
    # sampled_loop
    loop_spec = {"kind": "card", "kp": 3, "ki": 1, "kd": 5, "lim": 4, "counts_per_unit": 100.0,
                 "output_scale": 1e-3, "gain": 0.0, "kv": 0.0, "ka": 0.0, "period": 1.0, "numerator": [0.0],
                 "denominator": [1.0]}
    spec_fields("sampled_loop.card", loop_spec, lambda c: lambda: _loop(controller=c), ints=("kp", "ki", "kd", "lim"))
    feedback = {**loop_spec, "kind": "feedback", "gain": 1.0, "kv": 0.01, "ka": 1e-4, "period": 1e-3}
    spec_fields("sampled_loop.feedback", {k: feedback[k] for k in ("gain", "kv", "ka", "period")},
                lambda c: lambda: _loop(controller={**feedback, **c}))
    for name in ("input_limit", "resolution", "divergence_limit"):
        cases.append((f"sampled_loop.{name}", lambda v, n=name: lambda: _loop(**{n: v}), REALS))
    cases.append(("sampled_loop.substeps", lambda v: lambda: _loop(substeps=v), INTS))
    cases.append(("sampled_loop.d", lambda v: lambda: _core.sampled_loop(
        np.eye(1), [0.1], [1.0], v, {**loop_spec, "kind": "filter"}, np.ones(5), 1, None, None, 1e9), REALS))
    # hybrid_actuator
    r = np.full(20, 50.0)
    spec_fields("hybrid_actuator.plant", _plant(), lambda p: lambda: _core.hybrid_actuator(p, _pasch(), r, 0 * r))
    spec_fields("hybrid_actuator.controller", _pasch(), lambda c: lambda: _core.hybrid_actuator(_plant(), c, r, 0 * r),
                ints=("substeps",))
    # profiles
    for fn, base, ints in [(_core.profile_step, [1.0, 1e-3, 5], {2}),
                           (_core.profile_half_sine, [1.0, 0.01, 1e-3, 20], {3}),
                           (_core.profile_trapezoid, [1.0, 2.0, 1.0, 1e-2], set()),
                           (_core.profile_s_curve, [1.0, 2.0, 1.0, 10.0, 1e-2], set())]:
        names = list(inspect.signature(fn).parameters)
        for i, name in enumerate(names):
            def make(v, fn=fn, base=base, i=i):
                args = list(base)
                args[i] = v
                return lambda: fn(*args)
            cases.append((f"{fn.__name__}.{name}", make, INTS if i in ints else REALS))
    cases.append(("profile_shape.period", lambda v: lambda: _shape(period=v), REALS))
    cases.append(("profile_shape.amplitude", lambda v: lambda: _shape(amplitudes=(v, 0.5)), REALS))
    cases.append(("profile_shape.time", lambda v: lambda: _shape(times=(0.0, v)), REALS))
    return cases


def _finite(out):
    arrays = out.values() if isinstance(out, dict) else (out if isinstance(out, tuple) else (out,))
    return all(np.all(np.isfinite(a)) for a in arrays if isinstance(a, np.ndarray) and a.dtype.kind == "f")


CAMPAIGN = _campaign_calls()


@pytest.mark.parametrize("make, values", [c[1:] for c in CAMPAIGN], ids=[c[0] for c in CAMPAIGN])
def test_campaign_extremes_are_refused_or_finite(make, values):
    for v in values + WRONG_TYPES:
        try:
            out = make(v)()
        except _core.CoreInputError as e:
            assert str(e) == f"{e.key} = {e.value}: expected {e.expected}"
        except TypeError:
            assert any(v is w for w in WRONG_TYPES), v
        else:
            assert _finite(out), v
