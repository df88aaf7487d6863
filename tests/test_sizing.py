"""Actuator and transmission choice (Pasch 1984, ch. 2; Pasch (1984), eqs 1-27).

Reference values come from the seed's equations evaluated here by hand, from closed forms derived
independently in this file (the bang-coast-bang move, eq 10 written out), or from scipy's optimisers;
never from the code under test.
"""

import dataclasses
import itertools
import json
import math
import pathlib

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar

from axislab import sizing as sz
from axislab.exceptions import InputError
from axislab.plot import unmanaged
from axislab.results import has_unit_suffix, jsonable, names_a_quantity
from axislab.sizing import charts

G = 9.80665
RPM = 2 * math.pi / 60
M_THESIS = 60 * 0.45359237          # "weight 60lbs" (section 3.2)
EXAMPLE = pathlib.Path(__file__).resolve().parent.parent / "examples" / "mit-robot-axis.toml"


@pytest.fixture(autouse=True)
def bare_figures():
    """Figures drawn here are not kept by pyplot (which another test file may have imported)."""
    with unmanaged():
        yield


def argmax_log(f, lo, hi):
    """scipy's bounded maximisation of f over r in [lo, hi], in log r for conditioning."""
    res = minimize_scalar(lambda x: -f(math.exp(x)), bounds=(math.log(lo), math.log(hi)), method="bounded",
                          options={"xatol": 1e-12})
    return math.exp(res.x)


def eq10(T, J, M, r, tau=0.0, b=0.0, F=0.0, B=0.0, V=0.0):
    """Eq 10 written out, independently of the package."""
    return ((T - tau) - (b / r + B * r) * V - F * r) / (J / r + M * r)


def trapezoid_time(a, v, d):
    """Bang-coast-bang from first principles: ramps of v/a covering v²/(2a) each, then a coast."""
    t_ramp, d_ramp = v / a, v * v / (2 * a)
    if 2 * d_ramp > d:                 # never reaches v: two ramps of sqrt(d/a) each
        return 2 * math.sqrt(d / a)
    return 2 * t_ramp + (d - 2 * d_ramp) / v


# --- eqs 1-9 ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("T,J,M", [(14.7, 2.0e-4, 27.2), (0.129, 1.03e-6, 3.0), (54.0, 1.23e-3, 100.0)])
def test_eq2_maximises_eq1_and_eq5(T, J, M):
    rp = sz.optimal_ratio(J, M)
    assert rp == pytest.approx(math.sqrt(J / M), rel=1e-14)                               # eq 2
    r_num = argmax_log(lambda r: T / (J / r + M * r), rp / 100, rp * 100)
    assert r_num == pytest.approx(rp, rel=1e-6)                                            # scipy on eq 1
    assert sz.peak_acceleration(T, J, M, rp) == pytest.approx(T / (2 * math.sqrt(J * M)), rel=1e-14)  # eq 5
    assert sz.max_acceleration(T, J, M) == pytest.approx(T / (2 * math.sqrt(J * M)), rel=1e-14)
    # Impedance matched: J/r' = M r'.
    assert J / rp == pytest.approx(M * rp, rel=1e-14)


def test_a_star_closed_form_and_flat_band():
    T, J, M = 14.7, 2.0e-4, 27.2
    rs = np.geomspace(0.05, 20, 201)
    a = sz.peak_acceleration(T, J, M, rs * math.sqrt(J / M)) / (T / (2 * math.sqrt(J * M)))   # eqs 1, 3-5
    np.testing.assert_allclose(sz.dimensionless_acceleration(rs), a, rtol=1e-13)
    np.testing.assert_allclose(a, 2 / (rs + 1 / rs), rtol=1e-13)
    # The 95 % band of Fig 2 from the closed form, by root finding on each side of r* = 1.
    f = lambda x: 2 / (x + 1 / x) - 0.95  # noqa: E731
    lo, hi = brentq(f, 0.1, 1.0, xtol=1e-15), brentq(f, 1.0, 10.0, xtol=1e-15)
    assert (lo, hi) == pytest.approx(sz.ratio_band(0.95), rel=1e-12)
    assert lo == pytest.approx(0.7239, abs=1e-4) and hi == pytest.approx(1.3813, abs=1e-4)
    assert lo * hi == pytest.approx(1.0, rel=1e-12)
    inside = np.linspace(lo, hi, 50)[1:-1]
    assert np.all(sz.dimensionless_acceleration(inside) >= 0.95)
    assert sz.dimensionless_acceleration(0.99 * lo) < 0.95 and sz.dimensionless_acceleration(1.01 * hi) < 0.95
    # "a* decreases markedly with larger decreases in r*": at r* = 0.4, a* = 0.69.
    assert sz.dimensionless_acceleration(0.4) == pytest.approx(2 / (0.4 + 2.5))


def test_eq6_eq7_eq8_eq9():
    T, Jm, M = 14.7, 2.0e-4, 27.2
    # eq 6: T/sqrt(Jm) = 2 a_max sqrt(M).
    assert sz.figure_of_merit(T, Jm) == pytest.approx(2 * sz.max_acceleration(T, Jm, M) * math.sqrt(M))
    # eq 7: V_max sqrt(M) = w_max sqrt(J).
    assert sz.optimal_top_speed(628.3, Jm, M) * math.sqrt(M) == pytest.approx(628.3 * math.sqrt(Jm))
    for js in (0.0, 0.3 * Jm, Jm, 4 * Jm):
        # eq 8: r* = r sqrt(M) / sqrt(Jm + Js)
        assert sz.dimensionless_ratio(0.003, M, Jm, js) == pytest.approx(0.003 * math.sqrt(M / (Jm + js)))
        # eq 9: 2 a_max sqrt(M Jm)/T with the re-optimised ratio for J = Jm + Js.
        a_max = T / (2 * math.sqrt((Jm + js) * M))
        assert sz.transmission_inertia_factor(js / Jm) == pytest.approx(2 * a_max * math.sqrt(M * Jm) / T)
        assert 2 * a_max * math.sqrt(M * Jm) / T == pytest.approx(1 / math.sqrt(1 + js / Jm))


