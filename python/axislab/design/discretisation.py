"""Continuous to discrete time: ZOH (step invariant), Tustin, forward and backward rules, matched pole-zero.

Oei (1996): the step-invariant (zero-order-hold) transform
``P(z) = (1 - z⁻¹) Z{L⁻¹{P(s)/s}}`` (eqs 3.7-3.8), which turns eq 2.24 at T = 1e-4 s into eq 3.9; the
bilinear transform ``s = (2/T)(1 - z⁻¹)/(1 + z⁻¹)`` (eq 4.1) used for the compensator of eq 4.2.
Pasch (1984), appendix ii: the backward rectangular rule
``s = (z - 1)/(T z) = (1 - z⁻¹)/T`` (eq ii2 prints ``(1 - z)/(Tz)``, with the sign reversed; eq ii3 follows
from the rule as given here). The forward rule is ``s = (z - 1)/T``.

The matched pole-zero method is implemented here rather than taken from python-control: its
``sample_system(..., 'matched')`` (0.10.2) divides the DC gain by the mapped one and returns NaN
coefficients for any plant with a pole at s = 0, and it adds no zeros at z = -1.
"""

import math
from dataclasses import dataclass

import control
import numpy as np

from axislab import _validate as v
from axislab.exceptions import InputError

__all__ = ["METHODS", "Discretisation", "FrequencyComparison", "discretize"]

METHODS = ("zoh", "tustin", "forward", "backward", "matched")


@dataclass(frozen=True, eq=False)
class FrequencyComparison:
    """Continuous ``H(jω)`` against discrete ``H(e^{jωT})`` at the same frequencies.

    Attributes
    ----------
    frequencies : numpy.ndarray
        ω [rad/s], up to the Nyquist frequency π/T.
    continuous, discrete : numpy.ndarray
        Complex responses.

    Examples
    --------
    >>> import control
    >>> c = discretize(control.tf([1.0], [1.0, 0.0]), 0.1, "backward").bode([1.0])
    >>> c.continuous_phase.round(3).tolist(), c.discrete_phase.round(3).tolist()
    ([-90.0], [-87.135])
    """

    frequencies: np.ndarray
    continuous: np.ndarray
    discrete: np.ndarray

    @property
    def continuous_magnitude(self):
        """``|H(jω)|``."""
        return np.abs(self.continuous)

    @property
    def discrete_magnitude(self):
        """``|H(e^{jωT})|``."""
        return np.abs(self.discrete)

    @property
    def continuous_phase(self):
        """Unwrapped phase of ``H(jω)`` [deg], starting on the branch of its low-frequency slope."""
        return self._phases()[0]

    @property
    def discrete_phase(self):
        """Unwrapped phase of ``H(e^{jωT})`` [deg], on the continuous phase's branch at the first point."""
        return self._phases()[1]

    def magnitude_error_db(self):
        """``20 log10 |H_d / H_c|`` [dB] at each frequency (a method: it derives from both responses)."""
        with np.errstate(divide="ignore"):
            return 20 * np.log10(self.discrete_magnitude / self.continuous_magnitude)

    def phase_error(self):
        """Discrete minus continuous phase [deg] at each frequency."""
        pc, pd = self._phases()
        return pd - pc

    def _phases(self):
        pc = np.degrees(np.unwrap(np.angle(self.continuous)))
        pd = np.degrees(np.unwrap(np.angle(self.discrete)))
        # A system with m net integrators starts near -90 m degrees; np.angle alone cannot tell -180
        # from +180 for a double integrator, so put the first point on that branch.
        w, h = self.frequencies, self.continuous
        m = 0.0
        if len(w) > 1 and w[1] > w[0]:
            m = -math.log(abs(h[1]) / abs(h[0])) / math.log(w[1] / w[0])
        pc -= 360.0 * round((pc[0] + 90.0 * round(m)) / 360.0)
        pd -= 360.0 * round((pd[0] - pc[0]) / 360.0)
        return pc, pd


