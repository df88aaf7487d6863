"""The bending cell: the arm's moves, the two algorithms, batches (Oei 1996, ch. 4-5)."""

import dataclasses

import numpy as np
import pytest

from axislab import InputError
from axislab.bending import algorithms, studies
from axislab.bending.arm import BenderArm
from axislab.bending.batch import run_batch
from axislab.bending.cell import BendingCell
from axislab.bending.material import MATERIALS, Material
from axislab.bending.measure import ContinuityGauge
from axislab.plot import unmanaged

PB = MATERIALS["phosphor-bronze"]


def test_trapezoid_reaches_90_in_the_thesis_time_and_the_step_rings():
    # Section 4.4 / Fig 4.9: the trapezoid (41.95 rad/s², 7.34 rad/s) reaches 90° in about 0.35-0.4 s;
    # Fig 4.4: the step overshoots and rings. With the ZV shaper on the closed loop's mode (the default)
    # the trapezoid does not overshoot at all; alone it overshoots 1.3 % in this model (docs/bending.md).
    r = {m.name: m.to_dict() for m in studies.move_study()}
    trap, shaped, step = r["trapezoid (Fig 4.9)"], r["trapezoid + ZV"], r["step (Fig 4.4)"]
    assert 0.35 <= trap["reach_time_s"] <= 0.40
    assert 0.35 <= shaped["reach_99_time_s"] <= 0.41 and shaped["overshoot_percent"] == 0.0
    assert step["overshoot_percent"] > 40 and step["settling_time_s"] > 0.5   # rings for half a second
    assert trap["overshoot_percent"] < 2.0


def test_closed_loop_mode_is_the_lightly_damped_pair():
    # eq 2.24 under eq 4.7 (Kp = 2000, Kd = 25000, T = 1e-4): python-control's closed-loop poles.
    f, z = BenderArm().closed_loop_mode()
    assert f == pytest.approx(6.84, abs=0.01) and z == pytest.approx(0.146, abs=0.002)


def test_the_part_is_bent_to_the_arms_farthest_angle():
    cell = BendingCell(PB, arm=BenderArm(shaper=None), seed=0)
    b = cell.bend(60.0)
    assert b.held == pytest.approx(b.move.peak) and b.held > 60.0
    assert b.unloaded == pytest.approx(PB.unloaded_angle(b.held))


def test_proportional_with_bound_reaches_45_without_overshoot():
    # Section 5.4.2 / Table 5.3: b = 0.75 with the 10° bound reaches 45 ± 0.5°, monotonically.
    for seed in range(8):
        r = algorithms.proportional(BendingCell(PB, seed=seed), 45.0, gain=0.75, bound=10.0)
        assert r.status == "ok", seed
        measured = [it.measured_deg for it in r.iterations]
        assert abs(measured[-1] - 45) <= 0.5 and max(measured) <= 45.5
        # The bound limits the first steps to 0.75 × 10 = 7.5° (Fig 5.8).
        steps = np.diff([it.commanded_deg for it in r.iterations])
        assert steps[0] == pytest.approx(7.5) and np.all(steps <= 7.5 + 1e-9)


def test_proportional_overshoot_follows_the_critical_gain():
    # Without the bound: converged below the critical gain (secant slope over the first correction and
    # the local slope near the target), overshoot above it; never corrected by bending back.
    g = studies.gain_limit(PB, 45.0)
    limit = min(g.critical_gain, g.local_gain_limit)
    for b in (0.5, 0.75, limit - 0.05):
        r = algorithms.proportional(BendingCell(PB, gauge=ContinuityGauge(scatter=0.0)), 45.0, gain=b)
        assert r.status == "ok", b
    for b in (g.critical_gain + 0.1, 1.5):
        r = algorithms.proportional(BendingCell(PB, gauge=ContinuityGauge(scatter=0.0)), 45.0, gain=b)
        assert r.status == "overshoot", b
        assert r.iterations[-1].error_deg < -0.5


