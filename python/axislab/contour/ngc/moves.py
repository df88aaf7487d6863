"""The data a part program is read into: its moves (:class:`GcodeMove`), the :class:`Program` and the
:class:`GcodeError` that names ``source:line:column``. :mod:`axislab.contour.gcode` is where they are
imported from; they live here so that the interpreter (:mod:`axislab.contour.ngc.interpreter`) can build
them without importing the module that runs it.
"""

import math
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
        shown = word if str(word).isprintable() else repr(str(word))[1:-1]   # an ESC or NUL shown escaped
        super().__init__(where, word, expected, message=f"{where}: {shown} = {problem}: expected {expected}")


# Slots: a long program holds hundreds of thousands of moves (161 bytes each instead of 217 with a dict).
@dataclass(frozen=True, slots=True)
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


_new = object.__new__
# The fields' slot descriptors, in field order: setting them directly skips the frozen dataclass's
# __init__, which costs a call of object.__setattr__ per field (a third of the time to read a CAM line).
_SETTERS = tuple(GcodeMove.__dict__[f].__set__ for f in GcodeMove.__dataclass_fields__)


def new_move(kind, start, end, feed, rapid, line, column, number, centre, plane, direction, sweep, seconds, stop,
             tolerance):
    """``GcodeMove(kind, start, ...)`` with every field given in order, built without the dataclass's __init__.

    The interpreter's constructor of moves; the result is equal to (and indistinguishable from) the
    :class:`GcodeMove` built from the same values.
    """
    m = _new(GcodeMove)
    (s_kind, s_start, s_end, s_feed, s_rapid, s_line, s_column, s_number, s_centre, s_plane, s_direction, s_sweep,
     s_seconds, s_stop, s_tolerance) = _SETTERS
    s_kind(m, kind)
    s_start(m, start)
    s_end(m, end)
    s_feed(m, feed)
    s_rapid(m, rapid)
    s_line(m, line)
    s_column(m, column)
    s_number(m, number)
    s_centre(m, centre)
    s_plane(m, plane)
    s_direction(m, direction)
    s_sweep(m, sweep)
    s_seconds(m, seconds)
    s_stop(m, stop)
    s_tolerance(m, tolerance)
    return m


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
    >>> from axislab.contour.gcode import parse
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
        # G64 P0 asks for no tolerance (blend as fast as the machine can), as LinuxCNC reads it.
        t = [m.tolerance for m in self.moves if m.feed is not None and m.tolerance]
        return max(t) if t else None
