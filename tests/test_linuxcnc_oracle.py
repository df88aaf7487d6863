"""axislab's G-code reader against LinuxCNC's own interpreter (issue 12, item 2).

Every ``.ngc`` file the LinuxCNC packages install and every example program of the project is read
by LinuxCNC (``tests/linuxcnc_oracle.py``: the ``gcode`` module at full precision, ``rs274 -g`` for
stops and as a cross-check) and by axislab, and classified: ``agree`` (the same motions, move by move,
within 1e-6 mm, or rs274's printed precision where only rs274 could read it), ``refused`` (axislab
raises an InputError: a feature it does not read yet), ``linuxcnc_error`` (LinuxCNC itself refuses
it here: no INI file, subroutine path, tool table or remap), ``disagree`` or ``crash`` (an exception
that is not an InputError). A test fails on ``disagree`` and ``crash``, naming the file and the first
differing motion with its lines on both sides. ``python tools/linuxcnc_tally.py`` prints the tally.
"""

import importlib.util
import os
import pathlib
import sys

import pytest

from axislab.contour.gcode import parse

ROOT = pathlib.Path(__file__).resolve().parent.parent


def _load_helpers():
    # pytest runs with --import-mode=importlib, so tests/ is not on sys.path: load the helpers by file.
    if "linuxcnc_oracle" not in sys.modules:
        spec = importlib.util.spec_from_file_location("linuxcnc_oracle", ROOT / "tests" / "linuxcnc_oracle.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules[spec.name] = module
        spec.loader.exec_module(module)
    return sys.modules["linuxcnc_oracle"]


lo = _load_helpers()
EXAMPLES = sorted((ROOT / "python" / "axislab" / "data" / "examples" / "gcode").glob("*.ngc"))
MISSING = lo.rs274_available()
needs_rs274 = pytest.mark.skipif(MISSING is not None, reason=MISSING or "")
SHIPPED = lo.shipped_programs() if MISSING is None else []
_RUNS = {}


def _run(path, tooltable=lo.TOOL_TABLE):
    """LinuxCNC's run of ``path``, once per session."""
    key = (str(path), tooltable)
    if key not in _RUNS:
        _RUNS[key] = lo.oracle(path, tooltable)
    return _RUNS[key]


def _ngc(tmp_path, text, name="p.ngc"):
    f = tmp_path / name
    f.write_text(text)
    return f


def _ids(paths):
    return [str(p).replace("/usr/share/", "").replace(str(ROOT) + "/", "") for p in paths]


# ---- the programs ---------------------------------------------------------------------------------

def _check(path):
    v = lo.classify(str(path), _run(path))
    assert v.category not in ("disagree", "crash"), f"{path}: {v.category}: {v.detail}"
    return v


@needs_rs274
@pytest.mark.parametrize("path", EXAMPLES, ids=_ids(EXAMPLES))
def test_project_example_agrees_with_linuxcnc(path):
    v = _check(path)
    assert v.category == "agree", f"{path}: {v.category}: {v.detail}"


@needs_rs274
@pytest.mark.parametrize("path", SHIPPED, ids=_ids(SHIPPED))
def test_shipped_program_never_disagrees(path):
    _check(path)


@needs_rs274
def test_linuxcnc_ships_its_programs():
    # Debian's linuxcnc-uspace and linuxcnc-doc-en install 332 programs; a much smaller number means
    # the search above no longer finds them, and the tally would be silently thin.
    assert len(SHIPPED) >= 300, f"found {len(SHIPPED)} .ngc files under {lo.SHIPPED_DIRS}"


@needs_rs274
def test_full_precision_view_is_used():
    if lo.gcode_module_available() is not None:
        pytest.skip(lo.gcode_module_available())
    run = _run(EXAMPLES[0])
    assert run.how == "gcode module", run.notes
    # Full doubles: a 1/3 mm coordinate comes back to the last bits, not 4 decimals.
    m = [m for m in run.motions if m.kind != "dwell"]
    assert m and all(x.tolerance == lo.FULL_PRECISION_MM for x in m)


# ---- the conventions of the canonical output (each against a closed form) -----------------------

@needs_rs274
def test_offsets_rotation_and_tool_length_are_added_to_program_coordinates(tmp_path):
    table = tmp_path / "tools.tbl"
    table.write_text("T1 P1 Z0.5 D0.25 ;length 0.5 in the interpreter's external units (inches)\n")
    prog = _ngc(tmp_path, "G21 G90\nT1 M6\nG43 H1\nG1 Z0 F100\nG49\nG10 L2 P1 X10 Y20 Z1\nG54 G0 X1 Y1\n"
                          "G92 X0 Y0\nG1 X1\nG92.1\nG1 X3\nG10 L2 P1 R90\nG1 X1 Y0 Z0\nM2\n")
    run = lo.oracle(prog, table)
    assert run.error is None and run.how == "gcode module", (run.error, run.notes)
    expect = [(0, 0, 12.7),    # tool length 0.5 in = 12.7 mm added to Z
              (11, 21, 12.7),  # G54 origin added; G49 and G54 leave Z where it is
              (12, 21, 12.7),  # G92 made program (1, 1) the origin: X1 is 1 + 1 + 10, Y0 is 0 + 1 + 20
              (13, 21, 12.7),  # G92.1: program X3 is machine 13 again
              (10, 21, 1)]     # R90 turns program X1 into +Y about the G54 origin; Z0 is machine 1
    ends = [m.end for m in run.motions]
    assert len(ends) == len(expect), ends
    for got, want in zip(ends, expect):
        assert max(abs(g - w) for g, w in zip(got, want)) < 1e-9, (got, want)
    # rs274 alone agrees to its printed precision.
    printed = lo.parse_rs274(lo.run_rs274(prog, table)[0])
    assert lo.compare(printed, list(run.motions)) is None


@needs_rs274
def test_the_views_are_cross_checked(tmp_path):
    # The gcode module keeps the last position as it handed it over and the interpreter reads it back
    # after a tool change: after G92.1 and M6 its moves are off by the old G92 offset. rs274's canon
    # moves its position with the offsets, so the oracle notices and uses rs274's numbers.
    table = tmp_path / "tools.tbl"
    table.write_text("T1 P1 Z0.5\n")
    prog = _ngc(tmp_path, "G21\nG0 X1 Y1\nG92 X0 Y0\nG1 X1 F100\nG92.1\nT1 M6\nG1 Y3\nM2\n")
    run = lo.oracle(prog, table)
    assert run.how == "rs274" and "end points" in run.notes[0]
    assert run.motions[-1].end == pytest.approx((2, 3, 0), abs=1e-4)
    assert run.motions[-1].tolerance == pytest.approx(lo.PRINTED_HALF_UNIT + 1e-9)


@needs_rs274
def test_feed_units_modes_and_order_within_a_block(tmp_path):
    prog = _ngc(tmp_path, "G21 G90\nG1 X10 F100\nG20 G1 X1 F10\nG21 G1 X30\nG93 G1 X40 F2\n"
                          "G2 X50 I5 F3\nG94 G1 X0 F50\nS1000 M3\nG95 G1 X10 F0.1\nG94 G1 X0 F100\nM2\n")
    run = lo.oracle(prog)
    assert run.error is None and run.how == "gcode module", (run.error, run.notes)
    feeds = [m.feed for m in run.motions]
    want = [100,       # mm/min
            10,        # F is set before G20 in a block: 10 mm/min, not 10 in/min
            10,        # a change of units keeps the physical feed
            20,        # G93: F2 over 10 mm is 20 mm/min
            3 * 5 * 3.141592653589793,   # G93 on a half circle of radius 5
            50, 0.1 * 1000, 100]         # G95: 0.1 mm/rev at 1000 rpm
    assert len(feeds) == len(want)
    for got, w in zip(feeds, want):
        assert abs(got - w) < 1e-9, (feeds, want)
    assert abs(run.motions[1].end[0] - 25.4) < 1e-12


@needs_rs274
def test_arcs_planes_turns_dwells_and_stops(tmp_path):
    prog = _ngc(tmp_path, "G21 G90 G0 X3\nG18 G2 X4 Z1 I0.5 K0.5 F60\nG19 G3 Y1 Z0 J0.5 K-0.5\n"
                          "G17 G2 X5 Y0 Z2 I0.5 J-0.5 P3\nG4 P1.5\nM0\nM1\nM60\nM30\n")
    run = lo.oracle(prog)
    assert run.error is None and run.how == "gcode module", (run.error, run.notes)
    k = [(m.kind, m.plane, m.turns, m.stop) for m in run.motions]
    assert k == [("traverse", None, 0, None), ("arc", "G18", -1, None), ("arc", "G19", 1, None),
                 ("arc", "G17", -3, None), ("dwell", None, 0, "G4"), ("dwell", None, 0, "M0"),
                 ("dwell", None, 0, "M1"), ("dwell", None, 0, "M60")]   # M30 ends, no stop
    g18, g19, helix, dwell = run.motions[1:5]
    assert g18.centre == pytest.approx((3.5, 0, 0.5), abs=1e-12) and g18.end == pytest.approx((4, 0, 1))
    assert g19.centre == pytest.approx((4, 0.5, 0.5), abs=1e-12) and g19.end == pytest.approx((4, 1, 0))
    assert g18.sweep == pytest.approx(-3.141592653589793) and g19.sweep == pytest.approx(3.141592653589793)
    assert helix.sweep == pytest.approx(-(2 * 2 * 3.141592653589793 + 3.141592653589793))
    assert dwell.seconds == 1.5 and [m.line for m in run.motions[:5]] == [1, 2, 3, 4, 5]


@needs_rs274
def test_linuxcnc_errors_carry_the_message_and_line(tmp_path):
    prog = _ngc(tmp_path, "G21\nG1 X1 F100\nG2 X5 Y0 R1\nM2\n")
    run = lo.oracle(prog)
    assert run.error == "Arc radius too small to reach end point"
    assert run.error_line == 3 and len(run.motions) == 1
    assert lo.classify(str(prog), run).category == "linuxcnc_error"
    text, rc, err = lo.run_rs274(prog)
    assert rc == 1 and "Arc radius too small to reach end point" in err and "G2 X5 Y0 R1" in err


# ---- the comparison finds what differs -----------------------------------------------------------

@needs_rs274
def test_a_changed_move_is_reported_with_both_lines(tmp_path):
    prog = _ngc(tmp_path, "G21\nG0 X1 Y1\nG1 X2 F100\nG1 X2\nG2 X4 Y1 I1 J0\nG1 Y3\nM2\n")
    run = lo.oracle(prog)
    mine = lo.axislab_motions(parse(prog.read_text()))
    assert lo.compare(list(run.motions), mine) is None           # the zero-length G1 X2 is dropped on both
    bent = lo.axislab_motions(parse(prog.read_text().replace("Y3", "Y3.000002")))
    diff = lo.compare(list(run.motions), bent)
    assert diff is not None and diff.index == 3 and "end points" in diff.why
    assert diff.linuxcnc.line == 6 and diff.axislab.line == 6 and "line 6" in str(diff)
    slower = lo.axislab_motions(parse(prog.read_text().replace("F100", "F100.00001")))
    assert "feed" in lo.compare(list(run.motions), slower).why
    other_way = lo.axislab_motions(parse(prog.read_text().replace("G2 X4", "G3 X4")))
    assert lo.compare(list(run.motions), other_way) is not None
    shorter = lo.axislab_motions(parse(prog.read_text().replace("G1 Y3\n", "")))
    assert "4 motions and axislab 3" in lo.compare(list(run.motions), shorter).why


def test_refusals_are_tallied_by_feature():
    vs = [lo.Verdict("a", "agree"), lo.Verdict("b", "refused", "M3"), lo.Verdict("c", "refused", "M3"),
          lo.Verdict("d", "refused", "G64", named=False), lo.Verdict("e", "linuxcnc_error", "Unknown m code used: M111")]
    t = lo.tally(vs)
    assert "| agree | 1 |" in t and "| refused | 3 |" in t and "| `M3` | 2 |" in t and "| **total** | 5 |" in t
    assert "1 of 3 refusals name no unsupported feature" in t and "Unknown m code used: … | 1 |" in t


@needs_rs274
def test_the_real_program_table_runs_a_shipped_program_end_to_end():
    # tools/gcode_programs.py (docs/gcode.md, "Real programs end to end") on one of LinuxCNC's programs:
    # arcspiral.ngc turns gently, so its error stays within micrometres on the 3-axis machine in mm.
    import subprocess
    import sys

    prog = "/usr/share/linuxcnc/ncfiles/arcspiral.ngc"
    if not os.path.exists(prog):
        pytest.skip(f"{prog} is not installed")
    p = subprocess.run([sys.executable, str(ROOT / "tools" / "gcode_programs.py"), prog], capture_output=True,
                       text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    row = [r for r in p.stdout.splitlines() if "arcspiral" in r]
    assert len(row) == 1
    cells = [c.strip() for c in row[0].strip("|").split("|")]
    assert cells[6] == "ok" and 0 < float(cells[5]) < 50 and float(cells[3]) > 100   # µm; programmed s
