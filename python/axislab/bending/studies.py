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
import math

import numpy as np
from scipy.optimize import brentq

from axislab.bending._checks import finite, positive
from axislab.bending import algorithms
from axislab.bending.arm import BenderArm
from axislab.bending.cell import BendingCell
from axislab.bending.material import Material, _angle
from axislab.bending.measure import ContinuityGauge
from axislab.exceptions import InputError
from axislab.results import Result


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


def _material(material):
    if not isinstance(material, Material):
        raise InputError("material", material, "an axislab.bending Material (e.g. MATERIALS['phosphor-bronze'])")
    return material


def _arm(arm):
    arm = BenderArm() if arm is None else arm
    if not isinstance(arm, BenderArm):
        raise InputError("arm", arm, "an axislab.bending BenderArm")
    return arm


def command_for(material, target):
    """The first-loading command [deg] whose unloaded angle is ``target`` (the exact overbend).

    Examples
    --------
    >>> from axislab.bending.material import MATERIALS
    >>> round(command_for(MATERIALS["phosphor-bronze"], 45.0), 2)
    73.75
    """
    material = _material(material)
    target = _angle("target", target)
    f = lambda c: material.unloaded_angle(c) - target  # noqa: E731
    hi = 179.0
    if f(hi) < 0:
        raise InputError("target", target, f"an angle {material.name} can be bent to below 179°")
    if f(target) >= 0:
        return target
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


#: The move shapes of :func:`move_study`: a label and the :class:`BenderArm` changes that make it.
MOVE_SHAPES = {
    "step (Fig 4.4)": dict(move_kind="step", shaper=None),
    "half-sine 1.375 Hz (Fig 4.7)": dict(move_kind="half_sine", shaper=None),
    "trapezoid (Fig 4.9)": dict(move_kind="trapezoid", shaper=None),
    "S-curve": dict(move_kind="s_curve", shaper=None),
    "trapezoid + ZV": dict(move_kind="trapezoid", shaper="zv"),
    "trapezoid + ZVD": dict(move_kind="trapezoid", shaper="zvd"),
    "trapezoid + EI": dict(move_kind="trapezoid", shaper="ei"),
}


def move_study(arm=None, distance=90.0, *, shapes=None, settle_time=1.0):
    """Each move shape on the arm (Oei 1996, Figs 4.3-4.9): rise, overshoot and steady-state error.

    Parameters
    ----------
    arm : BenderArm, optional
        The arm (its gains, period and mode); the shapes change its move and shaper.
    distance : float
        The move [deg], nonzero, at most 180 in magnitude.
    shapes : dict, optional
        A label → :class:`BenderArm` changes; by default :data:`MOVE_SHAPES`.
    settle_time : float
        Simulated after each move [s]; a second shows the step's ringing (Fig 4.4).

    Returns
    -------
    list of ArmMove
        One per shape, labelled (``m.to_dict()`` has the table's columns).

    Examples
    --------
    >>> moves = move_study(shapes={"trapezoid": dict(shaper=None)})
    >>> moves[0].name, round(moves[0].reach_time(), 2)
    ('trapezoid', 0.37)
    """
    arm = _arm(arm)
    distance = finite("distance", distance)
    if not 0 < abs(distance) <= 180:
        raise InputError("distance", distance, "a move of (0, 180] degrees in magnitude")
    shapes = MOVE_SHAPES if shapes is None else shapes
    if not isinstance(shapes, dict) or not shapes:
        raise InputError("shapes", shapes, "a non-empty dict of label → BenderArm changes")
    moves = []
    for label, change in shapes.items():
        if not isinstance(change, dict):
            raise InputError(f"shapes[{label!r}]", change, "a dict of BenderArm fields")
        try:
            shaped = dataclasses.replace(arm, settle_time=settle_time, **change)
        except TypeError as e:
            raise InputError(f"shapes[{label!r}]", change, f"BenderArm fields ({e})") from None
        moves.append(shaped.move(0.0, distance, label=str(label)))
    return moves


def low_gain_step(arm=None, distance=90.0):
    """Fig 4.3: a step under ``Kp = 6, Kd = 25000`` (the nearest integer to the thesis's 5.43; the PD
    zero at 0.99976). Fast rise, but without the integrator a large steady-state error.

    Returns
    -------
    ArmMove
        Labelled ``"Kp = 6 step (Fig 4.3)"``, 3 s of settling.
    """
    arm = dataclasses.replace(_arm(arm), kp=6, kd=25000, move_kind="step", shaper=None, settle_time=3.0)
    distance = finite("distance", distance)
    if not 0 < abs(distance) <= 180:
        raise InputError("distance", distance, "a move of (0, 180] degrees in magnitude")
    return arm.move(0.0, distance, label="Kp = 6 step (Fig 4.3)")


#: Most samples :func:`sinusoid_response` simulates.
MAX_SINUSOID_SAMPLES = 2_000_000


