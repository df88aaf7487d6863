"""``sweep_report``: a contour scenario's ``[sweep]`` run point by point through the core's batch entry
(:func:`axislab.contour.batch.run_batch`), in chunks, with the Pareto front of the points and Table 4.1's
presets beside it (Seethaler 1993, section 4.1). This is what ``axislab sweep`` runs; docs/sweep.md.

From Python::

    from axislab.contour.sweep import sweep_report
    report = sweep_report("examples/sweep-corner.toml")
    print(report.table())
    report.rows()            # one row per point, controller and path: what --csv writes
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import os

import numpy as np

from axislab.contour.pareto import pareto_front
from axislab.contour.sweep_spec import OBJECTIVES, parse_sweep
from axislab.results import Report, Result
from axislab.tables import general, text_table

#: Short headers of the printed table (the JSON and the files use the full names).
HEADERS = {"traverse_time": "time [s]", "max_path_error": "max err [BLU]", "rms_path_error": "rms err [BLU]",
           "peak_current": "peak [A]", "saturated_time": "saturated [s]", "hold_time": "hold [s]",
           "settle_time": "settle [s]", "stop_error": "stop err [BLU]", "eta": "eta [1/s]"}

#: The most rows of the front the table prints (a large random sweep's front has hundreds).
MAX_SHOWN = 40

#: The status of a point that did not run (the sweep was interrupted before its chunk).
NOT_RUN = "not_run"


@dataclasses.dataclass(frozen=True)
class SweepScenario:
    """A contour scenario with its ``[sweep]``: ``scenario`` (ContourScenario), ``spec`` (SweepSpec),
    ``source`` (the file, or None) and ``sweep_id`` (a digest of the file's keys but ``sweep.chunk``:
    what ``--resume`` checks a file against)."""

    scenario: object
    spec: object
    source: str | None
    sweep_id: str


def parse(data, where="scenario", base="."):
    """A :class:`SweepScenario` from a scenario's TOML dict, which must have a ``[sweep]`` table."""
    from axislab import __version__
    from axislab.contour import scenario as sc
    from axislab.exceptions import ScenarioError

    data = dict(data)
    if "sweep" not in data:
        raise ScenarioError("sweep", "missing", "a [sweep] table (docs/sweep.md)")
    raw = data.pop("sweep")
    if not isinstance(raw, dict):
        raise ScenarioError("sweep", raw, "a table")
    scenario = sc.parse(data, where, base)
    spec = parse_sweep(raw, data, scenario)
    keyed = {**data, "sweep": {k: v for k, v in raw.items() if k != "chunk"}, "axislab": __version__}
    digest = hashlib.sha256(json.dumps(keyed, sort_keys=True, default=str).encode()).hexdigest()[:16]
    return SweepScenario(scenario, spec, where, digest)


def read(path):
    """Read the sweep scenario at ``path`` (a contour scenario with a ``[sweep]`` table)."""
    from axislab.scenario import load

    return parse(load(path), str(path), os.path.dirname(os.path.abspath(str(path))))


def _objective(result, name):
    return np.asarray(result[name], float)


