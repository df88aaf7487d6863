"""Discrete equivalents: ZOH (Oei 1996, eqs 3.7-3.9), Tustin (eqs 4.1-4.2), the forward and
backward rules (Pasch 1984, appendix ii, eqs ii1-ii3) and matched pole-zero."""

import dataclasses
import math
import warnings
from fractions import Fraction

import control
import numpy as np
import pytest
import scipy.signal

from axislab.design.discretisation import METHODS, _substitute, discretize
from axislab.design.plants import CompliantArm, DcServo, oei_bender_plant
from axislab.exceptions import InputError

ARM = CompliantArm(5e-4, 2e-3, 2e-2, 1e-2, 33.0, load_stiffness=1e-3, amplifier_gain=1.5, motor_constant=0.3)


EPS = np.finfo(float).eps


def assert_sig_figs(actual, expected, figures):
    """|actual - expected| within half a unit of the last of ``figures`` significant figures of expected:
    the printed number is ``actual`` rounded to ``figures`` figures."""
    for a, e in zip(np.atleast_1d(actual), np.atleast_1d(expected), strict=True):
        half_unit = 0.5 * 10.0 ** (math.floor(math.log10(abs(e))) - figures + 1)
        assert abs(a - e) <= half_unit, (a, e, figures)


def nearest(found, reference):
    """Largest distance from each reference root to the nearest found root (counts must agree)."""
    found = list(np.asarray(found, complex))
    assert len(found) == len(reference), (found, reference)
    worst = 0.0
    for r in reference:
        k = int(np.argmin([abs(f - r) for f in found]))
        worst = max(worst, abs(found.pop(k) - r))
    return worst


# Eq 2.24 by ZOH at T = 1e-4 s, recomputed to 60 digits with mpmath (not a test dependency): partial fractions
# of P(s)/s, H(z) = r0 + Σ r_i (z - 1)/(z - e^{p_i T}), its numerator's roots by mpmath.polyroots. Rounded to
# 17 digits here.
EQ_3_9_ZEROS = [-0.99822658226586150, 0.99695464569521997 + 0.0099698787877764366j,
                0.99695464569521997 - 0.0099698787877764366j]
EQ_3_9_NUMERATOR = [3.4936309957122486e-8, -3.4785479744923702e-8, -3.4808977351930032e-8, 3.4665733650612993e-8]
# The zeros and the coefficients come from roots known to within a few ulps (z-plane zeros of a balanced
# pencil, backward stable, whose zeros move by 0.02x a relative change of the plant's coefficients: see
# test_zoh_zeros_are_well_conditioned). 1e-12 leaves four orders over the 1e-16 measured for another CPU's
# expm and LAPACK.
ROOT_TOL = 1e-12


@pytest.fixture(scope="module")
def eq_3_9():
    return discretize(oei_bender_plant(), 1e-4, "zoh")


def test_zoh_of_eq_2_24_gives_eq_3_9_coefficients(eq_3_9):
    num, den = eq_3_9.discrete.num[0][0], eq_3_9.discrete.den[0][0]
    # In powers of z⁻¹ the ZOH result is (b1 z⁻¹ + ... + b4 z⁻⁴)/(1 + a1 z⁻¹ + ... + a4 z⁻⁴): num in z has
    # degree 3, den degree 4 (one sample of delay). Eq 3.9 prints the same numerator; its denominator's
    # powers are shifted by one (z⁻¹ ... z⁻⁵), which read literally would cancel that delay.
    assert len(num) == 4 and len(den) == 5 and den[0] == 1.0
    # eq 3.9 numerator, to its printed 5 figures: 3.4936e-8 z⁻¹ - 3.4785e-8 z⁻² - 3.4809e-8 z⁻³ + 3.4666e-8 z⁻⁴.
    # (Each printed value lies at least 2e-6 relative inside its rounding interval, against an error of 1e-15.)
    assert_sig_figs(num, [3.4936e-8, -3.4785e-8, -3.4809e-8, 3.4666e-8], 5)
    # eq 3.9 denominator, 5 figures: [z⁻¹] - 3.9880 [z⁻²] + 5.9648 [z⁻³] - 3.9655 [z⁻⁴] + 0.98874 [z⁻⁵].
    assert_sig_figs(den, [1.0, -3.9880, 5.9648, -3.9655, 0.98874], 5)
    # Against the 60-digit numerator: gain times the product of the zeros, each within ROOT_TOL.
    np.testing.assert_allclose(num, EQ_3_9_NUMERATOR, rtol=ROOT_TOL)
    # The denominator is Π(z - e^{pT}): sums of products of numbers of size 1, a few ulps each.
    np.testing.assert_allclose(den, np.real(np.poly(np.exp(oei_bender_plant().poles() * 1e-4))), rtol=0,
                               atol=1e-14)


