"""Motor catalogues: the shipped starter catalogue and user CSV files in the same format.

The shipped ``axislab/data/motors.csv`` holds manufacturers' published figures (each row names its
source). Fig 3 of ``Pasch (1984)`` ranks motors by ``T/sqrt(J_m)`` (eq 6); the catalogue
holds what that and the checks of :mod:`axislab.sizing.checks` need. Its last four rows are no maker's:
they are the thesis's own hybrid air-motor / particle-brake actuator, built from the thesis's constants by
:mod:`axislab.sizing.hybrid_motor` (and checked against it by ``tests/test_sizing_hybrid.py``).

CSV format (``#`` starts a comment line; one header line; empty field = not known):

========================  ==========  =====================================================
column                    required    meaning
========================  ==========  =====================================================
``model``                 yes         model name (with ``manufacturer``, the motor's name)
``peak_torque_Nm``        yes         peak torque [N·m], > 0
``rotor_inertia_kgm2``    yes         rotor inertia [kg·m²], > 0
``max_speed_rpm``         yes         speed limit [rpm], > 0
``manufacturer``          no          maker
``family``                no          motor family (Fig 3 groups by it)
``rated_torque_Nm``       no          continuous (S1) torque [N·m]; checked against RMS torque
``rated_speed_rpm``       no          rated speed [rpm] (kept, not used)
``torque_constant_NmA``   no          ``k`` [N·m/A]; with ``resistance_ohm`` gives ``I²R`` (eq 19)
``resistance_ohm``        no          winding resistance [Ω]
``rated_current_A``       no          rated current [A] (kept, not used)
``source``                no          where the numbers come from
``curve_speed_rpm``       no          torque-speed curve: speeds, ``;``-separated, increasing
``curve_torque_Nm``       no          peak torque at those speeds, ``;``-separated
========================  ==========  =====================================================

Unknown columns are errors (a misspelt column would otherwise be silently ignored). Errors raise
:class:`~axislab.InputError` whose key names the file, the line and the column. Rows of the shipped
catalogue that lack a required figure (some makers print no speed limit or no peak torque) are skipped
and listed in :attr:`Catalogue.skipped`; in a user file they are errors unless
``skip_incomplete=True``.

A user file is UTF-8, with or without a byte-order mark (read by :func:`axislab.textfile.read_text`);
a column named twice, an empty file, a cell that is not a number (``nan`` and ``inf`` included) are
errors too.
"""

from __future__ import annotations

import csv
import dataclasses
import functools
import importlib.resources
import io
import math
import numbers
import os
from dataclasses import dataclass

import numpy as np

from axislab.exceptions import InputError
from axislab.sizing import _arrays as c
from axislab.units import RPM

__all__ = ["Motor", "Catalogue", "SkippedRow", "load_catalogue", "write_catalogue", "jittered_catalogue",
           "COLUMNS", "MAX_MOTORS"]

#: The most motors one catalogue holds: each motor is a Python object of about 1 kB and a ranking
#: keeps a result of a few kB per motor, so this bounds a ranking at a few hundred MB. Makers'
#: catalogues have hundreds to a few thousand motors.
MAX_MOTORS = 100_000
REQUIRED = ("model", "peak_torque_Nm", "rotor_inertia_kgm2", "max_speed_rpm")
NUMERIC = ("rated_torque_Nm", "peak_torque_Nm", "rotor_inertia_kgm2", "rated_speed_rpm", "max_speed_rpm",
           "torque_constant_NmA", "resistance_ohm", "rated_current_A")
TEXT = ("manufacturer", "model", "family", "source")
CURVE = ("curve_speed_rpm", "curve_torque_Nm")
#: Every column a catalogue CSV may have.
COLUMNS = TEXT + NUMERIC + CURVE


