"""Master samples from a part program: the moves of :mod:`axislab.contour.gcode` traversed at the
programmed feed, one sample per master period, in BLU (docs/gcode.md).

Every programmed end point is a master sample: corners are taken as programmed, at full feed, and the
state line and the slave splines deal with the dynamics, as in the thesis. Between end points the samples
are one feed step ``F Δt`` apart along the path (``steps="feed"``, the last step of a move taking the
remainder) or evenly spread so that no step exceeds it (``steps="even"``, the rule of
:class:`~axislab.contour.paths.LinePath`). Arc samples lie on the circle; the straight master segment
between two of them deviates from the arc by its sagitta ``r (1 - cos(Δθ/2))``, which ``chord_tolerance``
bounds: with the master period fixed, a smaller angle per period means a lower feed on that arc.
"""

import math
import os
import warnings
from dataclasses import dataclass, field

import numpy as np

from axislab import _validate as v
from axislab.contour.gcode import PLANES, GcodeError, Program, parse, read
from axislab.contour.paths import MAX_MASTER_SAMPLES, ExplicitPath
from axislab.exceptions import InputError

CHORD_POLICIES = ("slow", "keep", "raise")
STEPS = ("feed", "even")
LEADING = ("position", "sample")
_SNAP = 1e-6    # a remainder below this fraction of a feed step is absorbed into the last full step


class GcodeWarning(UserWarning):
    """An arc traversed slower than programmed so that its chords stay within the tolerance."""


@dataclass(frozen=True, eq=False)
class GcodeSamples:
    """Master samples of a program.

    Attributes
    ----------
    positions : ndarray
        ``(n, len(axes))`` [BLU], one row per master period.
    times : ndarray
        ``(n,)`` [s]: ``k Δt``.
    lines : ndarray
        ``(n,)`` int: the program line of the move each sample ends on (sample 0: the first move's).
    axes : tuple of str
    max_sagitta : float
        Largest deviation of a master segment from its arc [mm] (0 without arcs).
    slowed : tuple of (line, programmed feed, feed used)
        Arcs traversed slower than programmed to keep the chord tolerance [mm/min].
    length : float
        Programmed length of the sampled moves [mm].
    slowed_time : float
        Time [s] the arcs in ``slowed`` take beyond their programmed feed.
    """

    positions: np.ndarray
    times: np.ndarray
    lines: np.ndarray
    axes: tuple
    max_sagitta: float
    slowed: tuple
    length: float
    slowed_time: float = 0.0


def _axes(axes):
    if isinstance(axes, str):
        axes = (axes,)
    try:
        names = tuple(str(a).lower() for a in axes)
    except TypeError:
        raise InputError("axes", axes, "a sequence of axis names from x y z") from None
    if not names or len(set(names)) != len(names) or not set(names) <= {"x", "y", "z"}:
        raise InputError("axes", axes, "distinct axis names from x y z, e.g. ('x', 'y')")
    return names


def _ignored(ignore_axes, axes):
    """``ignore_axes`` as lower-case names of program axes the machine does not have."""
    if isinstance(ignore_axes, str):
        ignore_axes = (ignore_axes,)
    try:
        names = tuple(str(a).lower() for a in ignore_axes)
    except TypeError:
        raise InputError("ignore_axes", ignore_axes, "a list of program axes from X Y Z, e.g. ['Z']") from None
    if len(set(names)) != len(names) or not set(names) <= {"x", "y", "z"}:
        raise InputError("ignore_axes", ignore_axes, "distinct program axes from X Y Z, e.g. ['Z']")
    both = sorted(set(names) & set(axes))
    if both:
        raise InputError("ignore_axes", ignore_axes, f"axes the machine does not follow ({' '.join(both).upper()} "
                         f"is one of its axes {' '.join(axes)})")
    return names


def _factors(key, blu_per_mm, axes):
    """BLU per mm: one number for every axis, or a tuple of one per axis in ``axes`` order."""
    if isinstance(blu_per_mm, (list, tuple, np.ndarray)):
        if len(blu_per_mm) != len(axes):
            raise InputError(key, blu_per_mm, f"one number, or {len(axes)} (one per axis {' '.join(axes)})")
        return np.array([v.positive(f"{key}[{i}]", k) for i, k in enumerate(blu_per_mm)])
    return v.positive(key, blu_per_mm)