@pytest.mark.parametrize("mu", [0.0, 0.25, 1.0, 3.0])
def test_fig5_payload(mu):
    T, J, Mc = 5.0, 1e-4, 10.0
    rc = math.sqrt(J / Mc)
    a_c = T / (2 * math.sqrt(J * Mc))
    for x in (0.2, 0.4, 1.0, 2.5):
        direct = T / (J / (x * rc) + Mc * (1 + mu) * x * rc) / a_c          # eq 1 with M = Mc + Mp
        assert sz.payload_acceleration(x, mu) == pytest.approx(direct, rel=1e-13)
    x_peak = argmax_log(lambda r: T / (J / r + Mc * (1 + mu) * r), rc / 100, rc * 100) / rc
    px, py = sz.payload_peak(mu)
    assert px == pytest.approx(x_peak, rel=1e-6)
    assert py == pytest.approx(sz.payload_acceleration(x_peak, mu), rel=1e-9)
    # Below r* = 0.4 the payload hardly matters (within 17 % for Mp/Mc = 1), as the thesis says.
    if mu == 1.0:
        assert sz.payload_acceleration(0.2, mu) / sz.payload_acceleration(0.2, 0) > 0.95


# --- eqs 10-14 -------------------------------------------------------------------------------------

LOSS_CASES = [
    dict(F=50.0),
    dict(B=20.0, V=2.0),
    dict(b=2e-3, V=2.0),                    # motor viscous load: Δ < 0, optimum above r'
    dict(tau=1.0, F=30.0, B=5.0, b=5e-4, V=1.5),
    dict(F=2000.0),                         # |Δ| > 1: the printed eq 13 is not even real
]


@pytest.mark.parametrize("kw", LOSS_CASES)
def test_eq13_corrected_against_numerical_maximum_of_eq10(kw):
    T, J, M = 10.0, 1e-4, 10.0
    rp = math.sqrt(J / M)
    r_num = argmax_log(lambda r: eq10(T, J, M, r, **kw), rp / 1000, rp * 1000)
    r = sz.optimal_ratio_with_losses(T, J, M, **kw)
    assert r == pytest.approx(r_num, rel=1e-6)
    # eq 12 by hand and the root of eq 11.
    V = kw.get("V", 0.0)
    delta = ((kw.get("B", 0) * V + kw.get("F", 0)) * math.sqrt(J / M) - kw.get("b", 0) * V * math.sqrt(M / J)) \
        / (T - kw.get("tau", 0))
    assert sz.loss_parameter(T, J, M, **kw) == pytest.approx(delta, rel=1e-12)
    g = r / rp
    assert g * g + 2 * g * delta - 1 == pytest.approx(0, abs=1e-12)                       # eq 11
    assert g == pytest.approx(math.sqrt(1 + delta ** 2) - delta, rel=1e-12)               # eq 13 corrected
    # The printed eq 13, sqrt(1 - Δ²) - Δ, does not solve eq 11 and misses the optimum.
    if abs(delta) < 1:
        printed = math.sqrt(1 - delta ** 2) - delta
        assert abs(printed ** 2 + 2 * printed * delta - 1) > 1e-4
        assert abs(printed * rp - r_num) / r_num > 1e-4
    else:
        assert 1 - delta ** 2 < 0


def test_eq13_no_losses_and_large_delta_precision():
    assert sz.optimal_ratio_star_with_losses(0.0) == 1.0
    d = 1e8
    # The positive root for large Δ is ~ 1/(2Δ); the naive difference would give 0.
    assert sz.optimal_ratio_star_with_losses(d) == pytest.approx(1 / (2 * d), rel=1e-12)
    with pytest.raises(InputError, match="tau"):
        sz.loss_parameter(1.0, 1e-4, 1.0, tau=1.0)


@pytest.mark.parametrize("case", [1, 2, 3, 4])
def test_eq14_against_eq10_for_fig6_cases(case):
    A, Bb, C = sz.FIG6_CASES[case]
    T, J, M, V = 10.0, 1e-4, 10.0, 1.0
    rp = math.sqrt(J / M)
    # Physical loads giving the case's Ā, B̄, C̄ (definitions under eq 14).
    tau, F, b = A * T, Bb * T / rp, C * T * rp / V
    assert sz.impedance_parameters(T, J, M, tau=tau, F=F, b=b, V=V) == pytest.approx((A, Bb, C), abs=1e-14)
    a_max = T / (2 * math.sqrt(J * M))
    for x in (0.3, 0.7, 1.0, 1.6, 3.0):
        ref = eq10(T, J, M, x * rp, tau=tau, F=F, b=b, V=V) / a_max
        assert sz.generalised_acceleration(x, A, Bb, C) == pytest.approx(ref, rel=1e-12, abs=1e-14)
    # The peak of eq 14 is at Γ with Δ = (B̄ - C̄)/(1 - Ā); r* = 1 loses little (Fig 6's remark).
    x_num = argmax_log(lambda x: sz.generalised_acceleration(x, A, Bb, C), 0.01, 100)
    d = (Bb - C) / (1 - A)
    assert x_num == pytest.approx(math.sqrt(1 + d * d) - d, rel=1e-6)
    peak = sz.generalised_acceleration(x_num, A, Bb, C)
    assert sz.generalised_acceleration(1.0, A, Bb, C) > 0.98 * peak
    # Every loaded case lowers the peak (cases 2-4 are 15 % loads).
    if case > 1:
        assert peak < 1.0


# --- eqs 15-20 -------------------------------------------------------------------------------------

def test_eqs17_to_19_motor_requirements():
    a, V, J, M, R, k = 24.5, 2.0, 2.0e-4, 27.2, 0.61, 0.88
    rp = math.sqrt(J / M)
    Tm, wm = 2 * a * math.sqrt(J * M), V / rp
    assert sz.torque_scale(a, J, M) == pytest.approx(Tm) and sz.speed_scale(V, J, M) == pytest.approx(wm)
    for x in (0.25, 0.5, 1.0, 2.0, 5.0):
        r = x * rp
        T = a * (J / r + M * r)                                     # eq 1
        w = V / r
        m = sz.motor_requirements(x)
        assert m.T_star == pytest.approx(T / Tm, rel=1e-13)           # eq 17
        assert m.w_star == pytest.approx(w / wm, rel=1e-13)
        assert m.Hp_star == pytest.approx(T * w / (Tm * wm), rel=1e-13)  # eq 18
        assert m.P_star == pytest.approx(R * (T / k) ** 2 / (R * (Tm / k) ** 2), rel=1e-13)  # eq 19
        assert m.P_star == pytest.approx(m.T_star ** 2, rel=1e-14)
        assert sz.required_torque(a, V, J, M, r) == pytest.approx(T, rel=1e-13)
    # "At r* = 1, power consumed is 2MaV"; "as r* approaches infinity, power consumed goes to MaV".
    assert sz.motor_requirements(1.0).Hp_star * Tm * wm == pytest.approx(2 * M * a * V)
    assert sz.motor_requirements(1e6).Hp_star * Tm * wm == pytest.approx(M * a * V, rel=1e-9)
    # T* is minimal at r* = 1.
    assert argmax_log(lambda x: -sz.motor_requirements(x).T_star, 0.01, 100) == pytest.approx(1, rel=1e-6)


