"""G-code paths in a contour scenario (issue 12): the program's own path tolerance (G64 P) as the run's,
the tool table from a file or the scenario, block delete, what the program did besides moving (words
that move no axis, stops, messages) in the run's result, and the library's warnings at the terminal.

Reference values are worked out by hand in the comments (offsets added, P in mm times BLU per mm).
"""

import copy
import json
import pathlib
import subprocess
import sys

import pytest

from axislab.contour import scenario
from axislab.contour.report import contour_report
from axislab.exceptions import ScenarioError

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"

AXIS = {
    "torque_constant": "0.2967 N*m/A", "inertia": "0.9636e-3 kg*m^2", "amplifier_gain": "13.6136 A/V",
    "tach_gain": "0.047 V*s/rad", "current_limit": "10 A", "dac_gain": "0.0049 V", "max_speed": "2000 rpm",
    "encoder_counts": 4000, "screw_lead": "4 mm", "filter": {"zeta": 1.0, "phase_lag": "3 ms"},
}


def doc(path, axes=("x", "y", "z")):
    return {
        "machine": {"master_period": "16 ms", "slave_period": "0.5 ms"},
        "axis_defaults": dict(AXIS),
        "axis": [{"name": a} for a in axes],
        "path": [dict(path)],
        "controller": [{"kind": "velocity_spline"}],
    }


def read(d, base):
    return scenario.parse(copy.deepcopy(d), base=str(base))


def program(tmp_path, text, name="p.ngc"):
    f = tmp_path / name
    f.write_text(text)
    return name


# ------------------------------------------------------------------------------- G64 P as tolerance

def test_tolerance_program_is_the_g64_p_in_blu(tmp_path):
    name = program(tmp_path, "G21 G64 P0.02\nG1 X5 F600\nY5\nM2\n")
    sc = read(doc({"kind": "gcode", "file": name, "tolerance": "program"}, axes=("x", "y")), tmp_path)
    # 0.02 mm at 4000 counts per 4 mm = 1000 BLU/mm: 20 BLU.
    assert sc.tolerance(sc.paths[0]) == pytest.approx(20.0)


def test_a_run_beyond_the_programs_tolerance_is_out_of_tolerance(tmp_path):
    # 0.5 µm is less than any corner of the example plate can be followed to (5.2 µm, docs/gcode.md).
    text = (EXAMPLES / "gcode" / "g64-plate.ngc").read_text().replace("G64 P0.02", "G64 P0.0005")
    name = program(tmp_path, text)
    rep = contour_report(_write(tmp_path, doc({"kind": "gcode", "file": name, "tolerance": "program"},
                                              axes=("x", "y"))))
    d = rep.results[0].to_dict()
    assert d["status"] == "out_of_tolerance" and d["tolerance_blu"] == pytest.approx(0.5)
    assert d["program_tolerance_um"] == pytest.approx(0.5) and d["max_path_error_um"] > 0.5


def test_tolerance_program_without_a_g64_p_is_refused_naming_the_file(tmp_path):
    name = program(tmp_path, "G21 G1 X5 F600\nM2\n")
    with pytest.raises(ScenarioError, match=r"path\[0\]\.tolerance = 'program': .*p\.ngc sets no G64 P"):
        read(doc({"kind": "gcode", "file": name, "tolerance": "program"}, axes=("x", "y")), tmp_path)


def test_tolerance_program_on_axes_of_different_blu_per_mm_is_refused(tmp_path):
    name = program(tmp_path, "G21 G64 P0.02\nG1 X5 Y1 F600\nM2\n")
    d = doc({"kind": "gcode", "file": name, "tolerance": "program"}, axes=("x", "y"))
    d["axis"][1]["screw_lead"] = "5 mm"
    with pytest.raises(ScenarioError, match="differ in BLU per mm"):
        read(d, tmp_path)


def test_tolerance_program_on_another_path_kind_is_refused(tmp_path):
    line = {"kind": "line", "start": ["0 mm", "0 mm"], "end": ["1 mm", "0 mm"], "feed": "600 mm/min",
            "tolerance": "program"}
    with pytest.raises(ScenarioError, match='"program" is for kind = "gcode"'):
        read(doc(line, axes=("x", "y")), tmp_path)


# ------------------------------------------------------------------------------------- tool tables

TOOLED = "G21\nT1 M6\nG43 H1\nG1 X10 Z-1 F600\nG49\nG1 Y10\nM2\n"


def test_a_tool_table_file_in_mm_and_in_inches(tmp_path):
    name = program(tmp_path, TOOLED)
    (tmp_path / "mm.tbl").write_text("T1 P1 Z12.5 D6 ;end mill\n")
    (tmp_path / "in.tbl").write_text("T1 P1 Z0.5\n")
    sc = read(doc({"kind": "gcode", "file": name, "tool_table": "mm.tbl"}), tmp_path)
    ends = [m.end for m in sc.paths[0].program.moves]
    assert ends[0] == pytest.approx((10, 0, -1 + 12.5))      # program Z-1 plus the 12.5 mm tool
    # G49 on its own line: the machine stays where it is and the program's Z becomes -1 + 12.5 (rs274 -t
    # prints STRAIGHT_FEED(10, 10, 11.5) with no offset for the next move).
    assert ends[1] == pytest.approx((10, 10, -1 + 12.5))
    sc = read(doc({"kind": "gcode", "file": name, "tool_table": "in.tbl", "tool_table_units": "in"}), tmp_path)
    assert sc.paths[0].program.moves[0].end[2] == pytest.approx(-1 + 12.7)


