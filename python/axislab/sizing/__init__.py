"""Actuator and transmission choice (Pasch 1984, ch. 2; ``Pasch (1984)``, eqs 1-27, Figs 1-12).

- :mod:`~axislab.sizing.ratio`: the optimal ratio ``r' = sqrt(J/M)``, ``a*(r*)``, transmission inertia
  and payload (eqs 1-9, Figs 2, 4, 5);
- :mod:`~axislab.sizing.losses`: static and viscous loads, eq 13 corrected (eqs 10-14, Fig 6);
- :mod:`~axislab.sizing.requirements`: torque, speed, power, dissipation, fixed ratio (eqs 15-20,
  Figs 7-8);
- :mod:`~axislab.sizing.velocity_limited`: speed-limited moves (eqs 21-27, Figs 9-12);
- :mod:`~axislab.sizing.catalogue`: motor catalogues (the shipped one and user CSVs);
- :mod:`~axislab.sizing.hybrid_motor`: the thesis's hybrid actuator as catalogue motors (sections 3.1-3.3);
- :mod:`~axislab.sizing.transmission`: ball-screw leads, belt pulleys, the best available ratio;
- :mod:`~axislab.sizing.spec`, :mod:`~axislab.sizing.checks`, :mod:`~axislab.sizing.rank`: an axis's
  requirements, the checks, and the ranking of a catalogue;
- :mod:`~axislab.sizing.charts`: Figs 2-12 as matplotlib figures;
- :mod:`~axislab.sizing.scenario`: the ``axislab size`` TOML file;
- :mod:`~axislab.sizing.report`: :func:`size_report`, what ``axislab size`` runs.

Units are SI throughout: N·m, kg·m², kg, rad/s, and ``r`` in m/rad (a lead ``p`` per revolution is
``r = p/2π``).
"""

from axislab.sizing.catalogue import (Catalogue, Motor, SkippedRow, jittered_catalogue, load_catalogue,
                                      write_catalogue)
from axislab.sizing.checks import Check
from axislab.sizing.losses import (FIG6_CASES, acceleration_with_losses, generalised_acceleration,
                                   impedance_parameters, loss_parameter, optimal_ratio_star_with_losses,
                                   optimal_ratio_with_losses)
from axislab.sizing.rank import MotorResult, check_motor, rank_motors
from axislab.sizing.ratio import (dimensionless_acceleration, dimensionless_ratio, figure_of_merit,
                                  max_acceleration, optimal_ratio, optimal_top_speed, payload_acceleration,
                                  payload_peak, peak_acceleration, ratio_band, transmission_inertia_factor)
from axislab.sizing.report import SizingReport, size_report
from axislab.sizing.requirements import (MotorRequirements, acceleration_for_fixed_ratio,
                                         fixed_ratio_coefficients, motor_requirements, required_torque,
                                         speed_scale, torque_for_fixed_ratio, torque_scale)
from axislab.sizing.spec import Limits, Load, Move, MoveProfile, SizingSpec, trapezoid
from axislab.sizing.transmission import (RatioChoice, TransmissionOption, ball_screw_options,
                                         belt_options, best_available_ratio, ratio_options)
from axislab.sizing.velocity_limited import (VelocityLimitedMove, dimensionless_move_time,
                                             full_speed_distance, move_time, optimal_move_time,
                                             optimal_ratio_star_for_distance, reaches_top_speed,
                                             time_scale, travel_time, velocity_limited_move,
                                             velocity_limited_ratio)

__all__ = [
    "Catalogue", "Check", "FIG6_CASES", "Limits", "Load", "Motor", "MotorRequirements", "MotorResult", "Move",
    "MoveProfile", "RatioChoice", "SizingReport", "SizingSpec", "SkippedRow", "TransmissionOption",
    "VelocityLimitedMove",
    "acceleration_for_fixed_ratio", "acceleration_with_losses", "ball_screw_options", "belt_options",
    "best_available_ratio", "check_motor", "dimensionless_acceleration", "dimensionless_move_time",
    "dimensionless_ratio", "figure_of_merit", "fixed_ratio_coefficients", "full_speed_distance",
    "generalised_acceleration", "impedance_parameters", "jittered_catalogue", "load_catalogue",
    "loss_parameter", "max_acceleration", "motor_requirements", "move_time", "optimal_move_time",
    "optimal_ratio", "optimal_ratio_star_for_distance", "optimal_ratio_star_with_losses",
    "optimal_ratio_with_losses", "optimal_top_speed", "payload_acceleration", "payload_peak",
    "peak_acceleration", "rank_motors", "ratio_band", "ratio_options", "reaches_top_speed",
    "required_torque", "size_report", "speed_scale", "time_scale", "torque_for_fixed_ratio", "torque_scale",
    "transmission_inertia_factor", "trapezoid", "travel_time", "velocity_limited_move",
    "velocity_limited_ratio", "write_catalogue",
]
