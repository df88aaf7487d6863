"""State feedback ``1 + Kv s + Ka s²`` of the third-order servo: gains, difference equation, sample rate.

Source: K. A. Pasch, *On Drive Systems for High Performance Machines...*, MIT M.S. thesis, 1984
(``Pasch (1984)``): ch. 5 eqs 48-52 (the gains), appendix ii (eqs ii1-ii3, the difference
equation realising them) and appendix i (eqs i1-i17, Fig 47, the error of that realisation against the
sample rate). Re-exported by :mod:`axislab.design.third_order`.

Eq 50 prints ``ω = (K Kc Ke)^{1/3}``; eq 48's constant term is ``K Kc Ke ωn²``, and only
``ω³ = K Kc Ke ωn²`` reproduces the thesis's own K = 0.75 for ω = 64 rad/s (the printed form would give
K = 264). The gains here use the corrected form.

For ``x = sin ωt`` sampled every ``τ`` (``θ = ωτ``), the normalised errors of the backward first and
second differences are ``E_vel = C cos ωt + D sin ωt`` (i5) and ``E_acc = F cos ωt + G sin ωt`` (i13)
with, after correcting two printed signs (derived again from i4 and i12, and checked against them
numerically in ``tests/test_third_order.py``)::

    C = (θ - sin θ)/θ                  (i6 prints -sin θ - θ)
    D = (cos θ - 1)/θ                  (i7)
    F = (sin 2θ - 2 sin θ)/θ²          (i14)
    G = (-cos 2θ + 2 cos θ - 1)/θ² - 1 (i15 omits the -1 that the exact -ω² sin ωt contributes)

Appendix ii: the backward rule is ``s = (z - 1)/(T z)``; eq ii2 prints ``(1 - z)/(T z)``, which would
flip the sign of every ``Kv`` term of eq ii3.
"""

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from axislab import _validate as v
from axislab.exceptions import InputError
from axislab.results import Result

__all__ = ["StateFeedbackGains", "state_feedback_gains", "loop_gain_for_bandwidth", "SampleRateError",
           "sample_rate_error", "sample_rate_rule", "sample_rate_plot", "difference_coefficients",
           "SampleRateRule"]


#: Largest ``ωτ`` [rad] evaluated: a signal sampled this coarsely has 1e-6 samples per cycle.
MAX_OMEGA_TAU = 2 * np.pi * 1e6


def _positive_array(key, value):
    """``value`` as a float or float array, every element finite and > 0, else InputError."""
    if np.ndim(value) == 0:
        return v.positive(key, value)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(key, value, "an array of numbers") from None
    bad = ~(np.isfinite(arr) & (arr > 0))
    if bad.any():
        raise InputError(key, arr[bad].flat[0], "finite numbers > 0")
    return arr


@dataclass(frozen=True)
class SampleRateError:
    """Peak errors and phases of the backward first and second differences of ``sin ωt`` (appendix i).

    ``E_vel(t) = C cos ωt + D sin ωt = E_vel⁰ sin(ωt + φ_vel)``, likewise for acceleration. Every
    field is a float, or an array shaped like ``omega_tau``.

    Attributes
    ----------
    omega_tau : float or ndarray
        ``θ = ωτ`` [rad], the signal's phase advance per sample (``2π / (samples per cycle)``).
    C, D : float or ndarray
        First-difference coefficients (eq i6 corrected, eq i7).
    E_vel : float or ndarray
        Peak normalised velocity error ``sqrt(C² + D²)`` (eq i8).
    phi_vel : float or ndarray
        ``atan2(C, D)`` [rad]: the quadrant-correct form of eq i9's ``tan⁻¹(C/D)`` (equal modulo π).
    F, G : float or ndarray
        Second-difference coefficients (eq i14, eq i15 corrected).
    E_acc : float or ndarray
        Peak normalised acceleration error ``sqrt(F² + G²)`` (eq i16).
    phi_acc : float or ndarray
        ``atan2(F, G)`` [rad] (eq i17).
    """

    omega_tau: object
    C: object
    D: object
    E_vel: object
    phi_vel: object
    F: object
    G: object
    E_acc: object
    phi_acc: object


