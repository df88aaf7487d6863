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


def test_json_fields(main, capsys):
    assert main(["size", str(EXAMPLE), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    motors = data["motors"]
    assert len(motors) == 18 and data["mode"] == "acceleration" and data["transmission"] == "ball_screw"
    top = motors[0]
    for k in ("motor", "option", "lead_mm", "r_star", "acceleration_g", "move_time_s", "peak_torque_use",
              "rms_torque_use", "speed_use", "inertia_ratio", "dissipation_W", "feasible", "reasons", "checks"):
        assert k in top
    assert top["motor"] == "Yaskawa SGM7A-70A" and top["lead_mm"] == pytest.approx(40)
    # Independent check of the top row: eq 1 with J = J_m + J_s (lead 40 mm on a 20 mm screw).
    r, J, M = 0.04 / (2 * math.pi), 1.23e-3 + 9.86e-5, 60 * 0.45359237
    assert top["acceleration_m_s2"] == pytest.approx(54.0 / (J / r + M * r), rel=1e-9)
    assert top["peak_torque_Nm"] == pytest.approx(2.5 * G * (J / r + M * r), rel=1e-9)
    assert top["speed_use"] == pytest.approx((2.0 / r) / (6000 * 2 * math.pi / 60), rel=1e-9)
    assert data["profile"]["triangular"] is False
    infeasible = [m for m in motors if not m["feasible"]]
    assert infeasible and all(m["reasons"] for m in infeasible)
    assert motors.index(infeasible[0]) == len(motors) - len(infeasible)      # feasible first


def test_out_writes_three_charts(main, capsys, tmp_path):
    out = tmp_path / "plots"
    assert main(["size", str(EXAMPLE), "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["fig12-velocity-limited.png", "fig3-catalogue.png",
                                                     "ratio-choice.png"]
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
    data = json.loads(capsys.readouterr().out)
    assert data["mode"] == "time" and [m["motor"] for m in data["motors"]] == ["A", "B"]
    # eq 22 for motor A (d* >= 1 here), and eq 27 for its time.
    T, J, M, w, d = 20.0, 2e-4, 60 * 0.45359237, 6000 * 2 * math.pi / 60, 0.5
    assert data["motors"][0]["ratio_m_per_rad"] == pytest.approx((T * d / (2 * M * w * w)) ** (1 / 3), rel=1e-5)
    assert data["motors"][0]["move_time_s"] == pytest.approx(J * w / T + 3 * (M * d * d / (4 * T * w)) ** (1 / 3),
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
