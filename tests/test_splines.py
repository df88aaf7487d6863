"""Property tests of the slave's splines (Seethaler 1993, eq 3.9, eq 3.11, appendix 2)."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import simpson

from axislab import _core

M, DT = 32, 0.016
samples = st.lists(st.floats(-5000, 5000, allow_nan=False), min_size=2, max_size=20)


def interp(x, spline="constant_acceleration", amax=float("inf"), avg=2):
    return _core.interpolate(np.asarray(x, float), M, DT, spline, amax, avg)


@settings(max_examples=200, deadline=None)
@given(samples, st.sampled_from(["constant_acceleration", "constant_jerk"]))
def test_splines_pass_through_their_knots(x, spline):
    p, v = interp(x, spline)
    assert len(p) == (len(x) - 1) * M + 1
    assert np.allclose(p[::M], x, atol=1e-9)
    assert np.all(np.isfinite(p)) and np.all(np.isfinite(v))


@settings(max_examples=200, deadline=None)
@given(samples)
def test_constant_jerk_velocity_is_continuous(x):
    # One-sided slopes either side of a knot differ by O(ΔT) for the constant-jerk spline (A2.5); the
    # constant-acceleration spline jumps by a quarter of the second difference of the velocities.
    p, _ = interp(x, "constant_jerk")
    T = DT / M
    xs = np.asarray(x)
    inc = np.diff(np.r_[xs[0], xs, xs[-1], xs[-1]])
    bound = 4 * np.max(np.abs(np.diff(inc, 2)), initial=0) / M + 1e-9
    for k in range(1, len(x) - 1):
        left = (p[k * M] - p[k * M - 1]) / T * DT
        right = (p[k * M + 1] - p[k * M]) / T * DT
        assert abs(right - left) <= bound


def test_constant_acceleration_spline_does_jump_at_a_reversal():
    # The contrast that makes the property above meaningful: eq 3.9 at the corner of sample.m.
    x = 533.0 * np.array([2, 3, 4, 5, 6, 5, 4, 3])
    p, _ = interp(x)
    T = DT / M
    k = 3 * M
    jump = ((p[k + 1] - p[k]) - (p[k] - p[k - 1])) / T * DT
    assert abs(jump) > 200  # BLU per master period


@settings(max_examples=200, deadline=None)
@given(samples)
def test_constant_jerk_mean_velocity_is_the_master_increment(x):
    # A2.7: the unclamped spline's velocity A2.4 averages to V_i over each master period.
    _, v = interp(x, "constant_jerk")
    for i in range(len(x) - 1):
        seg = v[i * M:(i + 1) * M + 1] * DT
        mean = simpson(seg, dx=1.0 / M)  # exact for the quadratic A2.4
        assert abs(mean - (x[i + 1] - x[i])) <= 1e-9 * (1 + np.max(np.abs(seg)))


@settings(max_examples=100, deadline=None)
@given(samples, st.sampled_from([2, 4]))
def test_velocity_spline_eq_3_11_is_linear_between_averaged_knots(x, avg):
    _, v = interp(x, avg=avg)
    xs = np.asarray(x)
    q, h = len(xs), avg // 2
    knot = lambda i: xs[min(max(i, 0), q - 1)]
    for j in range(q):
        vb = np.mean([knot(i + 1) - knot(i) for i in range(j - h, j + h)]) / DT
        assert abs(v[j * M] - vb) <= 1e-9 * (1 + abs(vb))
    # linear in between
    for i in range(q - 1):
        seg = v[i * M:(i + 1) * M + 1]
        assert np.allclose(np.diff(seg, 2), 0, atol=1e-6 * (1 + np.max(np.abs(seg))))


def test_clamped_jerk_velocity_stays_within_the_acceleration_limit():
    # A2.11-A2.19: with the clamp the velocity reference's slope at the period ends is at most amax.
    x = 533.0 * np.array([2, 3, 4, 5, 6, 5, 4, 3, 2])
    amax = 1.96e6
    _, v = interp(x, "constant_jerk", amax)
    T = DT / M
    for i in range(len(x) - 1):
        seg = v[i * M:(i + 1) * M + 1]
        start, end = (seg[1] - seg[0]) / T, (seg[-1] - seg[-2]) / T
        assert min(abs(start), abs(end)) <= amax * 1.05
