"""Sampled move profiles (axislab.motion.profiles, core crates/axislab-core/src/profile.rs).

Reference values are closed forms: Oei's trapezoidal velocity profile (Oei (1996)
section 4.4, Figure 4.8: a = 41.95 rad/s², v_max = 7.34 rad/s, x = 90°, T = 1e-4 s) lasts
v/a + d/v; his half-sine at 1.375 Hz (section 4.3, Figure 4.7) rises in t_rise = 1/(2·1.375) s,
n_rise = 3636 samples; the jerk-limited S-curve's phase times follow from a, v, j and d.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import axislab
from axislab import InputError, _core
from axislab.motion import Profile, half_sine, s_curve, shape, step, trapezoid, zv
from axislab.plot import unmanaged

# Oei section 4.4 (Figure 4.8).
A_OEI, V_OEI, X_OEI, T_OEI = 41.95, 7.34, math.pi / 2, 1e-4


def differences(x, order, period):
    """n-th backward difference over periodⁿ: the mean n-th derivative over n periods."""
    return np.diff(x, order) / period**order


def rounding(scale, order, period):
    """Allowance for rounding in an n-th difference of values of size ``scale``."""
    return 4 * 2**order * np.finfo(float).eps * scale / period**order


# --- trapezoid (Oei section 4.4) ---------------------------------------------------------------

@pytest.fixture(scope="module")
def oei():
    return trapezoid(X_OEI, A_OEI, V_OEI, T_OEI)


def test_oei_trapezoid_duration_is_v_over_a_plus_d_over_v(oei):
    # v/a + d/v = 0.17497 + 0.21400 s: two ramps of 0.17497 s around a cruise of 0.03903 s.
    duration = V_OEI / A_OEI + X_OEI / V_OEI
    assert duration == pytest.approx(0.388975, abs=1e-6)
    assert 0 <= oei.duration - duration < T_OEI       # to one sample
    assert oei.duration == pytest.approx(0.3890, abs=1e-12)


def test_oei_trapezoid_reaches_v_max_and_ends_exactly_on_90_degrees(oei):
    assert oei.velocity.max() == V_OEI
    assert oei.final == X_OEI                        # exactly, not to a tolerance
    assert oei.position[0] == 0.0 and oei.velocity[-1] == 0.0
    assert np.all(np.abs(differences(oei.position, 2, T_OEI)) <= A_OEI * (1 + 1e-9) + rounding(X_OEI, 2, T_OEI))


def test_oei_trapezoid_positions_are_the_closed_form_at_the_samples(oei):
    # Independent piecewise closed form of the accelerate / cruise / decelerate phases.
    t = oei.time
    ta, total = V_OEI / A_OEI, V_OEI / A_OEI + X_OEI / V_OEI
    x = np.where(t < ta, 0.5 * A_OEI * t**2,
                 np.where(t < total - ta, 0.5 * V_OEI * ta + V_OEI * (t - ta),
                          X_OEI - 0.5 * A_OEI * np.clip(total - t, 0, None) ** 2))
    np.testing.assert_allclose(oei.position, x, rtol=0, atol=1e-14)
    v = np.where(t < ta, A_OEI * t, np.where(t < total - ta, V_OEI, A_OEI * np.clip(total - t, 0, None)))
    np.testing.assert_allclose(oei.velocity, v, rtol=0, atol=1e-12)


def test_trapezoid_falls_back_to_a_triangle():
    d, a, v = 0.5, 2.0, 10.0                         # v²/a = 50 > d: speed never reached
    p = trapezoid(d, a, v, 1e-3)
    peak = math.sqrt(a * d)                          # 1.0, at t = √(d/a) = 0.5 s (on the grid)
    assert p.velocity.max() == pytest.approx(peak, rel=1e-12)
    assert p.duration == pytest.approx(2 * math.sqrt(d / a), abs=1e-12)
    assert p.final == d


def test_trapezoid_is_monotone_and_negative_distance_mirrors(oei):
    assert np.all(np.diff(oei.position) >= 0)
    back = trapezoid(-X_OEI, A_OEI, V_OEI, T_OEI)
    np.testing.assert_array_equal(back.position, -oei.position)
    np.testing.assert_array_equal(back.velocity, -oei.velocity)
    assert back.final == -X_OEI


def test_zero_distance_is_one_sample_at_rest():
    p = trapezoid(0.0, 1.0, 1.0, 1e-3)
    assert p.position.tolist() == [0.0] and p.duration == 0.0


# --- half-sine (Oei section 4.3) ---------------------------------------------------------------

def test_half_sine_at_1_375_hz_rises_in_3636_samples():
    p = half_sine(1.0, T_OEI, frequency=1.375)
    assert p.parameters["rise_time"] == pytest.approx(0.363636, abs=1e-6)
    inside = np.flatnonzero((p.position > 0) & (p.position < 1))
    assert len(inside) == 3636 and inside[0] == 1 and inside[-1] == 3636    # n_rise = 3636
    assert p.position[3637] == 1.0 and p.final == 1.0
    t = p.time
    np.testing.assert_allclose(p.position[:3637], 0.5 * (1 - np.cos(math.pi * t[:3637] / (1 / 2.75))), atol=1e-15)
    assert p.velocity.max() == pytest.approx(math.pi / 2 / (1 / 2.75), rel=1e-6)


def test_half_sine_is_symmetric_about_mid_rise():
    p = half_sine(2.0, T_OEI, rise_time=0.3636)                  # 3636 samples exactly
    x = p.position[:3637]
    np.testing.assert_allclose(x + x[::-1], 2.0, rtol=0, atol=1e-14)
    np.testing.assert_allclose(p.velocity[:3637], p.velocity[:3637][::-1], atol=1e-12)


def test_half_sine_frequency_and_rise_time_agree_and_duration_holds():
    a = half_sine(1.0, 1e-3, frequency=2.0)
    b = half_sine(1.0, 1e-3, rise_time=0.25, duration=1.0)
    np.testing.assert_array_equal(a.position, b.position[:len(a.position)])
    assert b.duration == 1.0 and np.all(b.position[len(a.position):] == 1.0)


# --- step --------------------------------------------------------------------------------------

def test_step_is_the_distance_from_t0_with_a_velocity_impulse():
    p = step(3.0, 0.01, 0.05)
    assert p.position.tolist() == [3.0] * 6 and p.duration == pytest.approx(0.05)
    assert p.velocity[0] == 300.0 and np.all(p.velocity[1:] == 0)
    assert isinstance(p, Profile) and p.kind == "step"


# --- S-curve -----------------------------------------------------------------------------------

def check_s_curve(d, a, v, j, period):
    p = s_curve(d, a, v, j, period)
    assert p.final == d
    assert np.all(np.abs(p.velocity) <= v)
    assert np.all(np.abs(differences(p.position, 2, period)) <= a * (1 + 1e-9) + rounding(abs(d), 2, period))
    assert np.all(np.abs(differences(p.position, 3, period)) <= j * (1 + 1e-9) + rounding(abs(d), 3, period))
    assert np.all(np.diff(p.position) * np.sign(d) >= 0)
    return p


def test_s_curve_with_every_limit_reached():
    d, a, v, j = 1.0, 2.0, 1.0, 20.0                 # v·j = 20 >= a² = 4 and v(v/a + a/j) = 0.6 <= d
    p = check_s_curve(d, a, v, j, 1e-3)
    assert p.duration == pytest.approx(d / v + v / a + a / j, abs=1e-3)      # 1.6 s
    assert p.velocity.max() == v
    assert np.abs(differences(p.position, 2, 1e-3)).max() == pytest.approx(a, rel=1e-6)


def test_s_curve_when_acceleration_is_not_reached():
    d, a, v, j = 5.0, 2.0, 1.0, 1.0                  # v·j = 1 < a²: triangular pulses of peak √(v j)
    assert v * 2 * math.sqrt(v / j) <= d             # the two ramps (2 s each) leave room to cruise
    p = check_s_curve(d, a, v, j, 1e-3)
    assert np.abs(differences(p.position, 2, 1e-3)).max() == pytest.approx(math.sqrt(v * j), rel=1e-3)
    assert p.duration == pytest.approx(d / v + 2 * math.sqrt(v / j), abs=1e-3)        # 7 s
    assert p.velocity.max() == v


def test_s_curve_when_speed_is_not_reached():
    d, a, v, j = 1.0, 2.0, 10.0, 50.0
    # Peak speed vp with vp (vp/a + a/j) = d (acceleration reached since vp·j >= a²).
    vp = (-a * a / j + math.sqrt((a * a / j) ** 2 + 4 * a * d)) / 2
    assert vp * j >= a * a
    p = check_s_curve(d, a, v, j, 1e-4)
    assert p.velocity.max() == pytest.approx(vp, rel=1e-6)
    assert p.duration == pytest.approx(2 * (vp / a + a / j), abs=1e-4)


def test_s_curve_when_neither_acceleration_nor_speed_is_reached():
    d, a, v, j = 1.0, 2.0, 10.0, 1.0
    vp = (d * d * j / 4) ** (1 / 3)                  # vp · 2√(vp/j) = d
    p = check_s_curve(d, a, v, j, 1e-3)
    assert p.velocity.max() == pytest.approx(vp, rel=1e-6)
    assert p.duration == pytest.approx(4 * math.sqrt(vp / j), abs=1e-3)


def test_s_curve_approaches_the_trapezoid_as_jerk_grows():
    # Each jerk phase lags the trapezoid by a/(2j) in time, so the positions differ by at most v·a/j.
    t = trapezoid(X_OEI, A_OEI, V_OEI, 1e-3)
    for j in (1e4, 1e5, 1e6, 1e7):
        s = s_curve(X_OEI, A_OEI, V_OEI, j, 1e-3)
        assert abs(len(s.position) - len(t.position)) <= 1 + math.ceil(A_OEI / j / 1e-3)
        n = min(len(s.position), len(t.position))
        error = np.abs(s.position[:n] - t.position[:n]).max()
        assert error <= V_OEI * A_OEI / j


def test_s_curve_negative_distance_mirrors():
    f, b = s_curve(0.3, 2.0, 1.0, 20.0, 1e-3), s_curve(-0.3, 2.0, 1.0, 20.0, 1e-3)
    np.testing.assert_array_equal(b.position, -f.position)


# --- properties --------------------------------------------------------------------------------

distances = st.floats(1e-3, 5.0).flatmap(lambda d: st.sampled_from([d, -d]))
limits = st.floats(0.5, 50.0)


@settings(max_examples=60, deadline=None)
@given(d=distances, a=limits, v=st.floats(0.2, 20.0))
def test_trapezoid_properties(d, a, v):
    period = 1e-3
    p = trapezoid(d, a, v, period)
    assert p.final == d and p.position[0] == 0.0
    duration = (v / a + abs(d) / v) if v * v <= a * abs(d) else 2 * math.sqrt(abs(d) / a)
    assert -1e-9 < p.duration - duration < period + 1e-12
    assert np.all(np.abs(p.velocity) <= v)
    assert np.all(np.abs(differences(p.position, 2, period)) <= a * (1 + 1e-9) + rounding(abs(d), 2, period))
    assert np.all(np.diff(p.position) * np.sign(d) >= 0)


@settings(max_examples=60, deadline=None)
@given(d=distances, a=limits, v=st.floats(0.2, 20.0), j=st.floats(1.0, 2000.0))
def test_s_curve_properties(d, a, v, j):
    check_s_curve(d, a, v, j, 1e-3)


# --- bad input ---------------------------------------------------------------------------------

@pytest.mark.parametrize("call, key", [
    (lambda: trapezoid(1.0, 0.0, 1.0, 1e-3), "acceleration"),
    (lambda: trapezoid(1.0, 1.0, -2.0, 1e-3), "speed"),
    (lambda: trapezoid(float("nan"), 1.0, 1.0, 1e-3), "distance"),
    (lambda: trapezoid(1.0, 1.0, 1.0, 0.0), "period"),
    (lambda: s_curve(1.0, 1.0, 1.0, 0.0, 1e-3), "jerk"),
    (lambda: s_curve(1.0, float("inf"), 1.0, 1.0, 1e-3), "acceleration"),
    (lambda: half_sine(1.0, 1e-3), "rise_time"),
    (lambda: half_sine(1.0, 1e-3, rise_time=1.0, frequency=1.0), "rise_time"),
    (lambda: half_sine(1.0, 1e-3, frequency=-1.0), "frequency"),
    (lambda: half_sine(1.0, 1e-3, rise_time=1.0, duration=0.5), "duration"),
    (lambda: step(1.0, 1e-3, -1.0), "duration"),
    (lambda: trapezoid(1.0, 1.0, 1.0, 1e-12), "period"),          # from the core: too many samples
])
def test_bad_input_names_the_argument(call, key):
    with pytest.raises(axislab.InputError) as e:
        call()
    assert e.value.key == key and isinstance(e.value, ValueError)


def test_core_errors_name_the_argument():
    with pytest.raises(ValueError, match="^speed = 0: expected"):
        _core.profile_trapezoid(1.0, 1.0, 0.0, 1e-3)
    with pytest.raises(ValueError, match="^samples = 0"):
        _core.profile_half_sine(1.0, 1.0, 1e-3, 0)


def test_figures_draw_position_and_velocity(oei):
    with unmanaged():   # bare figures: none is kept by pyplot
        fig = oei.figures()["profile"]
        assert oei.plot() and all(f.axes for f in oei.plot())
    assert [a.get_ylabel() for a in fig.axes] == ["position", "velocity"]
    assert len(fig.axes[0].lines[0].get_xdata()) == len(oei.time)


@pytest.mark.parametrize("make,key", [
    (lambda: step(1.0, 1e-3, 1e300), "duration"),
    (lambda: step(1.0, 1e-300, 1.0), "duration"),
    (lambda: step(1.0, 1e-3, 10**400), "duration"),
    (lambda: half_sine(1.0, 1e-3, rise_time=1e300), "duration"),
    (lambda: half_sine(1.0, 1e-300, frequency=1.0), "duration"),
    (lambda: trapezoid(1.0, 2.0, 1e-12, 1e-3), "period"),
    (lambda: trapezoid(1e300, 2.0, 1.0, 1e-3), "period"),
    (lambda: s_curve(1.0, 2.0, 1.0, 1e-12, 1e-3), "period"),
    (lambda: trapezoid(float("nan"), 2.0, 1.0, 1e-3), "distance"),
    (lambda: shape(step(1.0, 1e-4, 0.1), zv(1e-6)), "shaper"),
    (lambda: shape("move", zv(5.0)), "profile"),
])
def test_moves_beyond_the_budget_or_bad_are_refused_before_they_run(make, key):
    # MAX_SAMPLES (10 million) is checked against the closed-form duration before the core allocates.
    with pytest.raises(InputError) as e:
        make()
    assert e.value.key == key
