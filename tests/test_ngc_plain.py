"""The plain-line reader (axislab.contour.ngc.plain) gives the Program the general path gives, bit for bit.

Random CAM-like programs mix plain lines (N numbers, G0-G3 with or without leading zeros, modal X Y Z
lines, I J K and R arcs, F words, comments) with lines that change the state the plain reader depends on
(units, distance modes, planes, G5x G92 and tool offsets, feed modes, canned cycles, parameters) and with
lines it must leave to the general path (expressions, messages, bad words). Each is parsed twice, once
with the plain reader and once with every line on the general path, and the results (the Program's repr,
which shows every float exactly, including the sign of a zero, or the error message) must be equal.
"""

import functools
import random

import pytest

from axislab.contour import gcode
from axislab.contour.ngc import interpreter, plain


def _num(r, lo=-50.0, hi=50.0):
    """A number as CAM posts (and people) write them: 1.2345, -0.5, .5, 2., 0, -0, +3."""
    v = r.uniform(lo, hi)
    style = r.random()
    if style < 0.55:
        return f"{v:.4f}"
    if style < 0.65:
        return f"{v:.3f}".rstrip("0")             # "2." and "-0.5"
    if style < 0.72:
        return f"{v:.3f}".replace("0.", ".", 1) if abs(v) < 1 else f"{v:.1f}"
    if style < 0.8:
        return str(round(v))
    if style < 0.85:
        return r.choice(("0", "-0", "0.", "-0.0", ".0"))
    if style < 0.9:
        return "+" + f"{abs(v):.2f}"
    return f"{v:.6f}"


def _blank(r):
    return r.choice(("", " ", " ", " ", "  ", "\t"))


def _word(r, letter, value):
    letter = letter.lower() if r.random() < 0.1 else letter
    return letter + (" " if r.random() < 0.05 else "") + value


def _plain_line(r, state):
    """A line the plain reader takes (or, now and then, one a hair outside it, or one that is refused)."""
    words = []
    kind = r.random()
    plane = state["plane"]
    if kind < 0.25:
        g = r.choice(("G1", "G01", "G0", "G00", "g1", "G1", "G1"))
        state["modal"] = "G0" if g in ("G0", "G00") else "G1"
        words.append(g)
        words += [_word(r, a, _num(r)) for a in "XYZ" if r.random() < 0.6]
    elif kind < 0.55:
        if state["modal"] not in ("G0", "G1"):
            words.append("G1")
            state["modal"] = "G1"
        words += [_word(r, a, _num(r)) for a in "XYZ" if r.random() < 0.6] or ["X" + _num(r)]
    elif kind < 0.75:
        # An arc through a centre on the chord: a half circle of radius rad in the current plane, from
        # wherever the tool is, written in G91 increments or (in G90) as a large-radius R arc.
        rad = r.uniform(0.5, 20)
        first, second = {"G17": ("X", "Y"), "G18": ("Z", "X"), "G19": ("Y", "Z")}[plane]
        offs = {"G17": ("I", "J"), "G18": ("K", "I"), "G19": ("J", "K")}[plane]
        g = r.choice(("G2", "G3", "G02", "G03"))
        state["modal"] = "G2"
        if state["incremental"]:
            sign = r.choice((1, -1))
            words += [g, f"{first}{sign * 2 * rad:.4f}", f"{second}0"]
            if r.random() < 0.3:
                normal = ({"X", "Y", "Z"} - {first, second}).pop()
                words.append(f"{normal}{r.uniform(-1, 1):.3f}")     # a helix
            words += [f"{offs[0]}{sign * rad:.4f}", f"{offs[1]}0"]
        else:
            words += [g, f"{first}{_num(r)}", f"{second}{_num(r)}", f"R{r.choice((1, -1)) * 500:.1f}"]
        if r.random() < 0.05:
            words.append("P2")                       # turns: not a plain word
    elif kind < 0.8:
        words.append("F" + r.choice(("600", "1200.", "250.5", ".5", "0" if r.random() < 0.02 else "900")))
    elif kind < 0.83:
        g = r.choice(("G1", "G0", "G1"))
        state["modal"] = g
        words.append(g)                              # motion mode alone
    elif kind < 0.831:
        words += ["G1", "X" + _num(r), "I1.0"]                        # refused: I without an arc
    elif kind < 0.832:
        words += ["F-5"]                                               # refused: negative feed
    else:
        if state["modal"] not in ("G0", "G1"):
            words.append("G1")
            state["modal"] = "G1"
        words += [_word(r, a, _num(r)) for a in "ZYX" if r.random() < 0.7] or ["Z1"]   # out of order
    if r.random() < 0.15 and not any(w.startswith("F") for w in words):
        words.append("F" + r.choice(("800", "1500.", "300")))
    if r.random() < 0.6:
        words.insert(0, f"N{r.randint(0, 99999)}")
    text = _blank(r).join(words) if r.random() < 0.2 else " ".join(words)
    tail = r.random()
    if tail < 0.1:
        text += " (" + r.choice(("rough", "finish pass", "msg", "MSG,hello", "debug, #1", "", "a;b")) + ")"
    elif tail < 0.15:
        text += " ; " + r.choice(("note", "(x)", "msg,"))
    elif tail < 0.17:
        text = " " + text + "\t"
    return text


