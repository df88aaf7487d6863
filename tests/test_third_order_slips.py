"""Slips of Pasch (1984) ch. 5 documented in docs/third-order.md, and one of axislab's own docs there.

- eq 39 at Phelan's A = 2.15 gives B = 2.4226 (docs/third-order.md said 2.4234);
- eq 34: the factor pulled out of the impulse response of eq 33 is e^{-ζt}, not e^{-(ζ + ω1*)t};
- after eq 36: the poles lie on Re s = -ω1, not -ω;
- "10 Hz ... 64 Rad/sec": 2π·10 = 62.83 rad/s, and (s + 64)³'s -3 dB point is 5.19 Hz.

References are written here from the equations (numpy, scipy.signal, python-control), not taken from
axislab.design.third_order.
"""

import math
import pathlib

import control
import numpy as np
import pytest
from scipy import signal

from axislab.design import third_order as to


def test_eq39_at_phelans_A():
    B = 3 / 2.15 + (2 / 9) * 2.15 ** 2                      # eq 39
    assert round(B, 4) == 2.4226 and B == pytest.approx(2.422571, abs=1e-6)
    assert to.no_reversal_border(2.15) == pytest.approx(B, rel=1e-12)
    assert B - 2.32 == pytest.approx(0.1026, abs=1e-4)        # Phelan's (2.15, 2.32) lies below
    text = (pathlib.Path(__file__).resolve().parent.parent / "docs" / "third-order.md").read_text(encoding="utf-8")
    assert "2.4226" in text and "B = 2.4234 at" not in text
    assert "B = 3/2.15 + (2/9)·2.15² =\n  **2.4226**" in text


@pytest.mark.parametrize("zeta,w1", [(0.3, 0.2), (0.5689304, 0.5689304), (0.4, 0.9), (0.8, 2.5)])
def test_eq34_factor_is_exp_minus_zeta_t(zeta, w1):
    # Eq 33, w1/((s + w1)(s² + 2ζs + 1)); its impulse response is the velocity of the step.
    t = np.linspace(0, 30, 3001)
    _, h = signal.impulse(signal.lti([w1], np.polymul([1, w1], [1, 2 * zeta, 1])), T=t)
    wd, D = math.sqrt(1 - zeta ** 2), w1 ** 2 - 2 * zeta * w1 + 1
    bracket = wd * np.exp((zeta - w1) * t) - wd * np.cos(wd * t) - (zeta - w1) * np.sin(wd * t)   # eq 35's sides
    h_closed = w1 / (D * wd) * np.exp(-zeta * t) * bracket
    assert np.max(np.abs(h - h_closed)) < 1e-9 * max(1.0, np.max(np.abs(h)))
    # The printed factor e^{-(ζ + ω1)t} does not leave eq 35's bracket times a constant.
    rest = h[1:] / np.exp(-(zeta + w1) * t[1:])
    ratio = rest / bracket[1:]
    finite = np.abs(bracket[1:]) > 1e-6
    assert np.ptp(ratio[finite]) > 1.0


def test_eq36_poles_on_re_s_minus_omega1():
    # On the border ζ = ω1/ω2 with ω1 ω2² = ω³ = 1: A = 3ζ^{2/3}, B = (1 + 2ζ²)/ζ^{2/3} (eqs 37-38, 44-45).
    for zeta in (0.2, 0.5689304, 0.9):
        A, B = 3 * zeta ** (2 / 3), (1 + 2 * zeta ** 2) / zeta ** (2 / 3)
        roots = np.roots([1, A, B, 1])
        w2 = zeta ** (-1 / 3)
        w1 = zeta * w2
        assert np.allclose(roots.real, -w1, atol=1e-6)                # the vertical line Re s = -ω1
        assert abs(w1 - 1.0) > 0.01                                    # ... which is not -ω = -1
    assert (0.5689304) ** (2 / 3) == pytest.approx(0.6866, abs=1e-4)


def test_ten_hertz_is_62_83_rad_s():
    Kc, Ke, wn = 636.0, 1.56, 19.0
    w10 = 2 * math.pi * 10
    assert w10 == pytest.approx(62.83, abs=5e-3) and 64 / (2 * math.pi) == pytest.approx(10.19, abs=5e-3)
    K = lambda w: w ** 3 / (Kc * Ke * wn ** 2)                          # eq 50, corrected
    assert K(w10) == pytest.approx(0.6926, abs=1e-4) and K(64) == pytest.approx(0.7319, abs=1e-4)
    assert (0.75 * Kc * Ke * wn ** 2) ** (1 / 3) == pytest.approx(64.52, abs=5e-3)
    assert to.loop_gain_for_bandwidth(w10, Kc, Ke, wn) == pytest.approx(K(w10), rel=1e-12)
    # A = B = 3: the closed loop is ω³/(s + ω)³; its -3 dB frequency, found with python-control.
    sys = control.tf([64.0 ** 3], np.poly([-64.0] * 3))
    w = np.linspace(20, 50, 300001)
    mag = np.abs(sys(1j * w))
    w3db = w[np.argmin(np.abs(mag - 1 / math.sqrt(2)))]
    assert w3db == pytest.approx(64 * math.sqrt(2 ** (1 / 3) - 1), abs=2e-4)
    assert w3db == pytest.approx(32.6, abs=0.05) and w3db / (2 * math.pi) == pytest.approx(5.19, abs=5e-3)
