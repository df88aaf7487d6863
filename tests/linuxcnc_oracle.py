"""LinuxCNC's own interpreter as the oracle for axislab's G-code reader (issue 12, item 2).

Two views of the same interpreter (Debian's ``linuxcnc-uspace``, 2.9) are run on a program, each in
a fresh temporary directory with ``HOME`` pointed there (the interpreter keeps its tool table in
``$HOME/.tool.mmap`` and its parameters in a ``.var`` file; a program's ``G10 L2`` or ``G28.1`` must
not leak into the next program):

1. **The full-precision view**: LinuxCNC's Python module ``gcode`` (what AXIS uses for its preview),
   driven by :class:`_Canon` below in a subprocess of Debian's own ``/usr/bin/python3`` (the module
   is built for it, and a bad call segfaults: a crash must not take pytest down). Every canonical
   call comes as a C double, so endpoints, centres and feeds compare to 1e-6 mm. The module calls
   back ``next_line`` with the source line of each canonical call, so every motion has its line.
   Its tool calls (``T``, ``M6``, ``G43``) read LinuxCNC's tool memory map, which only a running
   LinuxCNC creates; the worker creates it itself through ``libtooldata`` (``tool_mmap_creator``,
   then ``tooldata_load`` for a tool table), as ``rs274`` does, else the module segfaults.
2. **The printed view**: ``rs274 -g PROGRAM OUT`` (with ``-t TOOLTABLE`` and ``-v`` a fresh
   parameter file), whose canonical calls are printed with 4 decimals. It is the only view of the
   program stops (the module drops ``PROGRAM_STOP``, ``OPTIONAL_PROGRAM_STOP`` and
   ``PALLET_SHUTTLE``), of the feed mode and of the spindle speed; it prints the block's ``N``
   word, never the source line.

:func:`oracle` runs both, checks that they agree with each other to the printed precision, and returns
the module's motions with rs274's stops spliced in (``how = "gcode module"``, tolerance 1e-6 mm). If the
module is missing, crashed, or the two views differ, it returns rs274's motions alone (``how =
"rs274"``) with the printed precision as tolerance: half a unit of the 4th decimal (5e-5 program
units) for every rounded term that adds up to a coordinate, in mm.

Conventions of the canonical output, established with small programs (see test_linuxcnc_oracle.py)
and from LinuxCNC's source (``src/emc/task/emccanon.cc``, ``src/emc/sai/saicanon.cc``,
``src/emc/rs274ngc/gcodemodule.cc``):

- Coordinates of ``STRAIGHT_TRAVERSE``/``STRAIGHT_FEED``/``ARC_FEED`` are *program* coordinates, in the
  length units in effect (rs274 prints them in mm after ``USE_LENGTH_UNITS(CANON_UNITS_MM)``, in inches
  after ``..._INCHES``; the module always hands over inches, dividing by 25.4 in mm mode). They do not
  include the G54-G59.3 origin, the G92 offset, the XY rotation (G10 L2 R) or the tool length offset.
  The machine position is, as emccanon's ``rotate_and_offset_pos`` computes it::

      machine = Rz(rotation) (program + g92) + g5x + tool_offset

  with ``SET_G92_OFFSET``, ``SET_G5X_OFFSET``, ``SET_XY_ROTATION`` (degrees) and
  ``USE_TOOL_LENGTH_OFFSET``, each in the length units in effect when it is called.
- ``SET_FEED_RATE(f)``: ``f`` is in the length units in effect *when it is called*, per minute in G94;
  the machine keeps that physical feed when the units change later (no new call). Within a block
  LinuxCNC sets F before G20/G21 (its order of execution), so ``G20 G1 X1 F10`` after G21 moves at
  10 mm/min, not 10 in/min. In G93 the interpreter itself converts each move's inverse-time F into
  units per minute (F times the move's length) and calls ``SET_FEED_RATE`` before every move; in G95
  ``f`` is units per revolution (``SET_FEED_MODE(0, 1)``) and the feed is ``f`` times the spindle speed
  ``SET_SPINDLE_SPEED(0, S)`` [rpm] in effect at the move.
- ``ARC_FEED(first_end, second_end, first_axis, second_axis, rotation, axis_end_point, a, b, c, ...)``:
  in ``CANON_PLANE_XY`` (G17) first/second are X/Y and the axis Z; in ``_XZ`` (G18) first/second are
  Z/X and the axis Y; in ``_YZ`` (G19) Y/Z and X. ``first_axis``/``second_axis`` are the centre.
  ``rotation`` is signed turns: +1 counter-clockwise (G3), -1 clockwise (G2), ``±(P)`` with a P word:
  ``|rotation| - 1`` full turns beyond the first sweep to the end point (a full circle when the end
  is the start).
- ``DWELL(seconds)``; ``PROGRAM_STOP()`` (M0), ``OPTIONAL_PROGRAM_STOP()`` (M1),
  ``PALLET_SHUTTLE()`` followed by ``PROGRAM_STOP()`` (M60).
- Tool table values (``-t``) and numbered parameters are in the interpreter's *external* units, which
  both views report as inches (``GET_EXTERNAL_LENGTH_UNITS() = 1/25.4``): a tool table ``Z0.5`` is a
  12.7 mm tool length offset.
- The interpreter starts at program position 0 0 0 with no offsets, in mm for rs274 (the module's
  default is inches, so the worker executes ``G21`` first, as AXIS does for a metric machine).
- Errors: rs274 exits with status 1 and writes the message and then the offending block's text to
  stderr (after its ``executing`` banner); the module returns an error code above ``gcode.MIN_ERROR``,
  the source line, and ``gcode.strerror(code)`` gives the same message.

The motions are *collapsed*: feed-rate calls, offsets, planes and units are folded into the motions
they govern, and what is not motion (spindle, coolant, comments, tool changes) is left out.
Zero-length traverses and feeds are dropped (rs274 emits them, axislab drops them at reading):
:func:`normalised` does it on both sides before comparing.

This file imports only the standard library at module level: it is also the worker script run by
``/usr/bin/python3`` (``python3 linuxcnc_oracle.py --gcode-worker PROGRAM [TOOLTABLE]``).
"""

