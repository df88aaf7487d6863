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

import control
import numpy as np

from axislab.design import sampled
from axislab.exceptions import InputError

#: The card's gain range (Oei 1996 section 4.3: "any integer value between 0 and 25000").
MAX_GAIN = 25000
#: The 16-bit output range of the card.
OUTPUT_LIMIT = 32767


def _gain(key, value):
    if isinstance(value, bool) or not float(value).is_integer() or not 0 <= value <= MAX_GAIN:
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
        if isinstance(self.lim, bool) or not float(self.lim).is_integer() or not 0 <= self.lim <= 32767:
            raise InputError("lim", self.lim, "an integer in 0..32767")
        object.__setattr__(self, "lim", int(self.lim))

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
        return sampled.card_controller(self.kp, self.ki, self.kd, self.lim, counts_per_unit, output_scale)

    def simulate(self, plant, reference, period, *, counts_per_unit, output_scale, substeps=1,
                 input_limit=None):
        """Run the card against ``plant`` for the controller-rate ``reference`` (in plant units).

        The error is quantised to counts, the accumulator and output saturate at 16 bits, the
        output times ``output_scale`` is held for one period (ZOH). Returns a
        :class:`~axislab.design.sampled.LoopResponse`.
        """
        return sampled.run_loop(plant, self.controller(counts_per_unit, output_scale), reference, period,
                                substeps=substeps, input_limit=input_limit)


@dataclasses.dataclass(frozen=True)
class CardSearch:
    """The outcome of :func:`search_pd`: the best filter, whether it meets the spec, every candidate."""

    best: ServoCardFilter
    feasible: bool
    step: dict
    candidates: tuple
    spec: dict

    def summary(self):
        """Plain values for JSON."""
        return {"kp": self.best.kp, "kd": self.best.kd, "zero": self.best.zero(), "feasible": self.feasible,
                **{k: v for k, v in self.step.items()}, "spec": self.spec,
                "candidates_run": len(self.candidates)}


def search_pd(plant, reference, period, *, counts_per_unit, output_scale, max_overshoot_percent=0.5,
              max_steady_state_error=None, kp_values=None, kd_values=None, input_limit=None, refine=True):
    """Search integer (Kp, Kd) for the fastest rise that meets overshoot and error limits.

    Every candidate runs in the core against ``plant`` with the card's quantisation and
    saturations (eq 4.7 as the card computes it). The objective is the 10-90 % rise time among
    candidates whose overshoot and steady-state error are within the spec; if none is, the result
    is marked infeasible and holds the candidate with the least overshoot.

    Parameters
    ----------
    plant : control.TransferFunction
        Continuous plant from the held card output (after ``output_scale``) to position.
    reference : array_like
        The move at the card's rate, in plant output units.
    period : float
        The card's sample period [s] (1e-4 s in the thesis).
    counts_per_unit, output_scale : float
        See the module's note on scaling.
    max_overshoot_percent, max_steady_state_error : float
        The spec; the error limit defaults to one encoder count.
    kp_values, kd_values : sequence of int, optional
        The grid; log-spaced integers over the card's range by default.
    refine : bool
        After the grid, search Kp and then Kd between the best point's grid neighbours.

    Returns
    -------
    CardSearch
    """
    reference = np.asarray(reference, dtype=float)
    final = float(reference[-1])
    if final == 0:
        raise InputError("reference[-1]", final, "a non-zero final value (a move)")
    if max_steady_state_error is None:
        max_steady_state_error = 1.0 / counts_per_unit
    grid = lambda n: sorted({int(round(v)) for v in np.geomspace(1, MAX_GAIN, n)})  # noqa: E731
    kps = list(kp_values) if kp_values is not None else grid(14)
    kds = list(kd_values) if kd_values is not None else [0] + grid(10)
    rows, seen = [], set()

    def run(pairs):
        for kp, kd in pairs:
            if (kp, kd) in seen:
                continue
            seen.add((kp, kd))
            f = ServoCardFilter(kp=kp, kd=kd)
            r = f.simulate(plant, reference, period, counts_per_unit=counts_per_unit, output_scale=output_scale,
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
        return min(finite, key=lambda row: (row[1]["overshoot_percent"], abs(row[1]["steady_state_error"]))), False

    run(itertools.product(kps, kds))
    if refine:
        # The coarse grid brackets the best gains; search each gain between its grid neighbours.
        for gains, index in ((kps, 0), (kds, 1)):
            b = best_row()[0][0]
            g = (b.kp, b.kd)[index]
            i = gains.index(g) if g in gains else 0
            lo, hi = gains[max(i - 1, 0)], gains[min(i + 1, len(gains) - 1)]
            values = sorted({int(round(v)) for v in np.linspace(lo, hi, 13)})
            run([(v, b.kd) if index == 0 else (b.kp, v) for v in values])
    best, feasible = best_row()
    spec = {"max_overshoot_percent": max_overshoot_percent, "max_steady_state_error": max_steady_state_error}
    return CardSearch(best=best[0], feasible=feasible, step=best[1],
                      candidates=tuple((f.kp, f.kd, ok, st) for f, _, ok, st in rows), spec=spec)
