"""The plant's options end to end: disturbance torque against time or position, amplifier bandwidth,
quantisation, and the Tustin filter (Seethaler 1993, Figs 3.3-3.4 and appendix 3)."""

import dataclasses
import math

import numpy as np
import pytest

from axislab.contour import design_filter
from axislab.contour.machine import Disturbance, Machine, MachineAxis
from axislab.contour.paths import CornerPath, ExplicitPath, LinePath
from axislab.contour.controllers import preset


def one_axis(servo, filt, **kw):
    return Machine([MachineAxis(servo, filt, **kw)], master_period=16e-3, slave_period=0.5e-3, settle_time=0.3)


def standstill_error(servo, filt, torque):
    """Closed form: holding still against Td needs I = Td/Kt, i.e. V = I/Ka, i.e. V/Kd counts, which the
    filter makes from a steady error e with its DC gain F(1) = Kp (1 - A)/(1 + B) (eq 3.3)."""
    counts = torque / (servo.torque_constant * servo.amplifier_gain * servo.dac_gain)
    return counts / (filt.Kp * (1 - filt.A) / (1 + filt.B))


@pytest.fixture
def ideal(thesis_axis):
    return dataclasses.replace(thesis_axis, encoder_resolution=0.0, dac_quantize=False)


def test_disturbance_against_time(ideal, thesis_filter):
    d = Disturbance("time", [0.0999, 0.1], [0.0, 1.0])     # 1 N·m from 0.1 s on
    r = one_axis(ideal, thesis_filter, disturbance=d).run(ExplicitPath([[0.0], [0.0]]), preset("simple_servo"))
    before = r.error[r.time < 0.0999, 0]
    assert np.max(np.abs(before)) == 0.0
    # The torque opposes positive motion, pushes the axis back: the error settles positive.
    assert r.error[-1, 0] == pytest.approx(standstill_error(ideal, thesis_filter, 1.0), rel=1e-6)
    assert r.current[-1, 0] == pytest.approx(1.0 / ideal.torque_constant, rel=1e-6)


def test_disturbance_against_position(ideal, thesis_filter):
    d = Disturbance("position", [499.0, 500.0], [0.0, -1.0])   # -1 N·m beyond 500 BLU
    m = one_axis(ideal, thesis_filter, disturbance=d)
    near = m.run(ExplicitPath([[0.0], [0.0]]), preset("simple_servo"))
    far = m.run(ExplicitPath([[1000.0], [1000.0]]), preset("simple_servo"))
    assert near.error[-1, 0] == 0.0
    assert far.error[-1, 0] == pytest.approx(standstill_error(ideal, thesis_filter, -1.0), rel=1e-6)


def test_amplifier_bandwidth_limits_the_current_slew(thesis_axis, thesis_filter):
    # With a first-order lag τ the current moves by at most 2 Imax (1 - e^(-ΔT/τ)) per slave period; the
    # ideal amplifier swings nearly the full 2 Imax in one period at a reversal.
    reversal = ExplicitPath([[0.0], [533], [1066], [1599], [1066], [533], [0]])   # 500 RPM up, then down
    r_ideal = one_axis(thesis_axis, thesis_filter).run(reversal, preset("simple_servo"))
    tau = 1e-3                                          # a 160 Hz amplifier, to make the lag visible
    r_lag = one_axis(dataclasses.replace(thesis_axis, amplifier_time_constant=tau), thesis_filter).run(
        reversal, preset("simple_servo"))
    bound = 2 * 10.0 * (1 - math.exp(-0.5e-3 / tau))
    assert np.max(np.abs(np.diff(r_lag.current[:, 0]))) <= bound + 1e-9
    assert np.max(np.abs(np.diff(r_ideal.current[:, 0]))) > 2 * bound
    # Table 4.3's 750 Hz amplifier moves the response less than the slow one, but not by nothing: in a
    # saturated reversal a 0.2 ms lag still shifts the position by tens of BLU.
    r_750 = one_axis(dataclasses.replace(thesis_axis, amplifier_time_constant=1 / (2 * math.pi * 750)),
                     thesis_filter).run(reversal, preset("simple_servo"))
    shift = lambda r: np.max(np.abs(_common(r.position, r_ideal.position)))  # noqa: E731
    assert r_750.status == "ok" and 0 < shift(r_750) < shift(r_lag)


def test_quantisation_changes_little(thesis_axis, thesis_filter, ideal):
    q = one_axis(thesis_axis, thesis_filter).run(LinePath([0], [20000], 30000), preset("simple_servo"))
    c = one_axis(ideal, thesis_filter).run(LinePath([0], [20000], 30000), preset("simple_servo"))
    assert 0 < np.max(np.abs(_common(q.position, c.position))) < 2.0
    # The ideal run's D/A input is not whole counts; the quantised run's voltages are.
    assert np.allclose(q.voltage / thesis_axis.dac_gain, np.round(q.voltage / thesis_axis.dac_gain))


def test_tustin_filter_tracks_like_forward_differences(machine, thesis_axis):
    f = design_filter(thesis_axis, zeta=1.0, phase_lag=3e-3, slave_period=0.5e-3, method="tustin")
    ax = tuple(dataclasses.replace(a, filter=f) for a in machine.axes)
    path = CornerPath(533, [4, 6, 4], [1066, 1066])
    rt = dataclasses.replace(machine, axes=ax).run(path, preset("velocity_spline"))
    rf = machine.run(path, preset("velocity_spline"))
    assert rt.status == "ok"
    assert rt.traverse_time == pytest.approx(rf.traverse_time, rel=0.1)


def test_eq_3_31_as_printed_doubles_the_mismatch(machine, thesis_axis, thesis_filter):
    # Second axis at half gain: φ = 6 ms against 3 ms. The compensation of eq 3.31 shifts the slower axis
    # by v (φ_actual - φ_fastest); the printed sign, v (φ_fastest - φ_actual), makes the offset worse.
    slow = dataclasses.replace(thesis_filter, Kp=thesis_filter.Kp / 2, K=thesis_filter.K / 2)
    m = dataclasses.replace(machine, axes=(machine.axes[0], dataclasses.replace(machine.axes[1], filter=slow)))
    line = LinePath([0, 0], [16000, 16000], 33333.3 * math.sqrt(2))
    x = line.master_samples(m.master_period)
    v = line.axis_velocity(m.master_period)
    dphi = m.axes[1].ramp_lag - m.axes[0].ramp_lag
    assert dphi == pytest.approx(3e-3, rel=1e-6)
    printed = x.copy()
    printed[1:-1, 1] -= v[1] * dphi

    def steady(samples):
        r = m.run(ExplicitPath(samples), preset("velocity_spline"))
        # distance from the programmed line y = x over the steady part
        w = (r.time > 0.15) & (r.time < 0.4)
        return float(np.max(np.abs(r.position[w, 0] - r.position[w, 1])) / math.sqrt(2))

    plain, wrong = steady(x), steady(printed)
    right = m.run(line, preset("velocity_spline", compensate_mismatch=True)).max_path_error_between(0.15, 0.4)
    assert wrong == pytest.approx(2 * plain, rel=0.05)
    assert right * 5 < plain


def _common(a, b):
    """``a - b`` over the samples both runs have: each run ends where its own axes settled."""
    n = min(len(a), len(b))
    return a[:n] - b[:n]