def test_critical_gain_is_the_secant_slope_inverse():
    # (Θ* − Θ_d)/ε₀ with Θ* the exact overbend: the first correction at that gain lands on the target.
    g = studies.gain_limit(PB, 45.0)
    landed = PB.unloaded_angle(45.0 + g.critical_gain * g.first_springback)
    assert landed == pytest.approx(45.0, abs=1e-6)


def test_curvature_compensation_converges_without_overshoot():
    # Section 5.5 / Table 5.5: no bound needed, never overshoots (the correction is conservative for a
    # hardening material, Fig 5.10). Within 5 bends for targets 20-60° and hardening up to 0.15.
    for h in (0.0, 0.05, 0.0856, 0.15):
        m = Material.calibrated("c", 45.0, 14.0, h)
        for target in (20.0, 30.0, 45.0, 60.0):
            r = algorithms.curvature(BendingCell(m, seed=3), target)
            assert r.status == "ok" and len(r.iterations) <= 5, (h, target, len(r.iterations))
            assert max(it.measured_deg for it in r.iterations) <= target + 0.5


def test_curvature_needs_more_bends_at_the_ends_of_the_range():
    # The model's finding (docs/bending.md): at 10° the first bends are elastic (below the 23° yield),
    # and at 90° with hardening each correction recovers only part of the error: 6-10 bends, no overshoot.
    r10 = algorithms.curvature(BendingCell(PB, seed=0), 10.0)
    r90 = algorithms.curvature(BendingCell(Material.calibrated("c", 45, 14, 0.3), seed=0), 90.0)
    for r in (r10, r90):
        assert r.status == "ok" and len(r.iterations) > 5
        assert all(it.measured_deg <= r.target + 0.5 for it in r.iterations)
    # The first two 10° bends do not yield the strip at all.
    assert r10.iterations[0].true_deg == 0.0 and r10.iterations[1].true_deg == 0.0


def test_curvature_update_is_eq_5_13():
    r = algorithms.curvature(BendingCell(PB, seed=5), 45.0)
    for a, b in zip(r.iterations, r.iterations[1:]):
        expected = np.degrees(2 * np.arctan(np.tan(np.radians(a.commanded_deg) / 2)
                                            + np.tan(np.radians(a.error_deg) / 2)))
        assert b.commanded_deg == pytest.approx(expected)


def test_iteration_limit_is_reported():
    r = algorithms.proportional(BendingCell(PB, seed=0), 45.0, gain=0.1, max_iterations=3)
    assert r.status == "not_converged" and len(r.iterations) == 3 and not r.ok


def test_batch_statistics_like_table_5_4():
    # Table 5.4: ten parts at 30, 60, 90°: bender means within the tolerance, std well under 0.5°, the
    # protractor reading higher by the reference-plane bias.
    rows = run_batch(PB, [30.0, 60.0], parts=6, algorithm="proportional", seed=2, bound=10.0, gain=0.75)
    for row in rows:
        assert abs(row.mean_bender - row.target) <= 0.5 and row.std_bender < 0.3
        assert row.mean_protractor - row.mean_bender == pytest.approx(0.95, abs=0.3)
        assert row.outcomes == {"ok": 6} and row.status == "ok" and len(row.runs) == 6


def test_elapsed_time_accumulates_move_and_measurement():
    # Tables 5.2-5.5 record the time at each step: about 2.1-2.4 s per bend.
    r = algorithms.curvature(BendingCell(PB, seed=0), 45.0)
    times = [it.elapsed_s for it in r.iterations]
    assert np.all(np.diff(times) > 1.5) and 1.8 < times[0] < 2.6


def test_bad_input_names_the_argument():
    cell = BendingCell(PB)
    with pytest.raises(InputError, match="angle"):
        algorithms.curvature(cell, 190.0)
    with pytest.raises(InputError, match="tolerance"):
        algorithms.curvature(cell, 45.0, tolerance=0.0)
    with pytest.raises(InputError, match="gain"):
        algorithms.proportional(cell, 45.0, gain=2.0)
    with pytest.raises(InputError, match="bound"):
        algorithms.proportional(cell, 45.0, bound=-1.0)
    with pytest.raises(InputError, match="mode"):
        BenderArm(mode="fast")
    with pytest.raises(InputError, match="kp"):
        dataclasses.replace(BenderArm(), kp=30000)


