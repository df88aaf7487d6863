"""The N-axis master/slave machine: Python model objects around the core's loop
(Seethaler 1993, chapter 3; the loop itself is ``axislab_core::machine``)."""

import math
from dataclasses import dataclass, field

import numpy as np

from axislab import _core
from axislab import _validate as v
from axislab.contour.axis import ServoAxis
from axislab.contour.paths import LinePath
from axislab.contour.run import Run
from axislab.contour.controllers import Controller
from axislab.contour.feed_check import feed_warnings
from axislab.design.ubc_filter import UbcFilter
from axislab.exceptions import InputError


#: The most slave periods in one master period (the thesis has 32).
MAX_STEPS_PER_PERIOD = 100_000

#: Slave samples from which a run is simulated on a thread beside the Python work that does not need it
#: (below, the thread costs more than it saves).
_THREADED_SAMPLES = 1 << 18


def slave_steps(master_period, slave_period):
    """Slave periods per master period, if Δt is a whole multiple of ΔT (Seethaler 1993, section 3.3)
    and both are periods a machine could have; else InputError naming the period at fault.

    Examples
    --------
    >>> slave_steps(16e-3, 0.5e-3)
    32
    """
    T = v.physical("slave_period", slave_period)
    dt = v.physical("master_period", master_period)
    steps = v.whole_multiple("master_period", dt, T, f"slave_period ({T:g} s)")
    if steps > MAX_STEPS_PER_PERIOD:
        raise InputError("master_period", dt, f"at most {MAX_STEPS_PER_PERIOD:,} slave periods of {T:g} s "
                         f"(this is {steps:,})")
    return steps


@dataclass(frozen=True)
class Disturbance:
    """Disturbance torque [N·m] tabulated against time [s] or position [BLU], linear between points.

    Examples
    --------
    >>> Disturbance("time", [0.0, 0.1], [0.0, 0.5]).by
    'time'
    """

    by: str
    x: tuple
    torque: tuple

    def __post_init__(self):
        if self.by not in ("time", "position"):
            raise InputError("disturbance.by", self.by, "'time' or 'position'")
        x = [v.finite("disturbance x", xi) for xi in self.x]
        y = [v.finite("disturbance torque", yi) for yi in self.torque]
        if len(x) != len(y) or not x:
            raise InputError("disturbance", (self.x, self.torque), "as many points as torques, at least one")
        if any(b <= a for a, b in zip(x, x[1:])):
            raise InputError("disturbance x", self.x, "strictly increasing values")
        object.__setattr__(self, "x", tuple(x))
        object.__setattr__(self, "torque", tuple(y))


@dataclass(frozen=True)
class MachineAxis:
    """One slave: its plant, its filter, and what acts on it."""

    servo: ServoAxis
    filter: UbcFilter
    disturbance: Disturbance | None = None
    clamp: float | None = None

    @property
    def name(self):
        """The servo's name."""
        return self.servo.name

    @property
    def ramp_lag(self):
        """Theoretical ramp lag ``φss`` of this axis's loop [s] (eq 3.8)."""
        return self.filter.ramp_lag(self.servo)


