"""The ``[sweep]`` table of a contour scenario: which keys vary, over what, how they are sampled and
what is recorded (docs/sweep.md).

A parameter is named by its key path in the scenario (``controller.delta_static``,
``axis_defaults.filter.zeta``, ``axis[1].filter.zeta`` or ``axis.y.filter.zeta``, ``machine.master_period``,
``path.increment``) and mapped onto a parameter of :func:`axislab.contour.batch.run_batch`, in the unit
that key takes in the scenario.
"""

import dataclasses
import math
import re

import numpy as np

from axislab.contour.batch import FIGURES
from axislab.contour.sampling import METHODS, grid_size
from axislab.exceptions import ScenarioError
from axislab.scenario import Table
from axislab.units import to_si

#: The most runs (points × controllers × paths) one sweep may ask for: 10^7 runs of the 500 RPM corner
#: take about half an hour on one core (BENCHMARKS.md: 10^6 in 171 s) and their rows a few GB.
MAX_RUNS = 10**7

#: Key path -> (run_batch name, unit, kind). ``unit`` "" is a plain number; kind "even" a whole even
#: number, "bool" true or false (0 or 1).
KEYS = {
    "controller.delta_static": ("delta_static", "BLU", "real"),
    "controller.allowance": ("allowance", "", "real"),
    "controller.velocity_average": ("velocity_average", "", "even"),
    "controller.feedforward": ("feedforward", "", "bool"),
    "machine.master_period": ("master_period", "s", "real"),
    "machine.slave_period": ("slave_period", "s", "real"),
}
FILTER_KEYS = {"zeta": ("", "real"), "phase_lag": ("s", "real"), "Kp": ("", "real"), "A": ("", "real"),
               "B": ("", "real")}
PATH_KEYS = {"increment": "BLU", "radius": "BLU", "frequency": "Hz", "turns": "", "ramp": "s", "feed": "BLU/s"}

#: Objectives: run_batch's figures and eta, with the unit suffix of their columns.
OBJECTIVES = {"traverse_time": "_s", "hold_time": "_s", "settle_time": "_s", "max_path_error": "_blu",
              "rms_path_error": "_blu", "stop_error": "_blu", "max_path_error_master": "_blu",
              "rms_path_error_master": "_blu", "peak_current": "_a", "saturated_time": "_s",
              "status_time": "_s", "eta": "_per_s"}
assert set(OBJECTIVES) - {"eta"} <= set(FIGURES)
DEFAULT_OBJECTIVES = ("traverse_time", "max_path_error", "rms_path_error", "peak_current", "saturated_time",
                      "hold_time")
SUFFIX = {"BLU": "_blu", "s": "_s", "Hz": "_hz", "": "", "BLU/s": "_blu_s"}


@dataclasses.dataclass(frozen=True)
class Parameter:
    """One swept key: its key path, run_batch name(s), unit, and range or list (see sampling)."""

    key: str
    names: tuple          # the run_batch names it sets (one, or one per axis)
    unit: str
    kind: str
    spec: tuple           # ("range", lo, hi, steps, step) or ("list", values)

    @property
    def column(self):
        """The column name: the key path with its unit suffix (``controller.delta_static_blu``)."""
        return self.key + SUFFIX[self.unit]


@dataclasses.dataclass(frozen=True)
class SweepSpec:
    """A parsed ``[sweep]`` table."""

    parameters: tuple
    method: str
    samples: int | None
    seed: int
    objectives: tuple
    controllers: tuple | None
    pareto: tuple
    heatmap: tuple
    chunk: int

    def n_points(self):
        """Points of the sweep (the grid's size, or the sample count)."""
        return grid_size([p.spec for p in self.parameters]) if self.method == "grid" else self.samples


def _axis_key(key, data, axis_names):
    """``axis[i].filter.K`` / ``axis.NAME.filter.K`` -> (axis name, K) or None."""
    m = re.fullmatch(r"axis\[(\d+)\]\.filter\.(\w+)", key) or re.fullmatch(r"axis\.([^.]+)\.filter\.(\w+)", key)
    if not m:
        return None
    which, k = m.groups()
    if which.isdigit():
        i = int(which)
        if i >= len(axis_names):
            raise ScenarioError(f"sweep.parameters.{key!r}", key, f"an axis index below {len(axis_names)}")
        which = axis_names[i]
    elif which not in axis_names:
        raise ScenarioError(f"sweep.parameters.{key!r}", key, "an axis named in [[axis]] (" + ", ".join(axis_names) + ")")
    return which, k


