"""Plant identification: a factored transfer function fitted to a measured frequency response, and the last
real pole from a step's steady-state error.

Source: Oei (1996), ``Oei (1996)``, section 2.5. The bender's tach response ``P''(s)`` (eq 2.17)
was measured from 4.5 to 2586 rad/s (section 2.5.1, Fig 2.6) and fitted in Matlab to eq 2.18,
``7 (s + 30 ± 100j) / ((s + 3)(s + 55 ± 260j))`` (Fig 2.7). The real pole below the band then follows from
the step error of the position loop under a proportional gain with unity feedback (section 2.5.2,
eqs 2.19-2.24): ``K = 4``, ``ε = 0.1453`` give ``α = 0.245`` rad/s. :func:`fit_frequency_response` does the
first step, :func:`pole_from_steady_state_error` the second, :func:`read_frequency_response_csv` reads data,
and :func:`identify_report` is ``axislab design identify``: a CSV file (or arrays) in, a report of the fit out.
"""

import csv
import math
import os
from collections.abc import Mapping
import dataclasses
from dataclasses import dataclass

import control
import numpy as np
from scipy import optimize, signal

from axislab import _validate as v
from axislab.exceptions import InputError
from axislab.results import Report, Result

__all__ = ["FrequencyResponseFit", "fit_frequency_response", "fit_figure", "identify_report",
           "pole_from_steady_state_error", "read_frequency_response_csv", "MAX_ORDER", "MAX_POINTS"]

_DB_PER_NEPER = 20 / math.log(10)
_ZETA_MIN = 1e-6    # a damping ratio > 0 keeps every complex root strictly in the left half plane
_OUTSIDE = 3        # decades a root may leave the measured band: further out it is unidentifiable
#: Most poles, and most zeros, a fit may have (a pair counts two, integrators count): the rational start
#: is a least-squares problem in monomials up to this power, beyond which it is meaningless in double
#: precision, and every start costs a Jacobian of points × parameters.
MAX_ORDER = 20
#: Most points a fit takes: its Jacobian is 2 × points × parameters doubles (up to 70 MB at the limits).
MAX_POINTS = 100_000


@dataclass(frozen=True)
class _Layout:
    """Parameter vector: ln|K|; ln a per real pole, then per real zero; (ln ωn, ζ) per complex pole pair,
    then per zero pair; the delay as the phase it adds at the top frequency (radians: scaled like the rest)."""

    rp: int
    cp: int
    rz: int
    cz: int
    integrators: int
    delay: bool

    @property
    def size(self):
        return 1 + self.rp + self.rz + 2 * (self.cp + self.cz) + int(self.delay)

    def pack(self, real_poles, real_zeros, pairs):
        x, nr = np.zeros(self.size), self.rp + self.rz
        x[1:1 + nr] = list(real_poles) + list(real_zeros)
        x[1 + nr:1 + nr + 2 * len(pairs)] = np.ravel(pairs) if len(pairs) else []
        return x

    def unpack(self, x):
        nr = self.rp + self.rz
        pairs = x[1 + nr:1 + nr + 2 * (self.cp + self.cz)].reshape(-1, 2)
        return x[1:1 + self.rp], x[1 + self.rp:1 + nr], pairs[:self.cp], pairs[self.cp:]


def _model(x, w, lay, negative, w_top):
    """ln H(jω) and d ln H/dx. The phase (imaginary part) is continuous in ω: with every root in the left
    half plane each factor's angle stays on the principal branch."""
    s = 1j * w
    L = np.full(w.shape, x[0] + (1j * np.pi if negative else 0.0), dtype=complex)
    L -= lay.integrators * (np.log(w) + 0.5j * np.pi)
    J = np.zeros((w.size, lay.size), dtype=complex)
    J[:, 0] = 1.0
    i = 1
    for count, sign in ((lay.rp, -1), (lay.rz, 1)):
        for _ in range(count):
            a = math.exp(x[i])
            L += sign * np.log(s + a)
            J[:, i] = sign * a / (s + a)
            i += 1
    for count, sign in ((lay.cp, -1), (lay.cz, 1)):
        for _ in range(count):
            wn, z = math.exp(x[i]), x[i + 1]
            q = wn * wn - w * w + 2j * z * wn * w
            L += sign * np.log(q)
            J[:, i] = sign * (2 * wn * wn + 2j * z * wn * w) / q
            J[:, i + 1] = sign * 2j * wn * w / q
            i += 2
    if lay.delay:
        L -= 1j * (w / w_top) * x[i]
        J[:, i] = -1j * w / w_top
    return L, J


def _wrap(angle):
    """Angle differences into [-π, π): the measured phase may be off by any multiple of 360°."""
    return (angle + np.pi) % (2 * np.pi) - np.pi


def _count(key, value, signed=False):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or (value < 0 and not signed):
        raise InputError(key, value, "an integer" if signed else "an integer >= 0")
    return int(value)


def _array(key, value, n=None, positive=False):
    try:
        a = np.array(value, dtype=float)    # a copy: the fit's arrays are made read-only
    except (TypeError, ValueError):
        raise InputError(key, value, "an array of numbers") from None
    if a.ndim != 1 or a.size == 0:
        raise InputError(f"{key}.shape", a.shape, "a non-empty 1-D array")
    if n is not None and a.size != n:
        raise InputError(f"len({key})", a.size, f"{n} (= len(frequency))")
    for bad, expected in ((~np.isfinite(a), "a finite number"), (positive & (a <= 0), "a number > 0")):
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise InputError(f"{key}[{i}]", float(a[i]), expected)
    return a


def _weights(weights, n):
    if weights is None:
        return np.ones(n), np.ones(n)
    two = np.ndim(weights) == 2
    rows = [_array(f"weights[{r}]", weights[r], n) for r in (0, 1)] if two else [_array("weights", weights, n)] * 2
    for r, a in enumerate(rows):
        if (a < 0).any():
            i = int(np.flatnonzero(a < 0)[0])
            raise InputError(f"weights[{r}][{i}]" if two else f"weights[{i}]", float(a[i]), "a weight >= 0")
    if not (rows[0].any() or rows[1].any()):
        raise InputError("weights", "all zero", "at least one weight > 0")
    return rows