def _moved(m):
    """The indices (0 1 2 for X Y Z) of the axes move ``m`` moves."""
    moved = {i for i in range(3) if abs(m.end[i] - m.start[i]) > 1e-9}
    if m.kind == "arc":
        moved |= set(PLANES[m.plane][:2])
    return moved


def ignored_motion(moves, ignore_axes):
    """``(length [mm], moves)``: how far ``moves`` travel in the ``ignore_axes`` (the length of their path
    projected onto those axes) and how many of them move there at all.

    Examples
    --------
    >>> from axislab.contour.gcode import parse
    >>> ignored_motion(parse("G1 Z-2 F100\\nX10\\nG0 Z5").moves, ("z",))          # down 2, then up 7
    (9.0, 2)
    """
    idx = ["xyz".index(a) for a in ignore_axes]
    total, count = 0.0, 0
    for m in moves:
        if not idx or not _moved(m) & set(idx):
            continue
        if m.kind == "arc" and set(PLANES[m.plane][:2]) & set(idx):
            # The projection of an arc is not an arc: measure it as a fine polyline (1024 chords a turn,
            # relative error below 1e-5).
            n = min(1_000_000, max(64, math.ceil(abs(m.sweep) / (2 * math.pi) * 1024)))
            p = m.points(np.linspace(0.0, 1.0, n + 1))[:, idx]
            d = float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))
        else:
            d = math.dist([m.start[i] for i in idx], [m.end[i] for i in idx])
        if d > 1e-9:
            total += d
            count += 1
    return total, count


def clamped_moves(moves, max_feed, *, rapid_feed=None, feed_override=1.0):
    """How many of ``moves`` ask a feed above ``max_feed`` [mm/min] (0 without a limit); a rapid asks
    ``rapid_feed``.

    Examples
    --------
    >>> from axislab.contour.gcode import parse
    >>> clamped_moves(parse("G1 X1 F9000\\nX2 F600\\nG0 X0").moves, 8000, rapid_feed=10000)
    2
    """
    if max_feed is None:
        return 0
    asked = [rapid_feed if m.rapid else m.feed * feed_override for m in moves if m.kind != "dwell"]
    return sum(1 for f in asked if f is not None and f > max_feed)


def _choice(key, value, choices):
    if value not in choices:
        raise InputError(key, value, "one of " + ", ".join(repr(c) for c in choices))
    return value


def _plan(program, axes, rapid_feed, feed_override, leading_rapids, ignore_axes=(), max_feed=None):
    """Start point, the moves to sample, and the rapid feed [mm/min]; checks what needs no period.

    A move in an axis neither in ``axes`` nor in ``ignore_axes`` is an error; the ignored axes are
    projected out when the sampled positions keep the columns of ``axes`` only."""
    if not isinstance(program, Program):
        raise InputError("program", program, "a Program from axislab.contour.gcode.parse")
    _choice("leading_rapids", leading_rapids, LEADING)
    override = v.positive("feed_override", feed_override)
    moves, start = list(program.moves), program.start
    if leading_rapids == "position":
        lead = 0
        while lead < len(moves) and moves[lead].rapid:
            lead += 1
        if lead:
            start, moves = moves[lead - 1].end, moves[lead:]
    used = sorted({"xyz".index(a) for a in axes} | {"xyz".index(a) for a in ignore_axes})
    if len(used) < 3 and moves:
        # Which moves leave the machine's axes, all at once (an arc turns in both axes of its plane).
        delta = np.abs(np.array([m.end for m in moves], float) - np.array([m.start for m in moves], float))
        moved = delta > 1e-9
        for i in [i for i, m in enumerate(moves) if m.kind == "arc"]:
            moved[i, list(PLANES[moves[i].plane][:2])] = True
        moved[:, used] = False
        bad = np.flatnonzero(moved.any(axis=1))
        if len(bad):
            m = moves[bad[0]]
            off = ["XYZ"[i] for i in np.flatnonzero(moved[bad[0]])]
            listed = ", ".join(f'"{a}"' for a in off)
            raise GcodeError(program.source, m.line, m.column, m.code, f"moves {' '.join(off)}",
                             f"moves in the axes {' '.join(axes)} only (give axes with every axis it moves, or "
                             f"ignore_axes = [{listed}] to run it with that motion projected out)")
    feeds = [m.feed * override for m in moves if not m.rapid and m.kind != "dwell"]
    if rapid_feed is not None:
        rapid = v.positive("rapid_feed", rapid_feed)
    elif max_feed is not None:
        rapid = v.positive("max_feed", max_feed)      # a controller's rapids run at its top speed
    elif feeds:
        rapid = max(feeds)
    else:
        rapid = None
        first = next((m for m in moves if m.rapid), None)
        if first is not None:
            raise GcodeError(program.source, first.line, first.column, "G0", "rapid without a feed",
                             "a rapid_feed or max_feed [mm/min], or a G1 G2 or G3 move with an F word to take "
                             "it from")
    return start, moves, override, rapid


