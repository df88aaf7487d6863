"""Identification from a frequency response and from a step error: Oei (1996), Oei (1996),
section 2.5 (eqs 2.17-2.24)."""

import math
import pathlib

import control
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from matplotlib.figure import Figure

from axislab import InputError
from axislab.identify import (FrequencyResponseFit, fit_frequency_response, pole_from_steady_state_error,
                              read_frequency_response_csv)

EXAMPLE = pathlib.Path(__file__).resolve().parent.parent / "examples" / "bender-tach-response.csv"

# eq 2.18: P''(s) = 7 (s + 30 ± 100j) / ((s + 3)(s + 55 ± 260j)), measured 4.5-2586 rad/s (section 2.5.1)
GAIN_2_18 = 7.0
POLES_2_18 = np.array([-3, -55 + 260j, -55 - 260j])
ZEROS_2_18 = np.array([-30 + 100j, -30 - 100j])
SHAPE_2_18 = dict(real_poles=1, complex_poles=1, real_zeros=0, complex_zeros=1)
BAND = np.geomspace(4.5, 2586, 200)


def response(w, gain, poles, zeros, delay=0.0):
    s = 1j * np.asarray(w, dtype=float)
    h = gain * np.exp(-s * delay)
    for z in zeros:
        h = h * (s - z)
    for p in poles:
        h = h / (s - p)
    return h


def measure(h, seed):
    """The noise model of the brief: 2 % multiplicative Gaussian on magnitude, 1° Gaussian on phase."""
    rng = np.random.default_rng(seed)
    return abs(h) * (1 + 0.02 * rng.standard_normal(h.size)), np.angle(h, deg=True) + rng.standard_normal(h.size)


def worst_relative(fitted, true):
    """max |p_fit - p_true| / |p_true| over the roots, each matched to its nearest."""
    fitted = list(fitted)
    assert len(fitted) == len(true)
    worst = 0.0
    for t in true:
        k = int(np.argmin([abs(f - t) for f in fitted]))
        worst = max(worst, abs(fitted.pop(k) - t) / abs(t))
    return worst


def fit_2_18(seed, w=BAND, **kw):
    m, ph = measure(response(w, GAIN_2_18, POLES_2_18, ZEROS_2_18), seed)
    return fit_frequency_response(w, m, ph, **SHAPE_2_18, **kw)


# Tolerances. With the brief's noise (2 % / 1° on 200 points) the roots' standard errors are 0.1-0.3 %
# (docs/identify.md: 0.12 % for the real pole below the band, less for the others): 3 % is ten of them, for
# any seed. Noise-free data are recovered to the least squares' stopping tolerance (xtol = ftol = 1e-8 in
# the log parameters: ~1e-8 relative): 1e-6. The same problem posed twice runs the same arithmetic.


def test_eq_2_18_recovered_within_3_percent():
    fit = fit_2_18(seed=0)
    assert fit.success
    assert worst_relative(fit.poles, POLES_2_18) < 0.03     # eq 2.18: -3, -55 ± 260j
    assert worst_relative(fit.zeros, ZEROS_2_18) < 0.03     # eq 2.18: -30 ± 100j
    assert fit.gain == pytest.approx(GAIN_2_18, rel=0.03)   # eq 2.18: 7
    # the residuals are the noise put in: 2 % ≈ 0.17 dB, 1°; an rms of 200 draws varies by ~1/√200 = 7 %
    # of itself, so these ranges are five of those
    assert 0.1 < fit.rms_magnitude_db < 0.25 and 0.7 < fit.rms_phase_deg < 1.3
    assert fit.status == "ok" and fit.warnings == ()
    assert fit.delay == 0.0 and fit.integrators == 0


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5])
def test_eq_2_18_recovered_for_several_noise_seeds(seed):
    fit = fit_2_18(seed)
    assert worst_relative(fit.poles, POLES_2_18) < 0.03     # eq 2.18
    assert worst_relative(fit.zeros, ZEROS_2_18) < 0.03     # eq 2.18
    assert fit.gain == pytest.approx(GAIN_2_18, rel=0.03)   # eq 2.18


