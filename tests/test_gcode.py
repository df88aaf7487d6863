"""The RS-274 subset reader (axislab.contour.gcode) and its master samples (gcode_sample)."""

import dataclasses
import math
import pathlib
import re
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from axislab.contour.gcode import GcodeError, GcodeMove, Program, parse, read
from axislab.contour.gcode_sample import GcodePath, GcodeWarning, sample
from axislab.contour.machine import Machine, MachineAxis
from axislab.contour.paths import CirclePath, CornerPath, LinePath
from axislab.contour.controllers import preset
from axislab.exceptions import InputError

# Arcs at feeds too coarse for the chord tolerance warn (GcodeWarning); the tests that check it say so.
pytestmark = pytest.mark.filterwarnings("ignore::axislab.contour.gcode_sample.GcodeWarning")

GCODE = pathlib.Path(__file__).resolve().parent.parent / "examples" / "gcode"
DT = 0.016


def S(text, **kw):
    kw.setdefault("master_period", DT)
    kw.setdefault("blu_per_mm", 1000.0)
    return sample(parse(text), **kw)


def ends(text):
    return [m.end for m in parse(text).moves]


# ---------------------------------------------------------------------------------------------- words

def test_linear_words_rapid_feed_and_modal_motion():
    p = parse("G0 X1 Y2\nG1 X3 F600\nY4\nG00 X0\nG01 Z1 F300\nX1")
    assert [m.code for m in p.moves] == ["G0", "G1", "G1", "G0", "G1", "G1"]
    assert [m.end for m in p.moves] == [(1, 2, 0), (3, 2, 0), (3, 4, 0), (0, 4, 0), (0, 4, 1), (1, 4, 1)]
    assert [m.feed for m in p.moves] == [None, 600, 600, None, 300, 300]   # F is modal, G0 has none
    assert [m.rapid for m in p.moves] == [True, False, False, True, False, False]
    assert [m.line for m in p.moves] == [1, 2, 3, 4, 5, 6]


def test_case_whitespace_comments_line_numbers_percent_and_blank_lines():
    text = "%\n\n  n10 g1 x1 f100 (a comment) ; another\n(only a comment)\nN20G1Y2\n\t;\nN30 X 1 0\n%\nG41 junk after %"
    p = parse(text)
    assert [m.end for m in p.moves] == [(1, 0, 0), (1, 2, 0), (10, 2, 0)]   # spaces inside a number are ignored
    assert [m.number for m in p.moves] == [10, 20, 30]
    assert [m.line for m in p.moves] == [3, 5, 7]


def test_m2_and_m30_end_the_program_and_nothing_after_is_read():
    for m in ("M2", "M30", "M02"):
        p = parse(f"G1 X1 F100\nX2 {m}\nG41 not even G-code")
        assert [mv.end[0] for mv in p.moves] == [1, 2]


def test_g1_decimal_code_and_g2_g3_directions():
    assert parse("G1.0 X1 F1").moves[0].code == "G1"
    # From the top of a circle about the origin, G2 goes towards +x (clockwise seen from +z), G3 towards -x.
    cw = S("G0 Y5\nG2 X5 Y0 I0 J-5 F600").positions
    ccw = S("G0 Y5\nG3 X-5 Y0 I0 J-5 F600").positions
    assert cw[1, 0] > 0 and ccw[1, 0] < 0
    assert parse("G0 Y5\nG2 X5 Y0 I0 J-5 F600").moves[-1].sweep == pytest.approx(-math.pi / 2)
    assert parse("G0 Y5\nG3 X5 Y0 I0 J-5 F600").moves[-1].sweep == pytest.approx(3 * math.pi / 2)


def test_full_circle_with_ijk_and_no_end_point():
    m = parse("G0 X5\nG3 I-5 F600").moves[-1]
    assert m.kind == "arc" and m.end == m.start and m.sweep == pytest.approx(2 * math.pi)
    assert m.length == pytest.approx(10 * math.pi)


def test_g20_and_g21_give_the_same_samples():
    mm = S("G21 G1 X25.4 Y-12.7 F254\nG2 X50.8 Y-12.7 I12.7 J0\nG0 X0 Y0")
    inch = S("G20\nG1 X1 Y-0.5 F10\nG2 X2 Y-0.5 I0.5 J0\nG0 X0 Y0")
    np.testing.assert_allclose(inch.positions, mm.positions, atol=1e-9)
    # The feed is kept in mm/min across a change of units: G21 after an F in inches does not rescale it.
    assert parse("G20\nF10\nG21 G1 X1").moves[0].feed == pytest.approx(254.0)
    # LinuxCNC executes F before G20/G21 on the same line, so this F10 is still in mm.
    assert parse("G20 F10\nG21 G1 X1").moves[0].feed == pytest.approx(10.0)


