"""The clamp's electromagnet (Oei 1996, ch. 6)."""

import math

import numpy as np
import pytest

from axislab import InputError
from axislab.magnet.bh import MU0, BHCurve, load_curves
from axislab.magnet.circuit import INCH, LBF, PotCore, circuit_force, force_from_flux, ideal_force, mmf, thesis_force
from axislab.magnet.coil import Coil, awg_diameter, continuous_duty
from axislab.magnet.design import ampere_turns_for, search
from axislab.plot import unmanaged

STEEL = load_curves()["1018 steel"]
CORE = PotCore()
GAP = 0.010 * INCH
TABLE_6_3 = {0.5: 24.1, 0.75: 53.2, 1.0: 94.6, 1.25: 144.3, 1.5: 196.9, 1.75: 256.7, 2.0: 323.8, 2.25: 395.3,
             2.5: 472.1, 2.75: 530.0, 3.0: 613.0}
TABLE_6_4 = {0.5: 37.34, 0.75: 52.7, 1.0: 87.9, 1.25: 101.0, 1.5: 157.4, 1.75: 228.4, 2.0: 243.8, 3.0: 507.4}


def test_ideal_force_is_about_148_lbf():
    # eq 6.24, section 6.2: 200 turns, A1 = 3.14 in², A2 = 15.71 in², x = 0.010 in, 1 A: "150 pounds".
    f = ideal_force(1.0, 200, 3.14 * INCH**2, 15.71 * INCH**2, 0.010 * INCH)
    closed = 0.5 * MU0 * 200**2 * (3.14 * INCH**2) / ((1 + 3.14 / 15.71) * (0.010 * INCH) ** 2)
    assert f == pytest.approx(closed) and f / LBF == pytest.approx(148, abs=0.5)
    # The default core is that geometry.
    assert CORE.core_area / INCH**2 == pytest.approx(3.1416, abs=1e-3)
    assert CORE.ring_area / INCH**2 == pytest.approx(15.708, abs=1e-3)


def test_force_from_flux_is_eq_6_37_and_reduces_to_6_24():
    # With infinitely permeable iron the circuit's flux is N i / (x (1/A1 + 1/A2)/μ0) and eq 6.37 is eq 6.24.
    phi = 200 * 1.0 / (GAP / MU0 * (1 / CORE.core_area + 1 / CORE.ring_area))
    assert force_from_flux(phi, CORE) == pytest.approx(ideal_force(1.0, 200, CORE.core_area, CORE.ring_area, GAP))


def test_circuit_solution_satisfies_amperes_law():
    # eq 6.29-6.32: the solved flux makes Σ H_j l_j equal N i.
    for i in (0.5, 1.5, 3.0):
        s = circuit_force(CORE, STEEL, 200, i, GAP)
        assert mmf(s.flux, CORE, STEEL, GAP) == pytest.approx(200 * i, rel=1e-9)
        assert s.force < ideal_force(i, 200, CORE.core_area, CORE.ring_area, GAP)


def test_force_grows_slower_than_current_squared_at_high_current():
    # Table 6.4 / section 6.5: "the force is not just a function of the current; otherwise, it would have
    # grown quadratically" - saturation of the 1018 steel.
    f = {i: circuit_force(CORE, STEEL, 200, i, GAP).force for i in (0.5, 1.0, 1.5, 3.0)}
    assert f[1.0] / f[0.5] == pytest.approx(4.0, rel=0.06)      # nearly quadratic while unsaturated
    assert f[3.0] / f[1.5] < 3.0                                 # well below 4 once the core saturates
    assert TABLE_6_4[3.0] / TABLE_6_4[1.5] < 4.0


def test_circuit_stands_beside_tables_6_3_and_6_4():
    # Table 6.3 (the thesis's theory) and Table 6.4 (measured): the circuit solution is within 9 % of
    # Table 6.3 at every current; against the measurements from 0.75 A on it over-predicts by 23 % on
    # average, most between 1.25 and 2 A, as the thesis's own theory does (docs/magnet.md).
    for i, t in TABLE_6_3.items():
        f = circuit_force(CORE, STEEL, 200, i, GAP).force / LBF
        assert f == pytest.approx(t, rel=0.09), i
    errors = [circuit_force(CORE, STEEL, 200, i, GAP).force / LBF / t - 1 for i, t in TABLE_6_4.items() if i >= 0.75]
    assert np.mean(np.abs(errors)) < 0.25 and max(np.abs(errors)) < 0.5


