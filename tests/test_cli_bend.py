"""``axislab bend``: the JSON envelope equals the library's report, the table, plots, CSV, exit codes."""

import json
import pathlib

import pytest

from axislab.bending import bend_report, moves_report
from axislab.cli import main

EXAMPLE = pathlib.Path(__file__).resolve().parent.parent / "examples" / "bend-45.toml"


def _library(report):
    return json.loads(json.dumps(report.to_dict()))


def test_json_is_the_reports_envelope(capsys):
    assert main(["bend", "--angle", "45", "--material", "phosphor-bronze", "--algorithm", "curvature",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data == _library(bend_report(angles=[45], material="phosphor-bronze", algorithm="curvature"))
    assert data["command"] == "bend" and data["scenario"] is None and len(data["results"]) == 1
    run = data["results"][0]
    assert run["status"] == "ok" and run["bends"] == len(run["iterations"]) <= 5
    for it in run["iterations"]:
        assert set(it) == {"step", "commanded_deg", "measured_deg", "error_deg", "elapsed_s", "true_deg", "held_deg"}
    # ok means the last measured angle is within the tolerance.
    assert abs(run["iterations"][-1]["measured_deg"] - 45) <= 0.5


def test_scenario_json_is_the_reports_envelope(capsys):
    assert main(["bend", str(EXAMPLE), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data == _library(bend_report(EXAMPLE))
    assert data["scenario"] == str(EXAMPLE)


def test_proportional_options(capsys):
    assert main(["bend", "--angle", "45", "--algorithm", "proportional", "--gain", "0.75", "--bound", "10",
                 "--tolerance", "0.5", "--hardening", "0.05", "--json"]) == 0
    run = json.loads(capsys.readouterr().out)["results"][0]
    assert run["parameters"] == {"gain": 0.75, "tolerance_deg": 0.5, "bound_deg": 10.0, "max_iterations": 10,
                                 "noise_deg": None}
    assert run["status"] == "ok"


def test_scenario_table_plots_and_csv(tmp_path, capsys):
    out, csv = tmp_path / "plots", tmp_path / "csv"
    assert main(["bend", str(EXAMPLE), "--out", str(out), "--csv", str(csv)]) == 0
    text = capsys.readouterr().out
    assert "45°: ok after 6 bends" in text and "commanded [deg]" in text
    assert sorted(p.name for p in out.glob("*.png")) == ["arm-45deg.png", "bends-45deg.png"]
    lines = (csv / "45deg.csv").read_text().splitlines()
    assert lines[0] == "time_s,bend,angle_deg,reference_deg"
    # Six bends: the last rows belong to the sixth move.
    assert lines[-1].split(",")[1] == "6"


LEARNING = EXAMPLE.parent / "bend-learning.toml"


def test_the_learning_scenario_selects_the_algorithm_by_name(tmp_path, capsys):
    # examples/bend-learning.toml: [algorithm] kind = "learning", as "proportional" and "curvature".
    from axislab.bending.scenario import read

    s = read(LEARNING)
    assert s.algorithm == "learning" and s.options == {"tolerance": 0.5, "max_iterations": 10, "noise": 0.25}
    out = tmp_path / "plots"
    assert main(["bend", str(LEARNING), "--json", "--out", str(out)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data == _library(bend_report(LEARNING))
    runs = {r["name"]: r for r in data["results"]}
    assert [runs[n]["bends"] for n in ("10deg", "45deg", "90deg")] == [4, 3, 3]
    assert all(r["algorithm"] == "learning" and r["parameters"]["noise_deg"] == 0.25 for r in runs.values())
    assert sorted(p.name for p in out.glob("bends-*.png")) == ["bends-10deg.png", "bends-45deg.png",
                                                               "bends-90deg.png"]


def test_algorithm_learning_on_the_command_line(capsys):
    assert main(["bend", "--algorithm", "learning", "--angle", "60", "--parts", "3", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["results"][-1]["outcomes"] == {"ok": 3} and data["results"][-1]["mean_bends"] <= 3


def test_bad_learning_settings_name_the_key(tmp_path, capsys):
    text = LEARNING.read_text()
    for old, new in (('noise = "0.25 deg"', 'noise = "0.4 deg"'), ('noise = "0.25 deg"', 'noise = "-1 deg"'),
                     ('kind = "learning"', 'kind = "curvature"')):
        f = tmp_path / "bad.toml"
        f.write_text(text.replace(old, new, 1))
        assert main(["bend", str(f)]) == 2
        assert "algorithm.noise" in capsys.readouterr().err


COMPARE = EXAMPLE.parent / "bend-compare.toml"


def test_the_comparison_scenario_is_compare_algorithms(tmp_path, capsys):
    # examples/bend-compare.toml: compare = [...] bends the same batches with each algorithm; the one
    # result is compare_algorithms' (docs/bending.md's tables), and --out writes comparison.png.
    from axislab.bending.comparison import compare_algorithms
    from axislab.bending.material import MATERIALS

    out = tmp_path / "plots"
    assert main(["bend", str(COMPARE), "--json", "--out", str(out)]) == 0
    data = json.loads(capsys.readouterr().out)
    (result,) = data["results"]
    library = compare_algorithms(MATERIALS["phosphor-bronze"], [10, 20, 30, 45, 60, 75, 90], parts=10, seed=0)
    assert result == json.loads(json.dumps(library.to_dict()))
    assert result["name"] == "algorithm-comparison" and result["status"] == "ok"
    assert [p.name for p in out.glob("*.png")] == ["comparison.png"]


def test_bad_compare_names_the_key(tmp_path, capsys):
    text = COMPARE.read_text()
    for new in ('compare = ["proportional", "secant"]', 'compare = "learning"',
                'compare = ["learning", "learning"]', "compare = [1]", "compare = []"):
        f = tmp_path / "bad.toml"
        f.write_text(text.replace('compare = ["proportional", "curvature", "learning"]', new, 1))
        assert main(["bend", str(f)]) == 2
        err = capsys.readouterr().err
        assert err.startswith("axislab: error: compare") and len(err.splitlines()) == 1, err


def test_batch_results_are_every_run_and_the_statistics(capsys):
    assert main(["bend", "--angle", "30", "--angle", "60", "--parts", "3", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data == _library(bend_report(angles=[30, 60], parts=3))
    names = [r["name"] for r in data["results"]]
    assert names == ["30deg-part-1", "30deg-part-2", "30deg-part-3", "30deg-batch",
                     "60deg-part-1", "60deg-part-2", "60deg-part-3", "60deg-batch"]
    stats = data["results"][3]
    assert stats["target_deg"] == 30.0 and stats["parts"] == 3 and stats["outcomes"] == {"ok": 3}
    assert stats["bender_deg"] == [r["final_measured_deg"] for r in data["results"][:3]]


def test_not_converged_exits_3(capsys):
    # b = 0.1 closes a tenth of the 32° first error per bend: three bends stay far short of 45 ± 0.5°.
    assert main(["bend", "--algorithm", "proportional", "--gain", "0.1", "--max-iterations", "3", "--json"]) == 3
    run = json.loads(capsys.readouterr().out)["results"][0]
    assert run["status"] == "not_converged" and run["bends"] == 3


def test_overshoot_exits_3(capsys):
    # Above the critical gain (0.93 for phosphor bronze at 45°, docs/bending.md) the second bend overshoots.
    assert main(["bend", "--algorithm", "proportional", "--gain", "1.5"]) == 3
    assert "45°: overshoot after 2 bends" in capsys.readouterr().out


@pytest.mark.parametrize("args,key", [
    (["--angle", "190"], "angles[0]"),
    (["--angle", "0"], "angles[0]"),
    (["--angle", "nan"], "angles[0]"),
    (["--angle", "45", "--tolerance", "0"], "tolerance"),
    (["--angle", "45", "--tolerance", "inf"], "tolerance"),
    (["--angle", "45", "--algorithm", "proportional", "--gain", "2.5"], "gain"),
    (["--angle", "45", "--algorithm", "proportional", "--gain", "0"], "gain"),
    (["--angle", "45", "--algorithm", "proportional", "--bound", "-1"], "bound"),
    (["--angle", "45", "--material", "unobtainium"], "material"),
    (["--angle", "45", "--hardening", "-1"], "hardening"),
    (["--angle", "45", "--bound", "10"], "bound"),
    (["--parts", "0"], "parts"),
    (["--parts", "-3"], "parts"),
    (["--max-iterations", "0"], "max_iterations"),
    (["--spread", "-0.1"], "spread"),
    (["--spread", "nan"], "spread"),
    (["--spread", "2"], "spread"),
    (["--seed", "-1"], "seed"),
    (["--parts", "1000", "--angle", "30", "--angle", "60", "--max-iterations", "1000"],
     "parts × angles × max_iterations"),
    (["--max-iterations", str(10**400)], "max_iterations"),
    (["--moves", "--parts", "3"], "--parts"),
])
def test_bad_input_exits_2(capsys, args, key):
    assert main(["bend", *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("axislab: error: " + key) and "Traceback" not in err and len(err.splitlines()) == 1


def test_budget_message_gives_the_size(capsys):
    assert main(["bend", "--parts", "1000", "--angle", "30", "--angle", "60", "--max-iterations", "1000"]) == 2
    assert "2000000" in capsys.readouterr().err


def test_bad_scenario_names_the_key(tmp_path, capsys):
    text = EXAMPLE.read_text()
    for old, new, key in (("kp = 2000", "kp = 30000", "arm.kp"), ("gain = 0.75", "gain = 3", "algorithm.gain"),
                          ("seed = 1", "seed = 1\nparts = 0", "parts"),
                          ('gap = "0.5 mm"', 'gap = "20 mm"', "gauge.gap")):
        f = tmp_path / "bad.toml"
        assert old in text
        f.write_text(text.replace(old, new, 1))
        assert main(["bend", str(f)]) == 2
        assert key in capsys.readouterr().err


def test_moves_json_is_the_reports_envelope(tmp_path, capsys):
    out, csv = tmp_path / "plots", tmp_path / "csv"
    assert main(["bend", "--moves", "--json", "--out", str(out), "--csv", str(csv)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data == _library(moves_report())
    moves = {m["name"]: m for m in data["results"] if "peak_deg" in m}
    assert moves["trapezoid + ZV"]["overshoot_percent"] == 0.0
    assert moves["step (Fig 4.4)"]["overshoot_percent"] > 40
    loop = data["results"][0]
    assert loop["name"] == "arm-loop" and abs(loop["mode_frequency_hz"] - 6.84) < 0.01
    assert sorted(p.name for p in out.glob("*.png")) == ["low-gain-step.png", "moves.png", "sinusoid-0-5hz.png",
                                                         "sinusoid-7-95hz.png"]
    # One CSV per move and per sinusoid.
    assert len(list(csv.glob("*.csv"))) == 7 + 1 + 2
    assert (csv / "trapezoid-zv.csv").read_text().startswith("time_s,angle_deg,reference_deg\n")


def test_help_says_what_is_not_ok(capsys):
    with pytest.raises(SystemExit):
        main(["bend", "--help"])
    text = capsys.readouterr().out
    assert "exit 3" in text and "not ok" in text


@pytest.mark.parametrize("command", ["bend", "magnet", "locate"])
def test_a_folder_as_scenario_exits_2(tmp_path, capsys, command):
    assert main([command, str(tmp_path)]) == 2
    assert "a TOML file (this is a folder)" in capsys.readouterr().err
