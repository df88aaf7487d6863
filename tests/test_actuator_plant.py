"""The hybrid actuator's plant against Pasch (1984): the coil (Figs 15-16), the particles (Fig 17), the
amplifier's voltage limit (ch. 5 constants, section 6.2), the DC motor's region (Fig 25), the brake's
heat (ch. 7) and the ch. 5 constants K_b, K_a, V_max and τ that the thesis lists but never uses.

Reference values are computed here from the thesis's readings with numpy and python-control, not
taken from the code under test.
"""

import dataclasses
import math

import control
import numpy as np
import pytest

from axislab import InputError
from axislab.actuators import AirMotor, DigitalController, HybridActuator, ParticleBrake, simulate
from axislab.actuators import scenario
from axislab.actuators.brake_energy import brake_energy, brake_power
from axislab.actuators.hybrid import FT_LB, HP
from axislab.exceptions import ScenarioError


def phase_deg(tf, f_hz):
    """Phase of ``tf`` at ``f_hz`` [°], unwrapped from 0 at low frequency."""
    f = np.atleast_1d(np.asarray(f_hz, float))
    resp = np.array([control.evalfr(tf, 2j * np.pi * x) for x in f])
    return np.degrees(np.unwrap(np.angle(resp)))


@pytest.fixture(scope="module")
def pasch():
    return HybridActuator.pasch()


def legacy(act):
    """The earlier model: the pure 1 Hz lag, no particle lag, the drive stopping at full braking."""
    return dataclasses.replace(act, brake=dataclasses.replace(
        act.brake, coil_model="lag", particle_time_constant=0.0, amplifier_voltage=act.brake.rated_voltage))


def start_delay(act):
    """How long the shaft stays still after a 50-count step from the hold state [s]."""
    run = simulate(act, DigitalController(hold_band=3), [50.0] * 250, start_holding=True)
    return float(run.time[np.flatnonzero(run.speed != 0)[0]])


# --- Figs 15-16: the coil -------------------------------------------------------------------------

def test_eddy_coil_follows_fig_16(pasch):
    # Section 3.3: "a break point at about 1Hz" (Fig 15) and "the maximum phase lag is about -50
    # degrees and occurs at about 20Hz" (Fig 16), then "additional phase lead".
    y = pasch.brake.coil_admittance()
    f = np.logspace(-2, 4, 3001)
    ph = phase_deg(y, f)
    assert ph[np.argmin(np.abs(f - 20.0))] == pytest.approx(-50.0, abs=0.5)
    # -50° at 20 Hz is the largest lag at any frequency.
    assert f[np.argmin(ph)] == pytest.approx(20.0, rel=0.05)
    # The -3 dB break at 1 Hz.
    mag = np.abs(np.array([control.evalfr(y, 2j * np.pi * 1.0)]))[0]
    assert 20 * np.log10(mag) == pytest.approx(-3.01, abs=0.05)
    # Below 20 Hz the lag only grows: 1 Hz -32.6°, 5 Hz -40.2°, 10 Hz -45.7°.
    below = ph[(f > 0.01) & (f < 20.0)]
    assert np.all(np.diff(below) < 1e-9)
    # The assumption that closes the fit: the high-frequency admittance is -25 dB of the DC one.
    p1, z1, p2, z2 = np.ravel(pasch.brake.coil_sections())
    assert 20 * np.log10(p1 * p2 / (z1 * z2)) == pytest.approx(-25.0, abs=0.01)
    # docs/actuator.md's phases: 1 Hz -32.6°, 5 Hz -40.2°, 10 Hz -45.7°, 100 Hz -25.6°, 1 kHz -2.9°.
    assert phase_deg(y, [1e-3, 1.0, 5.0, 10.0, 100.0, 1000.0])[1:] == pytest.approx(
        [-32.6, -40.2, -45.7, -25.6, -2.9], abs=0.05)
    # Lead above 20 Hz: the phase climbs back toward 0.
    assert phase_deg(y, 100.0)[0] > -30.0 and phase_deg(y, 1000.0)[0] > -5.0
    # The earlier pure lag has -atan(20) = -87.1° at 20 Hz: 37° more than Fig 16 measured.
    old = legacy(pasch).brake.coil_admittance()
    assert phase_deg(old, 20.0)[0] == pytest.approx(-math.degrees(math.atan(20.0)), abs=1e-6)


