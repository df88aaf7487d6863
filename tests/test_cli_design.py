"""``axislab design``: each subcommand's JSON is its library function's report, its table, plots, time
series, exit codes (0 ok, 2 bad input, 3 a result not ok) and bad input."""

import json
import pathlib
import subprocess
import sys

import control
import numpy as np
import pytest

from axislab.cli import main
from axislab.design import card_report, discretize_report, loop_report, third_order_report
from axislab.identify import identify_report

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"
SCENARIO = EXAMPLES / "bender-design.toml"
CSV = EXAMPLES / "bender-tach-response.csv"
GOOD = SCENARIO.read_text()
SHAPE_2_18 = ["--real-poles", "1", "--complex-poles", "1", "--complex-zeros", "1"]


def run_json(capsys, *args, code=0):
    assert main(["design", *args, "--json"]) == code
    return json.loads(capsys.readouterr().out)


def same_json(report):
    """What ``--json`` prints for ``report``, read back."""
    return json.loads(json.dumps(report.to_dict()))


@pytest.fixture
def short_card(tmp_path):
    """The example with the move held for 0.6 s instead of 2 s after its 1 s rise: the same search at half
    the cost, still feasible."""
    text = GOOD.replace('duration = "3 s"', 'duration = "1.6 s"')
    p = tmp_path / "short-card.toml"
    p.write_text(text)
    return p


def test_loop_json_is_loop_report_and_meets_the_lead_spec(capsys):
    # Two of the example's designs miss their spec on purpose (the PI on the lead, eq 3.6 as printed): exit 3.
    out = run_json(capsys, "loop", str(SCENARIO), code=3)
    assert out == same_json(loop_report(SCENARIO))
    assert out["command"] == "design loop" and out["scenario"] == str(SCENARIO)
    designs = {d["name"]: d for d in out["results"]}
    assert set(designs) == {"proportional", "lead", "lead + PI", "lead-lag", "eq 3.3", "eq 3.6"}
    assert {n for n, d in designs.items() if d["status"] != "ok"} == {"lead + PI", "eq 3.6"}
    assert designs["eq 3.6"]["status"] == "infeasible" and not designs["eq 3.6"]["feasible"]
    # The thesis's eq 3.3 as printed: 67.6° at 2.76 rad/s, not "67° at about 4" (seeds errata); both
    # printed to the digits asserted (control.margin finds them to ~1e-10).
    assert designs["eq 3.3"]["phase_margin_deg"] == pytest.approx(67.6, abs=0.05)
    assert designs["eq 3.3"]["crossover_rad_s"] == pytest.approx(2.756, abs=5e-4)
    lead = designs["lead"]
    # The check: crossover near 3 rad/s and at least 60° on eq 2.24, by control.margin.
    assert lead["status"] == "ok" and lead["phase_margin_deg"] >= 60 and abs(lead["crossover_rad_s"] - 3) < 0.15
    # ... and the compensator in the JSON, checked by python-control on its own.
    C = control.tf(lead["compensator"]["numerator"], lead["compensator"]["denominator"])
    P = control.zpk([-30 + 100j, -30 - 100j], [-0.245, -3, -55 + 260j, -55 - 260j], 7)
    _, pm, _, wc = control.margin(C * P)
    assert pm >= 60 and abs(wc - 3) < 0.15
    # The integrator's exact zero error: 1 - T(0) = 0 from control.dcgain, to rounding.
    assert designs["lead-lag"]["steady_state_error_percent"] == pytest.approx(0, abs=1e-9)
    assert designs["lead"]["gain_margin"] is None          # the phase never reaches -180°: unbounded


def test_loop_one_design_and_its_base(capsys):
    out = run_json(capsys, "loop", str(SCENARIO), "--loop", "lead + PI", code=3)
    assert [d["name"] for d in out["results"]] == ["lead + PI"]
    assert main(["design", "loop", str(SCENARIO), "--loop", "lead"]) == 0
    capsys.readouterr()
    assert main(["design", "loop", str(SCENARIO), "--loop", "nothing"]) == 2
    assert "loops = 'nothing'" in capsys.readouterr().err