def test_g90_and_g91_give_the_same_path():
    absolute = S("G90 G1 X10 Y0 F1200\nX10 Y5\nG3 X5 Y10 I-5 J0\nG1 X0 Y0")
    incremental = S("G91 G1 X10 Y0 F1200\nX0 Y5\nG3 X-5 Y5 I-5 J0\nG1 X-5 Y-10")
    np.testing.assert_allclose(incremental.positions, absolute.positions, atol=1e-9)
    # Switching inside a program: the distance mode is modal and applies from its own line on.
    assert ends("G1 X1 F1\nG91 X1\nX1\nG90 X0") == [(1, 0, 0), (2, 0, 0), (3, 0, 0), (0, 0, 0)]


def test_r_and_ijk_arcs_give_the_same_samples():
    for r_prog, ijk_prog in [
        ("G0 X5\nG3 X0 Y5 R5 F900", "G0 X5\nG3 X0 Y5 I-5 J0 F900"),              # quarter, short arc
        ("G0 X5\nG2 X0 Y5 R-5 F900", "G0 X5\nG2 X0 Y5 I-5 J0 F900"),             # three quarters: R < 0
        ("G0 X5\nG3 X0 Y5 R-5 F900", "G0 X5\nG3 X0 Y5 I0 J5 F900"),              # three quarters: R < 0
        ("G0 X-1\nG2 X1 R1 F900", "G0 X-1\nG2 X1 I1 J0 F900"),                   # semicircle
    ]:
        a, b = S(r_prog), S(ijk_prog)
        np.testing.assert_allclose(a.positions, b.positions, atol=1e-6)


def test_the_long_arc_r_turns_more_than_half_a_circle():
    short = parse("G0 X5\nG3 X0 Y5 R5 F900").moves[-1]
    long_ = parse("G0 X5\nG3 X0 Y5 R-5 F900").moves[-1]
    assert short.sweep == pytest.approx(math.pi / 2) and short.centre[:2] == pytest.approx((0, 0))
    assert long_.sweep == pytest.approx(3 * math.pi / 2) and long_.centre[:2] == pytest.approx((5, 5))


def test_planes_g18_and_g19_map_to_the_right_axes():
    # G18: arc in Z-X, offsets I (x) and K (z); G2 is clockwise seen from +y: from +x it turns towards +z.
    s = S("G18 G0 X5\nG2 X0 Z5 I-5 K0 F600", axes=("x", "y", "z")).positions
    assert np.all(s[:, 1] == 0) and s[1, 2] > 0
    np.testing.assert_allclose(np.hypot(s[:, 0], s[:, 2]), 5000, rtol=1e-12)
    # G19: arc in Y-Z, offsets J (y) and K (z); G2 seen from +x: from +z it turns towards +y.
    s = S("G19 G0 Z5\nG2 Y5 Z0 J0 K-5 F600", axes=("x", "y", "z")).positions
    assert np.all(s[:, 0] == 0) and s[1, 1] > 0
    np.testing.assert_allclose(np.hypot(s[:, 1], s[:, 2]), 5000, rtol=1e-12)
    # The same arc in G17, G18, G19 is the same circle in the plane's axes.
    xy = S("G17 G0 X5\nG3 X0 Y5 I-5 J0 F600", axes=("x", "y")).positions
    zx = S("G18 G0 Z5\nG3 Z0 X5 K-5 I0 F600", axes=("z", "x")).positions
    yz = S("G19 G0 Y5\nG3 Y0 Z5 J-5 K0 F600", axes=("y", "z")).positions
    np.testing.assert_allclose(zx, xy, atol=1e-9)
    np.testing.assert_allclose(yz, xy, atol=1e-9)


def test_helix_moves_the_normal_axis_linearly():
    s = S("G0 X5\nG3 I-5 Z2 F600", axes=("x", "y", "z"))
    z = s.positions[:, 2]
    assert z[-1] == pytest.approx(2000) and np.all(np.diff(z) > 0)
    np.testing.assert_allclose(np.hypot(s.positions[:, 0], s.positions[:, 1]), 5000, rtol=1e-12)


