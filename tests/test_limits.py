"""Circular-interpolation limits (eqs 4.2-4.8, Fig 4.13) and reversal sample counts (eqs 3.16-3.19) of
Seethaler (1993)."""

import math

import pytest

from axislab.contour import circle_limits, reversal_samples
from axislab.contour.limits import spline_radial_error_coefficient
from axislab.exceptions import InputError


def test_critical_point_section_4_2_2(thesis_axis):
    # "The two constraints meet at r_crit = 5900 BLU and f_crit = 2.9 Hz" for Δt = 16 ms, ΔT = 0.5 ms.
    lim = circle_limits(thesis_axis, master_period=16e-3, slave_period=0.5e-3)
    assert lim.r_crit == pytest.approx(5900, rel=0.02)
    assert lim.f_crit == pytest.approx(2.9, rel=0.02)
    # At the critical point the spline and current constraints agree.
    assert lim.spline_frequency(lim.r_crit) == pytest.approx(lim.current_frequency(lim.r_crit), rel=1e-9)
    assert lim.binding(0.5 * lim.r_crit) == "spline"
    assert lim.binding(1.5 * lim.r_crit) == "current"


def test_pottier_constant_eq_4_2():
    # eq 4.2: ψ = (42.6667/r)^(1/4) for 1 BLU of spline error, i.e. radial error = (3/128) r ψ⁴.
    assert 1 / spline_radial_error_coefficient(32) == pytest.approx(128 / 3, rel=1e-3)


def test_table_4_6_circle_exceeds_speed_and_current(thesis_axis):
    lim = circle_limits(thesis_axis, master_period=16e-3, slave_period=0.5e-3)
    assert lim.current_frequency(8000) < 3.0 and lim.speed_frequency(8000) < 3.0  # Table 4.6
    assert lim.max_frequency(5000) > 3.0 * 0.99 or lim.binding(5000) == "spline"  # Table 4.5 inside


def test_reversal_samples_eq_3_18_3_19(thesis_axis):
    v = 1000 * 2 * math.pi / 60 * 636.6198            # 1000 RPM in BLU/s
    r = reversal_samples(thesis_axis, v, 0.0, 0.5e-3)
    a = 10 * 0.2967 * 636.6198 / 0.9636e-3             # eq 3.6
    assert r.time == pytest.approx(v / a)               # eq 3.16
    assert r.distance == pytest.approx(v**2 / (2 * a))  # eq 3.17
    assert r.decel_samples == pytest.approx(v**2 / (2 * v * a * 0.5e-3))   # eq 3.18: 34.0
    assert r.decel_samples > 32                         # more than one 16 ms master period
    assert reversal_samples(thesis_axis, 0.0, v, 0.5e-3).accel_samples == pytest.approx(r.decel_samples)


def test_limits_reject_a_master_period_that_is_not_a_multiple(thesis_axis):
    with pytest.raises(InputError, match="whole multiple"):
        circle_limits(thesis_axis, master_period=16.1e-3, slave_period=0.5e-3)