def test_zoh_of_eq_2_24_poles_and_zeros(eq_3_9):
    poles = np.sort_complex(eq_3_9.poles.astype(complex))
    # Step invariance maps poles exactly by z = e^{sT}: the same exp of the same s-plane roots (np.roots of
    # eq 2.24's well-separated poles, within a few ulps of python-control's): 1e-13 relative.
    np.testing.assert_allclose(poles, np.sort_complex(np.exp(oei_bender_plant().poles() * 1e-4)), rtol=1e-13)
    assert np.all(np.abs(poles) < 1)          # a stable plant stays stable: no |z| > 1 from rounding
    # eq 3.9's text: poles at 0.9997, 0.99997 and 0.99418 ± 2.5854e-2 j. The real ones are 0.99970004 and
    # 0.99997550 truncated to 4 and 5 decimals (0.99997550 would round to 0.99998): they hold to 1e-5.
    real = np.sort(poles[poles.imag == 0].real)
    assert real == pytest.approx([0.9997, 0.99997], abs=1e-5)
    pair = poles[poles.imag > 0][0]
    assert_sig_figs([pair.real, pair.imag], [0.99418, 2.5854e-2], 5)   # 0.9941790, 2.585448e-2
    # The zeros against the 60-digit values.
    assert nearest(eq_3_9.zeros, EQ_3_9_ZEROS) < ROOT_TOL
    # eq 3.9's text: zeros at -1 and 0.90695 ± 9.9698e-3 j. 0.90695 is a dropped digit for 0.99695 (errata);
    # the imaginary part is 9.969879e-3 truncated: it holds to 4 figures (5 would be 9.9699e-3); the
    # sampling zero -0.998227 is printed as -1 (2 figures).
    zeros = eq_3_9.zeros.astype(complex)
    assert zeros[zeros.imag == 0].real == pytest.approx([-1.0], abs=2e-3)
    z = zeros[zeros.imag > 0][0]
    assert_sig_figs(z.real, 0.99695, 5)
    assert_sig_figs(z.imag, 9.970e-3, 4)
    assert abs(z.real - 0.90695) > 0.08


def test_zoh_zeros_are_well_conditioned():
    # Why the tolerances above hold on any machine: a relative change ε of every coefficient of eq 2.24 (what a
    # different rounding of the input amounts to) moves the z-plane zeros and poles by less than ε (measured
    # 0.02 ε). The roots of the discrete coefficients carry the rounding of the coefficients instead: the
    # 5th-digit noise of issue 11 (eq 3.9's pair at 9.9698e-3 j on one CPU, 9.9702e-3 j on another).
    P = oei_bender_plant()
    num, den = P.num[0][0], P.den[0][0]
    base = discretize(P, 1e-4, "zoh")
    rng = np.random.default_rng(11)
    for _ in range(10):
        eps = 1e-13
        d = discretize(control.tf(num * (1 + eps * rng.standard_normal(num.size)),
                                  den * (1 + eps * rng.standard_normal(den.size))), 1e-4, "zoh")
        assert nearest(d.zeros, base.zeros.astype(complex)) < eps
        assert nearest(d.poles, base.poles.astype(complex)) < eps


@pytest.mark.parametrize("n,euler_frobenius", [(2, [1, 1]), (3, [1, 4, 1]), (4, [1, 11, 11, 1]),
                                                (5, [1, 26, 66, 26, 1])])
@pytest.mark.parametrize("T", [0.1, 10.0])
def test_zoh_zeros_of_integrator_chains_are_the_euler_frobenius_roots(n, euler_frobenius, T):
    # Closed form: the ZOH equivalent of 1/s^n is (T^n/n!) E_{n-1}(z)/(z - 1)^n with the Euler-Frobenius
    # polynomial E_{n-1} (z + 1, z² + 4z + 1, ...), whatever T (Åström, Hagander & Sternby 1984). The
    # largest, -23.2 for n = 5, is an eigenvalue δ = -24.2/T of the delta-form pencil: relative error, so the
    # tolerance scales with |z|; measured 2e-15 |z|.
    d = discretize(control.tf([1.0], [1.0] + [0.0] * n), T, "zoh")
    ef = np.roots(euler_frobenius)            # real, distinct, well separated: roots to a few ulps
    assert nearest(d.zeros, ef) < ROOT_TOL * np.max(np.abs(ef))
    assert d.gain == pytest.approx(T ** n / math.factorial(n), rel=ROOT_TOL)
    assert np.all(d.poles == 1.0)             # e^{0 T}: exactly 1


