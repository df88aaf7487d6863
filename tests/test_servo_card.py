"""The servo card's filter (Oei 1996, eqs 4.3-4.8) and the sampled loop in the core."""

import control
import numpy as np
import pytest

from axislab import InputError
from axislab.design import sampled
from axislab.design.servo_card import ServoCardFilter, search_pd

T = 1e-4  # the card's sample period in section 4.3


@pytest.fixture(scope="module")
def bender():
    """eq 2.24."""
    return control.zpk([-30 + 100j, -30 - 100j], [-0.245, -3, -55 + 260j, -55 - 260j], 7)


def test_transfer_function_is_the_z_transform_of_eq_4_3():
    # eq 4.4 with eq 4.3's 1/256: the filter is FIR with taps Kp + Kd + Ki/256, -Kd + Ki/256, Ki/256...
    f = ServoCardFilter(kp=40, ki=512, kd=300, lim=4)
    taps = np.zeros(5)
    taps[:] += 512 / 256
    taps[0] += 40 + 300
    taps[1] -= 300
    w = np.linspace(0.01, 3.0, 40)
    direct = np.array([np.sum(taps * np.exp(-1j * wi * np.arange(5))) for wi in w])
    # Sums of five taps (Σ|tap| = 648) that stay above |342 - 298| - 6 = 38: a few ulps times 17.
    np.testing.assert_allclose(f.tf(T)(np.exp(1j * w)), direct, rtol=1e-13, atol=0)


def test_pd_zero_eq_4_8_and_the_thesis_gains():
    # eq 4.8: zero at Kd / (Kp + Kd). Kp = 2000, Kd = 25000 (section 4.3).
    assert ServoCardFilter(kp=2000, kd=25000).zero() == 25000 / 27000          # the same division
    z = ServoCardFilter(kp=2000, kd=25000).tf(T).zeros()
    assert z[0].real == pytest.approx(25000 / 27000, rel=1e-15)   # the root of 27000 z - 25000: a few ulps
    # The thesis's Kp = 5.43 is not an integer; the card cannot hold it.
    with pytest.raises(InputError, match="kp"):
        ServoCardFilter(kp=5.43, kd=25000)
    # Kp = 5.43 would put the zero at 0.999783, not at the printed 0.999762275 (that needs Kp = 5.94);
    # the nearest settable gain, Kp = 6, gives 0.999760.
    assert 25000 / 25005.43 == pytest.approx(0.9997828, abs=5e-8)                    # to the 7 decimals written
    assert ServoCardFilter(kp=6, kd=25000).zero() == pytest.approx(0.99976006, abs=5e-9)  # 8 decimals


def test_accumulator_window_cancels_the_integrator_pole():
    # eq 4.5-4.6: Σ_{m=0}^{lim} z^-m has its zeros on the unit circle, none at z = 1.
    f = ServoCardFilter(kp=0, ki=256, lim=7)
    z = f.accumulator_zeros()
    np.testing.assert_allclose(np.abs(z), 1.0, rtol=1e-15)          # e^{2πik/8}: |z| = 1 to an ulp
    assert np.min(np.abs(z - 1.0)) > 0.5                              # |e^{2πi/8} - 1| = 0.765
    # Hence finite DC gain: lim + 1 (times Ki/256): eight taps of exactly 1.
    assert control.dcgain(f.tf(T)) == 8.0


def test_card_loop_matches_the_linear_model_when_nothing_saturates(bender):
    # Small error (5000 counts), fine encoder: the integer filter behaves as H(z) (eq 4.7-4.8).
    f = ServoCardFilter(kp=5, kd=1)
    cpu, scale = 1e6, 1e-6
    ref = np.full(4000, 5e-3)
    run = f.simulate(bender, ref, T, counts_per_unit=cpu, output_scale=scale)
    assert not run.saturated.any()
    loop = control.feedback(f.tf(T) * control.sample_system(bender, T, "zoh"), 1)
    _, y = control.forced_response(loop, T=np.arange(4000) * T, U=ref)
    # The card measures the error in whole counts and outputs whole counts: the run stays within a count or
    # two of the linear model (measured 0.16 counts; 1 count = 1/counts_per_unit = 1e-6).
    assert np.max(np.abs(run.output - y)) < 2 / cpu


def test_saturation_acts_as_on_the_card(bender):
    # Kp = 2000, Kd = 25000 (Fig 4.4): on a 90° step the 16-bit output saturates; the run stays finite.
    f = ServoCardFilter(kp=2000, kd=25000)
    cpu = 8000 / (2 * np.pi)
    run = f.simulate(bender, np.full(30000, np.pi / 2), T, counts_per_unit=cpu, output_scale=1 / cpu)
    assert run.status == "ok" and np.all(np.isfinite(run.output))
    assert run.saturated.mean() > 0.1              # measured 45 % of the time
    info = run.step_info()
    assert info["overshoot_percent"] > 10          # Fig 4.4: "overshoots and oscillates badly" (measured 27 %)
    assert abs(info["steady_state_error"]) < 2 / cpu  # ... but zero steady-state error, to the encoder's count


