"""Feeds a machine cannot make: the blocks of a part program whose feed asks an axis for more speed than
its motor gives, or for more acceleration than its current limit gives (docs/gcode.md).

The check is per move, never per sample, and reads only the program and the axes:

- **speed**: axis ``i`` of a move at feed ``F`` travels at ``F |t_i|``, ``t`` the unit tangent (on an arc
  its largest value over the arc's sweep); its top speed is ``ω_max Ke`` [BLU/s] (Table 4.2's 2000 RPM
  times the encoder gain), ``ω_max Ke / (BLU/mm)`` in mm.
- **acceleration on an arc**: ``v²/r`` towards the centre, axis by axis at its largest over the sweep;
  the axis gives ``α_max = Imax Kt Ke / Je`` [BLU/s²] (Seethaler 1993, eq 3.6) at its current limit.
- **acceleration at a corner**: the master takes a corner at full feed, so the velocity of each axis
  changes from one move's end tangent to the next move's start tangent within one master period Δt:
  ``|Δv_i| / Δt``. A start from rest and a stop (the last move, a dwell, a move the machine does not
  follow because its axes are ignored) count as corners with a standing side.

The state line holds the feed where an axis falls behind, so such a run may still end ``ok``; these
warnings say where, and why, it had to.
"""

import math
from dataclasses import dataclass

import numpy as np

from axislab.contour.gcode import PLANES

#: The most warnings a run's ``to_dict()`` lists one by one; the rest are counted.
MAX_LISTED = 100
_SAME = 1e-9            # mm: a move shorter than this stands still


@dataclass(frozen=True)
class FeedWarning:
    """One block that asks an axis for more than it can give.

    Attributes
    ----------
    line : int
        Program line of the block.
    code : str
        Its motion code (``G1``, ``G2``...).
    axis : str
        The machine axis that cannot follow.
    kind : {"speed", "arc acceleration", "corner acceleration", "stop acceleration"}
        Speed along the move; acceleration on an arc; at the move's start (a corner, or a start from rest,
        turned within one master period); at the end of the program's last move.
    feed : float
        The feed the block asks for [mm/min] (after the override; an arc's after any slowing for the chord
        tolerance).
    asked, limit : float
        What the block needs of the axis and what the axis gives: [BLU/s] for speed, [BLU/s²] for
        acceleration.
    blu_per_mm : float
        The axis's BLU per mm, to state both in mm.

    Examples
    --------
    >>> str(FeedWarning(12, "G1", "x", "speed", 12000.0, 200000.0, 133333.3, 1000.0))
    'line 12: G1 F12000 needs 12000 mm/min of axis x, beyond its top speed of 8000 mm/min'
    """

    line: int
    code: str
    axis: str
    kind: str
    feed: float
    asked: float
    limit: float
    blu_per_mm: float

    def __str__(self):
        k = self.blu_per_mm
        if self.kind == "speed":
            return (f"line {self.line}: {self.code} F{self.feed:.6g} needs {self.asked / k * 60:.6g} mm/min of axis "
                    f"{self.axis}, beyond its top speed of {self.limit / k * 60:.6g} mm/min")
        where = {"arc acceleration": "on the arc", "corner acceleration": "where its velocity takes over from the last move's (within one master period)",
                 "stop acceleration": "to stop at its end (within one master period)"}[self.kind]
        return (f"line {self.line}: {self.code} F{self.feed:.6g} needs {self.asked / k:.6g} mm/s² of axis "
                f"{self.axis} {where}, beyond the {self.limit / k:.6g} mm/s² its current limit gives")

    def to_dict(self):
        """The warning as a JSON-ready dict (``asked`` and ``limit`` in BLU/s or BLU/s²)."""
        unit = "blu_s" if self.kind == "speed" else "blu_s2"
        return {"line": self.line, "code": self.code, "axis": self.axis, "kind": self.kind,
                f"asked_{unit}": self.asked, f"limit_{unit}": self.limit, "text": str(self)}


def _peak_abs_cos(lo, hi):
    """``max |cos θ|`` for θ in ``[lo, hi]``."""
    if math.floor(hi / math.pi) >= math.ceil(lo / math.pi):
        return 1.0
    return max(abs(math.cos(lo)), abs(math.cos(hi)))


def _tangents(m):
    """Unit tangents [3] at the start and the end of move ``m`` (zeros for a move that stands still)."""
    s, e = np.asarray(m.start, float), np.asarray(m.end, float)
    if m.kind == "dwell" or m.length <= _SAME:
        return np.zeros(3), np.zeros(3)
    if m.kind == "line":
        t = (e - s) / m.length
        return t, t
    a, b, n = PLANES[m.plane]
    c = m.centre
    r0, r1 = m._radii()
    sign = math.copysign(1.0, m.sweep)
    out = []
    for p, r in ((s, r0), (e, r1)):
        th = math.atan2(p[b] - c[b], p[a] - c[a])
        t = np.zeros(3)
        t[a], t[b] = -math.sin(th) * sign * r * abs(m.sweep), math.cos(th) * sign * r * abs(m.sweep)
        t[n] = e[n] - s[n]
        out.append(t / np.linalg.norm(t) if np.linalg.norm(t) > 0 else t)
    return out[0], out[1]