def _peaks(u, y, count):
    """(ln ω, ζ) of the ``count`` most prominent maxima of ``y``, topped up log-uniformly over the band."""
    idx, props = signal.find_peaks(y, prominence=0)
    best = np.argsort(props["prominences"])[::-1][:count]
    # a lone pair rises 1/(2ζ) above its asymptotes; the detrended curve is a rough stand-in for them
    out = [(u[idx[k]], float(np.clip(0.5 * np.exp(-props["prominences"][k]), 0.05, 0.7))) for k in best]
    missing = count - len(out)
    return out + [(u[0] + (u[-1] - u[0]) * (k + 0.5) / missing, 0.3) for k in range(missing)]


def _starts(w, logH, lay):
    """Root parameters of the starting guesses; gain and delay are completed per start from the data."""
    u = np.log(w)
    # complex pairs: peaks (poles) and notches (zeros) of the magnitude with its general slope removed
    dev = logH.real - np.polyval(np.polyfit(u, logH.real, 1), u)
    pairs = _peaks(u, dev, lay.cp) + _peaks(u, -dev, lay.cz)
    # real roots: log-uniform over the band widened by a decade each side (eq 2.18's pole at 3 rad/s is below
    # Oei's band), at three offsets, poles and zeros alternating so that none starts on another and cancels
    nr = lay.rp + lay.rz
    lo, hi = u[0] - math.log(10), u[-1] + math.log(10)
    for f in (0.5, 0.15, 0.85) if nr else (0.5,):
        spots = lo + (hi - lo) * (np.arange(nr) + f) / max(nr, 1)
        for first in ("pz", "zp") if lay.rp and lay.rz else ("pz",):
            left, kinds, turn = {"p": lay.rp, "z": lay.rz}, [], 0
            for _ in range(nr):
                kind = first[turn] if left[first[turn]] else first[1 - turn]
                kinds.append(kind)
                left[kind] -= 1
                turn = 1 - turn
            rp = [x for x, k in zip(spots, kinds) if k == "p"]
            rz = [x for x, k in zip(spots, kinds) if k == "z"]
            for zeta in (None, 0.3) if pairs else (None,):
                yield lay.pack(rp, rz, [(lw, zeta or z) for lw, z in pairs])


def _rational_start(w, logH, lay):
    """Root parameters from a linear rational fit (Sanathanan-Koerner iterations with relative weights, s
    scaled by the band's centre), its roots forced into the structure asked for: a start that needs no
    visible peak. None if the fit degenerates."""
    w0 = math.sqrt(w[0] * w[-1])
    s, H = 1j * w / w0, np.exp(logH) * (1j * w / w0) ** lay.integrators
    nz, npl = lay.rz + 2 * lay.cz, lay.rp + 2 * lay.cp
    V, D = s[:, None] ** np.arange(max(nz + 1, npl)), np.ones_like(s)
    try:
        with np.errstate(all="ignore"):
            for _ in range(8):
                wt = 1 / np.abs(H * D)
                A = np.hstack([V[:, :nz + 1], -H[:, None] * V[:, :npl]]) * wt[:, None]
                b = H * s ** npl * wt
                A, b = np.vstack([A.real, A.imag]), np.concatenate([b.real, b.imag])
                scale = np.linalg.norm(A, axis=0) + 1e-300      # monomials span decades: scale the columns
                c = np.linalg.lstsq(A / scale, b, rcond=None)[0] / scale
                den = np.concatenate([[1.0], c[nz + 1:][::-1]])
                D = np.polyval(den, s)
            found = (np.roots(den), np.roots(c[:nz + 1][::-1]))
    except (ValueError, np.linalg.LinAlgError):
        return None
    parts = []
    for roots, nreal, npair in ((found[0], lay.rp, lay.cp), (found[1], lay.rz, lay.cz)):
        if roots.size != nreal + 2 * npair or not np.all(np.isfinite(roots) & (roots != 0)):
            return None
        # mirrored into the left half plane; pairs by damping; the most damped pairs become two reals, the
        # two closest reals a pair, until the counts are those asked for
        pairs = sorted(((abs(r), abs(r.real) / abs(r)) for r in roots if r.imag > 1e-6 * abs(r)), key=lambda p: p[1])
        real = [abs(r.real) for r in roots if abs(r.imag) <= 1e-6 * abs(r)]
        while len(pairs) > npair:
            real += [pairs.pop()[0]] * 2
        real.sort()
        while len(pairs) < npair:
            k = int(np.argmin(np.diff(np.log(real))))
            a, b = real.pop(k), real.pop(k)
            pairs.append((math.sqrt(a * b), 1.0))
        parts += [np.log(np.array(real) * w0), [(math.log(wn * w0), z) for wn, z in pairs]]
    return lay.pack(parts[0], parts[2], parts[1] + parts[3])


def _from_initial(initial, lay):
    """Root parameters, gain and delay of the caller's starting guess."""
    if isinstance(initial, control.TransferFunction):
        num, den = np.ravel(initial.num[0][0]), np.ravel(initial.den[0][0])
        guess = {"poles": np.roots(den), "zeros": np.roots(num), "gain": num[0] / den[0]}
    elif isinstance(initial, Mapping):
        guess = dict(initial)
    elif hasattr(initial, "poles") and hasattr(initial, "zeros"):
        guess = {k: getattr(initial, k, None) for k in ("poles", "zeros", "gain", "delay")}
    else:
        raise InputError("initial", initial, "a mapping with poles and zeros, a TransferFunction or a fit")
    parts = []
    for name, nreal, npair in (("poles", lay.rp, lay.cp), ("zeros", lay.rz, lay.cz)):
        r = np.atleast_1d(np.asarray(guess.get(name, []), dtype=complex))
        r = r[np.abs(r) > 0]    # integrators and differentiators are asked for apart
        real, upper = r[np.abs(r.imag) <= 1e-9 * np.abs(r)], r[r.imag > 1e-9 * np.abs(r)]
        if np.any(r.real >= 0) or real.size != nreal or upper.size != npair:
            raise InputError(f"initial.{name}", r, f"{nreal} real roots and {npair} complex pairs besides any "
                             "at s = 0, all in the open left half plane")
        parts += [np.log(-real.real), [(math.log(abs(p)), -p.real / abs(p)) for p in upper]]
    gain, delay = guess.get("gain"), guess.get("delay")
    if gain is not None and v.finite("initial.gain", np.real(gain)) == 0:
        raise InputError("initial.gain", gain, "a nonzero gain")
    return (lay.pack(parts[0], parts[2], parts[1] + parts[3]), None if gain is None else float(np.real(gain)),
            None if delay is None else v.non_negative("initial.delay", delay))


