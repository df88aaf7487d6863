"""The hybrid actuator's direction logic (issue 13): Fig 26's linear loop, section 6.1's gain sign, and
the start-from-hold delay against section 7.1's dwell (Pasch 1984, ch. 5-7, appendix iii)."""

import dataclasses
import math

import numpy as np
import pytest
import scipy.signal

from axislab import InputError
from axislab.actuators import DigitalController, HybridActuator, simulate, studies
from axislab.actuators import direction

# Ch. 5 constants: Kc = 636 counts/rad, Ke = 1.56 rad/s per count; the velocity servo of Figs 19-20
# (3 Hz, ζ = 0.2); ω = 64 rad/s (10 Hz) and A = B = 3.
KC, KE, WN, ZETA, OMEGA = 636.0, 1.56, 2 * math.pi * 3.0, 0.2, 64.0


def thesis_gains(A=3.0, B=3.0):
    """eq 50 (corrected: ω³ = K Kc Ke ωn²) and eqs 51-52 solved for K, Kv, Ka."""
    K = OMEGA**3 / (KC * KE * WN**2)
    kv = (B * OMEGA**2 - WN**2) / (K * KC * KE * WN**2)
    ka = (A * OMEGA - 2 * ZETA * WN) / (K * KC * KE * WN**2)
    return K, kv, ka


def fig26_loop(size, period=2e-3, duration=0.5, sub=20, flip=False):
    """Fig 26 written out here, independent of axislab: the velocity servo Ke ωn²/(s² + 2ζωn s + ωn²)
    and the encoder's Kc/s, discretised exactly (ZOH, scipy) at period/sub; the feedback of eq ii3 by
    backward differences; u = K (r - f) + 128 clipped to the D/A's 0..255 (appendix iii). ``flip``
    reverses the gain's sign with sign(r - x), as axislab's linear model did before issue 13."""
    K, kv, ka = thesis_gains()
    A = np.array([[0.0, KC, 0.0], [0.0, 0.0, 1.0], [0.0, -WN**2, -2 * ZETA * WN]])
    B = np.array([[0.0], [0.0], [KE * WN**2]])
    Ad, Bd, *_ = scipy.signal.cont2discrete((A, B, np.eye(3), np.zeros((3, 1))), period / sub)
    T = period
    c0, c1, c2 = (T * T + kv * T + ka) / T**2, (kv * T + 2 * ka) / T**2, ka / T**2
    s, x1, x2, out = np.zeros(3), 0.0, 0.0, []
    for _ in range(int(round(duration / period))):
        x0 = s[0]
        f = c0 * x0 - c1 * x1 + c2 * x2
        x2, x1 = x1, x0
        sign = -1.0 if flip and size - x0 < 0 else 1.0
        u = float(np.clip(sign * K * (size - f) + 128.0, 0.0, 255.0)) - 128.0
        for _ in range(sub):
            out.append(s[0])
            s = Ad @ s + Bd[:, 0] * u
    return np.array(out)


def legacy(act):
    """The plant before issue 13's coil: the pure 1 Hz lag, no particle lag, the drive stopping at full
    braking. On it the two gain-sign rules part visibly and the coil's discharge has a closed form."""
    return dataclasses.replace(act, brake=dataclasses.replace(
        act.brake, coil_model="lag", particle_time_constant=0.0, amplifier_voltage=act.brake.rated_voltage))


def overshoot(x, size):
    return 100.0 * (np.max(x) - size) / size


@pytest.fixture(scope="module")
def pasch():
    return HybridActuator.pasch()


@pytest.fixture(scope="module")
def fig40(pasch):
    return studies.step_size_study(actuator=pasch)


def test_fig_40_large_steps_are_the_linear_loops(fig40):
    # Fig 40: "the linearized system, with amplifier saturation". The independent loop overshoots 4.32 %
    # and 12.10 % at 3200 and 6400 counts; axislab's linear model before issue 13 gave 70 % and 106 %.
    rows = {r["size_counts"]: r for r in fig40.rows}
    for size in (3200, 6400):
        expected = overshoot(fig26_loop(float(size)), size)
        assert rows[size]["overshoot_percent"] == pytest.approx(expected, abs=0.1), size
    assert overshoot(fig26_loop(3200.0), 3200) == pytest.approx(4.32, abs=0.01)
    # Below the onset, no overshoot in either (Pasch: "rather large steps can be taken before the
    # system overshoots").
    assert rows[1600]["overshoot_percent"] < 0.1 and overshoot(fig26_loop(1600.0), 1600) < 0.1


