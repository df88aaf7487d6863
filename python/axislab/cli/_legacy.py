"""Helpers of the subcommands that still print for themselves (being moved to the result protocol)."""

from __future__ import annotations

import json
import math
import os
import shutil
import sys
import tempfile

from axislab import plot
from axislab.cli.output import progress as _progress  # noqa: F401
from axislab.results import jsonable as _clean, slug as _slug  # noqa: F401
from axislab.tables import roots as _roots, text_table as table  # noqa: F401


def _fmt(x, digits=1):
    if x is None:
        return "-"
    if isinstance(x, float) and math.isinf(x):
        return "inf"
    return f"{x:.{digits}f}"


def _num(x, digits=4):
    if x is None:
        return "-"
    if isinstance(x, str):
        return x
    if isinstance(x, float) and math.isinf(x):
        return "inf"
    return f"{x:.{digits}g}"


def write_atomically(out, write):
    """Call ``write(tmpdir)`` (returning the files it wrote) in a folder beside ``out``, then move the
    files into ``out``: a failure leaves ``out`` as it was."""
    parent = os.path.dirname(os.path.abspath(out)) or "."
    os.makedirs(parent, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix=f".axislab-tmp-{os.getpid()}-", dir=parent)
    try:
        files = write(tmp)
        os.makedirs(out, exist_ok=True)
        for f in files:
            os.replace(f, os.path.join(out, os.path.basename(f)))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _emit(args, payload, text):
    if args.json:
        json.dump(_clean(payload), sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        print(text)


def _figures(args, figures):
    """Write ``{name: Figure}`` as ``DIR/name.png``, all or nothing; returns a line for the table's foot."""
    def write(tmp):
        return [plot.save(fig, os.path.join(tmp, f"{_slug(name)}.png")) for name, fig in figures.items()]

    write_atomically(args.out, write)
    return f"\nplots written to {args.out}"
