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
//! - the amplifier's voltage limit: its drive, in amperes of steady coil current (`V_max / R`), is
//!   bounded by `±coil_drive_limit`, so the coil current slews at most at `(V_max - R i)/L`;
//! - the brake coil's current behind its amplifier voltage: a cascade of lag-lead sections
//!   `(1 + s/z)/(1 + s/p)` whose phase follows Fig 16 (a 1 Hz break, at most about -50° near
//!   20 Hz, then lead: the core's eddy currents), or the pure 1 Hz lag of Fig 15 (`coil_time_constant`);
//! - the particles' lag behind the coil current (Fig 17), a first-order lag on the brake's magnetic
//!   state before the torque curve;
//! - the analog inner velocity loop of Fig 18: `i_cmd = K_s (v_ref - dir·ω) - K_a dir·dω/dt` (velocity
//!   stiffness and acceleration feedback pots), with `v_ref` from the D/A.
//!
//! Backdriven (`dir·ω < 0`) the brake adds to the motor torque instead of opposing it: the
//! discontinuity of Fig 24 at ω = 0 follows from the friction law, not from a special case.

use super::table::Table;

/// The most lag-lead sections the coil's admittance may have.
pub const MAX_COIL_SECTIONS: usize = 4;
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
    /// Time constant of the brake coil's current [s] (0: the current follows at once); used only when
    /// `coil_sections` is empty (the pure lag of Pasch 1984, Fig 15).
    pub coil_time_constant: f64,
    /// The coil's admittance, current over drive, as lag-lead sections `(pole, zero)` [rad/s] in
    /// cascade, each `(1 + s/zero)/(1 + s/pole)` (`zero = ∞`: a pure lag); at most
    /// [`MAX_COIL_SECTIONS`]. Empty: the pure lag `coil_time_constant`.
    pub coil_sections: Vec<(f64, f64)>,
    /// The amplifier's voltage limit over the coil's resistance, `V_max / R` [A]: the drive's bound,
    /// both signs (Pasch 1984, ch. 5 constants and section 6.2). At least `brake_max_current`.
    pub coil_drive_limit: f64,
    /// Time constant of the particles' response to the coil current [s] (Pasch 1984, Fig 17; 0: none).
    pub particle_time_constant: f64,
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
        ensure!(
            self.coil_sections.len() <= MAX_COIL_SECTIONS,
            "coil sections",
            self.coil_sections.len() as f64,
            format!("at most {MAX_COIL_SECTIONS} lag-lead sections")
        );
        for (k, &(pole, zero)) in self.coil_sections.iter().enumerate() {
            positive("coil section pole", pole)?;
            // Distinct poles: the exact step divides by their differences.
            for &(other, _) in &self.coil_sections[..k] {
                ensure!((pole - other).abs() > 1e-9 * pole.max(other), "coil section pole", pole, format!("a pole distinct from {other} rad/s"));
            }
            // A zero below its pole would be a lead-lag: the current would overshoot its drive.
            ensure!(zero >= pole, "coil section zero", zero, format!("a zero >= its pole {pole} rad/s (inf: a pure lag)"));
        }
        ensure!(
            self.coil_drive_limit.is_finite() && self.coil_drive_limit >= self.brake_max_current,
            "coil drive limit",
            self.coil_drive_limit,
            format!("a finite current >= the full-braking current {}", self.brake_max_current)
        );
        non_negative("particle time constant", self.particle_time_constant)?;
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
    /// The particles' state: the magnetic state after the particle lag [A], which sets the torque.
    pub particle_state: f64,
    /// Each coil section's lagged drive [A] (the section's first-order state).
    pub coil_sections: [f64; MAX_COIL_SECTIONS],
    /// The valve.
    pub valve: Valve,
    /// Whether the brake holds the shaft stopped.
    pub stuck: bool,
}

impl HybridState {
    /// Whether every state is a finite number.
    pub fn is_finite(&self) -> bool {
        [self.angle, self.speed, self.acceleration, self.pressure, self.coil_current, self.brake_state, self.particle_state]
            .iter()
            .chain(self.coil_sections.iter())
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
            particle_state: current,
            coil_sections: [current; MAX_COIL_SECTIONS],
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
        (self.brake_offset_current - i_cmd).clamp(-self.coil_drive_limit, self.coil_drive_limit)
    }

