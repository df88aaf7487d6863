"""The result of one machine run: time series, status and contouring measures.

Path (contour) error is the distance from the actual position to the reference path, measured against
two paths: the slave reference path (the splined path the slaves are given) and the master polyline (the
straight segments between master samples). The performance factor is eq 4.9 of
Seethaler (1993), ``η = path velocity / path error``.
"""

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from axislab import _core
from axislab.results import Result


@dataclass(frozen=True, eq=False)
class Run(Result):
    """Time series of a run, one row per slave period, one column per axis.

    Attributes
    ----------
    time : ndarray
        [s], shape ``(rows,)``.
    reference, position, error, filter_output, voltage, current : ndarray
        Shape ``(rows, n_axes)``: reference and actual position [BLU], following error [BLU], filter
        output [D/A counts], command voltage [V] and current [A].
    state_line : ndarray
        1 while the line is high, 0 while a slave holds it low.
    status : str
        ``"ok"``, ``"feed_hold_timeout"``, ``"diverged"`` or ``"time_limit"``.
    status_axis : str or None
        The axis that held the line or diverged.
    status_time : float or None
        When the run was stopped [s].
    traverse_time : float or None
        When the last reference sample was released [s]; None if it never was.
    hold_time : float
        Time with the state line low [s].
    """

    time: np.ndarray
    reference_index: np.ndarray
    state_line: np.ndarray
    reference: np.ndarray
    position: np.ndarray
    error: np.ndarray
    filter_output: np.ndarray
    voltage: np.ndarray
    current: np.ndarray
    status: str
    status_axis: str | None
    status_time: float | None
    traverse_time: float | None
    hold_time: float
    axis_names: tuple
    controller: object
    path: object
    master: np.ndarray
    slave_reference: np.ndarray
    master_period: float
    slave_period: float
    programmed_time: float
    current_limits: tuple = field(default=())

    @classmethod
    def from_core(cls, raw, *, machine, path, controller, master, slave_reference, programmed_time):
        """Wrap the dict that ``_core.simulate`` returns."""
        names = tuple(a.name for a in machine.axes)
        axis = raw["status_axis"]
        return cls(
            time=raw["time"], reference_index=raw["reference_index"], state_line=raw["state_line"],
            reference=raw["reference"], position=raw["position"], error=raw["error"],
            filter_output=raw["filter_output"], voltage=raw["voltage"], current=raw["current"],
            status=raw["status"], status_axis=None if axis is None else names[axis],
            status_time=raw["status_time"], traverse_time=raw["traverse_time"], hold_time=raw["hold_time"],
            axis_names=names, controller=controller, path=path, master=master, slave_reference=slave_reference,
            master_period=machine.master_period, slave_period=machine.slave_period,
            programmed_time=programmed_time,
            current_limits=tuple(a.servo.current_limit for a in machine.axes),
        )

    @property
    def n_axes(self):
        """Number of axes."""
        return self.position.shape[1]

    @cached_property
    def path_error(self):
        """Distance [BLU] of each actual position from the slave reference path."""
        return _distance(self.position, self.slave_reference)

    @cached_property
    def path_error_master(self):
        """Distance [BLU] of each actual position from the master polyline."""
        return _distance(self.position, self.master)

    @property
    def max_path_error(self):
        """Largest distance from the slave reference path [BLU]."""
        return float(np.max(self.path_error)) if len(self.path_error) else 0.0

    @property
    def rms_path_error(self):
        """RMS over time of the distance from the slave reference path [BLU]."""
        return float(np.sqrt(np.mean(self.path_error**2))) if len(self.path_error) else 0.0

    @property
    def max_path_error_master(self):
        """Largest distance from the master polyline [BLU]."""
        return float(np.max(self.path_error_master)) if len(self.path_error_master) else 0.0

    @property
    def rms_path_error_master(self):
        """RMS distance from the master polyline [BLU]."""
        return float(np.sqrt(np.mean(self.path_error_master**2))) if len(self.path_error_master) else 0.0

    def max_path_error_between(self, t0, t1, *, against="slave"):
        """Largest path error [BLU] over ``t0 <= t < t1`` (e.g. the steady part of a move).

        ``against`` is ``"slave"`` (the slave reference path) or ``"master"`` (the master polyline).
        """
        e = self.path_error if against == "slave" else self.path_error_master
        w = (self.time >= t0) & (self.time < t1)
        return float(np.max(e[w])) if np.any(w) else 0.0

    @property
    def path_speed(self):
        """Programmed path speed [BLU/s], the numerator of η (eq 4.9)."""
        return float(self.path.nominal_speed(self.master_period))

    @property
    def eta(self):
        """Performance factor ``η = path speed / max path error`` [1/s] (eq 4.9), against the slave path."""
        e = self.max_path_error
        return self.path_speed / e if e > 0 else float("inf")

    @property
    def peak_current(self):
        """Largest current magnitude on any axis [A]."""
        return float(np.max(np.abs(self.current))) if self.current.size else 0.0

    @property
    def saturated_time(self):
        """Time [s] during which at least one axis ran at its current limit."""
        if not self.current.size:
            return 0.0
        limits = np.asarray(self.current_limits) * (1 - 1e-9)
        return float(np.count_nonzero(np.any(np.abs(self.current) >= limits, axis=1)) * self.slave_period)

    @property
    def name(self):
        """``path: controller``, the run's label in tables and file names."""
        return f"{self.path.name}: {self.controller.name}"

    @property
    def ok(self):
        """Whether the run ended as asked (``status == "ok"``)."""
        return self.status == "ok"

    def to_dict(self):
        """The run's measures as a JSON-ready dict (docs/results.md for the unit suffixes).

        Keys: ``controller``, ``path``, ``status``, ``status_axis``, ``status_time_s``,
        ``traverse_time_s``, ``programmed_time_s``, ``max_path_error_blu``, ``rms_path_error_blu``
        (against the slave reference path), ``max_path_error_master_blu``,
        ``rms_path_error_master_blu`` (against the master polyline), ``hold_time_s``, ``eta_per_s``
        (eq 4.9; ``None`` for a run without path error), ``path_speed_blu_s``, ``peak_current_a``,
        ``saturated_time_s``, ``steps``.
        """
        return {
            "controller": self.controller.name,
            "path": self.path.name,
            "status": self.status,
            "status_axis": self.status_axis,
            "status_time_s": self.status_time,
            "traverse_time_s": self.traverse_time,
            "programmed_time_s": self.programmed_time,
            "max_path_error_blu": self.max_path_error,
            "rms_path_error_blu": self.rms_path_error,
            "max_path_error_master_blu": self.max_path_error_master,
            "rms_path_error_master_blu": self.rms_path_error_master,
            "hold_time_s": self.hold_time,
            "eta_per_s": self.eta,
            "path_speed_blu_s": self.path_speed,
            "peak_current_a": self.peak_current,
            "saturated_time_s": self.saturated_time,
            "steps": int(len(self.time)),
        }

    def status_text(self):
        """The status with the axis and time where it applies: ``feed_hold_timeout (y at 0.512 s)``."""
        if self.ok:
            return "ok"
        where = [w for w in (self.status_axis, None if self.status_time is None else f"at {self.status_time:.3f} s") if w]
        return f"{self.status} ({' '.join(where)})" if where else self.status

    def table(self):
        """The run as a one-row table (the columns of ``axislab contour``)."""
        from axislab.contour.report import run_table

        return run_table([self])

    def figures(self):
        """``{"xy": ..., "errors": ..., "currents": ...}``: the X-Y path with an enlargement of the
        worst point (two or more axes), errors and the state line, and the currents against time."""
        from axislab.contour import plots

        return plots.run_figures(self)

    def plot(self):
        """The figures of :meth:`figures` as a list."""
        return list(self.figures().values())

    def timeseries(self):
        """Columns ``time_s``, ``reference_index``, ``state_line``, ``path_error_blu`` and per axis
        ``AXIS_reference_blu``, ``AXIS_position_blu``, ``AXIS_error_blu``, ``AXIS_filter_output_counts``,
        ``AXIS_voltage_v``, ``AXIS_current_a``; one row per slave period."""
        cols = {"time_s": self.time, "reference_index": self.reference_index, "state_line": self.state_line,
                "path_error_blu": self.path_error}
        for k, a in enumerate(self.axis_names):
            for key, unit in (("reference", "blu"), ("position", "blu"), ("error", "blu"),
                              ("filter_output", "counts"), ("voltage", "v"), ("current", "a")):
                cols[f"{a}_{key}_{unit}"] = getattr(self, key)[:, k]
        return cols


def _distance(points, path):
    if len(points) == 0:
        return np.zeros(0)
    return _core.distance_to_polyline(np.ascontiguousarray(points, float), np.ascontiguousarray(path, float))
