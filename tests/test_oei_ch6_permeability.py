"""Oei (1996) section 6.3-6.4: axislab's permeabilities beside Tables 6.1-6.2, the thesis's method run
from the thesis's own permeabilities beside Table 6.3, and the B-H curve Table 6.1 implies (issue 13).

Reference values: the tables as printed (transcribed here from the thesis, not read from the package),
FEMM 4.2's 1018 points, and the thesis's equations written out again in this file.
"""

import math
import warnings

import numpy as np
import pytest
from scipy.integrate import IntegrationWarning
from scipy.interpolate import PchipInterpolator
from scipy.optimize import brentq, minimize, minimize_scalar

from axislab.magnet import magnet_report
from axislab.magnet.bh import load_curves
from axislab.magnet.circuit import (DISC_READINGS, INCH, LBF, PotCore, _disc_mmf, circuit_force, disc_reluctance,
                                    force_from_permeabilities, gap_flux_densities, thesis_force)
from axislab.magnet.thesis_tables import CURVE_NAME, implied_curve, implied_points, thesis_tables

MU0 = 4e-7 * math.pi
N, X = 200, 0.010 * INCH
# Fig 6.6 / section 6.2: r1 = 1 in, winding space to r2 = 2 in, ring to r3 = 3 in; depth and discs 1 in.
R1, R2, R3, T = INCH, 2 * INCH, 3 * INCH, INCH
A1, A2 = math.pi * R1**2, math.pi * (R3**2 - R2**2)
# Tables 6.1, 6.2, 6.3 as printed: current [A]: (μ6, μ4, μ2 [H/m], force [lbf]).
TABLES = {0.50: (2.1436e-3, 7.1359e-4, 1.4286e-3, 24.1), 0.75: (1.5270e-3, 7.9896e-4, 1.1630e-3, 53.2),
          1.00: (1.2694e-3, 9.3108e-4, 1.1003e-3, 94.6), 1.25: (1.0879e-3, 1.4374e-3, 1.2627e-3, 144.3),
          1.50: (9.0235e-4, 2.5131e-3, 1.7077e-3, 196.9), 1.75: (7.9592e-4, 4.8630e-3, 2.8294e-3, 256.7),
          2.00: (6.6566e-4, 3.6124e-3, 2.1390e-3, 323.8), 2.25: (5.5550e-4, 2.8274e-3, 1.6915e-3, 395.3),
          2.50: (5.2341e-4, 2.3696e-3, 1.4465e-3, 472.1), 2.75: (4.2032e-4, 2.1048e-3, 1.2626e-3, 530.0),
          3.00: (3.8513e-4, 1.8918e-3, 1.1385e-3, 613.0)}
CURRENTS = sorted(TABLES)
# FEMM 4.2's 1018 steel (B [T], H [A/m]): the curve axislab uses for "mild steel (0.2 % carbon)".
FEMM_1018 = ([0, 0.2503, 0.925, 1.25, 1.39, 1.525, 1.71, 1.87, 1.955, 2.02, 2.11, 2.225, 2.43],
             [0, 238.73, 795.78, 1591.55, 2387.33, 3978.88, 7957.75, 15915.5, 23873.25, 39788.75, 79577.5,
              159155, 318310])


def b6_b4(i, mu6, mu4, l=T, t2=T):
    """Eqs 6.25-6.28 as printed: B6 = μ0 H1, B4 = μ0 H3."""
    h1 = N * i / ((1 + A1 / A2) * X + MU0 / mu6 * (2 * l + (1 + A1 / A2) * t2))
    h3 = N * i / ((1 + A2 / A1) * X + MU0 / mu4 * (2 * l + (1 + A2 / A1) * t2))
    return MU0 * h1, MU0 * h3


def eq_6_37_lbf(i, reluctance):
    return 0.5 * i * i * N * N / (MU0 * reluctance**2) * (A1 + A2) / (A1 * A2) / LBF


def r_iron_without_discs(mu6, mu4):
    """Eq 6.33 without the discs: R1 + R3 (air) + R6 + R4 (core, ring)."""
    return X / (MU0 * A1) + X / (MU0 * A2) + T / (mu6 * A1) + T / (mu4 * A2)


