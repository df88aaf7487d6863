"""The result of one machine run: time series, status and contouring measures.

Path (contour) error is the distance from the actual position to the reference path, measured against
two paths: the slave reference path (the splined path the slaves are given) and the master polyline (the
straight segments between master samples). The run goes on after the reference is traversed until the
axes have settled on the end point, so that where a run ends never decides its error; path error is
taken over the whole motion except the final stop's overshoot past the end point, which is the stop
error, reported apart so that the end of a run is never mistaken for a corner. The performance factor
is eq 4.9 of Seethaler (1993), ``η = path velocity / path error``.

A run's status is the core's (``ok``, ``feed_hold_timeout``, ``diverged``, ``time_limit``), else
``out_of_tolerance`` when a path tolerance is given and the path or stop error exceeds it, else
``not_settled`` when the axes did not settle within the machine's settle time, else ``ok``.
"""

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from axislab import _core
from axislab.results import Result
from axislab.tables import fixed, text_table


@dataclass(frozen=True, eq=False)
class Run(Result):
    """Time series of a run, one row per slave period, one column per axis.

    Attributes
    ----------
    time : ndarray
        [s], shape ``(rows,)``.
    reference, position, error, filter_output, voltage, current : ndarray
        Shape ``(rows, n_axes)``: reference and actual position [BLU], following error [BLU], filter
        output [D/A counts], command voltage [V] and current [A]. ``reference`` is the slave reference
        the core was given (:attr:`commanded_reference`) at each row's ``reference_index``, made when
        first asked for (the core does not copy its own input into the run).
    commanded_reference : ndarray
        The slave reference the core ran, ``(samples, n_axes)`` [BLU]: :attr:`slave_reference` unless
        a mismatch compensation or a prefilter changed the commands.
    state_line : ndarray
        1 while the line is high, 0 while a slave holds it low.
    core_status : str
        How the core ended the run: ``"ok"``, ``"feed_hold_timeout"``, ``"diverged"`` or
        ``"time_limit"`` (:attr:`status` adds the tolerance and the settling).
    core_status_axis : str or None
        The axis that held the line or diverged.
    core_status_time : float or None
        When the core stopped the run [s].
    traverse_time : float or None
        When the last reference sample was released [s]; None if it never was.
    hold_time : float
        Time with the state line low [s].
    settle_time : float or None
        From the traverse until every axis's following error stays within the settle band [s];
        None if the axes did not settle in the simulated time (or the reference was never traversed).
    waited_to_settle : bool
        False when the machine's settle time is 0: the run ends at the traverse, as the thesis's
        program does (Seethaler 1993, appendix 3), and is not judged on settling.
    tolerance : float or None
        The path tolerance [BLU] the run is held to, if any.
    blu_per_mm : tuple of float
        Each axis's BLU per mm when the machine defines them all (``()`` otherwise): the errors in µm.
    feed_warnings : tuple of FeedWarning
        Blocks of a G-code path whose feed asks an axis for more speed or acceleration than it has
        (:mod:`axislab.contour.feed_check`).
    """

    time: np.ndarray
    reference_index: np.ndarray
    state_line: np.ndarray
    commanded_reference: np.ndarray
    position: np.ndarray
    error: np.ndarray
    filter_output: np.ndarray
    voltage: np.ndarray
    current: np.ndarray
    core_status: str
    core_status_axis: str | None
    core_status_time: float | None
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
    settle_time: float | None = None
    tolerance: float | None = None
    waited_to_settle: bool = True
    blu_per_mm: tuple = ()
    feed_warnings: tuple = ()

    @classmethod
    def from_core(cls, raw, *, machine, path, controller, master, slave_reference, programmed_time,
                  tolerance=None, commanded_reference=None, feed_warnings=None):
        """Wrap the dict that ``_core.simulate`` returns for the slave reference ``commanded_reference``
        (default ``slave_reference``), ending it where the axes settled. ``feed_warnings`` are the
        path's (:func:`axislab.contour.feed_check.feed_warnings`), found here when not given."""
        names = tuple(a.name for a in machine.axes)
        axis = raw["status_axis"]
        series = {k: raw[k] for k in ("time", "reference_index", "state_line", "position", "error",
                                      "filter_output", "voltage", "current")}
        if feed_warnings is None:
            from axislab.contour.feed_check import feed_warnings as find

            feed_warnings = find(path, machine)
        settle = None
        waited = machine.settle_time > 0
        if raw["status"] == "ok" and raw["traverse_time"] is not None and waited:
            settle, end = settling(series["time"], series["error"], raw["traverse_time"], machine.settle_band,
                                   machine.slave_period)
            series = {k: v[:end] for k, v in series.items()}
        commanded = slave_reference if commanded_reference is None else commanded_reference
        return cls(
            **series, commanded_reference=commanded, core_status=raw["status"],
            core_status_axis=None if axis is None else names[axis],
            core_status_time=raw["status_time"], traverse_time=raw["traverse_time"], hold_time=raw["hold_time"],
            axis_names=names, controller=controller, path=path, master=master, slave_reference=slave_reference,
            master_period=machine.master_period, slave_period=machine.slave_period,
            programmed_time=programmed_time,
            current_limits=tuple(a.servo.current_limit for a in machine.axes),
            settle_time=settle, tolerance=tolerance, waited_to_settle=waited,
            blu_per_mm=_machine_blu_per_mm(machine), feed_warnings=tuple(feed_warnings),
        )

    @cached_property
    def reference(self):
        """Reference position [BLU] issued at each row, ``(rows, n_axes)``: the commanded slave
        reference at ``reference_index``."""
        return self.commanded_reference[self.reference_index]

    @property
    def status(self):
        """``ok``, the core's status, ``out_of_tolerance`` or ``not_settled`` (see the module)."""
        if self.core_status != "ok":
            return self.core_status
        if self.tolerance is not None and self.worst_error > self.tolerance:
            return "out_of_tolerance"
        if self.traverse_time is not None and self.settle_time is None and self.waited_to_settle:
            return "not_settled"
        return "ok"

    @property
    def status_axis(self):
        """The axis that held the line or diverged, else None."""
        return self.core_status_axis if self.core_status != "ok" else None

    @property
    def status_time(self):
        """When the core stopped the run, where the error beyond tolerance was largest, or the end
        of an unsettled run [s]; None for an ok run."""
        status = self.status
        if status == "out_of_tolerance":
            e = np.maximum(self.path_error, 0)
            return float(self.time[int(np.argmax(e))])
        if status == "not_settled":
            return float(self.time[-1])
        return self.core_status_time

    @cached_property
    def _beyond_end(self):
        """Which samples lie past the end of the slave reference path, nearest to its end point: the
        overshoot of the final stop, which is the stop error and not path error."""
        n = len(self.time)
        ref = self.slave_reference
        beyond = np.zeros(n, bool)
        if self.traverse_time is None or n == 0 or len(ref) < 2:
            return beyond
        end = ref[-1]
        u = _last_direction(ref)
        if u is None:
            return beyond
        # Only rows after the traverse can be past the end (time increases): measure those alone, so
        # that a long run makes no temporary of its own size.
        k = self._after_traverse
        rel = self.position[k:] - end
        to_end = np.linalg.norm(rel, axis=1)
        scale = 1e-9 * max(1.0, float(max(np.max(ref), -np.min(ref))))
        beyond[k:] = (rel @ u > 0) & (np.abs(self.path_error[k:] - to_end) <= scale + 1e-9 * to_end)
        return beyond

    @cached_property
    def _after_traverse(self):
        """The first row after the traverse (every row before it is on the path); the row count if the
        reference was never traversed."""
        if self.traverse_time is None:
            return len(self.time)
        return int(np.searchsorted(self.time, self.traverse_time, side="right"))

    @property
    def path_rows(self):
        """Which rows count as path (True): every row but the final stop's overshoot past the end point,
        which is the stop error (:attr:`stop_error`), not path error."""
        return self._on_path_rows

    @property
    def worst_index(self):
        """The row of the largest path error (the final stop's overshoot aside)."""
        e = np.where(self._beyond_end, -np.inf, self.path_error)
        return int(np.argmax(e)) if len(e) else 0

    @property
    def stop_error(self):
        """Largest overshoot [BLU] past the end point of the path, after the traverse (0 if none)."""
        e = self.path_error[self._beyond_end]
        return float(np.max(e)) if len(e) else 0.0

    @property
    def worst_error(self):
        """The larger of the path error and the stop error [BLU]: what a path tolerance is held to."""
        return max(self.max_path_error, self.stop_error)

    @property
    def master_index(self):
        """For each row, the master sample the slave reference is heading to (``reference_index``
        counts slave samples, ``master_period / slave_period`` of them per master sample)."""
        m = int(round(self.master_period / self.slave_period))
        return -(-np.asarray(self.reference_index, int) // m)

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

    @cached_property
    def _on_path_rows(self):
        """Which rows count as path (not the final stop's overshoot), made once for every measure."""
        return ~self._beyond_end

    def _on_path(self, e):
        return e[self._on_path_rows]

    def _on_path_max(self, e):
        """``max(self._on_path(e))``, 0 for no rows, without copying the rows before the traverse."""
        k = self._after_traverse
        parts = [np.max(x) for x in (e[:k], e[k:][self._on_path_rows[k:]]) if len(x)]
        return float(np.max(parts)) if parts else 0.0

    def _um(self, reference, blu_error):
        """Distance [µm] of each actual position from ``reference``, or None without BLU per mm. With
        one BLU/mm on every axis it is the BLU distance scaled; with several, distances in BLU are not
        distances on the part (the nearest point differs), so positions and path are converted to µm
        axis by axis and measured again."""
        k = self.blu_per_mm
        if not k:
            return None
        if all(x == k[0] for x in k):
            return blu_error * (1000.0 / k[0])
        scale = 1000.0 / np.asarray(k, float)
        return _distance(self.position * scale, reference * scale)

    @cached_property
    def path_error_um(self):
        """Distance [µm] of each actual position from the slave reference path (None without BLU/mm)."""
        return self._um(self.slave_reference, self.path_error)

    @cached_property
    def path_error_master_um(self):
        """Distance [µm] of each actual position from the master polyline (None without BLU/mm)."""
        return self._um(self.master, self.path_error_master)

    def _largest(self, e, on_path=True):
        if e is None:
            return None
        if on_path:
            return self._on_path_max(e)
        e = e[self._beyond_end]
        return float(np.max(e)) if len(e) else 0.0

    def _rms(self, e):
        if e is None:
            return None
        e = self._on_path(e)
        return float(np.sqrt(np.mean(e**2))) if len(e) else 0.0

    @property
    def max_path_error(self):
        """Largest distance from the slave reference path over the whole motion, the final stop's
        overshoot aside (:attr:`stop_error`) [BLU]."""
        return self._on_path_max(self.path_error)

    @property
    def rms_path_error(self):
        """RMS over time of the distance from the slave reference path, the final overshoot aside [BLU]."""
        e = self._on_path(self.path_error)
        return float(np.sqrt(np.mean(e**2))) if len(e) else 0.0

    @property
    def max_path_error_master(self):
        """Largest distance from the master polyline, the final overshoot aside [BLU]."""
        return self._on_path_max(self.path_error_master)

    @property
    def rms_path_error_master(self):
        """RMS distance from the master polyline, the final overshoot aside [BLU]."""
        e = self._on_path(self.path_error_master)
        return float(np.sqrt(np.mean(e**2))) if len(e) else 0.0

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
        # An error below a billionth of a BLU is rounding (a path that is followed exactly), not an error.
        return self.path_speed / e if e > 1e-9 else float("inf")

    @property
    def peak_current(self):
        """Largest current magnitude on any axis [A]."""
        return float(max(np.max(self.current), -np.min(self.current))) if self.current.size else 0.0

    @property
    def saturated_time(self):
        """Time [s] during which at least one axis ran at its current limit."""
        if not self.current.size:
            return 0.0
        limits = np.asarray(self.current_limits) * (1 - 1e-9)
        # In blocks of rows, so that an hour's run makes no temporaries of its own size.
        rows = 0
        for k in range(0, len(self.current), _BLOCK):
            at_limit = np.abs(self.current[k:k + _BLOCK]) >= limits
            # Columns or-ed one by one: np.any along a row of 2 or 3 is several times slower.
            any_axis = at_limit[:, 0].copy()
            for j in range(1, at_limit.shape[1]):
                any_axis |= at_limit[:, j]
            rows += int(np.count_nonzero(any_axis))
        return float(rows * self.slave_period)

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
        (against the slave reference path, over the path), ``stop_error_blu`` (after the traverse),
        ``settle_time_s`` (None: not settled), ``tolerance_blu``, ``max_path_error_master_blu``,
        ``rms_path_error_master_blu`` (against the master polyline), ``hold_time_s``, ``eta_per_s``
        (eq 4.9; ``None`` for a run without path error), ``path_speed_blu_s``, ``peak_current_a``,
        ``saturated_time_s``, ``steps``, ``warnings`` (text, :mod:`axislab.contour.feed_check`) and
        ``warning_count``; for a G-code path also what :func:`program_summary` gives. When the machine's axes define their BLU per mm, also ``max_path_error_um``,
        ``rms_path_error_um``, ``stop_error_um``, ``max_path_error_master_um``, ``rms_path_error_master_um``;
        for a G-code path ``ignored_motion_mm`` and ``ignored_moves`` (what ``ignore_axes`` dropped),
        ``clamped_moves`` (feeds above the path's ``max_feed``) and,
        where the program sets a G64 P tolerance, ``program_tolerance_um``.
        """
        from axislab.contour.feed_check import listed

        d = {
            "controller": self.controller.name,
            "path": self.path.name,
            "status": self.status,
            "status_axis": self.status_axis,
            "status_time_s": self.status_time,
            "traverse_time_s": self.traverse_time,
            "programmed_time_s": self.programmed_time,
            "max_path_error_blu": self.max_path_error,
            "stop_error_blu": self.stop_error,
            "settle_time_s": self.settle_time,
            "tolerance_blu": self.tolerance,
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
        if self.blu_per_mm:
            d["max_path_error_um"] = self._largest(self.path_error_um)
            d["rms_path_error_um"] = self._rms(self.path_error_um)
            d["stop_error_um"] = self._largest(self.path_error_um, on_path=False)
            d["max_path_error_master_um"] = self._largest(self.path_error_master_um)
            d["rms_path_error_master_um"] = self._rms(self.path_error_master_um)
        program = getattr(self.path, "program", None)
        if program is not None:
            d["ignored_motion_mm"] = getattr(self.path, "ignored_motion_mm", 0.0)
            d["ignored_moves"] = getattr(self.path, "ignored_moves", 0)
            d["clamped_moves"] = getattr(self.path, "clamped_moves", 0)
            if hasattr(self.path, "samples"):
                samples = self.path.samples(self.master_period)
                d["slowed_arcs"] = len(samples.slowed)          # slowed for the chord tolerance
                d["slowed_time_s"] = samples.slowed_time
            # The interpreter's G64 P (Program.path_tolerance, mm), beside the error achieved.
            if hasattr(program, "path_tolerance"):
                tol = program.path_tolerance
                d["program_tolerance_um"] = None if tol is None else 1000.0 * tol
            d.update(program_summary(program))
        d["warnings"] = listed(self.feed_warnings)
        d["warning_count"] = len(self.feed_warnings)
        if not len(self.time):
            # A run stopped before its first sample (diverged at once) has no measures, not zeros.
            for k in ("max_path_error_blu", "stop_error_blu", "rms_path_error_blu", "max_path_error_master_blu",
                      "rms_path_error_master_blu", "eta_per_s", "peak_current_a", "saturated_time_s",
                      "max_path_error_um", "rms_path_error_um", "stop_error_um", "max_path_error_master_um",
                      "rms_path_error_master_um"):
                if k in d:
                    d[k] = None
        return d

    def status_text(self):
        """The status with the axis and time where it applies: ``feed_hold_timeout (y at 0.512 s)``."""
        if self.ok:
            return "ok"
        where = [w for w in (self.status_axis, None if self.status_time is None else f"at {self.status_time:.3f} s") if w]
        return f"{self.status} ({' '.join(where)})" if where else self.status

    def table(self):
        """The run as a one-row table (the columns of ``axislab contour``) and its feed warnings."""
        return "\n".join([run_table([self]), *warning_lines([self]), *program_lines([self])])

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
        ``AXIS_voltage_v``, ``AXIS_current_a``; one row per slave period. On a machine whose axes say what
        a BLU is (``blu_per_mm``), also ``path_error_um`` and per axis ``AXIS_position_mm`` and
        ``AXIS_error_um``."""
        cols = {"time_s": self.time, "reference_index": self.reference_index, "state_line": self.state_line,
                "path_error_blu": self.path_error}
        if self.blu_per_mm:
            cols["path_error_um"] = self.path_error_um
        for k, a in enumerate(self.axis_names):
            for key, unit in (("reference", "blu"), ("position", "blu"), ("error", "blu"),
                              ("filter_output", "counts"), ("voltage", "v"), ("current", "a")):
                cols[f"{a}_{key}_{unit}"] = getattr(self, key)[:, k]
            if self.blu_per_mm:
                cols[f"{a}_position_mm"] = self.position[:, k] / self.blu_per_mm[k]
                cols[f"{a}_error_um"] = self.error[:, k] * (1000.0 / self.blu_per_mm[k])
        return cols


RUN_COLUMNS = [
    ("controller", "controller", str),
    ("path", "path", str),
    ("status", "status_text", str),
    ("time [s]", "traverse_time_s", fixed(4)),
    ("max err [BLU]", "max_path_error_blu", fixed(1)),
    ("rms [BLU]", "rms_path_error_blu", fixed(1)),
    ("max err [µm]", "max_path_error_um", fixed(2)),
    ("G64 P [µm]", "program_tolerance_um", fixed(1)),
    ("rms [µm]", "rms_path_error_um", fixed(2)),
    ("master [BLU]", "max_path_error_master_blu", fixed(1)),
    ("stop [BLU]", "stop_error_blu", fixed(1)),
    ("settle [s]", "settle_time_s", fixed(4)),
    ("held [s]", "hold_time_s", fixed(4)),
    ("eta [1/s]", "eta_per_s", fixed(0)),
    ("peak I [A]", "peak_current_a", fixed(1)),
]

RUN_NOTE = ("max err, rms: distance to the slave reference path; master: largest distance to the master polyline;\n"
            "stop: overshoot past the end point; settle: after the traverse, until the axes are within the settle band.")


def run_table(runs, columns=RUN_COLUMNS):
    """The table of ``axislab contour``: one row per run."""
    rows = []
    for r in runs:
        d = r.to_dict()
        d["status_text"] = r.status_text()
        rows.append(d)
    # The µm columns only where some run's machine defines BLU per mm.
    columns = [c for c in columns if not c[1].endswith("_um") or any(d.get(c[1]) is not None for d in rows)]
    return text_table(rows, columns, left=3)


def warning_lines(runs, most=5):
    """Lines for a table: each path's feed warnings once (the same for every controller), at most
    ``most`` per path, then how many more."""
    lines, seen = [], set()
    for r in runs:
        w = getattr(r, "feed_warnings", ())
        if not w or r.path.name in seen:
            continue
        seen.add(r.path.name)
        lines.append(f"warning: {r.path.name}: {len(w)} block(s) ask more than the axes can give:")
        lines += [f"  {x}" for x in w[:most]]
        if len(w) > most:
            from axislab.contour.feed_check import MAX_LISTED

            shown = "all" if len(w) <= MAX_LISTED else f"the first {MAX_LISTED}"
            lines.append(f"  ... and {len(w) - most} more ({shown} in --json: warnings)")
    return lines


def program_summary(program):
    """What a part program did besides moving, for a run's ``to_dict()``: ``program_words`` (each word
    that moves no axis, e.g. ``M3`` or ``S``, with how often it was executed: accepted, never dropped
    silently), ``program_stops`` (``{"G4": n, "M0": n, ...}``), ``program_dwell_s`` (their total time),
    ``program_messages`` (``"line 12: MSG: text"``) and ``program_notes`` (e.g. the encoding read).

    Examples
    --------
    >>> from axislab.contour.gcode import parse
    >>> s = program_summary(parse("S1000 M3\\nG1 X1 F100\\nG4 P0.5\\n(MSG, done)\\nM5\\nM2"))
    >>> s["program_words"], s["program_stops"], s["program_dwell_s"], s["program_messages"]
    ({'S': 1, 'M3': 1, 'M5': 1}, {'G4': 1}, 0.5, ['line 4: MSG: done'])
    """
    stops, dwell = {}, 0.0
    for m in program.moves:
        if m.kind == "dwell":
            key = getattr(m, "stop", None) or "G4"
            stops[key] = stops.get(key, 0) + 1
            dwell += float(getattr(m, "seconds", 0.0))
    return {
        "program_words": dict(getattr(program, "ignored", ())),
        "program_stops": stops,
        "program_dwell_s": dwell,
        "program_messages": [f"line {ln}: {kind}: {text}" for ln, kind, text in getattr(program, "messages", ())],
        "program_notes": list(getattr(program, "notes", ())),
    }


def program_lines(runs, most=5):
    """Lines for a table: for each G-code path once, the motion ``ignore_axes`` dropped, the words that
    move no axis with their counts, the stops, the program's messages (at most ``most``) and the reader's
    notes."""
    lines, seen = [], set()
    for r in runs:
        program = getattr(r.path, "program", None)
        if program is None or r.path.name in seen:
            continue
        seen.add(r.path.name)
        s = program_summary(program)
        dropped = getattr(r.path, "ignored_moves", 0)
        if dropped:
            axes = " ".join(a.upper() for a in getattr(r.path, "ignore_axes", ()))
            lines.append(f"note: {r.path.name}: ignore_axes dropped {r.path.ignored_motion_mm:.6g} mm of {axes} "
                         f"motion over {dropped} moves")
        clamped = getattr(r.path, "clamped_moves", 0)
        if clamped:
            lines.append(f"note: {r.path.name}: {clamped} move{'s' if clamped != 1 else ''} ask more than max_feed = "
                         f"{r.path.max_feed:g} mm/min and run at it")
        if s["program_words"]:
            words = ", ".join(f"{w} x{n}" for w, n in s["program_words"].items())
            lines.append(f"note: {r.path.name}: words that move no axis, accepted: {words}")
        if s["program_stops"]:
            stops = ", ".join(f"{w} x{n}" for w, n in s["program_stops"].items())
            lines.append(f"note: {r.path.name}: stops {stops} ({s['program_dwell_s']:g} s of dwell)")
        for text in s["program_messages"][:most]:
            lines.append(f"message: {r.path.name}: {text}")
        if len(s["program_messages"]) > most:
            lines.append(f"  ... and {len(s['program_messages']) - most} more (all in --json: program_messages)")
        lines += [f"note: {r.path.name}: {n}" for n in s["program_notes"]]
        samples = r.path.samples(r.master_period) if hasattr(r.path, "samples") else None
        if samples is not None and samples.slowed:
            lines.append(f"note: {r.path.name}: {len(samples.slowed)} arc{'s' if len(samples.slowed) != 1 else ''} "
                         f"slowed to keep chord_tolerance = {r.path.chord_tolerance:g} mm, "
                         f"{samples.slowed_time:.3g} s beyond the programmed feed")
    for r in runs:
        tol = getattr(getattr(r.path, "program", None), "path_tolerance", None)
        if tol and r.tolerance is None and getattr(r, "blu_per_mm", None):
            err = r.to_dict().get("max_path_error_um")
            if err is not None and err > 1000 * tol:
                lines.append(f"note: {r.name}: max error {err:.4g} µm is beyond the program's G64 P "
                             f"{1000 * tol:.4g} µm (tolerance = \"program\" holds the run to it)")
    return lines


def _machine_blu_per_mm(machine):
    """Each axis's BLU per mm if every axis of ``machine`` defines one, else ``()``."""
    k = tuple(getattr(a.servo, "blu_per_mm", None) for a in machine.axes)
    return k if k and None not in k else ()



def settling(time, error, traverse_time, band, period):
    """``(settle time, end index)``: when, after the traverse, every axis's following error stays
    within ``band`` [BLU], and where the run is cut (that instant plus a hold of at least 20 samples
    or 10 ms, which the error must also stay within, so that a pass through zero does not count).

    Returns ``(None, len(time))`` when the axes do not settle within the simulated time.

    Examples
    --------
    >>> t = np.arange(10) * 0.5e-3
    >>> e = np.array([[5.0], [3.0], [1.0], [0.0], [0.0], [1.0], [0.0], [0.0], [0.0], [0.0]])
    >>> settling(t, e, 0.0, 2.0, 0.5e-3)
    (None, 10)
    >>> settling(np.arange(40) * 0.5e-3, np.vstack([e, np.zeros((30, 1))]), 0.0, 2.0, 0.5e-3)
    (0.001, 22)
    """
    hold = max(20, int(round(0.01 / period)))
    k0 = int(np.searchsorted(time, traverse_time - 1e-9 * max(1.0, traverse_time)))
    within = np.all(np.abs(error[k0:]) <= band, axis=1)
    outside = np.flatnonzero(~within)
    i = k0 + (int(outside[-1]) + 1 if len(outside) else 0)
    if i + hold > len(time):
        return None, len(time)
    return float(time[i] - traverse_time), i + hold


#: Rows per block where a measure over a whole run is taken in blocks (a few MB of temporaries).
_BLOCK = 1 << 16


def _last_direction(ref):
    """Unit direction of the last segment of ``ref`` that moves, or None if none does; found from the
    end in blocks (the reference stands still only over its last few samples, if at all)."""
    stop = len(ref)
    while stop > 1:
        start = max(0, stop - _BLOCK - 1)
        d = np.diff(ref[start:stop], axis=0)
        moving = np.flatnonzero(np.linalg.norm(d, axis=1) > 0)
        if len(moving):
            last = d[moving[-1]]
            return last / np.linalg.norm(last)
        stop = start + 1
    return None


def measure_path_errors(run):
    """Compute a run's two path errors (:attr:`Run.path_error`, against the slave reference, and
    :attr:`Run.path_error_master`) at once, each on its own thread: the core releases the GIL, so on two
    cores the pair takes the time of the longer. The numbers are those the properties compute one by one."""
    todo = [name for name in ("path_error", "path_error_master") if name not in run.__dict__]
    if len(todo) < 2 or len(run.position) < 4 * _BLOCK:
        for name in todo:
            getattr(run, name)
        return
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(2) as pool:
        slave = pool.submit(_distance, run.position, run.slave_reference)
        master = pool.submit(_distance, run.position, run.master)
        # Stored where functools.cached_property keeps them, as the properties would.
        run.__dict__["path_error"] = slave.result()
        run.__dict__["path_error_master"] = master.result()


def _distance(points, path):
    if len(points) == 0:
        return np.zeros(0)
    return _core.distance_to_polyline(np.ascontiguousarray(points, float), np.ascontiguousarray(path, float))
