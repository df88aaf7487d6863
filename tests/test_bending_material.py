"""The strip's moment-curvature law, springback and measurement (Oei 1996, ch. 5)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from axislab import InputError
from axislab.bending.material import MATERIALS, Material, Strip
from axislab.bending.measure import ContinuityGauge

PB = MATERIALS["phosphor-bronze"]


def test_elastic_below_yield_springs_back_fully():
    # Fig 5.1 segment OA: below the yield moment the strip returns to straight.
    m = Material("m", 20.0, 0.05)
    assert m.unloaded_angle(19.9) == 0.0
    assert m.unloaded_angle(20.5) > 0.0


def test_moment_curvature_shape():
    # Fig 5.1: m = k to yield, then toward the fully plastic 3/2 M_y (h = 0); continuous, with the
    # elastic slope, at yield.
    m = Material("m", 20.0, 0.0)
    assert float(m.moment(1.0)) == pytest.approx(1.0)
    assert float(m.moment(1.0 + 1e-9)) == pytest.approx(1.0, abs=1e-8)
    assert float(m.moment(1e6)) == pytest.approx(1.5, abs=1e-9)
    k = np.linspace(1, 50, 500)
    assert np.all(np.diff(m.moment(k)) > 0)
    # With hardening the slope beyond yield tends to h (the hardening modulus over EI).
    h = Material("h", 20.0, 0.1)
    assert float(h.moment(1001.0) - h.moment(1000.0)) == pytest.approx(0.1, rel=1e-3)


def test_unloading_is_parallel_to_the_elastic_line():
    # BC parallel to OA: unloaded curvature = loaded curvature - M/EI, i.e. k - m(k) in these units.
    k = float(PB.curvature(60.0))
    s = Strip(PB)
    s.bend(60.0)
    assert s.unloaded_curvature == pytest.approx(k - float(PB.moment(k)))


def test_eq_5_10_maps_angle_and_curvature():
    # eq 5.10: ρ⁻¹ = r⁻¹ tan(Θ/2): zero at 0°, infinite at 180°, and invertible.
    assert float(PB.curvature(0.0)) == 0.0
    assert float(PB.curvature(179.999)) > 1e4
    for a in (5.0, 45.0, 120.0):
        assert float(PB.angle(PB.curvature(a))) == pytest.approx(a)
    # The yield angle is where k = 1.
    assert float(PB.curvature(PB.yield_angle)) == pytest.approx(1.0)


def test_calibration_reproduces_the_thesis_first_bend():
    # Section 5.4.2, Tables 5.2, 5.3, 5.5: a first 45° bend springs back to about 14°.
    for h in (0.0, 0.05, 0.2):
        m = Material.calibrated("c", 45.0, 14.0, h)
        assert m.unloaded_angle(45.0) == pytest.approx(14.0, abs=1e-9)


def test_phosphor_bronze_fits_table_5_5():
    # Table 5.5: overbends 45, 69.84, 73.26, 73.89 gave 13.91, 40.71, 44.35, 44.93. The named material was
    # fitted to these four bends (so this checks the fit, not an independent prediction): within 0.4°.
    measured = [13.91, 40.71, 44.35, 44.93]
    for c, u in zip((45.0, 69.84, 73.26, 73.89), measured):
        assert PB.unloaded_angle(c) == pytest.approx(u, abs=0.4)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(1.0, 150.0), min_size=1, max_size=8), st.floats(5.0, 40.0), st.floats(0.0, 0.3))
def test_only_bending_further_changes_the_part(angles, yield_angle, hardening):
    # Section 5.2 / the issue: reloading is elastic until the previous largest moment is passed.
    s = Strip(Material("m", yield_angle, hardening))
    best = 0.0
    for a in angles:
        before = s.angle
        after = s.bend(a)
        if a <= best:
            assert after == before
        else:
            assert after >= before
        # Springback never makes the part bend past what it was held at.
        assert after <= max(best, a) + 1e-9
        best = max(best, a)
    # The end state depends only on the largest angle it was held at.
    fresh = Strip(Material("m", yield_angle, hardening))
    assert fresh.bend(best) == pytest.approx(s.angle)


def test_springback_slope_matches_its_closed_form():
    # dΘu/dΘc = (1 - m'(k)) (s² + k²)/(s² + k_u²) from eq 5.10 and the unloading line.
    for m in (PB, MATERIALS["spring-temper"], Material("p", 24.0, 0.0)):
        for c in (40.0, 60.0, 90.0):
            s, k = m.scale, float(m.curvature(c))
            ku = k - float(m.moment(k))
            dm = (1 - m.hardening) / k**3 + m.hardening
            closed = (1 - dm) * (s * s + k * k) / (s * s + ku * ku)
            assert m.springback_slope(c) == pytest.approx(closed, rel=1e-5)


def test_gauge_average_removes_the_gap_error_for_any_segment_length():
    # eqs 5.1-5.2: the two readings are off by ∓ε = ∓asin(g/2l); their mean is the angle.
    rng = np.random.default_rng(0)
    for length in (3e-3, 6e-3, 20e-3):
        g = ContinuityGauge(gap=0.5e-3, segment_length=length, bias=0.0, scatter=0.0, counts_per_revolution=10**7)
        eps = math.degrees(math.asin(0.25e-3 / length))
        assert g.gap_error == pytest.approx(eps)
        m = g.measure(37.3, rng)
        assert m.lost == pytest.approx(37.3 - eps, abs=1e-4) and m.regained == pytest.approx(37.3 + eps, abs=1e-4)
        assert m.angle == pytest.approx(37.3, abs=1e-4)


def test_gauge_bias_and_scatter_like_table_5_1():
    # Table 5.1: the bender reads 0.95° low with 0.064° standard deviation.
    g = ContinuityGauge()
    rng = np.random.default_rng(1)
    errors = [65.5 - g.measure(65.5, rng).angle for _ in range(4000)]
    assert np.mean(errors) == pytest.approx(0.95, abs=0.01)
    assert np.std(errors) == pytest.approx(0.064, abs=0.01)


def test_bad_material_and_gauge_name_the_argument():
    with pytest.raises(InputError, match="yield_angle"):
        Material("m", 0.0)
    with pytest.raises(InputError, match="hardening"):
        Material("m", 20.0, -0.1)
    with pytest.raises(InputError, match="hardening"):
        Material("m", 20.0, 1.0)
    with pytest.raises(InputError, match="commanded"):
        PB.unloaded_angle(190.0)
    with pytest.raises(InputError, match="gap"):
        ContinuityGauge(gap=0.02, segment_length=6e-3)


def test_the_fitted_material_predicts_table_5_1():
    # An independent check: fitted to Table 5.5's 45° bends only, the material predicts the springback
    # of Table 5.1's 90° bends, which the protractor read at 65.80° on average (65.25-66.33).
    assert PB.unloaded_angle(90.0) == pytest.approx(65.80, abs=1.0)


def test_no_strip_springs_back_with_a_slope_near_table_5_2s_below_90_degrees():
    # docs/bending.md: Table 5.2's local slope of 2.1 fits no elastic-plastic strip. The steepest slope
    # d(unloaded)/d(commanded) below 90° over yield angles and hardenings is 1.60 (yield 50°, h = 0, near
    # 90°), which an earlier version of the page gave as 1.35: the scan must find it, and nothing near 2.1.
    steepest = 0.0
    for y in range(2, 90, 2):
        for h in (0.0, 0.05, 0.2, 0.5, 0.9):
            m = Material("scan", float(y), h)
            for c in [float(x) for x in range(y + 1, 90)] + [89.9]:
                steepest = max(steepest, m.springback_slope(c))
    assert 1.55 < steepest < 1.65 < 2.1
    assert Material("scan", 50.0, 0.0).springback_slope(89.9) > 1.35     # the page's old bound is broken