def test_required_torque_inverts_eq10():
    kw = dict(tau=0.3, b=1e-3, F=40.0, B=8.0)
    T = sz.required_torque(20.0, 1.5, 1e-4, 10.0, 3e-3, **kw)
    assert eq10(T, 1e-4, 10.0, 3e-3, V=1.5, **kw) == pytest.approx(20.0, rel=1e-12)


def test_eq20_fixed_ratio():
    a, r, M, Js = 20.0, 0.01, 10.0, 1e-5
    c1, c2 = sz.fixed_ratio_coefficients(r, M, Js)
    assert (c1, c2) == pytest.approx((1 / r, Js / r + M * r))
    for Jm in (0.0, 1e-5, 1e-4, 1e-3):
        T = a * ((Jm + Js) / r + M * r)                             # eq 1 with J = Jm + Js
        assert sz.torque_for_fixed_ratio(a, Jm, r, M, Js) == pytest.approx(T, rel=1e-13)
        if Jm:
            assert sz.acceleration_for_fixed_ratio(T, Jm, r, M, Js) == pytest.approx(a, rel=1e-13)
    # Linear in Jm with slope a/r (Fig 8).
    t0, t1 = sz.torque_for_fixed_ratio(a, 0.0, r, M, Js), sz.torque_for_fixed_ratio(a, 1e-3, r, M, Js)
    assert (t1 - t0) / 1e-3 == pytest.approx(a / r)


# --- eqs 21-27 -------------------------------------------------------------------------------------

MOTOR = (14.7, 2.0e-4, 27.2, 628.3)       # SGM7A-15A with the thesis's mass: T, J, M, w_max


@pytest.mark.parametrize("r,d", [(2e-3, 0.5), (3.2e-3, 0.5), (7e-3, 0.5), (3.2e-3, 0.05), (1e-2, 0.1), (3e-3, 2.0)])
def test_eq21_is_the_exact_bang_coast_bang_time(r, d):
    T, J, M, w = MOTOR
    a = T / (J / r + M * r)
    v = r * w
    ref = trapezoid_time(a, v, d)
    assert sz.move_time(T, J, M, r, d, w) == pytest.approx(ref, rel=1e-13)
    reaches = d >= v * v / a
    assert sz.reaches_top_speed(T, J, M, r, d, w) == reaches
    if reaches:
        assert sz.travel_time(T, J, M, r, d, w) == pytest.approx(ref, rel=1e-13)       # eq 21
    else:
        assert sz.travel_time(T, J, M, r, d, w) > ref     # eq 21 overestimates a triangular move


@pytest.mark.parametrize("d", [0.005, 0.02, 0.0291, 0.05, 0.5, 3.0, 30.0])
def test_eqs22_to_25_optimal_ratio_for_a_distance(d):
    T, J, M, w = MOTOR
    rp = math.sqrt(J / M)
    dm = 2 * w * w * J ** 1.5 / (T * math.sqrt(M))                 # eq 23
    assert sz.full_speed_distance(T, J, M, w) == pytest.approx(dm, rel=1e-13)
    # eq 23 is the accelerate-to-w_max-and-stop distance at r': v²/a_max.
    assert dm == pytest.approx((rp * w) ** 2 / (T / (2 * math.sqrt(J * M))), rel=1e-13)
    ds = d / dm
    # The true optimum of the exact move time, by scipy.
    r_num = argmax_log(lambda r: -trapezoid_time(T / (J / r + M * r), r * w, d), rp / 50, rp * 50)
    mv = sz.velocity_limited_move(T, J, M, d, w)
    assert mv.d_star == pytest.approx(ds, rel=1e-12)
    assert mv.r == pytest.approx(r_num, rel=1e-5)
    expected_rstar = ds ** (1 / 3) if ds >= 1 else 1.0                # eq 25
    assert mv.r_star == pytest.approx(expected_rstar, rel=1e-12)
    assert sz.optimal_ratio_star_for_distance(ds) == pytest.approx(expected_rstar, rel=1e-12)
    assert mv.reaches_top_speed == (ds >= 1)
    assert mv.travel_time == pytest.approx(trapezoid_time(T / (J / mv.r + M * mv.r), mv.r * w, d), rel=1e-12)
    if ds >= 1:
        r22 = (T * d / (2 * M * w * w)) ** (1 / 3)                      # eq 22
        assert sz.velocity_limited_ratio(T, d, M, w) == pytest.approx(r22, rel=1e-13)
        # eq 22 minimises eq 21 (scipy on eq 21 as printed).
        r21 = argmax_log(lambda r: -(w * (J + M * r * r) / T + d / (r * w)), rp / 50, rp * 50)
        assert r21 == pytest.approx(r22, rel=1e-5)
        assert mv.r / rp == pytest.approx(ds ** (1 / 3), rel=1e-12)
        # eq 27 = eq 21 at r_opt.
        t27 = J * w / T + 3 * (M * d * d / (4 * T * w)) ** (1 / 3)
        assert sz.optimal_move_time(T, J, M, d, w) == pytest.approx(t27, rel=1e-13)
        assert sz.travel_time(T, J, M, r22, d, w) == pytest.approx(t27, rel=1e-12)
        # eq 26 and t* = 1 + 3 (d*)^(2/3).
        assert mv.t_star == pytest.approx(t27 / (J * w / T), rel=1e-12)
        assert mv.t_star == pytest.approx(1 + 3 * ds ** (2 / 3), rel=1e-12)