def test_inter_winding_capacitance_cannot_make_fig_16():
    # Section 3.3 blames the lead on inter-winding capacitance. Across the 1 Hz coil, R Y = 1/(1 + jωτ)
    # + jω C R reaches -50° at 20 Hz only for C R = 0.373 ms (37 μF on a 10 Ω coil), and then at a
    # resonance: -82° at 15 Hz, +72° at 22 Hz. Fig 16's -50° is a broad largest lag, not a resonance.
    from scipy.optimize import brentq

    tau = 1 / (2 * math.pi)

    def ph(f, cr):
        w = 2 * math.pi * f
        return math.degrees(np.angle(1 / (1 + 1j * w * tau) + 1j * w * cr))

    cr = brentq(lambda c: ph(20.0, c) + 50.0, 1e-6, 1e-2)
    assert cr == pytest.approx(3.73e-4, rel=1e-3)
    assert ph(15.0, cr) == pytest.approx(-81.9, abs=0.1) and ph(22.0, cr) == pytest.approx(71.7, abs=0.1)


def test_core_coil_is_the_zoh_image_of_the_admittance(pasch):
    # The core's coil current in a run against scipy's exact zero-order-hold discretisation of the
    # admittance (Fig 16), driven by the analog loop's drive rebuilt from the recorded signals
    # (Fig 18: i_off - K_s (v_ref - dir ω) + K_a dir dω/dt), up to the first hold or diode block.
    import scipy.signal as sig

    ctrl = DigitalController(hold_band=3)
    run = simulate(pasch, ctrl, [50.0] * 150)
    ks, ka, v = pasch.analog_loop()
    n, m, dt = len(run.time), run.substeps, run.time[1] - run.time[0]
    dac, hold, dirn = (np.repeat(x, m)[:n].astype(float) for x in (run.dac, run.holding, run.valve))
    acc = np.append(0.0, np.diff(run.speed) / dt)
    i_off, lim = pasch.offset_current(), pasch.brake.drive_limit()
    drive = np.clip(i_off - (ks * ((dac - 128.0) * v - dirn * run.speed) - ka * dirn * acc), -lim, lim)
    stop = np.flatnonzero((hold > 0) | (run.coil_current <= 0))
    end = stop[0] if len(stop) else n
    assert end > 1000                                   # 0.1 s of the move
    ss = control.ss(pasch.brake.coil_admittance())
    ad, bd, c, d, _ = sig.cont2discrete((ss.A, ss.B, ss.C, ss.D), dt, method="zoh")
    x, worst = np.zeros((ss.A.shape[0], 1)), 0.0
    for k in range(end - 1):
        u = drive[k] - i_off
        x = ad @ x + bd * u
        worst = max(worst, abs(float((c @ x + d * u)[0, 0]) + i_off - run.coil_current[k + 1]))
    assert worst < 1e-9


def test_eddy_coil_is_an_rl_ladder(pasch):
    # Poles and zeros interlace on the negative real axis, lowest a pole: the driving-point admittance
    # of a coil coupled to shorted eddy-current loops (no capacitance needed for the lead).
    sections = pasch.brake.coil_sections()
    corners = []
    for pole, zero in sections:
        corners += [pole, zero]
    assert corners == sorted(corners) and len(corners) == 4
    # The corners scale with the break: halving the coil's time constant doubles them.
    b2 = dataclasses.replace(pasch.brake, coil_time_constant=pasch.brake.coil_time_constant / 2)
    assert np.allclose(np.ravel(b2.coil_sections()), 2 * np.ravel(sections))


def test_core_spec_carries_the_coil_the_particles_and_the_drive_limit(pasch):
    spec = pasch.core_spec()
    assert spec["coil_sections"] == [tuple(map(float, s)) for s in pasch.brake.coil_sections()]
    assert spec["coil_drive_limit"] == pytest.approx(2.0 * 15.0 / 11.0)
    assert spec["particle_time_constant"] == pytest.approx(pasch.brake.particle_time_constant)
    old = legacy(pasch).core_spec()
    assert old["coil_sections"] == [(2 * math.pi, math.inf)] and old["coil_drive_limit"] == 2.0


# --- Fig 17: the particles ------------------------------------------------------------------------

