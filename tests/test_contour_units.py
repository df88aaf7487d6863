"""A machine in real units (issue 12, items 3 and 4): what a BLU is on each axis, paths in mm, errors in µm,
axes a program moves that the machine lacks (ignore_axes), and feeds the axes cannot make (feed_check).

Reference values are closed forms worked out in the comments (counts over lead, line times, v²/r, Δv/Δt)
or brute force (point-to-segment distances over every segment), never the code under test.
"""

import copy
import math
import pathlib

import numpy as np
import pytest

from axislab.contour import scenario
from axislab.contour.controllers import preset
from axislab.contour.gcode import GcodeError, Program, parse
from axislab.contour.gcode_sample import GcodePath, ignored_motion, sample
from axislab.contour.feed_check import feed_warnings
from axislab.contour.paths import CirclePath, CornerPath, LinePath, ScaledPath
from axislab.contour.report import contour_report
from axislab.exceptions import ScenarioError

pytestmark = pytest.mark.filterwarnings("ignore::axislab.contour.gcode_sample.GcodeWarning")

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"
KE = 4000 / (2 * math.pi)                # the thesis's 4000 counts per revolution [BLU/rad]

AXIS = {
    "torque_constant": "0.2967 N*m/A", "inertia": "0.9636e-3 kg*m^2", "amplifier_gain": "13.6136 A/V",
    "tach_gain": "0.047 V*s/rad", "current_limit": "10 A", "dac_gain": "0.0049 V", "max_speed": "2000 rpm",
    "filter": {"zeta": 1.0, "phase_lag": "3 ms"},
}


def doc(paths, axes=({"name": "x"}, {"name": "y"}), defaults=None, machine=None):
    d = {
        "machine": {"master_period": "16 ms", "slave_period": "0.5 ms", **(machine or {})},
        "axis_defaults": {**AXIS, **(defaults if defaults is not None else {"encoder_gain": "636.6198 BLU/rad"})},
        "axis": [dict(a) for a in axes],
        "path": list(paths),
        "controller": [{"kind": "velocity_spline"}],
    }
    return d


def parse_doc(d):
    return scenario.parse(copy.deepcopy(d), base=str(EXAMPLES))


def mm_axes(x=800, y=1000):
    return ({"name": "x", "blu_per_mm": x}, {"name": "y", "blu_per_mm": y})


LINE = {"kind": "line", "start": [0, 0], "end": [4000, 3000], "feed": "40000 BLU/s"}


# ------------------------------------------------------------------------------------ what a BLU is

def test_blu_per_mm_from_screw_lead_and_encoder_counts():
    # 4000 counts per revolution over 5 mm: 800 BLU/mm; encoder_gain = 4000/2π BLU/rad.
    sc = parse_doc(doc([LINE], axes=({"name": "x", "screw_lead": "5 mm"}, {"name": "y", "screw_lead": "0.2 in"}),
                       defaults={"encoder_counts": 4000}))
    sx, sy = (a.servo for a in sc.machine.axes)
    assert sx.encoder_gain == pytest.approx(KE, rel=1e-15)
    assert sx.blu_per_mm == pytest.approx(800.0, rel=1e-12)
    assert sy.blu_per_mm == pytest.approx(4000 / 5.08, rel=1e-12)           # 0.2 in = 5.08 mm
    # 2000 rpm on a 5 mm lead is 10 000 mm/min; Imax Kt / Je = 3079.1 rad/s², times 5 mm / 2π rad.
    assert sx.max_feed == pytest.approx(10000.0, rel=1e-12)
    assert sx.max_travel_acceleration == pytest.approx(10 * 0.2967 / 0.9636e-3 * 5 / (2 * math.pi), rel=1e-12)


def test_a_lead_per_turn_is_a_lead_not_a_lead_over_two_pi():
    # pint counts a turn as 2π: "5 mm/turn" must still be 5 mm per revolution.
    sc = parse_doc(doc([LINE], axes=({"name": "x", "screw_lead": "5 mm/turn"}, {"name": "y", "screw_lead": "5 mm"}),
                       defaults={"encoder_counts": 4000}))
    assert [a.servo.blu_per_mm for a in sc.machine.axes] == pytest.approx([800.0, 800.0])


