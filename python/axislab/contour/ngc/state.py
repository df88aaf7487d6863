"""What every part of the NGC interpreter shares: LinuxCNC's tolerances and limits, the planes, and the
refusal a block raises at one of its words (converted to a GcodeError with its line and column).
"""

import math

from axislab.units import MM_PER_INCH

#: Plane -> (first in-plane axis, second in-plane axis, normal axis).
PLANES = {"G17": (0, 1, 2), "G18": (2, 0, 1), "G19": (1, 2, 0)}
#: LinuxCNC's default CENTER_ARC_RADIUS_TOLERANCE_{MM,INCH}: start and end radii of a centre-format arc
#: may differ by this much outright (in the program's units) ...
SPIRAL_ABS_TOLERANCE = {False: 2 * 0.01 * math.sqrt(2), True: 2 * 0.001 * math.sqrt(2)}
#: ... or by up to 100 times it if the difference is within SPIRAL_RELATIVE_TOLERANCE of the radius.
SPIRAL_RELATIVE_TOLERANCE = 0.001
#: LinuxCNC's RADIUS_TOLERANCE_{MM,INCH}: smallest arc radius, and how far an R may fall short of half the chord.
RADIUS_TOLERANCE = {False: 0.00005 * MM_PER_INCH, True: 0.00005}
#: Executed blocks after which a program is taken to loop for ever.
BLOCK_BUDGET = 10_000_000
#: The most moves a program may command (about 300 bytes each): 2 million moves take at least 2 million
#: master periods, 9 hours at 16 ms, beyond any run's budget; a loop or a canned cycle's L or peck count
#: that would command more is refused at its block, before the moves are made.
MOVE_BUDGET = 2_000_000
MAX_CALL_DEPTH = 50
SAME = 1e-9
AXES = "xyz"


class Refusal(Exception):
    """An error at a word of the current block (converted to GcodeError with its line and column)."""

    def __init__(self, index, word, problem, expected):
        super().__init__(problem)
        self.index, self.word, self.problem, self.expected = index, word, problem, expected


class Frame:
    __slots__ = ("name", "return_ip", "saved", "repeats", "call_line")

    def __init__(self, name, return_ip, saved, call_line):
        self.name, self.return_ip, self.saved, self.call_line = name, return_ip, saved, call_line
        self.repeats = {}