import dataclasses
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass

RS274 = "/usr/bin/rs274"
SYSTEM_PYTHON = "/usr/bin/python3"
GCODE_MODULE_DIR = "/usr/lib/python3/dist-packages"
TOOLDATA_LIB = "/lib/libtooldata.so.0"
#: The tool table both sides read (inches, as rs274's standalone canon takes it): without one, rs274 and
#: the gcode module disagree on tool lengths and many programs stop at "tool not found".
TOOL_TABLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "oracle-tools.tbl")
MM_PER_INCH = 25.4
#: Tolerance of the full-precision view [mm]: the issue's 1e-6 in program units, taken in mm.
FULL_PRECISION_MM = 1e-6
#: rs274 prints 4 decimals: half a unit of the last one, in program units.
PRINTED_HALF_UNIT = 5e-5
#: Moves shorter than this [mm] are the zero-length moves both sides drop.
ZERO_LENGTH_MM = 1e-9
TIMEOUT_S = 60
#: Where Debian's packages put their part programs (searched at test time).
SHIPPED_DIRS = ("/usr/share/linuxcnc/ncfiles", "/usr/share/doc/linuxcnc/examples", "/usr/share/axis/images")
_PLANES = {"XY": "G17", "XZ": "G18", "YZ": "G19", 1: "G17", 3: "G18", 2: "G19"}
#: Plane -> indices (first, second, axis) of ARC_FEED's first/second in-plane axes and its normal axis.
_ARC_AXES = {"G17": (0, 1, 2), "G18": (2, 0, 1), "G19": (1, 2, 0)}
_STOPS = {"PROGRAM_STOP": "M0", "OPTIONAL_PROGRAM_STOP": "M1", "PALLET_SHUTTLE": "M60"}


def rs274_available():
    """Why the oracle cannot run here, or None when it can."""
    if not os.access(RS274, os.X_OK):
        return f"{RS274} is not installed (Debian package linuxcnc-uspace)"
    return None


def gcode_module_available():
    """Why the full-precision view cannot run here, or None when it can."""
    if not os.access(SYSTEM_PYTHON, os.X_OK):
        return f"{SYSTEM_PYTHON} is missing"
    if not any(n.startswith("gcode.") and n.endswith(".so") for n in _listdir(GCODE_MODULE_DIR)):
        return f"LinuxCNC's Python module gcode is not in {GCODE_MODULE_DIR}"
    if not os.path.exists(TOOLDATA_LIB):
        return f"{TOOLDATA_LIB} is missing"
    return None


def _listdir(d):
    try:
        return os.listdir(d)
    except OSError:
        return []


def shipped_programs():
    """Every ``.ngc`` file the LinuxCNC packages install, sorted."""
    found = set()
    for top in SHIPPED_DIRS:
        for root, _, files in os.walk(top):
            found.update(os.path.join(root, f) for f in files if f.lower().endswith(".ngc"))
    return sorted(found)


@dataclass(frozen=True)
class Motion:
    """One canonical motion, in mm and machine coordinates.

    Attributes
    ----------
    kind : {"traverse", "feed", "arc", "dwell", "unmodelled"}
        (``unmodelled``: a motion rs274 prints that the oracle does not model, RIGID_TAP; nothing follows it)
        A dwell stands for G4 and for the program stops (``stop`` says which).
    end : tuple of 3 floats
        X Y Z where the motion ends [mm] (a dwell: where it waits).
    line : int or None
        Source line (the full-precision view and axislab), None where unknown (rs274's stops).
    number : int or None
        The block's N word, where known.
    feed : float or None
        mm/min for feeds and arcs, None for traverses and dwells.
    centre : tuple of 3 floats or None
        Arc centre [mm]; its normal coordinate is the start's.
    plane : {"G17", "G18", "G19"} or None
    turns : int
        ARC_FEED's rotation: signed, +1 for one counter-clockwise sweep.
    sweep : float
        Signed angle turned [rad], positive counter-clockwise seen from the positive normal axis.
    seconds : float
        Dwell time [s].
    stop : {"G4", "M0", "M1", "M60"} or None
    abc : tuple of 3 floats
        A B C as programmed (axislab has none: a program that moves them must be refused).
    tolerance : float
        How far [mm] this motion's numbers may be from the truth (the view's precision).
    """

    kind: str
    end: tuple
    line: int | None = None
    number: int | None = None
    feed: float | None = None
    centre: tuple | None = None
    plane: str | None = None
    turns: int = 0
    sweep: float = 0.0
    seconds: float = 0.0
    stop: str | None = None
    abc: tuple = (0.0, 0.0, 0.0)
    tolerance: float = FULL_PRECISION_MM

    def where(self):
        """``line L`` / ``N n`` for messages."""
        parts = [f"line {self.line}"] if self.line is not None else []
        if self.number is not None:
            parts.append(f"N{self.number}")
        return " ".join(parts) or "line unknown"

    def describe(self):
        """The motion in one line, for a disagreement report."""
        e = ", ".join(f"{v:.9g}" for v in self.end)
        if self.kind == "dwell":
            return f"{self.stop or 'dwell'} {self.seconds:.9g} s at ({e}) [{self.where()}]"
        text = f"{self.kind} to ({e})"
        if self.kind == "arc":
            c = ", ".join(f"{v:.9g}" for v in self.centre)
            text += f" about ({c}) {self.plane} turns {self.turns} sweep {self.sweep:.12g} rad"
        if self.feed is not None:
            text += f" F{self.feed:.9g} mm/min"
        if any(self.abc):
            text += f" ABC {self.abc}"
        return f"{text} [{self.where()}]"


