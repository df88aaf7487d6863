"""Cases the bad-input campaign (tests/fuzz_cli.py) found, each fixed and held here."""

import pathlib

import pytest

from axislab.cli import main
from axislab.contour import ServoAxis, design_filter
from axislab.contour.paths import MAX_MASTER_SAMPLES, CirclePath, CornerPath, LinePath
from axislab.exceptions import InputError

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"
AXIS = ServoAxis(0.2967, 0.9636e-3, 13.6136, 0.047, 636.6198, 10.0, 0.0049)


@pytest.mark.parametrize("lag", [1e300, 1e-300])
def test_a_ramp_lag_that_gives_no_finite_filter_is_refused(lag):
    # Eq 3.25: K = 4 Je/(Kd Ka Kt Ke) (zeta/phase_lag)^2 underflows to 0 or overflows.
    with pytest.raises(InputError, match="phase_lag"):
        design_filter(AXIS, zeta=1.0, phase_lag=lag, slave_period=0.5e-3)


@pytest.mark.parametrize("field", ["inertia", "torque_constant", "encoder_gain"])
@pytest.mark.parametrize("value", [1e300, 1e-300])
def test_axis_figures_beyond_any_machine_are_refused(field, value):
    with pytest.raises(InputError, match=field):
        ServoAxis(**{**AXIS.__dict__, field: value})


@pytest.mark.parametrize("make", [lambda: LinePath([0, 0], [4000, 0], 1e-300).master_samples(0.016),
                                  lambda: CirclePath([0, 0], 5000, 1e-300).master_samples(0.016),
                                  lambda: CornerPath(533, [MAX_MASTER_SAMPLES, 1], [0, 0])])
def test_paths_that_would_need_too_many_master_samples_are_refused(make):
    with pytest.raises(InputError, match="master samples"):
        make()


def test_every_section_of_a_design_scenario_is_checked_by_every_subcommand(tmp_path, capsys):
    f = tmp_path / "design.toml"
    f.write_text((EXAMPLES / "bender-design.toml").read_text() + "\nno_such_key = 1\n")
    for sub in ("loop", "discretize", "card"):
        assert main(["design", sub, str(f)]) == 2
        assert "no_such_key" in capsys.readouterr().err


def test_numpy_warnings_do_not_reach_the_terminal(tmp_path, capsys):
    # A gain of -1e300 overflows on the way to its refusal: one message, no RuntimeWarning lines.
    text = (EXAMPLES / "bender-design.toml").read_text()
    f = tmp_path / "design.toml"
    assert "gain = " in text
    import re

    f.write_text(re.sub(r"(?m)^gain = .*$", "gain = -1e300", text, count=1))
    code = main(["design", "loop", str(f)])
    err = capsys.readouterr().err
    assert code in (2, 3) and "RuntimeWarning" not in err and "overflow" not in err.lower().split("error:")[0]


def test_an_actuator_whose_loop_diverges_is_a_status_not_a_crash(tmp_path, capsys):
    # A 1 GHz velocity servo at a 2 ms sample period diverges: the studies report it, exit 3.
    text = (EXAMPLES / "hybrid-actuator.toml").read_text()
    assert 'natural_frequency = "3 Hz"' in text
    f = tmp_path / "fast.toml"
    f.write_text(text.replace('natural_frequency = "3 Hz"', "natural_frequency = 1000000000"))
    assert main(["actuator", str(f)]) == 3
    assert "internal error" not in capsys.readouterr().err


def test_a_plant_gain_beyond_any_machine_is_refused(tmp_path, capsys):
    import re

    f = tmp_path / "design.toml"
    f.write_text(re.sub(r"(?m)^gain = .*$", "gain = 1e-300", (EXAMPLES / "bender-design.toml").read_text(), count=1))
    assert main(["design", "loop", str(f)]) == 2
    assert "plant.gain" in capsys.readouterr().err


def test_limits_ruckig_refuses_make_the_jerk_limited_plan_fail_not_crash(tmp_path, capsys):
    # A torque constant of 1e9 N·m/A gives Ruckig a jerk/acceleration ratio it raises on.
    import re

    f = tmp_path / "compare.toml"
    text = (EXAMPLES / "compare-thesis.toml").read_text()
    f.write_text(re.sub(r'(?m)^torque_constant = "[^"]*"', "torque_constant = 1000000000", text, count=1))
    assert main(["compare", str(f)]) == 3
    out = capsys.readouterr()
    assert "internal error" not in out.err and "plan_failed" in out.out


def test_a_missing_key_names_the_misspelt_one_beside_it(tmp_path, capsys):
    f = tmp_path / "typo.toml"
    f.write_text((EXAMPLES / "ubc-corner-500rpm.toml").read_text().replace("slave_period", "slave_peroid", 1))
    assert main(["contour", str(f)]) == 2
    err = capsys.readouterr().err
    assert "machine.slave_period" in err and "'machine.slave_peroid' a misspelling" in err


def test_an_unknown_option_shows_the_subcommands_usage(capsys):
    with pytest.raises(SystemExit) as e:
        main(["design", "loop", str(EXAMPLES / "bender-design.toml"), "--csv", "d"])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("usage: axislab design loop") and "unrecognized arguments: --csv d" in err