def _roots(real, pairs, origin):
    """s-plane roots: ``origin`` at 0, then ``-a`` per real root, then each pair (upper root first)."""
    out = [np.zeros(origin), -np.exp(real)]
    for lw, z in pairs:
        wn, z = math.exp(lw), min(z, 1.0)
        p = complex(-z * wn, wn * math.sqrt(1 - z * z))
        out.append(np.array([p, p.conjugate()]))
    return np.concatenate(out).astype(complex)


def _log_factored(w, gain, poles, zeros, delay):
    """ln H(jω) of a factored form, its phase continuous like :func:`_model`'s."""
    s = 1j * np.asarray(w, dtype=float)
    L = np.full(s.shape, math.log(abs(gain)) + (1j * np.pi if gain < 0 else 0), dtype=complex) - s * delay
    for z in zeros:
        L += np.log(s - z)
    for p in poles:
        L -= np.log(s - p)
    return L


@dataclass(frozen=True, eq=False)
class FrequencyResponseFit(Result):
    """A transfer function ``gain · Π(s - zeros) / Π(s - poles) · exp(-s·delay)`` fitted to a frequency
    response by :func:`fit_frequency_response`.

    Attributes
    ----------
    tf : control.TransferFunction
        The rational part, without the delay.
    gain : float
        The factor in front of the factored form (eq 2.18's 7), not the DC gain.
    poles, zeros : numpy.ndarray
        s-plane roots [rad/s]: those at 0 (integrators, differentiators) first, then real, then pairs.
    delay : float
        Dead time [s]; 0.0 if none was fitted.
    integrators : int
        As asked for.
    residuals : dict
        Per point, model minus data: ``"log_magnitude"`` [Np] and ``"phase_deg"`` wrapped to [-180, 180).
    rms_magnitude_db, rms_phase_deg : float
        Unweighted root mean square of the residuals [dB], [deg].
    success, message, cost
        The optimiser's verdict, its message and half the weighted sum of squared residuals.
    frequency, magnitude, phase : numpy.ndarray
        The data fitted [rad/s], [ratio], [deg].
    orders : dict
        The structure asked for: ``real_poles``, ``complex_poles``, ``real_zeros``, ``complex_zeros``,
        ``integrators``, ``delay``.
    warnings : tuple of str
        A root or the delay that ended at a bound of its parameter (a damping ratio of 1 or 1e-6, a real
        root three decades outside the band, a delay of 0): the data does not place it, and a simpler or
        different structure fits as well.
    name : str
        ``fit``.

    Examples
    --------
    >>> import numpy as np
    >>> w = np.geomspace(1, 1000, 40)
    >>> h = 50 / (1j * w + 10)
    >>> fit = fit_frequency_response(w, abs(h), np.angle(h, deg=True), real_poles=1, complex_poles=0,
    ...                              real_zeros=0, complex_zeros=0)
    >>> round(fit.gain, 6), np.round(fit.poles, 6).tolist(), fit.delay
    (50.0, [(-10+0j)], 0.0)
    """

    tf: control.TransferFunction
    gain: float
    poles: np.ndarray
    zeros: np.ndarray
    delay: float
    integrators: int
    residuals: dict
    rms_magnitude_db: float
    rms_phase_deg: float
    success: bool
    message: str
    cost: float
    frequency: np.ndarray
    magnitude: np.ndarray
    phase: np.ndarray
    orders: dict = dataclasses.field(default_factory=dict)
    warnings: tuple = ()
    name: str = "fit"

    @property
    def status(self):
        """``"ok"``, or ``"not_converged"`` when the least squares stopped before meeting its tolerances
        (``message`` says why)."""
        return "ok" if self.success else "not_converged"

    def to_dict(self):
        """``name``, ``status``, ``gain``, ``poles_rad_s``, ``zeros_rad_s`` (complex as ``[re, im]``; those at
        s = 0 first), ``integrators``, ``delay_s`` (null when no delay was fitted), ``orders`` (the counts
        asked for), ``numerator``, ``denominator`` (of ``tf``,
        highest power of s first), ``points``, ``frequency_min_rad_s``, ``frequency_max_rad_s``,
        ``rms_magnitude_db``, ``rms_phase_deg``, ``cost``, ``success``, ``message``, ``warnings``.

        Examples
        --------
        >>> fit = fit_frequency_response([1, 10], [2, 0.2], [-90, -90], real_poles=0, complex_poles=0,
        ...                              real_zeros=0, complex_zeros=0, integrators=1)
        >>> d = fit.to_dict()
        >>> d["poles_rad_s"], d["gain"], d["status"]
        ([0.0], 2.0, 'ok')
        """
        from axislab.results import jsonable

        def roots(r):
            r = np.asarray(r, complex)
            return r.real.tolist() if np.all(r.imag == 0) else r.tolist()

        return jsonable({
            "name": self.name, "status": self.status, "gain": self.gain, "poles_rad_s": roots(self.poles),
            "zeros_rad_s": roots(self.zeros), "integrators": self.integrators,
            "delay_s": self.delay if self.orders.get("delay", True) else None,
            "orders": {k: x for k, x in self.orders.items() if k != "delay"},
            "numerator": np.atleast_1d(np.asarray(self.tf.num[0][0], float)).tolist(),
            "denominator": np.atleast_1d(np.asarray(self.tf.den[0][0], float)).tolist(),
            "points": int(self.frequency.size), "frequency_min_rad_s": float(self.frequency[0]),
            "frequency_max_rad_s": float(self.frequency[-1]), "rms_magnitude_db": self.rms_magnitude_db,
            "rms_phase_deg": self.rms_phase_deg, "cost": self.cost, "success": self.success,
            "message": self.message, "warnings": list(self.warnings),
        })

    def table(self):
        """The fitted quantities, one per line, and the warnings."""
        from axislab.tables import general, roots, text_table

        num = general(4)
        rows = [("gain", num(self.gain)), ("poles [rad/s]", roots(self.poles)), ("zeros [rad/s]", roots(self.zeros)),
                ("integrators", str(self.integrators)), ("delay [s]", num(self.delay)),
                ("rms error [dB]", general(3)(self.rms_magnitude_db)),
                ("rms error [deg]", general(3)(self.rms_phase_deg)), ("status", self.status)]
        text = text_table([{"what": a, "value": b} for a, b in rows], [("quantity", "what", str),
                                                                       ("value", "value", str)])
        return "\n".join([text, *(f"  warning: {w}" for w in self.warnings)])

    def figures(self):
        """``{"fit": ...}``: data against fit (:func:`fit_figure`, Oei's Fig 2.7)."""
        return {self.name: fit_figure(self)}

    def plot(self):
        """The figures of :meth:`figures` as a list."""
        return list(self.figures().values())

    def response(self, frequency):
        """The model's complex response ``H(jω)`` at ``frequency`` [rad/s], delay included.

        Examples
        --------
        >>> fit = fit_frequency_response([1, 10], [2, 0.2], [-90, -90], real_poles=0, complex_poles=0,
        ...                              real_zeros=0, complex_zeros=0, integrators=1)    # 2/s
        >>> h = fit.response(4.0)
        >>> round(float(abs(h)), 9), round(float(np.angle(h, deg=True)), 9)
        (0.5, -90.0)
        """
        w = np.asarray(frequency, dtype=float)
        if not np.all(np.isfinite(w) & (w > 0)):
            raise InputError("frequency", frequency, "finite frequencies > 0 [rad/s]")
        return np.exp(_log_factored(w, self.gain, self.poles, self.zeros, self.delay))


