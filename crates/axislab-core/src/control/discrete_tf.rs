//! A discrete transfer function run as a difference equation (direct form II transposed).
//!
//! This is how a compensator designed in continuous time and mapped to z (ZOH, Tustin, Oei 1996 eq 4.1,
//! the rectangular rules, matched pole-zero) runs against a plant in the core.

use crate::error::{all_finite, invalid, Result};

/// `C(z) = (b0 + b1 z⁻¹ + … ) / (1 + a1 z⁻¹ + …)` with its delay-line state.
#[derive(Debug, Clone)]
pub struct DiscreteTf {
    b: Vec<f64>,
    a: Vec<f64>,
    w: Vec<f64>,
}

impl DiscreteTf {
    /// Coefficients in powers of z⁻¹; `a[0]` must be non-zero and is normalised to 1, every coefficient
    /// finite (the error names `numerator[i]` or `denominator[i]`), the order at most
    /// [`crate::budget::MAX_ORDER`].
    pub fn new(b: &[f64], a: &[f64]) -> Result<Self> {
        if a.is_empty() || a[0] == 0.0 || !a[0].is_finite() {
            return Err(invalid("denominator[0]", a.first().copied().unwrap_or(f64::NAN), "a finite non-zero number"));
        }
        all_finite("numerator", b)?;
        all_finite("denominator", a)?;
        let n = b.len().max(a.len());
        crate::budget::check_order("filter order", n.saturating_sub(1))?;
        let mut bn = vec![0.0; n];
        let mut an = vec![0.0; n];
        for (i, v) in b.iter().enumerate() {
            bn[i] = v / a[0];
        }
        for (i, v) in a.iter().enumerate() {
            an[i] = v / a[0];
        }
        Ok(Self { b: bn, a: an, w: vec![0.0; n] })
    }

    /// One update: input `e`, output `u`.
    #[inline]
    pub fn update(&mut self, e: f64) -> f64 {
        let n = self.b.len();
        let u = self.b[0] * e + if n > 1 { self.w[0] } else { 0.0 };
        for i in 1..n {
            let next = if i + 1 < n { self.w[i] } else { 0.0 };
            self.w[i - 1] = self.b[i] * e - self.a[i] * u + next;
        }
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrator_accumulates() {
        // 1 / (1 - z⁻¹): the running sum.
        let mut f = DiscreteTf::new(&[1.0], &[1.0, -1.0]).unwrap();
        let ys: Vec<f64> = (0..4).map(|_| f.update(1.0)).collect();
        assert_eq!(ys, vec![1.0, 2.0, 3.0, 4.0]);
    }

    #[test]
    fn fir_difference() {
        // 1 - z⁻¹ on a ramp gives 1 after the first sample.
        let mut f = DiscreteTf::new(&[1.0, -1.0], &[1.0]).unwrap();
        let ys: Vec<f64> = (0..4).map(|k| f.update(k as f64)).collect();
        assert_eq!(ys, vec![0.0, 1.0, 1.0, 1.0]);
    }
}
