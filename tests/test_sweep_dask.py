"""``axislab sweep --dask``: the chunks of a sweep on a Dask cluster (docs/sweep.md "On a cluster").

The reference is the local backend (``sweep_report`` without an executor: the same core batch entry in
this process), which tests/test_sweep.py checks against ``Machine.run`` and Table 4.1 of Seethaler
(1993). Here every figure of every row must be the same float, bit for bit, from a LocalCluster of two
worker processes, whether the chunks come back in order or not; --resume and Ctrl-C keep working, and
bad addresses exit 2 with one line. One cluster serves the whole module.
"""

import copy
import pathlib
import sys

import numpy as np
import pytest

from axislab.cli import main
from axislab.contour import sweep as sweep_mod
from axislab.contour.sweep_files import read_rows, write_rows
from axislab.scenario import load

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"
EXAMPLE = str(EXAMPLES / "sweep-corner.toml")


@pytest.fixture(scope="module")
def cluster():
    """A LocalCluster of two worker processes, one thread each, and its DaskChunks."""
    distributed = pytest.importorskip("distributed")
    import logging

    from axislab.contour.sweep_dask import DaskChunks

    c = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                                 silence_logs=logging.ERROR)
    client = distributed.Client(c)
    yield c, DaskChunks(client)
    client.close()
    c.close()


def _sobol():
    d = copy.deepcopy(load(EXAMPLE))
    d["sweep"] = {"method": "sobol", "samples": 64, "seed": 3, "chunk": 8,
                  "parameters": {"controller.delta_static": {"from": "0 BLU", "to": "80 BLU"},
                                 "controller.allowance": {"from": 0.25, "to": 1.5},
                                 "axis_defaults.filter.zeta": {"from": 0.6, "to": 1.2}}}
    return sweep_mod.parse(d, "test", str(EXAMPLES))


def _same_rows(a, b):
    assert list(a) == list(b)
    for k in a:
        if a[k].dtype == object:
            assert a[k].tolist() == b[k].tolist(), k
        else:   # bit for bit: the same bytes, NaN where NaN
            assert np.asarray(a[k]).tobytes() == np.asarray(b[k]).tobytes(), k


@pytest.mark.parametrize("which", ["example", "sobol"])
def test_dask_rows_are_the_local_rows_bit_for_bit(cluster, which):
    sw = sweep_mod.read(EXAMPLE) if which == "example" else _sobol()
    local = sweep_mod.sweep_report(sw, chunk=16)
    _, ex = cluster
    on_dask = sweep_mod.sweep_report(sw, chunk=16, executor=ex)
    _same_rows(local.rows(), on_dask.rows())
    res = on_dask.results[0]
    assert res.status == "ok" and res.pareto().tolist() == local.results[0].pareto().tolist()
    assert on_dask.results[0].presets == local.results[0].presets
    if which == "example":            # docs/sweep.md: 108 points x 2 controllers, the front of 22 rows
        assert res.n_points == 108 and len(res.pareto()) == 22


def test_out_of_order_chunks_land_at_their_points(cluster):
    """A window of one chunk in flight against many: the same rows (the order of the table is the
    points', not the order the workers finish in)."""
    from axislab.contour.sweep_dask import DaskChunks

    _, ex = cluster
    sw = _sobol()
    narrow = sweep_mod.sweep_report(sw, executor=DaskChunks(ex.client, window=1))
    wide = sweep_mod.sweep_report(sw, executor=DaskChunks(ex.client, window=64))
    _same_rows(narrow.rows(), wide.rows())


