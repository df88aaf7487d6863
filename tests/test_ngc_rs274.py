"""The NGC interpreter (axislab.contour.ngc) against LinuxCNC's own rs274, run live on small programs.

Each program exercises one feature; rs274 prints program coordinates in the units in effect with the
offsets on lines of their own (SET_G5X_OFFSET, SET_G92_OFFSET, USE_TOOL_LENGTH_OFFSET, in the units in
effect when printed), so machine mm = (printed + G5x + G92 + tool) x 25.4 in G20. rs274 uses its default
tool table (sample-configs/common/tool.tbl, inches) when given none, so the tests pass it to both.
"""

import math
import pathlib
import re
import shutil
import subprocess

import pytest

from axislab.contour.gcode import GcodeError, parse, read_tool_table

RS274 = shutil.which("rs274")
TOOLS = pathlib.Path("/usr/share/doc/linuxcnc/examples/sample-configs/common/tool.tbl")
pytestmark = pytest.mark.skipif(RS274 is None or not TOOLS.exists(), reason="LinuxCNC's rs274 is not installed")
_CALL = re.compile(r"N[.0-9]+\s+(\w+)\((.*)\)")
_NUM = re.compile(r"-?\d+\.\d+|-?\d+")


def rs274(text, tmp_path):
    """rs274's canonical moves as (kind, machine end mm, extra): kind "T" "F" "A" (arc, centre and turns) "D"."""
    src, out = tmp_path / "p.ngc", tmp_path / "p.out"
    src.write_text(text)
    r = subprocess.run([RS274, "-t", str(TOOLS), "-g", str(src), str(out)], stdin=subprocess.DEVNULL,
                       capture_output=True, text=True, timeout=60)
    u, g5, g92, tl, pos, plane, res, feed = 1.0, [0.0] * 3, [0.0] * 3, [0.0] * 3, [0.0] * 3, 17, [], None
    for line in out.read_text().splitlines():
        m = _CALL.search(line)
        if not m:
            continue
        name, args = m.groups()
        if name == "USE_LENGTH_UNITS":
            u = 25.4 if "INCH" in args else 1.0
            continue
        if name == "SELECT_PLANE":
            plane = {"CANON_PLANE_XY": 17, "CANON_PLANE_XZ": 18, "CANON_PLANE_YZ": 19}.get(args.strip(), 17)
            continue
        nums = [float(x) for x in _NUM.findall(args)]
        if name == "SET_G5X_OFFSET":
            g5 = [x * u for x in nums[1:4]]
        elif name == "SET_G92_OFFSET":
            g92 = [x * u for x in nums[0:3]]
        elif name == "USE_TOOL_LENGTH_OFFSET":
            tl = [x * u for x in nums[0:3]]
        elif name == "SET_FEED_RATE":
            feed = nums[0] * u
        elif name in ("STRAIGHT_TRAVERSE", "STRAIGHT_FEED"):
            e = [nums[i] * u + g5[i] + g92[i] + tl[i] for i in range(3)]
            if math.dist(e, pos) > 1e-9:
                res.append((name[9], e, feed if name[9] == "F" else None))
            pos = e
        elif name == "ARC_FEED":
            a, b, n = {17: (0, 1, 2), 18: (2, 0, 1), 19: (1, 2, 0)}[plane]
            off = [g5[i] + g92[i] + tl[i] for i in range(3)]
            e, c = [0.0] * 3, [0.0] * 3
            e[a], e[b], e[n] = nums[0] * u + off[a], nums[1] * u + off[b], nums[5] * u + off[n]
            c[a], c[b] = nums[2] * u + off[a], nums[3] * u + off[b]
            res.append(("A", e, (c[a], c[b], int(nums[4]))))
            pos = e
        elif name == "DWELL":
            res.append(("D", list(pos), nums[0]))
        elif name in ("PROGRAM_STOP", "OPTIONAL_PROGRAM_STOP"):
            res.append(("D", list(pos), 0.0))
    return res, r


def ours(text):
    p = parse(text, tools=read_tool_table(TOOLS, units="in"))
    res = []
    for m in p.moves:
        if m.kind == "line":
            res.append(("T" if m.rapid else "F", list(m.end), m.feed))
        elif m.kind == "arc":
            a, b, n = {"G17": (0, 1, 2), "G18": (2, 0, 1), "G19": (1, 2, 0)}[m.plane]
            turns = math.ceil(abs(m.sweep) / (2 * math.pi) - 1e-9) * (1 if m.sweep > 0 else -1)
            res.append(("A", list(m.end), (m.centre[a], m.centre[b], turns)))
        else:
            res.append(("D", list(m.end), m.seconds))
    return res, p


