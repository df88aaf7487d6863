"""``tune_report``: the settings of a contour scenario's ``[tune]`` parameters with the shortest traverse
time (or another objective) whose path error stays within a tolerance, for each controller and path,
and the same for half the tolerance (Seethaler 1993, sections 3.4 and 4.1: the state line trades time
for path error). This is what ``axislab tune`` runs; docs/sweep.md, "Tuning".

The search: a coarse scrambled Sobol sweep (``tune.coarse`` points, one :func:`run_batch` call) is the
first population of :func:`scipy.optimize.differential_evolution`, which then evaluates one whole
population per :func:`run_batch` call (``vectorized``, ``updating="deferred"``) until ``tune.budget``
runs are spent or the population agrees. Differential evolution, not a gradient method: the traverse
time is a staircase of whole slave periods in δ and the allowance, and the velocity averaging and lists
are integers (``integrality``). A setting that misses the tolerance or a budget, or whose run is not
ok, scores above every setting that meets them (a penalty growing with the miss), so the search is
steered back into the feasible set.
"""

from __future__ import annotations

import dataclasses
import os

import numpy as np

from axislab.results import Report, Result
from axislab.tables import general, text_table

#: Score of a setting that misses a constraint: above any feasible objective (seconds, BLU, A).
_PENALTY = 1e6


@dataclasses.dataclass(frozen=True)
class TuneScenario:
    """A contour scenario with its ``[tune]``: ``scenario``, ``spec`` (TuneSpec) and ``source``."""

    scenario: object
    spec: object
    source: str | None


def parse(data, where="scenario", base="."):
    """A :class:`TuneScenario` from a scenario's TOML dict, which must have a ``[tune]`` table (a
    ``[sweep]`` table beside it is left to ``axislab sweep``)."""
    from axislab.contour import scenario as sc
    from axislab.contour.tune_spec import parse_tune
    from axislab.exceptions import ScenarioError

    data = dict(data)
    if "tune" not in data:
        raise ScenarioError("tune", "missing", "a [tune] table (docs/sweep.md, Tuning)")
    raw = data.pop("tune")
    data.pop("sweep", None)
    scenario = sc.parse(data, where, base)
    return TuneScenario(scenario, parse_tune(raw, data, scenario), where)


def read(path):
    """Read the tune scenario at ``path`` (a contour scenario with a ``[tune]`` table)."""
    from axislab.scenario import load

    return parse(load(path), str(path), os.path.dirname(os.path.abspath(str(path))))


class _Space:
    """The optimiser's coordinates of the parameters: a real range as itself, an even range as
    ``value / 2`` (an integer), a list as the index of its value (an integer); a parameter with one
    value is held fixed."""

    def __init__(self, params):
        self.params, self.free, self.bounds, self.integral = params, [], [], []
        for j, p in enumerate(params):
            if p.spec[0] == "list":
                lo, hi, integral = 0, len(p.spec[1]) - 1, True
            elif p.kind == "even":
                lo, hi, integral = p.spec[1] / 2, p.spec[2] / 2, True
            else:
                lo, hi, integral = p.spec[1], p.spec[2], False
            if hi > lo:
                self.free.append(j)
                self.bounds.append((lo, hi))
                self.integral.append(integral)

    def values(self, x):
        """``{key: values}`` of the points ``x`` (``(free dims, n)``)."""
        n = x.shape[1]
        out = {}
        for j, p in enumerate(self.params):
            if j in self.free:
                u = x[self.free.index(j)]
            else:
                u = np.zeros(n)
            if p.spec[0] == "list":
                out[p.key] = np.asarray(p.spec[1], float)[np.clip(np.round(u), 0, len(p.spec[1]) - 1).astype(int)]
            elif p.kind == "even":
                out[p.key] = 2.0 * np.round(u) if j in self.free else np.full(n, p.spec[1])
            else:
                out[p.key] = u if j in self.free else np.full(n, p.spec[1])
        return out

    def coarse(self, samples, seed):
        """The coarse sweep in these coordinates: scipy's scrambled Sobol points, integers floored."""
        from axislab.contour.sampling import unit_samples

        d = max(len(self.free), 1)
        u = unit_samples("sobol", d, samples, seed)[:, :len(self.free)]
        lo = np.array([b[0] for b in self.bounds])
        hi = np.array([b[1] for b in self.bounds])
        integral = np.array(self.integral, bool)
        x = np.where(integral, np.minimum(np.floor(lo + u * (hi - lo + 1)), hi), lo + u * (hi - lo))
        return x