@dataclass(frozen=True)
class Machine:
    """N slaves sharing one state line, fed by a master every ``master_period``.

    Parameters
    ----------
    axes : sequence of MachineAxis
    master_period, slave_period : float
        Δt and ΔT [s]; Δt must be a whole multiple of ΔT (16 ms and 0.5 ms in the thesis).
    integration : {"rk2", "rk4"}
        Rule for the continuous part; ``rk2`` with 3 substeps is the thesis's program.
    substeps : int
        Integration steps per slave period.
    hold_timeout : float
        A continuous feed hold longer than this [s] ends the run (status ``feed_hold_timeout``).
    settle_time : float
        The longest time simulated after the reference is traversed [s], waiting for every axis's
        following error to stay within ``settle_band``; the run then ends where the axes settled
        (:attr:`~axislab.contour.run.Run.settle_time`), or is ``not_settled``.
    settle_band : float or None
        Following error [BLU] within which an axis counts as settled (its in-position window); default
        twice the coarsest encoder resolution (a quantised loop may hunt by a count), 2 BLU without one.
    max_time : float or None
        Limit on simulated time [s]; default 20 × the programmed time + the timeout + 1 s.
    divergence_limit : float
        Following error [BLU] beyond which a run is declared diverged.
    """

    axes: tuple
    master_period: float
    slave_period: float
    integration: str = "rk2"
    substeps: int = 3
    hold_timeout: float = 1.0
    settle_time: float = 1.0
    settle_band: float | None = None
    max_time: float | None = None
    divergence_limit: float = 1e9
    steps_per_period: int = field(init=False)

    def __post_init__(self):
        axes = tuple(self.axes)
        if not axes or not all(isinstance(a, MachineAxis) for a in axes):
            raise InputError("axes", self.axes, "one or more MachineAxis")
        names = [a.name for a in axes]
        if len(set(names)) != len(names):
            raise InputError("axes names", names, "distinct names")
        object.__setattr__(self, "axes", axes)
        object.__setattr__(self, "steps_per_period", slave_steps(self.master_period, self.slave_period))
        if self.integration not in ("rk2", "rk4"):
            raise InputError("integration", self.integration, "'rk2' or 'rk4'")
        if isinstance(self.substeps, bool) or not isinstance(self.substeps, int) or \
                not 1 <= self.substeps <= _core.MAX_SUBSTEPS:
            raise InputError("substeps", self.substeps, f"a whole number from 1 to {_core.MAX_SUBSTEPS:,}")
        v.positive("hold_timeout", self.hold_timeout)
        v.non_negative("settle_time", self.settle_time)
        if self.settle_band is None:
            coarsest = max(a.servo.encoder_resolution for a in axes)
            object.__setattr__(self, "settle_band", 2.0 * (coarsest if coarsest > 0 else 1.0))
        v.positive("settle_band", self.settle_band)
        v.positive("divergence_limit", self.divergence_limit)
        if self.max_time is not None:
            v.positive("max_time", self.max_time)

    @property
    def n_axes(self):
        """Number of axes."""
        return len(self.axes)

    def master_samples(self, path, controller):
        """The master samples for ``path``, with the mismatched-gain compensation if asked (eq 3.31).

        On a linear move every slower axis (larger ramp lag ``φ``) gets ``v (φ - φ_fastest)`` added to
        its first position increment and taken off its last, so that in steady state it lags like the
        fastest axis. Eq 3.31 prints the difference the other way round (``φ_fastest - φ_actual``), which
        would double the mismatch; see docs/contour.md.
        """
        x = np.asarray(path.master_samples(self.master_period), float)
        if x.shape[1] != self.n_axes:
            raise InputError("path", getattr(path, "name", path), f"a path in {self.n_axes} axes, as the machine")
        if controller.compensate_mismatch:
            if not isinstance(path, LinePath):
                raise InputError(f"controller {controller.name!r} compensate_mismatch", True,
                                 "a linear path (eqs 3.28-3.31 hold for linear moves)")
            if len(x) >= 3:
                lags = np.array([a.ramp_lag for a in self.axes])
                comp = path.axis_velocity(self.master_period) * (lags - lags.min())
                x[1:-1] += comp
        return x

    def reference(self, master, controller):
        """Slave reference ``(position, velocity)``, each ``(samples, n_axes)``, from the master samples."""
        m = self.steps_per_period
        pos = vel = None
        # Each axis's columns are written as they come, so that no more than one axis's own arrays exist
        # beside the result (an hour's reference is 0.18 GB per array; stacking a list would double it).
        # (Two axes at a time on threads gained nothing: the time goes to faulting in fresh pages.)
        for i, ax in enumerate(self.axes):
            p, w = _core.interpolate(np.ascontiguousarray(master[:, i]), m, self.master_period, controller.spline,
                                     ax.servo.max_acceleration, controller.velocity_average)
            if pos is None:
                pos, vel = np.empty((len(p), self.n_axes)), np.empty((len(w), self.n_axes))
            pos[:, i], vel[:, i] = p, w
            del p, w
        return pos, vel

    def _axis_spec(self, ax, controller):
        s, f = ax.servo, ax.filter
        d = ax.disturbance
        lag = ax.ramp_lag
        uses_lag = controller.criterion in ("absolute", "velocity_spline") or controller.feedforward
        if uses_lag and not (math.isfinite(lag) and lag > 0):
            raise InputError(f"{s.name} filter", (f.Kp, f.A, f.B),
                             f"a filter with a positive ramp lag (eq 3.8) for controller {controller.name!r}")
        lag = lag if uses_lag else 0.0
        return {
            "name": s.name,
            "torque_constant": s.torque_constant,
            "inertia": s.inertia,
            "amplifier_gain": s.amplifier_gain,
            "tach_gain": s.tach_gain,
            "encoder_gain": s.encoder_gain,
            "current_limit": s.current_limit,
            "amplifier_time_constant": s.amplifier_time_constant,
            "dac_gain": s.dac_gain,
            "dac_max_counts": s.dac_max_counts,
            "dac_quantize": s.dac_quantize,
            "encoder_resolution": s.encoder_resolution,
            "kp": f.Kp,
            "a": f.A,
            "b": f.B,
            "phase_lag": controller.allowance * lag,
            "delta_static": controller.delta_static,
            "feedforward_lag": lag if controller.feedforward else 0.0,
            "disturbance_variable": None if d is None else d.by,
            "disturbance_x": [] if d is None else list(d.x),
            "disturbance_y": [] if d is None else list(d.torque),
            "clamp": ax.clamp,
            "pid": list(controller.pid) if controller.pid else None,
        }

    def run(self, path, controller, *, tolerance=None):
        """Simulate ``path`` under ``controller``; returns a :class:`~axislab.contour.run.Run`.

        ``tolerance`` [BLU] holds the run's path and stop error to it (status ``out_of_tolerance``).

        Examples
        --------
        >>> from axislab.contour import ServoAxis, design_filter
        >>> from axislab.contour.paths import CornerPath
        >>> from axislab.contour.controllers import preset
        >>> sx = ServoAxis(0.2967, 0.9636e-3, 13.6136, 0.047, 636.6198, 10.0, 0.0049, name="x")
        >>> f = design_filter(sx, zeta=1.0, phase_lag=3e-3, slave_period=0.5e-3)
        >>> m = Machine([MachineAxis(sx, f), MachineAxis(sx.__class__(**{**sx.__dict__, "name": "y"}), f)],
        ...             master_period=16e-3, slave_period=0.5e-3)
        >>> run = m.run(CornerPath(533, [4, 6, 4], [1066, 1066]), preset("simple_servo"))
        >>> run.status, round(run.traverse_time, 3)
        ('ok', 0.224)
        """
        args = self.core_arguments(path, controller)
        # Path error is measured against the programmed path, not the compensated commands.
        nominal = np.asarray(path.master_samples(self.master_period), float)
        changed = controller.compensate_mismatch or controller.prefilter is not None
        nominal_pos = self.reference(nominal, controller)[0] if changed else args.reference
        coupling = None
        if controller.cross_coupling is not None:
            normals, tangents, curvature = contour_frame(args.reference)
            if controller.ccc_variable_gain:
                coupling = (list(controller.cross_coupling), normals, tangents, list(curvature))
            else:
                coupling = (list(controller.cross_coupling), normals, None, None)
        if tolerance is not None:
            tolerance = v.positive("tolerance", tolerance)
        # The core's refusals arrive typed (axislab._core.CoreInputError, an InputError) naming the key.
        raw, warnings = _simulate_beside(args, coupling, lambda: feed_warnings(path, self))
        return Run.from_core(raw, machine=self, path=path, controller=controller, master=nominal,
                             slave_reference=nominal_pos, programmed_time=args.programmed_time,
                             tolerance=tolerance, commanded_reference=args.reference, feed_warnings=warnings)

    def core_arguments(self, path, controller):
        """What :meth:`run` hands to ``_core.simulate``: axis dicts, slave reference, velocity, config.

        Returns a :class:`CoreArguments`; benchmarks call the core with it directly.
        """
        if not isinstance(controller, Controller):
            raise InputError("controller", controller, "a Controller")
        master = self.master_samples(path, controller)
        # A run records every slave period of at least the programmed time: refuse one beyond the core's
        # budget now, before its reference is interpolated (gigabytes, for a path that cannot run).
        rows = (len(master) - 1) * self.steps_per_period + 1
        columns = 5 * self.n_axes + 3
        if rows * columns > _core.MAX_RUN_VALUES:
            hours = (len(master) - 1) * self.master_period / 3600
            where = ""
            if hasattr(path, "samples") and hasattr(path, "program"):
                # A part program: name its longest block, which is where a feed too low usually is.
                lines, counts = np.unique(path.samples(self.master_period).lines, return_counts=True)
                k = int(np.argmax(counts))
                where = f"; its longest block is line {int(lines[k])}, {int(counts[k]):,} master samples"
            raise InputError(f"path {getattr(path, 'name', '')!r}".strip(), f"{len(master):,} master samples",
                             f"a path the machine can run in at most {_core.MAX_RUN_VALUES:,} recorded values: "
                             f"{hours:.3g} h of master samples are {rows:,} slave periods of {columns} values "
                             f"(at most {_core.MAX_RUN_VALUES // columns:,}); a shorter path, a longer "
                             f"slave_period or fewer axes{where}")
        pos, vel = self.reference(master, controller)
        if controller.prefilter is not None:
            pos, vel = controller.prefilter.apply(pos, vel, self)
            pos, vel = np.ascontiguousarray(pos, float), np.ascontiguousarray(vel, float)
        programmed = (len(master) - 1) * self.master_period
        # By default a run may take 20x its programmed time (feed holds), but no longer than the core's
        # budget of recorded values allows; a run that needs more ends as time_limit, not refused. The
        # core records 5 columns per axis and 3 per row (axislab_core::machine::run_columns).
        budget = (_core.MAX_RUN_VALUES // (5 * self.n_axes + 3) - 2) * self.slave_period
        max_time = self.max_time or min(20 * programmed + self.hold_timeout + self.settle_time + 1.0,
                                        max(budget, programmed + self.slave_period))
        config = {
            "slave_period": self.slave_period,
            "substeps": self.substeps,
            "method": self.integration,
            "criterion": controller.criterion,
            "hold_timeout": self.hold_timeout,
            "settle_time": self.settle_time,
            "max_time": max_time,
            "divergence_limit": self.divergence_limit,
        }
        specs = [self._axis_spec(ax, controller) for ax in self.axes]
        return CoreArguments(specs, pos, vel, config, programmed)


def _simulate_beside(args, coupling, work):
    """``(_core.simulate(...), work())``: a long run is simulated on a thread (the core releases the GIL)
    while ``work`` (Python, independent of the run) goes on here. The core's error, if any, is raised
    first, as if the two had run one after the other."""
    call = (args.axes, args.reference, args.velocity, args.config, coupling)
    if len(args.reference) < _THREADED_SAMPLES:
        return _core.simulate(*call), work()
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(1) as pool:
        run = pool.submit(_core.simulate, *call)
        try:
            done, failed = work(), None
        except Exception as e:                      # raised after the core's own error, if it has one
            done, failed = None, e
        raw = run.result()
    if failed is not None:
        raise failed
    return raw, done


def contour_frame(reference):
    """``(normals, tangents, curvature)`` of the slave reference path at each sample: the unit normal
    (the tangent turned +90°), the unit tangent and the signed curvature ``(x'y'' − y'x'')/|v|³`` [1/BLU]
    (positive turning toward the normal). Where the reference stands still the last frame is kept.

    Examples
    --------
    >>> th = np.linspace(0, np.pi, 200)
    >>> n, t, k = contour_frame(np.column_stack([100 * np.cos(th), 100 * np.sin(th)]))
    >>> round(float(k[100]), 6)                                 # a counter-clockwise circle, R = 100
    0.01
    """
    normal = contour_normals(reference)
    ref = np.asarray(reference, float)
    d1 = np.gradient(ref, axis=0)
    d2 = np.gradient(d1, axis=0)
    speed = np.hypot(d1[:, 0], d1[:, 1])
    tangent = np.column_stack([normal[:, 1], -normal[:, 0]])
    with np.errstate(divide="ignore", invalid="ignore"):
        k = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / speed**3
    k = np.where(speed > 1e-9, k, 0.0)
    return normal, np.ascontiguousarray(tangent), np.nan_to_num(k, nan=0.0, posinf=0.0, neginf=0.0)


def contour_normals(reference):
    """Unit normals of the slave reference path at each sample (the cross-coupled controller's
    contour-error model, Seethaler 1993 section 2.6): exact for lines, first order for circles.

    For two axes the normal is the tangent turned by +90°; where the reference stands still the last
    normal is kept. For other axis counts the coupling is not defined and ``InputError`` is raised.
    """
    ref = np.asarray(reference, float)
    if ref.ndim != 2 or ref.shape[1] != 2:
        raise InputError("cross_coupling", ref.shape, "a two-axis machine (the contour error is planar)")
    d = np.gradient(ref, axis=0)
    speed = np.hypot(d[:, 0], d[:, 1])
    normal = np.zeros_like(ref)
    last = np.array([0.0, 1.0])
    for k in range(len(ref)):
        if speed[k] > 1e-9:
            last = np.array([-d[k, 1], d[k, 0]]) / speed[k]
        normal[k] = last
    return np.ascontiguousarray(normal)


@dataclass(frozen=True)
class CoreArguments:
    """The plain inputs of ``_core.simulate`` for one run, and the programmed traverse time [s]."""

    axes: list
    reference: np.ndarray
    velocity: np.ndarray
    config: dict
    programmed_time: float
