"""Physical quantities in scenario files: a number and a unit expression, the units read by pint.

Positions are in encoder counts, the basic length unit (``BLU``) of the seeds; it is its own dimension
so that ``"5000 BLU"`` cannot be mistaken for an angle. ``rpm`` and ``rad`` come from pint.

A quantity string is parsed here, never evaluated as arithmetic (pint alone would compute
``"9**9**9 ms"`` for ever). It is a number, then optionally a unit expression::

    quantity   = number [unit-expr]                 at most 100 characters, spaces allowed around each part
    number     = [+-] digits [. digits] [(e|E) [+-] digits]   (or [+-] . digits ...), finite as a float
    unit-expr  = factor {(* | / | · | space) factor}
    factor     = (unit | 1 | "(" unit-expr ")") [power]      parentheses at most 3 deep
    power      = (^ | **) [+-] digit 1-9  |  a superscript ¹ ... ⁹, optionally after ⁻
    unit       = a letter, µ, μ, °, Ω or % then letters, digits and _   (any name pint knows)

so ``"16 ms"``, ``"0.2967 N*m/A"``, ``"0.9636e-3 kg*m^2"``, ``"2e9 BLU/s^3"``, ``"3 1/s"``,
``"5 kg·m²"`` and ``"45 deg"`` are quantities; ``"2**1000 m"``, ``"1e400 s"``, ``"m"`` (no number)
and ``"3 m^100"`` are not. A string of only a number, or a bare TOML number, is taken in the unit
the key asks for.

Examples
--------
>>> to_si("axis.inertia", "0.9636e-3 kg*m^2", "kg*m^2")
0.0009636
>>> to_si("machine.slave_period", "0.5 ms", "s")
0.0005
>>> to_si("angles[0]", 45, "deg"), to_si("angle", "90 deg", "rad") == 3.141592653589793 / 2
(45.0, True)
>>> to_si("machine.master_period", "9**9**9 ms", "s")
Traceback (most recent call last):
...
axislab.exceptions.ScenarioError: machine.master_period = '9**9**9 ms': expected a number and units such as '16 ms' or '0.2967 N*m/A' (unit names joined by *, /, · or spaces, powers ^2 or **-1 up to 9, parentheses at most 3 deep): '*' at column 2 cannot follow the number
"""

import math
import re

from axislab._validate import NUMBER, too_big
from axislab.exceptions import ScenarioError

__all__ = ["registry", "quantity", "to_si", "angular_frequency", "parse_quantity", "MAX_CHARS",
           "INCH", "MM_PER_INCH", "LBF", "STANDARD_GRAVITY", "RPM"]

#: Unit constants of the models, exact by definition: the inch [m], millimetres per inch, the
#: pound-force [N], standard gravity [m/s²] and one revolution per minute [rad/s].
INCH = 0.0254
MM_PER_INCH = 25.4
LBF = 4.4482216152605
STANDARD_GRAVITY = 9.80665
RPM = 2 * math.pi / 60

_REGISTRY = None


def registry():
    """pint's unit registry, with ``BLU`` (the encoder count) as a dimension of its own; made on first use.

    Parsing pint's definitions takes about 0.2 s, as long as importing numpy and pint; pint's own cache
    (in the user's cache folder) makes it 0.02 s from the second run on. Without a writable cache
    folder the registry is built from the definitions every time.
    """
    global _REGISTRY
    if _REGISTRY is None:
        import pint

        try:
            reg = pint.UnitRegistry(cache_folder=":auto:")
        except Exception:  # noqa: BLE001 (any failure of the cache: build without it)
            reg = pint.UnitRegistry()
        reg.define("BLU = [encoder_count] = blu = count")
        _REGISTRY = reg
    return _REGISTRY


def __getattr__(name):
    # ``axislab.units.ureg`` is the registry, made when first asked for (importing this module for
    # its constants does not import pint).
    if name == "ureg":
        return registry()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

#: The longest quantity string read [characters]; the thesis's longest is 16 ("0.9636e-3 kg*m^2").
MAX_CHARS = 100
#: The deepest parentheses in a unit expression.
MAX_PARENS = 3
#: The largest power of one factor, ``m^9``.
MAX_POWER = 9

_LETTER = r"[^\W\d_¹²³⁴⁵⁶⁷⁸⁹⁰]"  # a letter: a word character, not a digit, _ or superscript
_NAME = re.compile(f"(?:{_LETTER}|[°%])(?:{_LETTER}|[0-9_])*")
_POWER = re.compile(r"(?:\^|\*\*)\s*([+-]?)([0-9]+)|(⁻?)([¹²³⁴⁵⁶⁷⁸⁹])")
_SPACE = re.compile(r"\s*")
_NOT_FINITE = re.compile(r"[+-]?(?:nan|inf)", re.IGNORECASE)
_GRAMMAR = ("a number and units such as '16 ms' or '0.2967 N*m/A' (unit names joined by *, /, · or spaces, "
            f"powers ^2 or **-1 up to {MAX_POWER}, parentheses at most {MAX_PARENS} deep)")


