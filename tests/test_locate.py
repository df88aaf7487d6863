"""The optical hole locator (Oei 1996, ``Oei (1996)`` ch. 7): overlap geometry, edges,
Table 7.1's direction of change, the normalised methods, and bad input."""

import math

import numpy as np
import pytest
from scipy import integrate

from axislab import InputError
from axislab.locate import (INCH, STUDY_METHODS, TABLE_7_1, TABLE_7_1_INTENSITIES, Casing, Hole,
                            Phototransistor, Scan, ScanLine, Sensor, autorange, disc_rectangle_overlap,
                            find_edges, gaussian_rectangle_overlap, intensity_study, measure_holes, scan)
from axislab.plot import unmanaged

THESIS_I = list(TABLE_7_1_INTENSITIES.values())  # the 500, 560, 580 mV rows, fitted to the x-hole column
MIL = 0.001 * INCH


@pytest.fixture(scope="module")
def thesis_study():
    return intensity_study(Casing.thesis(), THESIS_I, methods=STUDY_METHODS, seed=3)


@pytest.fixture(scope="module")
def wide_study():
    return intensity_study(Casing.thesis(), [0.6, 0.8, 1.0, 1.2, 1.4, 1.7, 2.0, 2.5], methods=STUDY_METHODS,
                           seed=4)


# --- Table 7.1 and section 7.3 -------------------------------------------------------------------------

def test_table_7_1_as_printed_grows_the_holes_and_shrinks_the_separations():
    # Table 7.1: mean of the five measurements per lamp setting (x hole, x sep, z hole, z sep).
    means = {mv: np.mean([r[2:] for r in TABLE_7_1 if r[0] == mv], axis=0) for mv in (500, 560, 580)}
    assert len(TABLE_7_1) == 15
    a, b, c = means[500], means[560], means[580]
    assert np.all(a[[0, 2]] < b[[0, 2]]) and np.all(b[[0, 2]] < c[[0, 2]])   # holes grow
    assert np.all(a[[1, 3]] > b[[1, 3]]) and np.all(b[[1, 3]] > c[[1, 3]])   # separations shrink
    # x hole + x separation = 0.050" at every setting: the pitch (0.036" + 0.015" in the text).
    assert [round(m[0] + m[1], 3) for m in (a, b, c)] == [0.050, 0.050, 0.050]


def test_half_range_reproduces_table_7_1_direction(thesis_study):
    # Section 7.3: "the measured dimensions of the holes grows bigger for higher intensities, while the
    # measured dimensions of the separations decreases" (Table 7.1), at the fixed 7.5 V of section 7.2.
    rows = thesis_study.like_table_7_1("half_range")
    for key, sign in (("x_hole_in", 1), ("z_hole_in", 1), ("x_separation_in", -1), ("z_separation_in", -1)):
        vals = [r[key] for r in rows]
        assert all(sign * (b - a) > 0.001 for a, b in zip(vals, vals[1:])), (key, vals)
    # Fitted: Table 7.1's x hole, 0.042", 0.044", 0.046".
    assert [r["x_hole_in"] for r in rows] == pytest.approx([0.042, 0.044, 0.046], abs=0.0003)
    # Predicted: its x separation, 0.008", 0.006", 0.004" (the model's pitch is the text's 0.051").
    assert [r["x_separation_in"] for r in rows] == pytest.approx([0.008, 0.006, 0.004], abs=0.0012)


def test_half_range_blur_is_symmetric_so_centres_and_pitch_hold(thesis_study):
    # Section 7.3: "opposite edges of the hole are equally 'blurred'": the midpoint stays put.
    for axis in ("x", "z"):
        assert thesis_study.variation("half_range", "centre", axis) < 0.5 * MIL
    for s in thesis_study.separations:
        assert abs(s.pitch - s.nominal_pitch) < 0.5 * MIL


def test_the_trend_needs_saturation(thesis_study):
    # Holes read larger than the true 0.036" only if 7.5 V is crossed with less than half the spot over
    # the hole: the unclipped output at full exposure is above 15 V (the hole's plateau is clipped).
    for r in thesis_study.select("half_range", "x"):
        assert r.saturated and r.width > 0.036 * INCH
    low = intensity_study(Casing.thesis(), [0.5], seed=3)
    r = low.select("half_range", "x")[0]
    assert not r.saturated and r.width < 0.036 * INCH


