"""A sweep's rows on disk: CSV or Parquet, one row per point, controller and path, written atomically
(a temporary file beside the target, then a rename) and read back for ``--resume``."""

import csv
import io
import math
import os
import tempfile

import numpy as np

from axislab.exceptions import InputError

#: Text columns (the rest are numbers; ``point`` is a whole number).
TEXT = ("sweep_id", "path", "controller", "status", "message")


def need_pyarrow(option):
    try:
        import pyarrow  # noqa: F401
        import pyarrow.parquet  # noqa: F401
    except ImportError:
        raise InputError(option, "parquet", "pyarrow installed (pip install pyarrow) to write and read "
                         "Parquet files; --csv FILE needs nothing more") from None


def csv_text(columns):
    """The columns as CSV: numbers in the shortest form that reads back to the same float, NaN empty."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    names = list(columns)
    w.writerow(names)
    cols = []
    for k in names:
        a = columns[k]
        if k in TEXT:
            cols.append(["" if x is None else str(x) for x in a])
        elif k == "point":
            cols.append([str(int(x)) for x in a])
        else:
            cols.append(["" if math.isnan(x) else repr(float(x)) for x in np.asarray(a, float)])
    w.writerows(zip(*cols))
    return buf.getvalue()


def parquet_bytes(columns):
    """The columns as a Parquet file (needs pyarrow)."""
    need_pyarrow("--parquet")
    import pyarrow as pa
    import pyarrow.parquet as pq

    arrays = {}
    for k, a in columns.items():
        if k in TEXT:
            arrays[k] = pa.array([str(x) for x in a], pa.string())
        elif k == "point":
            arrays[k] = pa.array(np.asarray(a, np.int64))
        else:
            arrays[k] = pa.array(np.asarray(a, float), pa.float64())
    buf = io.BytesIO()
    pq.write_table(pa.table(arrays), buf)
    return buf.getvalue()


def write_atomic(path, data):
    """Write ``data`` (bytes) to ``path`` through a temporary file and a rename: all or nothing."""
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".axislab-tmp-", suffix=os.path.basename(path), dir=directory)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)          # as open() would make it, not mkstemp's owner-only 0600
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def write_rows(path, columns, fmt):
    """Write the rows as ``fmt`` ("csv" or "parquet") to ``path``, atomically."""
    write_atomic(path, csv_text(columns).encode() if fmt == "csv" else parquet_bytes(columns))


def read_rows(path, fmt):
    """Rows written by :func:`write_rows`, as ``{column: array}``; None when ``path`` does not exist."""
    option = "--" + fmt
    if not os.path.exists(path):
        return None
    try:
        if fmt == "parquet":
            need_pyarrow(option)
            import pyarrow.parquet as pq

            t = pq.read_table(path)
            cols = {k: np.asarray(t.column(k).to_pylist(), object if k in TEXT else float) for k in t.column_names}
        else:
            with open(path, newline="", encoding="utf-8") as f:
                rows = list(csv.reader(f))
            if not rows:
                raise ValueError("no header")
            names, body = rows[0], rows[1:]
            cols = {}
            for j, k in enumerate(names):
                vals = [r[j] for r in body]
                cols[k] = (np.asarray(vals, object) if k in TEXT
                           else np.asarray([float(v) if v != "" else math.nan for v in vals], float))
    except InputError:
        raise
    except Exception as e:  # noqa: BLE001 (csv, pyarrow and float() each raise their own)
        raise InputError(option, path, f"a {fmt} file written by axislab sweep to resume from ({e})") from None
    for k in ("sweep_id", "path", "controller", "point", "status", "message"):
        if k not in cols:
            raise InputError(option, path, f"a {fmt} file written by axislab sweep (it has no {k} column)")
    return cols