def test_fig_40_onset_agrees_with_the_independent_loop(fig40):
    # The smallest step whose overshoot passes 0.5 %, bisected on the independent loop (5 plant steps
    # per sample are enough for the peak): about 1840 counts.
    lo, hi = 1600.0, 3200.0
    for _ in range(12):
        mid = 0.5 * (lo + hi)
        x = fig26_loop(mid, sub=5)
        v = np.diff(x)
        if overshoot(x, mid) > 0.5 or np.min(v) < -1e-3 * np.max(v):
            hi = mid
        else:
            lo = mid
    assert fig40.findings["first_overshooting_size_counts"] == pytest.approx(hi, rel=0.02)


def test_the_old_blow_up_is_the_sign_flip(pasch):
    # The cause of the old 70 %: reversing gain, valve and brake with sign(r - x) at the first crossing.
    # The independent loop with that flip blows up as well; without it neither does.
    lin = pasch.linear()
    ctrl = DigitalController().linearised()
    flipped = simulate(lin, dataclasses.replace(ctrl, gain_sign="set_point"), [3200.0] * 250)
    assert flipped.step_measures()["overshoot_percent"] > 50
    assert overshoot(fig26_loop(3200.0, flip=True), 3200) > 50
    # At the 0.1 ms plant step of the steps (20 per sample) the core's Euler gives 4.07 %; Figs 39-40 run
    # at 10 µs (studies.LINEAR_PLANT_STEP).
    coarse = simulate(lin, ctrl, [3200.0] * 250)
    assert coarse.step_measures()["overshoot_percent"] == pytest.approx(4.07, abs=0.01)
    fixed = simulate(lin, ctrl, [3200.0] * 250, substeps=200)
    assert fixed.step_measures()["overshoot_percent"] == pytest.approx(overshoot(fig26_loop(3200.0), 3200), abs=0.1)
    assert (fixed.valve == 1).all()


def test_fig_39_four_ms_against_the_independent_loop(pasch):
    # Fig 39 at 4 ms: the independent loop overshoots 0.248 % (axislab before issue 13: 1.64 %). The
    # core's linear plant gives 0.21 %: it still holds the motor's stall torque when backdriven and
    # integrates by semi-implicit Euler (docs/actuator.md).
    s = studies.sample_period_study((2e-3, 4e-3), actuator=pasch)
    rows = {r["period_s"]: r for r in s.rows}
    exact = overshoot(fig26_loop(50.0, period=4e-3, duration=0.3, sub=40), 50)
    assert exact == pytest.approx(0.248, abs=0.005)
    assert rows[4e-3]["overshoot_percent"] == pytest.approx(exact, abs=0.05)
    assert rows[4e-3]["reverses"]
    assert rows[2e-3]["overshoot_percent"] == pytest.approx(overshoot(fig26_loop(50.0, duration=0.3), 50), abs=0.01)


def encoder_directions(run, rule):
    """Section 6.1's rule, recomputed from the recorded positions: the direction of motion is the sign of
    the encoder's last difference, else (no count moved) the way to the set point."""
    x = np.floor(run.position[::run.substeps])
    toward = np.where(run.reference - x >= 0, 1, -1)
    if rule == "set_point":
        return toward
    moved = np.sign(np.diff(x, prepend=x[0]))
    out = np.where(moved != 0, moved, toward)
    out[0] = toward[0]
    return out


