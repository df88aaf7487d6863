"""Loop shaping of a SISO plant: proportional, lead, lag, PI and lead-lag compensators.

Oei (1996) ch. 3 designs, on the bender plant of eq 2.24, a proportional gain for a 60°
phase margin (section 3.0.1), a lead ``K (ατs + 1)/(τs + 1)`` (eqs 3.2-3.3), a lag or integral stage
``(τs + 1)/(βτs + 1)``, ``Ki (τi s + 1)/s`` (eqs 3.4-3.5) and their product, the lead-lag (eq 3.6), and
warns (Fig 3.8) that a compensator zero left next to a slow closed-loop pole makes the step creep.
Every design here is measured afterwards with :func:`control.margin`, :func:`control.stability_margins`
and :func:`control.step_info`; a spec that cannot be met gives ``feasible=False`` with the best design
found and a warning, never an exception. Bad input raises :class:`~axislab.InputError`.

The thesis's printed margins do not all reproduce (see ``docs/loop-design.md``): eq 3.3 gives 67.6° at
2.76 rad/s, not 67° at 4 rad/s, and the largest proportional gain for 60° is about 7.8, not 2.5.
"""

import dataclasses
import math
from dataclasses import dataclass

import control
import numpy as np
from scipy.optimize import brentq

from axislab import _validate as v
from axislab.design._loop_input import (above_one, fraction, grid, phase, phase_margin, siso_plant, wrap,
                                       crossover as crossover_frequency)
from axislab.design import loop_plots
from axislab.design.step_metrics import StepMetrics, find_doublets, is_stable, step_metrics
from axislab.exceptions import InputError
from axislab.results import Result
from axislab.tables import general, text_table

KINDS = ("proportional", "lead", "lag", "pi", "lead-lag", "given")
#: Degrees of phase margin a design may miss its spec by: the designs are exact, this absorbs rounding.
PM_TOL = 0.05
#: Relative miss of the asked crossover that still counts as meeting it.
WC_TOL = 0.02