_STATE_LINES = [
    ("G91", {"incremental": True}), ("G90", {"incremental": False}),
    ("G17", {"plane": "G17"}), ("G18", {"plane": "G18"}), ("G19", {"plane": "G19"}),
    ("G20", {}), ("G21", {}), ("G21", {}), ("G54", {}), ("G55", {}), ("G10 L2 P2 X1.5 Y-2 Z0.25", {}),
    ("G10 L2 P1 X0 Y0 Z0", {}), ("G92 X0 Y0", {}), ("G92 Z-0", {}), ("G92.1", {}), ("G43.1 Z1.5", {}),
    ("G49", {}), ("G93\nG1 X1 Y1 F20\nG94 F700", {"modal": "G1"}), ("G94", {}), ("M3 S1000\nG95", {}),
    ("M5", {}), ("G17 G98 G81 R2 Z-1 F100\nX1 Y1\nX2 (modal: the cycle again)\nG80\nG1", {"plane": "G17", "modal": "G1"}),
    ("#1=2.5", {}), ("G1 X#1 F[100*2]", {"modal": "G1"}), ("G4 P0.5", {}), ("(MSG, half way)", {}),
    ("(plain comment)", {}), ("", {}), ("G64 P0.01", {}), ("G61", {}), ("G91.1", {}), ("G90.1", {}),
    ("X1 2.5", {}), ("/G1 X3", {}), ("M0", {}), ("G0 Z5", {"modal": "G0"}),
    ("G90 G53 G0 Z0", {"modal": "G0", "incremental": False}), ("G28", {}), ("T1 M6", {}),
    ("F0", {}), ("G0 X1\nF0 G1", {"modal": "G1"}),
    # Offsets of -0.0 (equal to 0, but a machine coordinate can come out as -0.0 with them).
    ("G10 L2 P1 X-0 Y-0 Z-0", {}), ("#5211=-0\n#5212=-0\n#5213=-0\nG92.3", {}), ("G43.1 X-0 Y-0 Z-0", {}),
    ("G10 L2 P1 X-0 Y-0 Z-0\nG43.1 X-0 Y-0 Z-0\n#5211=-0\n#5212=-0\n#5213=-0\nG92.3\nG90 G1 X-0 Y-0 Z-0",
     {"incremental": False, "modal": "G1"}),
]


def random_program(seed, lines=80):
    r = random.Random(seed)
    state = {"incremental": False, "plane": "G17", "modal": "G1"}
    out = [r.choice(("G21 G90 G17 G94", "G20 G90 G17", "G21 G91", "G21 G90 G18 F300", "G21 G90 G19 F300"))]
    if "G91" in out[0]:
        state["incremental"] = True
    state["plane"] = next((p for p in ("G18", "G19") if p in out[0]), "G17")
    out.append(r.choice(("F1000 G1", "G0 X1 Y1 Z1\nG1 F200", "G1 F500 X0 Y0")))
    for _ in range(lines):
        if r.random() < 0.12:
            text, change = r.choice(_STATE_LINES)
            state.update(change)
        else:
            text = _plain_line(r, state)
        out.append(text)
    if r.random() < 0.4:
        # A loop around some of it, so that plain lines run again from their kept words.
        i = r.randrange(2, len(out))
        j = r.randrange(i, len(out)) + 1
        out[i:j] = [f"o{seed % 97 + 1} repeat [{r.randint(1, 4)}]", *out[i:j], f"o{seed % 97 + 1} endrepeat"]
    if r.random() < 0.2:
        body = [_plain_line(r, dict(state)) for _ in range(5)]
        out[2:2] = ["o<part> sub", "G91.1", *body, "o<part> endsub"]
        out.insert(r.randrange(2 + len(body) + 3, len(out)), "o<part> call")
    out.append(r.choice(("M2", "M30", "", "G0 Z10")))
    return "\n".join(out)