def test_local_swing_centre_varies_less_than_a_thousandth_of_an_inch(thesis_study, wide_study):
    # Required: over Table 7.1's intensities, and over a wider range where the fixed threshold loses holes.
    for st in (thesis_study, wide_study):
        for m in ("local_swing", "local_swing_autorange"):
            for axis, holes in (("x", (0, 1, 2)), ("z", (0, 3))):
                for h in holes:
                    assert st.variation(m, "centre", axis, h) < MIL, (m, axis, h)
    assert wide_study.variation("half_range", "centre", "x") == math.inf   # webs vanish at 7.5 V
    assert {r.status for r in wide_study.select("half_range", "x") if r.intensity >= 1.7} == {"merged"}


def test_width_error_is_much_smaller_with_the_detector_in_range(thesis_study, wide_study):
    # Section 7.3: "some means of normalizing the signal and keeping the detector in its operating range".
    for st in (thesis_study, wide_study):
        ranged = [abs(r.width_error) for r in st.rows if r.method == "local_swing_autorange"]
        assert max(ranged) < 0.25 * MIL
    fixed = [abs(r.width_error) for r in thesis_study.rows if r.method == "half_range"]
    assert min(fixed) > 5 * MIL
    assert thesis_study.variation("local_swing_autorange", "width") < 0.2 * MIL
    for s in thesis_study.separations:
        if s.method == "local_swing_autorange":
            assert abs(s.gap - s.nominal_gap) < 0.25 * MIL


def test_normalising_alone_changes_nothing_in_the_thesis_range(thesis_study):
    # Table 7.1's settings "fully swing between 0 and 15 volts": half the local swing is 7.5 V.
    for a, b in zip(thesis_study.select("half_range", "x"), thesis_study.select("local_swing", "x")):
        assert b.threshold == pytest.approx(7.5, abs=0.05)
        assert b.width == pytest.approx(a.width, abs=0.02 * MIL)


def test_local_swing_finds_dim_holes_the_fixed_threshold_misses():
    st = intensity_study(Casing.thesis(), [0.3], seed=2)
    assert {r.status for r in st.select("half_range", "x")} == {"missed"}   # peak 6.9 V < 7.5 V
    r = st.select("local_swing", "x")[0]
    assert r.status == "ok" and abs(r.width_error) < 0.25 * MIL


def test_smooth_saturation_also_reproduces_the_direction():
    st = intensity_study(Casing.thesis(), THESIS_I, circuit=Phototransistor(response="smooth"), seed=1)
    x = [r["x_hole_in"] for r in st.like_table_7_1()]
    s = [r["x_separation_in"] for r in st.like_table_7_1()]
    assert x[0] < x[1] < x[2] and s[0] > s[1] > s[2]


def test_window_floor_shrinks_holes_between_narrow_webs():
    # A 0.015" web is narrower than the 0.022" spot: never dark, so a floor at its minimum raises the
    # threshold above half the hole's light.
    st = intensity_study(Casing.thesis(), [1.0], methods=["local_swing_autorange"], seed=1, floor="window")
    middle = st.select("local_swing_autorange", "x", 1)[0]
    assert -5 * MIL < middle.width_error < -2 * MIL and abs(middle.centre_error) < 0.1 * MIL


# --- Edges (section 7.2's midpoint crossing, interpolated) ----------------------------------------------

def test_edges_exact_on_an_ideal_piecewise_linear_signal():
    # No blur, no noise: straight ramps between samples; the crossings are known in closed form.
    x = np.arange(0.0, 20.0, 0.37)
    corners = [0.0, 3.1, 5.3, 9.9, 11.2, 20.0]
    y = np.interp(x, corners, [0.0, 0.0, 15.0, 15.0, 0.0, 0.0])
    # y = 7.5 halfway up each ramp, provided each ramp has samples in its middle ...
    edges = find_edges(Scan(x, y), "half_range", hysteresis=0.0)
    expect = [(3.1 + 5.3) / 2, (9.9 + 11.2) / 2]
    # ... and linear interpolation is exact only if both neighbouring samples lie on the same ramp.
    assert [e.kind for e in edges] == ["rising", "falling"]
    assert [e.position for e in edges] == pytest.approx(expect, abs=1e-12)
    # Threshold t on a ramp from (a, 0) to (b, V): a + (b - a) t / V.
    e = find_edges(Scan(x, y), "half_range", threshold=3.0)
    assert e[0].position == pytest.approx(3.1 + 2.2 * 3.0 / 15.0, abs=1e-12)
    assert e[1].position == pytest.approx(11.2 - 1.3 * 3.0 / 15.0, abs=1e-12)
    # The local swing of a half-height copy: threshold 3.75 V, the same midpoints.
    local = find_edges(Scan(x, 0.5 * y), "local_swing", casing=None)
    assert [e.threshold for e in local] == [3.75, 3.75]
    assert [e.position for e in local] == pytest.approx(expect, abs=1e-12)