def test_fig11_dimensionless_time():
    T, J, M, w = MOTOR
    rp, scale = math.sqrt(J / M), J * w / T
    dm = sz.full_speed_distance(T, J, M, w)
    for ds in (0.1, 0.7, 1.0, 3.0, 50.0):
        for x in (0.3, 1.0, 2.0, 4.0):
            ref = trapezoid_time(T / (J / (x * rp) + M * x * rp), x * rp * w, ds * dm) / scale   # eq 26
            assert sz.dimensionless_move_time(ds, x) == pytest.approx(ref, rel=1e-12)
    assert sz.time_scale(T, J, w) == pytest.approx(scale)


def test_fig12_region_boundary():
    # d* < 1 exactly where J w/T > (M d²/4)^(1/3) (T w)^(-1/3): the side of the line towards the ordinate.
    M, d = 27.2, 0.5
    k = (M * d * d / 4) ** (1 / 3)
    rng = np.random.default_rng(4)
    for _ in range(200):
        T, J, w = 10 ** rng.uniform(-1, 2), 10 ** rng.uniform(-6, -2), 10 ** rng.uniform(2, 3.2)
        ds = d / sz.full_speed_distance(T, J, M, w)
        above = J * w / T > k * (T * w) ** (-1 / 3)
        assert above == (ds < 1)


# --- catalogue and transmissions -------------------------------------------------------------------

def test_shipped_catalogue():
    cat = sz.load_catalogue()
    # 18 makers' motors and the four rows of Pasch's hybrid actuator (tests/test_sizing_hybrid.py)
    assert len(cat) == 22 and len(cat.skipped) == 7
    assert {s.model for s in cat.skipped} == {"AM8111", "AM8112", "AM8113", "AM8121", "AM8122", "AM8131",
                                              "RE 40 148877"}
    m = {x.name: x for x in cat}["Siemens 1FT7044-AK7"]
    assert (m.peak_torque, m.continuous_torque, m.rotor_inertia) == (23.0, 5.0, 5.43e-4)
    assert m.max_speed == pytest.approx(9000 * RPM) and m.rated_speed == pytest.approx(6000 * RPM)
    assert (m.torque_constant, m.resistance) == (0.88, 0.61)
    assert "configuration manual" in m.source
    ubc = {x.name: x for x in cat}["Inertial Motors UBC experimental axis motor"]
    assert ubc.continuous_torque is None and ubc.rotor_inertia == 0.9636e-3
    with pytest.raises(InputError, match="max_speed_rpm"):
        sz.load_catalogue(None, skip_incomplete=False)


HEADER = "manufacturer,model,family,rated_torque_Nm,peak_torque_Nm,rotor_inertia_kgm2,max_speed_rpm,"


def test_user_csv_round_trip_with_curve(tmp_path):
    p = tmp_path / "mine.csv"
    p.write_text("# my motors\n" + HEADER + "torque_constant_NmA,resistance_ohm,curve_speed_rpm,curve_torque_Nm\n"
                 "Acme,X1,test,1.0,3.0,1e-5,3000,0.1,1.5,0;1000;3000,3.0;3.0;1.5\n"
                 "Acme,X2,test,,2.0,2e-5,4000,,,,\n")
    cat = sz.load_catalogue(p)
    x1, x2 = cat
    assert x1.name == "Acme X1" and x1.max_speed == pytest.approx(3000 * RPM)
    assert x1.curve_speed == pytest.approx((0, 1000 * RPM, 3000 * RPM)) and x1.curve_torque == (3.0, 3.0, 1.5)
    # Linear between points; the torque for a move up to 2000 rpm is the curve's value there (2.25).
    assert x1.peak_torque_at(500 * RPM) == pytest.approx(3.0)
    assert x1.peak_torque_at(2000 * RPM) == pytest.approx(2.25)
    assert x2.continuous_torque is None and x2.torque_constant is None and x2.curve_speed is None
    assert x2.peak_torque_at(3000 * RPM) == 2.0


def test_catalogue_write_read_round_trip(tmp_path):
    cat = sz.load_catalogue()
    curved = sz.Motor("c", "f", 3.0, 1.0, 1e-5, 3000 * RPM, 0.1, 1.5, "mine", None, 2.0,
                      (0.0, 1000 * RPM, 3000 * RPM), (3.0, 3.0, 1.5))
    motors = list(cat) + [curved]
    again = sz.load_catalogue(sz.write_catalogue(motors, tmp_path / "copy.csv", comment="round trip"))
    assert len(again) == len(motors)
    for a, b in zip(motors, again):
        for f in ("name", "family", "source", "continuous_torque", "peak_torque", "rotor_inertia",
                  "torque_constant", "resistance", "rated_current", "curve_torque"):
            assert getattr(a, f) == getattr(b, f), f
        for f in ("max_speed", "rated_speed", "curve_speed"):
            x, y = getattr(a, f), getattr(b, f)
            assert (x is None and y is None) or np.allclose(x, y, rtol=1e-15, atol=0), f


def test_curve_lowers_the_acceleration_in_a_ranking(tmp_path):
    p = tmp_path / "c.csv"
    p.write_text(HEADER + "curve_speed_rpm,curve_torque_Nm\n"
                 "A,flat,f,,10,1e-4,6000,,\nA,drooping,f,,10,1e-4,6000,0;6000,10;5\n")
    spec = sz.SizingSpec(sz.Load(10.0), sz.Move(0.5, acceleration=20.0, speed=1.0))
    opts = sz.ratio_options([0.003])
    res = {r.motor.name: r for r in sz.rank_motors(sz.load_catalogue(p), spec, opts)}
    w = 1.0 / 0.003
    t_av = 10 - 5 * w / (6000 * RPM)          # the curve at the move's top motor speed
    J, M, r = 1e-4, 10.0, 0.003
    assert res["A drooping"].acceleration == pytest.approx(t_av / (J / r + M * r), rel=1e-12)
    assert res["A flat"].acceleration == pytest.approx(10 / (J / r + M * r), rel=1e-12)


@pytest.mark.parametrize("row,where", [
    ("A,B,f,1,0,1e-5,3000", "peak_torque_Nm"),           # zero torque
    ("A,B,f,1,-2,1e-5,3000", "peak_torque_Nm"),
    ("A,B,f,1,2,abc,3000", "rotor_inertia_kgm2"),
    ("A,B,f,1,2,1e-5,", "max_speed_rpm"),                # missing required value
    ("A,,f,1,2,1e-5,3000", "model"),
    ("A,B,f,1,2,1e-5", ":3"),                            # wrong field count
])
def test_bad_csv_names_file_line_and_column(tmp_path, row, where):
    p = tmp_path / "bad.csv"
    p.write_text("# comment\n" + HEADER.rstrip(",") + "\n" + row + "\n")
    with pytest.raises(InputError) as e:
        sz.load_catalogue(p)
    assert str(p) in e.value.key and ":3" in e.value.key and where in e.value.key


