"""The hybrid actuator of Pasch (1984) on its own design case (section 3.2) and section 3.1's T/sqrt(J) claim.

Every reference value is computed here from the thesis's numbers (section 5.2's constants: J = 1.8e-3
slug ft² = 2 J_motor, the slopes -0.02 and 4e-3 ft·lb/(rad/s) at 30 rad/s, K_b = 17 ft·lb/11 V;
section 3.2's 1.5 hp, 60 lb, 2-3 g, 2 m/s; section 3.3's brake of three times the motor; ch. 4's 2000 rpm)
with pint for the units and eq 1 / eq 5 / eq 18 in closed form, never from axislab.sizing.
"""

import json
import math
import pathlib

import numpy as np
import pint
import pytest
from scipy.optimize import minimize_scalar

from axislab import cli
from axislab import sizing as sz
from axislab.exceptions import ScenarioError
from axislab.sizing import hybrid_motor as hm
from axislab.sizing import scenario as sc

U = pint.UnitRegistry()
EXAMPLE = pathlib.Path(__file__).resolve().parent.parent / "examples" / "size-pasch-hybrid.toml"
G = 9.80665
M = (60 * U.lb).to("kg").magnitude                                   # section 3.2's 60 lb
J_SHAFT = (1.8e-3 * U.slug * U.ft ** 2).to("kg*m**2").magnitude     # section 5.2: J = 2 J_motor
FT_LB = (1 * U.ft * U.lbf).to("N*m").magnitude
P_RATED = (1.5 * U.hp).to("W").magnitude                             # section 3.2: "a standard 1.5hp" motor
W_FULL = (2000 * U.rpm).to("rad/s").magnitude                        # ch. 4: full scale about 2000 rpm


def model_peak_torque():
    """The peak torque of a curve with section 5.2's slopes whose largest power is 1.5 hp, by maximising
    the power numerically over the peak (independent of the closed form c = sqrt(4 s P))."""
    s_hi = 4e-3 * FT_LB

    def max_power(peak):
        # above 30 rad/s: T = peak - s_hi (w - 30); the power's maximum, found by scipy
        res = minimize_scalar(lambda w: -w * (peak - s_hi * (w - 30)), bounds=(30, 30 + peak / s_hi),
                              method="bounded", options={"xatol": 1e-10})
        return -res.fun

    lo, hi = 1.0, 20.0
    for _ in range(80):                         # bisection on max_power(peak) = 1.5 hp
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if max_power(mid) < P_RATED else (lo, mid)
    return (lo + hi) / 2


T_MODEL = model_peak_torque()
T_KB = 17 * FT_LB / 3                 # K_b's 17 ft·lb as the brake, "approximately 3 times" the motor


def test_thesis_constants():
    # Section 5.2: J = 1.8e-3 slug ft² = 2.4405e-3 kg m², half of it the motor's rotor.
    assert hm.SHAFT_INERTIA == pytest.approx(J_SHAFT, rel=1e-9) and J_SHAFT == pytest.approx(2.44047e-3, rel=1e-5)
    assert T_MODEL == pytest.approx(4.7632, rel=1e-4)
    assert hm.motor_torque("model") == pytest.approx(T_MODEL, rel=1e-7)
    assert hm.motor_torque("kb") == pytest.approx(T_KB, rel=1e-12) and T_KB == pytest.approx(7.683, rel=1e-4)
    # The model's brake: three times the motor's peak at tanh(2) of saturation; K_b's: 17 ft·lb.
    assert hm.brake_torque("model") == pytest.approx(3 * T_MODEL * math.tanh(2), rel=1e-7)
    assert hm.brake_torque("model") == pytest.approx(13.78, abs=0.005)
    assert hm.brake_torque("kb") == pytest.approx(23.05, abs=0.005)
    # Stall torque 3.950 N·m (0.02 ft·lb/(rad/s) below the peak over 30 rad/s); at 2000 rpm the curve
    # gives 3.79 N·m (hybrid_motor's docstring).
    assert T_MODEL - 0.02 * FT_LB * 30 == pytest.approx(3.950, abs=5e-4)
    assert T_MODEL - 4e-3 * FT_LB * (W_FULL - 30) == pytest.approx(3.79, abs=5e-3)


