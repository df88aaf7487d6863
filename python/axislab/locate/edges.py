"""Edges, hole widths, centres and separations from a scan.

Oei (1996), ``Oei (1996)`` ch. 7.2: "the position was recorded when the light intensity seen
by the phototransistor circuit was at the midpoint of its range of sensitivity", 7.5 V of 0-15 V
(``method="half_range"``). Section 7.3 asks for "some means of normalizing the signal"; the
``"local_swing"`` method puts each hole's threshold at the middle of the signal's own swing around that
hole, ``(bottom + top) / 2``: the top is the hole's own peak, so the threshold follows the lamp; the bottom
is the darkest level of the scan (the plate covering the spot) or, with ``floor="window"``, the minimum of
the webs beside the hole. Either way the hole's centre is the mean of its two edges ("opposite edges of the
hole are equally 'blurred'").

Both interpolate each crossing linearly between the two samples either side of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from axislab.exceptions import InputError
from axislab.locate.geometry import check_casing
from axislab.locate.optics import Scan, _check_line
from axislab import _validate as v
from axislab.results import Result
from axislab.tables import fixed, text_table
from axislab.units import INCH

__all__ = ["METHODS", "Edge", "HoleMeasurement", "Separation", "ScanMeasurement", "find_edges", "measure_holes"]

METHODS = ("half_range", "local_swing")

_IN = INCH


def _check_scan(scan):
    if not isinstance(scan, Scan):
        raise InputError("scan", scan, "an axislab.locate Scan (from scan())")
    return scan


def _method(method):
    if not isinstance(method, str) or method not in METHODS:
        raise InputError("method", method, "one of " + ", ".join(METHODS))
    return method


def _floor(floor):
    if not isinstance(floor, str) or floor not in FLOORS:
        raise InputError("floor", floor, "one of " + ", ".join(FLOORS))
    return floor


@dataclass(frozen=True)
class Edge:
    """A crossing of a threshold.

    Attributes
    ----------
    position : float
        Interpolated position along the scan [m].
    rising : bool
        True where the light grows along the scan (entering a hole).
    threshold : float
        The threshold crossed [V, of the light-rising signal].
    hole : int or None
        The casing's hole the edge belongs to (local swing with a casing), else None.

    Examples
    --------
    >>> Edge(1e-3, True, 7.5).kind
    'rising'
    """

    position: float
    rising: bool
    threshold: float
    hole: int | None = None

    @property
    def kind(self):
        """``"rising"`` or ``"falling"``."""
        return "rising" if self.rising else "falling"


def _interp(x, y, i, t):
    """Position where the segment (i, i+1) crosses ``t``."""
    y0, y1 = y[i], y[i + 1]
    return float(x[i] + (t - y0) / (y1 - y0) * (x[i + 1] - x[i]))


def _crossings(x, y, t, hysteresis):
    """Edges of ``y`` through ``t``: a Schmitt trigger switches state beyond ``t ± hysteresis`` and the
    edge is the last crossing of ``t`` itself before the switch, so noise cannot add edges."""
    edges, state, last = [], bool(y[0] >= t), {True: None, False: None}
    for i in range(len(y) - 1):
        if (y[i] >= t) != (y[i + 1] >= t):
            last[bool(y[i + 1] >= t)] = _interp(x, y, i, t)
        if not state and y[i + 1] >= t + hysteresis and last[True] is not None:
            state = True
            edges.append(Edge(last[True], True, t))
        elif state and y[i + 1] < t - hysteresis and last[False] is not None:
            state = False
            edges.append(Edge(last[False], False, t))
    return edges


def _nominal(scan, casing):
    """``[(hole index, low, high)]`` of the holes on the scan's line, sorted along the axis."""
    if casing is None:
        return None
    return [(i, *casing.holes[i].extent(scan.axis)) for i in casing.on_line(scan.axis, scan.at)]


def _provisional(scan):
    """Holes found without a casing: pairs of crossings of the middle of the whole scan's range."""
    y = scan.brightness
    edges = _crossings(scan.position, y, (y.min() + y.max()) / 2, 0.0)
    return [(None, a.position, b.position) for a, b in zip(edges, edges[1:]) if a.rising and not b.rising]


FLOORS = ("scan", "window")


