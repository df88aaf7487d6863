"""Running the hybrid actuator under its controller in the core, and the run's data object.

A run is judged as a step to its last set point (Pasch 1984, ch. 6): it is ``ok`` when the position
ends inside the settling band of that set point and stays there over the last 5 % of the run,
``not_settled`` when it does not, and ``diverged`` when the core stopped it (the speed left
±1e4 rad/s or the position stopped being a number). The settling band is the widest of 2 % of the
step, the controller's hold band (inside it the controller holds instead of servoing) and one
encoder count (what the encoder can resolve).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from axislab import _core
from axislab.actuators import _checks as ck
from axislab.actuators.controller import DigitalController
from axislab.actuators.hybrid import HybridActuator
from axislab.exceptions import InputError
from axislab.results import Result

#: Fraction of the step that the settling band is at least (2 %).
SETTLING_FRACTION = 0.02
#: Fraction of the run at its end over which a settled position must stay in the band.
TAIL_FRACTION = 0.05


@dataclasses.dataclass(frozen=True, eq=False)
class ActuatorRun(Result):
    """One run: plant signals at every plant step, controller outputs at every sample.

    Attributes
    ----------
    time, position, speed, coil_current, brake_torque, motor_torque, pressure : ndarray
        [s], [counts], [rad/s], [A], [N·m], [N·m], relative pressure (signed by direction).
    sample_time, reference, dac, holding, valve : ndarray
        Controller instants, set points [counts], D/A output 0..255, hold mode, valve command.
    simulation_status : str
        What the core reports: ``"ok"`` (ran to the end) or ``"diverged"``.
    substeps : int
        Plant steps per controller sample.
    controller : DigitalController or None
    actuator : HybridActuator or None
        What was run (:func:`simulate` sets both).
    name : str
        The run's label in tables, figure keys and file names.
    model : str
        ``"nonlinear"`` (the full actuator) or ``"linear"`` (:meth:`HybridActuator.linear`).

    ``status`` is ``"ok"``, ``"not_settled"`` or ``"diverged"`` (the module docstring says how it is
    judged).
    """

    time: np.ndarray
    position: np.ndarray
    speed: np.ndarray
    coil_current: np.ndarray
    brake_torque: np.ndarray
    motor_torque: np.ndarray
    pressure: np.ndarray
    sample_time: np.ndarray
    reference: np.ndarray
    dac: np.ndarray
    holding: np.ndarray
    valve: np.ndarray
    simulation_status: str
    substeps: int = 1
    controller: DigitalController | None = None
    actuator: HybridActuator | None = None
    name: str = "run"
    model: str = "nonlinear"

    @property
    def set_point(self):
        """The last set point [counts]: what the run is judged against."""
        return float(self.reference[-1]) if len(self.reference) else 0.0

    @property
    def hold_band(self):
        """The controller's hold band [counts] (0 without a controller)."""
        return self.controller.hold_band if self.controller is not None else 0.0

    def settling_band(self):
        """Half-width [counts] of the band the position must end in: the widest of 2 % of the step, the
        hold band and one encoder count."""
        step = abs(self.set_point - (float(self.position[0]) if len(self.position) else 0.0))
        return max(SETTLING_FRACTION * step, self.hold_band, 1.0)

    def _inside(self):
        return np.abs(self.position - self.set_point) <= self.settling_band()

    @property
    def settled(self):
        """Whether the position stays inside :meth:`settling_band` over the last 5 % of the run."""
        if self.simulation_status != "ok" or not len(self.position):
            return False
        tail = max(1, int(round(TAIL_FRACTION * len(self.position))))
        return bool(np.all(self._inside()[-tail:]))

    @property
    def status(self):
        """``"diverged"`` (the core stopped the run), ``"not_settled"`` or ``"ok"``."""
        if self.simulation_status != "ok":
            return self.simulation_status
        return "ok" if self.settled else "not_settled"

    @property
    def settling_time(self):
        """When the position enters the settling band for good [s]; ``None`` if it has not settled."""
        if not self.settled:
            return None
        outside = np.flatnonzero(~self._inside())
        return 0.0 if not len(outside) else float(self.time[outside[-1] + 1])

    def step_measures(self):
        """``rise_time_s`` (10-90 %), ``overshoot_percent`` (of the set point), ``settling_time_s``
        (:attr:`settling_time`) and ``steady_state_error_counts`` (set point minus the mean of the last
        5 %); ``None`` where the run does not reach them (or the set point is 0), and all ``None`` for a
        run that diverged (its numbers would mean nothing)."""
        from axislab.design.sampled import step_info

        n = len(self.time) if self.simulation_status == "ok" else 0
        info = step_info(self.time[:n], self.position[:n], self.set_point)
        return {"rise_time_s": info["rise_time"], "overshoot_percent": info["overshoot_percent"],
                "settling_time_s": self.settling_time, "steady_state_error_counts": info["steady_state_error"]}

    def velocity_reverses(self, tolerance=1e-3):
        """Whether the speed changes sign against the move by more than ``tolerance`` of its peak."""
        direction = np.sign(self.set_point - (self.position[0] if len(self.position) else 0.0)) or 1.0
        v = direction * self.speed
        peak = np.max(np.abs(v)) if len(v) else 0.0
        return bool(peak > 0 and np.min(v) < -tolerance * peak)

    def dac_saturated(self):
        """Fraction of samples at which the D/A sat at 0 or 255."""
        return float(np.mean((self.dac <= 0) | (self.dac >= 255))) if len(self.dac) else 0.0

    def gains(self):
        """``(K, Kv, Ka)`` of the controller for the actuator run (eqs 50-52), or ``None``."""
        if self.controller is None or self.actuator is None:
            return None
        return self.controller.gains(self.actuator)

    def to_dict(self):
        """The run's measures as a JSON-ready dict (unit suffixes of :data:`axislab.results.UNIT_SUFFIXES`).

        Keys: ``name``, ``model``, ``status``, ``set_point_counts``, ``duration_s`` (the time run:
        shorter than asked if the run diverged), ``sample_period_s``, ``rise_time_s``,
        ``overshoot_percent``, ``settling_time_s``, ``settling_band_counts``,
        ``steady_state_error_counts``, ``final_error_counts`` (set point minus the last position),
        ``final_position_counts``, ``peak_speed_rad_s``, ``peak_coil_current_a``, ``reverses`` (the
        speed changes sign against the move), ``dac_saturated_percent`` (of the samples),
        ``hold_band_counts``, ``gain_sign`` (the controller's rule, section 6.1), the controller's gains
        ``gain_k``, ``gain_kv_s``, ``gain_ka_s2`` (eqs 50-52; ``None`` without a controller), and
        ``brake_energy_j``, the heat the brake dissipates over the run
        (:func:`axislab.actuators.brake_energy.brake_energy`).
        """
        from axislab.actuators.brake_energy import brake_energy

        g = self.gains() or (None, None, None)
        period = self.controller.period if self.controller is not None else None
        last = float(self.position[-1]) if len(self.position) else None
        return {
            "name": self.name, "model": self.model, "status": self.status, "set_point_counts": self.set_point,
            "duration_s": None if period is None else len(self.dac) * period, "sample_period_s": period,
            **self.step_measures(), "settling_band_counts": self.settling_band(),
            "final_error_counts": None if last is None else self.set_point - last,
            "final_position_counts": last,
            "peak_speed_rad_s": float(np.max(np.abs(self.speed))) if len(self.speed) else None,
            "peak_coil_current_a": float(np.max(np.abs(self.coil_current))) if len(self.coil_current) else None,
            "reverses": self.velocity_reverses(), "dac_saturated_percent": 100.0 * self.dac_saturated(),
            "hold_band_counts": self.hold_band,
            "gain_sign": self.controller.gain_sign if self.controller is not None else None,
            "gain_k": g[0], "gain_kv_s": g[1], "gain_ka_s2": g[2],
            "brake_energy_j": brake_energy(self),
        }

    def table(self):
        """The run as a one-row table (the step columns of ``axislab actuator``)."""
        from axislab.actuators.step_table import step_table

        return step_table([self])

    def figures(self):
        """``{"response": Figure}``: position and set point, speed, brake current and D/A against time."""
        from axislab.actuators import plots

        return {"response": plots.run_figure(self)}

    def plot(self):
        """The figures of :meth:`figures` as a list."""
        return list(self.figures().values())

    def timeseries(self):
        """Columns at every plant step: ``time_s``, ``position_counts``, ``speed_rad_s``,
        ``coil_current_a``, ``brake_torque_nm``, ``motor_torque_nm``, ``pressure`` (relative, signed by
        direction), and the controller's ``reference_counts``, ``dac_counts``, ``holding`` and
        ``valve`` held over each sample."""
        n = len(self.time)

        def held(x):
            return np.repeat(np.asarray(x, float), self.substeps)[:n]

        return {"time_s": self.time, "position_counts": self.position, "speed_rad_s": self.speed,
                "coil_current_a": self.coil_current, "brake_torque_nm": self.brake_torque,
                "motor_torque_nm": self.motor_torque, "pressure": self.pressure,
                "reference_counts": held(self.reference), "dac_counts": held(self.dac),
                "holding": held(self.holding), "valve": held(self.valve)}