def _outcome(text, **kw):
    try:
        return repr(gcode.parse(text, **kw))
    except gcode.GcodeError as e:
        return "GcodeError: " + str(e)


def test_plain_and_general_paths_give_identical_programs(monkeypatch):
    general = functools.partial(interpreter.interpret, plain=False)
    programs = [random_program(seed) for seed in range(400)]
    fast = [_outcome(p) for p in programs]
    monkeypatch.setattr(gcode, "interpret", general)
    slow = [_outcome(p) for p in programs]
    assert fast == slow
    # The comparison means something only if most programs run to the end and most of their lines take
    # the plain path.
    assert sum(not o.startswith("GcodeError") for o in fast) > 100
    taken = reached = 0
    for text in programs[:50]:
        it = interpreter.Interpreter(text.splitlines(), "<p>")
        try:
            it.run()
        except gcode.GcodeError:
            pass
        taken += sum(w is True or isinstance(w, tuple) for w in it.plain)
        reached += sum(w is not None for w in it.plain)
    assert taken > 0.6 * reached


def test_plain_and_general_paths_agree_on_cam_output():
    r = random.Random(12)
    lines = ["%", "(T1 D=6 CR=0 - flat end mill)", "N10 G90 G94 G17 G91.1", "N15 G21", "N20 G54", "N25 T1 M6",
             "N30 S12000 M3", "N35 G0 X0 Y0", "N40 G43.1 Z15.", "N45 G0 Z5.", "N50 G1 Z-1. F300."]
    x = y = 0.0
    modal = "G1"
    for k in range(2000):
        n = 55 + 5 * k
        if r.random() < 0.2:
            rad = r.uniform(1, 5)
            modal = r.choice(("G2", "G3"))
            lines.append(f"N{n} {modal} X{x + 2 * rad:.4f} Y{y:.4f} I{rad:.4f} J0.")
            x += 2 * rad
        else:
            x, y = x + r.uniform(-2, 2), y + r.uniform(-2, 2)
            f = f" F{r.randint(500, 1500)}." if r.random() < 0.05 else ""
            g = "G1 " if modal != "G1" or r.random() < 0.3 else ""
            lines.append(f"N{n} {g}X{x:.4f} Y{y:.4f}{f}")
            modal = "G1"
    lines += ["N99990 G0 Z15.", "M5", "M30", "%"]
    text = "\n".join(lines)
    fast = interpreter.interpret(text, "<cam>")
    slow = interpreter.interpret(text, "<cam>", plain=False)
    assert repr(fast.moves) == repr(slow.moves) and fast.ignored == slow.ignored
    assert sum(w is True for w in fast.plain) >= 2000        # plain lines, their words not kept (no loops)
    assert len(fast.moves) > 1900


@pytest.mark.parametrize("line, expected", [
    ("G1 X1 Y2", (None, "G1", 1, 1.0, 2.0, None, None, None, None, None, None)),
    ("N0010 G01 X-0 Y.5 F2.", (10, "G1", 7, -0.0, 0.5, None, None, None, None, None, 2.0)),
    ("  x 1.5\ty-2 (side) ; end", (None, None, 3, 1.5, -2.0, None, None, None, None, None, None)),
    ("N5 Z3", (5, None, 4, None, None, 3.0, None, None, None, None, None)),
    ("G3 X1 Y1 I.5 J0 K0 R+2", (None, "G3", 1, 1.0, 1.0, None, 0.5, 0.0, 0.0, 2.0, None)),
    ("(comment only)", (None, None, 1, None, None, None, None, None, None, None, None)),
])
def test_plain_lines_are_read(line, expected):
    got = plain.read_plain(line)
    assert got == expected
    assert [repr(v) for v in got] == [repr(v) for v in expected]       # -0.0 stays -0.0


@pytest.mark.parametrize("line", [
    "G1 X1 2", "G1 X1 X2", "X1 G1", "G10 X1", "G1.0 X1", "G4 P1", "G1 X[1]", "G1 X#1", "o100 sub", "/G1 X1",
    "%", "G1 X1 (MSG,hi)", "G1 X1 ( debug,#1)", "G1 X1 (Print,x)", "G1 X1 (a(b))", "G1 X1 )", "G1 X1e3",
    "G1 X\u0661", "G1 X1 M3", "G1 X1 S100", "N1.5 X1", "G1 X1 A2", "G1 X1\u00a0Y2",
])
def test_lines_the_plain_reader_leaves_to_the_general_path(line):
    assert plain.read_plain(line) is None
