"""Discrete equivalents: ZOH (Oei 1996, eqs 3.7-3.9), Tustin (eqs 4.1-4.2), the forward and
backward rules (Pasch 1984, appendix ii, eqs ii1-ii3) and matched pole-zero."""

import dataclasses
import math
import warnings

import control
import numpy as np
import pytest
import scipy.signal

from axislab.design.discretisation import METHODS, _substitute, discretize
from axislab.design.plants import CompliantArm, DcServo, oei_bender_plant
from axislab.exceptions import InputError

ARM = CompliantArm(5e-4, 2e-3, 2e-2, 1e-2, 33.0, load_stiffness=1e-3, amplifier_gain=1.5, motor_constant=0.3)


def assert_sig_figs(actual, expected, figures):
    """|actual - expected| within half a unit of the last of ``figures`` significant figures of expected."""
    for a, e in zip(np.atleast_1d(actual), np.atleast_1d(expected), strict=True):
        half_unit = 0.5 * 10.0 ** (math.floor(math.log10(abs(e))) - figures + 1)
        assert abs(a - e) <= half_unit, (a, e, figures)


@pytest.fixture(scope="module")
def eq_3_9():
    return discretize(oei_bender_plant(), 1e-4, "zoh")


def test_zoh_of_eq_2_24_gives_eq_3_9_coefficients(eq_3_9):
    num, den = eq_3_9.discrete.num[0][0], eq_3_9.discrete.den[0][0]
    # In powers of z⁻¹ the ZOH result is (b1 z⁻¹ + ... + b4 z⁻⁴)/(1 + a1 z⁻¹ + ... + a4 z⁻⁴): num in z has
    # degree 3, den degree 4 (one sample of delay). Eq 3.9 prints the same numerator; its denominator's
    # powers are shifted by one (z⁻¹ ... z⁻⁵), which read literally would cancel that delay.
    assert len(num) == 4 and len(den) == 5 and den[0] == 1.0
    # eq 3.9 numerator: 3.4936e-8 z⁻¹ - 3.4785e-8 z⁻² - 3.4809e-8 z⁻³ + 3.4666e-8 z⁻⁴.
    assert_sig_figs(num, [3.4936e-8, -3.4785e-8, -3.4809e-8, 3.4666e-8], 4)
    # eq 3.9 denominator: [z⁻¹] - 3.9880 [z⁻²] + 5.9648 [z⁻³] - 3.9655 [z⁻⁴] + 0.98874 [z⁻⁵].
    assert_sig_figs(den, [1.0, -3.9880, 5.9648, -3.9655, 0.98874], 4)


def test_zoh_of_eq_2_24_poles_and_zeros(eq_3_9):
    poles = np.sort_complex(eq_3_9.poles.astype(complex))
    # Step invariance maps poles exactly by z = e^{sT}.
    np.testing.assert_allclose(poles, np.sort_complex(np.exp(oei_bender_plant().poles() * 1e-4)), rtol=1e-7)
    # eq 3.9's text: poles at 0.9997, 0.99997 and 0.99418 ± 2.5854e-2 j.
    real = np.sort(poles[np.abs(poles.imag) < 1e-12].real)
    assert real == pytest.approx([0.9997, 0.99997], abs=1e-5)
    pair = poles[poles.imag > 0][0]
    assert_sig_figs([pair.real, pair.imag], [0.99418, 2.5854e-2], 5)
    # eq 3.9's text: zeros at -1 and 0.90695 ± 9.9698e-3 j; 0.90695 is a dropped digit for 0.99695 (errata).
    zeros = eq_3_9.zeros.astype(complex)
    sampling_zero = zeros[np.abs(zeros.imag) < 1e-12].real
    assert sampling_zero == pytest.approx([-1.0], abs=2e-3)
    z = zeros[zeros.imag > 0][0]
    assert_sig_figs([z.real, z.imag], [0.99695, 9.9698e-3], 5)
    assert abs(z.real - 0.90695) > 0.08


