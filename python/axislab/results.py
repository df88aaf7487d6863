"""The one result protocol every axislab result follows, and the report a command returns.

Every result class has

- ``to_dict()``: JSON-ready (plain ``dict``/``list``/``str``/``float``/``int``/``bool``/``None``), with
  keys that carry their unit as a suffix (``traverse_time_s``, ``max_path_error_blu``; the convention is
  :data:`UNIT_SUFFIXES` and ``docs/results.md``);
- ``table()``: the text the CLI prints;
- ``figures()``: ``{name: matplotlib Figure}``, drawn when called (registered with pyplot when pyplot
  is imported, so ``plt.show()`` shows them);
- ``timeseries()``: where there are time series, ``{column: 1-D array}`` with unit-suffixed column
  names (``time_s`` first), all of one length; ``None`` otherwise;
- ``status``: ``"ok"`` or what went wrong (``diverged``, ``feed_hold_timeout``, ``out_of_tolerance``,
  ...), and ``ok``.

A command returns a :class:`Report`: its ``to_dict()`` is the JSON envelope ``{"axislab": VERSION,
"command": ..., "scenario": PATH or None, "title": ..., "results": [...]}`` with one ``to_dict()`` per
result, so that ``axislab X --json`` prints ``json.dumps(report.to_dict())``.

Examples
--------
>>> jsonable({"a": np.float64(1.5), "b": float("inf"), "c": 2 + 1j, "d": np.arange(2)})
{'a': 1.5, 'b': None, 'c': [2.0, 1.0], 'd': [0, 1]}
>>> r = Report("demo", None, "a demo", [])
>>> sorted(r.to_dict()), r.ok, r.exit_code
(['axislab', 'command', 'results', 'scenario', 'title'], True, 0)
"""

from __future__ import annotations

import dataclasses
import math
import re

import numpy as np

#: Unit suffixes of the JSON keys and time-series columns (docs/results.md). A key that holds a
#: physical quantity ends in one of these; a pure number (a gain, a ratio, a count) has none.
UNIT_SUFFIXES = {
    "_s": "second", "_ms": "millisecond", "_hz": "hertz", "_rad_s": "radian per second",
    "_rad_s2": "radian per second squared", "_rpm": "revolution per minute", "_rad": "radian",
    "_deg": "degree", "_blu": "encoder count (basic length unit)", "_blu_s": "BLU per second",
    "_blu_s2": "BLU per second squared", "_um": "micrometre", "_mm": "millimetre", "_m": "metre",
    "_m_s": "metre per second", "_m_s2": "metre per second squared", "_in": "inch", "_a": "ampere",
    "_v": "volt", "_w": "watt", "_n": "newton", "_nm": "newton metre", "_lbf": "pound-force",
    "_t": "tesla", "_a_m": "ampere per metre", "_a_mm2": "ampere per square millimetre", "_k": "kelvin",
    "_kg": "kilogram", "_kg_m2": "kilogram square metre", "_ohm": "ohm", "_j": "joule",
    "_counts": "encoder or converter counts", "_db": "decibel", "_percent": "percent",
    "_g": "standard gravity", "_per_s": "per second", "_s2": "second squared",
    "_m_per_rad": "metre per radian (a transmission ratio)",
}

#: Words that name a physical quantity: a key containing one (as a word) must end in a unit suffix.
QUANTITY_WORDS = ("time", "error", "current", "speed", "velocity", "frequency", "period", "angle",
                  "position", "force", "torque", "voltage", "power", "temperature", "delay", "crossover",
                  "distance", "radius", "width", "length", "duration", "acceleration", "flux", "gap",
                  "inertia", "mass", "lag", "jerk", "eta")


def has_unit_suffix(key):
    """Whether ``key`` ends in one of :data:`UNIT_SUFFIXES`.

    Examples
    --------
    >>> has_unit_suffix("traverse_time_s"), has_unit_suffix("max_path_error")
    (True, False)
    """
    return any(key.endswith(s) for s in UNIT_SUFFIXES)