def test_phase_off_by_whole_turns_fits_the_same():
    m, ph = measure(response(BAND, GAIN_2_18, POLES_2_18, ZEROS_2_18), 0)
    turns = np.random.default_rng(9).integers(-2, 3, BAND.size) * 360.0
    plain = fit_frequency_response(BAND, m, ph, **SHAPE_2_18)
    shifted = fit_frequency_response(BAND, m, ph + turns, **SHAPE_2_18)
    # The wrap takes the turns out up to the rounding of k·2π (~1e-15 rad), so the optimiser may take a
    # slightly different path to the same optimum: within its xtol = 1e-8, checked to 1e-6.
    np.testing.assert_allclose(shifted.poles, plain.poles, rtol=1e-6)
    np.testing.assert_allclose(shifted.residuals["phase_deg"], plain.residuals["phase_deg"], atol=1e-6)


def test_delay_recovered_from_wrapped_phase():
    # 100/(s + 10) e^{-s·2 ms}: the delay turns the phase 229° at 2000 rad/s; np.angle wraps it
    w = np.geomspace(1, 2000, 120)
    m, ph = measure(response(w, 100.0, [-10], [], delay=2e-3), seed=3)
    fit = fit_frequency_response(w, m, ph, real_poles=1, complex_poles=0, real_zeros=0, complex_zeros=0,
                                 delay=True)
    assert fit.delay == pytest.approx(2e-3, rel=0.02)
    assert fit.poles[0].real == pytest.approx(-10, rel=0.03)
    assert fit.gain == pytest.approx(100, rel=0.03)
    assert fit.tf.num[0][0].size == 1      # the delay is not inside the TransferFunction


def test_delay_with_eq_2_18():
    m, ph = measure(response(BAND, GAIN_2_18, POLES_2_18, ZEROS_2_18, delay=2e-3), seed=4)
    fit = fit_frequency_response(BAND, m, ph, **SHAPE_2_18, delay=True)
    assert fit.delay == pytest.approx(2e-3, rel=0.02)
    assert worst_relative(fit.poles, POLES_2_18) < 0.03     # eq 2.18


def test_integrator_position_form_of_eq_2_24():
    # eq 2.24 with its 0.245 rad/s pole as a pure integrator: the position response P''(s)/s
    poles = np.concatenate([[0], POLES_2_18])
    m, ph = measure(response(BAND, GAIN_2_18, poles, ZEROS_2_18), seed=5)
    fit = fit_frequency_response(BAND, m, ph, **SHAPE_2_18, integrators=1)
    assert fit.poles[0] == 0
    assert worst_relative(fit.poles[1:], POLES_2_18) < 0.03  # eq 2.24: -3, -55 ± 260j
    assert fit.gain == pytest.approx(7, rel=0.03)            # eq 2.24: 7


def test_differentiator_eq_2_17_shape():
    # eq 2.17: P''(s) has a zero at s = 0; with eq 2.24's poles it is s·P(s), and noise-free the pole at
    # 0.245 rad/s, below the band, is recovered too
    poles = np.array([-0.245, -3, -55 + 260j, -55 - 260j])
    zeros = np.concatenate([[0], ZEROS_2_18])
    h = response(BAND, 7.0, poles, zeros)
    fit = fit_frequency_response(BAND, abs(h), np.angle(h, deg=True), real_poles=2, complex_poles=1,
                                 real_zeros=0, complex_zeros=1, integrators=-1)
    assert fit.zeros[0] == 0
    assert worst_relative(fit.poles, poles) < 1e-6             # eq 2.24, noise-free: the stopping tolerance
    assert worst_relative(fit.zeros[1:], ZEROS_2_18) < 1e-6    # eq 2.24


def test_negative_gain():
    m, ph = measure(-response(BAND, GAIN_2_18, POLES_2_18, ZEROS_2_18), seed=6)
    fit = fit_frequency_response(BAND, m, ph, **SHAPE_2_18)
    assert fit.gain == pytest.approx(-7, rel=0.03)
    assert worst_relative(fit.poles, POLES_2_18) < 0.03


def test_zero_weight_ignores_an_outlier():
    m, ph = measure(response(BAND, GAIN_2_18, POLES_2_18, ZEROS_2_18), 0)
    m[50] *= 30
    ph[50] += 90
    weights = np.ones(BAND.size)
    weights[50] = 0
    clean = fit_2_18(seed=0)
    fit = fit_frequency_response(BAND, m, ph, **SHAPE_2_18, weights=weights)
    # One noisy point of 200 left out moves the roots by ~1/200 of the noise's effect (0.1-0.3 %): 1 %.
    np.testing.assert_allclose(fit.poles, clean.poles, rtol=0.01)
    split = fit_frequency_response(BAND, m, ph, **SHAPE_2_18, weights=np.vstack([weights, weights]))
    # The same weights on magnitude and phase: the same arithmetic as one row.
    np.testing.assert_array_equal(split.poles, fit.poles)


