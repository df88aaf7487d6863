"""The learning algorithm (beyond Oei 1996, ch. 5) against the thesis's two: bends, overshoot, where 3 bends
cannot be guaranteed, and its selection by name."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from axislab import InputError
from axislab.bending import algorithms, springback_fit
from axislab.bending.cell import BendingCell
from axislab.bending.comparison import compare_algorithms
from axislab.bending.material import MATERIALS, Material
from axislab.bending.measure import ContinuityGauge

PB = MATERIALS["phosphor-bronze"]
#: The package's material range: the named materials' yield angles (soft copper 8° to spring temper 35°,
#: phosphor bronze 22.96°) and the hardening of docs/bending.md's tables (0 to 0.3).
YIELDS = (8.0, 15.0, 22.96, 35.0)
HARDENINGS = (0.0, 0.05, 0.0856, 0.15, 0.3)
TARGETS = tuple(float(t) for t in range(10, 91, 5))


def _first_loading_unloaded(yield_angle, h, held):
    """The unloaded angle [deg] of a fresh strip held at ``held`` (Fig 5.1 with hardening, eq 5.10),
    written here from the law, not from axislab: k = tan(Θ/2)/tan(Θy/2), k_u = (1 − h)(k − 3/2 + 1/(2k²))."""
    ky = math.tan(math.radians(yield_angle) / 2)
    k = math.tan(math.radians(held) / 2) / ky
    ku = (1 - h) * (k - 1.5 + 0.5 / k**2) if k > 1 else 0.0
    return math.degrees(2 * math.atan(ku * ky))


def test_the_law_it_fits_is_the_strips():
    # Fig 5.1: g(x) = x − 3/2 + 1/(2x²) beyond yield, 0 below; the law of a Material is q K_y g(K/K_y).
    for x in (0.5, 1.0, 1.0 + 1e-9, 2.0, 7.3):
        expected = x - 1.5 + 0.5 / x**2 if x > 1 else 0.0
        assert springback_fit.g(x) == pytest.approx(expected, abs=1e-15)
    for held in (30.0, 60.0, 120.0):
        assert PB.unloaded_angle(held) == pytest.approx(_first_loading_unloaded(22.96, 0.0856, held), abs=1e-9)


def test_two_exact_bends_give_back_the_parts_law():
    # The "secant within the law": two noise-free points fix K_y = tan(Θy/2) and q = 1 − h.
    k = springback_fit.tan_half
    p1, p2 = (45.0, PB.unloaded_angle(45.0)), (70.0, PB.unloaded_angle(70.0))
    ky, q = springback_fit.through_two(k(p1[0]), k(p1[1]), k(p2[0]), k(p2[1]))
    assert ky == pytest.approx(k(22.96), rel=1e-9) and q == pytest.approx(1 - 0.0856, rel=1e-9)
    # ... and the command it then takes is the exact overbend (studies.command_for, by bisection).
    from axislab.bending.studies import command_for
    assert springback_fit.angle_of(springback_fit.command(ky, q, k(45.0))) == pytest.approx(
        command_for(PB, 45.0), abs=1e-7)


def test_no_consistent_law_is_bent_past_the_aim():
    # next_command's promise: from points with a ±noise band, every law through the band's corners
    # unloads at most to the aim at the command it returns (checked on the h = 0 law, the worst case).
    k = springback_fit.tan_half
    noise, aim = 0.2, 45.5
    c = springback_fit.next_command([(46.0, 15.0)], aim, noise)
    ky = springback_fit.yield_without_hardening(k(46.0), k(15.2))
    assert _first_loading_unloaded(springback_fit.angle_of(ky), 0.0, c) == pytest.approx(aim, abs=1e-7)
    for y, h in ((23.0, 0.0), (22.0, 0.05), (20.0, 0.2)):      # laws through (46°, 15 ± 0.2°)?
        u = _first_loading_unloaded(y, h, 46.0)
        if abs(u - 15.0) <= noise:
            assert _first_loading_unloaded(y, h, c) <= aim + 1e-9, (y, h)


def _batch(seed, parts=2):
    rng = np.random.default_rng(seed)
    for y in YIELDS:
        for h in HARDENINGS:
            for target in TARGETS:
                for _ in range(parts):
                    part = Material("m", y, h).sample(rng, 0.03)     # the package's default 3 % spread
                    yield part, target, BendingCell(part, seed=int(rng.integers(2**31)))


def test_learning_reaches_10_to_90_without_overshoot_in_3_bends_where_the_first_bend_yields():
    # The claim, tested over the package's yield and hardening range with 3 % part-to-part scatter
    # (680 parts): every part ends within ±0.5° (as measured), no bend is ever measured past the
    # target by more than the tolerance (no overshoot), and at most 3 bends wherever the first bend
    # leaves the part bent by more than 0.5°. Where it does not (the target below the part's yield
    # angle), 4-5 bends: see test_three_bends_cannot_be_guaranteed_below_the_yield_angle.
    counts = {True: [], False: []}
    for part, target, cell in _batch(11):
        r = algorithms.learning(cell, target)
        assert r.status == "ok", (part, target, r.status)
        assert abs(r.final_measured - target) <= 0.5
        assert max(it.measured_deg for it in r.iterations) <= target + 0.5
        # The part's true angle never passes target + offset + tolerance either.
        assert max(it.true_deg for it in r.iterations) <= target + 0.95 + 0.5 + 0.3
        yielded = r.iterations[0].true_deg > 0.5
        counts[yielded].append(r.bends)
        if yielded:
            assert r.bends <= 3, (part, target, [(i.commanded_deg, i.measured_deg) for i in r.iterations])
    assert max(counts[True]) == 3 and len(counts[True]) > 500
    assert 4 <= max(counts[False]) <= 5 and min(counts[False]) >= 2


def test_learning_phosphor_bronze_in_3_bends_from_25_to_90_and_4_at_10_to_20():
    # The thesis's strip (yield 22.96°): the first bend at 10-20° is elastic (Fig 5.1, OA) and teaches
    # nothing; from 25° on it yields, and three bends suffice, over 10 parts with 3 % scatter.
    c = compare_algorithms(PB, TARGETS, parts=10, names=("learning",), seed=0)
    for row in c.rows:
        assert row.ok_parts == 10 and row.overshoot_parts == 0 and row.largest_excess <= 0.5
        assert max(row.bends) == (3 if row.target >= 25 else 4), (row.target, row.bends)



def test_three_bends_cannot_be_guaranteed_below_the_yield_angle():
    # At 10° on phosphor bronze (yield 22.96°) no algorithm that does not know the strip in advance can
    # promise 3 bends. Bend 1 (at most target + offset + tolerance, or it could overshoot a strip with no
    # springback) leaves the strip straight. Bend 2 must not overshoot strip A, h = 0 yielding right
    # at bend 1, which is consistent with it: c2 <= c2max. For every such c2 there are two strips of the
    # package's range (h = 0 and h = 0.3) that read exactly as phosphor bronze at bends 1 and 2, and
    # the third commands that bring them within ±0.5° of the target do not overlap. Laws written here, noise-free.
    target, offset, tol = 10.0, 0.95, 0.5
    true_target = target + offset
    c1 = true_target + tol
    assert _first_loading_unloaded(22.96, 0.0856, c1) == 0.0
    c2max = brentq(lambda c: _first_loading_unloaded(c1, 0.0, c) - (true_target + tol), c1 + 1e-6, 179.0)
    assert 27.0 < c2max < 27.5                       # 27.2°: phosphor bronze has barely yielded there

    def window(y, h):
        lo = brentq(lambda c: _first_loading_unloaded(y, h, c) - (true_target - tol), y, 179.0)
        hi = brentq(lambda c: _first_loading_unloaded(y, h, c) - (true_target + tol), y, 179.0)
        return lo, hi

    hmax = HARDENINGS[-1]
    for c2 in np.linspace(c1 + 0.5, c2max, 40):
        u2 = _first_loading_unloaded(22.96, 0.0856, c2)
        if u2 > 0:   # B1 (h = 0) and B2 (h = 0.3) through phosphor bronze's second reading
            y1, y2 = (brentq(lambda y: _first_loading_unloaded(y, h, c2) - u2, 1e-3, c2 - 1e-9) for h in (0.0, hmax))
        else:        # still straight: any strip yielding beyond c2, e.g. at c2 and at 35° (spring temper)
            y1, y2 = c2, 35.0
        assert min(y1, y2) > c1                       # both are straight after bend 1 as well
        b1, b2 = window(y1, 0.0), window(y2, hmax)
        assert b1[1] < b2[0], (c2, b1, b2)            # no third command lands both within ±0.5°


def test_comparison_with_the_thesis_algorithms_like_table_5_4():
    # Batches of 10 phosphor-bronze parts with 3 % scatter (Table 5.4's batches of ten): the thesis's
    # algorithms need 6-7 bends at 90° and 6 at 10° (the "6-9 bends at 75-90° and 6 at 10°"),
    # the learning algorithm 3 and 4, in less time, and none of the three overshoots.
    c = compare_algorithms(PB, [10.0, 45.0, 90.0], parts=10, seed=0)
    bends = {(r.algorithm, r.target): max(r.bends) for r in c.rows}
    assert bends[("curvature", 10.0)] == 6 and 7 <= bends[("curvature", 90.0)] <= 9
    assert bends[("curvature", 45.0)] == 4                       # Table 5.5: 4
    assert bends[("proportional", 45.0)] == 6                    # Table 5.3: 6
    assert bends[("learning", 10.0)] == 4 and bends[("learning", 45.0)] == 3 and bends[("learning", 90.0)] == 3
    for target in (10.0, 45.0, 90.0):
        learn = c.row("learning", target)
        for other in ("proportional", "curvature"):
            o = c.row(other, target)
            assert np.mean(learn.bends) < np.mean(o.bends) and np.mean(learn.times) < np.mean(o.times)
    assert c.status == "ok" and all(r.overshoot_parts == 0 for r in c.rows)


def test_curvature_needs_6_to_9_bends_at_75_to_90_over_the_hardening_range():
    # The premise, checked: curvature compensation (eqs 5.13-5.14) at 75-90° on strips calibrated
    # to 45° -> 14°, h from 0.0856 to 0.3 (docs/bending.md's table), against the learning algorithm's 3.
    for h in (0.0856, 0.15, 0.3):
        m = Material.calibrated("c", 45.0, 14.0, h)
        for target in (75.0, 90.0):
            cur = algorithms.curvature(BendingCell(m, seed=0), target)
            learn = algorithms.learning(BendingCell(m, seed=0), target)
            assert 6 <= cur.bends <= 10 and learn.bends == 3 and learn.status == "ok", (h, target, cur.bends)


def test_the_first_bend_cannot_overshoot_any_strip():
    # A strip never unloads past the angle it was held at (k_u = k − m(k) <= k): the first bend at
    # target + tolerance − 1.5 × noise plus the offset is safe even with no springback at all.
    r = algorithms.learning(BendingCell(Material("soft", 0.5, 0.0), gauge=ContinuityGauge(scatter=0.0)), 45.0,
                            noise=0.2)
    first = r.iterations[0]
    assert first.commanded_deg == pytest.approx(45.0 + 0.5 - 0.3 + 0.95)
    assert first.measured_deg <= 45.5 and r.status == "ok"


def test_the_default_band_is_the_gauges_and_a_narrower_one_can_overshoot():
    # Table 5.1: 0.064° standard deviation of the average (0.09° a reading / √2), 8000 counts a turn.
    assert algorithms.gauge_band(ContinuityGauge()) == pytest.approx(3 * 0.09 / math.sqrt(2) + 0.0225, abs=1e-12)
    r = algorithms.learning(BendingCell(PB, seed=2), 45.0)
    assert r.parameters["noise_deg"] == pytest.approx(0.2134, abs=1e-4)
    # Trusting the readings exactly (noise = 0) lets the scatter through: some parts overshoot.
    statuses = [algorithms.learning(BendingCell(PB, seed=s), 45.0, noise=0.0).status for s in range(4)]
    assert "overshoot" in statuses
    # A gauge too noisy for the tolerance is refused, naming the band.
    with pytest.raises(InputError) as e:
        algorithms.learning(BendingCell(PB, gauge=ContinuityGauge(scatter=0.3)), 45.0)
    assert e.value.key == "noise" and "widen the tolerance" in str(e.value)


def test_the_secant_step_is_capped_when_the_band_is_too_narrow():
    # With noise 0.05° (a quarter of the gauge's 0.213°) part 1's first reading, of a strip still
    # straight, looks plastic; the secant through it asked for a 142° bend at a 10° target (the part
    # left at 134°). The trust cap holds the step to 1.5 × the least-springback law's: the part still
    # overshoots (the band is wrong), by 7°, not 124°.
    r = algorithms.learning(BendingCell(PB, seed=1), 10.0, noise=0.05)
    held = [i.held_deg for i in r.iterations]
    assert r.status == "overshoot" and max(held) < 50.0 and r.iterations[-1].true_deg < 18.0
    # The cap is an exact bound on the step: recomputed here from the least-springback law (h = 0
    # through the last reading's upper edge) of springback_fit's own closed form.
    points = [(46.0, 15.0), (60.0, 15.2)]
    aim, noise = 45.5, 0.05
    k2, u2 = springback_fit.tan_half(60.0), springback_fit.tan_half(15.2 + noise)
    least = springback_fit.angle_of(springback_fit.command(springback_fit.yield_without_hardening(k2, u2), 1.0,
                                                           springback_fit.tan_half(aim)))
    assert springback_fit.next_command(points, aim, noise) <= 60.0 + springback_fit.TRUST * (least - 60.0) + 1e-9
    # With the gauge's own band no part of the default batch meets the cap (its secant steps are at
    # most 1.08 × the least-springback law's), so 3 bends from 25° to 90° stand.
    assert [algorithms.learning(BendingCell(PB, seed=s), 45.0).bends for s in range(5)] == [3] * 5


def test_learning_options_and_bad_input():
    cell = BendingCell(PB)
    r = algorithms.learning(cell, 45.0, noise=0.1)
    assert r.parameters == {"gain": None, "tolerance_deg": 0.5, "bound_deg": None, "max_iterations": 10,
                            "noise_deg": 0.1}
    for kw in (dict(noise=-0.1), dict(noise=0.4), dict(noise=float("nan"))):
        with pytest.raises(InputError) as e:
            algorithms.learning(BendingCell(PB), 45.0, **kw)
        assert e.value.key == "noise"


def test_the_comparison_table_of_docs_bending_md():
    # docs/bending.md's comparison: 10 phosphor-bronze parts per angle, 3 % spread, seed 0; bends per part,
    # mean (largest), and the mean time [s]; 210 runs, all ok, the largest excess past the target per
    # algorithm.
    angles = [10.0, 20.0, 30.0, 45.0, 60.0, 75.0, 90.0]
    c = compare_algorithms(PB, angles, parts=10, seed=0)
    table = {"proportional": ([7.3, 7.0, 6.2, 6.0, 5.0, 4.6, 4.0], [8, 7, 7, 6, 5, 5, 4],
                              [14.5, 15.0, 13.6, 13.2, 10.8, 9.4, 7.7], 0.24),
             "curvature": ([5.9, 4.4, 4.0, 4.0, 4.9, 6.0, 7.0], [6, 5, 4, 4, 5, 6, 7],
                           [11.8, 9.4, 8.8, 8.7, 10.3, 11.9, 12.9], 0.04),
             "learning": ([4.0, 3.3, 3.0, 3.0, 3.0, 3.0, 3.0], [4, 4, 3, 3, 3, 3, 3],
                          [7.9, 7.0, 6.6, 6.6, 6.4, 6.1, 5.8], 0.14)}
    for name, (means, maxes, times, excess) in table.items():
        rows = [c.row(name, a) for a in angles]
        assert [round(float(np.mean(r.bends)), 1) for r in rows] == means, name
        assert [max(r.bends) for r in rows] == maxes, name
        assert [round(float(np.mean(r.times)), 1) for r in rows] == pytest.approx(times, abs=0.051), name
        assert max(r.largest_excess for r in rows) == pytest.approx(excess, abs=0.005), name
    assert len(c.rows) * 10 == 210 and c.status == "ok"
    # At 20° 7 of the 10 parts still take 3 bends (the second bend yields them well).
    assert c.row("learning", 20.0).bends.count(3) == 7


def test_spring_temper_needs_4_bends_below_its_yield_angle():
    # docs/bending.md: the spring temper (yield 35°) takes 4 bends at 25-35°, 3 from 40°.
    for target, bends in ((25.0, 4), (35.0, 4), (40.0, 3), (60.0, 3)):
        for s in range(3):
            part = MATERIALS["spring-temper"].sample(np.random.default_rng(s), 0.03)
            r = algorithms.learning(BendingCell(part, seed=s), target)
            assert r.status == "ok" and r.bends == bends, (target, s, r.bends)


def test_the_comparison_follows_the_result_protocol():
    import json

    from axislab.plot import unmanaged
    from axislab.results import has_unit_suffix, names_a_quantity

    c = compare_algorithms(PB, [45.0], parts=2, seed=3)
    d = json.loads(json.dumps(c.to_dict()))
    assert d["name"] == "algorithm-comparison" and d["status"] == "ok" and len(d["rows"]) == 3
    for key in [*d, *d["rows"][0]]:
        assert not names_a_quantity(key) or has_unit_suffix(key), key
    assert "learning" in c.table() and c.timeseries() is None
    with unmanaged():
        assert set(c.figures()) == {"bends"}
    with pytest.raises(InputError) as e:
        compare_algorithms(PB, [45.0], parts=2, names=("secant",))
    assert e.value.key == "names"
    with pytest.raises(InputError) as e:
        c.row("learning", 50.0)
    assert e.value.key == "target"


def test_learning_does_not_overshoot_on_arms_that_pass_their_command():
    # The part is bent to the arm's farthest angle (docs/bending.md): unshaped moves pass the command,
    # the trapezoid by 48 % of a 2° move, the step by 54.6 %. The learning algorithm lowers each command
    # by what the arm's model predicts (eq 2.24 under eq 4.7), so it never overshoots on any of them;
    # curvature compensation, which commands the angle it wants held, does on the unshaped trapezoid.
    from axislab.bending.arm import BenderArm

    m2 = BenderArm(shaper=None).move(10.0, 12.0)
    assert (m2.peak - 12.0) / 2.0 == pytest.approx(0.48, abs=0.005)                    # 48 % of a 2° move
    assert (BenderArm(shaper=None, move_kind="step").move(10.0, 12.0).peak - 12.0) / 2.0 == pytest.approx(
        0.546, abs=0.001)
    arms = {"trapezoid": BenderArm(shaper=None), "half-sine": BenderArm(shaper=None, move_kind="half_sine"),
            "step": BenderArm(shaper=None, move_kind="step"), "card + zv": BenderArm(mode="card")}
    curvature_overshoots = 0
    for label, arm in arms.items():
        for h in (0.0, 0.0856, 0.3):
            m = Material.calibrated("c", 45.0, 14.0, h)
            for target in (10.0, 30.0, 45.0, 60.0, 90.0):
                r = algorithms.learning(BendingCell(m, arm=arm, seed=1), target)
                assert r.status == "ok" and r.bends <= 4, (label, h, target, r.status, r.bends)
                assert max(it.measured_deg for it in r.iterations) <= target + 0.5
                if label == "trapezoid":
                    curvature_overshoots += algorithms.curvature(BendingCell(m, arm=arm, seed=1), target).status == "overshoot"
    assert curvature_overshoots >= 3


def test_switching_to_learning_by_name():
    # As the thesis's two: a name in the scenario or an override; settings it does not take are refused.
    from axislab.bending import bend_report
    from axislab.bending.scenario import default_scenario, overridden

    s = overridden(overridden(default_scenario(), algorithm="proportional", bound=10), algorithm="learning")
    assert s.algorithm == "learning" and s.options == {"tolerance": 0.5, "max_iterations": 10}
    r = bend_report(s, angles=[60])
    assert r.results[0].algorithm == "learning" and r.results[0].bends == 3 and r.exit_code == 0
    with pytest.raises(InputError) as e:
        bend_report(algorithm="learning", gain=0.5)
    assert e.value.key == "gain"
    with pytest.raises(InputError) as e:
        overridden(default_scenario(), algorithm="secant")
    assert e.value.key == "algorithm"
