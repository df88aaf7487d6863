"""``axislab sweep``: the table, --json, --csv/--parquet, --out, --resume after Ctrl-C, the progress bar
and bad input (exit 2, one line naming the key, the value and what was expected)."""

import io
import json
import pathlib

import pytest

from axislab.cli import main
from axislab.cli.output import Bar

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"
EXAMPLE = str(EXAMPLES / "sweep-corner.toml")


def test_table_and_json(capsys):
    assert main(["sweep", EXAMPLE]) == 0
    out = capsys.readouterr().out
    assert "Pareto front of traverse_time against max_path_error" in out
    assert "Table 4.1's presets" in out and "velocity spline" in out
    assert main(["sweep", EXAMPLE, "--json"]) == 0
    env = json.loads(capsys.readouterr().out)
    assert env["command"] == "sweep" and env["scenario"] == EXAMPLE
    res = env["results"][0]
    assert res["status"] == "ok" and len(res["points"]) == 216 and res["pareto"]


def test_csv_out_and_resume_of_a_finished_file(tmp_path, capsys):
    f, out = tmp_path / "rows.csv", tmp_path / "plots"
    assert main(["sweep", EXAMPLE, "--csv", str(f), "--out", str(out), "--quiet"]) == 0
    text = f.read_text()
    assert text.count("\n") == 1 + 216
    names = sorted(p.name for p in out.iterdir())
    assert "corner-500-rpm-pareto.png" in names and "corner-500-rpm-heatmap-traverse-time.png" in names
    capsys.readouterr()
    assert main(["sweep", EXAMPLE, "--csv", str(f), "--resume"]) == 0
    assert f.read_text() == text


def test_ctrl_c_writes_the_finished_chunks_and_resume_completes_them(tmp_path, capsys, monkeypatch):
    from axislab.contour import batch

    fresh = tmp_path / "fresh.csv"
    assert main(["sweep", EXAMPLE, "--csv", str(fresh), "--chunk", "16"]) == 0
    real, calls = batch.run_batch, []

    def interrupted(*a, **kw):
        calls.append(1)
        if len(calls) == 5:          # third chunk, first controller
            raise KeyboardInterrupt
        return real(*a, **kw)

    monkeypatch.setattr(batch, "run_batch", interrupted)
    f = tmp_path / "rows.csv"
    capsys.readouterr()
    assert main(["sweep", EXAMPLE, "--csv", str(f), "--chunk", "16"]) == 130
    cap = capsys.readouterr()
    assert "interrupted" in cap.err and "points 32-107" in cap.out
    assert f.read_text().count(",not_run,") == (108 - 32) * 2
    monkeypatch.setattr(batch, "run_batch", real)
    assert main(["sweep", EXAMPLE, "--csv", str(f), "--chunk", "16", "--resume"]) == 0
    assert f.read_text() == fresh.read_text()


def test_parquet(tmp_path, capsys):
    f, c = tmp_path / "rows.parquet", tmp_path / "rows.csv"
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        assert main(["sweep", EXAMPLE, "--parquet", str(f), "--csv", str(c)]) == 2
        err = capsys.readouterr().err
        assert "--parquet" in err and "pip install pyarrow" in err
        assert not f.exists() and not c.exists()          # refused before any work: nothing written
        return
    assert main(["sweep", EXAMPLE, "--parquet", str(f)]) == 0
    import pyarrow.parquet as pq

    t = pq.read_table(f)
    assert t.num_rows == 216 and "max_path_error_blu" in t.column_names