def test_radii_within_the_tolerance_are_blended_to_the_end_point():
    # 0.0015 mm on r = 1 (< 0.002 mm) and 0.005 mm on r = 10 (< 0.1 %) are accepted; the end is exact.
    for text, end in [("G0 X1\nG3 X0 Y1.0015 I-1 J0 F60", (0, 1.0015)),
                      ("G0 X10\nG3 X0 Y10.005 I-10 J0 F600", (0, 10.005))]:
        s = S(text, chord_policy="keep")
        assert s.positions[-1] / 1000 == pytest.approx(end)


# -------------------------------------------------------------------------------------------- samples

def test_consecutive_samples_are_one_feed_step_apart_except_at_move_ends():
    text = "G1 X10.3 F1500\nY7.7\nX0 Y0"
    p, s = parse(text), S(text)
    step = 1500 / 60 * DT * 1000                     # BLU per master period
    d = np.linalg.norm(np.diff(s.positions, axis=0), axis=1)
    last = np.r_[s.lines[1:-1] != s.lines[2:], True]   # the step that ends each move
    np.testing.assert_allclose(d[~last], step, rtol=1e-12)
    assert np.all(d[last] <= step * (1 + 1e-12))
    # Corners are samples: the polyline has exactly the programmed length.
    assert d.sum() == pytest.approx(p.length * 1000, rel=1e-12) == pytest.approx(s.length * 1000)
    for m in p.moves:
        assert np.min(np.linalg.norm(s.positions - np.array(m.end[:2]) * 1000, axis=1)) < 1e-9


def test_even_steps_reproduce_linepath():
    lp = LinePath([0, 0], [4000, 4000], 4333.0 * math.sqrt(2))
    feed = 4333.0 * math.sqrt(2) / 1000 * 60                 # mm/min at 1000 BLU/mm
    gp = S(f"G1 X4 Y4 F{feed!r}", steps="even")
    np.testing.assert_allclose(gp.positions, lp.master_samples(DT), atol=1e-9)
    d = np.linalg.norm(np.diff(gp.positions, axis=0), axis=1)
    assert np.ptp(d) < 1e-9 and d.max() <= feed / 60 * DT * 1000


def test_arc_samples_lie_on_the_circle_and_chords_keep_the_tolerance():
    text = "G0 X7 Y3\nG2 X3 Y-1 I-4 J0 F3000\nG3 X3 Y-1 I0 J4"           # a quarter, then a full circle
    s = S(text, chord_tolerance=0.0005)
    p = parse(text)
    for m in p.moves[1:]:
        pts = s.positions[s.lines == m.line] / 1000
        c = np.array(m.centre[:2])
        np.testing.assert_allclose(np.linalg.norm(pts - c, axis=1), 4, atol=1e-9)
        chain = np.vstack([np.array(m.start[:2]), pts])
        mid = 0.5 * (chain[1:] + chain[:-1])
        sagitta = 4 - np.linalg.norm(mid - c, axis=1)
        assert sagitta.max() <= 0.0005 * (1 + 1e-9)
    assert s.max_sagitta <= 0.0005 * (1 + 1e-9)
    assert len(s.slowed) == 2                          # 0.8 mm per period on r = 4 is too coarse


def test_chord_policies():
    text = "G0 X5\nG3 I-5 F3000"
    with pytest.warns(GcodeWarning, match=r"<program>:2:1: G3 slowed from F3000 to F\d"):
        slow = S(text)
    line, programmed, used = slow.slowed[0]
    assert line == 2 and programmed == 3000 and used < 3000
    assert slow.max_sagitta == pytest.approx(0.001, rel=1e-6)
    step = used / 60 * DT * 1000
    d = np.linalg.norm(np.diff(slow.positions, axis=0), axis=1)
    np.testing.assert_allclose(d[:-1], 2 * 5000 * math.sin(step / 5000 / 2), rtol=1e-9)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        keep = S(text, chord_policy="keep")
    r, dtheta = 5.0, 3000 / 60 * DT / 5.0
    assert keep.max_sagitta == pytest.approx(r * (1 - math.cos(dtheta / 2)), rel=1e-9)
    assert keep.slowed == () and len(keep.positions) < len(slow.positions)
    with pytest.raises(GcodeError, match=r"<program>:2:1: G3 = sagitta .* mm per master period at F3000: "
                                         r"expected a sagitta <= chord_tolerance = 0\.001 mm"):
        S(text, chord_policy="raise")
    # A fine enough feed needs no policy at all.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert S("G0 X5\nG3 I-5 F100").slowed == ()


