"""RS-274 (G-code) subset reader: a part program as straight and circular moves for the UBC master.

The words mean what RS274/NGC says they mean: T. R. Kramer, F. M. Proctor and E. R. Messina, *The
NIST RS274NGC Interpreter - Version 3*, NISTIR 6556, National Institute of Standards and Technology,
2000 (LinuxCNC's G-code reference descends from it). The subset is what contouring needs: G0 G1 G2 G3
in the planes G17 G18 G19, F (units per minute), G90/G91, G20/G21, comments, N line numbers, ``%``
delimiters and M2/M30. Anything else is an error naming ``source:line:column`` and what was expected,
and the whole program is read before anything is returned (docs/gcode.md).

Coordinates are kept in mm and feeds in mm/min whatever the program's units; the machine starts at the
origin in G17 G21 G90 with no feed and no motion mode. :func:`~axislab.contour.gcode_sample.sample`
turns a :class:`Program` into master samples; :class:`~axislab.contour.gcode_sample.GcodePath` makes it
a path for :class:`~axislab.contour.machine.Machine` (both importable from here).
"""

import math
import os
import re
from dataclasses import dataclass

import numpy as np

from axislab.exceptions import InputError
from axislab.units import MM_PER_INCH

SUPPORTED_G = (0, 1, 2, 3, 17, 18, 19, 20, 21, 90, 91)
_G_LIST = " ".join(f"G{g}" for g in SUPPORTED_G)
_GROUP = {0: "motion", 1: "motion", 2: "motion", 3: "motion", 17: "plane", 18: "plane", 19: "plane",
          20: "units", 21: "units", 90: "distance", 91: "distance"}
LETTERS = "NGMFXYZIJKR"
_LETTER_LIST = " ".join(LETTERS)
#: Plane -> (first in-plane axis, second in-plane axis, normal axis), so that G3 turns from the first
#: towards the second (counter-clockwise seen from the positive normal axis).
PLANES = {"G17": (0, 1, 2), "G18": (2, 0, 1), "G19": (1, 2, 0)}
RADIUS_TOLERANCE_MM = 0.002     # start and end radii may differ by this much ...
RADIUS_TOLERANCE_REL = 0.001    # ... or by this fraction of the radius, whichever is larger
_NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)")
_SAME = 1e-9                    # mm: two points closer than this coincide (full circles, empty moves)


class GcodeError(InputError):
    """An error in a part program, at ``source:line:column``.

    Parameters
    ----------
    source : str
        File name (or ``"<program>"``).
    line, column : int
        1-based position of the offending word.
    word : str
        The word as written (``"G41"``, ``"X1.2.3"``).
    problem : str
        What is wrong with it.
    expected : str
        What would have been accepted.

    Examples
    --------
    >>> str(GcodeError("part.ngc", 12, 7, "G41", "unsupported", "one of G0 G1"))
    'part.ngc:12:7: G41 = unsupported: expected one of G0 G1'
    """

    def __init__(self, source, line, column, word, problem, expected):
        self.source, self.line, self.column, self.word, self.problem = source, line, column, word, problem
        where = f"{source}:{line}:{column}"
        super().__init__(where, word, expected, message=f"{where}: {word} = {problem}: expected {expected}")


