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

Poles and zeros are never taken as roots of the discrete coefficients: at a short period every root
crowds z = 1 and the coefficients nearly cancel (eq 3.9's denominator sums to about 1e-12), so their
roots carry rounding noise from the 5th digit on, and a stable plant can show a pole at |z| > 1. The
poles are the exact images of the continuous poles (``e^{pT}`` for ZOH and matched, ``(K + p)/(K - p)``
for Tustin, ``1/(1 - pT)`` backward, ``1 + pT`` forward); the ZOH zeros are the invariant zeros of the
discretised state space, computed in the delta form ``δ = (z - 1)/T``.
"""

import math
from dataclasses import dataclass

import control
import numpy as np

from axislab import _validate as v
from axislab.exceptions import InputError
from axislab.results import Result

__all__ = ["METHODS", "Discretisation", "FrequencyComparison", "discretize", "discretisation_figure"]

#: A discrete equivalent whose frequency error is reported (``max_magnitude_error_db``): up to this
#: fraction of the Nyquist frequency, where every rule departs from the continuous response by construction.
ERROR_BAND = 0.1
#: Most frequencies a comparison evaluates (a budget: each costs a few complex products per root).
MAX_FREQUENCIES = 1_000_000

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
class Discretisation(Result):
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
        z-plane poles and zeros (``zeros`` is None for a MIMO system): the exact images of the
        continuous roots, and for ZOH the zeros of the discretised state space, not the roots of
        ``discrete``'s rounded coefficients (see the module's note).
    gain : float or None
        ``k`` of ``H(z) = k Π(z - zeros)/Π(z - poles)``; None for a MIMO system.
    continuous_poles : numpy.ndarray or None
        s-plane poles [rad/s] of ``continuous``, those the z-plane poles are the images of.
    label : str
        What the system is (``"plant"``, a loop's name): the first part of :attr:`name`.

    Examples
    --------
    >>> import control
    >>> d = discretize(control.tf([2.0], [1.0, 2.0]), 0.5, "zoh")
    >>> d.discrete.dt, round(float(d.poles[0]), 6), d.status   # e^{-2 T}
    (0.5, 0.367879, 'ok')
    """

    continuous: object
    discrete: control.TransferFunction
    method: str
    period: float
    prewarp: float | None
    poles: np.ndarray
    zeros: np.ndarray | None
    gain: float | None = None
    continuous_poles: np.ndarray | None = None
    label: str = "system"

    @property
    def name(self):
        """``label: method``, e.g. ``plant: zoh`` (file names ``plant-zoh``)."""
        return f"{self.label}: {self.method}"

    @property
    def status(self):
        """``"unstable"`` when a continuous pole in the open left half plane maps onto or outside the
        unit circle (the forward rule at too long a period does), else ``"ok"``.

        Examples
        --------
        >>> import control
        >>> discretize(control.tf([1.0], [1.0, 30.0]), 0.1, "forward").status   # z = 1 - 30 T = -2
        'unstable'
        """
        if self.continuous_poles is None:
            return "ok"
        p = np.asarray(self.continuous_poles, complex)
        z = _pole_images(p, self.method, self.period, self.prewarp)
        stable = p.real < 0
        return "unstable" if np.any(stable & ~(np.abs(z) < 1)) else "ok"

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
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 2 <= n <= MAX_FREQUENCIES:
            raise InputError("n", n, f"an integer in 2..{MAX_FREQUENCIES}")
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

        The discrete response is evaluated from the factored form ``k Π(z - zeros)/Π(z - poles)``, not
        from the coefficients: near z = 1 the coefficient form loses as many digits as its roots crowd
        (about four for eq 3.9), the factored form none.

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
            try:
                w = np.atleast_1d(np.asarray(frequencies, dtype=float))
            except (TypeError, ValueError):
                raise InputError("frequencies", frequencies, "an array of frequencies [rad/s]") from None
            if w.ndim != 1 or w.size > MAX_FREQUENCIES:
                raise InputError("frequencies", f"shape {w.shape}", f"a 1-D array of at most {MAX_FREQUENCIES}")
            if (not w.size or not np.all(np.isfinite(w)) or np.any(w <= 0)
                    or np.any(w > self.nyquist * (1 + 1e-12))):
                raise InputError("frequencies", frequencies,
                                 f"frequencies > 0 and <= the Nyquist frequency π/T = {self.nyquist:.6g} rad/s")
        num, den = _num_den(self.continuous)
        s = 1j * w
        hc = np.polyval(num, s) / np.polyval(den, s)
        z = np.exp(s * self.period)
        hd = np.full(z.shape, complex(self.gain))
        for r in self.zeros:
            hd *= z - r
        for r in self.poles:
            hd /= z - r
        return FrequencyComparison(w, hc, hd)

    def max_errors(self, band=ERROR_BAND):
        """Largest ``|magnitude error|`` [dB] and ``|phase error|`` [deg] against the continuous response
        over the default frequencies up to ``band`` × Nyquist (where the rules are meant to agree).

        Returns
        -------
        tuple of float
            ``(dB, deg)``; ``(None, None)`` for a MIMO system.

        Examples
        --------
        >>> import control
        >>> db, deg = discretize(control.tf([1.0], [1.0, 1.0]), 1e-3, "zoh").max_errors()
        >>> round(db, 3), round(deg, 1)      # the hold's half-sample lag ωT/2 is 9° at Nyquist/10
        (0.035, 8.9)
        """
        x = v.positive("band", band)
        if x > 1:
            raise InputError("band", band, "a fraction of the Nyquist frequency in (0, 1]")
        if not self.discrete.issiso():
            return None, None
        w = self.default_frequencies()
        w = w[w <= self.nyquist * x]
        if not w.size:
            return None, None
        c = self.bode(w)
        return float(np.max(np.abs(c.magnitude_error_db()))), float(np.max(np.abs(c.phase_error())))

    def to_dict(self):
        """``name``, ``system``, ``method``, ``status``, ``period_s``, ``prewarp_rad_s``, ``poles``, ``zeros``
        (z-plane, complex as ``[re, im]``), ``gain``, ``numerator``, ``denominator`` (powers of z, highest
        first; rounded: their roots are not ``poles``/``zeros`` to full precision), ``continuous_poles_rad_s``,
        ``max_magnitude_error_db``, ``max_phase_error_deg`` (against the continuous response up to
        ``error_band_rad_s``, a tenth of Nyquist) and ``nyquist_frequency_rad_s``.

        Examples
        --------
        >>> import control
        >>> d = discretize(control.tf([1.0], [1.0, 1.0]), 0.1, "forward")
        >>> {k: d.to_dict()[k] for k in ("poles", "zeros", "numerator", "denominator")}
        {'poles': [0.9], 'zeros': [], 'numerator': [0.1], 'denominator': [1.0, -0.9]}
        """
        from axislab.results import jsonable

        siso = self.discrete.issiso()
        db, deg = self.max_errors()
        coefficients = (lambda a: np.atleast_1d(np.asarray(a, float)).tolist())
        return jsonable({
            "name": self.name, "system": self.label, "method": self.method, "status": self.status,
            "period_s": self.period, "prewarp_rad_s": self.prewarp,
            "poles": _plain(self.poles), "zeros": None if self.zeros is None else _plain(self.zeros),
            "gain": self.gain,
            "numerator": coefficients(self.discrete.num[0][0]) if siso else None,
            "denominator": coefficients(self.discrete.den[0][0]) if siso else None,
            "continuous_poles_rad_s": None if self.continuous_poles is None else _plain(self.continuous_poles),
            "max_magnitude_error_db": db, "max_phase_error_deg": deg,
            "error_band_rad_s": ERROR_BAND * self.nyquist, "nyquist_frequency_rad_s": self.nyquist,
        })

    def table(self):
        """One row: system, method, status, z poles and zeros, the largest errors up to Nyquist/10."""
        return discretisation_table([self])

    def figures(self):
        """``{name: Figure}``: the Bode comparison and the z-plane map (:func:`discretisation_figure`)."""
        if not self.discrete.issiso():
            return {}
        return {self.name: discretisation_figure(self)}

    def plot(self):
        """The figures of :meth:`figures` as a list."""
        return list(self.figures().values())


def discretisation_table(results):
    """The table of ``axislab design discretize``: one row per :class:`Discretisation`."""
    from axislab.tables import general, roots, text_table

    rows = []
    for d in results:
        db, deg = d.max_errors()
        rows.append({"system": d.label, "method": d.method, "status": d.status, "poles": roots(d.poles, 6),
                     "zeros": "-" if d.zeros is None else roots(d.zeros, 6), "db": db, "deg": deg})
    columns = [("system", "system", str), ("method", "method", str), ("status", "status", str),
               ("z poles", "poles", str), ("z zeros", "zeros", str), ("max |Δ| [dB]", "db", general(3)),
               ("max |Δ| [deg]", "deg", general(3))]
    return text_table(rows, columns, left=3)


def _plain(roots):
    """Roots as reals where every imaginary part is 0, else complex."""
    roots = np.asarray(roots, dtype=complex)
    return roots.real.tolist() if np.all(roots.imag == 0) else roots.tolist()


def discretisation_figure(d, frequencies=None):
    """Bode comparison (magnitude, phase; like Oei Fig 3.11) and the z-plane pole-zero map of ``d``.

    Parameters
    ----------
    d : Discretisation
        A SISO discretisation.
    frequencies : array_like, optional
        As for :meth:`Discretisation.bode`.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import control
    >>> fig = discretisation_figure(discretize(control.tf([1.0], [1.0, 1.0]), 0.1, "tustin"))
    >>> len(fig.axes)
    3
    """
    from axislab.plot import figure

    if not isinstance(d, Discretisation):
        raise TypeError(f"d: expected a Discretisation, not {type(d).__name__}")
    c = d.bode(frequencies)
    fig = figure(10.0, 5.5)
    gs = fig.add_gridspec(2, 2, width_ratios=[1.6, 1.0])
    ax_m = fig.add_subplot(gs[0, 0])
    ax_p = fig.add_subplot(gs[1, 0], sharex=ax_m)
    ax_z = fig.add_subplot(gs[:, 1])
    label = f"discrete ({d.method}, T = {d.period:g} s)"
    with np.errstate(divide="ignore"):
        ax_m.semilogx(c.frequencies, 20 * np.log10(c.continuous_magnitude), label="continuous")
        ax_m.semilogx(c.frequencies, 20 * np.log10(c.discrete_magnitude), "--", label=label)
    ax_p.semilogx(c.frequencies, c.continuous_phase)
    ax_p.semilogx(c.frequencies, c.discrete_phase, "--")
    for ax in (ax_m, ax_p):
        ax.axvline(d.nyquist, color="grey", lw=0.8, ls=":")
        ax.grid(True, which="both", alpha=0.3)
    ax_m.set_ylabel("magnitude [dB]")
    ax_m.set_title(d.name)
    ax_m.legend(loc="best", fontsize="small")
    ax_p.set_ylabel("phase [deg]")
    ax_p.set_xlabel("ω [rad/s] (dotted: Nyquist π/T)")
    _root_panel(ax_z, d)
    return fig


def _root_panel(ax, d):
    """The z-plane pole-zero map of ``d`` with its unit circle, or, when every pole crowds z = 1
    (:func:`axislab.design.w_plane.crowded_at_one`), their w-plane images (with the zeros near z = 1) beside the continuous poles."""
    from axislab.design.w_plane import crowded_at_one, near_one, root_list, to_w

    zeros = d.zeros if d.zeros is not None else np.zeros(0, complex)
    if crowded_at_one(d.poles):
        far = zeros[~near_one(zeros)]
        poles, zeros = to_w(d.poles, d.period), to_w(zeros[near_one(zeros)], d.period)
        if d.continuous_poles is not None:
            s = np.asarray(d.continuous_poles, complex)
            ax.plot(s.real, s.imag, "+", ms=12, color="0.5", label="continuous poles (s)")
        ax.axvline(0, color="grey", lw=0.8)
        ax.set_xlabel("Re w [1/s]")
        ax.set_ylabel("Im w [rad/s]")
        ax.set_title("w-plane, w = (2/T)(z - 1)/(z + 1)" + (f"\nnot shown: zeros at z = {root_list(far)}" if len(far)
                                                          else ""), fontsize="medium")
    else:
        poles = d.poles
        t = np.linspace(0, 2 * np.pi, 361)
        ax.plot(np.cos(t), np.sin(t), color="grey", lw=0.8)
        ax.axvline(0, color="grey", lw=0.5)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("Re z")
        ax.set_ylabel("Im z")
        ax.set_title("z-plane")
    ax.plot(poles.real, np.imag(poles), "x", ms=8, label="poles")
    if len(zeros):
        ax.plot(zeros.real, np.imag(zeros), "o", mfc="none", ms=8, label="zeros")
    ax.axhline(0, color="grey", lw=0.5)
    ax.legend(loc="best", fontsize="small")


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


def _pole_images(p, method, T, prewarp=None):
    """The exact z-plane images of s-plane roots ``p`` under ``method``'s map."""
    p = np.asarray(p, dtype=complex)
    with np.errstate(divide="ignore", invalid="ignore"):
        if method in ("zoh", "matched"):
            return np.exp(p * T)
        if method == "tustin":
            K = 2.0 / T if prewarp is None else prewarp / math.tan(prewarp * T / 2)
            return (K + p) / (K - p)
        if method == "forward":
            return 1.0 + p * T
        return 1.0 / (1.0 - p * T)


#: Where each rational rule sends s = ∞: the zeros (poles) a strictly proper (improper) system gains.
_IMAGE_OF_INFINITY = {"tustin": -1.0, "backward": 0.0, "forward": None}


def _continuous_roots(system, num, den):
    """s-plane zeros and poles of a SISO system: eigenvalues and invariant zeros for a state space."""
    if isinstance(system, control.StateSpace):
        A = np.asarray(system.A, dtype=float)
        if not A.size:
            return np.zeros(0, complex), np.zeros(0, complex)
        z = np.asarray(system.zeros(), dtype=complex)
        return z[np.isfinite(z)], np.linalg.eigvals(A).astype(complex)
    z = np.roots(num) if np.any(num) else np.zeros(0)
    return np.asarray(z, complex), np.asarray(np.roots(den), complex)


def _mapped_roots(zs, ps, method, T, prewarp):
    """z-plane zeros and poles of a rational rule: images of the s-plane ones, and of s = ∞ for the degree
    difference. A zero mapped to z = ∞ (at s = 2/T for Tustin) drops out, as the numerator's degree does."""
    zd, pd = _pole_images(zs, method, T, prewarp), _pole_images(ps, method, T, prewarp)
    zd = zd[np.isfinite(zd)]
    extra = _IMAGE_OF_INFINITY[method]
    if extra is not None:
        k = len(ps) - len(zs)
        if k > 0:
            zd = np.concatenate([zd, np.full(k, extra)])
        elif k < 0:
            pd = np.concatenate([pd, np.full(-k, extra)])
    return zd, pd


def _realisation(system, num, den):
    """A state space of a SISO system, balanced (powers of two, exact) so that its pencil is well scaled."""
    import warnings

    import scipy.linalg
    import scipy.signal

    with warnings.catch_warnings():
        # scipy's tf2ss warns of "badly conditioned" coefficients of widely spread size: the balancing
        # below is what deals with them.
        warnings.simplefilter("ignore", scipy.signal.BadCoefficients)
        ss = system if isinstance(system, control.StateSpace) else control.ss(control.tf(num, den))
    A, B, C, D = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (ss.A, ss.B, ss.C, ss.D))
    n = A.shape[0] if A.size else 0
    if n == 0:
        return np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), D.reshape(1, 1)
    S = np.block([[A, B], [C, D]])
    _, (scale, _) = scipy.linalg.matrix_balance(S, permute=False, separate=True)
    sx, su = scale[:n], scale[n]
    return A * sx[None, :] / sx[:, None], B * su / sx[:, None], C * sx[None, :] / su, D