def test_the_corner_program_reproduces_cornerpath():
    s = sample(read(GCODE / "corner.ngc"), master_period=DT, blu_per_mm=533)
    expected = CornerPath(533, [4, 6, 4], [1066, 1066]).master_samples(DT)
    assert s.positions.shape == expected.shape
    np.testing.assert_allclose(s.positions, expected, rtol=0, atol=1e-6)
    assert s.lines.tolist() == [10] * 5 + [11] * 6 + [12] * 4
    np.testing.assert_allclose(s.times, np.arange(15) * DT)


def test_the_circle_program_reproduces_circlepath_at_the_programmed_feed():
    s = sample(read(GCODE / "circle.ngc"), master_period=DT, blu_per_mm=1000, chord_policy="keep")
    np.testing.assert_allclose(s.positions, CirclePath([0, 0], 5000, 3.0).master_samples(DT), atol=0.01)
    assert s.max_sagitta == pytest.approx(0.0567, abs=1e-4)


def test_part_program_has_sharp_and_shallow_corners_and_small_arcs():
    p = read(GCODE / "part.ngc")
    lines = [m for m in p.moves if m.kind == "line" and not m.rapid]
    angles = []
    for a, b in zip(p.moves, p.moves[1:]):
        if a.kind == b.kind == "line" and not a.rapid and not b.rapid:
            u, w = np.subtract(a.end, a.start), np.subtract(b.end, b.start)
            angles.append(math.degrees(math.acos(np.dot(u, w) / np.linalg.norm(u) / np.linalg.norm(w))))
    assert any(abs(x - 90) < 1e-6 for x in angles)
    assert sum(abs(x - 10) < 0.01 for x in angles) >= 5          # 170 degree corners: 10 degree turns
    arcs = [m for m in p.moves if m.kind == "arc"]
    assert len(arcs) >= 4 and all(m.radius == pytest.approx(2) for m in arcs)
    assert {m.direction for m in arcs} == {"cw", "ccw"} and lines
    with warnings.catch_warnings():
        warnings.simplefilter("error")                       # its arcs keep the default tolerance
        s = sample(p, master_period=DT, blu_per_mm=1000)
    assert s.max_sagitta <= 0.001 and s.positions[0].tolist() == [2000, 0]


def test_rapids_and_leading_rapids():
    text = "G0 X1\nG1 X2 F600\nG0 X10\nG1 X11 F1200"
    s = S(text)
    assert s.positions[0, 0] == 1000                         # the opening G0 only places the start
    d = np.linalg.norm(np.diff(s.positions, axis=0), axis=1)
    assert d[s.lines[1:] == 3].max() == pytest.approx(1200 / 60 * DT * 1000)   # G0 at the fastest F
    fast = S(text, rapid_feed=6000)
    assert d[s.lines[1:] == 3].size > np.sum(fast.lines[1:] == 3)
    assert S(text, leading_rapids="sample").positions[0, 0] == 0
    assert S("G0 X5\nG0 Y5").positions.tolist() == [[5000, 5000]]   # nothing but positioning
    with pytest.raises(GcodeError, match=r"<program>:1:1: G0 = rapid without a feed: expected a rapid_feed or max_feed"):
        S("G0 X5\nG0 Y5", leading_rapids="sample")


def test_feed_override():
    a, b = S("G1 X10 F600", feed_override=2.0), S("G1 X10 F1200")
    np.testing.assert_allclose(a.positions, b.positions)


def test_moves_in_axes_the_machine_lacks_are_errors():
    with pytest.raises(GcodeError, match=r"<program>:2:1: G1 = moves Z: expected moves in the axes x y only"):
        S("G1 X1 F100\nG1 Z-1")
    with pytest.raises(GcodeError, match=r"<program>:1:1: G2 = moves Y"):
        S("G2 X2 I1 F100", axes=("x",))
    assert S("G0 Z5\nG0 X1\nG1 X2 F100").positions[0, 0] == 1000   # positioning rapids may move z