@pytest.mark.parametrize("rule", ["motion", "set_point"])
def test_the_controller_law_from_the_recorded_encoder(pasch, rule):
    # Appendix iii: u = YG (r - (G0 X0 - G1 X1 + G2 X2)) + 128, clipped to 0..255, whole steps; the sign
    # of YG and the valve follow the rule (section 6.1). Recomputed here from the encoder readings.
    ctrl = DigitalController(hold_band=3, gain_sign=rule)
    run = simulate(pasch, ctrl, [1600.0] * 250)
    K, kv, ka = thesis_gains()
    T = ctrl.period
    x = np.floor(run.position[::run.substeps])
    x1, x2 = np.r_[0.0, x[:-1]], np.r_[0.0, 0.0, x[:-2]]
    f = ((T * T + kv * T + ka) * x - (kv * T + 2 * ka) * x1 + ka * x2) / T**2
    d = encoder_directions(run, rule)
    servo = ~run.holding
    assert np.array_equal(run.valve[servo], d[servo])
    dac = np.clip(np.round(d * K * (run.reference - f) + 128), 0, 255)
    assert np.allclose(run.dac[servo], dac[servo], atol=1.0)
    assert np.mean(run.dac[servo] == dac[servo]) > 0.98          # off by one only where K's rounding tips it


def test_on_the_default_plant_the_rules_barely_differ(pasch):
    # With the eddy coil and the particle lag no step overshoots past the 3-count hold band, so the rule
    # only ever decides on the way in: the responses agree but for the 800-count step's last counts.
    s = direction.gain_sign_study(actuator=pasch)
    rows = {r["member"]: r for r in s.rows}
    assert s.findings["differing_members"] == ["800 counts"]
    for m in ("50 counts", "50 counts from hold", "800 counts", "1600 counts", "3200 counts"):
        a, b = rows[f"motion, {m}"], rows[f"set_point, {m}"]
        assert a["overshoot_percent"] == pytest.approx(b["overshoot_percent"], abs=0.005) and a["overshoot_percent"] < 0.6
        assert a["settling_time_s"] == b["settling_time_s"]
    assert rows["motion, 800 counts"]["final_error_counts"] == pytest.approx(-3.64, abs=0.01)
    assert rows["set_point, 800 counts"]["final_error_counts"] == pytest.approx(-3.68, abs=0.01)


def test_the_rules_differ_exactly_at_overshoot(pasch):
    pasch = legacy(pasch)
    s = direction.gain_sign_study(actuator=pasch)
    rows = {r["member"]: r for r in s.rows}
    # Where the overshoot stays inside the 3-count hold band the responses are identical.
    assert s.findings["differing_members"] == ["50 counts from hold", "1600 counts", "3200 counts"]
    for m in ("50 counts", "800 counts"):
        assert rows[f"motion, {m}"]["overshoot_percent"] == rows[f"set_point, {m}"]["overshoot_percent"]
    # Past it, by motion only the brake stops the overshoot, and it stops it sooner than reversing the
    # air (16 ms valve, then the pressure) does: 22.4 % against 38.2 % at 1600 counts.
    assert rows["motion, 1600 counts"]["overshoot_percent"] == pytest.approx(22.4, abs=0.1)
    assert rows["set_point, 1600 counts"]["overshoot_percent"] == pytest.approx(38.2, abs=0.1)
    assert rows["motion, 3200 counts"]["overshoot_percent"] == pytest.approx(33.9, abs=0.1)
    assert rows["set_point, 3200 counts"]["overshoot_percent"] == pytest.approx(54.4, abs=0.1)
    # docs/actuator.md's table: (overshoot %, settling s) by each rule.
    table = {"50 counts": ((0.70, 0.063), (0.70, 0.063)), "800 counts": ((0.0, 0.110), (0.0, 0.110)),
             "1600 counts": ((22.4, 0.193), (38.2, 0.211)), "3200 counts": ((33.9, 0.331), (54.4, 0.428)),
             "50 counts from hold": ((11.0, 0.408), (10.4, 0.447))}
    for member, expected in table.items():
        for rule, (o, t) in zip(("motion", "set_point"), expected):
            row = rows[f"{rule}, {member}"]
            assert row["overshoot_percent"] == pytest.approx(o, abs=0.05), (rule, member)
            assert row["settling_time_s"] == pytest.approx(t, abs=0.001), (rule, member)
    # During the 1600-count overshoot: by motion the valve still feeds +, by set point it already feeds -.
    for rule, valve in (("motion", 1), ("set_point", -1)):
        run = simulate(pasch, DigitalController(hold_band=3, gain_sign=rule), [1600.0] * 250)
        x = run.position[::run.substeps]
        v = run.speed[::run.substeps]
        k = np.flatnonzero((x > 1600 + 3) & (v > 0))[1]
        assert run.valve[k] == valve


