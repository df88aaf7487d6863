"""Third-order root choice and gains (Pasch 1984, ch. 5, eqs 28-52, Figs 27-36) and the
sample-rate analysis of its difference equations (appendix i eqs i1-i17, appendix ii eqs ii1-ii3)."""

import math

import control
import numpy as np
import pytest
from scipy import integrate, signal

from axislab.design import third_order as t3
from axislab.exceptions import InputError

# Fig 33 as printed: A, B, ZETA along the no-velocity-reversal border, with one erratum applied: the 14th
# B is printed 2.406571; eq 39 gives 3/2.1 + (2/9) 2.1² = 2.408571 (one digit off; its ZETA matches).
FIG_33 = """0.1500000 20.00500 1.1180339E-02
0.3000000 10.02000 3.1622775E-02
0.4500000 6.711667 5.8094747E-02
0.6000000 5.080000 8.9442715E-02
0.7500000 4.125000 0.1250000
0.9000000 3.513334 0.1643168
1.050000 3.102143 0.2070628
1.200000 2.820000 0.2529822
1.350000 2.627222 0.3018692
1.500000 2.500000 0.3535534
1.650000 2.423182 0.4078909
1.800000 2.386667 0.4647579
1.950000 2.383461 0.5240468
2.100000 2.408571 0.5856620
2.250000 2.458333 0.6495190
2.400000 2.530000 0.7155418
2.550000 2.621471 0.7836612
2.700000 2.731111 0.8538150
2.850000 2.857631 0.9259455
3.000000 3.000000 1.000000"""

# Fig 36 as printed: A, B, W1/W2 along the three-real-root border, with two errata applied: the 19th
# ratio is printed 28.47388 (the sequence 1 + k 29/19 gives 28.47368) and the 20th A is printed
# 10.29866 ((s + 30)(s + 1)² = s³ + 32s² + 61s + 30 gives A = 32/30^{1/3} = 10.29855; its B matches).
FIG_36 = """3.000000 3.000000 1.000000
3.323398 3.263016 2.526316
3.796341 3.582073 4.052632
4.273249 3.865066 5.578948
4.736227 4.115515 7.105263
5.182838 4.340260 8.631579
5.613802 4.544634 10.15790
6.030499 4.732542 11.68421
6.434343 4.906864 13.21053
6.826614 5.069775 14.73684
7.208434 5.222950 16.26316
7.580769 5.367712 17.78947
7.944453 5.505116 19.31579
8.300207 5.636024 20.84211
8.648663 5.761152 22.36842
8.990368 5.881092 23.89474
9.325804 5.996349 25.42105
9.655401 6.107355 26.94737
9.979538 6.214478 28.47368
10.29855 6.318040 30.00000"""


def _table(text):
    return [tuple(map(float, line.split())) for line in text.splitlines()]


def _impulse_min_max(A, B, horizon=60.0, n=60_001):
    _, h = signal.impulse(([1.0], [1.0, A, B, 1.0]), T=np.linspace(0, horizon, n))
    return h.min(), h.max()


# ---- constrained ITAE (eqs 43-45, Fig 32) ----------------------------------------------------------

@pytest.fixture(scope="module")
def constrained():
    return t3.constrained_itae()


def test_constrained_itae_matches_the_corrected_thesis_value(constrained):
    # Fig 32 / table: thesis ζ ≈ 0.575, (2.07, 2.40); recomputed (README errata) ζ ≈ 0.57, (2.06, 2.40).
    r = constrained
    assert 0.55 <= r.zeta <= 0.60                       # the thesis's reading of Fig 32's coarse sweep
    assert r.A == pytest.approx(2.06, abs=0.005)        # 2.0598 and 2.3993: the errata's 3 figures
    assert r.B == pytest.approx(2.40, abs=0.005)
    assert r.omega1_ratio == r.zeta
    assert (r.A, r.B) == pytest.approx((3 * r.zeta ** (2 / 3), (1 + 2 * r.zeta**2) / r.zeta ** (2 / 3)),
                                       rel=1e-12)  # eqs 37-38 with ω1* = ζ


def test_constrained_itae_is_a_minimum_along_the_border(constrained):
    z = constrained.zeta
    for dz in (-0.05, 0.05, -1e-3, 1e-3):
        zz = z + dz
        assert constrained.itae <= t3.itae(3 * zz ** (2 / 3), (1 + 2 * zz**2) / zz ** (2 / 3))