def test_tools_given_in_the_scenario(tmp_path):
    name = program(tmp_path, TOOLED)
    sc = read(doc({"kind": "gcode", "file": name, "tools": [{"number": 1, "z": "0.5 in"}]}), tmp_path)
    assert sc.paths[0].program.moves[0].end[2] == pytest.approx(-1 + 12.7)


@pytest.mark.parametrize("tools, match", [
    ([{"number": 1, "q": 3}], r"tools\[0\]\.q"),
    ([{"number": 1, "z": "1 mm"}, {"number": 1, "z": "2 mm"}], "distinct tool numbers"),
    ({"number": 1}, "a list of tables"),
    ([{"number": 1, "z": "3 s"}], r"tools\[0\]\.z"),
])
def test_bad_tools_are_refused_by_key(tmp_path, tools, match):
    name = program(tmp_path, TOOLED)
    with pytest.raises(ScenarioError, match=match):
        read(doc({"kind": "gcode", "file": name, "tools": tools}), tmp_path)


def test_a_tool_table_and_tools_together_are_refused(tmp_path):
    name = program(tmp_path, TOOLED)
    (tmp_path / "mm.tbl").write_text("T1 P1 Z12.5\n")
    with pytest.raises(ScenarioError, match="either tool_table"):
        read(doc({"kind": "gcode", "file": name, "tool_table": "mm.tbl", "tools": []}), tmp_path)


def test_block_delete(tmp_path):
    name = program(tmp_path, "G21 G1 X1 F600\n/G1 Y5\nG1 X2\nM2\n")
    ends = lambda sc: [m.end[:2] for m in sc.paths[0].program.moves]     # noqa: E731
    assert ends(read(doc({"kind": "gcode", "file": name}), tmp_path)) == [(1, 0), (1, 5), (2, 5)]
    on = read(doc({"kind": "gcode", "file": name, "block_delete": True}), tmp_path)
    assert ends(on) == [(1, 0), (2, 0)]


# --------------------------------------------------------------- what the program did besides moving

def test_words_stops_and_messages_reach_the_result_and_the_table(tmp_path):
    name = program(tmp_path, "G21 S1000 M3\nM8\nG1 X5 F600\n(MSG, half way)\nG4 P0.5\nM0\nY5\nM5\nM9\nM2\n")
    rep = contour_report(_write(tmp_path, doc({"kind": "gcode", "file": name}, axes=("x", "y"))))
    d = rep.results[0].to_dict()
    assert d["program_words"] == {"S": 1, "M3": 1, "M8": 1, "M5": 1, "M9": 1}
    assert d["program_stops"] == {"G4": 1, "M0": 1} and d["program_dwell_s"] == 0.5
    assert d["program_messages"] == ["line 4: MSG: half way"]
    table = rep.table()
    assert "words that move no axis, accepted: S x1, M3 x1, M8 x1, M5 x1, M9 x1" in table
    assert "stops G4 x1, M0 x1 (0.5 s of dwell)" in table and "message: p: line 4: MSG: half way" in table


def test_the_g64_example_shows_the_tolerance_beside_the_error():
    rep = contour_report(EXAMPLES / "gcode-g64.toml")
    for r in rep.results:
        d = r.to_dict()
        assert r.ok and d["program_tolerance_um"] == pytest.approx(20.0) and d["tolerance_blu"] == pytest.approx(20.0)
        assert 0 < d["max_path_error_um"] < 20.0
    assert "G64 P [µm]" in rep.table()


def test_library_warnings_are_one_line_each_at_the_terminal(tmp_path):
    # F3000 on an r = 2 mm arc is beyond a 0.001 mm chord at 16 ms: the sampler slows it and warns.
    name = program(tmp_path, "G21 G1 X2 F3000\nG3 X0 Y2 I-2 J0\nM2\n")
    p = subprocess.run([sys.executable, "-m", "axislab", "contour", str(_write(tmp_path, doc(
        {"kind": "gcode", "file": name}, axes=("x", "y")))), "--json"], capture_output=True, text=True)
    assert p.returncode in (0, 3), p.stderr
    lines = [x for x in p.stderr.splitlines() if x.strip()]
    assert lines and all(x.startswith("axislab: warning: ") for x in lines), p.stderr
    assert f"{name}:2:" in lines[0] and "slowed from F3000" in lines[0]
    json.loads(p.stdout)


