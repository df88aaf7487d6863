"""The step runs of ``axislab actuator`` as text (Pasch 1984, ch. 5-6).

Its own module so that an :class:`~axislab.actuators.run.ActuatorRun` can print itself without
importing the report that runs it.
"""

from __future__ import annotations

from axislab.tables import general, percent, text_table, yes_no

#: The step table of ``axislab actuator``: (header, ``ActuatorRun.to_dict()`` key, formatter).
STEP_COLUMNS = [
    ("step", "name", str), ("model", "model", str), ("status", "status", str),
    ("rise [s]", "rise_time_s", general(4)), ("overshoot [%]", "overshoot_percent", general(3)),
    ("settle [s]", "settling_time_s", general(4)), ("final error [counts]", "final_error_counts", general(3)),
    ("reverses", "reverses", yes_no), ("D/A saturated", "dac_saturated_percent", lambda x: percent(x / 100)),
    ("brake heat [J]", "brake_energy_j", general(3)),
]


def step_table(runs, columns=STEP_COLUMNS):
    """The step runs as a text table, one row per run.

    Examples
    --------
    >>> from axislab.actuators import HybridActuator, DigitalController, simulate
    >>> run = simulate(HybridActuator.pasch(), DigitalController(hold_band=3), [50.0] * 150)
    >>> step_table([run]).splitlines()[0].split()[:3]
    ['step', 'model', 'status']
    """
    return text_table([r.to_dict() for r in runs], columns, left=3)
