"""Step-response families of Pasch's third-order loop through the core (Pasch 1984, ch. 5)."""

import control
import numpy as np
import pytest

from axislab.design import sampled, third_order
from axislab.design.third_order_steps import (ThirdOrderLoop, no_reversal_family, sample_period_family,
                                              three_real_family)


def continuous_step(A, B, omega, t, size):
    """eq 28's closed loop ω³/(s³ + Aω s² + Bω² s + ω³), by python-control."""
    sys = control.tf([omega**3], [1, A * omega, B * omega**2, omega**3])
    return size * control.step_response(sys, T=t).outputs


@pytest.mark.parametrize("A,B", [(3.0, 3.0), (2.06, 2.40), (1.75, 2.15), (2.0, 2.0)])
def test_fast_sampling_reproduces_the_continuous_loop(A, B):
    # Fig 26 with difference equations (ii3) at 0.1 ms: ωτ = 0.0064, so eq 48 holds to well under 1 %: the
    # backward differences and the hold lag the continuous loop by about a sample, which moves the response
    # by 0.2-0.33 % of the step (measured); not rounding, so 1 % is the claim checked.
    loop = ThirdOrderLoop(period=1e-4, substeps=1)
    r = loop.step(A, B, size=50.0, duration=0.2)
    y = continuous_step(A, B, loop.omega, r.time, 50.0)
    assert np.max(np.abs(r.output - y)) < 0.01 * 50


def test_sampled_poles_are_the_images_of_eq_28():
    # eqs 50-52 put the closed loop at s³ + Aωs² + Bω²s + ω³; sampled at T the poles are ≈ e^{sT}.
    loop = ThirdOrderLoop(period=1e-4, substeps=1)
    K, kv, ka = loop.gains(3.0, 3.0)
    T = loop.period
    P = control.sample_system(loop.plant(), T, "zoh")
    c0, c1, c2 = third_order.difference_coefficients(kv, ka, T)
    H = control.tf([c0, c1, c2], [1, 0, 0], T)
    cl = control.feedback(K * P, H)
    poles = np.sort_complex(cl.poles())
    # Three poles near e^{-ωT} (the triple root of A = B = 3: as roots of python-control's coefficients they
    # split by ~eps^(1/3), and sampling moves them by O(ωT)² ≈ 4e-5; 0.01 is far from both) ...
    near = poles[np.abs(poles - np.exp(-loop.omega * T)) < 0.01]
    assert len(near) == 3
    # ... the rest are the difference equations' own, fast (near the origin).
    assert np.all(np.abs(np.setdiff1d(poles, near)) < 0.5)


def test_no_reversal_border_never_overshoots():
    # Fig 34: on the border of eq 39 the velocity never reverses, so no member overshoots.
    # Sampling at 0.1 ms adds a trace (measured 7e-4 % at most): 0.3 % is far below a reversal's overshoot.
    fam = no_reversal_family(duration=0.5)
    assert len(fam.responses) == 20 and fam.status == "ok"
    for row in fam.rows():
        assert row["status"] == "ok" and row["overshoot_percent"] < 0.3, row


def test_itae_overshoots_where_the_constrained_itae_does_not():
    # The ITAE point (1.75, 2.15) overshoots (section 5.1); the constrained ITAE does not.
    loop = ThirdOrderLoop(period=1e-4)
    c = third_order.constrained_itae()
    assert loop.step(1.75, 2.15, duration=0.5).step_info()["overshoot_percent"] > 1.0
    assert loop.step(c.A, c.B, duration=0.5).step_info()["overshoot_percent"] < 0.3


def test_three_real_border_slows_away_from_the_cusp():
    # Fig 37: "the settling time degrades as one moves away from the A, B = 3 point".
    fam = three_real_family(duration=0.6)
    settle = [row["settling_time"] for row in fam.rows()]
    assert all(s is not None for s in settle)
    assert settle[-1] > settle[0] and settle[10] > settle[0]


def test_longer_sample_periods_depart_further():
    # Fig 39: 1 to 4 ms with difference equations; the departure from the continuous response grows.
    fam = sample_period_family(duration=0.3)
    loop = ThirdOrderLoop()
    dev = []
    for r in fam.responses:
        y = continuous_step(3.0, 3.0, loop.omega, r.time, 50.0)
        dev.append(np.max(np.abs(r.output - y)))
    assert all(b > a for a, b in zip(dev, dev[1:]))
    # At 2 ms (the thesis's choice) the response stays within 5 % of the step of the linear model.
    assert dev[2] < 0.05 * 50


def test_amplifier_saturation_slows_large_steps_only():
    # Fig 40: with a saturating amplifier, large steps take longer in proportion; the linear loop scales.
    lin = ThirdOrderLoop(period=1e-3)
    small, large = lin.step(3, 3, size=50, duration=0.3), lin.step(3, 3, size=6400, duration=0.3)
    # 6400 = 128 × 50, a power of two: every product and sum of the linear loop scales exactly, bit for bit.
    np.testing.assert_array_equal(128 * small.output, large.output)
    sat = ThirdOrderLoop(period=1e-3, input_limit=50.0)  # the 50-count step peaks at 37
    s_small, s_large = sat.step(3, 3, size=50, duration=0.6), sat.step(3, 3, size=6400, duration=0.6)
    assert not s_small.saturated.any() and s_large.saturated.any()
    assert s_large.step_info()["rise_time"] > 1.3 * s_small.step_info()["rise_time"]
    # Moderate steps barely saturate and keep the linear shape (Fig 40: "rather large steps can be
    # taken before the system overshoots").
    mid = sat.step(3, 3, size=400, duration=0.6).step_info()
    assert mid["overshoot_percent"] < 0.1


def test_run_discrete_rejects_a_bad_reference():
    loop = ThirdOrderLoop()
    with pytest.raises(ValueError, match="reference"):
        sampled.run_loop(loop.plant(), sampled.feedback_controller(1, 0, 0, 1e-3), [0.0, np.nan], 1e-3)


def test_families_are_results_with_long_time_series():
    fam = sample_period_family(periods=(1e-3, 2e-3), duration=0.05)
    d = fam.to_dict()
    assert d["name"] == "family-sample-period" and [m["member"] for m in d["members"]] == ["T=1 ms", "T=2 ms"]
    ts = fam.timeseries()
    assert list(ts) == ["time_s", "member", "position_counts", "command_counts"]
    # The two members' plant steps (0.25 and 0.5 ms) one after the other: 200 + 100 rows.
    assert np.count_nonzero(ts["member"] == 0) == 200 and np.count_nonzero(ts["member"] == 1) == 100
    assert list(fam.figures()) == ["family-sample-period"]