_KINDS = {"line": 0, "arc": 1, "dwell": 2}
_LINE, _ARC, _DWELL = 0, 1, 2


def _dwell_code(m):
    return getattr(m, "stop", None) or "G4"


def _table(moves, rapid, override):
    """The moves as columns: kind, start, end, feed [mm/min], arc centre/plane/sweep, dwell seconds."""
    n = len(moves)
    kind = np.array([_KINDS[m.kind] for m in moves], dtype=np.int8).reshape(n)
    start = np.array([m.start for m in moves], float).reshape(n, 3)
    end = np.array([m.end for m in moves], float).reshape(n, 3)
    feed = np.array([rapid if m.rapid else (m.feed * override if m.kind != "dwell" else 0.0) for m in moves],
                    float).reshape(n)
    arcs = np.flatnonzero(kind == _ARC)
    centre = np.zeros((n, 3))
    plane = np.zeros((n, 3), dtype=np.intp)
    sweep = np.zeros(n)
    for i in arcs:
        m = moves[i]
        centre[i], plane[i], sweep[i] = m.centre, PLANES[m.plane], m.sweep
    seconds = np.array([float(getattr(m, "seconds", 0.0) or 0.0) if m.kind == "dwell" else 0.0 for m in moves],
                       float).reshape(n)
    return kind, start, end, feed, arcs, centre, plane, sweep, seconds


def _lengths(kind, start, end, arcs, centre, plane, sweep):
    """Path length of each move [mm] (an arc at its mean radius, as :attr:`GcodeMove.length`), and the
    start and end radii of the arcs."""
    length = np.sqrt(np.sum((end - start) ** 2, axis=1))
    length[kind == _DWELL] = 0.0
    r0 = r1 = np.zeros(0)
    if len(arcs):
        a, b, n = plane[arcs, 0], plane[arcs, 1], plane[arcs, 2]
        ca, cb = centre[arcs, a], centre[arcs, b]
        r0 = np.hypot(start[arcs, a] - ca, start[arcs, b] - cb)
        r1 = np.hypot(end[arcs, a] - ca, end[arcs, b] - cb)
        length[arcs] = np.hypot(0.5 * (r0 + r1) * np.abs(sweep[arcs]), end[arcs, n] - start[arcs, n])
    return length, r0, r1


def _counts(q, kind, seconds, dt, steps):
    """Samples after the start of each move (float, not yet checked against the budget): ``q`` feed steps
    rounded to whole samples (``steps="even"``: ``ceil(q)``, equal steps; ``"feed"``: ``q`` rounded when it is
    within ``_SNAP`` of a whole number, else ``ceil(q)``, the last step short), and for a dwell its rest periods plus the two repeated samples the
    slave splines need on either side (see :func:`sample`)."""
    with np.errstate(invalid="ignore", over="ignore"):
        if steps == "even":
            n = np.maximum(1.0, np.ceil(q - 1e-9))
        else:
            n = np.rint(q)
            far = (n < 1) | (np.abs(q - n) > _SNAP)
            n[far] = np.ceil(q[far])
        dwell = kind == _DWELL
        n[dwell] = np.maximum(1.0, np.ceil(seconds[dwell] / dt - 1e-9)) + DWELL_SIDE_SAMPLES
    return n