def test_a_run_stopped_before_its_first_sample_has_no_measures(tmp_path, capsys):
    import json

    f = tmp_path / "huge.toml"
    f.write_text((EXAMPLES / "ubc-corner-500rpm.toml").read_text().replace('increment = "533 BLU"',
                                                                           'increment = "1e30 BLU"'))
    assert main(["contour", str(f), "--json"]) == 3
    run = json.loads(capsys.readouterr().out)["results"][0]
    assert run["status"] == "diverged" and run["steps"] == 0
    assert run["max_path_error_blu"] is None and run["eta_per_s"] is None


def test_csv_numbers_read_back_exactly_in_their_shortest_form():
    import numpy as np

    from axislab.cli.output import csv_bytes

    x = np.array([0.0005, 2.1021, 1 / 3])
    text = csv_bytes({"time_s": x, "state_line": np.array([1, 0, 1], np.uint8)}).decode()
    assert text.splitlines()[1] == "0.0005,1" and text.splitlines()[2] == "2.1021,0"
    assert [float(r.split(",")[0]) for r in text.splitlines()[1:]] == list(x)


def test_bend_angles_take_units_on_the_command_line(capsys):
    assert main(["bend", "--angle", "45 deg", "--json"]) in (0, 3)
    import json

    assert json.loads(capsys.readouterr().out)["results"][0]["target_deg"] == 45.0


def _refused(capsys, argv, out, *names):
    # Exit 2, one line naming each of `names`, no traceback, nothing written in --out.
    assert main([*argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert all(n in err for n in names), err
    assert not out.exists() or not any(out.iterdir())
    return err


def test_a_rated_voltage_above_the_default_amplifier_names_rated_voltage(tmp_path, capsys):
    # Pasch 1984 ch. 5 / section 6.2: the 15 V amplifier must reach the brake's rated (full-braking) voltage;
    # with only rated_voltage set, the message named the default amplifier_voltage = 15.0 instead.
    text = (EXAMPLES / "hybrid-actuator.toml").read_text()
    assert 'hysteresis = "0 A"' in text
    f = tmp_path / "act.toml"
    f.write_text(text.replace('hysteresis = "0 A"', 'hysteresis = "0 A"\nrated_voltage = "16 V"', 1))
    err = _refused(capsys, ["actuator", str(f)], tmp_path / "out", "actuator.brake.rated_voltage", "16 V", "15 V")
    assert "amplifier_voltage = " not in err


@pytest.mark.parametrize("old, new, key, owner", [
    ('kind = "learning"', 'kind = "curvature"', "algorithm.noise", "learning"),
    ('kind = "learning"', 'kind = "proportional"', "algorithm.noise", "learning")])
def test_a_setting_of_another_bend_algorithm_says_whose_it_is(tmp_path, capsys, old, new, key, owner):
    # docs/bending.md, scenario keys: noise is the learning algorithm's, gain and bound the proportional's
    # (eqs 5.3-5.4); "check its spelling" sent the reader looking for a typo.
    text = (EXAMPLES / "bend-learning.toml").read_text()
    f = tmp_path / "bend.toml"
    f.write_text(text.replace(old, new, 1))
    err = _refused(capsys, ["bend", str(f)], tmp_path / "out", key, f"the {owner} algorithm only")
    assert "spelling" not in err


def test_a_compare_scenario_refuses_settings_for_an_algorithm_it_does_not_run(tmp_path, capsys):
    # examples/bend-compare.toml gives the proportional algorithm's b = 0.75 and 10° bound (Table 5.3);
    # without proportional in compare they applied to nothing, silently.
    text = (EXAMPLES / "bend-compare.toml").read_text()
    line = 'compare = ["proportional", "curvature", "learning"]'
    assert line in text
    f = tmp_path / "bend.toml"
    f.write_text(text.replace(line, 'compare = ["curvature", "learning"]', 1))
    _refused(capsys, ["bend", str(f)], tmp_path / "out", "algorithm.kind", "'proportional'", "curvature, learning")


def test_an_algorithm_option_outside_the_compare_list_is_refused(tmp_path, capsys):
    text = (EXAMPLES / "bend-compare.toml").read_text()
    f = tmp_path / "bend.toml"
    f.write_text(text.replace('compare = ["proportional", "curvature", "learning"]',
                              'compare = ["proportional", "curvature"]', 1))
    _refused(capsys, ["bend", str(f), "--algorithm", "learning"], tmp_path / "out", "algorithm = 'learning'",
             "proportional, curvature")


def test_a_family_named_twice_is_refused(tmp_path, capsys):
    # As bend's compare list: the size scenario's [catalogue] families names each family once.
    text = (EXAMPLES / "size-pasch-hybrid.toml").read_text()
    fam = '"Pasch 1984 hybrid (air motor + particle brake)"'
    assert f"families = [{fam}, " in text
    f = tmp_path / "size.toml"
    f.write_text(text.replace(f"families = [{fam}, ", f"families = [{fam}, {fam}, ", 1))
    _refused(capsys, ["size", str(f)], tmp_path / "out", "catalogue.families[1]", "at most once")
