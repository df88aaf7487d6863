"""Feed planned ahead of time with TOPP-RA (Pham 2018) on the thesis's machine."""

import sys

import numpy as np
import pytest

from axislab.contour.paths import CirclePath, CornerPath, LinePath
from axislab.contour.planned_feed import axis_limits, path_deviation, planned_path
from axislab.contour.controllers import preset
from axislab.exceptions import InputError

pytest.importorskip("toppra")

CORNER = CornerPath(533, [4, 6, 4], [1066, 1066], name="corner 500 rpm")
CIRCLE = CirclePath([0, 0], 5000, 3.0, turns=3, ramp=0.25, name="circle r=5000")


def finite_differences(plan, dt):
    x = plan.path.samples
    return np.diff(x, axis=0) / dt, np.diff(x, 2, axis=0) / dt**2, np.diff(x, 3, axis=0) / dt**3


@pytest.mark.parametrize("path", [CORNER, CIRCLE, LinePath([0, 0], [30000, -10000], 50000.0)],
                         ids=["corner", "circle", "line"])
@pytest.mark.parametrize("scale", [1.0, 0.5])
def test_limits_hold_and_the_path_ends_where_it_should(machine, path, scale):
    plan = planned_path(path, machine, velocity_scale=scale, acceleration_scale=scale)
    assert plan.ok and plan.method == "toppra"
    vmax, amax = axis_limits(machine, velocity_scale=scale, acceleration_scale=scale)
    vel, acc, _ = finite_differences(plan, machine.master_period)
    assert np.all(np.max(np.abs(vel), axis=0) <= vmax * (1 + 1e-3))
    assert np.all(np.max(np.abs(acc), axis=0) <= amax * (1 + 1e-3))
    master = path.master_samples(machine.master_period)
    assert np.allclose(plan.path.samples[0], master[0]) and np.allclose(plan.path.samples[-1], master[-1])
    pieces = len(plan.stops) + 1           # each piece is rounded up to whole master periods
    assert plan.duration <= plan.sampled_duration < plan.duration + pieces * machine.master_period
    assert plan.sampled_duration == pytest.approx((len(plan.path.samples) - 1) * machine.master_period)


def test_corner_stops_on_its_corners(machine):
    plan = planned_path(CORNER, machine)
    assert plan.stops == (4, 10)
    corners = CORNER.master_samples(machine.master_period)[[4, 10]]
    for c in corners:                                   # each corner is a master sample of the plan
        assert np.min(np.linalg.norm(plan.path.samples - c, axis=1)) < 1e-6
    # Time-optimal bang-bang on each leg: 2 sqrt(d/α_max) per axis, d = 2132, 3198, 2132 BLU.
    amax = machine.axes[0].servo.max_acceleration
    assert plan.duration == pytest.approx(sum(2 * np.sqrt(d / amax) for d in (2132, 3198, 2132)), rel=1e-3)


def test_planned_corner_has_a_much_smaller_path_error(machine):
    plan = planned_path(CORNER, machine)
    planned = machine.run(plan.path, preset("simple_servo"))
    unplanned = machine.run(CORNER, preset("simple_servo"))
    assert planned.status == unplanned.status == "ok"
    dev_planned = np.max(path_deviation(planned, CORNER))      # measured 15.5 BLU
    dev_unplanned = np.max(path_deviation(unplanned, CORNER))  # measured 510.5 BLU
    assert dev_planned < dev_unplanned / 10
    assert planned.traverse_time == pytest.approx(0.256)       # against 0.224 s unplanned


def test_jerk_limit_on_straight_pieces(machine):
    jerk = 2e8
    plan = planned_path(CORNER, machine, jerk=jerk)
    assert plan.ok and plan.jerk_limited and plan.method == "toppra+ruckig"
    assert plan.duration > planned_path(CORNER, machine).duration
    _, acc, jrk = finite_differences(plan, machine.master_period)
    assert np.max(np.abs(jrk)) <= jerk * (1 + 1e-6)
    assert np.max(np.abs(acc)) <= machine.axes[0].servo.max_acceleration * (1 + 1e-6)
    curved = planned_path(CIRCLE, machine, jerk=jerk)
    assert curved.ok and not curved.jerk_limited               # curves keep TOPP-RA's profile


@pytest.mark.parametrize("key", ["velocity_scale", "acceleration_scale"])
def test_zero_limits_are_reported_infeasible(machine, key):
    plan = planned_path(CORNER, machine, **{key: 0.0})
    assert plan.status.startswith("infeasible") and plan.path is None and not plan.ok


def test_too_long_a_plan_is_reported(machine):
    plan = planned_path(CORNER, machine, acceleration_scale=1e-9, max_duration=10.0)
    assert plan.status.startswith("infeasible: planned duration")


def test_bad_arguments_raise(machine):
    with pytest.raises(InputError):
        planned_path(CORNER, machine, velocity_scale=-1.0)
    with pytest.raises(InputError):
        planned_path(LinePath([0, 0, 0], [1, 1, 1], 10.0), machine)
    with pytest.raises(InputError):
        planned_path(CORNER, machine, jerk=-1.0)


def test_missing_toppra_raises_input_error(machine, monkeypatch):
    monkeypatch.setitem(sys.modules, "toppra", None)
    with pytest.raises(InputError, match="pip install"):
        planned_path(CORNER, machine)