# Each reading of one disc's reluctance (eq 6.33's R2 = R5 = "1/(μ 2π t1)") as a geometric factor [1/m].
RM = 0.5 * (R2 + R3)
READINGS = {"log": math.log(RM / (R1 / 2)) / (2 * math.pi * T), "log_rim": math.log(RM / R1) / (2 * math.pi * T),
            "log_full": math.log(R3 / R1) / (2 * math.pi * T), "log_window": math.log(R2 / R1) / (2 * math.pi * T),
            "printed_m": 1 / (2 * math.pi * T), "printed_in": INCH / (2 * math.pi * T),
            "rim_area": (RM - R1 / 2) / (2 * math.pi * R1 * T), "core_area": (RM - R1 / 2) / A1, "none": 0.0}
# The largest |force / Table 6.3 - 1| over the 11 currents, per reading (docs/magnet.md), to 0.1 %.
WORST = {"log": 0.235, "log_rim": 0.290, "log_full": 0.275, "log_window": 0.308, "printed_m": 0.283,
         "printed_in": 0.365, "rim_area": 0.206, "core_area": 0.292, "none": 0.368}


# docs/magnet.md's table: the force [lbf] at 0.5, 1, 1.75 and 3 A per reading, to 0.1 lbf.
CELLS = {"log": (25.8, 93.4, 317.0, 650.1), "log_rim": (28.2, 104.1, 331.0, 712.1),
         "log_full": (27.5, 101.1, 327.3, 695.0), "log_window": (29.0, 107.9, 335.8, 734.0),
         "printed_m": (27.9, 102.7, 329.3, 704.2), "printed_in": (31.7, 120.6, 350.5, 805.8),
         "rim_area": (24.7, 88.2, 309.5, 618.6), "core_area": (19.7, 67.0, 274.8, 488.5),
         "none": (31.8, 121.1, 351.1, 808.8)}


def thesis_method_from_tables(reading):
    out = {}
    for i, (mu6, mu4, mu2, _) in TABLES.items():
        out[i] = eq_6_37_lbf(i, r_iron_without_discs(mu6, mu4) + 2 * READINGS[reading] / mu2)
    return out


def test_every_reading_of_the_disc_reluctance_misses_table_6_3_by_more_than_20_percent():
    # Section 6.4: eq 6.37 with eq 6.33 and Tables 6.1-6.2's μ6, μ4, μ2 = μ5, beside Table 6.3.
    assert set(READINGS) == set(DISC_READINGS)
    for reading, worst in WORST.items():
        forces = thesis_method_from_tables(reading)
        errors = {i: forces[i] / TABLES[i][3] - 1 for i in CURRENTS}
        assert max(abs(e) for e in errors.values()) == pytest.approx(worst, abs=0.001), reading
        assert max(abs(e) for e in errors.values()) > 0.20, reading
        assert [round(forces[i], 1) for i in (0.5, 1.0, 1.75, 3.0)] == list(CELLS[reading]), reading
        # axislab's eq 6.33/6.37 with that reading gives the same forces.
        for i, (mu6, mu4, mu2, _) in TABLES.items():
            f = force_from_permeabilities(PotCore(), N, i, X, mu6, mu4, mu2, disc=reading) / LBF
            assert f == pytest.approx(forces[i], rel=1e-12), (reading, i)
    # The default reading (axislab's) at 1 A and at 1.75 A, where Table 6.1's μ4 peaks (3869.8 μ0).
    log = thesis_method_from_tables("log")
    assert log[1.0] == pytest.approx(93.4, abs=0.05) and log[1.75] == pytest.approx(317.0, abs=0.05)
    # The bulge at Table 6.1's μ4 peak: +23 % at 1.75 A against +2 % at 0.75 A.
    assert round(log[1.75] / TABLES[1.75][3] - 1, 2) == 0.23 and round(log[0.75] / TABLES[0.75][3] - 1, 2) == 0.02
    # Table 6.3 has no bulge: its force over i² falls from 96.4 to 68.1 lbf/A², never rising by more
    # than its rounding (0.05 lbf / i²: 0.09 lbf/A² at 0.75 A).
    per_i2 = [TABLES[i][3] / i**2 for i in CURRENTS]
    assert (round(per_i2[0], 1), round(per_i2[-1], 1)) == (96.4, 68.1)
    assert all(b - a < 0.05 / i**2 for a, b, i in zip(per_i2, per_i2[1:], CURRENTS))