def _resolve(key, data, scenario):
    """``(run_batch names, unit, kind)`` of a key path, or a ScenarioError naming the key paths known."""
    where = f"sweep.parameters.{key!r}"
    known = ("one of " + ", ".join(KEYS) + ", axis_defaults.filter.KEY, axis[I].filter.KEY or axis.NAME.filter.KEY "
             "(KEY: " + ", ".join(FILTER_KEYS) + "), path.KEY (" + ", ".join(PATH_KEYS) + ")")
    if key in KEYS:
        name, unit, kind = KEYS[key]
        return (name,), unit, kind
    axis_names = [a.name for a in scenario.machine.axes]
    if key.startswith("axis_defaults.filter."):
        k = key.rsplit(".", 1)[1]
        if k not in FILTER_KEYS:
            raise ScenarioError(where, key, known)
        # An [[axis]] that sets the key itself does not take the default: so in the sweep too.
        entries = data.get("axis", [])
        takes = [a for a, e in zip(axis_names, entries) if k not in (e.get("filter") or {})]
        if not takes:
            raise ScenarioError(where, key, f"a key some [[axis]] takes from axis_defaults (every axis sets filter.{k})")
        names = (k,) if len(takes) == len(axis_names) else tuple(f"{a}.{k}" for a in takes)
        return names, *FILTER_KEYS[k]
    hit = _axis_key(key, data, axis_names)
    if hit:
        axis, k = hit
        if k not in FILTER_KEYS:
            raise ScenarioError(where, key, known)
        return (f"{axis}.{k}",), *FILTER_KEYS[k]
    if key.startswith("path.") and key.count(".") == 1:
        k = key[5:]
        if k not in PATH_KEYS:
            raise ScenarioError(where, key, known)
        for p in scenario.paths:
            if not dataclasses.is_dataclass(p) or k not in {f.name for f in dataclasses.fields(p)}:
                raise ScenarioError(where, key, f"a key of every path: path {p.name!r} ({type(p).__name__}) has no {k}")
        return (key,), PATH_KEYS[k], "real"
    raise ScenarioError(where, key, known)


def _value(key, x, unit, kind):
    """One value of a parameter in the key's unit, checked against its kind."""
    if kind == "bool":
        if isinstance(x, bool):
            return float(x)
        raise ScenarioError(key, x, "true or false")
    raw = x
    if unit == "":
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(float(x)):
            raise ScenarioError(key, x, "a plain number (this key has no unit)")
        x = float(x)
    else:
        x = to_si(key, x, unit)
    if kind == "even" and not (x.is_integer() and x >= 2 and x % 2 == 0):
        raise ScenarioError(key, raw, "an even whole number >= 2 (master periods, eq 3.11)")
    return x


def _spec(key, raw, unit, kind, method):
    """("range", lo, hi, steps, step) or ("list", values) from a ``{from, to, steps}`` table or a list."""
    where = f"sweep.parameters.{key!r}"
    if isinstance(raw, list) or (isinstance(raw, dict) and "values" in raw):
        values = raw
        if isinstance(raw, dict):
            t = Table(raw, where)
            values = t.raw("values")
            t.done()
        if not isinstance(values, list) or not values:
            raise ScenarioError(where, values, "a non-empty list of values, or {from, to, steps}")
        return ("list", tuple(_value(f"{where}[{i}]", x, unit, kind) for i, x in enumerate(values)))
    if not isinstance(raw, dict):
        raise ScenarioError(where, raw, 'a range such as {from = "0 BLU", to = "80 BLU", steps = 9} or a list of values')
    if kind == "bool":
        raise ScenarioError(where, raw, "a list: [false, true]")
    t = Table(raw, where)
    lo = _value(t.key("from"), t.raw("from"), unit, kind)
    hi = _value(t.key("to"), t.raw("to"), unit, kind)
    steps = None
    if method == "grid":
        if not t.has("steps"):
            raise ScenarioError(t.key("steps"), "missing", "a whole number of values >= 1 (method grid)")
        steps = t.integer("steps")
        if steps < 1:
            raise ScenarioError(t.key("steps"), steps, "a whole number of values >= 1 (method grid)")
        if steps > MAX_RUNS:
            raise ScenarioError(t.key("steps"), steps, f"at most {MAX_RUNS} values (the sweep's budget)")
    elif t.has("steps"):
        raise ScenarioError(t.key("steps"), t.raw("steps"), f"no steps for method {method} (samples sets the count)")
    if hi < lo:
        raise ScenarioError(t.key("to"), t.raw("to"), f"a value >= from ({t.raw('from')!r}): an empty range")
    if hi == lo and (steps or 2) > 1:
        raise ScenarioError(t.key("to"), t.raw("to"), f"a value > from ({t.raw('from')!r}), or steps = 1: the range "
                            "is one value")
    t.done()
    step = 2.0 if kind == "even" else None
    if steps is not None and steps > 1 and kind == "even":
        values = np.linspace(lo, hi, steps)
        if not all(v.is_integer() and v % 2 == 0 for v in values):
            raise ScenarioError(t.key("steps"), steps, f"a count that gives even whole numbers from {lo:g} to {hi:g} "
                                f"({(hi - lo) / 2 + 1:g} values), or a list")
    return ("range", lo, hi, steps, step)