@dataclass(frozen=True, eq=False)
class LoopDesign(Result):
    """A compensator for a plant, with the loop it makes and how that loop measures.

    Attributes
    ----------
    kind : str
        One of ``"proportional"``, ``"lead"``, ``"lag"``, ``"pi"``, ``"lead-lag"``, ``"given"``.
    plant, compensator, loop, closed_loop : control.TransferFunction
        ``P``, ``C``, ``L = C P`` and ``T = L/(1 + L)`` (unity feedback, eq 3.1).
    gain_margin : float
        Ratio (``inf`` when the phase never reaches -180°), from :func:`control.margin`.
    phase_margin_deg : float
        Degrees (``inf`` when the loop gain never reaches 1); the smallest one if there are several.
    crossover, phase_crossover : float
        Gain and phase crossover frequencies [rad/s] (NaN when there is none).
    step : StepMetrics
        Unit-step response of ``T``.
    feasible : bool
        Whether the design meets ``spec``, has a single gain crossover and a stable closed loop.
    spec : dict
        What was asked (``crossover``, ``phase_margin_deg``, ...).
    warnings : tuple of str
        Why it is infeasible, what was substituted, doublets (Fig 3.8).
    parameters : dict
        The compensator's named parameters (``gain``, ``alpha``, ``tau``, ``ki``, ``tau_i``, ...).
    name : str
        The design's name (a scenario's ``[[loop]]`` name); ``kind`` by default.

    Examples
    --------
    >>> import control
    >>> P = control.zpk([-30+100j, -30-100j], [-0.245, -3, -55+260j, -55-260j], 7)   # eq 2.24
    >>> d = proportional_for_phase_margin(P, 60)
    >>> d.kind, d.feasible, d.status, round(d.phase_margin_deg, 2)
    ('proportional', True, 'ok', 60.0)
    """

    kind: str
    plant: control.TransferFunction
    compensator: control.TransferFunction
    loop: control.TransferFunction
    closed_loop: control.TransferFunction
    gain_margin: float
    phase_margin_deg: float
    crossover: float
    phase_crossover: float
    step: StepMetrics
    feasible: bool
    spec: dict
    warnings: tuple
    parameters: dict
    name: str = ""

    def __post_init__(self):
        if not isinstance(self.name, str):
            raise TypeError(f"name: expected a string, not {type(self.name).__name__}")
        if not self.name:
            object.__setattr__(self, "name", self.kind)

    @property
    def status(self):
        """``"ok"`` when the design is feasible, ``"infeasible"`` when it misses its spec, has more than one
        gain crossover or an unstable closed loop (the warnings say which)."""
        return "ok" if self.feasible else "infeasible"

    def to_dict(self):
        """JSON-ready keys (unit suffixes as in ``docs/loop-design.md``).

        ``name``, ``kind``, ``status``, ``feasible``, ``gain_margin`` (ratio; null when the phase never
        reaches -180°), ``gain_margin_db``, ``phase_margin_deg`` (null without a gain crossover),
        ``crossover_rad_s``, ``phase_crossover_rad_s``, the step's ``rise_time_s``, ``overshoot_percent``,
        ``settling_time_s``, ``steady_state_error_percent`` (of the unit step), ``peak``,
        ``step_horizon_s``, ``parameters``, ``spec``, ``warnings``, ``compensator`` (``numerator``,
        ``denominator``, highest power of s first) and ``closed_loop_poles_rad_s``.

        Examples
        --------
        >>> import json, control
        >>> d = proportional_for_phase_margin(control.tf([1], [1, 2, 1]), 60)
        >>> s = json.loads(json.dumps(d.to_dict(), allow_nan=False))
        >>> s["kind"], round(s["parameters"]["gain"], 3), s["gain_margin"]
        ('proportional', 4.0, None)
        """
        from axislab.results import jsonable

        m = self.step
        gm = self.gain_margin
        return jsonable({
            "name": self.name, "kind": self.kind, "status": self.status, "feasible": bool(self.feasible),
            "gain_margin": gm, "gain_margin_db": 20 * math.log10(gm) if gm > 0 else None,
            "phase_margin_deg": self.phase_margin_deg, "crossover_rad_s": self.crossover,
            "phase_crossover_rad_s": self.phase_crossover, "rise_time_s": m.rise_time,
            "overshoot_percent": m.overshoot_percent, "settling_time_s": m.settling_time,
            "steady_state_error_percent": 100 * m.steady_state_error, "peak": m.peak,
            "step_horizon_s": m.horizon,
            "parameters": {_json_key(k): x for k, x in self.parameters.items()},
            "spec": {_json_key(k): x for k, x in self.spec.items()},
            "warnings": list(self.warnings),
            "compensator": {"numerator": np.atleast_1d(np.asarray(self.compensator.num[0][0], float)).tolist(),
                            "denominator": np.atleast_1d(np.asarray(self.compensator.den[0][0], float)).tolist()},
            "closed_loop_poles_rad_s": np.asarray(self.closed_loop.poles(), complex),
        })

    def table(self):
        """The design as a one-row table, its compensator and its warnings (see :func:`loop_table`)."""
        return loop_table([self])

    def figures(self):
        """``{NAME-bode: ..., NAME-step: ...}``: the Bode plot of ``P`` and ``L`` with the crossover and the
        margins marked, and the closed-loop step with its ±2 % band.

        Examples
        --------
        >>> import control
        >>> figs = proportional_for_phase_margin(control.tf([1], [1, 2, 1]), 60).figures()
        >>> sorted(figs), len(figs["proportional-bode"].axes)
        (['proportional-bode', 'proportional-step'], 2)
        """
        return {f"{self.name}-bode": loop_plots.bode_figure(self), f"{self.name}-step": loop_plots.step_figure(self)}

    def plot(self):
        """The figures of :meth:`figures` as a list."""
        return list(self.figures().values())


