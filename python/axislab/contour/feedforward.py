"""Reference prefilters that invert one slave's position loop: ZPETC and IKF.

Seethaler (1993), section 2.5: Tomizuka's zero phase error tracking controller (Tomizuka 1987,
eqs 2.1-2.3) puts ``G_f(z) = z^d A(z⁻¹) B⁻(z) / (B⁺(z⁻¹) [B⁻(1)]²)`` in front of the closed loop
``G_cl(z) = z^-d B⁺(z⁻¹) B⁻(z⁻¹) / A(z⁻¹)``, so that ``G_f G_cl = B⁻(z) B⁻(z⁻¹) / B⁻(1)²`` is real on
the unit circle: zero phase at every frequency, unit gain at DC. Weck's inverse compensation filter
(IKF, Weck & Ye 1990, eq 2.4) puts a linear-phase FIR low pass in front of it to keep the D/A command
from saturating. Both are non-causal: they need ``preview`` samples of the future reference, which the
master/slave machine has (the whole slave reference is known before the run).

The loop model is that of :meth:`UbcFilter.loop_transfer_function`: the lead-lag filter
``Kp (z - A)/(z + B)`` and the plant held by a zero-order hold, linear (no current limit, no D/A or
encoder quantisation), input the reference sample issued at a slave period, output the position then.
"""

import dataclasses
import warnings
from dataclasses import dataclass

import control
import numpy as np
from scipy import signal

from axislab import _validate as v
from axislab.exceptions import InputError

#: Zeros of ``G_cl`` with ``|z|`` below this are cancelled (put in ``B⁺``); the margin keeps lightly
#: damped inverse poles (a slow, badly known mode) out of the prefilter.
CANCEL_RADIUS = 0.98

#: Tolerance [BLU] within which the filtered reference must have settled on the final position before
#: the tail after the end of the reference is cut off.
SETTLE_TOLERANCE = 1e-3


def closed_loop(machine_axis, slave_period, *, inertia_scale=1.0):
    """The discrete closed position loop of one slave, reference [BLU] to position [BLU].

    ``feedback(F(z) P(z), 1)`` with the slave's filter ``Kp (z - A)/(z + B)`` (eq 3.3) and the plant
    ``Kd Ka Kt Ke / (s (Je τa s² + Je s + Ka Kt Ktsa))`` (Fig 3.3; ``τa`` the amplifier lag, 0 for the
    thesis's ideal current source, which leaves eq A1.1's ``Kd Kss Ke / (s (τ1 s + 1))``) held by a ZOH.

    Parameters
    ----------
    machine_axis : MachineAxis
        The slave (its ``servo`` and ``filter``; the filter's ``Kp, A, B`` are used as the core uses
        them, at ``slave_period``).
    slave_period : float
        ΔT [s].
    inertia_scale : float, optional
        The model's inertia over the true one (1.2: a model 20 % off), the controller unchanged.

    Returns
    -------
    control.TransferFunction
        ``dt = slave_period``.

    Examples
    --------
    >>> from axislab.contour import ServoAxis, design_filter
    >>> from axislab.contour.machine import MachineAxis
    >>> ax = ServoAxis(0.2967, 0.9636e-3, 13.6136, 0.047, 636.6198, 10.0, 0.0049)
    >>> f = design_filter(ax, zeta=1.0, phase_lag=3e-3, slave_period=0.5e-3)
    >>> g = closed_loop(MachineAxis(ax, f), 0.5e-3)
    >>> round(float(np.real(g.dcgain())), 9), sorted(np.round(np.real(g.zeros()), 4).tolist())
    (1.0, [-0.9677, 0.9015])
    """
    T = v.positive("slave_period", slave_period)
    scale = v.positive("inertia_scale", inertia_scale)
    s = dataclasses.replace(machine_axis.servo, inertia=machine_axis.servo.inertia * scale)
    f = machine_axis.filter
    gain = s.dac_gain * s.amplifier_gain * s.torque_constant * s.encoder_gain
    tau_a = s.amplifier_time_constant
    den = [s.inertia * tau_a, s.inertia, s.amplifier_gain * s.torque_constant * s.tach_gain, 0.0]
    plant = control.tf([gain], den if tau_a > 0 else den[1:])
    loop = control.tf([f.Kp, -f.Kp * f.A], [1.0, f.B], T) * control.c2d(plant, T, "zoh")
    return control.feedback(loop, 1)