@dataclass(frozen=True)
class OracleRun:
    """What LinuxCNC makes of one program.

    Attributes
    ----------
    path : str
    motions : tuple of Motion
    error : str or None
        LinuxCNC's message where it refused the program (then ``motions`` is what came before).
    error_line : int or None
    how : {"gcode module", "rs274"}
        Which view the motions come from (see the module docstring).
    notes : tuple of str
        Why the full-precision view was not used, where it was not.
    """

    path: str
    motions: tuple
    error: str | None = None
    error_line: int | None = None
    how: str = "gcode module"
    notes: tuple = ()


# --------------------------------------------------------------------------------------------------
# The canonical machine: folds offsets, units, plane and feed into motions (shared by both views).

class _Machine:
    """Turns canonical calls into :class:`Motion` in machine mm.

    ``scale`` is mm per unit of the numbers handed over: 25.4 in inch mode or 1.0 in mm mode for rs274,
    always 25.4 for the module. ``rounding`` is the half unit of the numbers' last printed digit (0 for
    full doubles), from which each motion's tolerance is built.
    """

    def __init__(self, rounding=0.0, module_units=False):
        self.module_units = module_units
        self.scale = MM_PER_INCH if module_units else 1.0
        self.rounding = rounding
        self.g5x = self.g92 = self.tlo = (0.0, 0.0, 0.0)
        self.rotation = 0.0           # degrees
        self.plane = "G17"
        self.feed_mode = 0            # 0 units/min (G94; G93 is converted by the interpreter), 1 per rev
        self.rate = 0.0               # last SET_FEED_RATE [mm/min or mm/rev]
        self.spindle = 0.0            # rpm
        self.pos = (0.0, 0.0, 0.0)    # machine mm
        self.motions = []
        self.line = None
        self.number = None

    def units(self, inch):
        if not self.module_units:
            self.scale = MM_PER_INCH if inch else 1.0

    def _mm(self, v):
        return tuple(float(x) * self.scale for x in v)

    def set_g5x(self, v):
        self.g5x = self._mm(v)

    def set_g92(self, v):
        self.g92 = self._mm(v)

    def set_tlo(self, v):
        self.tlo = self._mm(v)

    def set_rate(self, f):
        self.rate = float(f) * self.scale

    def machine(self, p):
        """Program point ``p`` [mm] in machine coordinates (emccanon's rotate_and_offset_pos)."""
        x, y, z = (p[i] + self.g92[i] for i in range(3))
        if self.rotation:
            t = math.radians(self.rotation)
            x, y = x * math.cos(t) - y * math.sin(t), x * math.sin(t) + y * math.cos(t)
        return (x + self.g5x[0] + self.tlo[0], y + self.g5x[1] + self.tlo[1], z + self.g5x[2] + self.tlo[2])

    def _tolerance(self):
        if not self.rounding:
            return FULL_PRECISION_MM
        # Each printed term that adds up to a machine coordinate carries its own rounding.
        terms = 1 + sum(any(v) for v in (self.g5x, self.g92, self.tlo))
        tol = terms * self.rounding * self.scale
        if self.rotation:   # the angle is printed with 4 decimals of a degree too
            reach = math.hypot(*self.pos[:2]) + math.hypot(*self.g92[:2])
            tol += reach * math.radians(self.rounding)
        return tol + 1e-9

    def _feed(self):
        return self.rate * self.spindle if self.feed_mode == 1 else self.rate

    def straight(self, rapid, v, abc):
        end = self.machine(self._mm(v))
        self.motions.append(Motion("traverse" if rapid else "feed", end, self.line, self.number,
                                   None if rapid else self._feed(), abc=tuple(map(float, abc)),
                                   tolerance=self._tolerance()))
        self.pos = end

    def arc(self, first_end, second_end, first_axis, second_axis, rotation, axis_end, abc):
        a, b, n = _ARC_AXES[self.plane]
        start = self.pos
        prog_end, prog_centre = [0.0] * 3, [0.0] * 3
        prog_end[a], prog_end[b], prog_end[n] = first_end, second_end, axis_end
        prog_centre[a], prog_centre[b] = first_axis, second_axis
        end = self.machine(self._mm(prog_end))
        centre = list(self.machine(self._mm(prog_centre)))
        centre[n] = start[n]
        rotation = int(rotation)
        tol = self._tolerance()
        t0 = math.atan2(start[b] - centre[b], start[a] - centre[a])
        t1 = math.atan2(end[b] - centre[b], end[a] - centre[a])
        base = ((t1 - t0) if rotation > 0 else (t0 - t1)) % (2 * math.pi)
        if math.hypot(end[a] - start[a], end[b] - start[b]) <= max(tol, ZERO_LENGTH_MM) or base == 0.0:
            base = 2 * math.pi       # end at the start: a full circle
        sweep = math.copysign(base + 2 * math.pi * (abs(rotation) - 1), rotation)
        self.motions.append(Motion("arc", end, self.line, self.number, self._feed(), tuple(centre), self.plane,
                                   rotation, sweep, abc=tuple(map(float, abc)), tolerance=tol))
        self.pos = end

    def dwell(self, seconds, stop="G4"):
        tol = self.rounding + 1e-12 if self.rounding else FULL_PRECISION_MM
        self.motions.append(Motion("dwell", self.pos, self.line, self.number, seconds=float(seconds), stop=stop,
                                   tolerance=tol))