#: JSON names of the parameters and spec keys that carry a unit (the others are pure numbers).
_JSON_KEYS = {"tau": "tau_s", "tau_d": "tau_d_s", "tau_i": "tau_i_s", "tau_lag": "tau_lag_s",
              "crossover": "crossover_rad_s"}


def _json_key(key):
    return _JSON_KEYS.get(key, key)


LOOP_COLUMNS = [
    ("design", "name", str), ("kind", "kind", str), ("status", "status", str),
    ("crossover [rad/s]", "crossover_rad_s", general(4)), ("PM [deg]", "phase_margin_deg", general(3)),
    ("GM", "gain_margin", general(3)), ("rise [s]", "rise_time_s", general(4)),
    ("overshoot [%]", "overshoot_percent", general(3)), ("settle [s]", "settling_time_s", general(4)),
    ("ss error [%]", "steady_state_error_percent", general(3)),
]


def _poly_text(c):
    return "[" + ", ".join(f"{x:.5g}" for x in np.atleast_1d(np.asarray(c, float))) + "]"


def loop_table(designs):
    """The table of ``axislab design loop``: one row per design, then each compensator and its warnings.

    An unbounded margin (the phase never reaches -180°, the gain never 1) is shown as ``inf`` (``null`` in
    the JSON), a quantity that does not exist (no crossover, an unstable loop's step) as ``-``.
    """
    rows = [{**d.to_dict(), "gain_margin": d.gain_margin, "phase_margin_deg": d.phase_margin_deg}
            for d in designs]
    lines = [text_table(rows, LOOP_COLUMNS, left=3)]
    for d in designs:
        lines.append(f"{d.name}: C(s) = {_poly_text(d.compensator.num[0][0])} / {_poly_text(d.compensator.den[0][0])}")
        lines += [f"  warning: {w}" for w in d.warnings]
    return "\n".join(lines)


def _s(z):
    return f"{z.real:.4g}±{abs(z.imag):.4g}j" if abs(z.imag) > 1e-9 * abs(z) else f"{z.real:.4g}"


def _measure(L, source):
    """``T``, the margins and every gain crossover of the loop ``L``; an argument that leaves python-control
    nothing finite to measure (a gain of 1e300, a crossover where the plant's gain underflows) is refused
    as ``source = (key, value)``."""
    key, value = source
    num, den = (np.asarray(a[0][0], float) for a in (L.num, L.den))
    if not (np.all(np.isfinite(num)) and np.all(np.isfinite(den)) and np.any(num)):
        raise InputError(key, value, "a value whose loop with the plant has finite, nonzero coefficients")
    try:
        with np.errstate(all="ignore"):
            T = control.feedback(L, 1)
            gm, pm, wpc, wgc = (float(x) for x in control.margin(L))
            every_wgc = np.asarray(control.stability_margins(L, returnall=True)[4], float)
            if not np.all(np.isfinite(np.asarray(T.den[0][0], float))):
                raise ValueError("closed loop with non-finite coefficients")
    except (ValueError, ArithmeticError, np.linalg.LinAlgError) as e:
        raise InputError(key, value, f"a value whose loop python-control can measure ({e})") from None
    return T, gm, pm, wpc, wgc, every_wgc


