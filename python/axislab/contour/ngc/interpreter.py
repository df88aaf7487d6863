"""The NGC interpreter: executes a program's blocks as LinuxCNC does and collects the moves it commands.

The state is the machine position in mm (all offsets applied, as the axes see it) and the modes of
LinuxCNC's modal groups; a program coordinate is ``(machine - G5x origin - G92 offset - tool offset) / unit``.
The start-up state is rs274's: at the origin, G17 G21 G40 G49 G54 G80 G90 G91.1 G94 G97 G99 G64,
no feed, no tool. Each block is executed in LinuxCNC's "order of execution" (G-code reference,
"G-code Order of Execution"): O-word, comments, feed mode, F, S, T, M6/M61, spindle, coolant,
overrides, dwell, plane, units, cutter compensation, tool length offset, coordinate system, path
control, distance mode, retract mode, G28/G30/G10/G92, motion, stop. Parameter assignments on a line
take effect after every value on the line is read and before it executes.
"""

import math
from collections import Counter

from axislab.contour.ngc import codes, cycles
from axislab.contour.ngc.block import execute_block
from axislab.contour.ngc.control import Control
from axislab.contour.ngc.expressions import EvalProblem, finite
from axislab.contour.ngc.lexer import LineError, read_block
from axislab.contour.ngc.moves import GcodeError, GcodeMove, new_move
from axislab.contour.ngc.parameters import Parameters
from axislab.contour.ngc.plain import read_plain, run_plain
from axislab.contour.ngc.state import BLOCK_BUDGET, MOVE_BUDGET, Frame, Refusal
from axislab.units import MM_PER_INCH