def _arc_peaks(m):
    """``(|t_i| max, |normal_i| max)`` per program axis over the sweep of arc ``m``, and ``(v_plane/F, r)``."""
    a, b, n = PLANES[m.plane]
    c, s = m.centre, m.start
    th0 = math.atan2(s[b] - c[b], s[a] - c[a])
    lo, hi = sorted((th0, th0 + m.sweep))
    r = max(m._radii())
    plane = r * abs(m.sweep) / m.length if m.length > 0 else 0.0     # in-plane share of the feed
    # Position (cos θ, sin θ) in (a, b): the tangent's a part goes as sin θ, its b part as cos θ; the
    # normal (towards the centre) the other way round.
    cos_peak, sin_peak = _peak_abs_cos(lo, hi), _peak_abs_cos(lo - math.pi / 2, hi - math.pi / 2)
    speed, normal = np.zeros(3), np.zeros(3)
    speed[a], speed[b], speed[n] = plane * sin_peak, plane * cos_peak, abs(m.end[n] - s[n]) / max(m.length, 1e-300)
    normal[a], normal[b] = cos_peak, sin_peak
    return speed, normal, plane, r


def feed_warnings(path, machine):
    """The :class:`FeedWarning` s of a G-code ``path`` on ``machine``, in program order; ``()`` for a path
    that is not a program.

    Parameters
    ----------
    path : GcodePath
        Its ``blu_per_mm`` relates the program's mm to each axis's BLU.
    machine : Machine
        Each axis's ``max_velocity`` (``ω_max Ke``; no speed check without ``max_speed``) and
        ``max_acceleration``, and the master period.

    Examples
    --------
    >>> from axislab.contour import ServoAxis, design_filter
    >>> from axislab.contour.machine import Machine, MachineAxis
    >>> from axislab.contour.gcode_sample import GcodePath
    >>> sx = ServoAxis(0.2967, 0.9636e-3, 13.6136, 0.047, 636.6198, 10.0, 0.0049, max_speed=2000 * math.pi / 30,
    ...                name="x")
    >>> f = design_filter(sx, zeta=1.0, phase_lag=3e-3, slave_period=0.5e-3)   # the thesis's axis, 133 333 BLU/s
    >>> m = Machine([MachineAxis(sx, f)], master_period=16e-3, slave_period=0.5e-3)
    >>> p = GcodePath("G1 X100 F9000", blu_per_mm=1000, axes=["x"])
    >>> [str(w) for w in feed_warnings(p, m) if w.kind == "speed"]
    ['line 1: G1 F9000 needs 9000 mm/min of axis x, beyond its top speed of 8000 mm/min']
    """
    from axislab.contour.gcode_sample import _plan

    program = getattr(path, "program", None)
    if program is None or not hasattr(path, "axes"):
        return ()
    _, moves, override, rapid = _plan(program, path.axes, path.rapid_feed, path.feed_override,
                                      path.leading_rapids, getattr(path, "ignore_axes", ()))
    n = len(path.axes)
    k = np.broadcast_to(np.asarray(path.blu_per_mm, float), (n,))
    cols = ["xyz".index(a) for a in path.axes]
    names = [a.name for a in machine.axes]
    vmax = np.array([a.servo.max_velocity for a in machine.axes])
    amax = np.array([a.servo.max_acceleration for a in machine.axes])
    dt = machine.master_period
    slowed = {}
    cache = getattr(path, "_cache", {})
    if float(dt) in cache:          # arcs the sampler slowed for the chord tolerance run at the slower feed
        slowed = {line: used for line, _, used in cache[float(dt)].slowed}
    out = []

    def check(m, kind, feed, asked, limit):
        for i in np.flatnonzero(asked > limit * (1 + 1e-9)):
            code = (getattr(m, "stop", None) or "G4") if m.kind == "dwell" else m.code
            out.append(FeedWarning(m.line, code, names[i], kind, feed, float(asked[i]), float(limit[i]),
                                   float(k[i])))

    previous = np.zeros(n)          # axis velocities [BLU/s] at the end of the last move: from rest
    for m in moves:
        if m.kind == "dwell":
            feed = 0.0
        else:
            feed = rapid if m.rapid else m.feed * override
            if m.kind == "arc" and m.line in slowed:
                feed = min(feed, slowed[m.line])
        v = feed / 60.0 * k                                 # BLU/s per mm/s of each axis
        t0, t1 = _tangents(m)
        start, end = t0[cols] * v, t1[cols] * v
        check(m, "corner acceleration", feed, np.abs(start - previous) / dt, amax)
        if m.kind == "arc" and m.length > _SAME:
            speed, normal, plane, r = _arc_peaks(m)
            check(m, "speed", feed, speed[cols] * v, vmax)
            check(m, "arc acceleration", feed, (feed / 60.0 * plane) ** 2 / r * normal[cols] * k, amax)
        else:
            check(m, "speed", feed, np.abs(start), vmax)
        previous = end
    if moves:
        check(moves[-1], "stop acceleration", feed, np.abs(previous) / dt, amax)
    return tuple(out)


def listed(warnings):
    """The warnings as text for a run's ``to_dict()``: at most :data:`MAX_LISTED`, then a count of the rest.

    Examples
    --------
    >>> w = FeedWarning(3, "G1", "x", "speed", 9000.0, 150000.0, 133333.3, 1000.0)
    >>> listed([w] * 102)[-1]
    '... and 2 more'
    """
    text = [str(w) for w in warnings[:MAX_LISTED]]
    if len(warnings) > MAX_LISTED:
        text.append(f"... and {len(warnings) - MAX_LISTED} more")
    return text