def _zoh_delta(A, B, T):
    """``Aδ = (A_d - I)/T`` and ``Bδ = B_d/T`` of the ZOH equivalent (eq 3.8), without forming
    ``A_d = e^{AT}``: both are ``φ1(AT) = Σ (AT)^k/(k + 1)!`` times ``A`` or ``B``, and
    ``expm([[AT, I], [0, 0]])`` holds ``φ1(AT)`` in its upper right block."""
    import scipy.linalg

    n = A.shape[0]
    M = np.zeros((2 * n, 2 * n))
    M[:n, :n], M[:n, n:] = A * T, np.eye(n)
    phi1 = scipy.linalg.expm(M)[:n, n:]
    return A @ phi1, phi1 @ B


def _zoh_zeros_gain(A, B, C, D, T, poles_s):
    """Zeros and gain ``k`` of the ZOH equivalent, ``H(z) = k Π(z - zeros)/Π(z - e^{pT})``.

    The zeros are the finite generalised eigenvalues δ of the pencil ``[[Aδ, Bδ], [C, D]] - δ [[I, 0],
    [0, 0]]`` (the invariant zeros of the discrete state space in the delta form), ``z = 1 + T δ``: no
    polynomial and no ``A_d`` near the identity is formed, so nothing cancels. There are ``n - 1`` of them
    (``n`` with a direct feedthrough), the smallest δ; the gain follows from the state space at a point
    ``δ0`` away from every root.
    """
    import scipy.linalg

    n = A.shape[0]
    if n == 0:
        return np.zeros(0, complex), float(D[0, 0])
    Ad, Bd = _zoh_delta(A, B, T)
    P = np.block([[Ad, Bd], [C, D]])
    Q = np.zeros_like(P)
    Q[:n, :n] = np.eye(n)
    alpha, beta = scipy.linalg.eigvals(P, Q, homogeneous_eigvals=True)
    finite = np.abs(beta) > 1e-13 * np.hypot(np.abs(alpha), np.abs(beta))
    delta = alpha[finite] / beta[finite]
    delta = delta[np.argsort(np.abs(delta))][: n - 1 if D[0, 0] == 0 else n]
    delta_p = np.expm1(np.asarray(poles_s, complex) * T) / T
    d0 = 2j * (1.0 + float(np.max(np.abs(np.concatenate([delta, delta_p])), initial=0.0)))
    h0 = (C @ np.linalg.solve(d0 * np.eye(n) - Ad, Bd) + D)[0, 0]
    # z0 - r = T (δ0 - δr): the T's of the n poles and m zeros leave T^(n - m).
    gain = h0 * np.prod(d0 - delta_p) / np.prod(d0 - delta) * T ** (len(delta_p) - len(delta))
    zeros = 1.0 + T * delta
    # A real zero from a real pencil has imaginary part exactly 0; pairs are exact conjugates.
    return zeros, float(gain.real)


