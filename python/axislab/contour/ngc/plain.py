"""Plain lines: the blocks CAM systems write by the hundred thousand, read and executed without the lexer.

A plain line is, in this order and each optional: ``N<digits>``, one of ``G0 G1 G2 G3`` (leading zeros
allowed), ``X Y Z`` values, ``I J K R`` values and an ``F`` value, then comments ``( ... )`` that are not
``(MSG,`` ``(DEBUG,`` or ``(PRINT,`` and a ``;`` comment; values are plain numbers (``-1``, ``.5``,
``2.``); spaces or tabs between words and after a letter. One regular expression reads such a line, and
:func:`run_plain` executes it with the general interpreter's arithmetic, so that its moves are those the
general path (:func:`~axislab.contour.ngc.block.execute_block`) gives, bit for bit. Anything else — another
word or order, an expression, a parameter, an O-word, ``/`` or ``%``, a modal state the fast code does not
handle (G93 G95 feeds, canned cycles, no motion mode) or a block that would be refused — goes to the
general path, which then reads, executes or refuses it as ever. The interpreter tries this reader first
on every line; ``interpret(..., plain=False)`` turns it off (the tests compare the two).
"""

import math
import re
from math import copysign as _copysign

from axislab.contour.ngc.block import arc_move
from axislab.contour.ngc.moves import new_move
from axislab.contour.ngc.state import MOVE_BUDGET, Refusal

# Possessive quantifiers (*+ ?+ ++): nothing after a run of blanks or digits can start with one, so
# backtracking into them is never needed, and the engine is told not to try (a fifth faster).
_S = "[ \t]*+"
# A number as read_number reads it (ASCII digits: \d would take other scripts' digits, which it refuses).
_NUM = r"([-+]?+(?:[0-9]++\.?+[0-9]*+|\.[0-9]++))"
_MESSAGE = r"\s*(?:[mM][sS][gG]|[dD][eE][bB][uU][gG]|[pP][rR][iI][nN][tT]),"
_PLAIN = re.compile(
    _S
    + rf"(?:[nN]{_S}([0-9]++){_S})?"                                     # 1: N
    + rf"(?:([gG]{_S}0*([0-3])){_S})?"                                   # 2: the G word, 3: its number
    + "".join(rf"(?:[{c}{c.lower()}]{_S}{_NUM}{_S})?" for c in "XYZIJKRF")  # 4-11: X Y Z I J K R F
    + rf"(?:\((?!{_MESSAGE})[^()]*\){_S})*"
    + r"(?:;.*)?")
_MOTIONS = ("G0", "G1", "G2", "G3")
_ZERO = [0.0, 0.0, 0.0]


def read_plain(raw):
    """The words of line ``raw`` if it is plain, else None.

    Returns ``(number, motion, column, x, y, z, i, j, k, r, f)``: the N word (int or None), ``"G0"`` to
    ``"G3"`` or None, the 1-based column of the motion word (or of the first of X Y Z, as a modal move's
    column is), and the values (float or None).
    """
    if len(raw) > 300:
        return None               # (so that no number can be out of range: the lexer refuses those)
    m = _PLAIN.fullmatch(raw)
    if m is None:
        return None
    n, gword, g, x, y, z, i, j, k, r, f = m.groups()
    if n is not None:
        # As the lexer reads it: through a float (exact below 2**53).
        n = int(n) if len(n) < 16 else int(float(n))
    if g is not None:
        column = m.start(2) + 1
        g = _MOTIONS[int(g)]
    else:
        column = 1
        for group, v in ((4, x), (5, y), (6, z)):
            if v is not None:
                # The letter before the number, and the blanks between them.
                c = m.start(group) - 1
                while raw[c] in " \t":
                    c -= 1
                column = c + 1
                break
    return (n, g, column,
            float(x) if x else None, float(y) if y else None, float(z) if z else None,
            float(i) if i else None, float(j) if j else None, float(k) if k else None,
            float(r) if r else None, float(f) if f else None)