@dataclass(frozen=True)
class Motor:
    """One motor's figures, in SI units.

    Attributes
    ----------
    name : str
        ``manufacturer model`` (or the model alone).
    family : str
        Motor family ("" if not given).
    peak_torque : float
        Peak torque [N·m].
    continuous_torque : float or None
        Continuous (rated, S1) torque [N·m].
    rotor_inertia : float
        [kg·m²].
    max_speed : float
        Speed limit [rad/s].
    torque_constant : float or None
        ``k`` [N·m/A].
    resistance : float or None
        Winding resistance [Ω].
    source : str
        Where the numbers come from.
    rated_speed, rated_current : float or None
        [rad/s], [A]; kept from the catalogue.
    curve_speed, curve_torque : tuple of float or None
        Optional torque-speed curve [rad/s], [N·m]; without one the peak torque is available up to
        ``max_speed``.

    Every figure is checked on construction (finite, > 0, within the sizing domain of
    :mod:`axislab.sizing._arrays`: 1e-15 to 1e15): a NaN or a negative inertia raises
    :class:`~axislab.InputError` naming the motor and the figure.

    Examples
    --------
    >>> m = Motor("test", "", 2.0, 0.6, 1e-5, 600.0)
    >>> m.peak_torque_at(300.0), round(m.figure_of_merit, 1)
    (2.0, 632.5)
    """

    name: str
    family: str
    peak_torque: float
    continuous_torque: float | None
    rotor_inertia: float
    max_speed: float
    torque_constant: float | None = None
    resistance: float | None = None
    source: str = ""
    rated_speed: float | None = None
    rated_current: float | None = None
    curve_speed: tuple | None = None
    curve_torque: tuple | None = None

    def __post_init__(self):
        for k in ("name", "family", "source"):
            if not isinstance(getattr(self, k), str):
                raise TypeError(f"Motor.{k} must be a str, not {type(getattr(self, k)).__name__}")
        for k in ("peak_torque", "rotor_inertia", "max_speed"):
            object.__setattr__(self, k, c.positive_number(f"{self.name}: {k}", getattr(self, k)))
        for k in ("continuous_torque", "torque_constant", "resistance", "rated_speed", "rated_current"):
            object.__setattr__(self, k, c.optional_positive(f"{self.name}: {k}", getattr(self, k)))
        if (self.curve_speed is None) != (self.curve_torque is None):
            raise InputError(f"{self.name}: curve_torque", self.curve_torque,
                             "a torque-speed curve with both speeds and torques, or neither")
        if self.curve_speed is not None:
            sp = c.non_negative(f"{self.name}: curve_speed", np.asarray(self.curve_speed, dtype=object))
            tq = c.positive(f"{self.name}: curve_torque", np.asarray(self.curve_torque, dtype=object))
            if sp.ndim != 1 or sp.shape != tq.shape or len(sp) < 2:
                raise InputError(f"{self.name}: curve_torque", self.curve_torque,
                                 f"as many torques as curve speeds ({np.size(sp)}), at least 2")
            if np.any(np.diff(sp) <= 0):
                raise InputError(f"{self.name}: curve_speed", self.curve_speed, "speeds in increasing order")
            object.__setattr__(self, "curve_speed", tuple(map(float, sp)))
            object.__setattr__(self, "curve_torque", tuple(map(float, tq)))

    @property
    def figure_of_merit(self):
        """``T_peak / sqrt(J_m)`` (eq 6)."""
        return self.peak_torque / math.sqrt(self.rotor_inertia)

    def peak_torque_at(self, w):
        """The peak torque available throughout a move whose top motor speed is ``w`` [rad/s].

        Without a curve, ``peak_torque``. With one, the curve's minimum over ``[0, w]`` (linear between
        its points, its last value beyond it), since a constant-acceleration move needs that torque
        at every speed it passes through.

        Examples
        --------
        >>> m = Motor("c", "", 3.0, None, 1e-5, 300.0, curve_speed=(0.0, 100.0, 300.0), curve_torque=(3.0, 3.0, 1.5))
        >>> m.peak_torque_at(50.0), m.peak_torque_at(200.0)
        (3.0, 2.25)
        """
        if self.curve_speed is None:
            return self.peak_torque if np.ndim(w) == 0 else np.full(np.shape(w), self.peak_torque)
        return _curve_min(np.asarray(self.curve_speed), np.asarray(self.curve_torque), w)


def _curve_min(speeds, torques, w):
    w = np.asarray(w, dtype=float)
    running = np.minimum.accumulate(torques)
    idx = np.clip(np.searchsorted(speeds, w, side="right") - 1, 0, len(speeds) - 1)
    out = np.minimum(np.interp(w, speeds, torques), running[idx])
    return float(out) if out.ndim == 0 else out


