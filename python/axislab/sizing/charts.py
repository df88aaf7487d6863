"""The charts of ch. 2 of ``Pasch (1984)`` (Figs 2-12), as matplotlib figures without pyplot.

Every function returns a :class:`matplotlib.figure.Figure` from :func:`axislab.plot.figure`; write it
with :func:`axislab.plot.save`. The curves come from the formulas of :mod:`axislab.sizing` (each chart
names its equations); Fig 3 and Fig 12 place a catalogue's motors for a given mass (and distance).
"""

from __future__ import annotations

import numpy as np

from axislab import plot
from axislab.sizing import hybrid_motor as hm
from axislab.sizing import losses, ratio, requirements
from axislab.sizing import velocity_limited as vl
from axislab.sizing.spec import G

__all__ = ["fig2_acceleration", "fig3_catalogue", "fig4_transmission_inertia", "fig5_payload",
           "fig6_generalised_impedance", "fig7_requirements", "fig8_fixed_ratio", "fig10_ratio_vs_distance",
           "fig11_time_vs_distance", "fig12_velocity_limited", "hybrid_references", "ratio_choice_chart",
           "size_figures"]

_RSTAR = np.geomspace(0.1, 10, 400)


def _axes(fig, xlabel, ylabel, title, logx=False, logy=False):
    ax = fig.add_subplot()
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    if logx:
        ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)
    return ax


def fig2_acceleration(marks=None):
    """Fig 2: ``a* = 2/(r* + 1/r*)`` against ``r*`` (eqs 3-5), with optional marked points.

    Parameters
    ----------
    marks : sequence of (str, float), optional
        ``(label, r*)`` points to mark on the curve.

    Examples
    --------
    >>> fig = fig2_acceleration([("lead 20 mm", 1.17)])
    >>> len(fig.axes[0].lines)
    2
    """
    fig = plot.figure()
    ax = _axes(fig, "r* = r / r'", "a* = a / a_max", "Fig 2: acceleration against ratio (eqs 3-5)", logx=True)
    ax.plot(_RSTAR, ratio.dimensionless_acceleration(_RSTAR), color="C0")
    lo, hi = ratio.ratio_band(0.95)
    ax.axvspan(lo, hi, color="C0", alpha=0.08, label=f"a* >= 0.95: {lo:.3f} <= r* <= {hi:.3f}")
    # Marks are often close together near r* = 1: numbered points with the names in the legend.
    for k, (label, x) in enumerate(marks or (), start=1):
        y = ratio.dimensionless_acceleration(x)
        ax.plot([x], [y], "o", color=f"C{(k % 9) + 1}", label=f"{k}: {label} (r* = {x:.2f})")
        ax.annotate(str(k), (x, y), textcoords="offset points", xytext=(3, 4 + 7 * (k % 3)), fontsize=7)
    if marks:
        ax.legend(fontsize=6, loc="lower center")
    ax.set_ylim(0, 1.12)
    return fig


def ratio_choice_chart(results, n=8):
    """``a*`` against ``r*`` with the ratio chosen for each of the first ``n`` ranked motors marked.

    Examples
    --------
    >>> from axislab.sizing import load_catalogue, rank_motors, SizingSpec, Load, Move
    >>> res = rank_motors(load_catalogue(), SizingSpec(Load(27.2), Move(0.5, acceleration=24.5, speed=2.0)))
    >>> len(ratio_choice_chart(res, 3).axes[0].lines)  # the curve and three marks
    4
    """
    marks = [(r.motor.name + (f", {r.option.label}" if r.option else ""), r.r_star) for r in results[:n]]
    fig = fig2_acceleration(marks)
    fig.axes[0].set_title("Chosen ratios on Fig 2 (a* against r*)")
    return fig