def test_thesis_iteration_is_a_fixed_point_on_the_curve():
    # eqs 6.25-6.28: at convergence B6 = μ0 H1 lies on the curve with the permeability used.
    s = thesis_force(CORE, STEEL, 200, 1.0, GAP, permeability="secant")
    mu6 = s.permeabilities["mu6"]
    a1, a2, x, t2 = CORE.core_area, CORE.ring_area, GAP, CORE.depth
    h1 = 200 * 1.0 / ((1 + a1 / a2) * x + MU0 / mu6 * (2 * t2 + (1 + a1 / a2) * t2))
    assert float(STEEL.secant_permeability(MU0 * h1)) == pytest.approx(mu6, rel=1e-4)
    assert s.permeabilities["mu2"] == pytest.approx(0.5 * (mu6 + s.permeabilities["mu4"]))


def test_bh_interpolation_is_monotonic_and_saturates_to_mu0():
    b = np.linspace(0, 2.6, 2000)
    h = STEEL.field(b)
    assert np.all(np.diff(h) > 0)
    # Tabulated points are reproduced.
    assert np.allclose(STEEL.field(np.array(STEEL.B)), STEEL.H, rtol=1e-12, atol=1e-9)
    # Beyond the last point dB/dH = μ0.
    assert float(STEEL.differential_permeability(2.6)) == pytest.approx(MU0, rel=1e-6)


def test_bad_bh_curves_are_refused():
    with pytest.raises(InputError, match="at least two"):
        BHCurve("one", (0.0,), (0.0,))
    with pytest.raises(InputError, match="monotonic"):
        BHCurve("bent", (0.0, 1.0, 0.9), (0.0, 100.0, 200.0))


def test_user_csv(tmp_path):
    p = tmp_path / "bh.csv"
    p.write_text("# mine\nmaterial,B_T,H_Apm\nsoft,0,0\nsoft,1.0,100\nsoft,1.8,10000\n")
    c = load_curves(p)["soft"]
    assert float(c.field(1.0)) == pytest.approx(100.0)
    p.write_text("material,B_T,H_Apm\nsoft,0,0\nsoft,x,100\n")
    with pytest.raises(InputError, match="row 3"):
        load_curves(p)


def test_coil_resistance_and_duty():
    # 200 turns of AWG 22 on the 1.5 in mean radius: ρ N 2π r_m / A.
    coil = Coil(200, 22)
    d = 0.127e-3 * 92 ** ((36 - 22) / 39)
    assert awg_diameter(22) == pytest.approx(d) and d == pytest.approx(0.6438e-3, rel=1e-3)
    r = 1.72e-8 * 200 * 2 * math.pi * 1.5 * INCH / (math.pi * d * d / 4)
    assert coil.resistance(CORE) == pytest.approx(r)
    t = continuous_duty(coil, CORE, 1.0)
    assert t.power == pytest.approx(t.resistance) and t.current_density == pytest.approx(1.0 / coil.wire_area)
    assert coil.fits(CORE) and not Coil(3000, 18).fits(CORE)


def test_design_search_meets_the_target():
    s = search(CORE, STEEL, gaps=[GAP, 0.015 * INCH], turns=[200, 400], gauges=[18, 22])
    best = s.best
    f = circuit_force(CORE, STEEL, best.turns, best.current, best.gap).force
    # The search solves for the flux, the check solves the circuit by brentq (rtol 1e-12): 1e-6 is loose.
    assert f == pytest.approx(150 * LBF, rel=1e-6)
    assert s.status == "ok" and best.feasible and all(c.power >= best.power for c in s.candidates if c.feasible)
    assert len(s.candidates) == 2 * 2 * 2
    # The thesis's 200 turns at 1 A fall short once the iron is real: 1.27 A is needed.
    assert ampere_turns_for(150 * LBF, CORE, STEEL, GAP) / 200 == pytest.approx(1.27, abs=0.02)


def test_bad_input_names_the_value():
    with pytest.raises(InputError, match="gap"):
        ideal_force(1.0, 200, 1e-3, 1e-2, -1e-4)
    with pytest.raises(InputError, match="current"):
        circuit_force(CORE, STEEL, 200, -1.0, GAP)
    with pytest.raises(InputError, match="turns"):
        circuit_force(CORE, STEEL, 0, 1.0, GAP)
    with pytest.raises(InputError, match="envelope"):
        PotCore(core_radius=2 * INCH)


def test_a_search_without_a_feasible_candidate_is_infeasible():
    s = search(CORE, STEEL, gaps=[GAP], turns=[200], gauges=[22], max_current=0.5)
    assert s.status == "infeasible" and s.best is None and not s.ok
    d = s.to_dict()
    assert d["best"] is None and d["feasible"] == 0 and d["candidates"] == 1
    assert "infeasible" in s.table()


