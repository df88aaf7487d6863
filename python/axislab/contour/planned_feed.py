"""Feed planned ahead of time: a time-optimal parameterisation of the path within the axes' limits.

Seethaler (1993), sections 2.4.2 and 2.5.1: the PID controller's overshoot at sharp corners
is "addressed by preprogramming a path with sufficiently small accelerations", and Butler et al.
answer the ZPETC's saturation by path planning. Here the master samples are replaced by samples of the
time-optimal traversal of the same geometric path under per-axis velocity and acceleration limits,
found by TOPP-RA (Pham & Pham 2018, reachability analysis; the ``toppra`` package).

Geometry. The master polyline is cut at its sharp corners (a turn of more than ``corner_angle``):
with acceleration limits only, a tangent discontinuity can be passed only at rest, so the feed stops
there, and the path keeps the corner exactly. Between corners the master samples are joined by a cubic
spline over cumulative chord length (``toppra.SplineInterpolator``), which is the straight line itself
on a straight stretch and rounds a sampled circle's chords back towards the circle.

Jerk. TOPP-RA bounds velocity and acceleration. With ``jerk`` given, every straight piece (rest to rest
between corners) is instead timed by Ruckig's jerk-limited profile along the line (Berscheid & Kröger
2021), exact in geometry; curved pieces keep TOPP-RA's profile and :attr:`PlannedFeed.jerk_limited`
says so.
"""

import math
from dataclasses import dataclass

import numpy as np

from axislab import _validate as v
from axislab.contour.paths import ExplicitPath
from axislab.exceptions import InputError


@dataclass(frozen=True)
class PlannedFeed:
    """The outcome of :func:`planned_path`.

    Attributes
    ----------
    path : ExplicitPath or None
        Master samples of the planned traversal; None when infeasible.
    duration : float
        Time-optimal traversal time [s]; ``nan`` when infeasible.
    status : str
        ``"ok"`` or ``"infeasible: <reason>"``.
    velocity_limit, acceleration_limit : ndarray
        Per-axis limits used [BLU/s, BLU/s²].
    stops : tuple of int
        Indices of the master samples where the feed stops (the sharp corners).
    jerk_limited : bool
        Whether every piece was timed with the jerk limit.
    method : str
        ``"toppra"`` or ``"toppra+ruckig"``.
    sampled_duration : float
        Time the master samples take [s]: every piece rounded up to whole master periods.
    """

    path: ExplicitPath | None
    duration: float
    status: str
    velocity_limit: np.ndarray
    acceleration_limit: np.ndarray
    stops: tuple = ()
    jerk_limited: bool = False
    method: str = "toppra"
    sampled_duration: float = math.nan

    @property
    def ok(self):
        """Whether the plan succeeded."""
        return self.status == "ok"


def axis_limits(machine, *, velocity_scale=1.0, acceleration_scale=1.0):
    """Per-axis velocity and acceleration limits [BLU/s, BLU/s²] of a machine.

    Velocity: the motor's top speed times the encoder gain (``ServoAxis.max_velocity``; infinite if no
    top speed is given). Acceleration: the current-limited ``Imax Kt Ke / Je`` (eq 3.6).

    Examples
    --------
    >>> from axislab.contour import ServoAxis, design_filter
    >>> from axislab.contour.machine import Machine, MachineAxis
    >>> ax = ServoAxis(0.2967, 0.9636e-3, 13.6136, 0.047, 636.6198, 10.0, 0.0049,
    ...                max_speed=2000 * 2 * math.pi / 60)
    >>> m = Machine([MachineAxis(ax, design_filter(ax, zeta=1, phase_lag=3e-3, slave_period=5e-4))],
    ...             master_period=0.016, slave_period=5e-4)
    >>> vmax, amax = axis_limits(m, acceleration_scale=0.5)
    >>> round(vmax[0]), round(amax[0])
    (133333, 980101)
    """
    vs = v.non_negative("velocity_scale", velocity_scale)
    as_ = v.non_negative("acceleration_scale", acceleration_scale)
    vmax = np.array([a.servo.max_velocity for a in machine.axes], float) * vs
    amax = np.array([a.servo.max_acceleration for a in machine.axes], float) * as_
    return np.where(np.isnan(vmax), 0.0, vmax), amax