def fig3_catalogue(catalogue, mass, accelerations_g=(0.5, 1, 2, 3, 5, 10, 20), *, top_speeds=None,
                   w_max=None, highlight=(), references=()):
    """Fig 3: motors on the inertia-torque plane with lines of constant acceleration for ``mass`` (eq 6).

    At the optimal ratio ``T = 2 a sqrt(M) sqrt(J)``: straight lines of slope 1/2 on log axes, one
    per acceleration. With ``top_speeds`` [m/s] and ``w_max`` [rad/s], vertical lines of eq 7,
    ``J = M (V/w_max)²``: the inertia needed to reach ``V`` at ``r'``.

    Parameters
    ----------
    catalogue : iterable of Motor
    mass : float
        Moving mass [kg].
    accelerations_g : sequence of float
        Accelerations of the lines [g].
    top_speeds : sequence of float, optional
        Load speeds [m/s] for eq 7's lines (needs ``w_max``).
    w_max : float, optional
        Motor speed for eq 7's lines [rad/s].
    highlight : sequence of str
        Motor names to label.
    references : sequence of (str, float, float)
        ``(label, J, T)`` points that are not motors, drawn as crosses (section 3.1 compares the
        particle brake's ``T/sqrt(J)`` with the motors': :func:`hybrid_references`).

    Examples
    --------
    >>> from axislab.sizing import load_catalogue
    >>> fig = fig3_catalogue(load_catalogue(), 27.2, top_speeds=[1, 2], w_max=628.3)
    >>> fig.axes[0].get_xscale(), fig.axes[0].get_yscale()
    ('log', 'log')
    """
    motors = list(catalogue)
    fig = plot.figure(8, 5.5)
    ax = _axes(fig, "rotor inertia J [kg·m²]", "peak torque T [N·m]",
               f"Fig 3: motors at the optimal ratio, M = {mass:.4g} kg (eq 6)", logx=True, logy=True)
    J = np.array([m.rotor_inertia for m in motors])
    T = np.array([m.peak_torque for m in motors])
    fams = sorted({m.family for m in motors})
    for k, fam in enumerate(fams):
        sel = np.array([m.family == fam for m in motors])
        ax.plot(J[sel], T[sel], "o", color=f"C{k % 10}", label=fam or "(no family)", ms=5)
    for label, Jr, Tr in references:
        ax.plot([Jr], [Tr], "x", color="k", ms=6)
        ax.annotate(label, (Jr, Tr), fontsize=7, xytext=(4, -9), textcoords="offset points")
    Jall = np.concatenate([J, [r[1] for r in references]])
    lo, hi = Jall.min() / 3, Jall.max() * 3
    Jl = np.geomspace(lo, hi, 50)
    for g in accelerations_g:
        Tl = 2 * g * G * np.sqrt(mass) * np.sqrt(Jl)
        ax.plot(Jl, Tl, "-", color="0.6", lw=0.8)
        ax.annotate(f"{g:g} g", (Jl[-1], Tl[-1]), fontsize=7, color="0.4", xytext=(2, 0),
                    textcoords="offset points")
    if top_speeds and w_max:
        for V in top_speeds:
            Jv = mass * (V / w_max) ** 2
            ax.axvline(Jv, color="0.5", ls="--", lw=0.8)
            ax.annotate(f"{V:g} m/s at {w_max * 60 / (2 * np.pi):.0f} rpm (eq 7)", (Jv, T.min()), rotation=90,
                        fontsize=7, color="0.4", xytext=(2, 2), textcoords="offset points")
    for m in motors:
        if m.name in highlight:
            # The air motor alone sits at half the hybrid's inertia with the same torque: label it on its left.
            left = m.family == hm.AIR_MOTOR_FAMILY
            ax.annotate(m.name, (m.rotor_inertia, m.peak_torque), fontsize=7, xytext=(-4 if left else 4, 4),
                        textcoords="offset points", ha="right" if left else "left")
    ax.set_xlim(lo, hi)
    ax.legend(fontsize=6, loc="upper left")
    return fig


def fig4_transmission_inertia():
    """Fig 4: ``2 a_max sqrt(M J_m)/T = 1/sqrt(1 + J_s/J_m)`` against ``J_s/J_m`` (eq 9).

    Examples
    --------
    >>> fig4_transmission_inertia().axes[0].get_xlabel()
    'J_s / J_m'
    """
    fig = plot.figure()
    ax = _axes(fig, "J_s / J_m", "2 a_max sqrt(M J_m) / T", "Fig 4: transmission inertia (eq 9)")
    x = np.linspace(0, 3, 200)
    ax.plot(x, ratio.transmission_inertia_factor(x))
    ax.set_ylim(0, 1.05)
    return fig


