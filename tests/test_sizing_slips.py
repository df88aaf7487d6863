"""Slips in ch. 2 of Pasch (1984) that docs/sizing.md documents: eq 5's "r = r*" and Fig 8's "Eq. (7)".

References are eq 1 and eq 20 written out here, not the code under test.
"""

import math

import numpy as np
import pytest

from axislab import sizing as sz


def test_eq5_is_eq1_at_r_prime_not_at_r_star():
    # Eq 5, a_max = (T/sqrt(J))/(2 sqrt(M)), is eq 1, a = T/(J/r + M r), at r = r' = sqrt(J/M) (r* = 1);
    # the thesis writes "from Eq. (1) with r = r*".
    T, J, M = 14.7, 2.0e-4, 27.2
    rp = math.sqrt(J / M)
    a5 = (T / math.sqrt(J)) / (2 * math.sqrt(M))
    assert T / (J / rp + M * rp) == pytest.approx(a5, rel=1e-14)
    assert sz.max_acceleration(T, J, M) == pytest.approx(a5, rel=1e-14)
    # r' is the maximum of eq 1 over a dense grid; "r = r*" read literally (r* = 1 used as r in m/rad)
    # gives a thousandth of it.
    r = np.geomspace(rp / 100, rp * 100, 200001)
    a = T / (J / r + M * r)
    assert r[np.argmax(a)] == pytest.approx(rp, rel=1e-4)
    assert T / (J / 1.0 + M * 1.0) / a5 == pytest.approx(2 * rp / (1 + rp ** 2), rel=1e-12)
    assert T / (J / 1.0 + M * 1.0) / a5 < 6e-3


def test_fig8_slope_is_eq20_not_eq7():
    # Fig 8's text: a bigger motor helps only if its torque grows by more than (a/r) times its inertia:
    # eq 20, T = a J_m / r + a (J_s/r + M r), whose slope in J_m is a/r. Eq 7 (V sqrt(M) = w sqrt(J))
    # holds no torque.
    a, r, M, Js = 2.5 * 9.80665, 0.04 / (2 * math.pi), 27.2, 9.86e-5
    J1, J2 = 1.0e-3, 1.5e-3
    T1, T2 = (sz.torque_for_fixed_ratio(a, J, r, M, Js) for J in (J1, J2))
    assert (T2 - T1) / (J2 - J1) == pytest.approx(a / r, rel=1e-12)
    assert T1 == pytest.approx(a * J1 / r + a * (Js / r + M * r), rel=1e-14)
    # A motor change whose torque grows by less than (a/r) ΔJ_m loses acceleration, by more gains it.
    for extra, better in ((0.9, False), (1.1, True)):
        T2b = T1 + extra * a / r * (J2 - J1)
        assert (sz.acceleration_for_fixed_ratio(T2b, J2, r, M, Js) > a) is better
    # Eq 7 is a speed relation only: V_max = w_max sqrt(J/M), the same for any torque.
    assert sz.optimal_top_speed(600.0, J1, M) == pytest.approx(600.0 * math.sqrt(J1 / M), rel=1e-14)
