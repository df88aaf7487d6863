"""Type stub of the compiled core (crates/axislab-py): conversion only, the numerics live in axislab-core.

Every function refuses bad input with :class:`CoreInputError` (an :class:`axislab.exceptions.InputError`,
so a ``ValueError``) naming the argument, the value and what was expected; arrays name the index of
their first bad value (``reference[12, 0] = NaN: expected a finite number``). A wrong type raises
``TypeError``. A Python int too large for a float counts as ±inf and is refused where a finite number is
expected. Anything that would allocate more than a budget below is refused before it is allocated, with
the size it would need. ``tests/test_core_api.py`` checks this stub against the compiled module.
"""

from typing import Any, Mapping, Sequence

import numpy as np
import numpy.typing as npt

from axislab.exceptions import InputError

MAX_SAMPLES: int
"""Most samples per output array of a profile, a shaped or an interpolated reference (10**8)."""

MAX_RUN_VALUES: int
"""Most recorded values (rows x columns, every series) of one simulated run (2 * 10**8: an hour at
0.5 ms on three axes, with room for holds; see axislab_core::budget)."""

MAX_SUBSTEPS: int
"""Most plant or integration substeps per controller sample (10**5)."""

MAX_ORDER: int
"""Highest order of a discrete plant or filter (1000)."""

class CoreInputError(InputError):
    """A value refused by the compiled core; the message is ``"{key} = {value}: expected {expected}"``."""

    key: str
    value: str
    expected: str

