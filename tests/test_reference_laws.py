"""The reference controllers' laws in the machine (Seethaler 1993, sections 2.4, 2.6): wiring
checks against the lead-lag path and closed forms. The comparison itself is issue 7's work."""

import dataclasses

import numpy as np
import pytest

from axislab import InputError

from axislab.contour.machine import Machine, MachineAxis, contour_normals
from axislab.contour.paths import CornerPath
from axislab.contour.controllers import Controller


@pytest.fixture(scope="module")
def p_machine(thesis_axis, thesis_filter):
    # A pure proportional lead-lag (A = B = 0) with the thesis's Kp.
    f = dataclasses.replace(thesis_filter, Kp=5.0, A=0.0, B=0.0)
    y = dataclasses.replace(thesis_axis, name="y")
    return Machine([MachineAxis(thesis_axis, f), MachineAxis(y, f)], master_period=16e-3, slave_period=0.5e-3)


def test_pid_with_only_kp_is_the_proportional_filter(p_machine):
    # Section 2.4.1: the P controller. The PID law with Ki = Kd = FF = 0 must give the same run as the
    # lead-lag filter reduced to its gain.
    path = CornerPath(533, [4, 6, 4], [1066, 1066])
    a = p_machine.run(path, Controller("P filter"))
    b = p_machine.run(path, Controller("P law", pid=(5.0, 0.0, 0.0, 0.0, 0.0)))
    assert np.array_equal(a.position, b.position)


def test_zero_gain_cross_coupling_changes_nothing(p_machine):
    path = CornerPath(533, [4, 6, 4], [1066, 1066])
    a = p_machine.run(path, Controller("P law", pid=(5.0, 0.0, 0.0, 0.0, 0.0)))
    b = p_machine.run(path, Controller("CCC off", pid=(5.0, 0.0, 0.0, 0.0, 0.0), cross_coupling=(0, 0, 0, 0, 0)))
    assert np.array_equal(a.position, b.position)


def test_contour_normals_of_a_line_and_a_circle():
    t = np.linspace(0, 1, 50)
    line = np.column_stack([3 * t, 4 * t])
    n = contour_normals(line)
    assert np.allclose(n, [-0.8, 0.6])
    th = np.linspace(0, 2 * np.pi, 400)
    circle = np.column_stack([np.cos(th), np.sin(th)])
    n = contour_normals(circle)
    # The normal of a counter-clockwise circle points inward: -(cos θ, sin θ).
    assert np.allclose(n[1:-1], -circle[1:-1], atol=1e-3)


def test_bad_law_gains_name_the_strategy():
    with pytest.raises(InputError, match="pid"):
        Controller("bad", pid=(1.0, 2.0))