def test_sample_argument_errors():
    p = parse("G1 X1 F100")
    for kw, key in [({"master_period": 0}, "master_period"), ({"blu_per_mm": -1}, "blu_per_mm"),
                    ({"chord_tolerance": 0}, "chord_tolerance"), ({"axes": ("x", "x")}, "axes"),
                    ({"axes": ("x", "w")}, "axes"), ({"chord_policy": "fast"}, "chord_policy"),
                    ({"steps": "big"}, "steps"), ({"leading_rapids": "skip"}, "leading_rapids"),
                    ({"feed_override": 0}, "feed_override"), ({"rapid_feed": -5}, "rapid_feed")]:
        args = {"master_period": DT, "blu_per_mm": 1000, **kw}
        with pytest.raises(InputError) as e:
            sample(p, **args)
        assert e.value.key == key
    with pytest.raises(InputError, match="a Program"):
        sample("G1 X1", master_period=DT, blu_per_mm=1)


def test_sample_lines_trace_back_to_the_program():
    path = GcodePath("G1 X1 F60\n\nG1 Y1", blu_per_mm=1000)
    s = path.samples(DT)
    assert set(s.lines.tolist()) == {1, 3} and path.line_at(DT, 0) == 1 and path.line_at(DT, -1) == 3


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.booleans(), st.floats(-50, 50), st.floats(-50, 50), st.sampled_from([60, 600, 2500])),
                min_size=1, max_size=8),
       st.sampled_from(["feed", "even"]))
def test_random_g1_programs_end_at_the_programmed_point(moves, steps):
    lines, pos = [], np.zeros(2)
    for incremental, x, y, f in moves:
        lines.append(f"{'G91' if incremental else 'G90'} G1 X{x:.4f} Y{y:.4f} F{f}")
        delta = np.array([round(x, 4), round(y, 4)])
        pos = pos + delta if incremental else delta
    s = S("\n".join(lines), steps=steps)
    np.testing.assert_allclose(s.positions[-1], pos * 1000, atol=1e-6)
    np.testing.assert_allclose(s.positions[0], 0)
    d = np.linalg.norm(np.diff(s.positions, axis=0), axis=1)
    # A remainder of a micro-step is merged into the last full step rather than left as its own sample.
    assert np.all(d <= max(f for *_, f in moves) / 60 * DT * 1000 * (1 + 1e-6))


# --------------------------------------------------------------------------------------------- errors

