//! The PID position loop with velocity and acceleration feedforward, as motion controllers ship it
//! (Seethaler 1993, section 2.4, the reference controllers of Table 4.7):
//! `u = Kp e + Ki T Σe + Kd (e − e_prev)/T + FF1 ṙ + FF2 r̈`, with anti-windup: the integral stops
//! accumulating while the output is beyond the actuator's limit in the direction the error pushes.

use crate::error::{finite, positive, Result};

/// Gains of the PID law (output in D/A counts, error in BLU, time in s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidGains {
    /// Proportional gain [counts/BLU].
    pub kp: f64,
    /// Integral gain [counts/(BLU·s)].
    pub ki: f64,
    /// Derivative gain [counts·s/BLU].
    pub kd: f64,
    /// Velocity feedforward [counts·s/BLU].
    pub ff1: f64,
    /// Acceleration feedforward [counts·s²/BLU].
    pub ff2: f64,
}

/// The PID law's gains and state.
#[derive(Debug, Clone, Copy)]
pub struct Pid {
    g: PidGains,
    period: f64,
    limit: f64,
    integral: f64,
    e_prev: f64,
    v_prev: f64,
    started: bool,
}

impl Pid {
    /// A PID at rest for sample period `period`, with the output limit `limit` for anti-windup.
    pub fn new(g: PidGains, period: f64, limit: f64, axis: &str) -> Result<Self> {
        for (n, v) in [("Kp", g.kp), ("Ki", g.ki), ("Kd", g.kd), ("FF1", g.ff1), ("FF2", g.ff2)] {
            finite(&format!("{axis} PID {n}"), v)?;
        }
        positive(&format!("{axis} PID period"), period)?;
        positive(&format!("{axis} PID output limit"), limit)?;
        Ok(Self { g, period, limit, integral: 0.0, e_prev: 0.0, v_prev: 0.0, started: false })
    }

    /// One update: following error `e`, reference velocity `v` [BLU/s]; returns the output.
    #[inline]
    pub fn step(&mut self, e: f64, v: f64) -> f64 {
        let t = self.period;
        let (de, dv) = if self.started { (e - self.e_prev, v - self.v_prev) } else { (0.0, 0.0) };
        self.started = true;
        let unintegrated = self.g.kp * e + self.g.kd * de / t + self.g.ff1 * v + self.g.ff2 * dv / t;
        let candidate = self.integral + self.g.ki * t * e;
        let u = unintegrated + candidate;
        // Conditional integration: hold the integral when the output is saturated and the error would
        // drive it further into saturation.
        if u.abs() <= self.limit || u.signum() != e.signum() {
            self.integral = candidate;
        }
        self.e_prev = e;
        self.v_prev = v;
        unintegrated + self.integral
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn proportional_and_feedforward_terms() {
        let g = PidGains { kp: 2.0, ki: 0.0, kd: 0.0, ff1: 0.5, ff2: 0.0 };
        let mut p = Pid::new(g, 1e-3, 1e9, "x").unwrap();
        assert_eq!(p.step(3.0, 4.0), 2.0 * 3.0 + 0.5 * 4.0);
    }

    #[test]
    fn integral_accumulates_and_stops_when_saturated() {
        let g = PidGains { kp: 0.0, ki: 1000.0, kd: 0.0, ff1: 0.0, ff2: 0.0 };
        let mut p = Pid::new(g, 1e-3, 5.0, "x").unwrap();
        let outs: Vec<f64> = (0..10).map(|_| p.step(1.0, 0.0)).collect();
        assert_eq!(outs[0], 1.0);
        assert!(outs.iter().all(|&o| o <= 5.0 + 1e-12));
        // Reversing the error unwinds at once instead of first working off a wound-up integral.
        let back = p.step(-1.0, 0.0);
        assert!(back < 5.0);
    }

    #[test]
    fn derivative_of_a_ramp() {
        let g = PidGains { kp: 0.0, ki: 0.0, kd: 0.01, ff1: 0.0, ff2: 0.0 };
        let mut p = Pid::new(g, 1e-3, 1e9, "x").unwrap();
        p.step(0.0, 0.0);
        assert!((p.step(2.0, 0.0) - 0.01 * 2.0 / 1e-3).abs() < 1e-9);
    }
}
