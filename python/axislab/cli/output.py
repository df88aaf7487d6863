"""What every subcommand shares on the way out: the table or the JSON envelope, PNG figures, CSV (or
Parquet) time series, output folders checked before any work and written all or nothing, and a
progress bar on a terminal.
"""

from __future__ import annotations

import io
import json
import os
import re
import shutil
import sys
import tempfile
import time

from axislab.exceptions import InputError
from axislab.results import slug

_TMP_PREFIX = ".axislab-tmp-"


class Bar:
    """A progress bar with the time left: tqdm's where installed, else one line of the project's own;
    shown only on a terminal, after the first second, and never with ``quiet``.

    Call it with ``(done, total)`` or ``(done, total, label)`` as the work goes, and :meth:`close` it at
    the end. ``unit`` names what is counted (``"run"``, ``"figure"``), ``desc`` the work (tqdm's prefix).
    """

    def __init__(self, quiet=False, stream=None, unit="run", desc=None):
        self.stream = stream or sys.stderr
        self.on = not quiet and self.stream.isatty()
        self.unit, self.desc = unit, desc or "sweep"
        self.bar, self.t0 = None, time.monotonic()

    def __call__(self, done, total, label=""):
        if not self.on:
            return
        try:
            from tqdm import tqdm
        except ImportError:
            tqdm = None
        if tqdm is not None:
            if self.bar is None:
                self.bar = tqdm(total=total, unit=self.unit, delay=1.0, file=self.stream, smoothing=0.1,
                                desc=self.desc, leave=False)
            if self.bar.total != total:           # the count became known (figures made, then drawn)
                self.bar.total = total
            if label:
                self.bar.set_postfix_str(label[:40], refresh=False)
            self.bar.update(done - self.bar.n)
            return
        elapsed = time.monotonic() - self.t0
        if elapsed < 1.0 and done < total:
            return
        left = elapsed / done * (total - done) if done else float("nan")
        width = 24
        k = int(width * done / total) if total else width
        tail = f" {label[:40]:<40}" if label else "   "
        self.stream.write(f"\r[{'#' * k}{'.' * (width - k)}] {done}/{total} {self.unit}s, {left:.0f} s left{tail}")
        if done == total:
            self.stream.write("\n")
        self.stream.flush()

    def close(self):
        """End the bar (tqdm's leaves no line behind)."""
        if self.bar is not None:
            self.bar.close()


def progress(i, n, label, stream=None):
    """A one-line progress bar on a terminal; silent when stderr is not a terminal."""
    stream = stream or sys.stderr
    if not stream.isatty():
        return
    width = 24
    done = int(width * i / n) if n else width
    stream.write(f"\r[{'#' * done}{'.' * (width - done)}] {i}/{n} {label[:60]:<60}")
    if i == n:
        stream.write("\n")
    stream.flush()


def check_output_dir(option, path, inputs=()):
    """Refuse, before any work, an output folder that could not take the files.

    ``path`` must be a non-empty name that is not an existing file, not one of ``inputs``, and inside
    a folder that exists (or can be made) and is writable.
    """
    if path is None:
        return
    if not str(path).strip():
        raise InputError(option, path, "a folder name (it is empty)")
    p = os.path.abspath(path)
    for i in inputs:
        if i is not None and os.path.abspath(str(i)) == p:
            raise InputError(option, path, "a folder other than the input file")
    if os.path.exists(p) and not os.path.isdir(p):
        raise InputError(option, path, "a folder (this is an existing file)")
    probe = p
    while not os.path.exists(probe):
        parent = os.path.dirname(probe)
        if parent == probe:
            break
        probe = parent
    if not os.path.isdir(probe):
        raise InputError(option, path, f"a folder ({probe} is a file)")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise InputError(option, path, f"a folder this user can write ({probe} is not writable)")


def _pid_alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _remove_stale(parent):
    """Remove the temporary folders of axislab runs that were killed before they could clean up."""
    try:
        names = os.listdir(parent)
    except OSError:
        return
    for n in names:
        m = re.match(re.escape(_TMP_PREFIX) + r"(\d+)-", n)
        if m and not _pid_alive(int(m.group(1))):
            shutil.rmtree(os.path.join(parent, n), ignore_errors=True)


def write_files(out, files):
    """Write ``{file name: bytes}`` into the folder ``out``, all or nothing.

    The files go into a temporary folder beside ``out`` first and are then renamed into place, so a
    failure leaves ``out`` as it was; the temporary folder carries the process id, and a later run
    removes the folders of runs that were killed before they could.
    """
    out = os.path.abspath(out)
    parent = os.path.dirname(out)
    os.makedirs(parent, exist_ok=True)
    _remove_stale(parent)
    tmp = tempfile.mkdtemp(prefix=f"{_TMP_PREFIX}{os.getpid()}-", dir=parent)
    try:
        for name, data in files.items():
            with open(os.path.join(tmp, name), "wb") as f:
                f.write(data)
        os.makedirs(out, exist_ok=True)
        for name in files:
            os.replace(os.path.join(tmp, name), os.path.join(out, name))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return [os.path.join(out, n) for n in files]