def _local_swing(scan, intervals, min_swing, floor="scan"):
    """Per hole: ``(hole, rising, falling, threshold, status)``, threshold at the middle of the swing.

    Hole k's window runs from the middle of the web before it to the middle of the web after it (or the
    scan's ends); its top is the hole's peak. The bottom is the darkest sample of the scan (``floor =
    "scan"``: the plate covering the whole spot) or of the window (``"window"``). If the web on one side
    never falls below the middle of that swing (a bright lamp on a saturated output), the hole would merge
    with its neighbour, and the swing is taken down to that web's own minimum instead.
    """
    _floor(floor)
    x, y = scan.position, scan.brightness
    # The extreme sample of a noisy plateau overshoots it by a few sigma and would bias the threshold; the
    # median of the samples within 4 sigma of the extreme does not.
    band = 4 * scan.circuit.noise

    def low(w):
        return float(np.median(w[w <= w.min() + band]))

    dark = low(y)
    out = []
    for k, (hole, lo, hi) in enumerate(intervals):
        left = (intervals[k - 1][2] + lo) / 2 if k > 0 else x[0]
        right = (hi + intervals[k + 1][1]) / 2 if k + 1 < len(intervals) else x[-1]
        a = int(np.searchsorted(x, left, "left"))
        b = int(np.searchsorted(x, right, "right")) - 1
        if b - a < 2:
            out.append((hole, math.nan, math.nan, math.nan, "missed"))
            continue
        p = a + int(np.argmax(y[a:b + 1]))
        w = y[a:b + 1]
        top = float(np.median(w[w >= y[p] - band]))
        floors = low(y[a:p + 1]), low(y[p:b + 1])
        bottom = dark if floor == "scan" else min(floors)
        t = (top + bottom) / 2
        if top - bottom < min_swing:
            out.append((hole, math.nan, math.nan, t, "missed"))
            continue
        if max(floors) >= t:
            if top - max(floors) < min_swing:
                out.append((hole, math.nan, math.nan, t, "merged"))
                continue
            t = (top + max(floors)) / 2
        # Walk out from the brightest sample to the first samples below t on either side: the innermost
        # crossings, so a noisy web cannot pull an edge into it.
        i = p
        while i > a and y[i - 1] >= t:
            i -= 1
        j = p
        while j < b and y[j + 1] >= t:
            j += 1
        if y[i] < t or y[j] < t or i == a or j == b:
            out.append((hole, math.nan, math.nan, t, "merged"))
            continue
        out.append((hole, _interp(x, y, i - 1, t), _interp(x, y, j, t), t, "ok"))
    return out


def _min_swing(scan):
    return max(10 * scan.circuit.noise, 0.02 * scan.circuit.saturation)


def find_edges(scan, method="half_range", *, threshold=None, hysteresis=None, casing=..., floor="scan"):
    """The edges of the holes in ``scan``, in order along it.

    Parameters
    ----------
    scan : Scan
    method : {"half_range", "local_swing"}
        ``half_range``: every crossing of one fixed threshold, by default half the circuit's range
        (7.5 V of 0-15 V, section 7.2). ``local_swing``: for each hole, the crossings of the middle of the
        signal's own swing around it.
    threshold : float, optional
        ``half_range`` only: another fixed threshold [V, of the light-rising signal].
    hysteresis : float, optional
        ``half_range`` only: the band beyond the threshold that must be reached before another edge counts
        [V]; default three times the circuit's RMS noise.
    casing : Casing or None, optional
        Where the holes are roughly (section 7: "the approximate location of the hole is known"): it sets
        ``local_swing``'s windows. Default: the scan's casing; None finds them from the scan alone.
    floor : {"scan", "window"}
        ``local_swing`` only: the bottom of each hole's swing, the darkest sample of the whole scan (the
        plate covering the spot: default) or of the hole's own window (the minimum of its webs, which
        shrinks holes whose webs are narrower than the spot).

    Returns
    -------
    list of Edge

    Examples
    --------
    A hand-made signal with straight ramps: the interpolated edges are exact.

    >>> from axislab.locate import Scan
    >>> x = np.linspace(0.0, 10.0, 11)
    >>> y = np.interp(x, [0, 2, 4, 6, 8, 10], [0, 0, 15, 15, 0, 0])
    >>> [(e.position, e.kind) for e in find_edges(Scan(x, y))]
    [(3.0, 'rising'), (7.0, 'falling')]
    >>> [e.threshold for e in find_edges(Scan(x, 0.5 * y), "local_swing")]
    [3.75, 3.75]
    """
    _check_scan(scan)
    _method(method)
    _floor(floor)
    if method == "half_range":
        t = scan.circuit.half_range if threshold is None else v.finite("threshold", threshold)
        h = 3 * scan.circuit.noise if hysteresis is None else v.non_negative("hysteresis", hysteresis)
        return _crossings(scan.position, scan.brightness, t, h)
    if method == "local_swing":
        if threshold is not None:
            raise InputError("threshold", threshold, "no value: local_swing sets its own thresholds")
        intervals = _nominal(scan, scan.casing if casing is ... else casing) or _provisional(scan)
        edges = []
        for hole, r, f, t, status in _local_swing(scan, intervals, _min_swing(scan), floor):
            if status == "ok":
                edges += [Edge(r, True, t, hole), Edge(f, False, t, hole)]
        return edges
    raise InputError("method", method, "one of " + ", ".join(METHODS))