@dataclasses.dataclass(eq=False)
class SweepResult(Result):
    """The sweep on one path: every point under every controller, its Pareto front and the presets.

    ``values`` holds the parameter columns (one value per point), ``figures_by`` ``{controller:
    {objective: array}}``, ``status_by`` and ``message_by`` ``{controller: array of str}``; rows are
    controller-major (row ``k · n + i`` is point ``i`` under the ``k``-th controller).
    """

    path: object
    controllers: list
    spec: object
    values: dict
    figures_by: dict
    status_by: dict
    message_by: dict
    presets: list
    tolerance: float | None = None

    @property
    def name(self):
        return self.path.name

    @property
    def n_points(self):
        return len(next(iter(self.values.values())))

    def row_status(self):
        """Every row's status (controller-major)."""
        return np.concatenate([self.status_by[c] for c in self.controllers])

    def row_objective(self, name):
        """Every row's ``name`` figure (controller-major)."""
        return np.concatenate([self.figures_by[c][name] for c in self.controllers])

    def missing_points(self):
        """Indices of the points that did not run (interrupted)."""
        st = np.vstack([self.status_by[c] for c in self.controllers])
        return np.flatnonzero(np.any(st == NOT_RUN, axis=0)).tolist()

    def pareto(self):
        """Row indices of the Pareto front of ``spec.pareto`` among the rows whose status is ok,
        sorted by the first objective (traverse time by default)."""
        ok = np.flatnonzero(self.row_status() == "ok")
        v = np.column_stack([self.row_objective(o)[ok] for o in self.spec.pareto])
        return ok[pareto_front(v)]

    @property
    def status(self):
        """``ok`` when every point ran and one at least is ok (the others are data: their status is in
        their row); ``interrupted`` when points are missing; ``no_ok_point`` when none is ok."""
        if self.missing_points():
            return "interrupted"
        return "ok" if np.any(self.row_status() == "ok") else "no_ok_point"

    def _row(self, r):
        k, i = divmod(int(r), self.n_points)
        c = self.controllers[k]
        d = {"point": i, "controller": c}
        for p in self.spec.parameters:
            d[p.column] = float(self.values[p.key][i])
        d["status"] = str(self.status_by[c][i])
        for o in self.spec.objectives:
            d[o + OBJECTIVES[o]] = float(self.figures_by[c][o][i])
        if self.message_by[c][i]:
            d["message"] = str(self.message_by[c][i])
        return d

    def to_dict(self):
        """Keys: ``path``, ``status``, ``method``, ``seed``, ``samples``, ``n_points``, ``parameters``
        (key, column, unit and the range or list), ``objectives``, ``pareto_objectives``,
        ``controllers``, ``tolerance_blu``, ``points`` (every row: ``point``, ``controller``, the
        parameters, ``status``, the objectives with their unit suffix, ``message`` where refused),
        ``pareto`` (indices into ``points``), ``presets`` (Table 4.1's controllers on the nominal
        settings), ``missing_points`` and ``status_counts``."""
        status = self.row_status()
        counts = dict(zip(*np.unique(status.astype(str), return_counts=True)))
        params = []
        for p in self.spec.parameters:
            d = {"key": p.key, "column": p.column, "unit": p.unit or None}
            if p.spec[0] == "list":
                d["values"] = list(p.spec[1])
            else:
                d.update({"from": p.spec[1], "to": p.spec[2], "steps": p.spec[3]})
            params.append(d)
        return {
            "path": self.path.name, "status": self.status, "method": self.spec.method, "seed": self.spec.seed,
            "samples": self.spec.samples, "n_points": self.n_points, "parameters": params,
            "objectives": list(self.spec.objectives), "pareto_objectives": list(self.spec.pareto),
            "controllers": list(self.controllers), "tolerance_blu": self.tolerance,
            "points": [self._row(r) for r in range(len(status))],
            "pareto": self.pareto().tolist(), "presets": self.presets,
            "missing_points": self.missing_points(), "status_counts": {k: int(v) for k, v in counts.items()},
        }

    def _columns(self):
        cols = [("controller", "controller", str), ("#", "point", str)]
        leaves = [p.key.rsplit(".", 1)[-1] for p in self.spec.parameters]
        for p, leaf in zip(self.spec.parameters, leaves):
            name = leaf if leaves.count(leaf) == 1 else p.key
            cols.append((f"{name} [{p.unit}]" if p.unit else name, p.column, general(4)))
        cols += [(HEADERS.get(o, o + OBJECTIVES[o]), o + OBJECTIVES[o], general(4)) for o in self.spec.objectives]
        return cols

    def table(self):
        """The front (sorted by the first objective), then Table 4.1's presets with, for each, the
        fastest front point whose second objective is no worse."""
        status = self.row_status()
        counts = dict(zip(*np.unique(status.astype(str), return_counts=True)))
        lines = [f"path {self.path.name}: {self.n_points} points x {len(self.controllers)} controller(s), "
                 f"method {self.spec.method}" + (f", seed {self.spec.seed}" if self.spec.method != "grid" else "")
                 + "; " + ", ".join(f"{v} {k}" for k, v in sorted(counts.items()))]
        front = self.pareto()
        a, b = self.spec.pareto[:2]
        lines.append(f"Pareto front of {a} against {b} ({len(front)} of {int(counts.get('ok', 0))} ok rows):")
        shown = front
        if len(front) > MAX_SHOWN:          # evenly along the front, both ends kept
            shown = front[np.unique(np.linspace(0, len(front) - 1, MAX_SHOWN).round().astype(int))]
        rows = [dict(self._row(r), point=str(self._row(r)["point"])) for r in shown]
        lines.append(text_table(rows, self._columns()) if rows else "  (no ok point)")
        if len(shown) < len(front):
            lines.append(f"({len(shown)} of the front's {len(front)} rows, evenly along it; every one in --json's "
                         "pareto and the rows of --csv)")
        if self.presets:
            fa, fb = self.row_objective(a)[front], self.row_objective(b)[front]
            prow = []
            for p in self.presets:
                d = {"controller": p["controller"], "status": p["status"],
                     a + OBJECTIVES[a]: p.get(a + OBJECTIVES[a]), b + OBJECTIVES[b]: p.get(b + OBJECTIVES[b])}
                pa, pb = p.get(a + OBJECTIVES[a]), p.get(b + OBJECTIVES[b])
                better = [j for j in range(len(front)) if pb is not None and fb[j] <= pb]
                if better and pa is not None:
                    j = min(better, key=lambda j: fa[j])
                    fr = self._row(front[j])
                    d["front_point"] = f"{fr['controller']} #{fr['point']}"
                    d["front_" + a] = float(fa[j])
                    d["front_" + b] = float(fb[j])
                prow.append(d)
            lines.append(f"Table 4.1's presets (nominal settings) and the front's fastest point no worse in {b}:")
            ha, hb = HEADERS.get(a, a + OBJECTIVES[a]), HEADERS.get(b, b + OBJECTIVES[b])
            lines.append(text_table(prow, [("preset", "controller", str), ("status", "status", str),
                                           (ha, a + OBJECTIVES[a], general(4)), (hb, b + OBJECTIVES[b], general(4)),
                                           ("front point", "front_point", str),
                                           (ha, "front_" + a, general(4)), (hb, "front_" + b, general(4))]))
        missing = self.missing_points()
        if missing:
            lines.append(f"interrupted: {len(missing)} of {self.n_points} points did not run (points "
                         f"{_ranges(missing)}); rerun with --resume and the same --csv/--parquet file")
        refused = sorted({m for c in self.controllers for m in self.message_by[c] if m})
        if refused:
            lines.append(f"refused points ({sum(int(np.sum(self.message_by[c] != '')) for c in self.controllers)}"
                         f" rows, status invalid), e.g.: {refused[0]}")
        return "\n".join(lines)

    def figures(self):
        """``PATH-pareto`` (every ok row, the front and the presets) and ``PATH-heatmap-OBJECTIVE`` for
        the two ``spec.heatmap`` parameters."""
        from axislab.contour import sweep_plots

        return sweep_plots.figures(self)

    def rows(self, sweep_id=""):
        """Columns ``{name: array}`` with one row per point and controller on this path."""
        n, k = self.n_points, len(self.controllers)
        cols = {"sweep_id": np.full(n * k, sweep_id, object), "path": np.full(n * k, self.path.name, object),
                "controller": np.repeat(np.array(self.controllers, object), n),
                "point": np.tile(np.arange(n), k)}
        for p in self.spec.parameters:
            cols[p.column] = np.tile(self.values[p.key], k)
        cols["status"] = self.row_status().astype(object)
        for o in self.spec.objectives:
            cols[o + OBJECTIVES[o]] = self.row_objective(o)
        cols["message"] = np.concatenate([self.message_by[c] for c in self.controllers]).astype(object)
        return cols