@dataclass(frozen=True, eq=False)
class Discretisation:
    """A continuous system, its discrete equivalent, and how it was made.

    Attributes
    ----------
    continuous : control.TransferFunction or control.StateSpace
        The system as given.
    discrete : control.TransferFunction
        The discrete equivalent, ``dt = period``, denominator monic.
    method : str
        One of :data:`METHODS`.
    period : float
        Sample period T [s].
    prewarp : float or None
        Tustin prewarp frequency [rad/s].
    poles, zeros : numpy.ndarray
        z-plane poles and zeros (``zeros`` is None for a MIMO system).

    Examples
    --------
    >>> import control
    >>> d = discretize(control.tf([2.0], [1.0, 2.0]), 0.5, "zoh")
    >>> d.discrete.dt, round(float(d.poles[0]), 6)   # e^{-2 T}
    (0.5, 0.367879)
    """

    continuous: object
    discrete: control.TransferFunction
    method: str
    period: float
    prewarp: float | None
    poles: np.ndarray
    zeros: np.ndarray | None

    @property
    def nyquist(self):
        """π/T [rad/s].

        Examples
        --------
        >>> import control
        >>> discretize(control.tf([1.0], [1.0, 1.0]), 1e-3, "zoh").nyquist
        3141.59...
        """
        return math.pi / self.period

    def _siso(self):
        if not self.discrete.issiso():
            raise InputError("system", self.continuous, "a SISO system for a frequency response comparison")

    def default_frequencies(self, n=400):
        """A log grid from a decade below the slowest non-zero pole or zero (or Nyquist/1000) to Nyquist.

        Examples
        --------
        >>> import control
        >>> w = discretize(control.tf([1.0], [1.0, 1.0]), 1e-3, "zoh").default_frequencies()
        >>> len(w), round(float(w[0]), 3)
        (400, 0.1)
        """
        self._siso()
        num, den = _num_den(self.continuous)
        roots = np.abs(np.concatenate([np.roots(num), np.roots(den)]))
        roots = roots[roots > 0]
        low = self.nyquist * 1e-3
        if roots.size:
            low = min(low, 0.1 * roots.min())
        # Stop just short of Nyquist: zeros at z = -1 (Tustin, matched) make |H_d| exactly 0 there.
        return np.logspace(math.log10(low), math.log10(0.999 * self.nyquist), n)

    def bode(self, frequencies=None):
        """Compare continuous and discrete frequency responses.

        Parameters
        ----------
        frequencies : array_like, optional
            ω [rad/s], each > 0 and <= π/T; default :meth:`default_frequencies`.

        Returns
        -------
        FrequencyComparison

        Examples
        --------
        >>> import control
        >>> d = discretize(control.tf([1.0], [1.0, 1.0]), 0.01, "zoh")
        >>> c = d.bode([0.1, 1.0])
        >>> bool(abs(c.magnitude_error_db()).max() < 1e-3)
        True
        """
        self._siso()
        if frequencies is None:
            w = self.default_frequencies()
        else:
            w = np.atleast_1d(np.asarray(frequencies, dtype=float))
            if (w.ndim != 1 or not np.all(np.isfinite(w)) or np.any(w <= 0)
                    or np.any(w > self.nyquist * (1 + 1e-12))):
                raise InputError("frequencies", frequencies,
                                 f"frequencies > 0 and <= the Nyquist frequency π/T = {self.nyquist:.6g} rad/s")
        num, den = _num_den(self.continuous)
        s = 1j * w
        hc = np.polyval(num, s) / np.polyval(den, s)
        z = np.exp(s * self.period)
        nd, dd = self.discrete.num[0][0], self.discrete.den[0][0]
        hd = np.polyval(nd, z) / np.polyval(dd, z)
        return FrequencyComparison(w, hc, hd)

    def plot(self, frequencies=None):
        """Bode comparison (magnitude, phase; like Oei Fig 3.11) and the z-plane pole-zero map.

        Returns
        -------
        matplotlib.figure.Figure

        Examples
        --------
        >>> import control
        >>> fig = discretize(control.tf([1.0], [1.0, 1.0]), 0.1, "tustin").plot()
        >>> len(fig.axes)
        3
        """
        from axislab.plot import figure

        c = self.bode(frequencies)
        fig = figure(10.0, 5.5)
        gs = fig.add_gridspec(2, 2, width_ratios=[1.6, 1.0])
        ax_m = fig.add_subplot(gs[0, 0])
        ax_p = fig.add_subplot(gs[1, 0], sharex=ax_m)
        ax_z = fig.add_subplot(gs[:, 1])
        label = f"discrete ({self.method}, T = {self.period:g} s)"
        with np.errstate(divide="ignore"):
            ax_m.semilogx(c.frequencies, 20 * np.log10(c.continuous_magnitude), label="continuous")
            ax_m.semilogx(c.frequencies, 20 * np.log10(c.discrete_magnitude), "--", label=label)
        ax_p.semilogx(c.frequencies, c.continuous_phase)
        ax_p.semilogx(c.frequencies, c.discrete_phase, "--")
        for ax in (ax_m, ax_p):
            ax.axvline(self.nyquist, color="grey", lw=0.8, ls=":")
            ax.grid(True, which="both", alpha=0.3)
        ax_m.set_ylabel("magnitude [dB]")
        ax_m.legend(loc="best", fontsize="small")
        ax_p.set_ylabel("phase [deg]")
        ax_p.set_xlabel("ω [rad/s] (dotted: Nyquist π/T)")
        t = np.linspace(0, 2 * np.pi, 361)
        ax_z.plot(np.cos(t), np.sin(t), color="grey", lw=0.8)
        ax_z.plot(self.poles.real, np.imag(self.poles), "x", ms=8, label="poles")
        if self.zeros is not None and len(self.zeros):
            ax_z.plot(self.zeros.real, np.imag(self.zeros), "o", mfc="none", ms=8, label="zeros")
        ax_z.axhline(0, color="grey", lw=0.5)
        ax_z.axvline(0, color="grey", lw=0.5)
        ax_z.set_aspect("equal", adjustable="datalim")
        ax_z.set_xlabel("Re z")
        ax_z.set_ylabel("Im z")
        ax_z.set_title("z-plane")
        ax_z.legend(loc="best", fontsize="small")
        return fig


