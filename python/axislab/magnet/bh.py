"""B-H curves of soft steels, interpolated monotonically (Oei 1996, section 6.3).

Shipped: 1018, 1010 and M-19 steel (``axislab/data/bh-curves.csv``, from FEMM 4.2's material library);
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


def _read(lines, source):
    curves = {}
    rows = [ln for ln in lines if ln.strip() and not ln.lstrip().startswith("#")]
    reader = csv.DictReader(rows)
    need = {"material", "B_T", "H_Apm"}
    if not reader.fieldnames or not need <= set(reader.fieldnames):
        raise InputError(f"{source} header", reader.fieldnames, "columns material, B_T, H_Apm")
    for n, row in enumerate(reader, start=2):
        try:
            b, h = float(row["B_T"]), float(row["H_Apm"])
        except (TypeError, ValueError):
            raise InputError(f"{source} row {n}", row, "numbers in B_T and H_Apm") from None
        curves.setdefault(row["material"].strip(), ([], []))
        curves[row["material"].strip()][0].append(b)
        curves[row["material"].strip()][1].append(h)
    return {name: BHCurve(name, tuple(b), tuple(h)) for name, (b, h) in curves.items()}


def load_curves(path=None):
    """The B-H curves of a CSV file (the shipped ones by default) as ``{material: BHCurve}``.

    Examples
    --------
    >>> sorted(load_curves())
    ['1010 steel', '1018 steel', 'M-19 steel']
    """
    if path is None:
        text = importlib.resources.files("axislab").joinpath("data/bh-curves.csv").read_text()
        return _read(text.splitlines(), "axislab/data/bh-curves.csv")
    try:
        with open(path, newline="") as f:
            return _read(f.read().splitlines(), str(path))
    except FileNotFoundError:
        raise InputError("B-H file", str(path), "an existing CSV file") from None