def interpolate(
    master: npt.NDArray[np.float64],
    steps: int,
    master_period: float,
    spline: str,
    max_acceleration: float,
    velocity_average: int,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Slave reference (position, velocity) of one axis from its master samples (Seethaler 1993:
    eq 3.9 or eqs A2.1-A2.19 for the position, eq 3.11 for the velocity). ``spline`` is
    ``"constant_acceleration"`` or ``"constant_jerk"`` (``max_acceleration`` [BLU/s^2] clamps the latter's
    velocity; inf for none); ``velocity_average`` is even, >= 2. The result has
    ``(len(master) - 1) * steps + 1`` samples, at most :data:`MAX_SAMPLES`. Runs without the GIL (axes
    can be interpolated on threads at once)."""

def simulate(
    axes: Sequence[Mapping[str, Any]],
    reference: npt.NDArray[np.float64],
    velocity: npt.NDArray[np.float64],
    config: Mapping[str, Any],
    coupling: tuple[
        Sequence[float],
        npt.NDArray[np.float64],
        npt.NDArray[np.float64] | None,
        Sequence[float] | None,
    ]
    | None = None,
) -> dict[str, Any]:
    """Run the N-axis master/slave machine (Seethaler 1993, chapter 3) over ``reference`` and
    ``velocity``, both ``(samples, len(axes))`` (read in place when C-contiguous, without the GIL);
    returns arrays (time, position, error, filter_output, voltage, current, state_line,
    reference_index) and the status (``ok``, ``feed_hold_timeout``, ``diverged``, ``time_limit``) with
    its axis and time. The reference issued at row ``k`` is not copied into the result: it is
    ``reference[reference_index[k]]``.

    ``coupling`` is ``(gains [Kp, Ki, Kd, FF1, FF2], normals (samples, axes), tangents (samples, axes) or
    None, curvature (samples,) or None)`` for cross-coupled control (section 2.6; tangents and curvature
    together give the variable-gain form). A run that could record more than :data:`MAX_RUN_VALUES`
    values (``min(max_time / slave_period + 1, what the reference can take)`` rows of
    ``5 * axes + 3`` columns) is refused."""


def simulate_batch(
    axes: Sequence[Mapping[str, Any]],
    config: Mapping[str, Any],
    references: Sequence[
        tuple[
            npt.NDArray[np.float64],
            npt.NDArray[np.float64],
            npt.NDArray[np.float64],
            float,
            float,
            npt.NDArray[np.float64] | None,
        ]
    ],
    reference: npt.NDArray[np.uint32],
    criterion: npt.NDArray[np.uint8],
    kp: npt.NDArray[np.float64],
    a: npt.NDArray[np.float64],
    b: npt.NDArray[np.float64],
    phase_lag: npt.NDArray[np.float64],
    delta_static: npt.NDArray[np.float64],
    feedforward_lag: npt.NDArray[np.float64],
    settle_band: float,
    tolerance: float | None = None,
    threads: int | None = None,
) -> dict[str, Any]:
    """Run many configurations of one machine (``axislab_core::batch::run_batch``) without the GIL on
    ``threads`` workers (None: one per core), keeping only each point's figures, bit for bit those
    ``axislab.contour.run.Run`` computes for the same run.

    ``axes`` and ``config`` are as :func:`simulate` takes them; each point replaces the filter, the
    allowance's phase lag, ``delta_static`` and the feedforward of every axis, the criterion, and through
    its reference the slave period and the time limit. ``references`` are ``(position, velocity, path,
    slave_period, max_time, master)``, ``path`` the slave reference path the path error is measured
    against, ``master`` the master polyline to measure it against too (None: not measured, NaN).
    ``reference`` (points,) indexes them; ``criterion`` (points,) is 0 none, 1 static, 2 absolute,
    3 velocity_spline; the other arrays are ``(points, axes)``.

    Returns ``status`` (codes into ``status_names``), ``status_axis`` (-1: none), ``status_time``,
    ``traverse_time``, ``hold_time``, ``settle_time``, ``max_path_error``, ``rms_path_error``,
    ``stop_error``, ``max_path_error_master``, ``rms_path_error_master``, ``peak_current``,
    ``saturated_time`` (NaN where they do not apply), ``steps``,
    ``axis_peak_current`` (points, axes) and ``invalid``, the ``(point, message)`` of every refused point.
    """

def distance_to_polyline(
    points: npt.NDArray[np.float64], path: npt.NDArray[np.float64], exhaustive: bool = False
) -> npt.NDArray[np.float64]:
    """Distance from each row of ``points`` to the polyline through the rows of ``path`` (both
    ``(rows, dimensions)``, the path with at least one row).

    The search starts at the previous point's nearest segment and a bounding-box hierarchy proves the
    minimum, so a run and its reference cost ``points · log segments``; ``exhaustive=True`` measures every
    point against every segment instead (quadratic, for tests) and gives the same numbers exactly."""

def sampled_loop(
    a: npt.NDArray[np.float64],
    b: Sequence[float],
    c: Sequence[float],
    d: float,
    controller_spec: Mapping[str, Any],
    reference: npt.NDArray[np.float64],
    substeps: int,
    input_limit: float | None,
    resolution: float | None,
    divergence_limit: float,
) -> dict[str, Any]:
    """Run a discrete controller (card filter Oei 1996 eq 4.3, difference feedback Pasch 1984 eq ii3, or
    a discrete TF) around a ZOH-discretised plant ``(a (n, n), b (n), c (n), d)``, n >= 1; returns
    output, command, saturated and status (``ok`` or ``diverged`` with ``status_sample``). At most
    :data:`MAX_RUN_VALUES` values (``samples * substeps + 2 * samples``)."""

def hybrid_actuator(
    plant: Mapping[str, Any],
    controller_spec: Mapping[str, Any],
    reference: npt.NDArray[np.float64],
    disturbance: npt.NDArray[np.float64],
) -> dict[str, Any]:
    """Run the hybrid air-motor / particle-brake actuator under the digital controller of Pasch 1984
    (appendix iii): ``reference`` [encoder counts] and ``disturbance`` [N m], one per controller sample;
    returns position, speed, coil_current, brake_torque, motor_torque, pressure (per plant step), dac,
    holding, valve (per sample) and status (``ok`` or ``diverged`` with ``status_sample``). At most
    :data:`MAX_RUN_VALUES` values (``6 * samples * substeps + 3 * samples``). ``plant`` may add
    ``coil_sections`` (``[(pole, zero), ...]`` rad/s, lag-lead factors of the coil's admittance),
    ``coil_drive_limit`` (``V_max / R`` [A]) and ``particle_time_constant`` [s]; without them the coil
    is the pure lag ``coil_time_constant`` and the drive stops at ``brake_max_current``."""

def profile_step(
    distance: float, period: float, samples: int
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Position step (position, velocity): ``distance`` at every sample, an impulse of velocity at 0."""

def profile_half_sine(
    distance: float, rise_time: float, period: float, samples: int
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Half-sine move ``d (1 - cos(pi t / rise_time)) / 2`` then ``d`` (Oei 1996 section 4.3): (position, velocity)."""

def profile_trapezoid(
    distance: float, acceleration: float, speed: float, period: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Trapezoidal velocity profile (Oei 1996 section 4.4), a triangle when ``speed`` is not reached."""

def profile_s_curve(
    distance: float, acceleration: float, speed: float, jerk: float, period: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Jerk-limited seven-phase profile: (position, velocity), ending exactly on ``distance``."""

def profile_shape(
    samples: npt.NDArray[np.float64], period: float, amplitudes: Sequence[float], times: Sequence[float]
) -> npt.NDArray[np.float64]:
    """Convolution with an impulse train (Singer & Seering 1990; off-grid times by linear interpolation),
    longer by the shaper's duration and ending on the reference's final value."""