def test_the_thesis_encoder_gain_agrees_with_4000_counts_and_a_different_one_is_refused():
    ok = parse_doc(doc([LINE], defaults={"encoder_gain": "636.6198 BLU/rad", "encoder_counts": 4000}))
    assert ok.machine.axes[0].servo.encoder_gain == 636.6198           # the gain as written is kept
    with pytest.raises(ScenarioError, match=r"axis\[0\]\.encoder_counts = 4096.*encoder_gain.*636\.6198"):
        parse_doc(doc([LINE], defaults={"encoder_gain": "636.6198 BLU/rad", "encoder_counts": 4096}))


def test_blu_per_mm_and_screw_lead_must_agree():
    d = doc([LINE], axes=({"name": "x", "blu_per_mm": 800, "screw_lead": "5 mm"}, {"name": "y"}),
            defaults={"encoder_counts": 4000})
    assert parse_doc(d).machine.axes[0].servo.blu_per_mm == 800
    d["axis"][0]["blu_per_mm"] = 1000
    with pytest.raises(ScenarioError, match=r"axis\[0\]\.screw_lead = '5 mm'.*blu_per_mm.*800 BLU/mm"):
        parse_doc(d)


def test_missing_encoder_gain_is_still_named():
    with pytest.raises(ScenarioError, match=r"axis\[0\]\.encoder_gain = 'missing'"):
        parse_doc(doc([LINE], defaults={}))


def test_program_axis_maps_axes_and_two_axes_on_one_program_axis_are_refused():
    axes = ({"name": "a", "program_axis": "X", "blu_per_mm": 1000}, {"name": "b", "program_axis": "y", "blu_per_mm": 1000})
    sc = parse_doc(doc([{"kind": "gcode", "file": "gcode/part.ngc"}], axes=axes))
    assert sc.paths[0].axes == ("x", "y") and sc.program_axes == ("x", "y")
    with pytest.raises(ScenarioError, match=r"axis\[1\]\.program_axis = 'x'"):
        parse_doc(doc([LINE], axes=({"name": "x"}, {"name": "b", "program_axis": "x"})))
    with pytest.raises(ScenarioError, match=r"axis\[0\]\.program_axis = 'a': expected one of x, y, z"):
        parse_doc(doc([LINE], axes=({"name": "x", "program_axis": "a"}, {"name": "y"})))


# ----------------------------------------------------------------------------------- paths in mm

def test_a_line_in_mm_on_axes_of_different_blu_per_mm():
    p = parse_doc(doc([{"kind": "line", "start": ["0 mm", "1 mm"], "end": ["40 mm", "31 mm"],
                        "feed": "3000 mm/min"}], axes=mm_axes())).paths[0]
    assert isinstance(p, LinePath)
    assert p.start.tolist() == [0.0, 1000.0] and p.end.tolist() == [32000.0, 31000.0]
    # 50 mm at 50 mm/s take 1 s; the BLU path speed is the BLU length over that second.
    assert p.feed == pytest.approx(math.hypot(32000, 30000), rel=1e-12)
    fast = parse_doc(doc([{"kind": "line", "start": ["0 mm", "0 mm"], "end": ["40 mm", "30 mm"],
                           "axis_speed": "2400 mm/min"}], axes=mm_axes())).paths[0]
    # The fastest axis (x, 40 mm) at 40 mm/s: 1 s again.
    assert fast.feed == pytest.approx(math.hypot(32000, 30000), rel=1e-12)


def test_bare_numbers_stay_blu_and_mix_with_mm():
    p = parse_doc(doc([{"kind": "line", "start": [100, "1 mm"], "end": ["0.1 in", 0], "feed": 5000}],
                      axes=mm_axes())).paths[0]
    assert p.start.tolist() == [100.0, 1000.0]
    assert p.end[0] == pytest.approx(2.54 * 800) and p.feed == 5000.0