def test_particle_lag_is_fig_17s_phase(pasch):
    # Fig 17: velocity over current has "a maximum of about -150 degrees at about 25Hz"; speed is the
    # integral of torque (-90°), so the particles lag the current by 60° there.
    tp = pasch.brake.particle_time_constant
    velocity = pasch.brake.particle_lag() * control.tf([1.0], [1.0, 0.0])
    assert phase_deg(velocity, [1e-3, 25.0])[1] == pytest.approx(-150.0, abs=0.01)
    assert tp == pytest.approx(math.tan(math.radians(60)) / (2 * math.pi * 25), rel=1e-12)
    # Section 3.3 adds the coil's lag to it: "a total of about -200 degrees at around 25Hz".
    total = phase_deg(pasch.brake.coil_admittance() * velocity, [1e-3, 25.0])[1]
    assert total == pytest.approx(-200.0, abs=2.0)


def test_run_torque_follows_the_particle_lag_of_the_recorded_current(pasch):
    # Independent re-implementation of the particle lag (Fig 17) on the core's recorded coil current:
    # x' = (i - x)/τp, exact for a current held over each plant step, then T = T_max tanh(x/i_sat).
    run = simulate(pasch, DigitalController(hold_band=3), [50.0] * 100)
    b, dt = pasch.brake, run.time[1] - run.time[0]
    a = math.exp(-dt / b.particle_time_constant)
    x, expected = run.coil_current[0], []
    for i_next in np.append(run.coil_current[1:], np.nan):
        x = i_next + (x - i_next) * a
        expected.append(b.max_torque * math.tanh(max(x, 0.0) / b.saturation_current))
    assert np.allclose(run.brake_torque[:-1], expected[:-1], rtol=1e-9, atol=1e-12)


# --- The analog loop on the new plant -------------------------------------------------------------

def test_analog_loop_keeps_figs_19_20_with_the_eddy_coil_and_particles(pasch):
    # Ch. 4: the velocity servo measured 3 Hz, ζ = 0.2 (Figs 19-20), D/A gain 1.56 rad/s per count.
    tf = pasch.velocity_servo()
    poles = tf.poles()
    assert len(poles) == 4 and np.all(poles.real < 0)
    slow = poles[np.argmin(np.abs(poles))]
    assert abs(slow) == pytest.approx(2 * math.pi * 3.0, rel=1e-9)
    assert -slow.real / abs(slow) == pytest.approx(0.2, rel=1e-9)
    assert control.dcgain(tf) == pytest.approx(1.56, rel=1e-9)
    ks, ka, _ = pasch.analog_loop()
    assert ks == pytest.approx(0.01066, abs=5e-6) and ka == pytest.approx(5.18e-5, abs=5e-8)
    # The other two poles are real and more than twice as fast (41 and 99 rad/s), so the servo stays
    # "much like a second order plant" (ch. 4).
    others = np.sort(np.abs(poles[np.abs(poles.imag) < 1e-9]))
    assert len(others) == 2 and others[0] > 2 * abs(slow)
    assert others == pytest.approx([41.3, 99.2], abs=0.1)


def test_legacy_options_give_the_earlier_gains(pasch):
    # docs/actuator.md's K_s = 0.01251 A s/rad and K_a = 3.64e-4 A s²/rad of the pure-lag design,
    # from the second-order polynomial J τ s² + (J - g τ + k K_a) s + (k K_s - g) in closed form.
    old = legacy(pasch)
    J, tau = old.inertia, old.brake.coil_time_constant
    g = old.motor.slope_at_rest()
    k = old.brake.slope(old.offset_current())
    wn, z = 2 * math.pi * 3.0, 0.2
    ks, ka, _ = old.analog_loop()
    assert ks == (wn**2 * J * tau + g) / k
    assert ka == (2 * z * wn * J * tau - J + g * tau) / k
    assert ks == pytest.approx(0.01251, abs=5e-6) and ka == pytest.approx(3.64e-4, abs=5e-7)