@dataclass(frozen=True)
class ZpetcDesign:
    """A non-causal prefilter ``z^preview · C(z⁻¹) / E(z⁻¹)``: causal taps and a forward shift.

    Attributes
    ----------
    numerator, denominator : ndarray
        ``C`` and ``E`` in powers of ``z⁻¹`` (``scipy.signal.lfilter`` order); ``E = B⁺(z⁻¹)``.
    preview : int
        Forward shift in samples: ``d + deg B⁻`` (relative degree plus the kept zeros).
    zeros : ndarray
        All zeros of the closed loop.
    cancelled, kept : ndarray
        Zeros in ``B⁺`` (inverted) and in ``B⁻`` (only their phase is cancelled).
    relative_degree : int
        ``d``.
    dt : float
        Sampling period [s].
    status : str
        ``"ok"``, or ``"unstable inverse"`` if ``B⁺(z⁻¹)`` had a root on or outside the unit circle.
    """

    numerator: np.ndarray
    denominator: np.ndarray
    preview: int
    zeros: np.ndarray
    cancelled: np.ndarray
    kept: np.ndarray
    relative_degree: int
    dt: float
    status: str = "ok"

    def transfer_function(self):
        """``G_f`` as a python-control ``TransferFunction`` (improper: it is non-causal)."""
        c, e = np.trim_zeros(self.numerator, "b"), np.trim_zeros(self.denominator, "b")
        # z^p C(z^-1)/E(z^-1) = C+(z) z^(p - deg C + deg E) / E+(z), C+ and E+ in positive powers.
        shift = self.preview - (len(c) - 1) + (len(e) - 1)
        if shift >= 0:
            num, den = np.concatenate([c, np.zeros(shift)]), e
        else:
            num, den = c, np.concatenate([e, np.zeros(-shift)])
        return control.tf(num, den, self.dt)

    def apply(self, x, *, tail=0, lead=0):
        """Filter a sampled signal non-causally; returns ``lead + len(x) + tail`` samples.

        Before its start the signal is taken to have held its first value (the causal part starts in
        steady state) and after its end its last value, so that the preview at the end sees the final
        value. ``lead`` output samples before the first let the output begin moving ahead of the input,
        as a preview filter does; ``tail`` samples after the last let it settle.

        Examples
        --------
        >>> d = ZpetcDesign(np.array([2.0, -1.0]), np.array([1.0]), 1, np.zeros(0), np.zeros(0),
        ...                 np.zeros(0), 1, 1.0)
        >>> d.apply(np.array([0.0, 0.0, 1.0, 1.0])).tolist()   # 2 x[k+1] - x[k]
        [0.0, 2.0, 1.0, 1.0]
        >>> d.apply(np.array([0.0, 1.0, 1.0]), lead=1).tolist()
        [0.0, 2.0, 1.0, 1.0]
        """
        x = np.asarray(x, float)
        if x.ndim != 1 or x.size == 0:
            raise InputError("signal", x.shape, "a non-empty 1-D array")
        p, tail, lead = self.preview, int(tail), int(lead)
        ext = np.concatenate([np.full(lead, x[0]), x, np.full(p + tail, x[-1])])
        c, e = self.numerator, self.denominator
        zi = signal.lfilter_zi(c, e) * x[0] if max(len(c), len(e)) > 1 else None
        y = signal.lfilter(c, e, ext, zi=zi)[0] if zi is not None else signal.lfilter(c, e, ext)
        return y[p:]