class _Refused(Exception):
    """Why a unit expression does not follow the grammar (the message)."""


def _unit_expression(text, i):
    """Check ``text[i:]`` is a unit expression (module docstring); return the index after it."""
    depth = 0
    expect_factor = True
    n = len(text)
    while True:
        i = _SPACE.match(text, i).end()
        if expect_factor:
            if i < n and text[i] == "(":
                depth += 1
                if depth > MAX_PARENS:
                    raise _Refused(f"parentheses deeper than {MAX_PARENS}")
                i += 1
                continue
            m = _NAME.match(text, i)
            if m:
                i = m.end()
            elif text.startswith("1", i) and not (text[i + 1:i + 2].isdigit() or text[i + 1:i + 2] in (".", "e", "E")):
                i += 1  # "1/s"
            elif i >= n:
                raise _Refused("it ends where a unit is expected")
            else:
                raise _Refused(f"{text[i]!r} at column {i + 1} is not a unit name")
            expect_factor = False
            continue
        # after a factor: a power, a closing parenthesis, an operator, a space before another factor, or the end
        m = _POWER.match(text, i)
        if m:
            power = m.group(2)
            if power is not None and not (len(power) == 1 and 1 <= int(power) <= MAX_POWER):
                raise _Refused(f"the power {power[:12]} at column {m.start(2) + 1} is not 1 to {MAX_POWER}")
            i = m.end()
            if _POWER.match(text, _SPACE.match(text, i).end()):
                raise _Refused(f"a power of a power at column {i + 1}")
            continue
        if i >= n:
            if depth:
                raise _Refused("a parenthesis is not closed")
            return i
        c = text[i]
        if c == ")":
            if not depth:
                raise _Refused(f"')' at column {i + 1} closes nothing")
            depth -= 1
            i += 1
        elif c in "*/·":
            if text.startswith("**", i):
                raise _Refused(f"'**' at column {i + 1} is not followed by a power 1 to {MAX_POWER}")
            i += 1
            expect_factor = True
        elif text[i - 1].isspace():
            expect_factor = True                                 # "N m": a product
        else:
            raise _Refused(f"{c!r} at column {i + 1} cannot follow a unit")


def parse_quantity(text):
    """Split a quantity string into its number and its unit expression, or raise ``ValueError``.

    Follows the grammar of the module docstring; nothing is evaluated. The unit expression is
    returned as written (``""`` for none), for pint to read. The ``ValueError``'s message says what
    was expected (and where the text departs from it), to follow ``key = value: expected``.

    Examples
    --------
    >>> parse_quantity(" 0.2967 N*m/A"), parse_quantity("16ms"), parse_quantity("-1.5")
    ((0.2967, 'N*m/A'), (16.0, 'ms'), (-1.5, ''))
    >>> parse_quantity("1e400 s")
    Traceback (most recent call last):
    ...
    ValueError: a number within the float range (|x| < 1.8e308)
    >>> parse_quantity("9**9**9 ms")
    Traceback (most recent call last):
    ...
    ValueError: a number and units such as '16 ms' or '0.2967 N*m/A' (unit names joined by *, /, · or spaces, powers ^2 or **-1 up to 9, parentheses at most 3 deep): '*' at column 2 cannot follow the number
    """
    if not isinstance(text, str):
        raise TypeError(f"a quantity string, not {type(text).__name__}")
    if len(text) > MAX_CHARS:
        raise ValueError(f"a quantity of at most {MAX_CHARS} characters (this one has {len(text)})")
    i = _SPACE.match(text).end()
    m = NUMBER.match(text, i)
    if not m:
        if _NOT_FINITE.match(text, i):
            raise ValueError("a finite number")
        raise ValueError(f"{_GRAMMAR}: {'it does not start with a number' if text.strip() else 'it is empty'}")
    digits = m.group()
    x = float(digits)
    if not math.isfinite(x):
        raise ValueError("a number within the float range (|x| < 1.8e308)")
    if x == 0 and re.search(r"[1-9]", re.split("[eE]", digits)[0]):
        raise ValueError(f"0 or a number of at least 1e-308 in size ({digits} would read as 0)")
    start = _SPACE.match(text, m.end()).end()
    if start == len(text):
        return x, ""
    if text[start] in "*/^·)" or text.startswith("**", start):
        raise ValueError(f"{_GRAMMAR}: {text[start]!r} at column {start + 1} cannot follow the number")
    try:
        end = _unit_expression(text, start)
    except _Refused as e:
        raise ValueError(f"{_GRAMMAR}: {e.args[0]}") from None
    return x, text[start:end].rstrip()


