"""NGC parameters: numbered ``#1``-``#5601``, named globals ``#<_name>``, locals ``#<name>`` per call level.

As in LinuxCNC (G-code reference, "Parameters"): a numbered parameter never set reads 0; a named one
must be assigned before it is read (``EXISTS[#<name>]`` asks). A name that starts with ``_`` is global,
any other is local to the subroutine call that assigned it (the main program is level 0). Names are
case-insensitive and spaces inside them are ignored (the reader has removed them). Some names and
numbers are the interpreter's state, computed when read and refused when assigned (``#<_x>``, ``#5420``,
...): the interpreter registers them with :meth:`Parameters.predefine`.

Stored offsets (``#5161``-``#5389``, ``#5211``-``#5219``, tool offsets) are in mm here, the units of an
axislab machine; LinuxCNC keeps them in the machine's units too (``rs274`` run without an INI file uses
inches, so those numbers read 25.4 times smaller there).
"""

from axislab.contour.ngc.expressions import MAX_NUMBERED, EvalProblem, parameter_number

__all__ = ["MAX_NUMBERED", "Parameters"]


class Parameters:
    """The parameter store of one run of the interpreter."""

    def __init__(self):
        self.numbered = {}
        self.globals = {}
        self.frames = [{}]
        self._named_state = {}
        self._numbered_state = {}

    def predefine(self, named=None, numbered=None):
        """Register read-only parameters: name or number -> function of no argument giving the value."""
        self._named_state.update(named or {})
        self._numbered_state.update(numbered or {})

    #: The parameter number ``n`` (a float read from the program) as an int, checked.
    index = staticmethod(parameter_number)

    def get_number(self, k):
        """The value of ``#k`` for a parameter number ``k`` already checked by :meth:`index`."""
        f = self._numbered_state.get(k)
        if f is not None:
            return float(f())
        return self.numbered.get(k, 0.0)

    def get(self, n):
        """The value of ``#n``."""
        return self.get_number(parameter_number(n))

    def set(self, n, value):
        """Assign ``#n = value``."""
        k = self.index(n)
        if k in self._numbered_state:
            raise EvalProblem(f"#{k} is read-only (the interpreter's state)", "a parameter that may be assigned")
        self.numbered[k] = value

    def get_named(self, name):
        """The value of ``#<name>``."""
        f = self._named_state.get(name)
        if f is not None:
            return float(f())
        table = self.globals if name.startswith("_") else self.frames[-1]
        try:
            return table[name]
        except KeyError:
            scope = "global" if name.startswith("_") else "local"
            raise EvalProblem(f"named parameter #<{name}> is not defined ({scope})",
                              f"#<{name}> assigned before it is read, or EXISTS[#<{name}>] to ask") from None

    def set_named(self, name, value):
        """Assign ``#<name> = value`` (global for ``_name``, else local to the current call level)."""
        if name in self._named_state:
            raise EvalProblem(f"#<{name}> is read-only (the interpreter's state)", "a parameter that may be assigned")
        (self.globals if name.startswith("_") else self.frames[-1])[name] = value

    def set_state(self, name, value):
        """Set an interpreter-owned global such as ``#<_value>`` (bypasses the read-only check)."""
        self.globals[name] = value

    def exists(self, name):
        """Whether ``#<name>`` can be read."""
        if name in self._named_state:
            return True
        return name in (self.globals if name.startswith("_") else self.frames[-1])
