"""The batched G-code sampler (axislab.contour.gcode_sample.sample) against sampling one move at a time,
its dwells and stops, and its sample budget."""

import dataclasses
import math
import pathlib
import warnings

import numpy as np
import pytest

from axislab import _core
from axislab.contour import gcode_sample as gs
from axislab.contour.gcode import PLANES, GcodeError, GcodeMove, Program, parse, read
from axislab.contour.paths import MAX_MASTER_SAMPLES

pytestmark = pytest.mark.filterwarnings("ignore::axislab.contour.gcode_sample.GcodeWarning")

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "python" / "axislab" / "data" / "examples" / "gcode"


def per_move(program, *, master_period, blu_per_mm, chord_tolerance=0.001, rapid_feed=None, axes=("x", "y"),
             feed_override=1.0, chord_policy="slow", steps="feed", leading_rapids="position"):
    """The sampler as it was before batching (one ``np.arange`` and one ``GcodeMove.points`` per move):
    the reference the batched one must reproduce. Moves of no length and dwells are not part of it."""
    dt, k, tol = master_period, blu_per_mm, chord_tolerance
    names = gs._axes(axes)
    start, moves, override, rapid = gs._plan(program, names, rapid_feed, feed_override, leading_rapids)
    pts, lines = [np.asarray(start, float)[None, :]], [moves[0].line if moves else 0]
    slowed, sag_max = [], 0.0
    for m in moves:
        feed = rapid if m.rapid else m.feed * override
        q = m.length / (feed / 60.0 * dt)
        if m.kind == "arc":
            r = max(m._radii())
            limit = 2 * math.acos(1 - tol / r) if tol < r else math.pi
            if abs(m.sweep) / q > limit * (1 + 1e-12) and chord_policy == "slow":
                used = feed * q * limit / abs(m.sweep)
                q = abs(m.sweep) / limit
                slowed.append((m.line, feed, used))
        if steps == "even":
            n = max(1, math.ceil(q - 1e-9))
            u = np.arange(1, n + 1) / n
        else:
            n = round(q)
            if n < 1 or abs(q - n) > gs._SNAP:
                n = math.ceil(q)
            u = np.arange(1, n + 1) / q
            u[-1] = 1.0
        p = m.points(u)
        p[-1] = m.end
        if m.kind == "arc":
            du = np.diff(u, prepend=0.0)
            sag_max = max(sag_max, float(np.max(max(m._radii()) * (1 - np.cos(du * abs(m.sweep) / 2)))))
        pts.append(p)
        lines.append(np.full(len(u), m.line))
    cols = ["xyz".index(a) for a in names]
    positions = np.vstack(pts)[:, cols] * k
    return positions, np.concatenate([np.atleast_1d(x) for x in lines]).astype(int), sag_max, tuple(slowed), \
        float(sum(m.length for m in moves))