def quantity(key, value):
    """Parse ``value`` (a string such as ``"16 ms"`` or a bare number) into a pint quantity.

    Raises :class:`~axislab.ScenarioError` naming ``key`` for anything else: a string outside the
    grammar of the module docstring, unknown units, ``true``/``false``, a non-finite number or an
    integer beyond the float range.

    Examples
    --------
    >>> q = quantity("k", "0.2967 N*m/A")
    >>> q.magnitude, q.units == registry().parse_units("N*m/A")
    (0.2967, True)
    >>> quantity("n", 10**400)
    Traceback (most recent call last):
    ...
    axislab.exceptions.ScenarioError: n = 1000000000...000000000 (401 digits): expected a finite number (|x| < 1.8e308)
    """
    if isinstance(value, bool):
        raise ScenarioError(key, value, "a quantity such as '16 ms'")
    if isinstance(value, (int, float)):
        try:
            x = float(value)
        except OverflowError:
            raise too_big(key, value, ScenarioError) from None
        if not math.isfinite(x):
            raise ScenarioError(key, value, "a finite number")
        return registry().Quantity(x, "")
    if not isinstance(value, str):
        raise ScenarioError(key, value, "a quantity such as '16 ms'")
    try:
        x, units = parse_quantity(value)
    except ValueError as e:
        raise ScenarioError(key, value, str(e)) from None
    if not units:
        return registry().Quantity(x, "")
    try:
        return registry().Quantity(x, registry().parse_units(units))
    except Exception:  # noqa: BLE001 (pint raises several kinds for a name it does not know)
        raise ScenarioError(key, value,
                            f"a quantity such as '16 ms' with units pint knows ({units!r} is not)") from None


def _bare(key, value):
    """A bare number (or a string of only a number) as a float, refused as :func:`quantity` refuses it."""
    try:
        x = float(value)
    except OverflowError:
        raise too_big(key, value, ScenarioError) from None
    if not math.isfinite(x):
        raise ScenarioError(key, value, "a finite number (|x| < 1.8e308)")
    return x


def _dimensionality_error():
    import pint

    return pint.DimensionalityError


def _finite(key, value, x, unit):
    if not math.isfinite(x):
        raise ScenarioError(key, value, f"a quantity whose value in {unit} is finite (< 1.8e308)")
    return x


def to_si(key, value, unit):
    """Return ``value`` converted to ``unit`` as a float, or raise naming ``key``.

    A bare number, or a string of only a number, is taken to be in ``unit`` already; a string with
    units is converted by pint, so it must have the dimension of ``unit`` (pint counts an angle, like
    a percentage, as dimensionless: ``"90 deg"`` converts to ``rad``, ``"3 rad"`` is no time).

    Examples
    --------
    >>> to_si("t", "16 ms", "s"), to_si("t", "16", "ms"), to_si("w", "500 rpm", "rad/s") == 500 * 3.141592653589793 / 30
    (0.016, 16.0, True)
    >>> to_si("t", "3 A", "s")
    Traceback (most recent call last):
    ...
    axislab.exceptions.ScenarioError: t = '3 A': expected a quantity in s (dimension [time])
    """
    if isinstance(value, (int, float)) and not isinstance(value, bool) or \
            isinstance(value, str) and NUMBER.fullmatch(value.strip()):
        # A bare number is in ``unit`` already: no need for pint (quantity() checks it the same way).
        return _bare(key, value)
    q = quantity(key, value)
    if q.units == registry().dimensionless:  # no units written ("45 %" and "3 rad" have theirs, converted below)
        return _finite(key, value, float(q.magnitude), unit)
    try:
        return _finite(key, value, float(q.to(unit).magnitude), unit)
    except _dimensionality_error():
        dimension = registry().Quantity(1, unit).dimensionality
        raise ScenarioError(key, value, f"a quantity in {unit} (dimension {dimension})") from None


def angular_frequency(key, value):
    """``value`` in rad/s, reading ``Hz`` (and kHz, ...) as cycles per second.

    pint treats ``Hz`` as ``1/s`` and radians as dimensionless, so ``"3 Hz"`` converted to rad/s
    would silently read as 3 rad/s; a natural frequency given in hertz means ``2π · 3`` rad/s.

    Examples
    --------
    >>> round(angular_frequency("f", "3 Hz"), 4), angular_frequency("w", "64 rad/s")
    (18.8496, 64.0)
    """
    q = quantity(key, value)
    if not q.dimensionless and "hertz" in str(q.units):
        try:
            return _finite(key, value, float(q.to("Hz").magnitude) * 2 * math.pi, "rad/s")
        except _dimensionality_error():
            pass
    return to_si(key, value, "rad/s")