def run_plain(it, words, line):
    """Execute the plain line ``words`` (from :func:`read_plain`) at 1-based ``line`` on interpreter ``it``.

    Returns False, having changed nothing the general path would not set to the same value, when the
    general path must execute the line instead.
    """
    if it.feed_mode != "G94" or len(it.moves) >= MOVE_BUDGET:
        return False            # (at the move budget the general path refuses the line)
    number, motion, column, x, y, z, i, j, k, r, f = words
    offsets = i is not None or j is not None or k is not None or r is not None
    if motion is None:
        if x is None and y is None and z is None:
            if offsets:
                return False                  # an I J K R word with no arc to use it
            if f is not None:
                if f < 0:
                    return False
                it.feed_number = f
                it.feed = f * it.unit
            return True
        motion = it.motion
        if motion not in _MOTIONS:
            return False                      # no motion mode (refused), or a canned cycle
    arc = motion == "G2" or motion == "G3"
    if offsets and not arc:
        return False
    if f is not None:
        # The general path sets the feed first too, to the same value, if it has to run the line after all.
        if f < 0:
            return False
        it.feed_number = f
        it.feed = f * it.unit
    if arc:
        w = {}
        axes = []
        for letter, v in (("x", x), ("y", y), ("z", z)):
            if v is not None:
                w[letter] = (v, 0, motion)
                axes.append(letter)
        for letter, v in (("i", i), ("j", j), ("k", k), ("r", r)):
            if v is not None:
                w[letter] = (v, 0, motion)
        try:
            move = arc_move(it, motion, w, axes, 0, motion, line, column, number)
        except Refusal:
            return False
        it.code = it.motion = motion
        it.cycle.il_flag = False
        it.moves.append(move)
        it.pos = move.end
        return True
    rapid = motion == "G0"
    if x is not None or y is not None or z is not None:
        start = it.pos
        end = _target(it, start, x, y, z)
        if math.dist(start, end) > 0:
            if rapid:
                feed = tolerance = None
            else:
                feed = it.feed
                if feed <= 0:
                    return False              # refused: feed 0
                tolerance = it.tolerance
            it.moves.append(new_move("line", start, end, feed, rapid, line, column, number, None, "G17", None,
                                     0.0, 0.0, None, tolerance))
        it.pos = end
    it.code = it.motion = motion
    it.cycle.il_flag = False
    return True


def _target(it, pos, x, y, z):
    """The machine end point [mm] of axis values ``x y z`` (None: not programmed), as ``block._targets``
    computes it: ``machine = (program coordinate) * unit + G5x + G92 + tool offset``, with the program
    coordinate of an axis not given, or the start of an increment, ``(machine - offsets) / unit``."""
    g5x, g92, tool = it.g5x, it.g92, it.tool_offset
    absolute = it.absolute
    if not it.inch and g5x == _ZERO and g92 == _ZERO and tool == _ZERO:
        # Unit 1 and offsets that are zeros (of either sign): each step of that arithmetic returns its
        # operand unchanged if it is not zero or is +0.0 (+0.0 - -0.0 and +0.0 + -0.0 are +0.0), so only a
        # -0.0 in or out takes the general formula.
        p0, p1, p2 = pos
        if absolute:
            e0 = p0 if x is None else x
            e1 = p1 if y is None else y
            e2 = p2 if z is None else z
        elif ((p0 or _copysign(1.0, p0) > 0) and (p1 or _copysign(1.0, p1) > 0)
              and (p2 or _copysign(1.0, p2) > 0)):
            e0 = p0 if x is None else p0 + x
            e1 = p1 if y is None else p1 + y
            e2 = p2 if z is None else p2 + z
        else:
            e0 = e1 = e2 = -0.0
        if ((e0 or _copysign(1.0, e0) > 0) and (e1 or _copysign(1.0, e1) > 0)
                and (e2 or _copysign(1.0, e2) > 0)):
            return e0, e1, e2
    out = []
    for a, v in ((0, x), (1, y), (2, z)):
        p = pos[a]
        if v is None:
            q = _program(it, a, p)
        else:
            q = v if absolute else _program(it, a, p) + v
        out.append(_machine(it, a, q))
    return tuple(out)


def _program(it, a, p):
    return (p - it.g5x[a] - it.g92[a] - it.tool_offset[a]) / it.unit


def _machine(it, a, q):
    return q * it.unit + it.g5x[a] + it.g92[a] + it.tool_offset[a]