def test_constrained_itae_closed_form(constrained):
    # Along the border (eq 39) the step never overshoots, so ITAE = ∫ t e dt = -E'(0) = B² - A with
    # E(s) = (s² + As + B)/(s³ + As² + Bs + 1). d/dζ of (1 + 2ζ²)²ζ^{-4/3} - 3ζ^{2/3} = 0 gives
    # 16ζ⁴ + ζ² - 2 = 0: ζ² = (√129 - 1)/32. ζ is then stable to far better than 1e-3.
    # How well the minimiser is determined: the ITAE is computed to ~2e-15 and is flat at its minimum
    # (d²ITAE/dζ² = 32), so ζ is fixed to √(2·2e-15/32) ≈ 1e-8, and Brent stops within xatol = 1e-9
    # (measured 1e-10): abs 1e-7. On the border ITAE = B² - A to rounding.
    zeta = math.sqrt((math.sqrt(129) - 1) / 32)
    assert constrained.zeta == pytest.approx(zeta, abs=1e-7)
    assert constrained.itae == pytest.approx(constrained.B**2 - constrained.A, rel=1e-12)


def test_itae_against_direct_quadrature():
    # Eq 43 integrated by quad from scipy.signal's step response, at points with overshoot.
    for A, B, horizon in [(1.75, 2.15, 80.0), (2.0, 2.0, 80.0), (1.2, 1.5, 240.0)]:
        tt = np.linspace(0, horizon, 200_001)
        _, y = signal.step(([1.0], [1.0, A, B, 1.0]), T=tt)
        ref = integrate.trapezoid(tt * np.abs(1 - y), tt)
        # The trapezoid rule's O(dt²) error at dt = 4e-4 (1.2e-3 for the long horizon), kinks of |e| included:
        # measured 5e-9 to 1e-8 relative, the exact ITAE being exact to ~1e-15.
        assert t3.itae(A, B) == pytest.approx(ref, rel=1e-7)


def test_unconstrained_itae_near_graham_lathrop():
    # Table: ITAE (1.75, 2.15) is Graham & Lathrop's rounded optimum; the exact minimum is nearby and lower.
    r = t3.unconstrained_itae()
    assert r.A == pytest.approx(1.75, abs=0.05) and r.B == pytest.approx(2.15, abs=0.05)
    assert r.itae <= t3.itae(1.75, 2.15)
    for dA, dB in [(0.01, 0), (-0.01, 0), (0, 0.01), (0, -0.01)]:
        assert r.itae <= t3.itae(r.A + dA, r.B + dB)


# ---- criteria table, regions, borders (Fig 27, eqs 29-39) -------------------------------------------

@pytest.fixture(scope="module")
def table():
    return t3.criteria_table()


def test_criteria_table_points(table):
    rows = {r.name: r for r in table}
    # Table: Butterworth 2, 2 (poles at 120°, 180°, 240°); equal real roots 3, 3 ((s + 1)³): np.poly of unit
    # roots, a few ulps.
    assert (rows["Butterworth"].A, rows["Butterworth"].B) == pytest.approx((2.0, 2.0), abs=1e-12)
    assert (rows["Equal real roots"].A, rows["Equal real roots"].B) == pytest.approx((3.0, 3.0), abs=1e-12)
    assert rows["Butterworth"].source == "computed" and rows["Phelan"].source == "literature"
    # Table: Phelan 2.15, 2.32 and ITAE 1.75, 2.15 as printed.
    assert (rows["Phelan"].A, rows["Phelan"].B) == (2.15, 2.32)
    assert (rows["ITAE (Graham & Lathrop)"].A, rows["ITAE (Graham & Lathrop)"].B) == (1.75, 2.15)
    # Without overshoot ITAE = B² - A: 6 for (s + 1)³ (no sign change: the closed form at t = 0, rounding only).
    assert rows["Equal real roots"].itae == pytest.approx(6.0, rel=1e-12)
    assert rows["Equal real roots"].overshoot == 0.0 and not rows["Equal real roots"].velocity_reverses
    assert rows["Constrained ITAE"].overshoot == 0.0 and not rows["Constrained ITAE"].velocity_reverses
    assert rows["ITAE"].velocity_reverses and rows["ITAE"].overshoot > 0
    # Third-order Butterworth step: overshoot 8.15 %, from the closed form of scipy's step response; its grid
    # (dt = 1e-4) misses the peak by ~dt² |y''| ≈ 1e-8 (measured 1e-9 percentage points): abs 1e-6.
    _, y = signal.step(([1.0], [1.0, 2.0, 2.0, 1.0]), T=np.linspace(0, 20, 200_001))
    assert rows["Butterworth"].overshoot == pytest.approx(100 * (y.max() - 1), abs=1e-6)
    curves = [r for r in table if isinstance(r, t3.CriterionCurve)]
    assert {c.name for c in curves} == {"Routh's criterion", "Three real roots", "No velocity reversal"}