def test_zoh_zeros_of_a_fifth_order_lag_where_the_coefficient_roots_fail():
    # 1/(s + 1)^5 at T = 0.01 s: five poles at e^{-0.01}; the 60-digit zeros (mpmath, as for eq 3.9). The roots
    # of the discrete coefficients miss the small zeros by 2e-2 (a root of multiplicity 5 in the denominator
    # sets the scale of the rounding); the pencil gets them to 1e-14.
    exact = [-0.042738549802215905, -0.42700165392298756, -2.303202904705948, -23.011343657676036]
    d = discretize(control.tf([1.0], [1.0, 5.0, 10.0, 10.0, 5.0, 1.0]), 0.01, "zoh")
    assert nearest(d.zeros, exact) < ROOT_TOL * 23.1


@pytest.mark.parametrize("method,image", [
    ("zoh", lambda p, T: np.exp(p * T)), ("matched", lambda p, T: np.exp(p * T)),
    ("tustin", lambda p, T: (2 + p * T) / (2 - p * T)), ("forward", lambda p, T: 1 + p * T),
    ("backward", lambda p, T: 1 / (1 - p * T))])
def test_poles_are_the_exact_images_of_the_continuous_poles(method, image):
    # Each rule maps s to z by a closed form; the poles are those images (computed here in another
    # arrangement of the same few operations: a few ulps), never roots of the crowded coefficients, so
    # eq 2.24's stable poles stay inside the unit circle at T = 1e-4 s.
    P, T = oei_bender_plant(), 1e-4
    d = discretize(P, T, method)
    np.testing.assert_allclose(np.sort_complex(d.poles.astype(complex)), np.sort_complex(image(P.poles(), T)),
                               rtol=1e-13)
    assert np.all(np.abs(d.poles) < 1) and d.status == "ok"


def test_zoh_factored_form_is_step_invariant_where_the_coefficients_are_not():
    # Independent: the continuous step response from partial fractions of P(s)/s (scipy.signal.residue) at
    # t = kT equals the discrete one (Oei, section 3.1: "the step response is preserved"). The discrete step
    # response of the factored form by its own partial fractions, y[k] = Σ R_i (1 - q_i^k)/(1 - q_i): every
    # term from differences of roots known to a few ulps, terms at most ~50x the result, so ~1e-14
    # (measured 9e-14); 1e-11 leaves two orders.
    P = oei_bender_plant()
    r, p, _ = scipy.signal.residue(P.num[0][0], np.polymul(P.den[0][0], [1.0, 0.0]))
    for T in (1e-3, 1e-4):
        d = discretize(P, T, "zoh")
        k = np.arange(round(0.3 / T))
        y_c = np.real(np.exp(np.outer(k * T, p)) @ r)
        q, zs = d.poles.astype(complex), d.zeros.astype(complex)
        R = [d.gain * np.prod(qi - zs) / np.prod(qi - np.delete(q, i)) for i, qi in enumerate(q)]
        y_d = np.real(sum(Ri * (1 - qi ** k) / (1 - qi) for Ri, qi in zip(R, q)))
        np.testing.assert_allclose(y_d, y_c, rtol=0, atol=1e-11 * np.max(np.abs(y_c)))


@pytest.mark.parametrize("T", [1e-2, 1e-3])
def test_zoh_coefficient_form_runs_step_invariant_to_its_conditioning(T):
    # The same check running the coefficients as a difference equation (scipy.signal.lfilter). The steady
    # state is N(1)/D(1), and D(1) = Σ a_k is tiny when every pole crowds z = 1: the coefficients determine
    # it only to eps (Σ|a_k| / |Σ a_k| + Σ|b_k| / |Σ b_k|): 4e-12 at T = 1e-2, 7e-8 at 1e-3 and 7e-4 at 1e-4,
    # where the check would mean nothing. The tolerance is 10x that bound (measured 1e-14 and 3e-11).
    P = oei_bender_plant()
    d = discretize(P, T, "zoh")
    a, b = d.discrete.den[0][0], d.discrete.num[0][0]
    bound = EPS * (np.sum(np.abs(a)) / abs(np.sum(a)) + np.sum(np.abs(b)) / abs(np.sum(b)))
    r, p, _ = scipy.signal.residue(P.num[0][0], np.polymul(P.den[0][0], [1.0, 0.0]))
    t = np.arange(round(0.3 / T)) * T
    y_c = np.real(np.exp(np.outer(t, p)) @ r)
    y_d = scipy.signal.lfilter(np.concatenate([[0.0], b]), a, np.ones_like(t))
    np.testing.assert_allclose(y_d, y_c, rtol=0, atol=10 * bound * np.max(np.abs(y_c)))


