"""Many runs of one machine in one call: a sweep's points run by the core's batch entry
(``axislab_core::batch``) on every core, without time series, each point's figures bit for bit those
of :meth:`~axislab.contour.machine.Machine.run` on the same configuration (Seethaler 1993, chapter 3).

A point is the machine, the path and the controller with some parameters changed (:data:`PARAMETERS`).
Points that differ only in the core's own parameters (``delta_static``, ``allowance``) share one slave
reference and one filter; every distinct value of the others (velocity averaging, the periods, a path
key, a filter) is set up once, by :func:`point_setup`, which is also how one point is run again with its
time series: ``Machine.run`` on what :func:`point_setup` returns.
"""

import math
from dataclasses import fields, is_dataclass, replace

import numpy as np

from axislab import _core
from axislab import _validate as v
from axislab.contour.controllers import Controller
from axislab.design.ubc_filter import design_filter, UbcFilter
from axislab.exceptions import InputError

#: Parameters the core varies itself, point by point (one reference and one filter for all values).
CORE_PARAMETERS = ("delta_static", "allowance")
#: Parameters that change the slave reference: each distinct value builds its reference once.
REFERENCE_PARAMETERS = ("velocity_average", "master_period", "slave_period")
#: Filter parameters, for every axis or (``"x.zeta"``) for one: designed by eqs 3.20-3.27 from ``zeta`` and
#: ``phase_lag`` [s], or given as the discrete ``Kp``, ``A``, ``B`` of eq 3.3.
FILTER_PARAMETERS = ("zeta", "phase_lag", "Kp", "A", "B")
#: Every accepted name: the above, ``feedforward`` (0 or 1) and ``path.FIELD`` (a number of the path,
#: e.g. ``path.increment``, the corner's speed in BLU per master period).
PARAMETERS = CORE_PARAMETERS + REFERENCE_PARAMETERS + FILTER_PARAMETERS + ("feedforward",)

#: The status names, indexed by the ``status_code`` that :func:`run_batch` returns.
STATUS_NAMES = ("ok", "feed_hold_timeout", "diverged", "time_limit", "out_of_tolerance", "not_settled", "invalid")
_INVALID = STATUS_NAMES.index("invalid")
_CRITERIA = {"none": 0, "static": 1, "absolute": 2, "velocity_spline": 3}

#: Figures of :func:`run_batch`, one value per point (``axis_peak_current``: one row per point).
FIGURES = ("traverse_time", "hold_time", "settle_time", "max_path_error", "rms_path_error", "stop_error",
           "max_path_error_master", "rms_path_error_master", "peak_current", "saturated_time", "status_time", "steps")


def _columns(machine, path, points):
    """The points as ``{name: float array}``, every name known and every column 1-D, finite, of one length."""
    if not isinstance(points, dict) or not points:
        raise InputError("points", type(points).__name__, "a dict of parameter name -> 1-D array, at least one")
    axes = [a.name for a in machine.axes]
    path_fields = {f.name for f in fields(path)} if is_dataclass(path) else set()
    out, n = {}, None
    for name, values in points.items():
        base = name.split(".", 1)[1] if isinstance(name, str) and "." in name else name
        if isinstance(name, str) and name.startswith("path."):
            if base not in path_fields:
                raise InputError(f"points[{name!r}]", name, f"path.FIELD with FIELD one of the path's fields "
                                 f"({', '.join(sorted(path_fields)) or 'none'})")
        elif isinstance(name, str) and "." in name:
            axis = name.split(".", 1)[0]
            if axis not in axes or base not in FILTER_PARAMETERS:
                raise InputError(f"points[{name!r}]", name, f"AXIS.KEY with AXIS one of {', '.join(axes)} and KEY "
                                 f"one of {', '.join(FILTER_PARAMETERS)}")
        elif name not in PARAMETERS:
            raise InputError(f"points[{name!r}]", name, "one of " + ", ".join(PARAMETERS) + ", AXIS.KEY or path.FIELD")
        try:
            a = np.asarray(values, dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"points[{name!r}]", type(values).__name__, "a 1-D array of numbers") from None
        if a.ndim != 1 or len(a) == 0:
            raise InputError(f"points[{name!r}]", f"an array of shape {a.shape}", "a 1-D array of at least one value")
        if n is not None and len(a) != n:
            raise InputError(f"points[{name!r}]", f"{len(a)} values", f"{n} values, as every other parameter")
        bad = np.flatnonzero(~np.isfinite(a))
        if len(bad):
            raise InputError(f"points[{name!r}][{int(bad[0])}]", a[bad[0]], "a finite number")
        out[name], n = np.ascontiguousarray(a), len(a)
    return out, n


