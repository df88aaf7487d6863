"""The servo card's PID filter (Oei 1996, section 4.2-4.3, eqs 4.3-4.8).

``y[n] = Kp e[n] + Ki Σ_{m=0}^{lim} e[n-m] / 256 + Kd (e[n] - e[n-1])`` (eq 4.3) with integer gains,
a finite summation window and 16-bit saturation of the accumulator and the output. Its z-transfer
function (eq 4.4, with eq 4.3's 1/256 that the printed eq 4.4 drops), the place of the PD zero
(eq 4.8), and a search for the best (Kp, Kd) for a plant and a move, where every candidate is run
in the compiled core so that the card's saturations act as they do on the card.

Scaling. The card sees the position error in encoder counts and its output is a 16-bit number;
``counts_per_unit`` (counts per plant output unit) and ``output_scale`` (plant input per output
count) connect it to a plant in SI units. The small-signal loop gain is therefore
``counts_per_unit * output_scale * H(z) * P(z)``; the thesis analyses eq 4.7 applied directly to
P(s) in rad/V (its Figs 4.3-4.5), which is the choice ``counts_per_unit * output_scale = 1``.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import numbers

import control
import numpy as np

from axislab import _validate as v
from axislab.design import sampled
from axislab.exceptions import InputError
from axislab.results import Result
from axislab.tables import fixed, general, text_table

#: The card's gain range (Oei 1996 section 4.3: "any integer value between 0 and 25000").
MAX_GAIN = 25000
#: The 16-bit output range of the card.
OUTPUT_LIMIT = 32767
#: Most controller samples a gain search may run in all (candidates × samples of the move): about ten
#: seconds in the core. A search that would need more is refused before it starts.
MAX_SEARCH_SAMPLES = 100_000_000


def _whole(value, top):
    """Whether ``value`` is a whole number in 0..top (a bool, a string, 10**400 or NaN is not)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        return False
    if isinstance(value, numbers.Integral):
        return 0 <= value <= top
    return math.isfinite(value) and float(value).is_integer() and 0 <= value <= top


def _gain(key, value):
    ok = _whole(value, MAX_GAIN)
    if not ok:
        raise InputError(key, value, f"an integer in 0..{MAX_GAIN} (the card's gains are integers)")
    return int(value)


