"""The controller's direction: section 6.1's gain-sign rule against the alternative, and the delays of
starting a move from the hold state and of reversing (Pasch 1984, sections 6.1 and 7.1).

- :func:`gain_sign_study`: the same steps under ``gain_sign="motion"`` (section 6.1: "the sign of the
  proportional gain changes depending upon the direction of motion of the device") and
  ``gain_sign="set_point"`` (the direction to the set point, axislab's rule before issue 13). The two
  differ only while the shaft overshoots, so they give the same response wherever the overshoot stays
  inside the hold band.
- :func:`dwell_study`: a move started from the hold state, and a move opposite to the one before it.
  Section 7.1's dwell is the time "to allow for the solenoid valve to switch and air pressure to build
  ... in the opposite direction" (``air_ready_s``); in the model the shaft waits longer, for the brake
  coil to discharge from its holding current (``coil_release_s``, ``first_motion_s``).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from axislab.actuators import _checks as ck
from axislab.actuators.controller import DigitalController
from axislab.actuators.run import simulate
from axislab.actuators.studies import ActuatorStudy, _actuator, _members, _size, _steps
from axislab.tables import fixed, general, yes_no

__all__ = ["gain_sign_study", "dwell_study", "AIR_READY_FRACTION"]

#: The fraction of full pressure in the new direction at which the air counts as ready (section 7.1).
AIR_READY_FRACTION = 0.9


def _controller(controller, hold_band=3.0):
    if controller is None:
        return DigitalController(hold_band=hold_band)
    if not isinstance(controller, DigitalController):
        raise TypeError(f"controller must be a DigitalController or None, not {type(controller).__name__}")
    return controller


def gain_sign_study(*, actuator=None, controller=None, sizes=(50, 800, 1600, 3200), duration=0.5):
    """Steps on the non-linear actuator under both gain-sign rules (Pasch 1984, section 6.1).

    Each size runs from the balanced state (air on, brake at the offset current), and a step of the
    first size also from the hold state, once with ``gain_sign="motion"`` and once with
    ``"set_point"``. Rows: ``member``, ``gain_sign``, ``size_counts``, ``start_holding``, the step
    measures (``rise_time_s``, ``overshoot_percent``, ``settling_time_s``,
    ``steady_state_error_counts``), ``final_error_counts``, ``reverses``, ``status``. ``findings``:
    ``differing_members``, the steps whose responses differ between the rules.

    Examples
    --------
    >>> s = gain_sign_study(sizes=(50,), duration=0.3)
    >>> [r["member"] for r in s.rows]
    ['motion, 50 counts', 'motion, 50 counts from hold', 'set_point, 50 counts', 'set_point, 50 counts from hold']
    """
    act = _actuator(actuator)
    ctrl = _controller(controller)
    sizes = _members("sizes", sizes, _size)
    duration = ck.positive("duration", duration)
    cases = [(size, False) for size in sizes] + [(sizes[0], True)]
    rows, runs = [], []
    for rule in ("motion", "set_point"):
        c = dataclasses.replace(ctrl, gain_sign=rule)
        for size, hold in sorted(cases, key=lambda sh: (sizes.index(sh[0]), sh[1])):
            r = simulate(act, c, _steps(size, duration, c.period), start_holding=hold)
            label = f"{rule}, {size:g} counts" + (" from hold" if hold else "")
            rows.append({"member": label, "gain_sign": rule, "size_counts": size, "start_holding": hold,
                         **r.step_measures(), "final_error_counts": float(size - r.position[-1]),
                         "reverses": r.velocity_reverses(), "status": r.status})
            runs.append(dataclasses.replace(r, name=label))
    half = len(rows) // 2
    differing = [a["member"].split(", ", 1)[1] for a, b, ra, rb in
                 zip(rows[:half], rows[half:], runs[:half], runs[half:])
                 if len(ra.position) != len(rb.position) or not np.array_equal(ra.position, rb.position)]
    headline = ("the rules differ on " + ", ".join(differing) if differing else
                "the rules give the same responses (no overshoot leaves the hold band)")
    columns = (("member", "member", str), ("rise [s]", "rise_time_s", general(4)),
               ("overshoot [%]", "overshoot_percent", general(3)), ("settle [s]", "settling_time_s", general(4)),
               ("final error [counts]", "final_error_counts", fixed(2)), ("reverses", "reverses", yes_no),
               ("status", "status", str))
    return ActuatorStudy("gain_sign", "gain sign by direction of motion or to the set point (section 6.1)",
                         tuple(rows), tuple(runs), findings={"differing_members": differing},
                         headline=headline, columns=columns)


def _first(mask):
    i = np.flatnonzero(mask)
    return int(i[0]) if len(i) else None


def _delays(run, k0, direction):
    """The delays after the set point changes at controller sample ``k0`` toward ``direction``."""
    h = run.controller.period / run.substeps
    start = k0 * run.substeps
    p = direction * run.pressure[start:]
    moving = direction * run.speed[start:] > 0
    # The brake lets go once its torque no longer exceeds the air motor's.
    released = run.brake_torque[start:] < np.abs(run.motor_torque[start:])
    times = {}
    for key, mask in (("air_ready_s", p >= AIR_READY_FRACTION), ("coil_release_s", released & (p > 0)),
                      ("first_motion_s", moving)):
        i = _first(mask)
        times[key] = None if i is None else i * h
    return {"coil_current_at_start_a": float(run.coil_current[start]), **times}


def dwell_study(*, actuator=None, controller=None, size=50.0, duration=0.5):
    """The start of a move from the hold state, and a move opposite to the one before (Pasch 1984,
    section 7.1), on the non-linear actuator.

    ``from hold``: at rest in the hold state (air off, the hold current on the brake), the set point
    steps to ``size``. ``opposite move``: a move to ``size`` from the balanced state, ``duration`` long
    (it ends holding, inside the hold band), then the set point steps back to 0. Each row gives, from
    the set point's step: ``air_ready_s`` (the valve has switched and the pressure has built to 90 %
    of full in the new direction: section 7.1's dwell), ``coil_release_s`` (the brake's torque has
    fallen below the motor's, with the air on in the new direction), ``first_motion_s`` (the shaft
    moves toward the new set point), and ``coil_current_at_start_a``. ``findings``:
    ``start_from_hold_delay_s`` and ``opposite_move_dwell_s`` (the two ``first_motion_s``) and
    ``air_ready_s`` (of the opposite move).

    Examples
    --------
    >>> s = dwell_study(duration=0.4)
    >>> [r["member"] for r in s.rows], s.findings["air_ready_s"] > 0.016      # the valve's 16 ms first
    (['from hold', 'opposite move'], True)
    """
    act = _actuator(actuator)
    ctrl = _controller(controller)
    size = _size("size", size)
    duration = ck.positive("duration", duration)
    steps = _steps(size, duration, ctrl.period)
    n = len(steps)
    direction = 1.0 if size > 0 else -1.0
    hold = simulate(act, ctrl, steps, start_holding=True)
    back = simulate(act, ctrl, np.concatenate([steps, np.zeros(n)]))
    rows = [{"member": "from hold", "size_counts": size, **_delays(hold, 0, direction), "status": hold.status},
            {"member": "opposite move", "size_counts": -size, **_delays(back, n, -direction),
             "holding_before": bool(back.holding[n - 1]), "status": back.status}]
    findings = {"start_from_hold_delay_s": rows[0]["first_motion_s"],
                "opposite_move_dwell_s": rows[1]["first_motion_s"], "air_ready_s": rows[1]["air_ready_s"]}
    ms = fixed(1)

    def t(x):
        return "-" if x is None else f"{ms(1e3 * x)} ms"

    air, dwell = findings["air_ready_s"], findings["opposite_move_dwell_s"]
    # Section 7.1's dwell is the valve and the pressure (air ready); a longer wait is the coil's discharge.
    cause = ("the brake coil's discharge, not section 7.1's dwell (the air), sets the wait"
             if air is not None and dwell is not None and dwell > air
             else "the valve and the pressure (section 7.1's dwell) set the wait")
    headline = (f"the shaft starts {t(findings['start_from_hold_delay_s'])} after the step from hold and "
                f"{t(dwell)} after a reversal; the air is ready at {t(air)}: {cause}")
    columns = (("member", "member", str), ("air ready [s]", "air_ready_s", general(4)),
               ("brake lets go [s]", "coil_release_s", general(4)),
               ("first motion [s]", "first_motion_s", general(4)),
               ("coil at start [A]", "coil_current_at_start_a", general(4)), ("status", "status", str))
    return ActuatorStudy("dwell", "start from hold and reversal (section 7.1)", tuple(rows), (hold, back),
                         findings=findings, headline=headline, columns=columns)