def fit_figure(fit, points=400):
    """A Figure of the data (dots) against the fit (line), magnitude [dB] and phase [deg] against
    frequency on a log axis, like Oei's Fig 2.7.

    Parameters
    ----------
    fit : FrequencyResponseFit
    points : int, optional
        Points of the fitted curve, 2..100000.

    Examples
    --------
    >>> fit = fit_frequency_response([1, 10], [2, 0.2], [-90, -90], real_poles=0, complex_poles=0,
    ...                              real_zeros=0, complex_zeros=0, integrators=1)
    >>> [ax.get_ylabel() for ax in fit_figure(fit).axes]
    ['Magnitude [dB]', 'Phase [deg]']
    """
    from axislab.plot import figure

    if not isinstance(fit, FrequencyResponseFit):
        raise TypeError(f"fit: expected a FrequencyResponseFit, not {type(fit).__name__}")
    if isinstance(points, bool) or not isinstance(points, (int, np.integer)) or not 2 <= points <= MAX_POINTS:
        raise InputError("points", points, f"an integer in 2..{MAX_POINTS}")
    w = np.geomspace(fit.frequency[0], fit.frequency[-1], points)
    L = _log_factored(w, fit.gain, fit.poles, fit.zeros, fit.delay)
    at_data = np.degrees(_log_factored(fit.frequency, fit.gain, fit.poles, fit.zeros, fit.delay).imag)
    # the data drawn on the model's 360° branch, as the fit compared them
    phase = fit.phase + 360 * np.round((at_data - fit.phase) / 360)
    fig = figure(height=5.5)
    mag, ph = fig.subplots(2, 1, sharex=True)
    mag.semilogx(fit.frequency, 20 * np.log10(fit.magnitude), ".", label="measured")
    mag.semilogx(w, L.real * _DB_PER_NEPER, "-", label="fit")
    ph.semilogx(fit.frequency, phase, ".")
    ph.semilogx(w, np.degrees(L.imag), "-")
    mag.set(ylabel="Magnitude [dB]", title=f"rms error {fit.rms_magnitude_db:.2g} dB, "
            f"{fit.rms_phase_deg:.2g}°")
    ph.set(ylabel="Phase [deg]", xlabel="Frequency [rad/s]")
    mag.legend()
    for ax in (mag, ph):
        ax.grid(True, which="both", alpha=0.3)
    return fig


