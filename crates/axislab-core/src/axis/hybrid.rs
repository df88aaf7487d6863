//! The hybrid air-motor / magnetic-particle-brake actuator (Pasch 1984, ch. 3, 4 and 6).
//!
//! A vane air motor supplies torque in the direction its solenoid valve selects; a particle brake on
//! the same shaft takes torque away, so the brake current modulates the net torque (Figs 21-24). The
//! parts modelled, each with its figure:
//!
//! - the air motor's torque against speed at the supply pressure, tabulated (Fig 13's non-linear
//!   curve, or Fig 21's straight line), scaled by the pressure in the motor;
//! - the valve's switching delay (about 16 ms, section 3.2) and the pressure build-up after it switches;
//! - the brake's torque against current with saturation and hysteresis (Figs 14, 22): a play operator
//!   on the current, then `T_max tanh(i / i_sat)` (or a straight line for the linear model);
//! - the brake at zero speed: the torque lies between the curves, opposing the applied torque, so the
//!   shaft stays stopped while the brake can hold it (Fig 22's note);
//! - the transform `i_brake = i_off - i_cmd`; the coil's drive is limited to `±i_max` (full braking)
//!   and its current held at or above zero by the series diode (minimum braking) (Fig 23);
//! - the brake coil's current lag behind its amplifier (the ≈1 Hz break of Fig 15);
//! - the analog inner velocity loop of Fig 18: `i_cmd = K_s (v_ref - dir·ω) - K_a dir·dω/dt` (velocity
//!   stiffness and acceleration feedback pots), with `v_ref` from the D/A.
//!
//! Backdriven (`dir·ω < 0`) the brake adds to the motor torque instead of opposing it: the
//! discontinuity of Fig 24 at ω = 0 follows from the friction law, not from a special case.

use super::table::Table;
use crate::ensure;
use crate::error::{finite, non_negative, positive, Result};

/// Constants of the hybrid actuator, SI units.
#[derive(Debug, Clone)]
pub struct HybridParams {
    /// Inertia of rotor, brake disc and load at the shaft [kg·m²].
    pub inertia: f64,
    /// Viscous friction apart from the motor curve [N·m·s/rad].
    pub damping: f64,
    /// Air-motor torque [N·m] against speed [rad/s] at full supply pressure, in the drive direction.
    pub motor_curve: Table,
    /// Valve switching delay [s].
    pub valve_delay: f64,
    /// Time constant of the pressure build-up in the motor after the valve switches [s].
    pub pressure_time_constant: f64,
    /// Brake torque at full saturation [N·m].
    pub brake_max_torque: f64,
    /// Current scale of the brake's saturation [A]; `None`: linear brake with gain `brake_max_torque/A`.
    pub brake_saturation_current: Option<f64>,
    /// Full width of the brake's hysteresis in current [A].
    pub brake_hysteresis: f64,
    /// Offset current `i_off` of the transform `i_brake = i_off - i_cmd` [A].
    pub brake_offset_current: f64,
    /// Full-braking current [A]: the amplifier's limit on the coil's drive, both signs.
    pub brake_max_current: f64,
    /// The lowest coil current [A]: 0 with the series diode of Pasch (1984), Fig 23; negative only in a linear model.
    pub brake_min_current: f64,
    /// Time constant of the brake coil's current [s] (0: the current follows at once).
    pub coil_time_constant: f64,
    /// Velocity command per D/A count about the bias [rad/s].
    pub velocity_per_count: f64,
    /// Gain of the analog velocity loop [A per rad/s].
    pub velocity_loop_gain: f64,
    /// The analog loop's acceleration feedback, its "damping" pot (Pasch 1984, Fig 18) [A per rad/s²].
    pub velocity_loop_damping: f64,
    /// `true`: the brake is Coulomb friction (opposes motion, holds at rest). `false`: it is a torque
    /// source against the drive direction, as the linearised model of Pasch (1984), Fig 26, takes it.
    pub brake_coulomb: bool,
}