def root_error_bound(coefficients, roots):
    """How far one ulp of rounding in each coefficient can move each root, to first order:
    eps Σ|a_k| |r|^k / |p'(r)|. The precision to which roots of rounded coefficients (python-control's
    ``poles()``) are determined."""
    a = np.asarray(coefficients, float)
    r = np.asarray(roots, complex)
    size = np.polyval(np.abs(a), np.abs(r))
    return EPS * size / np.abs(np.polyval(np.polyder(a), r))


def exact_substitution(num, den, a, b, c, d):
    """N(s)/D(s) with s = (a z + b)/(c z + d), in exact rational arithmetic (fractions), monic denominator,
    rounded to floats once at the end: the reference for the rational rules' coefficients."""
    num, den = [[Fraction(float(x)) for x in p] for p in (num, den)]
    a, b, c, d = (Fraction(float(x)) for x in (a, b, c, d))
    n = max(len(num), len(den)) - 1

    def mul(p, q):
        out = [Fraction(0)] * (len(p) + len(q) - 1)
        for i, x in enumerate(p):
            for j, y in enumerate(q):
                out[i + j] += x * y
        return out

    def sub(p):
        p = [Fraction(0)] * (n + 1 - len(p)) + p
        out = [Fraction(0)] * (n + 1)
        for i, coef in enumerate(p):
            term = [Fraction(1)]
            for _ in range(n - i):
                term = mul(term, [a, b])
            for _ in range(i):
                term = mul(term, [c, d])
            for j, t in enumerate(term):
                out[n + 1 - len(term) + j] += coef * t
        while len(out) > 1 and out[0] == 0:
            out = out[1:]
        return out

    nz, dz = sub(num), sub(den)
    return np.array([float(x / dz[0]) for x in nz]), np.array([float(x / dz[0]) for x in dz])


def test_zoh_matches_scipy_cont2discrete_for_the_compliant_arm():
    # Independent: scipy's ZOH of the arm's state space (expm), compared as responses on the unit circle,
    # where both forms are well conditioned (|z - pole| >= 1e-4 here, so a solve loses at most 4 digits
    # of scipy's state space; ours is the factored form): rtol 1e-10.
    T = 1e-3
    sys = ARM.ss()
    Ad, Bd, Cd, Dd, _ = scipy.signal.cont2discrete((sys.A, sys.B, sys.C, sys.D), T, method="zoh")
    d = discretize(ARM.tf(), T, "zoh")
    z = np.exp(1j * np.geomspace(0.01, 0.999 * d.nyquist, 60) * T)
    h_scipy = [(Cd @ np.linalg.solve(zk * np.eye(4) - Ad, Bd) + Dd)[0, 0] for zk in z]
    h_ours = d.gain * np.prod(z[:, None] - d.zeros, axis=1) / np.prod(z[:, None] - d.poles, axis=1)
    np.testing.assert_allclose(h_ours, h_scipy, rtol=1e-10)
    # The denominators: both Π(z - q) of the same poles (eigenvalues of Ad, e^{pT}), sums of O(1)
    # products: a few ulps of the largest coefficient.
    _, den = scipy.signal.ss2tf(Ad, Bd, Cd, Dd)
    np.testing.assert_allclose(d.discrete.den[0][0], den / den[0], rtol=0, atol=1e-13)
    # The poles against the eigenvalues of scipy's Ad: its eigenvectors are well conditioned (distinct
    # poles, none within 1e-3 of another), so the eigenvalues hold to ~1e-15: rtol 1e-12.
    np.testing.assert_allclose(np.sort_complex(d.poles.astype(complex)),
                               np.sort_complex(np.linalg.eigvals(Ad)), rtol=1e-12)


@pytest.mark.parametrize("method", METHODS)
def test_state_space_input_gives_the_transfer_function_result(method):
    # The same plant as a state space (eigenvalues, invariant zeros) and as a polynomial ratio (np.roots):
    # the arm's roots are well separated, both routes find them to ~1e-15 relative (measured 2e-15).
    a, b = discretize(ARM.ss(), 1e-3, method), discretize(ARM.tf(), 1e-3, method)
    scale = np.max(np.abs(b.discrete.num[0][0]))
    np.testing.assert_allclose(a.discrete.num[0][0], b.discrete.num[0][0], rtol=1e-12, atol=1e-12 * scale)
    np.testing.assert_allclose(a.discrete.den[0][0], b.discrete.den[0][0], rtol=0, atol=1e-12)
    assert nearest(a.poles, b.poles.astype(complex)) < 1e-12
    assert nearest(a.zeros, b.zeros.astype(complex)) < 1e-12


