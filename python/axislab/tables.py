"""Plain-text tables for the results' ``table()``, and the number formats they use.

Examples
--------
>>> print(text_table([{"name": "x", "t": 0.25}, {"name": "yy", "t": None}],
...                  [("axis", "name", str), ("time [s]", "t", fixed(3))]))
axis  time [s]
----  --------
x        0.250
yy           -
"""

from __future__ import annotations

import math

import numpy as np


def _missing(x):
    return x is None or (isinstance(x, float) and math.isnan(x))


def _formatter(spec):
    """A formatter of numbers by the format ``spec``; ``None``/NaN as ``-``, infinity as ``inf``, text as is."""
    def fmt(x):
        if _missing(x):
            return "-"
        if isinstance(x, str):
            return x
        if math.isinf(x):
            return "inf" if x > 0 else "-inf"
        return format(x, spec)
    return fmt


def fixed(digits=1):
    """A formatter with ``digits`` decimals; ``None``/NaN as ``-``, infinity as ``inf``."""
    return _formatter(f".{digits}f")


def general(digits=4):
    """A formatter with ``digits`` significant figures; ``None``/NaN as ``-``, infinity as ``inf``."""
    return _formatter(f".{digits}g")


def percent(x):
    """A fraction as a whole percentage (``0.25`` → ``25 %``)."""
    return "-" if _missing(x) else f"{100 * x:.0f} %"


def yes_no(x):
    """``yes`` / ``no``."""
    return "yes" if x else "no"


def roots(r, digits=4):
    """Roots as text, a complex pair once as ``re±imj``.

    Examples
    --------
    >>> roots([-1.0, -2 + 3j, -2 - 3j])
    '-1, -2±3j'
    """
    out = []
    for z in np.atleast_1d(r):
        z = complex(z)
        if abs(z.imag) < 1e-12 * max(1.0, abs(z.real)):
            out.append(f"{z.real:.{digits}g}")
        elif z.imag > 0:
            out.append(f"{z.real:.{digits}g}±{z.imag:.{digits}g}j")
    return ", ".join(out) or "-"


def text_table(rows, columns, *, left=None):
    """A plain-text table: ``columns`` is a list of ``(header, key, formatter)``.

    Text (a column whose formatter is ``str``) is aligned left and numbers right; ``left=N`` aligns
    the first N columns left and the others right instead.
    """
    cells = [[h for h, _, _ in columns]] + [[f(r.get(k)) for _, k, f in columns] for r in rows]
    widths = [max(len(c[i]) for c in cells) for i in range(len(columns))]
    flush = [i < left if left is not None else f is str for i, (_, _, f) in enumerate(columns)]
    lines = ["  ".join(c.ljust(w) if flush[i] else c.rjust(w) for i, (c, w) in enumerate(zip(row, widths))).rstrip()
             for row in cells]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)