def fig5_payload(mass_ratios=(0.0, 0.25, 0.5, 1.0, 2.0, 4.0)):
    """Fig 5: ``a/a_max,c`` against ``r*`` for payloads ``M_p/M_c``, with the locus of the peaks.

    Examples
    --------
    >>> len(fig5_payload((0, 1)).axes[0].lines)
    3
    """
    fig = plot.figure()
    ax = _axes(fig, "r* (against the unloaded optimum sqrt(J/M_c))", "a / a_max (unloaded)",
               "Fig 5: payload M_p on a carriage M_c", logx=True)
    for mu in mass_ratios:
        ax.plot(_RSTAR, ratio.payload_acceleration(_RSTAR, mu), label=f"M_p/M_c = {mu:g}")
    mus = np.linspace(0, max(mass_ratios) * 1.2 + 0.1, 100)
    px, py = ratio.payload_peak(mus)
    ax.plot(px, py, "k--", lw=0.8, label="peaks")
    ax.legend(fontsize=7)
    ax.set_ylim(0, 1.05)
    return fig


def fig6_generalised_impedance():
    """Fig 6: ``a*`` of eq 14 for the four cases of the table (:data:`~axislab.sizing.FIG6_CASES`).

    Examples
    --------
    >>> len(fig6_generalised_impedance().axes[0].lines)
    4
    """
    fig = plot.figure()
    ax = _axes(fig, "r*", "a*", "Fig 6: static and viscous loads (eq 14)", logx=True)
    x = np.geomspace(0.2, 5, 300)
    for k, (A, B, C) in losses.FIG6_CASES.items():
        ax.plot(x, losses.generalised_acceleration(x, A, B, C), label=f"case {k}: Ā={A}, B̄={B}, C̄={C}")
    ax.legend(fontsize=7)
    ax.set_ylim(0, 1.05)
    return fig


def fig7_requirements():
    """Fig 7: ``T*``, ``w*``, ``Hp*``, ``P*`` against ``r*`` (eqs 17-19, closed forms derived).

    Examples
    --------
    >>> [ln.get_label() for ln in fig7_requirements().axes[0].lines]
    ['T*', 'w*', 'Hp*', 'P*']
    """
    fig = plot.figure()
    ax = _axes(fig, "r*", "relative to the value at r*=1", "Fig 7: motor requirements (eqs 17-19)",
               logx=True, logy=True)
    x = np.geomspace(0.2, 5, 300)
    m = requirements.motor_requirements(x)
    for y, name in ((m.T_star, "T*"), (m.w_star, "w*"), (m.Hp_star, "Hp*"), (m.P_star, "P*")):
        ax.plot(x, y, label=name)
    ax.legend(fontsize=7)
    return fig


def fig8_fixed_ratio(r, mass, J_s=0.0, accelerations_g=(1, 2, 3, 5), catalogue=None):
    """Fig 8: torque against rotor inertia for a fixed ratio ``r`` (eq 20), with optional motors.

    Examples
    --------
    >>> len(fig8_fixed_ratio(0.003, 27.2, accelerations_g=(1, 2)).axes[0].lines)
    2
    """
    fig = plot.figure()
    ax = _axes(fig, "rotor inertia J_m [kg·m²]", "torque T [N·m]",
               f"Fig 8: fixed ratio r = {r * 1e3:.3g} mm/rad, M = {mass:.4g} kg (eq 20)")
    motors = list(catalogue) if catalogue is not None else []
    jmax = max([m.rotor_inertia for m in motors], default=mass * r * r * 4)
    Jm = np.linspace(0, jmax * 1.1, 50)
    for g in accelerations_g:
        ax.plot(Jm, requirements.torque_for_fixed_ratio(g * G, Jm, r, mass, J_s), label=f"{g:g} g")
    if motors:
        ax.plot([m.rotor_inertia for m in motors], [m.peak_torque for m in motors], "k.", ms=4)
    ax.legend(fontsize=7)
    return fig