@dataclass(frozen=True)
class SkippedRow:
    """A catalogue row left out: its line, model and the missing required columns.

    Examples
    --------
    >>> load_catalogue().skipped[0]
    SkippedRow(line=20, model='AM8111', missing=('max_speed_rpm',))
    """

    line: int
    model: str
    missing: tuple


class Catalogue:
    """An ordered collection of :class:`Motor` with the rows skipped while reading it.

    Iterating gives the motors; :meth:`arrays` gives them as numpy arrays for vectorised ranking.

    Examples
    --------
    >>> cat = load_catalogue()
    >>> len(cat) > 10, all(m.max_speed > 0 for m in cat)
    (True, True)
    """

    def __init__(self, motors, skipped=(), path=None):
        self.motors = tuple(motors)
        for i, m in enumerate(self.motors):
            if not isinstance(m, Motor):
                raise TypeError(f"catalogue[{i}] must be a Motor, not {type(m).__name__}")
        if len(self.motors) > MAX_MOTORS:
            raise InputError("catalogue", f"{len(self.motors):,} motors", f"at most {MAX_MOTORS:,} motors")
        self.skipped = tuple(skipped)
        self.path = path

    def __len__(self):
        return len(self.motors)

    def __iter__(self):
        return iter(self.motors)

    def __getitem__(self, i):
        return self.motors[i]

    def __repr__(self):
        return f"Catalogue({len(self.motors)} motors from {self.path or 'memory'})"

    @functools.cached_property
    def _arrays(self):
        def col(name):
            return np.array([np.nan if getattr(m, name) is None else getattr(m, name) for m in self.motors],
                            dtype=float)
        return {"peak_torque": col("peak_torque"), "continuous_torque": col("continuous_torque"),
                "rotor_inertia": col("rotor_inertia"), "max_speed": col("max_speed"),
                "torque_constant": col("torque_constant"), "resistance": col("resistance"),
                "curved": np.array([m.curve_speed is not None for m in self.motors], dtype=bool)}

    def arrays(self):
        """``{field: ndarray}`` of the motors' figures; unknown optional figures are NaN.

        Examples
        --------
        >>> a = Catalogue([Motor("x", "", 2.0, None, 1e-5, 600.0)]).arrays()
        >>> a["peak_torque"], a["continuous_torque"]
        (array([2.]), array([nan]))
        """
        return self._arrays


def _shipped_text():
    return importlib.resources.files("axislab").joinpath("data/motors.csv").read_text(encoding="utf-8")


def _floats(where, text):
    from axislab._validate import NUMBER

    cells = [x.strip() for x in text.split(";") if x.strip()]
    if not cells or not all(NUMBER.fullmatch(x) for x in cells):
        raise InputError(where, text, "numbers separated by ';'")
    values = tuple(float(x) for x in cells)
    if not all(math.isfinite(x) for x in values):
        raise InputError(where, text, "finite numbers separated by ';'")
    return values