@dataclass(frozen=True)
class GcodeMove:
    """One programmed segment, in mm.

    Attributes
    ----------
    kind : {"line", "arc"}
    start, end : tuple of 3 floats
        X, Y, Z [mm].
    feed : float or None
        Programmed feed [mm/min]; None for a rapid (G0).
    rapid : bool
    line, column : int
        Where the move is programmed (the motion word, or the first coordinate of a modal move).
    number : int or None
        The block's N word.
    centre : tuple of 3 floats or None
        Arc centre [mm] (its normal coordinate is the start's).
    plane : {"G17", "G18", "G19"}
    direction : {"cw", "ccw"} or None
        G2 or G3.
    sweep : float
        Signed angle turned [rad], positive counter-clockwise seen from the positive normal axis;
        ``±2π`` for a full circle.

    Examples
    --------
    >>> m = GcodeMove("arc", (5, 0, 0), (5, 0, 0), 600.0, False, 1, centre=(0, 0, 0), direction="ccw",
    ...          sweep=2 * math.pi)
    >>> m.code, round(m.length, 6), m.radius
    ('G3', 31.415927, 5.0)
    """

    kind: str
    start: tuple
    end: tuple
    feed: float | None
    rapid: bool
    line: int
    column: int = 1
    number: int | None = None
    centre: tuple | None = None
    plane: str = "G17"
    direction: str | None = None
    sweep: float = 0.0

    @property
    def code(self):
        """The motion code: ``"G0"``, ``"G1"``, ``"G2"`` or ``"G3"``."""
        if self.kind == "line":
            return "G0" if self.rapid else "G1"
        return "G2" if self.direction == "cw" else "G3"

    def _radii(self):
        a, b, _ = PLANES[self.plane]
        c, s, e = self.centre, self.start, self.end
        return math.hypot(s[a] - c[a], s[b] - c[b]), math.hypot(e[a] - c[a], e[b] - c[b])

    @property
    def radius(self):
        """Radius at the start [mm] (None for a line)."""
        return None if self.kind == "line" else self._radii()[0]

    @property
    def length(self):
        """Path length [mm]; an arc (or helix) at its mean radius."""
        if self.kind == "line":
            return math.dist(self.start, self.end)
        r0, r1 = self._radii()
        n = PLANES[self.plane][2]
        return math.hypot(0.5 * (r0 + r1) * abs(self.sweep), self.end[n] - self.start[n])

    def points(self, u):
        """Positions [mm] at fractions ``u`` (0 = start, 1 = end) of the move, shape ``(len(u), 3)``.

        An arc whose end radius differs from its start radius (within the tolerance) blends the radius
        linearly with the angle, and a helix moves the normal axis linearly.

        Examples
        --------
        >>> GcodeMove("line", (0, 0, 0), (2, 4, 0), 100.0, False, 1).points([0.5]).tolist()
        [[1.0, 2.0, 0.0]]
        """
        u = np.asarray(u, dtype=float).reshape(-1)
        s, e = np.asarray(self.start, float), np.asarray(self.end, float)
        if self.kind == "line":
            return s + u[:, None] * (e - s)
        a, b, n = PLANES[self.plane]
        c = self.centre
        r0, r1 = self._radii()
        theta = math.atan2(s[b] - c[b], s[a] - c[a]) + u * self.sweep
        r = r0 + u * (r1 - r0)
        p = np.empty((u.size, 3))
        p[:, a] = c[a] + r * np.cos(theta)
        p[:, b] = c[b] + r * np.sin(theta)
        p[:, n] = s[n] + u * (e[n] - s[n])
        return p


@dataclass(frozen=True)
class Program:
    """A parsed part program: its moves in order, from ``start`` (the origin).

    Examples
    --------
    >>> p = parse("G1 X3 Y4 F600")
    >>> len(p.moves), p.end, p.length, p.feeds
    (1, (3.0, 4.0, 0.0), 5.0, (600.0,))
    """

    moves: tuple
    source: str = "<program>"
    start: tuple = (0.0, 0.0, 0.0)

    @property
    def end(self):
        """Where the program leaves the machine [mm]."""
        return self.moves[-1].end if self.moves else self.start

    @property
    def length(self):
        """Total path length [mm], rapids included."""
        return sum(m.length for m in self.moves)

    @property
    def feeds(self):
        """The distinct programmed feeds of the G1/G2/G3 moves [mm/min], ascending."""
        return tuple(sorted({m.feed for m in self.moves if not m.rapid}))


