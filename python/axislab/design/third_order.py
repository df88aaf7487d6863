"""Root choice and gains of a third-order servo, ``s³ + Aω s² + Bω² s + ω³`` (eq 28).

Source: K. A. Pasch, *On Drive Systems for High Performance Machines...*, MIT M.S. thesis, 1984
(``Pasch (1984)``), ch. 5: the criteria table, the Routh, three-real-root and
no-velocity-reversal borders of Fig 27 (eqs 29-39), the constrained ITAE of eqs 43-45 / Fig 32, the
border tables of Figs 33 and 36. The state-feedback gains (eqs 48-52), their difference equation
(appendix ii) and the sample-rate error analysis (appendix i) live in :mod:`axislab.design.sample_rate`
and are re-exported here.

Everything below is normalised to ``ω = 1`` unless a frequency is passed. Errata (see
``docs/third-order.md``): the three-real-root row of the table prints ``(ω1 + 2ω2 B)``, read
``(ω1 + 2ω2)``; Fig 36's 19th ratio is ``28.47368``, not ``28.47388``; the constrained ITAE optimum is
ζ ≈ 0.569, (A, B) ≈ (2.06, 2.40), not 0.575, (2.07, 2.40); eq 50 omits the plant's ``ωn²``, which
eq 48 and the thesis's own K = 0.75 need: ``ω³ = K Kc Ke ωn²``.
"""

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Callable

import numpy as np
from scipy.linalg import expm
from scipy.optimize import brentq, minimize, minimize_scalar

from axislab import _validate as v
from axislab.design.sample_rate import (SampleRateError, StateFeedbackGains, _positive_array,
                                        difference_coefficients, loop_gain_for_bandwidth, sample_rate_error,
                                        sample_rate_plot, sample_rate_rule, state_feedback_gains)
from axislab.exceptions import InputError
from axislab.results import Result, jsonable

__all__ = ["ConstrainedItae", "ItaeOptimum", "CriterionPoint", "CriterionCurve", "NoReversalRow",
           "ThreeRealRow", "BorderTable", "StateFeedbackGains", "REGIONS", "routh_stable", "routh_border",
           "no_reversal_border", "no_reversal_zeta", "three_real_border", "region", "itae",
           "constrained_itae", "unconstrained_itae", "criteria_table", "border_table_no_reversal",
           "border_table_three_real", "ab_chart", "state_feedback_gains", "loop_gain_for_bandwidth",
           "SampleRateError", "sample_rate_error", "sample_rate_rule", "sample_rate_plot",
           "difference_coefficients"]

REGIONS = ("unstable", "three real roots", "no velocity reversal", "velocity reversal")
#: Most rows of a border table (Figs 33, 36 have 20).
MAX_ROWS = 10_000


def _ab(A, B):
    return v.finite("A", A), v.finite("B", B)


def routh_stable(A, B):
    """Whether ``s³ + A s² + B s + 1`` is stable: ``A > 0``, ``B > 0`` and ``AB > 1`` (Routh).

    Parameters
    ----------
    A, B : float
        Coefficients of eq 28 (ω = 1).

    Returns
    -------
    bool

    Examples
    --------
    >>> routh_stable(2, 2), routh_stable(1, 0.9)
    (True, False)
    """
    A, B = _ab(A, B)
    return A > 0 and B > 0 and A * B > 1


def routh_border(A):
    """The Routh border ``B = 1/A`` (Fig 27's hyperbola): one root at ``-ω`` and two at ``±iω``.

    Parameters
    ----------
    A : float or array_like
        ``A > 0``.

    Returns
    -------
    float or ndarray

    Examples
    --------
    >>> routh_border(2.0)
    0.5
    """
    return 1.0 / _positive_array("A", A)


def no_reversal_zeta(A):
    """Damping ratio ``ζ = ω1/ω2 = (A/3)^{3/2}`` on the no-velocity-reversal border (Fig 33).

    Parameters
    ----------
    A : float or array_like
        In ``(0, 3]``; an InputError otherwise.

    Returns
    -------
    float or ndarray

    Examples
    --------
    >>> round(no_reversal_zeta(0.75), 6)
    0.125
    """
    A = _positive_array("A", A)
    if np.any(A > 3):
        raise InputError("A", np.max(A), "0 < A <= 3 (the border needs ζ = ω1/ω2 <= 1)")
    return (A / 3) ** 1.5


