"""The energy the particle brake turns into heat over a run (Pasch 1984, ch. 7).

Section 7 warns that the device "is not good for continuous medium velocity applications as a large
amount of power would be dissipated by the brake resulting in low efficiency and possible
overheating": the brake works against the air motor all the time the air is on. The brake as
Coulomb friction (Fig 22) absorbs ``T_b |ω|``; as the linearised model's torque source (Fig 26) it
absorbs ``dir · T_b · ω``, which may be negative (then it drives the shaft).
"""

from __future__ import annotations

import numpy as np

__all__ = ["brake_power", "brake_energy"]


def _mid_speed(speed):
    # The core records the speed before each step and steps it semi-implicitly: the mean of the speeds
    # before and after a step makes T dθ the step's work exactly (the last step has no "after").
    w = np.asarray(speed, float)
    if len(w) < 2:
        return w
    return np.append(0.5 * (w[:-1] + w[1:]), w[-1])


def brake_power(run):
    """The power the brake absorbs at each plant step of ``run`` [W] (Pasch 1984, Fig 22's friction law).

    Parameters
    ----------
    run : ActuatorRun

    Returns
    -------
    ndarray
        One value per plant step, ``T_b |ω|`` (Coulomb brake) or ``dir T_b ω`` (torque source).

    Examples
    --------
    >>> from axislab.actuators import HybridActuator, DigitalController, simulate
    >>> run = simulate(HybridActuator.pasch(), DigitalController(hold_band=3), [50.0] * 150)
    >>> bool(brake_power(run).min() >= 0)
    True
    """
    w = _mid_speed(run.speed)
    tb = np.asarray(run.brake_torque, float)
    coulomb = run.actuator is None or run.actuator.brake_coulomb
    if coulomb:
        return tb * np.abs(w)
    direction = np.where(np.asarray(run.pressure, float) >= 0, 1.0, -1.0)
    return direction * tb * w


def brake_energy(run):
    """The energy the brake dissipates over ``run`` [J]: the sum of :func:`brake_power` times the step.

    Examples
    --------
    >>> from axislab.actuators import HybridActuator, DigitalController, simulate
    >>> run = simulate(HybridActuator.pasch(), DigitalController(hold_band=3), [800.0] * 150)
    >>> 1.0 < brake_energy(run) < 100.0
    True
    """
    if len(run.time) < 2:
        return 0.0
    dt = float(run.time[1] - run.time[0])
    return float(np.sum(brake_power(run)) * dt)
