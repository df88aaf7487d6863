"""Properties of the master/slave loop (Seethaler 1993, chapter 3): a held reference never
moves, every slave keeps closing its loop, statuses instead of NaN or hangs."""

import dataclasses

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from axislab.contour import UbcFilter
from axislab.contour.machine import Machine, MachineAxis
from axislab.contour.paths import CornerPath, ExplicitPath, LinePath
from axislab.contour.controllers import preset


@settings(max_examples=40, deadline=None)
@given(st.sampled_from(["static_error", "absolute_error", "velocity_spline", "velocity_feedforward",
                        "constant_jerk"]),
       st.floats(0.0, 50.0), st.floats(0.5, 2.0), st.integers(200, 1200))
def test_a_held_reference_never_moves(machine, kind, delta, allowance, increment):
    r = machine.run(CornerPath(increment, [3, 5, 3], [0, 0]), preset(kind, delta_static=delta, allowance=allowance))
    idx = r.reference_index.astype(int)
    step = np.diff(idx)
    assert set(np.unique(step)) <= {0, 1}
    low = r.state_line[1:] == 0
    assert np.all(step[low] == 0)
    assert np.all(np.diff(r.reference, axis=0)[low] == 0)
    for a in (r.position, r.error, r.current, r.voltage, r.filter_output):
        assert np.all(np.isfinite(a))
    assert r.status in ("ok", "feed_hold_timeout", "time_limit")  # a tiny δ_static may crawl


def test_slaves_keep_closing_the_loop_while_held(machine):
    # During the disturbance hold the free axis settles onto its held reference.
    ax = machine.axes
    clamped = dataclasses.replace(ax[1], clamp=2200.0)
    m = dataclasses.replace(machine, axes=(ax[0], clamped), hold_timeout=0.3)
    r = m.run(LinePath([0, 0], [4000, 4000], 4333 * np.sqrt(2)), preset("velocity_spline"))
    assert r.status == "feed_hold_timeout" and r.status_axis == "y"
    assert abs(r.error[-1, 0]) <= 2.0        # x has caught up with its frozen reference
    assert r.status_time >= 0.3


def test_unstable_filter_reports_diverged_without_nan(machine, thesis_axis):
    # A filter pole outside the unit circle (B = -1.5): the filter state grows without bound.
    bad = UbcFilter.from_discrete(thesis_axis, 34.0, 0.9, -1.5, 0.5e-3)
    ax = tuple(dataclasses.replace(a, filter=bad) for a in machine.axes)
    m = dataclasses.replace(machine, axes=ax, divergence_limit=1e6)
    r = m.run(CornerPath(533, [4, 6, 4], [1066, 1066]), preset("simple_servo"))
    assert r.status == "diverged"
    assert r.status_axis in ("x", "y")
    for a in (r.position, r.error, r.current, r.filter_output):
        assert np.all(np.isfinite(a))


def test_single_axis_and_many_axes(thesis_axis, thesis_filter):
    for n in (1, 5):
        axes = [MachineAxis(dataclasses.replace(thesis_axis, name=f"a{i}"), thesis_filter) for i in range(n)]
        m = Machine(axes, master_period=16e-3, slave_period=0.5e-3)
        r = m.run(ExplicitPath(np.outer(np.arange(10) * 300.0, np.ones(n))), preset("velocity_spline"))
        assert r.status == "ok" and r.position.shape[1] == n
        # Every axis moves the same way on the diagonal: no path error beyond quantisation.
        assert r.max_path_error < 2.0


def test_rk4_agrees_with_rk2(machine):
    r2 = machine.run(CornerPath(533, [4, 6, 4], [1066, 1066]), preset("simple_servo"))
    r4 = dataclasses.replace(machine, integration="rk4").run(CornerPath(533, [4, 6, 4], [1066, 1066]),
                                                            preset("simple_servo"))
    # Each run ends where its axes settled, which may differ by a sample: compare the common part.
    n = min(len(r2.time), len(r4.time))
    assert np.max(np.abs(r2.position[:n] - r4.position[:n])) < 2.0
