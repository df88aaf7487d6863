"""Plot helpers shared by the subcommands: figures without pyplot, written atomically."""

import os
import tempfile

from matplotlib.figure import Figure


def figure(width=7.0, height=4.5, **kw):
    """A matplotlib ``Figure`` that needs no display or pyplot state."""
    return Figure(figsize=(width, height), layout="constrained", **kw)


def save(fig, path, dpi=120):
    """Write ``fig`` as PNG to ``path`` through a temporary file and a rename."""
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(suffix=".png", dir=directory)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=dpi, format="png")
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path
