"""Oei (1996) Fig 4.5: the PD loop Kp = 2000, Kd = 25000 at T = 0.1 ms, open and closed (issue 13).

Section 4.3: "the system has very low phase margin - roughly 23°"; "On the closed-frequency response, there
exists a peak at ω = 5.5175e-3 radians", i.e. 55.175 rad/s (8.78 Hz) at T = 1e-4 s. The loop is eq 4.8,
H(z) = Kp + Kd (1 - z⁻¹), on eq 2.24 sampled by ZOH (eqs 3.7-3.8), unity feedback, in the thesis's own
scaling (the card's output applied to P(s) in rad/V). The reference computation here is scipy's
``cont2discrete`` (matrix exponential) of a state-space realisation, evaluated on the unit circle by a
linear solve, so no polynomial coefficients near z = 1 are formed; axislab's ``discretize`` and
``ServoCardFilter`` are then checked against it. docs/design.md, "Fig 4.5", gives the numbers.
"""

import functools

import control
import numpy as np
import pytest
import scipy.signal as sig
from scipy.optimize import brentq, fsolve, minimize_scalar

from axislab.design.discretisation import discretize
from axislab.design.servo_card import ServoCardFilter

T_CARD = 1e-4
ZERO, POLE = -30 + 100j, -55 + 260j
THESIS_PEAK = 5.5175e-3 / T_CARD          # 55.175 rad/s


def plant_kw(gain=7.0, slow=0.245, real=3.0, zero_scale=1.0, pole_scale=1.0):
    """Eq 2.24 with its parameters exposed; the complex pairs are scaled at constant damping."""
    z, p = ZERO * zero_scale, POLE * pole_scale
    return dict(gain=gain, zeros=(z, z.conjugate()), poles=(-slow, -real, p, p.conjugate()))


def loop(T=T_CARD, kp=2000.0, kd=25000.0, k=1.0, delay=0.0, **plant):
    """ω [rad/s] -> L(e^{jωT}): k (Kp + Kd (1 - z⁻¹)) P_zoh(z) e^{-jω delay}."""
    p = plant_kw(**plant)
    A, B, C, D, _ = sig.cont2discrete(sig.zpk2ss(list(p["zeros"]), list(p["poles"]), p["gain"]), T,
                                      method="zoh")
    eye = np.eye(A.shape[0])

    def L(w):
        z = np.exp(1j * w * T)
        P = (C @ np.linalg.solve(z * eye - A, B) + D)[0, 0]
        return k * (kp + kd * (1 - 1 / z)) * P * np.exp(-1j * w * delay)

    return L


@functools.lru_cache(maxsize=None)
def measure(**kw):
    """Crossover, phase margin (deg, in (-180, 180]), closed-loop peak frequency and height over 5-200 rad/s."""
    L = loop(**kw)
    w = np.geomspace(5.0, 200.0, 1500)
    Lw = np.array([L(x) for x in w])
    cross = np.flatnonzero(np.diff(np.sign(np.abs(Lw) - 1)))
    wc = brentq(lambda x: abs(L(x)) - 1, w[cross[0]], w[cross[0] + 1], xtol=1e-12)
    pm = (180.0 + np.degrees(np.angle(L(wc)))) % 360.0
    pm = pm - 360.0 if pm > 180.0 else pm
    j = int(np.argmax(np.abs(Lw / (1 + Lw))))
    r = minimize_scalar(lambda x: -abs(L(x) / (1 + L(x))), bounds=(w[j - 1], w[j + 1]), method="bounded",
                        options={"xatol": 1e-9})
    return dict(crossovers=len(cross), wc=wc, pm=float(pm), peak_w=float(r.x), peak=float(-r.fun))


def solve(key, lo, hi, **fixed):
    """The value of parameter ``key`` in [lo, hi] that puts the closed-loop peak at 55.175 rad/s."""
    return brentq(lambda x: measure(**{key: x}, **fixed)["peak_w"] - THESIS_PEAK, lo, hi, xtol=1e-10)


def test_the_model_peaks_at_41_8_rad_s_not_55_2():
    m = measure()
    assert m["crossovers"] == 1
    assert m["wc"] == pytest.approx(43.62, abs=0.005)
    assert m["pm"] == pytest.approx(19.48, abs=0.005)                    # thesis: "roughly 23°"
    assert m["peak_w"] == pytest.approx(41.82, abs=0.005)                # thesis: 55.175 rad/s
    assert m["peak_w"] * T_CARD == pytest.approx(4.182e-3, abs=1e-6)     # in the thesis's rad/sample
    assert m["peak_w"] / (2 * np.pi) == pytest.approx(6.66, abs=0.005)   # Hz; thesis 8.78
    assert 20 * np.log10(m["peak"]) == pytest.approx(9.77, abs=0.005)    # a 3.08 peak
    assert THESIS_PEAK / (2 * np.pi) == pytest.approx(8.78, abs=0.005)
    # Fig 4.6: at 0.5 Hz the loop tracks; at 7.95 Hz (5e-3 rad) "slight phase shift and amplification":
    # the model amplifies 1.73 times with 117° of lag there.
    L = loop()
    for f_hz, gain, lag in ((0.5, 1.004, 0.28), (7.95, 1.729, 117.1)):
        t = L(2 * np.pi * f_hz) / (1 + L(2 * np.pi * f_hz))
        assert (abs(t), -np.degrees(np.angle(t))) == pytest.approx((gain, lag), abs=0.005 * max(1, lag))


