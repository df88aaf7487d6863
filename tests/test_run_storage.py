"""What a machine run stores and how its measures are taken on long runs (issue 12, item 5): the core
records no copy of its own input, measures over a whole run are taken in blocks or on two threads, and
every number is the one the plain whole-array formula gives, bit for bit."""

import dataclasses

import numpy as np
import pytest

from axislab import _core
from axislab.contour import design_filter
from axislab.contour import machine as machine_module
from axislab.contour import run as run_module
from axislab.contour.controllers import preset
from axislab.contour.machine import Machine, MachineAxis
from axislab.contour.paths import CornerPath, LinePath
from axislab.exceptions import InputError

CORNER = CornerPath(533, [4, 6, 4], [1066, 1066])


def _same(a, b):
    """Equal bit for bit (and in shape), not merely close."""
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and np.array_equal(a.view(np.uint8), b.view(np.uint8))


def test_the_core_returns_no_copy_of_the_reference(machine):
    args = machine.core_arguments(CORNER, preset("simple_servo"))
    raw = _core.simulate(args.axes, args.reference, args.velocity, args.config)
    assert "reference" not in raw
    assert raw["position"].shape == (len(raw["time"]), 2)


def test_a_run_gives_the_reference_issued_at_each_row(machine):
    r = machine.run(CORNER, preset("simple_servo"))
    n = len(r.slave_reference)
    # The simple servo never holds the line: at row k it issues sample k + 1 (the first advance comes
    # before the first row is recorded), and the last sample once the reference is traversed.
    k = np.arange(len(r.time))
    assert np.array_equal(r.reference_index, np.minimum(k + 1, n - 1))
    assert _same(r.reference, r.slave_reference[np.minimum(k + 1, n - 1)])
    assert r.commanded_reference is r.slave_reference          # nothing changed the commands: no copy


def test_a_compensated_run_reports_the_commands_it_was_given(thesis_axis):
    # Two axes with different ramp lags: eq 3.31 changes the slower axis's commands, so the reference
    # issued (the commands) and the slave reference (the programmed path, for the path error) differ.
    slow = design_filter(thesis_axis, zeta=1.0, phase_lag=5e-3, slave_period=0.5e-3)
    fast = design_filter(thesis_axis, zeta=1.0, phase_lag=3e-3, slave_period=0.5e-3)
    m = Machine([MachineAxis(thesis_axis, fast), MachineAxis(dataclasses.replace(thesis_axis, name="y"), slow)],
                master_period=16e-3, slave_period=0.5e-3)
    line = LinePath([0, 0], [8000, 4000], 5000.0)
    law = dataclasses.replace(preset("simple_servo"), compensate_mismatch=True)
    r = m.run(line, law)
    commands = m.core_arguments(line, law).reference
    assert _same(r.commanded_reference, commands)
    assert _same(r.reference, commands[r.reference_index])
    assert not np.array_equal(r.reference, r.slave_reference[r.reference_index])


def test_the_reference_columns_are_the_axes_interpolated_one_by_one(machine):
    law = preset("velocity_spline")
    master = machine.master_samples(CORNER, law)
    pos, vel = machine.reference(master, law)
    each = [_core.interpolate(np.ascontiguousarray(master[:, i]), machine.steps_per_period, machine.master_period,
                              law.spline, a.servo.max_acceleration, law.velocity_average)
            for i, a in enumerate(machine.axes)]
    assert _same(pos, np.column_stack([p for p, _ in each]))
    assert _same(vel, np.column_stack([v for _, v in each]))
    assert pos.flags.c_contiguous and vel.flags.c_contiguous