def test_discretize_json_is_discretize_report_with_eq_3_9(capsys):
    out = run_json(capsys, "discretize", str(SCENARIO))
    assert out == same_json(discretize_report(SCENARIO))
    zoh = next(s for s in out["results"] if s["system"] == "plant" and s["method"] == "zoh")
    assert zoh["name"] == "plant: zoh" and zoh["status"] == "ok" and zoh["period_s"] == 1e-4
    poles = np.array([complex(*p) for p in zoh["poles"]])
    zeros = np.array([complex(*z) for z in zoh["zeros"]])
    # eq 3.9: poles 0.9997, 0.99997, 0.99418 ± 2.5854e-2j, printed to 4-5 figures (the values hold to
    # 1e-13: tests/test_discretize.py); zeros -1 (2 figures), 0.99695 ± 9.9698e-3j (4 figures, errata).
    for p in (0.9997, 0.99997, 0.99418 + 2.5854e-2j, 0.99418 - 2.5854e-2j):
        assert np.min(np.abs(poles - p)) < 1e-5
    for z in (0.99695 + 9.970e-3j, 0.99695 - 9.970e-3j):
        assert np.min(np.abs(zeros - z)) < 1e-5
    assert np.min(np.abs(zeros + 1)) < 2e-3
    assert {s["method"] for s in out["results"]} == {"zoh", "tustin", "forward", "backward", "matched"}
    assert {s["system"] for s in out["results"]} == {"plant", "lead-lag"}
    # Every stable pole stays inside the unit circle: exact images, not roots of crowded coefficients.
    for s in out["results"]:
        assert all(abs(complex(*p) if isinstance(p, list) else p) <= 1 for p in s["poles"])


def test_card_json_is_card_report_and_csv_per_run(capsys, short_card, tmp_path):
    series = tmp_path / "series"
    out = run_json(capsys, "card", str(short_card), "--csv", str(series))
    assert out == same_json(card_report(short_card))
    names = [r["name"] for r in out["results"]]
    assert names[:2] == ["Kp=2000 Kd=25000", "Kp=6 Kd=25000"] and names[2] == "search"
    assert names[3].startswith("best: Kp=")
    files = sorted(p.name for p in series.glob("*.csv"))
    assert files == ["best-kp-" + names[3].split("Kp=")[1].split()[0] + "-kd-25000.csv", "kp-2000-kd-25000.csv",
                     "kp-6-kd-25000.csv"]
    header = (series / "kp-2000-kd-25000.csv").read_text().splitlines()[0]
    assert header == "time_s,reference_counts,output_counts,command_counts,saturated"


def test_card_search_on_the_example_is_feasible(capsys):
    out = run_json(capsys, "card", str(SCENARIO))
    search = next(r for r in out["results"] if r["name"] == "search")
    assert search["status"] == "ok" and search["feasible"]
    assert search["overshoot_percent"] <= 1.0                     # the spec, max_overshoot_percent = 1
    assert abs(search["steady_state_error_counts"]) <= search["spec"]["max_steady_state_error_counts"]
    assert search["candidates_run"] == len(search["candidates"]) > 100


def test_card_search_that_meets_no_spec_exits_3(capsys, short_card):
    text = short_card.read_text().replace("max_overshoot_percent = 1.0", "max_overshoot_percent = 0.0") \
        .replace('max_steady_state_error = "0.0016 rad"', 'max_steady_state_error = "1e-9 rad"')
    short_card.write_text(text)
    out = run_json(capsys, "card", str(short_card), code=3)
    assert next(r for r in out["results"] if r["name"] == "search")["status"] == "infeasible"
    assert main(["design", "card", str(short_card), "--no-search"]) == 0
    assert "search over" not in capsys.readouterr().out