ERRORS = [
    # (program, line, column, word, what is expected)
    # Words LinuxCNC has and axislab refuses say so; the old subset's refusals (G43, G91.1, S, T, M3) now run.
    ("G1 X1 F100\nG41 X2", 2, 1, "G41", "cutter radius compensation: not supported by axislab (LinuxCNC supports"),
    ("G1 X1 F100\n  g96 S100 Z1", 2, 3, "G96", "not supported by axislab (LinuxCNC supports it: constant surface"),
    ("G5 X1 I1 J1 P1 Q1", 1, 1, "G5", "not supported by axislab (LinuxCNC supports it: cubic spline G5)"),
    ("G1 X1 F100 E1000", 1, 12, "E1000", "not supported by axislab (LinuxCNC supports it)"),
    ("G1 X1 A90 F100", 1, 7, "A90", "the A axis: not supported by axislab (LinuxCNC supports it)"),
    ("G12 X1", 1, 1, "G12", "not a G code (LinuxCNC does not support it either)"),
    ("M3 M72", 1, 4, "M72", "not supported by axislab (LinuxCNC supports it: restoring the modal state M72)"),
    ("M123", 1, 1, "M123", "user-defined M code"),
    ("M1000", 1, 1, "M1000", "not an M code (LinuxCNC does not support it either)"),
    ("G1 X1.2.3 F100", 1, 4, "X1.2.3", "malformed number: expected a number such as 1"),
    ("G1 X- F100", 1, 4, "X-", "malformed number"),
    ("G1 X Y1 F100", 1, 4, "X", "missing number"),
    ("G1 X#1 Y[1+2", 1, 9, "[1+2", "expression never closed"),
    ("G1 X1 [1+2] F100", 1, 7, "[", "not a word: expected a word: a letter followed by a number"),
    ("G1 X1 F100 /", 1, 12, "/", "not a word"),
    ("G1 X1 F100\nG1 X2 X3", 2, 7, "X3", "second X word on the line: expected one X word per line"),
    ("G1 G2 X1 F100", 1, 4, "G2", "second motion code on the line (after G1): expected at most one motion code"),
    ("G20 G21", 1, 5, "G21", "second units code"),
    ("G1 N10 X1", 1, 4, "N10", "line number after other words: expected N only as the first word"),
    ("N1.5 G1", 1, 1, "N1.5", "not a whole number"),
    ("G1 X1 (open comment", 1, 7, "(", "comment never closed: expected a ) on the same line"),
    ("G1 X1 (a (nested) one)", 1, 10, "(", "comment inside a comment"),
    ("G1 X1 F1 )", 1, 10, ")", "no comment to close"),
    ("G1 X1 F100 %", 1, 12, "%", "not alone on its line"),
    ("G1 X1 F100\n%", 2, 1, "%", "closing % without an opening one"),
    ("%\nG1 X1 F100", 1, 1, "%", "program opened with % but never closed: expected a closing % line"),
    ("G1 X1", 1, 1, "G1", "G1 move at feed 0: expected an F word > 0 on this line or before"),
    ("G1 X1 F0", 1, 1, "G1", "G1 move at feed 0"),
    ("G1 X1 F100\nF0\nX2", 3, 1, "X2", "G1 move at feed 0"),
    ("G3 X1 Y1 I1", 1, 1, "G3", "G3 move at feed 0"),
    ("G1 F-5 X1", 1, 4, "F-5", "negative feed: expected a feed F >= 0"),
    ("X1 Y2", 1, 1, "X1", "coordinates without a motion mode: expected G0, G1, G2 or G3 on this line or before"),
    ("G1 X1 I2 F100", 1, 7, "I2", "I word with no G2 G3 G10 or G87 to use it"),
    ("G0 X1\nG2 X1 Y2 F100", 2, 1, "G2", "arc without a centre: expected centre offsets I J or a radius R"),
    ("G2 X1 Y1 I1 K1 F100", 1, 13, "K1", "not an offset in the G17 plane: expected the centre offsets I J in G17"),
    ("G18 G2 X1 Z1 J1 F100", 1, 14, "J1", "expected the centre offsets I K in G18"),
    ("G2 X2 R1 I1 F100", 1, 7, "R1", "radius and centre offsets together: expected either R or I J"),
    ("G0 X5\nG2 X5 Y0 R5 F100", 2, 10, "R5", "R-form full circle (end point = start point): expected centre offsets"),
    ("G2 R5 F100", 1, 4, "R5", "R-form full circle"),
    ("G2 X10 R2 F100", 1, 8, "R2", "radius smaller than half the chord (5 mm): expected |R| >= 5"),
    ("G2 X2 R0 F100", 1, 7, "R0", "zero radius"),
    ("G2 X1 Y0 I0 J0 F100", 1, 1, "G2", "zero radius (centre at the start or end point)"),
    # LinuxCNC's tolerance (interp_arc.cc): 0.0283 mm outright, up to 2.83 mm within 0.1 % of the radius.
    ("G0 X1\nG3 X0 Y1.03 I-1 J0 F60", 2, 1, "G3",
     "radius 1 mm at the start, 1.03 mm at the end: expected start and end radii within 0.02828 mm or 0.1 %"),
    ("G0 X10\nN7 G3 X0 Y10.03 I-10 J0 F60", 2, 4, "G3", "radius 10 mm at the start, 10.03 mm at the end"),
    ("G1 X1 F100\nY1\nG3 X0 Y1 I-0.5 J0.5 F100\nX1 Y1 I1 J0.1", 4, 1, "X1", "radius"),
]


@pytest.mark.parametrize("text, line, col, word, expected", ERRORS)
def test_errors_name_source_line_column_and_what_was_expected(text, line, col, word, expected):
    with pytest.raises(GcodeError) as e:
        parse(text, source="part.ngc")
    msg = str(e.value)
    assert msg.startswith(f"part.ngc:{line}:{col}: {word} = "), msg
    assert expected in msg, msg
    assert ": expected " in msg
    assert (e.value.line, e.value.column, e.value.word) == (line, col, word)
    assert isinstance(e.value, InputError) and isinstance(e.value, ValueError)


def test_a_bad_line_anywhere_means_nothing_is_returned():
    good = "G1 X1 F100\n" * 50
    for bad in ("G41", "X1.2.3", "Q5", "G12"):
        with pytest.raises(GcodeError, match=r"^<program>:51:1: "):
            parse(good + bad + "\n" + good)