def test_tustin_maps_eq_4_2_beta_and_gamma():
    T = 1e-2
    # eq 4.2: β = 0.93112947 is the image of the lead zero s = -1/0.1402; γ = 0.99700449 of s = -0.3
    # (errata); the lag's pole at s = 0 goes to z = 1, the (1 - z⁻¹) of eq 4.2.
    lead = discretize(control.tf([0.1402, 1.0], [1.0]), T, "tustin")
    lag = discretize(control.tf([1.0, 0.3], [1.0, 0.0]), T, "tustin")
    beta, gamma = float(lead.zeros[0]), float(lag.zeros[0])
    # The closed forms (1 - T/0.2804)/(1 + T/0.2804) and (1 - 0.0015)/(1 + 0.0015), in another arrangement of
    # the same operations: a few ulps.
    assert beta == pytest.approx((1 - T / 0.2804) / (1 + T / 0.2804), abs=1e-15)
    assert gamma == pytest.approx((1 - 0.3 * T / 2) / (1 + 0.3 * T / 2), abs=1e-15)
    # The thesis's 8 decimals are these truncated (0.9311294766, 0.9970044933): what the print holds.
    assert math.floor(beta * 1e8) == 93112947 and math.floor(gamma * 1e8) == 99700449
    assert lag.poles.tolist() == [1.0]


@pytest.mark.parametrize("prewarp", [None, 50.0, 260.0])
def test_tustin_coefficients_are_the_exact_substitution(prewarp):
    # The substitution done in exact fractions is the reference: ours agrees to a few ulps (measured 1e-16
    # of the largest coefficient). python-control's (bilinear on a state space, then back to a polynomial
    # ratio) agrees to the precision its route keeps: the numerator, a difference of two characteristic
    # polynomials of size ~1 that leaves ~1e-3, holds ~1e-7 relative; the denominator ~1e-14.
    P, T = oei_bender_plant(), 1e-3
    d = discretize(P, T, "tustin", prewarp=prewarp)
    K = 2.0 / T if prewarp is None else prewarp / math.tan(prewarp * T / 2)
    num, den = exact_substitution(P.num[0][0], P.den[0][0], K, -K, 1.0, 1.0)
    np.testing.assert_allclose(d.discrete.num[0][0], num, rtol=0, atol=1e-14 * np.max(np.abs(num)))
    np.testing.assert_allclose(d.discrete.den[0][0], den, rtol=0, atol=1e-14 * np.max(np.abs(den)))
    ref = control.sample_system(P, T, "tustin", prewarp_frequency=prewarp)
    lead = ref.den[0][0][0]
    np.testing.assert_allclose(ref.den[0][0] / lead, den, rtol=0, atol=1e-12)
    np.testing.assert_allclose(ref.num[0][0] / lead, num, rtol=1e-5)


def test_prewarp_matches_the_response_exactly_at_its_frequency():
    # At the prewarp frequency the rule is exact: continuous (polyval at 260j) and discrete (the factored form
    # at e^{j 0.52}) agree to the ~1e-15 each is computed with; rel 1e-12.
    P, T, w0 = oei_bender_plant(), 2e-3, 260.0
    c = discretize(P, T, "tustin", prewarp=w0).bode([w0])
    assert c.discrete[0] == pytest.approx(c.continuous[0], rel=1e-12)
    plain = discretize(P, T, "tustin").bode([w0])
    assert abs(plain.discrete[0] / plain.continuous[0] - 1) > 1e-2   # without prewarp the peak moves


def test_forward_and_backward_rules_on_a_lowpass():
    a, T = 20.0, 1e-2
    lowpass = control.tf([a], [1.0, a])
    f = discretize(lowpass, T, "forward")        # s = (z - 1)/T
    b = discretize(lowpass, T, "backward")       # s = (z - 1)/(T z)
    # The maps 1 + pT and 1/(1 - pT) of p = -20 (np.roots: exact for a first-order polynomial).
    assert f.poles.tolist() == [1 - a * T]
    assert b.poles.tolist() == [1 / (1 + a * T)]
    # Same as python-control's Euler and backward-difference rules: two or three operations per coefficient.
    for d, m in ((f, "euler"), (b, "backward_diff")):
        ref = control.sample_system(lowpass, T, m)
        np.testing.assert_allclose(d.discrete.den[0][0], ref.den[0][0] / ref.den[0][0][0], rtol=1e-14)
        np.testing.assert_allclose(d.discrete.num[0][0], ref.num[0][0] / ref.den[0][0][0], rtol=1e-14,
                                   atol=1e-15)


