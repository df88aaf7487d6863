"""The hybrid air-motor / particle-brake actuator as a catalogue motor (Pasch 1984, sections 3.1-3.3, 5.2).

Section 3.2 sizes the air motor of the prototype with Fig 3: "The motor selection curves of Figure 3
illustrate that the Gast rotary vane motor is sufficient" for 60 lb at 2-3 g and 2 m/s. To check that
claim the actuator must sit on Fig 3 and Fig 12 beside the DC servos, which needs its peak torque, its
inertia and its top speed. The thesis gives:

- ``J = 1.8e-3 slug·ft² = 2 J_motor`` (section 5.2's constants): the air motor's rotor and the brake's
  disc on one shaft, in equal halves;
- a 1.5 hp Gast vane motor (section 3.2) whose torque-speed slope is ``-0.02 ft·lb·s/rad`` below
  30 rad/s and ``4e-3`` above (section 5.2's "viscous damping"; Fig 13's knee near 300 rpm);
- a brake of "approximately 3 times the peak motor torque" (section 3.3) and the brake gain
  ``K_b = 17 ft·lb / 11 V`` (section 5.2);
- full-scale speed about 2000 rpm (ch. 4: "at full scale the motor ran at approximately 2000 Rpm").

Two readings of the motor's peak torque follow, and :func:`hybrid_motor` builds either:

``"model"``
    the 1.5 hp curve with section 5.2's slopes: above the knee ``T = c - s ω`` whose power peaks at
    ``c²/(4 s) = 1.5 hp``, so ``c = sqrt(4 s P)`` and the peak, at the knee, is ``c - 30 s = 4.763 N·m``
    (stall ``3.950 N·m``); this is also the curve of :meth:`axislab.actuators.HybridActuator.pasch`;
``"kb"``
    ``K_b``'s 17 ft·lb (23.05 N·m) read as the brake's torque, a third of it (7.683 N·m) as the motor's.

The shipped catalogue (``axislab/data/motors.csv``) holds these four motors as rows (the hybrid, and the
air motor without the brake's inertia, under each reading); ``tests/test_sizing_hybrid.py`` checks the
rows against this module and this module against the thesis's numbers.
"""

from __future__ import annotations

import math

from axislab.exceptions import InputError
from axislab.sizing.catalogue import Motor
from axislab.units import RPM

__all__ = ["hybrid_motor", "motor_torque", "brake_torque", "figures_of_merit", "HYBRID_FAMILY",
           "AIR_MOTOR_FAMILY", "READINGS", "SHAFT_INERTIA", "FULL_SCALE_SPEED"]

FT_LB = 1.3558179483314004          # N·m per ft·lb
SLUG_FT2 = 1.3558179483314004       # kg·m² per slug·ft² (14.5939 kg × 0.3048² m²)
HP = 745.6998715822702              # W per mechanical horsepower

#: ``J = 1.8e-3 slug ft² = 2 J_motor`` (section 5.2) [kg·m²].
SHAFT_INERTIA = 1.8e-3 * SLUG_FT2
#: Section 5.2's motor slopes [N·m·s/rad]: -0.02 ft·lb/(rad/s) below 30 rad/s, 4e-3 above.
SLOPE_LOW, SLOPE_HIGH, KNEE = -0.02 * FT_LB, 4e-3 * FT_LB, 30.0
#: The Gast motor's rating (section 3.2) [W].
POWER = 1.5 * HP
#: ``K_b = 17 ft·lb / 11 V`` (section 5.2): the brake's torque at 11 V [N·m].
KB_BRAKE_TORQUE = 17 * FT_LB
#: "The maximum brake torque is approximately 3 times the peak motor torque" (section 3.3).
BRAKE_OVER_MOTOR = 3.0
#: Ch. 4: "at full scale the motor ran at approximately 2000 Rpm" [rad/s].
FULL_SCALE_SPEED = 2000 * RPM

HYBRID_FAMILY = "Pasch 1984 hybrid (air motor + particle brake)"
AIR_MOTOR_FAMILY = "Pasch 1984 air motor alone (no brake)"
READINGS = ("model", "kb")


def _model_curve():
    c = math.sqrt(4 * SLOPE_HIGH * POWER)   # T = c - s ω above the knee; its power peaks at c²/(4 s)
    peak = c - SLOPE_HIGH * KNEE
    return peak, peak + SLOPE_LOW * KNEE


def motor_torque(reading="model"):
    """The air motor's peak torque under a reading [N·m] (``"model"``: 4.763, ``"kb"``: 7.683).

    Examples
    --------
    >>> round(motor_torque("model"), 3), round(motor_torque("kb"), 3)
    (4.763, 7.683)
    """
    if reading not in READINGS:
        raise InputError("reading", reading, "one of " + ", ".join(READINGS))
    return _model_curve()[0] if reading == "model" else KB_BRAKE_TORQUE / BRAKE_OVER_MOTOR


