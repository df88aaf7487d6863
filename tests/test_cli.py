"""The ``axislab contour`` command: table, JSON, plots, and bad input (exit code 2, one message)."""

import json
import pathlib
import subprocess
import sys

import pytest

from axislab.cli import main

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"
GOOD = (EXAMPLES / "ubc-corner-500rpm.toml").read_text()


def test_json_has_the_promised_keys(capsys):
    assert main(["contour", str(EXAMPLES / "ubc-corner-500rpm.toml"), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["command"] == "contour" and len(out["results"]) == 6
    for row in out["results"]:
        for key in ("controller", "path", "status", "traverse_time_s", "max_path_error_blu", "rms_path_error_blu",
                    "hold_time_s", "max_path_error_master_blu", "eta_per_s", "peak_current_a"):
            assert key in row


def test_table_and_plots(tmp_path, capsys):
    out = tmp_path / "plots"
    # The clamp holds y for good: the velocity spline holds the feed until the timeout, so exit 3.
    assert main(["contour", str(EXAMPLES / "ubc-disturbance.toml"), "--out", str(out)]) == 3
    text = capsys.readouterr().out
    assert "velocity spline" in text and "feed_hold_timeout (y" in text
    pngs = sorted(p.name for p in out.glob("*.png"))
    assert "line-65-rpm-xy-all.png" in pngs and len(pngs) == 1 + 2 * 3
    assert all((out / p).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in pngs)
    assert not list(tmp_path.glob(".axislab-*"))
    assert "plots written to" in text


@pytest.mark.parametrize("module", ["axislab", "axislab.cli"])
def test_python_m_runs(module):
    p = subprocess.run([sys.executable, "-m", module, "contour", str(EXAMPLES / "ubc-corner-500rpm.toml")],
                       capture_output=True, text=True)
    assert p.returncode == 0 and "simple servo" in p.stdout


BAD = [
    # (replace this, with this, words the message must contain)
    ('master_period = "16 ms"', "", ["machine.master_period", "missing"]),
    ('substeps = 3', 'substeps = 3\nsubstep = 3', ["machine.substep", "no such key"]),
    ('slave_period = "0.5 ms"', 'slave_period = "0 ms"', ["machine.slave_period", "> 0"]),
    ('master_period = "16 ms"', 'master_period = "16.2 ms"', ["machine.master_period", "whole multiple"]),
    ('current_limit = "10 A"', 'current_limit = "10 s"', ["current_limit", "10 s", "[current]"]),
    ('torque_constant = "0.2967 N*m/A"', 'torque_constant = "nan N*m/A"', ["torque_constant", "finite"]),
    ('kind = "velocity_spline"', 'kind = "velocity_splin"', ["controller[3].kind", "velocity_splin", "one of"]),
    ('legs = [4, 6, 4]', 'legs = [4, 0, 4]', ["path[0].legs", "[4, 0, 4]"]),
]


@pytest.mark.parametrize("old,new,words", BAD)
def test_bad_input_exits_2_with_one_message(tmp_path, capsys, old, new, words):
    assert old in GOOD
    f = tmp_path / "bad.toml"
    f.write_text(GOOD.replace(old, new, 1))
    out = tmp_path / "out"
    assert main(["contour", str(f), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("axislab: error:") and len(err.splitlines()) == 1
    for w in words:
        assert w in err
    assert "Traceback" not in err
    assert not out.exists()


def test_missing_file_and_unknown_strategy(tmp_path, capsys):
    assert main(["contour", str(tmp_path / "nope.toml")]) == 2
    assert "nope.toml" in capsys.readouterr().err
    assert main(["contour", str(EXAMPLES / "ubc-corner-500rpm.toml"), "--controller", "bogus"]) == 2
    assert "--controller" in capsys.readouterr().err


def test_debug_shows_traceback(tmp_path, capsys):
    f = tmp_path / "bad.toml"
    f.write_text(GOOD.replace('current_limit = "10 A"', 'current_limit = "10 s"'))
    assert main(["contour", str(f), "--debug"]) == 2
    assert "Traceback" in capsys.readouterr().err


def test_speed_of_the_wrong_dimension(tmp_path, capsys):
    f = tmp_path / "bad.toml"
    f.write_text(GOOD.replace('increment = "533 BLU"', 'speed = "3 s"'))
    assert main(["contour", str(f)]) == 2
    err = capsys.readouterr().err
    assert "path[0].speed" in err and "'3 s'" in err and "rpm" in err


@pytest.mark.parametrize("argv,build", [
    (["contour", "ubc-corner-500rpm.toml"], lambda p: __import__("axislab.contour.report", fromlist=["x"]).contour_report(p)),
    (["compare", "compare-thesis.toml"], lambda p: __import__("axislab.contour.compare", fromlist=["x"]).compare_report(p)),
    (["examples"], lambda p: __import__("axislab.examples", fromlist=["x"]).copy_examples()),
])
def test_json_is_the_reports_to_dict(argv, build, capsys):
    # The CLI formats, the library computes: `axislab X --json` prints exactly the report's to_dict().
    path = str(EXAMPLES / argv[1]) if len(argv) > 1 else None
    code = main([argv[0]] + ([path] if path else []) + ["--json"])
    printed = json.loads(capsys.readouterr().out)
    report = build(path)
    assert code == report.exit_code
    assert printed == json.loads(json.dumps(report.to_dict()))


def test_a_killed_runs_temporary_folder_is_removed_by_the_next(tmp_path):
    # A run killed while writing (SIGKILL: no clean-up) leaves .axislab-tmp-PID-*; the next run that
    # writes beside it removes it once that process is gone, and leaves a living process's alone.
    import os

    from axislab.cli.output import write_files

    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    stale = tmp_path / f".axislab-tmp-{int(dead.stdout)}-abc"
    alive = tmp_path / f".axislab-tmp-{os.getpid()}-def"
    stale.mkdir()
    alive.mkdir()
    write_files(str(tmp_path / "plots"), {"a.png": b"x"})
    assert not stale.exists() and alive.exists()
    assert (tmp_path / "plots" / "a.png").read_bytes() == b"x"


def test_a_closed_pipe_ends_quietly(monkeypatch, capsys):
    # `axislab ... --json | head`: the reader goes away and the next write raises BrokenPipeError; the
    # command ends without a word on stderr (pipes here may be too large for a real reader to cause it).
    import io
    import os

    class ClosedPipe(io.TextIOBase):
        def write(self, text):
            raise BrokenPipeError(32, "Broken pipe")

        def fileno(self):
            return os.open(os.devnull, os.O_WRONLY)

    monkeypatch.setattr(sys, "stdout", ClosedPipe())
    code = main(["contour", str(EXAMPLES / "ubc-corner-500rpm.toml"), "--json"])
    assert code == 0 and capsys.readouterr().err == ""