def test_inverted_output_gives_the_same_edges():
    x = np.linspace(0.0, 10.0, 101)
    y = np.interp(x, [0, 2, 4, 6, 8, 10], [0, 0, 15, 15, 0, 0])
    inv = Scan(x, 15.0 - y, circuit=Phototransistor(inverted=True))
    assert [e.position for e in find_edges(inv)] == pytest.approx([3.0, 7.0], abs=1e-12)


def test_hysteresis_ignores_noise_chatter():
    # A slow ramp with a fast ripple crosses 7.5 V several times per edge; one edge each must remain,
    # within ripple / slope of the ramp's own crossing.
    x = np.linspace(0.0, 1.0, 4001)
    y = np.interp(x, [0.0, 0.2, 0.4, 0.6, 0.8, 1.0], [0.0, 0.0, 15.0, 15.0, 0.0, 0.0])
    y = y + 0.3 * np.sin(2 * np.pi * 400 * x)
    assert len(find_edges(Scan(x, y), hysteresis=0.0)) > 2
    edges = find_edges(Scan(x, y), hysteresis=0.5)
    assert [e.kind for e in edges] == ["rising", "falling"]
    assert [e.position for e in edges] == pytest.approx([0.3, 0.7], abs=0.3 / 75)


def test_noiseless_linear_scan_finds_the_true_edges():
    # Out of saturation and without noise, half the swing is half the spot over the edge: the true edge.
    c = Casing.thesis()
    s = scan(c, Sensor(), Phototransistor(gain=10.0, noise=0.0), "z", -0.25 * INCH, 0.1 * INCH, 0.001 * INCH)
    m = measure_holes(s, "local_swing")
    for h in m.holes:
        assert abs(h.rising - h.nominal_centre + h.nominal_width / 2) < 1e-4 * MIL
        assert abs(h.falling - h.nominal_centre - h.nominal_width / 2) < 1e-4 * MIL
    # With the plateau exactly at the rail the fixed 7.5 V is that same midpoint.
    s = scan(c, Sensor(), Phototransistor(gain=15.0, noise=0.0), "z", -0.25 * INCH, 0.1 * INCH, 0.001 * INCH)
    for h in measure_holes(s).holes:
        assert abs(h.width_error) < 1e-4 * MIL


def test_noise_is_seeded():
    args = (Casing.thesis(), Sensor(), Phototransistor(), "x", -0.05 * INCH, 0.1 * INCH, 0.001 * INCH)
    a, b, c = scan(*args, seed=5), scan(*args, seed=5), scan(*args, seed=6)
    assert np.array_equal(a.signal, b.signal) and not np.array_equal(a.signal, c.signal)
    assert np.all((a.signal >= 0) & (a.signal <= 15))


def test_autorange_puts_the_peak_at_the_target():
    args = (Casing.thesis(), Sensor(), Phototransistor(), "x", -0.05 * INCH, 0.1 * INCH, 0.0005 * INCH)
    for intensity in (0.2, 1.0, 5.0):
        c = autorange(*args, intensity=intensity, target=0.6, seed=1)
        s = scan(*args[:2], c, *args[3:], intensity=intensity, seed=2)
        assert s.signal.max() == pytest.approx(9.0, abs=0.3)


# --- Overlap of the spot with the holes -----------------------------------------------------------------

def _overlap_by_quadrature(cx, cz, r, x0, x1, z0, z1):
    def chord(x):
        s = math.sqrt(max(r * r - (x - cx) ** 2, 0.0))
        return max(min(cz + s, z1) - max(cz - s, z0), 0.0)
    lo, hi = max(x0, cx - r), min(x1, cx + r)
    if hi <= lo:
        return 0.0
    kinks = [cx + k * math.sqrt(max(r * r - (z - cz) ** 2, 0.0)) for z in (z0, z1) for k in (-1, 1)]
    kinks = [p for p in kinks if lo < p < hi] or None
    return integrate.quad(chord, lo, hi, points=kinks, limit=200, epsabs=1e-13, epsrel=1e-12)[0]


def test_disc_rectangle_overlap_against_quadrature():
    rng = np.random.default_rng(0)
    for _ in range(200):
        cx, cz = rng.uniform(-1.5, 1.5, 2)
        r = rng.uniform(0.2, 1.5)
        x0, x1 = np.sort(rng.uniform(-2, 2, 2))
        z0, z1 = np.sort(rng.uniform(-2, 2, 2))
        got = float(disc_rectangle_overlap(cx, cz, r, x0, x1, z0, z1))
        assert got == pytest.approx(_overlap_by_quadrature(cx, cz, r, x0, x1, z0, z1), abs=1e-12)