def fig10_ratio_vs_distance():
    """Fig 10: ``r_opt/r' = (d*)^{1/3}`` for ``d* >= 1``, else 1 (eq 25).

    Examples
    --------
    >>> fig10_ratio_vs_distance().axes[0].get_xscale()
    'log'
    """
    fig = plot.figure()
    ax = _axes(fig, "d* = d / d_m", "r_opt / r'", "Fig 10: optimal ratio against distance (eq 25)",
               logx=True)
    d = np.geomspace(0.1, 1000, 300)
    ax.plot(d, vl.optimal_ratio_star_for_distance(d))
    return fig


def fig11_time_vs_distance(r_stars=(0.5, 1.0, 2.0, 4.0)):
    """Fig 11: ``t*`` against ``d*`` for fixed ratios ``r*``, and at the optimum (eqs 21, 26, 27).

    Examples
    --------
    >>> len(fig11_time_vs_distance((1, 2)).axes[0].lines)
    3
    """
    fig = plot.figure()
    ax = _axes(fig, "d* = d / d_m", "t* = t / (J w_max / T)", "Fig 11: move time against distance (eq 26)",
               logx=True, logy=True)
    d = np.geomspace(0.1, 1000, 300)
    for x in r_stars:
        ax.plot(d, vl.dimensionless_move_time(d, x), label=f"r* = {x:g}")
    ropt = vl.optimal_ratio_star_for_distance(d)
    ax.plot(d, vl.dimensionless_move_time(d, ropt), "k--", lw=0.8, label="r* = r_opt/r' (eq 25)")
    ax.legend(fontsize=7)
    return fig


def fig12_velocity_limited(catalogue, mass, distance, times=None, highlight=()):
    """Fig 12: ``J w_max/T`` against ``(T w_max)^{-1/3}`` with lines of equal move time (eq 27).

    A motor's move time at ``r_opt`` is the ordinate intercept of the line of slope
    ``-3 (M d²/4)^{1/3}`` through it. Motors above the line ``J w_max/T = (M d²/4)^{1/3} (T w_max)^{-1/3}``
    (shaded) have ``d* < 1`` and never reach top speed: eq 27 does not hold for them.

    Parameters
    ----------
    catalogue : iterable of Motor
    mass, distance : float
        [kg], [m].
    times : sequence of float, optional
        Move times of the lines [s]; default: spread over the motors'.
    highlight : sequence of str
        Motor names to label.

    Examples
    --------
    >>> from axislab.sizing import load_catalogue
    >>> fig = fig12_velocity_limited(load_catalogue(), 27.2, 0.5)
    >>> fig.axes[0].get_xlabel()
    '(T w_max)^(-1/3) [(N·m·rad/s)^(-1/3)]'
    """
    motors = list(catalogue)
    fig = plot.figure(8, 5.5)
    ax = _axes(fig, "(T w_max)^(-1/3) [(N·m·rad/s)^(-1/3)]", "J w_max / T [s]",
               f"Fig 12: speed-limited moves, M = {mass:.4g} kg, d = {distance:g} m (eq 27)")
    T = np.array([m.peak_torque for m in motors])
    w = np.array([m.max_speed for m in motors])
    J = np.array([m.rotor_inertia for m in motors])
    x, y = np.cbrt(1 / (T * w)), J * w / T
    k = np.cbrt(mass * distance ** 2 / 4)
    # One colour per family, in Fig 3's order, so that a motor has the same colour on both charts.
    for i, fam in enumerate(sorted({m.family for m in motors})):
        sel = np.array([m.family == fam for m in motors])
        ax.plot(x[sel], y[sel], "o", ms=4, color=f"C{i % 10}", label=fam or "(no family)")
    t_all = y + 3 * k * x
    if times is None:
        times = np.round(np.linspace(t_all.min(), t_all.max(), 5), 3)
    xl = np.linspace(0, x.max() * 1.1, 50)
    ymax = max(y.max() * 1.2, 1e-12)
    for t in times:
        ax.plot(xl, t - 3 * k * xl, color="0.6", lw=0.8)
        # Label each line where it enters the plotted box (its intercept is often off the top), upright:
        # steep lines enter close together and level labels ran into one another.
        x0 = max(0.0, (t - ymax) / (3 * k))
        ax.annotate(f"t = {t:g} s", (x0, min(t, ymax)), fontsize=7, color="0.4", xytext=(2, -3),
                    textcoords="offset points", rotation=90, ha="left", va="top")
    ax.plot(xl, k * xl, "k--", lw=0.8, label="d* = 1")
    ax.fill_between(xl, k * xl, ymax, color="C3", alpha=0.08, label="d* < 1 (top speed not reached)")
    for m, xi, yi in zip(motors, x, y):
        if m.name in highlight:
            ax.annotate(m.name, (xi, yi), fontsize=7, xytext=(4, 4), textcoords="offset points")
    ax.set_xlim(0, xl[-1])
    ax.set_ylim(0, ymax)
    ax.legend(fontsize=6)
    return fig


