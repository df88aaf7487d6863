"""The bender's studies: move shapes under the card's PD filter (Oei 1996 Figs 4.3-4.9) and when the
proportional algorithm overshoots (section 5.4, Table 5.2).

When does eq 5.3 overshoot? Its first correction moves the command from ``Θ_d`` to ``Θ_d + b ε₀``,
where ``ε₀ = Θ_d − Θ_u(Θ_d)`` is the first springback. It lands on the target when
``b = (Θ* − Θ_d)/ε₀``, ``Θ*`` being the command whose unloaded angle is ``Θ_d``: that is the critical
gain, the inverse of the secant slope of the unloaded angle against the command over the first step.
Near the target each further bend multiplies the error by about ``1 − b S`` with ``S = dΘ_u/dΘ_c``,
so a gain above ``1/S`` also overshoots. Overshooting cannot be undone by bending less (section 5.2);
Table 5.2's parts, whose unloaded angle rose 11.85° for 5.61° more command (S ≈ 2.1) between its
second and third bends, overshot at b = 0.75 for that reason.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.optimize import brentq

from axislab.bending.arm import BenderArm
from axislab.bending.material import _angle
from axislab.exceptions import InputError


@dataclasses.dataclass(frozen=True)
class GainLimit:
    """The proportional algorithm's limits for a material and a target."""

    target: float
    first_springback: float
    command_for_target: float
    critical_gain: float
    slope_at_target: float

    @property
    def local_gain_limit(self):
        """``1/S`` at the command that gives the target."""
        return 1.0 / self.slope_at_target


def command_for(material, target):
    """The first-loading command [deg] whose unloaded angle is ``target`` (the exact overbend)."""
    target = _angle("target", target)
    f = lambda c: material.unloaded_angle(c) - target  # noqa: E731
    hi = 179.0
    if f(hi) < 0:
        raise InputError("target", target, f"an angle {material.name} can be bent to below 179°")
    return brentq(f, target, hi, xtol=1e-10)


def gain_limit(material, target):
    """The critical ``b`` of eq 5.3 for ``material`` and ``target`` (see the module's note).

    Examples
    --------
    >>> from axislab.bending.material import MATERIALS
    >>> g = gain_limit(MATERIALS["phosphor-bronze"], 45.0)
    >>> round(g.critical_gain, 2), round(g.slope_at_target, 2)
    (0.93, 1.2)
    """
    c = command_for(material, target)
    e0 = target - material.unloaded_angle(target)
    if e0 <= 0:
        raise InputError("target", target, "a target this material springs back from")
    return GainLimit(target, e0, c, (c - target) / e0, material.springback_slope(c))


def move_study(arm=None, distance=90.0, *, shapes=None):
    """Rise, overshoot and steady-state error of each move shape on the arm (Figs 4.3-4.9).

    ``shapes`` maps a label to :class:`BenderArm` changes; by default: step, half-sine (1.375 Hz),
    trapezoid, S-curve, and the trapezoid with ZV, ZVD and EI shapers. Returns ``(rows, moves)``.
    """
    arm = arm or BenderArm()
    shapes = shapes or {
        "step (Fig 4.4)": dict(move_kind="step", shaper=None),
        "half-sine 1.375 Hz (Fig 4.7)": dict(move_kind="half_sine", shaper=None),
        "trapezoid (Fig 4.9)": dict(move_kind="trapezoid", shaper=None),
        "S-curve": dict(move_kind="s_curve", shaper=None),
        "trapezoid + ZV": dict(move_kind="trapezoid", shaper="zv"),
        "trapezoid + ZVD": dict(move_kind="trapezoid", shaper="zvd"),
        "trapezoid + EI": dict(move_kind="trapezoid", shaper="ei"),
    }
    rows, moves = [], []
    for label, change in shapes.items():
        # A second of settling shows the step's ringing (Fig 4.4).
        m = dataclasses.replace(arm, settle_time=1.0, **change).move(0.0, distance)
        info = m.step_info()
        rows.append({"move": label, "reach_time": m.reach_time(), "reach_99_time": m.reach_time(0.99),
                     "peak_deg": m.peak, "final_deg": m.final, **info})
        moves.append((label, m))
    return rows, moves


def low_gain_step(arm=None, distance=90.0):
    """Fig 4.3: a step under ``Kp = 6, Kd = 25000`` (the nearest integer to the thesis's 5.43; the PD
    zero at 0.99976). Fast rise, but without the integrator a large steady-state error. Returns the move."""
    arm = dataclasses.replace(arm or BenderArm(), kp=6, kd=25000, move_kind="step", shaper=None, settle_time=3.0)
    return arm.move(0.0, distance)


def sinusoid_response(frequency, arm=None, amplitude=10.0, cycles=6):
    """Fig 4.6: the arm driven by a sinusoid of ``frequency`` Hz. Returns ``(gain, phase_lag_deg)`` of the
    last full cycles, by a least-squares fit of the output to the input's sine and cosine."""
    import math

    from axislab.design import sampled

    arm = arm or BenderArm()
    T = arm.period
    n = int(round(cycles / frequency / T))
    t = np.arange(n) * T
    ref = np.radians(amplitude) * np.sin(2 * math.pi * frequency * t)
    r = sampled.run_discrete(arm._matrices(), arm._controller(), ref, T)
    half = n // 2
    basis = np.column_stack([np.sin(2 * math.pi * frequency * t[half:]), np.cos(2 * math.pi * frequency * t[half:])])
    a, b = np.linalg.lstsq(basis, r.output[half:], rcond=None)[0]
    return float(np.hypot(a, b) / np.radians(amplitude)), float(-np.degrees(np.arctan2(b, a)))


def moves_figure(moves):
    """The arm's angle for each move shape (like Figs 4.4, 4.7 and 4.9 together)."""
    from axislab import plot

    fig = plot.figure(7.5, 4.8)
    ax = fig.add_subplot()
    for label, m in moves:
        ax.plot(m.time, m.angle, lw=1, label=label)
    ax.axhline(moves[0][1].target, ls=":", color="0.3")
    ax.set_xlim(0, min(1.2, max(m.time[-1] for _, m in moves)))
    ax.set_xlabel("time [s]")
    ax.set_ylabel("arm angle [deg]")
    ax.set_title("Bender arm under the PD filter, Kp = 2000, Kd = 25000, T = 0.1 ms")
    ax.legend(fontsize=7)
    ax.grid(True, alpha=0.3)
    return fig


def gain_sweep(materials, gains=(0.5, 0.75, 0.9, 1.0, 1.25, 1.5), target=45.0, *, bound=None, seed=0):
    """The proportional algorithm without (or with) the bound for each material and gain: the status,
    the bends and the largest true angle; with each material's critical gain."""
    from axislab.bending import algorithms
    from axislab.bending.cell import BendingCell
    from axislab.bending.measure import ContinuityGauge

    gauge = ContinuityGauge(scatter=0.0)
    out = []
    for m in materials:
        lim = gain_limit(m, target)
        for b in gains:
            r = algorithms.proportional(BendingCell(m, gauge=gauge, seed=seed), target, gain=b, bound=bound)
            out.append({"material": m.name, "gain": b, "status": r.status, "bends": len(r.iterations),
                        "largest_true_deg": float(np.max([it.true_deg for it in r.iterations])),
                        "critical_gain": lim.critical_gain, "slope_at_target": lim.slope_at_target})
    return out