def _number(name, x):
    """A column's value as the Python number the model objects take (whole numbers for counts)."""
    if name in ("velocity_average", "feedforward"):
        if float(x).is_integer():
            return bool(x) if name == "feedforward" else int(x)
    return float(x)


def point_setup(machine, path, controller, point):
    """``(machine, path, controller)`` with the parameters of ``point`` (``{name: value}``, the names of
    :data:`PARAMETERS`) set: what :func:`run_batch` runs for that point, and what ``Machine.run`` runs
    again with its time series.

    A changed slave period designs every filter again for it (from the filter's ``zeta`` and its ramp
    lag, eq 3.8) unless the point gives the filter; a filter given in part keeps the rest from the axis's
    own filter. Raises InputError naming the parameter the model refuses.
    """
    point = {k: _number(k, v) for k, v in point.items()}
    opts = {k: point[k] for k in ("delta_static", "allowance", "velocity_average", "feedforward") if k in point}
    controller = controller.with_options(**opts) if opts else controller
    path_opts = {k[5:]: point[k] for k in point if k.startswith("path.")}
    if path_opts:
        path = replace(path, **path_opts)
    T = point.get("slave_period", machine.slave_period)
    axes = []
    for ax in machine.axes:
        f, s = ax.filter, ax.servo
        given = {k: point[key] for k in FILTER_PARAMETERS for key in (k, f"{ax.name}.{k}") if key in point}
        design = [k for k in ("zeta", "phase_lag") if k in given]
        discrete = [k for k in ("Kp", "A", "B") if k in given]
        if design and discrete:
            raise InputError(f"points {ax.name} filter", sorted(given), "either zeta, phase_lag or Kp, A, B, not both")
        if discrete:
            f = UbcFilter.from_discrete(s, given.get("Kp", f.Kp), given.get("A", f.A), given.get("B", f.B), T,
                                        f.method)
        elif design or T != f.slave_period:
            f = design_filter(s, zeta=given.get("zeta", f.zeta), phase_lag=given.get("phase_lag", f.ramp_lag(s)),
                              slave_period=T, method=f.method)
        axes.append(replace(ax, filter=f))
    kw = {k: point[k] for k in ("master_period", "slave_period") if k in point}
    machine = replace(machine, axes=tuple(axes), **kw)
    return machine, path, controller


def _reference(machine, path, controller):
    """``(commanded position, velocity, slave path, config, programmed time, path speed, master polyline)``
    as ``Machine.run`` makes them."""
    # The reference does not depend on the criterion or the feedforward; without them no axis spec can be
    # refused here (that is the filter's group's refusal).
    args = machine.core_arguments(path, controller.with_options(criterion="none", feedforward=False))
    nominal = np.asarray(path.master_samples(machine.master_period), float)
    changed = controller.compensate_mismatch or controller.prefilter is not None
    slave = machine.reference(nominal, controller)[0] if changed else args.reference
    speed = float(path.nominal_speed(machine.master_period))
    return (args.reference, args.velocity, np.ascontiguousarray(slave), args.config, args.programmed_time, speed,
            np.ascontiguousarray(nominal))


def _groups(cols, names, n):
    """``(representative rows, inverse)`` of the distinct value rows of the columns ``names``."""
    if not names:
        return np.zeros(1, int), np.zeros(n, int)
    stacked = np.column_stack([cols[k] for k in names])
    _, first, inverse = np.unique(stacked, axis=0, return_index=True, return_inverse=True)
    return first, inverse.reshape(-1)