def test_a_circle_and_a_corner_in_mm_on_equal_axes_are_the_blu_paths():
    axes = mm_axes(1000, 1000)
    c = parse_doc(doc([{"kind": "circle", "center": ["1 mm", "2 mm"], "radius": "5 mm", "feed": "30 mm/s"}],
                      axes=axes)).paths[0]
    assert isinstance(c, CirclePath) and c.radius == 5000.0 and c.center.tolist() == [1000.0, 2000.0]
    assert c.frequency == pytest.approx(30 / (2 * math.pi * 5), rel=1e-12)          # f = v / (2π r)
    k = parse_doc(doc([{"kind": "corner", "increment": "0.533 mm", "legs": [4, 6, 4],
                        "start": ["1.066 mm", "1.066 mm"]}], axes=axes)).paths[0]
    ref = CornerPath(533, [4, 6, 4], [1066, 1066])
    assert isinstance(k, CornerPath)
    np.testing.assert_allclose(k.master_samples(0.016), ref.master_samples(0.016), rtol=1e-12)
    s = parse_doc(doc([{"kind": "corner", "speed": "2000 mm/min", "legs": [2, 2]}], axes=axes)).paths[0]
    assert s.increment == pytest.approx(2000 / 60 * 0.016 * 1000, rel=1e-12)


def test_a_circle_in_mm_on_axes_of_different_blu_per_mm_is_a_circle_on_the_part():
    p = parse_doc(doc([{"kind": "circle", "center": ["2 mm", "3000 BLU"], "radius": "10 mm", "feed": "600 mm/min",
                        "turns": 1}], axes=mm_axes())).paths[0]
    assert isinstance(p, ScaledPath)
    s = p.master_samples(0.016)
    # Back in mm axis by axis, every sample is 10 mm from the centre (2 mm, 3 mm).
    r = np.hypot(s[:, 0] / 800 - 2, s[:, 1] / 1000 - 3)
    np.testing.assert_allclose(r, 10.0, rtol=1e-12)
    # 600 mm/min round 2π·10 mm: 6.283 s, ceil(6.283/0.016) = 393 periods.
    assert len(s) == math.ceil(2 * math.pi * 10 / 10 / 0.016) + 1
    with pytest.raises(ScenarioError, match=r"path\[0\]\.feed = '1000 BLU/s'.*differ in blu_per_mm"):
        parse_doc(doc([{"kind": "circle", "radius": "10 mm", "feed": "1000 BLU/s"}], axes=mm_axes()))


def test_samples_with_a_unit():
    p = parse_doc(doc([{"kind": "samples", "unit": "mm", "samples": [[0, 0], [1, 2]]}], axes=mm_axes())).paths[0]
    assert p.samples.tolist() == [[0.0, 0.0], [800.0, 2000.0]]


def test_a_length_in_mm_without_a_blu_definition_is_refused_naming_the_fix():
    with pytest.raises(ScenarioError, match=r"path\[0\]\.radius = '20 mm'.*add blu_per_mm.*\[\[axis\]\]"):
        parse_doc(doc([{"kind": "circle", "radius": "20 mm", "frequency": "1 Hz"}]))
    with pytest.raises(ScenarioError, match=r"path\[0\]\.end\[0\] = '4 mm'.*blu_per_mm"):
        parse_doc(doc([{**LINE, "end": ["4 mm", 0]}]))
    with pytest.raises(ScenarioError, match=r"path\[0\]\.radius = '20 s'.*a length in BLU, mm or in"):
        parse_doc(doc([{"kind": "circle", "radius": "20 s", "frequency": "1 Hz"}], axes=mm_axes()))


# --------------------------------------------------------------------------------------- G-code

def test_gcode_takes_blu_per_mm_from_the_axes_one_per_axis():
    p = parse_doc(doc([{"kind": "gcode", "file": "gcode/part.ngc"}], axes=mm_axes())).paths[0]
    assert p.blu_per_mm == (800.0, 1000.0)
    s = sample(parse("G1 X10 Y10 F600"), master_period=0.016, blu_per_mm=(800, 1000))
    assert s.positions[-1].tolist() == [8000.0, 10000.0]
    one = sample(parse("G1 X10 Y10 F600"), master_period=0.016, blu_per_mm=1000)
    np.testing.assert_allclose(s.positions, one.positions * [0.8, 1.0], rtol=1e-15)


def test_gcode_blu_per_mm_on_the_path_and_the_axes():
    path = {"kind": "gcode", "file": "gcode/part.ngc", "blu_per_mm": 1000}
    assert parse_doc(doc([path], axes=mm_axes(1000, 1000))).paths[0].blu_per_mm == 1000
    with pytest.raises(ScenarioError, match=r"path\[0\]\.blu_per_mm = 1000.*x: 800"):
        parse_doc(doc([path], axes=mm_axes()))
    with pytest.raises(ScenarioError, match=r"path\[0\]\.blu_per_mm = 'missing'.*\[\[axis\]\] of x, y"):
        parse_doc(doc([{"kind": "gcode", "file": "gcode/part.ngc"}]))