def test_settling_time_against_scipy():
    tt = np.linspace(0, 30, 300_001)
    _, y = signal.step(([1.0], [1.0, 1.75, 2.15, 1.0]), T=tt)
    ts = tt[np.nonzero(np.abs(1 - y) > 0.02)[0][-1]]
    row = t3._point("x", 1.75, 2.15, "literature")
    # The last grid point outside the band is within one step (dt = 1e-4) of the exact crossing: abs 2 dt.
    assert row.settling_time == pytest.approx(ts, abs=2e-4)


def test_regions():
    assert t3.region(1.75, 2.15) == "velocity reversal"         # ITAE point
    assert t3.region(3.05, 3.05) == "three real roots"          # just inside the cusp at (3, 3)
    c = t3.constrained_itae()
    assert t3.region(c.A, c.B) == "no velocity reversal"        # on the eq-39 border
    assert t3.region(1.0, 0.99) == "unstable"                   # Routh: AB < 1
    assert t3.region(1.0, 1.0) == "unstable"                    # marginal: roots -1, ±i
    assert t3.routh_stable(1.0, 1.01) and not t3.routh_stable(1.0, 0.99)


def test_no_reversal_border_by_impulse_response():
    # Eq 39: just above the border the impulse response keeps its sign, just below it changes sign.
    for A in (1.0, 2.06, 2.7):
        B = t3.no_reversal_border(A)
        lo, _ = _impulse_min_max(A, B + 0.02)
        assert lo >= -1e-12 and t3.region(A, B + 0.02) == "no velocity reversal"
        lo, hi = _impulse_min_max(A, B - 0.02)
        assert lo < -1e-6 * hi and t3.region(A, B - 0.02) == "velocity reversal"


def test_no_reversal_condition_is_zeta_omega2_at_least_omega1():
    # Eq 36, Figs 29-31: pair at -ζω2 ± iωd, real root at -ω1; the velocity keeps its sign iff ζω2 >= ω1.
    for A, B in [(2.06, 2.45), (2.06, 2.35), (4.5, 6.0)]:
        p = np.roots([1, A, B, 1])
        w1 = -p[np.argmin(abs(p.imag))].real
        zw2 = -p[np.argmax(p.imag)].real
        lo, _ = _impulse_min_max(A, B)
        assert (zw2 >= w1) == (lo >= -1e-12) == (t3.region(A, B) == "no velocity reversal")


def test_region_agrees_with_coefficient_criteria():
    # The roots-based region() against Routh, the discriminant and q(-A/3) <= 0, away from the borders.
    rng = np.random.default_rng(0)
    A, B = rng.uniform(0.01, 6, 3000), rng.uniform(0.01, 7, 3000)
    codes = t3._region_codes(A, B)
    assert [t3.region(a, b) for a, b in zip(A, B)] == [t3.REGIONS[c] for c in codes]


def test_three_real_border_has_a_double_root():
    for ratio in (0.2, 1.0, 2.5, 30.0):
        A, B = t3.three_real_border(ratio)
        w2 = ratio ** (-1 / 3)                  # ω1 ω2² = 1
        expected = np.poly([-ratio * w2, -w2, -w2])
        assert [1, A, B, 1] == pytest.approx(expected, rel=1e-12)
    A, B = t3.three_real_border(np.array([0.5, 2.0]))
    assert A.shape == B.shape == (2,)


def test_fig_33_table():
    # The thesis prints 7 significant figures, some one off in the last (3.513334 for 3.5133333): rel 1e-6.
    rows = t3.border_table_no_reversal()
    assert len(rows) == 20
    for row, (A, B, zeta) in zip(rows, _table(FIG_33)):
        assert row.A == pytest.approx(A, rel=1e-12)
        assert row.B == pytest.approx(B, rel=1e-6)
        assert row.zeta == pytest.approx(zeta, rel=1e-6)


