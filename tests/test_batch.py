"""The batch entry (axislab_core::batch, axislab.contour.batch.run_batch): every point's figures are those
``Machine.run`` reports for the same configuration, bit for bit, over the state-line settings of
Seethaler (1993) (δ_static and the allowance of eqs 3.12-3.15, velocity averaging of eq 3.11, the filter
of eqs 3.20-3.27, the periods of section 3.3) and every controller of Table 4.1; a failing point is a row
with its status, never an error of the batch."""

import dataclasses
import math
import pathlib
import zlib

import numpy as np
import pytest

from axislab import _core
from axislab.contour.batch import PARAMETERS, STATUS_NAMES, point_setup, run_batch
from axislab.contour.scenario import read
from axislab.exceptions import InputError

ROOT = pathlib.Path(__file__).resolve().parents[1]

#: ``Run.to_dict`` keys beside the batch's.
KEYS = {"status": "status", "status_axis": "status_axis", "status_time_s": "status_time",
        "traverse_time_s": "traverse_time", "programmed_time_s": "programmed_time", "hold_time_s": "hold_time",
        "settle_time_s": "settle_time", "max_path_error_blu": "max_path_error",
        "rms_path_error_blu": "rms_path_error", "stop_error_blu": "stop_error", "eta_per_s": "eta",
        "peak_current_a": "peak_current", "saturated_time_s": "saturated_time", "steps": "steps",
        "max_path_error_master_blu": "max_path_error_master", "rms_path_error_master_blu": "rms_path_error_master"}


@pytest.fixture(scope="module")
def corner():
    sc = read(ROOT / "examples" / "ubc-corner-500rpm.toml")
    return sc.machine, sc.paths[0], {c.name: c for c in sc.controllers}


def same(single, batched):
    """Equal bit for bit, or both absent (None in Run.to_dict, NaN or None in the batch)."""
    if single is None:
        return batched is None or (isinstance(batched, float) and math.isnan(batched))
    if isinstance(single, float):
        return np.float64(single).tobytes() == np.float64(batched).tobytes()
    return single == batched


def compare(machine, path, controller, points, result, tolerance=None, master=True):
    """Run every point by Machine.run on point_setup's configuration and compare each figure (the master
    polyline's error only where the batch measured it)."""
    n = len(next(iter(points.values())))
    statuses = []
    for i in range(n):
        point = {k: v[i] for k, v in points.items()}
        try:
            m, p, c = point_setup(machine, path, controller, point)
            d = m.run(p, c, tolerance=tolerance).to_dict()
        except InputError as e:
            assert result["status"][i] == "invalid", (i, point, e)
            assert e.key.split()[-1] in result["invalid"][i], (result["invalid"][i], str(e))
            continue
        for key, name in KEYS.items():
            if not master and name.endswith("_master"):
                assert math.isnan(result[name][i])
                continue
            assert same(d[key], result[name][i]), (i, point, key, d[key], result[name][i])
        statuses.append(d["status"])
    return statuses


@pytest.mark.parametrize("key", ["simple_servo", "static_error", "absolute_error", "velocity_spline",
                                 "velocity_feedforward", "constant_jerk"])
def test_random_points_equal_machine_run_bit_for_bit(corner, key):
    """25 random points per controller of Table 4.1, with a short hold timeout and settle time on half the
    machine's runs and a 20 BLU tolerance on half the controllers, so that every status occurs."""
    machine, path, _ = corner
    from axislab.contour.controllers import preset

    controller = preset(key)
    rng = np.random.default_rng(zlib.crc32(key.encode()))
    seen = set()
    for k, mach in enumerate((machine, dataclasses.replace(machine, hold_timeout=0.02, settle_time=0.05))):
        n = 25
        points = {"delta_static": rng.uniform(0, 60, n), "allowance": rng.uniform(0.3, 1.5, n),
                  "zeta": rng.choice([0.5, 1.0, 1.5], n), "y.phase_lag": rng.choice([2e-3, 3e-3, 6e-3], n),
                  "path.increment": rng.choice([300.0, 533.0, 800.0], n), "velocity_average": rng.choice([2, 4], n),
                  "slave_period": rng.choice([0.5e-3, 1e-3], n), "feedforward": rng.choice([0, 1], n),
                  "master_period": rng.choice([8e-3, 16e-3], n)}
        tolerance = 20.0 if k == 1 else None
        result = run_batch(mach, path, controller, points, tolerance=tolerance, threads=2, master_error=k == 0)
        seen |= set(compare(mach, path, controller, points, result, tolerance, master=k == 0))
    # Each controller's sample ends in more than one way (ok and diverged at the least).
    assert len(seen) >= 2, seen