def test_no_disc_factor_at_all_brings_the_tables_within_15_percent_of_table_6_3():
    # The discs as any constant factor G [1/m] over μ2 (both discs): the best G still leaves 15.6 % at
    # some current; a fit of G/μ6 or G/μ4 does no better (18.0 %, 25.1 %). The culprit is the shape: the
    # tables' μ4 peak at 1.75 A gives a bump that Table 6.3 does not have.
    def worst(g, mu_index):
        return max(abs(eq_6_37_lbf(i, r_iron_without_discs(v[0], v[1]) + g / v[mu_index]) / v[3] - 1)
                   for i, v in TABLES.items())

    best = {k: minimize_scalar(lambda g: worst(g, k), bounds=(0, 500), method="bounded", options={"xatol": 1e-6})
            for k in (2, 0, 1)}
    assert best[2].fun == pytest.approx(0.156, abs=0.001) and best[2].x == pytest.approx(33.7, abs=0.2)
    assert best[0].fun == pytest.approx(0.180, abs=0.001) and best[1].fun == pytest.approx(0.251, abs=0.001)
    # The best G is 1.67 times the default reading's 2 ln(5)/(2π t) for the two discs: discs 0.60 in thick.
    assert best[2].x / (2 * READINGS["log"]) == pytest.approx(1.67, abs=0.01)
    assert 2 * math.log(5) / (2 * math.pi * best[2].x) / INCH == pytest.approx(0.60, abs=0.01)

    # Free the core's and the ring's length t2 as well (R6 = t2/(μ6 A1), R4 = t2/(μ4 A2)): the best pair
    # (about 1.8 in and G = 6.4 m⁻¹) still leaves 10.5 %.
    def worst2(p):
        t2, g = abs(p[0]), abs(p[1])
        return max(abs(eq_6_37_lbf(i, X / (MU0 * A1) + X / (MU0 * A2) + t2 / (v[0] * A1) + t2 / (v[1] * A2)
                                   + g / v[2]) / v[3] - 1) for i, v in TABLES.items())

    fits = [minimize(worst2, x0, method="Nelder-Mead", options={"xatol": 1e-9, "fatol": 1e-11, "maxiter": 20000})
            for x0 in ([T, 30.0], [2 * T, 10.0], [0.4 * T, 40.0], [4 * T, 1.0])]
    fit = min(fits, key=lambda r: r.fun)
    assert fit.fun == pytest.approx(0.105, abs=0.002) and abs(fit.x[0]) / INCH == pytest.approx(1.8, abs=0.1)
    assert abs(fit.x[1]) == pytest.approx(6.4, abs=0.3)


def _independent_1018_permeabilities(i):
    """μ6, μ4, μ2 by the thesis's method on FEMM's 1018, written again: PCHIP H(B), μ = 1/H'(B)."""
    h_of_b = PchipInterpolator(*FEMM_1018)
    dh = h_of_b.derivative()
    out = []
    for k in (0, 1):
        def mismatch(u):
            m = math.exp(u)
            return math.log(1.0 / float(dh(b6_b4(i, m, m)[k]))) - u
        out.append(math.exp(brentq(mismatch, math.log(MU0), math.log(1e5 * MU0), xtol=1e-12)))
    return out[0], out[1], 0.5 * (out[0] + out[1])


# axislab's μ/μ0 on 1018 beside Tables 6.1-6.2 (docs/magnet.md's table), to the unit.
AXISLAB_1018 = {0.50: (1028, 815, 921), 0.75: (1204, 823, 1014), 1.00: (1062, 835, 948), 1.25: (841, 850, 845),
                1.50: (668, 868, 768), 1.75: (523, 891, 707), 2.00: (421, 961, 691), 2.25: (355, 1030, 692),
                2.50: (309, 1092, 701), 2.75: (275, 1144, 709), 3.00: (249, 1181, 715)}