def test_backward_rule_gives_pasch_eq_ii3():
    Kv, Ka, tau = 0.03, 2e-4, 2e-3
    d = discretize(control.tf([Ka, Kv, 1.0], [1.0]), tau, "backward")     # eq ii1: 1 + Kv s + Ka s²
    # eq ii3: ((τ² + Kv τ + Ka) X_n - (Kv τ + 2 Ka) X_{n-1} + Ka X_{n-2}) / τ², i.e. over z² in z. Sums of
    # three positive terms each way: a few ulps.
    ii3 = np.array([tau ** 2 + Kv * tau + Ka, -(Kv * tau + 2 * Ka), Ka]) / tau ** 2
    np.testing.assert_allclose(d.discrete.num[0][0], ii3, rtol=1e-14)
    assert d.discrete.den[0][0].tolist() == [1.0, 0.0, 0.0]
    # Improper by two: two poles at the backward image of s = ∞, z = 0; zeros the images of -50 and -100.
    assert d.poles.tolist() == [0.0, 0.0]
    assert sorted(d.zeros.tolist()) == pytest.approx([1 / 1.2, 1 / 1.1], abs=1e-15)
    # Eq ii2 as printed, s = (1 - z)/(T z), gives (τ² - Kv τ + Ka, Kv τ - 2 Ka, Ka)/τ²: not eq ii3.
    printed, _ = _substitute(np.array([Ka, Kv, 1.0]), np.array([1.0]), -1.0, 1.0, tau, 0.0)
    assert not np.allclose(printed, ii3)
    np.testing.assert_allclose(printed, np.array([tau ** 2 - Kv * tau + Ka, Kv * tau - 2 * Ka, Ka]) / tau ** 2,
                               rtol=1e-14)


def test_matched_maps_poles_and_zeros_and_dc_gain():
    P, T = control.zpk([-2.0], [-1.0, -5.0 + 3j, -5.0 - 3j], 10.0), 0.05
    d = discretize(P, T, "matched")
    # e^{pT} of roots found to a few ulps (np.roots here, python-control's poles() there): rtol 1e-13.
    np.testing.assert_allclose(np.sort_complex(d.poles.astype(complex)), np.sort_complex(np.exp(P.poles() * T)),
                               rtol=1e-13)
    # Relative degree 2: one zero at z = -1 besides e^{-2T}, one sample of delay left.
    np.testing.assert_allclose(np.sort(d.zeros.real), [-1.0, math.exp(-2 * T)], rtol=1e-13)
    # The DC gain from the coefficients, N(1)/D(1): D(1) = Σ a_k is 3e-3 against Σ|a_k| = 5, so it holds to
    # ~1e-12; rel 1e-10.
    assert d.discrete.dcgain() == pytest.approx(P.dcgain(), rel=1e-10)
    # python-control's 'matched' (no integrator here) has the same poles, zeros (bar the z = -1) and DC gain,
    # each root to the precision its rounded coefficients give (root_error_bound, here ~1e-15), x100.
    ref = control.sample_system(P, T, "matched")
    for found, ours, coeffs in ((ref.poles(), d.poles, ref.den[0][0]), (ref.zeros(), [math.exp(-2 * T)],
                                                                          ref.num[0][0])):
        ours = np.asarray(ours, complex)
        assert nearest(found, ours) <= 100 * np.max(root_error_bound(coeffs, ours))
    assert ref.dcgain() == pytest.approx(d.discrete.dcgain(), rel=1e-10)


def test_matched_on_eq_2_24_no_nan_and_low_frequency_match():
    P, T = oei_bender_plant(), 1e-4
    d = discretize(P, T, "matched")
    assert np.all(np.isfinite(d.discrete.num[0][0])) and np.all(np.isfinite(d.discrete.den[0][0]))
    # The DC gains agree by construction; the rule departs from the continuous magnitude at second order in
    # ωT (measured 0.04 (ωT)² here and for the servo below, 3e-6 (ωT)² for the high pass): within
    # 10 (ωT)², above a floor of 1e-11 for the rounding of the two responses (measured 2e-13).
    w = np.array([1e-3, 1e-2, 0.1, 1.0])
    c = d.bode(w)
    np.testing.assert_array_less(np.abs(c.discrete_magnitude / c.continuous_magnitude - 1),
                                 10 * (w * T) ** 2 + 1e-11)
    np.testing.assert_allclose(np.sort_complex(d.poles.astype(complex)), np.sort_complex(np.exp(P.poles() * T)),
                               rtol=1e-13)
    # python-control agrees where it works (no integrator), to the precision of the roots of its coefficients:
    # here, with every pole within 0.03 of z = 1, ~1e-8 (root_error_bound), x100.
    ref = control.sample_system(P, T, "matched")
    ours = d.poles.astype(complex)
    assert nearest(ref.poles(), ours) <= 100 * np.max(root_error_bound(ref.den[0][0], ours))


