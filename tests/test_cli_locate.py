"""``axislab locate``: the JSON envelope equals the library's report, the table, plots, exit codes."""

import json
import pathlib

import pytest

from axislab import cli
from axislab.locate import locate_report

EXAMPLE = pathlib.Path(__file__).resolve().parent.parent / "examples" / "locate-casing.toml"
GOOD = EXAMPLE.read_text()


@pytest.fixture
def main():
    return cli.main


def small(tmp_path, text=GOOD):
    """The example at Table 7.1's three intensities only, to keep the runs short."""
    p = tmp_path / "casing.toml"
    p.write_text(text.replace("intensities = [0.6, 1.0, 1.2, 1.4, 2.0]", "intensities = [1.0, 1.2, 1.4]"))
    return p


def test_table(main, capsys, tmp_path):
    assert main(["locate", str(small(tmp_path))]) == 0
    text = capsys.readouterr().out
    for s in ("centre err [in]", "width err [in]", "web [in]", "pitch [in]", "Table 7.1", "500 mV",
              "local_swing_autorange", "line 1: z scan"):
        assert s in text


def test_json_is_the_reports_envelope(main, capsys, tmp_path):
    p = small(tmp_path)
    assert main(["locate", str(p), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data == json.loads(json.dumps(locate_report(p).to_dict()))
    setup, *scans, table, spread = data["results"]
    assert setup["name"] == "setup" and setup["intensities"] == [1.0, 1.2, 1.4]
    assert setup["methods"] == ["half_range", "local_swing", "local_swing_autorange"]
    assert setup["spot_diameter_in"] == pytest.approx(0.0221, abs=1e-4)
    assert table["name"] == "table-7-1" and spread["name"] == "intensity-spread"
    # 2 lines × 3 methods × 3 intensities, each a scan measured by one method.
    assert len(scans) == 18 and all(s["status"] == "ok" for s in scans)
    assert sum(len(s["holes"]) for s in scans) == 3 * 3 * (3 + 2)
    for s in scans:
        for h in s["holes"]:
            assert {"hole", "centre_in", "width_in", "centre_error_in", "width_error_in", "status",
                    "threshold_v"} <= set(h)
    hr = [s for s in scans if s["method"] == "half_range" and s["axis"] == "x"]
    # Table 7.1's x hole at 500, 560, 580 mV: 0.042", 0.044", 0.046".
    assert [s["intensity"] for s in hr] == [1.0, 1.2, 1.4]
    assert [round(s["holes"][0]["width_in"], 3) for s in hr] == [0.042, 0.044, 0.046]
    ranged = [h for s in scans if s["method"] == "local_swing_autorange" for h in s["holes"]]
    assert max(abs(h["width_error_in"]) for h in ranged) < 0.00025
    gaps = [sp["gap_in"] for s in hr for sp in s["separations"] if sp["holes"] == [0, 1]]
    assert [round(g, 3) for g in gaps] == [0.009, 0.007, 0.004]   # Table 7.1: 0.008, 0.006, 0.004
    for key in ("gap_error_in", "pitch_in", "pitch_error_in"):
        assert key in hr[0]["separations"][0]
    assert [r["setting"] for r in table["rows"][:3]] == ["500 mV", "560 mV", "580 mV"]


def test_lost_holes_are_null_in_json_and_exit_3(main, capsys, tmp_path):
    p = tmp_path / "bright.toml"
    p.write_text(GOOD.replace("intensities = [0.6, 1.0, 1.2, 1.4, 2.0]", "intensities = [2.0]"))
    # At I = 2 the 0.015" webs stay above 7.5 V: the fixed threshold merges the x holes (docs/locate.md).
    assert main(["locate", str(p), "--json"]) == 3
    scans = json.loads(capsys.readouterr().out)["results"][1:-2]
    lost = [s for s in scans if s["status"] == "lost"]
    assert [(s["method"], s["axis"]) for s in lost] == [("half_range", "x")]
    assert {h["status"] for h in lost[0]["holes"]} == {"merged"} and all(h["width_in"] is None
                                                                        for h in lost[0]["holes"])


def test_out_writes_the_plots(main, capsys, tmp_path):
    out = tmp_path / "plots"
    p = tmp_path / "one.toml"
    p.write_text(GOOD.replace("intensities = [0.6, 1.0, 1.2, 1.4, 2.0]", "intensities = [1.0, 1.4]"))
    assert main(["locate", str(p), "--out", str(out)]) == 0
    assert "plots written to" in capsys.readouterr().out
    assert sorted(f.name for f in out.glob("*.png")) == [
        "errors-0-x.png", "errors-1-z.png", "signal-0-x-i1-4.png", "signal-0-x-i1.png",
        "signal-1-z-i1-4.png", "signal-1-z-i1.png"]
    assert not list(tmp_path.glob(".axislab-*"))


def test_defaults_without_casing_sensor_circuit_or_scan(main, capsys, tmp_path):
    p = tmp_path / "minimal.toml"
    p.write_text("intensities = [1.0]\n")
    assert main(["locate", str(p), "--json"]) == 0
    setup = json.loads(capsys.readouterr().out)["results"][0]
    assert len(setup["holes"]) == 6 and [line["axis"] for line in setup["lines"]] == ["x", "z"]


def test_explicit_holes_and_a_single_scan(main, capsys, tmp_path):
    p = tmp_path / "holes.toml"
    p.write_text('intensities = [1.0]\n'
                 '[[casing.holes]]\ncentre = ["0 mm", "0 mm"]\nsize = ["1 mm", "2 mm"]\n'
                 '[[casing.holes]]\ncentre = ["1.6 mm", "0 mm"]\nsize = ["1 mm", "2 mm"]\n'
                 '[scan]\naxis = "x"\nstart = "-1.5 mm"\nstop = "3 mm"\nstep = "0.01 mm"\n')
    assert main(["locate", str(p), "--json"]) == 0
    scans = json.loads(capsys.readouterr().out)["results"][1:-2]
    assert {h["hole"] for s in scans for h in s["holes"]} == {0, 1}
    assert scans[0]["separations"][0]["nominal_gap_in"] == pytest.approx(0.6 / 25.4)


@pytest.mark.parametrize("edit,key", [
    (('aperture = "0.020 in"', 'aperture = "-0.020 in"'), "sensor.aperture"),
    (('aperture = "0.020 in"', 'aperture = "1e300 in"'), "sensor.aperture"),
    (('standoff = "0.012 in"', 'standoff = "-0.012 in"'), "sensor.standoff"),
    (('step = "0.0005 in"', 'step = "-0.0005 in"'), "scan[0].step"),
    (('step = "0.0005 in"', 'step = "1e-300 in"'), "scan[0].step"),
    (('aperture = "0.020 in"', 'aperture = "0.020 V"'), "sensor.aperture"),
    (('aperture = "0.020 in"', 'apperture = "0.020 in"'), "sensor.apperture"),
    (("seed = 1", "seed = 1\nlamp = 3"), "lamp"),
    (("seed = 1", "seed = -1"), "seed"),
    (("intensities = [0.6, 1.0,", "intensities = [0.6, 0,"), "intensities[1]"),
    (("intensities = [0.6, 1.0,", "intensities = [-0.6, 1.0,"), "intensities[0]"),
    (("intensities = [0.6, 1.0,", "intensities = [1e300, 1.0,"), "intensities[0]"),
    (('methods = ["half_range"', 'methods = ["midpoint"'), "methods[0]"),
    (('gap_x = "0.015 in"', 'gap_x = "-0.015 in"'), "casing.grid.gap_x"),
    (("rows = 2", "rows = 0"), "casing.grid.rows"),
    (("rows = 2", "rows = 2000"), "casing.grid.rows"),
    (('start = "-0.05 in"\nstop = "0.15 in"', 'start = "0.5 in"\nstop = "0.7 in"'), "scan[0].start"),
    (('axis = "x"\nat = "0 in"', 'axis = "x"\nat = "0.08 in"'), "scan[0].at"),
    (('axis = "x"', 'axis = "y"'), "scan[0].axis"),
    (('response = "hard"', 'response = "soft"'), "circuit.response"),
    (("autorange_target = 0.8", "autorange_target = 1.5"), "circuit.autorange_target"),
    (('dark = "0 V"', 'dark = "16 V"'), "circuit.dark"),
    (('step = "0.0005 in"', 'step = "0.0000005 in"'), "lines × intensities × scans"),
])
def test_bad_scenarios_exit_2_naming_the_key(main, tmp_path, capsys, edit, key):
    assert edit[0] in GOOD
    bad = tmp_path / "bad.toml"
    bad.write_text(GOOD.replace(edit[0], edit[1], 1))
    out = tmp_path / "plots"
    assert main(["locate", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert key in err and "Traceback" not in err and len(err.splitlines()) == 1
    assert not out.exists()


def test_overlapping_holes_exit_2(main, tmp_path, capsys):
    bad = tmp_path / "overlap.toml"
    bad.write_text('[[casing.holes]]\ncentre = ["0 in", "0 in"]\nsize = ["0.036 in", "0.106 in"]\n'
                   '[[casing.holes]]\ncentre = ["0.030 in", "0 in"]\nsize = ["0.036 in", "0.106 in"]\n')
    assert main(["locate", str(bad)]) == 2
    assert "casing.holes[1]" in capsys.readouterr().err


def test_missing_file_exits_2(main, tmp_path, capsys):
    assert main(["locate", str(tmp_path / "nope.toml")]) == 2
    assert "scenario" in capsys.readouterr().err


def test_help_says_what_is_not_ok(capsys):
    with pytest.raises(SystemExit):
        cli.main(["locate", "--help"])
    text = capsys.readouterr().out
    assert "exit 3" in text and "not ok" in text