def test_statuses_cover_every_way_a_run_ends(corner):
    """Over a δ × allowance × filter sample of the static and velocity-spline criteria (eqs 4.1 and 3.15),
    the batch records ok, feed_hold_timeout, diverged, out_of_tolerance and not_settled points beside each
    other, each as Machine.run gives it."""
    machine, path, _ = corner
    from axislab.contour.controllers import preset

    rng = np.random.default_rng(7)
    found = set()
    for key, tol, mach in (("static_error", 20.0, dataclasses.replace(machine, hold_timeout=0.02)),
                           ("velocity_feedforward", None, dataclasses.replace(machine, settle_time=0.05))):
        n = 30
        points = {"delta_static": rng.uniform(0, 60, n), "zeta": rng.choice([0.3, 1.0, 1.5], n),
                  "phase_lag": rng.choice([1e-3, 3e-3, 8e-3], n)}
        result = run_batch(mach, path, preset(key), points, tolerance=tol, master_error=True)
        compare(mach, path, preset(key), points, result, tol)
        found |= set(result["status"])
    assert {"ok", "feed_hold_timeout", "diverged", "out_of_tolerance", "not_settled"} <= found, found


def test_axis_peak_current_is_each_axis_largest_current(corner):
    machine, path, controllers = corner
    c = controllers["velocity spline"]
    points = {"delta_static": np.array([0.0, 10.0, 40.0])}
    result = run_batch(machine, path, c, points)
    for i, d in enumerate(points["delta_static"]):
        m, p, cc = point_setup(machine, path, c, {"delta_static": d})
        run = m.run(p, cc)
        assert np.array_equal(result["axis_peak_current"][i], np.max(np.abs(run.current), axis=0))
        assert result["peak_current"][i] == np.max(result["axis_peak_current"][i])


def test_points_share_references(corner):
    """δ and the allowance are the core's: one reference for all; velocity averaging 2 and 4 (eq 3.11)
    build two."""
    machine, path, controllers = corner
    c = controllers["velocity spline"]
    grid = np.meshgrid(np.linspace(0, 40, 5), np.linspace(0.5, 1.5, 4))
    r = run_batch(machine, path, c, {"delta_static": grid[0].ravel(), "allowance": grid[1].ravel()})
    assert set(r["reference"]) == {0}
    r = run_batch(machine, path, c, {"velocity_average": [2, 4, 2, 4], "delta_static": [0, 0, 10, 10]})
    assert list(r["reference"]) == [0, 1, 0, 1]
    assert r["traverse_time"][0] != r["traverse_time"][1]


def test_threads_give_the_same_figures(corner):
    machine, path, controllers = corner
    c = controllers["velocity spline"]
    rng = np.random.default_rng(3)
    points = {"delta_static": rng.uniform(0, 80, 64), "allowance": rng.uniform(0.3, 1.5, 64)}
    one, two = run_batch(machine, path, c, points, threads=1), run_batch(machine, path, c, points, threads=2)
    for k in ("traverse_time", "max_path_error", "rms_path_error", "hold_time", "saturated_time", "status_code"):
        assert one[k].tobytes() == two[k].tobytes(), k