@dataclass(frozen=True)
class HoleMeasurement:
    """One hole as measured along one scan.

    Attributes
    ----------
    hole : int
        Index of the hole in the casing.
    nominal_centre, nominal_width : float
        The true centre and width along the scan [m].
    rising, falling : float
        Measured edges [m] (NaN unless ``status == "ok"``).
    threshold : float
        Threshold used [V].
    status : str
        ``"ok"``; ``"missed"`` (the signal never crosses the threshold over the hole); ``"merged"`` (the
        crossing pair spans more than this hole: the web to a neighbour did not show).
    saturated : bool
        The hole's peak reached the output's rail.

    Examples
    --------
    >>> h = HoleMeasurement(0, 0.0, 1.0, -0.6, 0.6, 7.5, "ok", True)
    >>> round(h.width, 6), round(h.width_error, 6), h.centre_error
    (1.2, 0.2, 0.0)
    """

    hole: int
    nominal_centre: float
    nominal_width: float
    rising: float
    falling: float
    threshold: float
    status: str
    saturated: bool = False

    @property
    def centre(self):
        """Mean of the two edges [m]."""
        return (self.rising + self.falling) / 2 if self.status == "ok" else math.nan

    @property
    def width(self):
        """Falling edge minus rising edge [m]."""
        return self.falling - self.rising if self.status == "ok" else math.nan

    @property
    def centre_error(self):
        """Measured minus true centre [m]."""
        return self.centre - self.nominal_centre

    @property
    def width_error(self):
        """Measured minus true width [m]."""
        return self.width - self.nominal_width

    def to_dict(self):
        """``hole``, ``status``, ``saturated``, ``nominal_centre_in``, ``nominal_width_in``, ``centre_in``,
        ``width_in``, ``centre_error_in``, ``width_error_in``, ``rising_in``, ``falling_in`` (``None``
        unless ``status == "ok"``) and ``threshold_v``."""
        return {"hole": self.hole, "status": self.status, "saturated": self.saturated,
                "nominal_centre_in": self.nominal_centre / _IN, "nominal_width_in": self.nominal_width / _IN,
                "centre_in": self.centre / _IN, "width_in": self.width / _IN,
                "centre_error_in": self.centre_error / _IN, "width_error_in": self.width_error / _IN,
                "rising_in": self.rising / _IN, "falling_in": self.falling / _IN, "threshold_v": self.threshold}


@dataclass(frozen=True)
class Separation:
    """Two neighbouring holes along one scan.

    Attributes
    ----------
    holes : tuple of int
        The two holes, in scan order.
    gap, nominal_gap : float
        Web between them, falling edge of the first to rising edge of the second, measured and true [m]:
        Table 7.1's "separation".
    pitch, nominal_pitch : float
        Centre to centre, measured and true [m].

    Examples
    --------
    >>> s = Separation((0, 1), 0.004, 0.015, 0.051, 0.051)
    >>> round(s.gap_error, 6), s.pitch_error
    (-0.011, 0.0)
    """

    holes: tuple
    gap: float
    nominal_gap: float
    pitch: float
    nominal_pitch: float

    @property
    def gap_error(self):
        """Measured minus true gap [m]."""
        return self.gap - self.nominal_gap

    @property
    def pitch_error(self):
        """Measured minus true pitch [m]."""
        return self.pitch - self.nominal_pitch

    def to_dict(self):
        """``holes``, ``gap_in``, ``nominal_gap_in``, ``gap_error_in``, ``pitch_in``, ``nominal_pitch_in``,
        ``pitch_error_in``."""
        return {"holes": list(self.holes), "gap_in": self.gap / _IN, "nominal_gap_in": self.nominal_gap / _IN,
                "gap_error_in": self.gap_error / _IN, "pitch_in": self.pitch / _IN,
                "nominal_pitch_in": self.nominal_pitch / _IN, "pitch_error_in": self.pitch_error / _IN}