def _ranges(idx):
    """``[0, 1, 2, 5]`` as ``"0-2, 5"``."""
    out, start = [], None
    for j, i in enumerate(idx):
        if start is None:
            start = i
        if j + 1 == len(idx) or idx[j + 1] != i + 1:
            out.append(f"{start}-{i}" if i != start else f"{i}")
            start = None
    return ", ".join(out)


@dataclasses.dataclass(eq=False)
class SweepReport(Report):
    """The sweep's results, one :class:`SweepResult` per path, and ``sweep_id``."""

    sweep_id: str = ""
    interrupted: int = 0

    @property
    def exit_code(self):
        """0 when every point ran and some point is ok; 3 when no point on some path is ok; when
        interrupted (the finished points are written first), 130 for Ctrl-C, 143 for SIGTERM."""
        if self.interrupted:
            return self.interrupted
        return 0 if self.ok else 3

    def table(self):
        return "\n\n".join([self.title, *(r.table() for r in self.results)])

    def rows(self):
        """Every path's rows as one set of columns: what ``--csv`` and ``--parquet`` write."""
        parts = [r.rows(self.sweep_id) for r in self.results]
        return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


def _presets(machine, path, objectives, tolerance):
    """Table 4.1's controllers (:data:`~axislab.contour.controllers.PRESETS`) run once each on the
    scenario's machine and path, with their own settings."""
    from axislab.contour.batch import run_batch
    from axislab.contour.controllers import PRESETS

    out = []
    for c in PRESETS.values():
        r = run_batch(machine, path, c, {"delta_static": [c.delta_static]}, threads=1, tolerance=tolerance,
                      master_error=any(o.endswith("_master") for o in objectives))
        d = {"controller": c.name, "status": str(r["status"][0])}
        for o in objectives:
            d[o + OBJECTIVES[o]] = float(_objective(r, o)[0])
        out.append(d)
    return out