def test_continuous_duty_is_the_closed_form_and_runs_away():
    # ΔT = i² R20 / (h S - i² R20 α): the fixed point of ΔT = i² R(ΔT)/(h S), R(ΔT) = R20 (1 + α ΔT).
    coil = Coil(200, 22)
    t = continuous_duty(coil, CORE, 3.0)
    r3 = CORE.outer_radius
    hs = 10.0 * (2 * math.pi * r3 * 3 * INCH + math.pi * r3 * r3)
    assert t.temperature_rise == pytest.approx(9 * t.resistance / hs, rel=1e-12)
    # i² R20 α > h S beyond about 7.3 A: no steady state.
    hot = continuous_duty(coil, CORE, 8.0)
    assert hot.runaway and math.isinf(hot.temperature_rise)


def test_thesis_iteration_reports_whether_it_converged():
    # One root-finder iteration for each of μ6 and μ4 is too few; the iterations are counted over both.
    s = thesis_force(CORE, STEEL, 200, 1.0, GAP, iterations=1)
    assert not s.converged and s.iterations == 2
    s = thesis_force(CORE, STEEL, 200, 1.0, GAP)
    assert s.converged and 2 < s.iterations < 400


def test_magnet_report_rows_and_statuses():
    from axislab import examples
    from axislab.magnet import ForceAtCurrent, magnet_report
    from axislab.results import has_unit_suffix, names_a_quantity

    r = magnet_report(examples.path("clamp-magnet.toml"))
    assert [type(x).__name__ for x in r.results] == ["ForceAtCurrent"] * 11 + ["DesignSearch"]
    row = r.rows[2]
    assert isinstance(row, ForceAtCurrent) and row.name == "1A" and row.status == "ok"
    d = row.to_dict()
    assert d["ideal_force_lbf"] == pytest.approx(147.9, abs=0.05) and d["ideal_force_n"] == pytest.approx(
        d["ideal_force_lbf"] * LBF)
    for res in r.to_dict()["results"]:
        for k in res:
            assert not names_a_quantity(k) or has_unit_suffix(k), k
    with unmanaged():   # bare figures: none is kept by pyplot
        assert set(r.figures()) == {"force-vs-current", "bh-curve", "design-search"}


@pytest.mark.parametrize("call,key", [
    (lambda: ideal_force(1.0, 10**400, 1e-3, 1e-2, GAP), "turns"),
    (lambda: ideal_force(1e300, 200, 1e-3, 1e-2, GAP), "current"),
    (lambda: ideal_force(1.0, 200, 1e-3, 1e-2, 1e-300), "gap"),
    (lambda: ideal_force(1.0, 200, 1e300, 1e-2, GAP), "core_area"),
    (lambda: circuit_force(CORE, STEEL, float("nan"), 1.0, GAP), "turns"),
    (lambda: circuit_force(CORE, STEEL, 200, 1.0, 1e300), "gap"),
    (lambda: circuit_force("core", STEEL, 200, 1.0, GAP), "core"),
    (lambda: circuit_force(CORE, None, 200, 1.0, GAP), "curve"),
    (lambda: thesis_force(CORE, STEEL, 200, 1.0, GAP, iterations=0), "iterations"),
    (lambda: PotCore(core_radius=1e-300), "core_radius"),
    (lambda: Coil(float("inf")), "turns"),
    (lambda: Coil(200, 2.5), "wire_gauge"),
    (lambda: continuous_duty(Coil(200), CORE, float("inf")), "current"),
    (lambda: continuous_duty(Coil(200), CORE, 1.0, convection=1e-300), "convection"),
    (lambda: Coil(200).resistance(CORE, float("nan")), "temperature_rise"),
    (lambda: STEEL.field(float("nan")), "b"),
    (lambda: mmf(float("inf"), CORE, STEEL, GAP), "flux"),
    (lambda: search(CORE, STEEL, turns=["x"]), "turns[0]"),
    (lambda: search(CORE, STEEL, gauges=[float("nan")]), "gauges[0]"),
    (lambda: search(CORE, STEEL, gaps=[]), "gaps"),
    (lambda: search(CORE, STEEL, turns=range(1, 10**12)), "turns"),
    (lambda: search(CORE, STEEL, turns=list(range(1, 10_000)), gauges=list(range(41))), "gaps × turns × gauges"),
    (lambda: search(CORE, STEEL, margin=0.5), "margin"),
    (lambda: BHCurve("c", (0.0, "x"), (0.0, 1.0)), "B-H curve 'c'"),
])
def test_bad_input_is_an_input_error_naming_the_parameter(call, key):
    with pytest.raises(InputError) as e:
        call()
    assert e.value.key == key
