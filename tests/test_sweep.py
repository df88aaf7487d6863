"""axislab sweep's library side: the [sweep] table, its points, the Pareto front, the runs against
Machine.run, the rows on disk, resume and determinism (Seethaler 1993, sections 3.4 and 4.1, Table 4.1)."""

import copy
import itertools
import json
import pathlib

import numpy as np
import pytest

from axislab.contour import scenario as contour_scenario
from axislab.contour import sweep as sweep_mod
from axislab.contour.pareto import pareto_front
from axislab.contour.sampling import points
from axislab.contour.sweep_files import read_rows, write_rows
from axislab.exceptions import InputError, ScenarioError
from axislab.scenario import load

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"

EXAMPLE = EXAMPLES / "sweep-corner.toml"


@pytest.fixture(scope="module")
def data():
    return load(EXAMPLE)


@pytest.fixture(scope="module")
def example():
    return sweep_mod.sweep_report(EXAMPLE)


def _with_sweep(data, **sweep):
    d = copy.deepcopy(data)
    d["sweep"] = sweep
    return d


def _report(d, **kw):
    return sweep_mod.sweep_report(sweep_mod.parse(d, "test", str(EXAMPLES)), **kw)


# --- points -----------------------------------------------------------------------------------------

def test_grid_points_are_the_cartesian_product_first_parameter_slowest():
    cols = points([("range", 0.0, 80.0, 9, None), ("list", (2.0, 4.0)), ("range", 0.25, 1.5, 6, None)], "grid")
    expected = list(itertools.product(np.linspace(0, 80, 9), [2.0, 4.0], np.linspace(0.25, 1.5, 6)))
    assert np.array_equal(np.column_stack(cols), np.array(expected))


def test_random_points_are_numpy_default_rng_scaled():
    params = [("range", 10.0, 20.0, None, None), ("list", (2.0, 4.0, 6.0)), ("range", 2.0, 8.0, None, 2.0)]
    cols = points(params, "random", samples=50, seed=7)
    u = np.random.default_rng(7).random((50, 3))
    assert np.array_equal(cols[0], 10.0 + u[:, 0] * 10.0)
    assert np.array_equal(cols[1], np.array([2.0, 4.0, 6.0])[np.floor(u[:, 1] * 3).astype(int)])
    # An even whole-number range (velocity averaging, eq 3.11): one of 2, 4, 6, 8 with equal chance.
    assert np.array_equal(cols[2], np.array([2.0, 4.0, 6.0, 8.0])[np.floor(u[:, 2] * 4).astype(int)])


def test_sobol_points_are_scipy_qmc_sobol_scrambled():
    from scipy.stats import qmc

    params = [("range", 0.0, 80.0, None, None), ("range", 0.25, 1.5, None, None)]
    cols = points(params, "sobol", samples=64, seed=3)
    u = qmc.Sobol(2, scramble=True, seed=3).random_base2(6)
    assert np.array_equal(cols[0], 80.0 * u[:, 0])
    assert np.array_equal(cols[1], 0.25 + 1.25 * u[:, 1])
    # A power of two keeps Sobol's balance: each half of each axis gets exactly half the points.
    assert np.sum(cols[0] < 40.0) == 32 and np.sum(cols[1] < 0.875) == 32


# --- Pareto front -----------------------------------------------------------------------------------

def _brute_front(v):
    """The O(n²) definition: a finite row no other row beats in every column and strictly in one."""
    n = len(v)
    out = []
    for i in range(n):
        if not np.all(np.isfinite(v[i])):
            continue
        if not any(np.all(np.isfinite(v[j])) and np.all(v[j] <= v[i]) and np.any(v[j] < v[i])
                   for j in range(n) if j != i):
            out.append(i)
    return out


@pytest.mark.parametrize("k,seed", [(2, 0), (2, 1), (3, 2), (2, 3)])
def test_pareto_front_against_brute_force(k, seed):
    rng = np.random.default_rng(seed)
    v = rng.integers(0, 12, size=(300, k)).astype(float)      # small integers: many ties and duplicates
    v[rng.random(300) < 0.05, 0] = np.nan
    front = pareto_front(v)
    assert sorted(front.tolist()) == _brute_front(v)
    # sorted by the first objective, then the others
    keys = [tuple(v[i]) for i in front]
    assert keys == sorted(keys)