def test_slope_changes_five_fold_not_ten():
    # Section 3.2: "the slope of the curve changes by one order of magnitude and in sign when passing
    # through the 300RPM point"; section 5.2's own slopes are -0.02 and 4e-3: a factor 5, at 30 rad/s = 286 rpm.
    assert abs(-0.02 / 4e-3) == pytest.approx(5.0, rel=1e-12)
    assert (30 * U.rad / U.s).to("rpm").magnitude == pytest.approx(286.5, abs=0.05)


@pytest.mark.parametrize("reading,with_brake", [("model", True), ("kb", True), ("model", False), ("kb", False)])
def test_catalogue_rows_are_the_thesis_actuator(reading, with_brake):
    row = {m.name: m for m in sz.load_catalogue()}[hm.hybrid_motor(reading, with_brake=with_brake).name]
    T = T_MODEL if reading == "model" else T_KB
    J = J_SHAFT if with_brake else J_SHAFT / 2
    assert row.peak_torque == pytest.approx(T, rel=2e-6) and row.rotor_inertia == pytest.approx(J, rel=2e-6)
    assert row.max_speed == pytest.approx(W_FULL, rel=1e-12) and row.continuous_torque is None
    assert row.family == (hm.HYBRID_FAMILY if with_brake else hm.AIR_MOTOR_FAMILY)


def eq1(T, J, r):
    return T / (J / r + M * r)                                   # eq 1


def test_design_case_scenario_closed_form():
    # examples/size-pasch-hybrid.toml: 60 lb, 2.5 g, 2 m/s on mit-robot-axis.toml's screws. At 2000 rpm
    # no lead reaches 2 m/s (the 50 mm lead needs 2400 rpm), so the largest lead is chosen; there
    # eq 1 with J = J_m + J_s(50 mm on a 25 mm screw, 2.41e-4 kg m²).
    report = sz.size_report(EXAMPLE)
    assert report.status == "no_feasible_motor" and report.exit_code == 3
    got = {r.motor.name: r.to_dict() for r in report.results}
    r, Js = 0.05 / (2 * math.pi), 2.41e-4
    expected = {
        "Pasch 1984 air motor alone (model constants)": eq1(T_MODEL, J_SHAFT / 2 + Js, r),   # 1.21 g
        "Pasch 1984 hybrid (model constants)": eq1(T_MODEL, J_SHAFT + Js, r),                 # 0.88 g
        "Pasch 1984 air motor alone (K_b reading)": eq1(T_KB, J_SHAFT / 2 + Js, r),           # 1.96 g
        "Pasch 1984 hybrid (K_b reading)": eq1(T_KB, J_SHAFT + Js, r),                        # 1.42 g
    }
    assert sorted(got) == sorted(expected)
    for name, a in expected.items():
        d = got[name]
        assert d["lead_mm"] == pytest.approx(50) and d["status"] == "infeasible"
        assert d["acceleration_m_s2"] == pytest.approx(a, rel=2e-6)
        assert d["motor_speed_rpm"] == pytest.approx(2.0 / r * 60 / (2 * math.pi), rel=1e-9)    # 2400 rpm
        assert {c["name"]: c["passed"] for c in d["checks"]}["speed"] is False
        assert {c["name"]: c["passed"] for c in d["checks"]}["peak_torque"] is False
    assert [round(expected[n] / G, 2) for n in sorted(expected)] == [1.96, 1.21, 1.42, 0.88]
    # Ranked by acceleration, none reaching 2 g.
    assert [r.motor.name for r in report.results] == sorted(expected, key=expected.get, reverse=True)
    assert max(expected.values()) < 2 * G


@pytest.mark.parametrize("reading,with_brake,g_expected", [
    ("model", True, 0.942), ("model", False, 1.333), ("kb", True, 1.520), ("kb", False, 2.150)])
def test_fig3_reading_at_the_optimal_ratio(reading, with_brake, g_expected):
    # Fig 3 reads a_max = T/(2 sqrt(J M)) (eq 5) at r' = sqrt(J/M), with no speed limit: the ranking with
    # a continuous ratio and a speed limit that does not bind must find the same.
    T = T_MODEL if reading == "model" else T_KB
    J = J_SHAFT if with_brake else J_SHAFT / 2
    a5 = T / (2 * math.sqrt(J * M))
    assert a5 / G == pytest.approx(g_expected, abs=5e-4)
    motor = hm.hybrid_motor(reading, with_brake=with_brake, max_speed=1e4)
    spec = sz.SizingSpec(sz.Load(M), sz.Move(0.5, acceleration=2.5 * G, speed=2.0, dwell=0.2))
    [res] = sz.rank_motors(sz.Catalogue([motor]), spec)
    d = res.to_dict()
    assert d["acceleration_m_s2"] == pytest.approx(a5, rel=1e-6)
    assert d["r_star"] == pytest.approx(1.0, abs=2e-3)