# --------------------------------------------------------------------------------------------------
# The printed view: rs274 -g

_CALL = re.compile(r"^\s*\d+\s+(N\d*\s*|N\.{5}\s+)?([A-Z_0-9]+)\((.*)\)\s*$")


def run_rs274(path, tooltable=None, timeout=TIMEOUT_S):
    """Run ``rs274 -g`` on ``path`` in a fresh directory.

    Returns
    -------
    (text, returncode, stderr) : (str, int, str)
        The canonical output, rs274's exit status (1 when the interpreter refused the program, -9 on
        a timeout) and its stderr (the message and the offending block on an error).
    """
    path = os.path.abspath(path)
    with tempfile.TemporaryDirectory(prefix="rs274-") as d:
        cmd = [RS274, "-g", "-v", os.path.join(d, "rs274ngc.var")]
        if tooltable:
            cmd += ["-t", os.path.abspath(tooltable)]
        out = os.path.join(d, "out.txt")
        cmd += [path, out]
        env = dict(os.environ, HOME=d)
        try:
            p = subprocess.run(cmd, cwd=d, env=env, stdin=subprocess.DEVNULL, capture_output=True,
                               timeout=timeout)
            rc, err = p.returncode, (p.stdout + p.stderr).decode("utf-8", "replace")
        except subprocess.TimeoutExpired:
            rc, err = -9, f"rs274 did not finish in {timeout} s"
        try:
            with open(out, encoding="utf-8", errors="replace") as f:
                text = f.read()
        except OSError:
            text = ""
    return text, rc, err


def _rs274_error(rc, err):
    """rs274's message from its stderr: the first line that is not its banner."""
    # "executing" is its banner; "link (updating variable file)" a warning about the fresh .var file.
    lines = [ln.strip() for ln in err.splitlines()
             if ln.strip() and ln.strip() != "executing" and not ln.startswith("link (updating variable file)")]
    if rc == 0 and not lines:
        return None
    if rc == 0:
        return None
    return lines[0] if lines else f"rs274 exited with status {rc}"


def parse_rs274(text):
    """rs274's canonical output as a list of :class:`Motion` (4-decimal precision).

    Examples
    --------
    >>> out = '''    1 N..... USE_LENGTH_UNITS(CANON_UNITS_INCHES)
    ...     2 N10    SET_FEED_RATE(10.0000)
    ...     3 N10    STRAIGHT_FEED(1.0000, 0.0000, 0.0000, 0.0000, 0.0000, 0.0000)'''
    >>> m = parse_rs274(out)[0]
    >>> m.kind, m.end, m.feed, m.number
    ('feed', (25.4, 0.0, 0.0), 254.0, 10)
    """
    mach = _Machine(rounding=PRINTED_HALF_UNIT)
    pallet = False
    for raw in text.splitlines():
        m = _CALL.match(raw)
        if not m:
            continue
        n, name, args = m.group(1), m.group(2), m.group(3)
        n = (n or "").strip()
        mach.number = int(n[1:]) if len(n) > 1 and n[1:].isdigit() else None
        nums = [float(x) for x in re.findall(r"[-+]?\d+\.?\d*(?:[eE][-+]?\d+)?|[-+]?nan|[-+]?inf", args)] \
            if name not in ("USE_LENGTH_UNITS", "SELECT_PLANE", "COMMENT", "MESSAGE") else []
        if name == "USE_LENGTH_UNITS":
            mach.units("INCHES" in args)
        elif name == "SET_G5X_OFFSET":
            mach.set_g5x(nums[1:4])
        elif name == "SET_G92_OFFSET":
            mach.set_g92(nums[0:3])
        elif name == "SET_XY_ROTATION":
            mach.rotation = nums[0]
        elif name == "USE_TOOL_LENGTH_OFFSET":
            mach.set_tlo(nums[0:3])
        elif name == "SELECT_PLANE":
            mach.plane = _PLANES[args.strip().rsplit("_", 1)[-1]]
        elif name == "SET_FEED_MODE":
            mach.feed_mode = int(nums[1])
        elif name == "SET_FEED_RATE":
            mach.set_rate(nums[0])
        elif name == "SET_SPINDLE_SPEED":
            mach.spindle = nums[-1]
        elif name in ("STRAIGHT_TRAVERSE", "STRAIGHT_FEED", "STRAIGHT_PROBE"):
            mach.straight(name == "STRAIGHT_TRAVERSE", nums[0:3], nums[3:6])
        elif name == "ARC_FEED":
            mach.arc(*nums[0:6], nums[6:9])
        elif name == "DWELL":
            mach.dwell(nums[0])
        elif name == "PALLET_SHUTTLE":
            pallet = True            # M60 if PROGRAM_STOP follows, M30 (no stop) if PROGRAM_END does
        elif name == "PROGRAM_STOP" and pallet:
            pallet = False
            mach.dwell(0.0, "M60")
        elif name in _STOPS:
            mach.dwell(0.0, _STOPS[name])
        elif name == "PROGRAM_END":
            pallet = False
        elif name == "RIGID_TAP":
            # Spindle-synchronised: no motion the oracle models. The motions end here, so a reader
            # that accepted the program would be caught by the motion count.
            mach.motions.append(Motion("unmodelled", mach.motions[-1].end if mach.motions else (0.0, 0.0, 0.0),
                                       None, None))
            break
    return mach.motions