    /// Step the coil's current behind its drive `drive` [A of steady current] by `dt`, exactly for a
    /// drive held over the step (each section's first-order state relaxes to its input).
    #[inline]
    fn coil_step(&self, s: &mut HybridState, drive: f64, dt: f64) -> f64 {
        if self.coil_sections.is_empty() {
            return if self.coil_time_constant > 0.0 {
                drive + (s.coil_current - drive) * (-dt / self.coil_time_constant).exp()
            } else {
                drive
            };
        }
        // Over the step each section's input is the drive plus exponentials e^{-p_j t} of the poles
        // before it; (1 + s/z)/(1 + s/p) = r + (1 - r)/(1 + s/p) with r = p/z, and its lag driven by
        // a e^{-q t} answers a p/(p - q) e^{-q t} plus its own free e^{-p t}. Exact for a held drive.
        let mut amp = [0.0; MAX_COIL_SECTIONS];
        let mut poles = [0.0; MAX_COIL_SECTIONS];
        let mut decay = [0.0; MAX_COIL_SECTIONS];
        for (k, &(pole, zero)) in self.coil_sections.iter().enumerate() {
            decay[k] = (-pole * dt).exp();
            let mut forced = [0.0; MAX_COIL_SECTIONS];
            let mut free = s.coil_sections[k] - drive;
            for j in 0..k {
                forced[j] = amp[j] * pole / (pole - poles[j]);
                free -= forced[j];
            }
            let mut w = drive + free * decay[k];
            for j in 0..k {
                w += forced[j] * decay[j];
            }
            s.coil_sections[k] = w;
            let r = pole / zero;
            for j in 0..k {
                amp[j] = r * amp[j] + (1.0 - r) * forced[j];
            }
            amp[k] = (1.0 - r) * free;
            poles[k] = pole;
        }
        let n = self.coil_sections.len();
        drive + (0..n).map(|j| amp[j] * decay[j]).sum::<f64>()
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
        // The amplifier's voltage limit bounds the drive (in amperes of steady current, V_max / R).
        let target_i = u.coil_target.clamp(-self.coil_drive_limit, self.coil_drive_limit);
        let next = self.coil_step(s, target_i, dt);
        if next < self.brake_min_current {
            // The diode blocks: the coil carries no less than its minimum, and the sections (the core's
            // eddy currents) are at rest there.
            s.coil_sections = [self.brake_min_current; MAX_COIL_SECTIONS];
        }
        // max/min rather than clamp: no panic should a diverging run hand in a NaN current.
        s.coil_current = next.max(self.brake_min_current).min(self.coil_drive_limit);
        let half = 0.5 * self.brake_hysteresis;
        s.brake_state = s.brake_state.max(s.coil_current - half).min(s.coil_current + half);
        s.particle_state = if self.particle_time_constant > 0.0 {
            s.brake_state + (s.particle_state - s.brake_state) * (-dt / self.particle_time_constant).exp()
        } else {
            s.brake_state
        };
        let brake = self.brake_torque(s.particle_state);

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
            coil_sections: Vec::new(),
            coil_drive_limit: 2.0,
            particle_time_constant: 0.0,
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

    /// The coil current after `n` steps of a constant drive from rest at `start`.
    fn coil_after(p: &HybridParams, start: f64, drive: f64, n: usize, dt: f64) -> f64 {
        let mut s = HybridState::at_rest(start);
        let u = HybridInput { coil_target: drive, valve: 0, disturbance: 0.0 };
        for _ in 0..n {
            p.step(&mut s, &u, dt);
        }
        s.coil_current
    }

    #[test]
    fn one_pure_lag_section_is_the_old_coil_time_constant() {
        // The legacy coil (Fig 15's 1 Hz lag) and the same lag as a section with its zero at infinity.
        let tau = 1.0 / (2.0 * std::f64::consts::PI);
        let old = HybridParams { coil_time_constant: tau, ..params() };
        let new = HybridParams { coil_sections: vec![(1.0 / tau, f64::INFINITY)], ..params() };
        for n in [1, 10, 100, 1000] {
            assert_eq!(coil_after(&old, 2.0, 0.5, n, 1e-4), coil_after(&new, 2.0, 0.5, n, 1e-4));
        }
        // Closed form of the lag: 0.5 + 1.5 e^{-t/τ}.
        let t = 1000.0 * 1e-4;
        assert!((coil_after(&old, 2.0, 0.5, 1000, 1e-4) - (0.5 + 1.5 * (-t / tau).exp())).abs() < 1e-12);
    }

    #[test]
    fn lag_lead_section_steps_by_its_closed_form() {
        // (1 + s/z)/(1 + s/p) to a step of 1 from 0: p/z at once, then 1 - (1 - p/z) e^{-p t}.
        let (pole, zero) = (2.0 * std::f64::consts::PI * 0.87, 2.0 * std::f64::consts::PI * 2.38);
        let p = HybridParams { coil_sections: vec![(pole, zero)], brake_min_current: -2.0, ..params() };
        for n in [1usize, 50, 500, 5000] {
            let t = n as f64 * 1e-4;
            let expected = 1.0 - (1.0 - pole / zero) * (-pole * t).exp();
            assert!((coil_after(&p, 0.0, 1.0, n, 1e-4) - expected).abs() < 1e-12, "{n}");
        }
    }

    #[test]
    fn two_sections_step_by_their_closed_form() {
        // Y(s) = (1 + s/z1)(1 + s/z2)/((1 + s/p1)(1 + s/p2)) to a unit step from rest: residues at -p1, -p2.
        let tp = 2.0 * std::f64::consts::PI;
        let (p1, z1, p2, z2) = (tp * 0.8942, tp * 2.6786, tp * 9.7849, tp * 58.0898);
        let p = HybridParams { coil_sections: vec![(p1, z1), (p2, z2)], brake_min_current: -2.0, ..params() };
        let a1 = -p2 * (1.0 - p1 / z1) * (1.0 - p1 / z2) / (p2 - p1);
        let a2 = -p1 * (1.0 - p2 / z1) * (1.0 - p2 / z2) / (p1 - p2);
        for n in [1usize, 7, 100, 3000] {
            let t = n as f64 * 1e-4;
            let expected = 1.0 + a1 * (-p1 * t).exp() + a2 * (-p2 * t).exp();
            assert!((coil_after(&p, 0.0, 1.0, n, 1e-4) - expected).abs() < 1e-12, "{n}");
        }
        // At once (t = 0+) the current jumps to the high-frequency admittance p1 p2/(z1 z2).
        assert!(((1.0 + a1 + a2) - p1 * p2 / (z1 * z2)).abs() < 1e-12);
    }

    #[test]
    fn diode_stops_the_sections_at_zero_current() {
        // A negative drive empties the coil down to the diode's zero and no further; the eddy sections
        // are then at rest, so a later positive drive starts from zero.
        let s2 = 2.0 * std::f64::consts::PI;
        let p = HybridParams { coil_sections: vec![(s2 * 0.87, s2 * 2.38), (s2 * 9.37, s2 * 57.5)], ..params() };
        assert_eq!(coil_after(&p, 2.0, -2.0, 20000, 1e-4), 0.0);
    }

    #[test]
    fn drive_limit_sets_the_discharge_rate() {
        // L di/dt = V - R i: from 2 A toward -V_max/R the pure lag reaches the diode's zero after
        // τ ln((2 + D)/D).
        let tau = 0.1;
        for d in [2.0, 2.0 * 15.0 / 11.0, 2.0 * 30.0 / 11.0] {
            let p = HybridParams { coil_time_constant: tau, coil_drive_limit: d, ..params() };
            let dt = 1e-5;
            let n = ((tau * ((2.0 + d) / d).ln()) / dt).round() as usize;
            let before = coil_after(&p, 2.0, -100.0, n - 2, dt);
            let after = coil_after(&p, 2.0, -100.0, n + 2, dt);
            assert!(before > 0.0 && after == 0.0, "{d}: {before} {after}");
        }
    }

    #[test]
    fn particle_lag_delays_the_torque() {
        // Fig 17's particle lag: a step of the magnetic state reaches the torque through e^{-t/τp}.
        let tp = 0.011;
        let p = HybridParams { particle_time_constant: tp, brake_saturation_current: None, brake_max_torque: 10.0, ..params() };
        let mut s = HybridState::at_rest(0.0);
        let u = HybridInput { coil_target: 1.0, valve: 0, disturbance: 0.0 };
        let mut torque = 0.0;
        let dt = 1e-4;
        for _ in 0..110 {
            torque = p.step(&mut s, &u, dt).brake;
        }
        let expected = 10.0 * (1.0 - (-110.0 * dt / tp).exp());
        assert!((torque - expected).abs() < 1e-9, "{torque} {expected}");
    }

    #[test]
    fn bad_coil_constants_are_refused() {
        let p = HybridParams { coil_sections: vec![(10.0, 5.0)], ..params() };
        assert!(p.validate().is_err());
        let p = HybridParams { coil_drive_limit: 1.0, ..params() };
        assert!(p.validate().is_err());
        let p = HybridParams { particle_time_constant: -1.0, ..params() };
        assert!(p.validate().is_err());
        let p = HybridParams { coil_sections: vec![(1.0, f64::INFINITY); MAX_COIL_SECTIONS + 1], ..params() };
        assert!(p.validate().is_err());
        let p = HybridParams { coil_sections: vec![(1.0, 2.0), (1.0, 3.0)], ..params() };
        assert!(p.validate().is_err());
    }
}