def figure_names(names):
    """File names ``NAME.png`` for figure names: each :func:`axislab.results.slug`'s (lower-case letters,
    digits and single dashes, none leading or trailing), ``-2``, ``-3``, ... after a name taken.

    Examples
    --------
    >>> figure_names(["P  -- PID", "corner 500 rpm-cross-coupled, variable gain-xy", "p pid"])
    ['p-pid.png', 'corner-500-rpm-cross-coupled-variable-gain-xy.png', 'p-pid-2.png']
    """
    out = []
    for name in names:
        base = slug(name)
        fname, k = f"{base}.png", 2
        while fname in out:
            fname, k = f"{base}-{k}.png", k + 1
        out.append(fname)
    return out


def render_figures(figures, show_progress=True, bar=None):
    """``{name: Figure}`` as ``{name.png: PNG bytes}`` (:func:`figure_names`), with a progress bar:
    ``bar`` (a :class:`Bar`), else one of its own when ``show_progress``."""
    from axislab.plot import png_bytes

    own = bar is None
    bar = Bar(quiet=not show_progress, unit="figure", desc="figures") if own else bar
    out, n = {}, len(figures)
    try:
        for i, (fname, (name, fig)) in enumerate(zip(figure_names(figures), figures.items())):
            bar(i, n, name)
            out[fname] = png_bytes(fig)
        bar(n, n, "drawn")
    finally:
        if own:
            bar.close()
    return out


def csv_bytes(columns):
    """Columns ``{name: 1-D array}`` as CSV text with a header; each number written in the shortest
    form that reads back to the same float (whole-number columns as integers)."""
    import numpy as np

    names = list(columns)
    cols = []
    for n in names:
        a = np.asarray(columns[n])
        cols.append([str(int(x)) for x in a] if a.dtype.kind in "iub" else [repr(float(x)) for x in a])
    lines = [",".join(names)] + [",".join(row) for row in zip(*cols)]
    return ("\n".join(lines) + "\n").encode()


def parquet_bytes(columns):
    """Columns as a Parquet file (needs pyarrow)."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise InputError("--parquet", True, "pyarrow installed (pip install pyarrow)") from None
    buf = io.BytesIO()
    pq.write_table(pa.table({k: list(v) for k, v in columns.items()}), buf)
    return buf.getvalue()


def timeseries_files(series, parquet=False):
    """``{run name: columns}`` as ``{file name: bytes}``, one CSV (or Parquet) file per run."""
    ext, encode = (".parquet", parquet_bytes) if parquet else (".csv", csv_bytes)
    out = {}
    for name, cols in series.items():
        base, k = slug(name), 2
        fname = base + ext
        while fname in out:
            fname, k = f"{base}-{k}{ext}", k + 1
        out[fname] = encode(cols)
    return out


def dumps(report):
    """The JSON text of a report's envelope (strict JSON: no NaN or infinity)."""
    return json.dumps(report.to_dict(), indent=2, allow_nan=False)


def emit(report, args, stdout=None):
    """Print the report (table, or JSON with ``--json``) and write ``--out`` figures and ``--csv`` series.

    The text is made first and the files next, so an error in either leaves nothing half written.
    """
    stdout = stdout or sys.stdout
    as_json = getattr(args, "json", False)
    text = dumps(report) if as_json else report.table().rstrip("\n")
    notes = []
    out = getattr(args, "out", None)
    if out:
        # One bar from the figures' making (a few seconds before the first is drawn) to the last PNG;
        # off with --quiet and off a terminal, as the runs' bars are.
        bar = Bar(quiet=getattr(args, "quiet", False), unit="figure", desc="figures")
        try:
            bar(0, 1, "making the figures")
            files = write_files(out, render_figures(report.figures(), bar=bar))
        finally:
            bar.close()
        notes.append(f"{len(files)} plots written to {out}")
    csv_dir = getattr(args, "csv", None)
    if csv_dir:
        series = report.timeseries() or {}
        if not series:
            notes.append("no time series to write: this command has none")
        else:
            files = write_files(csv_dir, timeseries_files(series, parquet=getattr(args, "parquet", False)))
            notes.append(f"{len(files)} time-series files written to {csv_dir}")
    stdout.write(text + "\n")
    for n in notes:
        print(n, file=sys.stderr if as_json else stdout)
    stdout.flush()
