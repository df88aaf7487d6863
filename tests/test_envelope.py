"""Every command's JSON is one envelope of ``to_dict()`` results whose keys follow the unit convention
(docs/results.md), and every command's ``--csv`` writes the time series its results have."""

import csv
import json
import pathlib

import pytest

from axislab import __version__
from axislab.cli import main
from axislab.results import has_unit_suffix, names_a_quantity

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"

# (command line, exit code): every subcommand on an example that runs in seconds.
COMMANDS = [
    (["contour", "ubc-corner-500rpm.toml"], 0),
    (["contour", "ubc-circle-3hz.toml"], 3),
    (["compare", "compare-thesis.toml"], 0),
    (["design", "identify", "bender-tach-response.csv", "--real-poles", "1", "--complex-poles", "1",
      "--complex-zeros", "1"], 0),
    (["design", "loop", "bender-design.toml"], None),
    (["design", "discretize", "bender-design.toml"], None),
    (["design", "card", "bender-design.toml"], None),
    (["design", "third-order"], 0),
    (["size", "mit-robot-axis.toml"], 0),
    (["actuator", "hybrid-actuator.toml"], None),
    (["bend", "bend-45.toml"], None),
    (["magnet", "clamp-magnet.toml"], None),
    (["locate", "locate-casing.toml"], None),
    (["sweep", "sweep-corner.toml", "--quiet"], 0),
    (["tune", "tune-gcode.toml", "--quiet"], None),
    (["examples"], 0),
]


def _argv(cmd):
    return [str(EXAMPLES / a) if (EXAMPLES / a).is_file() else a for a in cmd]


def _keys(x, where=""):
    if isinstance(x, dict):
        for k, v in x.items():
            yield f"{where}.{k}", k, v
            yield from _keys(v, f"{where}.{k}")
    elif isinstance(x, list):
        for i, v in enumerate(x):
            yield from _keys(v, f"{where}[{i}]")


@pytest.fixture(scope="module")
def outputs():
    return {}


def _json(cmd, capsys):
    code = main(_argv(cmd) + ["--json"])
    return code, json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("cmd,code", COMMANDS, ids=[" ".join(c[:2]) for c, _ in COMMANDS])
def test_one_envelope_with_unit_suffixed_keys(cmd, code, capsys):
    got, data = _json(cmd, capsys)
    if code is not None:
        assert got == code
    else:
        assert got in (0, 3)
    assert list(data) == ["axislab", "command", "scenario", "title", "results"]
    assert data["axislab"] == __version__
    assert data["command"] == " ".join(c for c in cmd if not c.endswith((".toml", ".csv")) and not c.startswith("-")
                                       and not c.isdigit())
    assert isinstance(data["results"], list) and data["results"]
    bad = [path for path, key, value in _keys(data["results"])
           if isinstance(value, (int, float)) and not isinstance(value, bool)
           and names_a_quantity(key) and not has_unit_suffix(key)]
    assert bad == [], f"keys naming a quantity without a unit suffix: {bad[:10]}"
    # Strict JSON: main() printed it with allow_nan=False, so no NaN/Infinity can be in it.
    assert "NaN" not in json.dumps(data) and "Infinity" not in json.dumps(data)


def test_csv_writes_one_file_per_run(tmp_path, capsys):
    out = tmp_path / "series"
    assert main([str(a) for a in ["contour", EXAMPLES / "ubc-corner-500rpm.toml", "--csv", out]]) == 0
    files = sorted(out.glob("*.csv"))
    assert len(files) == 6
    with open(files[0]) as f:
        rows = list(csv.reader(f))
    header = rows[0]
    assert header[0] == "time_s" and all(has_unit_suffix(h) or h in ("reference_index", "state_line")
                                         for h in header)
    assert len(rows) > 100 and all(len(r) == len(header) for r in rows)
    assert "6 time-series files written" in capsys.readouterr().out


@pytest.mark.parametrize("bad", ["file", "input", "empty", "unwritable"])
def test_out_is_checked_before_any_work(tmp_path, capsys, bad, monkeypatch):
    scenario = EXAMPLES / "ubc-corner-500rpm.toml"
    if bad == "file":
        target = tmp_path / "afile"
        target.write_text("x")
    elif bad == "input":
        target = scenario
    elif bad == "empty":
        target = ""
    else:
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o500)
        target = ro / "plots"
        import os

        if os.access(ro, os.W_OK):  # root ignores permissions: nothing to test
            pytest.skip("running as a user who may write anywhere")
    ran = []
    import axislab.contour.report as report

    monkeypatch.setattr(report, "contour_report", lambda *a, **k: ran.append(1))
    for option in ("--out", "--csv"):
        assert main(["contour", str(scenario), option, str(target)]) == 2
        err = capsys.readouterr().err
        assert err.startswith("axislab: error: " + option) and len(err.strip().splitlines()) == 1
    assert ran == []
