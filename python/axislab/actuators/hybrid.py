"""The hybrid air-motor / particle-brake actuator (Pasch 1984, ch. 3-4 and 6).

A vane air motor, fed in one direction by a solenoid valve, supplies torque; a magnetic particle
brake on the same shaft takes it away, so that modulating the brake current servoes the shaft
(Figs 21-24). The model objects here hold the constants in SI units and hand the compiled core
(``crates/axislab-core/src/axis/hybrid.rs``) plain numbers.

Where the thesis gives a number, it is used: the inertia ``J = 1.8e-3 slug ft²``; the motor's
"viscous damping" of ``-0.02 ft lb/(rad/s)`` below 30 rad/s and ``4e-3`` above (section 5.2's
constants), which is the slope of the motor's torque-speed curve and changes in sign and by a factor
of 5 at 30 rad/s ≈ 286 RPM (the thesis's "one order of magnitude" is a slip), as Fig 13 shows; the 1.5 hp rating of the Gast motor (section
3.2); a brake of about three times the motor's peak torque (section 3.3); the valve's 16 ms switch time;
the brake coil's ≈1 Hz break (Fig 15) and its phase, at most about -50° near 20 Hz and lead above (Fig 16);
the particles' lag, -150° of velocity phase at 25 Hz (Fig 17); the amplifier's 15 V (section 6.2)
against the brake's 11 V of K_b (ch. 5 constants); and the velocity servo's 3 Hz and ζ = 0.2 (ch. 4).
What it does not give (the hysteresis width, the brake's saturation current, the pressure build-up
time) is assumed, named as such in :meth:`HybridActuator.pasch`, and can be changed.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from axislab.actuators._checks import flag, non_negative, number, positive
from axislab.exceptions import InputError

FT_LB = 1.3558179483314004          # N·m per ft·lb
SLUG_FT2 = 1.3558179483314004       # kg·m² per slug·ft²
HP = 745.6998715822702              # W per horsepower

#: The coil's admittance corners for a 1 Hz break [Hz]: pole, zero, pole, zero, in cascade as
#: ``(1 + s/z1)(1 + s/z2)/((1 + s/p1)(1 + s/p2))`` (Pasch 1984, Fig 16): the driving-point admittance
#: of a coil coupled to two shorted eddy-current loops in its core (poles and zeros interlace). Fixed by
#: Fig 16's three readings (the -3 dB break at 1 Hz; the largest lag, -50°, at 20 Hz, where the phase
#: is stationary) and one assumption, the thesis giving no number above 20 Hz: the high-frequency
#: admittance ``p1 p2/(z1 z2)`` is -25 dB of the DC one. They scale with the break
#: (``1/(2π coil_time_constant)``).
EDDY_CORNERS_HZ = (0.8942, 2.6786, 9.7849, 58.0898)
#: The particles' lag [s]: Fig 17's -150° of velocity phase at 25 Hz, less the -90° of the integration
#: from torque to speed, is a first-order lag of -60° there: ``τp = tan 60° / (2π 25 Hz)``.
PARTICLE_TIME_CONSTANT = math.tan(math.radians(60.0)) / (2 * math.pi * 25.0)
#: K_b = 17 ft lb / 11 V (ch. 5 constants): the brake's rated voltage, taken as full braking [V].
RATED_VOLTAGE = 11.0
#: The amplifier's largest output voltage in the experiments (section 6.2) [V]; ch. 5 lists 30 V.
AMPLIFIER_VOLTAGE = 15.0
COIL_MODELS = ("eddy", "lag")


@dataclasses.dataclass(frozen=True)
class AirMotor:
    """The air motor's torque against speed at full supply pressure, in its drive direction.

    Parameters
    ----------
    speeds, torques : sequence of float
        The curve [rad/s] → [N·m], speeds strictly increasing from 0; linear between points, held
        beyond the last. Lower supply pressures scale it (the core's pressure state).

    Examples
    --------
    >>> m = AirMotor.pasch()
    >>> round(float(m.torque(0.0)), 3), round(float(m.torque(30.0)), 3), round(m.peak_power() / HP, 3)
    (3.95, 4.763, 1.5)
    """

    speeds: tuple
    torques: tuple

    def __post_init__(self):
        if any(isinstance(x, (str, bytes)) or not hasattr(x, "__len__") for x in (self.speeds, self.torques)):
            raise InputError("motor curve", (self.speeds, self.torques), "two equal lists of at least two points")
        if len(self.speeds) != len(self.torques) or len(self.speeds) < 2:
            raise InputError("motor curve", (self.speeds, self.torques), "two equal lists of at least two points")
        s = np.array([number(f"motor curve speeds[{i}]", x) for i, x in enumerate(self.speeds)])
        t = np.array([number(f"motor curve torques[{i}]", x) for i, x in enumerate(self.torques)])
        if s[0] != 0 or np.any(np.diff(s) <= 0):
            raise InputError("motor curve speeds", self.speeds, "strictly increasing speeds starting at 0")
        if t[0] <= 0:
            raise InputError("motor curve torques[0]", t[0], "a stall torque > 0")
        object.__setattr__(self, "speeds", tuple(map(float, s)))
        object.__setattr__(self, "torques", tuple(map(float, t)))

    @classmethod
    def pasch(cls, power=1.5 * HP, slope_low=-0.02 * FT_LB, slope_high=4e-3 * FT_LB, knee=30.0):
        """Fig 13's shape from the thesis's constants: torque rises at ``-slope_low`` up to ``knee``
        (30 rad/s), then falls at ``slope_high``; the peak is set so the maximum power is 1.5 hp."""
        positive("power", power)
        # Above the knee T = c - slope_high ω, whose power peaks at c²/(4 slope_high).
        c = math.sqrt(4 * slope_high * power)
        peak = c - slope_high * knee
        stall = peak + slope_low * knee
        no_load = c / slope_high
        return cls((0.0, knee, no_load, 1.1 * no_load), (stall, peak, 0.0, -0.1 * c))

    @classmethod
    def linear(cls, stall, no_load_speed):
        """Fig 21's idealised straight line from the stall torque to the no-load speed."""
        positive("stall", stall)
        positive("no_load_speed", no_load_speed)
        return cls((0.0, no_load_speed, 1.1 * no_load_speed), (stall, 0.0, -0.1 * stall))

    def torque(self, speed):
        """Torque at ``speed`` [rad/s] (array or scalar), linear between points, held beyond."""
        return np.interp(speed, self.speeds, self.torques)

    def no_load_speed(self):
        """The speed where the torque first reaches zero [rad/s] (linear between points)."""
        s, t = np.asarray(self.speeds), np.asarray(self.torques)
        k = int(np.argmax(t <= 0)) if np.any(t <= 0) else None
        if k is None:
            return float(s[-1])
        return float(s[k - 1] + (s[k] - s[k - 1]) * t[k - 1] / (t[k - 1] - t[k]))

    def slope_at_rest(self):
        """dT/dω just above zero speed [N·m·s/rad] (negative damping when positive)."""
        return (self.torques[1] - self.torques[0]) / (self.speeds[1] - self.speeds[0])

    def peak_power(self):
        """The largest ``T ω`` on the curve [W]."""
        w = np.linspace(0, self.speeds[-1], 20001)
        return float(np.max(w * self.torque(w)))


@dataclasses.dataclass(frozen=True)
class ParticleBrake:
    """The particle brake: torque magnitude against coil current, with saturation and hysteresis.

    Parameters
    ----------
    max_torque : float
        Torque at full saturation [N·m] (with ``saturation_current=None``: the gain [N·m/A]).
    saturation_current : float or None
        ``T = max_torque · tanh(i / saturation_current)`` (Figs 14, 22); ``None`` for a linear brake.
    hysteresis : float
        Full width of the hysteresis loop in current [A] (a play operator on the current).
    max_current : float
        Full-braking current [A] (Fig 23's negative saturation).
    coil_time_constant : float
        The coil's break [s], ``1/(2π f_b)`` (Fig 15's break near 1 Hz).
    diode : bool
        The series diode of Fig 23 keeps the current at or above zero; ``False`` only for a linear model.
    coil_model : {"eddy", "lag"}
        ``"eddy"``: the admittance of :data:`EDDY_CORNERS_HZ` scaled to the break, whose phase follows
        Fig 16 (-50° at 20 Hz, then lead); ``"lag"``: the pure first-order lag of the earlier model
        (-87° at 20 Hz).
    particle_time_constant : float
        The particles' lag behind the coil current [s] (Fig 17; 0: none).
    amplifier_voltage, rated_voltage : float
        The amplifier's largest output [V] and the coil voltage of full braking (``max_current``) [V]:
        the drive is bounded at ``max_current · amplifier_voltage / rated_voltage`` (``V_max / R``), so
        the current slews at most at ``(V_max − R i)/L``. Equal voltages: the drive stops at full
        braking, as in the earlier model.

    Examples
    --------
    >>> b = ParticleBrake(14.3)
    >>> round(b.drive_limit(), 3), round(b.particle_time_constant * 1e3, 2)
    (2.727, 11.03)
    >>> import control
    >>> f = 20.0
    >>> round(float(np.degrees(np.angle(control.evalfr(b.coil_admittance(), 2j * np.pi * f)))), 1)
    -50.0
    """

    max_torque: float
    saturation_current: float | None = 1.0
    hysteresis: float = 0.0
    max_current: float = 2.0
    coil_time_constant: float = 1 / (2 * math.pi)
    diode: bool = True
    coil_model: str = "eddy"
    particle_time_constant: float = PARTICLE_TIME_CONSTANT
    amplifier_voltage: float = AMPLIFIER_VOLTAGE
    rated_voltage: float = RATED_VOLTAGE

    def __post_init__(self):
        object.__setattr__(self, "max_torque", positive("brake.max_torque", self.max_torque))
        if self.saturation_current is not None:
            object.__setattr__(self, "saturation_current",
                               positive("brake.saturation_current", self.saturation_current))
        for key, check in (("hysteresis", non_negative), ("max_current", positive),
                           ("coil_time_constant", non_negative), ("particle_time_constant", non_negative),
                           ("amplifier_voltage", positive), ("rated_voltage", positive)):
            object.__setattr__(self, key, check(f"brake.{key}", getattr(self, key)))
        object.__setattr__(self, "diode", flag("brake.diode", self.diode))
        if self.coil_model not in COIL_MODELS:
            raise InputError("brake.coil_model", self.coil_model, " or ".join(repr(m) for m in COIL_MODELS))
        if self.coil_model == "eddy" and self.coil_time_constant == 0:
            raise InputError("brake.coil_time_constant", 0.0, "a break time constant > 0 for the eddy coil")
        if self.amplifier_voltage < self.rated_voltage:
            raise InputError("brake.amplifier_voltage", self.amplifier_voltage,
                             f"at least the rated voltage {self.rated_voltage:g} V (the amplifier must reach full braking)")

    def drive_limit(self):
        """The amplifier's bound on the coil drive, ``V_max / R`` in amperes of steady current [A]."""
        return self.max_current * self.amplifier_voltage / self.rated_voltage

    def coil_sections(self):
        """The coil's admittance as ``[(pole, zero), ...]`` [rad/s], each ``(1 + s/zero)/(1 + s/pole)``
        (``zero = inf``: a pure lag); empty when the current follows its drive at once."""
        if self.coil_time_constant == 0:
            return []
        if self.coil_model == "lag":
            return [(1.0 / self.coil_time_constant, math.inf)]
        scale = 1.0 / self.coil_time_constant      # 2π × the break in Hz, per Hz of EDDY_CORNERS_HZ
        p1, z1, p2, z2 = (scale * f for f in EDDY_CORNERS_HZ)
        return [(p1, z1), (p2, z2)]

    def coil_admittance(self):
        """Coil current over drive (both in amperes of steady current), a python-control transfer
        function (Fig 15-16)."""
        import control

        g = control.tf([1.0], [1.0])
        for pole, zero in self.coil_sections():
            num = [1.0] if math.isinf(zero) else [1.0 / zero, 1.0]
            g = g * control.tf(num, [1.0 / pole, 1.0])
        return g

    def particle_lag(self):
        """Torque over coil current about a working point, normalised: ``1/(τp s + 1)`` (Fig 17)."""
        import control

        return control.tf([1.0], [self.particle_time_constant, 1.0])

    def torque(self, current):
        """Torque magnitude at ``current`` (no hysteresis) [N·m]."""
        i = np.maximum(np.asarray(current, float), 0.0)
        if self.saturation_current is None:
            return self.max_torque * i
        return self.max_torque * np.tanh(i / self.saturation_current)

    def current_for(self, torque):
        """The current giving ``torque`` (inverse of :meth:`torque`)."""
        if self.saturation_current is None:
            return torque / self.max_torque
        if not 0 <= torque < self.max_torque:
            raise InputError("brake torque", torque, f"a torque in [0, {self.max_torque}) N·m the brake can make")
        return self.saturation_current * math.atanh(torque / self.max_torque)

    def slope(self, current):
        """dT/di at ``current`` [N·m/A]."""
        if self.saturation_current is None:
            return self.max_torque
        return self.max_torque / self.saturation_current / math.cosh(current / self.saturation_current) ** 2

    def full_torque(self):
        """Torque at full braking [N·m]."""
        return float(self.torque(self.max_current))


@dataclasses.dataclass(frozen=True)
class HybridActuator:
    """The air motor, the brake, the valve and the analog velocity loop on one shaft.

    The analog loop of Fig 18 is ``i_cmd = K_s (v_ref - ω) - K_a dω/dt``, ``i_brake = i_off - i_cmd``
    (Fig 23). Its gains are chosen so that, linearised at rest, command-to-speed has the second-order
    pair the thesis measured (Figs 19-20: ``natural_frequency``, ``damping_ratio``) with DC gain
    ``velocity_per_count`` rad/s per D/A count. ``i_off`` makes the brake balance the motor's stall
    torque (section 4.1).

    Examples
    --------
    >>> a = HybridActuator.pasch()
    >>> ks, ka, v = a.analog_loop()
    >>> tf = a.velocity_servo()              # linearised D/A count → speed
    >>> p = tf.poles()
    >>> slow = p[np.argmin(np.abs(p))]                # the servo's pair; the coil and particles add two
    >>> len(p), round(float(abs(slow)) / (2 * math.pi), 3), round(float(-slow.real / abs(slow)), 3)
    (4, 3.0, 0.2)
    """

    inertia: float
    motor: AirMotor
    brake: ParticleBrake
    damping: float = 0.0
    valve_delay: float = 0.016
    pressure_time_constant: float = 0.01
    natural_frequency: float = 2 * math.pi * 3.0
    damping_ratio: float = 0.2
    velocity_per_count: float = 1.56
    counts_per_radian: float = 636.0
    brake_coulomb: bool = True

    def __post_init__(self):
        if not isinstance(self.motor, AirMotor):
            raise TypeError(f"motor must be an AirMotor, not {type(self.motor).__name__}")
        if not isinstance(self.brake, ParticleBrake):
            raise TypeError(f"brake must be a ParticleBrake, not {type(self.brake).__name__}")
        for key, check in (("inertia", positive), ("damping", non_negative), ("valve_delay", non_negative),
                           ("pressure_time_constant", non_negative), ("natural_frequency", positive),
                           ("damping_ratio", positive), ("velocity_per_count", positive),
                           ("counts_per_radian", positive)):
            object.__setattr__(self, key, check(key, getattr(self, key)))
        object.__setattr__(self, "brake_coulomb", flag("brake_coulomb", self.brake_coulomb))
        if self.brake.full_torque() <= self.motor.torques[0]:
            raise InputError("brake.max_torque", self.brake.max_torque,
                             f"a brake that can hold the motor's stall torque {self.motor.torques[0]:.3g} N·m")

    @classmethod
    def pasch(cls, **changes):
        """The thesis's prototype. Assumed where the thesis is silent: brake saturation current 1 A and
        full braking at 2 A (normalised units), hysteresis 0 (set it to study Fig 14's loop), pressure
        build-up 10 ms."""
        motor = AirMotor.pasch()
        peak = max(motor.torques)
        brake = ParticleBrake(max_torque=3.0 * peak)
        base = dict(inertia=1.8e-3 * SLUG_FT2, motor=motor, brake=brake)
        base.update(changes)
        return cls(**base)

    def linear(self):
        """The same actuator with Fig 21's straight motor line, a linear brake of the same slope at
        ``i_off`` acting as a torque source (no stiction, no diode, no current limit), no hysteresis, no
        valve delay and no pressure lag: the linear model of Fig 26, with only the D/A's range and
        rounding and the encoder's counts left."""
        i_off = self.offset_current()
        k = self.brake.slope(i_off)
        stall = self.motor.torques[0]
        # Keep the low-speed slope of the motor so that the linearisation is unchanged.
        slope = self.motor.slope_at_rest()
        top = 1e4
        motor = AirMotor((0.0, top), (stall, stall + slope * top))
        # Fig 26's velocity servo is second order: the coil is the pure lag of its break, no particle lag.
        brake = ParticleBrake(max_torque=k, saturation_current=None, hysteresis=0.0, max_current=1e9,
                              coil_time_constant=self.brake.coil_time_constant, diode=False, coil_model="lag",
                              particle_time_constant=0.0, amplifier_voltage=1.0, rated_voltage=1.0)
        return dataclasses.replace(self, motor=motor, brake=brake, valve_delay=0.0, pressure_time_constant=0.0,
                                   brake_coulomb=False)

    def offset_current(self):
        """``i_off``: the brake current that balances the motor's stall torque (Fig 23, T1 = T_stall)."""
        return self.brake.current_for(self.motor.torques[0])

    def analog_loop(self):
        """``(K_s, K_a, v_per_count)`` of the analog loop so that its linearisation at rest is
        ``ωn² / (s² + 2ζωn s + ωn²)`` times ``velocity_per_count``.

        With motor slope ``g = dT/dω``, brake slope ``k = dT/di`` at ``i_off``, inertia ``J``, and the
        coil's admittance times the particle lag ``Y(s) P(s) = N(s)/D(s)`` (:meth:`ParticleBrake.coil_admittance`,
        :meth:`ParticleBrake.particle_lag`), the loop's characteristic polynomial is
        ``(J s − g) D(s) + k N(s) (K_s + K_a s)``. ``K_s`` and ``K_a`` put a root at
        ``s* = ωn (−ζ + j √(1 − ζ²))``: ``K_s + K_a s* = −(J s* − g) D(s*)/(k N(s*))``, one complex
        equation for two real gains. For the pure lag ``D = τ s + 1``, ``N = 1`` this is
        ``J τ s² + (J − g τ + k K_a) s + (k K_s − g)``, second order with exactly the roots asked;
        with the eddy coil and the particle lag the other roots lie further out
        (:meth:`velocity_servo` has them all).
        """
        J = self.inertia
        g = self.motor.slope_at_rest() - self.damping
        k = self.brake.slope(self.offset_current())
        wn, z = self.natural_frequency, self.damping_ratio
        num, den = self._brake_path()
        if len(den) == 1:
            # No coil or particle lag: first-order loop; the damping pot sets the time constant instead.
            ks = (wn * J + g) / k
            return ks, 0.0, self.velocity_per_count * (k * ks - g) / (k * ks)
        if len(den) == 2 and len(num) == 1:
            # The pure lag: the closed form of the second-order polynomial (the earlier model's numbers).
            tau = den[0]
            ks = (wn**2 * J * tau + g) / k
            ka = (2 * z * wn * J * tau - J + g * tau) / k
            dc = k * ks / (k * ks - g)
            return ks, ka, self.velocity_per_count / dc
        s = wn * complex(-z, math.sqrt(max(0.0, 1.0 - z * z)))
        c = -(J * s - g) * np.polyval(den, s) / (k * np.polyval(num, s))
        ka = c.imag / s.imag
        ks = c.real - ka * s.real
        dc = k * ks / (k * ks - g)
        return ks, ka, self.velocity_per_count / dc

    def _brake_path(self):
        """``(N, D)``: numerator and denominator polynomials of coil admittance × particle lag."""
        # Coefficient convolutions rather than python-control: simulate() calls this on every run.
        num, den = np.array([1.0]), np.array([1.0])
        for pole, zero in self.brake.coil_sections():
            if not math.isinf(zero):
                num = np.convolve(num, [1.0 / zero, 1.0])
            den = np.convolve(den, [1.0 / pole, 1.0])
        if self.brake.particle_time_constant > 0:
            den = np.convolve(den, [self.brake.particle_time_constant, 1.0])
        return num, den

    def velocity_servo(self):
        """The linearised analog loop, D/A count → speed [rad/s], as a python-control transfer function."""
        import control

        J = self.inertia
        g = self.motor.slope_at_rest() - self.damping
        k = self.brake.slope(self.offset_current())
        ks, ka, v = self.analog_loop()
        num, den = self._brake_path()
        if len(den) == 2 and len(num) == 1:
            tau = den[0]
            return control.tf([k * ks * v], [J * tau, J - g * tau + k * ka, k * ks - g])
        char = np.polyadd(np.polymul([J, -g], den), k * np.polymul(num, [ka, ks]))
        # Drop leading zeros (no coil lag: first order).
        char = np.trim_zeros(char, "f")
        return control.tf(k * ks * v * num, char)

    def operating_region(self, speeds, command_limit=None):
        """Fig 24: the net torque range at each speed with the air on in the + direction.

        Moving forward the brake subtracts between 0 and its full torque from the motor's; backdriven
        (negative speed) it adds, so the range jumps at zero speed. With ``command_limit`` ``c`` [A] the
        command stays in ``-c <= i_cmd <= c`` (section 4.1's ``-i_off <= i_cmd <= i_off``), so the
        brake current in ``[i_off - c, i_off + c]`` (within the diode and full braking). Returns
        ``(low, high)`` arrays [N·m].
        """
        w = np.asarray(speeds, float)
        tm = self.motor.torque(np.maximum(w, 0.0))
        if command_limit is None:
            t_min, tb = 0.0, self.brake.full_torque()
        else:
            c = non_negative("command_limit", command_limit)
            i_off = self.offset_current()
            i_lo, i_hi = max(0.0, i_off - c), min(self.brake.max_current, i_off + c)
            t_min, tb = float(self.brake.torque(i_lo)), float(self.brake.torque(i_hi))
        if command_limit is not None:
            low = np.where(w >= 0, tm - tb, tm + t_min)
            high = np.where(w >= 0, tm - t_min, tm + tb)
            return low, high
        low = np.where(w >= 0, tm - tb, tm)
        high = np.where(w >= 0, tm, tm + tb)
        return low, high

    def dc_motor_region(self, speeds, stall=None, no_load_speed=None, current_limited=False):
        """Fig 25: the range of a voltage-controlled DC permanent-magnet motor, between its torque-speed
        lines at ``+V1`` and ``-V1``: ``T_s (1 - ω/ω0)`` and ``-T_s (1 + ω/ω0)``.

        Parameters
        ----------
        speeds : array_like
            [rad/s].
        stall, no_load_speed : float, optional
            ``T_s`` [N·m] and ``ω0`` [rad/s]; by default the air motor's stall torque and no-load speed
            (section 4.1 compares the two at equal stall torques).
        current_limited : bool
            Cut the corners at ``|T| <= T_s`` (the current limit of section 4.1).

        Returns
        -------
        low, high : ndarray
            [N·m].

        Examples
        --------
        >>> a = HybridActuator.pasch()
        >>> low, high = a.dc_motor_region([0.0], stall=4.0, no_load_speed=100.0)
        >>> float(low[0]), float(high[0])
        (-4.0, 4.0)
        """
        w = np.asarray(speeds, float)
        ts = positive("stall", self.motor.torques[0] if stall is None else stall)
        w0 = positive("no_load_speed", self.motor.no_load_speed() if no_load_speed is None else no_load_speed)
        high, low = ts * (1 - w / w0), -ts * (1 + w / w0)
        if flag("current_limited", current_limited):
            high, low = np.clip(high, -ts, ts), np.clip(low, -ts, ts)
        return low, high

    def core_spec(self):
        """The dict the core's ``hybrid_actuator`` takes."""
        ks, ka, v = self.analog_loop()
        return {
            "inertia": self.inertia, "damping": self.damping,
            "motor_curve_speed": list(self.motor.speeds), "motor_curve_torque": list(self.motor.torques),
            "valve_delay": self.valve_delay, "pressure_time_constant": self.pressure_time_constant,
            "brake_max_torque": self.brake.max_torque, "brake_saturation_current": self.brake.saturation_current,
            "brake_hysteresis": self.brake.hysteresis, "brake_offset_current": self.offset_current(),
            "brake_max_current": self.brake.max_current,
            "brake_min_current": 0.0 if self.brake.diode else -self.brake.max_current,
            "coil_time_constant": self.brake.coil_time_constant,
            "coil_sections": [(float(p), float(z)) for p, z in self.brake.coil_sections()],
            "coil_drive_limit": self.brake.drive_limit(),
            "particle_time_constant": self.brake.particle_time_constant,
            "velocity_per_count": v, "velocity_loop_gain": ks, "velocity_loop_damping": ka,
            "brake_coulomb": bool(self.brake_coulomb),
        }
