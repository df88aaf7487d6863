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
from axislab.contour.paths import ExplicitPath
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
    """

    positions: np.ndarray
    times: np.ndarray
    lines: np.ndarray
    axes: tuple
    max_sagitta: float
    slowed: tuple
    length: float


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


def _choice(key, value, choices):
    if value not in choices:
        raise InputError(key, value, "one of " + ", ".join(repr(c) for c in choices))
    return value


def _plan(program, axes, rapid_feed, feed_override, leading_rapids, ignore_axes=()):
    """Start point, the moves to sample, and the rapid feed [mm/min]; checks what needs no period.

    A move in an axis neither in ``axes`` nor in ``ignore_axes`` is an error; the ignored axes are
    projected out when the sampled positions keep the columns of ``axes`` only."""
    if not isinstance(program, Program):
        raise InputError("program", program, "a Program from axislab.contour.gcode.parse")
    _choice("leading_rapids", leading_rapids, LEADING)
    override = v.positive("feed_override", feed_override)
    moves, start = list(program.moves), program.start
    if leading_rapids == "position":
        while moves and moves[0].rapid:
            start = moves.pop(0).end
    used = {"xyz".index(a) for a in axes} | {"xyz".index(a) for a in ignore_axes}
    for m in moves:
        off = sorted({"XYZ"[i] for i in _moved(m) if i not in used})
        if off:
            listed = ", ".join(f'"{a}"' for a in off)
            raise GcodeError(program.source, m.line, m.column, m.code, f"moves {' '.join(off)}",
                             f"moves in the axes {' '.join(axes)} only (give axes with every axis it moves, or "
                             f"ignore_axes = [{listed}] to run it with that motion projected out)")
    feeds = [m.feed * override for m in moves if not m.rapid]
    if rapid_feed is not None:
        rapid = v.positive("rapid_feed", rapid_feed)
    elif feeds:
        rapid = max(feeds)
    else:
        rapid = None
        first = next((m for m in moves if m.rapid), None)
        if first is not None:
            raise GcodeError(program.source, first.line, first.column, "G0", "rapid without a feed",
                             "rapid_feed= [mm/min], or a G1 G2 or G3 move with an F word to take it from")
    return start, moves, override, rapid


def _fractions(q, steps):
    """Fractions of a move at each sample after its start, for ``q`` feed steps per move."""
    if steps == "even":
        n = max(1, math.ceil(q - 1e-9))
        return np.arange(1, n + 1) / n
    n = round(q)
    if n < 1 or abs(q - n) > _SNAP:
        n = math.ceil(q)
    u = np.arange(1, n + 1) / q
    u[-1] = 1.0
    return u


def sample(program, *, master_period, blu_per_mm, chord_tolerance=0.001, rapid_feed=None, axes=("x", "y"),
           feed_override=1.0, chord_policy="slow", steps="feed", leading_rapids="position", ignore_axes=()):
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
        Feed of G0 moves [mm/min]; default the fastest feed of the program's G1/G2/G3 moves.
    axes : sequence of {"x", "y", "z"}
        Program axes, in the machine's axis order. A move in any other axis is an error, unless the axis
        is in ``ignore_axes``.
    feed_override : float
        Factor on every programmed F (not on an explicit ``rapid_feed``).
    chord_policy : {"slow", "keep", "raise"}
        When one feed step on an arc would exceed the tolerance: lower the feed on that arc until it
        does not, with a :class:`GcodeWarning` (``"slow"``); keep the feed and report the sagitta in
        ``max_sagitta`` (``"keep"``); or raise a :class:`~axislab.contour.gcode.GcodeError` (``"raise"``).
    steps : {"feed", "even"}
        Feed steps with a short last step per move, or equal steps no longer than a feed step.
    leading_rapids : {"position", "sample"}
        G0 moves before the first feed move place the start point (the machine is there at rest, as
        a :class:`~axislab.contour.paths.CornerPath` starts at ``start``), or are sampled.
    ignore_axes : sequence of {"x", "y", "z"}
        Program axes the machine does not have: their motion is projected out (a plunge in Z on an XY
        machine is a pause as long as the plunge), and :func:`ignored_motion` says how much.

    Returns
    -------
    GcodeSamples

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
                                          _ignored(ignore_axes, names))
    pts, lines = [np.asarray(start, float)[None, :]], [moves[0].line if moves else 0]
    slowed, sag_max = [], 0.0
    for m in moves:
        feed = rapid if m.rapid else m.feed * override
        q = m.length / (feed / 60.0 * dt)          # feed steps in the move
        if m.kind == "arc":
            r = max(m._radii())
            limit = 2 * math.acos(1 - tol / r) if tol < r else math.pi   # angle per chord
            if abs(m.sweep) / q > limit * (1 + 1e-12):
                sag = r * (1 - math.cos(abs(m.sweep) / q / 2))
                if chord_policy == "raise":
                    most = feed * q * limit / abs(m.sweep)
                    raise GcodeError(program.source, m.line, m.column, m.code,
                                     f"sagitta {sag:.3g} mm per master period at F{feed:.6g}",
                                     f"a sagitta <= chord_tolerance = {tol:g} mm: F <= {most:.6g} mm/min "
                                     f"at this radius, or chord_policy='slow' or 'keep'")
                if chord_policy == "slow":
                    used = feed * q * limit / abs(m.sweep)
                    q = abs(m.sweep) / limit
                    slowed.append((m.line, feed, used))
                    warnings.warn(GcodeWarning(
                        f"{program.source}:{m.line}:{m.column}: {m.code} slowed from F{feed:.6g} to "
                        f"F{used:.6g} mm/min to keep its chords within {tol:g} mm (sagitta {sag:.3g} mm)"),
                        stacklevel=2)
        u = _fractions(q, steps)
        p = m.points(u)
        p[-1] = m.end
        if m.kind == "arc":
            du = np.diff(u, prepend=0.0)
            sag_max = max(sag_max, float(np.max(max(m._radii()) * (1 - np.cos(du * abs(m.sweep) / 2)))))
        pts.append(p)
        lines.append(np.full(len(u), m.line))
    cols = ["xyz".index(a) for a in names]
    positions = np.vstack(pts)[:, cols] * k
    n = len(positions)
    return GcodeSamples(positions, np.arange(n) * dt, np.concatenate([np.atleast_1d(x) for x in lines]).astype(int),
                        names, sag_max, tuple(slowed), float(sum(m.length for m in moves)))


@dataclass(frozen=True)
class GcodePath:
    """A part program as a path for :class:`~axislab.contour.machine.Machine`.

    Parameters
    ----------
    program : Program or str
        A parsed program, or G-code text (parsed with source ``"<program>"``).
    blu_per_mm : float or tuple of float
        BLU per mm: one number for every axis, or one per axis of ``axes``.
    axes, chord_tolerance, rapid_feed, feed_override, chord_policy, steps, leading_rapids, ignore_axes
        As in :func:`sample`.
    name : str
        Label in tables and plots.

    Attributes
    ----------
    ignored_motion_mm : float
        Length [mm] of the motion in ``ignore_axes`` that the path drops (0 without them).
    ignored_moves : int
        How many of the sampled moves move in ``ignore_axes``.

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
    ignored_motion_mm: float = field(default=0.0, init=False)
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
                      self.ignore_axes)[1]
        dropped, affected = ignored_motion(moves, self.ignore_axes)
        object.__setattr__(self, "ignored_motion_mm", dropped)
        object.__setattr__(self, "ignored_moves", affected)
        used = {"xyz".index(a) for a in self.axes}
        if not any(m.length > 0 and _moved(m) & used for m in moves):
            # A program that moves no axis would run as an empty path and report "ok".
            raise InputError("program", self.program.source, f"a program that moves the {'/'.join(self.axes)} "
                             "axes (it has no move of non-zero length beyond its opening rapids)")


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
                                      leading_rapids=self.leading_rapids, ignore_axes=self.ignore_axes)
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