def _pieces(points, corner_angle):
    """Drop repeated samples and cut at turns sharper than ``corner_angle`` [rad]."""
    step = np.linalg.norm(np.diff(points, axis=0), axis=1)
    scale = max(1.0, float(np.max(np.abs(points))))
    keep = np.concatenate([[True], step > 1e-9 * scale])
    pts, index = points[keep], np.nonzero(keep)[0]
    if len(pts) < 2:
        return pts, index, []
    d = np.diff(pts, axis=0)
    u = d / np.linalg.norm(d, axis=1)[:, None]
    cos = np.clip(np.sum(u[1:] * u[:-1], axis=1), -1.0, 1.0)
    corners = [i + 1 for i in np.nonzero(np.arccos(cos) > corner_angle)[0]]
    bounds = [0, *corners, len(pts) - 1]
    return pts, index, [(a, b) for a, b in zip(bounds, bounds[1:])]


def _straight(q):
    """Whether the points of one piece lie on the chord from first to last (to 1e-9 relative)."""
    chord = q[-1] - q[0]
    n = np.linalg.norm(chord)
    if len(q) == 2:
        return True
    rel = q - q[0]
    off = rel - np.outer(rel @ chord / n**2, chord)
    return bool(np.max(np.linalg.norm(off, axis=1)) <= 1e-9 * max(n, 1.0))


def _toppra_piece(toppra, q, vmax, amax, grid):
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(q, axis=0), axis=1))])
    # Work in units of the piece's length so that the solver sees numbers of order one.
    L = s[-1]
    geo = toppra.SplineInterpolator(s / L, q / L)
    moving = np.ptp(q, axis=0) > 0
    cons = [toppra.constraint.JointAccelerationConstraint(np.where(moving, amax, 1.0) / L)]
    if np.any(np.isfinite(vmax) & moving):
        # An axis without a top speed gets one no move reaches (toppra needs finite bounds).
        vl = np.where(np.isfinite(vmax) & moving, vmax, 1e12)
        cons.append(toppra.constraint.JointVelocityConstraint(vl / L))
    n = int(min(4000, max(200, grid * (len(q) - 1))))
    try:
        algo = toppra.algorithm.TOPPRA(cons, geo, gridpoints=np.linspace(0.0, 1.0, n + 1),
                                       parametrizer="ParametrizeConstAccel", solver_wrapper="seidel")
        traj = algo.compute_trajectory(0.0, 0.0)
    except (ValueError, ArithmeticError, toppra.exceptions.ToppraError):
        return None  # reported as infeasible by the caller
    if traj is None:
        return None
    T = float(traj.path_interval[1])
    return T, (lambda t, traj=traj, L=L: traj(np.clip(t, 0.0, T)) * L)


def _ruckig_piece(q, vmax, amax, jmax):
    try:
        from ruckig import InputParameter, Result, Ruckig, RuckigError, Trajectory
    except ImportError:
        raise InputError("jerk", "ruckig", "the ruckig package installed (pip install ruckig)",
                         message="a jerk-limited feed needs Ruckig: pip install 'ruckig>=0.9'") from None

    chord = q[-1] - q[0]
    L = float(np.linalg.norm(chord))
    u = np.abs(chord) / L
    on = u > 0
    # Along the line each axis moves |u_i| per unit length: the tightest axis sets the limit.
    lim = [min(float(np.min(x[on] / u[on])), 1e12) for x in (vmax, amax, jmax)]  # finite for Ruckig
    inp = InputParameter(1)
    inp.current_position, inp.target_position = [0.0], [L]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [lim[0]], [lim[1]], [lim[2]]
    traj = Trajectory(1)
    try:
        # Ruckig refuses some limits (a ratio of jerk to acceleration far from any machine) by raising
        # rather than by a result code: either way the piece has no plan.
        if Ruckig(1).calculate(inp, traj) not in (Result.Working, Result.Finished):
            return None
    except RuckigError:
        return None
    T = float(traj.duration)

    def at(t, traj=traj):
        s = np.array([traj.at_time(float(ti))[0][0] for ti in np.clip(np.atleast_1d(t), 0.0, T)])
        return q[0] + np.outer(s, chord / L)

    return T, at