def test_start_from_hold_delay_with_each_coil(pasch):
    # The shaft waits for the coil to let go of the hold current. The earlier pure lag: 214 ms; the
    # eddy coil with the particle lag: 219 ms (its low-frequency lag 1/p1 + 1/p2 - 1/z1 - 1/z2 is
    # 0.132 s against 0.159 s, and the particles add 11 ms).
    assert start_delay(legacy(pasch)) == pytest.approx(0.2143, abs=2e-4)
    assert start_delay(pasch) == pytest.approx(0.2193, abs=2e-4)
    corners = np.ravel(pasch.brake.coil_sections())
    low_lag = 1 / corners[0] + 1 / corners[2] - 1 / corners[1] - 1 / corners[3]
    assert low_lag == pytest.approx(0.132, abs=1e-3)


# --- The amplifier's voltage limit ----------------------------------------------------------------

def test_drive_limit_is_v_max_over_r(pasch):
    # K_b's 11 V is full braking (2 A); the amplifier reaches 15 V (section 6.2): the drive is bounded
    # at 2 A x 15/11, and the current never goes past it.
    assert pasch.brake.drive_limit() == pytest.approx(2.0 * 15.0 / 11.0)
    run = simulate(pasch, DigitalController(hold_band=3), [800.0] * 150)
    assert run.coil_current.max() <= pasch.brake.drive_limit() + 1e-12
    old = simulate(legacy(pasch), DigitalController(hold_band=3), [800.0] * 150)
    assert old.coil_current.max() <= 2.0
    with pytest.raises(InputError, match="amplifier_voltage"):
        ParticleBrake(10.0, amplifier_voltage=5.0)


def test_drive_limit_changes_the_stop_not_the_start(pasch):
    # Leaving the hold the loop drives the coil to i_off - K_s v_ref, inside ±2 A: the start-from-hold
    # delay does not depend on V_max; the stop does (the 15 V brake stops without the 10 % overshoot).
    lag = legacy(pasch)
    lag15 = dataclasses.replace(lag, brake=dataclasses.replace(lag.brake, amplifier_voltage=15.0))
    assert start_delay(lag15) == start_delay(lag)
    ks, _, v = lag.analog_loop()
    assert lag.offset_current() - ks * 127 * v > -2.0
    # Under either gain-sign rule (section 6.1's, and the set-point rule the figures were first measured by).
    for rule, expected in (("motion", 11.02), ("set_point", 10.41)):
        runs = [simulate(a, DigitalController(hold_band=3, gain_sign=rule), [50.0] * 250, start_holding=True)
                for a in (lag, lag15)]
        over = [r.to_dict()["overshoot_percent"] for r in runs]
        assert over[0] == pytest.approx(expected, abs=0.01) and over[1] == pytest.approx(0.0, abs=1e-9), rule


# --- Fig 25: the DC motor's region ----------------------------------------------------------------

def test_fig_25_matches_the_hybrid_with_a_limited_command():
    # Section 4.1: "if ω > 0, T_stall,hybrid = T_stall,DCmotor and -i_off <= i_cmd <= i_off, the
    # operating curves for the hybrid actuator are functionally identical to those of the DC motor"
    # (for Fig 21's straight motor line and a linear brake).
    stall, w0 = 4.0, 900.0
    act = HybridActuator.pasch(motor=AirMotor.linear(stall, w0),
                               brake=ParticleBrake(max_torque=10.0, saturation_current=None, max_current=2.0))
    w = np.linspace(0.0, w0, 101)
    low, high = act.operating_region(w, command_limit=act.offset_current())
    # Fig 25 from its definition: between the torque-speed lines at +V1 and -V1.
    assert np.allclose(high, stall * (1 - w / w0)) and np.allclose(low, -stall * (1 + w / w0))
    dlow, dhigh = act.dc_motor_region(w)
    assert np.allclose(low, dlow) and np.allclose(high, dhigh)


def test_hybrid_region_is_larger_than_the_current_limited_dc_motor(pasch):
    # Section 4.1: with the corners cut at |T| <= T_stall "the hybrid actuator has a larger operating
    # region", the more so at full braking.
    w = np.linspace(0.0, pasch.motor.no_load_speed(), 201)
    low, high = pasch.operating_region(w)
    dlow, dhigh = pasch.dc_motor_region(w, current_limited=True)
    assert np.all(low <= dlow + 1e-12) and np.all(high >= dhigh - 1e-12)
    stall = pasch.motor.torques[0]
    assert np.max(dhigh) == pytest.approx(stall) and np.min(dlow) == pytest.approx(-stall)
    # Its braking torque at rest is 2.5 x the DC motor's.
    assert -low[0] / stall == pytest.approx((pasch.brake.full_torque() - stall) / stall)
    assert -low[0] / stall > 2.4