def _trim(p):
    p = np.trim_zeros(np.atleast_1d(np.asarray(p, dtype=float)), "f")
    return p if p.size else np.zeros(1)


def _tidy(roots):
    roots = np.asarray(roots, dtype=complex)
    return roots.real if np.all(roots.imag == 0) else roots


def _num_den(system):
    """Numerator and denominator (highest power first, leading zeros trimmed) of a SISO system."""
    if isinstance(system, control.TransferFunction):
        return _trim(system.num[0][0]), _trim(system.den[0][0])
    # State space: build from poles, zeros and gain rather than ss2tf, whose numerator carries
    # round-off in the leading coefficients (e.g. 1.8e-14 s³) that become huge spurious zeros.
    A, B, C, D = (np.asarray(m, dtype=float) for m in (system.A, system.B, system.C, system.D))
    p = np.linalg.eigvals(A) if A.size else np.zeros(0)
    z = np.asarray(system.zeros()) if A.size else np.zeros(0)
    z = z[np.isfinite(z)]
    s0 = 1j * 1.5 * (1.0 + float(np.max(np.abs(np.concatenate([p, z])), initial=0.0)))
    h0 = (C @ np.linalg.solve(s0 * np.eye(A.shape[0]) - A, B) + D)[0, 0] if A.size else D[0, 0]
    k = (h0 * np.prod(s0 - p) / np.prod(s0 - z)).real
    return _trim(k * np.real(np.poly(z))), _trim(np.real(np.poly(p)))