def parse_controllers(t, scenario, table):
    """The ``controllers`` key of a ``[sweep]`` or ``[tune]`` table: the names of the scenario's controllers
    to run (``None``: all), none of them cross-coupled (the batch runs lead-lag filters and PID laws)."""
    controllers = None
    if t.has("controllers"):
        controllers = t.raw("controllers")
        names = [c.name for c in scenario.controllers]
        if not isinstance(controllers, list) or not controllers:
            raise ScenarioError(f"{table}.controllers", controllers,
                                "a non-empty list of controller names: " + ", ".join(names))
        for i, c in enumerate(controllers):
            if c not in names:
                raise ScenarioError(f"{table}.controllers[{i}]", c, "one of the scenario's controllers: " + ", ".join(names))
        controllers = tuple(dict.fromkeys(controllers))
    for c in scenario.controllers:
        if (controllers is None or c.name in controllers) and c.cross_coupling is not None:
            raise ScenarioError(f"{table}.controllers", c.name, "controllers without cross-coupled control (the batch "
                                f"runs lead-lag filters and PID laws); list the others in {table}.controllers")
    return controllers


def parse_sweep(raw, data, scenario):
    """The :class:`SweepSpec` of the ``[sweep]`` table ``raw`` of the scenario (the file's dict ``data``,
    and ``scenario`` as parsed); every error names its key, the value and what was expected."""
    t = Table(raw, "sweep")
    method = t.string("method", "grid", choices=METHODS)
    seed = t.integer("seed", 0)
    if seed < 0:
        raise ScenarioError("sweep.seed", seed, "a whole number >= 0")
    samples = None
    if method != "grid":
        samples = t.integer("samples")
        if samples < 1:
            raise ScenarioError("sweep.samples", samples, "a whole number of points >= 1")
    elif t.has("samples"):
        raise ScenarioError("sweep.samples", t.raw("samples"), "no samples for method grid (steps set its size)")
    ptab = t.raw("parameters")
    if not isinstance(ptab, dict) or not ptab:
        raise ScenarioError("sweep.parameters", ptab, 'a table of key paths, e.g. "controller.delta_static" = '
                            '{from = "0 BLU", to = "80 BLU", steps = 9}')
    params, taken = [], {}
    for key, value in ptab.items():
        names, unit, kind = _resolve(key, data, scenario)
        for n in names:
            if n in taken:
                raise ScenarioError(f"sweep.parameters.{key!r}", key, f"a key other than {taken[n]!r} (both set {n})")
            taken[n] = key
        params.append(Parameter(key, names, unit, kind, _spec(key, value, unit, kind, method)))
    objectives = t.raw("objectives", list(DEFAULT_OBJECTIVES))
    if not isinstance(objectives, list) or not objectives:
        raise ScenarioError("sweep.objectives", objectives, "a non-empty list of " + ", ".join(OBJECTIVES))
    for i, o in enumerate(objectives):
        if o not in OBJECTIVES:
            raise ScenarioError(f"sweep.objectives[{i}]", o, "one of " + ", ".join(OBJECTIVES))
    pareto = t.raw("pareto", ["traverse_time", "max_path_error"])
    if not isinstance(pareto, list) or len(pareto) < 2:
        raise ScenarioError("sweep.pareto", pareto, "a list of two or more objectives, all minimised")
    for i, o in enumerate(pareto):
        if o not in OBJECTIVES:
            raise ScenarioError(f"sweep.pareto[{i}]", o, "one of " + ", ".join(OBJECTIVES))
    # The front's objectives are always recorded.
    objectives = tuple(dict.fromkeys([*pareto, *objectives]))
    controllers = parse_controllers(t, scenario, "sweep")
    keys = [p.key for p in params]
    heatmap = t.raw("heatmap", keys[:2] if len(keys) >= 2 else [])
    if not isinstance(heatmap, list) or (heatmap and (len(heatmap) != 2 or len(set(heatmap)) != 2)):
        raise ScenarioError("sweep.heatmap", heatmap, "two distinct swept key paths (or [] for no heat maps)")
    for i, k in enumerate(heatmap):
        if k not in keys:
            raise ScenarioError(f"sweep.heatmap[{i}]", k, "one of the swept key paths: " + ", ".join(keys))
    chunk = t.integer("chunk", 1024)
    if chunk < 1:
        raise ScenarioError("sweep.chunk", chunk, "a whole number of points >= 1")
    t.done()
    spec = SweepSpec(tuple(params), method, samples, seed, objectives, controllers, tuple(pareto), tuple(heatmap), chunk)
    n_pairs = len(spec.controllers or scenario.controllers) * len(scenario.paths)
    n = spec.n_points()
    if n * n_pairs > MAX_RUNS:
        key = "sweep.samples" if method != "grid" else "sweep.parameters"
        raise ScenarioError(key, n, f"at most {MAX_RUNS:.0e} runs: {n} points x {n_pairs} controller-path pairs is "
                            f"{n * n_pairs} (the sweep's budget, docs/sweep.md)".replace("1e+07", "10^7"))
    return spec
