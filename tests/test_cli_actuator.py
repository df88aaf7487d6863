"""``axislab actuator``: table, JSON, plots, time series, statuses and bad input (exit code 2, one message)."""

import csv
import json
import pathlib

import pytest

from axislab.actuators import actuator_report
from axislab.cli import main

EXAMPLE = pathlib.Path(__file__).resolve().parent.parent / "examples" / "hybrid-actuator.toml"
SMALL = """title = "small"
[actuator]
valve_delay = "16 ms"
[actuator.brake]
hysteresis = "0.01 A"
[controller]
hold_band = 3
[[step]]
size = 50
[[step]]
size = 50
model = "linear"
"""


def write(tmp_path, text):
    f = tmp_path / "a.toml"
    f.write_text(text)
    return f


def test_example_json_is_the_library_report(capsys):
    code = main(["actuator", str(EXAMPLE), "--json"])
    got = json.loads(capsys.readouterr().out)
    report = actuator_report(str(EXAMPLE))
    assert got == json.loads(json.dumps(report.to_dict()))
    assert code == report.exit_code
    steps = {r["name"]: r for r in got["results"] if "study" not in r}
    lin = steps["50 counts, linear"]
    assert lin["status"] == "ok" and lin["overshoot_percent"] < 0.1 and not lin["reverses"]
    # eq 50 corrected with eqs 51-52 for A = B = 3, ω = 64 rad/s (docs/actuator.md): K = 0.7436.
    assert lin["gain_k"] == pytest.approx(0.7436, rel=1e-3)
    studies = {r["study"]: r for r in got["results"] if "study" in r}
    assert set(studies) == {"no_reversal_border", "three_real_border", "sample_periods", "step_sizes",
                            "disturbance_torque", "disturbance_offset", "disturbance_size", "gain_sign", "dwell"}
    assert 1600 < studies["step_sizes"]["first_overshooting_size_counts"] < 3200
    # Fig 40 on the linear loop (no valve or brake reversal): 4.3 % and 12.1 % at 3200 and 6400 counts.
    big = {r["size_counts"]: r["overshoot_percent"] for r in studies["step_sizes"]["rows"]}
    assert big[3200] == pytest.approx(4.3, abs=0.1) and big[6400] == pytest.approx(12.1, abs=0.1)
    # The dwell (section 7.1) and the start from hold: the coil's discharge, not the valve.
    dwell = studies["dwell"]
    assert dwell["start_from_hold_delay_s"] == pytest.approx(0.219, abs=1e-3)
    assert dwell["air_ready_s"] == pytest.approx(0.039, abs=1e-3)
    assert all(s["status"] == "ok" for s in studies.values())


def test_small_table_plots_and_time_series(tmp_path, capsys):
    f = write(tmp_path, SMALL)
    out, series = tmp_path / "plots", tmp_path / "series"
    assert main(["actuator", str(f), "--out", str(out), "--csv", str(series)]) == 0
    text = capsys.readouterr().out
    assert "50 counts, nonlinear" in text and "K = 0.7436" in text and "i_off = 0.2838 A" in text
    assert sorted(p.name for p in out.iterdir()) == ["operating-region.png", "step-50-counts-linear.png",
                                                     "step-50-counts-nonlinear.png"]
    files = sorted(p.name for p in series.iterdir())
    assert files == ["50-counts-linear.csv", "50-counts-nonlinear.csv"]
    with open(series / files[0]) as fh:
        rows = list(csv.reader(fh))
    assert rows[0][:3] == ["time_s", "position_counts", "speed_rad_s"]
    # 0.3 s at 500 Hz with 20 plant steps per sample: 3000 rows of plant steps.
    assert len(rows) == 1 + 3000


