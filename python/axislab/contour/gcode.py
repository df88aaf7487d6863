"""RS-274/NGC (G-code) reader: a part program as straight, circular and dwell moves for the UBC master.

The dialect is LinuxCNC's, whose G-code reference is the specification (it descends from T. R. Kramer,
F. M. Proctor and E. R. Messina, *The NIST RS274NGC Interpreter - Version 3*, NISTIR 6556, NIST, 2000):
parameters and expressions, O-word subroutines and loops, coordinate systems, G92, tool length offsets,
G28/G30, dwells and stops, feed modes, helices, canned cycles (docs/gcode.md lists what is read and
what is refused, and why). The interpreter is :mod:`axislab.contour.ngc`; this module keeps the
program's data types and the entry points :func:`parse` and :func:`read`. A program is executed in full
before anything is returned; an error names ``source:line:column``, the word and what was expected.

Moves are in machine coordinates [mm] with every offset applied, feeds in mm/min whatever the program's
units and feed mode; the machine starts at the origin in G17 G21 G90 G94 G54 with no feed and no motion
mode. :func:`~axislab.contour.gcode_sample.sample` turns a :class:`Program` into master samples;
:class:`~axislab.contour.gcode_sample.GcodePath` makes it a path for
:class:`~axislab.contour.machine.Machine`.
"""

import math
import os
from dataclasses import dataclass

import numpy as np

from axislab.exceptions import InputError