def test_pareto_front_of_the_example_is_the_non_dominated_ok_rows(example):
    res = example.results[0]
    ok = np.flatnonzero(res.row_status() == "ok")
    v = np.column_stack([res.row_objective("traverse_time"), res.row_objective("max_path_error")])
    expected = [ok[i] for i in _brute_front(v[ok])]
    assert sorted(res.pareto().tolist()) == sorted(expected)


# --- runs against Machine.run -----------------------------------------------------------------------

def _single_run(d, path_index=0, controller_index=0):
    sc = contour_scenario.parse(d, "test", str(EXAMPLES))
    p, c = sc.runs()[path_index * len(sc.controllers) + controller_index]
    return sc.machine.run(p, c, tolerance=sc.tolerance(p))


FIGS = {"traverse_time": "traverse_time", "max_path_error": "max_path_error", "rms_path_error": "rms_path_error",
        "peak_current": "peak_current", "saturated_time": "saturated_time", "hold_time": "hold_time"}


def _assert_same(run, res, controller, i):
    for o, attr in FIGS.items():
        # run_batch promises Machine.run's figures bit for bit (docs/contour.md, "Many runs in one call");
        # 1e-12 relative leaves room for nothing but the last bit.
        assert res.figures_by[controller][o][i] == pytest.approx(getattr(run, attr), rel=1e-12, abs=0), o
    assert res.status_by[controller][i] == run.status


@pytest.mark.parametrize("i", [0, 21, 57, 106])
def test_example_points_equal_machine_run_of_the_scenario_with_those_values(example, data, i):
    res = example.results[0]
    d = copy.deepcopy(data)
    del d["sweep"]
    delta = res.values["controller.delta_static"][i]
    allowance = res.values["controller.allowance"][i]
    va = int(res.values["controller.velocity_average"][i])
    for k, c in enumerate(res.controllers):
        d2 = copy.deepcopy(d)
        d2["controller"][k].update(delta_static=f"{delta} BLU", allowance=allowance, velocity_average=va)
        _assert_same(_single_run(d2, 0, k), res, c, i)


def test_filter_and_path_keys_equal_machine_run(data):
    d = _with_sweep(data, method="grid", controllers=["velocity spline"],
                    parameters={"axis_defaults.filter.zeta": [0.8, 1.3],
                                "axis.y.filter.phase_lag": ["2.5 ms", "4 ms"],
                                "path.increment": ["400 BLU", "533 BLU"]})
    res = _report(d).results[0]
    assert res.n_points == 8
    for i in (0, 3, 6):
        d2 = copy.deepcopy(data)
        del d2["sweep"]
        d2["axis_defaults"]["filter"]["zeta"] = float(res.values["axis_defaults.filter.zeta"][i])
        d2["axis"][1]["filter"] = {"phase_lag": float(res.values["axis.y.filter.phase_lag"][i])}
        d2["path"][0]["increment"] = float(res.values["path.increment"][i])
        _assert_same(_single_run(d2, 0, 0), res, "velocity spline", i)


def test_example_contains_the_velocity_spline_preset_of_table_41(example):
    """Table 4.1: the velocity spline at δ = 10 BLU, allowance 1.25 (and eq 3.11 over 2 periods) is a grid
    point of the example; its row equals the preset run (0.2855 s; the thesis gives 0.285 s)."""
    res = example.results[0]
    i = int(np.flatnonzero((res.values["controller.delta_static"] == 10) & (res.values["controller.allowance"] == 1.25)
                           & (res.values["controller.velocity_average"] == 2))[0])
    preset = [p for p in res.presets if p["controller"] == "velocity spline"][0]
    assert res.figures_by["velocity spline"]["traverse_time"][i] == preset["traverse_time_s"]
    assert res.figures_by["velocity spline"]["max_path_error"][i] == preset["max_path_error_blu"]
    assert preset["traverse_time_s"] == pytest.approx(0.285, abs=0.001)
    # On the front: nothing in the sweep is both faster and closer to the path.
    assert 0 * res.n_points + i in res.pareto().tolist()