# --------------------------------------------------------------------------------------------------
# The full-precision view: LinuxCNC's gcode module, in Debian's Python, in a subprocess

class _Canon:
    """The callbacks ``gcode.parse`` makes (gcodemodule.cc): each must exist, or the module crashes."""

    def __init__(self, parameter_file, mach, tooldata=None):
        self.parameter_file = parameter_file
        self.m = mach
        self.tooldata = tooldata

    def next_line(self, linecode):
        self.m.line = linecode.sequence_number
        self.m.spindle = float(linecode.speed)

    def comment(self, text):
        # The module does not pass SET_FEED_MODE on; the interpreter says the mode in a comment too.
        if text.startswith("interpreter: feed mode set to"):
            self.m.feed_mode = 1 if "revolution" in text else 0

    def message(self, text):
        pass

    def straight_traverse(self, x, y, z, a, b, c, u, v, w):
        self.m.straight(True, (x, y, z), (a, b, c))

    def straight_feed(self, x, y, z, a, b, c, u, v, w):
        self.m.straight(False, (x, y, z), (a, b, c))

    straight_probe = straight_feed

    def rigid_tap(self, x, y, z):
        raise RuntimeError("RIGID_TAP (G33.1) is not modelled by the oracle")

    def arc_feed(self, first_end, second_end, first_axis, second_axis, rotation, axis_end, a, b, c, u, v, w):
        self.m.arc(first_end, second_end, first_axis, second_axis, rotation, axis_end, (a, b, c))

    def dwell(self, seconds):
        self.m.dwell(seconds)

    def set_g5x_offset(self, index, x, y, z, a, b, c, u=0, v=0, w=0):
        self.m.set_g5x((x, y, z))

    def set_g92_offset(self, x, y, z, a, b, c, u=0, v=0, w=0):
        self.m.set_g92((x, y, z))

    def set_xy_rotation(self, degrees):
        self.m.rotation = degrees

    def tool_offset(self, x, y, z, a, b, c, u, v, w):
        self.m.set_tlo((x, y, z))

    def set_plane(self, plane):
        self.m.plane = _PLANES[plane]

    def set_feed_rate(self, rate):
        self.m.set_rate(rate)

    def set_traverse_rate(self, rate):
        pass

    def set_feed_mode(self, mode):
        self.m.feed_mode = mode

    def change_tool(self, pocket):
        pass

    def user_defined_function(self, number, p, q):
        pass

    def get_block_delete(self):
        return False

    def get_tool(self, index):
        # The interpreter asks the canon for a tool-table entry by its index in LinuxCNC's tool memory
        # map (which the worker filled from the tool table): read it back from there.
        if self.tooldata is None:
            return (-1,) + (0.0,) * 12 + (0,)
        return self.tooldata(index)

    def get_axis_mask(self):
        return 0x3F                 # X Y Z A B C, as rs274's standalone canon

    def get_external_angular_units(self):
        return 1.0

    def get_external_length_units(self):
        return 1 / MM_PER_INCH      # inches, as rs274's standalone canon (tool table, parameters)

    def check_abort(self):
        return False


def _gcode_worker(program, tooltable=None):
    """Run in Debian's Python: parse ``program`` with the gcode module, print JSON to stdout."""
    import ctypes

    home = os.environ["HOME"]
    lib = ctypes.CDLL(TOOLDATA_LIB)
    lib._Z17tool_mmap_creatorPK13EMC_TOOL_STATi(None, 0)        # tool_mmap_creator(NULL, 0)
    if tooltable:
        if lib._Z13tooldata_loadPKcPPc(tooltable.encode(), None):   # tooldata_load(file, NULL)
            print(json.dumps({"error": f"tool table {tooltable} could not be loaded", "line": 0, "motions": []}))
            return

    class Pose(ctypes.Structure):
        _fields_ = [(n, ctypes.c_double) for n in "xyzabcuvw"]

    class ToolEntry(ctypes.Structure):      # CANON_TOOL_TABLE (src/emc/nml_intf/emctool.h)
        _fields_ = [("toolno", ctypes.c_int), ("pocketno", ctypes.c_int), ("offset", Pose),
                    ("diameter", ctypes.c_double), ("frontangle", ctypes.c_double),
                    ("backangle", ctypes.c_double), ("orientation", ctypes.c_int)]

    get = lib._Z12tooldata_getP16CANON_TOOL_TABLEi
    get.argtypes = [ctypes.POINTER(ToolEntry), ctypes.c_int]

    def tooldata(index):
        t = ToolEntry()
        if get(ctypes.byref(t), int(index)) != 0:       # IDX_OK
            return (-1,) + (0.0,) * 12 + (0,)
        o = t.offset
        return (t.toolno, o.x, o.y, o.z, o.a, o.b, o.c, o.u, o.v, o.w, t.diameter, t.frontangle, t.backangle,
                t.orientation)

    sys.path.insert(0, GCODE_MODULE_DIR)
    import gcode

    mach = _Machine(module_units=True)
    canon = _Canon(os.path.join(home, "rs274ngc.var"), mach, tooldata)
    result, line = gcode.parse(program, canon, ["G21"], "")
    error = gcode.strerror(result) if result > gcode.MIN_ERROR else None
    print(json.dumps({"error": error, "line": line, "motions": [dataclasses.asdict(m) for m in mach.motions]}))