def fit_frequency_response(frequency, magnitude, phase, *, real_poles, complex_poles, real_zeros,
                           complex_zeros, integrators=0, delay=False, weights=None, initial=None):
    """Fit ``K Π(s - z_i) / (s^integrators Π(s - p_i)) · exp(-sT)`` to a measured frequency response.

    Weighted least squares (``scipy.optimize.least_squares``, analytic Jacobian) on ``ln|H_fit/H_data|``
    [Np] and on the phase error [rad], wrapped so that the data may be off by any multiple of 360°. A real
    root ``-a`` is fitted as ``ln a``, a complex pair ``s² + 2ζωn s + ωn²`` as ``ln ωn`` and ``ζ`` in
    [1e-6, 1]: the fit is stable and minimum phase, with roots within three decades of the band. Starts, all
    from the data: a linear rational fit (Sanathanan-Koerner), also with the delay that the phase slope
    suggests taken out; complex pairs at the peaks (poles) and notches (zeros) of the magnitude less its
    general slope with real roots log-uniform over the band at a few offsets. Each start gets a short run,
    the best two run to convergence, the best fit is kept.

    Parameters
    ----------
    frequency : array_like
        Strictly increasing frequencies > 0 [rad/s].
    magnitude : array_like
        Output/input amplitude ratios > 0 (not dB).
    phase : array_like
        Phase of the output against the input [deg].
    real_poles, complex_poles, real_zeros, complex_zeros : int
        Numbers of real roots and of complex-conjugate pairs, not counting roots at s = 0.
    integrators : int, optional
        Poles at s = 0; negative for differentiators (zeros at s = 0, like the ``s`` of eq 2.17).
    delay : bool, optional
        Also fit a dead time ``T >= 0``.
    weights : array_like, optional
        Weights >= 0 on each point's squared residuals: shape ``(n,)``, or ``(2, n)`` for magnitude, phase.
    initial : mapping, TransferFunction or FrequencyResponseFit, optional
        The only start: ``{"poles": ..., "zeros": ..., "gain": ..., "delay": ...}`` (gain, delay optional);
        roots at s = 0 are ignored, the others must match the counts.

    Returns
    -------
    FrequencyResponseFit
        :class:`~axislab.InputError` on NaN/inf, non-positive or unsorted frequencies, non-positive
        magnitudes, arrays of different lengths, negative counts, or fewer equations (2 a point) than unknowns.

    Examples
    --------
    Eq 2.18 of Oei (1996), noise-free, recovered from 30 points over the measured band:

    >>> import numpy as np
    >>> w = np.geomspace(4.5, 2586, 30)
    >>> s = 1j * w
    >>> h = 7 * ((s + 30)**2 + 100**2) / ((s + 3) * ((s + 55)**2 + 260**2))
    >>> fit = fit_frequency_response(w, abs(h), np.angle(h, deg=True), real_poles=1, complex_poles=1,
    ...                              real_zeros=0, complex_zeros=1)
    >>> round(fit.gain, 4), np.round(fit.poles, 3).tolist(), np.round(fit.zeros, 3).tolist()
    (7.0, [(-3+0j), (-55+260j), (-55-260j)], [(-30+100j), (-30-100j)])
    """
    problem = _problem(frequency, magnitude, phase, real_poles, complex_poles, real_zeros, complex_zeros,
                       integrators, delay, weights)
    starts = _start_values(problem, initial)
    res, negative = _weighted_least_squares(problem, starts)
    return _assemble(problem, res, negative)


@dataclass(frozen=True, eq=False)
class _Problem:
    """A fit's data, weights, parameter layout and bounds, checked (step 1 of :func:`fit_frequency_response`)."""

    w: np.ndarray
    mag: np.ndarray
    ph: np.ndarray
    logH: np.ndarray
    wm: np.ndarray
    wp: np.ndarray
    lay: _Layout
    lb: np.ndarray
    ub: np.ndarray

    @property
    def n(self):
        return self.w.size

    @property
    def w_top(self):
        return self.w[-1]

    @property
    def sm(self):
        return np.sqrt(self.wm)

    @property
    def sp(self):
        return np.sqrt(self.wp)


def _problem(frequency, magnitude, phase, real_poles, complex_poles, real_zeros, complex_zeros, integrators,
             delay, weights):
    """Check the data and the structure asked for, and set the parameters' bounds: every root within
    ``_OUTSIDE`` decades of the band, damping ratios in [1e-6, 1], the delay >= 0."""
    w = _array("frequency", frequency, positive=True)
    if (np.diff(w) <= 0).any():
        k = int(np.flatnonzero(np.diff(w) <= 0)[0]) + 1
        raise InputError(f"frequency[{k}]", float(w[k]), f"> frequency[{k - 1}] = {w[k - 1]!r} (increasing)")
    n = w.size
    if n > MAX_POINTS:
        raise InputError("len(frequency)", n, f"at most {MAX_POINTS} points")
    mag, ph = _array("magnitude", magnitude, n, positive=True), _array("phase", phase, n)
    lay = _Layout(_count("real_poles", real_poles), _count("complex_poles", complex_poles),
                  _count("real_zeros", real_zeros), _count("complex_zeros", complex_zeros),
                  _count("integrators", integrators, signed=True), bool(delay))
    for key, noun, count in (("real_poles + 2 complex_poles + integrators", "poles",
                               lay.rp + 2 * lay.cp + max(lay.integrators, 0)),
                              ("real_zeros + 2 complex_zeros - integrators", "zeros",
                               lay.rz + 2 * lay.cz + max(-lay.integrators, 0))):
        if count > MAX_ORDER:
            raise InputError(key, count, f"at most {MAX_ORDER} {noun} (a complex pair counts two, an integrator "
                             "or differentiator one)")
    if 2 * n < lay.size:
        raise InputError("len(frequency)", n, f">= {math.ceil(lay.size / 2)} points for {lay.size} parameters "
                         "(2 equations per point: magnitude and phase)")
    wm, wp = _weights(weights, n)
    logH = np.log(mag) + 1j * np.radians(ph)
    lb, ub = np.full(lay.size, -np.inf), np.full(lay.size, np.inf)
    band = (math.log(w[0]) - _OUTSIDE * math.log(10), math.log(w[-1]) + _OUTSIDE * math.log(10))
    nr, npairs = lay.rp + lay.rz, lay.cp + lay.cz
    lb[1:1 + nr], ub[1:1 + nr] = band
    lb[1 + nr:1 + nr + 2 * npairs] = np.tile([band[0], _ZETA_MIN], npairs)
    ub[1 + nr:1 + nr + 2 * npairs] = np.tile([band[1], 1.0], npairs)
    if lay.delay:
        lb[-1] = 0.0
    return _Problem(w, mag, ph, logH, wm, wp, lay, lb, ub)