POCKET = EXAMPLES / "gcode" / "pocket.ngc"


def test_a_program_with_z_is_refused_on_an_xy_machine_naming_ignore_axes():
    with pytest.raises(GcodeError, match=r"pocket.ngc:9:\d+: G1 = moves Z.*ignore_axes = \[\"Z\"\]"):
        parse_doc(doc([{"kind": "gcode", "file": "gcode/pocket.ngc"}], axes=mm_axes(1000, 1000)))


def test_ignore_axes_projects_z_out_and_states_what_was_dropped():
    for where in ("path", "machine"):
        path = {"kind": "gcode", "file": "gcode/pocket.ngc"}
        machine = {}
        (path if where == "path" else machine)["ignore_axes"] = ["Z"]
        p = parse_doc(doc([path], axes=mm_axes(1000, 1000), machine=machine)).paths[0]
        # pocket.ngc after its leading rapids: down 6, up 6, down 5.5, down 0.5, up 6 (by hand from the file).
        assert p.ignored_motion_mm == pytest.approx(24.0, abs=1e-12) and p.ignored_moves == 5
    s = p.samples(0.016)
    # A plunge is a pause: the samples of line 19 (N140 G1 Z-0.5 F200 from Z5: 5.5 mm at 3.33 mm/s, 1.65 s,
    # 103.1 master periods, so 104 feed steps) all stand at (17.5, 17.5) mm.
    at = s.positions[s.lines == 19]
    assert len(at) == math.ceil(5.5 / (200 / 60) / 0.016) and np.all(at == [17500.0, 17500.0])
    with pytest.raises(ScenarioError, match=r"path\[0\]\.ignore_axes = \['X'\]"):
        parse_doc(doc([{"kind": "gcode", "file": "gcode/pocket.ngc", "ignore_axes": ["X"]}], axes=mm_axes()))


def test_ignored_motion_of_an_arc_in_a_plane_with_the_ignored_axis():
    # A G18 half circle of r = 5 from X10 to X20 swings Z by 5 and back: 10 mm of Z; a helix of one turn
    # climbing 3 mm in G17 drops 3 mm.
    assert ignored_motion(parse("G1 X10 F600\nG18 G2 X20 I5 K0").moves, ("z",)) == (pytest.approx(10, rel=1e-5), 1)
    assert ignored_motion(parse("G17 G3 X0 Y0 Z3 I5 J0 F600").moves, ("z",)) == (pytest.approx(3.0, abs=1e-12), 1)
    p = GcodePath("G1 X5 F600\nG18 G2 X15 I5 K0\nG0 Z2", blu_per_mm=1000, ignore_axes=["z"])
    assert p.ignored_moves == 2 and p.ignored_motion_mm == pytest.approx(12, rel=1e-5)


# ------------------------------------------------------------------------------------ errors in µm

def _distance_brute(points, path):
    a, b = path[:-1], path[1:]
    d = b - a
    out = np.empty(len(points))
    for i, p in enumerate(points):
        den = np.einsum("ij,ij->i", d, d)
        u = np.clip(np.einsum("ij,ij->i", p - a, d) / np.where(den > 0, den, 1), 0, 1)
        out[i] = np.min(np.linalg.norm(a + u[:, None] * d - p, axis=1))
    return out


def test_errors_in_um_on_equal_axes_are_the_blu_errors_scaled():
    sc = parse_doc(doc([{"kind": "line", "start": [0, 0], "end": ["4 mm", "3 mm"], "feed": "2000 mm/min"}],
                       axes=mm_axes(1000, 1000)))
    run = contour_report(sc).results[0]
    d = run.to_dict()
    assert d["max_path_error_um"] == pytest.approx(d["max_path_error_blu"], rel=1e-12)
    assert d["rms_path_error_um"] == pytest.approx(d["rms_path_error_blu"], rel=1e-12)
    assert "max err [µm]" in contour_report(sc).table()