def test_disc_over_a_straight_edge_is_a_circular_segment():
    r = 0.011 * INCH
    for d in np.linspace(-0.99, 0.99, 23) * r:
        # Edge at x = d, hole beyond it: the segment r² acos(d/r) - d sqrt(r² - d²).
        seg = r * r * math.acos(d / r) - d * math.sqrt(r * r - d * d)
        got = float(disc_rectangle_overlap(0.0, 0.0, r, d, 1.0, -1.0, 1.0))
        assert got == pytest.approx(seg, rel=1e-12, abs=1e-20)


def test_gaussian_overlap_against_quadrature():
    s, (cx, cz), (x0, x1, z0, z1) = 0.7, (0.2, -0.1), (-0.5, 1.1, -0.3, 0.4)
    pdf = lambda z, x: math.exp(-((x - cx) ** 2 + (z - cz) ** 2) / (2 * s * s)) / (2 * math.pi * s * s)  # noqa: E731
    ref = integrate.dblquad(pdf, x0, x1, z0, z1, epsabs=1e-12)[0]
    assert float(gaussian_rectangle_overlap(cx, cz, s, x0, x1, z0, z1)) == pytest.approx(ref, abs=1e-10)


def test_fraction_of_the_spot_over_the_casing():
    c = Casing.thesis()
    r = Sensor().spot_diameter / 2
    assert float(c.fraction(0.0, 0.0, r)) == pytest.approx(1.0)            # inside hole 0
    assert float(c.fraction(0.018 * INCH, 0.0, r)) == pytest.approx(0.5)   # on its edge
    # In the middle of a 0.015" web the 0.0221" spot overlaps both neighbours by 0.00355".
    d = 0.0075 * INCH
    seg = r * r * math.acos(d / r) - d * math.sqrt(r * r - d * d)
    assert float(c.fraction(0.0255 * INCH, 0.0, r)) == pytest.approx(2 * seg / (math.pi * r * r), rel=1e-9)


# --- Bad input names the key ----------------------------------------------------------------------------

@pytest.mark.parametrize("make,key", [
    (lambda: Sensor(aperture=-0.02 * INCH), "aperture"),
    (lambda: Sensor(standoff=-0.01 * INCH), "standoff"),
    (lambda: Sensor(profile="square"), "profile"),
    (lambda: Phototransistor(gain=0), "gain"),
    (lambda: Phototransistor(dark=20.0), "dark"),
    (lambda: Casing([Hole((0, 0), (1e-3, 1e-3)), Hole((0.9e-3, 0.5e-3), (1e-3, 1e-3))]), "holes[1]"),
    (lambda: Hole((0, 0), (0.0, 1e-3)), "size[0]"),
    (lambda: scan(Casing.thesis(), Sensor(), Phototransistor(), "x", 0, 0.004, -1e-5), "step"),
    (lambda: scan(Casing.thesis(), Sensor(), Phototransistor(), "y", 0, 0.004, 1e-5), "axis"),
    (lambda: scan(Casing.thesis(), Sensor(), Phototransistor(), "x", 0.01, 0.02, 1e-5), "start"),
    (lambda: scan(Casing.thesis(), Sensor(), Phototransistor(), "x", -0.01, 0.01, 1e-5, at=0.01), "at"),
    (lambda: scan(Casing.thesis(), Sensor(), Phototransistor(), "x", -0.002, 0.004, 1e-5, intensity=0), "intensity"),
    (lambda: intensity_study(Casing.thesis(), [1.0, -1.0]), "intensities[1]"),
    (lambda: intensity_study(Casing.thesis(), [1.0], methods=["midpoint"]), "methods[0]"),
    (lambda: ScanLine("x", 0.01, 0.0, 1e-5), "stop"),
])
def test_bad_input_names_the_key(make, key):
    with pytest.raises(InputError) as e:
        make()
    assert e.value.key == key and isinstance(e.value, ValueError)


# --- Results, statuses and budgets --------------------------------------------------------------------------