def _load_done(done, sw, pairs, values, n):
    """Fill, from rows written before (``done``: columns as :meth:`SweepReport.rows` gives), the
    figures of the points that finished under every pair; return the mask of those points."""
    from axislab.exceptions import InputError

    finished = np.ones(n, bool)
    if done is None:
        return np.zeros(n, bool), {}
    ids = set(np.asarray(done["sweep_id"]).astype(str).tolist())
    if ids and ids != {sw.sweep_id}:
        raise InputError("--resume", sorted(ids)[0], f"a file written by this sweep (sweep_id {sw.sweep_id}): the "
                         "scenario or axislab changed since; remove the file or write another")
    need = [p.column for p in sw.spec.parameters] + [o + OBJECTIVES[o] for o in sw.spec.objectives]
    for k in need:
        if k not in done:
            raise InputError("--resume", k, f"a file with every column of this sweep ({', '.join(need)})")
    got = {}
    key = list(zip(np.asarray(done["path"]).astype(str), np.asarray(done["controller"]).astype(str),
                   np.asarray(done["point"]).astype(int)))
    status = np.asarray(done["status"]).astype(str)
    for j, kk in enumerate(key):
        if status[j] != NOT_RUN:
            got[kk] = j
    for path, c in pairs:
        has = np.array([(path.name, c.name, i) in got for i in range(n)], bool) if n else np.zeros(0, bool)
        finished &= has
    # A finished row must be of the same point: its parameters as this sweep draws them.
    for i in np.flatnonzero(finished):
        for path, c in pairs:
            j = got[(path.name, c.name, int(i))]
            for p in sw.spec.parameters:
                if float(done[p.column][j]) != float(values[p.key][i]):
                    raise InputError("--resume", f"point {i} {p.column} = {float(done[p.column][j])!r}",
                                     f"{float(values[p.key][i])!r}, as this sweep draws it: the file is of another "
                                     "sweep")
            break
    return finished, got


def _pairs(sw):
    """The (path, controller) runs of every point, in the scenario's order."""
    spec = sw.spec
    return [(p, c) for p, c in sw.scenario.runs() if spec.controllers is None or c.name in spec.controllers]


class ChunkJob:
    """What a chunk needs besides its points: the sweep scenario, the core's threads and whether the
    master-path error is asked for. Picklable (a cluster ships it to each worker once)."""

    def __init__(self, sw, threads, master):
        self.sw, self.threads, self.master = sw, threads, master
        self._pairs = None

    def __getstate__(self):
        return {"sw": self.sw, "threads": self.threads, "master": self.master}

    def __setstate__(self, state):
        self.__dict__.update(state, _pairs=None)

    @property
    def pairs(self):
        if self._pairs is None:
            self._pairs = _pairs(self.sw)
        return self._pairs

    def run_pair(self, k, cols):
        """The ``k``-th pair's batch on the points ``cols``: the figures the sweep keeps."""
        from axislab.contour.batch import run_batch

        p, c = self.pairs[k]
        sc = self.sw.scenario
        r = run_batch(sc.machine, p, c, cols, threads=self.threads, tolerance=sc.tolerance(p),
                      master_error=self.master)
        return {"status": r["status"], "invalid": r["invalid"], **{o: r[o] for o in self.sw.spec.objectives}}

    def __call__(self, cols):
        """Every pair's batch on the points ``cols``."""
        return [self.run_pair(k, cols) for k in range(len(self.pairs))]


class LocalChunks:
    """The chunks in this process, one after another (each batch on ``threads`` cores)."""

    def run(self, job, chunks, step):
        """Yield ``(idx, [figures per pair])`` for each ``(idx, cols)`` of ``chunks``, calling
        ``step(runs)`` after each batch."""
        for idx, cols in chunks:
            out = []
            for k in range(len(job.pairs)):
                out.append(job.run_pair(k, cols))
                step(len(idx))
            yield idx, out