def _split(g, radius, cancel_negative):
    num = np.atleast_1d(np.squeeze(g.num[0][0])).astype(float)
    den = np.atleast_1d(np.squeeze(g.den[0][0])).astype(float)
    # Leading coefficients at rounding level (a cancelled term) would fake a zero at infinity.
    big = np.max(np.abs(num)) if num.size else 0.0
    num = num[np.argmax(np.abs(num) > 1e-12 * big):] if big > 0 else np.zeros(0)
    if num.size == 0:
        raise InputError("closed_loop", g, "a transfer function with a non-zero numerator")
    num, den = num / den[0], den / den[0]
    d = len(den) - len(num)
    if d < 0:
        raise InputError("closed_loop", g, "a proper transfer function (a causal loop)")
    zeros = np.roots(num) if len(num) > 1 else np.zeros(0, complex)
    inside = np.abs(zeros) < radius
    if not cancel_negative:
        inside &= np.real(zeros) >= 0.0
    cancelled, kept = zeros[inside], zeros[~inside]
    return num[0], den, d, zeros, cancelled, kept


def zpetc_filter(closed_loop, *, radius=CANCEL_RADIUS, cancel_negative=False):
    """Tomizuka's zero phase error tracking controller for a closed loop (Seethaler 1993 eq 2.3).

    Parameters
    ----------
    closed_loop : control.TransferFunction
        Discrete, SISO, proper (e.g. :func:`closed_loop`).
    radius : float, optional
        Zeros with ``|z| < radius`` are cancelled (``B⁺``); the others (``B⁻``: outside, on or near
        the unit circle) keep their gain and have their phase cancelled by ``B⁻(z)``.
    cancel_negative : bool, optional
        Also cancel zeros with a negative real part. Off by default: such a zero (the ZOH's sampling
        zero, ``-0.9677`` for the thesis's axis) becomes an inverse pole that rings at up to the Nyquist
        frequency, and a reference with a kink (a corner, the end of a move) then drives the D/A into
        saturation. For the thesis's loop the default cancels the filter zero ``z = A = 0.9015`` and
        keeps ``-0.9677``.

    Returns
    -------
    ZpetcDesign

    Examples
    --------
    >>> import control
    >>> g = control.tf([0.5, 0.25], [1.0, -0.25], 1.0)     # zero at -0.5, d = 0
    >>> f = zpetc_filter(g)                                 # keep the zero: B⁻ = 1 + 0.5 z⁻¹
    >>> f.preview, np.round(f.numerator, 4).tolist(), f.denominator.tolist()
    (1, [0.4444, 0.7778, -0.2222], [1.0])
    >>> f2 = zpetc_filter(g, cancel_negative=True)          # cancel it: 1/B⁺ rings
    >>> f2.preview, f2.numerator.tolist(), f2.denominator.tolist()
    (0, [2.0, -0.5], [1.0, 0.5])
    """
    if not isinstance(closed_loop, control.TransferFunction) or not closed_loop.isdtime(strict=True):
        raise InputError("closed_loop", closed_loop, "a discrete python-control TransferFunction")
    radius = v.positive("radius", radius)
    b0, den, d, zeros, cancelled, kept = _split(closed_loop, radius, bool(cancel_negative))
    bplus = b0 * np.real(np.poly(cancelled)) if cancelled.size else np.array([b0])   # B⁺(z⁻¹)
    bminus = np.real(np.poly(kept)) if kept.size else np.array([1.0])                 # B⁻(z⁻¹), monic
    bm1 = float(np.sum(bminus))                                                       # B⁻(1)
    if abs(bm1) < 1e-12:
        raise InputError("closed_loop zeros", kept.tolist(), "no kept zero at z = 1 (B⁻(1) = 0)")
    # z^(-deg B⁻) B⁻(z) has the kept polynomial's coefficients reversed; z^(d + deg B⁻) undoes the shift.
    c = np.convolve(den, bminus[::-1]) / bm1**2
    c, bplus = c / bplus[0], bplus / bplus[0]          # a monic denominator, as lfilter expects
    roots = np.roots(bplus) if len(bplus) > 1 else np.zeros(0)
    status = "ok" if np.all(np.abs(roots) < 1.0) else "unstable inverse"
    return ZpetcDesign(c, bplus, d + len(bminus) - 1, zeros, cancelled, kept, d, closed_loop.dt, status)


