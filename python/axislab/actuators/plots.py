"""The actuator's figures: a run's response, a study's family of responses, the operating region.

Every function returns a Figure from :func:`axislab.plot.figure` (registered with pyplot only when
pyplot is in use); the results' ``figures()`` call them.
"""

from __future__ import annotations

import numpy as np

from axislab import plot

__all__ = ["run_figure", "study_figure", "operating_region_figure"]


def run_figure(run):
    """Position and set point, speed, brake current and D/A output of an :class:`ActuatorRun` against time.

    Examples
    --------
    >>> from axislab.actuators import HybridActuator, DigitalController, simulate
    >>> fig = run_figure(simulate(HybridActuator.pasch(), DigitalController(hold_band=3), [50.0] * 50))
    >>> len(fig.axes)
    4
    """
    fig = plot.figure(7.0, 7.0)
    axes = fig.subplots(4, 1, sharex=True)
    axes[0].plot(run.time, run.position, label="position")
    axes[0].step(run.sample_time, run.reference, where="post", ls=":", color="0.4", label="set point")
    axes[0].set_ylabel("counts")
    label = run.name if run.model in run.name else f"{run.name} ({run.model} model)"
    axes[0].set_title(f"{label}: {run.status}")
    axes[0].legend(fontsize=8)
    axes[1].plot(run.time, run.speed)
    axes[1].set_ylabel("speed [rad/s]")
    axes[2].plot(run.time, run.coil_current)
    axes[2].set_ylabel("brake [A]")
    axes[3].step(run.sample_time, run.dac, where="post")
    axes[3].set_ylabel("D/A")
    axes[3].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    return fig


def study_figure(study):
    """Each member's response of an :class:`ActuatorStudy` normalised to its step and offset vertically
    (like the thesis's cubes); a linear reference, where there is one, dotted.

    Examples
    --------
    >>> from axislab.actuators import studies
    >>> fig = study_figure(studies.sample_period_study((2e-3, 4e-3), duration=0.1))
    >>> len(fig.axes[0].lines)
    2
    """
    fig = plot.figure(7.0, 6.5)
    ax = fig.add_subplot()
    for i, (row, run) in enumerate(zip(study.rows, study.runs)):
        size = row.get("size_counts") or 50.0
        off = 0.4 * i
        ax.plot(run.time, run.position / size + off, lw=1)
        if study.references:
            ref = study.references[i]
            ax.plot(ref.time, ref.position / size + off, ":", lw=0.8, color="0.4")
        if len(run.time):
            # Beside the trace's end, not at the step's height: a run that returns (the dwell study's
            # opposite move) or stops short ends elsewhere, and its label would float off the axes.
            end = run.position[-1] / size + off
            ax.text(run.time[-1], end if np.isfinite(end) else off + 1.0, f" {row['member']}", fontsize=7,
                    va="center")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("position / step (offset per member)")
    ax.set_title(study.title)
    ax.grid(True, alpha=0.3)
    return fig


def operating_region_figure(actuator):
    """Figs 24-25 of Pasch (1984): the net torque range against speed with the air on in the + direction,
    beside the region of a voltage-controlled DC motor of the same stall torque and no-load speed.

    Examples
    --------
    >>> from axislab.actuators import HybridActuator
    >>> operating_region_figure(HybridActuator.pasch()).axes[0].get_xlabel()
    'speed [rad/s]'
    """
    fig = plot.figure(7.0, 4.5)
    ax = fig.add_subplot()
    w0 = actuator.motor.no_load_speed()
    w = np.linspace(-0.3, 1.05, 600) * w0
    low, high = actuator.operating_region(w)
    ax.fill_between(w, low, high, alpha=0.3, label="hybrid, air on (+) (Fig 24)")
    ax.plot(w, actuator.motor.torque(np.maximum(w, 0)), label="air motor")
    # Fig 25 beside it: a DC motor of the same stall torque and no-load speed, between ±V1, and its
    # corners cut by the current limit |T| <= T_stall (section 4.1).
    dlow, dhigh = actuator.dc_motor_region(w)
    ax.plot(w, dhigh, "--", color="C3", lw=1, label="DC motor at ±V1 (Fig 25)")
    ax.plot(w, dlow, "--", color="C3", lw=1)
    clow, chigh = actuator.dc_motor_region(w, current_limited=True)
    ax.fill_between(w, clow, chigh, facecolor="none", edgecolor="C3", hatch="//", lw=0,
                    label="DC motor, current-limited")
    ax.axvline(0, color="0.3", lw=0.8)
    ax.axhline(0, color="0.3", lw=0.8)
    ax.set_xlabel("speed [rad/s]")
    ax.set_ylabel("net torque [N·m]")
    ax.set_title("Hybrid actuator against a DC motor (Pasch 1984, Figs 24-25)")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    return fig
