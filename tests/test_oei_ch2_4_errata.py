"""Unlisted errata of Oei (1996) chapters 2-4, checked (issue 13). docs/identify.md and docs/design.md.

1. Section 2.5.1 reads eq 2.18's roots without their signs ("s = 30 ± 100j", "s = 55 ± 260j", "a real pole
   at s = 3"), and so do section 3.0.2 ("a zero at s = 1/(ατ) and a pole at s = 1/τ" for eq 3.2) and
   section 4.3 ("z = 9.9418e-1 ± 2.5854e-2j (or equivalently at s = 55 + 260j)"): all are in the left half
   plane, as eq 2.18 itself and eq 3.9's z-plane poles show.
2. Section 4.2: "the card keeps numbers up to 16-bit precision, i.e. the largest value it can count up to
   is 65536". Sixteen bits hold 65536 values: 0..65535 unsigned, -32768..32767 signed; 65536 takes 17.
3. Section 2.5.1, Fig 2.6: "The time difference between the two waveforms was normalized by the period of
   the input, scaled 180°": a time difference Δt at period T_in is a phase of 360° Δt / T_in (ω Δt in
   radians); scaled by 180° every phase would be half, and the text's own "-20 dB/decade [...] and the
   phase is around -90°" (from which eq 2.18 was fitted) would read -45°.
4. Section 3.1: signals "with a period equal to integer multiples of the sampling period are not seen";
   the ZOH's sampling zero near z = -1 blocks the period of *two* samples (Fig 3.10), not 3 or 4.
"""

import math

import control
import numpy as np
import pytest

from axislab.design.discretisation import discretize
from axislab.design.servo_card import OUTPUT_LIMIT, ServoCardFilter

T = 1e-4
S = control.tf("s")
#: Eq 2.18 multiplied out: 7 (s² + 60 s + 10900) / ((s + 3)(s² + 110 s + 70625)).
EQ_2_18 = control.tf(7 * np.array([1.0, 60.0, 30**2 + 100**2]),
                     np.polymul([1.0, 3.0], [1.0, 110.0, 55**2 + 260**2]))
EQ_2_24 = control.zpk([-30 + 100j, -30 - 100j], [-0.245, -3, -55 + 260j, -55 - 260j], 7)


def test_eq_2_18s_roots_are_in_the_left_half_plane():
    zeros, poles = np.sort_complex(control.zeros(EQ_2_18)), np.sort_complex(control.poles(EQ_2_18))
    assert zeros == pytest.approx([-30 - 100j, -30 + 100j], abs=1e-9)
    assert poles == pytest.approx([-55 - 260j, -55 + 260j, -3], abs=1e-9)
    # Section 4.3's z = 0.99418 ± 0.025854j is e^{sT} of s = -55 ± 260j: |z| = e^{-55 T} = 0.99452 < 1.
    # The printed s = 55 + 260j maps outside the unit circle.
    z = np.exp((-55 + 260j) * T)
    assert (z.real, z.imag) == pytest.approx((0.99418, 0.025854), abs=5e-6)
    assert abs(np.exp((55 + 260j) * T)) == pytest.approx(math.exp(55 * T))
    assert math.exp(55 * T) > 1
    # Eq 3.2's lead: K (ατs + 1)/(τs + 1) has its zero at -1/(ατ) and its pole at -1/τ.
    alpha, tau = 3.0, 0.1402
    lead = (alpha * tau * S + 1) / (tau * S + 1)
    assert control.zeros(lead) == pytest.approx([-1 / (alpha * tau)])
    assert control.poles(lead) == pytest.approx([-1 / tau])


def test_sixteen_bits_top_out_at_65535_or_32767():
    assert np.iinfo(np.uint16).max == 65535 == 2**16 - 1
    assert (65536).bit_length() == 17 and (65535).bit_length() == 16
    assert (np.iinfo(np.int16).min, np.iinfo(np.int16).max) == (-32768, 32767)
    # axislab's card is signed (its error and output have both signs): it holds -32768..32767.
    assert OUTPUT_LIMIT == np.iinfo(np.int16).max
    # A big error drives the output to the limit and no further, in both directions.
    plant = control.tf([1.0], [1.0, 1.0, 0.0])
    f = ServoCardFilter(kp=25000, kd=0)
    for sign in (1, -1):
        run = f.simulate(plant, np.full(200, sign * 100.0), 1e-3, counts_per_unit=1.0, output_scale=1e-9)
        command = np.asarray(run.command) / 1e-9                  # back to the card's counts
        assert np.max(np.abs(command)) == pytest.approx(32767 if sign > 0 else 32768, abs=1e-6)


def test_a_time_difference_is_360_degrees_per_period():
    # Fig 2.6 plots the phase from the measured time difference Δt between current and velocity. Away
    # from the zero and pole pairs (10-50 and 400-2586 rad/s of section 2.5.1's band) eq 2.18, fitted to
    # those phases, lies between -89° and -70° (the text: "around -90°").
    w = np.concatenate([np.geomspace(10.0, 50.0, 30), np.geomspace(400.0, 2586.0, 30)])
    h = control.frequency_response(EQ_2_18, w).complex
    phase = np.degrees(np.angle(h))
    dt = -np.radians(phase) / w                                   # the lag in seconds the scope shows
    period = 2 * np.pi / w
    assert -360 * dt / period == pytest.approx(phase, abs=1e-9)   # 360° Δt / T_in, i.e. ω Δt
    assert -89 < phase.min() < -88.5 and -72 < phase.max() < -70
    # Scaled by 180° instead, the same time differences would plot -35° .. -44.5°, not "around -90°".
    half = -180 * dt / period
    assert -44.5 < half.min() and half.max() < -35


def test_the_sampling_zero_blocks_two_sample_periods_only():
    d = discretize(EQ_2_24, T, "zoh")
    h = lambda wT: abs(complex(d.discrete(np.exp(1j * wT))))      # noqa: E731
    nyquist, three, four = h(np.pi), h(2 * np.pi / 3), h(np.pi / 2)
    # The zero at -0.998227 leaves 1e-3 of the neighbouring gain at period 2T; periods 3T and 4T pass.
    assert min(abs(d.zeros + 1)) == pytest.approx(1 - 0.998227, abs=1e-6)
    assert nyquist / three < 2e-3 and four > three > 0
