"""The linearised loop of Fig 26 and its transfer functions (Pasch 1984, eqs 48-49).

The forward path is the gain ``K``, the velocity servo ``Ke ωn²/(s² + 2ζωn s + ωn²)`` (D/A counts to
rad/s) and the integrator with the encoder ``Kc/s`` (rad/s to counts); the feedback is
``1 + Kv s + Ka s²``. Closing the loop gives eq 48,

``X/R = K Kc Ke ωn² / (s³ + (2ζωn + K Kc Ke Ka ωn²) s² + (ωn² + K Kc Ke Kv ωn²) s + K Kc Ke ωn²)``.

Eq 49, the disturbance transfer function, is garbled in the text (its numerator reads ``Ke`` over a
fraction); here the disturbance ``D`` is a velocity command added after the D/A [counts], so that
``X/D = Kc Ke ωn² / Δ(s)`` with eq 48's denominator ``Δ``: a constant disturbance leaves a steady
error of ``D / K`` counts.
"""

from __future__ import annotations

import control


def _blocks(actuator, controller):
    K, kv, ka = controller.gains(actuator)
    wn, z = actuator.natural_frequency, actuator.damping_ratio
    servo = control.tf([actuator.velocity_per_count * wn**2], [1, 2 * z * wn, wn**2])
    encoder = control.tf([actuator.counts_per_radian], [1, 0])
    feedback = control.tf([ka, kv, 1], [1])
    return K, servo * encoder, feedback


def closed_loop(actuator, controller):
    """eq 48: set point [counts] → position [counts], as a python-control transfer function.

    Examples
    --------
    >>> from axislab.actuators import DigitalController, HybridActuator
    >>> import numpy as np
    >>> cl = closed_loop(HybridActuator.pasch(), DigitalController())      # A = B = 3, ω = 64 rad/s
    >>> bool(np.allclose(cl.poles(), -64.0, atol=0.1))                  # the triple root of eq 28
    True
    """
    K, plant, H = _blocks(actuator, controller)
    return control.minreal(control.feedback(K * plant, H), verbose=False)


def disturbance_response(actuator, controller):
    """eq 49 (see the module's note): velocity-command disturbance [counts] → position [counts]."""
    K, plant, H = _blocks(actuator, controller)
    return control.minreal(control.feedback(plant, K * H), verbose=False)