impl HybridParams {
    /// Check every constant; errors name the constant.
    pub fn validate(&self) -> Result<()> {
        positive("inertia", self.inertia)?;
        non_negative("damping", self.damping)?;
        non_negative("valve delay", self.valve_delay)?;
        non_negative("pressure time constant", self.pressure_time_constant)?;
        positive("brake max torque", self.brake_max_torque)?;
        if let Some(s) = self.brake_saturation_current {
            positive("brake saturation current", s)?;
        }
        non_negative("brake hysteresis", self.brake_hysteresis)?;
        non_negative("brake offset current", self.brake_offset_current)?;
        positive("brake max current", self.brake_max_current)?;
        ensure!(
            self.brake_min_current <= 0.0 && self.brake_min_current.is_finite(),
            "brake min current",
            self.brake_min_current,
            "a finite current <= 0 (0: the diode)"
        );
        non_negative("coil time constant", self.coil_time_constant)?;
        finite("velocity per count", self.velocity_per_count)?;
        non_negative("velocity loop gain", self.velocity_loop_gain)?;
        finite("velocity loop damping", self.velocity_loop_damping)?;
        Ok(())
    }

    /// Brake torque magnitude for the (hysteresis-filtered) current `i` (Pasch 1984, Figs 14, 22).
    #[inline]
    pub fn brake_torque(&self, i: f64) -> f64 {
        match self.brake_saturation_current {
            Some(s) => self.brake_max_torque * (i.max(0.0) / s).tanh(),
            // The linear brake of the linearised model keeps its sign below zero current.
            None => self.brake_max_torque * i,
        }
    }

    /// Air-motor torque in the drive direction at shaft speed `speed` along that direction and
    /// relative pressure `p` in [0, 1]. Backdriven (negative speed) it holds its stall value.
    #[inline]
    pub fn motor_torque(&self, speed: f64, p: f64) -> f64 {
        p * self.motor_curve.eval(speed.max(0.0))
    }
}

/// The valve's state: the direction it feeds (+1, -1) or 0 when the air is off.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Valve {
    /// The direction the motor is fed now.
    pub position: i8,
    /// The direction last commanded.
    pub command: i8,
    /// Time since the last command changed [s].
    pub since: f64,
}

/// The actuator's state.
#[derive(Debug, Clone)]
pub struct HybridState {
    /// Shaft angle [rad].
    pub angle: f64,
    /// Shaft speed [rad/s].
    pub speed: f64,
    /// Shaft acceleration over the last step [rad/s²] (the analog differentiator's output).
    pub acceleration: f64,
    /// Signed relative pressure in the motor, in [-1, 1] (sign: the direction it drives).
    pub pressure: f64,
    /// Brake coil current [A].
    pub coil_current: f64,
    /// The play operator's output on the coil current [A] (the brake's magnetic state).
    pub brake_state: f64,
    /// The valve.
    pub valve: Valve,
    /// Whether the brake holds the shaft stopped.
    pub stuck: bool,
}

impl HybridState {
    /// Whether every state is a finite number.
    pub fn is_finite(&self) -> bool {
        [self.angle, self.speed, self.acceleration, self.pressure, self.coil_current, self.brake_state]
            .iter()
            .all(|v| v.is_finite())
    }

    /// At rest at angle 0, air off, coil at `current`.
    pub fn at_rest(current: f64) -> Self {
        Self {
            angle: 0.0,
            speed: 0.0,
            acceleration: 0.0,
            pressure: 0.0,
            coil_current: current,
            brake_state: current,
            valve: Valve { position: 0, command: 0, since: f64::INFINITY },
            stuck: true,
        }
    }
}

/// What acts on the actuator during one step.
#[derive(Debug, Clone, Copy)]
pub struct HybridInput {
    /// Target coil current from the analog loop or a hold command [A] (before the coil's lag).
    pub coil_target: f64,
    /// Valve command: +1, -1 or 0.
    pub valve: i8,
    /// External torque on the shaft [N·m].
    pub disturbance: f64,
}

