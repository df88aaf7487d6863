"""Figures for the results' ``figures()``: made without pyplot unless the caller uses pyplot.

A command line run never imports pyplot (it is slow to import and keeps every figure alive); a
script or notebook that has imported ``matplotlib.pyplot`` gets figures managed by pyplot, so that
``plt.show()`` shows them.
"""

import contextlib
import io
import os
import sys
import tempfile
import warnings

_managed = True


@contextlib.contextmanager
def unmanaged():
    """Within this block figures are bare, even with pyplot imported (the CLI renders and drops them)."""
    global _managed
    before, _managed = _managed, False
    try:
        yield
    finally:
        _managed = before


def figure(width=7.0, height=4.5, **kw):
    """A matplotlib ``Figure``: registered with pyplot when pyplot is imported, else a bare one."""
    plt = sys.modules.get("matplotlib.pyplot") if _managed else None
    if plt is not None:
        # A report's figures() may hold a hundred figures on purpose: matplotlib's advice to close
        # them after twenty is not for this.
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", "More than 20 figures", RuntimeWarning)
            return plt.figure(figsize=(width, height), layout="constrained", **kw)
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained", **kw)


def png_bytes(fig, dpi=120):
    """``fig`` rendered as PNG, in memory."""
    buf = io.BytesIO()
    fig.savefig(buf, dpi=dpi, format="png")
    return buf.getvalue()


def save(fig, path, dpi=120):
    """Write ``fig`` as PNG to ``path`` through a temporary file and a rename."""
    data = png_bytes(fig, dpi)
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(suffix=".png", dir=directory)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path