def _assess(kind, P, C, spec, parameters, warns, *, infeasible=False, source=None):
    """Measure ``C`` on ``P`` with python-control and judge it against ``spec``; ``source`` is the
    ``(key, value)`` to blame if the loop cannot be measured."""
    warns = list(warns)
    if not isinstance(C, control.TransferFunction):
        if not math.isfinite(float(C)):
            raise InputError(*(source or ("compensator", C)), "a value giving a finite gain")
        C = control.tf([float(C)], [1.0])
    L = C * P  # unity feedback, eq 3.1
    T, gm, pm, wpc, wgc, every_wgc = _measure(L, source or ("compensator", C))
    feasible = not infeasible
    if not is_stable(T):
        feasible = False
        bad = ", ".join(f"{p:.4g}" for p in T.poles() if p.real >= 0)
        warns.append(f"the closed loop is unstable: poles {bad}")
    if every_wgc.size > 1:
        feasible = False
        warns.append(f"the loop gain crosses 1 at {every_wgc.size} frequencies ("
                     + ", ".join(f"{w:.4g}" for w in np.sort(every_wgc)) + " rad/s): |L| rises back above 1 "
                     "(e.g. at a resonance), the margins of the extra crossovers count")
    want_pm = spec.get("phase_margin_deg")
    if want_pm is not None and not pm >= want_pm - PM_TOL:
        feasible = False
        warns.append(f"phase margin {pm:.2f}° is below the asked {want_pm:.2f}° ({want_pm - pm:.2f}° short)")
    want_wc = spec.get("crossover")
    if want_wc is not None and not abs(wgc - want_wc) <= WC_TOL * want_wc:
        feasible = False
        warns.append(f"gain crossover {wgc:.4g} rad/s is not the asked {want_wc:.4g} rad/s")
    step = step_metrics(T, wgc)
    if math.isfinite(step.rise_time) and math.isfinite(wgc):
        for d in find_doublets(T, wgc, step.rise_time):
            warns.append(f"a pole-zero doublet at s≈{_s(d['pole'])} (zero at s≈{_s(d['zero'])}) will "
                         f"creep with time constant {d['time_constant']:.3g} s (tail {100 * d['residue']:.1f} % "
                         "of the final value; Fig 3.8)")
    params = {k: float(x) for k, x in parameters.items()}
    return LoopDesign(kind, P, C, L, T, gm, pm, wgc, wpc, step, feasible, dict(spec), tuple(warns), params)


def evaluate(plant, compensator, *, kind="lead-lag", spec=None, parameters=None):
    """Measure a given compensator on a plant, as the designers do: margins, step, doublets.

    Parameters
    ----------
    plant, compensator : control.TransferFunction (or StateSpace; ``compensator`` may be a number)
    kind : str, optional
        One of ``KINDS``, for the record.
    spec : dict, optional
        ``crossover`` [rad/s] and/or ``phase_margin_deg`` to judge ``feasible`` against.
    parameters : dict, optional
        Named parameters to keep with the design.

    Examples
    --------
    >>> import control
    >>> P = control.zpk([-30+100j, -30-100j], [-0.245, -3, -55+260j, -55-260j], 7)   # eq 2.24
    >>> d = evaluate(P, control.tf([9.8 * 0.1402, 9.8], [0.0421, 1]), kind="lead")   # eq 3.3
    >>> round(d.phase_margin_deg, 1), round(d.crossover, 2)
    (67.6, 2.76)
    """
    P, warns = siso_plant(plant)
    if kind not in KINDS:
        raise InputError("kind", kind, "one of " + ", ".join(KINDS))
    if isinstance(compensator, (control.TransferFunction, control.StateSpace)):
        compensator = control.tf(compensator)
        if compensator.ninputs != 1 or compensator.noutputs != 1:
            raise InputError("compensator", f"{compensator.noutputs}x{compensator.ninputs} system",
                             "a SISO system")
    else:
        compensator = v.finite("compensator", compensator)
    spec = dict(spec or {})
    for key in ("crossover", "phase_margin_deg"):
        if key in spec:
            spec[key] = v.positive(f"spec.{key}", spec[key])
    return _assess(kind, P, compensator, spec, dict(parameters or {}), warns, source=("compensator", compensator))