def same(program, **kw):
    kw.setdefault("master_period", 0.016)
    kw.setdefault("blu_per_mm", 1000.0)
    s = gs.sample(program, **kw)
    positions, lines, sag, slowed, length = per_move(program, **kw)
    assert s.positions.shape == positions.shape
    # 1e-12 mm at 1000 BLU/mm
    np.testing.assert_allclose(s.positions, positions, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(s.lines, lines)
    assert s.times.shape == (len(positions),)
    assert s.max_sagitta == pytest.approx(sag, rel=1e-12, abs=1e-15)
    assert len(s.slowed) == len(slowed)
    for a, b in zip(s.slowed, slowed):
        assert a[0] == b[0] and a[1:] == pytest.approx(b[1:], rel=1e-12)
    assert s.length == pytest.approx(length, rel=1e-12)
    return s


@pytest.mark.parametrize("name", ["corner.ngc", "circle.ngc", "part.ngc"])
@pytest.mark.parametrize("steps", ["feed", "even"])
def test_examples_sample_as_one_move_at_a_time(name, steps):
    prog = read(EXAMPLES / name)
    for axes in (("x", "y"), ("x", "y", "z")):
        try:
            same(prog, steps=steps, axes=axes)
        except GcodeError:
            assert axes == ("x", "y")     # a program that moves Z needs the Z axis
    same(prog, steps=steps, axes=("x", "y", "z"), leading_rapids="sample", chord_tolerance=1e-4,
         master_period=0.004)


def _arc(rng, start, plane, line):
    a, b, n = PLANES[plane]
    r = rng.uniform(0.05, 50)
    phi = rng.uniform(-math.pi, math.pi)
    centre = list(start)
    centre[a] -= r * math.cos(phi)
    centre[b] -= r * math.sin(phi)
    sweep = rng.choice([-1, 1]) * rng.uniform(0.01, 3 * 2 * math.pi)    # multiple turns
    r1 = r * (1 + rng.uniform(-5e-4, 5e-4))
    end = list(start)
    end[a] = centre[a] + r1 * math.cos(phi + sweep)
    end[b] = centre[b] + r1 * math.sin(phi + sweep)
    end[n] = start[n] + (rng.uniform(-5, 5) if rng.random() < 0.3 else 0.0)     # a helix
    centre[n] = start[n]
    return GcodeMove("arc", tuple(start), tuple(end), float(rng.uniform(10, 6000)), False, line,
                     centre=tuple(centre), plane=plane, direction="ccw" if sweep > 0 else "cw", sweep=float(sweep))


def random_program(seed, blocks=300):
    rng = np.random.default_rng(seed)
    pos, moves = (0.0, 0.0, 0.0), []
    for i in range(blocks):
        r = rng.random()
        if r < 0.35:
            m = _arc(rng, pos, rng.choice(list(PLANES)), i + 1)
        else:
            step = rng.normal(0, [20, 20, 2]) * (1e-3 if r < 0.45 else 1.0)     # some moves under a feed step
            end = tuple(float(x) for x in np.add(pos, step))
            rapid = r > 0.9
            moves.append(GcodeMove("line", pos, end, None if rapid else float(rng.uniform(1, 8000)), rapid, i + 1))
            pos = end
            continue
        moves.append(m)
        pos = m.end
    return Program(tuple(moves), f"<random {seed}>")


@pytest.mark.parametrize("seed", range(12))
def test_random_programs_sample_as_one_move_at_a_time(seed):
    prog = random_program(seed)
    kw = [dict(), dict(steps="even"), dict(chord_policy="keep", feed_override=1.7, rapid_feed=12000.0),
          dict(leading_rapids="sample", master_period=0.0005)]
    same(prog, axes=("x", "y", "z"), **kw[seed % 4])


def test_slowed_arcs_warn_each_in_program_order():
    prog = Program((GcodeMove("arc", (10, 0, 0), (0, 10, 0), 6000.0, False, 4, centre=(0, 0, 0),
                              direction="ccw", sweep=math.pi / 2),
                    GcodeMove("line", (0, 10, 0), (0, 11, 0), 6000.0, False, 5),
                    GcodeMove("arc", (0, 11, 0), (0, -11, 0), 9000.0, False, 7, centre=(0, 0, 0),
                              direction="ccw", sweep=math.pi)))
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        s = same(prog, chord_tolerance=1e-4)
    assert [x.lineno for x in w] and all(x.filename == __file__ for x in w)
    assert [":4:" in str(w[0].message), ":7:" in str(w[1].message)] == [True, True]
    assert [line for line, *_ in s.slowed] == [4, 7]
    with pytest.raises(GcodeError, match=r"<program>:4:1: G3 = sagitta"):
        gs.sample(prog, master_period=0.016, blu_per_mm=1000, chord_tolerance=1e-4, chord_policy="raise")


def pocket(blocks):
    """A pocketing pattern: short lines and quarter arcs at 600-3000 mm/min, a Z step now and then."""
    rng = np.random.default_rng(7)
    pos, moves = (0.0, 0.0, 0.0), []
    for i in range(blocks):
        if i % 3 == 2:
            c = (pos[0] - 2.0, pos[1], pos[2])
            end = (c[0], pos[1] + 2.0, pos[2])
            m = GcodeMove("arc", pos, end, 1500.0, False, i + 1, centre=c, direction="ccw", sweep=math.pi / 2)
        else:
            end = (pos[0] + float(rng.uniform(-3, 3)), pos[1] + float(rng.uniform(-3, 3)),
                   pos[2] - (0.5 if i % 500 == 0 else 0.0))
            m = GcodeMove("line", pos, end, float(rng.uniform(600, 3000)), False, i + 1)
        moves.append(m)
        pos = m.end
    return Program(tuple(moves), "<pocket>")


def test_a_hundred_thousand_blocks_sample_in_one_pass():
    # Its speed is measured in benches/bench_gcode_long.py (BENCHMARKS.md), not asserted here.
    prog = pocket(100_000)
    s = gs.sample(prog, master_period=0.016, blu_per_mm=1000.0, axes=("x", "y", "z"))
    assert len(s.positions) > 100_000
    same(Program(prog.moves[:2000]), axes=("x", "y", "z"))


# -------------------------------------------------------------------------------------- dwells, stops

@dataclasses.dataclass(frozen=True)
class Dwell:
    """A dwell as the interpreter gives it (``kind="dwell"``, ``seconds``, ``stop``), whether or not this
    checkout's GcodeMove has those fields yet."""

    start: tuple
    line: int
    seconds: float
    stop: str | None = "G4"
    column: int = 1
    kind: str = "dwell"
    feed: None = None
    rapid: bool = False
    number: None = None

    @property
    def end(self):
        return self.start


def _dwell(point, line, seconds, stop="G4"):
    fields = {f.name for f in dataclasses.fields(GcodeMove)}
    if {"seconds", "stop"} <= fields:
        return GcodeMove("dwell", point, point, None, False, line, seconds=seconds, stop=stop)
    return Dwell(point, line, seconds, stop)


@pytest.mark.parametrize("seconds, stop, rest", [(0.1, "G4", 7), (0.016, "G4", 1), (0.0, "M0", 1),
                                                 (0.0, "M1", 1), (0.0, "M60", 1), (1e-9, "G4", 1)])
def test_a_dwell_holds_the_point_and_the_slave_reference_comes_to_rest(seconds, stop, rest):
    a, b = (0.0, 0.0, 0.0), (12.0, 0.0, 0.0)
    prog = Program((GcodeMove("line", a, b, 1200.0, False, 1), _dwell(b, 2, seconds, stop),
                    GcodeMove("line", b, (12.0, 8.0, 0.0), 1200.0, False, 3)))
    s = gs.sample(prog, master_period=0.016, blu_per_mm=1000.0)
    plain = gs.sample(Program((prog.moves[0], prog.moves[2])), master_period=0.016, blu_per_mm=1000.0)
    arrive = int(np.flatnonzero(s.lines == 1)[-1])
    held = np.flatnonzero(s.lines == 2)
    # ceil(seconds / Δt) periods of rest (at least one), and the two more samples the splines need.
    assert len(held) == rest + gs.DWELL_SIDE_SAMPLES
    assert held.tolist() == list(range(arrive + 1, arrive + 1 + len(held)))
    np.testing.assert_array_equal(s.positions[held], np.tile([12000.0, 0.0], (len(held), 1)))
    np.testing.assert_array_equal(np.delete(s.positions, held, axis=0), plain.positions)
    # The core's splines: over each rest period the reference is the point, its expected velocity zero.
    m = 32
    rest_rows = np.arange((arrive + 1) * m, (arrive + 1 + rest) * m + 1)
    for spline in ("constant_acceleration", "constant_jerk"):
        for axis, at in ((0, 12000.0), (1, 0.0)):
            p, w = _core.interpolate(np.ascontiguousarray(s.positions[:, axis]), m, 0.016, spline, 1e9, 2)
            p, w = np.asarray(p), np.asarray(w)
            np.testing.assert_allclose(p[rest_rows], at, rtol=0, atol=1e-9)
            np.testing.assert_allclose(w[rest_rows], 0.0, rtol=0, atol=1e-9)
            assert axis == 0 or np.any(np.abs(w[rest_rows[-1] + m:]) > 1)     # and y moves on afterwards


def test_a_single_repeat_would_not_come_to_rest():
    # Why DWELL_SIDE_SAMPLES: with the point repeated only once the eq 3.9 spline overshoots it.
    x = np.array([0.0, 1000.0, 2000.0, 2000.0, 2500.0, 3000.0])
    p, _ = _core.interpolate(x, 32, 0.016, "constant_acceleration", 1e9, 2)
    assert np.max(np.abs(np.asarray(p)[2 * 32:3 * 32 + 1] - 2000.0)) > 1.0


def test_dwells_only_leading_and_between_rapids():
    b = (5.0, 5.0, 0.0)
    prog = Program((GcodeMove("line", (0, 0, 0), b, None, True, 1), _dwell(b, 2, 0.05),
                    GcodeMove("line", b, (6.0, 5.0, 0.0), 600.0, False, 3)))
    s = gs.sample(prog, master_period=0.016, blu_per_mm=1000.0)
    np.testing.assert_array_equal(s.positions[0], [5000.0, 5000.0])
    assert (s.lines[1:] == 2).sum() == 4 + 2     # ceil(0.05 / 0.016) rest periods
    path = gs.GcodePath(prog, blu_per_mm=1000.0)
    assert path.master_samples(0.016).shape == s.positions.shape
    with pytest.raises(Exception, match="no move of non-zero length"):
        gs.GcodePath(Program((_dwell(b, 1, 1.0),)), blu_per_mm=1000.0)


# --------------------------------------------------------------------------------------------- budget

def test_a_feed_too_low_is_refused_naming_the_block_and_its_samples():
    prog = parse("G1 X10 F600\nG1 X20 F0.0001\nG1 X30 F600\n", source="slow.ngc")
    with pytest.raises(GcodeError) as e:
        gs.sample(prog, master_period=0.016, blu_per_mm=1000.0)
    msg = str(e.value)
    need = 10 / (0.0001 / 60 * 0.016)
    assert msg.startswith("slow.ngc:2:")
    assert f"{need:.4g} master samples for this block" in msg
    assert f"{need + 2 * 10 / (600 / 60 * 0.016) + 1:.4g} for the program" in msg
    assert f"{MAX_MASTER_SAMPLES:,}" in msg


def test_a_program_too_long_in_all_is_refused_though_each_block_fits():
    n = MAX_MASTER_SAMPLES // 3 + 1000
    feed = 10 * 60 / (n * 0.016)       # each 10 mm block takes n master periods
    prog = parse("".join(f"G1 X{10 * (i + 1)} F{feed!r}\n" for i in range(3)), source="long.ngc")
    with pytest.raises(GcodeError, match=r"long.ngc:\d+:1: G1 = .* master samples for this block \(1e\+07 for"):
        gs.sample(prog, master_period=0.016, blu_per_mm=1000.0)


def test_a_dwell_too_long_is_refused():
    b = (1.0, 0.0, 0.0)
    prog = Program((GcodeMove("line", (0, 0, 0), b, 600.0, False, 1), _dwell(b, 2, 1e9, "G4")), "d.ngc")
    with pytest.raises(GcodeError, match=r"d.ngc:2:1: G4 = 6.25e\+10 master samples for this block"):
        gs.sample(prog, master_period=0.016, blu_per_mm=1000.0)


def test_many_slowed_arcs_warn_ten_times_and_once_for_the_rest():
    prog = Program(tuple(GcodeMove("arc", (10, 0, 0), (10, 0, 0), 6000.0, False, i + 1, centre=(0, 0, 0),
                                   direction="ccw", sweep=2 * math.pi) for i in range(15)))
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        s = same(prog, chord_tolerance=1e-4)
    assert len(s.slowed) == 15
    assert len(w) == gs.WARNED_ARCS + 1
    assert "5 more arcs slowed" in str(w[-1].message) and "lines 11 to 15" in str(w[-1].message)
