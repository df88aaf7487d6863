"""``axislab magnet``: the JSON envelope equals the library's report, table, plots, exit codes."""

import json
import pathlib

import pytest

from axislab.cli import main
from axislab.magnet import magnet_report

EXAMPLE = pathlib.Path(__file__).resolve().parent.parent / "examples" / "clamp-magnet.toml"
GOOD = EXAMPLE.read_text()


def test_json_is_the_reports_envelope_and_plots(tmp_path, capsys):
    out = tmp_path / "plots"
    assert main(["magnet", str(EXAMPLE), "--json", "--out", str(out)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data == json.loads(json.dumps(magnet_report(EXAMPLE).to_dict()))
    assert data["command"] == "magnet" and data["scenario"] == str(EXAMPLE)
    row = next(r for r in data["results"] if r.get("current_a") == 1.0)
    assert row["ideal_force_lbf"] == pytest.approx(147.9, abs=0.2)
    assert row["circuit_force_lbf"] < row["ideal_force_lbf"]
    design = data["results"][-1]
    assert design["name"] == "design" and design["status"] == "ok" and design["best"]["feasible"]
    assert sorted(p.name for p in out.glob("*.png")) == ["bh-curve.png", "design-search.png",
                                                         "force-vs-current.png"]


def test_table(capsys):
    assert main(["magnet", str(EXAMPLE)]) == 0
    text = capsys.readouterr().out
    assert "ideal (6.24)" in text and "design search" in text


def test_an_infeasible_search_exits_3(tmp_path, capsys):
    f = tmp_path / "m.toml"
    f.write_text(GOOD.replace('max_current = "3 A"', 'max_current = "0.01 A"'))
    assert main(["magnet", str(f), "--json"]) == 3
    design = json.loads(capsys.readouterr().out)["results"][-1]
    assert design["status"] == "infeasible" and design["best"] is None


def test_a_thermal_runaway_exits_3(tmp_path, capsys):
    # AWG 30 has 6.4 times AWG 22's resistance: 200 turns of it run away above 7.3 A / sqrt(6.4) = 2.9 A.
    f = tmp_path / "m.toml"
    f.write_text(GOOD.replace("wire_gauge = 22", "wire_gauge = 30"))
    assert main(["magnet", str(f), "--json"]) == 3
    rows = json.loads(capsys.readouterr().out)["results"][:-1]
    assert [r["status"] for r in rows][-2:] == ["ok", "thermal_runaway"]
    assert rows[-1]["temperature_rise_k"] is None and rows[-1]["power_w"] is None


@pytest.mark.parametrize("edit,key", [
    (('gap = "0.010 in"', 'gap = "-0.010 in"'), "gap"),
    (('gap = "0.010 in"', 'gap = "1e300 in"'), "gap"),
    (('"0.5 A", "0.75 A"', '"-0.5 A", "0.75 A"'), "currents[0]"),
    (('"0.5 A", "0.75 A"', '"nan A", "0.75 A"'), "currents[0]"),
    (('"0.5 A", "0.75 A"', '"1e300 A", "0.75 A"'), "currents[0]"),
    (("turns = 200", "turns = 0"), "coil.turns"),
    (("wire_gauge = 22", "wire_gauge = 99"), "coil.wire_gauge"),
    (('core_radius = "1 in"', 'core_radius = "2 in"'), "envelope"),
    (('depth = "1 in"', 'depth = "1e-300 in"'), "core.depth"),
    (('curve = "1018 steel"', 'curve = "unobtanium"'), "material.curve"),
    (('depth = "1 in"', 'depth = "1 in"\nheight = "1 in"'), "core.height"),
    (("margin = 1.5", "margin = 0"), "design.margin"),
    (("margin = 1.5", 'margin = 1.5\nturns = [200, 2.5]'), "design.turns[1]"),
    (("margin = 1.5", 'margin = 1.5\nturns = [0]'), "design.turns[0]"),
    (("margin = 1.5", 'margin = 1.5\ngauges = [22, 77]'), "design.gauges[1]"),
    (("margin = 1.5", 'margin = 1.5\nturns = [' + ", ".join(map(str, range(1, 3001))) + ']\ngauges = ['
      + ", ".join(map(str, range(41))) + ']'), "design.gaps × turns × gauges"),
])
def test_bad_input_exits_2(tmp_path, capsys, edit, key):
    f = tmp_path / "m.toml"
    assert edit[0] in GOOD
    f.write_text(GOOD.replace(edit[0], edit[1], 1))
    assert main(["magnet", str(f)]) == 2
    err = capsys.readouterr().err
    assert key in err and "Traceback" not in err and len(err.splitlines()) == 1


def test_too_many_currents_exit_2(tmp_path, capsys):
    f = tmp_path / "m.toml"
    many = ", ".join(f'"{i / 1000:g} A"' for i in range(501))
    f.write_text(GOOD.replace(GOOD.splitlines()[3], f"currents = [{many}]"))
    assert main(["magnet", str(f)]) == 2
    assert "at most 500 currents" in capsys.readouterr().err


def test_non_monotonic_user_curve_exits_2(tmp_path, capsys):
    (tmp_path / "bh.csv").write_text("material,B_T,H_Apm\nbad,0,0\nbad,1.0,100\nbad,0.8,200\n")
    f = tmp_path / "m.toml"
    f.write_text(GOOD.replace('curve = "1018 steel"', 'file = "bh.csv"\ncurve = "bad"'))
    assert main(["magnet", str(f)]) == 2
    assert "monotonic" in capsys.readouterr().err


def test_help_says_what_is_not_ok(capsys):
    with pytest.raises(SystemExit):
        main(["magnet", "--help"])
    text = capsys.readouterr().out
    assert "exit 3" in text and "not ok" in text


def test_the_thesis_curve_example_gives_back_table_6_1(capsys):
    # examples/clamp-magnet-thesis-curve.toml selects the curve Table 6.1 implies: the thesis's method's
    # μ/μ0 columns are Table 6.1's (1705.8, 567.9 at 0.5 A; 633.4, 3869.8 at 1.75 A) within 0.05 %.
    path = EXAMPLE.with_name("clamp-magnet-thesis-curve.toml")
    assert main(["magnet", str(path), "--json"]) == 0
    rows = {r["current_a"]: r for r in json.loads(capsys.readouterr().out)["results"]}
    assert rows[0.5]["mu6_relative"] == pytest.approx(1705.8, rel=5e-4)
    assert rows[0.5]["mu4_relative"] == pytest.approx(567.9, rel=5e-4)
    assert rows[1.75]["mu6_relative"] == pytest.approx(633.4, rel=5e-4)
    assert rows[1.75]["mu4_relative"] == pytest.approx(3869.8, rel=5e-4)


def test_an_unknown_curve_names_the_choices(tmp_path, capsys):
    f = tmp_path / "m.toml"
    f.write_text(GOOD.replace('curve = "1018 steel"', 'curve = "Oei 1996"'))
    assert main(["magnet", str(f)]) == 2
    err = capsys.readouterr().err
    assert "material.curve" in err and "Oei 1996 Table 6.1" in err
