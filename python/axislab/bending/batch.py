"""Batches of parts: N parts bent to each of several angles, with the statistics of Table 5.4 (Oei 1996)."""

from __future__ import annotations

import dataclasses

import numpy as np

from axislab.bending._checks import angle, non_negative, whole
from axislab.bending import algorithms
from axislab.bending.arm import BenderArm
from axislab.bending.cell import MAX_BENDS, BendingCell, check_budget
from axislab.bending.material import MAX_SPREAD, Material
from axislab.bending.measure import ContinuityGauge
from axislab.exceptions import InputError
from axislab.results import Result
from axislab.tables import fixed, general, text_table

#: A Vernier protractor's resolution, 5 arc minutes (section 5.4.2: "0.083° increments").
PROTRACTOR_RESOLUTION = 5 / 60

STATISTICS_COLUMNS = [
    ("desired [deg]", "target_deg", general(4)),
    ("parts", "parts", str),
    ("mean (bender)", "mean_bender_deg", fixed(2)),
    ("std (bender)", "std_bender_deg", fixed(4)),
    ("mean (protractor)", "mean_protractor_deg", fixed(2)),
    ("std (protractor)", "std_protractor_deg", fixed(4)),
    ("bends", "mean_bends", fixed(1)),
    ("time [s]", "mean_time_s", fixed(1)),
    ("outcomes", "outcomes", str),
]


@dataclasses.dataclass(frozen=True, eq=False)
class BatchStatistics(Result):
    """Table 5.4's columns for one angle: the parts' last bender readings and protractor readings, their
    bends and times, and how each part ended.

    Attributes
    ----------
    target : float
        The desired angle [deg].
    bender : tuple of float
        Each part's last measured angle [deg].
    protractor : tuple of float
        Each part's true unloaded angle read to 5 arc minutes [deg].
    bends : tuple of int
    times : tuple of float
        [s].
    statuses : tuple of str
        Each part's status.
    runs : tuple of BendRun
        The parts' runs.

    Examples
    --------
    >>> s = BatchStatistics(30.0, (29.7, 29.8), (30.75, 30.75), (4, 4), (9.0, 9.2), ("ok", "ok"))
    >>> round(s.mean_bender, 2), s.std_protractor, s.status
    (29.75, 0.0, 'ok')
    """

    target: float
    bender: tuple
    protractor: tuple
    bends: tuple
    times: tuple
    statuses: tuple
    runs: tuple = ()

    @property
    def name(self):
        """``"30deg-batch"``."""
        return f"{self.target:g}deg-batch"

    @property
    def parts(self):
        """How many parts."""
        return len(self.bender)

    @property
    def status(self):
        """``"ok"`` when every part ended within tolerance, else the first other part status."""
        return next((s for s in self.statuses if s != "ok"), "ok")

    def _std(self, x):
        return float(np.std(x, ddof=1 if len(x) > 1 else 0))

    @property
    def mean_bender(self):
        """Mean last bender reading [deg]."""
        return float(np.mean(self.bender))

    @property
    def std_bender(self):
        """Its sample standard deviation [deg]."""
        return self._std(self.bender)

    @property
    def mean_protractor(self):
        """Mean protractor reading [deg]."""
        return float(np.mean(self.protractor))

    @property
    def std_protractor(self):
        """Its sample standard deviation [deg]."""
        return self._std(self.protractor)

    @property
    def outcomes(self):
        """``{status: number of parts}``."""
        out = {}
        for s in self.statuses:
            out[s] = out.get(s, 0) + 1
        return out

    def to_dict(self):
        """``name``, ``target_deg``, ``parts``, ``status``, ``mean_bender_deg``, ``std_bender_deg``,
        ``mean_protractor_deg``, ``std_protractor_deg``, ``mean_bends``, ``mean_time_s``, ``outcomes``
        (``{status: parts}``), and per part ``bender_deg``, ``protractor_deg``, ``part_bends``."""
        return {"name": self.name, "target_deg": self.target, "parts": self.parts, "status": self.status,
                "mean_bender_deg": self.mean_bender, "std_bender_deg": self.std_bender,
                "mean_protractor_deg": self.mean_protractor, "std_protractor_deg": self.std_protractor,
                "mean_bends": float(np.mean(self.bends)), "mean_time_s": float(np.mean(self.times)),
                "outcomes": self.outcomes, "bender_deg": list(self.bender), "protractor_deg": list(self.protractor),
                "part_bends": list(self.bends)}

    def table(self):
        """One row of Table 5.4."""
        return statistics_table([self])

    def figures(self):
        """``{"readings": Figure}``: each part's bender and protractor readings against the target."""
        from matplotlib.ticker import MaxNLocator

        from axislab import plot

        fig = plot.figure(7.0, 4.0)
        ax = fig.add_subplot()
        k = np.arange(1, self.parts + 1)
        ax.plot(k, self.bender, "o", label="bender (last measurement)")
        ax.plot(k, self.protractor, "s", mfc="none", label="protractor (5 arc minutes)")
        ax.axhline(self.target, ls=":", color="0.3", label="desired")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_xlabel("part")
        ax.set_ylabel("angle [deg]")
        ax.set_title(f"batch of {self.parts} parts at {self.target:g}° (Table 5.4)")
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
        return {"readings": fig}


