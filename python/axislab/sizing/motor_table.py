"""The ranking of ``axislab size`` as text: one row per motor with its checks (Pasch 1984, ch. 2).

Its own module so that a :class:`~axislab.sizing.rank.MotorResult` can print itself without importing
the report that ranks it.
"""

from __future__ import annotations

from axislab.tables import fixed, general, text_table

#: The columns of ``axislab size``: (header, ``MotorResult.to_dict()`` key, formatter).
COLUMNS = [
    ("#", "rank", str), ("motor", "motor", str), ("ratio", "option", str), ("r*", "r_star", fixed(2)),
    ("a [g]", "acceleration_g", general(3)), ("move [s]", "move_time_s", general(4)),
    ("peak %", "peak_torque_use_percent", fixed(0)), ("RMS %", "rms_torque_use_percent", fixed(0)),
    ("speed %", "speed_use_percent", fixed(0)), ("J ratio", "inertia_ratio", general(3)),
    ("I²R [W]", "dissipation_w", general(3)),
]

COLUMNS_NOTE = "r* = r/r'; use % = required/available; J ratio = (M r² + J_s)/J_m"


def _status_text(res):
    if res.feasible:
        return "ok"
    failed = [c.name.replace("_", " ") for c in res.checks if c.passed is False]
    return "infeasible: " + (", ".join(failed) if failed else "loads exceed torque")


def motor_table(results, columns=COLUMNS):
    """The ranking as text: one row per motor, the columns of :data:`COLUMNS` and a status column.

    Examples
    --------
    >>> from axislab.sizing import Motor, SizingSpec, Load, Move, check_motor
    >>> res = check_motor(Motor("m", "", 10.0, 3.0, 1e-4, 600.0), SizingSpec(Load(10.0), Move(0.5, time=0.4)), 0.005)
    >>> print(motor_table([res]).splitlines()[2])
    1  m      r = 5 mm/rad  1.58   14.6    0.1877      10     27       62      2.5        -  ok
    """
    lines = text_table([r.to_dict() for r in results], columns).split("\n")
    status = [_status_text(r) for r in results]
    status = ["status", "-" * max(6, *(len(s) for s in status))] + status
    return "\n".join(f"{ln}  {st}" for ln, st in zip(lines, status))
