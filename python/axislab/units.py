"""Physical quantities in scenario files, read with pint.

Positions are in encoder counts, the basic length unit (``BLU``) of the seeds; it is its own dimension
so that ``"5000 BLU"`` cannot be mistaken for an angle. ``rpm`` and ``rad`` come from pint.

Examples
--------
>>> to_si("axis.inertia", "0.9636e-3 kg*m^2", "kg*m^2")
0.0009636
>>> to_si("machine.slave_period", "0.5 ms", "s")
0.0005
>>> to_si("angles[0]", 45, "deg"), to_si("angle", "90 deg", "rad") == 3.141592653589793 / 2
(45.0, True)
"""

import math

import pint

from axislab.exceptions import ScenarioError

def _registry():
    # Parsing pint's definitions takes about 0.2 s, as long as importing numpy and pint; pint's own
    # cache (in the user's cache folder) makes it 0.02 s from the second run on. Without a writable
    # cache folder the registry is built from the definitions every time.
    try:
        reg = pint.UnitRegistry(cache_folder=":auto:")
    except Exception:  # noqa: BLE001 (any failure of the cache: build without it)
        reg = pint.UnitRegistry()
    reg.define("BLU = [encoder_count] = blu = count")
    return reg


ureg = _registry()


def quantity(key, value):
    """Parse ``value`` (a string such as ``"16 ms"`` or a bare number) into a pint quantity."""
    if isinstance(value, bool):
        raise ScenarioError(key, value, "a quantity such as '16 ms'")
    if isinstance(value, (int, float)):
        q = ureg.Quantity(float(value), "")
    elif isinstance(value, str):
        try:
            q = ureg.Quantity(value)
        except Exception:
            raise ScenarioError(key, value, "a quantity such as '16 ms' with known units") from None
        if not isinstance(q, ureg.Quantity):
            q = ureg.Quantity(float(q), "")
    else:
        raise ScenarioError(key, value, "a quantity such as '16 ms'")
    if not math.isfinite(float(q.magnitude)):
        raise ScenarioError(key, value, "a finite number")
    return q


def to_si(key, value, unit):
    """Return ``value`` converted to ``unit`` as a float, or raise naming ``key``.

    A bare number is taken to be in ``unit`` already.
    """
    q = quantity(key, value)
    # A bare number is in ``unit`` already; the test cannot be dimensionality alone, since pint
    # counts angles ("deg", "rad") as dimensionless and would read 45 as 45 rad.
    if isinstance(value, (int, float)) or (q.dimensionless and not ureg.Quantity(1, unit).dimensionless):
        return float(q.magnitude)
    try:
        return float(q.to(unit).magnitude)
    except pint.DimensionalityError:
        raise ScenarioError(key, value, f"a quantity in {unit} (dimension {ureg.Quantity(1, unit).dimensionality})") from None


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
            return float(q.to("Hz").magnitude) * 2 * math.pi
        except pint.DimensionalityError:
            pass
    return to_si(key, value, "rad/s")
