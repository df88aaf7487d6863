"""Which measure of path error gives Table 4.1's five errors? (Seethaler 1993, section 4.1.5, Table 4.1)

Table 4.1 prints the path errors 260 / 7 / 5 / 45 / 5 BLU (simple servo, static error criterion, velocity
spline, velocity feedforward, constant jerk position spline) for the corner of ``sample.m`` at 500 RPM.
Appendix 3's program computes no path error: ``position.m`` stores only each axis's following error
``error(:,tim) = R1(:,tim) - theta(:,tim)``, ``errflag.m`` forms ``Rp(:,step) - theta(:,tim)`` for the
state line, and ``plot.m`` draws ``MR``, ``R1`` and ``theta`` in X-Y with the enlargement
``axis([260,315,265,300])`` (degrees) of Fig 4.6. So the published numbers were read from those plots
or computed by code that is not listed.

Each candidate measure below is computed here from a run's recorded series (position, issued reference
index, reference, master samples), with a point-to-polyline distance written in numpy, independent of the
core's. The runs stop at the traverse (``settle_time = 0``), as the thesis's program does. The numbers are
those docs/contour.md tabulates ("Which measure gives Table 4.1's errors"); the last test asserts that
none of them reproduces all five published errors, and by how much the best one misses.
"""

import dataclasses
import pathlib

import numpy as np
import pytest

from axislab.contour import scenario as sc
from axislab.contour.controllers import preset

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"

#: Table 4.1, path error [BLU], in the order of the table.
PUBLISHED = {
    "simple servo": 260.0,
    "static error criterion": 7.0,
    "velocity spline": 5.0,
    "velocity feedforward": 45.0,
    "constant jerk position spline": 5.0,
}

#: plot.m's enlargement of the first corner (Fig 4.6): x from 260° to 315° at 4000 BLU per revolution.
WINDOW_X = (260 / 360 * 4000, 315 / 360 * 4000)


def distance_to_polyline(points, path):
    """Distance of each point ``(N, d)`` from the polyline through ``path`` ``(S + 1, d)``: the least
    distance to any of its segments, each point projected and clamped onto every segment."""
    points = np.asarray(points, float)
    a, b = np.asarray(path[:-1], float), np.asarray(path[1:], float)
    ab = b - a
    length2 = np.einsum("sd,sd->s", ab, ab)
    rel = points[:, None, :] - a[None, :, :]
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(length2 > 0, np.einsum("nsd,sd->ns", rel, ab) / length2, 0.0)
    u = np.clip(u, 0.0, 1.0)
    nearest = a[None] + u[..., None] * ab[None]
    return np.min(np.linalg.norm(points[:, None, :] - nearest, axis=2), axis=1)


def against(run, which):
    """Distance of every recorded position from the slave reference path or the master polyline."""
    return distance_to_polyline(run.position, run.slave_reference if which == "slave" else run.master)


def steps_per_master(run):
    return int(round(run.master_period / run.slave_period))


def clock_rows(run):
    """Rows at the master's clock instants t = kΔt (k ≥ 1)."""
    m = steps_per_master(run)
    return np.arange(m, len(run.time), m)


def release_rows(run):
    """For each master sample i ≥ 1 the slaves reach, the first row whose issued reference is it
    (reference index 32 i): the master instants as the slaves see them, later than kΔt after a hold."""
    m = steps_per_master(run)
    ri = np.asarray(run.reference_index, np.int64)
    rows = [np.flatnonzero(ri == m * i)[:1] for i in range(1, len(run.master))]
    return np.concatenate([r for r in rows if len(r)])


def corner_vertices(master):
    """Indices of the master samples where the path turns (the corners' apexes)."""
    d = np.diff(np.asarray(master, float), axis=0)
    unit = d / np.linalg.norm(d, axis=1, keepdims=True)
    turn = np.linalg.norm(unit[1:] - unit[:-1], axis=1) > 1e-9
    return np.flatnonzero(turn) + 1


def apex_distance(run, corner=None):
    """Distance from a corner's apex (a master sample) to the actual path (the polyline through the
    recorded positions): how far the axes pass from the programmed corner. ``corner`` 0 is the first;
    None takes the largest over all corners."""
    apexes = corner_vertices(run.master)
    apexes = apexes if corner is None else apexes[corner:corner + 1]
    return float(np.max(distance_to_polyline(run.master[apexes], run.position)))