def _check_budget(program, moves, n):
    """Refuse, before anything is allocated, a program whose sampling needs more than
    :data:`~axislab.contour.paths.MAX_MASTER_SAMPLES`, naming its largest block."""
    total = float(np.sum(n)) + 1
    if np.all(np.isfinite(n)) and total <= MAX_MASTER_SAMPLES:
        return
    bad = np.where(np.isfinite(n), n, np.inf)
    i = int(np.argmax(bad))
    m = moves[i]
    code = _dwell_code(m) if m.kind == "dwell" else m.code
    raise GcodeError(program.source, m.line, m.column, code,
                     f"{bad[i]:.4g} master samples for this block ({total:.4g} for the program)",
                     f"a program of at most {MAX_MASTER_SAMPLES:,} master samples "
                     "(axislab.contour.paths.MAX_MASTER_SAMPLES): a higher feed, a shorter dwell, a longer "
                     "master_period or a shorter program")


#: Slowed arcs that warn one by one; the rest of a program's slowed arcs warn once, together.
WARNED_ARCS = 10

#: Samples a dwell or a stop adds beyond its rest periods: the slave's position splines (eq 3.9 and
#: appendix 2) span four master samples, so the reference is at rest over a period only when the samples
#: on both sides of it are the stop point as well.
DWELL_SIDE_SAMPLES = 2