def run_batch(machine, path, controller, points, *, threads=None, tolerance=None, master_error=False):
    """Run ``path`` under ``controller`` on ``machine`` once per point, on ``threads`` cores (default all),
    and return each point's figures as arrays.

    Parameters
    ----------
    machine : Machine
    path : path object
    controller : Controller
        Lead-lag filters only: a PID law or a prefilter is kept as given; cross-coupled control is refused.
    points : dict
        ``{name: 1-D array}``, all of one length: ``delta_static`` [BLU], ``allowance`` (the factor on the
        ramp lag, eq 3.8), ``feedforward`` (0 or 1), ``velocity_average`` (master periods, eq 3.11),
        ``master_period`` and ``slave_period`` [s], the filter's ``zeta`` and ``phase_lag`` [s] (eqs 3.20-3.27) or
        ``Kp``, ``A``, ``B`` (eq 3.3), each for every axis or as ``"AXIS.KEY"`` for one, and ``path.FIELD``
        for a number of the path (``path.increment``: a corner's BLU per master period, its speed).
    threads : int, optional
        Worker threads (default: one per core).
    tolerance : float, optional
        Path tolerance [BLU], as ``Machine.run(..., tolerance=...)``.
    master_error : bool
        Measure the path error against the master polyline too (``max_path_error_master``,
        ``rms_path_error_master``; a second search, about a third more time a point); NaN otherwise.

    Returns
    -------
    dict
        ``status`` (names, an array of str), ``status_code`` (index into ``status_names``),
        ``status_axis`` (axis name or None), ``status_time`` [s], ``traverse_time`` [s],
        ``programmed_time`` [s], ``hold_time`` [s], ``settle_time`` [s], ``max_path_error``,
        ``rms_path_error`` and ``stop_error`` [BLU] (against the slave reference path),
        ``max_path_error_master`` and ``rms_path_error_master`` [BLU] (with ``master_error``),
        ``eta`` [1/s] (eq 4.9), ``peak_current`` [A], ``axis_peak_current`` [A] ``(points, axes)``,
        ``saturated_time`` [s], ``steps``; ``reference`` (the index of each point's shared reference) and
        ``invalid`` (``{point: message}`` for every point refused). A figure that does not apply is NaN
        (None for ``Run.to_dict``). Points' figures equal ``Machine.run(*point_setup(...))``'s.

    Examples
    --------
    >>> from axislab import examples
    >>> from axislab.contour.controllers import preset
    >>> from axislab.contour.scenario import read
    >>> sc = read(examples.path("ubc-corner-500rpm.toml"))
    >>> r = run_batch(sc.machine, sc.paths[0], preset("velocity_spline"), {"delta_static": [0.0, 10.0, -1.0]})
    >>> list(r["status"]), sorted(r["invalid"])
    (['ok', 'ok', 'invalid'], [2])
    >>> bool(r["traverse_time"][0] > r["traverse_time"][1])      # a smaller δ holds the line longer (eq 3.15)
    True
    """
    from axislab.contour.machine import Machine

    if not isinstance(machine, Machine):
        raise InputError("machine", type(machine).__name__, "a Machine")
    if not isinstance(controller, Controller):
        raise InputError("controller", controller, "a Controller")
    if controller.cross_coupling is not None:
        raise InputError(f"controller {controller.name!r} cross_coupling", controller.cross_coupling,
                         "no cross-coupled control in a batch (run it with Machine.run)")
    if threads is not None and (isinstance(threads, bool) or not isinstance(threads, int) or threads < 1):
        raise InputError("threads", threads, "a whole number of threads >= 1, or None for every core")
    if tolerance is not None:
        tolerance = v.positive("tolerance", tolerance)
    cols, n = _columns(machine, path, points)
    reference_keys = [k for k in cols if k in REFERENCE_PARAMETERS or k.startswith("path.")]
    setup_keys = [k for k in cols if k not in CORE_PARAMETERS]
    if controller.compensate_mismatch:                     # eq 3.31 shifts the reference by the axes' lags
        reference_keys = setup_keys
    invalid = {}

    # The core's own parameters, refused point by point as Controller refuses them.
    for key, ok, expected in (("delta_static", lambda x: x >= 0, "a number >= 0"),
                              ("allowance", lambda x: x > 0, "a number > 0")):
        if key in cols:
            for p in np.flatnonzero(~ok(cols[key])):
                invalid.setdefault(int(p), str(InputError(f"controller {controller.name!r} {key}",
                                                          float(cols[key][p]), expected)))

    # One setup (machine, filters, reference) per distinct value of the parameters that are not the core's.
    first, inverse = _groups(cols, setup_keys, n)
    na = machine.n_axes
    references, ref_of_key = [], {}
    group_ref = np.zeros(len(first), int)
    group_spec = np.zeros((len(first), 4, na))                # kp, a, b, ramp lag (0 where not used)
    group_ok = np.ones(len(first), bool)
    template = None
    for g, p in enumerate(first):
        point = {k: cols[k][p] for k in setup_keys}
        rkey = tuple(float(cols[k][p]) for k in reference_keys)
        try:
            m, q, c = point_setup(machine, path, controller, point)
            if rkey not in ref_of_key:
                ref_of_key[rkey] = len(references)
                references.append(_reference(m, q, c))
            group_ref[g] = ref_of_key[rkey]
            # allowance 1: the spec's phase lag is the ramp lag itself, scaled per point below.
            specs = [m._axis_spec(ax, c.with_options(allowance=1.0)) for ax in m.axes]
        except InputError as e:
            group_ok[g] = False
            for i in np.flatnonzero(inverse == g):
                invalid.setdefault(int(i), str(e))
            continue
        group_spec[g] = [[s[k] for s in specs] for k in ("kp", "a", "b", "phase_lag")]
        if template is None:
            template = (specs, m)

    refused = np.zeros(n, bool)
    refused[list(invalid)] = True
    run = np.flatnonzero(~refused)
    out_ref = np.where(group_ok[inverse], group_ref[inverse], -1)
    code = np.full(n, _INVALID, np.int64)
    result = {k: np.full(n, np.nan) for k in FIGURES if k != "steps"}
    result["steps"] = np.zeros(n, np.int64)
    result["status_axis_index"] = np.full(n, -1, np.int64)
    result["axis_peak_current"] = np.full((n, na), np.nan)
    if len(run):
        specs, m0 = template
        g = inverse[run]
        allowance = cols["allowance"][run] if "allowance" in cols else np.full(len(run), controller.allowance)
        delta = cols["delta_static"][run] if "delta_static" in cols else np.full(len(run), controller.delta_static)
        ff = cols["feedforward"][run] != 0 if "feedforward" in cols else np.full(len(run), controller.feedforward)
        lag = group_spec[g, 3]
        refs = [(pos, vel, slave, cfg["slave_period"], cfg["max_time"], master if master_error else None)
                for pos, vel, slave, cfg, _, _, master in references]
        raw = _core.simulate_batch(
            specs, references[0][3], refs,
            np.ascontiguousarray(group_ref[g], np.uint32), np.full(len(run), _CRITERIA[controller.criterion], np.uint8),
            np.ascontiguousarray(group_spec[g, 0]), np.ascontiguousarray(group_spec[g, 1]),
            np.ascontiguousarray(group_spec[g, 2]),
            np.ascontiguousarray(allowance[:, None] * lag), np.ascontiguousarray(np.repeat(delta[:, None], na, 1)),
            np.ascontiguousarray(np.where(ff[:, None], lag, 0.0)),
            m0.settle_band, tolerance, threads)
        code[run] = raw["status"]
        for k in FIGURES:
            result[k][run] = raw[k]
        result["status_axis_index"][run] = raw["status_axis"]
        result["axis_peak_current"][run] = raw["axis_peak_current"]
        for p, message in raw["invalid"]:
            invalid[int(run[p])] = message
    names = np.array(STATUS_NAMES, dtype=object)
    axis_names = np.array([a.name for a in machine.axes] + [None], dtype=object)
    programmed = np.array([r[4] for r in references] + [np.nan])
    speed = np.array([r[5] for r in references] + [np.nan])
    e = result["max_path_error"]
    with np.errstate(divide="ignore", invalid="ignore"):
        eta = np.where(e > 1e-9, speed[out_ref] / e, np.where(np.isnan(e), np.nan, np.inf))
    result.update({
        "status": names[code], "status_code": code, "status_names": STATUS_NAMES,
        "status_axis": axis_names[result["status_axis_index"]], "programmed_time": programmed[out_ref],
        "eta": eta, "reference": out_ref, "invalid": dict(sorted(invalid.items())),
    })
    return result