def test_a_point_whose_design_fails_is_a_row_not_a_crash(data):
    d = _with_sweep(data, controllers=["velocity spline"],
                    parameters={"axis_defaults.filter.zeta": [-1.0, 1.0],
                                "machine.master_period": ["16 ms", "16.1 ms"]})
    r = _report(d)
    res = r.results[0]
    st = res.status_by["velocity spline"].tolist()
    assert st == ["invalid", "invalid", "ok", "invalid"]
    assert "zeta" in res.message_by["velocity spline"][0]
    assert res.status == "ok" and r.exit_code == 0


# --- envelope, rows, resume, determinism ------------------------------------------------------------

def test_json_envelope(example):
    env = json.loads(json.dumps(example.to_dict(), allow_nan=False))
    assert list(env)[:5] == ["axislab", "command", "scenario", "title", "results"]
    assert env["command"] == "sweep"
    res = env["results"][0]
    assert len(res["points"]) == 108 * 2 and res["n_points"] == 108
    row = res["points"][0]
    assert {"point", "controller", "status", "controller.delta_static_blu", "controller.allowance",
            "traverse_time_s", "max_path_error_blu", "peak_current_a"} <= set(row)
    front = res["pareto"]
    assert front and all(res["points"][j]["status"] == "ok" for j in front)
    t = [res["points"][j]["traverse_time_s"] for j in front]
    e = [res["points"][j]["max_path_error_blu"] for j in front]
    assert t == sorted(t) and all(b < a for a, b in zip(e, e[1:]))   # a front: faster is never closer
    assert [p["controller"] for p in res["presets"]][0] == "simple servo" and res["missing_points"] == []


@pytest.mark.parametrize("fmt", ["csv", "parquet"])
def test_rows_round_trip(example, tmp_path, fmt):
    if fmt == "parquet":
        pytest.importorskip("pyarrow")
    rows = example.rows()
    f = tmp_path / f"rows.{fmt}"
    write_rows(f, rows, fmt)
    back = read_rows(f, fmt)
    assert list(back) == list(rows)
    for k, a in rows.items():
        if a.dtype == object:
            assert [str(x) for x in back[k]] == [str(x) for x in a], k
        else:
            assert np.array_equal(np.asarray(back[k], float), np.asarray(a, float), equal_nan=True), k


def test_interrupted_sweep_keeps_whole_chunks_and_resumes_to_the_same_result(data, tmp_path):
    d = _with_sweep(data, method="random", samples=40, seed=5, chunk=8,
                    parameters={"controller.delta_static": {"from": "0 BLU", "to": "80 BLU"},
                                "controller.allowance": {"from": 0.25, "to": 1.5}})
    full = _report(d)

    calls = []

    def stop_in_third_chunk(done, total):
        calls.append(done)
        if len(calls) == 5:          # chunk 3, first of two controllers: the chunk is dropped whole
            raise KeyboardInterrupt

    part = _report(d, progress=stop_in_third_chunk)
    assert part.interrupted and part.exit_code == 130
    res = part.results[0]
    assert res.missing_points() == list(range(16, 40)) and res.status == "interrupted"
    assert "rerun with --resume" in part.table()
    f = tmp_path / "part.csv"
    write_rows(f, part.rows(), "csv")
    totals = []
    resumed = _report(d, done=read_rows(f, "csv"), progress=lambda done, total: totals.append(total))
    assert totals[0] == 24 * 2          # only the missing points ran, under both controllers
    for k in full.rows():
        a, b = full.rows()[k], resumed.rows()[k]
        if a.dtype == object:
            assert a.tolist() == b.tolist()
        else:
            assert np.array_equal(a, b, equal_nan=True), k


def test_resume_refuses_a_file_of_another_sweep(data, tmp_path):
    d = _with_sweep(data, method="random", samples=8, seed=1,
                    parameters={"controller.delta_static": {"from": "0 BLU", "to": "80 BLU"}})
    f = tmp_path / "a.csv"
    write_rows(f, _report(d).rows(), "csv")
    d["sweep"]["seed"] = 2
    with pytest.raises(InputError, match="--resume"):
        _report(d, done=read_rows(f, "csv"))