@pytest.mark.parametrize("edit,match", [
    ('"controller.delta_static" = { from = "0 BLU", to = "80 BLU", steps = 9 }',
     "sweep.parameters.'controller.delta_static'.from = '0 s': expected a quantity in BLU"),
    ('"controller.delta_static" = { from = "0 BLU", to = "80 BLU", steps = 9 }',
     "sweep.parameters.'controller.delta_statik' = 'controller.delta_statik': expected one of"),
    ('method = "grid"', "sweep.method = 'halton': expected one of grid, random, sobol"),
])
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, edit, match):
    text = pathlib.Path(EXAMPLE).read_text()
    if "'0 s'" in match:
        new = edit.replace('"0 BLU"', '"0 s"')
    elif "statik" in match:
        new = edit.replace("delta_static", "delta_statik")
    else:
        new = 'method = "halton"'
    f = tmp_path / "bad.toml"
    f.write_text(text.replace(edit, new))
    out = tmp_path / "rows.csv"
    assert main(["sweep", str(f), "--csv", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and match in err[0]
    assert not out.exists()


def test_option_errors(tmp_path, capsys):
    assert main(["sweep", EXAMPLE, "--resume"]) == 2
    assert "--resume = True: expected --csv FILE or --parquet FILE" in capsys.readouterr().err
    assert main(["sweep", EXAMPLE, "--csv", str(tmp_path)]) == 2
    assert "a file name (this is a folder)" in capsys.readouterr().err
    assert main(["sweep", EXAMPLE, "--chunk", "0"]) == 2
    assert main(["sweep", EXAMPLE, "--csv", EXAMPLE]) == 2
    assert "a file other than the scenario" in capsys.readouterr().err
    # A file of another sweep is refused, not mixed in.
    f = tmp_path / "rows.csv"
    f.write_text("sweep_id,path,controller,point,status,message\nabc,p,c,0,ok,\n")
    assert main(["sweep", EXAMPLE, "--csv", str(f), "--resume"]) == 2
    assert "written by this sweep" in capsys.readouterr().err


class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_progress_bar_on_a_terminal_only_and_not_quiet(monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_tqdm(name, *a, **kw):           # the fallback bar (tqdm is optional at run time)
        if name == "tqdm":
            raise ImportError(name)
        return real_import(name, *a, **kw)

    monkeypatch.setattr(builtins, "__import__", no_tqdm)
    s = _Tty()
    bar = Bar(False, s)
    bar.t0 -= 10.0                          # ten seconds in, a quarter done: 30 s left
    bar(25, 100)
    assert "25/100 runs, 30 s left" in s.getvalue()
    quiet = _Tty()
    b = Bar(True, quiet)
    b.t0 -= 10.0
    b(25, 100)
    assert quiet.getvalue() == ""
    pipe = io.StringIO()                    # not a terminal
    b = Bar(False, pipe)
    b.t0 -= 10.0
    b(25, 100)
    assert pipe.getvalue() == ""


def test_json_keys_follow_the_unit_convention(capsys):
    """docs/results.md: a numeric key that names a quantity ends in its unit suffix."""
    from axislab.results import has_unit_suffix, names_a_quantity

    assert main(["sweep", EXAMPLE, "--json"]) == 0
    env = json.loads(capsys.readouterr().out)

    def walk(x):
        if isinstance(x, dict):
            for k, v in x.items():
                if isinstance(v, (int, float)) and not isinstance(v, bool) or v is None:
                    # the key path's last part is the key (machine.master_period_s)
                    leaf = k.rsplit(".", 1)[-1]
                    if leaf == "velocity_average":
                        continue        # a count of master periods (eq 3.11): a number without a unit
                    assert not names_a_quantity(leaf) or has_unit_suffix(leaf), k
                walk(v)
        elif isinstance(x, list):
            for v in x:
                walk(v)

    walk(env)


def test_sigterm_writes_the_finished_chunks_too(tmp_path, capsys, monkeypatch):
    from axislab.contour import batch

    real, calls = batch.run_batch, []

    def terminated(*a, **kw):
        calls.append(1)
        if len(calls) == 3:          # as the CLI's SIGTERM handler raises it
            raise SystemExit(128 + 15)
        return real(*a, **kw)

    monkeypatch.setattr(batch, "run_batch", terminated)
    f = tmp_path / "rows.csv"
    assert main(["sweep", EXAMPLE, "--csv", str(f), "--chunk", "50"]) == 143
    assert f.read_text().count(",not_run,") == (108 - 50) * 2


def test_checkpoint_keeps_the_chunks_of_a_sweep_that_dies(tmp_path, capsys, monkeypatch):
    """A failure that is no Ctrl-C (here an internal error: exit 1) leaves the last checkpoint, which
    --resume completes."""
    from axislab.contour import batch

    real, calls = batch.run_batch, []

    def dies(*a, **kw):
        calls.append(1)
        if len(calls) == 5:
            raise RuntimeError("the machine went away")
        return real(*a, **kw)

    monkeypatch.setattr(batch, "run_batch", dies)
    f = tmp_path / "rows.csv"
    assert main(["sweep", EXAMPLE, "--csv", str(f), "--chunk", "30", "--checkpoint", "0"]) == 1
    # Two chunks of 30 finished before the fifth call (a chunk is a call per controller); the first is
    # always written, the second only if it came more than ten times the first write's cost later (the
    # checkpoint's rate limit), which depends on this machine's speed.
    assert f.read_text().count(",not_run,") in ((108 - 30) * 2, (108 - 60) * 2)
    monkeypatch.setattr(batch, "run_batch", real)
    assert main(["sweep", EXAMPLE, "--csv", str(f), "--chunk", "30", "--resume"]) == 0
    assert ",not_run," not in f.read_text()
    assert main(["sweep", EXAMPLE, "--checkpoint", "-1"]) == 2
