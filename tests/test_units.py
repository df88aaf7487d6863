"""Quantities in scenario files: a number and a unit expression, parsed, never evaluated (axislab.units).

Conversions are pint's: a value in SI is the written number times pint's factor, one or two float
roundings away from the exact product, so values are compared with rel=1e-15 (a few ulps) unless the
arithmetic is exact.
"""

import math
import pathlib
import signal
import tomllib

import pytest

from axislab import _validate, units
from axislab.exceptions import InputError, ScenarioError
from axislab.scenario import Table
from axislab.units import angular_frequency, parse_quantity, quantity, to_si

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"
RPM = 2 * math.pi / 60
INCH = 0.0254
POUND = 0.45359237
LBF = POUND * 9.80665

ACCEPTED = [
    # (text, unit asked for, value in that unit)
    ("16 ms", "s", 0.016),
    ("0.5 ms", "s", 0.0005),
    ("16ms", "s", 0.016),
    ("  16 ms  ", "s", 0.016),
    ("-16 ms", "s", -0.016),
    ("+3 mm", "m", 0.003),
    (".5 mm", "m", 0.0005),
    ("1. mm", "m", 0.001),
    ("0.2967 N*m/A", "N*m/A", 0.2967),
    ("0.2967 N m/A", "N*m/A", 0.2967),
    ("0.2967 N·m/A", "N*m/A", 0.2967),
    ("0.9636e-3 kg*m^2", "kg*m^2", 0.9636e-3),
    ("0.9636E-3 kg*m**2", "kg*m^2", 0.9636e-3),
    ("0.9636e-3 kg·m²", "kg*m^2", 0.9636e-3),
    ("2e9 BLU/s^3", "BLU/s^3", 2e9),
    ("636.6198 BLU/rad", "BLU/rad", 636.6198),
    ("0.047 V*s/rad", "V*s/rad", 0.047),
    ("13.6136 A/V", "A/V", 13.6136),
    ("5000 BLU", "BLU", 5000.0),
    ("8000 BLU/revolution", "BLU/rad", 8000 / (2 * math.pi)),
    ("20 mm", "m", 0.02),
    ("500 rpm", "rad/s", 500 * RPM),
    ("45 deg", "rad", math.pi / 4),
    ("90 °", "deg", 90.0),
    ("24.5 m/s^2", "m/s^2", 24.5),
    ("24.5 m/s/s", "m/s^2", 24.5),
    ("24.5 m*s^-2", "m/s^2", 24.5),
    ("24.5 m*s**-2", "m/s^2", 24.5),
    ("3 A/mm^2", "A/m^2", 3e6),
    ("3 1/s", "1/s", 3.0),
    ("3 s⁻¹", "1/s", 3.0),
    ("1.5 (m/s)^2", "m^2/s^2", 1.5),
    ("1.5 ((m)/(s))^2", "m^2/s^2", 1.5),
    ("1.5 hp", "W", 1.5 * 550 * 0.3048 * LBF),
    ("60 lb", "kg", 60 * POUND),
    ("100 lbf", "N", 100 * LBF),
    ("0.5 in", "m", 0.5 * INCH),
    ("2.5 g0", "m/s^2", 2.5 * 9.80665),
    ("40 K", "K", 40.0),
    ("50 W", "W", 50.0),
    ("2 Ω", "ohm", 2.0),
    ("5 µm", "m", 5e-6),
    ("5 um", "m", 5e-6),
    ("3 mm/rad", "m/rad", 0.003),
    ("1e-300 s", "s", 1e-300),
    ("1.7e308 m", "m", 1.7e308),
    ("4 meter per second", "m/s", 4.0),
    # only a number: in the unit asked for
    ("24.5", "m/s^2", 24.5),
    ("45", "deg", 45.0),
    (45, "deg", 45.0),
    (0.5, "s", 0.5),
    pytest.param(10**300, "m", 1e300, id="10**300"),
]


@pytest.mark.parametrize("text,unit,value", ACCEPTED)
def test_accepted(text, unit, value):
    assert to_si("k", text, unit) == pytest.approx(value, rel=1e-15)


def test_hertz_is_cycles_per_second():
    # eq: ω = 2π f; 2π·3 is one rounding from the exact product
    assert angular_frequency("f", "3 Hz") == pytest.approx(6 * math.pi, rel=1e-15)
    assert angular_frequency("f", "3 kHz") == pytest.approx(6000 * math.pi, rel=1e-15)
    assert angular_frequency("w", "64 rad/s") == 64.0
    assert angular_frequency("w", 64) == 64.0


def test_parse_quantity_splits_number_and_units():
    assert parse_quantity("0.2967 N*m/A") == (0.2967, "N*m/A")
    assert parse_quantity("  -1.5e3  ") == (-1500.0, "")
    assert parse_quantity("5 kg·m² ") == (5.0, "kg·m²")