def test_sinusoid_response_matches_the_closed_loop_frequency_response():
    # Fig 4.6: at 0.5 Hz the output is in phase and equal; at 7.95 Hz amplified and shifted. The core's
    # sampled loop against python-control's discrete closed loop evaluated on the unit circle.
    import control

    from axislab.design.plants import oei_bender_plant
    from axislab.design.servo_card import ServoCardFilter

    T = 1e-4
    cl = control.feedback(ServoCardFilter(kp=2000, kd=25000).tf(T) * control.sample_system(oei_bender_plant(), T, "zoh"), 1)
    for f in (0.5, 7.95):
        r = studies.sinusoid_response(f, cycles=20)
        g, lag = r.gain, r.phase_lag
        h = complex(cl(np.exp(2j * np.pi * f * T)))
        assert g == pytest.approx(abs(h), rel=2e-3)
        assert lag == pytest.approx(-np.degrees(np.angle(h)), abs=0.3)
    r05 = studies.sinusoid_response(0.5, cycles=20)
    assert abs(r05.gain - 1) < 0.01 and abs(r05.phase_lag) < 1.0


def test_low_gain_pd_leaves_a_steady_error():
    # Fig 4.3: Kp ≈ 5.4 (6 on the card), Kd = 25000: "rise time very good, but ... steady state error".
    m = studies.low_gain_step()
    assert 70 < m.final < 89


# --- The report, its protocol and bad input from Python ---------------------------------------------------

def test_bend_report_protocol_and_names():
    from axislab.bending import bend_report
    from axislab.results import QUANTITY_WORDS, has_unit_suffix, names_a_quantity

    r = bend_report(angles=[30, 30], seed=3)
    assert [x.name for x in r.results] == ["30deg", "30deg-2"]          # unique names for the files
    assert r.results[1].to_dict()["parameters"]["tolerance_deg"] == 0.5
    for run in r.results:
        cols = run.timeseries()
        assert list(cols)[0] == "time_s" and len({len(c) for c in cols.values()}) == 1
        assert np.all(np.diff(cols["time_s"]) > 0)                       # moves follow one another
        with unmanaged():   # bare figures: none is kept by pyplot
            assert set(run.figures()) == {"bends", "arm"}

    def keys(d):
        for k, v in d.items():
            yield k
            if isinstance(v, dict):
                yield from keys(v)
            if isinstance(v, list):
                for x in v:
                    if isinstance(x, dict):
                        yield from keys(x)

    assert QUANTITY_WORDS
    for res in r.to_dict()["results"]:
        for k in keys(res):
            assert not names_a_quantity(k) or has_unit_suffix(k), k


def test_batch_keeps_no_moves_and_the_statistics_follow_the_runs():
    from axislab.bending import BatchStatistics, bend_report

    r = bend_report(angles=[45], parts=3, seed=1)
    *runs, stats = r.results
    assert isinstance(stats, BatchStatistics) and [x.part for x in runs] == [1, 2, 3]
    assert all(x.timeseries() is None for x in runs) and r.timeseries() is None
    assert stats.bender == tuple(x.final_measured for x in runs)


def test_a_diverging_arm_stops_the_run():
    # At T = 5 ms the thesis's gains make the sampled loop unstable (python-control: |z| > 1).
    arm = BenderArm(period=5e-3, shaper=None, settle_time=3.0)
    r = algorithms.curvature(BendingCell(PB, arm=arm), 45.0)
    assert r.status == "diverged" and r.bends == 1 and not r.ok