def test_errors_in_um_on_axes_of_different_blu_per_mm_are_measured_in_mm():
    sc = parse_doc(doc([{"kind": "line", "start": [0, 0], "end": ["4 mm", "3 mm"], "feed": "2000 mm/min"}],
                       axes=mm_axes(800, 2000)))
    run = contour_report(sc).results[0]
    k = np.array([800.0, 2000.0])
    brute = _distance_brute(run.position / k * 1000, run.slave_reference / k * 1000)
    np.testing.assert_allclose(run.path_error_um, brute, rtol=1e-9, atol=1e-9)
    on = ~run._beyond_end
    assert run.to_dict()["max_path_error_um"] == pytest.approx(float(np.max(brute[on])), rel=1e-9)
    # Not the BLU error scaled by either axis's factor: the nearest point on the part is another one.
    assert not np.allclose(run.path_error_um, run.path_error * 1000 / 800)
    assert not np.allclose(run.path_error_um, run.path_error * 1000 / 2000)


def test_no_um_without_a_blu_definition():
    run = contour_report(parse_doc(doc([LINE]))).results[0]
    d = run.to_dict()
    assert "max_path_error_um" not in d and d["warnings"] == [] and d["warning_count"] == 0
    assert "µm" not in contour_report(parse_doc(doc([LINE]))).table()


# --------------------------------------------------------------------------------- feed warnings

def _machine(k=1000):
    return parse_doc(doc([LINE], axes=mm_axes(k, k))).machine


# The thesis's axis at 1000 BLU/mm: 2000 rpm × 636.6198 BLU/rad = 133 333 BLU/s = 7999.99 mm/min; the current
# limit gives 10 A × 0.2967 N·m/A / 0.9636e-3 kg·m² × 636.6198 BLU/rad = 1 960 202 BLU/s² = 1960.2 mm/s².
VMAX = 2000 * math.pi / 30 * 636.6198
AMAX = 10 * 0.2967 / 0.9636e-3 * 636.6198


def test_a_feed_beyond_an_axis_speed_is_listed_with_its_line():
    m = _machine()
    # A 45° line at F12000: each axis at 12000/√2 = 8485 mm/min, beyond 8000; at F11000, 7778: within.
    w = [x for x in feed_warnings(GcodePath("G1 X1 Y1 F100\nG1 X101 Y101 F12000", blu_per_mm=1000), m)
         if x.kind == "speed"]
    assert [(x.line, x.axis) for x in w] == [(2, "x"), (2, "y")]
    assert w[0].asked == pytest.approx(12000 / 60 / math.sqrt(2) * 1000, rel=1e-12)
    assert w[0].limit == pytest.approx(VMAX, rel=1e-12)
    assert "line 2: G1 F12000 needs 8485.28 mm/min of axis x, beyond its top speed of 8000 mm/min" in str(w[0])
    assert not [x for x in feed_warnings(GcodePath("G1 X100 Y100 F11000", blu_per_mm=1000), m) if x.kind == "speed"]


def test_arc_acceleration_v2_over_r():
    m = _machine()
    # A full circle r = 1 mm at F3000 (50 mm/s): v²/r = 2500 mm/s² > 1960.2; r = 2 mm: 1250, within.
    p = GcodePath("G0 X1\nG3 X1 Y0 I-1 J0 F3000", blu_per_mm=1000, chord_policy="keep")
    w = [x for x in feed_warnings(p, m) if x.kind == "arc acceleration"]
    assert [(x.line, x.axis) for x in w] == [(2, "x"), (2, "y")]
    assert w[0].asked == pytest.approx(50.0**2 / 1.0 * 1000, rel=1e-9) and w[0].limit == pytest.approx(AMAX)
    p2 = GcodePath("G0 X2\nG3 X2 Y0 I-2 J0 F3000", blu_per_mm=1000, chord_policy="keep")
    assert not [x for x in feed_warnings(p2, m) if x.kind == "arc acceleration"]


def test_corner_acceleration_within_one_master_period():
    m = _machine()
    # A 90° corner at F1500 (25 mm/s): each axis changes by 25 mm/s in 16 ms, 1562.5 mm/s²: within.
    assert not feed_warnings(GcodePath("G1 X10 F1500\nY10", blu_per_mm=1000), m)
    # At F2400 (40 mm/s): 2500 mm/s², from rest at line 1 (x), at the corner at line 2 (x and y) and the
    # stop at the end of line 2 (y).
    w = feed_warnings(GcodePath("G1 X10 F2400\nY10", blu_per_mm=1000), m)
    assert [(x.line, x.axis, x.kind) for x in w] == [
        (1, "x", "corner acceleration"), (2, "x", "corner acceleration"), (2, "y", "corner acceleration"),
        (2, "y", "stop acceleration")]
    assert all(x.asked == pytest.approx(40 / 0.016 * 1000, rel=1e-12) for x in w)