@dataclasses.dataclass(frozen=True)
class ServoCardFilter:
    """The card's proportional, accumulator, difference filter (eq 4.3).

    Parameters
    ----------
    kp, ki, kd : int
        Integer gains in ``0..25000``.
    lim : int
        Summation limit: the accumulator sums the last ``lim + 1`` errors (eq 4.3).

    Examples
    --------
    >>> f = ServoCardFilter(kp=2000, kd=25000)
    >>> round(f.zero(), 6)                       # eq 4.8: Kd / (Kp + Kd)
    0.925926
    """

    kp: int
    ki: int = 0
    kd: int = 0
    lim: int = 0

    def __post_init__(self):
        for k in ("kp", "ki", "kd"):
            object.__setattr__(self, k, _gain(k, getattr(self, k)))
        lim = self.lim
        if not _whole(lim, 32767):
            raise InputError("lim", lim, "an integer in 0..32767")
        object.__setattr__(self, "lim", int(lim))

    @property
    def label(self):
        """``Kp=2000 Kd=25000`` (with ``Ki`` and ``lim`` when the accumulator is used)."""
        extra = f" Ki={self.ki} lim={self.lim}" if self.ki else ""
        return f"Kp={self.kp} Kd={self.kd}{extra}"

    def tf(self, period):
        """The filter's z-transfer function (eq 4.4, with the 1/256 of eq 4.3), sample time ``period``.

        In powers of z: ``Kp + (Ki/256) Σ_{m=0}^{lim} z^-m + Kd (1 - z^-1)`` multiplied through by
        ``z^max(1, lim)``.

        Examples
        --------
        >>> ServoCardFilter(kp=3, kd=5).tf(1e-4).num[0][0].tolist()
        [8.0, -5.0]
        >>> ServoCardFilter(kp=0, ki=256, lim=2).tf(1e-4).num[0][0].tolist()   # 1 + z^-1 + z^-2
        [1.0, 1.0, 1.0]
        """
        period = v.positive("period", period)
        # Coefficients of z^-m, m = 0..N; multiplied through by z^N they are the numerator in z.
        n = max(1, self.lim if self.ki else 1)
        c = np.zeros(n + 1)
        c[0] += self.kp + self.kd
        c[1] -= self.kd
        if self.ki:
            c[: self.lim + 1] += self.ki / 256.0
        den = np.zeros(n + 1)
        den[0] = 1.0
        return control.tf(c, den, period)

    def zero(self):
        """The PD filter's zero ``Kd / (Kp + Kd)`` (eq 4.8); its pole is at the origin."""
        if self.ki:
            raise InputError("ki", self.ki, "0: eq 4.8's single zero is that of the PD filter (4.7)")
        if self.kp + self.kd == 0:
            raise InputError("kp + kd", 0, "> 0 for the filter to have a zero")
        return self.kd / (self.kp + self.kd)

    def accumulator_zeros(self):
        """Zeros of the finite sum ``Σ_{m=0}^{lim} z^-m`` (eq 4.5): the (lim+1)-th roots of unity but 1.

        They lie on the unit circle, so the window cancels the pole at z = 1 that an integrator
        would give: the accumulator adds no infinite DC gain (section 4.2).
        """
        k = np.arange(1, self.lim + 1)
        return np.exp(2j * np.pi * k / (self.lim + 1))

    def controller(self, counts_per_unit, output_scale):
        """The core's controller spec for :func:`axislab.design.sampled.run_loop`."""
        return sampled.card_controller(self.kp, self.ki, self.kd, self.lim, v.positive("counts_per_unit",
                                       counts_per_unit), v.positive("output_scale", output_scale))

    def simulate(self, plant, reference, period, *, counts_per_unit, output_scale, substeps=1,
                 input_limit=None):
        """Run the card against ``plant`` for the controller-rate ``reference`` (in plant units).

        The error is quantised to counts, the accumulator and output saturate at 16 bits, the
        output times ``output_scale`` is held for one period (ZOH). Returns a
        :class:`~axislab.design.sampled.LoopResponse`.
        """
        return sampled.run_loop(plant, self.controller(counts_per_unit, output_scale), reference, period,
                                substeps=substeps, input_limit=input_limit)


