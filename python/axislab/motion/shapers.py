"""Input shapers: impulse trains that cancel the residual vibration of a second-order mode.

Pure numpy math, in the manner of Klipper's ``extras/shaper_defs.py``: each design function returns a
:class:`Shaper` (amplitudes and times), :data:`SHAPERS` tables them with their validity notes, and
:meth:`Shaper.residual_vibration` is the percentage residual vibration

.. math::

    V(\\omega, \\zeta) = e^{-\\zeta\\omega t_n}\\sqrt{C^2 + S^2},\\quad
    C = \\sum_i A_i e^{\\zeta\\omega t_i}\\cos(\\omega_d t_i),\\quad
    S = \\sum_i A_i e^{\\zeta\\omega t_i}\\sin(\\omega_d t_i),

with :math:`\\omega_d = \\omega\\sqrt{1-\\zeta^2}`: the amplitude of the vibration that the impulse train
leaves after its last impulse :math:`t_n`, relative to that of a single unit impulse at :math:`t_n`
(Singer & Seering 1990, eqs 3-5). With :math:`K = e^{-\\zeta\\pi/\\sqrt{1-\\zeta^2}}` and the damped
period :math:`T_d = 1/(f\\sqrt{1-\\zeta^2})` (``f`` in Hz):

- ZV (Singer & Seering 1990): :math:`A = [1, K]/(1+K)`, :math:`t = [0, T_d/2]`;
- ZVD (Singer & Seering 1990): :math:`A = [1, 2K, K^2]/(1+K)^2`, :math:`t = [0, T_d/2, T_d]`;
- EI, extra-insensitive (Singhose, Seering & Singer 1994; Singhose et al. 1997): three impulses with
  :math:`V = V_{tol}` and :math:`\\partial V/\\partial\\omega = 0` at the design frequency and
  :math:`V = 0` at one frequency below and one above it. For :math:`\\zeta = 0` the closed form is
  :math:`A = [(1+V_{tol})/4, (1-V_{tol})/2, (1+V_{tol})/4]`, :math:`t = [0, T_d/2, T_d]`; for
  :math:`\\zeta > 0` :func:`ei` solves the same constraints with :func:`scipy.optimize.root`.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
from scipy import optimize

from axislab import plot
from axislab.exceptions import InputError
from axislab._validate import finite, positive
from axislab.results import Result

#: Largest deviation of the amplitude sum from 1 (the core's check, too).
AMPLITUDE_SUM_TOLERANCE = 1e-9
#: Most frequencies one residual-vibration evaluation takes (times the impulses, in memory).
MAX_FREQUENCIES = 1_000_000
#: Most impulses a shaper may have.
MAX_IMPULSES = 1000


def _array(key, value, expected):
    """``value`` as a float array, or InputError naming ``key``."""
    try:
        return np.array(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise InputError(key, value, expected) from None


def _damping(key, value):
    value = finite(key, value)
    if not 0.0 <= value < 1.0:
        raise InputError(key, value, "a damping ratio in [0, 1)")
    return value


def _frequencies(key, value):
    f = _array(key, value, "finite frequencies >= 0 [Hz]")
    if f.size > MAX_FREQUENCIES:
        raise InputError(key, f"{f.size} frequencies", f"at most {MAX_FREQUENCIES} frequencies")
    if not np.all(np.isfinite(f)) or np.any(f < 0):
        raise InputError(key, value, "finite frequencies >= 0 [Hz]")
    return f


def _readonly(key, values):
    a = _array(key, values, "a list of numbers").ravel()
    if a.size > MAX_IMPULSES:
        raise InputError(key, f"{a.size} impulses", f"at most {MAX_IMPULSES} impulses")
    a.setflags(write=False)
    return a


@dataclasses.dataclass(frozen=True)
class Shaper:
    """An impulse train ``amplitudes`` at ``times`` designed for a mode at ``frequency``.

    Attributes
    ----------
    name : str
        ``"zv"``, ``"zvd"``, ``"ei"`` or a user's name.
    amplitudes : ndarray
        Impulse amplitudes; they sum to 1 so a shaped move ends where the unshaped one does.
    times : ndarray
        Impulse times [s], ascending, the first usually 0.
    frequency : float
        Design (natural) frequency [Hz] of the mode.
    damping_ratio : float
        Design damping ratio of the mode, in [0, 1).

    Examples
    --------
    >>> s = Shaper("half", [0.5, 0.5], [0.0, 0.5], frequency=1.0, damping_ratio=0.0)
    >>> s.duration, round(s.residual_vibration(1.0), 12)
    (0.5, 0.0)
    """

    name: str
    amplitudes: np.ndarray
    times: np.ndarray
    frequency: float
    damping_ratio: float

    def __post_init__(self):
        a, t = _readonly("amplitudes", self.amplitudes), _readonly("times", self.times)
        if len(a) == 0 or len(a) != len(t):
            raise InputError("times", self.times, f"{len(a)} times, one per amplitude (at least one)")
        if not np.all(np.isfinite(a)) or abs(a.sum() - 1.0) > AMPLITUDE_SUM_TOLERANCE:
            raise InputError("amplitudes", self.amplitudes, "finite amplitudes summing to 1 (within 1e-9)")
        if not np.all(np.isfinite(t)) or np.any(t < 0) or np.any(np.diff(t) < 0):
            raise InputError("times", self.times, "finite ascending times >= 0 [s]")
        object.__setattr__(self, "amplitudes", a)
        object.__setattr__(self, "times", t)
        object.__setattr__(self, "frequency", positive("frequency", self.frequency))
        object.__setattr__(self, "damping_ratio", _damping("damping_ratio", self.damping_ratio))

    @property
    def duration(self):
        """Time of the last impulse [s]: how much the shaper lengthens a move.

        Examples
        --------
        >>> zvd(10.0).duration
        0.1
        """
        return float(self.times[-1])

    def residual_vibration(self, frequencies, damping_ratio=None):
        """Percentage residual vibration :math:`100\\,V(\\omega, \\zeta)` of a mode at ``frequencies`` [Hz].

        Parameters
        ----------
        frequencies : float or array_like
            Natural frequencies [Hz] of the mode (>= 0).
        damping_ratio : float, optional
            Damping ratio of the mode; the design damping ratio by default.

        Returns
        -------
        float or ndarray
            Residual vibration [%] relative to a single unit impulse (Singer & Seering 1990); a float
            for a scalar ``frequencies``.

        Examples
        --------
        >>> s = zv(10.0)
        >>> round(s.residual_vibration(10.0), 9), round(s.residual_vibration(11.0), 3)
        (0.0, 15.643)
        """
        f = _frequencies("frequencies", frequencies)
        z = self.damping_ratio if damping_ratio is None else _damping("damping_ratio", damping_ratio)
        w = 2 * np.pi * f[..., None]
        # e^{-ζω t_n} e^{ζω t_i} = e^{-ζω (t_n - t_i)} <= 1: no overflow at high frequency.
        e = self.amplitudes * np.exp(-z * w * (self.times[-1] - self.times))
        phase = w * math.sqrt(1.0 - z * z) * self.times
        v = 100.0 * np.hypot((e * np.cos(phase)).sum(-1), (e * np.sin(phase)).sum(-1))
        return float(v) if v.ndim == 0 else v


def _design(frequency, damping_ratio):
    """``(K, Td)`` of a mode: the amplitude ratio over half a damped period and the damped period."""
    f = positive("frequency", frequency)
    z = _damping("damping_ratio", damping_ratio)
    s = math.sqrt(1.0 - z * z)
    return f, z, math.exp(-z * math.pi / s), 1.0 / (f * s)


def zv(frequency, damping_ratio=0.0):
    """Zero-vibration shaper (Singer & Seering 1990): two impulses half a damped period apart.

    Parameters
    ----------
    frequency : float
        Natural frequency of the mode [Hz].
    damping_ratio : float
        Damping ratio of the mode, in [0, 1).

    Returns
    -------
    Shaper
        ``A = [1, K]/(1+K)``, ``t = [0, Td/2]``.

    Examples
    --------
    >>> s = zv(5.0)
    >>> s.amplitudes.tolist(), s.times.tolist()
    ([0.5, 0.5], [0.0, 0.1])
    """
    f, z, k, td = _design(frequency, damping_ratio)
    return Shaper("zv", np.array([1.0, k]) / (1.0 + k), [0.0, 0.5 * td], f, z)


def zvd(frequency, damping_ratio=0.0):
    """Zero-vibration-and-derivative shaper (Singer & Seering 1990): ``V = 0`` and ``∂V/∂ω = 0``.

    Parameters
    ----------
    frequency : float
        Natural frequency of the mode [Hz].
    damping_ratio : float
        Damping ratio of the mode, in [0, 1).

    Returns
    -------
    Shaper
        ``A = [1, 2K, K²]/(1+K)²``, ``t = [0, Td/2, Td]``.

    Examples
    --------
    >>> s = zvd(5.0)
    >>> s.amplitudes.tolist(), s.times.tolist()
    ([0.25, 0.5, 0.25], [0.0, 0.1, 0.2])
    """
    f, z, k, td = _design(frequency, damping_ratio)
    return Shaper("zvd", np.array([1.0, 2 * k, k * k]) / (1.0 + k) ** 2, [0.0, 0.5 * td, td], f, z)


def _ei_equations(p, z, v_tol):
    """The EI constraints in time scaled by the natural frequency (ω = 1 rad/s)."""
    a1, a2, a3, t2, t3, w_low, w_high = p
    a, t = np.array([a1, a2, a3]), np.array([0.0, t2, t3])
    s = math.sqrt(1.0 - z * z)

    def vector(w):
        e = a * np.exp(z * w * t)
        return (e * np.cos(s * w * t)).sum(), (e * np.sin(s * w * t)).sum()

    e, c, sn = a * np.exp(z * t), np.cos(s * t), np.sin(s * t)
    cc, ss = (e * c).sum(), (e * sn).sum()
    dc, ds = (e * t * (z * c - s * sn)).sum(), (e * t * (z * sn + s * c)).sum()
    low, high = vector(w_low), vector(w_high)
    return [a.sum() - 1.0,
            math.exp(-z * t3) * math.hypot(cc, ss) - v_tol,
            # d(V²)/dω at ω = 1, divided by 2 e^{-2ζ t3}.
            -z * t3 * (cc * cc + ss * ss) + cc * dc + ss * ds,
            *low, *high]


def _ei_undamped(v_tol):
    r = math.acos(-(1.0 - v_tol) / (1.0 + v_tol)) / math.pi
    return np.array([(1 + v_tol) / 4, (1 - v_tol) / 2, (1 + v_tol) / 4, math.pi, 2 * math.pi, r, 2 - r])


def _ei_valid(p, z, v_tol):
    a, t = p[:3], np.array([0.0, p[3], p[4]])
    if np.any(a <= 0) or not 0 < p[3] < p[4] or not 0 < p[5] < 1 < p[6]:
        return False
    # Scaled time is ω t with ω = 1 rad/s: a 1 Hz shaper at times t/2π, mode frequencies as ratios.
    s = Shaper("ei", a / a.sum(), t / (2 * np.pi), 1.0, z)
    hump = s.residual_vibration(np.linspace(p[5], p[6], 201))
    return bool(np.all(hump <= 100 * v_tol * (1 + 1e-9)))


@functools.lru_cache(maxsize=64)
def _ei_damped(z, v_tol):
    """Scaled EI solution ``(A, ω t)`` by continuation in ζ from the undamped closed form."""
    p = _ei_undamped(v_tol)
    steps = max(1, math.ceil(z / 0.01))
    for zi in np.linspace(0.0, z, steps + 1)[1:]:
        sol = optimize.root(_ei_equations, p, args=(float(zi), v_tol), method="hybr", tol=1e-14)
        q = sol.x
        ok = np.max(np.abs(_ei_equations(q, float(zi), v_tol))) < 1e-11 and np.max(np.abs(q[:5] - p[:5])) < 0.3
        if not ok or not _ei_valid(q, float(zi), v_tol):
            return None
        p = q
    return p[:3] / p[:3].sum(), np.array([0.0, p[3], p[4]])


def ei(frequency, damping_ratio=0.0, vibration_tolerance=0.05):
    """Extra-insensitive shaper (Singhose, Seering & Singer 1994; Singhose et al. 1997).

    Three impulses that accept the residual vibration ``vibration_tolerance`` at the design frequency
    (where it peaks, ``∂V/∂ω = 0``) in exchange for zero vibration at one frequency below and one above
    it, which widens the band of frequencies with ``V <= V_tol`` beyond ZVD's at the same duration.

    Parameters
    ----------
    frequency : float
        Natural frequency of the mode [Hz].
    damping_ratio : float
        Damping ratio of the mode, in [0, 1).
    vibration_tolerance : float
        Tolerable residual vibration ``V_tol`` as a fraction, in (0, 1); 0.05 is Singhose's 5 %.

    Returns
    -------
    Shaper
        For ``damping_ratio = 0`` the closed form ``A = [(1+V)/4, (1−V)/2, (1+V)/4]``,
        ``t = [0, Td/2, Td]``. For ``damping_ratio > 0`` the seven EI equations (amplitude sum, ``V``
        and ``∂V/∂ω`` at the design frequency, ``C = S = 0`` at the two zero frequencies) solved for
        the amplitudes, the two later times and the two zero frequencies with
        :func:`scipy.optimize.root`, continued in steps of 0.01 in ζ from the closed form; each step
        is checked (positive amplitudes, ascending times, zeros either side, ``V <= V_tol`` between
        them).

    Raises
    ------
    InputError
        On a bad argument, or ``damping_ratio`` where this three-impulse EI has no such solution
        (above about 0.59 at ``V_tol`` = 5 %).

    Examples
    --------
    >>> s = ei(10.0)
    >>> s.amplitudes.tolist(), s.times.tolist()
    ([0.2625, 0.475, 0.2625], [0.0, 0.05, 0.1])
    >>> round(s.residual_vibration(10.0), 9)
    5.0
    >>> d = ei(10.0, damping_ratio=0.1)
    >>> round(d.residual_vibration(10.0), 9), round(d.duration, 4)
    (5.0, 0.1001)
    """
    f, z, _, td = _design(frequency, damping_ratio)
    v_tol = finite("vibration_tolerance", vibration_tolerance)
    if not 0.0 < v_tol < 1.0:
        raise InputError("vibration_tolerance", vibration_tolerance, "a fraction in (0, 1)")
    if z == 0.0:
        a = [(1 + v_tol) / 4, (1 - v_tol) / 2, (1 + v_tol) / 4]
        return Shaper("ei", a, [0.0, 0.5 * td, td], f, z)
    solved = _ei_damped(z, v_tol)
    if solved is None:
        raise InputError("damping_ratio", damping_ratio,
                         f"a damping ratio for which the three-impulse EI shaper with vibration_tolerance = "
                         f"{v_tol} exists (no checked solution here; use zvd)")
    a, wt = solved
    return Shaper("ei", a, wt / (2 * np.pi * f), f, z)


@dataclasses.dataclass(frozen=True)
class ShaperSpec:
    """One row of :data:`SHAPERS`: a design function with its properties and validity notes.

    Attributes
    ----------
    name : str
        Key in :data:`SHAPERS`.
    design : callable
        ``design(frequency, damping_ratio=0, ...) -> Shaper``.
    impulses : int
        Number of impulses.
    duration_periods : float
        Duration in damped periods ``Td`` (for ζ = 0; the damped EI deviates slightly).
    note : str
        What it cancels and how tolerant it is to a wrong frequency.

    Examples
    --------
    >>> SHAPERS["zvd"].design(20.0).duration
    0.05
    """

    name: str
    design: object
    impulses: int
    duration_periods: float
    note: str


#: The shapers with their validity notes (the ±% bands are V <= 5 % for ζ = 0, from
#: :func:`sensitivity_curve`), like Klipper's ``INPUT_SHAPERS`` table.
SHAPERS = {
    "zv": ShaperSpec("zv", zv, 2, 0.5,
                     "V = 0 at the design frequency and damping; V <= 5 % only within about ±3.2 % of "
                     "it: for a well-known, stable mode."),
    "zvd": ShaperSpec("zvd", zvd, 3, 1.0,
                      "V = 0 and dV/dω = 0 at the design frequency; V <= 5 % within about ±14.4 %."),
    "ei": ShaperSpec("ei", ei, 3, 1.0,
                     "V = V_tol at the design frequency, 0 on either side; V <= 5 % within about ±20 % "
                     "(V_tol = 5 %); damped designs solved numerically, up to ζ ≈ 0.59 at V_tol = 5 %."),
}


@dataclasses.dataclass(frozen=True, eq=False)
class SensitivityCurve(Result):
    """Residual vibration of a shaper against the mode's frequency (its sensitivity curve).

    Attributes
    ----------
    shaper : Shaper
    frequency : ndarray
        Mode frequencies [Hz].
    vibration : ndarray
        Residual vibration [%] at each.
    damping_ratio : float
        Damping ratio of the mode.
    """

    shaper: Shaper
    frequency: np.ndarray
    vibration: np.ndarray
    damping_ratio: float

    status = "ok"

    @property
    def ratio(self):
        """Mode frequency over the design frequency."""
        return self.frequency / self.shaper.frequency

    def band(self, tolerance=5.0):
        """The frequency range ``(low, high)`` [Hz] around the design frequency with ``V <= tolerance`` [%].

        The ends are interpolated linearly between the curve's samples; ``None`` where the curve does
        not leave the band on that side, and ``(None, None)`` when the design frequency is outside it.

        Examples
        --------
        >>> c = sensitivity_curve(zvd(10.0), np.linspace(5, 15, 2001))
        >>> low, high = c.band(5.0)
        >>> round(low, 2), round(high, 2)
        (8.56, 11.44)
        """
        tol = positive("tolerance", tolerance) * (1 + 1e-9)
        f, v = self.frequency, self.vibration
        i = int(np.argmin(np.abs(f - self.shaper.frequency)))
        if v[i] > tol:
            return None, None
        lo = i
        while lo > 0 and v[lo - 1] <= tol:
            lo -= 1
        hi = i
        while hi < len(f) - 1 and v[hi + 1] <= tol:
            hi += 1

        def cross(j, k):
            return float(f[j] + (tol - v[j]) * (f[k] - f[j]) / (v[k] - v[j]))

        return (cross(lo, lo - 1) if lo > 0 else None), (cross(hi, hi + 1) if hi < len(f) - 1 else None)

    @property
    def name(self):
        """``"zv-sensitivity"``."""
        return f"{self.shaper.name}-sensitivity"

    def to_dict(self):
        """``name``, ``status``, ``shaper``, ``design_frequency_hz``, ``design_damping_ratio``,
        ``damping_ratio`` (the mode's), ``band_low_hz`` and ``band_high_hz`` (``V <= 5 %``; ``None``
        beyond the curve), ``frequency_hz`` and ``vibration_percent`` (the curve)."""
        low, high = self.band(5.0)
        return {"name": self.name, "status": self.status, "shaper": self.shaper.name,
                "design_frequency_hz": self.shaper.frequency, "design_damping_ratio": self.shaper.damping_ratio,
                "damping_ratio": self.damping_ratio, "band_low_hz": low, "band_high_hz": high,
                "frequency_hz": self.frequency.tolist(), "vibration_percent": self.vibration.tolist()}

    def table(self):
        """One line: the shaper and its 5 % band."""
        low, high = self.band(5.0)
        fmt = lambda x: "-" if x is None else f"{x:.4g}"  # noqa: E731
        return (f"{self.shaper.name} at {self.shaper.frequency:g} Hz, ζ = {self.shaper.damping_ratio:g}: "
                f"V <= 5 % from {fmt(low)} to {fmt(high)} Hz")

    def draw(self, ax, tolerance=5.0):
        """Draw the residual vibration [%] against the frequency ratio on the axes ``ax``."""
        ax.plot(self.ratio, self.vibration, label=self.shaper.name)
        if tolerance is not None:
            ax.axhline(tolerance, ls=":", color="0.4")
        ax.set_xlabel("mode frequency / design frequency")
        ax.set_ylabel("residual vibration [%]")
        ax.grid(True, alpha=0.3)
        ax.legend()

    def figures(self):
        """``{"sensitivity": Figure}``: the residual vibration against the frequency ratio.

        Examples
        --------
        >>> fig = sensitivity_curve(zv(10.0)).figures()["sensitivity"]
        >>> fig.axes[0].get_ylabel()
        'residual vibration [%]'
        """
        fig = plot.figure()
        self.draw(fig.add_subplot())
        return {"sensitivity": fig}

    def plot(self):
        """The figures of :meth:`figures` as a list."""
        return list(self.figures().values())


def sensitivity_curve(shaper, frequencies=None, *, damping_ratio=None):
    """Residual vibration of ``shaper`` over ``frequencies`` (0.5 to 1.5 times its design by default).

    Parameters
    ----------
    shaper : Shaper
    frequencies : array_like, optional
        Mode frequencies [Hz]; 401 points from 0.5 to 1.5 times the design frequency by default.
    damping_ratio : float, optional
        Damping ratio of the mode; the shaper's design damping ratio by default.

    Returns
    -------
    SensitivityCurve

    Examples
    --------
    >>> c = sensitivity_curve(zv(10.0), [9.0, 10.0, 11.0])
    >>> np.round(c.vibration, 3).tolist()
    [15.643, 0.0, 15.643]
    """
    if not isinstance(shaper, Shaper):
        raise InputError("shaper", shaper, "an axislab.motion.Shaper")
    if frequencies is None:
        frequencies = np.linspace(0.5, 1.5, 401) * shaper.frequency
    f = np.atleast_1d(_frequencies("frequencies", frequencies))
    z = shaper.damping_ratio if damping_ratio is None else _damping("damping_ratio", damping_ratio)
    return SensitivityCurve(shaper, f, np.atleast_1d(shaper.residual_vibration(f, z)), z)