HOLE_COLUMNS = [
    ("hole", "hole", str),
    ("centre [in]", "centre_in", fixed(5)),
    ("width [in]", "width_in", fixed(5)),
    ("centre err [in]", "centre_error_in", fixed(5)),
    ("width err [in]", "width_error_in", fixed(5)),
    ("threshold [V]", "threshold_v", fixed(2)),
    ("status", "status_text", str),
]

SEPARATION_COLUMNS = [
    ("holes", "holes_text", str),
    ("web [in]", "gap_in", fixed(5)),
    ("web err [in]", "gap_error_in", fixed(5)),
    ("pitch [in]", "pitch_in", fixed(5)),
    ("pitch err [in]", "pitch_error_in", fixed(5)),
]


@dataclass(frozen=True, eq=False)
class ScanMeasurement(Result):
    """Every hole a scan crosses whole, and the separations of neighbours: one line, one intensity, one
    method.

    Attributes
    ----------
    method : str
        ``half_range`` or ``local_swing`` (``local_swing_autorange`` in a study).
    axis : str
    at : float
        The line's other coordinate [m].
    intensity : float
    gain : float
        The circuit's gain [V].
    holes : tuple of HoleMeasurement
    separations : tuple of Separation
    line : int or None
        The line's index in a study.
    scan : Scan or None
        The scan measured (for :meth:`figures`).

    ``status`` is ``"ok"`` when every hole was found, ``"lost"`` when one was missed or merged.

    Examples
    --------
    >>> from axislab.locate import Casing, Phototransistor, Sensor, scan, INCH
    >>> s = scan(Casing.thesis(), Sensor(), Phototransistor(), "x", -0.05 * INCH, 0.17 * INCH,
    ...          0.0005 * INCH, seed=0)
    >>> m = measure_holes(s)
    >>> [round(h.width / INCH, 4) for h in m.holes], [round(g.gap / INCH, 4) for g in m.separations]
    ([0.042, 0.0421, 0.042], [0.009, 0.009])
    >>> m.hole(1).status
    'ok'
    """

    method: str
    axis: str
    at: float
    intensity: float
    gain: float
    holes: tuple
    separations: tuple = field(default=())
    line: int | None = None
    scan: object = None

    @property
    def name(self):
        """``"line-0-x-I1.2-half_range"`` (``"x-I1.2-half_range"`` outside a study)."""
        where = f"line-{self.line}-{self.axis}" if self.line is not None else self.axis
        return f"{where}-I{self.intensity:g}-{self.method}"

    @property
    def status(self):
        """``"ok"`` when every hole was found, ``"lost"`` when one was missed or merged."""
        return "ok" if all(h.status == "ok" for h in self.holes) else "lost"

    def to_dict(self):
        """``name``, ``status``, ``line``, ``axis``, ``at_in``, ``intensity``, ``method``, ``gain_v``,
        ``holes`` (each :meth:`HoleMeasurement.to_dict`) and ``separations`` (each
        :meth:`Separation.to_dict`)."""
        return {"name": self.name, "status": self.status, "line": self.line, "axis": self.axis,
                "at_in": self.at / _IN, "intensity": self.intensity, "method": self.method, "gain_v": self.gain,
                "holes": [h.to_dict() for h in self.holes], "separations": [sp.to_dict() for sp in self.separations]}

    def table(self):
        """A line naming the scan, one row per hole and one per web."""
        other = "z" if self.axis == "x" else "x"
        rows = []
        for h in self.holes:
            d = h.to_dict()
            d["status_text"] = h.status + (" (saturated)" if h.saturated and h.status == "ok" else "")
            rows.append(d)
        text = [f"{self.method}, I = {self.intensity:g}, {self.axis} scan at {other} = {self.at / _IN:.4f} in, "
                f"gain {self.gain:.3g} V: {self.status}", text_table(rows, HOLE_COLUMNS, left=1)]
        if self.separations:
            seps = [{**sp.to_dict(), "holes_text": "-".join(map(str, sp.holes))} for sp in self.separations]
            text.append(text_table(seps, SEPARATION_COLUMNS, left=1))
        return "\n".join(text)

    def figures(self):
        """``{"signal": Figure}``: the scan with this method's thresholds (none without a scan)."""
        if self.scan is None:
            return {}
        return {"signal": self.scan.figures(measurements=[self])["signal"]}

    def hole(self, index):
        """The measurement of the casing's hole ``index``."""
        for h in self.holes:
            if h.hole == index:
                return h
        raise InputError("hole", index, "a hole the scan crosses: " + ", ".join(str(h.hole) for h in self.holes))


