"""The example scenarios shipped with axislab: list them, find one, copy them all to a folder.

Examples
--------
>>> "ubc-corner-500rpm.toml" in names()
True
>>> path("ubc-corner-500rpm.toml").name
'ubc-corner-500rpm.toml'
"""

from __future__ import annotations

import dataclasses
import importlib.resources
import os
import pathlib
import shutil

from axislab.exceptions import InputError
from axislab.results import Report, Result


def _root():
    return pathlib.Path(str(importlib.resources.files("axislab").joinpath("data/examples")))


def names():
    """The example files, relative to the examples folder (``gcode/corner.ngc`` and so on), sorted."""
    root = _root()
    return sorted(str(p.relative_to(root)) for p in root.rglob("*") if p.is_file())


def path(name):
    """The installed path of the example ``name`` (e.g. ``"ubc-corner-500rpm.toml"``)."""
    if name not in names():
        raise InputError("example", name, "one of " + ", ".join(names()))
    return _root() / name


@dataclasses.dataclass(eq=False)
class ExampleFiles(Result):
    """The example files, and where they were copied (``None`` when only listed)."""

    files: list
    destination: str | None = None
    name = "examples"

    def to_dict(self):
        """``{"files": [...], "destination": DIR or None}``."""
        return {"files": list(self.files), "destination": self.destination}

    def table(self):
        """One file per line, with where they went."""
        head = (f"{len(self.files)} example files copied to {self.destination}:" if self.destination
                else f"{len(self.files)} example files (axislab examples DIR copies them):")
        return "\n".join([head, *(f"  {f}" for f in self.files)])


def copy_examples(destination=None, *, overwrite=False):
    """Copy every example into ``destination`` (made if missing); without it, list them.

    Relative paths inside the examples (a G-code scenario names its program) keep working, because the
    folder structure is kept. An existing file is refused unless ``overwrite``.

    Returns
    -------
    Report
        One :class:`ExampleFiles`.
    """
    files = names()
    if destination is not None:
        dest = pathlib.Path(destination)
        if dest.exists() and not dest.is_dir():
            raise InputError("destination", str(destination), "a folder (this is a file)")
        clash = [f for f in files if (dest / f).exists()]
        if clash and not overwrite:
            raise InputError("destination", str(destination),
                             f"a folder without the example files ({clash[0]} exists; --overwrite replaces them)")
        root = _root()
        for f in files:
            (dest / f).parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(root / f, dest / f)
        destination = os.fspath(dest)
    return Report("examples", None, "axislab examples", [ExampleFiles(files, destination)])