def no_reversal_border(A):
    """The no-velocity-reversal border ``B = 3/A + (2/9) A²`` (eq 39), for ``0 < A <= 3``.

    It is eqs 37-38 with ``ζ = ω1/ω2`` (eq 36): the three roots share the real part ``-ω1``. Above it
    the impulse response keeps its sign.

    Parameters
    ----------
    A : float or array_like
        In ``(0, 3]``.

    Returns
    -------
    float or ndarray

    Raises
    ------
    InputError
        If ``A`` is not finite or outside ``(0, 3]``.

    Examples
    --------
    >>> no_reversal_border(1.5)
    2.5
    """
    no_reversal_zeta(A)  # the domain check
    A = _positive_array("A", A)
    return 3 / A + (2 / 9) * A**2


def _border_point(zeta):
    """(A, B) on the no-reversal border from ζ = ω1/ω2 with ω = 1 (eqs 37, 38, 44, 45)."""
    return 3 * zeta ** (2 / 3), (1 + 2 * zeta**2) / zeta ** (2 / 3)


def three_real_border(ratio):
    """(A, B) of ``(s + ω1)(s + ω2)²`` with ``ω1 ω2² = 1`` and ``ω1/ω2 = ratio`` (table, Fig 36).

    ``A = (ω1 + 2ω2)/(ω1 ω2²)^{1/3}``, ``B = (2ω1ω2 + ω2²)/(ω1 ω2²)^{2/3}``. ``ratio > 1`` traces
    the lower branch of Fig 27's real-root region, ``ratio < 1`` the upper; they meet at the cusp (3, 3).

    Parameters
    ----------
    ratio : float or array_like
        ``ω1/ω2 > 0``.

    Returns
    -------
    tuple
        ``(A, B)``, floats or arrays.

    Raises
    ------
    InputError
        If ``ratio`` is not finite and > 0.

    Examples
    --------
    >>> A, B = three_real_border(30.0)
    >>> round(A, 5), round(B, 5)
    (10.29855, 6.31804)
    """
    r = _positive_array("ratio", ratio)
    return (r + 2) / r ** (1 / 3), (2 * r + 1) / r ** (2 / 3)


def region(A, B):
    """Which region of Fig 27 the point (A, B) lies in, decided from the roots of eq 28.

    The real root ``-r`` is taken from ``numpy.roots`` and polished by Newton; the other two are the
    roots of ``s² + (A - r) s + 1/r`` (Vieta). They are real, or a pair at ``-σ ± iωd`` with
    ``σ = (A - r)/2 = ζω2``. The impulse response keeps its sign iff ``ζω2 >= ω1``, i.e. ``σ >= r``
    (eq 35 and Figs 29-31: ``ζ - ω1/ω2 > 0`` has no zero in ``0 < t < ∞``). Borders belong to the
    non-reversing side; on the cusp (3, 3) the triple root is ill-conditioned and either
    "three real roots" or "no velocity reversal" may come back.

    Parameters
    ----------
    A, B : float
        Coefficients of eq 28 (ω = 1).

    Returns
    -------
    str
        One of :data:`REGIONS`: ``"unstable"``, ``"three real roots"``, ``"no velocity reversal"``,
        ``"velocity reversal"``.

    Examples
    --------
    >>> region(1.75, 2.15), region(3.5, 3.45), region(2.0, 2.6), region(1.0, 0.5)
    ('velocity reversal', 'three real roots', 'no velocity reversal', 'unstable')
    """
    A, B = _ab(A, B)
    p = np.roots([1.0, A, B, 1.0])
    if p.real.max() >= -1e-12 * np.abs(p).max():
        return "unstable"
    s = p[np.argmin(np.abs(p.imag))].real
    for _ in range(8):
        d = (3 * s + 2 * A) * s + B
        if d == 0:
            break
        s -= (((s + A) * s + B) * s + 1) / d
    r = -s
    disc = (A - r) ** 2 - 4 / r
    if disc >= -1e-9 * (A - r) ** 2:
        return "three real roots"
    return "no velocity reversal" if (A - r) / 2 >= r * (1 - 1e-9) else "velocity reversal"