def test_initial_guess_from_a_mapping_and_from_a_fit():
    first = fit_2_18(seed=0)
    m, ph = first.magnitude, first.phase
    guess = {"poles": [-5, -40 + 200j, -40 - 200j], "zeros": [-20 + 80j, -20 - 80j]}
    again = fit_frequency_response(BAND, m, ph, **SHAPE_2_18, initial=guess)
    # Another start, the same optimum: ftol = 1e-8 on the cost fixes the roots in its flattest direction (the
    # real pole below the band) to ~1e-5: 1e-4.
    np.testing.assert_allclose(again.poles, first.poles, rtol=1e-4)
    refit = fit_frequency_response(BAND, m, ph, **SHAPE_2_18, initial=first)
    np.testing.assert_allclose(refit.gain, first.gain, rtol=1e-6)    # started at the optimum: xtol
    with pytest.raises(InputError, match="initial.poles"):
        fit_frequency_response(BAND, m, ph, **SHAPE_2_18, initial={"poles": [-5], "zeros": guess["zeros"]})


def test_fit_result_is_consistent():
    fit = fit_2_18(seed=0)
    assert isinstance(fit, FrequencyResponseFit)
    # the TransferFunction (coefficients from np.poly of the roots: their rounding amplified by at most
    # ~1e5 where |H| is small against its terms) and the factored response agree to 1e-9
    np.testing.assert_allclose(fit.tf(1j * BAND), fit.response(BAND), rtol=1e-9)
    resid = np.log(abs(fit.response(BAND))) - np.log(fit.magnitude)
    np.testing.assert_allclose(fit.residuals["log_magnitude"], resid, atol=1e-12)
    assert fit.residuals["phase_deg"].shape == (BAND.size,)
    assert abs(fit.residuals["phase_deg"]).max() < 5
    with pytest.raises(ValueError):
        fit.poles[0] = 0          # frozen
    with pytest.raises(AttributeError):
        fit.gain = 1.0
    figs = fit.figures()
    assert list(figs) == ["fit"] and len(fit.plot()) == 1
    fig = figs["fit"]
    assert isinstance(fig, Figure) and len(fig.axes) == 2
    assert fig.axes[0].get_xscale() == "log"


def test_five_poles_three_zeros():
    # the size of the brief's speed target (200 points, 5 poles, 3 zeros; about 60 ms, timed outside the tests)
    poles, zeros = [-8, -120 + 400j, -120 - 400j, -40 + 1500j, -40 - 1500j], [-60, -25 + 700j, -25 - 700j]
    m, ph = measure(response(BAND, 3e6, poles, zeros), seed=0)
    fit = fit_frequency_response(BAND, m, ph, real_poles=1, complex_poles=2, real_zeros=1, complex_zeros=1)
    assert worst_relative(fit.poles, poles) < 0.03 and worst_relative(fit.zeros, zeros) < 0.03
    assert fit.gain == pytest.approx(3e6, rel=0.03)


# -- section 2.5.2: the last pole from the step error

def known_part_2_24():
    s = control.tf("s")
    return 7 * ((s + 30) ** 2 + 100 ** 2) / ((s + 3) * ((s + 55) ** 2 + 260 ** 2))


def test_alpha_0_245_from_eq_2_23():
    alpha = pole_from_steady_state_error(known_part_2_24(), 4, 0.1453)
    assert alpha == pytest.approx(0.245, abs=5e-4)                   # eq 2.24's 0.245: 0.24488, to 3 figures
    assert alpha == pytest.approx(76300 * 4 * 0.1453 / (211875 * (1 - 0.1453)), rel=1e-12)  # eq 2.23


@settings(max_examples=40, deadline=None)
@given(alpha=st.floats(0.01, 50), gain=st.floats(0.05, 20))
def test_alpha_recovered_from_python_controls_closed_loop(alpha, gain):
    known = known_part_2_24()
    loop = control.feedback(1, gain * known * control.tf([1], [1, alpha]))   # E/R, eq 2.19
    assume(np.all(control.poles(loop).real < 0))
    error = float(np.real(control.dcgain(loop)))                               # eq 2.21
    assume(1e-6 < error < 1 - 1e-6)
    # α = K P(0) ε/(1 - ε): 1 - ε loses at most log10(1e6) digits, and ε comes from dcgain's N(0)/D(0) of
    # coefficients accurate to ~1e-15: ~1e-9 at worst; rel 1e-6.
    assert pole_from_steady_state_error(known, gain, error) == pytest.approx(alpha, rel=1e-6)