def proportional_for_phase_margin(plant, phase_margin_deg):
    """The largest proportional gain whose loop keeps at least ``phase_margin_deg`` (section 3.0.1).

    Solves ``∠P(jω) = -180° + PM`` at the lowest frequency where the phase falls through that level
    (a higher gain would cross over later, where the phase is lower); the gain is ``1/|P(jω)|`` there.
    When the phase never falls to that level no largest gain exists, and when it never rises to it no
    gain gives the margin: both return ``feasible=False`` with the nearest gain found.

    Parameters
    ----------
    plant : control.TransferFunction or control.StateSpace
        Proper SISO continuous-time plant.
    phase_margin_deg : float
        In (0, 180) degrees.

    Returns
    -------
    LoopDesign
        ``kind="proportional"``, ``parameters={"gain": K}``.

    Examples
    --------
    >>> import control
    >>> P = control.zpk([-30+100j, -30-100j], [-0.245, -3, -55+260j, -55-260j], 7)   # eq 2.24
    >>> d = proportional_for_phase_margin(P, 60)
    >>> round(d.parameters['gain'], 2), round(d.crossover, 2), round(d.phase_margin_deg, 2)
    (7.81, 2.24, 60.0)
    """
    P, warns = siso_plant(plant)
    pm = phase_margin(phase_margin_deg)
    w = grid(P, decades=4)
    h = wrap(np.degrees(np.angle(P(1j * w))) - (pm - 180.0))
    # Falling through 0 with both neighbours small: a true crossing, not the ±180° wrap of h.
    down = np.nonzero((h[:-1] > 0) & (h[1:] <= 0) & (np.abs(h[:-1]) < 90) & (np.abs(h[1:]) < 90))[0]
    infeasible = not down.size
    if down.size:
        i = down[0]
        w1 = brentq(lambda x: float(wrap(phase(P, x) - (pm - 180.0))), w[i], w[i + 1], xtol=1e-15, rtol=1e-14)
    elif h.max() < 0:
        w1 = w[np.argmax(h)]
        warns.append(f"no proportional gain gives {pm:g}° of phase margin: the plant's phase stays below "
                     f"{pm - 180:g}°; the most is {pm + h.max():.2f}°, with crossover at {w1:.4g} rad/s")
    else:
        w1 = w[-1]
        warns.append(f"no largest gain: the plant's phase never falls to {pm - 180:g}° (checked to "
                     f"{w1:.4g} rad/s), so every gain keeps {pm:g}°; returned the gain for crossover there")
    gain = 1.0 / abs(P(1j * w1))
    return _assess("proportional", P, gain, {"phase_margin_deg": pm}, {"gain": gain}, warns,
                   infeasible=infeasible, source=("plant", "its gain at the crossover for this margin"))


def _lead_stage(P, wc, phi, max_alpha):
    """α, τ, the crossover gain and the phase shortfall [deg] of one lead stage adding ``phi`` at wc."""
    phi_max = math.degrees(math.asin((max_alpha - 1.0) / (max_alpha + 1.0)))
    if phi <= phi_max:
        s = math.sin(math.radians(phi))
        alpha, short = (1.0 + s) / (1.0 - s), 0.0
    else:
        alpha, short = max_alpha, phi - phi_max
    tau = 1.0 / (wc * math.sqrt(alpha))  # the lead's phase peaks at 1/(τ√α) = wc
    shape = control.tf([alpha * tau, 1.0], [tau, 1.0])
    gain = 1.0 / abs(shape(1j * wc) * P(1j * wc))
    return alpha, tau, gain, shape, short


def _shortfall_warning(phi, short, max_alpha):
    sin = math.sin(math.radians(phi))
    alpha = "infinite" if phi >= 90 else f"{(1 + sin) / (1 - sin):.3g}"
    return (f"the spec needs {phi:.2f}° of phase lead at crossover (α = {alpha}); one stage with "
            f"α ≤ max_alpha = {max_alpha:g} adds {phi - short:.2f}°: the phase margin is {short:.2f}° short")