class _Evaluator:
    """Runs points through :func:`run_batch` and keeps every run (settings, figures, score)."""

    def __init__(self, sw, path, controller, threads, progress):
        self.sw, self.path, self.controller, self.threads, self.progress = sw, path, controller, threads, progress
        self.space = _Space(sw.spec.parameters)
        self.values = {p.key: [] for p in sw.spec.parameters}
        self.figs = {k: [] for k in ("traverse_time", "max_path_error", "peak_current", sw.spec.objective)}
        self.status = []

    @property
    def runs(self):
        return len(self.status)

    def run(self, x):
        """Run the points ``x`` (``(free dims, n)``); return their indices into the record."""
        from axislab.contour.batch import run_batch

        vals = self.space.values(x)
        cols = {name: vals[p.key] for p in self.sw.spec.parameters for name in p.names}
        r = run_batch(self.sw.scenario.machine, self.path, self.controller, cols, threads=self.threads,
                      tolerance=self.sw.scenario.tolerance(self.path))
        start = self.runs
        for k in self.values:
            self.values[k].extend(vals[k].tolist())
        for k in self.figs:
            self.figs[k].extend(np.asarray(r[k], float).tolist())
        self.status.extend(str(s) for s in r["status"])
        if self.progress:
            self.progress(len(r["status"]))
        return np.arange(start, self.runs)

    def trim(self):
        """Drop the settings and figures of a core call whose recording an interrupt cut short (its
        status, recorded last, is what counts a run)."""
        for col in (*self.values.values(), *self.figs.values()):
            del col[self.runs:]

    def score(self, idx, tolerance):
        """The objective of each run that meets the tolerance and budgets; above it, a penalty."""
        spec = self.sw.spec
        obj = np.asarray(self.figs[spec.objective], float)[idx]
        err = np.asarray(self.figs["max_path_error"], float)[idx]
        miss = np.maximum(err / tolerance - 1.0, 0.0)
        if spec.peak_current is not None:
            miss += np.maximum(np.asarray(self.figs["peak_current"], float)[idx] / spec.peak_current - 1.0, 0.0)
        if spec.max_time is not None:
            miss += np.maximum(np.asarray(self.figs["traverse_time"], float)[idx] / spec.max_time - 1.0, 0.0)
        ok = np.array([self.status[i] == "ok" for i in idx], bool) & np.isfinite(obj) & np.isfinite(err)
        return np.where(~ok, 2 * _PENALTY, np.where(miss > 0, _PENALTY * (1.0 + np.nan_to_num(miss, nan=1.0)), obj))

    def best(self, tolerance, among=None):
        """Index of the best run meeting ``tolerance`` (among ``among``, default every run), or None."""
        idx = np.arange(self.runs) if among is None else np.asarray(among, int)
        if not len(idx):
            return None
        s = self.score(idx, tolerance)
        j = int(np.argmin(s))          # the first of equal scores: the earliest run, deterministic
        return int(idx[j]) if s[j] < _PENALTY else None