def hybrid_references():
    """The particle brake of Pasch (1984) as Fig 3 points ``(label, J, T)``, one per reading.

    The brake is no motor (it only takes torque away), so it is not in the catalogue; section 3.1
    compares its ``T/sqrt(J)`` with the motors'. Its disc is half the shaft's inertia
    (``J = 2 J_motor``); its torque is 13.78 N·m (model) or 23.05 N·m (``K_b``):
    :func:`axislab.sizing.hybrid_motor.brake_torque`.

    Examples
    --------
    >>> [(label, round(T, 2)) for label, J, T in hybrid_references()]
    [('Pasch 1984 brake (model constants)', 13.78), ('Pasch 1984 brake (K_b reading)', 23.05)]
    """
    return [(f"Pasch 1984 brake ({'model constants' if r == 'model' else 'K_b reading'})", hm.SHAFT_INERTIA / 2,
             hm.brake_torque(r)) for r in hm.READINGS]


def size_figures(scenario, results, highlight=5):
    """The figures of ``axislab size --out``: Fig 3 and Fig 12 for the scenario's load, and the ratio choice.

    ``fig3-catalogue``: the catalogue on Fig 3 with lines of constant acceleration for the scenario's
    mass and eq 7's line for its top speed at the best motor's speed limit; ``fig12-velocity-limited``:
    Fig 12 for its mass and distance; ``ratio-choice``: Fig 2 with the first eight motors' chosen ``r*``
    (:func:`ratio_choice_chart`). The first ``highlight`` motors are labelled.

    Parameters
    ----------
    scenario : SizingScenario
        From :func:`axislab.sizing.scenario.read`.
    results : list of MotorResult
        Ranked, best first (:func:`~axislab.sizing.rank_motors`).
    highlight : int
        How many of the first motors to label.

    Returns
    -------
    dict
        ``{name: Figure}``.

    Examples
    --------
    >>> from axislab.sizing import rank_motors, scenario as sc
    >>> s = sc.parse({"load": {"mass": "60 lb"}, "move": {"distance": "0.5 m", "time": "0.3 s"}})
    >>> sorted(size_figures(s, rank_motors(s.catalogue, s.spec, s.options)))
    ['fig12-velocity-limited', 'fig3-catalogue', 'ratio-choice']
    """
    sp = scenario.spec
    top = [r.motor.name for r in results[:highlight]]
    # The thesis's own actuator is always labelled when the catalogue has it (section 3.2's claim).
    top += [m.name for m in scenario.catalogue if m.family in (hm.HYBRID_FAMILY, hm.AIR_MOTOR_FAMILY)
            and m.name not in top]
    refs = hybrid_references() if any(m.family == hm.HYBRID_FAMILY for m in scenario.catalogue) else ()
    speeds = [sp.move.speed] if sp.move.speed else None
    w = results[0].motor.max_speed if results else None
    return {
        "fig3-catalogue": fig3_catalogue(scenario.catalogue, sp.load.mass, top_speeds=speeds, w_max=w, highlight=top,
                                         references=refs),
        "fig12-velocity-limited": fig12_velocity_limited(scenario.catalogue, sp.load.mass, sp.move.distance,
                                                         highlight=top),
        "ratio-choice": ratio_choice_chart(results),
    }