def test_bad_csv_header(tmp_path):
    p = tmp_path / "h.csv"
    p.write_text("model,peak_torque_Nm,rotor_inertia_kgm2,max_sped_rpm\nX,1,1e-5,3000\n")
    with pytest.raises(InputError, match="column 4"):
        sz.load_catalogue(p)
    p.write_text("model,peak_torque_Nm,rotor_inertia_kgm2\nX,1,1e-5\n")
    with pytest.raises(InputError, match="max_speed_rpm"):
        sz.load_catalogue(p)
    p.write_text("model,peak_torque_Nm,rotor_inertia_kgm2,max_speed_rpm,curve_speed_rpm,curve_torque_Nm\n"
                 "X,1,1e-5,3000,0;100,1\n")
    with pytest.raises(InputError, match="curve_torque_Nm"):
        sz.load_catalogue(p)
    with pytest.raises(InputError, match="catalogue"):
        sz.load_catalogue(tmp_path / "missing.csv")


def test_transmission_options_and_best_available_ratio():
    leads = [0.005, 0.01, 0.016, 0.02, 0.025, 0.032, 0.04]
    opts = sz.ball_screw_options(leads, [1e-5] * 7)
    assert [o.ratio for o in opts] == pytest.approx([p / (2 * math.pi) for p in leads])
    assert sz.belt_options([0.02])[0].ratio == 0.02
    T, J, M, d, w = 14.7, 2.0e-4, 27.2, 0.5, 628.3
    # Brute force with the independent formulas.
    acc = [T / ((J + 1e-5) / o.ratio + M * o.ratio) for o in opts]
    times = [trapezoid_time(a, o.ratio * w, d) for a, o in zip(acc, opts)]
    ch = sz.best_available_ratio(opts, J, M, T=T)
    assert ch.index == int(np.argmax(acc)) and ch.acceleration == pytest.approx(max(acc))
    rs = opts[ch.index].ratio * math.sqrt(M / (J + 1e-5))
    assert ch.r_star == pytest.approx(rs) and ch.penalty == pytest.approx(1 - 2 / (rs + 1 / rs))
    ch = sz.best_available_ratio(opts, J, M, T=T, d=d, w_max=w)
    assert ch.index == int(np.argmin(times)) and ch.move_time == pytest.approx(min(times))
    assert sz.best_available_ratio(leads, J, M).criterion == "a_star"
    with pytest.raises(InputError):
        sz.ball_screw_options([0.01, -0.02])


# --- checks and ranking ----------------------------------------------------------------------------

def thesis_spec(acc_g=2.5, **kw):
    return sz.SizingSpec(sz.Load(M_THESIS), sz.Move(0.5, acceleration=acc_g * G, speed=2.0, dwell=0.2), **kw)


def test_checks_by_hand_for_one_motor():
    cat = {m.name: m for m in sz.load_catalogue()}
    m = cat["Siemens 1FT7044-AK7"]
    lead, Js = 0.025, 2.41e-4
    r = lead / (2 * math.pi)
    res = sz.check_motor(m, thesis_spec(), r, transmission_inertia=Js)
    a, v, d, M = 2.5 * G, 2.0, 0.5, M_THESIS
    J = m.rotor_inertia + Js
    T = a * (J / r + M * r)                                   # eq 1
    ta, tc = v / a, (d - v * v / a) / v                       # the trapezoid (Fig 9)
    cycle = 2 * ta + tc + 0.2
    rms = math.sqrt(2 * ta * T * T / cycle)                   # ±T on the ramps, 0 while coasting and at rest
    assert res.check("peak_torque").required == pytest.approx(T, rel=1e-12)
    assert res.check("rms_torque").required == pytest.approx(rms, rel=1e-12)
    assert res.check("speed").required == pytest.approx(v / r, rel=1e-12)
    assert res.check("inertia_ratio").required == pytest.approx((M * r * r + Js) / m.rotor_inertia, rel=1e-12)
    assert res.check("dissipation").required == pytest.approx(0.61 * (rms / 0.88) ** 2, rel=1e-12)  # eq 19
    assert res.check("peak_torque").use == pytest.approx(T / 23.0)
    assert res.check("rms_torque").margin == pytest.approx(1 - rms / 5.0)
    assert res.acceleration == pytest.approx(23.0 / (J / r + M * r), rel=1e-12)
    assert res.feasible and res.check("dissipation").passed is None       # no dissipation limit set
    limited = sz.check_motor(m, thesis_spec(limits=sz.Limits(max_dissipation=1.0)), r, transmission_inertia=Js)
    assert not limited.feasible and "dissipation" in limited.reasons[0]


def test_checks_with_losses_by_numerical_integration():
    m = sz.Motor("m", "", 20.0, 6.0, 2e-4, 6000 * RPM, 0.5, 0.4)
    load = sz.Load(20.0, motor_side_inertia=1e-5, static_torque=0.2, viscous_torque=1e-4, force=30.0, damping=15.0)
    spec = sz.SizingSpec(load, sz.Move(0.4, acceleration=15.0, speed=1.5, dwell=0.1))
    r = 0.004
    res = sz.check_motor(m, spec, r)
    a, vmax, d = 15.0, 1.5, 0.4
    J = 2e-4 + 1e-5
    ta = vmax / a
    tm = 2 * ta + (d - vmax * vmax / a) / vmax
    t = np.linspace(0, tm, 400001)
    v = np.minimum.reduce([a * t, np.full_like(t, vmax), a * (tm - t)])
    acc = np.where(t < ta, a, np.where(t > tm - ta, -a, 0.0))
    torque = 0.2 + 30.0 * r + (1e-4 / r + 15.0 * r) * v + (J / r + 20.0 * r) * acc     # eq 10 solved for T
    assert res.check("peak_torque").required == pytest.approx(np.abs(torque).max(), rel=1e-6)
    rms = math.sqrt(np.trapezoid(torque ** 2, t) / (tm + 0.1))
    assert res.check("rms_torque").required == pytest.approx(rms, rel=1e-5)


