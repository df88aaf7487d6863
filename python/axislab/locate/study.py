"""Table 7.1 and the study of the edge methods against the lamp's intensity.

Oei (1996), ``Oei (1996)`` ch. 7.2-7.3, Table 7.1: at three lamp settings (500, 560 and
580 mV from the Hall sensor on the lamp's cable) the upper left hole, measured at the 7.5 V midpoint,
grows and the separations shrink: "for higher intensities of light from the lamp, the output of the
phototransistor reaches its midpoint sooner".

:func:`intensity_study` scans the casing along each line at each intensity and measures every hole with
each method:

- ``half_range``: the thesis's fixed 7.5 V;
- ``local_swing``: the middle of each hole's own swing, on the same scan;
- ``local_swing_autorange``: the gain first switched so the brightest sample sits at 80 % of the range
  ("keeping the detector in its operating range", section 7.3), then the local swing.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from axislab.exceptions import InputError
from axislab.locate.edges import FLOORS, measure_holes
from axislab.locate.geometry import INCH, MAX_LENGTH, _axis_index, check_casing
from axislab.locate.optics import (MAX_SAMPLES, Phototransistor, Sensor, _intensity, autorange, check_circuit,
                                   check_seed, check_sensor, scan)
from axislab import _validate as v
from axislab.results import Result
from axislab.tables import fixed, text_table

__all__ = ["TABLE_7_1", "TABLE_7_1_INTENSITIES", "STUDY_METHODS", "MAX_STUDY_SAMPLES", "ScanLine", "StudyRow",
           "StudySeparation", "IntensityStudy", "LocatorSetup", "Table71Comparison", "IntensitySpread",
           "default_lines", "intensity_study", "study_samples"]

#: Table 7.1 as printed: (lamp [mV], measurement, x hole, x separation, z hole, z separation) [in].
#: The header gives 0.050" as the x hole's nominal; the text gives 0.036" (and 0.015" for the x gap):
#: 0.050" is the x pitch, which the measured hole + separation confirm (0.042 + 0.008 = 0.050).
TABLE_7_1 = (
    (500, 1, 0.042, 0.008, 0.076, 0.054), (500, 2, 0.042, 0.008, 0.077, 0.054),
    (500, 3, 0.042, 0.008, 0.078, 0.053), (500, 4, 0.042, 0.008, 0.077, 0.054),
    (500, 5, 0.042, 0.008, 0.077, 0.054),
    *((560, n, 0.044, 0.006, 0.090, 0.047) for n in range(1, 6)),
    *((580, n, 0.046, 0.004, 0.096, 0.046) for n in range(1, 6)),
)

#: The model's relative intensities for the three lamp settings: fitted so that the default circuit
#: (gain 23 V) and probe measure Table 7.1's x hole, 0.042", 0.044" and 0.046" at the 7.5 V threshold.
TABLE_7_1_INTENSITIES = {500: 1.0, 560: 1.2, 580: 1.4}

STUDY_METHODS = ("half_range", "local_swing", "local_swing_autorange")
#: Most samples a study may scan, counted as if every autoranged scan took all :data:`AUTORANGE_TRIES`
#: pre-scans (about a minute at the worst).
MAX_STUDY_SAMPLES = 20_000_000
#: The pre-scans :func:`~axislab.locate.autorange` may take before each autoranged scan.
AUTORANGE_TRIES = 60


@dataclass(frozen=True)
class ScanLine:
    """One sweep's line: along ``axis`` from ``start`` to ``stop`` in ``step``, at the other coordinate
    ``at`` (None: hole 0's centre). Lengths in metres, within ±10 m.

    Examples
    --------
    >>> ScanLine("x", -0.05 * INCH, 0.15 * INCH, 0.0005 * INCH).axis
    'x'
    """

    axis: str
    start: float
    stop: float
    step: float
    at: float | None = None

    def __post_init__(self):
        _axis_index(self.axis)
        for key, check in (("start", v.finite), ("stop", v.finite), ("step", v.positive)):
            x = check(key, getattr(self, key))
            if abs(x) > MAX_LENGTH:
                raise InputError(key, x, f"a length within ±{MAX_LENGTH:g} m")
            object.__setattr__(self, key, x)
        if self.stop <= self.start:
            raise InputError("stop", self.stop, f"a position beyond start = {self.start!r}")
        if self.at is not None:
            at = v.finite("at", self.at)
            if abs(at) > MAX_LENGTH:
                raise InputError("at", at, f"a coordinate within ±{MAX_LENGTH:g} m")
            object.__setattr__(self, "at", at)

    @property
    def samples(self):
        """How many samples the line takes (a float: a huge line gives a large number, not an error)."""
        return (self.stop - self.start) / self.step + 1


def default_lines(casing, sensor=None, step=0.0005 * INCH):
    """An x line and a z line through hole 0's centre, each across every hole it meets and 1.5 spot
    diameters beyond.

    Examples
    --------
    >>> from axislab.locate import Casing
    >>> [(l.axis, round(l.start / INCH, 4), round(l.stop / INCH, 4)) for l in default_lines(Casing.thesis())]
    [('x', -0.0511, 0.1531), ('z', -0.2421, 0.0861)]
    """
    check_casing(casing)
    sensor = Sensor() if sensor is None else check_sensor(sensor)
    step = v.positive("step", step)
    margin = 1.5 * sensor.spot_diameter
    lines = []
    for axis in ("x", "z"):
        i = _axis_index(axis)
        at = casing.holes[0].centre[1 - i]
        ext = [casing.holes[k].extent(axis) for k in casing.on_line(axis, at)]
        lines.append(ScanLine(axis, min(e[0] for e in ext) - margin, max(e[1] for e in ext) + margin, step, at))
    return lines


@dataclass(frozen=True)
class StudyRow:
    """One hole, one intensity, one method.

    Attributes
    ----------
    intensity : float
    method : str
    line : int
        Index of the scan line.
    axis : str
    hole : int
    nominal_centre, nominal_width, centre, width : float
        [m]; NaN unless ``status == "ok"``.
    threshold, gain : float
        [V].
    status : str
    saturated : bool

    Examples
    --------
    >>> r = StudyRow(1.0, "half_range", 0, "x", 0, 0.0, 1e-3, 1e-5, 1.1e-3, 7.5, 23.0, "ok", True)
    >>> round(r.width_error, 9), r.to_dict()["centre_error_in"] == 1e-5 / INCH
    (0.0001, True)
    """

    intensity: float
    method: str
    line: int
    axis: str
    hole: int
    nominal_centre: float
    nominal_width: float
    centre: float
    width: float
    threshold: float
    gain: float
    status: str
    saturated: bool

    @property
    def centre_error(self):
        """Measured minus true centre [m]."""
        return self.centre - self.nominal_centre

    @property
    def width_error(self):
        """Measured minus true width [m]."""
        return self.width - self.nominal_width

    def to_dict(self):
        """Plain values, lengths in inches (``..._in``); NaN stays NaN (``null`` in JSON)."""
        return {"intensity": self.intensity, "method": self.method, "line": self.line, "axis": self.axis,
                "hole": self.hole, "centre_in": self.centre / INCH, "width_in": self.width / INCH,
                "centre_error_in": self.centre_error / INCH, "width_error_in": self.width_error / INCH,
                "nominal_centre_in": self.nominal_centre / INCH, "nominal_width_in": self.nominal_width / INCH,
                "threshold_v": self.threshold, "gain_v": self.gain, "status": self.status,
                "saturated": self.saturated}


@dataclass(frozen=True)
class StudySeparation:
    """Two neighbouring holes, one intensity, one method: web (Table 7.1's "separation") and pitch [m].

    Examples
    --------
    >>> s = StudySeparation(1.0, "half_range", 0, "x", (0, 1), 0.009 * INCH, 0.015 * INCH, 0.051 * INCH,
    ...                     0.051 * INCH)
    >>> round(s.to_dict()["gap_error_in"], 6)
    -0.006
    """

    intensity: float
    method: str
    line: int
    axis: str
    holes: tuple
    gap: float
    nominal_gap: float
    pitch: float
    nominal_pitch: float

    def to_dict(self):
        """Plain values in inches."""
        return {"intensity": self.intensity, "method": self.method, "line": self.line, "axis": self.axis,
                "holes": list(self.holes), "gap_in": self.gap / INCH, "nominal_gap_in": self.nominal_gap / INCH,
                "gap_error_in": (self.gap - self.nominal_gap) / INCH, "pitch_in": self.pitch / INCH,
                "nominal_pitch_in": self.nominal_pitch / INCH,
                "pitch_error_in": (self.pitch - self.nominal_pitch) / INCH}


def _thesis_means():
    """Table 7.1's mean of the five measurements per lamp setting [in]."""
    out = []
    for mv in sorted(TABLE_7_1_INTENSITIES):
        rs = [r for r in TABLE_7_1 if r[0] == mv]
        mean = [sum(r[k] for r in rs) / len(rs) for k in range(2, 6)]
        out.append({"source": "Table 7.1", "setting": f"{mv} mV", "lamp_mv": mv, "intensity": None,
                    **dict(zip(("x_hole_in", "x_separation_in", "z_hole_in", "z_separation_in"), mean))})
    return out


COMPARISON_COLUMNS = [
    ("source", "source", str), ("I or lamp", "setting", str), ("x hole", "x_hole_in", fixed(4)),
    ("x separation", "x_separation_in", fixed(4)), ("z hole", "z_hole_in", fixed(4)),
    ("z separation", "z_separation_in", fixed(4)),
]


@dataclass(frozen=True, eq=False)
class Table71Comparison(Result):
    """Hole 0 (the "upper left hole") beside Table 7.1: the thesis's means per lamp setting and the
    model's x and z widths and webs per method and intensity [in].

    Attributes
    ----------
    rows : tuple of dict
        ``source`` ("Table 7.1" or the method), ``setting``, ``lamp_mv`` (the thesis's rows),
        ``intensity`` (the model's), ``x_hole_in``, ``x_separation_in``, ``z_hole_in``,
        ``z_separation_in`` (NaN where not measured).
    """

    rows: tuple

    name = "table-7-1"
    status = "ok"

    def to_dict(self):
        """``name``, ``status`` and ``rows`` (``null`` where not measured)."""
        return {"name": self.name, "status": self.status, "rows": [dict(r) for r in self.rows]}

    def table(self):
        """The comparison, with the nominal dimensions."""
        return ("hole 0 (the 'upper left hole') beside Table 7.1 [in] (nominal 0.036, 0.015, 0.106, 0.050):\n"
                + text_table(list(self.rows), COMPARISON_COLUMNS))


SPREAD_COLUMNS = [
    ("method", "method", str), ("line", "line", str), ("axis", "axis", str), ("hole", "hole", str),
    ("centre spread [in]", "centre_spread_in", fixed(5)), ("width spread [in]", "width_spread_in", fixed(5)),
]


@dataclass(frozen=True, eq=False)
class IntensitySpread(Result):
    """Largest minus smallest centre and width of every hole over the intensities, per method and line
    [in]; ``None`` (infinite) where the method lost the hole at some intensity."""

    rows: tuple

    name = "intensity-spread"
    status = "ok"

    def to_dict(self):
        """``name``, ``status`` and ``rows``: ``method``, ``line``, ``axis``, ``hole``, ``centre_spread_in``,
        ``width_spread_in``."""
        return {"name": self.name, "status": self.status, "rows": [dict(r) for r in self.rows]}

    def table(self):
        """One row per method, line and hole."""
        return ("spread of each hole's centre and width over the intensities [in] (inf: lost at some intensity):\n"
                + text_table(list(self.rows), SPREAD_COLUMNS, left=1))


@dataclass(frozen=True, eq=False)
class LocatorSetup(Result):
    """What the study ran: the probe, the circuit, the casing's holes, the scan lines, the intensities
    and the methods."""

    casing: object
    sensor: Sensor
    circuit: Phototransistor
    lines: tuple
    line_holes: tuple
    intensities: tuple
    methods: tuple
    seed: int | None
    autorange_target: float
    floor: str

    name = "setup"
    status = "ok"

    def to_dict(self):
        """``name``, ``status``, the probe's ``aperture_in``, ``standoff_in``, ``half_angle_deg``,
        ``profile``, ``spot_diameter_in``; the circuit's ``gain_v``, ``saturation_v``, ``dark_v``,
        ``noise_v``, ``response``, ``inverted``; ``autorange_target``, ``floor``, ``seed``; ``holes``
        (``hole``, ``centre_in``, ``size_in``), ``lines`` (``line``, ``axis``, ``at_in``, ``start_in``,
        ``stop_in``, ``step_in``, ``holes``), ``intensities``, ``methods``."""
        se, c = self.sensor, self.circuit
        return {"name": self.name, "status": self.status,
                "aperture_in": se.aperture / INCH, "standoff_in": se.standoff / INCH,
                "half_angle_deg": math.degrees(se.half_angle), "profile": se.profile,
                "spot_diameter_in": se.spot_diameter / INCH, "gain_v": c.gain, "saturation_v": c.saturation,
                "dark_v": c.dark, "noise_v": c.noise, "response": c.response, "inverted": c.inverted,
                "autorange_target": self.autorange_target, "floor": self.floor, "seed": self.seed,
                "holes": [{"hole": i, "centre_in": [x / INCH for x in h.centre], "size_in": [x / INCH for x in h.size]}
                          for i, h in enumerate(self.casing.holes)],
                "lines": [{"line": li, "axis": ln.axis, "at_in": self._at(ln) / INCH, "start_in": ln.start / INCH,
                           "stop_in": ln.stop / INCH, "step_in": ln.step / INCH, "holes": list(self.line_holes[li])}
                          for li, ln in enumerate(self.lines)],
                "intensities": list(self.intensities), "methods": list(self.methods)}

    def _at(self, line):
        return self.casing.holes[0].centre[1 - _axis_index(line.axis)] if line.at is None else line.at

    def table(self):
        """Three lines: the casing and probe, and the circuit."""
        se, c = self.sensor, self.circuit
        return "\n".join([
            f"casing: {len(self.casing.holes)} holes; probe: aperture {se.aperture / INCH:.4f} in at "
            f"{se.standoff / INCH:.4f} in, cone half-angle {math.degrees(se.half_angle):.3g}°, {se.profile} spot "
            f"{se.spot_diameter / INCH:.4f} in",
            f"circuit: gain {c.gain:g} V at full exposure and I = 1, 0-{c.saturation:g} V ({c.response}), "
            f"dark {c.dark:g} V, noise {c.noise:g} V rms" + (", inverted" if c.inverted else "")])


HOLE_COLUMNS = [
    ("method", "method", str), ("I", "intensity", lambda x: f"{x:g}"), ("hole", "hole", str),
    ("centre [in]", "centre_in", fixed(5)), ("width [in]", "width_in", fixed(5)),
    ("centre err [in]", "centre_error_in", fixed(5)), ("width err [in]", "width_error_in", fixed(5)),
    ("threshold [V]", "threshold_v", fixed(2)), ("gain [V]", "gain_v", fixed(2)),
    ("status", "status_text", str),
]

SEPARATION_COLUMNS = [
    ("method", "method", str), ("I", "intensity", lambda x: f"{x:g}"), ("holes", "holes_text", str),
    ("web [in]", "gap_in", fixed(5)), ("web err [in]", "gap_error_in", fixed(5)),
    ("pitch [in]", "pitch_in", fixed(5)), ("pitch err [in]", "pitch_error_in", fixed(5)),
]


@dataclass(frozen=True, eq=False)
class IntensityStudy(Result):
    """Every hole measured by every method at every intensity (see :func:`intensity_study`).

    Attributes
    ----------
    casing, sensor, circuit, lines, intensities, methods
        What was run.
    rows : tuple of StudyRow
    separations : tuple of StudySeparation
    scans : dict
        ``(line, intensity, ranged)`` → :class:`~axislab.locate.Scan`; ``ranged`` is True for the
        autoranged scan.
    measurements : dict
        ``(line, intensity, method)`` → :class:`~axislab.locate.ScanMeasurement`.
    seed, autorange_target, floor
        The noise seed, the autoranged peak's fraction of the range and the local swing's floor.

    ``status`` is ``"ok"`` when every method found every hole at every intensity, else ``"lost"``.
    """

    casing: object
    sensor: Sensor
    circuit: Phototransistor
    lines: tuple
    intensities: tuple
    methods: tuple
    rows: tuple
    separations: tuple
    scans: dict
    measurements: dict
    seed: int | None = 0
    autorange_target: float = 0.8
    floor: str = "scan"

    name = "intensity-study"

    @property
    def status(self):
        """``"ok"``, or ``"lost"`` if some method missed or merged some hole at some intensity."""
        return "ok" if all(m.ok for m in self.measurements.values()) else "lost"

    def select(self, method, axis="x", hole=0):
        """The rows of one method, axis and hole, in intensity order.

        Examples
        --------
        >>> from axislab.locate import Casing
        >>> st = intensity_study(Casing.thesis(), [1.0, 1.4], seed=1)
        >>> [round(r.width / INCH, 3) for r in st.select("half_range", "z")]
        [0.112, 0.116]
        """
        return [r for r in self.rows if r.method == method and r.axis == axis and r.hole == hole]

    def variation(self, method, what="centre", axis="x", hole=0):
        """Largest minus smallest ``centre`` or ``width`` of a hole over the intensities [m]; inf if the
        method lost the hole at any of them.

        Examples
        --------
        >>> from axislab.locate import Casing
        >>> st = intensity_study(Casing.thesis(), [1.0, 1.4], seed=1)
        >>> st.variation("half_range", "centre") < 0.001 * INCH, round(st.variation("half_range", "width") / INCH, 3)
        (True, 0.004)
        """
        if what not in ("centre", "width"):
            raise InputError("what", what, '"centre" or "width"')
        vals = [getattr(r, what) for r in self.select(method, axis, hole)]
        if not vals:
            raise InputError("method", method, "a method, axis and hole of the study")
        if any(not math.isfinite(x) for x in vals):
            return math.inf
        return max(vals) - min(vals)

    def like_table_7_1(self, method="half_range"):
        """Table 7.1's columns for hole 0 (the "upper left hole"): its x and z widths and the webs to its
        neighbours along x and z, per intensity [in]; NaN where not measured.

        Examples
        --------
        >>> from axislab.locate import Casing
        >>> st = intensity_study(Casing.thesis(), [1.0], seed=1)
        >>> {k: round(x, 3) for k, x in st.like_table_7_1()[0].items()}
        {'intensity': 1.0, 'x_hole_in': 0.042, 'x_separation_in': 0.009, 'z_hole_in': 0.112, 'z_separation_in': 0.044}
        """
        out = []
        for intensity in self.intensities:
            row = {"intensity": intensity}
            for axis in ("x", "z"):
                hole = [r for r in self.rows if r.method == method and r.axis == axis and r.hole == 0
                        and r.intensity == intensity]
                sep = [s for s in self.separations if s.method == method and s.axis == axis and 0 in s.holes
                       and s.intensity == intensity]
                row[f"{axis}_hole_in"] = hole[0].width / INCH if hole else math.nan
                row[f"{axis}_separation_in"] = sep[0].gap / INCH if sep else math.nan
            out.append(row)
        return out

    def _line_holes(self):
        return tuple(tuple(h.hole for h in next(m for (l, _, _), m in self.measurements.items() if l == li).holes)
                     for li in range(len(self.lines)))

    def setup(self):
        """The :class:`LocatorSetup` of the study."""
        return LocatorSetup(self.casing, self.sensor, self.circuit, self.lines, self._line_holes(),
                            self.intensities, self.methods, self.seed, self.autorange_target, self.floor)

    def comparison(self):
        """The :class:`Table71Comparison`: Table 7.1's means and hole 0 by every method."""
        rows = _thesis_means() + [{"source": m, "setting": f"I = {r['intensity']:g}", "lamp_mv": None, **r}
                                  for m in self.methods for r in self.like_table_7_1(m)]
        return Table71Comparison(tuple(rows))

    def spread(self):
        """The :class:`IntensitySpread` of every hole on every line, per method."""
        rows = []
        for m in self.methods:
            for li, holes in enumerate(self._line_holes()):
                axis = self.lines[li].axis
                for hole in holes:
                    rows.append({"method": m, "line": li, "axis": axis, "hole": hole,
                                 "centre_spread_in": self._line_variation(m, li, "centre", hole) / INCH,
                                 "width_spread_in": self._line_variation(m, li, "width", hole) / INCH})
        return IntensitySpread(tuple(rows))

    def _line_variation(self, method, line, what, hole):
        vals = [getattr(r, what) for r in self.rows if r.method == method and r.line == line and r.hole == hole]
        return math.inf if any(not math.isfinite(x) for x in vals) else max(vals) - min(vals)

    def results(self):
        """The study as results: its :class:`LocatorSetup`, a
        :class:`~axislab.locate.ScanMeasurement` per line, method and intensity (in that order), the
        :class:`Table71Comparison` and the :class:`IntensitySpread`."""
        ms = [self.measurements[(li, i, m)] for li in range(len(self.lines)) for m in self.methods
              for i in self.intensities]
        return [self.setup(), *ms, self.comparison(), self.spread()]

    def to_dict(self):
        """``name``, ``status`` and ``results`` (each of :meth:`results`' ``to_dict()``)."""
        return {"name": self.name, "status": self.status, "results": [r.to_dict() for r in self.results()]}

    def table(self):
        """The setup, per line every hole and web by every method and intensity, hole 0 beside Table 7.1
        and the spread over the intensities."""
        lines = [self.setup().table()]
        holes = self._line_holes()
        for li, line in enumerate(self.lines):
            at = self.measurements[(li, self.intensities[0], self.methods[0])].at
            other = "z" if line.axis == "x" else "x"
            rows = []
            for m in self.methods:
                for r in self.rows:
                    if r.line == li and r.method == m:
                        d = r.to_dict()
                        d["status_text"] = r.status + (" (saturated)" if r.saturated and r.status == "ok" else "")
                        rows.append(d)
            lines += ["", f"line {li}: {line.axis} scan at {other} = {at / INCH:.4f} in, {line.start / INCH:.4f} to "
                          f"{line.stop / INCH:.4f} in in steps of {line.step / INCH:.4g} in; holes "
                          + ", ".join(map(str, holes[li])), text_table(rows, HOLE_COLUMNS, left=3)]
            seps = [{**sp.to_dict(), "holes_text": "-".join(map(str, sp.holes))}
                    for m in self.methods for sp in self.separations if sp.line == li and sp.method == m]
            if seps:
                lines += ["webs between neighbours (Table 7.1's 'separation') and centre-to-centre pitch:",
                          text_table(seps, SEPARATION_COLUMNS, left=3)]
        lines += ["", self.comparison().table(), "", self.spread().table()]
        return "\n".join(lines)

    def figures(self):
        """``signal-LINE-AXIS-IINTENSITY`` per line and intensity (:meth:`signal_figure`) and
        ``errors-LINE-AXIS`` per line (:meth:`error_figure`)."""
        figs = {}
        for li, line in enumerate(self.lines):
            for intensity in self.intensities:
                figs[f"signal-{li}-{line.axis}-I{intensity:g}"] = self.signal_figure(li, intensity)
            figs[f"errors-{li}-{line.axis}"] = self.error_figure(li)
        return figs

    def signal_figure(self, line, intensity):
        """The scan(s) of one line at one intensity with each method's thresholds.

        Examples
        --------
        >>> from axislab.locate import Casing
        >>> st = intensity_study(Casing.thesis(), [1.0], methods=STUDY_METHODS, seed=1)
        >>> len(st.signal_figure(0, 1.0).axes)
        2
        """
        from axislab import plot

        keys = [k for k in ((line, intensity, False), (line, intensity, True)) if k in self.scans]
        if not keys:
            raise InputError("intensity", intensity, f"an intensity of the study on line {line}")
        fig = plot.figure(7.0, 4.0 + 2.5 * (len(keys) - 1))
        axes = fig.subplots(len(keys), 1, squeeze=False)[:, 0]
        for ax, key in zip(axes, keys):
            s = self.scans[key]
            ms = [self.measurements[(line, intensity, m)] for m in self.methods
                  if (m == "local_swing_autorange") == key[2]]
            what = "autoranged" if key[2] else f"line {line}: {s.axis} scan, I = {intensity:g}"
            s.draw(ax, ms, title=f"{what}, gain {s.circuit.gain:.3g} V")
        return fig

    def error_figure(self, line):
        """Centre and width errors of every hole on one line against intensity, per method.

        Examples
        --------
        >>> from axislab.locate import Casing
        >>> st = intensity_study(Casing.thesis(), [1.0, 1.2], seed=1)
        >>> len(st.error_figure(0).axes)
        2
        """
        from axislab import plot

        fig = plot.figure(7.0, 6.0)
        ax_c, ax_w = fig.subplots(2, 1, sharex=True)
        colours = {"half_range": "tab:red", "local_swing": "tab:green", "local_swing_autorange": "tab:blue"}
        styles = ["-", "--", ":", "-."]
        holes = sorted({r.hole for r in self.rows if r.line == line})
        for m in self.methods:
            for k, h in enumerate(holes):
                rs = [r for r in self.rows if r.line == line and r.method == m and r.hole == h]
                i = [r.intensity for r in rs]
                kw = dict(color=colours.get(m, "k"), ls=styles[k % len(styles)], marker="o", ms=3)
                ax_c.plot(i, [1e3 * r.centre_error / INCH for r in rs], label=f"{m}, hole {h}", **kw)
                ax_w.plot(i, [1e3 * r.width_error / INCH for r in rs], **kw)
        axis = self.lines[line].axis
        ax_c.set_ylabel(f"centre error along {axis} [0.001 in]")
        ax_w.set_ylabel(f"width error along {axis} [0.001 in]")
        ax_w.set_xlabel("relative lamp intensity I")
        for a in (ax_c, ax_w):
            a.axhline(0, color="0.5", lw=0.8)
            a.grid(True, alpha=0.3)
        ax_c.legend(fontsize=7, ncol=2, loc="best")
        ax_c.set_title(f"line {line} ({axis}): errors against the true casing")
        return fig


def study_samples(lines, intensities, methods):
    """The samples a study would scan at most: every line at every intensity, once for the fixed-gain
    methods and, for ``local_swing_autorange``, once more after up to :data:`AUTORANGE_TRIES` pre-scans."""
    scans = (any(m != "local_swing_autorange" for m in methods)
             + ("local_swing_autorange" in methods) * (1 + AUTORANGE_TRIES))
    return sum(line.samples for line in lines) * len(intensities) * scans


def intensity_study(casing, intensities, *, sensor=None, circuit=None, lines=None,
                    methods=("half_range", "local_swing"), seed=0, autorange_target=0.8, floor="scan"):
    """Scan every line at every intensity and measure every hole with every method (Oei 1996, ch. 7.2-7.3).

    Parameters
    ----------
    casing : Casing
    intensities : sequence of float
        Relative lamp intensities, each in [1e-6, 1e6].
    sensor : Sensor, optional
    circuit : Phototransistor, optional
        The circuit as set up (its gain is what ``half_range`` and ``local_swing`` use).
    lines : sequence of ScanLine, optional
        Default :func:`default_lines`.
    methods : sequence of str
        Of :data:`STUDY_METHODS`.
    seed : int or None
        Seed of the noise (each scan draws its own stream from it), >= 0; None: no noise.
    autorange_target : float
        Fraction of the output range the autoranged peak sits at.
    floor : {"scan", "window"}
        The bottom of the local swing (see :func:`~axislab.locate.find_edges`).

    A study of more than :data:`MAX_STUDY_SAMPLES` samples (:func:`study_samples`) is refused before the
    first scan.

    Returns
    -------
    IntensityStudy

    Examples
    --------
    >>> from axislab.locate import Casing
    >>> st = intensity_study(Casing.thesis(), [1.0, 1.2, 1.4], methods=STUDY_METHODS, seed=1)
    >>> [round(r.width / INCH, 4) for r in st.select("half_range")]
    [0.0421, 0.0441, 0.046]
    >>> [round(r.width / INCH, 4) for r in st.select("local_swing_autorange")]
    [0.036, 0.036, 0.036]
    >>> st.status
    'ok'
    """
    check_casing(casing)
    sensor = Sensor() if sensor is None else check_sensor(sensor)
    circuit = Phototransistor() if circuit is None else check_circuit(circuit)
    if isinstance(intensities, (int, float)):
        intensities = [intensities]
    try:
        intensities = list(intensities)
    except TypeError:
        raise InputError("intensities", intensities, "a list of relative intensities > 0") from None
    intensities = tuple(_intensity(x, f"intensities[{k}]") for k, x in enumerate(intensities))
    if not intensities:
        raise InputError("intensities", [], "at least one intensity")
    if isinstance(methods, str):
        methods = [methods]
    methods = tuple(methods)
    for k, m in enumerate(methods):
        if not isinstance(m, str) or m not in STUDY_METHODS:
            raise InputError(f"methods[{k}]", m, "one of " + ", ".join(STUDY_METHODS))
    if not methods:
        raise InputError("methods", [], "at least one method")
    seed = check_seed(seed)
    autorange_target = v.positive("autorange_target", autorange_target)
    if not autorange_target < 1:
        raise InputError("autorange_target", autorange_target, "a fraction of the output range, 0 < x < 1")
    if not isinstance(floor, str) or floor not in FLOORS:
        raise InputError("floor", floor, "one of " + ", ".join(FLOORS))
    lines = tuple(default_lines(casing, sensor) if lines is None else lines)
    if not lines:
        raise InputError("lines", [], "at least one ScanLine")
    for k, line in enumerate(lines):
        if not isinstance(line, ScanLine):
            raise InputError(f"lines[{k}]", line, "a ScanLine")
        if line.samples > MAX_SAMPLES:
            raise InputError(f"lines[{k}].step", line.step,
                             f"a step giving at most {MAX_SAMPLES} samples over the line ({line.samples:.4g} here)")
    n = study_samples(lines, intensities, methods)
    if n > MAX_STUDY_SAMPLES:
        raise InputError("lines × intensities × scans", f"{n:.4g} samples",
                         f"a study of at most {MAX_STUDY_SAMPLES} samples (autoranged scans counted with their "
                         f"{AUTORANGE_TRIES} pre-scans): fewer intensities, a coarser step or shorter lines")
    rows, seps, scans, meas = [], [], {}, {}
    for li, line in enumerate(lines):
        for ii, intensity in enumerate(intensities):
            noise_seed = None if seed is None else int(np.random.SeedSequence([seed, li, ii]).generate_state(1)[0])
            kw = dict(at=line.at, intensity=intensity, seed=noise_seed)
            args = (casing, sensor)
            geom = (line.axis, line.start, line.stop, line.step)
            if any(m != "local_swing_autorange" for m in methods):
                scans[(li, intensity, False)] = scan(*args, circuit, *geom, **kw)
            if "local_swing_autorange" in methods:
                ranged = autorange(*args, circuit, *geom, target=autorange_target, max_tries=AUTORANGE_TRIES, **kw)
                scans[(li, intensity, True)] = scan(*args, ranged, *geom, **kw)
            for m in methods:
                s = scans[(li, intensity, m == "local_swing_autorange")]
                mm = measure_holes(s, "half_range" if m == "half_range" else "local_swing", floor=floor)
                mm = dataclasses.replace(mm, method=m, line=li)
                meas[(li, intensity, m)] = mm
                for h in mm.holes:
                    rows.append(StudyRow(intensity, m, li, line.axis, h.hole, h.nominal_centre, h.nominal_width,
                                         h.centre, h.width, h.threshold, s.circuit.gain, h.status, h.saturated))
                for sp in mm.separations:
                    seps.append(StudySeparation(intensity, m, li, line.axis, sp.holes, sp.gap, sp.nominal_gap,
                                                sp.pitch, sp.nominal_pitch))
    return IntensityStudy(casing, sensor, circuit, lines, intensities, methods, tuple(rows), tuple(seps), scans,
                          meas, seed, autorange_target, floor)