def lead(plant, crossover, phase_margin_deg, *, max_alpha=20, safety_deg=0.5):
    """A lead ``K (ατs + 1)/(τs + 1)`` (eq 3.2) placing the gain crossover and the phase margin.

    The lead adds ``φ = PM + safety - 180° - ∠P(jωc)`` at its peak, put at ``ωc``:
    ``α = (1 + sin φ)/(1 - sin φ)``, ``τ = 1/(ωc √α)``, ``K = 1/|C0(jωc) P(jωc)|``. ``safety_deg`` is
    added so that the measured margin lands above, not on, the asked value.

    Parameters
    ----------
    plant : control.TransferFunction or control.StateSpace
    crossover : float
        Asked gain crossover ωc > 0 [rad/s].
    phase_margin_deg : float
        In (0, 180).
    max_alpha : float, optional
        Largest zero/pole ratio of the single stage (> 1).
    safety_deg : float, optional
        Extra phase asked of the lead [deg] (>= 0).

    Returns
    -------
    LoopDesign
        ``kind="lead"`` with ``parameters`` ``gain, alpha, tau, phase_lead_deg``; ``kind="proportional"``
        (with a warning) if the plant already has the phase; ``feasible=False`` with ``α = max_alpha``
        if one stage cannot add enough, or if the loop gain crosses 1 elsewhere (the resonance).

    Examples
    --------
    >>> import control
    >>> P = control.zpk([-30+100j, -30-100j], [-0.245, -3, -55+260j, -55-260j], 7)   # eq 2.24
    >>> d = lead(P, 3.0, 60)
    >>> d.feasible, round(d.crossover, 3), round(d.phase_margin_deg, 2), round(d.parameters['alpha'], 3)
    (True, 3.0, 60.5, 1.428)
    """
    P, warns = siso_plant(plant)
    wc = crossover_frequency(P, crossover)
    pm = phase_margin(phase_margin_deg)
    max_alpha = above_one("max_alpha", max_alpha)
    safety = v.non_negative("safety_deg", safety_deg)
    spec = {"crossover": wc, "phase_margin_deg": pm}
    phi = float(wrap(pm + safety - 180.0 - phase(P, wc)))
    if phi <= 0:
        gain = 1.0 / abs(P(1j * wc))
        warns.append(f"no lead needed: the plant already has {pm + safety - phi:.2f}° of phase margin at "
                     f"{wc:g} rad/s; returned the proportional gain {gain:.4g}")
        return _assess("proportional", P, gain, spec, {"gain": gain}, warns, source=("crossover", crossover))
    alpha, tau, gain, shape, short = _lead_stage(P, wc, phi, max_alpha)
    if short > 0:
        warns.append(_shortfall_warning(phi, short, max_alpha))
    return _assess("lead", P, gain * shape, spec,
                   {"gain": gain, "alpha": alpha, "tau": tau, "phase_lead_deg": phi - short}, warns,
                   infeasible=short > 0, source=("crossover", crossover))


def _base(P, base_compensator):
    """Compensator, parameters and spec of the design a lag or PI is added to."""
    if isinstance(base_compensator, LoopDesign):
        C, params, spec = base_compensator.compensator, dict(base_compensator.parameters), base_compensator.spec
    elif isinstance(base_compensator, (control.TransferFunction, control.StateSpace)):
        C, params, spec = control.tf(base_compensator), {}, {}
        if C.ninputs != 1 or C.noutputs != 1:
            raise InputError("base_compensator", f"{C.noutputs}x{C.ninputs} system", "a SISO compensator")
    else:
        k = v.positive("base_compensator", base_compensator)
        C, params, spec = control.tf([k], [1.0]), {"gain": k}, {}
    _, _, pm, _, wc, _ = _measure(C * P, ("base_compensator", base_compensator))
    if not math.isfinite(wc):
        raise InputError("base_compensator", "a loop without gain crossover",
                         "a compensator whose loop with the plant crosses |L| = 1")
    return C, params, spec, pm, wc