def _toml(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return "{" + ", ".join(f"{k} = {_toml(v)}" for k, v in value.items()) + "}"


def _write(tmp_path, d):
    """``d`` as a scenario file: tables of scalars and inline tables, arrays of tables for lists."""
    out = []
    for key, value in d.items():
        for entry in value if isinstance(value, list) else [value]:
            out.append(f"[[{key}]]" if isinstance(value, list) else f"[{key}]")
            out += [f"{k} = {_toml(v)}" for k, v in entry.items()]
    f = tmp_path / "scenario.toml"
    f.write_text("\n".join(out) + "\n")
    return f


# ------------------------------------------------------------------------------------------ max_feed

def test_max_feed_clamps_every_feed_and_counts_the_moves(tmp_path):
    # F12000 on 10 mm and a rapid at 20000 mm/min, clamped to 6000 mm/min: 100 mm/s is 1.6 mm per 16 ms
    # master period, so the 10 mm line takes ceil(10 / 1.6) = 7 periods (the last one short).
    name = program(tmp_path, "G21 G1 X10 F12000\nG0 X0\nG1 Y2 F600\nM2\n")
    sc = read(doc({"kind": "gcode", "file": name, "max_feed": "6000 mm/min", "rapid_feed": "20000 mm/min",
                   "leading_rapids": "sample"}, axes=("x", "y")), tmp_path)
    p = sc.paths[0]
    assert p.clamped_moves == 2 and p.max_feed == pytest.approx(6000)
    s = p.samples(0.016).positions / 1000
    step = [abs(b - a) for a, b in zip(s[:8, 0], s[1:9, 0])]
    assert step[:6] == pytest.approx([1.6] * 6) and step[6] == pytest.approx(10 - 6 * 1.6)
    d = sc.machine.run(p, sc.controllers[0]).to_dict()
    assert d["clamped_moves"] == 2


def test_max_feed_removes_the_speed_warnings_it_clamps(tmp_path):
    # 2000 rpm on a 4 mm lead is 8000 mm/min per axis: F12000 along X asks too much, unless clamped.
    name = program(tmp_path, "G21 G1 X40 F12000\nM2\n")
    base = {"kind": "gcode", "file": name}
    runs = [read(doc(dict(base, **extra), axes=("x", "y")), tmp_path) for extra in ({}, {"max_feed": "8000 mm/min"})]
    from axislab.contour.feed_check import feed_warnings

    speeds = [[w for w in feed_warnings(sc.paths[0], sc.machine) if w.kind == "speed"] for sc in runs]
    assert len(speeds[0]) == 1 and speeds[1] == []


# ------------------------------------------------------------------------------- δ from the program

def test_delta_static_program_takes_each_programs_g64_p(tmp_path):
    a = program(tmp_path, "G21 G64 P0.02\nG1 X5 F600\nY5\nM2\n", "a.ngc")
    b = program(tmp_path, "G21 G64 P0.005\nG1 X5 F600\nY5\nM2\n", "b.ngc")
    d = doc({"kind": "gcode", "file": a}, axes=("x", "y"))
    d["path"].append({"kind": "gcode", "file": b})
    d["controller"] = [{"kind": "velocity_spline", "delta_static": "program", "name": "vs from G64"},
                       {"kind": "velocity_spline"}]
    sc = read(d, tmp_path)
    deltas = [(p.name, c.name, c.delta_static) for p, c in sc.runs()]
    # 0.02 mm and 0.005 mm at 1000 BLU/mm; the other controller keeps the preset's 10 BLU.
    assert deltas == [("a", "vs from G64", pytest.approx(20.0)), ("a", "velocity spline", 10.0),
                      ("b", "vs from G64", pytest.approx(5.0)), ("b", "velocity spline", 10.0)]
    rep = contour_report(sc)
    assert [r.controller.delta_static for r in rep.results] == [pytest.approx(20.0), 10.0, pytest.approx(5.0), 10.0]


def test_delta_static_program_needs_a_g64_p_on_every_path(tmp_path):
    a = program(tmp_path, "G21 G1 X5 F600\nM2\n", "a.ngc")
    d = doc({"kind": "gcode", "file": a}, axes=("x", "y"))
    d["controller"] = [{"kind": "velocity_spline", "delta_static": "program"}]
    with pytest.raises(ScenarioError, match=r"controller\[0\]\.delta_static = 'program': .*sets no G64 P"):
        read(d, tmp_path)


def test_timeseries_in_mm_and_um_on_a_machine_in_mm(tmp_path):
    # 1000 BLU/mm: a position of P BLU is P/1000 mm, an error of E BLU is E µm.
    name = program(tmp_path, "G21 G1 X5 F600\nY5\nM2\n")
    sc = read(doc({"kind": "gcode", "file": name}, axes=("x", "y")), tmp_path)
    run = sc.machine.run(sc.paths[0], sc.controllers[0])
    cols = run.timeseries()
    assert cols["x_position_mm"] == pytest.approx(run.position[:, 0] / 1000)
    assert cols["y_error_um"] == pytest.approx(run.error[:, 1])
    assert cols["path_error_um"] == pytest.approx(run.path_error)