@pytest.mark.parametrize("T,tol", [(1e-3, 1e-8), (1e-4, 1e-4)])
def test_zoh_is_step_invariant(T, tol):
    # Independent: the continuous step response from partial fractions of P(s)/s (scipy.signal.residue)
    # at t = kT equals the discrete step response (Oei, section 3.1: "the step response is preserved").
    # At T = 1e-4 s the poles crowd z = 1 and the coefficient form itself is ill-conditioned (the
    # denominator sums to ~1e-12): running it as a difference equation drifts by ~1e-5 over 0.3 s.
    P = oei_bender_plant()
    d = discretize(P, T, "zoh")
    r, p, _ = scipy.signal.residue(P.num[0][0], np.polymul(P.den[0][0], [1.0, 0.0]))
    t = np.arange(round(0.3 / T)) * T
    y_c = np.real(np.exp(np.outer(t, p)) @ r)
    b = np.concatenate([[0.0], d.discrete.num[0][0]])
    y_d = scipy.signal.lfilter(b, d.discrete.den[0][0], np.ones_like(t))
    np.testing.assert_allclose(y_d, y_c, atol=tol * np.max(np.abs(y_c)))


def test_zoh_matches_scipy_cont2discrete_for_the_compliant_arm():
    T = 1e-3
    sys = ARM.ss()
    Ad, Bd, Cd, Dd, _ = scipy.signal.cont2discrete((sys.A, sys.B, sys.C, sys.D), T, method="zoh")
    num, den = scipy.signal.ss2tf(Ad, Bd, Cd, Dd)
    num = np.trim_zeros(num[0], "f")
    d = discretize(ARM.tf(), T, "zoh")
    np.testing.assert_allclose(d.discrete.den[0][0], den / den[0], rtol=1e-9)
    np.testing.assert_allclose(d.discrete.num[0][0], num / den[0], rtol=1e-6)
    np.testing.assert_allclose(np.sort_complex(d.poles.astype(complex)),
                               np.sort_complex(np.linalg.eigvals(Ad)), rtol=1e-9)


@pytest.mark.parametrize("method", METHODS)
def test_state_space_input_gives_the_transfer_function_result(method):
    a, b = discretize(ARM.ss(), 1e-3, method), discretize(ARM.tf(), 1e-3, method)
    np.testing.assert_allclose(a.discrete.num[0][0], b.discrete.num[0][0], rtol=1e-6,
                               atol=1e-9 * np.max(np.abs(b.discrete.num[0][0])))
    np.testing.assert_allclose(a.discrete.den[0][0], b.discrete.den[0][0], rtol=1e-9)


def test_tustin_maps_eq_4_2_beta_and_gamma():
    T = 1e-2
    # eq 4.2: β = 0.93112947 is the image of the lead zero s = -1/0.1402; γ = 0.99700449 of s = -0.3
    # (errata); the lag's pole at s = 0 goes to z = 1, the (1 - z⁻¹) of eq 4.2.
    # The thesis truncates to 8 decimals: (1 - T/0.2804)/(1 + T/0.2804) = 0.9311294766.
    lead = discretize(control.tf([0.1402, 1.0], [1.0]), T, "tustin")
    assert float(lead.zeros[0]) == pytest.approx(0.93112947, abs=1e-8)
    lag = discretize(control.tf([1.0, 0.3], [1.0, 0.0]), T, "tustin")
    assert float(lag.zeros[0]) == pytest.approx(0.99700449, abs=1e-8)
    assert lag.poles.tolist() == [1.0]


