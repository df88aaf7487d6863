"""``axislab tune`` (docs/sweep.md, "Tuning"): the fastest state-line settings (Seethaler 1993, eqs 3.8,
3.11, 3.15: δ_static, the allowance on the ramp lag, the velocity averaging) whose path error stays within
a tolerance on the 500 RPM corner of Table 4.1, checked against an independent dense grid run in this
test through the batch entry, and each optimum run again through ``Machine.run``."""

import pathlib

import numpy as np
import pytest

from axislab import examples
from axislab.cli import main
from axislab.contour.batch import point_setup, run_batch
from axislab.contour.tune import read, tune_report

CORNER = examples.path("tune-corner.toml")
GCODE = examples.path("tune-gcode.toml")
#: How much faster than the optimum a point of the dense grid may be: the grid's spacing (2.5 BLU,
#: 0.025) is coarser than the optimiser's, so a grid point should never be faster; 1 % of slack.
MARGIN = 0.01


@pytest.fixture(scope="module")
def corner():
    return tune_report(CORNER, threads=1)


def _grid(sw, controller_name, deltas, allowances, averages=(2.0, 4.0)):
    path, c = next((p, c) for p, c in sw.scenario.runs() if c.name == controller_name)
    d, a, v = np.meshgrid(deltas, allowances, averages, indexing="ij")
    r = run_batch(sw.scenario.machine, path, c, {"delta_static": d.ravel(), "allowance": a.ravel(),
                                                 "velocity_average": v.ravel()})
    return r, (r["status"] == "ok")


def _rerun(sw, res, i):
    """The run ``i`` of a result again, through Machine.run with its time series."""
    p = res.point(i)
    point = {"delta_static": p["controller.delta_static_blu"], "allowance": p["controller.allowance"]}
    if "controller.velocity_average" in p:
        point["velocity_average"] = p["controller.velocity_average"]
    path, c = next((q, c) for q, c in sw.scenario.runs() if c.name == res.controller)
    m, q, c = point_setup(sw.scenario.machine, path, c, point)
    return m.run(q, c).to_dict()


def test_corner_optimum_meets_20_blu_and_no_dense_grid_point_is_faster(corner):
    sw = read(CORNER)
    res = corner.results[0]
    assert res.controller == "velocity spline" and res.status == "ok"
    opt = res.point(res.best)
    assert opt["max_path_error_blu"] <= 20.0
    again = _rerun(sw, res, res.best)                     # Machine.run, not the batch
    assert again["status"] == "ok" and again["max_path_error_blu"] <= 20.0
    assert again["traverse_time_s"] == pytest.approx(opt["traverse_time_s"], abs=1e-12)
    # The independent dense grid: 33 x 51 x 2 = 3366 settings.
    r, ok = _grid(sw, "velocity spline", np.linspace(0, 80, 33), np.linspace(0.25, 1.5, 51))
    for tol, best in ((20.0, res.best), (10.0, res.half_best)):
        meet = ok & (r["max_path_error"] <= tol)
        assert meet.any()
        t = res.point(best)["traverse_time_s"]
        assert np.min(r["traverse_time"][meet]) >= t * (1 - MARGIN), tol
    # The optimum is far better than Table 4.1's velocity spline setting would allow: δ 10, allowance
    # 1.25 gives 78.57 BLU (docs/sweep.md), so it is not within 20 BLU.
    assert opt["traverse_time_s"] < 0.45


def test_corner_numbers_of_docs(corner):
    # docs/sweep.md, "The 500 RPM corner within 20 BLU"; the 3366-point grid is the test above's.
    res = corner.results[0]
    opt, half, coarse = res.point(res.best), res.point(res.half_best), res.point(res.coarse_best)
    assert opt["traverse_time_s"] == pytest.approx(0.3965) and opt["max_path_error_blu"] == pytest.approx(19.90, abs=0.005)
    assert (round(opt["controller.delta_static_blu"], 2), round(opt["controller.allowance"], 3),
            opt["controller.velocity_average"]) == (1.98, 1.127, 4.0)
    assert half["traverse_time_s"] == pytest.approx(0.4435) and half["max_path_error_blu"] == pytest.approx(9.70, abs=0.005)
    assert coarse["traverse_time_s"] == pytest.approx(0.476) and coarse["max_path_error_blu"] == pytest.approx(14.23, abs=0.005)
    assert (len(res.runs), len(res.half_runs)) == (1024, 1024)
    assert 100 * (res.time_growth_ratio() - 1) == pytest.approx(11.9, abs=0.05)
    r, ok = _grid(read(CORNER), "velocity spline", np.linspace(0, 80, 33), np.linspace(0.25, 1.5, 51))
    for tol, t in ((20.0, 0.403), (10.0, 0.4565)):
        meet = ok & (r["max_path_error"] <= tol)
        assert np.min(r["traverse_time"][meet]) == pytest.approx(t)
    # Table 4.1's velocity spline (δ 10, allowance 1.25, 2 periods): 78.57 BLU, beyond 20.
    path, c = next((p, c) for p, c in read(CORNER).scenario.runs() if c.name == "velocity spline")
    m, q, c = point_setup(read(CORNER).scenario.machine, path, c, {"delta_static": 10.0, "allowance": 1.25,
                                                                    "velocity_average": 2})
    assert m.run(q, c).to_dict()["max_path_error_blu"] == pytest.approx(78.57, abs=0.005)


