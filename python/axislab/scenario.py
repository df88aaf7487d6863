"""Reading scenario files: TOML tables with physical quantities, checked key by key.

Every problem raises :class:`~axislab.ScenarioError` with the dotted key, the value and what was
expected; unknown keys are errors, never ignored.
"""

import difflib
import math
import os
import re
import tomllib

from axislab._validate import too_big
from axislab.exceptions import InputError, ScenarioError
from axislab.textfile import read_text
from axislab.units import to_si

#: The deepest nesting :func:`load` reads: arrays and inline tables inside each other, and the parts of
#: one dotted key or table header (``[a.b.c]`` has 3). Scenarios use about 5; ``tomllib`` recurses once per
#: level (and would raise RecursionError near 400) and takes time quadratic in a dotted key's length.
MAX_NESTING = 32
#: The largest whole number :meth:`Table.integer` accepts.
MAX_INTEGER = 2**63 - 1

# What the nesting scan skips: strings (multi-line first) and comments, whose brackets and dots are text.
_SKIP = re.compile("|".join((
    r'"""(?:[^"\\]|\\.|"(?!""))*"{3,5}',    # multi-line basic string (up to two quotes may end its text)
    r"'''(?:[^']|'(?!''))*'{3,5}",          # multi-line literal string
    r'"(?:[^"\\\n]|\\.)*"',                 # basic string
    r"'[^'\n]*'",                           # literal string
    r"\#[^\n]*",                            # comment
)), re.DOTALL)
_SEPARATORS = re.compile(r"[=\n,\[\]{}]")


def _nesting(text):
    """The deepest bracket nesting and the most parts of one dotted name in TOML ``text``.

    Examples
    --------
    >>> _nesting('a = [[1, 2], {b.c = "[[["}]  # [ \\n[x.y.z]\\n')
    (2, 3)
    """
    bare = _SKIP.sub(" ", text)
    depth = deepest = 0
    for c in re.findall(r"[\[\]{}]", bare):
        depth = depth + 1 if c in "[{" else max(depth - 1, 0)
        deepest = max(deepest, depth)
    parts = 1 + max((piece.count(".") for piece in _SEPARATORS.split(bare)), default=0)
    return deepest, parts


def load(path):
    """Parse the TOML file at ``path`` into a dict, or raise ``ScenarioError`` naming the file.

    The file is read by :func:`axislab.textfile.read_text`: UTF-8 with or without a byte-order mark;
    a folder, a binary file, text that is not UTF-8 (with the line and column of the first bad byte)
    and a file with no keys at all (empty, or only comments) are errors. So are nesting deeper than
    :data:`MAX_NESTING` and TOML syntax errors, which keep tomllib's line and column.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "s.toml"
    >>> _ = p.write_bytes(b'\\xef\\xbb\\xbf[machine]\\nmaster_period = "16 ms"\\n')
    >>> load(p)
    {'machine': {'master_period': '16 ms'}}
    >>> _ = p.write_text("a = " + "[" * 100 + "]" * 100)
    >>> load(p)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    axislab.exceptions.ScenarioError: scenario = '...s.toml': expected TOML nested at most 32 deep (arrays and tables here nest 100 deep)
    """
    text = read_text(path, "TOML file", key="scenario", error=ScenarioError)
    shown = os.fsdecode(os.fspath(path))
    depth, parts = _nesting(text)
    if max(depth, parts) > MAX_NESTING:
        what = (f"arrays and tables here nest {depth} deep" if depth > MAX_NESTING
                else f"a dotted name here has {parts} parts")
        raise ScenarioError("scenario", shown, f"TOML nested at most {MAX_NESTING} deep ({what})")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ScenarioError("scenario", shown, f"valid TOML ({e})") from None
    except RecursionError:  # the scan above should have caught it: a last guard
        raise ScenarioError("scenario", shown, f"TOML nested at most {MAX_NESTING} deep") from None
    except ValueError as e:  # an integer of more than sys.get_int_max_str_digits() digits
        raise ScenarioError("scenario", shown, f"valid TOML numbers ({str(e).split(';')[0]})") from None
    if not data:
        raise ScenarioError("scenario", shown, "a scenario with at least one key (this file has only comments)")
    return data


def build(prefix, make, *args, rename=None, **kwargs):
    """``make(*args, **kwargs)``, with a model object's :class:`~axislab.InputError` re-raised as a
    :class:`~axislab.ScenarioError` whose key is the field's dotted key in the file (``prefix.field``;
    ``rename`` maps a field to its scenario key where the two differ). A ScenarioError passes as it is.

    Examples
    --------
    >>> from axislab import _validate
    >>> build("axis[0]", _validate.physical, "inertia", -1.0)
    Traceback (most recent call last):
    ...
    axislab.exceptions.ScenarioError: axis[0].inertia = -1.0: expected a number from 1e-15 to 1e+15 (SI units)
    """
    try:
        return make(*args, **kwargs)
    except ScenarioError:
        raise
    except InputError as e:
        key = (rename or {}).get(e.key, e.key)
        raise ScenarioError(f"{prefix}.{key}" if prefix else key, e.value, e.expected) from None