def error_at_apex_release(run, corner=None):
    """Distance from the slave reference path when the issued reference reaches a corner's apex."""
    m = steps_per_master(run)
    ri = np.asarray(run.reference_index, np.int64)
    apexes = corner_vertices(run.master)
    apexes = apexes if corner is None else apexes[corner:corner + 1]
    rows = np.concatenate([np.flatnonzero(ri == m * i)[:1] for i in apexes])
    return float(np.max(against(run, "slave")[rows]))


def same_index(run, shift=0):
    """Largest vector distance between the position at a row and the slave reference sample at the
    same index: the issued one (``R1`` against ``theta``, the pair ``position.m`` forms), less
    ``shift`` samples (the expected lag removed)."""
    ri = np.asarray(run.reference_index, np.int64) - shift
    ref = run.commanded_reference[np.clip(ri, 0, len(run.commanded_reference) - 1)]
    return float(np.max(np.linalg.norm(ref - run.position, axis=1)))


def same_time(run):
    """Largest distance between the position at time t and the slave reference sample the clock would
    have reached at t, had the state line never held it (index ``reference_index[0] + row``)."""
    n, last = len(run.time), len(run.commanded_reference) - 1
    idx = np.minimum(int(run.reference_index[0]) + np.arange(n), last)
    return float(np.max(np.linalg.norm(run.commanded_reference[idx] - run.position, axis=1)))


def in_window(run):
    return (run.position[:, 0] > WINDOW_X[0]) & (run.position[:, 0] < WINDOW_X[1])


def candidates(lag_samples):
    """Each candidate measure, by its docs/contour.md label, as a function of a run."""
    return {
        "whole run, slave path (axislab's max_path_error)": lambda r: against(r, "slave").max(),
        "whole run, master polyline": lambda r: against(r, "master").max(),
        "Fig 4.6 window, slave path": lambda r: against(r, "slave")[in_window(r)].max(),
        "Fig 4.6 window, master polyline": lambda r: against(r, "master")[in_window(r)].max(),
        "listing's error R1 - theta, largest axis": lambda r: np.abs(r.reference - r.position).max(),
        "same index: |R1 - theta| (vector)": lambda r: same_index(r),
        "same index, lag φss removed": lambda r: same_index(r, lag_samples),
        "same time, reference never held": same_time,
        "master clock instants kΔt, slave path": lambda r: against(r, "slave")[clock_rows(r)].max(),
        "master clock instants kΔt, master polyline": lambda r: against(r, "master")[clock_rows(r)].max(),
        "master samples as released, slave path": lambda r: against(r, "slave")[release_rows(r)].max(),
        "master samples as released, master polyline": lambda r: against(r, "master")[release_rows(r)].max(),
        "apex only: apex to actual path, first corner": lambda r: apex_distance(r, 0),
        "apex only: apex to actual path, both corners": apex_distance,
        "apex only: slave path error as the apex is released, first corner": lambda r: error_at_apex_release(r, 0),
        "apex only: slave path error as the apex is released, both corners": error_at_apex_release,
    }


#: What each candidate gives for the five strategies of Table 4.1 [BLU] (docs/contour.md).
EXPECTED = {
    "whole run, slave path (axislab's max_path_error)": (510.0, 5.2, 78.6, 148.8, 178.7),
    "whole run, master polyline": (510.5, 48.1, 98.0, 188.6, 232.3),
    "Fig 4.6 window, slave path": (243.6, 4.9, 78.6, 148.8, 178.7),
    "Fig 4.6 window, master polyline": (279.9, 47.2, 98.0, 188.6, 232.3),
    "listing's error R1 - theta, largest axis": (821.4, 63.8, 154.3, 235.7, 201.2),
    "same index: |R1 - theta| (vector)": (827.4, 84.1, 209.6, 236.1, 240.3),
    "same index, lag φss removed": (721.4, 123.8, 194.6, 337.2, 301.9),
    "same time, reference never held": (827.4, 5152.1, 2854.2, 2814.6, 2856.9),
    "master clock instants kΔt, slave path": (506.7, 4.1, 76.5, 110.1, 159.8),
    "master clock instants kΔt, master polyline": (506.7, 47.0, 96.5, 150.3, 215.6),
    "master samples as released, slave path": (508.1, 4.7, 8.8, 43.1, 8.5),
    "master samples as released, master polyline": (508.1, 20.4, 32.0, 49.3, 57.3),
    "apex only: apex to actual path, first corner": (4.0, 4.4, 9.0, 27.5, 27.8),
    "apex only: apex to actual path, both corners": (4.0, 6.1, 9.0, 28.7, 28.5),
    "apex only: slave path error as the apex is released, first corner": (1.3, 4.7, 8.8, 2.8, 8.0),
    "apex only: slave path error as the apex is released, both corners": (8.6, 4.7, 8.8, 2.8, 8.5),
}