class _State:
    def __init__(self):
        self.pos = [0.0, 0.0, 0.0]
        self.plane, self.inch, self.absolute = "G17", False, True
        self.feed, self.motion = 0.0, None


def _significant(text, src, ln):
    """The characters outside comments, upper-cased, with their 1-based columns."""
    out, i = [], 0
    while i < len(text):
        c = text[i]
        if c == ";":
            break
        if c == "(":
            close, inner = text.find(")", i + 1), text.find("(", i + 1)
            if close < 0:
                raise GcodeError(src, ln, i + 1, "(", "comment never closed", "a ) on the same line")
            if 0 <= inner < close:
                raise GcodeError(src, ln, inner + 1, "(", "comment inside a comment", "a ) before another (")
            i = close + 1
            continue
        if c == ")":
            raise GcodeError(src, ln, i + 1, ")", "no comment to close", "a ( before it")
        if not c.isspace():
            out.append((c.upper(), i + 1))
        i += 1
    return out


def _words(chars, src, ln):
    """Split significant characters into ``(letter, value, text, column)`` words."""
    words, k = [], 0
    while k < len(chars):
        c, col = chars[k]
        if not ("A" <= c <= "Z"):
            raise GcodeError(src, ln, col, c, "not a word",
                             f"a word: one of the letters {_LETTER_LIST} followed by a number")
        k += 1
        first = k
        while k < len(chars) and chars[k][0] in "+-.0123456789":
            k += 1
        num = "".join(ch for ch, _ in chars[first:k])
        text = c + num
        if c not in LETTERS:
            raise GcodeError(src, ln, col, text, "unknown word", f"one of the words {_LETTER_LIST} of the subset")
        if not _NUMBER.fullmatch(num):
            raise GcodeError(src, ln, col, text, "malformed number" if num else "missing number",
                             "a number such as 1, -2.5 or .5 after the letter")
        words.append((c, float(num), text, col))
    return words


def _arc(st, w, g, start, end, scale, src, ln, col, word):
    a, b, n = PLANES[st.plane]
    allowed = "IJK"[a] + "IJK"[b]
    for letter in "IJK":
        if letter in w and letter not in allowed:
            raise GcodeError(src, ln, w[letter][2], w[letter][1], f"not an offset in the {st.plane} plane",
                             f"the centre offsets {' '.join(sorted(allowed))} in {st.plane}")
    offsets = [letter for letter in allowed if letter in w]
    sa, sb, ea, eb = start[a], start[b], end[a], end[b]
    chord = math.hypot(ea - sa, eb - sb)
    ccw = g == 3
    if "R" in w:
        rv, rtext, rcol = w["R"]
        if offsets:
            raise GcodeError(src, ln, rcol, rtext, "radius and centre offsets together",
                             f"either R or {' '.join(sorted(allowed))}, not both")
        r = rv * scale
        if chord <= _SAME:
            raise GcodeError(src, ln, rcol, rtext, "R-form full circle (end point = start point)",
                             f"centre offsets {' '.join(sorted(allowed))} for a full circle")
        if r == 0:
            raise GcodeError(src, ln, rcol, rtext, "zero radius", "a radius R != 0")
        half = chord / 2
        h2 = r * r - half * half
        if h2 < 0:
            if half - abs(r) > max(RADIUS_TOLERANCE_MM, RADIUS_TOLERANCE_REL * half):
                raise GcodeError(src, ln, rcol, rtext, f"radius smaller than half the chord ({half:.6g} mm)",
                                 f"|R| >= {half:.6g} mm")
            h2 = 0.0
        side = (1.0 if ccw else -1.0) * (1.0 if r > 0 else -1.0)
        h = side * math.sqrt(h2) / chord
        ca, cb = (sa + ea) / 2 - h * (eb - sb), (sb + eb) / 2 + h * (ea - sa)
    else:
        if not offsets:
            raise GcodeError(src, ln, col, word, "arc without a centre",
                             f"centre offsets {' '.join(sorted(allowed))} or a radius R")
        ca = sa + w.get("IJK"[a], (0.0,))[0] * scale
        cb = sb + w.get("IJK"[b], (0.0,))[0] * scale
    r0, r1 = math.hypot(sa - ca, sb - cb), math.hypot(ea - ca, eb - cb)
    if r0 <= _SAME:
        raise GcodeError(src, ln, col, word, "zero radius (centre at the start point)",
                         "a centre away from the start point")
    if abs(r0 - r1) > max(RADIUS_TOLERANCE_MM, RADIUS_TOLERANCE_REL * r0):
        raise GcodeError(src, ln, col, word, f"radius {r0:.6g} mm at the start, {r1:.6g} mm at the end",
                         "start and end radii within 0.002 mm or 0.1 % of each other")
    if chord <= _SAME:
        sweep = 2 * math.pi
    else:
        t0, t1 = math.atan2(sb - cb, sa - ca), math.atan2(eb - cb, ea - ca)
        sweep = ((t1 - t0) if ccw else (t0 - t1)) % (2 * math.pi) or 2 * math.pi
    centre = list(start)
    centre[a], centre[b] = ca, cb
    return tuple(centre), sweep if ccw else -sweep