@pytest.mark.parametrize("kw, key", [
    (dict(gain=0), "gain"), (dict(gain=-4), "gain"), (dict(gain=math.nan), "gain"),
    (dict(error=0), "error"), (dict(error=1), "error"), (dict(error=1.2), "error"), (dict(error=-0.1), "error"),
    (dict(plant="7/(s+3)"), "plant"), (dict(plant=control.tf([1], [1, 0])), "plant"),
    (dict(plant=control.tf([1, 0], [1, 3])), "plant"), (dict(plant=control.tf([1], [1, 3], 0.01)), "plant.dt"),
    (dict(plant=control.tf([[[1]], [[1]]], [[[1, 3]], [[1, 4]]])), "plant"),
])
def test_pole_bad_input(kw, key):
    args = dict(plant=known_part_2_24(), gain=4, error=0.1453) | kw
    with pytest.raises(InputError) as e:
        pole_from_steady_state_error(**args)
    assert e.value.key == key and key in str(e.value)


def test_pole_inconsistent_error():
    # a negative DC gain: no α > 0 gives 0 < ε < 1
    with pytest.raises(InputError, match="error = 0.1453: .*<= 0"):
        pole_from_steady_state_error(-known_part_2_24(), 4, 0.1453)
    # 1/(s+1)^3 with K = 10: ε = 1/11 means α = 1, but (s+1)^4 + 10 is unstable, so no steady state exists
    with pytest.raises(InputError, match="unstable"):
        pole_from_steady_state_error(control.tf([1], [1, 3, 3, 1]), 10, 1 / 11)


# -- CSV

def test_csv_round_trip(tmp_path):
    m, ph = measure(response(BAND, GAIN_2_18, POLES_2_18, ZEROS_2_18), 0)
    p = tmp_path / "r.csv"
    rows = "\n".join(",".join(repr(float(x)) for x in row) for row in zip(BAND, m, ph))
    p.write_text("# a comment\nfrequency_rad_s, magnitude, phase_deg\n\n" + rows + "\n")
    w2, m2, ph2 = read_frequency_response_csv(p)
    np.testing.assert_array_equal(w2, BAND)
    np.testing.assert_array_equal(m2, m)
    np.testing.assert_array_equal(ph2, ph)


def test_csv_hz_and_db(tmp_path):
    p = tmp_path / "r.csv"
    p.write_text("phase_deg,Frequency_Hz,magnitude_dB,note\n-90,1,20,a\n-100,10,0,b\n")
    w, m, ph = read_frequency_response_csv(p)
    np.testing.assert_allclose(w, [2 * np.pi, 20 * np.pi])
    np.testing.assert_allclose(m, [10, 1])
    np.testing.assert_array_equal(ph, [-90, -100])


def test_example_file_fits_eq_2_18():
    w, m, ph = read_frequency_response_csv(EXAMPLE)
    assert w.size == 60 and w[0] == pytest.approx(4.5) and w[-1] == pytest.approx(2586)
    fit = fit_frequency_response(w, m, ph, **SHAPE_2_18)
    assert worst_relative(fit.poles, POLES_2_18) < 0.03      # eq 2.18
    assert worst_relative(fit.zeros, ZEROS_2_18) < 0.03      # eq 2.18
    assert fit.gain == pytest.approx(GAIN_2_18, rel=0.03)    # eq 2.18


@pytest.mark.parametrize("text, where", [
    ("frequency_rad_s,magnitude,phase_deg\n1,2,3\n2,x,4\n", "line 3, column 2 (magnitude)"),
    ("frequency_rad_s,magnitude,phase_deg\n1,2,3\n2,3,nan\n", "line 3, column 3 (phase_deg)"),
    ("frequency_rad_s,magnitude,phase_deg\n2,2,3\n1,3,4\n", "line 3, column 1 (frequency_rad_s)"),
    ("frequency_rad_s,magnitude,phase_deg\n2,2,3\n2,3,4\n", "line 3, column 1 (frequency_rad_s)"),
    ("frequency_rad_s,magnitude,phase_deg\n0,2,3\n", "line 2, column 1 (frequency_rad_s)"),
    ("frequency_rad_s,magnitude,phase_deg\n1,-2,3\n", "line 2, column 2 (magnitude)"),
    ("frequency_rad_s,magnitude,phase_deg\n1,2\n", "line 2"),
    ("frequency_rad_s,magnitude\n1,2\n", "line 1"),
    ("frequency_rad_s,frequency_hz,magnitude,phase_deg\n1,2,3,4\n", "line 1"),
    ("frequency_rad_s,magnitude,phase_deg\n", "line 2"),
    ("", "line 1"),
])
def test_csv_errors_name_file_line_and_column(tmp_path, text, where):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    with pytest.raises(InputError) as e:
        read_frequency_response_csv(p)
    assert str(p) in e.value.key and where in e.value.key