def test_power_bound_of_a_one_and_a_half_hp_motor():
    # Independent of any torque reading: at the top speed V the motor delivers (J/r² + M) a V >= M a V,
    # and at r' exactly 2 M a V (eq 18, Hp* = 1 at r* = 1). With 1.5 hp at 2 m/s and 60 lb:
    V = 2.0
    a_massless, a_at_rprime = P_RATED / (M * V), P_RATED / (2 * M * V)
    assert a_massless / G == pytest.approx(2.095, abs=5e-4) and a_at_rprime / G == pytest.approx(1.048, abs=5e-4)
    assert sz.motor_requirements(1.0).Hp_star == pytest.approx(1.0, rel=1e-12)
    hp = (1 * U.hp).to("W").magnitude
    need = {g: (M * g * G * V / hp, 2 * M * g * G * V / hp) for g in (2, 3)}
    assert need[2] == pytest.approx((1.432, 2.863), abs=5e-4)
    assert need[3] == pytest.approx((2.147, 4.295), abs=5e-4)


def test_eq7_top_speed_matches_the_shaft_inertia():
    # Eq 7, V = w_max sqrt(J/M): 2000 rpm with J = 1.8e-3 slug ft² (motor and brake) and 60 lb gives the
    # spec's 2 m/s (1.98 m/s); with the rotor alone only 1.40 m/s.
    assert W_FULL * math.sqrt(J_SHAFT / M) == pytest.approx(1.983, abs=5e-4)
    assert W_FULL * math.sqrt(J_SHAFT / 2 / M) == pytest.approx(1.402, abs=5e-4)
    assert sz.optimal_top_speed(W_FULL, J_SHAFT, M) == pytest.approx(W_FULL * math.sqrt(J_SHAFT / M), rel=1e-12)


def test_section_3_1_figures_of_merit_against_the_catalogue():
    # Section 3.1: the air motor has "a very high" T/sqrt(J), the brake "much higher than DC or
    # hydraulic motors", and the hybrid "higher accelerations than DC servo motors".
    fom = {r: hm.figures_of_merit(r) for r in hm.READINGS}
    Jh = J_SHAFT / 2
    assert fom["model"]["air_motor"] == pytest.approx(T_MODEL / math.sqrt(Jh), rel=1e-7)          # 136
    assert fom["kb"]["air_motor"] == pytest.approx(T_KB / math.sqrt(Jh), rel=1e-12)               # 220
    assert fom["model"]["brake"] == pytest.approx(3 * T_MODEL * math.tanh(2) / math.sqrt(Jh), rel=1e-7)  # 394
    assert fom["kb"]["brake"] == pytest.approx(17 * FT_LB / math.sqrt(Jh), rel=1e-12)             # 660
    assert fom["model"]["hybrid_accelerating"] == pytest.approx(T_MODEL / math.sqrt(J_SHAFT), rel=1e-7)  # 96
    assert fom["kb"]["hybrid_accelerating"] == pytest.approx(T_KB / math.sqrt(J_SHAFT), rel=1e-12)      # 156
    assert [round(fom[r][k]) for r in hm.READINGS for k in ("air_motor", "brake", "hybrid_accelerating",
                                                             "hybrid_decelerating")] == [136, 394, 96, 182,
                                                                                         220, 660, 156, 311]
    servos = {m.name: m.peak_torque / math.sqrt(m.rotor_inertia) for m in sz.load_catalogue()
              if not m.family.startswith("Pasch")}
    brushless = {k: v for k, v in servos.items() if k.startswith(("Yaskawa", "Siemens", "Maxon EC"))}
    # Every brushless servo of the catalogue beats the hybrid as an accelerator under either reading ...
    assert min(brushless.values()) > max(fom[r]["hybrid_accelerating"] for r in hm.READINGS)
    assert min(brushless.values()) == pytest.approx(0.557 / math.sqrt(3.95e-6), rel=1e-9)      # SGM7J-A5A: 280
    # ... and the larger ones beat even the brake alone (SGM7A-70A: 54/sqrt(1.23e-3) = 1540).
    assert max(brushless.values()) == pytest.approx(54.0 / math.sqrt(1.23e-3), rel=1e-9)
    assert max(brushless.values()) > 2 * max(fom[r]["brake"] for r in hm.READINGS)
    # The brushed DC motors sit with the hybrid: maxon RE 25 (127) and the UBC axis motor (95.6).
    assert servos["Maxon RE 25 118743"] == pytest.approx(0.129 / math.sqrt(1.03e-6), rel=1e-9)
    assert servos["Inertial Motors UBC experimental axis motor"] == pytest.approx(95.58, abs=0.01)