def run_gcode_module(path, tooltable=None, timeout=TIMEOUT_S):
    """The full-precision view of ``path``.

    Returns
    -------
    (motions, error, error_line, failure) : (list of Motion, str or None, int or None, str or None)
        ``failure`` says why the view gave nothing (a crash, a timeout), else None.
    """
    path = os.path.abspath(path)
    with tempfile.TemporaryDirectory(prefix="gcode-") as d:
        cmd = [SYSTEM_PYTHON, "-S", os.path.abspath(__file__), "--gcode-worker", path]
        if tooltable:
            cmd.append(os.path.abspath(tooltable))
        env = {"HOME": d, "PATH": "/usr/bin:/bin", "LANG": "C.UTF-8", "PYTHONDONTWRITEBYTECODE": "1"}
        try:
            p = subprocess.run(cmd, cwd=d, env=env, stdin=subprocess.DEVNULL, capture_output=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            return [], None, None, f"the gcode module did not finish in {timeout} s"
    if p.returncode != 0:
        tail = p.stderr.decode("utf-8", "replace").strip().splitlines()[-1:] or [""]
        return [], None, None, f"the gcode module worker exited with status {p.returncode} {tail[0]}".strip()
    try:
        out = json.loads(p.stdout.decode("utf-8").strip().splitlines()[-1])
    except (ValueError, IndexError):
        return [], None, None, "the gcode module worker printed no result"
    motions = [Motion(**{k: tuple(v) if isinstance(v, list) else v for k, v in m.items()}) for m in out["motions"]]
    return motions, out["error"], out["line"] if out["error"] else None, None


# --------------------------------------------------------------------------------------------------
# Both views together

def _consistent(full, printed):
    """Where the module's and rs274's motions differ beyond rs274's precision: a message, or None."""
    if len(full) != len(printed):
        return f"the gcode module has {len(full)} motions and rs274 {len(printed)}"
    for i, (f, p) in enumerate(zip(full, printed)):
        why = _differs(f, p, p.tolerance)
        if why:
            return f"motion {i + 1} ({f.where()}): {why}"
    return None


def oracle(path, tooltable=TOOL_TABLE):
    """LinuxCNC's canonical motions for the program in ``path``.

    Returns
    -------
    OracleRun
    """
    text, rc, err = run_rs274(path, tooltable)
    printed = parse_rs274(text)
    rs_error = _rs274_error(rc, err)
    why_not = gcode_module_available()
    if why_not is None:
        full, error, line, why_not = run_gcode_module(path, tooltable)
    if why_not is None:
        if (error is None) != (rs_error is None):
            why_not = f"the gcode module says {error!r} and rs274 {rs_error!r}"
    if why_not is None:
        moving = [m for m in printed if m.stop in (None, "G4")]
        why_not = _consistent(full, moving)
    if why_not is None:
        # rs274's stops spliced in where they come in its sequence, with the N word it printed.
        merged, k = [], 0
        for m in printed:
            if m.stop in (None, "G4"):
                merged.append(dataclasses.replace(full[k], number=m.number))
                k += 1
            else:
                merged.append(dataclasses.replace(m, tolerance=FULL_PRECISION_MM,
                                                  end=merged[-1].end if merged else m.end))
        return OracleRun(str(path), tuple(merged), error, line, "gcode module")
    return OracleRun(str(path), tuple(printed), rs_error, None, "rs274", (why_not,))


# --------------------------------------------------------------------------------------------------
# axislab's side and the comparison

def axislab_motions(program):
    """An :class:`axislab.contour.gcode.Program` as canonical motions (its moves are already machine mm).

    Examples
    --------
    >>> from axislab.contour.gcode import parse
    >>> [m.kind for m in axislab_motions(parse("G0 X1\\nG1 X2 F100\\nG2 X4 I1"))]
    ['traverse', 'feed', 'arc']
    """
    out = []
    for mv in program.moves:
        end = tuple(float(v) for v in mv.end)
        line, number = mv.line, mv.number
        if mv.kind == "dwell":
            out.append(Motion("dwell", end, line, number, seconds=float(getattr(mv, "seconds", 0.0)),
                              stop=getattr(mv, "stop", None) or "G4"))
        elif mv.kind == "line":
            out.append(Motion("traverse" if mv.rapid else "feed", end, line, number,
                              None if mv.rapid else float(mv.feed)))
        elif mv.kind == "arc":
            sweep = float(mv.sweep)
            turns = int(math.copysign(max(1, math.ceil(abs(sweep) / (2 * math.pi) - 1e-9)), sweep))
            out.append(Motion("arc", end, line, number, float(mv.feed), tuple(float(v) for v in mv.centre),
                              mv.plane, turns, sweep))
        else:
            raise ValueError(f"axislab move of kind {mv.kind!r} at line {line}: the oracle knows line, arc, dwell")
    return out


def normalised(motions, start=(0.0, 0.0, 0.0)):
    """``motions`` without zero-length traverses and feeds (rs274 emits them; axislab drops them)."""
    out, pos = [], tuple(start)
    for m in motions:
        if m.kind in ("traverse", "feed") and math.dist(m.end, pos) <= max(ZERO_LENGTH_MM, m.tolerance) \
                and not any(m.abc):
            continue
        out.append(m)
        pos = m.end
    return out


def _apart(p, q):
    """The largest coordinate difference between two points [mm]."""
    return max(abs(x - y) for x, y in zip(p, q))


def _differs(a, b, tol):
    """Why motion ``b`` is not motion ``a`` within ``tol`` mm (feeds: mm/min, dwells: s), or None."""
    if a.kind != b.kind:
        return f"a {a.kind} against a {b.kind}"
    if a.kind == "dwell":
        if a.stop != b.stop:
            return f"stop {a.stop} against {b.stop}"
        if abs(a.seconds - b.seconds) > tol:
            return f"dwell {a.seconds!r} s against {b.seconds!r} s"
        return None
    # Each coordinate to the tolerance: rs274 rounds each printed coordinate on its own.
    d = _apart(a.end, b.end)
    if not d <= tol:
        return f"end points {d:.3g} mm apart"
    if any(abs(p - q) > tol for p, q in zip(a.abc, b.abc)):
        return f"A B C {a.abc} against {b.abc}"
    # Feeds [mm/min] to the same absolute tolerance (and the last bits of a double).
    if (a.feed is None) != (b.feed is None) or (a.feed is not None and
                                                 not abs(a.feed - b.feed) <= tol + 1e-12 * abs(a.feed)):
        return f"feed {a.feed!r} against {b.feed!r} mm/min"
    if a.kind == "arc":
        if a.plane != b.plane:
            return f"plane {a.plane} against {b.plane}"
        d = _apart(a.centre, b.centre)
        if not d <= tol:
            return f"centres {d:.3g} mm apart"
        if a.turns != b.turns:
            return f"turns {a.turns} against {b.turns}"
        ia, ib, _ = _ARC_AXES[a.plane]
        radius = max(math.hypot(a.end[ia] - a.centre[ia], a.end[ib] - a.centre[ib]), ZERO_LENGTH_MM)
        # Each of the start, the end and the centre may be off by the tolerance in each coordinate.
        if not abs(a.sweep - b.sweep) * radius <= 6 * tol:
            return f"sweep {a.sweep!r} against {b.sweep!r} rad"
    return None


@dataclass(frozen=True)
class Disagreement:
    """The first motion where axislab and LinuxCNC differ."""

    index: int
    why: str
    linuxcnc: Motion | None
    axislab: Motion | None

    def __str__(self):
        lc = self.linuxcnc.describe() if self.linuxcnc else "nothing (LinuxCNC's motions end here)"
        ax = self.axislab.describe() if self.axislab else "nothing (axislab's moves end here)"
        return f"motion {self.index + 1}: {self.why}\n  LinuxCNC: {lc}\n  axislab:  {ax}"


def compare(linuxcnc, axislab):
    """The first :class:`Disagreement` between two motion lists (normalised first), or None."""
    lc, ax = normalised(linuxcnc), normalised(axislab)
    for i, (a, b) in enumerate(zip(lc, ax)):
        why = _differs(a, b, a.tolerance)
        if why:
            return Disagreement(i, why, a, b)
    if len(lc) != len(ax):
        i = min(len(lc), len(ax))
        return Disagreement(i, f"LinuxCNC has {len(lc)} motions and axislab {len(ax)}",
                            lc[i] if i < len(lc) else None, ax[i] if i < len(ax) else None)
    return None


# --------------------------------------------------------------------------------------------------
# Classification and the tally (one place for the test and tools/linuxcnc_tally.py)

CATEGORIES = ("agree", "refused", "linuxcnc_error", "disagree", "crash")
_UNSUPPORTED = re.compile(r"unsupported|not supported|unknown word|not implemented", re.I)


@dataclass(frozen=True)
class Verdict:
    """How one program fares.

    ``category`` is one of :data:`CATEGORIES`; ``reason`` the refusal's feature (``"G64"``, ``"M3"``,
    ``"#"``), LinuxCNC's message, the disagreement or the crash; ``named`` whether an axislab refusal
    names an unsupported feature; ``detail`` the full message.
    """

    path: str
    category: str
    reason: str = ""
    detail: str = ""
    named: bool = True
    how: str = ""
    motions: int = 0


def feature(error):
    """The feature an axislab GcodeError refuses: ``G64``, ``M3``, ``S``, ``#``, ``[``, ``O``..."""
    word = str(getattr(error, "word", "") or "")
    m = re.match(r"([A-Za-z])\s*([-+]?\d*\.?\d*)", word)
    if m and m.group(1).upper() in "GM" and m.group(2):
        number = float(m.group(2))
        return f"{m.group(1).upper()}{number:g}"
    if m:
        return m.group(1).upper()
    return word[:1] or type(error).__name__


def classify(path, run=None, read=None, tooltable=TOOL_TABLE):
    """The :class:`Verdict` for ``path``: LinuxCNC's run (``run``, else :func:`oracle`) against axislab's.

    ``read`` reads a file into an ``axislab.contour.gcode.Program`` (default: ``axislab.contour.gcode.read``
    with the tool table ``tooltable``, read as inches, the table LinuxCNC's side is given).
    """
    from axislab.exceptions import InputError

    if read is None:
        from axislab.contour.gcode import read as read_program, read_tool_table

        tools = read_tool_table(tooltable, units="in") if tooltable else None

        def read(p):
            return read_program(p, tools=tools)
    run = run if run is not None else oracle(path, tooltable)
    if run.error:
        line = f" (line {run.error_line})" if run.error_line else ""
        return Verdict(str(path), "linuxcnc_error", run.error, f"{run.error}{line}", how=run.how)
    try:
        program = read(path)
        mine = axislab_motions(program)
    except InputError as e:
        named = bool(_UNSUPPORTED.search(str(getattr(e, "problem", "")) or str(e)))
        return Verdict(str(path), "refused", feature(e), str(e), named, run.how, len(run.motions))
    except Exception as e:  # noqa: BLE001 - a crash is what this verdict reports
        return Verdict(str(path), "crash", type(e).__name__, f"{type(e).__name__}: {e}", how=run.how)
    diff = compare(list(run.motions), mine)
    if diff:
        split = _toolchange_split(path)
        if split is not None:
            # A second opinion on the same program with the offset on its own line (see _TOOLCHANGE).
            with tempfile.TemporaryDirectory(prefix="oracle-split-") as d:
                other = os.path.join(d, os.path.basename(str(path)))
                with open(other, "w", encoding="utf-8") as f:
                    f.write(split)
                again = oracle(other, tooltable)
            if again.error is None and compare(list(again.motions), mine) is None:
                return Verdict(str(path), "agree", "tool change and offset split", how=again.how,
                               motions=len(again.motions))
        return Verdict(str(path), "disagree", diff.why, str(diff), how=run.how, motions=len(run.motions))
    return Verdict(str(path), "agree", how=run.how, motions=len(run.motions))


#: A line that changes the tool (M6) and applies a length offset (G43, G43.1, G43.2, G49) and moves no
#: axis. LinuxCNC's interpreter re-reads its position from the canon after a tool change, and the
#: standalone canons (rs274's and the gcode module's) return the last programmed position without the
#: new offset: the next move then carries the whole offset into Z, where a machine, whose motion
#: controller reports the real position, does not move. The same line split in two (M6, then the
#: offset) shows no such jump in LinuxCNC, and is what axislab is compared with when the first
#: comparison fails.
_TOOLCHANGE = re.compile(r"^(?P<change>[^;(]*?\bM0*6\b[^;(]*?)(?P<offset>\bG4(?:3(?:\.[12])?|9)\b[^;(]*)"
                         r"(?P<rest>[;(].*)?$", re.I)


def _toolchange_split(path):
    """The program's text with each M6 + length-offset line split in two, or None where there is none."""
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            lines = f.read().splitlines()
    except OSError:
        return None
    out, changed = [], False
    for line in lines:
        m = _TOOLCHANGE.match(line)
        if m and not re.search(r"[XYZABCUVW]\s*[-+.\d\[#]", m.group("change") + m.group("offset"), re.I):
            out += [m.group("change").rstrip(), m.group("offset").rstrip() + " " + (m.group("rest") or "")]
            changed = True
        else:
            out.append(line)
    return "\n".join(out) + "\n" if changed else None


def tally(verdicts, top=15):
    """The tally as markdown: counts per category, then the refusals' features, most frequent first."""
    verdicts = list(verdicts)
    counts = {c: sum(v.category == c for v in verdicts) for c in CATEGORIES}
    out = ["| category | programs |", "|---|---:|"]
    out += [f"| {c} | {counts[c]} |" for c in CATEGORIES]
    out.append(f"| **total** | {len(verdicts)} |")
    refused = [v for v in verdicts if v.category == "refused"]
    if refused:
        other = sum(not v.named for v in refused)
        out += ["", f"Refusals by the first unsupported word ({other} of {len(refused)} refusals name no "
                "unsupported feature: a malformed-word or radius message where LinuxCNC runs the program):", "",
                "| feature | programs |", "|---|---:|"]
        by = {}
        for v in refused:
            by[v.reason] = by.get(v.reason, 0) + 1
        for name, n in sorted(by.items(), key=lambda kv: (-kv[1], kv[0]))[:top]:
            out.append(f"| `{name}` | {n} |")
    errors = [v for v in verdicts if v.category == "linuxcnc_error"]
    if errors:
        out += ["", "LinuxCNC's own refusals (no INI file, subroutine path, tool table or remap here):", "",
                "| rs274 message | programs |", "|---|---:|"]
        by = {}
        for v in errors:
            key = re.sub(r"(M-code greater than 199: |Unknown m code used: |tool )\S+", r"\1…", v.reason)
            key = re.sub(r"file:\S+ seeking o-word: \S+ from line: \d+", "a subroutine file", key)
            key = re.sub(r"#<[^>]*>", "#<…>", key)
            by[key] = by.get(key, 0) + 1
        for name, n in sorted(by.items(), key=lambda kv: (-kv[1], kv[0]))[:top]:
            out.append(f"| {name.replace('|', '/')} | {n} |")
    return "\n".join(out)


if __name__ == "__main__" and len(sys.argv) >= 3 and sys.argv[1] == "--gcode-worker":
    _gcode_worker(sys.argv[2], sys.argv[3] if len(sys.argv) > 3 else None)