def test_matched_with_an_integrator_matches_the_low_frequency_asymptote():
    servo, T = DcServo(2e-4, 1e-3), 1e-3          # poles 0 and -5
    d = discretize(servo.tf(), T, "matched")
    assert np.all(np.isfinite(d.discrete.num[0][0]))
    # As above, within 10 (ωT)² of the continuous magnitude once the low-frequency asymptotes agree.
    w = np.array([1e-3, 1e-2, 0.1, 0.5])
    c = d.bode(w)
    np.testing.assert_array_less(np.abs(c.discrete_magnitude / c.continuous_magnitude - 1),
                                 10 * (w * T) ** 2 + 1e-11)
    assert 1.0 in d.poles.tolist() and -1.0 in d.zeros.tolist()
    # A zero at the origin (high-pass s/(s + a)) takes the same route with m = -1.
    w, T = np.array([1e-3, 1e-2, 0.1]), 1e-2
    hp = discretize(control.tf([1.0, 0.0], [1.0, 4.0]), T, "matched").bode(w)
    np.testing.assert_array_less(np.abs(hp.discrete_magnitude / hp.continuous_magnitude - 1),
                                 10 * (w * T) ** 2 + 1e-11)


def test_python_control_matched_fails_with_an_integrator():
    # The reason for our own matched method: python-control 0.10.2 divides by a zero mapped gain.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        ref = control.sample_system(DcServo(2e-4, 1e-3).tf(), 1e-3, "matched")
    if np.all(np.isfinite(ref.num[0][0])):
        pytest.skip("python-control's matched method handles integrators in this version")
    assert np.any(np.isnan(ref.num[0][0]))


def test_mimo_state_space_zoh_and_tustin():
    for method in ("zoh", "tustin"):
        d = discretize(ARM.ss(load_angle=True), 1e-3, method)
        assert d.discrete.noutputs == 2 and d.zeros is None and d.discrete.dt == 1e-3
        siso = discretize(ARM.tf(), 1e-3, method)
        # Both the exact images of the same poles, from eigenvalues of the 4-state model and from np.roots
        # of its characteristic polynomial (distinct, well separated: a few ulps).
        assert nearest(d.poles, siso.poles.astype(complex)) < 1e-12
        with pytest.raises(InputError):
            d.bode()


def test_discretisation_record_and_bode_comparison(eq_3_9):
    with pytest.raises(dataclasses.FrozenInstanceError):
        eq_3_9.period = 1.0
    assert eq_3_9.discrete.dt == 1e-4 and eq_3_9.method == "zoh" and eq_3_9.prewarp is None
    # Fig 3.11: the CT and DT responses are equivalent; up to Nyquist/10 within 0.1 dB (the thesis's word:
    # measured 0.036 dB, the hold's own sinc droop and its effect on the resonance), and in phase but for the
    # hold's half-sample lag ωT/2 (9° at Nyquist/10), which leaves 5e-5° (a second-order effect): atol 1e-3°.
    # Neither is rounding: both responses are evaluated from roots known to ~1e-15.
    w = np.logspace(-1, math.log10(eq_3_9.nyquist / 10), 50)
    c = eq_3_9.bode(w)
    assert np.max(np.abs(c.magnitude_error_db())) < 0.1
    np.testing.assert_allclose(c.phase_error(), -np.degrees(w * 1e-4 / 2), atol=1e-3)
    # The ZOH keeps the DC gain exactly (step invariance): at 0.1 rad/s the magnitudes agree to 1e-9 dB.
    assert abs(c.magnitude_error_db()[0]) < 1e-9
    # No integrator: the phase starts on the principal branch (-24.09° at 0.1 rad/s, mostly the -0.245 pole):
    # the closed form Σ atan of the zeros minus the poles, to rounding.
    s0 = 0.1j
    expected = math.degrees(sum(np.angle(s0 - z) for z in (-30 + 100j, -30 - 100j))
                            - sum(np.angle(s0 - p) for p in (-0.245, -3, -55 + 260j, -55 - 260j)))
    assert c.continuous_phase[0] == pytest.approx(expected, abs=1e-9)
    with pytest.raises(InputError) as e:
        eq_3_9.bode([1.1 * eq_3_9.nyquist])
    assert e.value.key == "frequencies"


