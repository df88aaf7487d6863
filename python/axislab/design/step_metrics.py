"""Closed-loop step metrics and the pole-zero doublet check used by :mod:`axislab.design.loop_shape`.

Oei (1996) ch. 3 judges every compensator by its unity-feedback step response (rise time
10-90 %, overshoot, settling, steady-state error; Figs 3.1, 3.3, 3.4, 3.6) and shows in Fig 3.8 how a
closed-loop pole left next to a compensator zero (a doublet) makes the response creep to its final value.
"""

import math
from dataclasses import dataclass

import control
import numpy as np

#: Band of :func:`control.step_info`'s settling time.
SETTLING_BAND = 0.02
#: A doublet's tail must exceed the thesis's ±5 % "reached steady state" band (ch. 3, Fig 3.4) to be a
#: creep: every PI zero at a tenth of crossover leaves a tail of about 2 %, which is not what Fig 3.8 shows.
CREEP_BAND = 0.05
#: Most time points of a step simulation (the horizon is shortened in resolution, never in length).
MAX_POINTS = 20000


@dataclass(frozen=True)
class StepMetrics:
    """Unit-step response of a closed loop, from :func:`control.step_info`.

    Attributes
    ----------
    rise_time : float
        10 % to 90 % of the final value [s] (the thesis's definition, ch. 3).
    overshoot_percent : float
        Peak above the final value, in percent of it.
    settling_time : float
        Last entry into the ±2 % band around the final value [s].
    steady_state_error : float
        ``1 - T(0)`` for a unit step, from :func:`control.dcgain` of the closed loop (exact, unlike the
        end of a finite simulation).
    peak : float
        Largest output.
    horizon : float
        Length of the simulation the metrics come from [s].

    Examples
    --------
    >>> import control
    >>> m = step_metrics(control.tf([1], [1, 1]))
    >>> round(m.rise_time, 2), round(m.steady_state_error, 12)
    (2.2, 0.0)
    """

    rise_time: float
    overshoot_percent: float
    settling_time: float
    steady_state_error: float
    peak: float
    horizon: float

    @classmethod
    def undefined(cls):
        """Metrics of an unstable or empty closed loop: every field NaN.

        Examples
        --------
        >>> math.isnan(StepMetrics.undefined().rise_time)
        True
        """
        return cls(*(math.nan,) * 6)


def step_residues(closed_loop):
    """Poles of ``T(s)`` and the residues of ``T(s)/s`` there: the weight of each mode in the step.

    For ``T = N/D`` with simple poles the residue at ``p`` is ``N(p) / (p D'(p))``; a repeated or
    zero pole gets ``inf`` (its weight cannot be read this way, so it is never taken as negligible).

    Examples
    --------
    >>> import control
    >>> p, r = step_residues(control.tf([2], [1, 2]))
    >>> complex(p[0]).real, round(complex(r[0]).real, 12)
    (-2.0, -1.0)
    """
    num = np.poly1d(np.asarray(closed_loop.num[0][0], dtype=float))
    den = np.poly1d(np.asarray(closed_loop.den[0][0], dtype=float))
    poles = np.roots(den.coeffs)
    dden = den.deriv()
    res = []
    for p in poles:
        d = p * dden(p)
        res.append(num(p) / d if abs(d) > 1e-12 * max(1.0, abs(p)) else complex(math.inf))
    return poles, np.asarray(res, dtype=complex)


def step_horizon(closed_loop, crossover=math.nan):
    """Simulation length for the step metrics [s]: 8 time constants of the slowest mode that shows.

    Modes whose residue is below 1e-6 (a pole cancelled by a zero) are skipped, so that an exact
    cancellation does not stretch the run; the horizon is kept between 20 and 2000 crossover periods
    (``1/crossover``) when a crossover is known, so that a slow tail is seen but a near-integrator does
    not ask for hours.

    Examples
    --------
    >>> import control
    >>> step_horizon(control.tf([1], [1, 1]))
    8.0
    """
    poles, res = step_residues(closed_loop)
    shown = [p for p, r in zip(poles, res) if abs(r) > 1e-6 and p.real < 0]
    sigma = min((-p.real for p in shown), default=1.0)
    t_end = 8.0 / sigma
    if math.isfinite(crossover) and crossover > 0:
        t_end = min(max(t_end, 20.0 / crossover), 2000.0 / crossover)
    return float(t_end)


def step_times(closed_loop, crossover=math.nan):
    """Uniform time points on :func:`step_horizon`, fine enough for the fastest mode that shows.

    Examples
    --------
    >>> import control
    >>> t = step_times(control.tf([1], [1, 1]))
    >>> float(t[-1]), len(t) >= 1000
    (8.0, True)
    """
    return _times_to(closed_loop, step_horizon(closed_loop, crossover))


def _times_to(closed_loop, t_end):
    """Uniform time points from 0 to ``t_end``, fine enough for the fastest mode that shows."""
    poles, res = step_residues(closed_loop)
    fast = max((abs(p) for p, r in zip(poles, res) if abs(r) > 1e-6), default=1.0)
    # A quarter of the fastest time constant resolves its peak; MAX_POINTS bounds the cost.
    n = int(min(MAX_POINTS, max(1000, math.ceil(t_end * fast / 0.25)))) + 1
    return np.linspace(0.0, t_end, n)