def _block(st, words, src, ln):
    """Execute one block's words on the state; return its GcodeMove (or None) and whether it ends the program."""
    w, groups, gcodes, number, end_program = {}, {}, [], None, False
    for i, (letter, value, text, col) in enumerate(words):
        if letter == "N":
            if i:
                raise GcodeError(src, ln, col, text, "line number after other words", "N only as the first word")
            if value != int(value) or value < 0:
                raise GcodeError(src, ln, col, text, "not a whole number", "a line number such as N10")
            number = int(value)
        elif letter == "G":
            code = int(value) if value == int(value) else None
            if code not in _GROUP:
                raise GcodeError(src, ln, col, text, "unsupported", f"one of {_G_LIST}")
            grp = _GROUP[code]
            if grp in groups:
                raise GcodeError(src, ln, col, text, f"second {grp} code on the line (after {groups[grp]})",
                                 f"at most one {grp} code per line")
            groups[grp] = text
            gcodes.append((code, text, col))
        elif letter == "M":
            if value not in (2, 30):
                raise GcodeError(src, ln, col, text, "unsupported", "M2 or M30 (end of program)")
            end_program = True
        else:
            if letter in w:
                raise GcodeError(src, ln, col, text, f"second {letter} word on the line", f"one {letter} word per line")
            w[letter] = (value, text, col)
    motion_word = None
    for code, text, col in gcodes:   # RS274/NGC order: plane, units, distance mode, then F and motion
        if _GROUP[code] == "plane":
            st.plane = f"G{code}"
        elif _GROUP[code] == "units":
            st.inch = code == 20
        elif _GROUP[code] == "distance":
            st.absolute = code == 90
        else:
            motion_word = (code, text, col)
    scale = MM_PER_INCH if st.inch else 1.0
    if "F" in w:
        if w["F"][0] < 0:
            raise GcodeError(src, ln, w["F"][2], w["F"][1], "negative feed", "a feed F >= 0 [units/min]")
        st.feed = w["F"][0] * scale
    if motion_word:
        st.motion = motion_word[0]
    axes = [x for x in "XYZ" if x in w]
    arc_words = [x for x in "IJKR" if x in w]
    if arc_words and st.motion not in (2, 3):
        value, text, col = w[arc_words[0]]
        raise GcodeError(src, ln, col, text, "arc word without an arc", "G2 or G3 in effect for I J K R")
    if motion_word:
        word, col = motion_word[1], motion_word[2]
    elif axes or arc_words:
        _, word, col = min((w[x] for x in axes + arc_words), key=lambda t: t[2])
    move = None
    if axes or (st.motion in (2, 3) and (arc_words or motion_word)):
        if st.motion is None:
            raise GcodeError(src, ln, col, word, "coordinates without a motion mode",
                             "G0, G1, G2 or G3 on this line or before")
        start = tuple(st.pos)
        end = list(start)
        for i, x in enumerate("XYZ"):
            if x in w:
                end[i] = w[x][0] * scale + (0.0 if st.absolute else start[i])
        end = tuple(end)
        g = st.motion
        if g != 0 and st.feed <= 0:
            raise GcodeError(src, ln, col, word, f"G{g} move at feed 0", "an F word > 0 on this line or before")
        if g in (0, 1):
            move = GcodeMove("line", start, end, None if g == 0 else st.feed, g == 0, ln, col, number)
        else:
            centre, sweep = _arc(st, w, g, start, end, scale, src, ln, col, word)
            move = GcodeMove("arc", start, end, st.feed, False, ln, col, number, centre, st.plane,
                        "ccw" if g == 3 else "cw", sweep)
        st.pos = list(end)
    return move, end_program


