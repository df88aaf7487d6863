"""``axislab size``: the table, JSON and plots for the thesis case, and bad input (exit code 2).

The design case is Pasch (1984) section 3.2: 60 lb, 2-3 g, 2 m/s.
"""

import json
import math
import pathlib

import pytest

from axislab import cli


EXAMPLE = pathlib.Path(__file__).resolve().parent.parent / "examples" / "mit-robot-axis.toml"
G = 9.80665


@pytest.fixture
def main():
    """``axislab.cli.main``: ``size`` is registered by cli.py."""
    return cli.main


def scenario(tmp_path, text, name="axis.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


BASE = """
title = "t"
[load]
mass = "60 lb"
[move]
distance = "0.5 m"
acceleration = "2.5 g"
speed = "2 m/s"
dwell = "0.2 s"
"""


def test_table_for_the_thesis_case(main, capsys):
    assert main(["size", str(EXAMPLE)]) == 0
    out = capsys.readouterr().out
    assert "MIT Cartesian assembly robot" in out
    assert "a = 2.5 g, v = 2 m/s" in out and "specified move: 0.3316 s" in out   # v/a + d/v
    lines = out.splitlines()
    first = next(ln for ln in lines if ln.startswith("1 "))
    assert "Yaskawa SGM7A-70A" in first and "lead 40 mm" in first and first.rstrip().endswith("ok")
    assert "7 rows skipped" in out
    # Infeasible motors are listed with their reasons, and do not make the command fail (exit 0 above).
    assert "infeasible: rms torque" in out and "RMS torque 1.94 N·m > continuous 1.91 N·m" in out


def test_cli_json_is_the_library_report(main, capsys):
    from axislab.sizing import size_report

    assert main(["size", str(EXAMPLE), "--json", "--top", "4"]) == 0
    got = json.loads(capsys.readouterr().out)
    assert got == json.loads(json.dumps(size_report(str(EXAMPLE), top=4).to_dict()))


def test_json_fields(main, capsys):
    assert main(["size", str(EXAMPLE), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert sorted(data) == ["axislab", "command", "results", "scenario", "title"] and data["command"] == "size"
    motors = data["results"]
    assert len(motors) == 22 and {m["mode"] for m in motors} == {"acceleration"}
    top = motors[0]
    for k in ("rank", "motor", "status", "option", "lead_mm", "r_star", "acceleration_g", "move_time_s",
              "peak_torque_use_percent", "rms_torque_use_percent", "speed_use_percent", "inertia_ratio",
              "dissipation_w", "feasible", "reasons", "checks", "profile"):
        assert k in top
    assert top["motor"] == "Yaskawa SGM7A-70A" and top["lead_mm"] == pytest.approx(40) and top["status"] == "ok"
    # Independent check of the top row: eq 1 with J = J_m + J_s (lead 40 mm on a 20 mm screw).
    r, J, M = 0.04 / (2 * math.pi), 1.23e-3 + 9.86e-5, 60 * 0.45359237
    assert top["acceleration_m_s2"] == pytest.approx(54.0 / (J / r + M * r), rel=1e-9)
    assert top["peak_torque_nm"] == pytest.approx(2.5 * G * (J / r + M * r), rel=1e-9)
    assert top["speed_use_percent"] == pytest.approx(100 * (2.0 / r) / (6000 * 2 * math.pi / 60), rel=1e-9)
    assert top["profile"]["triangular"] is False
    infeasible = [m for m in motors if not m["feasible"]]
    assert infeasible and all(m["reasons"] and m["status"] == "infeasible" for m in infeasible)
    assert motors.index(infeasible[0]) == len(motors) - len(infeasible)      # feasible first


def test_top_keeps_the_first_motors(main, capsys):
    assert main(["size", str(EXAMPLE), "--json", "--top", "3"]) == 0
    assert [m["rank"] for m in json.loads(capsys.readouterr().out)["results"]] == [1, 2, 3]
    assert main(["size", str(EXAMPLE), "--top", "3"]) == 0
    assert "(19 more motors not shown; --top 0 shows all)" in capsys.readouterr().out
    # A --top larger than the catalogue (even one no int64 holds) keeps every motor.
    assert main(["size", str(EXAMPLE), "--json", "--top", str(10**30)]) == 0
    assert len(json.loads(capsys.readouterr().out)["results"]) == 22


def test_no_feasible_motor_exits_3(main, capsys, tmp_path):
    # Every motor needs an inertia ratio above 1e-6 at any lead: none passes, the report says so.
    p = scenario(tmp_path, BASE + "[limits]\ninertia_ratio = 1e-6\n")
    assert main(["size", str(p)]) == 3
    out = capsys.readouterr().out
    assert "no motor of the catalogue passes every check" in out
    assert main(["size", str(p), "--json"]) == 3
    data = json.loads(capsys.readouterr().out)
    assert {m["status"] for m in data["results"]} == {"infeasible"}


def test_out_writes_three_charts(main, capsys, tmp_path):
    out = tmp_path / "plots"
    assert main(["size", str(EXAMPLE), "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["fig12-velocity-limited.png", "fig3-catalogue.png",
                                                     "ratio-choice.png"]
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in out.iterdir())
    assert not list(tmp_path.glob(".axislab-*"))
    assert "plots written" in capsys.readouterr().out


def test_triangular_move_is_a_note_not_an_error(main, capsys, tmp_path):
    p = scenario(tmp_path, BASE.replace('"0.5 m"', '"0.1 m"'))
    assert main(["size", str(p)]) == 0
    out = capsys.readouterr().out
    assert "triangular" in out and f"{math.sqrt(2.5 * G * 0.1):.4g} m/s" in out


def test_continuous_time_mode_and_user_catalogue(main, capsys, tmp_path):
    (tmp_path / "cat").mkdir()
    (tmp_path / "cat" / "m.csv").write_text(
        "model,peak_torque_Nm,rotor_inertia_kgm2,max_speed_rpm,rated_torque_Nm\n"
        "A,20,2e-4,6000,6\nB,5,2e-4,6000,2\n")
    text = BASE.replace('acceleration = "2.5 g"\nspeed = "2 m/s"\n', 'time = "0.35 s"\n') + \
        '[transmission]\nkind = "continuous"\n[catalogue]\nfile = "cat/m.csv"\n'
    p = scenario(tmp_path, text)
    assert main(["size", str(p), "--json"]) == 0
    motors = json.loads(capsys.readouterr().out)["results"]
    assert motors[0]["mode"] == "time" and [m["motor"] for m in motors] == ["A", "B"]
    # eq 22 for motor A (d* >= 1 here), and eq 27 for its time. rel 1e-5 on the ratio: the golden-section
    # search stops within about 1e-6 of the optimum in log r; the time is flat there (first order zero).
    T, J, M, w, d = 20.0, 2e-4, 60 * 0.45359237, 6000 * 2 * math.pi / 60, 0.5
    assert motors[0]["ratio_m_per_rad"] == pytest.approx((T * d / (2 * M * w * w)) ** (1 / 3), rel=1e-5)
    assert motors[0]["move_time_s"] == pytest.approx(J * w / T + 3 * (M * d * d / (4 * T * w)) ** (1 / 3),
                                                     rel=1e-9)


@pytest.mark.parametrize("edit,key", [
    (lambda s: s.replace('"60 lb"', '"-60 lb"'), "load.mass"),
    (lambda s: s.replace('"0.5 m"', '"0 m"'), "move.distance"),
    (lambda s: s.replace("speed =", "sped ="), "move.sped"),
    (lambda s: s.replace('"2.5 g"', '"2.5 kg"'), "move.acceleration"),
    (lambda s: s + '[transmission]\nkind = "screw"\n', "transmission.kind"),
    (lambda s: s + '[transmission]\nkind = "ball_screw"\nleads = ["10 mm", "-5 mm"]\n', "transmission.leads[1]"),
    (lambda s: s + '[transmission]\nkind = "ball_screw"\nleads = ["10 mm"]\ninertias = []\n',
     "transmission.inertias"),
    (lambda s: s.replace('dwell = "0.2 s"', 'time = "0.3 s"'), "move.time"),
    (lambda s: s + "[catalogue]\nfile = \"nope.csv\"\n", "catalogue.file"),
    (lambda s: s + "[limits]\ninertia_ratio = -1\n", "limits.inertia_ratio"),
    (lambda s: s + "[bogus]\n", "bogus"),
    (lambda s: s.replace('"60 lb"', "1e300"), "load.mass"),                            # beyond the domain
    (lambda s: s.replace('"60 lb"', "1" + "0" * 400), "load.mass"),                   # no float holds it
    (lambda s: s.replace('"60 lb"', '"1e400 kg"'), "load.mass"),                      # infinite
    (lambda s: s.replace('"0.5 m"', '"1e-300 m"'), "move.distance"),
    (lambda s: s.replace('"2 m/s"', '"nan m/s"'), "move.speed"),
    (lambda s: s.replace('dwell = "0.2 s"', "duty_cycle = 0"), "move.duty_cycle"),
    (lambda s: s + '[transmission]\nkind = "ball_screw"\nleads = ["1e300 m"]\n', "transmission.leads[0]"),
])
def test_bad_input_exit_2_naming_the_key(main, capsys, tmp_path, edit, key):
    p = scenario(tmp_path, edit(BASE))
    out = tmp_path / "plots"
    assert main(["size", str(p), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert key in err
    assert not out.exists() and not list(tmp_path.glob(".axislab-*"))     # nothing written


def test_zero_torque_in_user_csv_names_file_line_column(main, capsys, tmp_path):
    (tmp_path / "m.csv").write_text("# mine\nmodel,peak_torque_Nm,rotor_inertia_kgm2,max_speed_rpm\nA,0,2e-4,6000\n")
    p = scenario(tmp_path, BASE + '[catalogue]\nfile = "m.csv"\n')
    out = tmp_path / "plots"
    assert main(["size", str(p), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "m.csv:3: peak_torque_Nm" in err and not out.exists()


def test_acceleration_units(tmp_path):
    from axislab.sizing import scenario as sc

    for text, a in (('"2.5 g"', 2.5 * G), ('"2.5 g0"', 2.5 * G), ('"24.5 m/s^2"', 24.5), ("24.5", 24.5)):
        s = sc.parse({"load": {"mass": "1 kg"}, "move": {"distance": "1 m", "acceleration": eval(text),
                                                          "speed": "1 m/s"}})
        assert s.spec.move.acceleration == pytest.approx(a)


def test_bad_top_exits_2(main, capsys):
    assert main(["size", str(EXAMPLE), "--top", "-1"]) == 2
    assert "top = -1" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:          # argparse's own check of the type
        main(["size", str(EXAMPLE), "--top", "two"])
    assert e.value.code == 2 and "--top" in capsys.readouterr().err


def test_help_says_what_the_statuses_mean(main, capsys):
    with pytest.raises(SystemExit):
        main(["size", "--help"])
    text = capsys.readouterr().out
    assert "infeasible" in text and "no_feasible_motor" in text and "exit codes" in text