def test_no_load_speed_of_the_motor_curves():
    assert AirMotor.linear(4.0, 900.0).no_load_speed() == pytest.approx(900.0)
    m = AirMotor.pasch()
    # T = c - b ω above the knee reaches zero at c/b, with c² = 4 b P (P = 1.5 hp, b = 4e-3 ft lb s).
    b = 4e-3 * FT_LB
    assert m.no_load_speed() == pytest.approx(math.sqrt(4 * b * 1.5 * HP) / b)


# --- Ch. 7: the brake's heat ----------------------------------------------------------------------

@pytest.mark.parametrize("size", [50.0, 800.0])
def test_brake_heat_closes_the_energy_balance(pasch, size):
    # Work done by the air motor = heat in the brake + kinetic energy left (the shaft ends at rest):
    # the brake turns the motor's work into heat (section 7: "a large amount of power would be
    # dissipated by the brake").
    run = simulate(pasch, DigitalController(hold_band=3), [size] * 250)
    w = run.speed
    mid = np.append(0.5 * (w[:-1] + w[1:]), w[-1])
    dt = run.time[1] - run.time[0]
    motor_work = float(np.sum(run.motor_torque * mid) * dt)
    kinetic = 0.5 * pasch.inertia * w[-1] ** 2
    e = brake_energy(run)
    assert e == pytest.approx(motor_work - kinetic, rel=0.02)
    assert np.all(brake_power(run) >= 0)
    # Roughly the stall torque times the angle turned: the brake holds the motor back all the way.
    angle = size / pasch.counts_per_radian
    assert 0.5 < e / (pasch.motor.torques[0] * angle) < 2.0
    assert run.to_dict()["brake_energy_j"] == e


# --- Ch. 5 constants: K_b, K_a, V_max, τ ----------------------------------------------------------

def test_kb_cannot_hold_with_the_motor_and_section_3_3(pasch):
    # K_b = 17 ft lb / 11 V: read as the brake's torque at its rated 11 V, a 23.05 N m brake.
    brake_kb = 17 * FT_LB
    assert brake_kb == pytest.approx(23.05, abs=0.01)
    # Section 3.3: "approximately 3 times the peak motor torque" -> a 7.68 N m motor peak.
    assert brake_kb / 3 == pytest.approx(7.68, abs=0.01)
    # Section 3.2's 1.5 hp with ch. 5's b = 4e-3 ft lb/(rad/s) above 30 rad/s fixes the peak at 4.763 N m.
    peak = max(AirMotor.pasch().torques)
    assert peak == pytest.approx(4.763, abs=1e-3)
    # Keeping that slope, a 7.68 N m peak needs (T_peak + 30 b)² / (4 b) = 3.80 hp, not 1.5 hp;
    b = 4e-3 * FT_LB
    assert (brake_kb / 3 + 30 * b) ** 2 / (4 * b) / HP == pytest.approx(3.80, abs=0.01)
    # keeping 1.5 hp, the K_b brake is 4.84 x the motor, not 3 x. The model keeps §3.2, §3.3 and
    # ch. 5's slopes: 14.29 N m, 13.78 N m at full braking.
    assert brake_kb / peak == pytest.approx(4.84, abs=0.01)
    assert pasch.brake.max_torque == pytest.approx(3 * peak)
    assert pasch.brake.full_torque() == pytest.approx(13.78, abs=0.01)


