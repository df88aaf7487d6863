"""The hybrid air-motor / particle-brake actuator (Pasch 1984, ch. 3-6, appendix iii)."""

import json
import math

import control
import numpy as np
import pytest

from axislab import InputError
from axislab.actuators import AirMotor, DigitalController, HybridActuator, ParticleBrake, simulate
from axislab.actuators import ActuatorStudy, actuator_report, linear_model, run_step, run_study, studies
from axislab.actuators.scenario import StepSpec
from axislab.actuators.hybrid import FT_LB, HP, SLUG_FT2
from axislab.design.third_order_steps import ThirdOrderLoop
from axislab.plot import unmanaged
from axislab.results import has_unit_suffix, jsonable, names_a_quantity


@pytest.fixture(autouse=True)
def bare_figures():
    """Figures drawn here are not kept by pyplot (which another test file may have imported)."""
    with unmanaged():
        yield


@pytest.fixture(scope="module")
def pasch():
    return HybridActuator.pasch()


def test_motor_curve_from_the_thesis_constants():
    # Section 5.2: "viscous damping" -0.02 ft lb/(rad/s) below 30 rad/s and 4e-3 above; section 3.2: 1.5 hp.
    m = AirMotor.pasch()
    assert m.slope_at_rest() == pytest.approx(0.02 * FT_LB)
    above = (m.torques[2] - m.torques[1]) / (m.speeds[2] - m.speeds[1])
    assert above == pytest.approx(-4e-3 * FT_LB)
    # The slope changes sign and by a factor 5 at 30 rad/s ≈ 290 RPM (Fig 13: "an order of magnitude").
    assert m.slope_at_rest() / above == pytest.approx(-5.0)
    # Peak power of T = c - bω is c²/(4b), set to 1.5 hp.
    assert m.peak_power() == pytest.approx(1.5 * HP, rel=1e-4)


def test_brake_and_offset_current(pasch):
    # Section 3.3: the brake is about three times the motor's peak torque; Fig 23: i_off balances stall.
    assert pasch.brake.max_torque == pytest.approx(3 * max(pasch.motor.torques))
    assert float(pasch.brake.torque(pasch.offset_current())) == pytest.approx(pasch.motor.torques[0])
    b = ParticleBrake(10.0, saturation_current=0.5)
    assert b.current_for(float(b.torque(0.3))) == pytest.approx(0.3)
    # Saturation: each added ampere buys less torque (Figs 14, 22).
    assert b.slope(1.0) < b.slope(0.5) < b.slope(0.0)


def test_analog_loop_linearises_to_the_measured_velocity_servo(pasch):
    # Ch. 4, Figs 19-20: 3 Hz and ζ = 0.2; D/A gain Ke = 1.56 rad/s per count (ch. 5 constants).
    tf = pasch.velocity_servo()
    # The slowest pair is the servo's; the eddy coil and the particle lag add a faster one.
    wns, zs, _ = control.damp(tf)
    wn, z = wns[np.argmin(wns)], zs[np.argmin(wns)]
    assert wn == pytest.approx(2 * math.pi * 3.0)
    assert z == pytest.approx(0.2)
    assert control.dcgain(tf) == pytest.approx(1.56)
    # The coil's lag comes out near Fig 15's 1 Hz break.
    assert 1 / (2 * math.pi * pasch.brake.coil_time_constant) == pytest.approx(1.0)
    # J = 1.8e-3 slug ft² (ch. 5).
    assert pasch.inertia == pytest.approx(1.8e-3 * SLUG_FT2)


def test_linear_actuator_in_the_core_is_eq_48(pasch):
    # The whole non-linear plant with its non-linearities switched off, under appendix iii's controller,
    # against the textbook loop of Fig 26 (velocity servo and integrator, difference-equation feedback)
    # run through the other core path: the two agree to a few hundredths of a count on a 50-count step.
    # The linearised controller keeps one direction (Fig 26 has no valve or brake to reverse).
    ctrl = DigitalController().linearised()
    run = simulate(pasch.linear(), ctrl, [50.0] * 250)
    ideal = ThirdOrderLoop(period=2e-3, substeps=20, natural_frequency=pasch.natural_frequency).step(
        3.0, 3.0, size=50.0, duration=0.5)
    assert np.max(np.abs(run.position - ideal.output)) < 0.05


