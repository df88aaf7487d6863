//! The hybrid actuator under its digital controller (Pasch 1984, ch. 6, appendix iii).
//!
//! Every controller period (2 ms at 500 Hz in the thesis) the routine of appendix iii reads the
//! encoder, forms the feedback `G0 X0 - G1 X1 + G2 X2` (eq ii3 as the listing computes it), subtracts
//! it from the set point, multiplies by the proportional gain whose sign follows the direction of
//! motion (section 6.1), adds the D/A bias of 128 and clips to the 8-bit D/A's 0..255. Inside an error
//! band about the set point it holds position instead: air off and a holding current on the brake.
//! Between samples the analog velocity loop and the plant run at `substeps` per period.

use crate::axis::hybrid::{HybridInput, HybridParams, HybridState};
use crate::budget;
use crate::error::{all_finite, at_least, finite, invalid, non_negative, positive, Result};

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
    let (mut x1, mut x2) = (0.0, 0.0);
    let mut dir = 1.0_f64;
    for (k, (&r, &d)) in reference.iter().zip(disturbance).enumerate() {
        // The encoder: whole counts.
        let x0 = if ctrl.quantize { (s.angle * ctrl.counts_per_radian).floor() } else { s.angle * ctrl.counts_per_radian };
        if !x0.is_finite() {
            // The angle in counts overflows (a period long enough to spin the shaft past 10³⁰⁵ rad).
            out.status = Some(ActuatorStatus::Diverged { sample: k });
            break;
        }
        let error = r - x0;
        let holding = ctrl.hold_band > 0.0 && error.abs() <= ctrl.hold_band;
        let f = ctrl.g[0] * x0 - ctrl.g[1] * x1 + ctrl.g[2] * x2;
        x2 = x1;
        x1 = x0;
        let (dac, valve) = if holding {
            (ctrl.bias, 0_i8)
        } else {
            // The air drives toward the set point; the gain's sign follows that direction.
            dir = if error >= 0.0 { 1.0 } else { -1.0 };
            let v = (dir * ctrl.gain * (r - f) + ctrl.bias).clamp(0.0, 255.0);
            let v = if ctrl.quantize { v.round() } else { v };
            (v, dir as i8)
        };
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
}
