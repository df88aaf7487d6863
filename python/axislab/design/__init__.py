"""Controller design.

- :mod:`~axislab.design.plants`: the plant models of Oei ch. 2 and Pasch's velocity servo.
- :mod:`~axislab.design.loop_shape`: proportional, lead, lag, PI and lead-lag design (Oei ch. 3).
- :mod:`~axislab.design.discretisation`: ZOH, Tustin (with prewarp), rectangular rules, matched pole-zero.
- :mod:`~axislab.design.servo_card`: the servo card's PID filter (Oei eqs 4.3-4.8).
- :mod:`~axislab.design.third_order`, :mod:`~axislab.design.sample_rate`,
  :mod:`~axislab.design.third_order_steps`: Pasch's third-order root choice, gains and sampling (ch. 5,
  appendices i-ii).
- :mod:`~axislab.design.sampled`: a discrete controller around a continuous plant, run in the core.
- :mod:`~axislab.design.ubc_filter`: the UBC slave filter (Seethaler ch. 3).
- :mod:`~axislab.design.reports`: the ``axislab design`` subcommands as functions returning reports:
  :func:`loop_report`, :func:`discretize_report`, :func:`card_report`, :func:`third_order_report`
  (identification is :func:`axislab.identify.identify_report`).
"""

from axislab._lazy import lazy_exports

_EXPORTS = {
    "Discretisation": "axislab.design.discretisation", "discretize": "axislab.design.discretisation",
    **{n: "axislab.design.loop_shape" for n in ("LoopDesign", "lag", "lead", "lead_lag", "pi",
                                                  "proportional_for_phase_margin")},
    **{n: "axislab.design.plants" for n in ("CompliantArm", "DcServo", "RigidServo", "VelocityServo",
                                              "section_2_3_cases")},
    **{n: "axislab.design.servo_card" for n in ("ServoCardFilter", "search_pd", "CardRun", "CardSearch",
                                                  "card_run")},
    **{n: "axislab.design.reports" for n in ("loop_report", "discretize_report", "card_report",
                                               "third_order_report", "LoopReport", "DiscretizeReport",
                                               "CardReport", "ThirdOrderReport")},
    "UbcFilter": "axislab.design.ubc_filter", "design_filter": "axislab.design.ubc_filter",
}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