NOT_QUANTITIES = {"title", "name", "kind", "file", "curve", "material", "method", "by", "model"}


def string_quantities(value, found, key=""):
    """The strings of a TOML document that start like a number and hold a letter, outside text keys."""
    if key in NOT_QUANTITIES:
        return found
    if isinstance(value, dict):
        for k, v in value.items():
            string_quantities(v, found, k)
    elif isinstance(value, list):
        for v in value:
            string_quantities(v, found, key)
    elif (isinstance(value, str) and value[:1] in "+-.0123456789" and any(c.isalpha() for c in value)
          and not value.endswith("j")):  # "-30+100j" is a root of a design scenario, not a quantity
        found.add(value)
    return found


def test_every_quantity_of_the_examples_parses():
    found = set()
    for f in sorted(EXAMPLES.glob("*.toml")):
        string_quantities(tomllib.loads(f.read_text()), found)
    assert len(found) > 50
    for text in sorted(found):
        if text.endswith((" g", " gee")):
            continue  # "2.5 g": the sizing scenario reads standard gravities itself (pint's g is the gram)
        q = quantity("k", text)
        assert math.isfinite(q.magnitude) and q.magnitude == float(text.split()[0])


REFUSED = [
    # (text, words of the message): each refused by the grammar before pint sees it
    ("9**9**9 ms", ["'*' at column 2 cannot follow the number"]),
    ("2**1000 m", ["cannot follow the number"]),
    ("9 ** 9 ms", ["cannot follow the number"]),
    ("1e400 s", ["float range"]),
    ("-1e400 s", ["float range"]),
    ("1e-400 s", ["would read as 0"]),
    ("(" * 200 + "m" + ")" * 200, ["at most 100 characters"]),
    ("1 " + "(" * 40 + "m" + ")" * 40, ["parentheses deeper than 3"]),
    ("1 ((((m))))", ["parentheses deeper than 3"]),
    ("1 m^100", ["the power 100 at column 5 is not 1 to 9"]),
    ("1 m^10", ["the power 10"]),
    ("1 m^0", ["the power 0"]),
    ("1 m^2^2", ["a power of a power"]),
    ("1 m**2**2", ["a power of a power"]),
    ("1 (m^9)^9^9", ["a power of a power"]),
    ("1 m²²", ["a power of a power"]),
    ("1 m^1.5", ["cannot follow a unit"]),
    ("1 m^(2)", ["'^' at column 4 cannot follow a unit"]),
    ("1 m**", ["'**' at column 4"]),
    ("m", ["does not start with a number"]),
    ("ms 16", ["does not start with a number"]),
    ("", ["it is empty"]),
    ("   ", ["it is empty"]),
    ("nan s", ["a finite number"]),
    ("NaN", ["a finite number"]),
    ("-inf ms", ["a finite number"]),
    ("Infinity", ["a finite number"]),
    ("1_000 ms", ["'_' at column 2 is not a unit name"]),
    ("٣ ms", ["does not start with a number"]),
    ("1,5 mm", ["',' at column 2 is not a unit name"]),
    ("1.5.5 m", ["'.' at column 4 is not a unit name"]),
    ("1 2 m", ["'2' at column 3 is not a unit name"]),
    ("2 /s", ["cannot follow the number"]),
    ("2 m/", ["it ends where a unit is expected"]),
    ("2 (m", ["a parenthesis is not closed"]),
    ("2 m)", ["')' at column 4 closes nothing"]),
    ("1 N.m", ["'.' at column 4 cannot follow a unit"]),
    ("1 m; import os", ["';' at column 4 cannot follow a unit"]),
    ("1 m + 1 m", ["'+' at column 5 is not a unit name"]),
    ("1 m - 1 m", ["'-' at column 5 is not a unit name"]),
    ("1 __import__", ["'_' at column 3 is not a unit name"]),
    ("1 m * 2", ["'2' at column 7 is not a unit name"]),
    ("1 m/(2 s)", ["'2' at column 6 is not a unit name"]),
    ("1 m\x00", ["cannot follow a unit"]),
]


@pytest.fixture
def pint_never_called(monkeypatch):
    """pint must not see a refused string: its parser evaluates arithmetic (9**9**9 would never end)."""
    def refuse(*a, **k):
        raise AssertionError("pint was asked to parse a refused quantity")

    monkeypatch.setattr(units.ureg, "parse_units", refuse)
    monkeypatch.setattr(units.ureg, "parse_expression", refuse)