def test_triangular_move_is_reported_not_an_error():
    p = sz.trapezoid(0.1, 24.5, 2.0)
    assert p.triangular and p.peak_speed == pytest.approx(math.sqrt(24.5 * 0.1))
    assert p.move_time == pytest.approx(2 * math.sqrt(0.1 / 24.5))
    assert "triangular" in p.note(2.0) and "1.565" in p.note(2.0)
    with pytest.raises(InputError, match="move.distance"):
        sz.Move(0.0, acceleration=1.0, speed=1.0)
    with pytest.raises(InputError, match="load.mass"):
        sz.Load(-1.0)
    with pytest.raises(InputError, match="move.speed"):
        sz.Move(0.5, acceleration=1.0)
    with pytest.raises(InputError, match="move.time"):
        sz.Move(0.5, acceleration=1.0, speed=1.0, time=0.3)


def test_thesis_case_continuous_ranking_matches_closed_form():
    """Acceleration mode, any ratio, no losses: r = max(r', v/w_max) (eq 2 clipped), a from eq 1."""
    cat = sz.load_catalogue()
    spec = thesis_spec()
    res = sz.rank_motors(cat, spec)
    ref = {}
    for m in cat:
        rp = math.sqrt(m.rotor_inertia / M_THESIS)
        r = max(rp, 2.0 / m.max_speed)
        ref[m.name] = (r, m.peak_torque / (m.rotor_inertia / r + M_THESIS * r))
    for x in res:
        assert x.ratio == pytest.approx(ref[x.motor.name][0], rel=1e-6)
        assert x.acceleration == pytest.approx(ref[x.motor.name][1], rel=1e-9)
    feas = [x for x in res if x.feasible]
    assert [x.acceleration for x in feas] == sorted((x.acceleration for x in feas), reverse=True)
    assert all(x.feasible for x in res[:len(feas)])
    # Fig 3's reading: the Sigma-7 SGM7A motors lead; the largest (T/sqrt(J) = 1540) first.
    assert res[0].motor.name == "Yaskawa SGM7A-70A"
    assert {x.motor.name for x in res[:5]} <= {m.name for m in cat if "SGM7A" in m.name}


def test_thesis_case_with_leads_matches_brute_force():
    """The example's ball screws: the chosen lead per motor by brute force with eq 1 and the checks."""
    cat = sz.load_catalogue()
    leads = [0.005, 0.01, 0.016, 0.02, 0.025, 0.032, 0.04, 0.05]
    js = [4.04e-5, 4.04e-5, 4.04e-5, 9.86e-5, 2.41e-4, 6.46e-4, 9.86e-5, 2.41e-4]
    res = sz.rank_motors(cat, thesis_spec(), sz.ball_screw_options(leads, js))
    a, v, d = 2.5 * G, 2.0, 0.5
    ta, tc = v / a, (d - v * v / a) / v
    for x in res:
        m = x.motor
        best = None
        for p, j in zip(leads, js):
            r = p / (2 * math.pi)
            J = m.rotor_inertia + j
            T = a * (J / r + M_THESIS * r)
            rms = math.sqrt(2 * ta * T * T / (2 * ta + tc + 0.2))
            ok = (T <= m.peak_torque and v / r <= m.max_speed * (1 + 1e-9)
                  and (m.continuous_torque is None or rms <= m.continuous_torque)
                  and (M_THESIS * r * r + j) / m.rotor_inertia <= 10)
            fast_enough = v / r <= m.max_speed * (1 + 1e-9)
            # Documented order: all checks pass, then reaches the speed, then the acceleration (or,
            # when no lead reaches the speed, the largest lead, the closest to reaching it).
            key = (ok, fast_enough, m.peak_torque / (J / r + M_THESIS * r) if fast_enough else r)
            if best is None or key > best[0]:
                best = (key, p)
        assert x.option.ratio * 2 * math.pi == pytest.approx(best[1]), m.name
        assert x.feasible == best[0][0]
    assert res[0].motor.name == "Yaskawa SGM7A-70A" and res[0].option.label == "lead 40 mm"


def test_time_mode_continuous_is_eq22_to_27():
    cat = sz.load_catalogue()
    spec = sz.SizingSpec(sz.Load(M_THESIS), sz.Move(0.5, time=0.4))
    for x in sz.rank_motors(cat, spec):
        m = x.motor
        mv = sz.velocity_limited_move(m.peak_torque, m.rotor_inertia, M_THESIS, 0.5, m.max_speed)
        assert x.ratio == pytest.approx(mv.r, rel=1e-5)
        assert x.move_time == pytest.approx(mv.travel_time, rel=1e-9)
        if x.feasible:
            # The checked profile is the 1/3-1/3-1/3 trapezoid when the motor can drive it.
            assert x.profile.acceleration == pytest.approx(4.5 * 0.5 / 0.4 ** 2, rel=0.05)


def test_time_mode_infeasible_when_too_slow():
    m = sz.Motor("slow", "", 0.2, 0.1, 1e-5, 3000 * RPM)
    res = sz.rank_motors([m], sz.SizingSpec(sz.Load(20.0), sz.Move(0.5, time=0.2)))[0]
    assert not res.feasible and any("fastest move" in s for s in res.reasons)
    assert res.move_time > 0.2


def test_vectorised_ranking_matches_one_by_one():
    big = sz.jittered_catalogue(sz.load_catalogue(), 1000, seed=7)
    opts = sz.ball_screw_options([0.005, 0.01, 0.016, 0.02, 0.025, 0.032, 0.04, 0.05])
    for spec, options in ((thesis_spec(), opts), (thesis_spec(), None),
                          (sz.SizingSpec(sz.Load(M_THESIS, force=20.0), sz.Move(0.5, time=0.35)), opts)):
        # No timing here: benches/bench_sizing.py measures this ranking (aim: under 1 s).
        res = sz.rank_motors(big, spec, options)
        pos = {x.motor.name: i for i, x in enumerate(res)}
        sample = [big[i] for i in np.random.default_rng(1).choice(1000, 25, replace=False)]
        singles = [sz.rank_motors([m], spec, options)[0] for m in sample]
        for s in singles:
            full = res[pos[s.motor.name]]
            assert s.ratio == pytest.approx(full.ratio, rel=1e-9)
            assert s.acceleration == pytest.approx(full.acceleration, rel=1e-9)
            assert s.feasible == full.feasible
        key = (lambda s: (not s.feasible, -s.acceleration)) if spec.move.mode == "acceleration" else \
            (lambda s: (not s.feasible, s.move_time))
        assert [s.motor.name for s in sorted(singles, key=key)] == sorted((s.motor.name for s in singles),
                                                                          key=pos.get)