def test_study_results_follow_the_protocol(thesis_study):
    from axislab.locate import IntensitySpread, LocatorSetup, ScanMeasurement, Table71Comparison
    from axislab.results import has_unit_suffix, names_a_quantity

    res = thesis_study.results()
    assert isinstance(res[0], LocatorSetup) and isinstance(res[-2], Table71Comparison)
    assert isinstance(res[-1], IntensitySpread)
    scans = res[1:-2]
    assert all(isinstance(m, ScanMeasurement) for m in scans) and len(scans) == 2 * 3 * 3
    names = [r.name for r in res]
    assert len(set(names)) == len(names)                       # one file name per result
    assert thesis_study.status == "ok" and all(r.ok for r in res)

    def keys(d):
        for k, val in d.items():
            yield k
            for x in val if isinstance(val, list) else [val]:
                if isinstance(x, dict):
                    yield from keys(x)

    for r in res:
        for k in keys(r.to_dict()):
            assert not names_a_quantity(k) or has_unit_suffix(k), k
    with unmanaged():   # bare figures: none is kept by pyplot
        assert set(scans[0].figures()) == {"signal"}


def test_a_lost_hole_makes_the_scan_not_ok(wide_study):
    lost = [m for m in wide_study.results()[1:-2] if not m.ok]
    # The fixed threshold merges the x holes from I = 1.7 (the webs never fall below 7.5 V).
    assert {(m.method, m.axis, m.intensity) for m in lost} == {("half_range", "x", i) for i in (1.7, 2.0, 2.5)}
    assert all(m.status == "lost" for m in lost) and wide_study.status == "lost"


def test_a_study_beyond_the_budget_is_refused_before_it_scans():
    from axislab.locate.study import MAX_STUDY_SAMPLES, study_samples

    lines = [ScanLine("x", -0.05 * INCH, 0.15 * INCH, 1e-4 * INCH)]       # 2001 samples
    # The fixed-gain scan plus the autoranged one with its 60 pre-scans: 2001 × 200 × 62 = 24.8e6 > 2e7.
    # (stop - start) / step is 2000 to rounding of the inch conversion: rel 1e-12.
    assert study_samples(lines, [1.0] * 200, STUDY_METHODS) == pytest.approx(2001 * 200 * 62, rel=1e-12)
    assert study_samples(lines, [1.0] * 200, STUDY_METHODS) > MAX_STUDY_SAMPLES
    assert study_samples(lines, [1.0] * 200, ["half_range"]) == pytest.approx(2001 * 200, rel=1e-12)
    with pytest.raises(InputError) as e:
        intensity_study(Casing.thesis(), [1.0] * 200, lines=lines, methods=STUDY_METHODS)
    assert e.value.key == "lines × intensities × scans" and "samples" in str(e.value)


@pytest.mark.parametrize("make,key", [
    (lambda: scan("casing", Sensor(), Phototransistor(), "x", -0.002, 0.004, 1e-5), "casing"),
    (lambda: scan(Casing.thesis(), None, Phototransistor(), "x", -0.002, 0.004, 1e-5), "sensor"),
    (lambda: scan(Casing.thesis(), Sensor(), 2.5, "x", -0.002, 0.004, 1e-5), "circuit"),
    (lambda: scan(Casing.thesis(), Sensor(), Phototransistor(), "x", -0.002, 0.004, 1e-5, seed=-1), "seed"),
    (lambda: scan(Casing.thesis(), Sensor(), Phototransistor(), "x", -0.002, 0.004, 1e-5, intensity=1e300),
     "intensity"),
    (lambda: find_edges("scan"), "scan"),
    (lambda: measure_holes(None), "scan"),
    (lambda: Scan([0, 1, 2], [0, float("inf"), 0]), "signal"),
    (lambda: Scan([0, 1, 2], [0, "x", 0]), "signal"),
    (lambda: Casing.grid(10**400, 1, 1e-3, 1e-3, 0, 0), "rows"),
    (lambda: Casing.grid(2, 2, 1e-3, 1e-3, 0, 0, origin="x"), "origin"),
    (lambda: Casing.thesis().fraction(float("nan"), 0.0, 1e-4), "x"),
    (lambda: Casing.thesis().fraction(0.0, 0.0, 1e300), "radius"),
    (lambda: Hole((10**400, 0), (1e-3, 1e-3)), "centre[0]"),
    (lambda: Phototransistor().output("x"), "light"),
    (lambda: Sensor(half_angle=1e300), "half_angle"),
    (lambda: intensity_study(Casing.thesis(), [1.0], lines=[0]), "lines[0]"),
    (lambda: intensity_study(Casing.thesis(), [1.0], seed="x"), "seed"),
    (lambda: intensity_study(None, [1.0]), "casing"),
    (lambda: autorange(Casing.thesis(), Sensor(), Phototransistor(), "x", -0.002, 0.004, 1e-5, max_tries=0),
     "max_tries"),
])
def test_bad_arguments_are_input_errors_naming_the_parameter(make, key):
    with pytest.raises(InputError) as e:
        make()
    assert e.value.key == key