def _complete(pb, x, gain=None, delay_s=None):
    """Delay, sign and gain of a start, from the data given its roots."""
    lay, w, w_top, logH = pb.lay, pb.w, pb.w_top, pb.logH
    x = np.clip(x, pb.lb, pb.ub)
    x[0] = 0.0
    if lay.delay:
        x[-1] = 0.0 if delay_s is None else delay_s * w_top
    L = _model(x, w, lay, False, w_top)[0]
    r = logH.imag - L.imag
    if lay.delay and delay_s is None:
        # the phase left over falls by ωT: fit its unwrapped slope
        A = np.column_stack([np.ones(pb.n), -w / w_top]) * pb.sp[:, None]
        x[-1] = max(np.linalg.lstsq(A, np.unwrap(r) * pb.sp, rcond=None)[0][1], 0.0)
        r = r + w / w_top * x[-1]
    if gain is not None:
        x[0] = math.log(abs(gain))
        return x, gain < 0
    x[0] = np.average(logH.real - L.real, weights=pb.wm if pb.wm.any() else None)
    return x, bool(np.sum(pb.wp * np.cos(r - np.pi)) > np.sum(pb.wp * np.cos(r)))    # the sign closer in phase


def _start_values(pb, initial):
    """Step 2: the starting points ``(x0, negative)``: the caller's ``initial`` alone, or the rational fits
    and the peak-and-spread starts of :func:`_starts`, each completed with its gain, sign and delay."""
    if initial is not None:
        return [_complete(pb, *_from_initial(initial, pb.lay))]
    w, logH, lay, n = pb.w, pb.logH, pb.lay, pb.n
    guesses = [(_rational_start(w, logH, lay), None)]
    if lay.delay:
        # a rational fit bends its roots to mimic a delay: also fit the data with the delay that the
        # slope of the phase over the top quarter of the band suggests taken out
        top = slice(3 * n // 4, n)
        T0 = max(-np.polyfit(w[top], np.unwrap(np.radians(pb.ph))[top], 1)[0], 0.0) if n >= 8 else 0.0
        guesses.append((_rational_start(w, logH + 1j * w * T0, lay), T0))
    guesses += [(x, None) for x in _starts(w, logH, lay)]
    return [_complete(pb, x, None, T) for x, T in guesses if x is not None]


def _solve(pb, x0, negative, budget=None):
    """One bounded least-squares run from ``x0``; ``(cost, result, negative)``."""
    lay, w, w_top, logH, sm, sp = pb.lay, pb.w, pb.w_top, pb.logH, pb.sm, pb.sp

    def fun(x):
        d = _model(x, w, lay, negative, w_top)[0] - logH
        return np.concatenate([sm * d.real, sp * _wrap(d.imag)])

    def jac(x):
        J = _model(x, w, lay, negative, w_top)[1]
        return np.vstack([sm[:, None] * J.real, sp[:, None] * J.imag])

    res = optimize.least_squares(fun, x0, jac=jac, bounds=(pb.lb, pb.ub), method="trf", max_nfev=budget)
    return (res.cost if np.isfinite(res.cost) else np.inf), res, negative


def _weighted_least_squares(pb, starts):
    """Step 3: every start gets a short run (40 evaluations), the two best are run to convergence, the best
    of those is kept: a start that wanders costs little. ``(result, negative)``."""
    tried = sorted((_solve(pb, x0, neg, 40) for x0, neg in starts), key=lambda t: t[0])
    _, res, negative = min((_solve(pb, r.x, neg) if r.status == 0 else (c, r, neg) for c, r, neg in tried[:2]),
                           key=lambda t: t[0])
    return res, negative


def _at_bounds(pb, x):
    """Warnings for the parameters of ``x`` that ended on a bound (the data does not place them)."""
    lay, out = pb.lay, []
    rp, rz, cp, cz = lay.unpack(x)
    lo, hi = pb.lb[1] if lay.rp + lay.rz else None, pb.ub[1] if lay.rp + lay.rz else None
    at = (lambda a, b: abs(a - b) <= 1e-6 * max(1.0, abs(b)))  # noqa: E731
    for kind, values in (("pole", rp), ("zero", rz)):
        for a in values:
            if at(a, lo) or at(a, hi):
                where = "below" if at(a, lo) else "above"
                out.append(f"the real {kind} at {-math.exp(a):.4g} rad/s sits at its bound, {_OUTSIDE} decades "
                           f"{where} the measured band: the data does not place it (try one {kind} fewer)")
    for kind, pairs in (("pole", cp), ("zero", cz)):
        for lw, z in pairs:
            wn = math.exp(lw)
            if z >= 1.0 - 1e-6:
                out.append(f"the complex {kind} pair at ωn = {wn:.4g} rad/s has damping ratio 1, its bound: it is "
                           f"a double real {kind} (two real {kind}s instead of a pair fit at least as well)")
            elif z <= 2 * _ZETA_MIN:
                out.append(f"the complex {kind} pair at ωn = {wn:.4g} rad/s has damping ratio {_ZETA_MIN:g}, its "
                           "bound: undamped, on the edge of stability")
            if at(lw, pb.lb[1 + lay.rp + lay.rz]) or at(lw, pb.ub[1 + lay.rp + lay.rz]):
                out.append(f"the complex {kind} pair at ωn = {wn:.4g} rad/s sits at its bound, {_OUTSIDE} decades "
                           "outside the measured band: the data does not place it")
    if lay.delay and x[-1] <= 1e-9:
        out.append("the delay is 0, its bound: the data shows none (fit without --delay)")
    return tuple(out)


def _assemble(pb, res, negative):
    """Step 4: the roots, gain, delay, transfer function and residuals of the optimum as a
    :class:`FrequencyResponseFit` (its arrays read-only), with a warning for each parameter at a bound."""
    lay, w, w_top = pb.lay, pb.w, pb.w_top
    rp, rz, cp, cz = lay.unpack(res.x)
    gain = -math.exp(res.x[0]) if negative else math.exp(res.x[0])
    poles, zeros = _roots(rp, cp, max(lay.integrators, 0)), _roots(rz, cz, max(-lay.integrators, 0))
    tf = control.tf(gain * np.atleast_1d(np.poly(zeros).real), np.atleast_1d(np.poly(poles).real))
    d = _model(res.x, w, lay, negative, w_top)[0] - pb.logH
    resid = {"log_magnitude": d.real, "phase_deg": np.degrees(_wrap(d.imag))}
    mag, ph = pb.mag, pb.ph
    for a in (poles, zeros, w, mag, ph, *resid.values()):
        a.flags.writeable = False    # the dataclass is frozen; so are its arrays
    orders = {"real_poles": lay.rp, "complex_poles": lay.cp, "real_zeros": lay.rz, "complex_zeros": lay.cz,
              "integrators": lay.integrators, "delay": lay.delay}
    return FrequencyResponseFit(
        tf=tf, gain=gain, poles=poles, zeros=zeros, delay=float(res.x[-1] / w_top) if lay.delay else 0.0,
        integrators=lay.integrators, residuals=resid,
        rms_magnitude_db=float(np.sqrt(np.mean(d.real ** 2)) * _DB_PER_NEPER),
        rms_phase_deg=float(np.sqrt(np.mean(resid["phase_deg"] ** 2))), success=bool(res.success),
        message=str(res.message), cost=float(res.cost), frequency=w, magnitude=mag, phase=ph, orders=orders,
        warnings=_at_bounds(pb, res.x))


#: The orders of :func:`identify_report` and the command-line flags that set them.
ORDER_FLAGS = {"real_poles": "--real-poles", "complex_poles": "--complex-poles", "real_zeros": "--real-zeros",
               "complex_zeros": "--complex-zeros", "integrators": "--integrators"}


def identify_report(data, *, real_poles=None, complex_poles=None, real_zeros=None, complex_zeros=None,
                    integrators=None, delay=False, weights=None, initial=None):
    """``axislab design identify``: fit a factored transfer function to a measured frequency response
    (Oei 1996, section 2.5.1) and return it as a report.

    The model's structure is never guessed: at least one of the orders must be given (the others are then
    0), since the fit of a wrong structure can look as good as the right one where the band cannot tell
    them apart (``docs/identify.md``). ``real_poles=0`` asks for a pure gain.

    Parameters
    ----------
    data : str, path or tuple
        A CSV file (:func:`read_frequency_response_csv`), or ``(frequency [rad/s], magnitude [ratio],
        phase [deg])`` arrays.
    real_poles, complex_poles, real_zeros, complex_zeros, integrators : int, optional
        As for :func:`fit_frequency_response`; at least one must be given.
    delay : bool, optional
        Also fit a dead time.
    weights, initial : optional
        As for :func:`fit_frequency_response`.

    Returns
    -------
    Report
        One :class:`FrequencyResponseFit`, ``not_converged`` (exit 3) when the least squares stopped before
        its tolerances; warnings for roots at their bounds.

    Examples
    --------
    >>> import numpy as np
    >>> w = np.geomspace(1, 1000, 40)
    >>> h = 50 / (1j * w + 10)
    >>> r = identify_report((w, abs(h), np.angle(h, deg=True)), real_poles=1)
    >>> r.results[0].to_dict()["poles_rad_s"], r.exit_code
    ([-10.0], 0)
    >>> identify_report((w, abs(h), np.angle(h, deg=True)))
    Traceback (most recent call last):
    ...
    axislab.exceptions.InputError: orders = 'none given': expected the model's structure: ...
    """
    given = {"real_poles": real_poles, "complex_poles": complex_poles, "real_zeros": real_zeros,
             "complex_zeros": complex_zeros, "integrators": integrators}
    if all(x is None for x in given.values()):
        raise InputError("orders", "none given", "the model's structure: at least one of "
                         + ", ".join(given) + " (on the command line " + ", ".join(f"{f} N" for f in ORDER_FLAGS.values())
                         + "); real_poles=0 (--real-poles 0) for a pure gain")
    if not isinstance(delay, (bool, np.bool_)):
        raise TypeError(f"delay: expected True or False, not {type(delay).__name__}")
    counts = {k: 0 if x is None else x for k, x in given.items()}
    if isinstance(data, (str, os.PathLike)):
        path = os.fspath(data)
        w, m, ph = read_frequency_response_csv(path)
        title = f"fit of {len(w)} points from {path}"
    elif isinstance(data, (tuple, list)) and len(data) == 3:
        path, (w, m, ph) = None, data
        title = f"fit of {np.size(w)} points"
    else:
        raise TypeError("data: expected a CSV path or a (frequency, magnitude, phase) tuple, not "
                        f"{type(data).__name__}")
    fit = fit_frequency_response(w, m, ph, **counts, delay=bool(delay), weights=weights, initial=initial)
    return Report("design identify", path, title, [fit])


def pole_from_steady_state_error(plant, gain, error):
    """The last real pole ``s = -α`` of ``P(s) = P_known(s)/(s + α)`` from the step error of ``K P(s)``
    under unity feedback.

    By the final value theorem (eq 2.21) the step error of eq 2.19's loop is ``ε = 1/(1 + K P(0))`` and
    ``P(0) = P_known(0)/α``, so ``α = K P_known(0) ε/(1 - ε)``: eq 2.23, ``α = 76300 K ε/(211875 (1 - ε))``
    for Oei's known part, with ``76300 = 7 (30² + 100²)`` and ``211875 = 3 (55² + 260²)`` (eq 2.22).

    Parameters
    ----------
    plant : control.TransferFunction
        ``P_known(s)``, every pole and zero but ``-α``: SISO, continuous, finite nonzero DC gain.
    gain : float
        The proportional gain ``K > 0``.
    error : float
        The measured steady-state error to a unit step, ``0 < ε < 1``.

    Returns
    -------
    float
        ``α`` [rad/s]. :class:`~axislab.InputError` if no ``α > 0`` with a stable closed loop explains ``ε``.

    Examples
    --------
    Eq 2.24's known part, ``K = 4``, ``ε = 0.1453`` (section 2.5.2):

    >>> import control
    >>> s = control.tf("s")
    >>> known = 7 * ((s + 30)**2 + 100**2) / ((s + 3) * ((s + 55)**2 + 260**2))
    >>> round(pole_from_steady_state_error(known, 4, 0.1453), 3)
    0.245
    """
    K, eps = v.positive("gain", gain), v.positive("error", error)
    if eps >= 1:
        raise InputError("error", error, "a steady-state error 0 < error < 1 (a fraction of the unit step)")
    if not isinstance(plant, control.TransferFunction):
        raise InputError("plant", plant, "a python-control TransferFunction")
    if plant.ninputs != 1 or plant.noutputs != 1:
        raise InputError("plant", f"{plant.noutputs}x{plant.ninputs} system", "a SISO transfer function")
    if plant.isdtime(strict=True):
        raise InputError("plant.dt", plant.dt, "a continuous-time transfer function (dt = 0)")
    num, den = np.ravel(plant.num[0][0]).astype(float), np.ravel(plant.den[0][0]).astype(float)
    shown = f"tf({num.tolist()}, {den.tolist()})"
    if abs(den[-1]) <= 1e-12 * np.max(np.abs(den)):
        raise InputError("plant", shown, "a finite DC gain (with a known pole at s = 0 the step error is 0)")
    p0 = num[-1] / den[-1]
    if p0 == 0:
        raise InputError("plant", shown, "a nonzero DC gain (with a zero at s = 0 the step error is 1)")
    alpha = K * p0 * eps / (1 - eps)
    if alpha <= 0:
        raise InputError("error", error, f"an error this plant can give: K P_known(0) ε/(1 - ε) = {alpha:.6g} "
                         f"<= 0 as P_known(0) = {p0:.6g} < 0, and no pole -α with α > 0 explains it")
    # the final value theorem (eq 2.21) holds only if the closed loop settles
    if np.any(np.roots(np.polyadd(np.polymul(den, [1.0, alpha]), K * num)).real >= 0):
        raise InputError("error", error, f"an error from a stable loop: with α = {alpha:.6g} this closed loop "
                         "is unstable and has no steady state")
    return float(alpha)


_COLUMNS = {"frequency": ("frequency_rad_s", "frequency_hz"), "magnitude": ("magnitude", "magnitude_db"),
            "phase": ("phase_deg",)}


def read_frequency_response_csv(path):
    """Read a measured frequency response from a CSV file with a header row.

    Columns (any order, case-insensitive, others ignored): ``frequency_rad_s`` or ``frequency_hz``;
    ``magnitude`` (a ratio) or ``magnitude_db``; ``phase_deg``. Blank lines and lines starting with ``#``
    are skipped. Frequencies must be > 0 and strictly increasing. The file is UTF-8, with or without a
    byte-order mark (read by :func:`axislab.textfile.read_text`); a column name used twice, an empty file,
    a cell that is not a number (``nan`` and ``inf`` included) are errors.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    frequency, magnitude, phase : numpy.ndarray
        [rad/s], [ratio], [deg]. :class:`~axislab.InputError` names the file, line and column of a bad cell.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "r.csv"
    >>> _ = p.write_text("frequency_hz,magnitude_db,phase_deg\\n1,0,-10\\n2,-20,-45\\n")
    >>> w, m, ph = read_frequency_response_csv(p)
    >>> w.round(4), m, ph
    (array([ 6.2832, 12.5664]), array([1. , 0.1]), array([-10., -45.]))
    """
    import io

    from axislab.textfile import read_text

    path = os.fspath(path)
    text = read_text(path, "CSV file of a frequency response", key="path", allow_empty=True)
    reader = csv.reader(io.StringIO(text, newline=""))
    try:
        rows = [(reader.line_num, row) for row in reader
                if any(c.strip() for c in row) and not row[0].lstrip().startswith("#")]
    except csv.Error as e:
        raise InputError(f"{path}, line {reader.line_num}", str(e), "CSV text") from None
    wanted = "a header naming frequency_rad_s or frequency_hz, magnitude or magnitude_db, and phase_deg, once each"
    if not rows:
        raise InputError(f"{path}, line 1", "an empty file" if not text.strip() else "only comments", wanted)
    line, header = rows[0]
    names = [c.strip().lower() for c in header]
    for j, name in enumerate(names):
        if name and name in names[:j]:
            raise InputError(f"{path}, line {line}, column {j + 1} ({header[j].strip()})", header[j].strip(),
                             f"each column named once (column {names.index(name) + 1} has this name too)")
    cols = {}
    for quantity, options in _COLUMNS.items():
        found = [c for c in options if c in names]
        if len(found) != 1:
            raise InputError(f"{path}, line {line}", ",".join(header), wanted)
        cols[quantity] = (names.index(found[0]), found[0])
    if len(rows) < 2:
        raise InputError(f"{path}, line {line + 1}", "end of file", "at least one data row")
    out = {q: np.empty(len(rows) - 1) for q in cols}
    for i, (line, row) in enumerate(rows[1:]):
        if len(row) != len(names):
            raise InputError(f"{path}, line {line}", len(row), f"{len(names)} cells, as in the header")
        for q, (j, name) in cols.items():
            key = f"{path}, line {line}, column {j + 1} ({name})"
            x = v.number_text(key, row[j])
            if name == "frequency_hz":
                x *= 2 * math.pi
            elif name == "magnitude_db":
                if abs(x) > 6000:  # 10**(±300): beyond, the ratio leaves the float range
                    raise InputError(key, row[j].strip(), "a magnitude between -6000 and 6000 dB")
                x = 10 ** (x / 20)
            if not math.isfinite(x):
                raise InputError(key, row[j].strip(), "a finite number")
            if q == "frequency" and (x <= 0 or (i and x <= out[q][i - 1])):
                raise InputError(key, row[j].strip(), "a frequency > 0, above the previous row's (sorted, no repeats)")
            if name == "magnitude" and x <= 0:
                raise InputError(key, row[j].strip(), "an amplitude ratio > 0 (magnitude_db for decibels)")
            out[q][i] = x
    return out["frequency"], out["magnitude"], out["phase"]
