"""The thesis's two bend algorithms (Oei 1996, sections 5.4-5.5) and one that learns the part.

- :func:`proportional`: ``Θ_c[i+1] = Θ_c[i] + b ε[i]`` (eq 5.3) from ``Θ_c[0] = Θ_desired`` (eq 5.4),
  with the optional bound on the error used (section 5.4.1's 10° limit);
- :func:`curvature`: ``Θ[i+1] = 2 atan(tan(Θ[i]/2) + tan(ε[i]/2))`` (eq 5.13) from ``Θ[0] =
  Θ_desired`` (eq 5.14), the curvature compensation of eqs 5.7-5.9 mapped to angles by eq 5.10;
- :func:`learning` (beyond the thesis): fits the part's own springback law (Fig 5.1 with hardening,
  :mod:`~axislab.bending.springback_fit`) to its bends so far and bends to the smallest command that
  brings any law consistent with them to the edge of the band: a secant through the last two bends
  that cannot overshoot.

All three stop when the measured error is within the tolerance (status ``ok``), when a bend overshoots the
target by more than the tolerance (``overshoot``: reported, never corrected by bending back, which
would strain-harden the part), or at the iteration limit without reaching the tolerance
(``not_converged``); a run whose arm diverged stops there (``diverged``). Only ``ok`` is a part within
tolerance; the others make ``axislab bend`` exit 3.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from axislab.bending._checks import angle, finite, positive, whole
from axislab.bending.cell import MAX_BENDS, BendingCell, check_budget
from axislab.exceptions import InputError
from axislab.results import Result
from axislab.tables import fixed, text_table

#: A bend run's statuses: within tolerance, past it (for good), still short at the iteration limit, or
#: stopped because the arm's loop diverged.
STATUSES = ("ok", "overshoot", "not_converged", "diverged")
#: The largest command the arm is given [deg].
MAX_COMMAND = 179.0
#: How many noise bands below ``target + tolerance`` the learning algorithm's worst consistent law aims.
AIM_BANDS = 1.5

ITERATION_COLUMNS = [
    ("bend", "step", str),
    ("commanded [deg]", "commanded_deg", fixed(2)),
    ("measured [deg]", "measured_deg", fixed(2)),
    ("error [deg]", "error_deg", fixed(2)),
    ("time [s]", "elapsed_s", fixed(2)),
    ("true [deg]", "true_deg", fixed(2)),
]


@dataclasses.dataclass(frozen=True)
class Iteration:
    """One row of Tables 5.2, 5.3 and 5.5: the bend number, the command, the measured angle and its
    error against the target, the time since the sequence began, the part's true unloaded angle (what a
    protractor would read) and the angle it was held at (the arm's farthest), all in degrees and seconds."""

    step: int
    commanded_deg: float
    measured_deg: float
    error_deg: float
    elapsed_s: float
    true_deg: float
    held_deg: float

    def to_dict(self):
        """The row for JSON (the field names, which carry their units)."""
        return dataclasses.asdict(self)


@dataclasses.dataclass(frozen=True, eq=False)
class BendRun(Result):
    """A bend to one target: every iteration and how it ended.

    Attributes
    ----------
    algorithm : str
        ``"proportional"``, ``"curvature"`` or ``"learning"``.
    target : float
        [deg].
    status : str
        One of :data:`STATUSES`: ``"ok"`` (measured within the tolerance), ``"overshoot"``,
        ``"not_converged"`` or ``"diverged"`` (the arm's loop).
    iterations : tuple of Iteration
    material : str
        The material's name.
    parameters : dict
        The algorithm's settings (``gain``, ``tolerance_deg``, ``bound_deg``, ``max_iterations``,
        ``noise_deg``; ``None`` where the algorithm has no such setting).
    name : str
        For tables and file names; ``"45deg"`` by default (``"45deg-part-3"`` in a batch).
    part : int or None
        The part's number in a batch (from 1).
    moves : tuple of ArmMove
        The arm's moves, one per bend, when they were kept (``keep_moves``); else empty.
    move_starts : tuple of float
        When each kept move began, in the sequence's time [s].
    """

    algorithm: str
    target: float
    status: str
    iterations: tuple
    material: str
    parameters: dict
    name: str = ""
    part: int | None = None
    moves: tuple = ()
    move_starts: tuple = ()

    def __post_init__(self):
        if self.part is not None:
            object.__setattr__(self, "part", whole("part", self.part))
        if not isinstance(self.name, str):
            raise InputError("name", self.name, "a string")
        if not self.name:
            object.__setattr__(self, "name", f"{self.target:g}deg" + (f"-part-{self.part}" if self.part else ""))

    @property
    def bends(self):
        """How many bends the run made."""
        return len(self.iterations)

    @property
    def final_measured(self):
        """The last measured angle [deg]."""
        return self.iterations[-1].measured_deg

    @property
    def final_true(self):
        """The part's true last unloaded angle [deg] (what a protractor would read)."""
        return self.iterations[-1].true_deg

    @property
    def elapsed(self):
        """Time of the whole sequence [s]."""
        return self.iterations[-1].elapsed_s

    def to_dict(self):
        """``name``, ``algorithm``, ``target_deg``, ``part`` (``None`` outside a batch), ``status``,
        ``material``, ``parameters`` (``gain``, ``tolerance_deg``, ``bound_deg``, ``max_iterations``,
        ``noise_deg``; ``None`` where the algorithm has no such setting), ``bends``, ``final_measured_deg``,
        ``final_true_deg``, ``final_error_deg`` (target minus the last measured angle), ``elapsed_s``
        and ``iterations`` (each with ``step``, ``commanded_deg``, ``measured_deg``, ``error_deg``,
        ``elapsed_s``, ``true_deg``, ``held_deg``)."""
        return {"name": self.name, "algorithm": self.algorithm, "target_deg": self.target, "part": self.part,
                "status": self.status, "material": self.material, "parameters": dict(self.parameters),
                "bends": self.bends, "final_measured_deg": self.final_measured, "final_true_deg": self.final_true,
                "final_error_deg": self.target - self.final_measured, "elapsed_s": self.elapsed,
                "iterations": [it.to_dict() for it in self.iterations]}

    def headline(self):
        """One line: the target, the status, the bends and the time (``45°: ok after 4 bends, 9.16 s``)."""
        part = f" part {self.part}" if self.part else ""
        return f"{self.target:g}°{part}: {self.status} after {self.bends} bends, {self.elapsed:.2f} s"

    def table(self):
        """The headline and one row per bend (Tables 5.2, 5.3, 5.5)."""
        return self.headline() + "\n" + text_table([it.to_dict() for it in self.iterations], ITERATION_COLUMNS,
                                                     left=1)

    def figures(self):
        """``{"bends": Figure}``: overbend ('x') and measured (stems) angles against the bend number, as
        Figs 5.7, 5.8 and 5.13; with kept moves also ``"arm"``: the arm's angle through the sequence."""
        from axislab import plot

        fig = plot.figure(7.0, 4.5)
        ax = fig.add_subplot()
        steps = [it.step for it in self.iterations]
        ax.plot(steps, [it.commanded_deg for it in self.iterations], "x", ms=8, label="overbend (commanded)")
        ax.stem(steps, [it.measured_deg for it in self.iterations], label="measured")
        ax.axhline(self.target, ls=":", color="0.3", label="desired")
        ax.set_xticks(steps)            # bends are whole: no 1.5 or 2.5 on the axis
        ax.set_xlabel("bend")
        ax.set_ylabel("angle [deg]")
        ax.set_title(f"{self.algorithm} algorithm, {self.target:g}° ({self.status})")
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
        figs = {"bends": fig}
        if self.moves:
            fig = plot.figure(7.0, 4.5)
            ax = fig.add_subplot()
            for k, (t0, m) in enumerate(zip(self.move_starts, self.moves)):
                ax.plot(t0 + m.time, m.angle, color="C0", lw=1, label="arm" if k == 0 else None)
                ax.plot(t0 + m.time, m.reference, ":", color="0.4", lw=0.8, label="move" if k == 0 else None)
            ax.axhline(self.target, ls=":", color="0.3", lw=0.8)
            ax.set_xlabel("time [s]")
            ax.set_ylabel("arm angle [deg]")
            ax.set_title(f"arm moves of the {self.target:g}° sequence (measuring between them)")
            ax.legend(fontsize=8)
            ax.grid(True, alpha=0.3)
            figs["arm"] = fig
        return figs

    def plot(self):
        """The figures of :meth:`figures` as a list."""
        return list(self.figures().values())

    def timeseries(self):
        """With kept moves: ``time_s`` (since the sequence began; the arm is measuring in the gaps),
        ``bend``, ``angle_deg`` and ``reference_deg`` of every move in turn; else ``None``."""
        if not self.moves:
            return None
        return {"time_s": np.concatenate([t0 + m.time for t0, m in zip(self.move_starts, self.moves)]),
                "bend": np.concatenate([np.full(len(m.time), k + 1) for k, m in enumerate(self.moves)]),
                "angle_deg": np.concatenate([m.angle for m in self.moves]),
                "reference_deg": np.concatenate([m.reference for m in self.moves])}


def _check(cell, target, tolerance, max_iterations, keep_moves):
    if not isinstance(cell, BendingCell):
        raise InputError("cell", cell, "an axislab.bending.cell.BendingCell")
    target = angle("angle", target)
    tolerance = positive("tolerance", tolerance)
    max_iterations = whole("max_iterations", max_iterations, 1, MAX_BENDS)
    if not isinstance(keep_moves, bool):
        raise InputError("keep_moves", keep_moves, "True or False")
    check_budget(cell.arm, max_iterations, keep_moves=keep_moves)
    return target, tolerance, max_iterations


def _run(cell, target, tolerance, max_iterations, next_command, name, parameters, keep_moves, part, label,
         first=None):
    rows, moves, starts = [], [], []
    commanded, elapsed, status = (target if first is None else first), 0.0, "not_converged"
    for i in range(max_iterations):
        b = cell.bend(commanded)
        if keep_moves:
            moves.append(b.move)
            starts.append(elapsed + b.move_start)
        elapsed += b.elapsed
        if b.move.status != "ok":
            rows.append(Iteration(i + 1, commanded, b.measurement.angle, math.nan, elapsed, b.unloaded, b.held))
            status = b.move.status
            break
        error = target - b.measurement.angle
        rows.append(Iteration(i + 1, commanded, b.measurement.angle, error, elapsed, b.unloaded, b.held))
        if abs(error) <= tolerance:
            status = "ok"
            break
        if error < -tolerance:
            status = "overshoot"
            break
        commanded = min(next_command(commanded, error, rows), MAX_COMMAND)
    return BendRun(name, target, status, tuple(rows), cell.material.name, parameters, name=label, part=part,
                   moves=tuple(moves), move_starts=tuple(starts))


def proportional(cell, target, *, gain=0.75, tolerance=0.5, bound=None, max_iterations=10, keep_moves=False,
                 part=None, name=""):
    """Bend ``cell``'s part to ``target`` degrees by eqs 5.3-5.4 (Oei 1996, section 5.4).

    Parameters
    ----------
    cell : BendingCell
    target : float
        The desired angle [deg], in (0, 180).
    gain : float
        ``b`` in (0, 2).
    tolerance : float
        Band [deg] the measured angle must reach (> 0).
    bound : float, optional
        Largest error magnitude used in eq 5.3 [deg] (section 5.4.1: 10°).
    max_iterations : int
        Most bends (>= 1; :func:`~axislab.bending.cell.check_budget` refuses absurd counts).
    keep_moves : bool
        Keep the arm's moves (time series and the ``arm`` figure).
    part, name
        The run's part number and name (see :class:`BendRun`).

    Returns
    -------
    BendRun

    Examples
    --------
    >>> from axislab.bending.cell import BendingCell
    >>> from axislab.bending.material import MATERIALS
    >>> run = proportional(BendingCell(MATERIALS["phosphor-bronze"], seed=2), 45.0, bound=10.0)
    >>> run.status, run.bends <= 10
    ('ok', True)
    """
    target, tolerance, max_iterations = _check(cell, target, tolerance, max_iterations, keep_moves)
    gain = finite("gain", gain)
    if not 0 < gain < 2:
        raise InputError("gain", gain, "b in (0, 2)")
    if bound is not None:
        bound = positive("bound", bound)

    def step(c, e, _rows):
        used = e if bound is None else max(-bound, min(bound, e))
        return c + gain * used

    return _run(cell, target, tolerance, max_iterations, step, "proportional",
                {"gain": gain, "tolerance_deg": tolerance, "bound_deg": bound, "max_iterations": max_iterations,
                 "noise_deg": None},
                keep_moves, part, name)


def curvature(cell, target, *, tolerance=0.5, max_iterations=10, keep_moves=False, part=None, name=""):
    """Bend ``cell``'s part to ``target`` degrees by curvature compensation (eqs 5.7-5.14; Oei 1996,
    section 5.5).

    Parameters and return as :func:`proportional`, without ``gain`` and ``bound``.

    Examples
    --------
    >>> from axislab.bending.cell import BendingCell
    >>> from axislab.bending.material import MATERIALS
    >>> run = curvature(BendingCell(MATERIALS["phosphor-bronze"], seed=2), 45.0)
    >>> run.status, run.bends <= 5
    ('ok', True)
    """
    target, tolerance, max_iterations = _check(cell, target, tolerance, max_iterations, keep_moves)

    def step(c, e, _rows):
        return math.degrees(2 * math.atan(math.tan(math.radians(c) / 2) + math.tan(math.radians(e) / 2)))

    return _run(cell, target, tolerance, max_iterations, step, "curvature",
                {"gain": None, "tolerance_deg": tolerance, "bound_deg": None, "max_iterations": max_iterations,
                 "noise_deg": None}, keep_moves, part, name)


def _command_to_hold(arm, start, held, passes=8):
    """The largest command found whose move from ``start`` reaches at most ``held`` degrees, by the arm's
    own model.

    The gripped part is bent to the arm's farthest angle, and an unshaped move passes its command (the
    trapezoid by 48 % of a 2° move, docs/bending.md); the arm's model (eq 2.24 under eq 4.7,
    :class:`~axislab.bending.arm.BenderArm`) predicts by how much. An arm that stops short (the default
    shaped trapezoid) is commanded ``held`` itself, after one simulated move. Otherwise each pass scales
    the move so that its peak would land on ``held``, keeping the largest command that does not pass it
    (a move of no length, ``start`` itself, never does).
    """

    def peak(c):
        m = arm.move(start, c)
        return m.peak if m.status == "ok" else math.inf

    lo, hi, c = start, held, held
    for _ in range(passes):
        p = peak(c)
        if p <= held:
            if c == held or held - p < 1e-3:
                return c
            lo = c
        else:
            hi = c
        # Aim half the acceptance below held, so the scaling lands on the safe side.
        c = start + (c - start) * (held - 5e-4 - start) / (p - start) if math.isfinite(p) and p > start else lo
        if not lo < c < hi:
            c = 0.5 * (lo + hi)
    return lo


def gauge_band(gauge):
    """How far a continuity reading may lie from the truth [deg]: 3 standard deviations of the average of
    eq 5.2 (each switching angle scatters by ``gauge.scatter``, so the average by ``scatter/√2``) plus
    half an encoder count (each reading is rounded to one).

    Examples
    --------
    >>> from axislab.bending.measure import ContinuityGauge
    >>> round(gauge_band(ContinuityGauge()), 4)       # Table 5.1: 0.09° a reading, 8000 counts
    0.2134
    """
    return 3 * gauge.scatter / math.sqrt(2) + 0.5 * 360.0 / gauge.counts_per_revolution


def learning(cell, target, *, tolerance=0.5, noise=None, max_iterations=10, keep_moves=False, part=None, name=""):
    """Bend ``cell``'s part to ``target`` degrees, learning its springback as it goes (beyond Oei 1996).

    Each bend is ``(held angle, measured angle + offset)``, the offset being the gauge's calibrated bias
    (Table 5.1: the bender reads 0.95° low; ``cell.gauge.bias``) and each angle trusted to ``± noise``.
    The next command is the smallest that brings any springback law of
    :mod:`~axislab.bending.springback_fit` (Fig 5.1's elastic-plastic strip with hardening, eq 5.10)
    consistent with the bends so far to ``target + tolerance − 1.5 noise`` as measured
    (:data:`AIM_BANDS`): the part's own law among them, so no bend passes the band
    (:func:`~axislab.bending.springback_fit.next_command`).

    - The first bend, that aim plus the offset, cannot overshoot any strip (a strip never unloads
      past the angle it was held at).
    - The second takes the strip that springs back least through the first bend: the ``h = 0`` law
      through it.
    - From two bends with real springback the law is fixed: the third is its secant command.

    Each command is then lowered by what the arm's model predicts its move will pass it by
    (:class:`~axislab.bending.arm.BenderArm`: the part is bent to the arm's farthest angle), so an
    unshaped move cannot carry the part past the angle wanted.

    It needs no knowledge of the material. Three bends suffice where the first bend (at the target)
    already yields the part; where the target lies below the part's yield angle the first bend
    teaches nothing and it takes 4-5 (docs/bending.md gives where and why).

    Parameters
    ----------
    cell : BendingCell
    target : float
        The desired angle [deg], in (0, 180).
    tolerance : float
        Band [deg] the measured angle must reach (> 0).
    noise : float, optional
        The gauge's band [deg], in [0, tolerance/1.5): how far a reading may be from the truth. By
        default :func:`gauge_band` of the cell's gauge (0.213° for the default gauge: 3 standard
        deviations of Table 5.1's 0.064° and half an encoder count). A band narrower than the gauge's
        real scatter voids the promise: with ``noise = 0`` some 45° parts overshoot.
    max_iterations, keep_moves, part, name
        As :func:`proportional`.

    Returns
    -------
    BendRun

    Examples
    --------
    >>> from axislab.bending.cell import BendingCell
    >>> from axislab.bending.material import MATERIALS
    >>> run = learning(BendingCell(MATERIALS["phosphor-bronze"], seed=2), 45.0)
    >>> run.status, run.bends
    ('ok', 3)
    """
    from axislab.bending import springback_fit

    target, tolerance, max_iterations = _check(cell, target, tolerance, max_iterations, keep_moves)
    derived = noise is None
    noise = gauge_band(cell.gauge) if derived else finite("noise", noise)
    if not 0 <= noise < tolerance / AIM_BANDS:
        raise InputError("noise", noise, f"a band in [0, {tolerance / AIM_BANDS:g}) degrees (tolerance/1.5: the "
                                         "aim must stay above the target)"
                         + ("; this is the gauge's, from its scatter: widen the tolerance" if derived else ""))
    offset = cell.gauge.bias
    arm = cell.arm
    # The worst consistent law lands 1.5 bands below the band's edge: the last reading's own scatter
    # (one band, 3σ of Table 5.1) and half a band more (4.7σ in all) stand between it and an overshoot.
    aim = target + tolerance - AIM_BANDS * noise
    first = _command_to_hold(arm, 0.0, min(aim + offset, MAX_COMMAND))

    def step(c, e, rows):
        points = [(r.held_deg, r.measured_deg + offset) for r in rows]
        # Never hold less than before: bending less changes nothing (section 5.2). The command itself
        # may fall below the last one when the arm passes its commands.
        held = max(min(springback_fit.next_command(points, aim + offset, noise), MAX_COMMAND), rows[-1].held_deg)
        return max(_command_to_hold(arm, max(rows[-1].measured_deg + offset, 0.0), held), 0.0)

    return _run(cell, target, tolerance, max_iterations, step, "learning",
                {"gain": None, "tolerance_deg": tolerance, "bound_deg": None, "max_iterations": max_iterations,
                 "noise_deg": noise}, keep_moves, part, name, first=first)


#: The algorithms by name.
ALGORITHMS = {"proportional": proportional, "curvature": curvature, "learning": learning}