def sample_rate_error(omega_tau):
    """Errors of the backward first and second differences of ``sin ωt`` sampled at ``ωτ`` (eqs i5-i17).

    Parameters
    ----------
    omega_tau : float or array_like
        ``θ = ωτ > 0`` [rad].

    Returns
    -------
    SampleRateError

    Raises
    ------
    InputError
        If any ``omega_tau`` is not finite and > 0, or above :data:`MAX_OMEGA_TAU`.

    Examples
    --------
    Ten and twenty samples per cycle (``ω = 2π``, ``τ = 0.1`` and ``0.05``):

    >>> import math
    >>> round(float(sample_rate_error(2 * math.pi * 0.1).E_vel), 3)
    0.311
    >>> round(float(sample_rate_error(2 * math.pi * 0.05).E_acc), 3)
    0.312
    """
    th = _positive_array("omega_tau", omega_tau)
    if np.any(np.asarray(th) > MAX_OMEGA_TAU):
        raise InputError("omega_tau", float(np.max(th)), f"at most {MAX_OMEGA_TAU:g} rad per sample "
                         "(beyond, θ² leaves the float range)")
    # Half-angle forms of the same expressions: 1 - cos θ = 2 sin²(θ/2) and
    # -cos 2θ + 2 cos θ - 1 = 4 sin²(θ/2) cos θ avoid the cancellation that leaves the printed forms
    # with pure rounding noise at 10⁶ samples per cycle.
    h2 = np.sin(th / 2) ** 2
    C = 1 - np.sin(th) / th
    D = -2 * h2 / th
    F = -4 * np.sin(th) * h2 / th**2
    # The trailing -1 is the exact acceleration -ω² sin ωt divided by ω² (eq i12); i15 drops it.
    G = 4 * h2 * np.cos(th) / th**2 - 1
    out = [C, D, np.hypot(C, D), np.arctan2(C, D), F, G, np.hypot(F, G), np.arctan2(F, G)]
    if np.ndim(th) == 0:
        out = [float(x) for x in out]
    return SampleRateError(th, *out)


def sample_rate_rule(tolerance=None):
    """Samples per signal cycle at which the second difference's peak error equals ``tolerance``.

    Solves ``E_acc(2π/n) = tolerance`` for ``n``. By default ``tolerance`` is the first difference's
    error at 10 samples per cycle, the usual rule for velocities; the answer, about 20, is appendix i's
    "sample 20 times the highest frequency" for accelerations.

    Parameters
    ----------
    tolerance : float, optional
        Peak normalised acceleration error, in ``(0, E_acc(2π/4)]``. Default ``E_vel(2π/10)`` (≈ 0.311).

    Returns
    -------
    float
        Ratio of sampling frequency to signal frequency.

    Raises
    ------
    InputError
        If ``tolerance`` is outside that range.

    Examples
    --------
    >>> round(sample_rate_rule(), 2)
    20.06
    >>> round(sample_rate_rule(0.05), 1)
    125.6
    """
    def e_acc(n):
        return sample_rate_error(2 * np.pi / n).E_acc

    if tolerance is None:
        tolerance = sample_rate_error(2 * np.pi / 10).E_vel
    # E_acc falls monotonically as the samples per cycle rise above about 2.55 (checked numerically up to
    # 10⁷), so [4, 10⁷] brackets a single root.
    top = e_acc(4.0)
    tol = v.positive("tolerance", tolerance)
    if tol > top:
        raise InputError("tolerance", tolerance,
                         f"a number in (0, {top:.4g}] (the error at 4 samples per cycle)")
    if tol <= e_acc(1e7):
        raise InputError("tolerance", tolerance, "an error reachable with fewer than 10⁷ samples per cycle")
    return float(brentq(lambda n: e_acc(n) - tol, 4.0, 1e7, xtol=1e-12, rtol=1e-12))


