//! The hybrid actuator under its digital controller (Pasch 1984, ch. 6, appendix iii).
//!
//! Every controller period (2 ms at 500 Hz in the thesis) the routine of appendix iii reads the
//! encoder, forms the feedback `G0 X0 - G1 X1 + G2 X2` (eq ii3 as the listing computes it), subtracts
//! it from the set point, multiplies by the proportional gain, adds the D/A bias of 128 and clips to
//! the 8-bit D/A's 0..255. The listing has no sign logic; section 6.1 says "the sign of the proportional
//! gain changes depending upon the direction of motion of the device. This is to compensate for the
//! dependence of brake torque on direction of rotation", and chapter 6 says the routine "enables the
//! appropriate solenoid driver". One direction therefore sets the gain's sign, the valve and the analog loop's
//! sense; [`GainSign`] says how it is chosen. Inside an error band about the set point the controller
//! holds position instead: air off and a holding current on the brake. Between samples the analog
//! velocity loop and the plant run at `substeps` per period.

use crate::axis::hybrid::{HybridInput, HybridParams, HybridState};
use crate::budget;
use crate::error::{all_finite, at_least, finite, invalid, non_negative, positive, Result};

/// How the controller chooses the direction that sets the gain's sign, the valve and the analog loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GainSign {
    /// The direction of motion (Pasch 1984, section 6.1): the sign of the encoder's last difference
    /// `X0 - X1`; when the encoder did not move over the last sample, the direction to the set point
    /// (the direction the shaft will start in).
    Motion,
    /// The direction to the set point, `sign(r - X0)`, every sample. It differs from [`GainSign::Motion`]
    /// exactly while the shaft overshoots: it reverses valve, gain and brake as the set point is crossed.
    SetPoint,
    /// Never changes: the first sample's direction to the set point. The linearised loop of Pasch (1984),
    /// Fig 26, has no direction (no valve to reverse, a brake that is a torque source of either sign).
    Fixed,
}

/// The digital controller's constants.
#[derive(Debug, Clone, Copy)]
pub struct PaschController {
    /// Proportional gain `YG` [D/A counts per encoder count].
    pub gain: f64,
    /// Feedback coefficients of Pasch (1984) eq ii3 as the listing uses them: `G0 X0 - G1 X1 + G2 X2`.
    pub g: [f64; 3],
    /// D/A bias (128 in the listing).
    pub bias: f64,
    /// Half-width of the position-hold band [encoder counts]; 0 disables the hold mode.
    pub hold_band: f64,
    /// Brake coil current while holding [A].
    pub hold_current: f64,
    /// Encoder counts per radian.
    pub counts_per_radian: f64,
    /// Start holding (air off, hold current on the brake) instead of balanced at the offset current.
    pub start_holding: bool,
    /// `true`: the encoder reads whole counts and the D/A takes whole steps, as on the machine;
    /// `false`: both exact, for the linearised model with only the D/A's range left.
    pub quantize: bool,
    /// How the direction of the gain, the valve and the analog loop is chosen.
    pub gain_sign: GainSign,
}

/// What the controller commands for one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// D/A output, 0..255.
    pub dac: f64,
    /// Valve command: +1, -1, or 0 (air off, holding).
    pub valve: i8,
    /// Whether the controller holds position (inside the hold band).
    pub holding: bool,
    /// The direction (+1 or -1) the analog loop works in.
    pub direction: f64,
}

/// The routine of appendix iii with its memory (`X1`, `X2` and the direction).
#[derive(Debug, Clone)]
pub struct PaschLoop {
    ctrl: PaschController,
    x1: f64,
    x2: f64,
    direction: f64,
    started: bool,
}

impl PaschLoop {
    /// A controller at rest at position 0.
    pub fn new(ctrl: PaschController) -> Self {
        Self { ctrl, x1: 0.0, x2: 0.0, direction: 1.0, started: false }
    }

    /// One sample: set point `r` and encoder reading `x0` [counts] → the command held until the next
    /// (Pasch 1984, appendix iii; eq ii3 as the listing computes it; section 6.1's sign and hold mode).
    pub fn sample(&mut self, r: f64, x0: f64) -> Command {
        let c = &self.ctrl;
        let error = r - x0;
        let toward = if error >= 0.0 { 1.0 } else { -1.0 };
        let moved = x0 - self.x1;
        self.direction = match c.gain_sign {
            GainSign::SetPoint => toward,
            GainSign::Fixed if self.started => self.direction,
            GainSign::Fixed => toward,
            GainSign::Motion if moved != 0.0 && self.started => moved.signum(),
            GainSign::Motion => toward,
        };
        self.started = true;
        let holding = c.hold_band > 0.0 && error.abs() <= c.hold_band;
        let f = c.g[0] * x0 - c.g[1] * self.x1 + c.g[2] * self.x2;
        self.x2 = self.x1;
        self.x1 = x0;
        if holding {
            return Command { dac: c.bias, valve: 0, holding, direction: self.direction };
        }
        let v = (self.direction * c.gain * (r - f) + c.bias).clamp(0.0, 255.0);
        let dac = if c.quantize { v.round() } else { v };
        Command { dac, valve: self.direction as i8, holding, direction: self.direction }
    }
}