def measure_holes(scan, method="half_range", *, casing=..., threshold=None, hysteresis=None, floor="scan"):
    """Measure each hole the scan crosses whole: edges, centre, width; and each neighbouring pair's gap
    and pitch, against the casing's true dimensions.

    Parameters
    ----------
    scan : Scan
    method : {"half_range", "local_swing"}
        See :func:`find_edges`.
    casing : Casing, optional
        The true casing; default the scan's own.
    threshold, hysteresis : float, optional
    floor : {"scan", "window"}
        See :func:`find_edges`.

    Returns
    -------
    ScanMeasurement

    Examples
    --------
    >>> from axislab.locate import Casing, Phototransistor, Sensor, scan, INCH
    >>> s = scan(Casing.thesis(), Sensor(), Phototransistor(gain=10.0, noise=0.0), "z", -0.1 * INCH,
    ...          0.3 * INCH, 0.001 * INCH, at=0.0)
    >>> m = measure_holes(s, "local_swing")
    >>> [(h.hole, round(h.width_error / INCH, 5), round(h.centre_error / INCH, 5)) for h in m.holes]
    [(0, 0.0, 0.0)]
    """
    _check_scan(scan)
    _method(method)
    _floor(floor)
    casing = scan.casing if casing is ... else casing
    if casing is None:
        raise InputError("casing", None, "the true casing, to compare the measurement with")
    check_casing(casing)
    whole = set(_check_line(casing, scan.sensor, scan.axis, scan.position[0], scan.position[-1], scan.at))
    nominal = _nominal(scan, casing)
    y, top = scan.brightness, 0.995 * scan.circuit.saturation
    x = scan.position

    def peak(lo, hi):
        inside = (x >= lo) & (x <= hi)
        return bool(inside.any() and y[inside].max() >= top)

    found = {}
    if method == "local_swing":
        if threshold is not None:
            raise InputError("threshold", threshold, "no value: local_swing sets its own thresholds")
        for hole, r, f, t, status in _local_swing(scan, nominal, _min_swing(scan), floor):
            found[hole] = (r, f, t, status)
    elif method == "half_range":
        edges = find_edges(scan, method, threshold=threshold, hysteresis=hysteresis)
        pairs = [(a.position, b.position, a.threshold) for a, b in zip(edges, edges[1:])
                 if a.rising and not b.rising]
        t = edges[0].threshold if edges else (scan.circuit.half_range if threshold is None else threshold)
        centres = [(lo + hi) / 2 for _, lo, hi in nominal]
        for hole, lo, hi in nominal:
            c = (lo + hi) / 2
            hits = [p for p in pairs if p[0] < c < p[1]]
            if not hits:
                found[hole] = (math.nan, math.nan, t, "missed")
            elif sum(hits[0][0] < cc < hits[0][1] for cc in centres) > 1:
                found[hole] = (math.nan, math.nan, t, "merged")
            else:
                found[hole] = (hits[0][0], hits[0][1], t, "ok")
    else:
        raise InputError("method", method, "one of " + ", ".join(METHODS))

    holes = []
    for hole, lo, hi in nominal:
        if hole not in whole:
            continue
        r, f, t, status = found[hole]
        holes.append(HoleMeasurement(hole, (lo + hi) / 2, hi - lo, r, f, t, status, peak(lo, hi)))
    seps = []
    for a, b in zip(holes, holes[1:]):
        if a.status == "ok" and b.status == "ok":
            seps.append(Separation((a.hole, b.hole), b.rising - a.falling,
                                   (b.nominal_centre - b.nominal_width / 2) - (a.nominal_centre + a.nominal_width / 2),
                                   b.centre - a.centre, b.nominal_centre - a.nominal_centre))
    return ScanMeasurement(method, scan.axis, scan.at, scan.intensity, scan.circuit.gain, tuple(holes), tuple(seps),
                           scan=scan)