def test_warnings_reach_to_dict_and_the_table():
    rep = contour_report(EXAMPLES / "ubc-gcode.toml")
    corner = rep.results[0]
    d = corner.to_dict()
    # The thesis's 500 rpm corner reverses y by 2 × 533 BLU per 16 ms in one period: 4.16e6 BLU/s² > 1.96e6
    # (the corner saturates the current in Table 4.1's runs).
    assert d["warning_count"] == len(d["warnings"]) > 0 and any(w.startswith("line 11: G1") for w in d["warnings"])
    assert "warning: corner program:" in rep.table()
    assert round(d["max_path_error_blu"]) == 510 and "max_path_error_um" not in d      # the thesis's number, no BLU/mm
    assert d["ignored_motion_mm"] == 0.0 and d["ignored_moves"] == 0


def test_program_tolerance_is_reported_when_the_program_carries_one():
    class Tolerant(Program):
        path_tolerance = 0.05           # mm, as the interpreter's G64 P0.05 would give

    prog = Tolerant(parse("G1 X4 Y3 F600").moves)
    sc = parse_doc(doc([LINE], axes=mm_axes(1000, 1000)))
    run = sc.machine.run(GcodePath(prog, blu_per_mm=1000), preset("velocity_spline"))
    d = run.to_dict()
    assert d["program_tolerance_um"] == pytest.approx(50.0) and d["max_path_error_um"] >= 0


# ----------------------------------------------------------------------------------------- examples

@pytest.mark.parametrize("name", ["mm-machine.toml", "gcode-ignore-z.toml"])
def test_the_examples_run(name):
    rep = contour_report(EXAMPLES / name)
    assert all(r.ok for r in rep.results)
    for r in rep.results:
        d = r.to_dict()
        assert d["max_path_error_um"] > 0
    if name == "gcode-ignore-z.toml":
        assert d["ignored_motion_mm"] == pytest.approx(24.0) and d["ignored_moves"] == 5


def test_arc_peaks_against_a_dense_sampling_of_the_arc():
    # The largest tangent and normal components over an arc (closed form in feed_check) against finite
    # differences of 20 001 points of the arc itself; helices in every plane, both directions.
    from axislab.contour.feed_check import _geometry

    rng = np.random.default_rng(7)
    lines = ["G1 X1 Y2 Z3 F600"]
    for _ in range(40):
        g, d = rng.choice(["G17", "G18", "G19"]), rng.choice([2, 3])
        x, y, z = rng.uniform(-20, 20, 3)
        lines.append(f"{g} G{d} X{x:.3f} Y{y:.3f} Z{z:.3f} R{rng.choice([-1, 1]) * 40}")
    moves = [m for m in parse("\n".join(lines)).moves if m.kind == "arc"]
    T0, T1, peak_speed, peak_normal, plane, radius = _geometry(moves)
    for i, m in enumerate(moves):
        p = m.points(np.linspace(0, 1, 20001))
        d1 = np.diff(p, axis=0)
        t = d1 / np.linalg.norm(d1, axis=1)[:, None]
        np.testing.assert_allclose(T0[i], t[0], atol=1e-3)
        np.testing.assert_allclose(T1[i], t[-1], atol=1e-3)
        np.testing.assert_allclose(peak_speed[i], np.max(np.abs(t), axis=0), atol=1e-3)
        a, b, n = {"G17": (0, 1, 2), "G18": (2, 0, 1), "G19": (1, 2, 0)}[m.plane]
        c = np.asarray(m.centre)
        radial = p[:, [a, b]] - c[[a, b]]
        u = radial / np.linalg.norm(radial, axis=1)[:, None]
        assert peak_normal[i][a] == pytest.approx(np.max(np.abs(u[:, 0])), abs=1e-6)
        assert peak_normal[i][b] == pytest.approx(np.max(np.abs(u[:, 1])), abs=1e-6)
        assert radius[i] == pytest.approx(m.radius, rel=1e-9)
