"""NGC reader features checked by hand: encodings, messages, ignored words, blending, block delete, budget."""

import math

import pytest

from axislab.contour.gcode import GcodeError, Program, parse, read, read_tool_table
from axislab.contour.ngc import interpreter


def test_encodings_bom_crlf_and_latin1_with_a_note(tmp_path):
    f = tmp_path / "p.ngc"
    f.write_bytes(b"\xef\xbb\xbfG1 X1 F100\r\n(caf\xc3\xa9)\r\nM2\r\n")
    p = read(f)
    assert p.moves[0].end == (1.0, 0.0, 0.0) and p.notes == ()
    f.write_bytes("G1 X1 F100\n(MSG, café)\nM2\n".encode("latin-1"))
    p = read(f)
    assert p.messages == ((2, "MSG", "café"),)
    assert p.notes and "latin-1" in p.notes[0] and "line 2" in p.notes[0]


def test_messages_debug_substitutes_parameters_as_linuxcnc_prints_them():
    p = parse("#1=5 (DEBUG, one #1 and #<_x>)\n#<_aa>=2.5\n(PRINT, a=#<_aa>)\n(msg,raw #1)\nM2")
    assert p.messages == ((1, "DEBUG", "one 5.000000 and 0.000000"), (3, "PRINT", "a=2.500000"),
                          (4, "MSG", "raw #1"))


def test_ignored_words_are_counted_never_dropped_silently():
    p = parse("S1000 M3 T1 M6\nM8\nG1 X1 F100 M9\nS2000\nG40\nM5 M2")
    assert dict(p.ignored) == {"S": 2, "T": 1, "M3": 1, "M6": 1, "M8": 1, "M9": 1, "G40": 1, "M5": 1}


def test_blending_and_path_tolerance():
    p = parse("G64 P0.02 Q0.01\nG1 X1 F100\nG61\nG1 X2\nG20 G64 P0.001\nG1 X3\nG0 X0\nG64 P1\nM2")
    assert p.blending[:3] == ((1, "G64", 0.02, 0.01), (3, "G61", None, None), (5, "G64", 0.0254, None))
    assert p.path_tolerance == pytest.approx(0.0254)      # P1 came after the last feed move
    assert [m.tolerance for m in p.moves] == [0.02, None, 0.0254, None]
    assert Program(()).path_tolerance is None


def test_block_delete():
    text = "G1 X1 F100\n/G1 Y5\nG1 X2\n"
    assert [m.end for m in parse(text).moves] == [(1, 0, 0), (1, 5, 0), (2, 5, 0)]
    assert [m.end for m in parse(text, block_delete=True).moves] == [(1, 0, 0), (2, 0, 0)]


def test_an_endless_loop_is_refused_naming_its_line(monkeypatch):
    monkeypatch.setattr(interpreter, "BLOCK_BUDGET", 1000)
    with pytest.raises(GcodeError, match=r"more than \d+ blocks executed"):
        interpreter.interpret("o1 while [1]\nG1 X1 F1\no1 endwhile", "<program>", budget=1000)
    with pytest.raises(GcodeError, match=r"<program>:1:1: o<f> call|subroutines nested 50 deep"):
        parse("o<f> sub\no<f> call\no<f> endsub\no<f> call")


def test_parameter_rules():
    # All assignments on a line are evaluated first, then set (LinuxCNC).
    assert parse("#1=1\n#1=2 #2=#1\nG1 X#2 F1").moves[0].end[0] == 1.0
    # Locals are scoped to the call; #1-#30 are restored after it.
    p = parse("o<s> sub\n#<a>=7\n#1=99\no<s> endsub\n#<a>=1 #1=3\no<s> call [5]\nG1 X#<a> Y#1 F1")
    assert p.moves[0].end[:2] == (1.0, 3.0)
    for text, problem in [("G1 X#<nope> F1", "named parameter #<nope> is not defined"),
                          ("#5420=1", "read-only"), ("#6000=1", "parameter number 6000 out of range"),
                          ("G1 X[1/0] F1", "division by zero"), ("G1 X[SQRT[-1]] F1", "SQRT"),
                          ("G1 X[[-2]**0.5] F1", "negative number to a non-integer power"),
                          ("o1 if [1]\nG1 X1 F1", "never closed"), ("o<x> call", "SUBROUTINE_PATH")]:
        with pytest.raises(GcodeError, match=problem.replace("[", r"\[")):
            parse(text)


def test_feed_modes_convert_to_mm_per_minute():
    # G93: F2 = the move takes 1/2 min; G95: F x S. F is executed before G20 on its line (LinuxCNC's
    # order), so the F0.01 with G20 is still 0.01 mm/rev and the next line's F0.01 is in inches.
    p = parse("G93 G1 X10 F2\nG94 G1 X0 F300\nS1000 G95 G1 X1 F0.1\nG20 G95 G1 X1 F0.01\nX0 F0.01")
    assert [m.feed for m in p.moves] == pytest.approx([20.0, 300.0, 100.0, 10.0, 254.0])
    with pytest.raises(GcodeError, match="G1 move in units per revolution"):
        parse("G95 G1 X1 F0.1")
    with pytest.raises(GcodeError, match="inverse time"):
        parse("G93 G1 X1 F2\nX2")


def test_tool_table_file_and_mapping(tmp_path):
    f = tmp_path / "t.tbl"
    f.write_text("T1 P1 Z10 D6 ;mill\nT5 P2 Z-1\n")
    tools = read_tool_table(f)
    assert tools == {1: {"z": 10.0, "diameter": 6.0}, 5: {"z": -1.0}}
    p = parse("T5 M6 G43\nG1 Z0 F100\nG43 H1 G1 Z0", tools=tools)
    assert [m.end[2] for m in p.moves] == [-1.0, 10.0]
    with pytest.raises(GcodeError, match="tool 2 is not in the tool table"):
        parse("G43 H2", tools=tools)
    with pytest.raises(Exception, match="tools"):
        parse("G1 X1 F1", tools={1: {"q": 1}})


def test_arcs_with_turns_and_helix_length():
    m = parse("G0 X5\nG3 I-5 Z-3 P3 F600").moves[-1]
    assert m.sweep == pytest.approx(6 * math.pi) and m.end == pytest.approx((5, 0, -3))
    assert m.length == pytest.approx(math.hypot(30 * math.pi, 3))


def test_numbers_and_values_out_of_range_are_refused_not_infinite():
    big = "9" * 400
    with pytest.raises(GcodeError, match=r"^<program>:1:4: X9{400} = number out of range: expected a number below 1e308"):
        parse(f"G1 X{big} F100")
    with pytest.raises(GcodeError, match=r"^<program>:1:1: N9{400} = number out of range"):
        parse(f"N{big} G1 X1 F100")
    with pytest.raises(GcodeError, match=r"^<program>:2:4: X\[#1\*#1\] = value inf out of range"):
        parse("#1=[10**200]\nG1 X[#1*#1] F100")
    with pytest.raises(GcodeError, match=r"^<program>:2:1: O1 while = value nan out of range"):
        parse("#1=[10**200]\no1 while [#1*#1-#1*#1]\no1 endwhile")
    assert parse("G1 X1." + "9" * 400 + " F100").moves[0].end == (2.0, 0.0, 0.0)