def sweep_report(scenario, *, chunk=None, threads=None, progress=None, done=None, checkpoint=None, executor=None):
    """Run a contour scenario's ``[sweep]``: every point under every listed controller on every path
    (Seethaler 1993, chapter 3's state-line settings; Table 4.1's presets beside the front).

    Parameters
    ----------
    scenario : str, path or SweepScenario
        A contour scenario with a ``[sweep]`` table (docs/sweep.md), or one read by :func:`read`.
    chunk : int, optional
        Points per core call (default ``sweep.chunk``, 1024); results do not depend on it.
    threads : int, optional
        Worker threads of the core (default: every core).
    progress : callable, optional
        ``progress(runs_done, runs_total)`` after each chunk of each controller and path.
    done : dict, optional
        Rows written by an earlier run of this sweep (what :meth:`SweepReport.rows` gives, read back):
        their points are not run again.
    checkpoint : callable, optional
        ``checkpoint(snapshot)`` after each whole chunk; ``snapshot()`` is the report of the rows so far
        (the points still to run as ``not_run``, no presets), for a caller that saves it now and then.
    executor : optional
        Where the chunks run: :class:`LocalChunks` (the default: here, one after another) or
        :class:`axislab.contour.sweep_dask.DaskChunks` (on a Dask cluster); the figures are the same.

    Returns
    -------
    SweepReport
        One :class:`SweepResult` per path. Ctrl-C (KeyboardInterrupt), or the CLI's SIGTERM, ends the
        sweep with the finished chunks kept and ``interrupted`` set to the exit code (130, 143).

    Examples
    --------
    >>> from axislab import examples
    >>> r = sweep_report(examples.path("sweep-corner.toml"))
    >>> res = r.results[0]
    >>> res.n_points, res.controllers
    (108, ['velocity spline', 'velocity feedforward'])
    """
    from axislab.contour.interruption import Interruption
    from axislab.contour.sampling import points

    sw = scenario if isinstance(scenario, SweepScenario) else read(scenario)
    spec = sw.spec
    pairs = _pairs(sw)
    columns = points([p.spec for p in spec.parameters], spec.method, samples=spec.samples, seed=spec.seed)
    values = {p.key: col for p, col in zip(spec.parameters, columns)}
    n = len(columns[0])
    master = any(o.endswith("_master") for o in spec.objectives)
    figs = {(p.name, c.name): {o: np.full(n, np.nan) for o in spec.objectives} for p, c in pairs}
    status = {(p.name, c.name): np.full(n, NOT_RUN, object) for p, c in pairs}
    message = {(p.name, c.name): np.full(n, "", object) for p, c in pairs}
    finished, got = _load_done(done, sw, pairs, values, n)
    for p, c in pairs:
        key = (p.name, c.name)
        for i in np.flatnonzero(finished):
            j = got[(p.name, c.name, int(i))]
            status[key][i] = str(done["status"][j])
            message[key][i] = "" if done["message"][j] is None else str(done["message"][j])
            if message[key][i] == "nan":
                message[key][i] = ""
            for o in spec.objectives:
                figs[key][o][i] = float(done[o + OBJECTIVES[o]][j])
    todo = np.flatnonzero(~finished)
    size = chunk or spec.chunk
    total, ran = len(todo) * len(pairs), 0

    def step(runs):
        nonlocal ran
        ran += runs
        if progress:
            progress(ran, total)

    job = ChunkJob(sw, threads, master)
    chunks = ((idx, {name: values[prm.key][idx] for prm in spec.parameters for name in prm.names})
              for idx in (todo[a:a + size] for a in range(0, len(todo), size)))
    with Interruption() as stop:
        # A chunk is kept whole (every pair), so that a resumed sweep skips whole points; chunks may
        # come back in any order (a cluster's), each is stored at its own points.
        with contextlib.closing((executor or LocalChunks()).run(job, chunks, step)) as finished_chunks:
            for idx, out in finished_chunks:
                for (p, c), r in zip(pairs, out):
                    key = (p.name, c.name)
                    status[key][idx] = r["status"]
                    for j, m in r["invalid"].items():
                        message[key][idx[j]] = m
                    for o in spec.objectives:
                        figs[key][o][idx] = _objective(r, o)
                if checkpoint:
                    checkpoint(lambda: _report(sw, pairs, values, figs, status, message, 0, presets=False))
    interrupted = stop.code
    return _report(sw, pairs, values, figs, status, message, interrupted, presets=not interrupted)


def _report(sw, pairs, values, figs, status, message, interrupted, presets=True):
    """The report of the rows as they stand (a snapshot shares the arrays; ``presets`` runs them)."""
    sc, spec = sw.scenario, sw.spec
    results = []
    for path in sc.paths:
        names = [c.name for p, c in pairs if p is path]
        if not names:
            continue
        tol = sc.tolerance(path)
        results.append(SweepResult(
            path, names, spec, values, {c: figs[(path.name, c)] for c in names},
            {c: status[(path.name, c)] for c in names}, {c: message[(path.name, c)] for c in names},
            _presets(sc.machine, path, spec.objectives, tol) if presets else [], tol))
    return SweepReport("sweep", sw.source, sc.title, results, sweep_id=sw.sweep_id, interrupted=interrupted)