def sample(program, *, master_period, blu_per_mm, chord_tolerance=0.001, rapid_feed=None, axes=("x", "y"),
           feed_override=1.0, chord_policy="slow", steps="feed", leading_rapids="position", ignore_axes=(),
           max_feed=None):
    """Master samples of ``program``: positions in BLU every master period at the programmed feed.

    Parameters
    ----------
    program : Program
    master_period : float
        Δt [s].
    blu_per_mm : float or sequence of float
        BLU (encoder counts) per mm of travel: one number for every axis, or one per axis of ``axes``.
    chord_tolerance : float
        Largest sagitta of a master segment on an arc [mm].
    rapid_feed : float or None
        Feed of G0 moves [mm/min]; default ``max_feed`` if given, else the fastest feed of the program's
        G1/G2/G3 moves.
    axes : sequence of {"x", "y", "z"}
        Program axes, in the machine's axis order. A move in any other axis is an error, unless the axis
        is in ``ignore_axes``.
    feed_override : float
        Factor on every programmed F (not on an explicit ``rapid_feed``).
    chord_policy : {"slow", "keep", "raise"}
        When one feed step on an arc would exceed the tolerance: lower the feed on that arc until it
        does not, with a :class:`GcodeWarning` (``"slow"``; one for each of the first
        :data:`WARNED_ARCS` such arcs, then one for all the others); keep the feed and report the sagitta in
        ``max_sagitta`` (``"keep"``); or raise a :class:`~axislab.contour.gcode.GcodeError` (``"raise"``).
    steps : {"feed", "even"}
        Feed steps with a short last step per move, or equal steps no longer than a feed step.
    leading_rapids : {"position", "sample"}
        G0 moves before the first feed move place the start point (the machine is there at rest, as
        a :class:`~axislab.contour.paths.CornerPath` starts at ``start``), or are sampled.
    ignore_axes : sequence of {"x", "y", "z"}
        Program axes the machine does not have: their motion is projected out (a plunge in Z on an XY
        machine is a pause as long as the plunge), and :func:`ignored_motion` says how much.
    max_feed : float or None
        The machine's top path speed [mm/min]: every feed above it (after the override, rapids
        included) is traversed at it, as a controller clamps a programmed feed to its maximum velocity
        (LinuxCNC's ``[TRAJ] MAX_LINEAR_VELOCITY``); :func:`clamped_moves` counts them. None: no limit.

    Returns
    -------
    GcodeSamples

    Raises
    ------
    GcodeError
        A block whose sampling would exceed :data:`~axislab.contour.paths.MAX_MASTER_SAMPLES` (a feed
        too low for its length, a dwell too long) or a program that does in all, named with the samples
        they need, before anything is allocated; an arc beyond the chord tolerance with
        ``chord_policy="raise"``.

    Notes
    -----
    A dwell (``G4 P``) or a stop (``M0``, ``M1``, ``M60``, a dwell of 0 s) holds the point. The master
    reaches it, stays there for ``max(1, ceil(seconds / Δt))`` master periods of rest, and leaves; the
    slave splines through the samples (eq 3.9, appendix 2) take their shape from four neighbouring
    samples, so the point is repeated :data:`DWELL_SIDE_SAMPLES` more times for the slave reference to be
    at rest (position constant, velocity zero) over every rest period: a dwell of ``s`` seconds adds
    ``max(1, ceil(s / Δt)) + 2`` samples, and a stop comes to rest for one master period.

    The moves are sampled all at once (the fractions of every move from one ``repeat``/``cumsum``), so
    a program of 100 000 blocks samples in a fraction of a second; the samples are those of sampling
    each move on its own.

    Examples
    --------
    >>> from axislab.contour.gcode import parse
    >>> s = sample(parse("G0 X2 Y2\\nG1 X6 Y6 F5303.300858899"), master_period=0.016, blu_per_mm=533)
    >>> (s.positions / 533).round(9).tolist()
    [[2.0, 2.0], [3.0, 3.0], [4.0, 4.0], [5.0, 5.0], [6.0, 6.0]]
    >>> s.times.tolist(), s.lines.tolist()
    ([0.0, 0.016, 0.032, 0.048, 0.064], [2, 2, 2, 2, 2])
    """
    dt = v.positive("master_period", master_period)
    names = _axes(axes)
    k = _factors("blu_per_mm", blu_per_mm, names)
    tol = v.positive("chord_tolerance", chord_tolerance)
    _choice("chord_policy", chord_policy, CHORD_POLICIES)
    _choice("steps", steps, STEPS)
    start, moves, override, rapid = _plan(program, names, rapid_feed, feed_override, leading_rapids,
                                          _ignored(ignore_axes, names), max_feed)
    kind, s0, e0, feed, arcs, centre, plane, sweep, seconds = _table(moves, rapid, override)
    if max_feed is not None:
        np.minimum(feed, v.positive("max_feed", max_feed), out=feed)
    length, r0, r1 = _lengths(kind, s0, e0, arcs, centre, plane, sweep)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        q = length / (feed / 60.0 * dt)          # feed steps in each move
    q[kind == _DWELL] = 0.0
    slowed, sag_max, slowed_time = [], 0.0, 0.0
    if len(arcs):
        r = np.maximum(r0, r1)
        with np.errstate(invalid="ignore"):
            limit = np.where(tol < r, 2 * np.arccos(1 - tol / np.where(tol < r, r, 1.0)), math.pi)
        turn = np.abs(sweep[arcs])
        over = np.flatnonzero(turn / q[arcs] > limit * (1 + 1e-12))
        if len(over) and chord_policy != "keep":
            i = arcs[over]
            f, qi, lim, tu = feed[i], q[i], limit[over], turn[over]
            sag = r[over] * (1 - np.cos(tu / qi / 2))
            used = f * qi * lim / tu           # the feed at which one step is the tolerance's chord
            if chord_policy == "raise":
                m = moves[i[0]]
                raise GcodeError(program.source, m.line, m.column, m.code,
                                 f"sagitta {sag[0]:.3g} mm per master period at F{f[0]:.6g}",
                                 f"a sagitta <= chord_tolerance = {tol:g} mm: F <= {used[0]:.6g} mm/min "
                                 f"at this radius, or chord_policy='slow' or 'keep'")
            q[i] = tu / lim
            slowed = [(moves[j].line, fj, uj) for j, fj, uj in zip(i.tolist(), f.tolist(), used.tolist())]
            slowed_time = float(np.sum(length[i] * 60.0 * (1.0 / used - 1.0 / f)))
            for j, k_ in enumerate(i[:WARNED_ARCS].tolist()):
                m = moves[k_]
                warnings.warn(GcodeWarning(
                    f"{program.source}:{m.line}:{m.column}: {m.code} slowed from F{f[j]:.6g} to "
                    f"F{used[j]:.6g} mm/min to keep its chords within {tol:g} mm (sagitta {sag[j]:.3g} mm)"),
                    stacklevel=2)
            if len(i) > WARNED_ARCS:
                rest = [moves[k_].line for k_ in i[WARNED_ARCS:].tolist()]
                warnings.warn(GcodeWarning(
                    f"{program.source}: {len(rest)} more arcs slowed to keep their chords within {tol:g} mm "
                    f"(lines {rest[0]} to {rest[-1]}; every one is in the samples' slowed)"), stacklevel=2)
    n = _counts(q, kind, seconds, dt, steps)
    _check_budget(program, moves, n)
    n = n.astype(np.int64)
    total = int(n.sum())
    move = np.repeat(np.arange(len(moves)), n)     # the move of each sample after the start
    first = np.cumsum(n) - n                      # each move's first sample
    has = n > 0                                   # a move of no length (and no dwell) adds no sample
    last = (first + n - 1)[has]
    j = np.arange(1, total + 1, dtype=float) - np.repeat(first, n)
    u = j / (n if steps == "even" else np.where(kind == _DWELL, 1.0, q))[move]
    u[last] = 1.0
    p = np.empty((total, 3))
    lines_ = np.flatnonzero(kind[move] == _LINE)
    mi = move[lines_]
    p[lines_] = s0[mi] + u[lines_, None] * (e0 - s0)[mi]
    on_arc = np.flatnonzero(kind[move] == _ARC)
    if len(on_arc):
        which = np.full(len(moves), -1)
        which[arcs] = np.arange(len(arcs))
        mi, ai, ui = move[on_arc], which[move[on_arc]], u[on_arc]
        a, b, nn = plane[mi, 0], plane[mi, 1], plane[mi, 2]
        ca, cb = centre[mi, a], centre[mi, b]
        theta0 = np.arctan2(s0[arcs, plane[arcs, 1]] - centre[arcs, plane[arcs, 1]],
                            s0[arcs, plane[arcs, 0]] - centre[arcs, plane[arcs, 0]])
        theta = theta0[ai] + ui * sweep[mi]
        rr = r0[ai] + ui * (r1 - r0)[ai]
        p[on_arc, a] = ca + rr * np.cos(theta)
        p[on_arc, b] = cb + rr * np.sin(theta)
        p[on_arc, nn] = s0[mi, nn] + ui * (e0[mi, nn] - s0[mi, nn])
        du = u.copy()
        du[1:] -= u[:-1]
        du[first[has]] = u[first[has]]
        sag = np.maximum(r0, r1)[ai] * (1 - np.cos(du[on_arc] * np.abs(sweep[mi]) / 2))
        sag_max = float(np.max(sag))
    held = np.flatnonzero(kind[move] == _DWELL)
    p[held] = e0[move[held]]
    p[last] = e0[has]
    cols = ["xyz".index(a) for a in names]
    positions = np.empty((total + 1, len(cols)))
    positions[0] = np.asarray(start, float)[cols]
    positions[1:] = p[:, cols]
    positions *= k
    lines = np.empty(total + 1, dtype=int)
    lines[0] = moves[0].line if moves else 0
    lines[1:] = np.array([m.line for m in moves], dtype=int)[move] if moves else []
    return GcodeSamples(positions, np.arange(total + 1) * dt, lines, names, sag_max, tuple(slowed),
                        float(sum(length.tolist())), slowed_time)