def _finite(system):
    if isinstance(system, control.TransferFunction):
        arrays = [np.asarray(p) for row in system.num + system.den for p in row]
    else:
        arrays = [np.asarray(m) for m in (system.A, system.B, system.C, system.D)]
    return all(np.all(np.isfinite(a)) for a in arrays)


def discretize(system, period, method, *, prewarp=None, label="system"):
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
    label : str, optional
        What the system is, for the result's :attr:`~Discretisation.name` (``"plant"``, a loop's name).

    Returns
    -------
    Discretisation
        Poles are the exact images of the continuous poles; ZOH zeros are the invariant zeros of the
        discretised state space; Tustin, forward and backward zeros the images of the continuous zeros
        (and of s = ∞: z = -1 for Tustin, 0 backward).

    Examples
    --------
    Tustin maps s = -1/0.1402, the pole of Oei's lead (eq 3.3 prints its time constant in the zero), at
    T = 10 ms to β of eq 4.2:

    >>> import control
    >>> d = discretize(control.tf([1.0], [0.1402, 1.0]), 1e-2, "tustin")
    >>> print(f"{float(d.poles[0]):.10f}")
    0.9311294766
    >>> discretize(control.tf([1.0], [1.0, 2.0]), 0.1, "forward").discrete.den[0][0].tolist()
    [1.0, -0.8]
    """
    T = v.positive("period", period)
    if not isinstance(label, str):
        raise TypeError(f"label: expected a string, not {type(label).__name__}")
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
        ps = np.linalg.eigvals(np.asarray(system.A, float)).astype(complex)
        return Discretisation(system, control.tf(ds), method, T, prewarp,
                              _tidy(_pole_images(ps, method, T, prewarp)), None, None, ps, label)

    num, den = _num_den(system)
    if method in ("zoh", "matched") and len(num) > len(den):
        raise InputError("system", system, f"a proper transfer function for method {method!r}")
    zs, ps = _continuous_roots(system, num, den)
    if method == "zoh":
        # The coefficients from the factored form: those of control.sample_system carry ~1e-8 relative
        # error in eq 3.9's numerator (they come from a polynomial of the state space); these ~1e-15.
        try:
            with np.errstate(all="ignore"):
                zeros, gain = _zoh_zeros_gain(*_realisation(system, num, den), T, ps)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError):
            raise InputError("period", period, "a period for which the ZOH equivalent is finite (e^{AT} "
                             "overflows)") from None
        poles = _pole_images(ps, "zoh", T)
        nz, dz = _trim(gain * np.real(np.poly(zeros))), _trim(np.real(np.poly(poles)))
    elif method == "matched":
        nz, dz, zeros, poles = _matched(num, den, T)
        gain = float(nz[0] / dz[0])
    else:
        a, b, c, e = {"tustin": (None, None, 1.0, 1.0), "forward": (1.0 / T, -1.0 / T, 0.0, 1.0),
                      "backward": (1.0, -1.0, T, 0.0)}[method]
        if method == "tustin":
            K = 2.0 / T if prewarp is None else prewarp / math.tan(prewarp * T / 2)
            a, b = K, -K
        nz, dz = _substitute(num, den, a, b, c, e)
        zeros, poles = _mapped_roots(zs, ps, method, T, prewarp)
        gain = float(nz[0] / dz[0])
    if not np.any(nz):
        zeros, gain = np.zeros(0), 0.0
    if not all(np.all(np.isfinite(a)) for a in (nz, dz, poles, zeros)) or not math.isfinite(gain):
        raise InputError("period", period, "a period for which the discrete equivalent is finite (e^{pT} of the "
                         f"fastest pole, |p| = {np.max(np.abs(ps), initial=0.0):.3g} rad/s, overflows)")
    return Discretisation(system, control.tf(nz, dz, T), method, T, prewarp, _tidy(poles), _tidy(zeros), gain,
                          ps, label)