def _search(ev, tolerance):
    """One search for ``tolerance``: the coarse Sobol sweep, then differential evolution seeded with it;
    returns the indices of its runs."""
    from scipy.optimize import differential_evolution

    spec, space = ev.sw.spec, ev.space
    first = ev.runs
    if not space.free:                                  # nothing to choose: the one setting
        ev.run(np.zeros((0, 1)))
        return np.arange(first, ev.runs)
    init = space.coarse(spec.coarse, spec.seed)
    s = len(init)
    generations = (spec.budget - s) // s
    if generations < 1:
        ev.run(init.T)
        return np.arange(first, ev.runs)

    def f(x):                                           # x: (dims, population), one core call
        return ev.score(ev.run(x.reshape(len(space.free), -1)), tolerance)

    differential_evolution(f, space.bounds, init=init, vectorized=True, updating="deferred",
                           integrality=space.integral, seed=spec.seed, maxiter=generations, polish=False,
                           tol=0.0, atol=0.0)
    return np.arange(first, ev.runs)


@dataclasses.dataclass(eq=False)
class TuneResult(Result):
    """The tuning of one controller on one path: every run, the optimum for the tolerance and for
    half of it. ``record`` is the evaluator (every run's settings and figures); ``runs``/``half_runs``
    the indices of each search's runs; ``best``/``half_best`` the optimum's index (None if no run met
    it); ``coarse_best`` the best of the coarse sweep alone."""

    path: object
    controller: str
    spec: object
    record: object
    runs: np.ndarray
    half_runs: np.ndarray
    best: int | None
    half_best: int | None
    coarse_best: int | None
    complete: bool = True

    @property
    def name(self):
        return f"{self.path.name} {self.controller}"

    @property
    def status(self):
        """``ok`` when some setting meets the tolerance and budgets, else ``no_feasible_point``;
        ``interrupted`` when the searches were cut short (the runs they finished are kept)."""
        if not self.complete:
            return "interrupted"
        return "ok" if self.best is not None else "no_feasible_point"

    def _unit_error(self, blu):
        if blu is None or not np.isfinite(blu):
            return None
        return blu / self.spec.blu_per_um if self.spec.tolerance_unit == "um" else blu

    def point(self, i):
        """Run ``i`` as a dict: the settings (columns with unit suffixes), status and figures."""
        if i is None:
            return None
        ev = self.record
        d = {p.column: float(ev.values[p.key][i]) for p in self.spec.parameters}
        d.update({"status": ev.status[i], "traverse_time_s": ev.figs["traverse_time"][i],
                  "max_path_error_blu": ev.figs["max_path_error"][i], "peak_current_a": ev.figs["peak_current"][i]})
        if self.spec.objective not in ("traverse_time", "peak_current"):
            from axislab.contour.sweep_spec import OBJECTIVES

            d[self.spec.objective + OBJECTIVES[self.spec.objective]] = ev.figs[self.spec.objective][i]
        if self.spec.tolerance_unit == "um":
            d["max_path_error_um"] = self._unit_error(ev.figs["max_path_error"][i])
        return d

    def time_growth_ratio(self):
        """The optimum's objective at half the tolerance over that at the tolerance, or None (also
        when the searches were interrupted: their optima are not the searches' answers)."""
        if self.best is None or self.half_best is None or not self.complete:
            return None
        o = self.record.figs[self.spec.objective]
        return o[self.half_best] / o[self.best]

    def to_dict(self):
        """Keys: ``path``, ``controller``, ``status``, ``objective``, ``tolerance_blu`` (and
        ``tolerance_um``), ``peak_current_a``/``max_time_s`` budgets, ``seed``, ``coarse``, ``budget``,
        ``runs`` (the tolerance's search), ``half_runs`` (half the tolerance's search), ``optimum``,
        ``half_optimum`` and ``coarse_optimum`` (settings and figures, or None), ``time_growth_ratio``
        and ``evaluations`` (every run: the settings, status and figures)."""
        s = self.spec
        d = {"path": self.path.name, "controller": self.controller, "status": self.status, "objective": s.objective,
             "tolerance_blu": s.tolerance, "peak_current_a": s.peak_current, "max_time_s": s.max_time,
             "seed": s.seed, "coarse": s.coarse, "budget": s.budget, "runs": len(self.runs),
             "half_runs": len(self.half_runs), "optimum": self.point(self.best),
             "half_optimum": self.point(self.half_best), "coarse_optimum": self.point(self.coarse_best),
             "time_growth_ratio": self.time_growth_ratio()}
        if s.tolerance_unit == "um":
            d["tolerance_um"] = s.tolerance / s.blu_per_um
        d["evaluations"] = [self.point(i) for i in range(self.record.runs)]
        return d

    def table(self):
        s = self.spec
        u = "µm" if s.tolerance_unit == "um" else "BLU"
        tol = s.tolerance / s.blu_per_um if s.tolerance_unit == "um" else s.tolerance
        rows = []
        for label, i, runs, t in (("coarse sweep", self.coarse_best, s.coarse, tol),
                                  ("optimum", self.best, len(self.runs), tol),
                                  ("tolerance / 2", self.half_best, len(self.half_runs), tol / 2)):
            d = {"what": label, "tol": t, "runs": str(runs)}
            p = self.point(i)
            if p is None:
                d["status"] = "none meets it"
            else:
                d.update(p)
                d["err"] = self._unit_error(p["max_path_error_blu"])
            rows.append(d)
        cols = [("", "what", str), (f"tolerance [{u}]", "tol", general(4)), ("runs", "runs", str)]
        leaves = [p.key.rsplit(".", 1)[-1] for p in s.parameters]
        for p, leaf in zip(s.parameters, leaves):
            name = leaf if leaves.count(leaf) == 1 else p.key
            cols.append((f"{name} [{p.unit}]" if p.unit else name, p.column, general(4)))
        cols += [("time [s]", "traverse_time_s", general(4)), (f"max err [{u}]", "err", general(4)),
                 ("peak [A]", "peak_current_a", general(4))]
        if s.objective not in ("traverse_time", "peak_current"):
            from axislab.contour.sweep_spec import OBJECTIVES

            col = s.objective + OBJECTIVES[s.objective]
            cols.append((col, col, general(4)))
        cols.append(("status", "status", str))
        head = f"{self.path.name}, {self.controller}: minimise {s.objective}"
        if s.peak_current is not None:
            head += f", peak current <= {s.peak_current:g} A"
        if s.max_time is not None:
            head += f", traverse time <= {s.max_time:g} s"
        lines = [head, text_table(rows, cols)]
        g = self.time_growth_ratio()
        if g is not None:
            lines.append(f"halving the tolerance: {s.objective} x {g:.4g} ({100 * (g - 1):+.1f} %)")
        lines.append(f"runs: {len(self.runs)} for the tolerance ({s.coarse} coarse), {len(self.half_runs)} for half "
                     "of it; the optimum is the best run of both searches that meets the tolerance")
        if not self.complete:
            lines.append(f"interrupted: the searches stopped after {self.record.runs} runs; the rows are the best "
                         "of the runs finished")
        return "\n".join(lines)

    def figures(self):
        """``PATH-CONTROLLER-tune``: traverse time against path error of every run, the tolerances as
        lines, the runs that meet them in colour and the two optima marked."""
        import matplotlib.pyplot as plt
        from axislab.results import slug

        ev, s = self.record, self.spec
        err = np.array([self._unit_error(e) if np.isfinite(e) else np.nan for e in ev.figs["max_path_error"]], float)
        t = np.asarray(ev.figs["traverse_time"], float)
        ok = np.array([x == "ok" for x in ev.status])
        tol = s.tolerance / s.blu_per_um if s.tolerance_unit == "um" else s.tolerance
        u = "µm" if s.tolerance_unit == "um" else "BLU"
        fig, ax = plt.subplots(figsize=(7, 4.5))
        inside = ok & (err <= tol)
        ax.scatter(err[ok & ~inside], t[ok & ~inside], s=6, color="0.7", label="beyond the tolerance")
        ax.scatter(err[inside], t[inside], s=8, color="C0", label="within the tolerance")
        for x, ls in ((tol, "-"), (tol / 2, "--")):
            ax.axvline(x, color="C3", ls=ls, lw=1)
        for i, c, lab in ((self.best, "C1", "optimum"), (self.half_best, "C2", "optimum, tolerance / 2")):
            if i is not None:
                ax.plot(err[i], t[i], "*", ms=14, color=c, mec="k", label=lab)
        ax.set_xscale("log")
        ax.set_xlabel(f"max path error [{u}]")
        ax.set_ylabel("traverse time [s]")
        ax.set_title(f"{self.path.name}, {self.controller}: {ev.runs} runs")
        ax.legend(fontsize=8)
        return {slug(f"{self.path.name}-{self.controller}-tune"): fig}