def planned_path(path, machine, *, velocity_scale=1.0, acceleration_scale=1.0, jerk=None, name=None,
                 corner_angle=30.0, grid=20, max_duration=3600.0, min_duration=None):
    """Plan the time-optimal feed along ``path`` within each axis's limits, sampled every Δt.

    Parameters
    ----------
    path : path object
        Any path with ``master_samples(master_period)`` (``(n, axes)``, BLU).
    machine : Machine
        Its axes give the limits (:func:`axis_limits`), its master period the sampling.
    velocity_scale, acceleration_scale : float, optional
        Fractions of the limits to plan with (< 1 leaves the loop room to correct errors).
    jerk : float or sequence, optional
        Per-axis jerk limit [BLU/s³] for the straight pieces (Ruckig); None for none.
    name : str, optional
        Name of the planned path; default ``"<path name> (planned)"``.
    corner_angle : float, optional
        Turn [degrees] above which a vertex is a corner where the feed stops.
    grid : int, optional
        TOPP-RA gridpoints per master segment (200 to 4000 per piece).
    min_duration : float, optional
        Never faster than this [s]: a plan that would be shorter (a path programmed below the machine's
        limits, like a circle at its programmed feed) is slowed uniformly to it, which divides every
        velocity by the stretch and every acceleration by its square, so the limits still hold.
    max_duration : float, optional
        A plan longer than this [s] is reported infeasible.

    Returns
    -------
    PlannedFeed
        ``status`` is ``"infeasible: ..."`` (and ``path`` None) for a path the limits cannot meet (a
        moving axis with a zero limit, a solver failure, a plan longer than ``max_duration``): reported,
        not raised, so that a comparison's other rows still run. Bad arguments raise ``InputError``,
        as does a missing ``toppra`` package.

    Examples
    --------
    >>> from axislab.contour import ServoAxis, design_filter
    >>> from axislab.contour.machine import Machine, MachineAxis
    >>> from axislab.contour.paths import LinePath
    >>> ax = ServoAxis(0.2967, 0.9636e-3, 13.6136, 0.047, 636.6198, 10.0, 0.0049, max_speed=209.44)
    >>> m = Machine([MachineAxis(ax, design_filter(ax, zeta=1, phase_lag=3e-3, slave_period=5e-4))],
    ...             master_period=0.016, slave_period=5e-4)
    >>> plan = planned_path(LinePath([0], [4000], 30000.0), m)
    >>> plan.status, round(plan.duration, 4)          # bang-bang: 2 sqrt(4000 BLU / 1.96e6 BLU/s²)
    ('ok', 0.0903)
    >>> plan.path.samples[-1].tolist()
    [4000.0]
    """
    try:
        import toppra
    except ImportError:
        raise InputError("planned feed", "toppra", "the toppra package installed (pip install toppra)",
                         message="the planned feed needs TOPP-RA: pip install 'toppra>=0.6'") from None
    dt = machine.master_period
    angle = math.radians(v.positive("corner_angle", corner_angle))
    if isinstance(grid, bool) or not isinstance(grid, int) or grid < 1:
        raise InputError("grid", grid, "a whole number >= 1")
    max_duration = v.positive("max_duration", max_duration)
    vmax, amax, jmax = _limits(machine, velocity_scale, acceleration_scale, jerk)
    master = np.asarray(path.master_samples(dt), float)
    if master.ndim != 2 or master.shape[1] != machine.n_axes:
        raise InputError("path", getattr(path, "name", path),
                         f"a path in {machine.n_axes} axes, as the machine")
    label = name or f"{getattr(path, 'name', 'path')} (planned)"
    pts, index, pieces = _pieces(master, angle)
    stops = tuple(int(index[b]) for _, b in pieces[:-1])

    def result(status, out=None, T=math.nan, jl=False, sampled=math.nan):
        method = "toppra+ruckig" if jmax is not None else "toppra"
        return PlannedFeed(out, T, status, vmax, amax, stops, jl, method, sampled)

    if not pieces:  # the path stands still
        return result("ok", ExplicitPath(pts[:1].copy(), name=label), 0.0, jmax is not None, 0.0)
    problem = _zero_limit(pts, machine, vmax, amax, jmax)
    if problem:
        return result(problem)
    segments, all_jerk, failed = _plan_pieces(toppra, pts, pieces, vmax, amax, jmax, grid)
    if failed:
        return result(f"infeasible: no parameterisation of the piece from sample {failed[0]} to {failed[1]}")
    segments, total = _at_least(segments, min_duration)
    if not math.isfinite(total) or total > max_duration:
        return result(f"infeasible: planned duration {total:.6g} s exceeds max_duration {max_duration:g} s")
    rows, sampled = _sample(segments, pts, dt)
    return result("ok", ExplicitPath(rows, name=label), total, jmax is not None and all_jerk, sampled)