def test_half_tolerance_is_no_faster_and_meets_10_blu(corner):
    for res in corner.results:
        if res.best is None:
            continue
        half = res.point(res.half_best)
        assert half["max_path_error_blu"] <= 10.0
        assert half["traverse_time_s"] >= res.point(res.best)["traverse_time_s"]
        assert res.time_growth_ratio() >= 1.0


def test_feedforward_cannot_meet_20_blu_over_the_range(corner):
    # Section 4.1.3's velocity feedforward: the dense grid's smallest error is above 20 BLU too.
    res = corner.results[1]
    assert res.controller == "velocity feedforward" and res.status == "no_feasible_point"
    r, ok = _grid(read(CORNER), "velocity feedforward", np.linspace(0, 80, 17), np.linspace(0.25, 1.5, 26))
    assert np.min(r["max_path_error"][ok]) > 20.0
    assert np.min(r["max_path_error"][ok]) == pytest.approx(48.4, abs=0.05)     # docs/sweep.md
    assert corner.exit_code == 0                          # the velocity spline meets it on the path


def test_runs_within_budget(corner):
    sw = read(CORNER)
    for res in corner.results:
        assert len(res.runs) <= sw.spec.budget and len(res.half_runs) <= sw.spec.budget
        assert res.record.runs == len(res.runs) + len(res.half_runs)
        assert res.to_dict()["runs"] == len(res.runs)


def _write(tmp_path, tune, params=None, name="t.toml"):
    text = pathlib.Path(CORNER).read_text().split("[tune]")[0]
    params = params or ('"controller.delta_static" = { from = "0 BLU", to = "80 BLU" }\n'
                        '"controller.allowance" = { from = 0.25, to = 1.5 }\n')
    p = tmp_path / name
    p.write_text(text + "[tune]\n" + tune + "\n[tune.parameters]\n" + params)
    return str(p)


def test_time_budget_respected_when_binding(tmp_path):
    # Least rms error with a 0.3 s time budget: without it the least rms error takes longer than 0.3 s.
    base = 'tolerance = "250 BLU"\nobjective = "rms_path_error"\ncontrollers = ["velocity spline"]\ncoarse = 32\nbudget = 192\n'
    free = tune_report(_write(tmp_path, base, name="a.toml"), threads=1).results[0]
    held = tune_report(_write(tmp_path, base + 'max_time = "0.3 s"\n', name="b.toml"), threads=1).results[0]
    assert free.point(free.best)["traverse_time_s"] > 0.3
    opt = held.point(held.best)
    assert opt["traverse_time_s"] <= 0.3 and opt["max_path_error_blu"] <= 250.0
    assert opt["rms_path_error_blu"] > free.point(free.best)["rms_path_error_blu"]
    assert len(held.runs) <= 192 and len(held.half_runs) <= 192


def test_peak_current_budget_no_run_meets_it(tmp_path, capsys):
    # The 500 RPM corner saturates the 10 A amplifier (Table 4.2's Imax) at every setting of the range:
    # with a 9.5 A budget no run meets it, a row says so and the command exits 3.
    sw = read(CORNER)
    r, ok = _grid(sw, "velocity spline", np.linspace(0, 80, 9), np.linspace(0.25, 1.5, 6))
    assert np.min(r["peak_current"][ok]) > 9.5
    f = _write(tmp_path, 'tolerance = "250 BLU"\npeak_current = "9.5 A"\ncontrollers = ["velocity spline"]\n'
               'coarse = 16\nbudget = 64\n')
    res = tune_report(f).results[0]
    assert res.status == "no_feasible_point" and res.best is None
    assert all(p > 9.5 for p in res.record.figs["peak_current"])
    assert main(["tune", f, "--quiet"]) == 3
    assert "none meets it" in capsys.readouterr().out


def test_contour_runs_a_tune_scenario_at_its_own_settings(capsys):
    assert main(["contour", str(CORNER)]) == 0
    assert "velocity spline" in capsys.readouterr().out


def test_same_seed_same_result(tmp_path):
    tune = 'tolerance = "20 BLU"\ncontrollers = ["velocity spline"]\ncoarse = 16\nbudget = 96\nseed = 3\n'
    f = _write(tmp_path, tune)
    a, b = (tune_report(f, threads=t).results[0].to_dict() for t in (1, 2))
    assert a == b
    c = tune_report(_write(tmp_path, tune.replace("seed = 3", "seed = 4"), name="c.toml")).results[0].to_dict()
    assert c["evaluations"] != a["evaluations"]


