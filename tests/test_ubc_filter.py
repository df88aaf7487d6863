"""The slave filter designed from the motor data (Seethaler 1993, eqs 3.20-3.27, Table 4.4) and
its ramp following error (eq 3.8, eqs A1.1-A1.5)."""

import control
import numpy as np
import pytest

from axislab.contour import UbcFilter, design_filter
from axislab.design.ubc_filter import ramp_lag_from_loop
from axislab.exceptions import InputError


def test_table_4_4_within_one_percent(thesis_filter):
    # Table 4.4: Kp = 34.1333, A = 0.9, B = -0.333, ωn = 666.67 rad/s, for ζ = 1, φss = 3 ms, ΔT = 0.5 ms.
    f = thesis_filter
    assert f.Kp == pytest.approx(34.1333, rel=0.01)
    assert f.A == pytest.approx(0.9, rel=0.01)
    assert f.B == pytest.approx(-0.333, rel=0.01)
    assert f.omega_n == pytest.approx(666.67, rel=0.01)
    # eq 3.20: a cancels the velocity loop, a = 1/τ1.
    assert f.a == pytest.approx(13.6136 * 0.2967 * 0.047 / 0.9636e-3, rel=1e-12)


def test_table_4_4_kp_follows_from_param_m_constants(thesis_axis):
    # param.m derives Ka from Kss/τ = 2000 RPM/10 V over 5 ms and Kd = 10 V / 2048: then eq 3.25 gives
    # exactly Table 4.4's 34.1333 (= 1024/30); Table 4.2's rounded constants give 33.99.
    import dataclasses
    kss, tau, je, kt = 2000 * 2 * np.pi / 60 / 10, 5e-3, 0.9636e-3, 0.2967
    ax = dataclasses.replace(thesis_axis, amplifier_gain=kss / tau * je / kt, tach_gain=1 / kss,
                             encoder_gain=4000 / (2 * np.pi), dac_gain=10 / 2048)
    f = design_filter(ax, zeta=1.0, phase_lag=3e-3, slave_period=0.5e-3)
    assert f.Kp == pytest.approx(1024 / 30, rel=1e-9)


def test_ramp_lag_eq_3_8_is_the_design_lag(thesis_axis, thesis_filter):
    # With a = 1/τ1, eq 3.8 equals eq 3.24: the design's 3 ms.
    assert thesis_filter.ramp_lag(thesis_axis) == pytest.approx(3e-3, rel=1e-12)


def test_ramp_lag_z_domain_a1_5_cross_check(thesis_axis, thesis_filter):
    # A1.5 from the ZOH loop of A1.1, checked against python-control's c2d of the same loop, and within a
    # few percent of the continuous eq 3.8 ("it yields the same numerical values").
    z = thesis_filter.ramp_lag_z(thesis_axis)
    assert z == pytest.approx(ramp_lag_from_loop(thesis_filter, thesis_axis), rel=1e-9)
    assert z == pytest.approx(3e-3, rel=0.05)


def test_ramp_lag_z_matches_a_simulated_ramp(thesis_axis, thesis_filter):
    # Independent: python-control's forced response of the closed discrete loop to a ramp.
    L = thesis_filter.loop_transfer_function(thesis_axis)
    E = control.feedback(1, L)
    t = np.arange(2000) * 0.5e-3
    v = 10_000.0
    _, e = control.forced_response(E, t, v * t)
    assert e[-1] / v == pytest.approx(thesis_filter.ramp_lag_z(thesis_axis), rel=1e-6)


@pytest.mark.parametrize("method", ["forward_difference", "tustin"])
def test_from_discrete_inverts_the_design(thesis_axis, method):
    f = design_filter(thesis_axis, zeta=0.8, phase_lag=4e-3, slave_period=0.5e-3, method=method)
    g = UbcFilter.from_discrete(thesis_axis, f.Kp, f.A, f.B, 0.5e-3, method)
    assert (g.K, g.a, g.b) == pytest.approx((f.K, f.a, f.b), rel=1e-9)
    assert g.zeta == pytest.approx(0.8, rel=1e-9)


def test_tustin_maps_the_continuous_pole_and_zero(thesis_axis):
    f = design_filter(thesis_axis, zeta=1.0, phase_lag=3e-3, slave_period=0.5e-3, method="tustin")
    cont = control.tf([f.K, f.K * f.a], [1, f.b])
    d = control.c2d(cont, 0.5e-3, "tustin")
    assert np.ravel(d.num[0][0]) == pytest.approx([f.Kp, -f.Kp * f.A], rel=1e-9)
    assert np.ravel(d.den[0][0]) == pytest.approx([1, f.B], rel=1e-9)


@pytest.mark.parametrize("kw", [dict(zeta=0), dict(phase_lag=-1e-3), dict(slave_period=float("nan"))])
def test_bad_design_input(thesis_axis, kw):
    args = dict(zeta=1.0, phase_lag=3e-3, slave_period=0.5e-3) | kw
    with pytest.raises(InputError):
        design_filter(thesis_axis, **args)