def check_top_keys(data, allowed):
    """Raise ``ScenarioError`` on the first top-level key of ``data`` not in ``allowed``."""
    for k in data:
        if k not in allowed:
            raise ScenarioError(k, data[k], "one of " + ", ".join(sorted(allowed)))


class Table:
    """A view of one TOML table that hands out its keys and remembers which were used.

    Examples
    --------
    >>> t = Table({"period": "16 ms", "n": 3}, "machine")
    >>> t.quantity("period", "s"), t.integer("n")
    (0.016, 3)
    >>> t.done()
    """

    def __init__(self, data, where):
        if not isinstance(data, dict):
            raise ScenarioError(where, data, "a table")
        self.data, self.where, self.used = data, where, set()

    def key(self, name):
        """The dotted name of ``name`` in this table."""
        return f"{self.where}.{name}" if self.where else name

    def has(self, name):
        """Whether the table sets ``name``."""
        return name in self.data

    def raw(self, name, default=..., *, required=False):
        """The value of ``name`` as written; ``required`` or no default makes a missing key an error."""
        self.used.add(name)
        if name in self.data:
            return self.data[name]
        if required or default is ...:
            # A missing key is most often a misspelt one: name the key that looks like it.
            near = difflib.get_close_matches(name, [k for k in self.data if k not in self.used], n=1, cutoff=0.75)
            hint = f" (is {self.key(near[0])!r} a misspelling of it?)" if near else ""
            raise ScenarioError(self.key(name), "missing", "this key to be set" + hint)
        return default

    def quantity(self, name, unit, default=..., *, positive=False, non_negative=False):
        """``name`` converted to ``unit`` (a string quantity such as ``"16 ms"``, or a bare number)."""
        value = self.raw(name, default)
        if value is None:
            return None
        if value is default and not isinstance(default, str):
            return default
        x = to_si(self.key(name), value, unit)
        if positive and not x > 0:
            raise ScenarioError(self.key(name), value, f"a quantity > 0 {unit}")
        if non_negative and x < 0:
            raise ScenarioError(self.key(name), value, f"a quantity >= 0 {unit}")
        return x

    def number(self, name, default=...):
        """A plain finite number (a TOML integer or float)."""
        value = self.raw(name, default)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ScenarioError(self.key(name), value, "a number")
        try:
            x = float(value)
        except OverflowError:
            raise too_big(self.key(name), value, ScenarioError) from None
        if not math.isfinite(x):
            raise ScenarioError(self.key(name), value, "a finite number")
        return x

    def integer(self, name, default=...):
        """A whole number, at most ``2**63 - 1`` in size (the core's integers are 64-bit)."""
        value = self.raw(name, default)
        if isinstance(value, bool) or not isinstance(value, int):
            raise ScenarioError(self.key(name), value, "a whole number")
        if abs(value) > MAX_INTEGER:
            expected = "a whole number between -(2**63 - 1) and 2**63 - 1"
            shown = repr(value) if value.bit_length() <= 128 else f"an integer of {value.bit_length()} bits"
            raise ScenarioError(self.key(name), value, expected, message=f"{self.key(name)} = {shown}: expected {expected}")
        return value

    def boolean(self, name, default=...):
        """``true`` or ``false``."""
        value = self.raw(name, default)
        if not isinstance(value, bool):
            raise ScenarioError(self.key(name), value, "true or false")
        return value

    def string(self, name, default=..., *, choices=None):
        """A string, optionally one of ``choices``."""
        value = self.raw(name, default)
        if not isinstance(value, str):
            raise ScenarioError(self.key(name), value, "a string")
        if choices is not None and value not in choices:
            raise ScenarioError(self.key(name), value, "one of " + ", ".join(choices))
        return value

    def table(self, name, default=...):
        """A sub-table as a :class:`Table`."""
        value = self.raw(name, default)
        return Table(value, self.key(name))

    def quantities(self, name, unit, default=...):
        """A list of quantities in ``unit``."""
        value = self.raw(name, default)
        if not isinstance(value, list) or not value:
            raise ScenarioError(self.key(name), value, f"a non-empty list of quantities in {unit}")
        return [to_si(f"{self.key(name)}[{i}]", x, unit) for i, x in enumerate(value)]

    def done(self):
        """Raise on the first key that nobody asked for."""
        for name in self.data:
            if name not in self.used:
                raise ScenarioError(self.key(name), self.data[name], "no such key here (check its spelling)")