def ikf_taps(order, cutoff, slave_period):
    """The linear-phase FIR low pass of eq 2.4, taps ``h_-N .. h_N``, scaled to unit DC gain.

    ``h_0 = ωc ΔT/π``, ``h_±i = [1 + cos(iπ/N)] sin(i ωc ΔT)/(2iπ)``: a Hann-windowed ideal low pass.
    As printed its taps sum to 1 only when the window spans many lobes of the sinc; for the thesis's
    drive (``N = 10``, ``ωc ΔT = 0.0985``, first sinc zero at 32 samples) they sum to 0.307, which would
    scale every position by 0.3. They are divided by their sum, so that a held position stays put.

    Examples
    --------
    >>> h = ikf_taps(10, 197.0, 0.5e-3)
    >>> len(h), round(float(h.sum()), 12), bool(np.allclose(h, h[::-1]))
    (21, 1.0, True)
    """
    if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or order < 1:
        raise InputError("order", order, "a whole number >= 1")
    wT = v.positive("cutoff", cutoff) * v.positive("slave_period", slave_period)
    i = np.arange(1, order + 1)
    side = (1 + np.cos(i * np.pi / order)) * np.sin(i * wT) / (2 * i * np.pi)
    h = np.concatenate([side[::-1], [wT / np.pi], side])
    return h / h.sum()


def ikf_filter(closed_loop, order, cutoff, slave_period, *, radius=CANCEL_RADIUS, cancel_negative=False):
    """Weck's inverse compensation filter (Seethaler 1993 eq 2.4): the FIR low pass times the ZPETC.

    Parameters
    ----------
    closed_loop : control.TransferFunction
    order : int
        ``N``; Weck takes the drive time constant over the sampling time.
    cutoff : float
        ``ωc`` [rad/s], the cutoff of the speed-controlled drive.
    slave_period : float
        ΔT [s].

    Returns
    -------
    ZpetcDesign
        The product, with ``N`` more samples of preview.

    Examples
    --------
    >>> import control
    >>> f = ikf_filter(control.tf([0.5, 0.25], [1.0, -0.25], 1.0), 2, 1.0, 1.0)
    >>> f.preview, len(f.numerator)        # 1 + N samples of preview; 3 ZPETC taps times 2N + 1
    (3, 7)
    """
    z = zpetc_filter(closed_loop, radius=radius, cancel_negative=cancel_negative)
    h = ikf_taps(order, cutoff, slave_period)
    return dataclasses.replace(z, numerator=np.convolve(h, z.numerator), preview=z.preview + order)


def _defaults(servo, slave_period, order, cutoff):
    tau = servo.velocity_loop_time_constant
    n = max(1, round(tau / slave_period)) if order is None else order
    return n, 1.0 / tau if cutoff is None else cutoff


class _Prefilter:
    """Per-axis design and application; subclasses say which filter."""

    def __init__(self, inertia_scale=1.0, radius=CANCEL_RADIUS, cancel_negative=False, max_tail=0.1):
        self.inertia_scale = v.positive("inertia_scale", inertia_scale)
        self.radius = v.positive("radius", radius)
        self.cancel_negative = bool(cancel_negative)
        self.max_tail = v.non_negative("max_tail", max_tail)
        self.designs, self.lead_in = (), 0

    def design(self, machine):
        """The filter of each axis of ``machine``, a tuple of :class:`ZpetcDesign`."""
        raise NotImplementedError

    def _options(self):
        return {"radius": self.radius, "cancel_negative": self.cancel_negative}

    def apply(self, reference, velocity, machine):
        """Filter each axis's slave reference; the velocity is recomputed from the result.

        The output starts ``lead_in`` samples (the longest preview) before the input, so that the axes
        begin moving as early as the inverse needs, and runs on after the input ends, holding its last
        value, until every axis is within 1e-3 BLU of its final position (at most ``max_tail`` s); the
        run's traverse time includes both. ``self.lead_in`` and ``self.designs`` keep what the last call
        used. An unstable inverse (``status``) raises a ``RuntimeWarning`` and the run goes on. The
        inverse assumes the reference advances every slave period, as with the criterion ``"none"``; a
        state line that holds the reference breaks that assumption.
        """
        ref = np.asarray(reference, float)
        if ref.ndim != 2 or ref.shape[1] != machine.n_axes:
            raise InputError("reference", ref.shape, f"(samples, {machine.n_axes})")
        designs = self.design(machine)
        bad = [machine.axes[i].name for i, d in enumerate(designs) if d.status != "ok"]
        if bad:
            warnings.warn(f"prefilter: unstable inverse on axis {', '.join(bad)}", RuntimeWarning, stacklevel=2)
        cap = int(round(self.max_tail / machine.slave_period))
        lead = max(d.preview for d in designs)
        out = np.column_stack([d.apply(ref[:, i], tail=cap, lead=lead) for i, d in enumerate(designs)])
        # Cut the tail after the last sample still away from the final position.
        n = lead + len(ref)
        away = np.any(np.abs(out[n:] - ref[-1]) > SETTLE_TOLERANCE, axis=1)
        out = out[: n + (int(np.nonzero(away)[0][-1]) + 1 if away.any() else 0)]
        self.designs, self.lead_in = designs, lead
        # Central differences: the filtered reference's own velocity, zero where it is held.
        vel = np.gradient(out, machine.slave_period, axis=0) if len(out) > 1 else np.zeros_like(out)
        return out, vel