def same(text, tmp_path, tol=2e-4):
    """Our moves equal rs274's to its printed precision (4 decimals in the program's units)."""
    theirs, r = rs274(text, tmp_path)
    mine, p = ours(text)
    assert [k for k, *_ in mine] == [k for k, *_ in theirs], (mine, theirs, r.stderr)
    scale = 25.4 if "G20" in text.upper() else 1.0
    for (k, e0, x0), (_, e1, x1) in zip(mine, theirs):
        assert e0 == pytest.approx(e1, abs=tol * scale), (k, e0, e1)
        if k == "A":
            assert x0[:2] == pytest.approx(x1[:2], abs=tol * scale) and x0[2] == x1[2]
        elif k == "D":
            assert x0 == pytest.approx(x1, abs=1e-4)
        elif k == "F" and x1 is not None and p.moves and "G9" not in text.upper():
            assert x0 == pytest.approx(x1, rel=1e-4)
    return p


PROGRAMS = {
    "parameters and expressions": """
        #1=2 #2=[#1*3]                       (#2 sees the old #1 = 0)
        #<_g>=[2**3**2 MOD 7] #<l>=[ATAN[1]/[1]]
        G1 X#2 Y#<_g> F[100+#1]
        G1 X[SQRT[16]+ABS[-1]] Y[FIX[2.7]+FUP[0.2]+ROUND[-1.5]] Z[SIN[30]*COS[60]]
        G1 X[#<l>/45] Y[EXP[LN[2]]] Z[1 EQ 1.0000001]
        G1 X[[1 LT 2] AND [3 GE 3]] Y[[0 OR 0] + [1 XOR 0] + [2 NE 2]]
        M2""",
    "subroutine with arguments and return": """
        o<sq> sub
          #<half> = [#1/2]
          G1 X[#2-#<half>] Y[#3-#<half>] F300
          G1 X[#2+#<half>]
          o<sq> return [#1*#1]
        o<sq> endsub
        o<sq> call [4] [10] [10]
        G1 Z-#<_value>
        o<sq> call [2] [0] [0]
        M2""",
    "if elseif else, while, do, repeat, break, continue": """
        #1=5
        o12 do
          G1 Y#1 F100
          #1=[#1-2]
        o12 while [#1 GT 0]
        #1=0
        o10 while [#1 LT 6]
          #1=[#1+1]
          o11 if [#1 EQ 2]
            o10 continue
          o11 elseif [#1 EQ 5]
            o10 break
          o11 else
            G1 X#1 F100
          o11 endif
        o10 endwhile
        o13 repeat [3]
          G91 G1 Z-1
        o13 endrepeat
        M2""",
    "work offsets and G92": """
        G10 L2 P1 X10 Y20 Z1
        G10 L2 P2 X-5
        G1 X1 Y1 F100
        G55 G1 X1
        G10 L20 P2 Y3
        G1 Y0
        G54 G92 X0 Y0
        G1 X2 Y2
        G92.2 G1 X1
        G92.3 G1 X1 Y1
        G92.1 G1 X3
        G53 G0 X0 Y0 Z0
        G59.3 G10 L2 P0 Z-2
        G1 Z0
        M2""",
    "tool length offsets": """
        T1 M6 G43 G1 Z0 F100
        G43 H2 G1 Z0
        G43.1 Z1.5
        G1 X1 Z0
        G43.2 H3
        G1 Z0
        G49 G1 Z0
        G10 L1 P2 Z7
        G43 H2 G1 Z0
        M2""",
    "G28 and G30 with stored positions": """
        G0 X5 Y6 Z7 G28.1
        G0 X1 Y1 Z1 G30.1
        G0 X-3 Y-3 Z2
        G28 X0
        G0 X9
        G28
        G30 Z4
        G91 G28 Y1
        M2""",
    "dwells and stops": "G1 X1 F100\nG4 P1.5\nM0\nG0 X2 M1\nM60\nG4 P0\nM2",
    "units": "G20 G1 X1 Y1 F10\nG2 X2 Y0 I0.5 J-0.5\nG21 G1 X10\nG20 G10 L2 P1 X1\nG1 X0\nM2",
    "arcs, planes, helices and turns": """
        G0 X5
        G3 X5 Y0 I-5 J0 Z-2 P3 F600
        G18 G2 X0 Z3 I-5 K0
        G19 G3 Y5 Z0 R5
        G17 G0 X5 Y0 Z0
        G90.1 G2 X-5 Y0 I0 J0
        G91.1 G3 X0 Y5 R-5 P2
        M2""",
    "feed modes": """
        G93 G1 X10 F2
        G2 X0 Y0 I-5 J0 F0.5
        G94 G1 X1 F300
        S1000 M3 G95 G1 X2 F0.1
        M2""",
    "drilling cycles G81 G82 G83 G73 with G98 G99 and L": """
        G0 Z5
        G98 G81 X1 Y1 Z-2 R1 F100
        X2
        G99 G82 X3 Z-1 R2 P0.5
        G98 G83 X4 Z-3.1 R1 Q1
        G73 X5 Z-2.5 R0.5 Q0.7
        G91 G99 G81 X1 Z-2 R-1 L3
        G90 G80
        G0 Z10
        M2""",
    "boring cycles G85 G86 G87 G89": """
        S500 M3 G0 Z5
        G85 X1 Y1 Z-2 R1 F100
        G86 X2 Z-2 R1 P1
        G89 X3 Z-2 R1 P0.5
        G87 X4 Y4 Z-3 R1 I1 J0 K-1
        G18 G81 X1 Y-2 Z1 R2
        G80
        M2""",
    "polar coordinates @ ^ in G90 and G91 (LinuxCNC's find_ends)": """
        G0 X10 Y0
        G1 @10 ^30 F600
        ^60
        @5
        G91 @2
        ^45
        G1 @1 ^10
        G90 G2 @5 ^0 R6
        G18 G0 @1 ^30
        M2""",
    "polar coordinates in canned cycles: bolt circles (LinuxCNC's convert_cycle_xy)": """
        G0 X2 Y0 Z1
        G81 R1 Z-1 F100
        ^120
        ^240
        G90 @1 ^33
        G91 G81 @1 R.1 Z-0.5 L5
        G90 G0 X2 Y0 Z1
        G91 G81 ^[360/7] R.1 Z-0.5 L7
        G90 G80 G0 Z5
        M2""",
    "G80 on a line with another motion code, which wins": """
        G90 G17 G40 G80 G00 G20
        X1
        G0 G80 X2
        G1 G80 X3 F10
        G80 G1 X2
        M2""",
}


