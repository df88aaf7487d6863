"""The thesis's experiments run from the example scenarios (Seethaler 1993, chapter 4).

Reference values: Table 4.1 (simulated corner at 500 RPM), sections 4.2.2-4.2.4 (circles, mismatched
gains, disturbance). Where the thesis's numbers depend on constants it does not give, the tests check the
orderings the issue asks for and the numbers this model gives are recorded in docs/contour.md.
"""

import numpy as np
import pytest

from axislab.contour import scenario as sc
EXAMPLES = __import__("pathlib").Path(__file__).resolve().parent.parent / "examples"


def runs_of(name):
    s = sc.read(EXAMPLES / name)
    return s, {(p.name, st.name): s.machine.run(p, st) for p, st in s.runs()}


@pytest.fixture(scope="module")
def corner500():
    return runs_of("ubc-corner-500rpm.toml")[1]


def test_table_4_1_traverse_times(corner500):
    r = {k[1]: v for k, v in corner500.items()}
    # "the whole traverse time required, according to the simulation is 0.225 seconds": 14 master periods.
    assert r["simple servo"].traverse_time == pytest.approx(0.225, rel=0.01)
    # Velocity spline: 0.285 s (Table 4.1); static error criterion: 0.68 s.
    assert r["velocity spline"].traverse_time == pytest.approx(0.285, rel=0.02)
    assert r["static error criterion"].traverse_time == pytest.approx(0.68, rel=0.05)


def test_table_4_1_ordering(corner500):
    r = {k[1]: v for k, v in corner500.items()}
    simple, vs = r["simple servo"], r["velocity spline"]
    assert all(x.status == "ok" for x in r.values())
    for against in ("max_path_error", "max_path_error_master"):
        assert getattr(simple, against) >= 5 * getattr(vs, against)
    assert r["static error criterion"].traverse_time >= 2 * simple.traverse_time
    assert vs.traverse_time <= 1.4 * simple.traverse_time
    assert r["velocity feedforward"].max_path_error > vs.max_path_error
    # The static criterion is the most accurate and the slowest (Table 4.1: 7 BLU in 0.68 s).
    assert r["static error criterion"].max_path_error < 10


def test_state_line_holds_only_with_a_criterion(corner500):
    r = {k[1]: v for k, v in corner500.items()}
    assert r["simple servo"].hold_time == 0 and np.all(r["simple servo"].state_line == 1)
    assert r["velocity spline"].hold_time > 0


def test_corner_1000rpm_runs_and_is_reported():
    # The thesis says 16 ms lets the axes reverse smoothly at 1000 RPM (eqs 3.16-3.19); eq 3.18 needs 34
    # slave samples, more than the 32 of a master period, and the simulation shows hundreds of BLU of path
    # error with the velocity spline (docs/contour.md). Check that it runs and that the state line still
    # helps by a wide margin, and that averaging over 4 master samples (section 4.2.1.3) helps further.
    _, runs = runs_of("ubc-corner-1000rpm.toml")
    r = {k[1]: v for k, v in runs.items()}
    assert all(x.status == "ok" for x in r.values())
    assert r["simple servo"].max_path_error > 3 * r["velocity spline"].max_path_error
    assert r["velocity spline, 4-sample average"].max_path_error < r["velocity spline"].max_path_error
    assert r["velocity spline"].max_path_error > 100   # not the smooth reversal the thesis claims


def test_disturbance_section_4_2_4():
    # y clamped at 2200 of a 4000 BLU move at 65 RPM: thousands of BLU without the line, 15 BLU with it.
    _, runs = runs_of("ubc-disturbance.toml")
    r = {k[1]: v for k, v in runs.items()}
    simple, vs = r["simple servo"], r["velocity spline"]
    assert simple.max_path_error > 1000
    assert vs.max_path_error < 50
    # The clamp never lets go, so the hold outlasts its timeout and ends the run naming the axis.
    assert vs.status == "feed_hold_timeout" and vs.status_axis == "y"
    assert vs.traverse_time is None
    assert np.max(vs.position[:, 1]) == pytest.approx(2200.0)


def test_mismatched_gains_section_4_2_3():
    # Second axis at half gain: ~75 BLU of steady path error without compensation, ~5 with it.
    _, runs = runs_of("ubc-mismatched-gains.toml")
    r = {k[1]: v for k, v in runs.items()}
    plain = r["uncompensated"].max_path_error_between(0.15, 0.4)
    comp = r["compensated (eq 3.31)"].max_path_error_between(0.15, 0.4)
    # Lag difference 3 ms at 33333 BLU/s on a 45° line: 100/√2 BLU.
    assert plain == pytest.approx(100 / np.sqrt(2), rel=0.05)
    assert comp * 5 <= plain


def test_circles_section_4_2_2():
    _, runs = runs_of("ubc-circle-3hz.toml")
    small = runs[("circle r=5000", "simple servo")]
    assert small.status == "ok"
    # Low feedrate: "the maximum error is approximately 45 BLU" and the state line is not needed.
    assert small.max_path_error_master == pytest.approx(45, rel=0.15)
    assert runs[("circle r=5000", "velocity spline")].hold_time == 0
    big_simple, big_vs = runs[("circle r=8000", "simple servo")], runs[("circle r=8000", "velocity spline")]
    # High feedrate: the simple servo cannot follow; the state line slows the feed and keeps the path.
    assert big_simple.max_path_error > 5 * big_vs.max_path_error
    assert big_vs.hold_time > 0


def first_corner(run):
    """Path errors inside the window of Fig 4.6 (plot.m: axis([260,315,265,300]) degrees, i.e. x between
    2889 and 3500 BLU at 4000 BLU per revolution): the first corner only."""
    w = (run.position[:, 0] > 260 / 360 * 4000) & (run.position[:, 0] < 315 / 360 * 4000)
    return float(run.path_error[w].max()), float(run.path_error_master[w].max())


def test_table_4_1_simple_servo_error_is_the_first_corners(corner500):
    # Table 4.1's 260 BLU for the simple servo is the first corner, the one Fig 4.6 enlarges; the second
    # corner is worse (the reversing axis still lags from the first), which is where the run's maximum is.
    r = {k[1]: v for k, v in corner500.items()}
    slave, master = first_corner(r["simple servo"])
    assert slave == pytest.approx(260, rel=0.1)
    assert master == pytest.approx(260, rel=0.1)
    assert r["simple servo"].max_path_error > 1.5 * slave
