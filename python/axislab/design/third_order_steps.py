"""Step-response families of Pasch's third-order position loop, run in the compiled core.

The loop of Pasch (1984) Fig 26: the velocity servo (a second-order block, ch. 4: 3 Hz,
ζ = 0.2) and an integrator, in series with the gain ``K Kc Ke``; the position fed back through
``1 + Kv s + Ka s²`` realised by backward differences at the sample period (eq ii3). Its closed loop
is eq 48; the gains put its characteristic polynomial at eq 28's ``s³ + Aωs² + Bω²s + ω³``
(eqs 50-52). Families along the no-velocity-reversal border (Fig 34), along the three-real-root
border (Fig 37) and against the sample period (Fig 39) are each a list of runs of that loop.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import control
import numpy as np

from axislab import plot
from axislab._validate import finite, positive
from axislab.design import sampled, third_order
from axislab.exceptions import InputError
from axislab.results import Result

#: Pasch's listed constants: Kc = 636 counts/rad and Ke = 1.56 (Pasch 1984, ch. 5, "values of system
#: constants"); their product is the loop constant. The 10 Hz design (ω = 64 rad/s) follows.
PASCH_LOOP_CONSTANT = 636.0 * 1.56



def _forward_path(loop_constant, natural_frequency, damping_ratio):
    wn, z = natural_frequency, damping_ratio
    return control.tf([loop_constant * wn**2], [1, 2 * z * wn, wn**2, 0])


@functools.lru_cache(maxsize=64)
def _plant_zoh(loop_constant, natural_frequency, damping_ratio, step):
    """The forward path of Fig 26 discretised at ``step``: the same for every member of a family."""
    return sampled.zoh_matrices(_forward_path(loop_constant, natural_frequency, damping_ratio), step)


@dataclasses.dataclass(frozen=True)
class ThirdOrderLoop:
    """The linearised loop of Fig 26 with its sampling.

    Parameters
    ----------
    omega : float
        eq 28's ω [rad/s] (64 rad/s: the thesis's 10 Hz cutoff).
    natural_frequency, damping_ratio : float
        The velocity servo's second-order block (ch. 4: 3 Hz and 0.2).
    loop_constant : float
        ``Kc Ke``, the plant's gain from command to position [counts per unit command · s].
    period : float
        Sample period of the difference equations [s] (2 ms in the thesis).
    substeps : int
        Plant steps recorded per sample.
    input_limit, resolution : float, optional
        Amplifier saturation on the command and encoder counts per unit of position.

    Examples
    --------
    >>> loop = ThirdOrderLoop(period=1e-4)
    >>> r = loop.step(3.0, 3.0, size=50.0, duration=0.5)
    >>> round(float(r.output[-1]), 2)
    50.0
    """

    omega: float = 64.0
    natural_frequency: float = 2 * math.pi * 3.0
    damping_ratio: float = 0.2
    loop_constant: float = PASCH_LOOP_CONSTANT
    period: float = 2e-3
    substeps: int = 4
    input_limit: float | None = None
    resolution: float | None = None

    def __post_init__(self):
        for k in ("omega", "natural_frequency", "loop_constant", "period"):
            positive(k, getattr(self, k))
        if not finite("damping_ratio", self.damping_ratio) >= 0:
            raise InputError("damping_ratio", self.damping_ratio, "a number >= 0")
        if isinstance(self.substeps, bool) or not isinstance(self.substeps, int) or not 1 <= self.substeps <= 1000:
            raise InputError("substeps", self.substeps, "an integer in 1..1000")
        for k in ("input_limit", "resolution"):
            if getattr(self, k) is not None:
                positive(k, getattr(self, k))

    def plant(self):
        """Command → position: ``Kc Ke ωn² / (s (s² + 2ζωn s + ωn²))`` (Fig 26's forward path)."""
        return _forward_path(self.loop_constant, self.natural_frequency, self.damping_ratio)

    def gains(self, A, B):
        """``(K, Kv, Ka)`` that place eq 48's poles at eq 28 for ``(A, B)`` (eqs 50-52)."""
        K = third_order.loop_gain_for_bandwidth(self.omega, self.loop_constant, 1.0, self.natural_frequency)
        g = third_order.state_feedback_gains(K, self.loop_constant, 1.0, self.natural_frequency,
                                             self.damping_ratio, A=A, B=B)
        return K, g.Kv, g.Ka

    def step(self, A, B, *, size=50.0, duration=0.13, period=None):
        """The step response of the sampled loop for ``(A, B)``; a :class:`~sampled.LoopResponse`."""
        period = self.period if period is None else positive("period", period)
        K, kv, ka = self.gains(A, B)
        samples = positive("duration", duration) / period
        if not samples * self.substeps <= sampled.MAX_STEPS:
            raise InputError("duration", duration, f"at most {sampled.MAX_STEPS} plant steps "
                             f"({samples * self.substeps:.3g} asked at period {period:g} s, substeps {self.substeps})")
        n = max(2, int(round(samples)))
        return sampled.run_discrete(self._matrices(period), sampled.feedback_controller(K, kv, ka, period),
                                    np.full(n, finite("size", size)), period, substeps=self.substeps,
                                    input_limit=self.input_limit, resolution=self.resolution)

    def _matrices(self, period):
        return _plant_zoh(self.loop_constant, self.natural_frequency, self.damping_ratio, period / self.substeps)


@dataclasses.dataclass(frozen=True, eq=False)
class StepFamily(Result):
    """A family of step responses with the parameter that distinguishes each one (Figs 34, 37, 39).

    Attributes
    ----------
    title : str
    labels : tuple of str
        Each member's parameter (``A=2.10``, ``T=2 ms``).
    responses : tuple of axislab.design.sampled.LoopResponse
    size : float
        The step [counts].
    name : str
        ``family-no-reversal``, ``family-three-real``, ``family-sample-period``, ...
    """

    title: str
    labels: tuple
    responses: tuple
    size: float
    name: str = "family"

    @property
    def status(self):
        """``"ok"``, or ``"diverged"`` when a member's loop left its bound (that run stops there)."""
        return next((r.status for r in self.responses if r.status != "ok"), "ok")

    def rows(self):
        """One dict per member: ``member``, ``status`` and :func:`~axislab.design.sampled.step_info`'s
        ``rise_time``, ``overshoot_percent``, ``settling_time``, ``steady_state_error`` (counts)."""
        return [{"member": lab, "status": r.status, **r.step_info(self.size)}
                for lab, r in zip(self.labels, self.responses)]

    def to_dict(self):
        """``name``, ``title``, ``status``, ``step_size_counts`` and ``members``: per member ``member``,
        ``status``, ``rise_time_s``, ``overshoot_percent``, ``settling_time_s`` (null where not reached),
        ``steady_state_error_counts``."""
        members = [{"member": r["member"], "status": r["status"], "rise_time_s": r["rise_time"],
                    "overshoot_percent": r["overshoot_percent"], "settling_time_s": r["settling_time"],
                    "steady_state_error_counts": r["steady_state_error"]} for r in self.rows()]
        return {"name": self.name, "title": self.title, "status": self.status, "step_size_counts": self.size,
                "members": members}

    def table(self):
        """The title and one row per member."""
        from axislab.tables import general, text_table

        cols = [("member", "member", str), ("status", "status", str), ("rise [s]", "rise_time_s", general(4)),
                ("overshoot [%]", "overshoot_percent", general(3)), ("settle 2% [s]", "settling_time_s",
                                                                    general(4))]
        return f"{self.title}\n" + text_table(self.to_dict()["members"], cols)

    def timeseries(self):
        """Every member in one long table: ``time_s``, ``member`` (the index into ``labels``),
        ``position_counts`` and ``command_counts`` (the held command to the velocity servo, in D/A counts:
        Ke is per count), member after member (their time steps differ where the sample period does)."""
        cols = {"time_s": [], "member": [], "position_counts": [], "command_counts": []}
        for i, r in enumerate(self.responses):
            n = len(r.time)
            per = max(1, n // max(1, len(r.sample_time)))
            cols["time_s"].append(r.time)
            cols["member"].append(np.full(n, i))
            cols["position_counts"].append(r.output)
            cols["command_counts"].append(np.repeat(np.asarray(r.command, float), per)[:n])
        return {k: np.concatenate(v) for k, v in cols.items()}

    def figures(self):
        """``{name: Figure}``: each response offset along the vertical axis, like the thesis's cube plots."""
        fig = plot.figure(7.0, 6.0)
        ax = fig.add_subplot()
        for i, (lab, r) in enumerate(zip(self.labels, self.responses)):
            off = i * 0.25 * self.size
            ax.plot(r.time, r.output + off, lw=1)
            ax.text(r.time[-1], r.output[-1] + off, f" {lab}", fontsize=7, va="center")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("position (offset per member)")
        ax.set_title(self.title)
        ax.grid(True, alpha=0.3)
        return {self.name: fig}

    def plot(self):
        """The figures of :meth:`figures` as a list."""
        return list(self.figures().values())


#: Most members of one family (each a run of the loop).
MAX_MEMBERS = 1000


def _family(loop, title, labels, points, size, duration, periods=None, name="family"):
    if loop is not None and not isinstance(loop, ThirdOrderLoop):
        raise TypeError(f"loop: expected a ThirdOrderLoop, not {type(loop).__name__}")
    if len(points) > MAX_MEMBERS:
        raise InputError("n", len(points), f"at most {MAX_MEMBERS} members")
    size = finite("size", size)
    periods = periods or [None] * len(points)
    runs = tuple(loop.step(A, B, size=size, duration=duration, period=p) for (A, B), p in zip(points, periods))
    return StepFamily(title, tuple(labels), runs, float(size), name)


def no_reversal_family(loop=None, n=20, *, size=50.0, duration=0.13):
    """Fig 34: step responses at the points of Fig 33 (A = 0.15 k on the no-reversal border)."""
    loop = loop or ThirdOrderLoop(period=1e-4)
    rows = third_order.border_table_no_reversal(n)
    pts = [(r.A, r.B) for r in rows]
    return _family(loop, "no-velocity-reversal border (Fig 34)", [f"A={a:.2f}" for a, _ in pts], pts, size,
                   duration, name="family-no-reversal")


def three_real_family(loop=None, n=20, *, size=50.0, duration=0.13):
    """Fig 37: step responses at the points of Fig 36 (the three-real-root border)."""
    loop = loop or ThirdOrderLoop(period=1e-4)
    rows = third_order.border_table_three_real(n)
    pts = [(r.A, r.B) for r in rows]
    return _family(loop, "three-real-root border (Fig 37)", [f"A={a:.2f}" for a, _ in pts], pts, size,
                   duration, name="family-three-real")


def sample_period_family(loop=None, periods=(1e-3, 1.5e-3, 2e-3, 2.5e-3, 3e-3, 3.5e-3, 4e-3), *, A=3.0, B=3.0,
                         size=50.0, duration=0.13):
    """Fig 39: the equal-root loop (A = B = 3) with difference equations at each sample period."""
    loop = loop or ThirdOrderLoop()
    try:
        periods = [positive(f"periods[{i}]", p) for i, p in enumerate(periods)]
    except TypeError:
        raise InputError("periods", periods, "a list of sample periods [s]") from None
    if not periods:
        raise InputError("periods", periods, "at least one sample period")
    return _family(loop, f"sample period, A={A:g}, B={B:g} (Fig 39)", [f"T={p * 1e3:g} ms" for p in periods],
                   [(A, B)] * len(periods), size, duration, periods, name="family-sample-period")