@dataclass(frozen=True, eq=False)
class SampleRateRule(Result):
    """Appendix i's rule as a result: the samples per signal cycle the second difference needs for the
    error the first difference has at ``reference_samples`` per cycle.

    Attributes
    ----------
    samples_per_cycle : float
        :func:`sample_rate_rule` (about 20).
    tolerance : float
        The peak normalised error matched (``E_vel`` at ``reference_samples``).
    reference_samples : float
        Samples per cycle of the first difference (10).

    Examples
    --------
    >>> r = SampleRateRule.compute()
    >>> round(r.samples_per_cycle, 2), r.to_dict()["reference_samples_per_cycle"]
    (20.06, 10.0)
    """

    samples_per_cycle: float
    tolerance: float
    reference_samples: float = 10.0

    @classmethod
    def compute(cls, reference_samples=10.0):
        """The rule for the first difference's error at ``reference_samples`` (> 4) per cycle."""
        n = v.positive("reference_samples", reference_samples)
        if n <= 4:
            raise InputError("reference_samples", reference_samples, "more than 4 samples per cycle")
        tol = float(sample_rate_error(2 * np.pi / n).E_vel)
        return cls(sample_rate_rule(tol), tol, n)

    @property
    def name(self):
        """``sample-rate-rule``."""
        return "sample-rate-rule"

    @property
    def status(self):
        """Always ``"ok"``."""
        return "ok"

    def to_dict(self):
        """``name``, ``status``, ``samples_per_cycle``, ``tolerance``, ``reference_samples_per_cycle``."""
        return {"name": self.name, "status": self.status, "samples_per_cycle": self.samples_per_cycle,
                "tolerance": self.tolerance, "reference_samples_per_cycle": self.reference_samples}

    def table(self):
        """One line."""
        return (f"sample-rate rule (appendix i, corrected): the second difference needs {self.samples_per_cycle:.1f}"
                f"x the signal frequency for the error of a first difference at {self.reference_samples:g}x "
                f"({self.tolerance:.4f})")

    def figures(self):
        """``{"sample-rate-error": ...}``: Fig 47 (:func:`sample_rate_plot`)."""
        return {"sample-rate-error": sample_rate_plot()}


def sample_rate_plot(omega=2 * np.pi, max_period=0.5):
    """Figure 47: peak errors and phases of both differences against the sample period.

    Parameters
    ----------
    omega : float
        Signal frequency [rad/s]; the thesis uses ``2π``.
    max_period : float
        Largest sample period τ [s] plotted.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> fig = sample_rate_plot()
    >>> len(fig.axes)
    2
    """
    from axislab.plot import figure

    w = v.positive("omega", omega)
    tmax = v.positive("max_period", max_period)
    tau = np.linspace(tmax / 500, tmax, 500)
    r = sample_rate_error(w * tau)
    fig = figure(7.0, 6.0)
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    ax1.plot(tau, r.E_vel, label="first difference $E^0_{vel}$")
    ax1.plot(tau, r.E_acc, label="second difference $E^0_{acc}$")
    t10, t20 = 2 * np.pi / w / 10, 2 * np.pi / w / 20
    e10 = sample_rate_error(w * t10).E_vel
    ax1.axhline(e10, color="0.6", lw=0.8, ls=":")
    for t in (t10, t20):
        ax1.axvline(t, color="0.6", lw=0.8, ls=":")
    ax1.set_ylabel("peak normalised error")
    ax1.set_title(f"Pasch Fig 47: backward differences, ω = {w:.4g} rad/s (i6, i15 corrected)", fontsize=10)
    ax1.legend()
    ax2.plot(tau, np.degrees(r.phi_vel), label=r"$\phi_{vel}$")
    ax2.plot(tau, np.degrees(r.phi_acc), label=r"$\phi_{acc}$")
    ax2.set_xlabel("sample period τ [s]")
    ax2.set_ylabel("phase [deg]")
    ax2.legend()
    return fig


def difference_coefficients(Kv, Ka, period):
    """Coefficients of ``X_n, X_{n-1}, X_{n-2}`` realising ``1 + Kv s + Ka s²`` by backward differences.

    Substituting ``s = (z - 1)/(τ z) = (1 - z⁻¹)/τ`` (eq ii2 with its sign corrected) into eq ii1 gives
    eq ii3: ``[(τ² + Kv τ + Ka) X_n - (Kv τ + 2 Ka) X_{n-1} + Ka X_{n-2}] / τ²``.

    Parameters
    ----------
    Kv : float
        Velocity feedback gain [s].
    Ka : float
        Acceleration feedback gain [s²].
    period : float
        Sample period τ > 0 [s].

    Returns
    -------
    tuple of float
        ``((τ² + Kv τ + Ka)/τ², -(Kv τ + 2 Ka)/τ², Ka/τ²)``.

    Raises
    ------
    InputError
        If a gain is not finite or ``period`` is not > 0.

    Examples
    --------
    >>> difference_coefficients(0.0, 1.0, 0.5)
    (5.0, -8.0, 4.0)
    """
    Kv, Ka = v.finite("Kv", Kv), v.finite("Ka", Ka)
    T = v.positive("period", period)
    return ((T * T + Kv * T + Ka) / T**2, -(Kv * T + 2 * Ka) / T**2, Ka / T**2)