@pytest.mark.parametrize("call,key", [
    (lambda: algorithms.curvature(BendingCell(PB), 45.0, max_iterations=0), "max_iterations"),
    (lambda: algorithms.curvature(BendingCell(PB), 45.0, max_iterations=10**400), "max_iterations"),
    (lambda: algorithms.curvature(BendingCell(PB), float("nan")), "angle"),
    (lambda: algorithms.curvature(BendingCell(PB), 10**400), "angle"),
    (lambda: algorithms.curvature("cell", 45.0), "cell"),
    (lambda: algorithms.proportional(BendingCell(PB), 45.0, tolerance=float("inf")), "tolerance"),
    (lambda: algorithms.proportional(BendingCell(PB), 45.0, gain=10**400), "gain"),
    (lambda: run_batch(PB, [30.0], parts=0), "parts"),
    (lambda: run_batch(PB, [30.0], parts=2, spread=-0.1), "spread"),
    (lambda: run_batch(PB, [30.0], parts=2, spread=float("nan")), "spread"),
    (lambda: run_batch(PB, [], parts=2), "angles"),
    (lambda: run_batch(PB, [30.0], parts=2, seed=-1), "seed"),
    (lambda: run_batch(PB, [30.0] * 100, parts=1000), "parts × angles × max_iterations"),
    (lambda: BenderArm(settle_time=1e6).move(0.0, 45.0), "period"),
    (lambda: BenderArm(speed=1e-9, shaper=None).move(0.0, 45.0), "period"),
    (lambda: BenderArm(period=1e300), "period"),
    (lambda: BenderArm(counts_per_revolution=0), "counts_per_revolution"),
    (lambda: BenderArm(kp=10**400), "kp"),
    (lambda: BenderArm(shaper_damping=1.0), "shaper_damping"),
    (lambda: BenderArm(period=5e-3).move(0.0, 45.0), "shaper"),              # no stable mode to shape
    (lambda: BendingCell(PB, seed=-1), "seed"),
    (lambda: BendingCell(PB, grip_time=float("nan")), "grip_time"),
    (lambda: ContinuityGauge(counts_per_revolution=float("inf")), "counts_per_revolution"),
    (lambda: ContinuityGauge(scatter=1e300), "scatter"),
    (lambda: ContinuityGauge().measure(30.0, 5), "rng"),
    (lambda: PB.sample(np.random.default_rng(0), 10.0), "spread"),
    (lambda: PB.springback_slope(45.0, 1e-300), "step"),
    (lambda: Material("m", 10**400), "yield_angle"),
    (lambda: studies.sinusoid_response(1e6), "frequency"),
    (lambda: studies.sinusoid_response(1.0, cycles=1e9), "cycles"),
    (lambda: studies.move_study(distance=0.0), "distance"),
    (lambda: studies.move_study(shapes={"x": {"wings": 2}}), "shapes['x']"),
    (lambda: studies.gain_limit("bronze", 45.0), "material"),
])
def test_bad_input_is_an_input_error_naming_the_parameter(call, key):
    with pytest.raises(InputError) as e:
        call()
    assert e.value.key == key


def test_bend_report_refuses_bad_overrides():
    from axislab.bending import bend_report, moves_report

    for kw, key in ((dict(parts=0), "parts"), (dict(parts=2.5), "parts"), (dict(parts=True), "parts"),
                    (dict(max_iterations=0), "max_iterations"), (dict(tolerance=0), "tolerance"),
                    (dict(spread=-1), "spread"), (dict(algorithm="bogus"), "algorithm"),
                    (dict(gain=0.5), "gain"), (dict(algorithm="proportional", gain=0), "gain"),
                    (dict(material="tin"), "material"), (dict(angles=[]), "angles"),
                    (dict(angles=["x"]), "angles[0]"), (dict(mode="fast"), "mode"), (dict(move="jump"), "move"),
                    (dict(shaper="zz"), "shaper"), (dict(hardening=1.0), "hardening"), (dict(seed=2.5), "seed")):
        with pytest.raises(InputError) as e:
            bend_report(**kw)
        assert e.value.key == key, kw
    with pytest.raises(InputError, match="scenario"):
        bend_report(42)
    with pytest.raises(InputError, match="distance"):
        moves_report(distance=float("inf"))
