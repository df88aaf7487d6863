"""One servo axis of the UBC controller: DC motor, current amplifier, tachometer, D/A and encoder.

Constants follow Seethaler (1993), Tables 4.2-4.4 and Figs 3.3-3.5.
"""

import math
from dataclasses import dataclass, field

from axislab import _validate as v


@dataclass(frozen=True)
class ServoAxis:
    """A DC servo axis with current amplifier and tachometer feedback (Fig 3.3), in SI units and BLU.

    Parameters
    ----------
    torque_constant : float
        Motor torque constant ``Kt`` [N·m/A].
    inertia : float
        Equivalent inertia ``Je`` [kg·m²].
    amplifier_gain : float
        Amplifier gain ``Ka`` [A/V].
    tach_gain : float
        Tachometer feedback ``Ktsa`` [V/(rad/s)].
    encoder_gain : float
        Encoder gain ``Ke`` [BLU/rad].
    current_limit : float
        Amplifier current limit ``Imax`` [A].
    dac_gain : float
        D/A gain ``Kd`` [V per count].
    dac_max_counts : float, optional
        D/A saturation in counts (2048: the thesis's ±10 V, 12-bit converter).
    dac_quantize : bool, optional
        Round the D/A input to whole counts.
    encoder_resolution : float, optional
        BLU per encoder count; 0 for an ideal, continuous measurement.
    amplifier_time_constant : float, optional
        First-order amplifier lag [s]; 0 for an ideal current source.
    max_speed : float, optional
        Top motor speed ``ω_max`` [rad/s] (2000 RPM in Table 4.2), for the circle limits (eq 4.6).
    name : str, optional
        Axis name used in messages, tables and plots.
    blu_per_mm : float or None, optional
        BLU per mm of travel of the axis (``encoder counts per revolution / screw lead``), or None for a
        machine described in BLU only. It gives lengths in mm their meaning and errors in µm.

    Examples
    --------
    >>> ax = ServoAxis(0.2967, 0.9636e-3, 13.6136, 0.047, 636.6198, 10.0, 0.0049)
    >>> round(ax.max_acceleration)      # eq 3.6, BLU/s^2
    1960202
    >>> round(ax.velocity_loop_time_constant * 1e3, 3)   # eq 3.5, ms
    5.076
    """

    torque_constant: float
    inertia: float
    amplifier_gain: float
    tach_gain: float
    encoder_gain: float
    current_limit: float
    dac_gain: float
    dac_max_counts: float = 2048.0
    dac_quantize: bool = True
    encoder_resolution: float = 1.0
    amplifier_time_constant: float = 0.0
    max_speed: float = math.inf
    name: str = field(default="axis")
    blu_per_mm: float | None = None

    def __post_init__(self):
        p = f"{self.name}."
        for key in ("torque_constant", "inertia", "amplifier_gain", "tach_gain", "encoder_gain",
                    "current_limit", "dac_gain", "dac_max_counts", "max_speed"):
            value = getattr(self, key)
            if key == "max_speed" and value == math.inf:
                continue
            object.__setattr__(self, key, v.physical(p + key, value))
        for key in ("encoder_resolution", "amplifier_time_constant"):
            object.__setattr__(self, key, v.physical(p + key, getattr(self, key), zero=True))
        if not isinstance(self.dac_quantize, bool):
            raise v.InputError(p + "dac_quantize", self.dac_quantize, "true or false")
        if self.blu_per_mm is not None:
            object.__setattr__(self, "blu_per_mm", v.physical(p + "blu_per_mm", self.blu_per_mm))

    @property
    def velocity_loop_gain(self):
        """``Kss = 1/Ktsa`` [(rad/s)/V] of the velocity loop (eq 3.5)."""
        return 1.0 / self.tach_gain

    @property
    def velocity_loop_time_constant(self):
        """``τ1 = Je/(Ka Kt Ktsa)`` [s] of the velocity loop (eq 3.5)."""
        return self.inertia / (self.amplifier_gain * self.torque_constant * self.tach_gain)

    @property
    def max_acceleration(self):
        """Current-limited acceleration ``α_max = Imax Kt Ke / Je`` [BLU/s²] (eq 3.6)."""
        return self.current_limit * self.torque_constant * self.encoder_gain / self.inertia

    @property
    def max_velocity(self):
        """Top speed in BLU/s, ``ω_max Ke``."""
        return self.max_speed * self.encoder_gain

    @property
    def max_feed(self):
        """Top speed of the axis's travel [mm/min], ``ω_max Ke / (BLU/mm) · 60``; None without ``blu_per_mm``.

        Examples
        --------
        >>> ax = ServoAxis(0.2967, 0.9636e-3, 13.6136, 0.047, 4000 / (2 * math.pi), 10.0, 0.0049,
        ...                max_speed=2000 * 2 * math.pi / 60, blu_per_mm=800)   # 5 mm lead, 4000 counts
        >>> round(ax.max_feed, 6)                                              # 2000 rpm × 5 mm
        10000.0
        """
        if self.blu_per_mm is None:
            return None
        return self.max_velocity / self.blu_per_mm * 60.0

    @property
    def max_travel_acceleration(self):
        """Current-limited acceleration of the axis's travel [mm/s²], ``Imax Kt Ke / Je / (BLU/mm)``;
        None without ``blu_per_mm``."""
        if self.blu_per_mm is None:
            return None
        return self.max_acceleration / self.blu_per_mm
