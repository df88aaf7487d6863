//! The slave's digital lead-lag filter `F(z) = Kp (z - A)/(z + B)` (Seethaler 1993, eq 3.3).
//!
//! As a difference equation (eq 3.2 and `position.m`): `o_k = Kp (e_k - A e_{k-1}) - B o_{k-1}`.
//! The coefficients come from `K (s + a)/(s + b)` by forward differences (eq 3.4) or Tustin's rule; the
//! Python package computes them (`axislab.contour.design_filter`), the core only runs the filter.

use crate::error::{finite, Result};

/// Coefficients and state of one lead-lag filter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeadLag {
    kp: f64,
    a: f64,
    b: f64,
    e_prev: f64,
    o_prev: f64,
}

impl LeadLag {
    /// A filter at rest with gain `kp`, zero `A` and pole `-B` (Seethaler 1993, eq 3.3).
    pub fn new(kp: f64, a: f64, b: f64, axis: &str) -> Result<Self> {
        finite(&format!("{axis} filter Kp"), kp)?;
        finite(&format!("{axis} filter A"), a)?;
        finite(&format!("{axis} filter B"), b)?;
        Ok(Self { kp, a, b, e_prev: 0.0, o_prev: 0.0 })
    }

    /// Filter one error sample; returns the output (D/A counts).
    #[inline(always)]
    pub fn step(&mut self, e: f64) -> f64 {
        let o = self.kp * (e - self.a * self.e_prev) - self.b * self.o_prev;
        self.e_prev = e;
        self.o_prev = o;
        o
    }

    /// The last output.
    pub fn output(&self) -> f64 {
        self.o_prev
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dc_gain_is_kp_one_minus_a_over_one_plus_b() {
        // F(1) = Kp (1 - A)/(1 + B)
        let mut f = LeadLag::new(34.1333, 0.9, -0.3333, "x").unwrap();
        let mut o = 0.0;
        for _ in 0..200 {
            o = f.step(1.0);
        }
        let expected = 34.1333 * (1.0 - 0.9) / (1.0 - 0.3333);
        assert!((o - expected).abs() < 1e-9);
    }

    #[test]
    fn impulse_response_matches_difference_equation() {
        let mut f = LeadLag::new(2.0, 0.5, 0.25, "x").unwrap();
        let h: Vec<f64> = (0..3).map(|k| f.step(if k == 0 { 1.0 } else { 0.0 })).collect();
        // o0 = 2, o1 = 2 (0 - 0.5) - 0.25 * 2 = -1.5, o2 = -0.25 * -1.5 = 0.375
        assert_eq!(h, vec![2.0, -1.5, 0.375]);
    }
}