def test_unstable_gains_report_divergence(bender):
    # The card's 16-bit output bounds the input, so a stable plant cannot diverge under it; a linear
    # compensator with far too much gain does, and the status says so with no NaN returned.
    loop = sampled.filter_controller(control.tf([1e7], [1], T))
    run = sampled.run_loop(bender, loop, np.full(20000, 1e-3), T)
    assert run.status == "diverged"
    assert np.all(np.isfinite(run.output)) and len(run.output) < 20000


def half_sine(n_rise, n_total, amplitude):
    """Section 4.3's shaped move: half a period of a sinusoid with a DC offset (1.375 Hz: 3636 samples)."""
    k = np.arange(n_total)
    return amplitude * np.where(k < n_rise, 0.5 - 0.5 * np.cos(np.pi * k / n_rise), 1.0)


def test_search_meets_the_spec_through_the_core(bender):
    # 8000 counts/rev and a 16-bit ±10 V output; a 90° half-sine move over 1 s (section 4.3's shape).
    cpu, scale = 8000 / (2 * np.pi), 10 / 32768
    ref = half_sine(10000, 30000, np.pi / 2)
    res = search_pd(bender, ref, T, counts_per_unit=cpu, output_scale=scale, max_overshoot_percent=1.0,
                    max_steady_state_error=2 / cpu, kp_values=[300, 1000, 2400, 8000], kd_values=[0, 25000])
    assert res.feasible
    check = res.best.simulate(bender, ref, T, counts_per_unit=cpu, output_scale=scale).step_info()
    assert check["overshoot_percent"] <= 1.0 and abs(check["steady_state_error"]) <= 2 / cpu
    assert res.step["rise_time"] == check["rise_time"]      # the same run in the core: deterministic
    # Every other feasible candidate rises no faster.
    for kp, kd, ok, _ in res.candidates:
        if ok:
            other = ServoCardFilter(kp=kp, kd=kd).simulate(bender, ref, T, counts_per_unit=cpu,
                                                           output_scale=scale).step_info()
            assert other["rise_time"] >= check["rise_time"]


def test_search_reports_infeasible_with_the_best_found(bender):
    cpu = 8000 / (2 * np.pi)
    res = search_pd(bender, np.full(5000, np.pi / 2), T, counts_per_unit=cpu, output_scale=1 / cpu,
                    kp_values=[2000], kd_values=[0, 25000], max_overshoot_percent=0.0)
    assert not res.feasible and res.status == "infeasible"
    assert res.best.kp == 2000 and res.to_dict()["feasible"] is False


def test_bad_input_names_the_key(bender):
    with pytest.raises(InputError, match="kd"):
        ServoCardFilter(kp=1, kd=30000)
    with pytest.raises(InputError, match="lim"):
        ServoCardFilter(kp=1, lim=-1)
    with pytest.raises(InputError, match="period"):
        ServoCardFilter(kp=1).simulate(bender, [1.0], 0.0, counts_per_unit=1, output_scale=1)
    with pytest.raises(InputError, match="plant"):
        sampled.run_loop(control.tf([1, 0, 0], [1, 1]), sampled.feedback_controller(1, 0, 0, T), [1.0], T)


def test_a_discretised_design_runs_in_the_core_as_python_control_predicts(bender):
    # The path of the design chapters: lead-lag on eq 2.24 (ch. 3), Tustin at T = 1e-2 s (eq 4.1-4.2),
    # run as a difference equation against the ZOH plant in the core; python-control's discrete closed
    # loop of the same two transfer functions is the independent reference.
    from axislab.design import discretize, lead_lag

    Td = 1e-2
    design = lead_lag(bender, 3.0, 60.0)
    Cz = discretize(design.compensator, Td, "tustin").discrete
    run = sampled.run_loop(bender, sampled.filter_controller(Cz), np.ones(2000), Td)
    loop = control.feedback(Cz * control.sample_system(bender, Td, "zoh"), 1)
    _, y = control.step_response(loop, T=np.arange(2000) * Td)
    # python-control runs the closed loop in its coefficient form, whose poles crowd z = 1: it holds the
    # response only to eps Σ|a_k|/|Σ a_k| (7e-9 here); the core runs plant and filter apart. 10x that bound.
    a = loop.den[0][0]
    bound = np.finfo(float).eps * np.sum(np.abs(a)) / abs(np.sum(a))
    assert np.max(np.abs(run.output - y)) < 10 * bound
    # Zero steady-state error from the PI, as in the continuous design (Fig 3.6, 4.1): at 20 s what is left is
    # the slow closed-loop pole at -0.306 (a 2 % residue) decayed by e^{-6.1}, 4.5e-5.
    assert run.output[-1] == pytest.approx(1.0, abs=1e-4)