def test_a_step_that_does_not_settle_exits_3(tmp_path, capsys):
    # From the hold state the brake's coil needs ~0.2 s to let go (docs/actuator.md); without hysteresis
    # the step then overshoots 5 counts, outside the 3-count hold band, and 0.3 s is too short to return.
    small = SMALL.replace('hysteresis = "0.01 A"', 'hysteresis = "0 A"')
    f = write(tmp_path, small + '[[step]]\nname = "from hold"\nsize = 50\nstart_holding = true\n')
    assert main(["actuator", str(f), "--json"]) == 3
    status = {r["name"]: r["status"] for r in json.loads(capsys.readouterr().out)["results"]}
    assert status == {"50 counts, nonlinear": "ok", "50 counts, linear": "ok", "from hold": "not_settled"}
    # Given 0.5 s it settles, and the command succeeds.
    f = write(tmp_path, small + '[[step]]\nname = "from hold"\nsize = 50\nstart_holding = true\nduration = "0.5 s"\n')
    assert main(["actuator", str(f)]) == 0
    capsys.readouterr()


def test_a_diverging_step_exits_3(tmp_path, capsys):
    f = write(tmp_path, SMALL + '[[step]]\nname = "pushed"\nsize = 50\ndisturbance = "1e9 N*m"\n')
    assert main(["actuator", str(f), "--json"]) == 3
    row = json.loads(capsys.readouterr().out)["results"][-1]
    assert row["status"] == "diverged" and row["overshoot_percent"] is None


def test_help_says_what_the_statuses_mean(capsys):
    with pytest.raises(SystemExit):
        main(["actuator", "--help"])
    text = capsys.readouterr().out
    assert "not_settled" in text and "diverged" in text and "exit codes" in text


@pytest.mark.parametrize("edit,key", [
    (('valve_delay = "16 ms"', 'valve_delay = "-16 ms"'), "actuator.valve_delay"),
    (('hysteresis = "0.01 A"', 'hysteresis = "0.01 V"'), "actuator.brake.hysteresis"),
    (("hold_band = 3", "hold_band = 3\nspeed = 4"), "controller.speed"),
    (('model = "linear"', 'model = "lin"'), "step[1].model"),
    (("[[step]]\nsize = 50\n[[step]]", "[[step]]\nsize = 0\n[[step]]"), "step[0].size"),
    (('title = "small"', 'title = "small"\nstudies = ["fig99"]'), "studies[0]"),
    (('title = "small"', 'title = "small"\nstudies = ["step_sizes", "step_sizes"]'), "studies[1]"),
    (("size = 50\n[[step]]", "size = 1e300\n[[step]]"), "step[0].size"),
    (("size = 50\n[[step]]", "size = 1" + "0" * 400 + "\n[[step]]"), "step[0].size"),
    # 1e6 s at 2 ms x 20 substeps is 1e10 plant steps (480 GB): refused before anything runs.
    (("size = 50\n[[step]]", 'size = 50\nduration = "1e6 s"\n[[step]]'), "step[0].duration"),
    (("size = 50\n[[step]]", 'size = 50\nduration = "1e300 s"\n[[step]]'), "step[0].duration"),
    (("hold_band = 3", 'hold_band = 3\nperiod = "1e-12 s"'), "step[0].duration"),
    (("hold_band = 3", 'hold_band = 3\nperiod = "1e-300 s"'), "controller.period"),
    (("hold_band = 3", "bias = 300"), "controller.bias"),
    (("hold_band = 3", 'hold_band = 3\ngain_sign = "velocity"'), "controller.gain_sign"),
    (("hold_band = 3", 'hold_band = 3\ngain_sign = "fixed"'), "controller.gain_sign"),
    (("hold_band = 3", "hold_band = 3\ngain_sign = 1"), "controller.gain_sign"),
    (("hold_band = 3", "A = 0"), "controller.A"),
    (('valve_delay = "16 ms"', 'inertia = "1e300 kg*m^2"'), "actuator.inertia"),
    (("size = 50\n[[step]]", "size = 50\noffset_error = -1\n[[step]]"), "step[0].offset_error"),
    (("size = 50\n[[step]]", 'size = 50\ndisturbance = "1e300 N*m"\n[[step]]'), "step[0].disturbance"),
    (("size = 50\n[[step]]", 'size = 50\nname = "x"\n[[step]]\nname = "x"'), "step[1].name"),
])
def test_bad_input_exits_2(tmp_path, capsys, edit, key):
    assert edit[0] in SMALL
    f = write(tmp_path, SMALL.replace(edit[0], edit[1], 1))
    out = tmp_path / "plots"
    assert main(["actuator", str(f), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert key in err and "Traceback" not in err
    assert not out.exists()