def test_invalid_points_are_rows_not_errors(corner):
    """A negative δ, an odd velocity average (eq 3.11 averages an even number of periods) and a filter
    with a negative ramp lag (eq 3.8, which the velocity-spline criterion needs positive) are each their
    point's status; the other points are those of a batch without them."""
    machine, path, controllers = corner
    c = controllers["velocity spline"]
    points = {"delta_static": [10.0, -1.0, 10.0, 10.0, 20.0], "velocity_average": [2, 2, 3, 2, 2],
              "Kp": [30.0, 30.0, 30.0, -30.0, 30.0]}
    r = run_batch(machine, path, c, points)
    assert list(r["status"][[1, 2, 3]]) == ["invalid"] * 3
    assert sorted(r["invalid"]) == [1, 2, 3]
    assert "delta_static" in r["invalid"][1] and "velocity_average" in r["invalid"][2]
    assert "filter" in r["invalid"][3]
    assert all(math.isnan(r[k][1]) for k in ("traverse_time", "max_path_error", "peak_current"))
    good = run_batch(machine, path, c, {"delta_static": [10.0, 20.0], "Kp": [30.0, 30.0]})
    for k in ("traverse_time", "max_path_error", "rms_path_error"):
        assert r[k][[0, 4]].tobytes() == good[k].tobytes()
    assert r["status_names"] == STATUS_NAMES


@pytest.mark.parametrize("points, key", [
    ({"speed": [1.0]}, "points['speed']"),
    ({"z.zeta": [1.0]}, "points['z.zeta']"),
    ({"path.radius": [1.0]}, "points['path.radius']"),
    ({"delta_static": [1.0, 2.0], "allowance": [1.0]}, "points['allowance']"),
    ({"delta_static": [1.0, float("nan")]}, "points['delta_static'][1]"),
    ({"delta_static": [[1.0]]}, "points['delta_static']"),
    ({"delta_static": []}, "points['delta_static']"),
    ({}, "points"),
])
def test_bad_input_is_named(corner, points, key):
    machine, path, controllers = corner
    with pytest.raises(InputError) as e:
        run_batch(machine, path, controllers["velocity spline"], points)
    assert e.value.key == key, str(e.value)


def test_threads_and_tolerance_are_checked(corner):
    machine, path, controllers = corner
    for bad in (0, -1, 1.5, True):
        with pytest.raises(InputError, match="threads"):
            run_batch(machine, path, controllers["velocity spline"], {"delta_static": [1.0]}, threads=bad)
    for bad in (0.0, -5.0, float("nan")):
        with pytest.raises(InputError, match="tolerance"):
            run_batch(machine, path, controllers["velocity spline"], {"delta_static": [1.0]}, tolerance=bad)


def test_every_documented_name_is_accepted(corner):
    machine, path, controllers = corner
    c = controllers["velocity spline"]
    for name in PARAMETERS:
        value = {"delta_static": 10.0, "allowance": 1.0, "velocity_average": 4, "master_period": 16e-3,
                 "slave_period": 0.5e-3, "zeta": 1.0, "phase_lag": 3e-3, "Kp": 30.0, "A": 0.9, "B": -0.3,
                 "feedforward": 1}[name]
        r = run_batch(machine, path, c, {name: [value]})
        assert r["status"][0] in STATUS_NAMES and not r["invalid"], (name, r["invalid"])


def test_core_batch_refuses_shapes_and_records_bad_indices(corner):
    """_core.simulate_batch: an array of the wrong shape is refused by name; a reference index out of
    range or an unknown criterion code is that point's refusal."""
    machine, path, controllers = corner
    c = controllers["velocity spline"]
    args = machine.core_arguments(path, c)
    refs = [(args.reference, args.velocity, args.reference, args.config["slave_period"], args.config["max_time"],
             None)]
    two = np.array([[a["kp"], a["kp"]] for a in args.axes[:1]] * 3)
    lag = np.full((3, 2), 3e-3)
    call = lambda kp, ref, crit: _core.simulate_batch(args.axes, args.config, refs, ref, crit, kp, two * 0 + 0.9,
                                                       two * 0 - 0.33, lag, lag * 0 + 10, lag * 0, 2.0)
    with pytest.raises(_core.CoreInputError) as e:
        call(two[:2], np.zeros(3, np.uint32), np.full(3, 3, np.uint8))
    assert e.value.key == "kp"
    r = call(two, np.array([0, 1, 0], np.uint32), np.array([3, 3, 9], np.uint8))
    assert list(r["status"]) == [0, 6, 6]
    assert [p for p, _ in r["invalid"]] == [1, 2]
    assert "reference" in r["invalid"][0][1] and "criterion" in r["invalid"][1][1]