def _parse(text, name, skip_incomplete):
    from axislab._validate import number_text

    # lines end at "\n" (read_text made every line end so); splitlines() would also split at form feeds
    lines = text.split("\n")
    body = [(i + 1, ln) for i, ln in enumerate(lines) if ln.strip() and not ln.lstrip().startswith("#")]
    if not body:
        raise InputError(f"{name}", "an empty file" if not text.strip() else "only comments",
                         "a header line and at least one motor")
    header_line, header = body[0]
    columns = [h.strip() for h in next(csv.reader([header]))]
    for j, col in enumerate(columns):
        if col not in COLUMNS:
            raise InputError(f"{name}:{header_line}: column {j + 1}", col, "one of " + ", ".join(COLUMNS))
        if col in columns[:j]:
            raise InputError(f"{name}:{header_line}: column {j + 1}", col,
                             f"each column named once (column {columns.index(col) + 1} has this name too)")
    for col in REQUIRED:
        if col not in columns:
            raise InputError(f"{name}:{header_line}", ",".join(columns), f"a header with the column {col}")

    def at(lineno, k):  # where a cell is: file:line: name (column j)
        return f"{name}:{lineno}: {k} (column {columns.index(k) + 1})" if k in columns else f"{name}:{lineno}: {k}"

    motors, skipped = [], []
    for lineno, ln in body[1:]:
        cells = next(csv.reader([ln]))
        if len(cells) != len(columns):
            raise InputError(f"{name}:{lineno}", ln, f"{len(columns)} comma-separated fields like the header")
        row = {k: v.strip() for k, v in zip(columns, cells)}
        missing = tuple(k for k in REQUIRED if not row.get(k))
        if missing:
            if skip_incomplete:
                skipped.append(SkippedRow(lineno, row.get("model", ""), missing))
                continue
            raise InputError(at(lineno, missing[0]), "", "a value (required column)")
        num = {}
        for k in NUMERIC:
            s = row.get(k, "")
            if not s:
                num[k] = None
                continue
            x = number_text(at(lineno, k), s)
            if not x > 0:
                raise InputError(at(lineno, k), s, "a finite number > 0")
            num[k] = x
        curve = (None, None)
        if row.get("curve_speed_rpm") or row.get("curve_torque_Nm"):
            sp = _floats(at(lineno, "curve_speed_rpm"), row.get("curve_speed_rpm", ""))
            tq = _floats(at(lineno, "curve_torque_Nm"), row.get("curve_torque_Nm", ""))
            if len(sp) != len(tq) or len(sp) < 2:
                raise InputError(at(lineno, "curve_torque_Nm"), row["curve_torque_Nm"],
                                 f"as many torques as curve speeds ({len(sp)}), at least 2")
            if sp[0] < 0 or any(b <= a for a, b in zip(sp, sp[1:])):
                raise InputError(at(lineno, "curve_speed_rpm"), row["curve_speed_rpm"],
                                 "speeds >= 0 in increasing order")
            if any(t <= 0 for t in tq):
                raise InputError(at(lineno, "curve_torque_Nm"), row["curve_torque_Nm"], "torques > 0")
            curve = (tuple(x * RPM for x in sp), tq)
        maker = row.get("manufacturer", "")
        per = lambda k: None if num[k] is None else num[k] * RPM  # noqa: E731
        motors.append(Motor(
            name=f"{maker} {row['model']}".strip(), family=row.get("family", ""),
            peak_torque=num["peak_torque_Nm"], continuous_torque=num["rated_torque_Nm"],
            rotor_inertia=num["rotor_inertia_kgm2"], max_speed=num["max_speed_rpm"] * RPM,
            torque_constant=num["torque_constant_NmA"], resistance=num["resistance_ohm"],
            source=row.get("source", ""), rated_speed=per("rated_speed_rpm"),
            rated_current=num["rated_current_A"], curve_speed=curve[0], curve_torque=curve[1]))
    if not motors:
        raise InputError(name, "no motors", "at least one complete motor row")
    return Catalogue(motors, skipped, name)


def load_catalogue(path=None, *, skip_incomplete=None):
    """Read a motor catalogue: the shipped one by default, or a user CSV in the same format.

    Parameters
    ----------
    path : str or os.PathLike, optional
        A CSV file (format in the module docstring). ``None``: ``axislab/data/motors.csv``.
    skip_incomplete : bool, optional
        Skip rows lacking a required figure instead of raising. Default: skip in the shipped
        catalogue, raise in a user file.

    Returns
    -------
    Catalogue

    Raises
    ------
    InputError
        Naming ``file:line: column`` for a bad or missing value, an unknown column, a bad curve.

    Examples
    --------
    >>> cat = load_catalogue()
    >>> m = next(m for m in cat if m.name == "Yaskawa SGM7A-15A")
    >>> m.peak_torque, m.rotor_inertia, round(m.max_speed, 2)
    (14.7, 0.0002, 628.32)
    >>> [s.model for s in cat.skipped][:2]
    ['AM8111', 'AM8112']
    """
    if path is None:
        return _parse(_shipped_text(), "axislab/data/motors.csv", True if skip_incomplete is None else skip_incomplete)
    from axislab.textfile import read_text

    name = os.fsdecode(os.fspath(path))
    text = read_text(name, "CSV file", key="catalogue", allow_empty=True)
    return _parse(text, name, bool(skip_incomplete))