def test_axislab_permeabilities_on_1018_beside_tables_6_1_and_6_2():
    steel = load_curves()["1018 steel"]
    ratios = {}
    for i, (mu6, mu4, mu2, _) in TABLES.items():
        s = thesis_force(PotCore(), steel, N, i, X)
        p = s.permeabilities
        ref = _independent_1018_permeabilities(i)
        # axislab's slope is a central difference (±1e-4 T) on the same PCHIP: 1e-4 relative.
        for got, want in zip((p["mu6"], p["mu4"], p["mu2"]), ref):
            assert got == pytest.approx(want, rel=1e-4), i
        assert [round(m / MU0) for m in ref] == list(AXISLAB_1018[i]), i
        ratios[i] = (ref[0] / mu6, ref[1] / mu4, ref[2] / mu2)
    # The two examples: μ6/μ0 1028 against 1705.8 at 0.5 A, μ4/μ0 891 against 3869.8 at 1.75 A.
    assert ratios[0.5][0] == pytest.approx(0.603, abs=0.001) and ratios[1.75][1] == pytest.approx(0.230, abs=0.001)
    # Within 10 % of Table 6.1 only where the curves happen to cross: μ6 from 0.75 to 1.5 A, μ4 at 1 A.
    close6 = [i for i in CURRENTS if abs(ratios[i][0] - 1) < 0.10]
    close4 = [i for i in CURRENTS if abs(ratios[i][1] - 1) < 0.15]
    assert close6 == [0.75, 1.0, 1.25, 1.5] and close4 == [1.0]


def test_1018_thesis_method_lies_within_10_percent_of_table_6_3_by_coincidence():
    # docs/magnet.md: closer to Table 6.3 (10.2 % at worst, 2.5 A) than the thesis's own μ come (23.5 %),
    # with permeabilities that differ from Table 6.1 by up to 4.3x; 1018's slope peaks near 1204 μ0.
    steel = load_curves()["1018 steel"]
    errors = {i: thesis_force(PotCore(), steel, N, i, X).force / LBF / TABLES[i][3] - 1 for i in CURRENTS}
    worst = max(errors, key=lambda i: abs(errors[i]))
    assert worst == 2.5 and abs(errors[worst]) == pytest.approx(0.102, abs=0.001)
    b = np.linspace(0, 2.4, 24001)
    assert float(np.max(steel.differential_permeability(b))) / MU0 == pytest.approx(1204, abs=2)


def test_table_6_1_puts_the_core_at_0_5_A_below_the_ring_at_2_5_A():
    # Why no physical curve gives Table 6.1: for any l, t2 >= 0 (eqs 6.27-6.28's lengths) the core at
    # 0.5 A (1705.8 μ0) sits at a lower B than the ring at 2.5 A (1885.7 μ0), both past the slope's
    # peak (μ6 falls with current everywhere; μ4 falls from 1.75 A on). A slope that rises to one peak
    # and then falls cannot be lower at the lower B. Without iron (l = t2 = 0) both are at
    # μ0 N i/((1 + A1/A2) x) = 0.4123 T.
    for l in np.linspace(0, 5 * INCH, 11):
        for t2 in np.linspace(0, 5 * INCH, 11):
            if l == t2 == 0:
                continue
            core = b6_b4(0.5, TABLES[0.5][0], TABLES[0.5][1], l, t2)[0]
            ring = b6_b4(2.5, TABLES[2.5][0], TABLES[2.5][1], l, t2)[1]
            assert core < ring, (l, t2)
    gap_only = MU0 * N * 0.5 / ((1 + A1 / A2) * X)
    assert gap_only == pytest.approx(0.4123, abs=1e-4)
    assert b6_b4(0.5, 1.0, 1.0, 0.0, 0.0)[0] == pytest.approx(gap_only, rel=1e-3)