def test_ctrl_c_keeps_whole_chunks_and_resume_on_dask_completes_them(cluster, tmp_path):
    _, ex = cluster
    sw = _sobol()                       # 64 points, chunks of 8, two controllers
    full = sweep_mod.sweep_report(sw)
    seen = []

    def stop_at_third_chunk(done, total):
        seen.append(done)
        if len(seen) == 3:
            raise KeyboardInterrupt

    part = sweep_mod.sweep_report(sw, executor=ex, progress=stop_at_third_chunk)
    assert part.exit_code == 130 and seen == [16, 32, 48]     # one step per chunk: 8 points x 2 controllers
    missing = part.results[0].missing_points()
    assert len(missing) == 64 - 16                            # two whole chunks kept, the third dropped
    kept = set(range(64)) - set(missing)
    chunks = {i // 8 for i in kept}
    assert len(chunks) == 2 and kept == {8 * k + j for k in chunks for j in range(8)}   # whole chunks
    f = tmp_path / "part.csv"
    write_rows(f, part.rows(), "csv")
    totals = []
    resumed = sweep_mod.sweep_report(sw, executor=ex, done=read_rows(f, "csv"),
                                     progress=lambda done, total: totals.append(total))
    assert totals[0] == 48 * 2
    _same_rows(full.rows(), resumed.rows())


def test_cli_against_a_running_scheduler_and_resume(cluster, tmp_path, capsys):
    c, _ = cluster
    local, on_dask = tmp_path / "local.csv", tmp_path / "dask.csv"
    assert main(["sweep", EXAMPLE, "--csv", str(local), "--quiet"]) == 0
    assert main(["sweep", EXAMPLE, "--csv", str(on_dask), "--quiet", "--dask", c.scheduler_address]) == 0
    assert on_dask.read_text() == local.read_text()
    # --resume on the cluster: a file with its last chunks not run is completed to the same file.
    cut = tmp_path / "cut.csv"
    rows = read_rows(local, "csv")
    part = {k: np.array(v, copy=True) for k, v in rows.items()}
    late = np.asarray(part["point"]).astype(int) >= 64
    part["status"] = np.where(late, "not_run", np.asarray(part["status"]).astype(object))
    write_rows(cut, part, "csv")
    assert cut.read_text().count(",not_run,") == (108 - 64) * 2
    capsys.readouterr()
    assert main(["sweep", EXAMPLE, "--csv", str(cut), "--resume", "--chunk", "16", "--quiet",
                 "--dask", c.scheduler_address]) == 0
    assert cut.read_text() == local.read_text()


def test_cli_dask_local_with_two_workers(tmp_path):
    pytest.importorskip("distributed")
    local, on_dask = tmp_path / "local.csv", tmp_path / "dask.csv"
    assert main(["sweep", EXAMPLE, "--csv", str(local), "--quiet"]) == 0
    assert main(["sweep", EXAMPLE, "--csv", str(on_dask), "--quiet", "--dask", "local", "--workers", "2"]) == 0
    assert on_dask.read_text() == local.read_text()


@pytest.mark.parametrize("argv,match", [
    (["--dask", "my-cluster"], "--dask = 'my-cluster': expected local, or a running scheduler's address tcp://HOST:PORT"),
    (["--dask", "tcp://127.0.0.1:1"], "--dask = 'tcp://127.0.0.1:1': expected a running scheduler at this address"),
    (["--workers", "2"], "--workers = 2: expected --dask local as well"),
    (["--dask", "local", "--workers", "0"], "--workers = 0: expected a whole number >= 1"),
])
def test_bad_dask_options_exit_2_with_one_line(tmp_path, capsys, monkeypatch, argv, match):
    if "--dask" in argv:
        pytest.importorskip("distributed")
    from axislab.contour import sweep_dask

    monkeypatch.setattr(sweep_dask, "CONNECT_TIMEOUT", 2.0)
    out = tmp_path / "rows.csv"
    assert main(["sweep", EXAMPLE, "--csv", str(out), "--quiet", *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and match in err[0], err
    assert not out.exists()


def test_dask_not_installed_exits_2_naming_the_option_and_the_install(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)       # import distributed: ImportError
    out = tmp_path / "rows.csv"
    assert main(["sweep", EXAMPLE, "--csv", str(out), "--dask", "local"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--dask" in err[0] and 'pip install "axislab[dask]"' in err[0]
    assert not out.exists()


def test_a_terminals_ctrl_c_on_dask_local_exits_130_with_the_finished_chunks_written(tmp_path):
    """SIGINT to the whole process group (what a terminal's Ctrl-C sends, the workers included) once
    the first checkpoint is written: exit 130, one line on stderr (no worker's traceback), the rows
    written with the rest not_run."""
    pytest.importorskip("distributed")
    import os
    import signal
    import subprocess
    import time

    big = tmp_path / "big.toml"          # 400 x 100 x 2 = 80000 points: minutes, far from done at the signal
    big.write_text(pathlib.Path(EXAMPLE).read_text().replace("steps = 9 }", "steps = 400 }")
                   .replace("steps = 6 }", "steps = 100 }"))
    rows = tmp_path / "rows.csv"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    p = subprocess.Popen([sys.executable, "-m", "axislab", "sweep", str(big), "--csv", str(rows), "--chunk", "256",
                          "--checkpoint", "0", "--dask", "local", "--workers", "2"], env=env, start_new_session=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 120
        while not rows.exists() and p.poll() is None and time.monotonic() < deadline:
            time.sleep(0.1)
        assert rows.exists(), "no checkpoint written"
        os.killpg(p.pid, signal.SIGINT)
        out, err = p.communicate(timeout=120)
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == 130, err
    assert err.strip().splitlines() == ["axislab: interrupted: the finished points are kept and written; "
                                        "rerun with --resume to run the rest"]
    assert "did not run" in out
    back = read_rows(rows, "csv")
    status = np.asarray(back["status"]).astype(str)
    assert len(status) == 160000 and 0 < np.sum(status == "not_run") < 160000


def test_a_scheduler_without_workers_or_with_another_axislab_exits_2(cluster, tmp_path, capsys, monkeypatch):
    distributed = pytest.importorskip("distributed")
    import logging

    from axislab.contour import sweep_dask

    monkeypatch.setattr(sweep_dask, "CONNECT_TIMEOUT", 1.0)
    out = tmp_path / "rows.csv"
    with distributed.LocalCluster(n_workers=0, processes=False, protocol="tcp", dashboard_address=":0",
                                  silence_logs=logging.ERROR) as empty:
        assert main(["sweep", EXAMPLE, "--csv", str(out), "--dask", empty.scheduler_address]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "expected a scheduler with workers that have axislab" in err[0], err
    # The workers' axislab (the real one, imported there) differs from this process's (patched here).
    import axislab

    monkeypatch.setattr(axislab, "__version__", "0.0.0-other")
    c, _ = cluster
    assert main(["sweep", EXAMPLE, "--csv", str(out), "--dask", c.scheduler_address]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "expected workers with axislab 0.0.0-other, as here (worker tcp://" in err[0], err
    assert not out.exists()
