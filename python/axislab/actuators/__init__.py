"""Actuators: the hybrid air-motor / particle-brake actuator of Pasch (1984), ch. 3-4 and 6.

- :mod:`~axislab.actuators.hybrid`: the air motor, the brake, the valve and the analog velocity loop.
- :mod:`~axislab.actuators.controller`: the digital controller of appendix iii.
- :mod:`~axislab.actuators.run`: running both in the core, and the run's data (:class:`ActuatorRun`).
- :mod:`~axislab.actuators.studies`: the thesis's simulations (Figs 34-35, 38-40, 44-46) as
  :class:`~axislab.actuators.studies.ActuatorStudy` results.
- :mod:`~axislab.actuators.direction`: section 6.1's gain-sign rules side by side, and the start from
  hold against section 7.1's dwell.
- :mod:`~axislab.actuators.plots`: the figures.
- :mod:`~axislab.actuators.scenario`: the ``axislab actuator`` TOML file.
- :mod:`~axislab.actuators.report`: :func:`actuator_report`, what ``axislab actuator`` runs.
"""

from axislab.actuators.controller import DigitalController
from axislab.actuators.hybrid import AirMotor, HybridActuator, ParticleBrake
from axislab.actuators.report import ActuatorReport, actuator_report, run_step, run_study
from axislab.actuators.run import ActuatorRun, simulate
from axislab.actuators.studies import ActuatorStudy

__all__ = ["ActuatorReport", "ActuatorRun", "ActuatorStudy", "AirMotor", "DigitalController", "HybridActuator",
           "ParticleBrake", "actuator_report", "run_step", "run_study", "simulate"]
