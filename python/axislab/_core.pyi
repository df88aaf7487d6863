"""Type stub of the compiled core (crates/axislab-py): conversion only, the numerics live in axislab-core."""

from typing import Any, Mapping, Sequence

import numpy as np
import numpy.typing as npt

def interpolate(
    master: npt.NDArray[np.float64],
    steps: int,
    master_period: float,
    spline: str,
    max_acceleration: float,
    velocity_average: int,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Slave reference (position, velocity) of one axis from its master samples (eqs 3.9, 3.11, A2)."""

def simulate(
    axes: Sequence[Mapping[str, Any]],
    reference: npt.NDArray[np.float64],
    velocity: npt.NDArray[np.float64],
    config: Mapping[str, Any],
) -> dict[str, Any]:
    """Run the N-axis master/slave machine; returns arrays (time, reference, position, error,
    filter_output, voltage, current, state_line, reference_index) and the status."""

def distance_to_polyline(points: npt.NDArray[np.float64], path: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Distance from each row of ``points`` to the polyline through the rows of ``path``."""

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
    """Run a discrete controller (card filter eq 4.3, difference feedback eq ii3, or a discrete TF)
    around a ZOH-discretised plant; returns output, command, saturated and status."""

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
    """Convolution with an impulse train (off-grid times by linear interpolation), longer by the
    shaper's duration and ending on the reference's final value."""
