"""LinuxCNC's NGC dialect of RS-274: the interpreter behind :func:`axislab.contour.gcode.parse`.

- :mod:`~axislab.contour.ngc.lexer` reads a line into a block of compiled words;
- :mod:`~axislab.contour.ngc.expressions` compiles numbers, parameters, ``[expressions]`` and functions;
- :mod:`~axislab.contour.ngc.parameters` keeps numbered, global and local parameters;
- :mod:`~axislab.contour.ngc.interpreter` holds the machine state and runs the program;
- :mod:`~axislab.contour.ngc.block` executes one block in LinuxCNC's order of execution;
- :mod:`~axislab.contour.ngc.control` runs O-word subroutines and loops;
- :mod:`~axislab.contour.ngc.cycles` expands the canned cycles;
- :mod:`~axislab.contour.ngc.codes` lists the G and M codes, executed, ignored or refused.
"""