@pytest.mark.filterwarnings("ignore:stability_margins")   # its frd fallback, which it then takes
def test_axislab_gives_the_same_loop():
    P = control.zpk([ZERO, ZERO.conjugate()], [-0.245, -3, POLE, POLE.conjugate()], 7)
    H = ServoCardFilter(kp=2000, kd=25000).tf(T_CARD)                  # eq 4.8
    L = H * discretize(P, T_CARD, "zoh").discrete
    _, pm, _, wc = control.margin(L)
    m = measure()
    assert (wc, pm) == pytest.approx((m["wc"], m["pm"]), rel=1e-6)
    w = np.array([20.0, m["peak_w"], 60.0])
    ours = np.array([loop()(x) for x in w])
    # evaluated from its coefficients near z = 1, which hold ~1e-7 there (docs/plants-and-discretisation.md)
    assert L(np.exp(1j * w * T_CARD)) == pytest.approx(ours, rel=1e-6)


@pytest.mark.parametrize("key, lo, hi, value, pm", [
    ("k", 1.0, 4.0, 2.128, 27.87),             # the loop gain (Kp and Kd together, or the plant's 7)
    ("kp", 2000.0, 8000.0, 4125.3, 25.16),     # Kp alone
    ("pole_scale", 0.5, 1.0, 0.7127, 24.75),   # the resonance 55 ± 260j -> 39.2 ± 185.3j
    ("zero_scale", 1.0, 3.0, 1.3042, 18.23),   # the antiresonance 30 ± 100j -> 39.1 ± 130.4j
])
def test_what_moves_the_peak_to_55_rad_s(key, lo, hi, value, pm):
    x = solve(key, lo, hi)
    assert x == pytest.approx(value, rel=2e-4)
    m = measure(**{key: x})
    assert m["crossovers"] == 1 and m["peak_w"] == pytest.approx(THESIS_PEAK, abs=1e-4)
    assert m["pm"] == pytest.approx(pm, abs=0.01)


@pytest.mark.parametrize("key, values, lowest, highest", [
    ("kd", (0.0, 1000.0, 5000.0, 10000.0, 25000.0), 41.82, 42.32),
    ("T", (1e-6, 1e-5, 1e-4, 5e-4, 1e-3), 37.10, 42.29),
    ("delay", (0.0, 1e-3, 2e-3, 4e-3, 6e-3), 41.82, 43.55),      # the margin falls to 4.5° at 6 ms
    ("real", (0.3, 1.0, 3.0, 10.0, 30.0), 32.99, 42.20),         # the real pole at 3 rad/s
    ("slow", (0.0, 0.0245, 0.245, 1.0, 2.0), 41.57, 41.85),      # the slow pole
])
def test_what_does_not(key, values, lowest, highest):
    runs = [measure(**{key: v}) for v in values]
    peaks = [m["peak_w"] for m in runs]
    assert (min(peaks), max(peaks)) == pytest.approx((lowest, highest), abs=0.01)
    assert all(m["pm"] > 4.4 and m["crossovers"] == 1 for m in runs)


def test_the_resonance_that_would_do_it_is_near_30_hz():
    assert abs(POLE) / (2 * np.pi) == pytest.approx(42.30, abs=0.005)
    assert abs(POLE * 0.7127) / (2 * np.pi) == pytest.approx(30.14, abs=0.005)


def test_the_derivative_term_is_small_at_crossover():
    # Why Kd and T barely matter: the PD zero (eq 4.8, 25000/27000 = 0.926) is at s = ln(0.926)/T =
    # -770 rad/s, so at 43.6 rad/s the difference term adds only atan(Kd sin(ωT)/(Kp + Kd(1 - cos ωT))).
    w = measure()["wc"]
    z = np.exp(1j * w * T_CARD)
    lead = np.degrees(np.angle(2000 + 25000 * (1 - 1 / z)))
    assert np.log(25000 / 27000) / T_CARD == pytest.approx(-769.6, abs=0.1)
    assert lead == pytest.approx(3.12, abs=0.01)


def test_both_readings_at_once_need_two_changes():
    # 55.175 rad/s and 23° together: the loop gain x 2.008 with a 1.18 ms dead time, or x 1.536 with
    # the antiresonance x 1.112, or x 0.722 with the resonance x 0.620.
    for keys, start, answer in ((("k", "delay"), (2.0, 1e-3), (2.008, 1.180e-3)),
                                (("k", "zero_scale"), (1.5, 1.1), (1.536, 1.112)),
                                (("k", "pole_scale"), (1.0, 0.7), (0.722, 0.620))):
        def residual(x):
            m = measure(**dict(zip(keys, (float(x[0]), float(x[1])))))
            return [m["peak_w"] - THESIS_PEAK, m["pm"] - 23.0]
        x = fsolve(residual, start, xtol=1e-8)
        assert np.abs(residual(x)) == pytest.approx([0, 0], abs=1e-3)
        assert x == pytest.approx(answer, rel=2e-3)


def test_the_thesis_gives_frequencies_in_radians_per_sample():
    # Figs 4.6-4.7's captions use the same unit, ω T at T = 0.1 ms: 0.5 Hz is 3.14e-4 rad, 7.95 Hz is
    # 5e-3 rad, 2.75π × 1e-4 rad is 1.375 Hz; so Fig 4.5's 5.5175e-3 rad is 55.175 rad/s, 8.78 Hz.
    assert 2 * np.pi * 0.5 * T_CARD == pytest.approx(3.14e-4, abs=2e-7)
    assert 2 * np.pi * 7.95 * T_CARD == pytest.approx(5e-3, abs=1e-5)
    assert 2.75 * np.pi * 1e-4 / (2 * np.pi * T_CARD) == pytest.approx(1.375)
    assert 5.5175e-3 / (2 * np.pi * T_CARD) == pytest.approx(8.78, abs=0.005)
