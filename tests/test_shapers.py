"""Input shapers (axislab.motion.shapers) and their convolution with profiles (core profile_shape).

Residual vibration V(ω, ζ) = e^{-ζω t_n} √(C² + S²) (Singer & Seering 1990, eqs 3-5). Reference
values: for ζ = 0 the closed forms V_ZV = |cos(π r/2)|, V_ZVD = cos²(π r/2) and
V_EI = |(1 − V_tol)/2 + (1 + V_tol)/2 · cos(π r)| at the frequency ratio r (Singer & Seering 1990;
Singhose, Seering & Singer 1994), and a scipy ``solve_ivp`` integration of the damped mode hit by the
impulses; the convolution is checked against ``numpy.convolve``.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate, optimize

import axislab
from axislab import _core
from axislab.motion import (SHAPERS, Shaper, ei, s_curve, sensitivity_curve, shape, step, trapezoid, zv,
                            zvd)
from axislab.plot import unmanaged

F = 10.0                       # design frequency [Hz] in most tests: Td = 0.1 s for ζ = 0
DAMPING = [0.0, 0.05, 0.1, 0.2]


def damped_period(f, z):
    return 1 / (f * math.sqrt(1 - z * z))


@pytest.mark.parametrize("design", [zv, zvd, ei])
@pytest.mark.parametrize("z", DAMPING)
def test_amplitudes_sum_to_one_and_are_positive(design, z):
    s = design(F, z)
    assert s.amplitudes.sum() == pytest.approx(1.0, abs=1e-12)
    assert np.all(s.amplitudes > 0) and s.times[0] == 0.0 and np.all(np.diff(s.times) > 0)


@pytest.mark.parametrize("design", [zv, zvd])
@pytest.mark.parametrize("z", DAMPING)
def test_zv_and_zvd_leave_no_vibration_at_the_design_mode(design, z):
    assert design(F, z).residual_vibration(F) / 100 < 1e-12


def test_residual_vibration_matches_the_undamped_closed_forms():
    r = np.linspace(0.3, 1.7, 141)
    np.testing.assert_allclose(zv(F).residual_vibration(r * F), 100 * np.abs(np.cos(np.pi * r / 2)), atol=1e-12)
    np.testing.assert_allclose(zvd(F).residual_vibration(r * F), 100 * np.cos(np.pi * r / 2) ** 2, atol=1e-12)
    vt = 0.05
    np.testing.assert_allclose(ei(F, vibration_tolerance=vt).residual_vibration(r * F),
                               100 * np.abs((1 - vt) / 2 + (1 + vt) / 2 * np.cos(np.pi * r)), atol=1e-12)


def simulated_vibration(shaper, f, z):
    """Residual vibration from integrating x'' + 2ζω x' + ω² x = ω² Σ A_i δ(t − t_i) with scipy.

    Each impulse adds A_i ω² to the velocity; after the last one the free oscillation's amplitude
    √(x² + ((x' + ζω x)/ω_d)²) is compared with that of a unit impulse at the same instant, ω²/ω_d.
    """
    w = 2 * np.pi * f
    wd = w * math.sqrt(1 - z * z)
    state, t0 = np.zeros(2), 0.0
    for a, ti in zip(shaper.amplitudes, shaper.times):
        if ti > t0:
            sol = integrate.solve_ivp(lambda t, y: [y[1], -2 * z * w * y[1] - w * w * y[0]], (t0, ti), state,
                                      rtol=1e-12, atol=1e-14)
            state = sol.y[:, -1]
        state = state + [0.0, a * w * w]
        t0 = ti
    x, v = state
    return 100 * math.hypot(x, (v + z * w * x) / wd) / (w * w / wd)


@pytest.mark.parametrize("design", [zv, zvd, ei])
@pytest.mark.parametrize("ratio, z", [(0.9, 0.0), (1.1, 0.05), (1.2, 0.1), (0.8, 0.2)])
def test_residual_vibration_matches_a_simulated_mode(design, ratio, z):
    s = design(F, 0.1 if z else 0.0)
    assert s.residual_vibration(ratio * F, z) == pytest.approx(simulated_vibration(s, ratio * F, z), rel=1e-7)


@pytest.mark.parametrize("z", [0.0, 0.1])
def test_zvd_is_flat_at_the_design_frequency(z):
    # ZVD also zeroes ∂V/∂ω: at ±5 % it leaves far less than ZV (well below a fifth), and V grows
    # quadratically (a tenth of the frequency error, a hundredth of the vibration) where ZV's is linear.
    for e in (-0.05, 0.05):
        assert zvd(F, z).residual_vibration(F * (1 + e)) < zv(F, z).residual_vibration(F * (1 + e)) / 5
    v = zvd(F, z).residual_vibration(F * np.array([1.001, 1.01]))
    assert v[0] / v[1] == pytest.approx(0.01, rel=0.05)
    u = zv(F, z).residual_vibration(F * np.array([1.001, 1.01]))
    assert u[0] / u[1] == pytest.approx(0.1, rel=0.05)


def test_ei_undamped_has_the_tolerance_at_the_design_frequency_and_zeros_either_side():
    for vt in (0.01, 0.05, 0.2):
        s = ei(F, vibration_tolerance=vt)
        assert s.amplitudes.tolist() == pytest.approx([(1 + vt) / 4, (1 - vt) / 2, (1 + vt) / 4], abs=1e-15)
        assert s.residual_vibration(F) == pytest.approx(100 * vt, abs=1e-12)
        r = math.acos(-(1 - vt) / (1 + vt)) / math.pi      # cos(π r) = −(1 − V)/(1 + V)
        assert s.residual_vibration(F * np.array([r, 2 - r])) == pytest.approx([0, 0], abs=1e-10)


@pytest.mark.parametrize("z", [0.05, 0.1, 0.2, 0.3])
def test_damped_ei_meets_its_definition(z):
    vt = 0.05
    s = ei(F, z, vt)
    assert s.residual_vibration(F) == pytest.approx(100 * vt, abs=1e-9)
    h = 1e-4 * F
    assert (s.residual_vibration(F + h) - s.residual_vibration(F - h)) / (2 * h) == pytest.approx(0, abs=1e-6)
    for bracket in ((0.6 * F, F), (F, 1.5 * F)):
        m = optimize.minimize_scalar(s.residual_vibration, bounds=bracket, method="bounded",
                                     options={"xatol": 1e-10})
        assert m.fun < 1e-5                               # exact zeros, found independently
    # Near Td, as the undamped shaper (the damped solution is up to ~2.5 % shorter at ζ = 0.3).
    assert s.duration == pytest.approx(damped_period(F, z), rel=0.03)


def test_ei_is_more_insensitive_than_zvd():
    f = np.linspace(0.5 * F, 1.5 * F, 20001)
    zvd_band = sensitivity_curve(zvd(F), f).band(5.0)
    ei_band = sensitivity_curve(ei(F), f).band(5.0)
    # ZVD's band from cos²(π r/2) = 0.05.
    r = 2 / math.pi * math.acos(math.sqrt(0.05))
    assert zvd_band == pytest.approx((r * F, (2 - r) * F), abs=1e-3)
    assert ei_band[1] - ei_band[0] > 1.35 * (zvd_band[1] - zvd_band[0])
    assert ei_band == pytest.approx((0.8003 * F, 1.1997 * F), abs=1e-3)
    assert sensitivity_curve(ei(F, 0.1), f).band(5.0)[0] < sensitivity_curve(zvd(F, 0.1), f).band(5.0)[0]


@pytest.mark.parametrize("z", DAMPING)
def test_durations(z):
    td = damped_period(F, z)
    assert zv(F, z).duration == pytest.approx(td / 2, rel=1e-15)
    assert zvd(F, z).duration == pytest.approx(td, rel=1e-15)
    if z == 0:
        assert ei(F).duration == pytest.approx(td, rel=1e-15)


def test_shaper_table():
    assert set(SHAPERS) == {"zv", "zvd", "ei"}
    for name, spec in SHAPERS.items():
        s = spec.design(F)
        assert s.name == name and len(s.amplitudes) == spec.impulses
        assert s.duration == pytest.approx(spec.duration_periods / F)
    # The notes' ±3.2 % for ZV, from |cos(π r/2)| = 0.05.
    assert 1 - 2 / math.pi * math.acos(0.05) == pytest.approx(0.032, abs=5e-4)


# --- shaping profiles (core profile_shape) -----------------------------------------------------

@pytest.mark.parametrize("design", [zv, zvd, ei])
def test_shaping_a_step_gives_a_staircase_ending_on_the_step(design):
    period = 1e-3
    s = design(F)                                           # times on the 1 ms grid
    p = shape(step(2.0, period, 0.2), s)
    levels = 2.0 * np.cumsum(s.amplitudes)
    steps = np.rint(s.times / period).astype(int)
    for i, k in enumerate(steps):
        end = steps[i + 1] if i + 1 < len(steps) else len(p.position)
        np.testing.assert_allclose(p.position[k:end], levels[i], rtol=1e-15)
    assert p.final == pytest.approx(2.0, rel=1e-15)
    assert p.kind == "step+" + s.name


def test_shaping_delays_the_end_of_a_move_by_the_shaper_duration():
    period = 1e-4
    move = trapezoid(math.pi / 2, 41.95, 7.34, period)      # Oei section 4.4
    for s in (zv(F), zvd(F), ei(F), zvd(7.0, 0.1)):
        p = shape(move, s)
        extra = math.ceil(s.duration / period - 1e-9)
        assert len(p.position) == len(move.position) + extra
        assert p.duration == pytest.approx(move.duration + s.duration, abs=period)
        assert p.final == pytest.approx(move.final, rel=1e-14)
        # Still moving until the last impulse has passed the move's end.
        last_moving = np.flatnonzero(np.abs(p.position - move.final) > 1e-12)[-1]
        assert (last_moving + 1) * period == pytest.approx(move.duration + s.duration, abs=period)
        assert np.all(np.diff(p.position) >= -1e-15)        # positive impulses keep it monotone


def test_convolution_matches_numpy_on_the_sample_grid():
    period = 1e-3
    x = s_curve(0.4, 3.0, 0.8, 60.0, period).position
    s = zvd(F, 0.1)
    n = np.rint(s.times / period).astype(int)
    times = n * period                                      # the same shaper moved onto the grid
    h = np.zeros(n[-1] + 1)
    h[n] = s.amplitudes
    y = _core.profile_shape(x, period, s.amplitudes.tolist(), times.tolist())
    padded = np.concatenate([x, np.full(n[-1], x[-1])])      # the core holds the final value
    np.testing.assert_allclose(y, np.convolve(padded, h)[:len(padded)], rtol=0, atol=1e-15)


def test_off_grid_times_interpolate_linearly_between_samples():
    period = 1e-3
    x = trapezoid(1.0, 5.0, 1.0, period).position
    a, t = [0.3, 0.7], [0.0, 12.25 * period]
    y = _core.profile_shape(x, period, a, t)
    assert len(y) == len(x) + 13
    h = np.zeros(14)
    h[0], h[12], h[13] = 0.3, 0.7 * 0.75, 0.7 * 0.25      # the off-grid impulse split 3:1
    padded = np.concatenate([x, np.full(13, x[-1])])
    np.testing.assert_allclose(y, np.convolve(padded, h)[:len(padded)], rtol=0, atol=1e-15)
    # Exact on a ramp: y = c (t − Σ A_i t_i) once every impulse has entered.
    ramp = np.arange(100) * period * 2.0
    yr = _core.profile_shape(ramp, period, a, t)
    k = np.arange(20, 100)
    np.testing.assert_allclose(yr[k], 2.0 * (k * period - 0.7 * t[1]), atol=1e-14)


def test_interpolated_delay_keeps_the_shaper_zero_better_than_rounding():
    # docs/motion.md: a 9.7 Hz ZV at 1 ms has its second impulse 51.546 samples late. The impulse train
    # the core applies is the first difference of a shaped unit step.
    period, s = 1e-3, zv(9.7)
    y = shape(step(1.0, period, 0.1), s).position
    h = np.diff(np.concatenate([[0.0], y]))
    k = np.flatnonzero(np.abs(h) > 1e-15)
    applied = Shaper("applied", h[k], k * period, 9.7, 0.0)
    assert k.tolist() == [0, 51, 52]
    rounded = Shaper("rounded", s.amplitudes, np.rint(s.times / period) * period, 9.7, 0.0)
    assert applied.residual_vibration(9.7) < 0.05 < 1.0 < rounded.residual_vibration(9.7)


@settings(max_examples=40, deadline=None)
@given(f=st.floats(1.0, 50.0), z=st.floats(0.0, 0.5), d=st.floats(-2.0, 2.0))
def test_shaper_properties(f, z, d):
    for s in (zv(f, z), zvd(f, z)):
        assert abs(s.amplitudes.sum() - 1) < 1e-12 and s.residual_vibration(f) < 1e-10
    p = shape(trapezoid(d, 10.0, 1.0, 1e-3), zvd(f, z))
    assert p.final == pytest.approx(d, abs=1e-12)
    assert np.all(np.diff(p.position) * np.sign(d) >= -1e-15)


# --- bad input ---------------------------------------------------------------------------------

@pytest.mark.parametrize("call, key", [
    (lambda: zv(0.0), "frequency"),
    (lambda: zvd(-1.0), "frequency"),
    (lambda: zv(F, 1.0), "damping_ratio"),
    (lambda: zvd(F, -0.1), "damping_ratio"),
    (lambda: ei(F, vibration_tolerance=0.0), "vibration_tolerance"),
    (lambda: ei(F, vibration_tolerance=1.0), "vibration_tolerance"),
    (lambda: ei(F, 0.9), "damping_ratio"),                  # no three-impulse EI there
    (lambda: zv(F).residual_vibration(F, damping_ratio=1.5), "damping_ratio"),
    (lambda: zv(F).residual_vibration([-1.0]), "frequencies"),
    (lambda: Shaper("x", [0.5, 0.4], [0.0, 0.1], F, 0.0), "amplitudes"),
    (lambda: Shaper("x", [0.5, 0.5], [0.0, -0.1], F, 0.0), "times"),
    (lambda: shape(step(1.0, 1e-3, 0.1), "zv"), "shaper"),
    (lambda: sensitivity_curve(zv(F)).band(0.0), "tolerance"),
])
def test_bad_input_names_the_argument(call, key):
    with pytest.raises(axislab.InputError) as e:
        call()
    assert e.value.key == key


def test_core_shape_refuses_bad_impulse_trains():
    x = np.ones(3)
    with pytest.raises(ValueError, match="^amplitudes = values summing to 0.9"):
        _core.profile_shape(x, 1e-3, [0.5, 0.4], [0.0, 1e-3])
    with pytest.raises(ValueError, match=r"^times\[1\] = -0.001"):
        _core.profile_shape(x, 1e-3, [0.5, 0.5], [0.0, -1e-3])
    with pytest.raises(ValueError, match="^period = 0"):
        _core.profile_shape(x, 0.0, [1.0], [0.0])


def test_sensitivity_curve_plot():
    c = sensitivity_curve(ei(F, 0.1))
    assert c.damping_ratio == 0.1 and len(c.frequency) == 401
    with unmanaged():   # bare figures: none is kept by pyplot
        fig = c.figures()["sensitivity"]
        assert len(c.plot()) == 1
    assert fig.axes[0].get_xlabel() == "mode frequency / design frequency"


def test_sensitivity_curve_follows_the_result_protocol():
    c = sensitivity_curve(zvd(10.0), np.linspace(5, 15, 2001))
    d = c.to_dict()
    # ZVD's V <= 5 % band (docs/motion.md: 0.856-1.144 of 10 Hz), interpolated between 0.005 Hz samples.
    assert d["name"] == "zvd-sensitivity" and d["status"] == "ok"
    assert d["band_low_hz"] == pytest.approx(8.56, abs=0.005) and d["band_high_hz"] == pytest.approx(11.44, abs=0.005)
    assert len(d["frequency_hz"]) == len(d["vibration_percent"]) == 2001
    assert "8.56" in c.table()


@pytest.mark.parametrize("make,key", [
    (lambda: Shaper("s", ["x", 1.0], [0.0, 0.1], 1.0, 0.0), "amplitudes"),
    (lambda: Shaper("s", [0.5, 0.5], [0.0, 10**400], 1.0, 0.0), "times"),
    (lambda: Shaper("s", [1.0] * 2000, [0.0] * 2000, 1.0, 0.0), "amplitudes"),
    (lambda: zv(10**400), "frequency"),
    (lambda: zv(5.0).residual_vibration("x"), "frequencies"),
    (lambda: sensitivity_curve(zv(5.0), np.zeros(2_000_001)), "frequencies"),
    (lambda: sensitivity_curve(zv(5.0)).band(float("nan")), "tolerance"),
])
def test_bad_shaper_input_is_an_input_error(make, key):
    with pytest.raises(axislab.InputError) as e:
        make()
    assert e.value.key == key
