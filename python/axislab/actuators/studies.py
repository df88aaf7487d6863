"""The thesis's simulations of the hybrid actuator, run in the core (Pasch 1984, ch. 5-6).

- :func:`border_study`: step responses along the no-velocity-reversal border (Figs 34-35) or the
  three-real-root border (Figs 37-38), with and without the non-linearities, and how far each point's
  non-linear response departs from its linear one (Pasch: "the simulation corresponding to A, B = 3 is
  least sensitive to these non-linearities").
- :func:`sample_period_study`: the linear loop with difference equations at 1-4 ms (Fig 39).
- :func:`step_size_study`: steps of 50-6400 counts on the linear loop with the D/A's saturation (Fig 40),
  and the first size at which saturation produces overshoot.
- :func:`disturbance_study`: steady error from disturbance torques, from a brake offset that is off, and
  against step size, with the hold mode (Figs 44-46).

"Linear" is :meth:`HybridActuator.linear` with exact encoder and D/A (its response matches the ideal
eq 48 loop); "non-linear" is the full actuator: the motor curve of Fig 13, the brake's saturation and
optional hysteresis, stiction at rest, the diode, the valve's delay, whole encoder counts and D/A steps,
and the hold band.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from axislab import plot
from axislab.actuators.controller import DigitalController
from axislab.actuators.hybrid import HybridActuator
from axislab.actuators.run import simulate
from axislab.design import third_order
from axislab.exceptions import InputError


@dataclasses.dataclass(frozen=True)
class Study:
    """A family of runs with one row of results per member."""

    title: str
    rows: tuple
    runs: tuple
    references: tuple = ()

    def table(self):
        """The rows as dicts."""
        return [dict(r) for r in self.rows]

    def plot(self, key="member"):
        """Each member's response normalised to its step and offset vertically (like the thesis's cubes);
        a linear reference, where there is one, dotted."""
        fig = plot.figure(7.0, 6.5)
        ax = fig.add_subplot()
        for i, (row, run) in enumerate(zip(self.rows, self.runs)):
            size = row.get("size", 50.0)
            off = 0.4 * i
            ax.plot(run.time, run.position / size + off, lw=1)
            if self.references:
                ref = self.references[i]
                ax.plot(ref.time, ref.position / size + off, ":", lw=0.8, color="0.4")
            ax.text(run.time[-1], off + 1.0, f" {row[key]}", fontsize=7, va="center")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("position / step (offset per member)")
        ax.set_title(self.title)
        ax.grid(True, alpha=0.3)
        return fig


def _steps(size, duration, period):
    return np.full(max(2, int(round(duration / period))), float(size))


def _border_points(border, n):
    if border == "no_reversal":
        return [(r.A, r.B) for r in third_order.border_table_no_reversal(n)]
    if border == "three_real":
        return [(r.A, r.B) for r in third_order.border_table_three_real(n)]
    raise InputError("border", border, "'no_reversal' or 'three_real'")


def border_study(border="no_reversal", *, actuator=None, n=20, size=50.0, duration=0.3, hold_band=3.0):
    """Linear and non-linear step responses at each border point of Fig 33 or Fig 36.

    Each row has the point, the linear response's settling time and overshoot, the non-linear
    response's overshoot, final error and velocity reversal, and ``rms_difference``: the RMS of
    (non-linear − linear) over the run divided by the step — the sensitivity to the non-linearities.

    Examples
    --------
    >>> s = border_study("three_real", n=3, duration=0.2)
    >>> [round(r["A"], 3) for r in s.rows]
    [3.0, 7.019, 10.299]
    """
    actuator = actuator or HybridActuator.pasch()
    lin_act = actuator.linear()
    rows, runs, refs = [], [], []
    for A, B in _border_points(border, n):
        ctrl = DigitalController(A=A, B=B)
        ref = _steps(size, duration, ctrl.period)
        lin = simulate(lin_act, dataclasses.replace(ctrl, quantize=False), ref)
        nl = simulate(actuator, dataclasses.replace(ctrl, hold_band=hold_band), ref)
        li, ni = lin.step_info(size), nl.step_info(size)
        rows.append({"member": f"A={A:.2f}", "A": A, "B": B, "size": size,
                     "linear_settling_time": li["settling_time"], "linear_overshoot_percent": li["overshoot_percent"],
                     "overshoot_percent": ni["overshoot_percent"], "final_error": float(size - nl.position[-1]),
                     "velocity_reverses": nl.velocity_reverses(), "status": nl.status,
                     "rms_difference": float(np.sqrt(np.mean((nl.position - lin.position) ** 2)) / size)})
        runs.append(nl)
        refs.append(lin)
    name = "no-velocity-reversal border (Figs 34-35)" if border == "no_reversal" else \
        "three-real-root border (Figs 37-38)"
    return Study(name, tuple(rows), tuple(runs), tuple(refs))


def least_sensitive(study):
    """The row of a :func:`border_study` whose non-linear response departs least from its linear one."""
    return min(study.rows, key=lambda r: r["rms_difference"])


def sample_period_study(periods=(1e-3, 1.5e-3, 2e-3, 2.5e-3, 3e-3, 3.5e-3, 4e-3), *, actuator=None, A=3.0,
                        B=3.0, size=50.0, duration=0.3):
    """Fig 39: the linear loop with difference equations at each sample period."""
    actuator = (actuator or HybridActuator.pasch()).linear()
    rows, runs = [], []
    for T in periods:
        ctrl = DigitalController(A=A, B=B, period=T, quantize=False)
        run = simulate(actuator, ctrl, _steps(size, duration, T), substeps=max(4, int(round(T / 1e-4))))
        info = run.step_info(size)
        rows.append({"member": f"T={T * 1e3:g} ms", "period": T, "size": size, **info,
                     "velocity_reverses": run.velocity_reverses()})
        runs.append(run)
    return Study(f"sample period, A={A:g}, B={B:g} (Fig 39)", tuple(rows), tuple(runs))


def step_size_study(sizes=(50, 100, 200, 400, 800, 1600, 3200, 6400), *, actuator=None, A=3.0, B=3.0,
                    duration=0.5, tolerance_percent=0.5):
    """Fig 40: steps on the linear loop whose only non-linearity is the D/A's 0..255 range.

    Returns the study and the smallest step [counts] at which the overshoot first exceeds
    ``tolerance_percent`` (found by bisection between the sizes), or ``None`` if none does.
    """
    act = (actuator or HybridActuator.pasch()).linear()
    ctrl = DigitalController(A=A, B=B, quantize=False)

    def run(size):
        return simulate(act, ctrl, _steps(size, duration, ctrl.period))

    rows, runs, first = [], [], None
    previous = None
    for size in sizes:
        r = run(float(size))
        info = r.step_info(float(size))
        over = info["overshoot_percent"] > tolerance_percent or r.velocity_reverses()
        rows.append({"member": f"{size:g} counts", "size": float(size), **info,
                     "velocity_reverses": r.velocity_reverses(), "dac_saturated_fraction": r.dac_saturated()})
        runs.append(r)
        if over and first is None:
            lo, hi = (previous or 0.0), float(size)
            for _ in range(20):
                mid = 0.5 * (lo + hi)
                m = run(mid)
                if m.step_info(mid)["overshoot_percent"] > tolerance_percent or m.velocity_reverses():
                    hi = mid
                else:
                    lo = mid
            first = hi
        previous = float(size)
    return Study(f"step size with D/A saturation, A={A:g}, B={B:g} (Fig 40)", tuple(rows), tuple(runs)), first


def disturbance_study(*, actuator=None, torques=(0.0, 0.05, 0.1, 0.2, 0.4), offsets=(-0.1, -0.05, 0.0, 0.05),
                      sizes=(50, 100, 200, 400, 800), hold_band=3.0, duration=0.5):
    """Figs 44-46: the non-linear actuator's final error [counts] against a constant disturbance
    torque [N·m], against the brake offset's error (relative), and against step size.

    Returns a dict of three :class:`Study` objects: ``torque``, ``offset`` and ``size``.
    """
    act = actuator or HybridActuator.pasch()
    ctrl = DigitalController(hold_band=hold_band)
    out = {}
    for kind, values in (("torque", torques), ("offset", offsets), ("size", sizes)):
        rows, runs = [], []
        for v in values:
            size = float(v) if kind == "size" else 50.0
            ref = _steps(size, duration, ctrl.period)
            r = simulate(act, ctrl, ref, disturbance=v if kind == "torque" else 0.0,
                         offset_error=v if kind == "offset" else 0.0)
            rows.append({"member": f"{kind}={v:g}", kind: float(v), "size": size,
                         "final_error": float(size - r.position[-1]),
                         "overshoot_percent": r.step_info(size)["overshoot_percent"], "status": r.status})
            runs.append(r)
        out[kind] = Study(f"final error against {kind} (Figs 44-46)", tuple(rows), tuple(runs))
    return out