def test_eq_48_and_49_against_block_algebra(pasch):
    ctrl = DigitalController()
    K, kv, ka = ctrl.gains(pasch)
    cl = linear_model.closed_loop(pasch, ctrl)
    # eq 48/28: s³ + Aωs² + Bω²s + ω³ with A = B = 3, ω = 64.
    den = np.asarray(cl.den[0][0], float)
    assert np.allclose(den / den[0], [1, 3 * 64, 3 * 64**2, 64**3], rtol=1e-6)
    assert control.dcgain(cl) == pytest.approx(1.0)
    # Disturbance at the velocity command: steady error D/K counts per count.
    assert control.dcgain(linear_model.disturbance_response(pasch, ctrl)) == pytest.approx(1 / K, rel=1e-6)


def test_valve_delay_holds_the_start(pasch):
    # Section 3.2: the valve switches in about 16 ms; from the hold state nothing moves before that.
    run = simulate(pasch, DigitalController(hold_band=3), [50.0] * 250, start_holding=True)
    moved = run.time[np.flatnonzero(np.abs(run.position) > 1e-9)[0]]
    assert moved >= pasch.valve_delay


def test_brake_holds_against_a_disturbance(pasch):
    # Section 6.1's hold mode: inside the band the brake holds the shaft against a torque it can resist.
    run = simulate(pasch, DigitalController(hold_band=5), [0.0] * 200, disturbance=2.0, start_holding=True)
    assert np.max(np.abs(run.position)) == 0.0 and run.holding.all()


def test_moves_both_ways_with_the_gain_sign_following_direction(pasch):
    # Section 6.1: the proportional gain's sign follows the direction of motion; the valve feeds it.
    up = simulate(pasch, DigitalController(hold_band=3), [50.0] * 250)
    down = simulate(pasch, DigitalController(hold_band=3), [-50.0] * 250)
    assert abs(up.position[-1] - 50) <= 4 and abs(down.position[-1] + 50) <= 4
    assert (down.valve[:10] == -1).all() and (up.valve[:10] == 1).all()
    assert np.all((up.dac >= 0) & (up.dac <= 255))


def test_fig_40_no_overshoot_until_saturation(pasch):
    # Fig 40's steps on the linear model with the D/A's range: no overshoot and no reversal up to the
    # size where saturation first produces overshoot (between 1600 and 3200 counts here: 1749).
    study = studies.step_size_study(actuator=pasch)
    first = study.findings["first_overshooting_size_counts"]
    for row in study.rows:
        if row["size_counts"] < first:
            assert row["overshoot_percent"] < 0.5 and not row["reverses"], row
    assert 1600 < first < 3200
    big = [r for r in study.rows if r["size_counts"] > first]
    assert all(r["overshoot_percent"] > 0.5 for r in big)
    # docs/actuator.md: the onset, the D/A's saturated share and the small steps' overshoot.
    assert first == pytest.approx(1842, abs=1)
    sat = [r["dac_saturated_percent"] for r in study.rows]
    assert sat[:6] == pytest.approx([0.0, 0.0, 0.8, 1.6, 5.2, 11.6], abs=0.01)
    assert max(r["overshoot_percent"] for r in study.rows[:6]) < 0.03


def test_fig_39_sample_period(pasch):
    # Fig 39: 1-4 ms. Up to 3.5 ms the equal-root loop neither overshoots nor reverses; at 4 ms it does.
    s = studies.sample_period_study(actuator=pasch)
    rows = {r["period_s"]: r for r in s.rows}
    for T in (1e-3, 1.5e-3, 2e-3, 2.5e-3, 3e-3, 3.5e-3):
        assert rows[T]["overshoot_percent"] < 0.014 and not rows[T]["reverses"]
        assert 0.119 < rows[T]["settling_time_s"] < 0.126
    assert rows[4e-3]["reverses"] and rows[4e-3]["overshoot_percent"] == pytest.approx(0.207, abs=0.005)


def test_border_sensitivity_is_measured_and_ranked(pasch):
    # Figs 35 and 38: the departure of each border point from its linear response. The model's finding,
    # documented in docs/actuator.md: on the no-reversal border A = B = 3 is *not* the least sensitive.
    s = studies.border_study("no_reversal", actuator=pasch)
    best = studies.least_sensitive(s)
    assert best["rms_difference_percent"] == min(r["rms_difference_percent"] for r in s.rows)
    eq = s.rows[-1]
    assert eq["A"] == pytest.approx(3.0) and eq["rms_difference_percent"] > best["rms_difference_percent"]
    assert all(np.isfinite(r["rms_difference_percent"]) for r in s.rows)
    assert s.findings["least_sensitive"]["A"] == best["A"]
    assert s.findings["equal_roots_rms_difference_percent"] == eq["rms_difference_percent"]