def _substitute(num, den, a, b, c, d):
    """``N(s)/D(s)`` with ``s = (a z + b)/(c z + d)``, as polynomials in z; denominator made monic.

    Both are multiplied by ``(c z + d)^n``, ``n = max(deg N, deg D)``, so each ``s^k`` becomes
    ``(a z + b)^k (c z + d)^(n-k)``.
    """
    n = max(len(num), len(den)) - 1

    def sub(p):
        p = np.concatenate([np.zeros(n + 1 - len(p)), p])
        out = np.zeros(n + 1)
        for i, coef in enumerate(p):
            k = n - i
            term = coef * np.polymul(_power([a, b], k), _power([c, d], n - k))
            out[n + 1 - len(term):] += term
        return out

    nz, dz = _trim(sub(num)), _trim(sub(den))
    lead = dz[0]
    if lead == 0:
        raise InputError("system", (num, den), "a system with a finite discrete equivalent")
    return nz / lead, dz / lead


def _power(p, k):
    out = np.ones(1)
    for _ in range(k):
        out = np.polymul(out, p)
    return out


def _matched(num, den, T):
    """Matched pole-zero equivalent: returns (numerator, denominator, zeros, poles) in z.

    Each pole and zero maps by ``z = e^{sT}``. Zeros at s = ∞ map to z = -1, all but one of them so that
    one sample of delay remains for the computation (Franklin, Powell & Workman, *Digital Control of
    Dynamic Systems*, 3rd ed., ch. 6, zero-pole matching equivalents, the "modified" rule; Franklin, Powell
    & Emami-Naeini, *Feedback Control of Dynamic Systems*, 7th ed., pp. 607-611): a strictly proper system
    of relative degree r gets r - 1 zeros at -1, a biproper one none. The gain matches the low-frequency
    asymptote: with ``H(s) = s^-m G(s)`` (m net poles at the origin) and ``H_d(z) = ((z-1)/T)^-m G_d(z)``,
    ``G_d(1) = G(0)``; for m = 0 that is the DC gain.
    """
    zs, ps = np.roots(num), np.roots(den)
    k = num[0] / den[0]
    scale = max(1.0, float(np.max(np.abs(np.concatenate([zs, ps])), initial=0.0)))
    tol = 1e-10 * scale
    z_origin, p_origin = np.abs(zs) <= tol, np.abs(ps) <= tol
    zs, ps = np.where(z_origin, 0.0, zs), np.where(p_origin, 0.0, ps)
    zd, pd = np.exp(zs * T), np.exp(ps * T)
    extra = len(ps) - len(zs) - 1 if len(ps) > len(zs) else 0
    m = int(p_origin.sum() - z_origin.sum())
    g0 = k * np.prod(-zs[~z_origin]) / np.prod(-ps[~p_origin])
    r1 = 2.0 ** extra * np.prod(1 - zd[~z_origin]) / np.prod(1 - pd[~p_origin])
    kd = (g0 * T ** m / r1).real
    zd = np.concatenate([zd, -np.ones(extra)])
    nz = kd * np.real(np.poly(zd)) if len(zd) else np.array([kd])
    return _trim(nz), _trim(np.real(np.poly(pd))), _tidy(zd), _tidy(pd)


def _finite(system):
    if isinstance(system, control.TransferFunction):
        arrays = [np.asarray(p) for row in system.num + system.den for p in row]
    else:
        arrays = [np.asarray(m) for m in (system.A, system.B, system.C, system.D)]
    return all(np.all(np.isfinite(a)) for a in arrays)


