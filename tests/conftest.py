"""Shared fixtures: the thesis's axis (Tables 4.2-4.4 of Seethaler (1993)) and machine."""

import dataclasses
import importlib.util
import os
import pathlib
import sys

import pytest
from hypothesis import settings

from axislab.contour import ServoAxis, design_filter
from axislab.contour.machine import Machine, MachineAxis

# Property tests draw the same examples on every run, so that CI is reproducible; run with
# HYPOTHESIS_PROFILE=explore for fresh random examples (three such runs passed when this was set).
settings.register_profile("ci", derandomize=True, deadline=None)
settings.register_profile("explore", deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"

# Helper modules the tests share: pytest imports with --import-mode=importlib, so tests/ is not on
# sys.path; this conftest is imported before any test module, and registers them for ``import NAME``.
for _name in ("report_json",):
    if _name not in sys.modules:
        _spec = importlib.util.spec_from_file_location(_name, pathlib.Path(__file__).parent / f"{_name}.py")
        sys.modules[_name] = importlib.util.module_from_spec(_spec)
        _spec.loader.exec_module(sys.modules[_name])


@pytest.fixture(scope="session")
def thesis_axis():
    """Table 4.2-4.4: Kt, Je, Ka, Ktsa, Ke, Imax, Kd; 2000 RPM top speed."""
    return ServoAxis(0.2967, 0.9636e-3, 13.6136, 0.047, 636.6198, 10.0, 0.0049,
                     max_speed=2000 * 2 * 3.141592653589793 / 60, name="x")


@pytest.fixture(scope="session")
def thesis_filter(thesis_axis):
    return design_filter(thesis_axis, zeta=1.0, phase_lag=3e-3, slave_period=0.5e-3)


@pytest.fixture(scope="session")
def machine(thesis_axis, thesis_filter):
    y = dataclasses.replace(thesis_axis, name="y")
    return Machine([MachineAxis(thesis_axis, thesis_filter), MachineAxis(y, thesis_filter)],
                   master_period=16e-3, slave_period=0.5e-3)