@pytest.fixture
def hang_guard():
    """Turn a hang into a failure after 1 s (a guard, not a timing: each parse takes microseconds)."""
    if not hasattr(signal, "setitimer"):
        yield
        return

    def timeout(*_):
        raise TimeoutError("the quantity parser did not return within a second")

    previous = signal.signal(signal.SIGALRM, timeout)
    signal.setitimer(signal.ITIMER_REAL, 1.0)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


@pytest.mark.parametrize("text,words", REFUSED)
def test_refused(text, words, pint_never_called, hang_guard):
    with pytest.raises(ScenarioError) as e:
        to_si("machine.master_period", text, "s")
    assert e.value.key == "machine.master_period" and e.value.value == text
    for w in words:
        assert w in str(e.value)


@pytest.mark.parametrize("text", ["5 foo", "3 m2x", "1 system"])
def test_unknown_units_named(text):
    with pytest.raises(ScenarioError, match="units pint knows"):
        quantity("k", text)


@pytest.mark.parametrize("text,unit", [("3 A", "s"), ("3 rad", "s"), ("45 %", "s"), ("5000 BLU", "rad"), ("3 Hz", "m")])
def test_wrong_dimension(text, unit):
    # a string with units is converted, never taken as a bare number: "3 rad" is no time
    with pytest.raises(ScenarioError, match=r"a quantity in .* \(dimension"):
        to_si("k", text, unit)


@pytest.mark.parametrize("value,words", [
    pytest.param(10**400, ["401 digits", "finite"], id="10**400"),
    pytest.param(-10**400, ["-1000000000...", "finite"], id="-10**400"),
    pytest.param(10**5000, ["bits", "finite"], id="10**5000"),  # beyond str()'s 4300 digits
    (float("inf"), ["finite"]),
    (float("nan"), ["finite"]),
    ("1.7e308 km", ["value in m is finite"]),   # finite as written, beyond float range in SI
    (True, ["a quantity"]),
    (None, ["a quantity"]),
    ([1, 2], ["a quantity"]),
    ({"a": 1}, ["a quantity"]),
])
def test_bad_values(value, words):
    with pytest.raises(ScenarioError) as e:
        to_si("k", value, "m")
    for w in words:
        assert w in str(e.value)


def test_at_most_100_characters():
    text = "1 " + "m*" * 49 + "s"   # 101 characters
    with pytest.raises(ScenarioError, match="at most 100 characters .this one has 101"):
        quantity("k", text)
    quantity("k", text[:-2])  # 99 characters: read


# -- plain numbers: Table.number/integer and _validate

@pytest.mark.parametrize("value,words", [
    pytest.param(10**400, ["finite"], id="10**400"), (float("nan"), ["finite"]), (float("inf"), ["finite"]),
    (True, ["a number"]),
    ("3", ["a number"]),
])
def test_table_number(value, words):
    with pytest.raises(ScenarioError) as e:
        Table({"zeta": value}, "filter").number("zeta")
    assert e.value.key == "filter.zeta" and all(w in str(e.value) for w in words)


def test_table_integer_bounds():
    t = Table({"n": 2**63 - 1, "m": -(2**63 - 1), "big": 2**63, "huge": 10**400}, "")
    assert t.integer("n") == 2**63 - 1 and t.integer("m") == -(2**63 - 1)
    for k in ("big", "huge"):
        with pytest.raises(ScenarioError, match="2\\*\\*63 - 1"):
            t.integer(k)


@pytest.mark.parametrize("check", [_validate.positive, _validate.non_negative, _validate.finite])
@pytest.mark.parametrize("value,words", [
    pytest.param(10**400, ["finite", "401 digits"], id="10**400"), pytest.param(-10**400, ["finite"], id="-10**400"),
    (float("nan"), ["finite"]), (float("-inf"), ["finite"]),
    (True, ["not true/false"]), (None, ["a number"]), ("x", ["a number"]), ([1.0], ["a number"]),
])
def test_validate_numbers_never_overflow(check, value, words):
    with pytest.raises(InputError) as e:
        check("field", value)
    assert e.value.key == "field" and all(w in str(e.value) for w in words)


@pytest.mark.parametrize("cell,value", [("1", 1.0), (" -2.5e-3 ", -2.5e-3), ("+.5", 0.5), ("7.", 7.0)])
def test_number_text_accepts(cell, value):
    assert _validate.number_text("c", cell) == value


@pytest.mark.parametrize("cell,expected", [
    ("nan", "a finite number"), ("-Infinity", "a finite number"), ("1e400", "finite"), ("", "a number"),
    ("1_000", "a number"), ("0x10", "a number"), ("١", "a number"), ("1 m", "a number"), ("2*3", "a number"),
])
def test_number_text_refuses(cell, expected):
    with pytest.raises(InputError, match=expected):
        _validate.number_text("c", cell)
