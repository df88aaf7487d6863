"""A discrete controller closing the loop around a continuous plant, run in the compiled core.

The plant is discretised exactly by a zero-order hold (Oei 1996, eqs 3.7-3.8) at the
controller period divided by ``substeps``, so the response between samples is recorded too; the
controller (the servo card's filter of Oei 1996 eq 4.3, Pasch's difference-equation state feedback of
Pasch (1984) eq ii3, or any discrete transfer function) runs at the controller period in
:func:`axislab._core.sampled_loop`, with the encoder's quantisation and the amplifier's limit acting
as they do on the machine.
"""

from __future__ import annotations

import dataclasses
import numbers

import control
import numpy as np

from axislab import _core, plot
from axislab._validate import positive
from axislab.exceptions import InputError

#: Most plant steps one run records (samples × substeps): 80 MB per recorded series.
MAX_STEPS = 10_000_000

_EMPTY = dict(kp=0, ki=0, kd=0, lim=0, counts_per_unit=1.0, output_scale=1.0, gain=0.0, kv=0.0, ka=0.0,
              period=1.0, numerator=[0.0], denominator=[1.0])


def card_controller(kp, ki, kd, lim, counts_per_unit, output_scale):
    """Controller spec of the servo card's integer filter (Oei 1996 eq 4.3) for :func:`run_loop`."""
    return {**_EMPTY, "kind": "card", "kp": int(kp), "ki": int(ki), "kd": int(kd), "lim": int(lim),
            "counts_per_unit": float(counts_per_unit), "output_scale": float(output_scale)}


def feedback_controller(gain, kv, ka, period):
    """Controller spec of ``u = K (r - f)`` with ``f`` from eq ii3 of Pasch 1984 appendix ii."""
    from axislab._validate import finite

    return {**_EMPTY, "kind": "feedback", "gain": finite("gain", gain), "kv": finite("kv", kv),
            "ka": finite("ka", ka), "period": positive("period", period)}


def filter_controller(compensator):
    """Controller spec of a discrete python-control ``TransferFunction`` acting on ``r - y``."""
    if not isinstance(compensator, control.TransferFunction) or not compensator.isdtime(strict=True):
        raise InputError("compensator", compensator, "a discrete-time python-control TransferFunction")
    num = np.atleast_1d(np.squeeze(compensator.num[0][0])).astype(float)
    den = np.atleast_1d(np.squeeze(compensator.den[0][0])).astype(float)
    if len(num) > len(den):
        raise InputError("compensator", compensator, "a causal (proper) discrete transfer function")
    # Powers of z become powers of z^-1 by padding the numerator to the denominator's degree.
    num = np.concatenate([np.zeros(len(den) - len(num)), num])
    return {**_EMPTY, "kind": "filter", "numerator": num.tolist(), "denominator": den.tolist()}


def zoh_matrices(plant, step):
    """Row-major ``(A, B, C, D)`` of ``plant`` discretised by ZOH at ``step`` seconds (eq 3.8).

    A static gain (no states) is accepted: its ``A`` is 0 × 0.
    """
    if not isinstance(plant, (control.TransferFunction, control.StateSpace)):
        raise InputError("plant", type(plant).__name__, "a SISO python-control TransferFunction or StateSpace")
    if plant.ninputs != 1 or plant.noutputs != 1:
        raise InputError("plant", f"{plant.noutputs}x{plant.ninputs} system", "a SISO system")
    if plant.isdtime(strict=True):
        raise InputError("plant", f"dt = {plant.dt}", "a continuous-time system")
    step = positive("step", step)
    if isinstance(plant, control.TransferFunction):
        num, den = np.trim_zeros(plant.num[0][0], "f"), np.trim_zeros(plant.den[0][0], "f")
        if not (np.all(np.isfinite(num)) and np.all(np.isfinite(den))) or not den.size:
            raise InputError("plant", f"num {num.tolist()}, den {den.tolist()}", "finite coefficients, a nonzero "
                             "denominator")
        if len(num) > len(den):
            raise InputError("plant", f"{len(num) - 1} zeros, {len(den) - 1} poles",
                             "a proper transfer function (no more zeros than poles)")
    ss = control.ss(plant)
    if not np.all(np.isfinite(ss.A)) or not np.all(np.isfinite(ss.B)):
        raise InputError("plant", "non-finite state-space matrices", "finite coefficients")
    if ss.nstates == 0:
        return (np.zeros((0, 0)), np.zeros(0), np.zeros(0), float(np.asarray(ss.D).ravel()[0]))
    d = control.sample_system(ss, step, "zoh")
    return (np.ascontiguousarray(d.A, dtype=float), np.asarray(d.B, float).ravel(),
            np.asarray(d.C, float).ravel(), float(np.asarray(d.D).ravel()[0]))