def test_same_seed_same_points_and_results_whatever_the_chunk(data):
    d = _with_sweep(data, method="sobol", samples=32, seed=11,
                    parameters={"controller.delta_static": {"from": "0 BLU", "to": "80 BLU"},
                                "controller.velocity_average": {"from": 2, "to": 6}})
    a, b = _report(d), _report(d, chunk=5)
    ra, rb = a.rows(), b.rows()
    for k in ra:
        assert (ra[k].tolist() == rb[k].tolist()) if ra[k].dtype == object else np.array_equal(ra[k], rb[k], equal_nan=True)
    assert set(ra["controller.velocity_average"]) <= {2.0, 4.0, 6.0}
    d["sweep"]["seed"] = 12
    assert not np.array_equal(_report(d).rows()["controller.delta_static_blu"], ra["controller.delta_static_blu"])


# --- bad input --------------------------------------------------------------------------------------

BAD = [
    ({"parameters": {"controller.delta": [1.0]}}, "sweep.parameters.'controller.delta'"),
    ({"parameters": {"controller.delta_static": {"from": "0 s", "to": "1 s", "steps": 2}}}, "'0 s'"),
    ({"parameters": {"controller.allowance": {"from": "1 BLU", "to": 2, "steps": 2}}}, "plain number"),
    ({"parameters": {"controller.delta_static": []}}, "non-empty list"),
    ({"parameters": {"controller.delta_static": {"from": "80 BLU", "to": "0 BLU", "steps": 9}}}, "empty range"),
    ({"parameters": {"controller.delta_static": {"from": "0 BLU", "to": "0 BLU", "steps": 3}}}, "one value"),
    ({"parameters": {"controller.delta_static": {"from": 0, "to": 80}}}, "steps"),
    ({"method": "random", "samples": 10,
      "parameters": {"controller.delta_static": {"from": 0, "to": 80, "steps": 3}}}, "no steps for method random"),
    ({"parameters": {"controller.delta_static": {"from": 0, "to": 80, "steps": 4000},
                     "controller.allowance": {"from": 0.1, "to": 2, "steps": 4000}}}, "10^7"),
    ({"method": "sobol", "samples": 10**8, "parameters": {"controller.delta_static": {"from": 0, "to": 80}}}, "10^7"),
    ({"method": "latin", "parameters": {"controller.delta_static": [1.0]}}, "sweep.method"),
    ({"objectives": ["traverse_time", "cycle_time"], "parameters": {"controller.delta_static": [1.0]}},
     "sweep.objectives[1]"),
    ({"parameters": {"controller.velocity_average": [2, 3]}}, "even whole number"),
    ({"parameters": {"path.radius": ["1 BLU"]}}, "has no radius"),
    ({"parameters": {"axis.z.filter.zeta": [1.0]}}, "an axis named"),
    ({"controllers": ["velocity splines"], "parameters": {"controller.delta_static": [1.0]}}, "sweep.controllers[0]"),
    ({"parameters": {"controller.delta_static": [1.0]}, "heatmap": ["controller.allowance", "x"]}, "sweep.heatmap"),
    ({"parameters": {"controller.delta_static": [1.0]}, "chunks": 3}, "sweep.chunks"),
]


@pytest.mark.parametrize("sweep,match", BAD)
def test_bad_sweep_tables_name_the_key_and_value(data, sweep, match):
    with pytest.raises(ScenarioError) as e:
        sweep_mod.parse(_with_sweep(data, **sweep), "test", str(EXAMPLES))
    assert match in str(e.value)
    assert ": expected " in str(e.value)


def test_no_sweep_table(data):
    d = copy.deepcopy(data)
    del d["sweep"]
    with pytest.raises(ScenarioError, match=r"sweep = 'missing'"):
        sweep_mod.parse(d)


def test_budget_is_counted_on_runs_without_building_the_grid(data):
    # 10 x 1000 x 1000 = 10^7 points, 2 controllers: 2·10^7 runs, refused at once.
    sweep = {"parameters": {"controller.delta_static": {"from": 0, "to": 80, "steps": 10},
                            "controller.allowance": {"from": 0.1, "to": 2, "steps": 1000},
                            "axis_defaults.filter.zeta": {"from": 0.5, "to": 2, "steps": 1000}}}
    with pytest.raises(ScenarioError, match=r"20000000"):
        sweep_mod.parse(_with_sweep(data, **sweep), "test", str(EXAMPLES))


def _point(res, controller, delta, allowance, va):
    v = res.values
    i = int(np.flatnonzero((v["controller.delta_static"] == delta) & (v["controller.allowance"] == allowance)
                           & (v["controller.velocity_average"] == va))[0])
    return res.controllers.index(controller) * res.n_points + i


