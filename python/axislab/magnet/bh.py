"""B-H curves of soft steels, interpolated monotonically (Oei 1996, section 6.3).

Shipped: 1018, 1010 and M-19 steel (``axislab/data/bh-curves.csv``, from FEMM 4.2's material library;
the curve Oei's Table 6.1 implies is in :mod:`axislab.magnet.thesis_tables`);
users add their own CSV with the columns ``material, B_T, H_Apm``. ``H(B)`` is a monotone cubic
(PCHIP) through the points, so it never overshoots between them; beyond the last point the iron is
saturated and ``dB/dH`` is ``μ0``.
"""

from __future__ import annotations

import csv
import dataclasses
import importlib.resources
import math

import numpy as np
from scipy.interpolate import PchipInterpolator

from axislab.exceptions import InputError

MU0 = 4e-7 * math.pi


@dataclasses.dataclass(frozen=True)
class BHCurve:
    """A magnetisation curve: flux density ``B`` [T] against field ``H`` [A/m], both increasing.

    Examples
    --------
    >>> c = BHCurve("test", (0.0, 1.0, 1.5), (0.0, 500.0, 5000.0))
    >>> round(float(c.field(1.0)), 6), round(float(c.secant_permeability(1.0) / MU0))
    (500.0, 1592)
    """

    name: str
    B: tuple
    H: tuple

    def __post_init__(self):
        try:
            B, H = np.asarray(self.B, float), np.asarray(self.H, float)
        except (TypeError, ValueError, OverflowError):
            raise InputError(f"B-H curve {self.name!r}", (self.B, self.H), "numbers for B [T] and H [A/m]") from None
        if B.ndim != 1 or B.shape != H.shape or len(B) < 2:
            raise InputError(f"B-H curve {self.name!r}", f"{len(B)} points", "at least two (B, H) points")
        if not (np.all(np.isfinite(B)) and np.all(np.isfinite(H))):
            raise InputError(f"B-H curve {self.name!r}", "non-finite values", "finite B and H")
        for name, v in (("B", B), ("H", H)):
            bad = np.flatnonzero(np.diff(v) <= 0)
            if len(bad):
                i = int(bad[0]) + 1
                raise InputError(f"B-H curve {self.name!r} point {i}", f"{name} = {v[i]:g} after {v[i - 1]:g}",
                                 f"{name} strictly increasing (a monotonic curve)")
        if B[0] < 0 or H[0] < 0:
            raise InputError(f"B-H curve {self.name!r} point 0", (B[0], H[0]), "B >= 0 and H >= 0")
        object.__setattr__(self, "B", tuple(map(float, B)))
        object.__setattr__(self, "H", tuple(map(float, H)))
        object.__setattr__(self, "_h_of_b", PchipInterpolator(B, H, extrapolate=False))

    def field(self, b):
        """Field ``H`` [A/m] for flux density ``b`` [T] (odd in ``b``); beyond the last point, slope 1/μ0."""
        b = _flux_density(b)
        a = np.abs(b)
        top_b, top_h = self.B[-1], self.H[-1]
        inside = self._h_of_b(np.minimum(a, top_b))
        h = np.where(a <= top_b, inside, top_h + (a - top_b) / MU0)
        return np.sign(b) * h

    def secant_permeability(self, b):
        """``μ = B/H`` at flux density ``b`` [H/m]: the permeability that makes ``B = μH`` hold."""
        b = _flux_density(b)
        h = np.abs(self.field(b))
        return np.where(h > 0, np.abs(b) / np.maximum(h, 1e-300), self.initial_permeability())

    def differential_permeability(self, b, db=1e-4):
        """``dB/dH`` at ``b`` [H/m]: the slope the thesis reads off the curve (section 6.3)."""
        b = _flux_density(b)
        if not (isinstance(db, (int, float)) and not isinstance(db, bool) and 1e-9 <= db <= 0.1):
            raise InputError("db", db, "a step in [1e-9, 0.1] T")
        return 2 * db / (self.field(b + db) - self.field(b - db))

    def initial_permeability(self):
        """``B/H`` of the first segment [H/m]."""
        return (self.B[1] - self.B[0]) / (self.H[1] - self.H[0])


def _flux_density(b):
    """``b`` as a float array of finite flux densities (within ±1e200 T), or InputError naming ``b``."""
    try:
        a = np.asarray(b, float)
    except (TypeError, ValueError, OverflowError):
        raise InputError("b", b, "flux densities [T] (numbers)") from None
    if not np.all(np.isfinite(a)) or np.any(np.abs(a) > 1e200):
        raise InputError("b", b, "finite flux densities [T]")
    return a


def _read(text, source):
    """The curves in CSV ``text``; errors name ``source``, the row (the line of the file) and the column."""
    import io

    from axislab._validate import number_text

    reader = csv.reader(io.StringIO(text, newline=""))
    rows = []
    try:
        for row in reader:
            if any(c.strip() for c in row) and not row[0].lstrip().startswith("#"):
                rows.append((reader.line_num, [c.strip() for c in row]))
    except csv.Error as e:
        raise InputError(f"{source} row {reader.line_num}", str(e), "CSV text") from None
    need = ("material", "B_T", "H_Apm")
    if not rows:
        raise InputError(f"{source} header", "an empty file" if not text.strip() else "only comments",
                         "columns material, B_T, H_Apm")
    line, header = rows[0]
    for j, name in enumerate(header):
        if name in header[:j]:
            raise InputError(f"{source} row {line}, column {j + 1}", name,
                             f"each column named once (column {header.index(name) + 1} has this name too)")
    if not set(need) <= set(header):
        raise InputError(f"{source} header", header, "columns material, B_T, H_Apm")
    col = {name: header.index(name) for name in need}
    curves = {}
    for line, row in rows[1:]:
        if len(row) != len(header):
            raise InputError(f"{source} row {line}", len(row), f"{len(header)} cells, as in the header")
        b, h = (number_text(f"{source} row {line}, column {col[k] + 1} ({k})", row[col[k]]) for k in ("B_T", "H_Apm"))
        curve = curves.setdefault(row[col["material"]], ([], []))
        curve[0].append(b)
        curve[1].append(h)
    return {name: BHCurve(name, tuple(b), tuple(h)) for name, (b, h) in curves.items()}


def load_curves(path=None):
    """The B-H curves of a CSV file (the shipped ones by default) as ``{material: BHCurve}``.

    The shipped ones are 1018, 1010 and M-19 steel. The curve Oei's Table 6.1 implies is
    :func:`axislab.magnet.thesis_tables.implied_curve` (a scenario names it ``"Oei 1996 Table 6.1"``).

    The file (columns ``material, B_T, H_Apm``; ``#`` lines and blank lines skipped) is UTF-8, with or
    without a byte-order mark (read by :func:`axislab.textfile.read_text`). An empty file, a column
    named twice, a row of the wrong length and a cell that is not a finite number are errors naming
    the file, the row (counted as the file's lines, as a spreadsheet does) and the column.

    Examples
    --------
    >>> sorted(load_curves())
    ['1010 steel', '1018 steel', 'M-19 steel']
    """
    if path is None:
        text = importlib.resources.files("axislab").joinpath("data/bh-curves.csv").read_text(encoding="utf-8")
        return _read(text, "axislab/data/bh-curves.csv")
    import os

    from axislab.textfile import read_text

    source = os.fsdecode(os.fspath(path))
    return _read(read_text(source, "CSV file", key="B-H file", allow_empty=True), source)
