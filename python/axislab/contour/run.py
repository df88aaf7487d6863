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


@dataclass(frozen=True, eq=False)
class Run:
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
    strategy: object
    path: object
    master: np.ndarray
    slave_reference: np.ndarray
    master_period: float
    slave_period: float
    programmed_time: float
    current_limits: tuple = field(default=())

    @classmethod
    def from_core(cls, raw, *, machine, path, strategy, master, slave_reference, programmed_time):
        """Wrap the dict that ``_core.simulate`` returns."""
        names = tuple(a.name for a in machine.axes)
        axis = raw["status_axis"]
        return cls(
            time=raw["time"], reference_index=raw["reference_index"], state_line=raw["state_line"],
            reference=raw["reference"], position=raw["position"], error=raw["error"],
            filter_output=raw["filter_output"], voltage=raw["voltage"], current=raw["current"],
            status=raw["status"], status_axis=None if axis is None else names[axis],
            status_time=raw["status_time"], traverse_time=raw["traverse_time"], hold_time=raw["hold_time"],
            axis_names=names, strategy=strategy, path=path, master=master, slave_reference=slave_reference,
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

    def summary(self):
        """The run's measures as a JSON-ready dict.

        Keys: ``strategy``, ``status``, ``status_axis``, ``status_time_s``, ``traverse_time_s``,
        ``programmed_time_s``, ``max_path_error``, ``rms_path_error`` (against the slave reference path),
        ``max_path_error_master``, ``rms_path_error_master`` (against the master polyline),
        ``hold_time_s``, ``eta``, ``path_speed``, ``peak_current_a``, ``saturated_time_s``, ``steps``.
        """
        return {
            "strategy": self.strategy.name,
            "status": self.status,
            "status_axis": self.status_axis,
            "status_time_s": self.status_time,
            "traverse_time_s": self.traverse_time,
            "programmed_time_s": self.programmed_time,
            "max_path_error": self.max_path_error,
            "rms_path_error": self.rms_path_error,
            "max_path_error_master": self.max_path_error_master,
            "rms_path_error_master": self.rms_path_error_master,
            "hold_time_s": self.hold_time,
            "eta": self.eta,
            "path_speed": self.path_speed,
            "peak_current_a": self.peak_current,
            "saturated_time_s": self.saturated_time,
            "steps": int(len(self.time)),
        }

    def plot(self, out_dir=None, *, prefix="run"):
        """Draw the X-Y path (with an enlargement of the worst corner), errors and state line, currents.

        Returns the matplotlib figures; with ``out_dir`` also writes them as PNG files and returns their
        paths instead.
        """
        from axislab.contour import plots

        return plots.plot_run(self, out_dir=out_dir, prefix=prefix)


def _distance(points, path):
    if len(points) == 0:
        return np.zeros(0)
    return _core.distance_to_polyline(np.ascontiguousarray(points, float), np.ascontiguousarray(path, float))