def test_ka_and_kb_are_not_in_the_thesis_gains(pasch):
    # Eq 50 (corrected, ω³ = K Kc Ke ωn²) gives K from Kc = 636, Ke = 1.56 and ωn alone: the D/A feeds
    # the analog velocity loop (Figs 18, 26), not the amplifier, so K_a = 30 V/255 and K_b never enter.
    K = 64.0**3 / (636 * 1.56 * (2 * math.pi * 3.0) ** 2)
    assert K == pytest.approx(0.7436, abs=1e-4)
    # What K_a K_b would be, a D/A wired to the amplifier: 0.2465 N m per count, 62.9 N m at 255.
    assert 30.0 / 255 == pytest.approx(0.1176, abs=1e-4)
    # docs/actuator.md: `max_torque = "17 ft*lbf"` selects K_b's brake.
    kb = scenario.parse({"actuator": {"brake": {"max_torque": "17 ft*lbf"}}, "step": [{"size": 50}]}).actuator
    assert kb.brake.max_torque == pytest.approx(17 * FT_LB)
    ka_kb = 30.0 / 255 * 17 * FT_LB / 11
    assert ka_kb == pytest.approx(0.2465, abs=1e-4) and 255 * ka_kb == pytest.approx(62.9, abs=0.1)
    # Ke's full scale, 127 counts x 1.56 rad/s, is 1892 RPM: "approximately 2000Rpm" (ch. 4).
    assert 127 * 1.56 * 60 / (2 * math.pi) == pytest.approx(1892, abs=1)


def test_tau_20ms_is_not_the_coil_lag(pasch):
    # τ = 20 ms as the coil's lag: a break at 7.96 Hz (Fig 15: 1 Hz) and -68.3° at 20 Hz (Fig 16: -50°).
    lag20 = control.tf([1.0], [0.02, 1.0])
    assert 1 / (2 * math.pi * 0.02) == pytest.approx(7.96, abs=0.01)
    assert phase_deg(lag20, 20.0)[0] == pytest.approx(-68.3, abs=0.05)
    # As the particles' lag it gives -162.3° of velocity phase at 25 Hz (Fig 17: -150°, i.e. 11.0 ms).
    assert phase_deg(lag20 * control.tf([1.0], [1.0, 0.0]), [1e-3, 25.0])[1] == pytest.approx(-162.3, abs=0.05)
    # The analog loop on a 20 ms coil: already damped beyond ζ = 0.2 without the damping pot,
    # J τ s² + (J - g τ) s + ..., so the 3 Hz, ζ = 0.2 servo needs K_a < 0 (positive acceleration
    # feedback), while ch. 4 needed the pot to stabilise the loop.
    J, g = pasch.inertia, pasch.motor.slope_at_rest()
    zeta_no_pot = (J - g * 0.02) / (J * 0.02) / (2 * 2 * math.pi * 3.0)
    assert zeta_no_pot == pytest.approx(1.03, abs=0.01)
    a20 = dataclasses.replace(legacy(pasch), brake=dataclasses.replace(legacy(pasch).brake, coil_time_constant=0.02))
    assert a20.analog_loop()[1] < 0
    # And its start-from-hold delay is 64 ms, not the 27 ms of 214 ms x 20/159: the loop's gains
    # change with τ.
    assert start_delay(a20) == pytest.approx(0.0640, abs=2e-4)
    assert 0.2143 * 0.02 / legacy(pasch).brake.coil_time_constant == pytest.approx(0.027, abs=5e-4)


# --- Scenario keys --------------------------------------------------------------------------------

def test_scenario_selects_the_old_coil():
    data = {"actuator": {"brake": {"coil_model": "lag", "particle_time_constant": "0 s",
                                   "amplifier_voltage": "11 V"}}, "step": [{"size": 50}]}
    act = scenario.parse(data).actuator
    assert act.brake.coil_model == "lag" and act.brake.particle_time_constant == 0.0
    assert act.brake.drive_limit() == act.brake.max_current
    with pytest.raises(ScenarioError, match="coil_model"):
        scenario.parse({"actuator": {"brake": {"coil_model": "cubic"}}, "step": [{"size": 50}]})


# --- What the new plant changes on examples/hybrid-actuator.toml ------------------------------------

def example_steps(act, gain_sign="motion"):
    """The example's steps (hold band 3, 500 Hz): 50 counts, from hold (0.5 s), 800 counts."""
    ctrl = DigitalController(hold_band=3, gain_sign=gain_sign)
    return {"50": simulate(act, ctrl, [50.0] * 150).to_dict(),
            "hold": simulate(act, ctrl, [50.0] * 250, start_holding=True).to_dict(),
            "800": simulate(act, ctrl, [800.0] * 150).to_dict()}