class ZpetcPrefilter(_Prefilter):
    """ZPETC (eq 2.3) in front of every slave, designed from a model of its loop.

    Parameters
    ----------
    inertia_scale : float, optional
        Model inertia over the true one (robustness studies); the controller is unchanged.
    radius : float, optional
        Cancellation radius, see :func:`zpetc_filter`.
    cancel_negative : bool, optional
        Cancel zeros with a negative real part too, see :func:`zpetc_filter`.
    max_tail : float, optional
        Longest run-on after the reference ends [s].

    Examples
    --------
    >>> from axislab.contour.controllers import Controller
    >>> Controller("zpetc", prefilter=ZpetcPrefilter()).prefilter.inertia_scale
    1.0
    """

    def design(self, machine):
        """One ZPETC per axis."""
        T = machine.slave_period
        return tuple(zpetc_filter(closed_loop(a, T, inertia_scale=self.inertia_scale), **self._options())
                     for a in machine.axes)


class IkfPrefilter(_Prefilter):
    """IKF (eq 2.4): linear-phase FIR low pass and ZPETC in front of every slave.

    Parameters
    ----------
    order : int, optional
        ``N``; default Weck's ``τ1/ΔT`` rounded, ``τ1`` the velocity-loop time constant (eq 3.5).
    cutoff : float, optional
        ``ωc`` [rad/s]; default ``1/τ1``, the speed-controlled drive's cutoff.
    inertia_scale, radius, cancel_negative, max_tail : optional
        As :class:`ZpetcPrefilter`.

    Examples
    --------
    >>> IkfPrefilter(order=10).order
    10
    """

    def __init__(self, order=None, cutoff=None, inertia_scale=1.0, radius=CANCEL_RADIUS,
                 cancel_negative=False, max_tail=0.1):
        super().__init__(inertia_scale, radius, cancel_negative, max_tail)
        if order is not None and (isinstance(order, bool) or not isinstance(order, int) or order < 1):
            raise InputError("order", order, "a whole number >= 1")
        self.order = order
        self.cutoff = None if cutoff is None else v.positive("cutoff", cutoff)

    def design(self, machine):
        """One IKF per axis."""
        T = machine.slave_period
        out = []
        for a in machine.axes:
            n, wc = _defaults(a.servo, T, self.order, self.cutoff)
            out.append(ikf_filter(closed_loop(a, T, inertia_scale=self.inertia_scale), n, wc, T,
                                  **self._options()))
        return tuple(out)


def following_error(run, lead_in=None):
    """Following error [BLU] against the unfiltered slave reference, ``(rows, axes)``.

    ``Run.error`` is measured against what the slaves were given (the prefiltered reference); this is
    what the programmed path asked for at the same reference index, less the prefilter's lead-in
    (default: ``run.controller.prefilter.lead_in``, 0 without a prefilter), held at its first and last
    samples.
    """
    if lead_in is None:
        lead_in = getattr(getattr(run.controller, "prefilter", None), "lead_in", 0)
    idx = np.asarray(run.reference_index, int) - int(lead_in)
    idx = np.clip(idx, 0, len(run.slave_reference) - 1)
    return run.slave_reference[idx] - run.position