@dataclass(frozen=True)
class GcodePath:
    """A part program as a path for :class:`~axislab.contour.machine.Machine`.

    Parameters
    ----------
    program : Program or str
        A parsed program, or G-code text (parsed with source ``"<program>"``).
    blu_per_mm : float or tuple of float
        BLU per mm: one number for every axis, or one per axis of ``axes``.
    axes, chord_tolerance, rapid_feed, feed_override, chord_policy, steps, leading_rapids, ignore_axes, max_feed
        As in :func:`sample`.
    name : str
        Label in tables and plots.

    Attributes
    ----------
    ignored_motion_mm : float
        Length [mm] of the motion in ``ignore_axes`` that the path drops (0 without them).
    ignored_moves : int
        How many of the sampled moves move in ``ignore_axes``.
    clamped_moves : int
        How many of the sampled moves ask a feed above ``max_feed`` (and are traversed at it).

    Examples
    --------
    >>> p = GcodePath("G0 X2 Y2\\nG1 X6 Y6 F5303.300858899\\nX12 Y0\\nX16 Y4", blu_per_mm=533)
    >>> p.master_samples(0.016).shape, p.n_axes, round(p.nominal_speed(0.016), 1)
    ((15, 2), 2, 47111.0)
    """

    program: object
    blu_per_mm: float
    axes: tuple = ("x", "y")
    chord_tolerance: float = 0.001
    rapid_feed: float | None = None
    feed_override: float = 1.0
    chord_policy: str = "slow"
    steps: str = "feed"
    leading_rapids: str = "position"
    name: str = "gcode"
    ignore_axes: tuple = ()
    max_feed: float | None = None
    ignored_motion_mm: float = field(default=0.0, init=False)
    clamped_moves: int = field(default=0, init=False)
    ignored_moves: int = field(default=0, init=False)
    _cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self):
        if isinstance(self.program, str):
            object.__setattr__(self, "program", parse(self.program))
        object.__setattr__(self, "axes", _axes(self.axes))
        k = _factors("path.blu_per_mm", self.blu_per_mm, self.axes)
        object.__setattr__(self, "blu_per_mm", tuple(float(x) for x in k) if np.ndim(k) else k)
        object.__setattr__(self, "ignore_axes", _ignored(self.ignore_axes, self.axes))
        v.positive("path.chord_tolerance", self.chord_tolerance)
        _choice("path.chord_policy", self.chord_policy, CHORD_POLICIES)
        _choice("path.steps", self.steps, STEPS)
        # Everything that does not need the master period is checked now, before any run.
        moves = _plan(self.program, self.axes, self.rapid_feed, self.feed_override, self.leading_rapids,
                      self.ignore_axes, self.max_feed)[1]
        dropped, affected = ignored_motion(moves, self.ignore_axes)
        if self.max_feed is not None:
            object.__setattr__(self, "max_feed", v.positive("path.max_feed", self.max_feed))
            rapid = _plan(self.program, self.axes, self.rapid_feed, self.feed_override, self.leading_rapids,
                          self.ignore_axes, self.max_feed)[3]
            object.__setattr__(self, "clamped_moves", clamped_moves(moves, self.max_feed, rapid_feed=rapid,
                                                                    feed_override=self.feed_override))
        object.__setattr__(self, "ignored_motion_mm", dropped)
        object.__setattr__(self, "ignored_moves", affected)
        used = {"xyz".index(a) for a in self.axes}
        if not any(m.kind != "dwell" and m.length > 0 and _moved(m) & used for m in moves):
            # A program that moves no axis would run as an empty path and report "ok".
            hint = ""
            if self.leading_rapids == "position" and any(m.rapid for m in self.program.moves):
                hint = '; leading_rapids = "sample" runs the rapids it opens with'
            raise InputError("program", self.program.source, f"a program that moves the {'/'.join(self.axes)} "
                             f"axes (it has no move of non-zero length beyond its opening rapids{hint})")


    @classmethod
    def from_file(cls, path, blu_per_mm, **kwargs):
        """Read the program in ``path``; the name defaults to the file's name.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> f = pathlib.Path(tempfile.mkdtemp()) / "sq.ngc"
        >>> _ = f.write_text("G1 X1 F600\\nY1\\nX0\\nY0\\nM2\\n")
        >>> GcodePath.from_file(f, 1000).name
        'sq.ngc'
        """
        kwargs.setdefault("name", os.path.basename(os.fspath(path)))
        return cls(read(path), blu_per_mm, **kwargs)

    @property
    def n_axes(self):
        """Number of axes the path moves."""
        return len(self.axes)

    def samples(self, master_period):
        """The full :class:`GcodeSamples` (times, program lines, sagitta) at ``master_period``."""
        key = float(master_period)
        if key not in self._cache:
            self._cache[key] = sample(self.program, master_period=master_period, blu_per_mm=self.blu_per_mm,
                                      chord_tolerance=self.chord_tolerance, rapid_feed=self.rapid_feed,
                                      axes=self.axes, feed_override=self.feed_override,
                                      chord_policy=self.chord_policy, steps=self.steps,
                                      leading_rapids=self.leading_rapids, ignore_axes=self.ignore_axes,
                                      max_feed=self.max_feed)
        return self._cache[key]

    def master_samples(self, master_period):
        """The samples as a ``(q, n_axes)`` array [BLU]."""
        return self.samples(master_period).positions.copy()

    def nominal_speed(self, master_period):
        """Mean programmed path speed [BLU/s]: length of the master polyline over programmed time."""
        return ExplicitPath(self.samples(master_period).positions).nominal_speed(master_period)

    def line_at(self, master_period, index):
        """Program line of master sample ``index`` (e.g. a run's ``reference_index`` at its worst error).

        Examples
        --------
        >>> GcodePath("G1 X1 F600\\nY1", blu_per_mm=1000).line_at(0.016, -1)
        2
        """
        return int(self.samples(master_period).lines[index])