/// Forces at one instant, for recording.
#[derive(Debug, Clone, Copy, Default)]
pub struct HybridTorques {
    /// Air-motor torque [N·m], signed.
    pub motor: f64,
    /// Brake torque capacity [N·m] (magnitude).
    pub brake: f64,
}

impl HybridParams {
    /// The analog loop of Pasch (1984), Fig 18, and the transform of Fig 23: the coil target for a D/A command
    /// `v_ref` [rad/s] in the drive direction `dir`, clamped between the diode (0) and full braking.
    #[inline]
    pub fn coil_target(&self, v_ref: f64, dir: f64, s: &HybridState) -> f64 {
        let i_cmd = self.velocity_loop_gain * (v_ref - dir * s.speed) - self.velocity_loop_damping * dir * s.acceleration;
        (self.brake_offset_current - i_cmd).clamp(-self.brake_max_current, self.brake_max_current)
    }

    /// Advance the state by `dt` (semi-implicit Euler; `dt` small against the coil and valve times).
    pub fn step(&self, s: &mut HybridState, u: &HybridInput, dt: f64) -> HybridTorques {
        // Valve: the commanded direction reaches the motor after the switching delay.
        if u.valve != s.valve.command {
            s.valve.command = u.valve;
            s.valve.since = 0.0;
        } else {
            s.valve.since += dt;
        }
        if s.valve.since >= self.valve_delay {
            s.valve.position = s.valve.command;
        }
        // Pressure relaxes toward the fed direction's full value (and to zero when the air is off).
        let target = s.valve.position as f64;
        s.pressure = if self.pressure_time_constant > 0.0 {
            target + (s.pressure - target) * (-dt / self.pressure_time_constant).exp()
        } else {
            target
        };
        // Coil current lags its drive (a negative drive empties the coil fast, down to the diode's
        // zero); the brake's magnetic state follows the current through the play operator.
        let target_i = u.coil_target.clamp(-self.brake_max_current, self.brake_max_current);
        let next = if self.coil_time_constant > 0.0 {
            target_i + (s.coil_current - target_i) * (-dt / self.coil_time_constant).exp()
        } else {
            target_i
        };
        s.coil_current = next.clamp(self.brake_min_current, self.brake_max_current);
        let half = 0.5 * self.brake_hysteresis;
        // max/min rather than clamp: no panic should a diverging run hand in a NaN current.
        s.brake_state = s.brake_state.max(s.coil_current - half).min(s.coil_current + half);
        let brake = self.brake_torque(s.brake_state);

        let dir = if s.pressure >= 0.0 { 1.0 } else { -1.0 };
        let motor = dir * self.motor_torque(dir * s.speed, s.pressure.abs());
        let drive = motor + u.disturbance - self.damping * s.speed;
        let before = s.speed;
        if !self.brake_coulomb {
            s.stuck = false;
            s.speed += (drive - dir * brake) / self.inertia * dt;
            s.acceleration = (s.speed - before) / dt;
            s.angle += s.speed * dt;
            return HybridTorques { motor, brake };
        }
        // Coulomb brake with stiction: stopped, it holds whatever it can.
        if s.stuck || s.speed == 0.0 {
            if drive.abs() <= brake {
                s.speed = 0.0;
                s.stuck = true;
                s.acceleration = 0.0;
                return HybridTorques { motor, brake };
            }
            s.stuck = false;
            let acc = (drive - drive.signum() * brake) / self.inertia;
            s.speed = acc * dt;
        } else {
            let acc = (drive - s.speed.signum() * brake) / self.inertia;
            let next = s.speed + acc * dt;
            if next.signum() != s.speed.signum() {
                // The brake stopped the shaft within the step; it sticks until the drive breaks away.
                s.speed = 0.0;
                s.stuck = true;
            } else {
                s.speed = next;
            }
        }
        s.acceleration = (s.speed - before) / dt;
        s.angle += s.speed * dt;
        HybridTorques { motor, brake }
    }
}