def statistics_table(rows):
    """Table 5.4: one row per :class:`BatchStatistics`."""
    dicts = []
    for r in rows:
        d = r.to_dict()
        d["outcomes"] = ", ".join(f"{k} {v}" for k, v in r.outcomes.items())
        dicts.append(d)
    return text_table(dicts, STATISTICS_COLUMNS, left=0)


def run_batch(material, angles, parts=10, *, algorithm="curvature", seed=0, spread=0.03, arm=None, gauge=None,
              **options):
    """Bend ``parts`` fresh parts drawn from ``material`` to each angle; Table 5.4's statistics.

    The bender's reading is the last measured angle; the protractor's is the part's true unloaded
    angle read to 5 arc minutes. Each part's yield angle and hardening vary by ``spread`` (relative,
    in [0, 1]). A batch keeps no arm moves; its size, ``parts × angles × max_iterations`` bends, is
    checked by :func:`~axislab.bending.cell.check_budget` before the first bend.

    Parameters
    ----------
    material : Material
    angles : sequence of float
        Targets [deg], each in (0, 180).
    parts : int
        Parts per angle (>= 1).
    algorithm : {"curvature", "proportional", "learning"}
    seed : int
        Seeds the parts' draws and each part's measurement scatter (>= 0).
    spread : float
    arm : BenderArm, optional
    gauge : ContinuityGauge, optional
    **options
        The algorithm's keywords (``tolerance``, ``max_iterations``; ``gain``, ``bound``; ``noise``).

    Returns
    -------
    list of BatchStatistics
        One per angle, each with its parts' :class:`~axislab.bending.algorithms.BendRun`\\ s in ``runs``.

    Examples
    --------
    >>> from axislab.bending.material import MATERIALS
    >>> rows = run_batch(MATERIALS["phosphor-bronze"], [30.0], parts=3, seed=4)
    >>> abs(rows[0].mean_bender - 30) <= 0.5, rows[0].outcomes
    (True, {'ok': 3})
    """
    if not isinstance(material, Material):
        raise InputError("material", material, "an axislab.bending Material")
    parts = whole("parts", parts, 1, MAX_BENDS)
    run = algorithms.ALGORITHMS.get(algorithm) if isinstance(algorithm, str) else None
    if run is None:
        raise InputError("algorithm", algorithm, "one of " + ", ".join(repr(k) for k in algorithms.ALGORITHMS))
    angles = _angles(angles)
    seed = whole("seed", seed, 0)
    spread = non_negative("spread", spread)
    if spread > MAX_SPREAD:
        raise InputError("spread", spread, f"a relative spread in [0, {MAX_SPREAD:g}]")
    arm = BenderArm() if arm is None else arm
    gauge = ContinuityGauge() if gauge is None else gauge
    iterations = whole("max_iterations", options.get("max_iterations", 10), 1, MAX_BENDS)
    check_budget(arm, parts * len(angles) * iterations, key="parts × angles × max_iterations")
    rng = np.random.default_rng(seed)
    out = []
    for angle_ in angles:
        runs = []
        for k in range(parts):
            seed_k = int(rng.integers(2**31))      # drawn before the part, as the batches of docs/bending.md
            cell = BendingCell(material.sample(rng, spread), arm=arm, gauge=gauge, seed=seed_k)
            runs.append(run(cell, angle_, part=k + 1, **options))
        out.append(BatchStatistics(
            angle_, tuple(r.final_measured for r in runs),
            tuple(round(r.final_true / PROTRACTOR_RESOLUTION) * PROTRACTOR_RESOLUTION for r in runs),
            tuple(r.bends for r in runs), tuple(r.elapsed for r in runs), tuple(r.status for r in runs),
            tuple(runs)))
    return out


def _angles(angles):
    """``angles`` as a non-empty tuple of floats in (0, 180), named ``angles[i]``."""
    if isinstance(angles, (int, float)) and not isinstance(angles, bool):
        angles = [angles]
    try:
        items = list(angles)
    except TypeError:
        raise InputError("angles", angles, "a list of angles in (0, 180) degrees") from None
    if not items:
        raise InputError("angles", items, "at least one angle")
    if len(items) > 10_000:
        raise InputError("angles", f"{len(items)} angles", "at most 10000 angles")
    return tuple(angle(f"angles[{i}]", a) for i, a in enumerate(items))