def test_gcode_part_in_um():
    # 4000 counts over a 4 mm lead: 1000 BLU/mm, so 10 µm is 10 BLU.
    sw = read(GCODE)
    assert sw.spec.tolerance == pytest.approx(10.0) and sw.spec.tolerance_unit == "um"
    report = tune_report(sw, threads=1)
    res = report.results[0]
    assert res.status == "ok"
    d = res.to_dict()
    assert d["tolerance_um"] == pytest.approx(10.0)
    assert d["optimum"]["max_path_error_um"] <= 10.0 and d["half_optimum"]["max_path_error_um"] <= 5.0
    again = _rerun(sw, res, res.best)
    assert again["status"] == "ok" and again["max_path_error_um"] <= 10.0 + 1e-9
    assert d["half_optimum"]["traverse_time_s"] >= d["optimum"]["traverse_time_s"]
    # docs/sweep.md, "A G-code part within 10 µm"
    assert (d["coarse_optimum"]["traverse_time_s"], d["optimum"]["traverse_time_s"],
            d["half_optimum"]["traverse_time_s"]) == pytest.approx((9.2885, 9.2875, 9.406))
    assert (d["optimum"]["max_path_error_um"], d["half_optimum"]["max_path_error_um"]) == pytest.approx(
        (9.946, 4.931), abs=0.0005)
    assert 100 * (res.time_growth_ratio() - 1) == pytest.approx(1.3, abs=0.05)
    assert (d["runs"], d["half_runs"]) == (256, 256)


@pytest.mark.parametrize("tune, params, where", [
    ('tolerance = "20 BLU"\ntoleranse = 1\n', None, "tune.toleranse"),
    ('tolerance = "20 s"\n', None, "tune.tolerance"),
    ('tolerance = "20 um"\n', None, "tune.tolerance"),                    # the corner's machine has no BLU/mm
    ('tolerance = "20 BLU"\n', '"controller.delta" = { from = "0 BLU", to = "8 BLU" }\n', "controller.delta"),
    ('tolerance = "20 BLU"\n', '"controller.delta_static" = { from = "0 s", to = "8 s" }\n', "delta_static"),
    ('tolerance = "20 BLU"\n', '"controller.delta_static" = { from = "80 BLU", to = "0 BLU" }\n', "empty range"),
    ('tolerance = "20 BLU"\n', '"controller.delta_static" = []\n', "non-empty"),
    ('tolerance = "20 BLU"\n', '"controller.delta_static" = { from = "0 BLU", to = "8 BLU", steps = 3 }\n', "steps"),
    ('tolerance = "20 BLU"\nbudget = 1000000\n', None, "tune.budget"),
    ('tolerance = "20 BLU"\ncoarse = 4\n', None, "tune.coarse"),
    ('budget = 100\n', None, "tune.tolerance"),
])
def test_bad_input_exits_2(tmp_path, capsys, tune, params, where):
    f = _write(tmp_path, tune, params)
    assert main(["tune", f]) == 2
    err = capsys.readouterr().err
    assert where in err and "expected" in err and "Traceback" not in err


def test_cli_example_runs(capsys):
    assert main(["tune", str(GCODE), "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "optimum" in out and "tolerance / 2" in out


def test_ctrl_c_reports_the_finished_runs(tmp_path, capsys, monkeypatch):
    """Ctrl-C in the middle of the first search: exit 130, the core calls that finished are reported
    (their best setting within the tolerance, its figures as the batch gave them) and the JSON says
    interrupted; nothing after the interrupt runs."""
    import json

    from axislab.contour import batch

    real, calls = batch.run_batch, []

    def interrupted(*a, **kw):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(*a, **kw)

    monkeypatch.setattr(batch, "run_batch", interrupted)
    assert main(["tune", str(CORNER), "--quiet", "--json"]) == 130
    assert len(calls) == 3
    cap = capsys.readouterr()
    assert "interrupted" in cap.err and "Traceback" not in cap.err
    d = json.loads(cap.out)["results"]
    assert len(d) == 1 and d[0]["status"] == "interrupted" and d[0]["half_runs"] == 0
    # Two core calls finished: the coarse sweep's points and one generation of the same size.
    sw = read(CORNER)
    assert d[0]["runs"] == len(d[0]["evaluations"]) == 2 * sw.spec.coarse
    best = d[0]["optimum"]
    ok = [e for e in d[0]["evaluations"] if e["status"] == "ok" and e["max_path_error_blu"] <= 20.0]
    assert best is not None and best["traverse_time_s"] == min(e["traverse_time_s"] for e in ok)
