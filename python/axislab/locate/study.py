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

import math
from dataclasses import dataclass

import numpy as np

from axislab.motion import _checks as v
from axislab.exceptions import InputError
from axislab.locate.edges import FLOORS, measure_holes
from axislab.locate.geometry import INCH, _axis_index
from axislab.locate.optics import Phototransistor, Sensor, autorange, scan

__all__ = ["TABLE_7_1", "TABLE_7_1_INTENSITIES", "STUDY_METHODS", "ScanLine", "StudyRow", "StudySeparation",
           "Study", "default_lines", "intensity_study"]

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


@dataclass(frozen=True)
class ScanLine:
    """One sweep's line: along ``axis`` from ``start`` to ``stop`` in ``step``, at the other coordinate
    ``at`` (None: hole 0's centre). Lengths in metres.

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
        object.__setattr__(self, "start", v.finite("start", self.start))
        object.__setattr__(self, "stop", v.finite("stop", self.stop))
        object.__setattr__(self, "step", v.positive("step", self.step))
        if self.stop <= self.start:
            raise InputError("stop", self.stop, f"a position beyond start = {self.start!r}")
        if self.at is not None:
            object.__setattr__(self, "at", v.finite("at", self.at))


def default_lines(casing, sensor=None, step=0.0005 * INCH):
    """An x line and a z line through hole 0's centre, each across every hole it meets and 1.5 spot
    diameters beyond.

    Examples
    --------
    >>> from axislab.locate import Casing
    >>> [(l.axis, round(l.start / INCH, 4), round(l.stop / INCH, 4)) for l in default_lines(Casing.thesis())]
    [('x', -0.0511, 0.1531), ('z', -0.2421, 0.0861)]
    """
    sensor = sensor or Sensor()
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
    >>> round(r.width_error, 9), r.as_dict()["centre_error_in"] == 1e-5 / INCH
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

    def as_dict(self):
        """Plain values, lengths in inches (``..._in``); NaN stays NaN."""
        return {"intensity": self.intensity, "method": self.method, "line": self.line, "axis": self.axis,
                "hole": self.hole, "centre_in": self.centre / INCH, "width_in": self.width / INCH,
                "centre_error_in": self.centre_error / INCH, "width_error_in": self.width_error / INCH,
                "nominal_centre_in": self.nominal_centre / INCH, "nominal_width_in": self.nominal_width / INCH,
                "threshold_v": self.threshold, "gain_v": self.gain, "status": self.status,
                "saturated": self.saturated}


@dataclass(frozen=True)
class StudySeparation:
    """Two neighbouring holes, one intensity, one method: web (Table 7.1's "separation") and pitch.

    Examples
    --------
    >>> s = StudySeparation(1.0, "half_range", 0, "x", (0, 1), 0.009 * INCH, 0.015 * INCH, 0.051 * INCH,
    ...                     0.051 * INCH)
    >>> round(s.as_dict()["gap_error_in"], 6)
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

    def as_dict(self):
        """Plain values in inches."""
        return {"intensity": self.intensity, "method": self.method, "line": self.line, "axis": self.axis,
                "holes": list(self.holes), "gap_in": self.gap / INCH, "nominal_gap_in": self.nominal_gap / INCH,
                "gap_error_in": (self.gap - self.nominal_gap) / INCH, "pitch_in": self.pitch / INCH,
                "nominal_pitch_in": self.nominal_pitch / INCH,
                "pitch_error_in": (self.pitch - self.nominal_pitch) / INCH}


@dataclass(frozen=True, eq=False)
class Study:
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
        ``(line, intensity, method)`` → :class:`~axislab.locate.Measurement`.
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
        {'intensity': 1.0, 'x_hole': 0.042, 'x_separation': 0.009, 'z_hole': 0.112, 'z_separation': 0.044}
        """
        out = []
        for intensity in self.intensities:
            row = {"intensity": intensity}
            for axis in ("x", "z"):
                hole = [r for r in self.rows if r.method == method and r.axis == axis and r.hole == 0
                        and r.intensity == intensity]
                sep = [s for s in self.separations if s.method == method and s.axis == axis and 0 in s.holes
                       and s.intensity == intensity]
                row[f"{axis}_hole"] = hole[0].width / INCH if hole else math.nan
                row[f"{axis}_separation"] = sep[0].gap / INCH if sep else math.nan
            out.append(row)
        return out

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
            s.plot(ms, ax=ax, title=f"{what}, gain {s.circuit.gain:.3g} V")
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


def intensity_study(casing, intensities, *, sensor=None, circuit=None, lines=None,
                    methods=("half_range", "local_swing"), seed=0, autorange_target=0.8, floor="scan"):
    """Scan every line at every intensity and measure every hole with every method.

    Parameters
    ----------
    casing : Casing
    intensities : sequence of float
        Relative lamp intensities (> 0).
    sensor : Sensor, optional
    circuit : Phototransistor, optional
        The circuit as set up (its gain is what ``half_range`` and ``local_swing`` use).
    lines : sequence of ScanLine, optional
        Default :func:`default_lines`.
    methods : sequence of str
        Of :data:`STUDY_METHODS`.
    seed : int or None
        Seed of the noise (each scan draws its own stream from it); None: no noise.
    autorange_target : float
        Fraction of the output range the autoranged peak sits at.
    floor : {"scan", "window"}
        The bottom of the local swing (see :func:`~axislab.locate.find_edges`).

    Returns
    -------
    Study

    Examples
    --------
    >>> from axislab.locate import Casing
    >>> st = intensity_study(Casing.thesis(), [1.0, 1.2, 1.4], methods=STUDY_METHODS, seed=1)
    >>> [round(r.width / INCH, 4) for r in st.select("half_range")]
    [0.0421, 0.0441, 0.046]
    >>> [round(r.width / INCH, 4) for r in st.select("local_swing_autorange")]
    [0.036, 0.036, 0.036]
    """
    sensor = sensor or Sensor()
    circuit = circuit or Phototransistor()
    intensities = tuple(v.positive(f"intensities[{k}]", x) for k, x in enumerate(intensities))
    if not intensities:
        raise InputError("intensities", [], "at least one intensity")
    methods = tuple(methods)
    for k, m in enumerate(methods):
        if m not in STUDY_METHODS:
            raise InputError(f"methods[{k}]", m, "one of " + ", ".join(STUDY_METHODS))
    if not methods:
        raise InputError("methods", [], "at least one method")
    if floor not in FLOORS:
        raise InputError("floor", floor, "one of " + ", ".join(FLOORS))
    lines = tuple(lines) if lines is not None else tuple(default_lines(casing, sensor))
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
                ranged = autorange(*args, circuit, *geom, target=autorange_target, **kw)
                scans[(li, intensity, True)] = scan(*args, ranged, *geom, **kw)
            for m in methods:
                s = scans[(li, intensity, m == "local_swing_autorange")]
                mm = measure_holes(s, "half_range" if m == "half_range" else "local_swing", floor=floor)
                meas[(li, intensity, m)] = mm
                for h in mm.holes:
                    rows.append(StudyRow(intensity, m, li, line.axis, h.hole, h.nominal_centre, h.nominal_width,
                                         h.centre, h.width, h.threshold, s.circuit.gain, h.status, h.saturated))
                for sp in mm.separations:
                    seps.append(StudySeparation(intensity, m, li, line.axis, sp.holes, sp.gap, sp.nominal_gap,
                                                sp.pitch, sp.nominal_pitch))
    return Study(casing, sensor, circuit, lines, intensities, methods, tuple(rows), tuple(seps), scans, meas)