def _add_stage(kind, plant, base_compensator, make_stage, names, stage_key="zero_fraction"):
    P, warns = siso_plant(plant)
    C0, params, base_spec, pm0, wc = _base(P, base_compensator)
    shape, extra = make_stage(wc)
    # Re-solve the gain so that |C P| stays 1 at the original crossover.
    k = 1.0 / abs((C0 * shape * P)(1j * wc))
    spec = {"crossover": wc}
    if base_spec.get("phase_margin_deg") is not None:
        spec["phase_margin_deg"] = base_spec["phase_margin_deg"]
    design = _assess(kind, P, k * shape * C0, spec, {**params, names[0]: k, **extra}, warns,
                     source=(stage_key, "the stage it asks for"))
    loss = pm0 - design.phase_margin_deg
    note = f"the {kind} stage costs {loss:.2f}° of phase margin at {wc:.4g} rad/s ({pm0:.2f}° -> " \
           f"{design.phase_margin_deg:.2f}°)"
    return dataclasses.replace(design, parameters={**design.parameters, "phase_margin_loss_deg": loss},
                               warnings=design.warnings + (note,))


def lag(plant, base_compensator, *, ratio=10, zero_fraction=0.1):
    """Add a lag ``ki (τs + 1)/(βτs + 1)`` (eq 3.4, β = ``ratio``) to a design, keeping its crossover.

    The zero sits at ``zero_fraction`` × crossover; ``ki`` (≈ β) is re-solved so that ``|C P| = 1`` at
    the original crossover, which multiplies the low-frequency loop gain by about β. The phase-margin
    cost is in ``parameters["phase_margin_loss_deg"]`` and the warnings; the design is infeasible if
    the base design's phase-margin spec is no longer met.

    Parameters
    ----------
    plant : control.TransferFunction or control.StateSpace
    base_compensator : LoopDesign, control.TransferFunction or float
    ratio : float, optional
        Pole/zero ratio β > 1.
    zero_fraction : float, optional
        Lag zero / crossover, in (0, 1).

    Examples
    --------
    >>> import control
    >>> P = control.zpk([-30+100j, -30-100j], [-0.245, -3, -55+260j, -55-260j], 7)   # eq 2.24
    >>> d = lag(P, control.tf([9.8 * 0.1402, 9.8], [0.0421, 1]))                        # eq 3.3
    >>> round(d.crossover, 2), round(d.step.steady_state_error, 4), round(d.parameters['beta'])
    (2.76, 0.0069, 10)
    """
    beta = above_one("ratio", ratio)
    zf = fraction("zero_fraction", zero_fraction)

    def stage(wc):
        tau = 1.0 / (zf * wc)
        return control.tf([tau, 1.0], [beta * tau, 1.0]), {"tau_lag": tau, "beta": beta}

    return _add_stage("lag", plant, base_compensator, stage, ("ki",), "ratio")


def pi(plant, base_compensator, *, zero_fraction=0.1):
    """Add an integral stage ``ki (τi s + 1)/s`` (eq 3.5) to a design, keeping its crossover.

    The zero sits at ``zero_fraction`` × crossover (``τi = 1/(zero_fraction ωc)``), and ``ki`` is
    re-solved so that ``|C P| = 1`` at the original crossover; the integrator removes the step's
    steady-state error. The phase-margin cost (about ``atan(zero_fraction)``) is reported as in
    :func:`lag`.

    Parameters
    ----------
    plant : control.TransferFunction or control.StateSpace
    base_compensator : LoopDesign, control.TransferFunction or float
    zero_fraction : float, optional
        PI zero / crossover, in (0, 1).

    Examples
    --------
    >>> import control
    >>> P = control.zpk([-30+100j, -30-100j], [-0.245, -3, -55+260j, -55-260j], 7)   # eq 2.24
    >>> d = pi(P, control.tf([9.8 * 0.1402, 9.8], [0.0421, 1]), zero_fraction=1 / (3 * 2.7556))  # τi = 3
    >>> round(d.crossover, 2), round(d.phase_margin_deg, 1), round(d.parameters['ki'], 3)
    (2.76, 60.7, 0.331)
    """
    zf = fraction("zero_fraction", zero_fraction)

    def stage(wc):
        tau_i = 1.0 / (zf * wc)
        return control.tf([tau_i, 1.0], [1.0, 0.0]), {"tau_i": tau_i}

    return _add_stage("pi", plant, base_compensator, stage, ("ki",))