def _whole_array_measures(r):
    """The measures as written before they were taken in blocks: every formula over the whole run."""
    ref = r.slave_reference
    d = np.diff(ref, axis=0)
    moving = np.flatnonzero(np.linalg.norm(d, axis=1) > 0)
    u = d[moving[-1]] / np.linalg.norm(d[moving[-1]])
    rel = r.position - ref[-1]
    to_end = np.linalg.norm(rel, axis=1)
    scale = 1e-9 * max(1.0, float(np.max(np.abs(ref))))
    after = r.time > r.traverse_time
    beyond = after & (rel @ u > 0) & (np.abs(r.path_error - to_end) <= scale + 1e-9 * to_end)
    limits = np.asarray(r.current_limits) * (1 - 1e-9)
    return {
        "beyond": beyond,
        "max_path_error": float(np.max(r.path_error[~beyond])),
        "max_path_error_master": float(np.max(r.path_error_master[~beyond])),
        "stop_error": float(np.max(r.path_error[beyond])),
        "peak_current": float(np.max(np.abs(r.current))),
        "saturated_time": float(np.count_nonzero(np.any(np.abs(r.current) >= limits, axis=1)) * r.slave_period),
    }


@pytest.mark.parametrize("block", [1, 7, 1 << 16])
def test_measures_in_blocks_are_the_whole_array_measures(machine, monkeypatch, block):
    # Blocks of 1 and 7 rows cut every block computation (the last moving segment, the saturation, the
    # path errors on threads) at many places; the corner run saturates and overshoots its end point.
    monkeypatch.setattr(run_module, "_BLOCK", block)
    r = machine.run(CORNER, preset("simple_servo"))
    run_module.measure_path_errors(r)
    alone = machine.run(CORNER, preset("simple_servo"))
    assert _same(r.path_error, run_module._distance(alone.position, alone.slave_reference))
    assert _same(r.path_error_master, run_module._distance(alone.position, alone.master))
    want = _whole_array_measures(r)
    assert want["beyond"].any() and want["saturated_time"] > 0   # the case exercises both
    assert np.array_equal(r._beyond_end, want["beyond"])
    for key in ("max_path_error", "max_path_error_master", "stop_error", "peak_current", "saturated_time"):
        assert getattr(r, key) == want[key], key


def test_path_errors_on_threads_are_the_properties(machine, monkeypatch):
    monkeypatch.setattr(run_module, "_BLOCK", 4)           # long enough to take the threaded branch
    r = machine.run(CORNER, preset("velocity_spline"))
    run_module.measure_path_errors(r)
    assert "path_error" in r.__dict__ and "path_error_master" in r.__dict__
    again = machine.run(CORNER, preset("velocity_spline"))
    assert _same(r.path_error, again.path_error) and _same(r.path_error_master, again.path_error_master)


def test_feed_warnings_found_beside_the_core_are_the_same(machine, monkeypatch):
    alone = machine.run(CORNER, preset("velocity_spline"))
    monkeypatch.setattr(machine_module, "_THREADED_SAMPLES", 0)
    beside = machine.run(CORNER, preset("velocity_spline"))
    assert beside.feed_warnings == alone.feed_warnings
    for key in ("time", "reference_index", "state_line", "position", "error", "filter_output", "voltage", "current"):
        assert _same(getattr(beside, key), getattr(alone, key)), key
    assert beside.to_dict() == alone.to_dict()


def test_the_cores_error_comes_first_when_both_fail(machine, monkeypatch):
    monkeypatch.setattr(machine_module, "_THREADED_SAMPLES", 0)
    args = machine.core_arguments(CORNER, preset("simple_servo"))
    bad = dataclasses.replace(args, reference=np.where(np.arange(len(args.reference))[:, None] == 3, np.nan,
                                                       args.reference))

    def fails():
        raise RuntimeError("the work beside the core")

    with pytest.raises(InputError) as e:
        machine_module._simulate_beside(bad, None, fails)
    assert e.value.key == "reference[3, 0]"
    with pytest.raises(RuntimeError, match="beside the core"):
        machine_module._simulate_beside(args, None, fails)
    raw, done = machine_module._simulate_beside(args, None, lambda: "done")
    assert done == "done" and raw["status"] == "ok"