def _limits(machine, velocity_scale, acceleration_scale, jerk):
    """Per-axis velocity, acceleration and (or None) jerk limits, checked."""
    vmax, amax = axis_limits(machine, velocity_scale=velocity_scale, acceleration_scale=acceleration_scale)
    if jerk is None:
        return vmax, amax, None
    jmax = np.broadcast_to(np.asarray(jerk, float), vmax.shape).astype(float)
    if not np.all(np.isfinite(jmax)) or np.any(jmax < 0):
        raise InputError("jerk", jerk, "finite numbers >= 0 [BLU/s^3], one or one per axis")
    return vmax, amax, jmax


def _zero_limit(pts, machine, vmax, amax, jmax):
    """The infeasibility of a moving axis with a zero limit, or None."""
    moving = np.ptp(pts, axis=0) > 0
    checks = [(vmax, "velocity"), (amax, "acceleration")] + ([(jmax, "jerk")] if jmax is not None else [])
    for lim, what in checks:
        zero = moving & (lim <= 0)
        if np.any(zero):
            names = ", ".join(machine.axes[i].name for i in np.nonzero(zero)[0])
            return f"infeasible: zero {what} limit on moving axis {names}"
    return None


def _plan_pieces(toppra, pts, pieces, vmax, amax, jmax, grid):
    """``(segments, all jerk-limited, failed piece or None)``: each piece between stops planned as a
    ``(duration, position(t))`` pair, by Ruckig where it is straight and a jerk is given, else TOPP-RA."""
    segments, all_jerk = [], True
    for a, b in pieces:
        q = pts[a:b + 1]
        if jmax is not None and _straight(q):
            seg = _ruckig_piece(q, vmax, amax, jmax)
        else:
            all_jerk = False
            seg = _toppra_piece(toppra, q, vmax, amax, grid)
        if seg is None:
            return segments, all_jerk, (a, b)
        segments.append(seg)
    return segments, all_jerk, None


def _at_least(segments, min_duration):
    """The segments slowed uniformly to ``min_duration`` if they are shorter, and their total time."""
    total = sum(T for T, _ in segments)
    if min_duration is not None and math.isfinite(total) and 0 < total < min_duration:
        k = min_duration / total
        segments = [(T * k, (lambda f: (lambda t: f(t / k)))(f)) for T, f in segments]
        total = min_duration
    return segments, total


def _sample(segments, pts, dt):
    """The planned motion every master period, and the sampled duration [s].

    Each piece is stretched to a whole number of master periods so that every stop (corner) is a master
    sample and the master polyline keeps the corner; stretching time by k >= 1 divides velocities by k
    and accelerations by k², so the limits still hold. After the end the last point is held, and finite
    differences of the samples stay averages of the planned motion.
    """
    periods = [max(1, int(math.ceil(T / dt - 1e-9))) for T, _ in segments]
    rows = [pts[:1]]
    for (T, f), n in zip(segments, periods):
        tk = np.arange(1, n + 1) * dt * (T / (n * dt))
        rows.append(f(tk))
    rows = np.vstack(rows)
    rows[-1] = pts[-1]
    return rows, sum(periods) * dt


def path_deviation(run, path):
    """Distance [BLU] of each actual position of ``run`` from ``path``'s master polyline.

    A planned path's run measures its path error against its own (planned) slave reference; this
    measures it against the geometry the planned path was made from, to compare with the unplanned run.
    """
    from axislab import _core

    master = np.ascontiguousarray(path.master_samples(run.master_period), float)
    return _core.distance_to_polyline(np.ascontiguousarray(run.position, float), master)
