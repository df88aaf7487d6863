"""What a contour run's status and figures mean: path error over the path, the final stop apart, runs
followed until the axes settle, a path tolerance, and exit codes that let a script fail on them."""

import dataclasses
import json
import pathlib

import numpy as np
import pytest

from axislab.cli import main
from axislab.contour import scenario as sc
from axislab.contour.controllers import preset
from axislab.contour.paths import CornerPath

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"
CORNER = CornerPath(533, [4, 6, 4], [1066, 1066])


@pytest.fixture(scope="module")
def thesis():
    return sc.read(EXAMPLES / "ubc-corner-500rpm.toml")


def test_the_path_error_does_not_depend_on_when_the_run_ends(thesis):
    # Seethaler (1993) Table 4.1 measures up to the traverse (the thesis's program stops there); a run
    # followed until the axes settle must report the same error over the path, and the overshoot past
    # the end point apart.
    cut = dataclasses.replace(thesis.machine, settle_time=0.0)
    for name in ("simple_servo", "velocity_spline"):
        followed = thesis.machine.run(CORNER, preset(name))
        at_traverse = cut.run(CORNER, preset(name))
        assert followed.max_path_error == at_traverse.max_path_error
        assert at_traverse.stop_error == 0.0 and at_traverse.settle_time is None
        assert at_traverse.status == "ok"          # settle_time = 0: the run is not judged on settling
        assert followed.stop_error > followed.max_path_error / 10
        assert followed.time[-1] > at_traverse.time[-1]


def test_runs_end_where_the_axes_settled(thesis):
    run = thesis.machine.run(CORNER, preset("velocity_spline"))
    assert run.status == "ok" and 0 < run.settle_time < thesis.machine.settle_time
    after = run.time >= run.traverse_time + run.settle_time
    assert np.all(np.abs(run.error[after]) <= thesis.machine.settle_band)
    before = (run.time > run.traverse_time) & ~after
    assert np.any(np.abs(run.error[before]) > thesis.machine.settle_band)


def test_velocity_feedforward_comes_to_rest_on_the_end_point(thesis):
    # Once the last reference sample is issued the reference stands still: the feedforward term must
    # vanish, or the axes stop φss·v past the end point (50 BLU here) and never settle.
    run = thesis.machine.run(CORNER, preset("velocity_feedforward"))
    assert run.status == "ok"
    assert np.max(np.abs(run.error[-1])) <= thesis.machine.settle_band


def test_a_run_that_cannot_settle_in_time_says_so(thesis):
    short = dataclasses.replace(thesis.machine, settle_time=0.005)
    run = short.run(CORNER, preset("simple_servo"))
    assert run.status == "not_settled" and run.settle_time is None
    assert run.status_time == pytest.approx(run.time[-1])


def test_a_path_tolerance_makes_a_spiralling_servo_out_of_tolerance():
    # Section 4.2.2: the simple servo cannot follow a circle above the critical radius (~5900 BLU).
    s = sc.read(EXAMPLES / "ubc-circle-3hz.toml")
    circle = next(p for p in s.paths if p.name == "circle r=8000")
    simple, spline = (next(c for c in s.controllers if c.name == n) for n in ("simple servo", "velocity spline"))
    bad = s.machine.run(circle, simple, tolerance=500.0)
    good = s.machine.run(circle, spline, tolerance=500.0)
    assert bad.status == "out_of_tolerance" and bad.max_path_error > 500
    assert bad.status_time == pytest.approx(bad.time[int(np.argmax(bad.path_error))])
    assert good.status == "ok" and good.worst_error < 500
    assert bad.to_dict()["tolerance_blu"] == 500.0


def test_exit_codes_follow_the_statuses(tmp_path, capsys):
    # ubc-circle-3hz holds every run to 500 BLU: the simple servo on r = 8000 fails it -> exit 3.
    assert main(["contour", str(EXAMPLES / "ubc-circle-3hz.toml"), "--json"]) == 3
    runs = json.loads(capsys.readouterr().out)["results"]
    assert [r["status"] for r in runs].count("out_of_tolerance") == 1
    assert main(["contour", str(EXAMPLES / "ubc-circle-3hz.toml"), "--controller", "velocity spline"]) == 0
    capsys.readouterr()
    text = (EXAMPLES / "ubc-corner-500rpm.toml").read_text()
    f = tmp_path / "tight.toml"
    f.write_text('path_tolerance = "10 BLU"\n' + text)
    assert main(["contour", str(f)]) == 3
    assert "out_of_tolerance" in capsys.readouterr().out
    f.write_text('path_tolerance = "-1 BLU"\n' + text)
    assert main(["contour", str(f)]) == 2
    assert "path_tolerance" in capsys.readouterr().err


def test_a_path_may_set_its_own_tolerance(tmp_path):
    text = (EXAMPLES / "ubc-corner-500rpm.toml").read_text()
    f = tmp_path / "own.toml"
    f.write_text(text.replace('kind = "corner"', 'kind = "corner"\ntolerance = "1000 BLU"', 1))
    s = sc.read(f)
    assert s.tolerance(s.paths[0]) == 1000.0