def lead_lag(plant, crossover, phase_margin_deg, *, zero_fraction=0.1, max_alpha=20, safety_deg=0.5):
    """A lead-lag ``kd ki (ατd s + 1)(τi s + 1)/((τd s + 1) s)`` (eq 3.6): crossover, margin, no error.

    The lead is designed for the margin plus the PI's phase loss at crossover (``atan(zero_fraction)``),
    the PI zero goes to ``zero_fraction`` × crossover and ``ki`` keeps ``|C P(jωc)| = 1``; the result is
    re-measured with :func:`control.margin` and the lead re-aimed (up to three times) if it misses.

    Parameters
    ----------
    plant : control.TransferFunction or control.StateSpace
    crossover : float
        Asked gain crossover ωc > 0 [rad/s].
    phase_margin_deg : float
        In (0, 180).
    zero_fraction : float, optional
        PI zero / crossover, in (0, 1).
    max_alpha : float, optional
        Largest lead ratio α (> 1).
    safety_deg : float, optional
        Extra phase asked of the lead [deg].

    Returns
    -------
    LoopDesign
        ``kind="lead-lag"``, ``parameters`` ``kd, alpha, tau_d, ki, tau_i`` (``alpha = 1, tau_d = 0`` when no
        lead is needed).

    Examples
    --------
    >>> import control
    >>> P = control.zpk([-30+100j, -30-100j], [-0.245, -3, -55+260j, -55-260j], 7)   # eq 2.24
    >>> d = lead_lag(P, 3.0, 60)
    >>> d.feasible, round(d.crossover, 3), round(d.phase_margin_deg, 2), abs(d.step.steady_state_error) < 1e-9
    (True, 3.0, 60.5, True)
    """
    P, warns = siso_plant(plant)
    wc = crossover_frequency(P, crossover)
    pm = phase_margin(phase_margin_deg)
    zf = fraction("zero_fraction", zero_fraction)
    max_alpha = above_one("max_alpha", max_alpha)
    safety = v.non_negative("safety_deg", safety_deg)
    spec = {"crossover": wc, "phase_margin_deg": pm, "zero_fraction": zf}
    tau_i = 1.0 / (zf * wc)
    pi_shape = control.tf([tau_i, 1.0], [1.0, 0.0])
    correction = 0.0
    for _ in range(3):
        # The lead supplies what plant and PI lack at ωc; the PI's part is its lag atan(zero_fraction).
        phi = float(wrap(pm + safety + correction - 180.0 - phase(P * pi_shape, wc)))
        if phi <= 0:
            lead_shape, params, short = control.tf([1.0], [1.0]), {"alpha": 1.0, "tau_d": 0.0}, 0.0
        else:
            alpha, tau, _, lead_shape, short = _lead_stage(P * pi_shape, wc, phi, max_alpha)
            params = {"alpha": alpha, "tau_d": tau}
        kd = 1.0 / abs((lead_shape * P)(1j * wc))
        ki = 1.0 / abs((kd * lead_shape * pi_shape * P)(1j * wc))
        got = float(control.margin(kd * ki * lead_shape * pi_shape * P)[1])
        if short > 0 or got >= pm - PM_TOL:
            break
        correction += pm + safety - got  # re-aim at what the measurement says is missing
    if phi <= 0:
        warns.append(f"no lead needed at {wc:g} rad/s: the plant and the PI already leave "
                     f"{pm + safety + correction - phi:.2f}° of margin; the lead-lag is a PI alone")
    if short > 0:
        warns.append(_shortfall_warning(phi, short, max_alpha))
    return _assess("lead-lag", P, kd * ki * lead_shape * pi_shape, spec,
                   {"kd": kd, **params, "ki": ki, "tau_i": tau_i}, warns, infeasible=short > 0,
                   source=("crossover", crossover))