def test_csv_missing_file(tmp_path):
    with pytest.raises(InputError, match="path"):
        read_frequency_response_csv(tmp_path / "none.csv")


# -- bad input to the fit

W5 = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
M5, P5 = np.ones(5), np.zeros(5)
ONE_POLE = dict(real_poles=1, complex_poles=0, real_zeros=0, complex_zeros=0)


@pytest.mark.parametrize("args, kw, key", [
    ((W5[:1], M5[:1], P5[:1]), dict(real_poles=1, complex_poles=0, real_zeros=1, complex_zeros=0),
     "len(frequency)"),
    ((W5[:2], M5[:2], P5[:2]), dict(real_poles=0, complex_poles=2, real_zeros=0, complex_zeros=0, delay=True),
     "len(frequency)"),
    (([1, 3, 2, 4, 5], M5, P5), ONE_POLE, "frequency[2]"),
    (([1, 2, 2, 4, 5], M5, P5), ONE_POLE, "frequency[2]"),
    (([0, 2, 3, 4, 5], M5, P5), ONE_POLE, "frequency[0]"),
    (([-1, 2, 3, 4, 5], M5, P5), ONE_POLE, "frequency[0]"),
    (([1, 2, np.nan, 4, 5], M5, P5), ONE_POLE, "frequency[2]"),
    ((W5, [1, 1, np.inf, 1, 1], P5), ONE_POLE, "magnitude[2]"),
    ((W5, [1, 1, 0, 1, 1], P5), ONE_POLE, "magnitude[2]"),
    ((W5, [1, 1, -1, 1, 1], P5), ONE_POLE, "magnitude[2]"),
    ((W5, M5, [0, 0, 0, np.nan, 0]), ONE_POLE, "phase[3]"),
    ((W5, M5[:4], P5), ONE_POLE, "len(magnitude)"),
    ((W5, M5, P5[:4]), ONE_POLE, "len(phase)"),
    ((W5[None, :], M5, P5), ONE_POLE, "frequency.shape"),
    ((W5, ["a"] * 5, P5), ONE_POLE, "magnitude"),
    ((W5, M5, P5), dict(ONE_POLE, real_poles=-1), "real_poles"),
    ((W5, M5, P5), dict(ONE_POLE, complex_poles=-1), "complex_poles"),
    ((W5, M5, P5), dict(ONE_POLE, real_zeros=-2), "real_zeros"),
    ((W5, M5, P5), dict(ONE_POLE, complex_zeros=-1), "complex_zeros"),
    ((W5, M5, P5), dict(ONE_POLE, real_poles=1.5), "real_poles"),
    ((W5, M5, P5), dict(ONE_POLE, integrators=0.5), "integrators"),
    ((W5, M5, P5), dict(ONE_POLE, weights=[1, 1, -1, 1, 1]), "weights[2]"),
    ((W5, M5, P5), dict(ONE_POLE, weights=[1, 1, 1]), "len(weights)"),
    ((W5, M5, P5), dict(ONE_POLE, weights=np.zeros(5)), "weights"),
    ((W5, M5, P5), dict(ONE_POLE, weights=[[1] * 5, [1, 1, 1, np.nan, 1]]), "weights[1][3]"),
    ((W5, M5, P5), dict(ONE_POLE, weights=[[1, -1, 1, 1, 1], [1] * 5]), "weights[0][1]"),
    ((W5, M5, P5), dict(ONE_POLE, initial={"poles": [1.0], "zeros": []}), "initial.poles"),
])
def test_fit_bad_input_names_the_key(args, kw, key):
    with pytest.raises(InputError) as e:
        fit_frequency_response(*args, **kw)
    assert e.value.key == key and str(e.value).startswith(f"{key} = ")


def test_fit_keywords():
    with pytest.raises(TypeError):
        fit_frequency_response(W5, M5, P5, **ONE_POLE, poles=3)           # unknown keyword
    with pytest.raises(TypeError):
        fit_frequency_response(W5, M5, P5, real_poles=1, complex_poles=0)  # the counts are required
    with pytest.raises(TypeError):
        fit_frequency_response(W5, M5, P5, 1, 0, 0, 0)                     # and keyword-only