def test_fig_36_table_with_errata():
    # 7 significant figures, as for Fig 33: rel 1e-6.
    rows = t3.border_table_three_real()
    assert len(rows) == 20
    for row, (A, B, ratio) in zip(rows, _table(FIG_36)):
        assert row.ratio == pytest.approx(ratio, rel=1e-6)
        assert row.A == pytest.approx(A, rel=1e-6)
        assert row.B == pytest.approx(B, rel=1e-6)
    assert rows[-1].A == pytest.approx(10.29866, rel=2e-5)      # the printed value, to 1e-5


def test_ab_chart_draws():
    fig = t3.ab_chart()
    ax = fig.axes[0]
    assert ax.get_xlabel() == "A" and len(ax.texts) >= 9


# ---- gains (eqs 48-52) ----------------------------------------------------------------------------

def test_gains_place_the_poles_with_python_control():
    # Pasch's constants (ch. 5): Kc = 636 counts/rad, Ke = 1.56, ωn = 19 rad/s; ω = 64 rad/s; ζ = 0.2.
    Kc, Ke, wn, z, w = 636.0, 1.56, 19.0, 0.2, 64.0
    K = t3.loop_gain_for_bandwidth(w, Kc, Ke, wn)
    assert K == pytest.approx(0.75, rel=0.03)                   # the thesis's K = 0.75 (rounded)
    for A, B in [(3.0, 3.0), (2.06, 2.40), (2.0, 2.0)]:
        g = t3.state_feedback_gains(K, Kc, Ke, wn, z, A=A, B=B)
        assert g.omega == pytest.approx(w, rel=1e-12)
        G = control.tf([K * Kc * Ke * wn**2], [1, 2 * z * wn, wn**2, 0])
        H = control.tf([g.Ka, g.Kv, 1.0], [1.0])                 # eq ii1
        den = np.asarray(control.feedback(G, H).den[0][0], float)
        # eq 28 = eq 48: sums of two or three products whose terms do not cancel (measured 4e-16): rel 1e-12.
        assert den / den[0] == pytest.approx([1, A * w, B * w**2, w**3], rel=1e-12)
        assert g.forward_gain() == pytest.approx(w**3, rel=1e-12)


def test_difference_coefficients_eq_ii3():
    Kv, Ka, T = 0.0455, 7.03e-4, 2e-3
    c = t3.difference_coefficients(Kv, Ka, T)
    # By hand: 1 + Kv (1 - z⁻¹)/T + Ka (1 - 2z⁻¹ + z⁻²)/T².
    assert c == pytest.approx((1 + Kv / T + Ka / T**2, -Kv / T - 2 * Ka / T**2, Ka / T**2), rel=1e-14)
    # Applied to x = t²: t² + Kv (2t - T) + 2 Ka; the second difference of t² is exactly 2 and the first
    # difference lags the exact 2t by T.
    tn = 0.37
    x = np.array([tn**2, (tn - T) ** 2, (tn - 2 * T) ** 2])
    # Terms of ~3e4 (Ka/T² x) cancelling to ~0.2: ~1e5 x eps ≈ 1e-11 relative; rel 1e-9.
    assert float(np.dot(c, x)) == pytest.approx(tn**2 + Kv * (2 * tn - T) + 2 * Ka, rel=1e-9)
    c2 = t3.difference_coefficients(0.0, 1.0, T)
    assert float(np.dot(c2, x)) - tn**2 == pytest.approx(2.0, rel=1e-9)


# ---- appendix i: sample-rate error --------------------------------------------------------------

def _peak_errors(tau, omega=2 * np.pi):
    # Eqs i4 and i12 evaluated directly on a dense grid over one period; max |error|.
    t = np.linspace(0, 2 * np.pi / omega, 20_001)
    x = np.sin
    vel = (omega * np.cos(omega * t) - (x(omega * t) - x(omega * (t - tau))) / tau) / omega
    acc = (-omega**2 * x(omega * t)
           - (x(omega * t) - 2 * x(omega * (t - tau)) + x(omega * (t - 2 * tau))) / tau**2) / omega**2
    return np.abs(vel).max(), np.abs(acc).max(), vel, acc, t