def test_charts_all_draw():
    cat = sz.load_catalogue()
    figs = [charts.fig2_acceleration(), charts.fig3_catalogue(cat, 27.2, top_speeds=[2.0], w_max=628.3),
            charts.fig4_transmission_inertia(), charts.fig5_payload(), charts.fig6_generalised_impedance(),
            charts.fig7_requirements(), charts.fig8_fixed_ratio(0.003, 27.2, catalogue=cat),
            charts.fig10_ratio_vs_distance(), charts.fig11_time_vs_distance(),
            charts.fig12_velocity_limited(cat, 27.2, 0.5)]
    assert all(len(f.axes) == 1 for f in figs)


# --- the result protocol and the report --------------------------------------------------------

#: Keys that name a quantity word but hold a pure number: a ratio of two inertias.
PURE_NUMBERS = {"inertia_ratio"}


def assert_unit_suffixes(d):
    """Every key naming a quantity ends in a unit suffix (docs/results.md), recursively."""
    if isinstance(d, dict):
        for k, v in d.items():
            assert k in PURE_NUMBERS or not names_a_quantity(k) or has_unit_suffix(k), k
            assert_unit_suffixes(v)
    elif isinstance(d, list):
        for v in d:
            assert_unit_suffixes(v)



def test_motor_result_protocol():
    res = sz.rank_motors(sz.load_catalogue(), thesis_spec(), sz.ball_screw_options([0.01, 0.02, 0.04]))
    best, worst = res[0], res[-1]
    assert best.name == best.motor.name and best.status == "ok" and best.ok
    assert worst.status == "infeasible" and not worst.ok
    for r in (best, worst):
        d = r.to_dict()
        assert json.loads(json.dumps(jsonable(d), allow_nan=False))["motor"] == r.motor.name
        assert_unit_suffixes(d)
        assert d["status"] == r.status and d["rank"] == r.rank
        assert r.motor.name in r.table() and r.figures() == {} and r.timeseries() is None
    assert "; ".join(worst.reasons) in worst.table()
    assert not hasattr(best, "summary")


def test_size_report_from_path_and_from_a_parsed_scenario():
    from axislab.sizing import scenario as sc

    by_path = sz.size_report(EXAMPLE)
    parsed = sz.size_report(sc.read(EXAMPLE))
    assert by_path.to_dict()["results"] == parsed.to_dict()["results"]
    assert by_path.command == "size" and by_path.status == "ok" and by_path.exit_code == 0
    assert [r.rank for r in by_path.results] == list(range(1, 23))
    top = sz.size_report(EXAMPLE, top=2)
    assert [r.motor.name for r in top.results] == [r.motor.name for r in by_path.results[:2]] and top.not_shown == 20
    text = by_path.table()
    assert text.startswith("Largest axis") and "transmissions: lead 5 mm" in text
    assert sorted(top.figures()) == ["fig12-velocity-limited", "fig3-catalogue", "ratio-choice"]


def test_report_status_is_no_feasible_motor_only_when_none_passes():
    from axislab.sizing import scenario as sc

    s = sc.read(EXAMPLE)
    none = dataclasses.replace(s, spec=dataclasses.replace(s.spec, limits=sz.Limits(max_inertia_ratio=1e-6)))
    report = sz.size_report(none)
    assert {r.status for r in report.results} == {"infeasible"}
    assert report.status == "no_feasible_motor" and report.exit_code == 3
    # Some infeasible motors alone do not make the report fail.
    some = sz.size_report(s)
    assert any(not r.ok for r in some.results) and some.status == "ok" and some.exit_code == 0


def test_chunked_ranking_equals_one_chunk(monkeypatch):
    from axislab.sizing import rank

    big = sz.jittered_catalogue(sz.load_catalogue(), 300, seed=3)
    opts = sz.ball_screw_options([0.005, 0.01, 0.02, 0.04])
    for spec, options in ((thesis_spec(), opts), (sz.SizingSpec(sz.Load(M_THESIS), sz.Move(0.5, time=0.35)), None)):
        whole = [r.to_dict() for r in sz.rank_motors(big, spec, options)]
        monkeypatch.setattr(rank, "GRID_BUDGET", 1000)      # chunks of a handful of motors
        chunked = [r.to_dict() for r in sz.rank_motors(big, spec, options)]
        monkeypatch.undo()
        assert chunked == whole                              # the same arithmetic, motor by motor


def test_overflow_in_the_checks_is_an_input_error(monkeypatch):
    from axislab.sizing import rank

    def overflowing(ctx, options):
        return np.float64(1e300) * np.float64(1e300), None

    monkeypatch.setattr(rank, "_evaluate_chunk", overflowing)
    with pytest.raises(InputError, match="spec"):
        sz.rank_motors(sz.load_catalogue(), thesis_spec())


NAN = float("nan")
MOVE = sz.Move(0.5, acceleration=20.0, speed=2.0)