@dataclasses.dataclass(frozen=True, eq=False)
class SinusoidResponse(Result):
    """The arm driven by a sinusoid (Fig 4.6): its gain and phase lag over the last half of the run.

    Attributes
    ----------
    frequency : float
        [Hz].
    amplitude : float
        [deg].
    cycles : float
    gain : float
        Output over input amplitude.
    phase_lag : float
        [deg], positive when the arm lags.
    time, reference, angle : ndarray
        [s], [deg], [deg].
    status : str
        ``"ok"`` or ``"diverged"``.
    """

    frequency: float
    amplitude: float
    cycles: float
    gain: float
    phase_lag: float
    time: np.ndarray
    reference: np.ndarray
    angle: np.ndarray
    status: str = "ok"

    @property
    def name(self):
        """``"sinusoid-0.5hz"``."""
        return f"sinusoid-{self.frequency:g}hz"

    def to_dict(self):
        """``name``, ``status``, ``frequency_hz``, ``amplitude_deg``, ``cycles``, ``gain``, ``phase_lag_deg``."""
        return {"name": self.name, "status": self.status, "frequency_hz": self.frequency,
                "amplitude_deg": self.amplitude, "cycles": self.cycles, "gain": self.gain,
                "phase_lag_deg": self.phase_lag}

    def table(self):
        """One line."""
        return (f"Fig 4.6, {self.frequency:g} Hz sinusoid: gain {self.gain:.3f}, phase lag {self.phase_lag:.1f}°"
                + ("" if self.ok else f" ({self.status})"))

    def figures(self):
        """``{"response": Figure}``: the sinusoid and the arm against time."""
        from axislab import plot

        fig = plot.figure(7.0, 4.0)
        ax = fig.add_subplot()
        ax.plot(self.time, self.reference, ":", color="0.3", label="input")
        ax.plot(self.time, self.angle, lw=1, label="arm")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("angle [deg]")
        ax.set_title(f"{self.frequency:g} Hz: gain {self.gain:.3f}, lag {self.phase_lag:.1f}° (Fig 4.6)")
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
        return {"response": fig}

    def timeseries(self):
        """``time_s``, ``reference_deg``, ``angle_deg``."""
        return {"time_s": self.time, "reference_deg": self.reference, "angle_deg": self.angle}


def sinusoid_response(frequency, arm=None, amplitude=10.0, cycles=6):
    """Fig 4.6: the arm driven by a sinusoid of ``frequency`` Hz (below the card's Nyquist frequency).

    The gain and phase lag are those of the last half of the run, by a least-squares fit of the output
    to the input's sine and cosine.

    Returns
    -------
    SinusoidResponse

    Examples
    --------
    >>> r = sinusoid_response(0.5, cycles=20)
    >>> round(r.gain, 2), abs(r.phase_lag) < 1
    (1.0, True)
    """
    arm = _arm(arm)
    T = arm.period
    frequency = positive("frequency", frequency)
    if frequency >= 0.5 / T:
        raise InputError("frequency", frequency, f"a frequency below the card's Nyquist frequency {0.5 / T:g} Hz")
    amplitude = positive("amplitude", amplitude)
    if amplitude > 90:
        raise InputError("amplitude", amplitude, "an amplitude of at most 90 degrees")
    cycles = positive("cycles", cycles)
    n = cycles / frequency / T
    if n > MAX_SINUSOID_SAMPLES:
        raise InputError("cycles", cycles, f"a run of at most {MAX_SINUSOID_SAMPLES} samples (this one needs {n:.4g})")
    n = int(round(n))
    if n < 8:
        raise InputError("cycles", cycles, "a run of at least 8 samples")
    t = np.arange(n) * T
    ref = np.radians(amplitude) * np.sin(2 * math.pi * frequency * t)
    r = arm.run(ref)
    out = r.output
    if r.status != "ok" or len(out) < n:
        return SinusoidResponse(frequency, amplitude, cycles, math.nan, math.nan, r.time,
                                np.degrees(ref[:len(out)]), np.degrees(out), r.status)
    half = n // 2
    w = 2 * math.pi * frequency * t[half:]
    a, b = np.linalg.lstsq(np.column_stack([np.sin(w), np.cos(w)]), out[half:], rcond=None)[0]
    return SinusoidResponse(frequency, amplitude, cycles, float(np.hypot(a, b) / np.radians(amplitude)),
                            float(-np.degrees(np.arctan2(b, a))), r.time, np.degrees(ref), np.degrees(out))


def moves_figure(moves):
    """The arm's angle for each move (like Figs 4.4, 4.7 and 4.9 together), from a list of ArmMove."""
    from axislab import plot

    fig = plot.figure(7.5, 4.8)
    ax = fig.add_subplot()
    for m in moves:
        ax.plot(m.time, m.angle, lw=1, label=m.label)
    ax.axhline(moves[0].target, ls=":", color="0.3")
    ax.set_xlim(0, min(1.2, max(m.time[-1] for m in moves)))
    ax.set_xlabel("time [s]")
    ax.set_ylabel("arm angle [deg]")
    ax.set_title("Bender arm under the card's PD filter")
    ax.legend(fontsize=7)
    ax.grid(True, alpha=0.3)
    return fig


def gain_sweep(materials, gains=(0.5, 0.75, 0.9, 1.0, 1.25, 1.5), target=45.0, *, bound=None, seed=0):
    """The proportional algorithm without (or with) the bound for each material and gain: the status,
    the bends and the largest true angle; with each material's critical gain.

    Returns
    -------
    list of dict
        ``material``, ``gain``, ``status``, ``bends``, ``largest_true_deg``, ``critical_gain``,
        ``slope_at_target``.
    """
    materials = list(materials) if not isinstance(materials, Material) else [materials]
    if not materials:
        raise InputError("materials", materials, "at least one Material")
    gains = [finite(f"gains[{i}]", b) for i, b in enumerate(gains)]
    if not gains or len(gains) * len(materials) > 10_000:
        raise InputError("gains", gains, "between 1 and 10000 runs (materials × gains)")
    gauge = ContinuityGauge(scatter=0.0)
    out = []
    for m in materials:
        lim = gain_limit(m, target)
        for b in gains:
            r = algorithms.proportional(BendingCell(m, gauge=gauge, seed=seed), target, gain=b, bound=bound)
            out.append({"material": m.name, "gain": b, "status": r.status, "bends": r.bends,
                        "largest_true_deg": float(np.max([it.true_deg for it in r.iterations])),
                        "critical_gain": lim.critical_gain, "slope_at_target": lim.slope_at_target})
    return out