@pytest.mark.parametrize("prewarp", [None, 50.0, 260.0])
def test_tustin_agrees_with_python_control(prewarp):
    P, T = oei_bender_plant(), 1e-3
    d = discretize(P, T, "tustin", prewarp=prewarp)
    ref = control.sample_system(P, T, "tustin", prewarp_frequency=prewarp)
    lead = ref.den[0][0][0]
    np.testing.assert_allclose(d.discrete.den[0][0], ref.den[0][0] / lead, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(d.discrete.num[0][0], ref.num[0][0] / lead, rtol=1e-6, atol=1e-14)


def test_prewarp_matches_the_response_exactly_at_its_frequency():
    P, T, w0 = oei_bender_plant(), 2e-3, 260.0
    c = discretize(P, T, "tustin", prewarp=w0).bode([w0])
    assert c.discrete[0] == pytest.approx(c.continuous[0], rel=1e-9)
    plain = discretize(P, T, "tustin").bode([w0])
    assert abs(plain.discrete[0] / plain.continuous[0] - 1) > 1e-2   # without prewarp the peak moves


def test_forward_and_backward_rules_on_a_lowpass():
    a, T = 20.0, 1e-2
    lowpass = control.tf([a], [1.0, a])
    f = discretize(lowpass, T, "forward")        # s = (z - 1)/T
    b = discretize(lowpass, T, "backward")       # s = (z - 1)/(T z)
    assert f.poles.tolist() == pytest.approx([1 - a * T])
    assert b.poles.tolist() == pytest.approx([1 / (1 + a * T)])
    # Same as python-control's Euler and backward-difference rules.
    for d, m in ((f, "euler"), (b, "backward_diff")):
        ref = control.sample_system(lowpass, T, m)
        np.testing.assert_allclose(d.discrete.den[0][0], ref.den[0][0] / ref.den[0][0][0], rtol=1e-12)
        np.testing.assert_allclose(d.discrete.num[0][0], ref.num[0][0] / ref.den[0][0][0], rtol=1e-12,
                                   atol=1e-15)


def test_backward_rule_gives_pasch_eq_ii3():
    Kv, Ka, tau = 0.03, 2e-4, 2e-3
    d = discretize(control.tf([Ka, Kv, 1.0], [1.0]), tau, "backward")     # eq ii1: 1 + Kv s + Ka s²
    # eq ii3: ((τ² + Kv τ + Ka) X_n - (Kv τ + 2 Ka) X_{n-1} + Ka X_{n-2}) / τ², i.e. over z² in z.
    ii3 = np.array([tau ** 2 + Kv * tau + Ka, -(Kv * tau + 2 * Ka), Ka]) / tau ** 2
    np.testing.assert_allclose(d.discrete.num[0][0], ii3, rtol=1e-12)
    assert d.discrete.den[0][0].tolist() == [1.0, 0.0, 0.0]
    # Eq ii2 as printed, s = (1 - z)/(T z), gives (τ² - Kv τ + Ka, Kv τ - 2 Ka, Ka)/τ²: not eq ii3.
    printed, _ = _substitute(np.array([Ka, Kv, 1.0]), np.array([1.0]), -1.0, 1.0, tau, 0.0)
    assert not np.allclose(printed, ii3)
    np.testing.assert_allclose(printed, np.array([tau ** 2 - Kv * tau + Ka, Kv * tau - 2 * Ka, Ka]) / tau ** 2)


def test_matched_maps_poles_and_zeros_and_dc_gain():
    P, T = control.zpk([-2.0], [-1.0, -5.0 + 3j, -5.0 - 3j], 10.0), 0.05
    d = discretize(P, T, "matched")
    np.testing.assert_allclose(np.sort_complex(d.poles.astype(complex)), np.sort_complex(np.exp(P.poles() * T)),
                               rtol=1e-14)
    # Relative degree 2: one zero at z = -1 besides e^{-2T}, one sample of delay left.
    np.testing.assert_allclose(np.sort(d.zeros.real), [-1.0, math.exp(-2 * T)], rtol=1e-14)
    assert d.discrete.dcgain() == pytest.approx(P.dcgain(), rel=1e-10)
    # python-control's 'matched' (no integrator here) has the same poles, zeros (bar the z = -1) and DC gain.
    ref = control.sample_system(P, T, "matched")
    np.testing.assert_allclose(np.sort_complex(ref.poles()), np.sort_complex(d.poles.astype(complex)), rtol=1e-9)
    np.testing.assert_allclose(ref.zeros(), [math.exp(-2 * T)], rtol=1e-9)
    assert ref.dcgain() == pytest.approx(d.discrete.dcgain(), rel=1e-9)


def test_matched_on_eq_2_24_no_nan_and_low_frequency_match():
    P, T = oei_bender_plant(), 1e-4
    d = discretize(P, T, "matched")
    assert np.all(np.isfinite(d.discrete.num[0][0])) and np.all(np.isfinite(d.discrete.den[0][0]))
    c = d.bode([1e-3, 1e-2, 0.1, 1.0])
    np.testing.assert_allclose(c.discrete_magnitude, c.continuous_magnitude, rtol=1e-2)
    np.testing.assert_allclose(np.sort_complex(d.poles.astype(complex)), np.sort_complex(np.exp(P.poles() * T)),
                               rtol=1e-14)
    ref = control.sample_system(P, T, "matched")   # agrees where it works: no integrator
    np.testing.assert_allclose(np.sort_complex(ref.poles()), np.sort_complex(d.poles.astype(complex)), rtol=1e-7)


def test_matched_with_an_integrator_matches_the_low_frequency_asymptote():
    servo, T = DcServo(2e-4, 1e-3), 1e-3          # poles 0 and -5
    d = discretize(servo.tf(), T, "matched")
    assert np.all(np.isfinite(d.discrete.num[0][0]))
    w = np.array([1e-3, 1e-2, 0.1, 0.5])
    c = d.bode(w)
    np.testing.assert_allclose(c.discrete_magnitude, c.continuous_magnitude, rtol=1e-2)
    assert 1.0 in d.poles.tolist() and -1.0 in d.zeros.tolist()
    # A zero at the origin (high-pass s/(s + a)) takes the same route with m = -1.
    hp = discretize(control.tf([1.0, 0.0], [1.0, 4.0]), 1e-2, "matched").bode([1e-3, 1e-2, 0.1])
    np.testing.assert_allclose(hp.discrete, hp.continuous, rtol=1e-2)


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
        np.testing.assert_allclose(d.discrete.den[0][0], siso.discrete.den[0][0], rtol=1e-8)
        with pytest.raises(InputError):
            d.bode()


def test_discretisation_record_and_bode_comparison(eq_3_9):
    with pytest.raises(dataclasses.FrozenInstanceError):
        eq_3_9.period = 1.0
    assert eq_3_9.discrete.dt == 1e-4 and eq_3_9.method == "zoh" and eq_3_9.prewarp is None
    # Fig 3.11: the CT and DT responses are equivalent; up to Nyquist/10 within 0.1 dB, and in phase
    # but for the hold's half-sample lag ωT/2 (9° at Nyquist/10).
    w = np.logspace(-1, math.log10(eq_3_9.nyquist / 10), 50)
    c = eq_3_9.bode(w)
    assert np.max(np.abs(c.magnitude_error_db())) < 0.1
    np.testing.assert_allclose(c.phase_error(), -np.degrees(w * 1e-4 / 2), atol=0.05)
    # No integrator: the phase starts on the principal branch (-24° at 0.1 rad/s, mostly the -0.245 pole).
    assert c.continuous_phase[0] == pytest.approx(np.degrees(np.angle(c.continuous[0])))
    assert c.continuous_phase[0] == pytest.approx(-24.09, abs=0.01)
    with pytest.raises(InputError) as e:
        eq_3_9.bode([1.1 * eq_3_9.nyquist])
    assert e.value.key == "frequencies"


def test_plot_has_bode_and_z_plane():
    from matplotlib.figure import Figure
    fig = discretize(DcServo(2e-4, 1e-3).tf(), 1e-2, "zoh").plot()
    assert isinstance(fig, Figure) and len(fig.axes) == 3
    ax_z = fig.axes[2]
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
    c = discretize(control.tf([1.0], [1.0, 0.0, 0.0]), 0.1, "zoh").bode([0.01, 0.1, 1.0])
    np.testing.assert_allclose(c.continuous_phase, -180.0)
    np.testing.assert_allclose(c.phase_error(), -np.degrees(np.array([0.01, 0.1, 1.0]) * 0.1 / 2), atol=1e-6)
    c = discretize(DcServo(2e-4, 1e-3).tf(), 1e-2, "matched").bode([1e-3, 1e-2])
    assert c.continuous_phase == pytest.approx(-90.0, abs=0.2)
    assert c.discrete_phase == pytest.approx(-90.0, abs=0.2)