class Interpreter:
    """One run of a program. Use :func:`interpret`."""

    def __init__(self, lines, source, *, tools=None, block_delete=False, budget=BLOCK_BUDGET, plain=True):
        self.GcodeError, self.GcodeMove = GcodeError, GcodeMove
        self.lines, self.source, self.block_delete, self.budget = lines, source, block_delete, budget
        self.blocks = [None] * len(lines)
        # Per line: the words of a plain line (ngc.plain), True for a plain line whose words are not kept,
        # False for a line the general path reads, None before it is first reached. plain=False sends
        # every line to the general path.
        self.plain = [None if plain else False] * len(lines)
        self.tools = {int(k): dict(v) for k, v in (tools or {}).items()}
        self.tool_table_given = tools is not None
        self.pos = (0.0, 0.0, 0.0)  # a tuple: the end of one move is the start of the next
        self.inch, self.absolute, self.ijk_absolute = False, True, False
        self.plane, self.feed_mode = "G17", "G94"
        self.feed = 0.0          # G94: mm/min; G95: mm/rev; G93: 1/min (of the current line)
        self.feed_number = 0.0   # F as programmed, for #<_feed>
        self.speed, self.spindle = 0.0, None
        self.motion = None       # "G0" "G1" "G2" "G3" "G73" "G81" ... or None (G80)
        self.coord = 1
        self.g5x = [0.0, 0.0, 0.0]
        self.g92 = [0.0, 0.0, 0.0]
        self.tool_offset = [0.0, 0.0, 0.0]
        self.tool, self.selected = 0, 0
        self.retract_r = True    # G99: rs274 leaves the retract mode uninitialised, which is R_PLANE
        self.path_mode, self.tolerance = "G64", None
        self.flood = self.mist = False
        self.cycle = cycles.CycleMemory()
        self.moves, self.messages, self.blending, self.notes = [], [], [], []
        self.ignored = Counter()
        self.frames = []
        self.params = Parameters()
        self._predefine()
        self.block = None
        self.code = None         # the motion being executed, for messages

    # ------------------------------------------------------------------------------------ positions
    @property
    def unit(self):
        """mm per program unit."""
        return MM_PER_INCH if self.inch else 1.0

    def program_position(self):
        """The current point in program coordinates and units."""
        u = self.unit
        return [(self.pos[i] - self.g5x[i] - self.g92[i] - self.tool_offset[i]) / u for i in range(3)]

    def to_machine(self, prog):
        """Machine position [mm] of a point in program coordinates."""
        u = self.unit
        return [prog[i] * u + self.g5x[i] + self.g92[i] + self.tool_offset[i] for i in range(3)]

    # ------------------------------------------------------------------------------------ parameters
    def _predefine(self):
        p = self.params
        pos = self.program_position
        named = {
            "_x": lambda: pos()[0], "_y": lambda: pos()[1], "_z": lambda: pos()[2],
            "_a": lambda: 0.0, "_b": lambda: 0.0, "_c": lambda: 0.0,
            "_u": lambda: 0.0, "_v": lambda: 0.0, "_w": lambda: 0.0,
            "_metric": lambda: 0.0 if self.inch else 1.0, "_imperial": lambda: 1.0 if self.inch else 0.0,
            "_absolute": lambda: 1.0 if self.absolute else 0.0,
            "_incremental": lambda: 0.0 if self.absolute else 1.0,
            "_inverse_time": lambda: 1.0 if self.feed_mode == "G93" else 0.0,
            "_units_per_minute": lambda: 1.0 if self.feed_mode == "G94" else 0.0,
            "_units_per_rev": lambda: 1.0 if self.feed_mode == "G95" else 0.0,
            "_ijk_absolute_mode": lambda: 1.0 if self.ijk_absolute else 0.0,
            "_coord_system": lambda: (540, 550, 560, 570, 580, 590, 591, 592, 593)[self.coord - 1],
            "_motion_mode": lambda: float(int(self.motion[1:]) * 10) if self.motion else 800.0,
            "_plane": lambda: {"G17": 170, "G18": 180, "G19": 190}.get(self.plane, 171),
            "_ccomp": lambda: 400.0,
            "_tool_offset": lambda: 0.0 if self.tool_offset == [0.0, 0.0, 0.0] else 1.0,
            "_retract_r_plane": lambda: 1.0 if self.retract_r else 0.0,
            "_retract_old_z": lambda: 0.0 if self.retract_r else 1.0,
            "_spindle_rpm_mode": lambda: 1.0, "_spindle_css_mode": lambda: 0.0,
            "_spindle_on": lambda: 1.0 if self.spindle else 0.0,
            "_spindle_cw": lambda: 1.0 if self.spindle == "cw" else 0.0,
            "_flood": lambda: 1.0 if self.flood else 0.0, "_mist": lambda: 1.0 if self.mist else 0.0,
            "_feed": lambda: self.feed_number, "_rpm": lambda: self.speed,
            "_current_tool": lambda: float(self.tool), "_selected_tool": lambda: float(self.selected),
            "_current_pocket": lambda: float(self.tool), "_selected_pocket": lambda: float(self.selected),
            "_call_level": lambda: float(len(self.frames)),
            "_speed_override": lambda: 1.0, "_feed_override": lambda: 1.0, "_adaptive_feed": lambda: 0.0,
            "_feed_hold": lambda: 0.0, "_lathe_diameter_mode": lambda: 0.0, "_lathe_radius_mode": lambda: 1.0,
            "_task": lambda: 0.0, "_vmajor": lambda: 2.0, "_vminor": lambda: 9.0,
            "_line": lambda: float(self.block.line if self.block else 0),
        }
        numbered = {5220: lambda: float(self.coord), 5400: lambda: float(self.tool)}
        for i in range(9):
            numbered[5401 + i] = (lambda i=i: self.tool_offset[i] if i < 3 else 0.0)
            numbered[5420 + i] = (lambda i=i: pos()[i] if i < 3 else 0.0)
        p.predefine(named, numbered)
        p.set_state("_value", 0.0)
        p.set_state("_value_returned", 0.0)

    # ---------------------------------------------------------------------------------------- errors
    def error(self, index, word, problem, expected, block=None):
        """A GcodeError at significant character ``index`` of the current (or given) block."""
        b = block or self.block
        column = b.column(index) if index is not None else 1
        return self.GcodeError(self.source, b.line if b else 1, column, word, problem, expected)

    # ------------------------------------------------------------------------------------- the moves
    def room(self, moves, index, word):
        """Refuse (at ``index``, ``word``) a block that would take the program past :data:`MOVE_BUDGET` moves."""
        if len(self.moves) + moves > MOVE_BUDGET:
            raise Refusal(index, word, f"{len(self.moves) + moves:,} moves (this block would command {moves:,})",
                          f"a program of at most {MOVE_BUDGET:,} moves")

    def emit_line(self, end, rapid, index, word):
        """Append a straight move from the current position to machine position ``end`` [mm]."""
        start = self.pos
        end = tuple(end)
        length = math.dist(start, end)
        if length > 0:
            if len(self.moves) >= MOVE_BUDGET:
                self.room(1, index, word)
            feed = None if rapid else self.feed_for(length, index, word)
            b = self.block
            self.moves.append(new_move("line", start, end, feed, rapid, b.line, b.column(index), b.number, None,
                                       "G17", None, 0.0, 0.0, None, None if rapid else self.tolerance))
        self.pos = end

    def emit_dwell(self, seconds, stop, index):
        if len(self.moves) >= MOVE_BUDGET:
            self.room(1, index, stop)
        p = self.pos
        b = self.block
        self.moves.append(new_move("dwell", p, p, None, False, b.line, b.column(index), b.number, None, "G17", None,
                                   0.0, seconds, stop, None))

    def feed_for(self, length, index, word):
        """The feed [mm/min] of a feed move of ``length`` mm in the current feed mode."""
        if self.feed_mode == "G93":
            if self.feed <= 0:
                raise Refusal(index, word, f"{self.code} move in inverse time (G93) without an F word on its line",
                               "an F word > 0 [1/min] on every G1 G2 G3 line in G93")
            return length * self.feed
        if self.feed_mode == "G95":
            if self.feed <= 0 or self.speed <= 0:
                raise Refusal(index, word, f"{self.code} move in units per revolution (G95) at "
                               f"F{self.feed_number:g} S{self.speed:g}",
                               "an F word > 0 and a spindle speed S > 0 (the feed is F x S)")
            return self.feed * self.speed
        if self.feed <= 0:
            raise Refusal(index, word, f"{self.code} move at feed 0", "an F word > 0 on this line or before")
        return self.feed

    # ------------------------------------------------------------------------------------- execution
    def block_at(self, ip):
        b = self.blocks[ip]
        if b is None:
            try:
                b = read_block(self.lines[ip], ip + 1)
            except LineError as e:
                raise self.GcodeError(self.source, ip + 1, e.column, e.word, e.problem, e.expected) from None
            self.blocks[ip] = b
        return b

    def run(self):
        n = len(self.lines)
        ip, percent, executed = 0, None, 0
        # A program may open with a lone % on its first non-blank line; the next % closes it.
        while ip < n:
            b = self.block_at(ip)
            if b.sig or b.comments:
                break
            ip += 1
        if ip < n and self.blocks[ip].percent:
            percent = ip
            ip += 1
        end = n
        if percent is not None:
            for k in range(ip, n):
                if self.lines[k].strip() == "%":
                    end = k
                    break
        self.control = Control(self, ip, end)
        lines, plain, budget = self.lines, self.plain, self.budget
        # The words of a plain line are kept for the next time it runs, if it can run again (a line runs
        # once in a program without O-words): True marks a plain line whose words were not kept.
        keep = self.control.has_owords
        while ip < end:
            words = plain[ip]
            if words is None:
                words = read_plain(lines[ip])
                plain[ip] = False if words is None else words if keep else True
            elif words is True:
                words = read_plain(lines[ip])   # (not reached: only O-words send a program back)
            if words and executed < budget and run_plain(self, words, ip + 1):
                executed += 1
                ip += 1
                continue
            b = self.block_at(ip)
            self.block = b
            executed += 1
            if executed > self.budget:
                raise self.error(None, f"line {b.line}", f"more than {self.budget} blocks executed "
                                 "(a loop that never ends?)", "a program that ends")
            if b.percent:
                if percent is not None:
                    break
                raise self.error(0, "%", "closing % without an opening one",
                                 "% only as the first line of the program and to close it")
            if b.delete and self.block_delete:
                ip += 1
                continue
            try:
                if b.oword is not None:
                    ip = self.control.execute(b, ip)
                    if ip is None:
                        return
                    continue
                if self.execute(b):
                    return
            except Refusal as e:
                raise self.error(e.index, e.word, e.problem, e.expected) from None
            ip += 1
        if self.frames:
            f = self.frames[-1]
            raise self.GcodeError(self.source, f.call_line, 1, f"o<{f.name}>", "subroutine never returned",
                                  f"an o<{f.name}> endsub or return")
        if percent is not None and ip >= end and end == n:
            raise self.GcodeError(self.source, percent + 1, 1, "%", "program opened with % but never closed",
                                  "a closing % line (or M2/M30)")

    def close(self):
        """Drop the program's lines, their caches, the parameters and the O-word tables.

        The parameters' computed values refer back to the interpreter, so without this it is a
        reference cycle that lives, with a cache entry per line, until the garbage collector's next full
        pass; :func:`axislab.contour.gcode.parse` calls it once it has taken the moves.
        """
        self.lines = self.blocks = self.plain = self.params = self.control = None

    def evaluate(self, f, index, word):
        try:
            return finite(f(self.params))
        except EvalProblem as e:
            raise Refusal(index, word, e.problem, e.expected) from None

    def execute(self, b):
        """Execute one block (not an O-word); return True when it ends the program."""
        return execute_block(self, b)


def interpret(text, source, *, tools=None, block_delete=False, budget=BLOCK_BUDGET, plain=True):
    """Run the program ``text``; return the interpreter (moves, messages, ...).

    ``plain=False`` executes every line on the general path (without :mod:`~axislab.contour.ngc.plain`),
    for the tests that compare the two.
    """
    it = Interpreter(text.splitlines(), source, tools=tools, block_delete=block_delete, budget=budget,
                     plain=plain)
    it.run()
    return it