def test_dwell_is_the_coil_not_the_valve(pasch):
    # Section 7.1's dwell is the valve switching and the pressure building the other way: here 16 ms
    # and 10 ms · ln 10 to 90 %, 39.0 ms. The model's shaft waits longer, for the brake coil to
    # discharge from its holding current through the first-order lag τ (Fig 15) toward the analog
    # loop's target until the brake's torque falls to the motor's stall torque (at i_off):
    # t = τ ln((i0 - i_target) / (i_off - i_target)).
    # The default plant: 219.4 ms from hold, 210.8 ms for the opposite move, the air ready at 39.2 ms.
    d = direction.dwell_study(actuator=pasch).findings
    assert (d["start_from_hold_delay_s"], d["opposite_move_dwell_s"]) == pytest.approx((0.2194, 0.2108), abs=2e-4)
    assert d["air_ready_s"] == pytest.approx(0.016 + 0.010 * math.log(10), abs=3e-4)
    # The closed form needs a first-order coil: the pure 1 Hz lag of the earlier plant.
    pasch = legacy(pasch)
    s = direction.dwell_study(actuator=pasch)
    ctrl = DigitalController(hold_band=3)
    K, _, _ = thesis_gains()
    ks, _, v = pasch.analog_loop()
    i_off, tau = pasch.offset_current(), pasch.brake.coil_time_constant
    dac = round(K * 50 + 128)                   # X0 = X1 = X2: the feedback is the position itself
    target = i_off - ks * (dac - ctrl.bias) * v
    assert target == pytest.approx(-0.320, abs=0.001) and tau == pytest.approx(0.159, abs=5e-4)
    for row in s.rows:
        assert row["air_ready_s"] == pytest.approx(0.016 + 0.010 * math.log(10), abs=3e-4)
        expected = tau * math.log((row["coil_current_at_start_a"] - target) / (i_off - target))
        assert row["first_motion_s"] == pytest.approx(expected, abs=3e-4), row["member"]
        assert row["coil_release_s"] <= row["first_motion_s"]
    assert s.findings["start_from_hold_delay_s"] == pytest.approx(0.2143, abs=2e-4)
    assert s.findings["opposite_move_dwell_s"] == pytest.approx(0.2066, abs=2e-4)
    assert s.rows[1]["holding_before"]
    assert [r["coil_release_s"] for r in s.rows] == pytest.approx([0.2142, 0.2065], abs=2e-4)
    assert s.rows[0]["coil_current_at_start_a"] == 2.0
    assert s.rows[1]["coil_current_at_start_a"] == pytest.approx(1.89, abs=0.005)
    assert "coil's discharge" in s.headline
    # With no coil lag the shaft starts as soon as the air is there (valve delay, then the pressure).
    def start(tau):
        act = HybridActuator.pasch(brake=dataclasses.replace(pasch.brake, coil_time_constant=tau))
        return direction.dwell_study(actuator=act).findings["start_from_hold_delay_s"]

    assert start(0.0) == pytest.approx(0.016 + 0.0037, abs=2e-4)    # the valve, then a little pressure
    # The ch. 5 constant τ = 20 ms, with the analog loop redesigned for it: 64 ms, still past the air's 39 ms.
    assert start(0.020) == pytest.approx(0.064, abs=5e-4)


def test_gain_sign_is_validated():
    with pytest.raises(InputError, match="gain_sign"):
        DigitalController(gain_sign="velocity")
    with pytest.raises(InputError, match="gain_sign"):
        DigitalController(gain_sign=["motion"])
    assert DigitalController().gain_sign == "motion"
    with pytest.raises(TypeError, match="controller"):
        direction.dwell_study(controller="fast")
    with pytest.raises(InputError, match="sizes"):
        direction.gain_sign_study(sizes=())