@pytest.mark.parametrize("name", list(PROGRAMS))
def test_moves_equal_rs274s(name, tmp_path):
    text = "\n".join(line.strip() for line in PROGRAMS[name].strip().splitlines()) + "\n"
    same(text, tmp_path)


def test_linuxcnc_arc_tolerance(tmp_path):
    # The stellabee1.ngc (not shipped by this Debian package) has radii 2.3 um apart; LinuxCNC
    # accepts up to 0.0283 mm outright and up to 2.83 mm within 0.1 % of the radius.
    same("G0 X10\nG3 X0 Y10.0023 I-10 J0 F100\nG3 X-1000 Y10.0023 I-500 J0\nG2 X0 Y10.5 I500 J-0.5\nM2\n", tmp_path)
    for text in ("G0 X10\nG3 X0 Y10.03 I-10 J0 F100", "G0 X1000\nG3 X0 Y1003 I-1000 J0 F100"):
        with pytest.raises(GcodeError, match="radius"):
            parse(text)


def test_refused_features_name_themselves_and_linuxcnc():
    for text, word in [("G41 D1 G1 X1 F100", "G41"), ("G76 P0.05 Z-1 I-.075 J0.008 K0.045", "G76"),
                       ("G1 X1 B90 F100", "B90"), ("G33 Z-1 K0.1", "G33"),
                       ("G38.2 Z-1 F10", "G38.2"), ("G7", "G7"), ("G5.2 X1 Y1 P1 L3", "G5.2")]:
        with pytest.raises(GcodeError, match=rf"1:\d+: {re.escape(word)} = .*LinuxCNC supports it"):
            parse(text)


@pytest.mark.parametrize("text, problem", [
    ("G0 @1 X1", "polar coordinates with an X or Y word"),
    ("G18\nG0 @1 ^30", "polar coordinates in G18"),      # on G18's own line: the plane is checked first
    ("G91 G0 @1", "incremental polar move from the origin"),
    ("G0 @1", "polar radius at the origin without an angle"),
    ("G0 X1\nG92 @1 ^30", "polar coordinates with G92"),
    ("G0 X1\nG53 G0 @1 ^30", "polar coordinates with G53"),
    ("G0 G1 X1 F100", "second motion code on the line"),
])
def test_polar_and_motion_code_errors_as_linuxcnc_has_them(text, problem, tmp_path):
    # Each is an error in LinuxCNC too (interp_find.cc, interp_internal.cc, interp_read.cc).
    with pytest.raises(GcodeError, match=re.escape(problem)):
        parse(text)
    src, out = tmp_path / "p.ngc", tmp_path / "p.out"
    src.write_text(text + "\nM2\n")
    r = subprocess.run([RS274, "-g", str(src), str(out)], stdin=subprocess.DEVNULL, capture_output=True,
                       text=True, timeout=60)
    assert r.returncode != 0, (text, r.stdout, r.stderr)