def test_secant_reading_of_table_6_1_has_no_curve():
    # If μ were B/H: the ring at 1.5 A and at 1.75 A would give H = B/μ4 = 92.3 and 57.4 A/m while B
    # rises from 0.232 to 0.279 T - no B-H curve does that (so the thesis's "slope" is the reading).
    (b15, b175) = (b6_b4(i, TABLES[i][0], TABLES[i][1])[1] for i in (1.5, 1.75))
    h15, h175 = b15 / TABLES[1.5][1], b175 / TABLES[1.75][1]
    assert (round(b15, 3), round(b175, 3)) == (0.232, 0.279)
    assert (round(h15, 1), round(h175, 1)) == (92.3, 57.4)
    for l in np.linspace(0, 5 * INCH, 11):    # whatever eqs 6.27-6.28's lengths are
        b15, b175 = (b6_b4(i, TABLES[i][0], TABLES[i][1], l, l)[1] for i in (1.5, 1.75))
        assert b175 > b15 and b175 / TABLES[1.75][1] < b15 / TABLES[1.5][1]


def test_implied_curve_reproduces_tables_6_1_and_6_2():
    curve = implied_curve()
    assert curve.name == CURVE_NAME
    for i, (mu6, mu4, mu2, _) in TABLES.items():
        s = thesis_force(PotCore(), curve, N, i, X)
        p = s.permeabilities
        assert s.converged, i
        # The tables print 5 digits; the curve's slope is read by a ±1e-4 T central difference: 5e-4.
        assert p["mu6"] == pytest.approx(mu6, rel=5e-4) and p["mu4"] == pytest.approx(mu4, rel=5e-4), i
        assert p["mu2"] == pytest.approx(mu2, rel=5e-4), i
        # At the table's permeabilities the core and the ring are where eqs 6.25-6.28 put them.
        b6, b4 = b6_b4(i, mu6, mu4)
        assert np.allclose(gap_flux_densities(PotCore(), N, i, X, mu6, mu4), (b6, b4), rtol=1e-12, atol=0)
    # The curve is a B-H curve (H rising with B) whose slope has two maxima: 3869.8 μ0 at 0.279 T (the
    # ring at 1.75 A) and 1885.7 μ0 at 0.385 T (the ring at 2.5 A), with 1705.8 μ0 between (0.357 T).
    b = np.linspace(0.2, 0.45, 126)     # every 2 mT
    mu = curve.differential_permeability(b) / MU0
    trend = [int(np.sign(d)) for d in np.diff(mu) if abs(d) > 0.5]
    runs = [t for k, t in enumerate(trend) if k == 0 or t != trend[k - 1]]
    assert runs == [1, -1, 1, -1]       # up to a peak, down, up to a second peak, down
    at = curve.differential_permeability(np.array([0.279, 0.3565, 0.385])) / MU0
    assert at == pytest.approx([3869.8, 1705.8, 1885.7], rel=2e-3)
    assert np.all(np.diff(curve.field(np.linspace(0, 2.6, 3000))) > 0)


def test_implied_curve_with_the_thesis_method_is_the_tables_own_force():
    # The curve gives back Table 6.1, so the thesis's method on it is eq 6.37 on the tables' μ: the
    # same 23.5 % from Table 6.3 at 1.75 A (317.0 against 256.7 lbf).
    curve = implied_curve()
    own = thesis_method_from_tables("log")
    for i in CURRENTS:
        f = thesis_force(PotCore(), curve, N, i, X).force / LBF
        assert f == pytest.approx(own[i], rel=1e-3), i
    assert own[1.75] / TABLES[1.75][3] - 1 == pytest.approx(0.235, abs=0.001)


def test_circuit_on_the_implied_curve_beside_table_6_3():
    curve = implied_curve()
    errors = {i: circuit_force(PotCore(), curve, N, i, X).force / LBF / TABLES[i][3] - 1 for i in CURRENTS}
    worst = max(errors, key=lambda i: abs(errors[i]))
    assert worst == 0.5 and errors[worst] == pytest.approx(-0.162, abs=0.001)
    # Below the first point the slope continues on a straight line: about 470 μ0 at B = 0.
    assert float(curve.differential_permeability(0.0)) / MU0 == pytest.approx(470, abs=5)


