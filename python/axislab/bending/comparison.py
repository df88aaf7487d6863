"""The three bend algorithms side by side over batches like Table 5.4: bends, time and overshoot.

Every algorithm bends the same parts (:func:`~axislab.bending.batch.run_batch` with one seed draws
the same parts and measurement seeds whatever the algorithm), so the columns differ only by the
algorithm.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from axislab.bending import algorithms
from axislab.bending.batch import run_batch
from axislab.exceptions import InputError
from axislab.results import Result
from axislab.tables import fixed, general, text_table

#: What each algorithm is run with unless told otherwise: the thesis's settings (Table 5.3's b = 0.75
#: with the 10° bound; eqs 5.13-5.14 as printed) and the learning algorithm's defaults.
DEFAULT_OPTIONS = {"proportional": {"gain": 0.75, "bound": 10.0}, "curvature": {}, "learning": {}}

COMPARISON_COLUMNS = [
    ("algorithm", "algorithm", str),
    ("desired [deg]", "target_deg", general(4)),
    ("parts", "parts", str),
    ("ok", "ok_parts", str),
    ("overshoot", "overshoot_parts", str),
    ("bends (mean)", "mean_bends", fixed(2)),
    ("bends (max)", "max_bends", str),
    ("time [s] (mean)", "mean_time_s", fixed(2)),
    ("time [s] (max)", "max_time_s", fixed(2)),
    ("past target [deg]", "largest_excess_deg", fixed(2)),
]


@dataclasses.dataclass(frozen=True)
class AlgorithmRow:
    """One algorithm at one angle over a batch: how many parts ended ``ok`` and ``overshoot``, the
    bends and the time [s] per part (mean and largest) and the largest measured excess past the target
    on any bend [deg] (0 when no bend passed it)."""

    algorithm: str
    target: float
    parts: int
    ok_parts: int
    overshoot_parts: int
    bends: tuple
    times: tuple
    largest_excess: float

    def to_dict(self):
        """``algorithm``, ``target_deg``, ``parts``, ``ok_parts``, ``overshoot_parts``, ``mean_bends``,
        ``max_bends``, ``mean_time_s``, ``max_time_s``, ``largest_excess_deg``."""
        return {"algorithm": self.algorithm, "target_deg": self.target, "parts": self.parts,
                "ok_parts": self.ok_parts, "overshoot_parts": self.overshoot_parts,
                "mean_bends": float(np.mean(self.bends)), "max_bends": int(max(self.bends)),
                "mean_time_s": float(np.mean(self.times)), "max_time_s": float(max(self.times)),
                "largest_excess_deg": self.largest_excess}


@dataclasses.dataclass(frozen=True, eq=False)
class AlgorithmComparison(Result):
    """Rows of :class:`AlgorithmRow`, one per algorithm and angle.

    ``status`` is ``ok`` when every part of every algorithm ended within the tolerance.
    """

    material: str
    spread: float
    rows: tuple

    name = "algorithm-comparison"

    @property
    def status(self):
        """``"ok"`` or ``"not_ok"`` (some part of some algorithm did not end within the tolerance)."""
        return "ok" if all(r.ok_parts == r.parts for r in self.rows) else "not_ok"

    def row(self, algorithm, target):
        """The :class:`AlgorithmRow` of ``algorithm`` at ``target`` degrees."""
        for r in self.rows:
            if r.algorithm == algorithm and r.target == target:
                return r
        raise InputError("target", target, f"an angle of the comparison for {algorithm!r}")

    def to_dict(self):
        """``name``, ``status``, ``material``, ``spread`` and ``rows`` (each :meth:`AlgorithmRow.to_dict`)."""
        return {"name": self.name, "status": self.status, "material": self.material, "spread": self.spread,
                "rows": [r.to_dict() for r in self.rows]}

    def table(self):
        """One line per algorithm and angle."""
        return (f"{self.material}, spread {self.spread:g}:\n"
                + text_table([r.to_dict() for r in self.rows], COMPARISON_COLUMNS, left=1))

    def figures(self):
        """``{"bends": Figure}``: mean (line) and largest (markers) bends per part against the target,
        one colour per algorithm."""
        from axislab import plot

        fig = plot.figure(7.0, 4.5)
        ax = fig.add_subplot()
        for k, name in enumerate(dict.fromkeys(r.algorithm for r in self.rows)):
            rows = [r for r in self.rows if r.algorithm == name]
            t = [r.target for r in rows]
            ax.plot(t, [np.mean(r.bends) for r in rows], "-", color=f"C{k}", label=f"{name} (mean)")
            ax.plot(t, [max(r.bends) for r in rows], "o", color=f"C{k}", mfc="none", label=f"{name} (max)")
        ax.set_xlabel("desired angle [deg]")
        ax.set_ylabel("bends per part")
        ax.set_title(f"bends to within tolerance, {self.material}, spread {self.spread:g}")
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
        return {"bends": fig}


def compare_algorithms(material, angles, parts=10, *, names=("proportional", "curvature", "learning"), seed=0,
                       spread=0.03, options=None, **batch):
    """Run each algorithm of ``names`` over the same batch of parts at each angle (Table 5.4's batches).

    Parameters
    ----------
    material : Material
    angles : sequence of float
        Targets [deg].
    parts : int
        Parts per angle.
    names : sequence of str
        Algorithms of :data:`~axislab.bending.algorithms.ALGORITHMS`.
    seed, spread
        As :func:`~axislab.bending.batch.run_batch` (the same parts for every algorithm).
    options : dict, optional
        ``{name: keywords}`` replacing :data:`DEFAULT_OPTIONS` for that algorithm.
    **batch
        ``arm``, ``gauge`` for :func:`~axislab.bending.batch.run_batch`.

    Returns
    -------
    AlgorithmComparison

    Examples
    --------
    >>> from axislab.bending.material import MATERIALS
    >>> c = compare_algorithms(MATERIALS["phosphor-bronze"], [90.0], parts=2, seed=1)
    >>> [(r.algorithm, max(r.bends)) for r in c.rows]
    [('proportional', 4), ('curvature', 7), ('learning', 3)]
    """
    options = {} if options is None else options
    if not isinstance(options, dict):
        raise InputError("options", options, "a dict of algorithm name → keywords")
    if isinstance(names, str) or not names:
        raise InputError("names", names, "a non-empty list of algorithm names")
    rows = []
    for name in names:
        if name not in algorithms.ALGORITHMS:
            raise InputError("names", name, "one of " + ", ".join(algorithms.ALGORITHMS))
        kw = options.get(name, DEFAULT_OPTIONS[name])
        for stats in run_batch(material, angles, parts, algorithm=name, seed=seed, spread=spread, **batch, **kw):
            excess = max(max(it.measured_deg for it in r.iterations) - stats.target for r in stats.runs)
            rows.append(AlgorithmRow(name, stats.target, stats.parts, stats.statuses.count("ok"),
                                     stats.statuses.count("overshoot"), stats.bends, stats.times,
                                     max(float(excess), 0.0)))
    return AlgorithmComparison(material.name, float(spread), tuple(rows))