@pytest.mark.parametrize("call,error,key", [
    (lambda: sz.Load(1e300), InputError, "load.mass"),
    (lambda: sz.Load(10**400), InputError, "load.mass"),
    (lambda: sz.Load(1e-300), InputError, "load.mass"),
    (lambda: sz.Load(NAN), InputError, "load.mass"),
    (lambda: sz.Load("10 kg"), InputError, "load.mass"),
    (lambda: sz.Load(np.array([1.0, 2.0])), InputError, "load.mass"),
    (lambda: sz.Load(10.0, force=1e300), InputError, "load.force"),
    (lambda: sz.Move(0.0, time=0.3), InputError, "move.distance"),
    (lambda: sz.Move(1e300, time=0.3), InputError, "move.distance"),
    (lambda: sz.Move(0.5, time=1e-300), InputError, "move.time"),
    (lambda: sz.Move(0.5, acceleration=1e300, speed=2.0), InputError, "move.acceleration"),
    (lambda: sz.Move(0.5, time=0.3, duty_cycle=1e-300), InputError, "move.duty_cycle"),
    (lambda: sz.SizingSpec("load", MOVE), TypeError, "load"),
    (lambda: sz.Motor("m", "", NAN, None, 1e-4, 600.0), InputError, "m: peak_torque"),
    (lambda: sz.Motor("m", "", 1.0, None, -1e-4, 600.0), InputError, "m: rotor_inertia"),
    (lambda: sz.Motor("m", "", 1.0, None, 1e-4, 10**400), InputError, "m: max_speed"),
    (lambda: sz.Motor("m", "", 1.0, 0.0, 1e-4, 600.0), InputError, "m: continuous_torque"),
    (lambda: sz.Motor("m", "", 1.0, None, 1e-4, 600.0, curve_speed=(0.0, NAN), curve_torque=(1.0, 1.0)),
     InputError, "m: curve_speed"),
    (lambda: sz.Motor("m", "", 1.0, None, 1e-4, 600.0, curve_speed=(0.0, 1.0)), InputError, "m: curve_torque"),
    (lambda: sz.Motor(5, "", 1.0, None, 1e-4, 600.0), TypeError, "name"),
    (lambda: sz.Catalogue([1, 2]), TypeError, "catalogue[0]"),
    (lambda: sz.TransmissionOption(NAN), InputError, "ratio"),
    (lambda: sz.TransmissionOption(0.01, -1.0), InputError, "inertia"),
    (lambda: sz.TransmissionOption(0.01, kind="gear"), InputError, "kind"),
    (lambda: sz.ball_screw_options([10**400]), InputError, "leads[0]"),
    (lambda: sz.ball_screw_options([]), InputError, "leads"),
    (lambda: sz.ball_screw_options(0.01), TypeError, "leads"),
    (lambda: sz.ratio_options(range(10**9)), InputError, "ratios"),     # refused at the 10,001st value
    (lambda: sz.rank_motors([], sz.SizingSpec(sz.Load(10.0), MOVE)), InputError, "catalogue"),
    (lambda: sz.rank_motors(sz.Catalogue([]), sz.SizingSpec(sz.Load(10.0), MOVE)), InputError, "catalogue"),
    (lambda: sz.rank_motors("motors.csv", sz.SizingSpec(sz.Load(10.0), MOVE)), TypeError, "catalogue"),
    (lambda: sz.rank_motors(sz.load_catalogue(), None), TypeError, "spec"),
    (lambda: sz.rank_motors(sz.load_catalogue(), sz.SizingSpec(sz.Load(10.0), MOVE), []), InputError, "options"),
    (lambda: sz.rank_motors(sz.load_catalogue(), sz.SizingSpec(sz.Load(10.0), MOVE), [0.01]), TypeError, "options[0]"),
    (lambda: sz.check_motor(None, sz.SizingSpec(sz.Load(10.0), MOVE), 0.01), TypeError, "motor"),
    (lambda: sz.check_motor(sz.load_catalogue()[0], sz.SizingSpec(sz.Load(10.0), MOVE), "a"), InputError, "ratio"),
    (lambda: sz.check_motor(sz.load_catalogue()[0], sz.SizingSpec(sz.Load(10.0), MOVE), 10**400), InputError,
     "ratio"),
    (lambda: sz.check_motor(sz.load_catalogue()[0], sz.SizingSpec(sz.Load(10.0), MOVE), 0.01,
                            transmission_inertia=NAN), InputError, "transmission_inertia"),
    (lambda: sz.jittered_catalogue(sz.load_catalogue(), -1), InputError, "n"),
    (lambda: sz.jittered_catalogue(sz.load_catalogue(), 10**12), InputError, "n"),   # 7 TB: refused up front
    (lambda: sz.jittered_catalogue(sz.load_catalogue(), 2.5), TypeError, "n"),
    (lambda: sz.jittered_catalogue(sz.load_catalogue(), 3, spread=NAN), InputError, "spread"),
    (lambda: sz.jittered_catalogue(sz.load_catalogue(), 3, spread=1e300), InputError, "spread"),
    (lambda: sz.optimal_ratio(1e300, 1e-300), InputError, "J"),
    (lambda: sz.peak_acceleration(1e300, 1e-300, 1e300, 1e300), InputError, "T"),
    (lambda: sz.move_time(1e300, 1e300, 1e300, 1e300, 1e300, 1e300), InputError, "T"),
    (lambda: sz.payload_acceleration(10**400, 1), InputError, "r_star"),
    (lambda: sz.ratio_band(1e-300), InputError, "a_star"),
    (lambda: sz.velocity_limited_move(14.7, 2e-4, 27.2, np.array([NAN]), 628.3), InputError, "d"),
    (lambda: sz.size_report(EXAMPLE, top=-1), InputError, "top"),
    (lambda: sz.size_report(EXAMPLE, top=2.0), TypeError, "top"),
    (lambda: sz.size_report(42), TypeError, "scenario"),
])
def test_bad_input_is_refused_naming_the_parameter(call, error, key):
    with pytest.raises(error) as e:
        call()
    assert key in (e.value.key if isinstance(e.value, InputError) else str(e.value))


def test_huge_integers_in_a_scenario_name_the_key():
    from axislab.sizing import scenario as sc

    with pytest.raises(InputError) as e:
        sc.parse({"load": {"mass": 10**400}, "move": {"distance": "0.5 m", "time": "0.3 s"}})
    assert e.value.key == "load.mass"


def test_figures_of_the_domain_corners_are_finite_or_documented():
    """At the corners of the domain (every figure 1e-15 or 1e15) the ranking raises nothing and every
    number it reports is finite, except the move time of a motor that cannot move the load at all
    (inf, ``null`` in JSON)."""
    E, e = 1e15, 1e-15
    for M, d, t, T, J, w in itertools.product((E, e), repeat=6):
        spec = sz.SizingSpec(sz.Load(M, force=1.0, viscous_torque=1.0), sz.Move(d, time=t, dwell=1.0))
        r = sz.rank_motors([sz.Motor("m", "", T, T, J, w, 1.0, 1.0)], spec)[0]
        for k, x in r.to_dict().items():
            if isinstance(x, float) and not math.isfinite(x):
                assert k in ("move_time_s", "cycle_time_s") and not r.feasible, (k, M, d, t, T, J, w)