def test_decelerating_with_the_air_on():
    # Section 3.3: the brake (3x the motor) allows "higher deceleration than acceleration": with the air
    # still on, (T_brake - T_motor)/(2 sqrt(J M)) at r' against T_motor/(2 sqrt(J M)).
    for r, T, B in (("model", T_MODEL, 3 * T_MODEL * math.tanh(2)), ("kb", T_KB, 17 * FT_LB)):
        dec = (B - T) / (2 * math.sqrt(J_SHAFT * M))
        assert hm.figures_of_merit(r)["hybrid_decelerating"] / (2 * math.sqrt(M)) == pytest.approx(dec, rel=1e-7)
    assert (3 * T_MODEL * math.tanh(2) - T_MODEL) / (2 * math.sqrt(J_SHAFT * M)) / G == pytest.approx(1.78, abs=5e-3)
    assert (17 * FT_LB - T_KB) / (2 * math.sqrt(J_SHAFT * M)) / G == pytest.approx(3.04, abs=5e-3)


def test_families_key_selects_and_refuses():
    base = {"load": {"mass": "60 lb"}, "move": {"distance": "0.5 m", "acceleration": "2.5 g", "speed": "2 m/s"}}
    s = sc.parse({**base, "catalogue": {"families": [hm.HYBRID_FAMILY]}})
    assert sorted(m.name for m in s.catalogue) == ["Pasch 1984 hybrid (K_b reading)",
                                                    "Pasch 1984 hybrid (model constants)"]
    with pytest.raises(ScenarioError, match=r"catalogue\.families\[1\] = 'nope': expected a family of the catalogue"):
        sc.parse({**base, "catalogue": {"families": [hm.HYBRID_FAMILY, "nope"]}})
    for bad in ([], "Sigma-7 SGM7A 200V", [1]):
        with pytest.raises(ScenarioError, match=r"catalogue\.families = .*: expected a non-empty list of family names"):
            sc.parse({**base, "catalogue": {"families": bad}})


def test_cli_design_case(capsys, tmp_path):
    assert cli.main(["size", str(EXAMPLE)]) == 3
    out = capsys.readouterr().out
    assert "4 motors from axislab/data/motors.csv (families: " in out
    assert "no motor of the catalogue passes every check" in out
    assert cli.main(["size", str(EXAMPLE), "--json"]) == 3
    rows = json.loads(capsys.readouterr().out)["results"]
    assert [round(r["acceleration_g"], 2) for r in rows] == [1.96, 1.42, 1.21, 0.88]
    bad = tmp_path / "bad.toml"
    bad.write_text(EXAMPLE.read_text().replace('families = ["Pasch', 'families = ["Pash'))
    assert cli.main(["size", str(bad)]) == 2
    assert "catalogue.families[0] = 'Pash 1984 hybrid (air motor + particle brake)'" in capsys.readouterr().err


def test_charts_place_the_hybrid():
    from axislab.sizing.charts import hybrid_references, size_figures

    s = sc.read(EXAMPLE)
    figs = size_figures(s, sz.rank_motors(s.catalogue, s.spec, s.options))
    texts = {t.get_text() for t in figs["fig3-catalogue"].axes[0].texts}
    assert {m.name for m in s.catalogue} <= texts
    assert {"Pasch 1984 brake (model constants)", "Pasch 1984 brake (K_b reading)"} <= texts
    assert {m.name for m in s.catalogue} <= {t.get_text() for t in figs["fig12-velocity-limited"].axes[0].texts}
    # Fig 12 puts each motor at ((T w)^(-1/3), J w/T): check the hybrid (model) point.
    fam = [ln for ln in figs["fig12-velocity-limited"].axes[0].lines if ln.get_label() == hm.HYBRID_FAMILY][0]
    pts = sorted(zip(fam.get_xdata(), fam.get_ydata()))
    want = sorted((np.cbrt(1 / (T * W_FULL)), J_SHAFT * W_FULL / T) for T in (T_MODEL, T_KB))
    assert np.allclose(pts, want, rtol=2e-6)
    assert [round(T, 2) for _, _, T in hybrid_references()] == [13.78, 23.05]
    assert [J for _, J, _ in hybrid_references()] == pytest.approx([J_SHAFT / 2] * 2, rel=1e-12)