def names_a_quantity(key):
    """Whether ``key`` contains one of :data:`QUANTITY_WORDS` as a word (``settling_time``: yes); a
    ratio of two like quantities (``inertia_ratio``) is a pure number.

    Examples
    --------
    >>> names_a_quantity("settling_time"), names_a_quantity("inertia_ratio"), names_a_quantity("gain")
    (True, False, False)
    """
    words = key.lower().split("_")
    if words[-1] == "ratio":
        return False
    return any(w in words for w in QUANTITY_WORDS)


def jsonable(x):
    """``x`` as plain JSON values: numpy scalars and arrays to numbers and lists, complex numbers to
    ``[re, im]``, tuples to lists, and every non-finite float (inf, NaN) to ``None``, because JSON has
    no infinity: a quantity that is unbounded or undefined is ``null``, documented per key."""
    if isinstance(x, dict):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple, np.ndarray)):
        return [jsonable(v) for v in x]
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (complex, np.complexfloating)):
        return [jsonable(float(x.real)), jsonable(float(x.imag))]
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        return jsonable(dataclasses.asdict(x))
    return x


def slug(text):
    """A file-name stem: lower-case letters, digits and single dashes.

    Examples
    --------
    >>> slug("Kp=2000 Kd=25000 (best)"), slug("--")
    ('kp-2000-kd-25000-best', 'result')
    """
    return re.sub(r"[^A-Za-z0-9]+", "-", str(text)).strip("-").lower() or "result"


class Result:
    """The protocol's defaults; result classes override what they have.

    Subclasses have a ``name`` (used to name files and figure keys) and a ``status`` (``"ok"`` when
    absent) and implement ``to_dict()`` and ``table()``. (No class attributes here: a dataclass
    would take them as defaults of its fields.)
    """

    @property
    def ok(self):
        """Whether the result is what was asked for (``status == "ok"``)."""
        return getattr(self, "status", "ok") == "ok"

    def to_dict(self):
        """JSON-ready dict of the result, keys with unit suffixes."""
        raise NotImplementedError(f"{type(self).__name__}.to_dict")

    def table(self):
        """The text the CLI prints for this result."""
        raise NotImplementedError(f"{type(self).__name__}.table")

    def figures(self):
        """``{name: Figure}``, drawn now; none by default."""
        return {}

    def timeseries(self):
        """``{column: array}`` with unit-suffixed columns, ``time_s`` first; ``None`` without series."""
        return None


@dataclasses.dataclass(eq=False)
class Report(Result):
    """What a command returns: its results, with the command, scenario and title of the envelope.

    Parameters
    ----------
    command : str
        The subcommand, e.g. ``"contour"`` or ``"design loop"``.
    scenario : str or None
        The scenario (or data) file the results come from.
    title : str
    results : list of Result
    text : str, optional
        The printed table; by default the title and each result's ``table()``.
    """

    command: str
    scenario: str | None
    title: str
    results: list
    text: str | None = None

    @property
    def status(self):
        """``"ok"`` if every result is ok, else the first other status."""
        return next((r.status for r in self.results if not r.ok), "ok")

    @property
    def exit_code(self):
        """0 when every result is ok, 3 when some result is not (docs/cli.md)."""
        return 0 if self.ok else 3

    def to_dict(self):
        """The JSON envelope of a command."""
        from axislab import __version__

        return {"axislab": __version__, "command": self.command, "scenario": self.scenario,
                "title": self.title, "results": [jsonable(r.to_dict()) for r in self.results]}

    def table(self):
        """``text`` if given, else the title and each result's table."""
        if self.text is not None:
            return self.text
        return "\n\n".join([self.title, *(r.table() for r in self.results)])

    def figures(self):
        """Every result's figures; a name shared by two results is prefixed with the result's name."""
        out = {}
        for r in self.results:
            for name, fig in r.figures().items():
                key = name if name not in out else f"{getattr(r, 'name', 'result')}-{name}"
                out[key] = fig
        return out

    def timeseries(self):
        """``{result name: columns}`` for every result that has time series (names made unique)."""
        out = {}
        for i, r in enumerate(self.results):
            cols = r.timeseries()
            if cols:
                name = getattr(r, "name", f"result-{i}")
                key = name if name not in out else f"{name}-{i}"
                out[key] = cols
        return out or None