#: Plane -> (first in-plane axis, second in-plane axis, normal axis), so that G3 turns from the first
#: towards the second (counter-clockwise seen from the positive normal axis).
PLANES = {"G17": (0, 1, 2), "G18": (2, 0, 1), "G19": (1, 2, 0)}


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
    """One programmed segment or stop, in machine coordinates [mm].

    Attributes
    ----------
    kind : {"line", "arc", "dwell"}
        A dwell (G4, or a stop M0 M1 M60) stays at ``start == end`` for ``seconds``.
    start, end : tuple of 3 floats
        X, Y, Z [mm], machine coordinates: every offset (G54-G59.3, G92, tool length) applied.
    feed : float or None
        Programmed feed [mm/min], converted from G93 inverse time or G95 per revolution; None for a
        rapid (G0, and the rapid moves of G28 G30 and canned cycles) and a dwell.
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
        ``±2π`` for a full circle, ``±2π·P`` more with a P word (turns).
    seconds : float
        A dwell's duration [s] (0 for a stop, and for lines and arcs).
    stop : {"G4", "M0", "M1", "M60"} or None
        What made a dwell.
    tolerance : float or None
        The G64 P path tolerance [mm] in effect for a feed move (None: G61, G61.1, G64 without P).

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
    seconds: float = 0.0
    stop: str | None = None
    tolerance: float | None = None

    @property
    def code(self):
        """The motion code: ``"G0"``, ``"G1"``, ``"G2"``, ``"G3"``, or the dwell's ``stop``."""
        if self.kind == "dwell":
            return self.stop
        if self.kind == "line":
            return "G0" if self.rapid else "G1"
        return "G2" if self.direction == "cw" else "G3"

    def _radii(self):
        a, b, _ = PLANES[self.plane]
        c, s, e = self.centre, self.start, self.end
        return math.hypot(s[a] - c[a], s[b] - c[b]), math.hypot(e[a] - c[a], e[b] - c[b])

    @property
    def radius(self):
        """Radius at the start [mm] (None for a line or dwell)."""
        return None if self.kind != "arc" else self._radii()[0]

    @property
    def length(self):
        """Path length [mm]; an arc (or helix) at its mean radius; 0 for a dwell."""
        if self.kind != "arc":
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
        if self.kind != "arc":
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

    Attributes
    ----------
    moves : tuple of GcodeMove
        In execution order (loops unrolled, subroutines expanded, cycles expanded); moves of zero length
        are left out.
    source : str
    start : tuple of 3 floats
    ignored : tuple of (str, int)
        Words accepted that move no axis, with how often they were executed: ``("M3", 2), ("S", 1)``.
    messages : tuple of (int, str, str)
        ``(line, kind, text)`` for each ``(MSG,...)``, ``(DEBUG,...)``, ``(PRINT,...)`` executed; DEBUG
        and PRINT with their parameters replaced by their values (``%f``, as LinuxCNC prints them).
    blending : tuple of (int, str, float or None, float or None)
        ``(line, mode, p_mm, q_mm)`` for each G61, G61.1 or G64 executed.
    notes : tuple of str
        Remarks on the reading, e.g. the encoding.

    Examples
    --------
    >>> p = parse("G1 X3 Y4 F600")
    >>> len(p.moves), p.end, p.length, p.feeds
    (1, (3.0, 4.0, 0.0), 5.0, (600.0,))
    """

    moves: tuple
    source: str = "<program>"
    start: tuple = (0.0, 0.0, 0.0)
    ignored: tuple = ()
    messages: tuple = ()
    blending: tuple = ()
    notes: tuple = ()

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
        return tuple(sorted({m.feed for m in self.moves if m.feed is not None}))

    @property
    def path_tolerance(self):
        """The largest G64 P path tolerance in effect during a feed move [mm], or None if there was none."""
        t = [m.tolerance for m in self.moves if m.feed is not None and m.tolerance is not None]
        return max(t) if t else None



def parse(text, *, source="<program>", tools=None, block_delete=False, notes=()):
    """Read and execute a part program in LinuxCNC's NGC dialect (docs/gcode.md).

    Parameters
    ----------
    text : str
        The program.
    source : str
        Name used in error messages (the file name).
    tools : mapping, optional
        The tool table for G43/G43.2/G10 L10: tool number -> ``{"z": offset_mm, "x": ..., "y": ...}``
        (missing axes 0), e.g. from :func:`read_tool_table`.
    block_delete : bool
        Skip the lines that start with ``/`` (LinuxCNC's block delete switch; off by default, as rs274's).
    notes : sequence of str
        Notes to keep in :attr:`Program.notes` (the reader's, e.g. the encoding).

    Returns
    -------
    Program

    Raises
    ------
    GcodeError
        At the first word that cannot be read or executed, naming ``source:line:column``, the word and
        what was expected; for a word LinuxCNC has and axislab refuses, the message says so. Nothing is
        returned for a program with any bad line that is executed.

    Examples
    --------
    >>> p = parse("%\\nN10 G21 G90 (mm, absolute)\\nG1 X10 F600 ; feed\\nY10\\nG2 X20 Y0 I10 J0\\nM2\\n%")
    >>> [(m.code, m.end[:2], m.line) for m in p.moves]
    [('G1', (10.0, 0.0), 3), ('G1', (10.0, 10.0), 4), ('G2', (20.0, 0.0), 5)]
    >>> [m.end[0] for m in parse("#1=2\\no100 repeat [3]\\nG91 G1 X#1 F100\\no100 endrepeat").moves]
    [2.0, 4.0, 6.0]
    >>> parse("G1 X1 F100\\nG41 X2", source="part.ngc")
    Traceback (most recent call last):
    ...
    axislab.contour.gcode.GcodeError: part.ngc:2:1: G41 = cutter radius compensation: not supported by axislab (LinuxCNC supports it): expected G40 (compensation off) and a tool path computed by the CAM system
    """
    from axislab.contour.ngc.interpreter import interpret

    if not isinstance(text, str):
        raise InputError("program", text, "G-code text (a str)")
    table = None if tools is None else _tools(tools)
    it = interpret(text, source, tools=table, block_delete=bool(block_delete))
    return Program(tuple(it.moves), source, ignored=tuple(it.ignored.items()), messages=tuple(it.messages),
                   blending=tuple(it.blending), notes=tuple(notes) + tuple(it.notes))


def _tools(tools):
    if tools is None:
        return {}
    if not hasattr(tools, "items"):
        raise InputError("tools", tools, "a mapping of tool number to {\"z\": offset_mm, ...}")
    table = {}
    for t, entry in tools.items():
        if isinstance(t, bool) or not isinstance(t, int) and not (isinstance(t, str) and t.isdigit()) or int(t) < 0:
            raise InputError("tools", t, "tool numbers 0, 1, 2, ... as keys")
        if not hasattr(entry, "items"):
            raise InputError(f"tools.{t}", entry, "a mapping such as {\"z\": 12.5} (offsets in mm)")
        clean = {}
        for k, v in entry.items():
            key = str(k).lower()
            if key not in ("x", "y", "z", "diameter"):
                raise InputError(f"tools.{t}.{k}", v, "the keys x, y, z (offsets, mm) and diameter (mm)")
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise InputError(f"tools.{t}.{k}", v, "a finite number of mm")
            clean[key] = float(v)
        table[int(t)] = clean
    return table


def read_tool_table(path, *, units="mm"):
    """Read a LinuxCNC tool table (``.tbl``): tool number -> ``{"x": mm, "y": mm, "z": mm, "diameter": mm}``.

    Each line is ``T<n> P<pocket> X.. Y.. Z.. D.. ;comment`` (other words are skipped); values are in
    ``units`` (``"mm"`` or ``"in"``; LinuxCNC uses the machine's units), returned in mm.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "tool.tbl"
    >>> _ = f.write_text("T1 P1 Z12.5 D6 ;end mill\\nT2 P2 Z-0.5 X0.1\\n")
    >>> read_tool_table(f)
    {1: {'z': 12.5, 'diameter': 6.0}, 2: {'z': -0.5, 'x': 0.1}}
    """
    from axislab.textfile import read_text

    if units not in ("mm", "in"):
        raise InputError("units", units, "\"mm\" or \"in\"")
    scale = 25.4 if units == "in" else 1.0
    name = os.fsdecode(os.fspath(path))
    text = read_text(name, "tool table", key="tool table", allow_empty=True, fallback="latin-1")
    table = {}
    for ln, raw in enumerate(text.splitlines(), start=1):
        body = raw.split(";", 1)[0].split()
        if not body:
            continue
        entry, tool = {}, None
        for word in body:
            letter, value = word[:1].upper(), word[1:]
            try:
                number = float(value)
            except ValueError:
                raise GcodeError(name, ln, raw.find(word) + 1, word, "not a tool table word",
                                 "a letter and a number such as T1 P1 Z12.5 D6") from None
            if letter == "T":
                tool = int(number)
            elif letter in "XYZ":
                entry[letter.lower()] = number * scale
            elif letter == "D":
                entry["diameter"] = number * scale
        if tool is None:
            raise GcodeError(name, ln, 1, body[0], "tool table line without a T word", "T<n> first")
        table[tool] = entry
    return table


def read(path, *, tools=None, block_delete=False):
    """Read the part program in file ``path``; errors name the file as given.

    The file is UTF-8, with or without a byte-order mark, with any line ends, read by
    :func:`axislab.textfile.read_text`; a file that is not UTF-8 is read as latin-1 with a note in
    :attr:`Program.notes`. A folder, a binary file and an empty file raise :class:`~axislab.InputError`.
    ``tools`` and ``block_delete`` are as for :func:`parse`.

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
    notes = []
    text = read_text(name, "G-code file", key="program file", fallback="latin-1", notes=notes)
    return parse(text, source=name, tools=tools, block_delete=block_delete, notes=notes)