#: docs/contour.md's "fits" and "worst factor" columns, from the numbers above.
FITS = {
    "whole run, slave path (axislab's max_path_error)": (0, 35.7),
    "whole run, master polyline": (0, 46.5),
    "Fig 4.6 window, slave path": (1, 35.7),
    "Fig 4.6 window, master polyline": (1, 46.5),
    "listing's error R1 - theta, largest axis": (0, 40.2),
    "same index: |R1 - theta| (vector)": (0, 48.1),
    "same index, lag φss removed": (0, 60.4),
    "same time, reference never held": (0, 736.0),
    "master clock instants kΔt, slave path": (0, 32.0),
    "master clock instants kΔt, master polyline": (0, 43.1),
    "master samples as released, slave path": (1, 1.95),
    "master samples as released, master polyline": (1, 11.5),
    "apex only: apex to actual path, first corner": (0, 64.9),
    "apex only: apex to actual path, both corners": (1, 64.9),
    "apex only: slave path error as the apex is released, first corner": (0, 204.0),
    "apex only: slave path error as the apex is released, both corners": (0, 30.3),
}


def reproduces(value, published):
    """Whether a candidate's error matches a published one: within 25 % or 1 BLU, whichever is wider
    (the table prints whole BLU, and the thesis's figures were likely read from plots)."""
    return abs(value - published) <= max(0.25 * published, 1.0)


def worst_factor(values):
    """The largest factor by which a candidate's five errors miss the published five (≥ 1)."""
    return max(max(v / p, p / v) if v > 0 else np.inf for v, p in zip(values, PUBLISHED.values()))


@pytest.fixture(scope="module")
def thesis_runs():
    s = sc.read(EXAMPLES / "ubc-corner-500rpm.toml")
    at_traverse = dataclasses.replace(s.machine, settle_time=0.0)   # the program stops at the traverse
    runs = {st.name: at_traverse.run(p, st) for p, st in s.runs() if st.name in PUBLISHED}
    assert list(runs) == list(PUBLISHED)
    lag = {round(a.ramp_lag / s.machine.slave_period) for a in s.machine.axes}
    assert lag == {6}                     # φss = 3 ms (eq 3.8, Table 4.4) = 6 slave periods of 0.5 ms
    return runs, candidates(6)


def test_the_independent_distance_is_the_runs_path_error(thesis_runs):
    runs, _ = thesis_runs
    for run in runs.values():
        assert np.allclose(against(run, "slave"), run.path_error, atol=1e-9)
        assert np.allclose(against(run, "master"), run.path_error_master, atol=1e-9)
    assert all(r.status == "ok" for r in runs.values())


def test_the_sampling_instants_are_what_they_claim(thesis_runs):
    runs, _ = thesis_runs
    for run in runs.values():
        rel = release_rows(run)
        # At a release row the issued reference is the master sample itself (eq 3.9 passes through it).
        assert np.allclose(run.reference[rel], run.master[1:len(rel) + 1])
        assert np.allclose(run.time[clock_rows(run)] / run.master_period,
                           np.round(run.time[clock_rows(run)] / run.master_period))
        # sample.m's corner: the path turns at MR(:,5) = (3198, 3198) and MR(:,11) = (6396, 0).
        assert corner_vertices(run.master).tolist() == [4, 10]
        assert run.master[4].tolist() == [3198.0, 3198.0] and run.master[10].tolist() == [6396.0, 0.0]
    held = runs["velocity spline"]
    # After a hold the slaves reach a master sample later than the master's clock says.
    assert held.time[release_rows(held)[-1]] > (len(release_rows(held))) * held.master_period