def parse(text, *, source="<program>"):
    """Read a part program in the RS-274 subset of docs/gcode.md.

    Parameters
    ----------
    text : str
        The program.
    source : str
        Name used in error messages (the file name).

    Returns
    -------
    Program

    Raises
    ------
    GcodeError
        At the first bad word, naming ``source:line:column``, the word and what was expected. Nothing is
        returned for a program with any bad line.

    Examples
    --------
    >>> p = parse("%\\nN10 G21 G90 (mm, absolute)\\nG1 X10 F600 ; feed\\nY10\\nG2 X20 Y0 I10 J0\\nM2\\n%")
    >>> [(m.code, m.end[:2], m.line) for m in p.moves]
    [('G1', (10.0, 0.0), 3), ('G1', (10.0, 10.0), 4), ('G2', (20.0, 0.0), 5)]
    >>> parse("G1 X1 F100\\nG41 X2", source="part.ngc")
    Traceback (most recent call last):
    ...
    axislab.contour.gcode.GcodeError: part.ngc:2:1: G41 = unsupported: expected one of G0 G1 G2 G3 ...
    """
    if not isinstance(text, str):
        raise InputError("program", text, "G-code text (a str)")
    st, moves, percent, last = _State(), [], None, 0
    for ln, raw in enumerate(text.splitlines(), start=1):
        chars = _significant(raw, source, ln)
        if not chars:
            continue
        if any(c == "%" for c, _ in chars):
            col = next(col for c, col in chars if c == "%")
            if len(chars) != 1:
                raise GcodeError(source, ln, col, "%", "not alone on its line", "% alone on a line")
            if percent is None and not moves and last == 0:
                percent = ln
                continue
            if percent is not None:
                break
            raise GcodeError(source, ln, col, "%", "closing % without an opening one",
                             "% only as the first line of the program and to close it")
        last = ln
        move, end_program = _block(st, _words(chars, source, ln), source, ln)
        if move is not None and move.length > 0:
            moves.append(move)
        if end_program:
            break
    else:
        if percent is not None:
            raise GcodeError(source, percent, 1, "%", "program opened with % but never closed",
                             "a closing % line (or M2/M30)")
    return Program(tuple(moves), source)


def read(path):
    """Read the part program in file ``path``; errors name the file as given.

    The file is UTF-8, with or without a byte-order mark, read by :func:`axislab.textfile.read_text`:
    a folder, a binary file, bytes that are not UTF-8 (with their line and column) and an empty file
    (nothing but white space) raise :class:`~axislab.InputError`.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "p.ngc"
    >>> _ = f.write_text("G1 X1 F100\\nM2\\n")
    >>> read(f).moves[0].end
    (1.0, 0.0, 0.0)
    """
    from axislab.textfile import read_text

    name = os.fsdecode(os.fspath(path))
    return parse(read_text(name, "G-code file", key="program file"), source=name)