def test_read_names_the_file_and_rejects_missing_files(tmp_path):
    f = tmp_path / "bad.ngc"
    f.write_text("G1 X1 F100\n\nG1 X2 G42\n")
    with pytest.raises(GcodeError, match=re.escape(f"{f}:3:7: G42 = cutter radius compensation: not supported")):
        read(f)
    with pytest.raises(InputError, match="existing G-code file"):
        read(tmp_path / "missing.ngc")
    with pytest.raises(InputError):
        parse(b"G1 X1")


def test_examples_parse():
    for name in ("corner.ngc", "circle.ngc", "part.ngc"):
        p = read(GCODE / name)
        assert isinstance(p, Program) and p.moves and all(isinstance(m, GcodeMove) for m in p.moves)


# -------------------------------------------------------------------------------------- on the machine

@pytest.fixture(scope="module")
def two_axes(thesis_axis, thesis_filter):
    y = dataclasses.replace(thesis_axis, name="y")
    return Machine([MachineAxis(thesis_axis, thesis_filter), MachineAxis(y, thesis_filter)],
                   master_period=DT, slave_period=0.5e-3)


def test_gcodepath_runs_the_corner_like_cornerpath(two_axes):
    g = GcodePath.from_file(GCODE / "corner.ngc", blu_per_mm=533)
    c = CornerPath(533, [4, 6, 4], [1066, 1066])
    assert g.name == "corner.ngc" and g.n_axes == 2
    assert g.nominal_speed(DT) == pytest.approx(c.nominal_speed(DT), rel=1e-9)
    for kind in ("simple_servo", "velocity_spline"):
        rg, rc = two_axes.run(g, preset(kind)), two_axes.run(c, preset(kind))
        assert rg.status == rc.status == "ok"
        assert rg.traverse_time == rc.traverse_time
        assert rg.max_path_error == pytest.approx(rc.max_path_error, abs=1e-6)


def test_gcodepath_runs_the_part_program(two_axes):
    g = GcodePath.from_file(GCODE / "part.ngc", blu_per_mm=1000)
    r = two_axes.run(g, preset("velocity_spline"))
    assert r.status == "ok"
    assert r.traverse_time == pytest.approx((len(g.master_samples(DT)) - 1) * DT, rel=0.05)


def test_gcodepath_checks_at_construction():
    with pytest.raises(GcodeError, match="moves Z"):
        GcodePath("G1 X1 Z1 F100", blu_per_mm=1000)
    with pytest.raises(GcodeError, match="<program>:2:1: G41"):
        GcodePath("G1 X1 F100\nG41", blu_per_mm=1000)
    with pytest.raises(InputError, match="path.blu_per_mm"):
        GcodePath("G1 X1 F100", blu_per_mm=0)
    with pytest.raises(InputError, match="path.chord_policy"):
        GcodePath("G1 X1 F100", blu_per_mm=1, chord_policy="maybe")
    with pytest.raises(InputError, match="a Program"):
        GcodePath(42, blu_per_mm=1)
    three = GcodePath("G1 X1 Z1 F100", blu_per_mm=1000, axes=("X", "Y", "Z"))
    assert three.axes == ("x", "y", "z") and three.master_samples(DT).shape[1] == 3


def test_gcode_scenario_reproduces_the_corner_experiment(capsys):
    # examples/ubc-gcode.toml: corner.ngc at 533 BLU/mm is Table 4.1's corner (docs/contour.md).
    import json

    from axislab.cli import main

    scenario = pathlib.Path(__file__).resolve().parent.parent / "examples" / "ubc-gcode.toml"
    assert main(["contour", str(scenario), "--json"]) == 0
    runs = {(r["path"], r["controller"]): r for r in json.loads(capsys.readouterr().out)["results"]}
    simple = runs[("corner program", "simple servo")]
    assert simple["traverse_time_s"] == pytest.approx(0.224)
    assert simple["max_path_error_blu"] == pytest.approx(510.0, abs=0.5)
    assert runs[("part program", "velocity spline")]["status"] == "ok"


@pytest.mark.parametrize("text", ["(only a comment)\n", "G0 X1 Y1\n", "G1 X0 Y0 F100\n"])
def test_a_program_that_moves_nothing_is_refused(text):
    # It would otherwise run as an empty path and report "ok" (issue 12's report).
    with pytest.raises(InputError, match="no move of non-zero length"):
        GcodePath(text, blu_per_mm=533)