@pytest.mark.parametrize("reading,with_brake,g50", [
    ("model", True, 1.03), ("model", False, 1.46), ("kb", True, 1.67), ("kb", False, 2.35)])
def test_fig3_at_the_thesis_charts_50_lbm(reading, with_brake, g50):
    # Fig 3 "a moving mass of 50 lbm (23 kg) was chosen": eq 5 there, from the thesis's numbers.
    T = T_MODEL if reading == "model" else T_KB
    J = J_SHAFT if with_brake else J_SHAFT / 2
    M50 = (50 * U.lb).to("kg").magnitude
    a = T / (2 * math.sqrt(J * M50))
    assert a / G == pytest.approx(g50, abs=5e-3)
    m = hm.hybrid_motor(reading, with_brake=with_brake)
    assert sz.max_acceleration(m.peak_torque, m.rotor_inertia, M50) == pytest.approx(a, rel=1e-12)
    assert m.figure_of_merit == pytest.approx(T / math.sqrt(J), rel=1e-12)
    # docs/sizing.md's T/sqrt(J) column: 96.4, 136.4, 155.5, 219.9
    assert round(T / math.sqrt(J), 1) == {("model", True): 96.4, ("model", False): 136.4,
                                          ("kb", True): 155.5, ("kb", False): 219.9}[reading, with_brake]


def test_the_brake_against_the_servos():
    fig = {m.name: m.peak_torque / math.sqrt(m.rotor_inertia) for m in sz.load_catalogue()}
    brake = {r: hm.figures_of_merit(r)["brake"] for r in hm.READINGS}
    big = {k: v for k, v in fig.items() if k.startswith(("Yaskawa SGM7A", "Siemens", "Maxon EC"))}
    # every SGM7A, the 1FT7 and the EC-i beat the brake by 1.5 to 3.9 times
    assert min(big.values()) / max(brake.values()) == pytest.approx(23 / math.sqrt(5.43e-4) / (17 * FT_LB / math.sqrt(J_SHAFT / 2)), rel=1e-9)
    assert round(min(big.values()) / brake["kb"], 2) == 1.50 and round(max(big.values()) / brake["model"], 2) == 3.90
    sgm7j = {k[len("Yaskawa "):]: v for k, v in fig.items() if k.startswith("Yaskawa SGM7J")}
    assert [k for k, v in sgm7j.items() if v < brake["model"]] == ["SGM7J-A5A"]
    assert sorted(k for k, v in sgm7j.items() if v > brake["kb"]) == ["SGM7J-06A", "SGM7J-08A"]
    assert round(sgm7j["SGM7J-04A"]) == 640 and round(sgm7j["SGM7J-06A"]) == 748
    assert round(fig["Siemens 1FT7044-AK7"]) == 987 and round(fig["Maxon EC-i 40 488607"]) == 992


def test_model_reading_is_the_actuator_models_curve():
    # docs/sizing.md and hybrid_motor say the "model" reading is the air-motor curve of the actuator
    # model (AirMotor.pasch(), Fig 13's shape from 1.5 hp and section 5.2's slopes). If that model's
    # constants change, this fails: the catalogue rows' "model constants" must then follow or be renamed.
    from axislab.actuators.hybrid import AirMotor, HybridActuator

    a = HybridActuator.pasch()
    assert a.brake.full_torque() == pytest.approx(hm.brake_torque("model"), rel=1e-9)
    assert a.inertia == pytest.approx(hm.SHAFT_INERTIA, rel=1e-12)
    m = AirMotor.pasch()
    assert max(m.torques) == pytest.approx(hm.motor_torque("model"), rel=1e-9)
    assert m.torques[0] == pytest.approx(T_MODEL - 0.02 * FT_LB * 30, rel=1e-6)