def write_catalogue(catalogue, path, *, comment=None):
    """Write motors as a CSV that :func:`load_catalogue` reads back (speeds in rpm, full precision).

    The motor's ``name`` goes to ``model`` (``manufacturer`` is left empty, so the name reads back
    unchanged). Written through a temporary file and a rename.

    Parameters
    ----------
    catalogue : iterable of Motor
    path : str or os.PathLike
    comment : str, optional
        A first ``#`` line.

    Examples
    --------
    >>> import os, tempfile
    >>> cat = load_catalogue()
    >>> with tempfile.TemporaryDirectory() as d:
    ...     again = load_catalogue(write_catalogue(cat, os.path.join(d, "copy.csv")))
    >>> [m.name for m in again] == [m.name for m in cat]
    True
    """
    import tempfile

    num = lambda x, scale=1.0: "" if x is None else repr(float(x) / scale)  # noqa: E731
    lst = lambda xs, scale=1.0: "" if xs is None else ";".join(repr(float(x) / scale) for x in xs)  # noqa: E731
    buf = []
    if comment:
        buf.append("# " + comment.replace("\n", " "))
    buf.append("# Units: torque N*m, inertia kg*m^2, speed rpm, torque constant N*m/A, resistance ohm.")
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(COLUMNS)
    for m in catalogue:
        w.writerow(["", m.name, m.family, m.source, num(m.continuous_torque), num(m.peak_torque),
                    num(m.rotor_inertia), num(m.rated_speed, RPM), num(m.max_speed, RPM),
                    num(m.torque_constant), num(m.resistance), num(m.rated_current),
                    lst(m.curve_speed, RPM), lst(m.curve_torque)])
    text = "\n".join(buf) + "\n" + out.getvalue()
    name = os.fspath(path)
    fd, tmp = tempfile.mkstemp(suffix=".csv", dir=os.path.dirname(os.path.abspath(name)))
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, name)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return name


def jittered_catalogue(catalogue, n, *, spread=0.2, seed=0):
    """``n`` synthetic motors drawn from ``catalogue`` with every figure scaled by ``exp(spread·N(0, 1))``.

    For benchmarks and sensitivity studies; deterministic for a given ``seed``. Continuous torque is
    kept at or below peak torque. ``n`` is at most :data:`MAX_MOTORS` (refused up front above it) and
    ``spread`` at most 2.

    Examples
    --------
    >>> cat = jittered_catalogue(load_catalogue(), 50, seed=1)
    >>> len(cat), cat[0].name.endswith("#0")
    (50, True)
    """
    n = c.count("n", n, MAX_MOTORS, "motors")
    spread = c.non_negative_number("spread", spread)
    if spread > 2:
        raise InputError("spread", spread, "a spread <= 2 (a factor exp(2 N(0, 1)) already spans 1e-5 to 1e5)")
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise TypeError(f"seed must be a whole number >= 0, not {seed!r}")
    base = list(catalogue.motors if isinstance(catalogue, Catalogue) else Catalogue(catalogue).motors)
    if not base:
        raise InputError("catalogue", "no motors", "at least one motor to draw from")
    rng = np.random.default_rng(seed)
    picks = rng.integers(0, len(base), size=n)
    factors = np.exp(spread * rng.standard_normal((n, 6)))
    out = []
    for i, (k, f) in enumerate(zip(picks, factors)):
        m = base[k]
        scale = lambda x, g: None if x is None else float(x * g)  # noqa: E731
        peak = m.peak_torque * f[0]
        cont = scale(m.continuous_torque, f[1])
        out.append(dataclasses.replace(
            m, name=f"{m.name} #{i}", peak_torque=float(peak),
            continuous_torque=None if cont is None else min(cont, peak),
            rotor_inertia=float(m.rotor_inertia * f[2]), max_speed=float(m.max_speed * f[3]),
            torque_constant=scale(m.torque_constant, f[4]), resistance=scale(m.resistance, f[5]),
            curve_speed=None, curve_torque=None))
    return Catalogue(out, (), f"jittered({catalogue.path if isinstance(catalogue, Catalogue) else 'motors'})")