@dataclasses.dataclass(frozen=True, eq=False)
class CardRun(Result):
    """The card's filter run against a plant (:meth:`ServoCardFilter.simulate`), as a result.

    Attributes
    ----------
    name : str
        The run's label (``Kp=2000 Kd=25000``, ``best: Kp=2147 Kd=25000``).
    filter : ServoCardFilter
    response : axislab.design.sampled.LoopResponse
    counts_per_unit, output_scale : float
        The scaling the run used (module note): errors and series are reported in encoder counts, the
        card's own unit, whatever the plant's.

    Examples
    --------
    >>> import control, numpy as np
    >>> plant = control.tf([1.0], [1.0, 1.0, 0.0])
    >>> run = card_run(ServoCardFilter(kp=20, kd=200), plant, np.full(2000, 1.0), 1e-3,
    ...                counts_per_unit=1000, output_scale=1e-3)
    >>> run.status, sorted(run.timeseries())[:2]
    ('ok', ['command_counts', 'output_counts'])
    """

    name: str
    filter: ServoCardFilter
    response: sampled.LoopResponse
    counts_per_unit: float
    output_scale: float

    @property
    def status(self):
        """``"ok"``, or ``"diverged"`` when a state of the loop passed its bound (the run stops there)."""
        return self.response.status

    def step_info(self):
        """Rise, overshoot, settling and steady-state error in plant units (:func:`sampled.step_info`)."""
        return self.response.step_info()

    def to_dict(self):
        """``name``, ``status``, ``kp``, ``ki``, ``kd``, ``lim``, ``zero`` (eq 4.8; null with an accumulator),
        ``rise_time_s``, ``overshoot_percent``, ``settling_time_s`` (null where the run does not reach them),
        ``steady_state_error_counts``, ``saturated_time_s`` (output at its 16-bit limit), ``duration_s``,
        ``samples``, ``period_s``."""
        from axislab.results import jsonable

        info, r = self.step_info(), self.response
        sse = info["steady_state_error"]
        period = float(r.sample_time[1] - r.sample_time[0]) if len(r.sample_time) > 1 else None
        return jsonable({
            "name": self.name, "status": self.status, "kp": self.filter.kp, "ki": self.filter.ki,
            "kd": self.filter.kd, "lim": self.filter.lim,
            "zero": None if self.filter.ki or not self.filter.kp + self.filter.kd else self.filter.zero(),
            "rise_time_s": info["rise_time"], "overshoot_percent": info["overshoot_percent"],
            "settling_time_s": info["settling_time"],
            "steady_state_error_counts": None if sse is None else sse * self.counts_per_unit,
            "saturated_time_s": float(np.count_nonzero(r.saturated)) * (period or 0.0),
            "duration_s": None if period is None else len(r.sample_time) * period,
            "samples": len(r.sample_time), "period_s": period,
        })

    def table(self):
        """The run as a one-row table (the columns of ``axislab design card``)."""
        return card_table([self])

    def timeseries(self):
        """``time_s`` (each plant step), ``reference_counts``, ``output_counts``, ``command_counts`` (the held
        card output, plant input / output_scale) and ``saturated`` (1 where the output is at its limit)."""
        r = self.response
        n = len(r.time)
        per = max(1, n // max(1, len(r.sample_time)))
        held = lambda x: np.repeat(np.asarray(x, float), per)[:n]  # noqa: E731
        return {"time_s": r.time, "reference_counts": held(r.reference) * self.counts_per_unit,
                "output_counts": np.asarray(r.output) * self.counts_per_unit,
                "command_counts": held(r.command) / self.output_scale, "saturated": held(r.saturated)}

    def figures(self):
        """``{NAME-response: ...}``: output and reference against time, and the card's output."""
        from axislab.plot import figure

        fig = figure(7.0, 5.5)
        ax, ax_u = fig.subplots(2, 1, sharex=True, height_ratios=[2, 1])
        ts = self.timeseries()
        ax.plot(ts["time_s"], ts["output_counts"], label="output")
        ax.plot(ts["time_s"], ts["reference_counts"], ":", color="0.4", label="reference")
        ax.set_ylabel("position [counts]")
        ax.set_title(f"{self.name} ({self.status})")
        ax.legend(loc="best")
        ax_u.plot(ts["time_s"], ts["command_counts"], lw=0.8)
        ax_u.axhline(OUTPUT_LIMIT, color="C3", lw=0.6, ls="--")
        ax_u.axhline(-OUTPUT_LIMIT, color="C3", lw=0.6, ls="--")
        ax_u.set_ylabel("card output [counts]")
        ax_u.set_xlabel("time [s]")
        for a in (ax, ax_u):
            a.grid(True, alpha=0.3)
        return {f"{self.name}-response": fig}


CARD_COLUMNS = [("filter", "name", str), ("zero (4.8)", "zero", fixed(6)), ("status", "status", str),
                ("rise [s]", "rise_time_s", general(4)), ("overshoot [%]", "overshoot_percent", general(3)),
                ("settle [s]", "settling_time_s", general(4)), ("ss error [counts]", "steady_state_error_counts",
                                                                 general(3)),
                ("saturated [s]", "saturated_time_s", general(3))]


def card_table(runs):
    """The table of ``axislab design card``: one row per :class:`CardRun`."""
    return text_table([r.to_dict() for r in runs], CARD_COLUMNS, left=1)


def card_run(filter, plant, reference, period, *, counts_per_unit, output_scale, name=None, substeps=1,
             input_limit=None):
    """Run ``filter`` against ``plant`` (:meth:`ServoCardFilter.simulate`) and wrap it as a :class:`CardRun`.

    Parameters are those of :meth:`ServoCardFilter.simulate`; ``name`` defaults to the filter's label.
    """
    if not isinstance(filter, ServoCardFilter):
        raise TypeError(f"filter: expected a ServoCardFilter, not {type(filter).__name__}")
    r = filter.simulate(plant, reference, period, counts_per_unit=counts_per_unit, output_scale=output_scale,
                        substeps=substeps, input_limit=input_limit)
    return CardRun(filter.label if name is None else str(name), filter, r, float(counts_per_unit),
                   float(output_scale))


@dataclasses.dataclass(frozen=True, eq=False)
class CardSearch(Result):
    """The outcome of :func:`search_pd`: the best filter, whether it meets the spec, every candidate.

    Attributes
    ----------
    best : ServoCardFilter
    feasible : bool
        Whether some candidate met the spec (then ``best`` rises fastest among them).
    step : dict
        The best run's step metrics in plant units (:func:`axislab.design.sampled.step_info`).
    candidates : tuple
        ``(kp, kd, meets_spec, status)`` per candidate run.
    spec : dict
        ``max_overshoot_percent`` and ``max_steady_state_error`` (plant units).
    counts_per_unit : float
        The scaling the search ran with (errors in the JSON are in counts).
    """

    best: ServoCardFilter
    feasible: bool
    step: dict
    candidates: tuple
    spec: dict
    counts_per_unit: float = 1.0

    @property
    def name(self):
        """``search``."""
        return "search"

    @property
    def status(self):
        """``"ok"`` when some candidate met the spec, ``"infeasible"`` when none did (``best`` is then the
        candidate with the least overshoot)."""
        return "ok" if self.feasible else "infeasible"

    def to_dict(self):
        """``name``, ``status``, ``feasible``, the best ``kp``, ``kd``, ``zero`` and its ``rise_time_s``,
        ``overshoot_percent``, ``settling_time_s``, ``steady_state_error_counts``; ``spec``
        (``max_overshoot_percent``, ``max_steady_state_error_counts``), ``candidates_run`` and
        ``candidates`` (``kp``, ``kd``, ``meets_spec``, ``status`` each)."""
        from axislab.results import jsonable

        cpu = self.counts_per_unit
        sse = self.step.get("steady_state_error")
        b = self.best
        return jsonable({
            "name": self.name, "status": self.status, "feasible": bool(self.feasible), "kp": b.kp, "kd": b.kd,
            "zero": b.zero() if b.kp + b.kd else None, "rise_time_s": self.step.get("rise_time"),
            "overshoot_percent": self.step.get("overshoot_percent"),
            "settling_time_s": self.step.get("settling_time"),
            "steady_state_error_counts": None if sse is None else sse * cpu,
            "spec": {"max_overshoot_percent": self.spec["max_overshoot_percent"],
                     "max_steady_state_error_counts": self.spec["max_steady_state_error"] * cpu},
            "candidates_run": len(self.candidates),
            "candidates": [{"kp": kp, "kd": kd, "meets_spec": bool(ok), "status": st}
                           for kp, kd, ok, st in self.candidates],
        })

    def table(self):
        """One line: how many pairs were run and whether the spec was met."""
        verdict = "spec met" if self.feasible else "INFEASIBLE: no pair met the spec, least overshoot shown"
        return (f"search over {len(self.candidates)} (Kp, Kd) pairs: {verdict} (best {self.best.label}; "
                f"overshoot <= {self.spec['max_overshoot_percent']:g} %, "
                f"|ss error| <= {self.spec['max_steady_state_error'] * self.counts_per_unit:g} counts)")


def _gain_values(key, values):
    if values is None:
        return None
    try:
        values = list(values)
    except TypeError:
        raise InputError(key, values, "a list of integer gains") from None
    if not values:
        raise InputError(key, values, "a non-empty list of integer gains")
    return [_gain(f"{key}[{i}]", g) for i, g in enumerate(values)]


def search_pd(plant, reference, period, *, counts_per_unit, output_scale, max_overshoot_percent=0.5,
              max_steady_state_error=None, kp_values=None, kd_values=None, input_limit=None, refine=True):
    """Search integer (Kp, Kd) for the fastest rise that meets overshoot and error limits.

    Every candidate runs in the core against ``plant`` with the card's quantisation and
    saturations (eq 4.7 as the card computes it). The objective is the 10-90 % rise time among
    candidates whose overshoot and steady-state error are within the spec; if none is, the result
    is marked infeasible and holds the candidate with the least overshoot (or, if every run diverged,
    the first one).

    Parameters
    ----------
    plant : control.TransferFunction
        Continuous plant from the held card output (after ``output_scale``) to position.
    reference : array_like
        The move at the card's rate, in plant output units; its last value, the target, must not be 0.
    period : float
        The card's sample period [s] (1e-4 s in the thesis).
    counts_per_unit, output_scale : float
        See the module's note on scaling.
    max_overshoot_percent, max_steady_state_error : float
        The spec; the error limit (plant units) defaults to one encoder count.
    kp_values, kd_values : sequence of int, optional
        The grid; log-spaced integers over the card's range by default.
    refine : bool
        After the grid, search Kp and then Kd between the best point's grid neighbours.

    Returns
    -------
    CardSearch
        :class:`~axislab.InputError` for bad arguments, or a grid whose runs would take more than
        :data:`MAX_SEARCH_SAMPLES` controller samples in all.
    """
    reference = _reference(reference)
    cpu = v.positive("counts_per_unit", counts_per_unit)
    scale = v.positive("output_scale", output_scale)
    max_overshoot_percent = v.non_negative("max_overshoot_percent", max_overshoot_percent)
    final = float(reference[-1])
    if final == 0:
        raise InputError("reference[-1]", final, "a non-zero final value (a move)")
    if max_steady_state_error is None:
        max_steady_state_error = 1.0 / cpu
    max_steady_state_error = v.positive("max_steady_state_error", max_steady_state_error)
    if not isinstance(refine, bool):
        raise TypeError(f"refine: expected True or False, not {type(refine).__name__}")
    grid = lambda n: sorted({int(round(x)) for x in np.geomspace(1, MAX_GAIN, n)})  # noqa: E731
    kps = _gain_values("kp_values", kp_values) or grid(14)
    kds = _gain_values("kd_values", kd_values) or [0] + grid(10)
    runs = len(kps) * len(kds) + (26 if refine else 0)
    if runs * reference.size > MAX_SEARCH_SAMPLES:
        raise InputError("len(kp_values) * len(kd_values) * len(reference)", runs * reference.size,
                         f"at most {MAX_SEARCH_SAMPLES} controller samples in all "
                         f"({runs} runs of {reference.size} samples asked)")
    rows, seen = [], set()

    def run(pairs):
        for kp, kd in pairs:
            if (kp, kd) in seen:
                continue
            seen.add((kp, kd))
            f = ServoCardFilter(kp=kp, kd=kd)
            r = f.simulate(plant, reference, period, counts_per_unit=cpu, output_scale=scale,
                           input_limit=input_limit)
            info = r.step_info(final)
            ok = (r.status == "ok" and info["rise_time"] is not None
                  and info["overshoot_percent"] <= max_overshoot_percent
                  and abs(info["steady_state_error"]) <= max_steady_state_error)
            rows.append((f, info, ok, r.status))

    def best_row():
        good = [row for row in rows if row[2]]
        if good:
            return min(good, key=lambda row: (row[1]["rise_time"], row[0].kp)), True
        finite = [row for row in rows if row[3] == "ok" and row[1]["overshoot_percent"] is not None]
        if not finite:
            return rows[0], False
        return min(finite, key=lambda row: (row[1]["overshoot_percent"], abs(row[1]["steady_state_error"]))), False

    run(itertools.product(kps, kds))
    if refine:
        # The coarse grid brackets the best gains; search each gain between its grid neighbours.
        for gains, index in ((kps, 0), (kds, 1)):
            b = best_row()[0][0]
            g = (b.kp, b.kd)[index]
            i = gains.index(g) if g in gains else 0
            lo, hi = gains[max(i - 1, 0)], gains[min(i + 1, len(gains) - 1)]
            values = sorted({int(round(x)) for x in np.linspace(lo, hi, 13)})
            run([(x, b.kd) if index == 0 else (b.kp, x) for x in values])
    best, feasible = best_row()
    spec = {"max_overshoot_percent": max_overshoot_percent, "max_steady_state_error": max_steady_state_error}
    return CardSearch(best=best[0], feasible=feasible, step=best[1],
                      candidates=tuple((f.kp, f.kd, ok, st) for f, _, ok, st in rows), spec=spec,
                      counts_per_unit=cpu)


def _reference(reference):
    """The move as a finite, non-empty 1-D float array."""
    try:
        a = np.asarray(reference, dtype=float)
    except (TypeError, ValueError):
        raise InputError("reference", reference, "an array of numbers (the move at the card's rate)") from None
    if a.ndim != 1 or a.size == 0:
        raise InputError("reference", f"shape {a.shape}", "a non-empty 1-D array")
    bad = ~np.isfinite(a)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise InputError(f"reference[{i}]", float(a[i]), "a finite number")
    return a