def _region_codes(A, B):
    """Vectorised region index into REGIONS from the coefficients: Routh, the cubic's discriminant, and
    the sign of q(-A/3) (the real root lies in [-A/3, 0) iff q(-A/3) <= 0). For shading charts."""
    A, B = np.broadcast_arrays(np.asarray(A, float), np.asarray(B, float))
    disc = 18 * A * B - 4 * A**3 + A**2 * B**2 - 4 * B**3 - 27
    codes = np.where(2 * A**3 / 27 - A * B / 3 + 1 <= 0, 2, 3)
    codes = np.where(disc >= 0, 1, codes)
    return np.where((A > 0) & (B > 0) & (A * B > 1), codes, 0)


class _ErrorResponse:
    """The error ``e = 1 - y`` of the unit step response of ``1/(s³ + A s² + B s + 1)``.

    ``E(s) = (s² + A s + B)/q(s)``, realised as ``x' = M x``, ``x(0) = b``, ``e = c·x``; sampled exactly
    by powers of ``expm(M dt)`` (valid for repeated roots too). ``∫ t e dt = c·(t M⁻¹ - M⁻²) x(t)``,
    so between sign changes of ``e`` the ITAE integral is exact.
    """

    def __init__(self, A, B):
        self.A, self.B = A, B
        self.M = np.array([[-A, -B, -1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
        self.c = np.array([1.0, A, B])
        p = np.roots([1.0, A, B, 1.0])
        sigma = -p.real.max()
        if not sigma > 0:
            if A <= 0:
                raise InputError("A", A, "A > 0 (Routh)")
            raise InputError("B", B, f"a Routh-stable point: B > 0 and B > 1/A (A = {A!r})")
        wd = np.abs(p.imag).max()
        # The grid only has to separate sign changes (half a damped period apart) and resolve the
        # fastest pole; 40 slowest time constants leave e < 1e-15 (only crossings beyond it are lost).
        dt = 0.5 / np.abs(p).max()
        if wd > 0:
            dt = min(dt, 2 * np.pi / wd / 64)
        n = min(int(np.ceil(40 / sigma / dt)) + 1, 400_000)
        self.dt, self.t = dt, np.arange(n) * dt
        X = np.empty((n, 3))
        X[0] = (1.0, 0.0, 0.0)
        phi, m = expm(self.M * dt), 128
        for k in range(1, min(m, n)):
            X[k] = phi @ X[k - 1]
        # Blocks of m samples advance together by expm(M m dt): exact, and no Python loop per sample.
        phim = expm(self.M * (dt * m)).T
        for j in range(m, n, m):
            X[j:j + m] = X[j - m:min(n, j + m) - m] @ phim
        self.X, self.e = X, X @ self.c
        Mi = np.linalg.inv(self.M)
        self._Mi, self._Mi2 = Mi, Mi @ Mi

    def state(self, t):
        # Taylor series from the nearest earlier sample: |t - t_k| < dt keeps ||M h|| small, so a few
        # terms reach rounding and this is ~20x cheaper than expm inside root finding.
        k = min(int(t / self.dt), len(self.t) - 1)
        hM = self.M * (t - self.t[k])
        term = self.X[k].copy()
        x = term.copy()
        for j in range(1, 40):
            term = hM @ term / j
            x += term
            if np.abs(term).max() <= 1e-17 * np.abs(x).max():
                break
        return x

    def error(self, t):
        return float(self.c @ self.state(t))

    def _tie(self, t, x):
        # The antiderivative of t·e(t), zero at t = ∞.
        return float(self.c @ (t * self._Mi - self._Mi2) @ x)

    def itae(self):
        e, tiny = self.e, 1e-14
        k = np.nonzero((e[:-1] * e[1:] < 0) & (np.maximum(abs(e[:-1]), abs(e[1:])) > tiny))[0]
        # F(t) = ∫ t e dt is stationary where e = 0, so a crossing time off by δ moves the ITAE by O(δ²).
        ts = [brentq(self.error, self.t[i], self.t[i + 1], xtol=1e-12) for i in k]
        tie = [self._tie(0.0, self.X[0])] + [self._tie(t, self.state(t)) for t in ts] + [0.0]
        return float(sum(abs(b - a) for a, b in zip(tie[:-1], tie[1:])))

    def overshoot(self):
        k = int(np.argmin(self.e))
        if self.e[k] >= 0:
            return 0.0
        lo, hi = self.t[max(k - 1, 0)], self.t[min(k + 1, len(self.t) - 1)]
        r = minimize_scalar(self.error, bounds=(lo, hi), method="bounded", options={"xatol": 1e-10})
        return -float(min(r.fun, self.e[k]))

    def settling_time(self, band=0.02):
        out = np.nonzero(np.abs(self.e) > band)[0]
        k = out[-1]
        if k + 1 >= len(self.t):  # only for extreme (A, B), when the grid was capped
            return float(self.t[-1])
        sign = math.copysign(band, self.e[k])
        return float(brentq(lambda t: self.error(t) - sign, self.t[k], self.t[k + 1], xtol=1e-12))


def itae(A, B):
    """ITAE ``∫₀^∞ t |1 - y(t)| dt`` of the unit step response of ``1/(s³ + A s² + B s + 1)`` (eq 43).

    Computed exactly: the error's sign changes are located on a grid and refined, and ``∫ t e dt`` has a
    closed form between them (see ``_ErrorResponse``).

    Parameters
    ----------
    A, B : float
        Coefficients of eq 28 (ω = 1).

    Returns
    -------
    float

    Raises
    ------
    InputError
        If (A, B) is not Routh-stable.

    Examples
    --------
    Without overshoot the ITAE is ``B² - A`` (``-dE/ds`` at 0); for (3, 3) that is 6:

    >>> round(itae(3, 3), 9)
    6.0
    """
    A, B = _ab(A, B)
    return _ErrorResponse(A, B).itae()


@dataclass(frozen=True, eq=False)
class ConstrainedItae(Result):
    """The minimum-ITAE point on the no-velocity-reversal border, ω = 1 (eqs 43-45, Fig 32).

    Attributes
    ----------
    zeta : float
        ``ζ = ω1/ω2`` (eq 44).
    A, B : float
        Coefficients of eq 28 (eqs 37-38).
    itae : float
        The minimum ITAE.
    converged : bool
        Whether the bounded search met its tolerance.
    """

    zeta: float
    A: float
    B: float
    itae: float
    converged: bool = True

    @property
    def name(self):
        """``constrained-itae``."""
        return "constrained-itae"

    @property
    def status(self):
        """``"ok"``, or ``"not_converged"`` if the search ran out of iterations."""
        return "ok" if self.converged else "not_converged"

    @property
    def omega1_ratio(self):
        """``ω1/ω2``, equal to ζ on the border (eq 44)."""
        return self.zeta

    def to_dict(self):
        """``name``, ``status``, ``zeta``, ``A``, ``B``, ``itae`` (ω = 1)."""
        return jsonable({"name": self.name, "status": self.status, "zeta": self.zeta, "A": self.A, "B": self.B,
                         "itae": self.itae})

    def table(self):
        """One line."""
        return (f"constrained ITAE (no-velocity-reversal border, ω = 1): ζ = {self.zeta:.4f}, "
                f"A = {self.A:.4f}, B = {self.B:.4f}, ITAE = {self.itae:.4f}")


def constrained_itae():
    """Minimise the ITAE along the no-velocity-reversal border (eqs 43-45, Fig 32).

    ``ω1 ω2² = 1`` and ``ζ = ω1/ω2`` leave one parameter, ζ in (0, 1]; bounded Brent search over
    ``[0.05, 1]``. Gives ζ ≈ 0.5689, (A, B) ≈ (2.0598, 2.3993); the thesis prints ζ ≈ 0.575 and
    (2.07, 2.40). Since the border's step response never overshoots, its ITAE is ``B² - A``, whose
    minimum is at ``ζ² = (√129 - 1)/32`` — an independent check (``tests/test_third_order.py``).

    Returns
    -------
    ConstrainedItae

    Examples
    --------
    >>> r = constrained_itae()
    >>> round(r.zeta, 3), round(r.A, 2), round(r.B, 2)
    (0.569, 2.06, 2.4)
    """
    res = minimize_scalar(lambda z: itae(*_border_point(z)), bounds=(0.05, 1.0), method="bounded",
                          options={"xatol": 1e-9})
    z = float(res.x)
    return ConstrainedItae(z, *map(float, _border_point(z)), float(res.fun), bool(res.success))


@dataclass(frozen=True)
class ItaeOptimum:
    """The unconstrained minimum-ITAE (A, B), ω = 1, and its ITAE."""

    A: float
    B: float
    itae: float


def unconstrained_itae(start=(1.75, 2.15)):
    """Minimise the ITAE over (A, B) (Nelder-Mead from Graham & Lathrop's rounded 1.75, 2.15).

    Gives about (1.7828, 2.1715), ITAE 3.1383, against 3.1432 at (1.75, 2.15).

    Parameters
    ----------
    start : tuple of float
        Starting (A, B).

    Returns
    -------
    ItaeOptimum

    Examples
    --------
    >>> r = unconstrained_itae()
    >>> round(r.A, 2), round(r.B, 2)
    (1.78, 2.17)
    """
    x0 = [v.positive("start[0]", start[0]), v.positive("start[1]", start[1])]

    def f(x):
        return itae(*x) if routh_stable(*x) else math.inf

    res = minimize(f, x0, method="Nelder-Mead", options={"xatol": 1e-7, "fatol": 1e-12})
    return ItaeOptimum(float(res.x[0]), float(res.x[1]), float(res.fun))


@lru_cache(maxsize=1)
def _optima():
    """(unconstrained, constrained) optima, computed once for the table and the chart."""
    return unconstrained_itae(), constrained_itae()


@dataclass(frozen=True, eq=False)
class CriterionPoint(Result):
    """One (A, B) choice of the criteria table with its step response at ω = 1.

    Attributes
    ----------
    name : str
    A, B : float
    source : str
        ``"computed"`` here, or ``"literature"`` (the value as the thesis prints it).
    roots : tuple of complex
        Roots of eq 28 with ω = 1.
    overshoot : float
        Step overshoot [%].
    settling_time : float
        2 % settling time [s at ω = 1 rad/s].
    itae : float
        Eq 43.
    velocity_reverses : bool
        Whether the impulse response changes sign (:func:`region` is ``"velocity reversal"``).
    region : str
    """

    name: str
    A: float
    B: float
    source: str
    roots: tuple
    overshoot: float
    settling_time: float
    itae: float
    velocity_reverses: bool
    region: str

    @property
    def status(self):
        """Always ``"ok"``: a row of the table."""
        return "ok"

    def to_dict(self):
        """``name``, ``A``, ``B``, ``source``, ``roots`` (ω = 1, ``[re, im]``), ``overshoot_percent``,
        ``settling_time_s`` (2 %, at ω = 1 rad/s: times scale as 1/ω), ``itae``, ``reverses`` (whether the
        velocity of a step, the impulse response, changes sign) and ``region``."""
        return jsonable({"name": self.name, "kind": "point", "status": self.status, "A": self.A, "B": self.B,
                         "source": self.source, "roots": list(self.roots), "overshoot_percent": self.overshoot,
                         "settling_time_s": self.settling_time, "itae": self.itae,
                         "reverses": self.velocity_reverses, "region": self.region})

    def table(self):
        """One row of :func:`criteria_text`."""
        return criteria_text([self])


@dataclass(frozen=True, eq=False)
class CriterionCurve(Result):
    """A border of the criteria table, given as a function of ``parameter``."""

    name: str
    description: str
    function: Callable
    parameter: str

    @property
    def status(self):
        """Always ``"ok"``."""
        return "ok"

    def to_dict(self):
        """``name``, ``kind`` (``"border"``), ``description``, ``parameter``."""
        return {"name": self.name, "kind": "border", "status": self.status, "description": self.description,
                "parameter": self.parameter}

    def table(self):
        """``name: description``."""
        return f"{self.name}: {self.description}"


CRITERIA_COLUMNS = [("criterion", "name", str), ("A", "A", None), ("B", "B", None), ("source", "source", str),
                    ("overshoot [%]", "overshoot_percent", None), ("settle 2% [ω=1]", "settling_time_s", None),
                    ("ITAE", "itae", None), ("region", "region", str)]


def criteria_text(points):
    """The criteria table as text: one row per :class:`CriterionPoint`."""
    from axislab.tables import general, text_table

    formats = {"A": general(4), "B": general(4), "overshoot_percent": general(3), "settling_time_s": general(4),
               "itae": general(4)}
    cols = [(h, k, f or formats[k]) for h, k, f in CRITERIA_COLUMNS]
    return text_table([p.to_dict() for p in points], cols)


def _point(name, A, B, source):
    r = _ErrorResponse(A, B)
    roots = tuple(complex(x) for x in sorted(np.roots([1.0, A, B, 1.0]), key=lambda z: (z.real, z.imag)))
    reg = region(A, B)
    return CriterionPoint(name, float(A), float(B), source, roots, 100 * r.overshoot(), r.settling_time(),
                          r.itae(), reg == "velocity reversal", reg)


def criteria_table():
    """Pasch's criteria table with every point's roots, overshoot, settling time and ITAE (ω = 1).

    Butterworth comes from poles at 120°, 180°, 240° on the unit circle, equal roots from (s + 1)³,
    the ITAE and constrained-ITAE points from the minimisations; Phelan, Graham & Lathrop's ITAE and
    the thesis's constrained ITAE are the printed values. Routh, three-real-root and no-reversal rows
    are :class:`CriterionCurve`. Takes about 0.3 s.

    Returns
    -------
    list of CriterionPoint or CriterionCurve

    Examples
    --------
    >>> rows = {r.name: r for r in criteria_table()}
    >>> b = rows["Butterworth"]
    >>> round(b.A, 12), round(b.B, 12), round(b.overshoot, 1), b.velocity_reverses
    (2.0, 2.0, 8.1, True)
    """
    bw = np.poly(np.exp(1j * np.radians([120.0, 180.0, 240.0]))).real
    eq = np.poly([-1.0, -1.0, -1.0])
    opt, con = _optima()
    return [
        CriterionCurve("Routh's criterion", "stable iff A > 0, B > 0, AB > 1; border B = 1/A",
                       routh_border, "A"),
        _point("Butterworth", bw[1], bw[2], "computed"),
        _point("Phelan", 2.15, 2.32, "literature"),
        _point("Equal real roots", eq[1], eq[2], "computed"),
        _point("ITAE (Graham & Lathrop)", 1.75, 2.15, "literature"),
        _point("ITAE", opt.A, opt.B, "computed"),
        _point("Constrained ITAE (Pasch)", 2.07, 2.40, "literature"),
        _point("Constrained ITAE", con.A, con.B, "computed"),
        CriterionCurve("Three real roots", "border of (s + ω1)(s + ω2)², both branches (ratio < 1: upper)",
                       three_real_border, "ratio = ω1/ω2"),
        CriterionCurve("No velocity reversal", "ζω2 = ω1: B = 3/A + (2/9)A², 0 < A <= 3 (eq 39)",
                       no_reversal_border, "A"),
    ]


@dataclass(frozen=True)
class NoReversalRow:
    """A row of Fig 33: ``A``, ``B`` (eq 39) and ``zeta = (A/3)^{3/2}``."""

    A: float
    B: float
    zeta: float


@dataclass(frozen=True)
class ThreeRealRow:
    """A row of Fig 36: ``ratio = ω1/ω2`` and its ``A, B``."""

    ratio: float
    A: float
    B: float


@dataclass(frozen=True, eq=False)
class BorderTable(Result):
    """A border table (Fig 33 or Fig 36) as a result: its rows and a title.

    Examples
    --------
    >>> t = BorderTable("no-reversal-border", "Fig 33", tuple(border_table_no_reversal(2)))
    >>> t.to_dict()["rows"][1]
    {'A': 3.0, 'B': 3.0, 'zeta': 1.0}
    """

    name: str
    title: str
    rows: tuple

    @property
    def status(self):
        """Always ``"ok"``."""
        return "ok"

    def to_dict(self):
        """``name``, ``title``, ``status`` and ``rows`` (``A``, ``B``, ``zeta`` or ``ratio``, ``A``, ``B``)."""
        import dataclasses

        return jsonable({"name": self.name, "title": self.title, "status": self.status,
                         "rows": [dataclasses.asdict(r) for r in self.rows]})

    def table(self):
        """The title and the rows to 7 significant figures, as the thesis prints them."""
        import dataclasses

        from axislab.tables import general, text_table

        rows = [dataclasses.asdict(r) for r in self.rows]
        keys = list(rows[0]) if rows else []
        return f"{self.title}\n" + text_table(rows, [(k, k, general(7)) for k in keys], left=0)


def _row_count(n, least=1):
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not least <= n <= MAX_ROWS:
        raise InputError("n", n, f"an integer in {least}..{MAX_ROWS}")
    return int(n)


def border_table_no_reversal(n=20):
    """Fig 33: ``A = 3k/n`` (0.15 k for n = 20), k = 1..n, along the no-reversal border.

    Parameters
    ----------
    n : int
        Number of rows.

    Returns
    -------
    list of NoReversalRow

    Examples
    --------
    >>> border_table_no_reversal()[0]
    NoReversalRow(A=0.15, B=20.005, zeta=0.01118033988749895)
    """
    n = _row_count(n)
    return [NoReversalRow(a, float(no_reversal_border(a)), float(no_reversal_zeta(a)))
            for a in (3.0 * k / n for k in range(1, n + 1))]


def border_table_three_real(n=20, max_ratio=30.0):
    """Fig 36: ``ratio = 1 + k (max_ratio - 1)/(n - 1)``, k = 0..n-1, along the three-real border.

    Parameters
    ----------
    n : int
        Number of rows, >= 2.
    max_ratio : float
        Last ``ω1/ω2``.

    Returns
    -------
    list of ThreeRealRow

    Examples
    --------
    >>> r = border_table_three_real()[18]
    >>> round(r.ratio, 5), round(r.A, 6), round(r.B, 6)
    (28.47368, 9.979537, 6.214477)
    """
    n = _row_count(n, 2)
    top = v.positive("max_ratio", max_ratio)
    out = []
    for k in range(n):
        r = 1.0 + k * (top - 1.0) / (n - 1)
        a, b = three_real_border(r)
        out.append(ThreeRealRow(r, float(a), float(b)))
    return out


def ab_chart(a_max=6.0, b_max=6.0):
    """Fig 27: the A-B plane with its regions, borders and the criteria points.

    Regions are shaded from the coefficients (Routh, the cubic's discriminant, the sign of ``q(-A/3)``);
    the three-real-root border is drawn for ``ω1/ω2`` below 1 (upper branch) and above 1 (lower).

    Parameters
    ----------
    a_max, b_max : float
        Axis limits.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> fig = ab_chart()
    >>> fig.axes[0].get_xlabel()
    'A'
    """
    from matplotlib.colors import ListedColormap

    from axislab.plot import figure

    a_max, b_max = v.positive("a_max", a_max), v.positive("b_max", b_max)
    fig = figure(7.0, 6.0)
    ax = fig.subplots()
    ga, gb = np.meshgrid(np.linspace(1e-3, a_max, 400), np.linspace(1e-3, b_max, 400))
    colours = ["#e8e8e8", "#cfe3f5", "#d5efd0", "#fbe3c8"]
    ax.contourf(ga, gb, _region_codes(ga, gb), levels=[-0.5, 0.5, 1.5, 2.5, 3.5],
                cmap=ListedColormap(colours))
    a = np.linspace(1 / b_max, a_max, 400)
    ax.plot(a, routh_border(a), "k-", lw=1.2, label="Routh: AB = 1")
    for ratios, style in ((np.geomspace(1e-3, 1, 400), "b-"), (np.geomspace(1, 1e3, 400), "b-")):
        ax.plot(*three_real_border(ratios), style, lw=1.2)
    ax.plot([], [], "b-", label="three real roots border")
    a = np.linspace(0.05, 3.0, 300)
    ax.plot(a, no_reversal_border(a), "g--", lw=1.5, label="no velocity reversal (eq 39)")
    opt, con = _optima()
    # Label offsets in points, chosen so the five close-together labels do not overlap.
    points = [("Butterworth", 2.0, 2.0, (6, -10)), ("Phelan", 2.15, 2.32, (7, -4)),
              ("equal roots", 3.0, 3.0, (7, -8)), ("ITAE", opt.A, opt.B, (-28, -3)),
              ("constrained ITAE", con.A, con.B, (-20, 8))]
    for name, pa, pb, offset in points:
        ax.plot(pa, pb, "ko", ms=4)
        ax.annotate(name, (pa, pb), xytext=offset, textcoords="offset points", fontsize=8)
    for text, xy in (("unstable", (0.3, 0.6)), ("three real roots", (4.6, 4.4)),
                     ("no velocity reversal", (0.6, 4.6)), ("velocity reversal", (1.0, 1.6))):
        ax.text(*xy, text, fontsize=9, style="italic")
    ax.set(xlim=(0, a_max), ylim=(0, b_max), xlabel="A", ylabel="B",
           title="Roots of s³ + Aωs² + Bω²s + ω³ (Pasch Fig 27)")
    ax.legend(loc="lower right", fontsize=8)
    return fig