def step_info(time, output, final, settling=0.02):
    """Step metrics of a sampled response: 10-90 % rise time, overshoot [%] of ``final``, the time it
    last leaves the ``settling`` band, and ``final`` minus the mean of the last 5 % of the output.

    Values that the run does not reach (a rise that never gets to 90 %, a response still outside the
    band at the end) are ``None``.

    Examples
    --------
    >>> t = np.linspace(0, 10, 1001)
    >>> info = step_info(t, 1 - np.exp(-t), 1.0)
    >>> round(info["rise_time"], 2), info["overshoot_percent"], round(info["settling_time"], 2)
    (2.2, 0.0, 3.92)
    """
    from axislab._validate import finite

    final = finite("final", final)
    y, t = np.asarray(output, float), np.asarray(time, float)
    if y.ndim != 1 or t.shape != y.shape:
        raise InputError("output", f"shape {y.shape}", f"a 1-D array shaped like time {t.shape}")
    if final == 0 or len(y) < 2:
        return {"rise_time": None, "overshoot_percent": None, "settling_time": None, "steady_state_error": None}
    s = y / final
    above10, above90 = np.flatnonzero(s >= 0.1), np.flatnonzero(s >= 0.9)
    rise = float(t[above90[0]] - t[above10[0]]) if len(above90) else None
    outside = np.flatnonzero(np.abs(s - 1.0) > settling)
    if not len(outside):
        settle = 0.0
    elif outside[-1] + 1 < len(t):
        settle = float(t[outside[-1] + 1])
    else:
        settle = None
    tail = y[-max(1, len(y) // 20):]
    return {"rise_time": rise, "overshoot_percent": float(max(0.0, (s.max() - 1.0) * 100)),
            "settling_time": settle, "steady_state_error": float(final - tail.mean())}


@dataclasses.dataclass(frozen=True)
class LoopResponse:
    """A sampled loop's run: the plant output at every plant step, the command at every sample.

    Attributes
    ----------
    time, output : ndarray
        Time [s] and plant output at each plant step (``substeps`` per controller sample).
    sample_time, command, saturated : ndarray
        Controller instants, the held plant input and whether it was clamped there.
    reference : ndarray
        The controller-rate reference.
    status : str
        ``"ok"`` or ``"diverged"`` (then the arrays stop where the state left its bound).
    """

    time: np.ndarray
    output: np.ndarray
    sample_time: np.ndarray
    command: np.ndarray
    saturated: np.ndarray
    reference: np.ndarray
    status: str

    def step_info(self, final=None, settling=0.02):
        """Rise time (10-90 %), overshoot [%], settling time and steady-state error of a step.

        ``final`` is the commanded value (the last reference sample by default); see :func:`step_info`.
        """
        final = float(self.reference[-1] if final is None else final)
        if self.status != "ok":
            return step_info(self.time[:0], self.output[:0], final, settling)
        return step_info(self.time, self.output, final, settling)

    def plot(self, ax=None, label=None):
        """Draw output and reference against time; returns the figure."""
        fig = None
        if ax is None:
            fig = plot.figure()
            ax = fig.add_subplot()
        ax.plot(self.time, self.output, label=label or "output")
        ax.step(self.sample_time, self.reference, where="post", ls=":", color="0.4", label="reference")
        ax.set_xlabel("time [s]")
        ax.grid(True, alpha=0.3)
        return fig or ax.figure


def run_loop(plant, controller, reference, period, *, substeps=1, input_limit=None, resolution=None,
             divergence_limit=1e9):
    """Run ``controller`` at ``period`` around the continuous ``plant`` for the ``reference`` samples.

    Parameters
    ----------
    plant : control.TransferFunction or control.StateSpace
        Continuous SISO plant from the held command to the measured output.
    controller : dict
        From :func:`card_controller`, :func:`feedback_controller` or :func:`filter_controller`.
    reference : array_like
        The reference at each controller sample.
    period : float
        Controller period [s].
    substeps : int
        Plant steps per controller sample (the output is recorded at each).
    input_limit : float, optional
        Symmetric limit on the plant input (the amplifier's saturation).
    resolution : float, optional
        Encoder counts per output unit for the measurement (the card uses its own).
    divergence_limit : float
        A state beyond this magnitude ends the run with status ``"diverged"``.

    Returns
    -------
    LoopResponse

    Examples
    --------
    >>> import control
    >>> plant = control.tf([1], [1, 0])                      # an integrator
    >>> ctrl = filter_controller(control.tf([5.0], [1], 0.01))
    >>> r = run_loop(plant, ctrl, [1.0] * 200, 0.01)
    >>> round(float(r.output[-1]), 6), r.status
    (1.0, 'ok')
    """
    period, substeps, reference = _loop_arguments(period, substeps, reference)
    if input_limit is not None:
        input_limit = positive("input_limit", input_limit)
    if resolution is not None:
        resolution = positive("resolution", resolution)
    return run_discrete(zoh_matrices(plant, period / substeps), controller, reference, period,
                        substeps=substeps, input_limit=input_limit, resolution=resolution,
                        divergence_limit=divergence_limit)


def _loop_arguments(period, substeps, reference):
    """``period``, ``substeps`` and ``reference`` checked: a run within :data:`MAX_STEPS` plant steps."""
    period = positive("period", period)
    if isinstance(substeps, bool) or not isinstance(substeps, numbers.Integral) or substeps < 1:
        raise InputError("substeps", substeps, "an integer >= 1")
    try:
        reference = np.ascontiguousarray(reference, dtype=float)
    except (TypeError, ValueError):
        raise InputError("reference", reference, "an array of numbers") from None
    if reference.ndim > 1 or reference.size == 0:
        raise InputError("reference", f"shape {reference.shape}", "a non-empty 1-D array of samples")
    reference = reference.ravel()
    if not np.all(np.isfinite(reference)):
        i = int(np.flatnonzero(~np.isfinite(reference))[0])
        raise InputError(f"reference[{i}]", float(reference[i]), "a finite number")
    if reference.size * int(substeps) > MAX_STEPS:
        raise InputError("len(reference) * substeps", reference.size * int(substeps),
                         f"at most {MAX_STEPS} plant steps in one run")
    return period, int(substeps), reference


def run_discrete(matrices, controller, reference, period, *, substeps=1, input_limit=None, resolution=None,
                 divergence_limit=1e9):
    """:func:`run_loop` for a plant already discretised at ``period / substeps`` (``zoh_matrices``).

    Families of runs on one plant discretise it once and call this.
    """
    period, substeps, reference = _loop_arguments(period, substeps, reference)
    if isinstance(divergence_limit, bool) or not isinstance(divergence_limit, numbers.Real):
        raise InputError("divergence_limit", divergence_limit, "a number > 0")
    divergence_limit = positive("divergence_limit", divergence_limit)
    a, b, c, d = matrices
    try:
        out = _core.sampled_loop(a, list(b), list(c), d, controller, reference, int(substeps), input_limit,
                                 resolution, float(divergence_limit))
    except ValueError as e:
        raise InputError.from_core(e) from None
    n = len(out["command"])
    h = period / substeps
    return LoopResponse(time=np.arange(len(out["output"])) * h, output=out["output"],
                        sample_time=np.arange(n) * period, command=out["command"],
                        saturated=out["saturated"], reference=reference[:n], status=out["status"])
