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

import gc
import math
import os

from axislab.contour.ngc.interpreter import interpret
from axislab.contour.ngc.moves import PLANES, GcodeError, GcodeMove, Program
from axislab.exceptions import InputError

__all__ = ["PLANES", "GcodeError", "GcodeMove", "Program", "parse", "read", "read_tool_table"]

# The types are defined beside the interpreter but belong to this module's API: messages, reprs and
# pickles name them here.
for _type in (GcodeError, GcodeMove, Program):
    _type.__module__ = __name__
del _type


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
    if not isinstance(text, str):
        raise InputError("program", text, "G-code text (a str)")
    if not isinstance(block_delete, bool):
        raise InputError("block_delete", block_delete, "True or False")
    source = str(source)
    table = None if tools is None else _tools(tools)
    # The interpreter makes no garbage the cycle collector has to find, but a long program makes a few
    # objects per line (a move, its end point, the line's words), and the collector's passes over them
    # all, as they pile up, take a fifth of the time: it is paused while the program runs.
    paused = gc.isenabled()
    gc.disable()
    try:
        it = interpret(text, source, tools=table, block_delete=bool(block_delete))
    finally:
        if paused:
            gc.enable()
    program = Program(tuple(it.moves), source, ignored=tuple(it.ignored.items()), messages=tuple(it.messages),
                      blending=tuple(it.blending), notes=tuple(notes) + tuple(it.notes))
    it.close()
    return program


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

    try:
        name = os.fsdecode(os.fspath(path))
    except TypeError:
        raise InputError("program file", path, "a file name (str or path)") from None
    notes = []
    text = read_text(name, "G-code file", key="program file", fallback="latin-1", notes=notes)
    return parse(text, source=name, tools=tools, block_delete=block_delete, notes=notes)