def discretize(system, period, method, *, prewarp=None):
    """Discrete equivalent of a continuous system.

    Parameters
    ----------
    system : control.TransferFunction or control.StateSpace
        Continuous-time. ``"forward"``, ``"backward"`` and ``"matched"`` need a SISO system; ``"zoh"`` and
        ``"tustin"`` also take a MIMO ``StateSpace`` (delegated to ``control.sample_system``).
    period : float
        Sample period T [s], > 0.
    method : {"zoh", "tustin", "forward", "backward", "matched"}
        ``"zoh"``: step invariant (Oei eqs 3.7-3.8), needs a proper system. ``"tustin"``:
        ``s = (2/T)(z - 1)/(z + 1)`` (Oei eq 4.1), or with ``prewarp`` ω,
        ``s = (ω/tan(ωT/2))(z - 1)/(z + 1)``. ``"forward"``: ``s = (z - 1)/T``. ``"backward"``:
        ``s = (z - 1)/(T z)`` (Pasch eq ii2, sign corrected). ``"matched"``: ``z = e^{sT}`` for poles and
        zeros, relative degree minus one zeros at z = -1, low-frequency gain matched (see ``_matched``).
    prewarp : float, optional
        Tustin only: the frequency [rad/s], 0 < ω < π/T, at which the discrete response equals the
        continuous one exactly.

    Returns
    -------
    Discretisation

    Examples
    --------
    Tustin maps Oei's lead zero s = -1/0.1402 at T = 10 ms to β of eq 4.2:

    >>> import control
    >>> d = discretize(control.tf([0.1402, 1.0], [1.0]), 1e-2, "tustin")
    >>> print(f"{float(d.zeros[0]):.10f}")
    0.9311294766
    >>> discretize(control.tf([1.0], [1.0, 2.0]), 0.1, "forward").discrete.den[0][0].tolist()
    [1.0, -0.8]
    """
    T = v.positive("period", period)
    if not isinstance(method, str) or method not in METHODS:
        raise InputError("method", method, "one of " + ", ".join(repr(m) for m in METHODS))
    if not isinstance(system, (control.TransferFunction, control.StateSpace)):
        raise InputError("system", system, "a python-control TransferFunction or StateSpace")
    if not system.isctime():
        raise InputError("system", system, "a continuous-time system (dt = 0)")
    if not _finite(system):
        raise InputError("system", system, "a system with finite coefficients (no NaN or inf)")
    if prewarp is not None:
        if method != "tustin":
            raise InputError("prewarp", prewarp, "None unless method is 'tustin'")
        prewarp = v.positive("prewarp", prewarp)
        if prewarp >= math.pi / T:
            raise InputError("prewarp", prewarp,
                             f"a frequency below the Nyquist frequency π/T = {math.pi / T:.6g} rad/s")
    siso = system.issiso()
    if not siso:
        if method not in ("zoh", "tustin") or not isinstance(system, control.StateSpace):
            raise InputError("system", system,
                             f"a SISO system for method {method!r} (MIMO: a StateSpace, with 'zoh' or 'tustin')")
        kw = {"prewarp_frequency": prewarp} if prewarp is not None else {}
        ds = control.sample_system(system, T, "zoh" if method == "zoh" else "bilinear", **kw)
        return Discretisation(system, control.tf(ds), method, T, prewarp, _tidy(np.linalg.eigvals(ds.A)), None)

    num, den = _num_den(system)
    if method in ("zoh", "matched") and len(num) > len(den):
        raise InputError("system", system, f"a proper transfer function for method {method!r}")
    zeros = poles = None
    if method == "zoh":
        d = control.sample_system(control.tf(num, den), T, "zoh")
        nz, dz = _trim(d.num[0][0]), _trim(d.den[0][0])
        nz, dz = nz / dz[0], dz / dz[0]
    elif method == "tustin":
        K = 2.0 / T if prewarp is None else prewarp / math.tan(prewarp * T / 2)
        nz, dz = _substitute(num, den, K, -K, 1.0, 1.0)
    elif method == "forward":
        nz, dz = _substitute(num, den, 1.0 / T, -1.0 / T, 0.0, 1.0)
    elif method == "backward":
        nz, dz = _substitute(num, den, 1.0, -1.0, T, 0.0)
    else:
        nz, dz, zeros, poles = _matched(num, den, T)
    if zeros is None:
        zeros = _tidy(np.roots(nz)) if np.any(nz) else np.zeros(0)
        poles = _tidy(np.roots(dz))
    return Discretisation(system, control.tf(nz, dz, T), method, T, prewarp, poles, zeros)