def test_a_damped_fixed_point_iteration_fails_where_the_implied_curve_is_steep():
    # Why thesis_force brackets the root: the damped iteration μ <- sqrt(μ μ(B6(μ))) (axislab's earlier
    # one, tolerance 1e-6) has not settled after 200 steps from 2.5 A on, where the core's slope falls
    # 20 % between 1.257 and 1.262 T; the bracketed root converges.
    curve = implied_curve()
    for i in (2.5, 2.75, 3.0):
        mu = float(curve.initial_permeability())
        for _ in range(200):
            new = math.sqrt(mu * float(curve.differential_permeability(b6_b4(i, mu, mu)[0])))
            step, mu = abs(new / mu - 1), new
        assert step > 1e-5, i
        s = thesis_force(PotCore(), curve, N, i, X)
        assert s.converged and s.permeabilities["mu6"] == pytest.approx(TABLES[i][0], rel=5e-4), i


def test_implied_points_are_eqs_6_25_to_6_28_at_table_6_1():
    pts = implied_points()
    assert len(pts) == 22 and [p[0] for p in pts] == sorted(p[0] for p in pts)
    want = sorted([(b6_b4(i, v[0], v[1])[0], v[0]) for i, v in TABLES.items()]
                  + [(b6_b4(i, v[0], v[1])[1], v[1]) for i, v in TABLES.items()])
    assert np.allclose([(p[0], p[1]) for p in pts], want, rtol=1e-12, atol=0)
    assert (round(pts[0][0], 4), round(pts[-1][0], 3)) == (0.0668, 1.323)


def test_packaged_tables_are_the_thesis_tables():
    # The package's transcription (data/oei-1996-tables-6.csv) against this file's.
    rows = thesis_tables()
    assert [r.current for r in rows] == CURRENTS
    for r in rows:
        assert (r.mu6, r.mu4, r.mu2, r.force_lbf) == TABLES[r.current]


def test_circuit_on_the_implied_curve_is_accurate_despite_quad_round_off_warnings():
    # The implied curve is tabulated every 0.5 mT, so quad meets a kink at every point; the disc's
    # ∫ H dr still agrees with a 400001-point trapezoid to 1e-8.
    curve, core = implied_curve(), PotCore()
    for i in (0.5, 1.75, 3.0):
        s = circuit_force(core, curve, N, i, X)
        r_in, r_out = core.radial_path
        with warnings.catch_warnings():
            warnings.simplefilter("error", IntegrationWarning)   # none escapes
            q = _disc_mmf(s.flux, curve, T, r_in, r_out)
        r = np.linspace(r_in, r_out, 400001)
        ref = np.trapezoid(curve.field(s.flux / (2 * math.pi * r * T)), r)
        assert q == pytest.approx(ref, rel=1e-8), i


def test_disc_reluctance_readings():
    core = PotCore()
    mu = 1000 * MU0
    for reading, g in READINGS.items():
        assert disc_reluctance(core, mu, T, reading) == pytest.approx(g / mu, rel=1e-12)
    from axislab import InputError

    with pytest.raises(InputError, match="disc"):
        disc_reluctance(core, mu, T, "radial")
    with pytest.raises(InputError) as e:
        thesis_force(core, load_curves()["1018 steel"], N, 1.0, X, disc="radial")
    assert e.value.key == "disc"


def test_example_scenario_selects_the_implied_curve():
    from axislab import examples

    report = magnet_report(examples.path("clamp-magnet-thesis-curve.toml"))
    assert report.setup.curve.name == CURVE_NAME and report.exit_code == 0
    rows = {r.current: r.to_dict() for r in report.rows}
    for i, (mu6, mu4, mu2, _) in TABLES.items():
        assert rows[i]["mu6_relative"] == pytest.approx(mu6 / MU0, rel=5e-4)
        assert rows[i]["mu4_relative"] == pytest.approx(mu4 / MU0, rel=5e-4)
        assert rows[i]["mu2_relative"] == pytest.approx(mu2 / MU0, rel=5e-4)
    assert "μ4/μ0" in report.table()