def _array(key, values):
    try:
        a = np.asarray(values, dtype=float)
    except OverflowError:
        raise InputError(key, "a number too large for a float", f"finite numbers of magnitude <= {ck.LARGEST:g}") from None
    except (TypeError, ValueError):
        raise InputError(key, values, "numbers") from None
    return a


def simulate(actuator, controller, reference, *, disturbance=0.0, substeps=20, offset_error=0.0,
             start_holding=False):
    """Run ``controller`` against ``actuator`` for the set points ``reference`` [counts, one per sample].

    The core steps the plant of Pasch (1984), ch. 3-4 under the controller of appendix iii (eq ii3's
    difference equation, gains from eqs 50-52).

    Parameters
    ----------
    actuator : HybridActuator
    controller : DigitalController
    reference : array_like
        Set point at each controller sample [encoder counts], 1-D.
    disturbance : float or array_like
        External torque on the shaft [N·m], constant or one value per sample.
    substeps : int
        Plant steps per controller period.
    offset_error : float
        Relative error of the brake offset current as built against as designed (Fig 45's "brake
        offset torque decreased slightly": e.g. -0.05); > -1.
    start_holding : bool
        Start in the hold state (air off, hold current on the brake, as after a previous move) instead
        of balanced at the offset current with the air on.

    Returns
    -------
    ActuatorRun

    Raises
    ------
    InputError
        A bad argument, or a run of more than ``MAX_PLANT_STEPS`` (2,000,000) plant steps
        (``len(reference) * substeps``), refused before anything is allocated.

    Examples
    --------
    >>> from axislab.actuators import HybridActuator, DigitalController
    >>> run = simulate(HybridActuator.pasch().linear(), DigitalController().linearised(), [50.0] * 250)
    >>> run.status, round(run.step_measures()["overshoot_percent"], 2), run.velocity_reverses()
    ('ok', 0.01, False)
    """
    if not isinstance(actuator, HybridActuator):
        raise TypeError(f"actuator must be a HybridActuator, not {type(actuator).__name__}")
    if not isinstance(controller, DigitalController):
        raise TypeError(f"controller must be a DigitalController, not {type(controller).__name__}")
    substeps = ck.whole("substeps", substeps)
    if isinstance(reference, (str, bytes)) or not hasattr(reference, "__len__"):
        raise InputError("reference", reference, "a list of set points [counts], one per sample")
    n_ref = np.size(reference) if isinstance(reference, np.ndarray) else len(reference)
    ck.plant_steps("reference", n_ref, substeps, what=f"{n_ref:,} samples × {ck.count_text(substeps)} substeps")
    reference = np.ascontiguousarray(_array("reference", reference))
    if reference.ndim != 1 or reference.size == 0:
        raise InputError("reference", f"an array of shape {reference.shape}", "a non-empty 1-D list of set points")
    bad = ~(np.isfinite(reference) & (np.abs(reference) <= ck.LARGEST))
    if bad.any():
        raise InputError(f"reference[{np.flatnonzero(bad)[0]}]", float(reference[bad][0]),
                         f"a finite set point of magnitude <= {ck.LARGEST:g} counts")
    d = _array("disturbance", disturbance)
    if d.ndim > 1 or (d.ndim == 1 and d.shape != reference.shape):
        raise InputError("disturbance", f"an array of shape {d.shape}",
                         f"one torque, or one per sample ({reference.size})")
    d = np.ascontiguousarray(np.broadcast_to(d, reference.shape), dtype=float)
    if not np.all(np.isfinite(d) & (np.abs(d) <= ck.LARGEST)):
        raise InputError("disturbance", disturbance, f"finite torques of magnitude <= {ck.LARGEST:g} N·m")
    offset_error = ck.number("offset_error", offset_error)
    if offset_error <= -1:
        raise InputError("offset_error", offset_error, "a relative error > -1 (the offset current stays > 0)")
    start_holding = ck.flag("start_holding", start_holding)
    plant = actuator.core_spec()
    plant["brake_offset_current"] *= 1.0 + offset_error
    spec = controller.core_spec(actuator, substeps=substeps, start_holding=start_holding)
    try:
        out = _core.hybrid_actuator(plant, spec, reference, d)
    except ValueError as e:
        raise InputError.from_core(e) from None
    n = len(out["dac"])
    h = controller.period / substeps
    return ActuatorRun(time=np.arange(len(out["position"])) * h, position=out["position"], speed=out["speed"],
                       coil_current=out["coil_current"], brake_torque=out["brake_torque"],
                       motor_torque=out["motor_torque"], pressure=out["pressure"],
                       sample_time=np.arange(n) * controller.period, reference=reference[:n], dac=out["dac"],
                       holding=out["holding"], valve=out["valve"], simulation_status=out["status"],
                       substeps=substeps, controller=controller, actuator=actuator)