def test_the_numbers_docs_sweep_states(example):
    """docs/sweep.md, "The example": the front beside Table 4.1's presets (Seethaler 1993, Table 4.1)."""
    res = example.results[0]
    t, e = res.row_objective("traverse_time"), res.row_objective("max_path_error")
    front = res.pareto().tolist()
    assert len(front) == 22 and np.all(res.row_status() == "ok")
    presets = {p["controller"]: (p["traverse_time_s"], p["max_path_error_blu"]) for p in res.presets}

    def at(c, d, a, va):
        r = _point(res, c, d, a, va)
        return round(t[r], 4), round(e[r], 2), r in front

    assert presets["simple servo"][0] == pytest.approx(0.224) and round(presets["simple servo"][1]) == 510
    assert at("velocity feedforward", 80, 1.5, 2) == (0.2565, 233.92, True)    # the front's fastest row
    assert front[0] == _point(res, "velocity feedforward", 80, 1.5, 2)
    assert at("velocity spline", 10, 1.25, 2)[:2] == (0.2855, 78.57) == (round(presets["velocity spline"][0], 4),
                                                                           round(presets["velocity spline"][1], 2))
    # feedforward at Table 4.1's settings, beaten by the velocity spline at δ 20
    assert (round(presets["velocity feedforward"][0], 4), round(presets["velocity feedforward"][1], 1)) == (0.2965, 148.8)
    assert at("velocity spline", 20, 1.25, 2) == (0.2765, 128.2, True)
    assert (round(presets["constant jerk position spline"][0], 3), round(presets["constant jerk position spline"][1], 1)) \
        == (0.294, 178.7)
    assert at("velocity spline", 30, 1.25, 2) == (0.274, 152.54, True)
    # the static criterion is not beaten: the fastest front row under its 5.151 BLU takes 1.402 s
    ts, es = presets["static error criterion"]
    assert (round(ts, 4), round(es, 3)) == (0.6945, 5.151)
    under = [r for r in front if e[r] <= es]
    assert min(under, key=lambda r: t[r]) == _point(res, "velocity spline", 0, 0.25, 2) and round(t[under[0]], 3) == 1.402
    assert not any(t[r] <= ts and e[r] <= es for r in range(len(t)))
    # feedforward on the front only at the fast end; averaging over 4 only below 46 BLU
    ff = [r for r in front if res.controllers[r // res.n_points] == "velocity feedforward"]
    assert len(ff) == 6 and max(t[ff]) == pytest.approx(0.269) and min(e[ff]) == pytest.approx(191.8, abs=0.05)
    four = [r for r in front if res.values["controller.velocity_average"][r % res.n_points] == 4]
    assert max(e[four]) < 46
    assert at("velocity spline", 0, 1.0, 2)[:2] == (0.335, 35.38) and at("velocity spline", 0, 1.0, 4) == (0.4565, 9.18, True)
    assert round(e[front[-1]], 3) == 2.846 and round(t[front[-1]], 4) == 1.8625


def test_two_paths_each_their_own_front_and_the_slave_period_key(data):
    d = _with_sweep(data, controllers=["velocity spline"],
                    parameters={"machine.slave_period": ["0.5 ms", "0.25 ms"], "path.increment": ["400 BLU", "533 BLU"]})
    second = dict(d["path"][0], name="corner 1000 rpm", increment="1067 BLU", legs=[5, 13, 7],
                  start=["8536 BLU", "8536 BLU"])
    d["path"] = [d["path"][0], second]
    r = _report(d)
    assert [x.path.name for x in r.results] == ["corner 500 rpm", "corner 1000 rpm"]
    rows = r.rows()
    assert len(rows["point"]) == 4 * 2 and sorted(set(rows["path"])) == ["corner 1000 rpm", "corner 500 rpm"]
    res = r.results[1]
    for i in (0, 3):
        d2 = copy.deepcopy(d)
        del d2["sweep"]
        d2["machine"]["slave_period"] = float(res.values["machine.slave_period"][i])
        d2["path"][1]["increment"] = float(res.values["path.increment"][i])
        _assert_same(_single_run(d2, 1, 0), res, "velocity spline", i)


def test_a_path_with_no_ok_point_exits_3(data):
    d = _with_sweep(data, controllers=["velocity spline"], parameters={"axis_defaults.filter.zeta": [-1.0, 0.0]})
    r = _report(d)
    assert r.results[0].status == "no_ok_point" and r.exit_code == 3
    assert "(no ok point)" in r.table()


def test_key_paths_map_onto_the_batch_parameters(data):
    d = _with_sweep(data, parameters={"axis[0].filter.zeta": {"values": [0.9, 1.1]},
                                      "axis_defaults.filter.phase_lag": ["3 ms", "0.004 s"],
                                      "controller.feedforward": [False, True]})
    d["axis"][1]["filter"] = {"phase_lag": "3 ms"}        # y sets its own: the default reaches x only
    spec = sweep_mod.parse(d, "test", str(EXAMPLES)).spec
    assert [p.names for p in spec.parameters] == [("x.zeta",), ("x.phase_lag",), ("feedforward",)]
    assert spec.parameters[1].spec == ("list", (0.003, 0.004))
    assert [p.column for p in spec.parameters] == ["axis[0].filter.zeta", "axis_defaults.filter.phase_lag_s",
                                                  "controller.feedforward"]


def test_feedforward_key_equals_the_scenario_with_feedforward_set(data):
    d = _with_sweep(data, controllers=["velocity spline"], parameters={"controller.feedforward": [False, True]})
    res = _report(d).results[0]
    for i, ff in enumerate((False, True)):
        d2 = copy.deepcopy(data)
        del d2["sweep"]
        d2["controller"][0]["feedforward"] = ff
        _assert_same(_single_run(d2, 0, 0), res, "velocity spline", i)


def test_random_sweep_heat_maps_bin_the_draws(data):
    import matplotlib

    matplotlib.use("Agg")
    d = _with_sweep(data, method="random", samples=200, seed=4, controllers=["velocity spline"],
                    objectives=["traverse_time"],
                    parameters={"controller.delta_static": {"from": "0 BLU", "to": "80 BLU"},
                                "controller.allowance": {"from": 0.25, "to": 1.5}})
    res = _report(d).results[0]
    figs = res.figures()
    assert sorted(figs) == ["corner 500 rpm-heatmap-max_path_error", "corner 500 rpm-heatmap-traverse_time",
                            "corner 500 rpm-pareto"]
    image = figs["corner 500 rpm-heatmap-traverse_time"].axes[0].images[0].get_array()
    assert image.shape == (16, 16)
    # each cell the least traverse time of the ok draws that fall in it
    v = res.values
    edges_x = np.linspace(v["controller.delta_static"].min(), v["controller.delta_static"].max(), 17)
    edges_y = np.linspace(v["controller.allowance"].min(), v["controller.allowance"].max(), 17)
    ix = np.clip(np.searchsorted(edges_x, v["controller.delta_static"], side="right") - 1, 0, 15)
    iy = np.clip(np.searchsorted(edges_y, v["controller.allowance"], side="right") - 1, 0, 15)
    t = res.figures_by["velocity spline"]["traverse_time"]
    j = int(np.argmax(t))
    assert image[iy[j], ix[j]] == min(t[(ix == ix[j]) & (iy == iy[j])])


def test_a_long_front_is_printed_evenly_with_its_ends(example, monkeypatch):
    monkeypatch.setattr(sweep_mod, "MAX_SHOWN", 5)
    text = example.results[0].table()
    assert "(5 of the front's 22 rows, evenly along it" in text
    body = text.split("Pareto front")[1].split("Table 4.1")[0].splitlines()[3:8]
    assert body[0].split()[:3] == ["velocity", "feedforward", "106"]      # the fastest row
    assert body[-1].split()[:3] == ["velocity", "spline", "1"]            # the closest to the path


def test_resume_refuses_a_file_without_the_sweeps_columns(data, tmp_path):
    d = _with_sweep(data, method="random", samples=4, seed=1,
                    parameters={"controller.delta_static": {"from": "0 BLU", "to": "80 BLU"}})
    r = _report(d)
    rows = r.rows()
    del rows["hold_time_s"]
    f = tmp_path / "a.csv"
    write_rows(f, rows, "csv")
    with pytest.raises(InputError, match="--resume = 'hold_time_s': expected a file with every column"):
        _report(d, done=read_rows(f, "csv"))