def test_steady_error_does_not_scale_with_step_size(pasch):
    # Fig 46: "the steady state error does not scale up with step size".
    d = studies.disturbance_study(actuator=pasch)
    errors = [abs(r["final_error_counts"]) for r in d["size"].rows]
    assert max(errors) <= 5.0
    # Fig 45: a brake offset that is off moves the final position.
    off = {r["member"]: r["final_error_counts"] for r in d["offset"].rows}
    assert abs(off["offset=-0.1"] - off["offset=0"]) > 1.0


def test_operating_region_jumps_when_backdriven(pasch):
    # Fig 24: forward, the brake subtracts; backdriven, it adds: the region is discontinuous at ω = 0.
    low, high = pasch.operating_region([-1.0, 1.0])
    tb = pasch.brake.full_torque()
    assert high[0] - high[1] == pytest.approx(tb, rel=0.01)
    assert low[1] == pytest.approx(float(pasch.motor.torque(1.0)) - tb)


def test_simulation_is_fast_and_finite(pasch):
    run = simulate(pasch, DigitalController(hold_band=3), [50.0] * 250)
    for a in (run.position, run.speed, run.coil_current, run.brake_torque):
        assert np.all(np.isfinite(a))


def test_bad_input_names_the_value():
    with pytest.raises(InputError, match="inertia"):
        HybridActuator.pasch(inertia=-1.0)
    with pytest.raises(InputError, match="brake.max_torque"):
        HybridActuator.pasch(brake=ParticleBrake(max_torque=1.0))
    with pytest.raises(InputError, match="motor curve speeds"):
        AirMotor((0.0, 10.0, 5.0), (1.0, 1.0, 0.0))
    with pytest.raises(InputError, match="reference"):
        simulate(HybridActuator.pasch(), DigitalController(), [np.nan])
    with pytest.raises(InputError, match="period"):
        DigitalController(period=0.0)


def test_reversal_waits_for_the_valve_and_the_pressure(pasch):
    # Section 3.2 and 7.1: reversing needs the valve to switch (16 ms) and the pressure to build up the
    # other way; until then the shaft cannot be driven back.
    ctrl = DigitalController(hold_band=3)
    # 0.6 s back: with the eddy coil the D/A's sample-to-sample chatter reaches the coil current
    # through its high-frequency admittance, and the way back takes 0.40 s (0.27 s with the pure lag;
    # tests/test_actuator_plant.py).
    ref = np.concatenate([np.full(200, 50.0), np.full(300, 0.0)])
    run = simulate(pasch, ctrl, ref)
    k_switch = 200 * 20                                     # plant step at which the set point drops
    after = run.position[k_switch:]
    backwards = np.flatnonzero(after < after[0] - 0.5)
    assert len(backwards)
    t_first = backwards[0] * ctrl.period / 20
    assert t_first >= pasch.valve_delay
    assert (run.valve[200:205] == -1).all()
    assert abs(run.position[-1]) <= 4


# --- the result protocol ------------------------------------------------------------------------

def assert_unit_suffixes(d):
    """Every key naming a quantity ends in a unit suffix (docs/results.md), recursively."""
    if isinstance(d, dict):
        for k, v in d.items():
            assert not names_a_quantity(k) or has_unit_suffix(k), k
            assert_unit_suffixes(v)
    elif isinstance(d, list):
        for v in d:
            assert_unit_suffixes(v)


def test_run_protocol(pasch):
    run = simulate(pasch, DigitalController(hold_band=3), [50.0] * 150)
    d = run.to_dict()
    assert_unit_suffixes(d)
    assert json.loads(json.dumps(jsonable(d), allow_nan=False)) == jsonable(d)
    assert d["status"] == run.status == "ok" and d["set_point_counts"] == 50.0 and d["duration_s"] == pytest.approx(0.3)
    cols = run.timeseries()
    assert list(cols)[0] == "time_s" and all(len(c) == len(run.time) == 150 * 20 for c in cols.values())
    assert all(k in ("holding", "valve", "pressure") or has_unit_suffix(k) for k in cols)
    # The controller's signals are held over each sample: the reference column is the set points.
    assert np.all(cols["reference_counts"] == 50.0) and np.array_equal(cols["dac_counts"][::20], run.dac)
    assert list(run.figures()) == ["response"] and len(run.plot()) == 1
    assert run.table().splitlines()[2].startswith("run   nonlinear  ok") and not hasattr(run, "summary")