/// Sampling and limits of a run.
#[derive(Debug, Clone, Copy)]
pub struct ActuatorConfig {
    /// Controller period [s].
    pub period: f64,
    /// Plant steps per period.
    pub substeps: usize,
    /// A speed beyond this [rad/s] ends the run as diverged.
    pub speed_limit: f64,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ActuatorStatus {
    /// All reference samples run.
    Ok,
    /// The speed passed the limit at controller sample `sample`.
    Diverged {
        /// Controller sample index.
        sample: usize,
    },
}

/// A recorded run: plant quantities at every plant step, controller outputs at every sample.
#[derive(Debug, Clone, Default)]
pub struct ActuatorRun {
    /// Shaft angle [encoder counts] before each plant step.
    pub position: Vec<f64>,
    /// Shaft speed [rad/s].
    pub speed: Vec<f64>,
    /// Brake coil current [A].
    pub coil_current: Vec<f64>,
    /// Brake torque capacity [N·m].
    pub brake_torque: Vec<f64>,
    /// Air-motor torque [N·m].
    pub motor_torque: Vec<f64>,
    /// Relative pressure in the motor, signed by direction.
    pub pressure: Vec<f64>,
    /// D/A output (0..255) at each sample.
    pub dac: Vec<f64>,
    /// Whether the controller was in its hold mode at each sample.
    pub holding: Vec<bool>,
    /// Valve command at each sample.
    pub valve: Vec<i8>,
    /// How the run ended.
    pub status: Option<ActuatorStatus>,
}

/// Run the controller of appendix iii against the actuator for the set points `reference`
/// [encoder counts, one per sample], with external torque `disturbance[k]` during sample `k` (Pasch 1984,
/// appendix iii; the feedback of eq ii3 and the plant of [`crate::axis::hybrid`]).
///
/// Both arrays must be non-empty, of one length and finite (the error names `reference[i]` or
/// `disturbance[i]`); a run that would record more than [`budget::MAX_RUN_VALUES`] values
/// (`6 × samples × substeps + 3 × samples`) is refused before anything is allocated.
pub fn run(
    params: &HybridParams,
    ctrl: &PaschController,
    cfg: &ActuatorConfig,
    reference: &[f64],
    disturbance: &[f64],
) -> Result<ActuatorRun> {
    params.validate()?;
    positive("period", cfg.period)?;
    positive("speed limit", cfg.speed_limit)?;
    budget::check_substeps("substeps", cfg.substeps)?;
    finite("gain", ctrl.gain)?;
    for (i, g) in ctrl.g.into_iter().enumerate() {
        finite(&format!("feedback coefficient G{i}"), g)?;
    }
    finite("bias", ctrl.bias)?;
    non_negative("hold band", ctrl.hold_band)?;
    non_negative("hold current", ctrl.hold_current)?;
    positive("counts per radian", ctrl.counts_per_radian)?;
    at_least("reference", reference.len(), 1, "samples")?;
    if disturbance.len() != reference.len() {
        return Err(invalid("disturbance", disturbance.len(), format!("{} values, one per sample", reference.len())));
    }
    all_finite("reference", reference)?;
    all_finite("disturbance", disturbance)?;
    let (samples, m) = (reference.len() as f64, cfg.substeps as f64);
    budget::check_run(
        "reference",
        6.0 * samples * m + 3.0 * samples,
        &format!("6 series x {samples} samples x {m} substeps + 3 x {samples}"),
    )?;
    let n = reference.len() * cfg.substeps;
    let mut out = ActuatorRun {
        position: Vec::with_capacity(n),
        speed: Vec::with_capacity(n),
        coil_current: Vec::with_capacity(n),
        brake_torque: Vec::with_capacity(n),
        motor_torque: Vec::with_capacity(n),
        pressure: Vec::with_capacity(n),
        dac: Vec::with_capacity(reference.len()),
        holding: Vec::with_capacity(reference.len()),
        valve: Vec::with_capacity(reference.len()),
        status: Some(ActuatorStatus::Ok),
    };
    let dt = cfg.period / cfg.substeps as f64;
    // At rest either holding (air off, hold current) or balanced at the offset current, ready to move.
    let start = if ctrl.start_holding { ctrl.hold_current } else { params.brake_offset_current };
    let mut s = HybridState::at_rest(start);
    if !ctrl.start_holding {
        // Balanced: the air already feeds the first move's direction at full pressure.
        let d0: i8 = if reference.first().copied().unwrap_or(0.0) >= 0.0 { 1 } else { -1 };
        s.valve = crate::axis::hybrid::Valve { position: d0, command: d0, since: f64::INFINITY };
        s.pressure = d0 as f64;
    }
    let mut control = PaschLoop::new(*ctrl);
    for (k, (&r, &d)) in reference.iter().zip(disturbance).enumerate() {
        // The encoder: whole counts.
        let x0 = if ctrl.quantize { (s.angle * ctrl.counts_per_radian).floor() } else { s.angle * ctrl.counts_per_radian };
        if !x0.is_finite() {
            // The angle in counts overflows (a period long enough to spin the shaft past 10³⁰⁵ rad).
            out.status = Some(ActuatorStatus::Diverged { sample: k });
            break;
        }
        let Command { dac, valve, holding, direction: dir } = control.sample(r, x0);
        out.dac.push(dac);
        out.holding.push(holding);
        out.valve.push(valve);
        let v_ref = (dac - ctrl.bias) * params.velocity_per_count;
        for _ in 0..cfg.substeps {
            if !(s.is_finite() && (s.angle * ctrl.counts_per_radian).is_finite()) {
                // Overflow within the period (a huge period or gain): stop before recording it.
                out.status = Some(ActuatorStatus::Diverged { sample: k });
                return Ok(out);
            }
            let coil_target = if holding { ctrl.hold_current } else { params.coil_target(v_ref, dir, &s) };
            out.position.push(s.angle * ctrl.counts_per_radian);
            out.speed.push(s.speed);
            out.coil_current.push(s.coil_current);
            out.pressure.push(s.pressure);
            let t = params.step(&mut s, &HybridInput { coil_target, valve, disturbance: d }, dt);
            out.brake_torque.push(t.brake);
            out.motor_torque.push(t.motor);
        }
        if !(s.speed.abs() <= cfg.speed_limit) || !s.angle.is_finite() {
            out.status = Some(ActuatorStatus::Diverged { sample: k });
            break;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> HybridParams {
        HybridParams { valve_delay: 0.0, coil_time_constant: 0.1316, velocity_loop_gain: 8.78e-3, ..HybridParams::example() }
    }

    #[test]
    fn a_step_is_reached_and_held() {
        let p = params();
        let c = PaschController {
            gain: 0.75,
            g: [1.0, 0.0, 0.0],
            bias: 128.0,
            hold_band: 2.0,
            hold_current: 2.0,
            counts_per_radian: 636.0,
            quantize: true,
            start_holding: true,
            // A proportional gain alone (no velocity feedback) relies on the air reversing as soon as the
            // set point is passed; by the direction of motion only the lagging brake stops the overshoot
            // and this undamped loop's oscillation grows.
            gain_sign: GainSign::SetPoint,
        };
        let cfg = ActuatorConfig { period: 2e-3, substeps: 20, speed_limit: 1e4 };
        let r = vec![50.0; 500];
        let run = run(&p, &c, &cfg, &r, &vec![0.0; 500]).unwrap();
        assert_eq!(run.status, Some(ActuatorStatus::Ok));
        let last = *run.position.last().unwrap();
        assert!((last - 50.0).abs() <= 3.0, "{last}");
        assert!(*run.holding.last().unwrap());
        assert!(run.dac.iter().all(|&d| (0.0..=255.0).contains(&d)));
    }

    fn controller(gain_sign: GainSign) -> PaschController {
        PaschController {
            gain: 1.0,
            g: [1.0, 0.0, 0.0],
            bias: 128.0,
            hold_band: 0.0,
            hold_current: 2.0,
            counts_per_radian: 636.0,
            quantize: false,
            start_holding: false,
            gain_sign,
        }
    }

    #[test]
    fn the_gain_sign_rules_differ_exactly_at_overshoot() {
        // Section 6.1: the sign follows the direction of motion. Moving up past the set point 10:
        // by motion the direction stays +1; by set point it turns to -1; fixed keeps the first sample's.
        for (rule, expected) in [(GainSign::Motion, 1.0), (GainSign::SetPoint, -1.0), (GainSign::Fixed, 1.0)] {
            let mut c = PaschLoop::new(controller(rule));
            assert_eq!(c.sample(10.0, 0.0).direction, 1.0);
            assert_eq!(c.sample(10.0, 5.0).direction, 1.0);
            let over = c.sample(10.0, 12.0);
            assert_eq!(over.direction, expected, "{rule:?}");
            assert_eq!(over.valve, expected as i8);
            // u = dir * YG * (r - G0 X0) + bias = dir * (10 - 12) + 128.
            assert_eq!(over.dac, expected * -2.0 + 128.0);
        }
        // Stopped past the set point, the direction of motion is the way to the set point.
        let mut c = PaschLoop::new(controller(GainSign::Motion));
        c.sample(10.0, 0.0);
        c.sample(10.0, 12.0);
        assert_eq!(c.sample(10.0, 12.0).direction, -1.0);
        // Fixed never reverses, whatever the shaft does.
        let mut c = PaschLoop::new(controller(GainSign::Fixed));
        for x in [0.0, 12.0, 12.0, 20.0, -5.0] {
            assert_eq!(c.sample(10.0, x).direction, 1.0);
        }
    }
}