def test_example_steps_before_and_after(pasch):
    # docs/actuator.md, "What this does to the example": new plant against the earlier one.
    # "Before" is main's model before issue 13: the earlier plant and the earlier gain-sign rule.
    new, old = example_steps(pasch), example_steps(legacy(pasch), gain_sign="set_point")
    assert new["50"]["final_error_counts"] == pytest.approx(2.05, abs=0.01)
    assert old["50"]["final_error_counts"] == pytest.approx(-0.35, abs=0.01)
    assert new["50"]["settling_time_s"] == pytest.approx(0.1093, abs=1e-4)
    assert old["50"]["settling_time_s"] == pytest.approx(0.063, abs=1e-4)
    assert new["50"]["overshoot_percent"] == 0.0
    assert new["hold"]["settling_time_s"] == pytest.approx(0.4327, abs=1e-4)
    assert old["hold"]["settling_time_s"] == pytest.approx(0.4471, abs=1e-4)
    assert new["hold"]["overshoot_percent"] == 0.0
    # 10.41 % of 50 counts: the 5.2-count overshoot.
    assert old["hold"]["overshoot_percent"] * 0.5 == pytest.approx(5.2, abs=0.01)
    assert new["800"]["overshoot_percent"] == pytest.approx(0.55, abs=0.01) and new["800"]["reverses"]
    assert old["800"]["overshoot_percent"] == 0.0
    assert new["800"]["settling_time_s"] == pytest.approx(0.0929, abs=1e-4)
    assert old["800"]["settling_time_s"] == pytest.approx(0.1101, abs=1e-4)
    # The brake's heat: 0.30 J on 50 counts, 5.6 J on 800.
    assert new["50"]["brake_energy_j"] == pytest.approx(0.30, abs=0.01)
    assert new["800"]["brake_energy_j"] == pytest.approx(5.6, abs=0.05)


def test_linear_model_is_the_same_with_either_coil(pasch):
    # Fig 26's loop has a second-order velocity servo: linear() takes the pure lag of the coil's break
    # whatever the coil model, so the linear studies (Figs 39-40) do not change.
    assert pasch.linear().core_spec() == legacy(pasch).linear().core_spec()


def test_return_after_a_move_is_slower_with_the_eddy_coil(pasch):
    # 50 counts out, then back to 0: within 4 counts 0.40 s after the set point drops (0.27 s with the
    # pure lag).
    ref = np.concatenate([np.full(200, 50.0), np.full(300, 0.0)])
    times = []
    for act in (pasch, legacy(pasch)):
        run = simulate(act, DigitalController(hold_band=3), ref)
        after = run.position[200 * 20:]
        times.append(np.flatnonzero(np.abs(after) <= 4)[0] * (run.time[1] - run.time[0]))
    assert times == pytest.approx([0.4025, 0.266], abs=1e-3)


def test_border_and_disturbance_studies_on_the_new_plant(pasch):
    # docs/actuator.md, Figs 35, 38 and 44-46 with the eddy coil and the particle lag.
    from axislab.actuators import studies

    rows = {}
    for h in (0.0, 0.03):
        act = dataclasses.replace(pasch, brake=dataclasses.replace(pasch.brake, hysteresis=h))
        for border in ("no_reversal", "three_real"):
            f = studies.border_study(border, actuator=act).findings
            rows[border, h] = (f["least_sensitive"]["A"], f["least_sensitive"]["rms_difference_percent"],
                               f["equal_roots_rms_difference_percent"])
    assert rows["no_reversal", 0.0] == pytest.approx((2.85, 3.3, 6.4), abs=0.05)
    assert rows["three_real", 0.0] == pytest.approx((4.27, 3.2, 6.4), abs=0.05)
    assert rows["no_reversal", 0.03] == pytest.approx((2.25, 1.3, 3.0), abs=0.05)
    assert rows["three_real", 0.03] == pytest.approx((3.0, 3.0, 3.0), abs=0.05)
    d = studies.disturbance_study(actuator=pasch)
    final = {k: [r["final_error_counts"] for r in d[k].rows] for k in ("torque", "offset", "size")}
    assert final["torque"] == pytest.approx([2.05, 2.28, 1.42, 0.71, 1.39], abs=0.005)
    assert final["offset"] == pytest.approx([0.25, 1.48, 2.05, 2.30], abs=0.005)
    assert max(abs(x) for x in final["size"]) == pytest.approx(3.64, abs=0.005)
