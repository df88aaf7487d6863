"""Figures of a :class:`~axislab.design.loop_shape.LoopDesign`: Bode plot with margins, step response.

Oei (1996) ch. 3 reads every design from these two plots (Figs 3.2-3.8). No pyplot: the
figures come from :func:`axislab.plot.figure`.
"""

import math

import control
import numpy as np

from axislab import plot
from axislab.design._loop_input import grid
from axislab.design.step_metrics import display_times, is_stable


def bode_figure(design, omega=None):
    """Bode plot of ``design.plant`` (dotted) and ``design.loop``, crossover and margins annotated.

    Examples
    --------
    >>> import control
    >>> from axislab.design.loop_shape import evaluate
    >>> fig = bode_figure(evaluate(control.tf([1], [1, 2, 1]), 4.0, kind="proportional"))
    >>> [t.get_text() for t in fig.axes[1].texts]
    ['', 'PM = 60.0°']
    """
    w = grid(design.loop, design.crossover, decades=1) if omega is None else np.asarray(omega, float)
    fig = plot.figure(7.0, 6.0)
    ax_m, ax_p = fig.subplots(2, 1, sharex=True)
    for sys, label, style in ((design.plant, "plant P", ":"), (design.loop, "loop L = C P", "-")):
        r = sys(1j * w)
        ax_m.semilogx(w, 20 * np.log10(np.abs(r)), style, label=label)
        ax_p.semilogx(w, np.degrees(np.unwrap(np.angle(r))), style, label=label)
    ax_m.axhline(0.0, color="0.5", lw=0.8)
    wc, pm = design.crossover, design.phase_margin_deg
    if math.isfinite(wc) and math.isfinite(pm):
        # The phase at wc on the plotted (unwrapped) branch; -180° is then pm below it on that branch.
        phc = float(np.interp(np.log(wc), np.log(w), np.degrees(np.unwrap(np.angle(design.loop(1j * w))))))
        for ax in (ax_m, ax_p):
            ax.axvline(wc, color="C3", lw=0.8, ls="--")
        ax_p.axhline(phc - pm, color="0.5", lw=0.8)
        ax_p.annotate("", xy=(wc, phc), xytext=(wc, phc - pm), arrowprops={"arrowstyle": "<->", "color": "C3"})
        ax_p.annotate(f"PM = {pm:.1f}°", (wc, phc - pm / 2), xytext=(6, 0), textcoords="offset points",
                      color="C3", va="center", bbox={"fc": "white", "ec": "none", "alpha": 0.8})
        ax_m.annotate(f"ωc = {wc:.3g} rad/s", (wc, 0.0), xytext=(6, 6), textcoords="offset points", color="C3")
    if math.isfinite(design.gain_margin) and math.isfinite(design.phase_crossover):
        ax_m.axvline(design.phase_crossover, color="C2", lw=0.8, ls="--")
        ax_m.annotate(f"GM = {20 * math.log10(design.gain_margin):.1f} dB", (design.phase_crossover, 0.0),
                      xytext=(6, -14), textcoords="offset points", color="C2")
    ax_m.set_ylabel("magnitude [dB]")
    ax_p.set_ylabel("phase [deg]")
    ax_p.set_xlabel("ω [rad/s]")
    ax_m.legend(loc="best")
    ax_m.set_title(f"{design.kind} design" + ("" if design.feasible else " (infeasible)"))
    return fig


def step_figure(design):
    """Closed-loop unit-step response of ``design`` with the ±2 % band and the settling time.

    Examples
    --------
    >>> import control
    >>> from axislab.design.loop_shape import evaluate
    >>> fig = step_figure(evaluate(control.tf([1], [1, 2, 1]), 4.0, kind="proportional"))
    >>> fig.axes[0].get_ylabel()
    'output (unit step)'
    """
    T = design.closed_loop
    if is_stable(T):
        t = display_times(T, design.step.settling_time, design.crossover)
    else:  # long enough to show the divergence, short enough to stay finite
        t = np.linspace(0.0, 5.0 / max(1e-3, float(np.max(T.poles().real))), 2000)
    y = np.squeeze(control.step_response(T, timepts=t).outputs)
    fig = plot.figure()
    ax = fig.subplots()
    ax.plot(t, y, label="y(t)")
    final = 1.0 - design.step.steady_state_error
    if math.isfinite(final):
        ax.axhspan(final * 0.98, final * 1.02, color="0.9", label="±2 % band")
        ax.axhline(final, color="0.5", lw=0.8)
        if math.isfinite(design.step.settling_time):
            ax.axvline(design.step.settling_time, color="C3", lw=0.8, ls="--",
                       label=f"settling {design.step.settling_time:.3g} s")
        ax.set_title(f"{design.kind}: rise {design.step.rise_time:.3g} s, "
                     f"overshoot {design.step.overshoot_percent:.1f} %")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("output (unit step)")
    ax.legend(loc="best")
    return fig