@dataclasses.dataclass(eq=False)
class TuneReport(Report):
    """The tuning's results, one :class:`TuneResult` per controller and path; ``interrupted`` the exit
    code of a tuning cut short (130 Ctrl-C, 143 SIGTERM), whose results are the runs finished."""

    interrupted: int = 0

    @property
    def exit_code(self):
        """0 when on every path some controller meets the tolerance (a controller that cannot is a
        result: its row says so); 3 when on some path none does; 130 or 143 when interrupted (the
        finished runs are reported first)."""
        if self.interrupted:
            return self.interrupted
        paths = {}
        for r in self.results:
            paths[r.path.name] = paths.get(r.path.name, False) or r.ok
        return 0 if all(paths.values()) else 3


def tune_report(scenario, *, threads=None, progress=None):
    """Tune a contour scenario's ``[tune]`` parameters for each listed controller on each path: the
    setting with the least objective (traverse time by default) whose max path error (against the
    slave reference path, Seethaler 1993 eq 3.9's interpolated path) is within the tolerance and whose
    peak current and time are within their budgets; then the same for half the tolerance.

    Parameters
    ----------
    scenario : str, path or TuneScenario
        A contour scenario with a ``[tune]`` table (docs/sweep.md, Tuning).
    threads : int, optional
        Core threads (default: every core).
    progress : callable, optional
        ``progress(runs)`` after each core call, with the runs it made.

    Returns
    -------
    Report
        One :class:`TuneResult` per path and controller.

    Examples
    --------
    >>> from axislab import examples
    >>> r = tune_report(examples.path("tune-corner.toml"))
    >>> res = r.results[0]
    >>> res.status, res.point(res.best)["max_path_error_blu"] <= 20.0
    ('ok', True)
    """
    from axislab.contour.interruption import Interruption

    sw = scenario if isinstance(scenario, TuneScenario) else read(scenario)
    spec = sw.spec
    results, interrupted = [], 0
    for path, c in sw.scenario.runs():
        if spec.controllers is not None and c.name not in spec.controllers:
            continue
        ev = _Evaluator(sw, path, c, threads, progress)
        searched = []                  # the finished searches' runs
        with Interruption() as stop:
            searched.append(_search(ev, spec.tolerance))
            searched.append(_search(ev, spec.tolerance / 2))
        interrupted = stop.code
        ev.trim()
        if interrupted and not ev.runs:
            break
        # A search cut short keeps the runs it finished (each core call's are recorded whole).
        if len(searched) < 2:
            searched.append(np.arange(sum(len(r) for r in searched), ev.runs))   # the search cut short
        if len(searched) < 2:
            searched.append(np.arange(ev.runs, ev.runs))                         # the one not begun
        runs, half_runs = searched
        coarse = runs[:min(spec.coarse, len(runs))]
        # Every run meeting half the tolerance meets the tolerance: the optimum is the best of both
        # searches, so that the time at half the tolerance is never below it.
        results.append(TuneResult(path, c.name, spec, ev, runs, half_runs, ev.best(spec.tolerance),
                                  ev.best(spec.tolerance / 2), ev.best(spec.tolerance, coarse), complete=not interrupted))
        if interrupted:
            break
    return TuneReport("tune", sw.source, sw.scenario.title, results, interrupted=interrupted)


def total_runs(sw):
    """The most runs :func:`tune_report` makes (two searches of ``budget`` runs per controller and path)."""
    n = sum(1 for p, c in sw.scenario.runs() if sw.spec.controllers is None or c.name in sw.spec.controllers)
    return 2 * sw.spec.budget * n