impl HybridParams {
    /// Round numbers near the thesis's prototype (stall 4 N·m, brake 14.3 N·m, J = 2.44e-3 kg·m²), for
    /// tests and examples; the Python package derives the real constants (`HybridActuator.pasch`).
    pub fn example() -> Self {
        HybridParams {
            inertia: 2.44e-3,
            damping: 0.0,
            motor_curve: Table::new("curve", vec![0.0, 30.0, 900.0], vec![4.0, 4.8, 0.0]).expect("valid curve"),
            valve_delay: 0.016,
            pressure_time_constant: 0.0,
            brake_max_torque: 14.3,
            brake_saturation_current: Some(1.0),
            brake_hysteresis: 0.0,
            brake_offset_current: 0.2877,
            brake_max_current: 2.0,
            brake_min_current: 0.0,
            coil_time_constant: 0.0,
            velocity_per_count: 1.56,
            velocity_loop_gain: 0.01,
            velocity_loop_damping: 0.0,
            brake_coulomb: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> HybridParams {
        HybridParams { valve_delay: 0.016, ..HybridParams::example() }
    }

    #[test]
    fn brake_holds_while_it_can() {
        // Fig 22's note: at zero speed the torque lies between the curves and opposes the applied one.
        let p = params();
        let mut s = HybridState::at_rest(2.0);
        let u = HybridInput { coil_target: 2.0, valve: 0, disturbance: 10.0 };
        for _ in 0..100 {
            p.step(&mut s, &u, 1e-4);
        }
        assert_eq!(s.speed, 0.0);
        let u = HybridInput { coil_target: 0.3, valve: 0, disturbance: 10.0 };
        for _ in 0..100 {
            p.step(&mut s, &u, 1e-4);
        }
        assert!(s.speed > 0.0);
    }

    #[test]
    fn valve_switches_after_its_delay() {
        let p = params();
        let mut s = HybridState::at_rest(0.0);
        let u = HybridInput { coil_target: 0.0, valve: 1, disturbance: 0.0 };
        let mut first_motion = None;
        for k in 0..400 {
            p.step(&mut s, &u, 1e-4);
            if first_motion.is_none() && s.speed > 0.0 {
                first_motion = Some(k as f64 * 1e-4);
            }
        }
        let t = first_motion.unwrap();
        assert!((t - 0.016).abs() < 2e-4, "{t}");
    }

    #[test]
    fn free_acceleration_is_motor_torque_over_inertia() {
        let p = params();
        let mut s = HybridState::at_rest(0.0);
        s.valve = Valve { position: 1, command: 1, since: 1.0 };
        s.pressure = 1.0;
        let u = HybridInput { coil_target: 0.0, valve: 1, disturbance: 0.0 };
        let dt = 1e-5;
        for _ in 0..100 {
            p.step(&mut s, &u, dt);
        }
        // Below 30 rad/s the curve is 4 + 0.8 ω/30; over 1 ms ω stays small, a ≈ 4/J.
        assert!((s.speed - 4.0 / 2.44e-3 * 1e-3).abs() / s.speed < 0.02);
    }

    #[test]
    fn backdriven_brake_adds_to_motor_torque() {
        // Fig 24's discontinuity: moving against the air, the brake torque adds to the motor's.
        let p = params();
        let mut s = HybridState::at_rest(1.0);
        s.valve = Valve { position: 1, command: 1, since: 1.0 };
        s.pressure = 1.0;
        s.speed = -10.0;
        s.stuck = false;
        let u = HybridInput { coil_target: 1.0, valve: 1, disturbance: 0.0 };
        let before = s.speed;
        p.step(&mut s, &u, 1e-5);
        let acc = (s.speed - before) / 1e-5;
        let expected = (4.0 + 14.3 * 1.0f64.tanh()) / 2.44e-3;
        assert!((acc - expected).abs() / expected < 1e-9);
    }
}