def test_figures_have_bode_and_z_plane():
    from matplotlib.figure import Figure
    d = discretize(DcServo(2e-4, 1e-3).tf(), 1e-2, "zoh", label="servo")
    figs = d.figures()
    assert list(figs) == ["servo: zoh"] and len(d.plot()) == 1
    fig = figs["servo: zoh"]
    assert isinstance(fig, Figure) and len(fig.axes) == 3
    # Poles at 0 and -5 rad/s at T = 10 ms: z = 1 and 0.951, within w_plane.CROWDED (0.1) of 1, so the roots are
    # drawn in the w-plane, w = (2/T)(z - 1)/(z + 1), where the ZOH images sit on the continuous poles (to
    # (pT)^2/12).
    ax_w = fig.axes[2]
    assert ax_w.get_title().startswith("w-plane") and ax_w.get_xlabel() == "Re w [1/s]"
    poles = next(line for line in ax_w.lines if line.get_label() == "poles").get_xydata()
    np.testing.assert_allclose(np.sort(poles[:, 0]), [-5.0, 0.0], atol=5 * (5e-2) ** 2 / 12 * 1.01)
    # At T = 0.2 s the pole at -5 maps to z = e^-1 = 0.37: the z-plane with its unit circle.
    ax_z = discretize(DcServo(2e-4, 1e-3).tf(), 0.2, "zoh", label="servo").figures()["servo: zoh"].axes[2]
    assert ax_z.get_title() == "z-plane"
    circle = ax_z.lines[0].get_xydata()
    np.testing.assert_allclose(np.hypot(circle[:, 0], circle[:, 1]), 1.0)


@pytest.mark.parametrize("period", [0.0, -1e-3, float("nan"), "fast"])
def test_bad_period(period):
    with pytest.raises(InputError) as e:
        discretize(control.tf([1.0], [1.0, 1.0]), period, "zoh")
    assert e.value.key == "period"


def test_unknown_method_lists_the_methods():
    with pytest.raises(InputError) as e:
        discretize(control.tf([1.0], [1.0, 1.0]), 1e-3, "euler")
    assert e.value.key == "method"
    assert all(repr(m) in str(e.value) for m in METHODS)


@pytest.mark.parametrize("method", ["zoh", "matched"])
def test_improper_rejected_where_a_proper_system_is_needed(method):
    with pytest.raises(InputError) as e:
        discretize(control.tf([1.0, 1.0, 0.0], [1.0, 2.0]), 1e-3, method)
    assert e.value.key == "system" and "proper" in str(e.value)


def test_other_bad_systems():
    with pytest.raises(InputError, match="finite"):
        discretize(control.tf([float("nan")], [1.0, 1.0]), 1e-3, "tustin")
    with pytest.raises(InputError, match="continuous"):
        discretize(control.tf([1.0], [1.0, 0.5], 1e-3), 1e-3, "zoh")
    with pytest.raises(InputError, match="TransferFunction or StateSpace"):
        discretize(([1.0], [1.0, 1.0]), 1e-3, "zoh")
    with pytest.raises(InputError, match="SISO"):
        discretize(ARM.ss(load_angle=True), 1e-3, "matched")


def test_prewarp_checks():
    P, T = oei_bender_plant(), 1e-3
    for w in (math.pi / T, 2 * math.pi / T, 0.0, -5.0):
        with pytest.raises(InputError) as e:
            discretize(P, T, "tustin", prewarp=w)
        assert e.value.key == "prewarp"
    with pytest.raises(InputError, match="tustin"):
        discretize(P, T, "zoh", prewarp=10.0)


def test_phase_branch_follows_the_integrators():
    # 1/s² starts at -180° (not +180°), 1/(s(Js + b)) near -90°; the discrete phase on the same branch.
    # The ZOH of 1/s² is T²(z + 1)/(2(z - 1)²), whose phase on the unit circle is exactly -180° - ωT/2:
    # rounding only (atol 1e-9°).
    w = np.array([0.01, 0.1, 1.0])
    c = discretize(control.tf([1.0], [1.0, 0.0, 0.0]), 0.1, "zoh").bode(w)
    np.testing.assert_allclose(c.continuous_phase, -180.0, rtol=0, atol=1e-9)
    np.testing.assert_allclose(c.phase_error(), -np.degrees(w * 0.1 / 2), rtol=0, atol=1e-9)
    # 1/(s(Js + b)): -90° - atan(ωJ/b) exactly; the matched equivalent on the same branch, within 0.2°
    # (its zero at z = -1 and the poles' images leave a small lead at these ω, not a turn).
    w = np.array([1e-3, 1e-2])
    c = discretize(DcServo(2e-4, 1e-3).tf(), 1e-2, "matched").bode(w)
    np.testing.assert_allclose(c.continuous_phase, -90.0 - np.degrees(np.arctan(w * 0.2)), rtol=0, atol=1e-9)
    assert c.discrete_phase == pytest.approx(-90.0, abs=0.2)