def test_third_order_json_is_third_order_report_with_plots_and_series(tmp_path, capsys):
    out, series = tmp_path / "plots", tmp_path / "series"
    data = run_json(capsys, "third-order", "--families", "--out", str(out), "--csv", str(series))
    assert data == same_json(third_order_report(families=True))
    results = {r["name"]: r for r in data["results"]}
    c = results["constrained-itae"]
    # The thesis's 0.575, (2.07, 2.40) against the computed 0.5689, (2.0598, 2.3993): Fig 32's reading.
    assert 0.55 <= c["zeta"] <= 0.60 and abs(c["A"] - 2.06) < 0.02 and abs(c["B"] - 2.40) < 0.02
    assert len(results["no-reversal-border"]["rows"]) == 20 and len(results["three-real-border"]["rows"]) == 20
    assert 19 <= results["sample-rate-rule"]["samples_per_cycle"] <= 21     # appendix i: "20 times"
    assert len(results["family-no-reversal"]["members"]) == 20
    names = sorted(p.name for p in out.glob("*.png"))
    assert names == ["ab-chart.png", "family-no-reversal.png", "family-sample-period.png",
                     "family-three-real.png", "sample-rate-error.png"]
    assert sorted(p.name for p in series.glob("*.csv")) == ["family-no-reversal.csv", "family-sample-period.csv",
                                                           "family-three-real.csv"]
    header = (series / "family-sample-period.csv").read_text().splitlines()[0]
    assert header == "time_s,member,position_counts,command_counts"
    assert not list(tmp_path.glob(".axislab-*"))


def test_identify_json_is_identify_report_and_recovers_eq_2_18(capsys, tmp_path):
    out = run_json(capsys, "identify", str(CSV), *SHAPE_2_18, "--out", str(tmp_path / "fit"))
    assert out == same_json(identify_report(CSV, real_poles=1, complex_poles=1, complex_zeros=1))
    fit = out["results"][0]
    poles = np.array([complex(*p) if isinstance(p, list) else p for p in fit["poles_rad_s"]])
    zeros = np.array([complex(*z) for z in fit["zeros_rad_s"]])
    # eq 2.18: poles -3, -55 ± 260j; zeros -30 ± 100j; gain 7: from 60 noisy points (2 %, 1°), each within
    # 5 % (docs/identify.md: 2.1 % for the real pole below the band, the others < 0.3 %).
    for p in (-3, -55 + 260j, -55 - 260j):
        assert np.min(np.abs(poles - p)) / abs(p) < 0.05
    for z in (-30 + 100j, -30 - 100j):
        assert np.min(np.abs(zeros - z)) / abs(z) < 0.05
    assert fit["gain"] == pytest.approx(7, rel=0.05)
    assert fit["orders"] == {"real_poles": 1, "complex_poles": 1, "real_zeros": 0, "complex_zeros": 1,
                             "integrators": 0}
    assert fit["delay_s"] is None                                   # none asked for
    assert (tmp_path / "fit" / "fit.png").exists()


