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
MAX_LISTED = 1000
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
    programmed : float or None
        The feed the program asked for [mm/min] where the path runs the block at another (``max_feed``
        clamped it, or the move is shorter than one master period's feed step); None where it is ``feed``.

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
    programmed: float | None = None

    def __str__(self):
        k = self.blu_per_mm
        feed = f"F{self.feed:.6g}" if self.programmed is None else f"F{self.programmed:.6g} (run at {self.feed:.6g})"
        if self.code in ("G4", "M0", "M1", "M60") and not self.feed:
            feed = "(a stop)"
        if self.kind == "speed":
            return (f"line {self.line}: {self.code} {feed} needs {self.asked / k * 60:.6g} mm/min of axis "
                    f"{self.axis}, beyond its top speed of {self.limit / k * 60:.6g} mm/min")
        where = {"arc acceleration": "on the arc", "corner acceleration": "where its velocity takes over from the last move's (within one master period)",
                 "stop acceleration": "to stop at its end (within one master period)"}[self.kind]
        return (f"line {self.line}: {self.code} {feed} needs {self.asked / k:.6g} mm/s² of axis "
                f"{self.axis} {where}, beyond the {self.limit / k:.6g} mm/s² its current limit gives")

    def to_dict(self):
        """The warning as a JSON-ready dict (``asked`` and ``limit`` in BLU/s or BLU/s²)."""
        unit = "blu_s" if self.kind == "speed" else "blu_s2"
        return {"line": self.line, "code": self.code, "axis": self.axis, "kind": self.kind,
                f"asked_{unit}": self.asked, f"limit_{unit}": self.limit, "text": str(self)}


def _peak_abs_cos(lo, hi):
    """``max |cos θ|`` for θ in ``[lo, hi]``, element by element."""
    ends = np.maximum(np.abs(np.cos(lo)), np.abs(np.cos(hi)))
    return np.where(np.floor(hi / np.pi) >= np.ceil(lo / np.pi), 1.0, ends)


def _geometry(moves):
    """Per move: unit tangents at the start and the end ``(N, 3)``, and for arcs the largest share of the
    feed on each program axis over the sweep, the largest share of ``v²/r`` on each, the in-plane share
    of the feed and the radius (zeros for lines)."""
    n = len(moves)
    S = np.array([m.start for m in moves], float).reshape(n, 3)
    E = np.array([m.end for m in moves], float).reshape(n, 3)
    L = np.array([m.length if m.kind != "dwell" else 0.0 for m in moves])
    still = L <= _SAME
    with np.errstate(invalid="ignore", divide="ignore"):
        T0 = np.where(still[:, None], 0.0, (E - S) / np.where(still, 1.0, L)[:, None])
    T1 = T0.copy()
    peak_speed, peak_normal = np.abs(T0), np.zeros((n, 3))
    plane, radius = np.zeros(n), np.ones(n)
    arcs = np.array([i for i, m in enumerate(moves) if m.kind == "arc" and not still[i]], int)
    if len(arcs):
        ax = np.array([PLANES[moves[i].plane] for i in arcs])            # (first, second, normal) per arc
        C = np.array([moves[i].centre for i in arcs], float)
        sweep = np.array([moves[i].sweep for i in arcs])
        rows = np.arange(len(arcs))
        a, b, nn = ax[:, 0], ax[:, 1], ax[:, 2]
        s, e = S[arcs], E[arcs]
        th0 = np.arctan2(s[rows, b] - C[rows, b], s[rows, a] - C[rows, a])
        th1 = np.arctan2(e[rows, b] - C[rows, b], e[rows, a] - C[rows, a])
        r0 = np.hypot(s[rows, b] - C[rows, b], s[rows, a] - C[rows, a])
        r1 = np.hypot(e[rows, b] - C[rows, b], e[rows, a] - C[rows, a])
        rise = e[rows, nn] - s[rows, nn]
        arc_len = 0.5 * (r0 + r1) * np.abs(sweep)
        for th, T in ((th0, T0), (th1, T1)):
            t = np.zeros((len(arcs), 3))
            t[rows, a] = -np.sin(th) * np.sign(sweep) * arc_len
            t[rows, b] = np.cos(th) * np.sign(sweep) * arc_len
            t[rows, nn] = rise
            T[arcs] = t / np.linalg.norm(t, axis=1)[:, None]
        share = arc_len / L[arcs]                                       # in-plane share of the feed
        lo, hi = np.minimum(th0, th0 + sweep), np.maximum(th0, th0 + sweep)
        # Position (cos θ, sin θ) in (a, b): the tangent's a part goes as sin θ, its b part as cos θ; the
        # normal (towards the centre) the other way round.
        cos_peak, sin_peak = _peak_abs_cos(lo, hi), _peak_abs_cos(lo - np.pi / 2, hi - np.pi / 2)
        ps, pn = np.zeros((len(arcs), 3)), np.zeros((len(arcs), 3))
        ps[rows, a], ps[rows, b], ps[rows, nn] = share * sin_peak, share * cos_peak, np.abs(rise) / L[arcs]
        pn[rows, a], pn[rows, b] = cos_peak, sin_peak
        peak_speed[arcs], peak_normal[arcs] = ps, pn
        plane[arcs], radius[arcs] = share, np.maximum(r0, r1)
    return T0, T1, peak_speed, peak_normal, plane, radius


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
                                      path.leading_rapids, getattr(path, "ignore_axes", ()),
                                      getattr(path, "max_feed", None))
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
    if not moves:
        return ()
    asked_feed = np.array([0.0 if m.kind == "dwell" else (rapid if m.rapid else m.feed * override) for m in moves])
    feed = asked_feed.copy()
    if getattr(path, "max_feed", None) is not None:
        np.minimum(feed, path.max_feed, out=feed)        # the feed the path runs at (clamped_moves counts them)
    if slowed:
        feed = np.array([min(f, slowed.get(m.line, f)) if m.kind == "arc" else f for f, m in zip(feed, moves)])
    # A move shorter than one feed step is covered in one master period, at its length per period: a
    # 25 nm move at F5000 asks nothing like F5000's velocity change of the axes.
    length = np.array([m.length for m in moves])
    feed = np.minimum(feed, length * 60.0 / dt)
    T0, T1, peak_speed, peak_normal, plane, radius = _geometry(moves)
    v = feed[:, None] / 60.0 * k                                   # BLU/s per unit of tangent, (N, n)
    start, end = T0[:, cols] * v, T1[:, cols] * v
    before = np.vstack([np.zeros((1, n)), end[:-1]])             # from rest, then the last move's end
    checks = [  # (rank within a move, kind, asked (N, n), limit (n,))
        (0, "corner acceleration", np.abs(start - before) / dt, amax),
        (1, "speed", peak_speed[:, cols] * v, vmax),
        (2, "arc acceleration", (feed / 60.0 * plane)[:, None] ** 2 / radius[:, None] * peak_normal[:, cols] * k,
         amax),
    ]
    found = []
    for rank, kind, asked, limit in checks:
        for i, j in zip(*np.nonzero(asked > limit * (1 + 1e-9))):
            found.append((int(i), rank, int(j), kind, float(asked[i, j]), float(limit[j])))
    stop = np.abs(end[-1]) / dt                                    # the program's final stop
    for j in np.flatnonzero(stop > amax * (1 + 1e-9)):
        found.append((len(moves) - 1, 3, int(j), "stop acceleration", float(stop[j]), float(amax[j])))
    found.sort(key=lambda x: x[:3])
    out = []
    for i, _, j, kind, asked, limit in found:
        m = moves[i]
        code = (getattr(m, "stop", None) or "G4") if m.kind == "dwell" else m.code
        programmed = None if m.kind == "dwell" or asked_feed[i] == feed[i] else float(asked_feed[i])
        out.append(FeedWarning(m.line, code, names[j], kind, float(feed[i]), asked, limit, float(k[j]), programmed))
    return tuple(out)


def listed(warnings):
    """The warnings as text for a run's ``to_dict()``: the first :data:`MAX_LISTED` (``warning_count``
    says how many there are in all).

    Examples
    --------
    >>> w = FeedWarning(3, "G1", "x", "speed", 9000.0, 150000.0, 133333.3, 1000.0)
    >>> len(listed([w] * (MAX_LISTED + 2))) == MAX_LISTED
    True
    """
    return [str(w) for w in warnings[:MAX_LISTED]]