def test_settling_band_and_statuses(pasch):
    ctrl = DigitalController(hold_band=3)
    # The band is the widest of 2 % of the step, the hold band and one count.
    assert simulate(pasch, ctrl, [50.0] * 10).settling_band() == 3.0
    assert simulate(pasch, ctrl, [800.0] * 10).settling_band() == pytest.approx(16.0)
    assert simulate(pasch, DigitalController(), [10.0] * 10).settling_band() == 1.0
    # 20 ms is far too short for a 50-count step: not settled, and its settling time is None.
    short = simulate(pasch, ctrl, [50.0] * 10)
    assert short.status == "not_settled" and short.settling_time is None
    # A disturbance of 1e9 N·m runs the shaft away: the core stops the run.
    wild = simulate(pasch, ctrl, [50.0] * 50, disturbance=1e9)
    assert wild.simulation_status == "diverged" and wild.status == "diverged"
    assert all(v is None for v in wild.step_measures().values())


def test_study_protocol_and_names(pasch):
    s = studies.sample_period_study((2e-3, 4e-3), actuator=pasch, duration=0.2)
    assert isinstance(s, ActuatorStudy) and s.name == "sample_periods" and s.status == "ok"
    d = s.to_dict()
    assert_unit_suffixes(d)
    assert d["study"] == "sample_periods" and [r["member"] for r in d["rows"]] == ["T=2 ms", "T=4 ms"]
    assert "T=4 ms" in s.table() and list(s.figures()) == ["responses"]
    # One class per name across the package: locate has its own Study.
    assert not hasattr(studies, "Study")


def test_report_and_its_figures():
    from axislab.actuators.scenario import parse

    assert parse({"controller": {"gain_sign": "set_point"}}).controller.gain_sign == "set_point"
    assert parse({}).controller.gain_sign == "motion"

    # A 2-count hold band: with 3 the -50-count step holds at -46.7 (its encoder reading, floored, is
    # -47: inside the band), 3.3 counts from the set point, and is judged not settled.
    report = actuator_report(parse({"controller": {"hold_band": 2}, "step": [{"size": 50}, {"size": -50}],
                                    "studies": ["sample_periods"]}))
    assert [r.name for r in report.results] == ["50 counts, nonlinear", "-50 counts, nonlinear", "sample_periods"]
    assert report.status == "ok" and report.exit_code == 0
    assert sorted(report.figures()) == ["operating-region", "step--50 counts, nonlinear", "step-50 counts, nonlinear",
                                        "study-sample_periods"]
    assert sorted(report.timeseries()) == ["-50 counts, nonlinear", "50 counts, nonlinear"]
    text = report.table()
    assert "K = 0.7436" in text and "sample period" in text


def test_run_step_and_run_study(pasch):
    step = StepSpec("up", 50.0, 0.3, "linear", 0.0, 0.0, False)
    run = run_step(step, pasch, DigitalController(hold_band=3))
    # The linear model runs without the hold mode and with exact counts.
    assert run.name == "up" and run.model == "linear" and run.controller.hold_band == 0 and not run.controller.quantize
    # ... and with one direction whatever the scenario's rule (Fig 26 reverses neither valve nor brake).
    run = run_step(step, pasch, DigitalController(hold_band=3, gain_sign="set_point"))
    assert run.controller.gain_sign == "fixed" and run.to_dict()["gain_sign"] == "fixed" and (run.valve == 1).all()
    out = run_study("disturbance", pasch, DigitalController(hold_band=3))
    assert [s.name for s in out] == ["disturbance_torque", "disturbance_offset", "disturbance_size"]


NAN = float("nan")