def display_horizon(closed_loop, settling_time, crossover=math.nan):
    """How long a step response is drawn [s]: 2.5 settling times where the loop settles (the plot then
    shows the approach and a stretch of the final value, not a fixed horizon many times longer), else
    :func:`step_horizon`.

    Examples
    --------
    >>> import control
    >>> display_horizon(control.tf([1], [1, 1]), 3.9)      # settles (2 %) at 3.9 s
    9.75
    >>> display_horizon(control.tf([1], [1, 1]), float("nan"))
    8.0
    """
    if math.isfinite(settling_time) and settling_time > 0:
        return 2.5 * float(settling_time)
    return step_horizon(closed_loop, crossover)


def display_times(closed_loop, settling_time, crossover=math.nan):
    """Uniform time points on :func:`display_horizon`, fine enough for the fastest mode that shows (as
    :func:`step_times`).

    Examples
    --------
    >>> import control
    >>> t = display_times(control.tf([1], [1, 1]), 3.9)
    >>> float(t[-1]), len(t) >= 1000
    (9.75, True)
    """
    return _times_to(closed_loop, display_horizon(closed_loop, settling_time, crossover))


def is_stable(closed_loop):
    """True if every closed-loop pole is strictly in the left half-plane.

    Examples
    --------
    >>> import control
    >>> is_stable(control.tf([1], [1, 1])), is_stable(control.tf([1], [1, -1]))
    (True, False)
    """
    poles = closed_loop.poles()
    scale = max(1.0, float(np.max(np.abs(poles)))) if len(poles) else 1.0
    return bool(np.all(poles.real < -1e-12 * scale))


def step_metrics(closed_loop, crossover=math.nan):
    """:class:`StepMetrics` of a stable SISO closed loop (NaN fields if it is unstable).

    Parameters
    ----------
    closed_loop : control.TransferFunction
        Reference-to-output transfer function.
    crossover : float, optional
        Loop gain crossover [rad/s], used to bound the horizon (:func:`step_horizon`).

    Examples
    --------
    >>> import control
    >>> m = step_metrics(control.tf([4], [1, 2, 4]))
    >>> round(m.overshoot_percent, 1)
    16.3
    """
    if not is_stable(closed_loop):
        return StepMetrics.undefined()
    t = step_times(closed_loop, crossover)
    final = float(np.real(control.dcgain(closed_loop)))
    resp = control.step_response(closed_loop, timepts=t)
    info = control.step_info(resp.outputs, timepts=t, final_output=final,
                             SettlingTimeThreshold=SETTLING_BAND)
    return StepMetrics(float(info["RiseTime"]), float(info["Overshoot"]), float(info["SettlingTime"]),
                       1.0 - final, float(info["Peak"]), float(t[-1]))


def find_doublets(closed_loop, crossover, rise_time, *, closeness=0.2):
    """Slow closed-loop poles sitting next to a closed-loop zero with a visible tail (Fig 3.8).

    A pole ``p`` is reported when it is slow (``|p| < crossover/3``), within ``closeness`` of a zero
    ``z`` (``|p - z| / |z|``), its step residue exceeds ``CREEP_BAND`` (5 % of the final value, the
    band in which ch. 3 calls a response settled) and its time constant ``1/|Re p|`` is longer than
    the rise time (otherwise the tail is over before the rise is). Complex slow poles next to a zero
    are reported too (their tail rings while it creeps).

    Parameters
    ----------
    closed_loop : control.TransferFunction
        Reference-to-output transfer function.
    crossover : float
        Loop gain crossover [rad/s]; "slow" is below a third of it.
    rise_time : float
        Step rise time [s].
    closeness : float, optional
        Largest ``|p - z| / |z|`` that counts as a doublet.

    Returns
    -------
    list of dict
        ``pole``, ``zero``, ``time_constant``, ``residue`` (the tail's size, as a fraction of the final
        value; a complex pair counts twice).

    Examples
    --------
    >>> import control
    >>> s = control.tf('s')
    >>> T = (s + 1.2) / (s + 1) * 100 / (s**2 + 14 * s + 100)   # zero at -1.2 by the slow pole -1
    >>> d = find_doublets(T, 10.0, 0.2)
    >>> round(d[0]['pole'].real, 3), round(d[0]['time_constant'], 3), round(d[0]['residue'], 3)
    (-1.0, 1.0, 0.192)
    """
    zeros = closed_loop.zeros()
    final = abs(float(np.real(control.dcgain(closed_loop)))) or 1.0
    poles, res = step_residues(closed_loop)
    found = []
    for p, r in zip(poles, res):
        if p.imag < 0 or p.real >= 0 or not abs(p) < crossover / 3 or not len(zeros):
            continue
        z = zeros[np.argmin(np.abs(zeros - p))]
        if z == 0 or abs(p - z) / abs(z) > closeness:
            continue
        tail = float(abs(r) * (2 if p.imag > 0 else 1) / final)
        tau = float(1.0 / -p.real)
        if tail > CREEP_BAND and tau > rise_time:
            found.append({"pole": complex(p), "zero": complex(z), "time_constant": tau, "residue": tail})
    return found