def test_each_candidates_five_numbers(thesis_runs):
    runs, measures = thesis_runs
    for label, measure in measures.items():
        got = tuple(float(measure(run)) for run in runs.values())
        assert got == pytest.approx(EXPECTED[label], abs=0.051), label


def test_no_candidate_reproduces_all_five(thesis_runs):
    runs, measures = thesis_runs
    table = {label: [float(m(run)) for run in runs.values()] for label, m in measures.items()}
    matched = {label: sum(reproduces(v, p) for v, p in zip(vals, PUBLISHED.values()))
               for label, vals in table.items()}
    assert max(matched.values()) == 1          # no measure gets more than one of the five
    for label, (fits, factor) in FITS.items():
        assert matched[label] == fits, label
        assert worst_factor(table[label]) == pytest.approx(factor, rel=0.005), label
    # The best by the worst miss: the error when each master sample is released, against the slave
    # path. It gets the feedforward's 45 (43.1) and the size of the static criterion's 7 (4.7), but
    # the velocity spline and the constant-jerk spline come out 8.8 and 8.5 against 5 and the simple
    # servo 508 against 260: it misses by a factor 1.95.
    factors = {label: worst_factor(vals) for label, vals in table.items()}
    best = min(factors, key=factors.get)
    assert best == "master samples as released, slave path"
    assert factors[best] == pytest.approx(508.1 / 260, abs=0.01)
    assert matched[best] == 1
    # The simple servo's 260 fits only the Fig 4.6 window (243.6 and 279.9); there the velocity spline's
    # and the constant-jerk spline's errors are 16 and 36 times the published 5, feedforward's 3.3 times 45.
    window = table["Fig 4.6 window, slave path"]
    assert reproduces(window[0], 260) and min(v / p for v, p in zip(window[2:], (5, 45, 5))) > 3


def test_no_constants_rescue_the_two_measures_that_come_nearest(thesis_runs):
    # δ_static and the allowance are not in the thesis (docs/contour.md infers them from the times), so
    # sweep them for the three state-line strategies that use δ = 10 BLU and allowance 1.25. The simple
    # servo has neither: its 243.6 (Fig 4.6 window) and 508.1 (at the releases) hold whatever they are.
    runs, _ = thesis_runs
    s = sc.read(EXAMPLES / "ubc-corner-500rpm.toml")
    machine, path = dataclasses.replace(s.machine, settle_time=0.0), s.paths[0]
    window, release, at = {}, {}, {}
    for key in ("velocity_spline", "constant_jerk", "velocity_feedforward"):
        w, rel = [], []
        for allowance in (0.8, 0.95, 1.0, 1.05, 1.25, 1.5):
            for delta in (0.0, 5.0, 10.0, 15.0, 20.0):
                run = machine.run(path, preset(key, allowance=allowance, delta_static=delta))
                assert run.status == "ok"
                w.append(against(run, "slave")[in_window(run)].max())
                rel.append(against(run, "slave")[release_rows(run)].max())
                at[key, allowance, delta] = run
        window[key], release[key] = (min(w), max(w)), (min(rel), max(rel))
    # In the Fig 4.6 window (the only measure that gives the simple servo's 260) the velocity spline
    # never comes below 29.3 BLU, the constant-jerk spline below 49.6, feedforward below 79.6.
    assert [window[k][0] for k in ("velocity_spline", "constant_jerk", "velocity_feedforward")] == \
        pytest.approx([29.3, 49.6, 79.6], abs=0.051)
    # At the master-sample releases the velocity spline can reach 5.7 BLU (allowance 0.95, δ 20 BLU,
    # 0.2885 s) and feedforward spans 28.6-51.9 around the published 45; the constant-jerk spline
    # comes no lower than 6.5 against 5.
    assert release["velocity_spline"][0] == pytest.approx(5.65, abs=0.01)
    assert at["velocity_spline", 0.95, 20.0].traverse_time == pytest.approx(0.2885, abs=1e-9)
    assert release["velocity_feedforward"] == pytest.approx((28.6, 51.9), abs=0.051)
    assert release["constant_jerk"][0] == pytest.approx(6.49, abs=0.01)
    assert not reproduces(release["constant_jerk"][0], 5.0)
    assert not reproduces(float(against(runs["simple servo"], "slave")[release_rows(runs["simple servo"])].max()), 260)