@pytest.mark.parametrize("call,error,key", [
    (lambda a: simulate(a, DigitalController(), [1e300]), InputError, "reference[0]"),
    (lambda a: simulate(a, DigitalController(), [10**400]), InputError, "reference"),
    (lambda a: simulate(a, DigitalController(), []), InputError, "reference"),
    (lambda a: simulate(a, DigitalController(), [[1.0, 2.0], [3.0, 4.0]]), InputError, "reference"),
    (lambda a: simulate(a, DigitalController(), "abc"), InputError, "reference"),
    (lambda a: simulate(a, DigitalController(), [50.0] * 10, disturbance=[1.0, 2.0]), InputError, "disturbance"),
    (lambda a: simulate(a, DigitalController(), [50.0] * 10, disturbance=1e300), InputError, "disturbance"),
    (lambda a: simulate(a, DigitalController(), [50.0] * 10, offset_error=NAN), InputError, "offset_error"),
    (lambda a: simulate(a, DigitalController(), [50.0] * 10, offset_error=-1.0), InputError, "offset_error"),
    (lambda a: simulate(a, DigitalController(), [50.0] * 10, substeps=0), InputError, "substeps"),
    (lambda a: simulate(a, DigitalController(), [50.0] * 10, substeps=2.5), TypeError, "substeps"),
    (lambda a: simulate(a, DigitalController(), [50.0] * 10, substeps=True), TypeError, "substeps"),
    # 10 samples x 1e9 substeps would record 480 GB; 1e8 samples x 20, 96 GB: refused up front.
    (lambda a: simulate(a, DigitalController(), [50.0] * 10, substeps=10**9), InputError, "reference"),
    (lambda a: simulate(a, DigitalController(), [50.0] * 10, substeps=10**400), InputError, "reference"),
    (lambda a: simulate(a, DigitalController(), np.zeros(10**8)), InputError, "reference"),
    (lambda a: simulate(a, DigitalController(), [50.0] * 10, start_holding="yes"), TypeError, "start_holding"),
    (lambda a: simulate(None, DigitalController(), [50.0]), TypeError, "actuator"),
    (lambda a: simulate(a, None, [50.0]), TypeError, "controller"),
    (lambda a: HybridActuator.pasch(inertia=10**400), InputError, "inertia"),
    (lambda a: HybridActuator.pasch(inertia=1e-300), InputError, "inertia"),
    (lambda a: HybridActuator.pasch(natural_frequency=1e300), InputError, "natural_frequency"),
    (lambda a: HybridActuator.pasch(velocity_per_count=0.0), InputError, "velocity_per_count"),
    (lambda a: HybridActuator.pasch(motor="gast"), TypeError, "motor"),
    (lambda a: AirMotor((0.0, 1e300), (1.0, 0.0)), InputError, "motor curve speeds[1]"),
    (lambda a: ParticleBrake(NAN), InputError, "brake.max_torque"),
    (lambda a: DigitalController(omega=1e300), InputError, "omega"),
    (lambda a: DigitalController(period=1e-300), InputError, "period"),
    (lambda a: DigitalController(bias=NAN), InputError, "bias"),
    (lambda a: DigitalController(bias=300), InputError, "bias"),
    (lambda a: DigitalController(quantize="no"), TypeError, "quantize"),
    (lambda a: studies.border_study(n=0), InputError, "n"),
    (lambda a: studies.border_study(n=10**9), InputError, "n"),
    (lambda a: studies.border_study(n=2, size=0.0), InputError, "size"),
    (lambda a: studies.border_study(n=2, duration=1e300), InputError, "duration"),
    (lambda a: studies.border_study("x", n=2), InputError, "border"),
    (lambda a: studies.step_size_study(sizes=(0,)), InputError, "sizes[0]"),
    (lambda a: studies.step_size_study(sizes=()), InputError, "sizes"),
    (lambda a: studies.step_size_study(sizes=(100, 50)), InputError, "sizes"),
    (lambda a: studies.step_size_study(sizes=(50,), tolerance_percent=NAN), InputError, "tolerance_percent"),
    (lambda a: studies.sample_period_study(periods=(1e-9,)), InputError, "periods"),     # 57.6 GB
    (lambda a: studies.disturbance_study(torques=(NAN,)), InputError, "torques[0]"),
    (lambda a: studies.disturbance_study(duration=1e9), InputError, "duration"),
    (lambda a: studies.least_sensitive([]), TypeError, "least_sensitive"),
    (lambda a: run_study("fig99", a, DigitalController()), InputError, "study"),
    (lambda a: actuator_report(42), TypeError, "scenario"),
])
def test_bad_input_is_refused_naming_the_parameter(pasch, call, error, key):
    with pytest.raises(error) as e:
        call(pasch)
    assert key in (e.value.key if isinstance(e.value, InputError) else str(e.value))