def test_identify_without_orders_exits_2_naming_the_flags(capsys):
    assert main(["design", "identify", str(CSV)]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1
    for flag in ("--real-poles", "--complex-poles", "--real-zeros", "--complex-zeros", "--integrators"):
        assert flag in err
    # One flag is enough: the others are 0 (a pure gain with --real-poles 0).
    assert main(["design", "identify", str(CSV), "--real-poles", "0"]) == 0


def test_loop_table(capsys):
    assert main(["design", "loop", str(SCENARIO)]) == 3
    text = capsys.readouterr().out
    assert "lead-lag" in text and "PM [deg]" in text and "C(s) =" in text and "infeasible" in text


def test_help_names_the_statuses_and_exit_codes():
    for sub, word in (("identify", "not_converged"), ("loop", "infeasible"), ("discretize", "unstable"),
                      ("card", "diverged"), ("third-order", "diverged")):
        p = subprocess.run([sys.executable, "-m", "axislab", "design", sub, "--help"], capture_output=True, text=True)
        assert p.returncode == 0 and word in p.stdout and "exit codes" in p.stdout, sub


def test_design_without_subcommand_exits_2(capsys):
    assert main(["design"]) == 2


@pytest.mark.parametrize("edit,key", [
    (("[plant]", "[plant]\ninertia = 1"), "plant.inertia"),
    (('kind = "zpk"', 'kind = "zpkk"'), "plant.kind"),
    (('"-55+260j", "-55-260j"]', '"-55+260j"]'), "plant.poles[2]"),
    (("gain = 7\n", "gain = nan\n"), "plant.gain"),
    (("gain = 7\n", "gain = 0\n"), "plant.gain"),
    (('poles = [-0.245, -3,', 'poles = ["-0.245+1e400j", -3,'), "plant.poles[0]"),
    (('zeros = ["-30+100j", "-30-100j"]', 'zeros = ["-30+100j", "-30-100j", -1, -2, -3]'), "plant.zeros"),
    (('phase_margin = "60 deg"\n\n# Section 3.0.2', 'phase_margin = "60 m"\n\n# Section 3.0.2'),
     "loop[0].phase_margin"),
    (('phase_margin = "60 deg"\n\n# Section 3.0.2', 'phase_margin = "200 deg"\n\n# Section 3.0.2'),
     "loop[0].phase_margin"),
    (('crossover = "3 rad/s"\nphase_margin = "60 deg"\n\n# Section 3.0.3: a PI',
      'crossover = "-3 rad/s"\nphase_margin = "60 deg"\n\n# Section 3.0.3: a PI'), "loop[1].crossover"),
    (('base = "lead"', 'base = "nothing"'), "loop[2].base"),
    (('numerator = [1.37396, 9.8]', 'numerator = [1.37396, inf]'), "loop[4].numerator[1]"),
    (('period = "0.1 ms"\nmethods', 'period = "-0.1 ms"\nmethods'), "discretize.period"),
    (('"backward", "matched"]', '"backward", "exact"]'), "discretize.methods[4]"),
    (('"backward", "matched"]', '"backward", "zoh"]'), "discretize.methods[4]"),
    (('systems = ["plant", "lead-lag"]', 'systems = ["plant", "lead-lag"]\nprewarp = "1e6 rad/s"'),
     "discretize.prewarp"),
    (("gains = [[2000, 25000], [6, 25000]]", "gains = [[2000, 25000], [5.43, 25000]]"), "card.gains[1][0]"),
    (("gains = [[2000, 25000], [6, 25000]]", "gains = [[2000, 25000], [6, 25001]]"), "card.gains[1][1]"),
    (('distance = "90 deg"', 'distance = "0 deg"'), "card.move.distance"),
    (('duration = "3 s"', 'duration = "1e9 s"'), "card.move.duration"),
    (("max_overshoot_percent = 1.0", "max_overshoot_percent = -1.0"), "card.max_overshoot_percent"),
])
def test_bad_scenarios_exit_2_naming_the_key(tmp_path, capsys, edit, key):
    bad = tmp_path / "bad.toml"
    assert edit[0] in GOOD
    bad.write_text(GOOD.replace(edit[0], edit[1], 1))
    sub = "card" if "card" in key else "discretize" if "discretize" in key else "loop"
    out = tmp_path / "plots"
    assert main(["design", sub, str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert key in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_identify_bad_csv_exits_2(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("frequency_rad_s,magnitude,phase_deg\n1,1,0\n1,1,0\n2,0.5,-10\n")
    assert main(["design", "identify", str(bad), "--real-poles", "1"]) == 2
    assert "frequenc" in capsys.readouterr().err


@pytest.mark.parametrize("args,word", [
    (["--real-poles", "-1"], "real_poles"),
    (["--real-poles", "x"], "--real-poles"),
    (["--complex-poles", "30"], "poles"),
    (["--integrators", "25"], "poles"),
    (["--complex-zeros", "11"], "zeros"),
])
def test_identify_bad_orders_exit_2(capsys, args, word):
    try:
        code = main(["design", "identify", str(CSV), *args])
    except SystemExit as e:          # argparse's own refusal of a non-integer
        code = e.code
    assert code == 2
    err = capsys.readouterr().err
    assert word in err and "Traceback" not in err
