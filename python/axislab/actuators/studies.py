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

Each returns an :class:`ActuatorStudy` (the disturbance study three of them): a result of the protocol
with one row per member run. A study is a measurement, so it is ``ok`` even where its members
overshoot or do not settle (that is what Figs 39-40 show); it is ``diverged`` only if a member run
diverged, because its numbers then mean nothing. Each member row carries the run's own ``status``.

"Linear" is :meth:`HybridActuator.linear` under :meth:`DigitalController.linearised`: exact encoder and
D/A and a direction that never changes, so that neither valve nor brake reverses when the set point is
crossed (the loop of Fig 26, eq 48; before issue 13 the linear runs still reversed them, which is what
blew Fig 40's large steps up to 70 % and 106 % overshoot). Its plant is integrated at
:data:`LINEAR_PLANT_STEP` (10 µs) in Figs 39-40, where overshoots of a few tenths of a per cent are
measured; "non-linear" is the full actuator: the motor curve of Fig 13, the brake's saturation and
optional hysteresis, stiction at rest, the diode, the valve's delay, whole encoder counts and D/A steps,
and the hold band.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from axislab.actuators import _checks as ck
from axislab.actuators.controller import DigitalController
from axislab.actuators.hybrid import HybridActuator
from axislab.actuators.run import simulate
from axislab.design import third_order
from axislab.exceptions import InputError
from axislab.results import Result
from axislab.tables import fixed, general, yes_no

__all__ = ["ActuatorStudy", "border_study", "least_sensitive", "sample_period_study", "step_size_study",
           "disturbance_study", "MAX_MEMBERS"]

#: The most member runs one study makes.
MAX_MEMBERS = 1000
#: The plant step of the linear runs of Figs 39-40 [s]: the core's semi-implicit Euler step converges
#: to the exact loop as it shrinks (at 0.1 ms Fig 40's 3200-count overshoot is 4.07 % against 4.32 %
#: for the exact loop; at 10 µs, 4.30 %).
LINEAR_PLANT_STEP = 1e-5


def _linear_substeps(period):
    return max(1, int(round(period / LINEAR_PLANT_STEP)))


@dataclasses.dataclass(frozen=True, eq=False)
class ActuatorStudy(Result):
    """A family of actuator runs with one row of results per member (one of the thesis's figures).

    Attributes
    ----------
    name : str
        The study's key: ``no_reversal_border``, ``three_real_border``, ``sample_periods``,
        ``step_sizes``, ``disturbance_torque``, ``disturbance_offset`` or ``disturbance_size``.
    title : str
    rows : tuple of dict
        One per member, JSON-ready with unit-suffixed keys; ``member`` labels it.
    runs : tuple of ActuatorRun
        The member runs (the non-linear ones of a border study).
    references : tuple of ActuatorRun
        The linear runs a border study compares against (empty otherwise).
    findings : dict
        What the study concludes, unit-suffixed (e.g. ``first_overshooting_size_counts``).
    headline : str
        The finding in one sentence.
    columns : tuple
        ``(header, row key, formatter)`` of :meth:`table`.

    Examples
    --------
    >>> s = sample_period_study((2e-3, 4e-3), duration=0.2)
    >>> s.status, [r["member"] for r in s.rows], sorted(s.to_dict())
    ('ok', ['T=2 ms', 'T=4 ms'], ['rows', 'status', 'study', 'title'])
    """

    name: str
    title: str
    rows: tuple
    runs: tuple
    references: tuple = ()
    findings: dict = dataclasses.field(default_factory=dict)
    headline: str = ""
    columns: tuple = ()

    @property
    def status(self):
        """``"diverged"`` if a member (or reference) run diverged, else ``"ok"``."""
        runs = (*self.runs, *self.references)
        return "diverged" if any(r.simulation_status != "ok" for r in runs) else "ok"

    def to_dict(self):
        """``study`` (the name), ``title``, ``status``, the ``findings``' keys and ``rows``."""
        return {"study": self.name, "title": self.title, "status": self.status, **self.findings,
                "rows": [dict(r) for r in self.rows]}

    def table(self):
        """The title with the headline, and the rows as a text table."""
        from axislab.tables import text_table

        head = f"{self.title}: {self.headline}" if self.headline else self.title
        if self.status != "ok":
            head += f" [{self.status}]"
        return head + "\n" + text_table(list(self.rows), list(self.columns), left=1)

    def figures(self):
        """``{"responses": Figure}``: every member's response, normalised and stacked."""
        from axislab.actuators import plots

        return {"responses": plots.study_figure(self)}

    def plot(self):
        """The figures of :meth:`figures` as a list."""
        return list(self.figures().values())


def _actuator(actuator):
    if actuator is None:
        return HybridActuator.pasch()
    if not isinstance(actuator, HybridActuator):
        raise TypeError(f"actuator must be a HybridActuator or None, not {type(actuator).__name__}")
    return actuator


def _members(key, values, check):
    if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
        raise TypeError(f"{key} must be a list of numbers, not {type(values).__name__}")
    out = []
    for i, x in enumerate(values):
        if len(out) >= MAX_MEMBERS:
            raise InputError(key, f"more than {MAX_MEMBERS:,} values", f"at most {MAX_MEMBERS:,} members")
        out.append(check(f"{key}[{i}]", x))
    if not out:
        raise InputError(key, out, "at least one member")
    return out


def _size(key, value):
    x = ck.number(key, value)
    if x == 0:
        raise InputError(key, x, "a step of non-zero size [counts]")
    return x


def _steps(size, duration, period, substeps=20, key="duration"):
    """The set points of a step of ``duration`` [s] at ``period``, refused up front above the budget."""
    samples = max(2.0, duration / period)
    ck.plant_steps(key, samples, substeps, what=f"{duration:g} s at {period * 1e3:g} ms × {substeps} substeps")
    return np.full(max(2, int(round(duration / period))), float(size))


def _border_points(border, n):
    if border == "no_reversal":
        return [(r.A, r.B) for r in third_order.border_table_no_reversal(n)]
    if border == "three_real":
        return [(r.A, r.B) for r in third_order.border_table_three_real(n)]
    raise InputError("border", border, "'no_reversal' or 'three_real'")


def _response(run):
    """A member's measures: the run's step measures, reversal and status."""
    return {**run.step_measures(), "reverses": run.velocity_reverses(), "status": run.status}


RESPONSE_COLUMNS = (("rise [s]", "rise_time_s", general(4)), ("overshoot [%]", "overshoot_percent", general(3)),
                    ("settle [s]", "settling_time_s", general(4)), ("reverses", "reverses", yes_no),
                    ("status", "status", str))


def _rms_difference(nl, lin, size):
    """RMS departure of the non-linear run from the linear one [% of the step]; None when either run
    diverged (the core cut it short, so the two do not cover the same time)."""
    if nl.status == "diverged" or lin.status == "diverged" or len(nl.position) != len(lin.position):
        return None
    return float(100 * np.sqrt(np.mean((nl.position - lin.position) ** 2)) / abs(size))


def border_study(border="no_reversal", *, actuator=None, n=20, size=50.0, duration=0.3, hold_band=3.0):
    """Linear and non-linear step responses at each border point of Fig 33 or Fig 36 (Pasch 1984).

    Each row has the point (``A``, ``B`` of eq 28), the linear response's ``linear_settling_time_s``
    and ``linear_overshoot_percent``, the non-linear response's ``overshoot_percent``,
    ``final_error_counts``, ``reverses`` and ``status``, and ``rms_difference_percent``: the RMS of
    (non-linear − linear) over the run as a percentage of the step, the sensitivity to the
    non-linearities (Figs 35, 38). ``findings``: ``least_sensitive`` (``A``, ``B``,
    ``rms_difference_percent``) and ``equal_roots_rms_difference_percent`` (the point nearest
    A = B = 3).

    Examples
    --------
    >>> s = border_study("three_real", n=3, duration=0.2)
    >>> [round(r["A"], 3) for r in s.rows], s.name
    ([3.0, 7.019, 10.299], 'three_real_border')
    """
    actuator = _actuator(actuator)
    n = ck.whole("n", n, smallest=2)
    if n > MAX_MEMBERS:
        raise InputError("n", n, f"at most {MAX_MEMBERS:,} border points")
    size, duration = _size("size", size), ck.positive("duration", duration)
    hold_band = ck.non_negative("hold_band", hold_band)
    lin_act = actuator.linear()
    rows, runs, refs = [], [], []
    for A, B in _border_points(border, n):
        ctrl = DigitalController(A=A, B=B)
        ref = _steps(size, duration, ctrl.period)
        lin = simulate(lin_act, ctrl.linearised(), ref)
        nl = simulate(actuator, dataclasses.replace(ctrl, hold_band=hold_band), ref)
        li, ni = lin.step_measures(), nl.step_measures()
        rows.append({"member": f"A={A:.2f}", "A": A, "B": B, "size_counts": size,
                     "linear_settling_time_s": li["settling_time_s"],
                     "linear_overshoot_percent": li["overshoot_percent"],
                     "overshoot_percent": ni["overshoot_percent"], "final_error_counts": float(size - nl.position[-1]),
                     "reverses": nl.velocity_reverses(), "status": nl.status,
                     "rms_difference_percent": _rms_difference(nl, lin, size)})
        runs.append(nl)
        refs.append(lin)
    title = "no-velocity-reversal border (Figs 34-35)" if border == "no_reversal" else \
        "three-real-root border (Figs 37-38)"
    best = min(rows, key=lambda r: math.inf if r["rms_difference_percent"] is None else r["rms_difference_percent"])
    eq = min(rows, key=lambda r: abs(r["A"] - 3.0) + abs(r["B"] - 3.0))
    findings = {"least_sensitive": {"A": best["A"], "B": best["B"], "rms_difference_percent": best["rms_difference_percent"]},
                "equal_roots_rms_difference_percent": eq["rms_difference_percent"]}
    pct = fixed(1)
    headline = (f"least sensitive to the non-linearities at A = {best['A']:.3f}, B = {best['B']:.3f} (RMS departure "
                f"{pct(best['rms_difference_percent'])} % of the step); A = B = 3: {pct(eq['rms_difference_percent'])} %"
                + ("" if all(r["rms_difference_percent"] is not None for r in rows) else
                   " (- where a run diverged)"))
    columns = (("member", "member", str), ("A", "A", fixed(3)), ("B", "B", fixed(3)),
               ("lin settle [s]", "linear_settling_time_s", general(4)),
               ("lin overshoot [%]", "linear_overshoot_percent", general(3)),
               ("overshoot [%]", "overshoot_percent", general(3)),
               ("final error [counts]", "final_error_counts", general(3)), ("reverses", "reverses", yes_no),
               ("status", "status", str), ("departure [% of step]", "rms_difference_percent", fixed(1)))
    return ActuatorStudy(f"{border}_border", title, tuple(rows), tuple(runs), tuple(refs), findings, headline, columns)


def least_sensitive(study):
    """The row of a :func:`border_study` whose non-linear response departs least from its linear one."""
    if not isinstance(study, ActuatorStudy) or not study.rows or "rms_difference_percent" not in study.rows[0]:
        raise TypeError("least_sensitive takes the ActuatorStudy of border_study")
    return min(study.rows, key=lambda r: r["rms_difference_percent"])


def sample_period_study(periods=(1e-3, 1.5e-3, 2e-3, 2.5e-3, 3e-3, 3.5e-3, 4e-3), *, actuator=None, A=3.0,
                        B=3.0, size=50.0, duration=0.3):
    """Fig 39 (Pasch 1984): the linear loop with difference equations (eq ii3) at each sample period.

    Rows: ``member``, ``period_s``, ``size_counts``, the step measures (``rise_time_s``,
    ``overshoot_percent``, ``settling_time_s``, ``steady_state_error_counts``), ``reverses``,
    ``status``.
    """
    actuator = _actuator(actuator).linear()
    periods = _members("periods", periods, ck.positive)
    size, duration = _size("size", size), ck.positive("duration", duration)
    rows, runs = [], []
    for T in periods:
        ctrl = DigitalController(A=A, B=B, period=T).linearised()
        substeps = max(4, _linear_substeps(min(T, 1.0)))
        run = simulate(actuator, ctrl, _steps(size, duration, T, substeps, key="periods"), substeps=substeps)
        rows.append({"member": f"T={T * 1e3:g} ms", "period_s": T, "size_counts": size, **_response(run)})
        runs.append(run)
    columns = (("member", "member", str), *RESPONSE_COLUMNS)
    return ActuatorStudy("sample_periods", f"sample period, A={A:g}, B={B:g} (Fig 39)", tuple(rows), tuple(runs),
                         columns=columns)


def step_size_study(sizes=(50, 100, 200, 400, 800, 1600, 3200, 6400), *, actuator=None, A=3.0, B=3.0,
                    duration=0.5, tolerance_percent=0.5):
    """Fig 40 (Pasch 1984): steps on the linear loop whose only non-linearity is the D/A's 0..255 range.

    Rows: ``member``, ``size_counts``, the step measures, ``reverses``, ``dac_saturated_percent``,
    ``status``. ``findings``: ``first_overshooting_size_counts``, the smallest step at which the
    overshoot first exceeds ``tolerance_percent`` (or the speed reverses), found by bisection between
    the sizes (``None`` if no size does), and ``tolerance_percent``.

    Examples
    --------
    >>> s = step_size_study((50, 3200), duration=0.3)
    >>> 50 < s.findings["first_overshooting_size_counts"] < 3200
    True
    """
    act = _actuator(actuator).linear()
    ctrl = DigitalController(A=A, B=B).linearised()
    substeps = _linear_substeps(ctrl.period)
    sizes = _members("sizes", sizes, ck.positive)
    if any(b <= a for a, b in zip(sizes, sizes[1:])):
        raise InputError("sizes", sizes, "step sizes > 0 in increasing order")
    duration = ck.positive("duration", duration)
    tolerance = ck.non_negative("tolerance_percent", tolerance_percent)
    _steps(sizes[0], duration, ctrl.period, substeps)

    def run(size):
        return simulate(act, ctrl, _steps(size, duration, ctrl.period, substeps), substeps=substeps)

    def overshoots(r):
        # A diverged run has no overshoot to measure: it counts as overshooting (the study is then
        # "diverged" too, through the run's status).
        o = r.step_measures()["overshoot_percent"]
        return o is None or o > tolerance or r.velocity_reverses()

    rows, runs, first = [], [], None
    previous = None
    for size in sizes:
        r = run(size)
        rows.append({"member": f"{size:g} counts", "size_counts": size, **_response(r),
                     "dac_saturated_percent": 100 * r.dac_saturated()})
        runs.append(r)
        if overshoots(r) and first is None:
            lo, hi = (previous or 0.0), size
            for _ in range(20):
                mid = 0.5 * (lo + hi)
                if overshoots(run(mid)):
                    hi = mid
                else:
                    lo = mid
            first = hi
        previous = size
    headline = (f"first overshoot above {tolerance:g} % at {first:.4g} counts" if first is not None
                else f"no overshoot above {tolerance:g} % up to {sizes[-1]:g} counts")
    columns = (("member", "member", str), *RESPONSE_COLUMNS[:-1],
               ("D/A saturated [%]", "dac_saturated_percent", fixed(1)), RESPONSE_COLUMNS[-1])
    return ActuatorStudy("step_sizes", f"step size with D/A saturation, A={A:g}, B={B:g} (Fig 40)", tuple(rows),
                         tuple(runs), findings={"first_overshooting_size_counts": first,
                                                "tolerance_percent": tolerance},
                         headline=headline, columns=columns)


def _offset(key, value):
    x = ck.number(key, value)
    if x <= -1:
        raise InputError(key, x, "a relative error > -1 (the offset current stays > 0)")
    return x


def disturbance_study(*, actuator=None, torques=(0.0, 0.05, 0.1, 0.2, 0.4), offsets=(-0.1, -0.05, 0.0, 0.05),
                      sizes=(50, 100, 200, 400, 800), hold_band=3.0, duration=0.5):
    """Figs 44-46 (Pasch 1984): the non-linear actuator's final error [counts] against a constant
    disturbance torque [N·m], against the brake offset's error (relative), and against step size.

    Returns
    -------
    dict
        Three :class:`ActuatorStudy` objects, ``torque``, ``offset`` and ``size`` (named
        ``disturbance_torque``, ...), whose rows have ``member``, ``torque_nm`` /
        ``offset_error_percent`` / ``size_counts``, ``size_counts``, ``final_error_counts``,
        ``overshoot_percent`` and ``status``.
    """
    act = _actuator(actuator)
    ctrl = DigitalController(hold_band=ck.non_negative("hold_band", hold_band))
    duration = ck.positive("duration", duration)
    values = {"torque": _members("torques", torques, ck.number), "offset": _members("offsets", offsets, _offset),
              "size": _members("sizes", sizes, _size)}
    keys = {"torque": "torque_nm", "offset": "offset_error_percent", "size": "size_counts"}
    scale = {"torque": 1.0, "offset": 100.0, "size": 1.0}
    _steps(50.0, duration, ctrl.period)
    out = {}
    for kind in ("torque", "offset", "size"):
        rows, runs = [], []
        for v in values[kind]:
            size = v if kind == "size" else 50.0
            r = simulate(act, ctrl, _steps(size, duration, ctrl.period), disturbance=v if kind == "torque" else 0.0,
                         offset_error=v if kind == "offset" else 0.0)
            rows.append({"member": f"{kind}={v:g}", keys[kind]: scale[kind] * v, "size_counts": size,
                         "final_error_counts": float(size - r.position[-1]),
                         "overshoot_percent": r.step_measures()["overshoot_percent"], "status": r.status})
            runs.append(r)
        headline = "final error " + "; ".join(f"{v:g} → {r['final_error_counts']:.2f}" for v, r in zip(values[kind], rows))
        columns = (("member", "member", str), ("final error [counts]", "final_error_counts", fixed(2)),
                   ("overshoot [%]", "overshoot_percent", general(3)), ("status", "status", str))
        out[kind] = ActuatorStudy(f"disturbance_{kind}", f"final error against {kind} (Figs 44-46)", tuple(rows),
                                  tuple(runs), headline=headline, columns=columns)
    return out