@dataclass(frozen=True)
class StateFeedbackGains:
    """Gains placing eq 48's poles at ``s³ + Aω s² + Bω² s + ω³`` (eqs 50-52, corrected eq 50).

    Attributes
    ----------
    K, Kc, Ke : float
        Loop gain and the two plant constants of eq 48.
    natural_frequency, damping_ratio : float
        The plant's ``ωn`` [rad/s] and ``ζ``.
    A, B : float
        The chosen eq-28 coefficients.
    omega : float
        ``ω = (K Kc Ke ωn²)^{1/3}`` [rad/s] (eq 50 with the ``ωn²`` of eq 48's constant term).
    Kv : float
        Velocity feedback [s]: ``(Bω² - ωn²)/(K Kc Ke ωn²)`` (eq 51).
    Ka : float
        Acceleration feedback [s²]: ``(Aω - 2ζωn)/(K Kc Ke ωn²)`` (eq 52).
    """

    K: float
    Kc: float
    Ke: float
    natural_frequency: float
    damping_ratio: float
    A: float
    B: float
    omega: float
    Kv: float
    Ka: float

    def forward_gain(self):
        """``K Kc Ke ωn²``, the numerator of eq 48 (equal to ``ω³``)."""
        return self.K * self.Kc * self.Ke * self.natural_frequency**2


def state_feedback_gains(K, Kc, Ke, natural_frequency, damping_ratio, A=3.0, B=3.0):
    """Feedback gains ``Kv, Ka`` of ``H = 1 + Kv s + Ka s²`` for the chosen A, B (eqs 48-52).

    The forward path is ``K Kc Ke ωn² / (s (s² + 2ζωn s + ωn²))``; closing it through ``H`` (eq ii1)
    gives eq 48, whose coefficients are matched to eq 28. Pasch chooses ``A = B = 3`` (three equal roots).
    ``Kv`` or ``Ka`` come out negative when the plant alone is faster or better damped than asked for.

    Parameters
    ----------
    K : float
        Loop gain (:func:`loop_gain_for_bandwidth`).
    Kc, Ke : float
        Plant constants of eq 48 (Pasch: 636 counts/rad and 1.56 rad/s per count).
    natural_frequency : float
        Plant ``ωn`` [rad/s].
    damping_ratio : float
        Plant ``ζ >= 0``.
    A, B : float
        Eq 28 coefficients to place.

    Returns
    -------
    StateFeedbackGains

    Raises
    ------
    InputError
        If a gain, ``natural_frequency``, ``A`` or ``B`` is not > 0, or ``damping_ratio`` < 0.

    Examples
    --------
    >>> g = state_feedback_gains(loop_gain_for_bandwidth(64, 636, 1.56, 19), 636, 1.56, 19, 0.2)
    >>> round(g.omega, 9), round(g.Kv, 5), round(g.Ka * 1e4, 4)
    (64.0, 0.04550, 7.0343)
    """
    K, Kc, Ke = v.positive("K", K), v.positive("Kc", Kc), v.positive("Ke", Ke)
    wn, z = v.positive("natural_frequency", natural_frequency), v.non_negative("damping_ratio", damping_ratio)
    A, B = v.positive("A", A), v.positive("B", B)
    w3 = K * Kc * Ke * wn**2
    w = w3 ** (1 / 3)
    kv = (B * w * w - wn * wn) / w3                            # eq 51
    ka = (A * w - 2 * z * wn) / w3                             # eq 52
    return StateFeedbackGains(K, Kc, Ke, wn, z, A, B, w, kv, ka)


def loop_gain_for_bandwidth(omega, Kc, Ke, natural_frequency):
    """Loop gain ``K = ω³/(Kc Ke ωn²)`` for a chosen ``ω`` (eq 50 solved for K, with eq 48's ``ωn²``).

    Pasch's constants (Kc = 636 counts/rad, Ke = 1.56 rad/s/count, ωn = 19 rad/s) and ω = 64 rad/s give
    K = 0.732; the thesis prints 0.75 (which is ω = 64.5 rad/s).

    Parameters
    ----------
    omega : float
        Eq 28's ``ω`` [rad/s].
    Kc, Ke : float
        Plant constants of eq 48.
    natural_frequency : float
        Plant ``ωn`` [rad/s]; eq 50 as printed leaves it out.

    Returns
    -------
    float

    Raises
    ------
    InputError
        If an argument is not finite and > 0.

    Examples
    --------
    >>> round(loop_gain_for_bandwidth(64, 636, 1.56, 19), 4)
    0.7319
    """
    w = v.positive("omega", omega)
    Kc, Ke = v.positive("Kc", Kc), v.positive("Ke", Ke)
    wn = v.positive("natural_frequency", natural_frequency)
    return w**3 / (Kc * Ke * wn**2)