def test_sample_rate_errors_against_the_definitions():
    ev, _, vel, _, t = _peak_errors(0.1)
    _, ea, _, acc, _ = _peak_errors(0.05)
    assert ev == pytest.approx(0.311, abs=1e-3)                 # appendix i: ≈ 0.31 at τ = 0.1
    assert ea == pytest.approx(0.312, abs=1e-3)                 # ≈ 0.31 at τ = 0.05
    r1, r2 = t3.sample_rate_error(2 * np.pi * 0.1), t3.sample_rate_error(2 * np.pi * 0.05)
    # The grid's largest |error| misses the sinusoid's peak by at most (π/20000)²/2 ≈ 1.2e-8 relative.
    assert r1.E_vel == pytest.approx(ev, rel=1e-6)
    assert r2.E_acc == pytest.approx(ea, rel=1e-6)
    # eqs i5 and i13 pointwise, with C of eq i6 corrected and the -1 of eq i15 restored; the definitions
    # divide differences of sines by τ and τ² (eps/τ² ≈ 1e-13 here): 1e-12.
    w = 2 * np.pi
    assert np.abs(r1.C * np.cos(w * t) + r1.D * np.sin(w * t) - vel).max() < 1e-12
    assert np.abs(r2.F * np.cos(w * t) + r2.G * np.sin(w * t) - acc).max() < 1e-12
    assert np.abs(r1.E_vel * np.sin(w * t + r1.phi_vel) - vel).max() < 1e-12
    assert np.abs(r2.E_acc * np.sin(w * t + r2.phi_acc) - acc).max() < 1e-12
    # The printed forms: i6's C and i15's G fail the same check.
    th = w * 0.05
    g_printed = (-np.cos(2 * th) + 2 * np.cos(th) - 1) / th**2
    assert math.hypot(r2.F, g_printed) == pytest.approx(0.99, abs=0.01)


def test_sample_rate_error_is_vectorised():
    th = np.array([0.1, 0.5, 1.0])
    r = t3.sample_rate_error(th)
    assert r.E_vel.shape == r.E_acc.shape == (3,)
    assert r.E_acc[1] == pytest.approx(t3.sample_rate_error(0.5).E_acc, rel=1e-15)


def test_sample_rate_rule():
    n = t3.sample_rate_rule()                                   # appendix i: "20 times"
    assert 19 <= n <= 21
    err = t3.sample_rate_error(2 * np.pi / 10).E_vel
    # brentq solved E_acc(2π/n) = err with xtol = rtol = 1e-12 in n; E_acc's slope there keeps that ~1e-12.
    assert t3.sample_rate_error(2 * np.pi / n).E_acc == pytest.approx(err, rel=1e-9)
    assert t3.sample_rate_rule(0.05) > n
    assert len(t3.sample_rate_plot().axes) == 2


# ---- bad input -------------------------------------------------------------------------------------

@pytest.mark.parametrize("call, key", [
    (lambda: t3.no_reversal_border(3.5), "A"),
    (lambda: t3.no_reversal_border(0.0), "A"),
    (lambda: t3.no_reversal_border(np.array([1.0, 3.2])), "A"),
    (lambda: t3.no_reversal_zeta(float("nan")), "A"),
    (lambda: t3.three_real_border(0.0), "ratio"),
    (lambda: t3.three_real_border(-1.0), "ratio"),
    (lambda: t3.three_real_border(float("nan")), "ratio"),
    (lambda: t3.region(float("nan"), 2.0), "A"),
    (lambda: t3.itae(1.0, 0.5), "B"),
    (lambda: t3.itae(-1.0, 2.0), "A"),
    (lambda: t3.routh_stable(2.0, float("inf")), "B"),
    (lambda: t3.state_feedback_gains(0.0, 636, 1.56, 19, 0.2), "K"),
    (lambda: t3.state_feedback_gains(0.7, 636, 1.56, -19, 0.2), "natural_frequency"),
    (lambda: t3.state_feedback_gains(0.7, 636, 1.56, 19, -0.1), "damping_ratio"),
    (lambda: t3.loop_gain_for_bandwidth(0.0, 636, 1.56, 19), "omega"),
    (lambda: t3.loop_gain_for_bandwidth(64, 636, float("nan"), 19), "Ke"),
    (lambda: t3.difference_coefficients(0.04, 7e-4, 0.0), "period"),
    (lambda: t3.difference_coefficients(float("nan"), 7e-4, 2e-3), "Kv"),
    (lambda: t3.sample_rate_error(np.array([0.1, -0.2])), "omega_tau"),
    (lambda: t3.sample_rate_error(0.0), "omega_tau"),
    (lambda: t3.sample_rate_rule(2.0), "tolerance"),
    (lambda: t3.border_table_three_real(1), "n"),
])
def test_bad_input_names_the_key(call, key):
    with pytest.raises(InputError) as e:
        call()
    assert e.value.key == key
    assert str(e.value).startswith(f"{key} = ")
    assert isinstance(e.value, ValueError)
