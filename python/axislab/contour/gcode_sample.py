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


def _choice(key, value, choices):
    if value not in choices:
        raise InputError(key, value, "one of " + ", ".join(repr(c) for c in choices))
    return value


def _plan(program, axes, rapid_feed, feed_override, leading_rapids):
    """Start point, the moves to sample, and the rapid feed [mm/min]; checks what needs no period."""
    if not isinstance(program, Program):
        raise InputError("program", program, "a Program from axislab.contour.gcode.parse")
    _choice("leading_rapids", leading_rapids, LEADING)
    override = v.positive("feed_override", feed_override)
    moves, start = list(program.moves), program.start
    if leading_rapids == "position":
        while moves and moves[0].rapid:
            start = moves.pop(0).end
    used = {"xyz".index(a) for a in axes}
    for m in moves:
        moved = [i for i in range(3) if abs(m.end[i] - m.start[i]) > 1e-9]
        if m.kind == "arc":
            moved += PLANES[m.plane][:2]
        off = sorted({"XYZ"[i] for i in moved if i not in used})
        if off:
            raise GcodeError(program.source, m.line, m.column, m.code, f"moves {' '.join(off)}",
                             f"moves in the axes {' '.join(axes)} only (pass axes= with every axis it moves)")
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
           feed_override=1.0, chord_policy="slow", steps="feed", leading_rapids="position"):
    """Master samples of ``program``: positions in BLU every master period at the programmed feed.

    Parameters
    ----------
    program : Program
    master_period : float
        Δt [s].
    blu_per_mm : float
        Encoder counts per mm of travel (the same on every axis).
    chord_tolerance : float
        Largest sagitta of a master segment on an arc [mm].
    rapid_feed : float or None
        Feed of G0 moves [mm/min]; default the fastest feed of the program's G1/G2/G3 moves.
    axes : sequence of {"x", "y", "z"}
        Program axes, in the machine's axis order. A move in any other axis is an error.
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
    k = v.positive("blu_per_mm", blu_per_mm)
    tol = v.positive("chord_tolerance", chord_tolerance)
    names = _axes(axes)
    _choice("chord_policy", chord_policy, CHORD_POLICIES)
    _choice("steps", steps, STEPS)
    start, moves, override, rapid = _plan(program, names, rapid_feed, feed_override, leading_rapids)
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
    blu_per_mm : float
        Encoder counts per mm.
    axes, chord_tolerance, rapid_feed, feed_override, chord_policy, steps, leading_rapids
        As in :func:`sample`.
    name : str
        Label in tables and plots.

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
    _cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self):
        if isinstance(self.program, str):
            object.__setattr__(self, "program", parse(self.program))
        object.__setattr__(self, "axes", _axes(self.axes))
        object.__setattr__(self, "blu_per_mm", v.positive("path.blu_per_mm", self.blu_per_mm))
        v.positive("path.chord_tolerance", self.chord_tolerance)
        _choice("path.chord_policy", self.chord_policy, CHORD_POLICIES)
        _choice("path.steps", self.steps, STEPS)
        # Everything that does not need the master period is checked now, before any run.
        moves = _plan(self.program, self.axes, self.rapid_feed, self.feed_override, self.leading_rapids)[1]
        if not any(m.length > 0 for m in moves):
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
                                      leading_rapids=self.leading_rapids)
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