def brake_torque(reading="model"):
    """The brake's full torque under a reading [N·m].

    ``"model"``: three times the motor's peak at the model's saturation, ``3 T tanh(2) = 13.78 N·m``
    (the brake of :meth:`axislab.actuators.HybridActuator.pasch`, full braking at two saturation
    currents); ``"kb"``: 17 ft·lb = 23.05 N·m.

    Examples
    --------
    >>> round(brake_torque("model"), 2), round(brake_torque("kb"), 2)
    (13.78, 23.05)
    """
    if reading not in READINGS:
        raise InputError("reading", reading, "one of " + ", ".join(READINGS))
    if reading == "kb":
        return KB_BRAKE_TORQUE
    return BRAKE_OVER_MOTOR * motor_torque("model") * math.tanh(2.0)


def hybrid_motor(reading="model", *, with_brake=True, max_speed=FULL_SCALE_SPEED):
    """The hybrid actuator (or its air motor alone) as a :class:`~axislab.sizing.Motor`.

    Parameters
    ----------
    reading : {"model", "kb"}
        Which peak torque (module docstring): 4.763 N·m from 1.5 hp and section 5.2's slopes, or
        7.683 N·m from ``K_b``'s 17 ft·lb over three.
    with_brake : bool
        ``True``: the inertia of the whole shaft, ``J = 1.8e-3 slug·ft² = 2.440e-3 kg·m²`` (the
        actuator as built); ``False``: the air motor's rotor alone, ``J/2`` (what Fig 3 would show
        for the Gast motor by itself).
    max_speed : float
        [rad/s]; default ch. 4's full-scale 2000 rpm. The peak torque is taken as available up to
        it, as for every catalogue row without a curve (the model's curve gives 3.79 N·m at 2000 rpm).

    Returns
    -------
    Motor

    Examples
    --------
    >>> m = hybrid_motor()
    >>> round(m.peak_torque, 3), round(m.rotor_inertia, 7), round(m.figure_of_merit, 1)
    (4.763, 0.0024405, 96.4)
    >>> round(hybrid_motor("kb", with_brake=False).figure_of_merit, 1)
    220.0
    """
    T = motor_torque(reading)
    if not isinstance(with_brake, bool):
        raise TypeError(f"with_brake must be a bool, not {type(with_brake).__name__}")
    J = SHAFT_INERTIA if with_brake else SHAFT_INERTIA / 2
    what = "hybrid" if with_brake else "air motor alone"
    label = "model constants" if reading == "model" else "K_b reading"
    return Motor(name=f"Pasch 1984 {what} ({label})", family=HYBRID_FAMILY if with_brake else AIR_MOTOR_FAMILY,
                 peak_torque=T, continuous_torque=None, rotor_inertia=J, max_speed=max_speed,
                 source=_SOURCES[reading] + ("" if with_brake else "; rotor only (J/2)"))


_SOURCES = {
    "model": "Pasch (1984) sec. 3.2 and 5.2: 1.5 hp with slopes -0.02 and 4e-3 ft*lb*s/rad at 30 rad/s; "
             "J = 1.8e-3 slug*ft^2 = 2 J_motor; 2000 rpm full scale (ch. 4)",
    "kb": "Pasch (1984) sec. 3.3 and 5.2: K_b = 17 ft*lb/11 V read as the brake's torque and the motor a "
          "third of it; J = 1.8e-3 slug*ft^2 = 2 J_motor; 2000 rpm full scale (ch. 4)",
}


def figures_of_merit(reading="model"):
    """Section 3.1's figure, ``T/sqrt(J)`` [N·m/sqrt(kg·m²)], for the actuator's parts (eq 6).

    Returns a dict: ``air_motor`` (the motor's peak over its rotor, ``J/2``), ``brake`` (the brake's
    full torque over its disc, ``J/2``), ``hybrid_accelerating`` (the motor's peak over the whole
    shaft: what drives the load) and ``hybrid_decelerating`` (brake minus motor over the whole shaft:
    stopping with the air still on, section 3.3's "higher deceleration than acceleration").

    Examples
    --------
    >>> {k: round(v) for k, v in figures_of_merit().items()}
    {'air_motor': 136, 'brake': 394, 'hybrid_accelerating': 96, 'hybrid_decelerating': 182}
    """
    T, B, J = motor_torque(reading), brake_torque(reading), SHAFT_INERTIA
    return {"air_motor": T / math.sqrt(J / 2), "brake": B / math.sqrt(J / 2),
            "hybrid_accelerating": T / math.sqrt(J), "hybrid_decelerating": (B - T) / math.sqrt(J)}
